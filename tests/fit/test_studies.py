"""The studies shipped in experiments/fit/, each run end to end on a shortened budget."""

import os
import tomllib

from conftest import HERE, fit
from test_cli import read_trials

STUDIES = os.path.join(HERE, "..", "..", "experiments", "fit")


def test_the_sugiyama_study_fits_and_reports_the_unseen_seeds(jamlab, tmp_path):
    out = str(tmp_path / "fit")
    result = fit(jamlab, os.path.join(STUDIES, "sugiyama-krauss.toml"), out, "--trials", "2", "-j", "2")
    assert result.returncode == 0, result.stderr
    trials = read_trials(out)
    assert len(trials) == 2
    with open(os.path.join(out, "best.toml"), "rb") as f:
        assert "sumo" in tomllib.load(f)
    with open(os.path.join(out, "fit.md")) as f:
        report = f.read()
    assert "## Unseen seeds" in report
    unseen = report.split("## Unseen seeds")[1]
    for seed in (4, 5, 6, 7, 8):
        assert f"\n| {seed} | " in unseen
        assert os.path.isfile(os.path.join(out, "trials", f"{int(min(trials, key=lambda t: float(t['score'] or 'inf'))['trial']):04d}",
                                           "holdout", "runs", f"seed={seed}", "summary.json"))


def test_the_idm_recovery_study_recovers_the_four_parameters_within_5_percent(jamlab, tmp_path):
    # The reference's values (idm-recovery/truth.toml); the study starts 33-43 % away from each.
    with open(os.path.join(STUDIES, "idm-recovery", "truth.toml"), "rb") as f:
        truth = tomllib.load(f)["robot"]
    with open(os.path.join(STUDIES, "idm-recovery.toml"), "rb") as f:
        starts = {p["key"]: p["start"] for p in tomllib.load(f)["parameter"]}
    truths = {"robot.accelerations[0]": truth["accelerations"][0], "robot.braking_rate": truth["braking_rate"],
              "robot.response_time": truth["response_time"], "robot.min_safety_distance": truth["min_safety_distance"]}
    for key, value in truths.items():
        assert 0.30 <= abs(starts[key] / value - 1) <= 0.50, key
    # A shortened budget: 184 of the study's 200 trials (23 CMA-ES generations). Runs and sampler are
    # deterministic, so this budget always asks the same trials.
    out = str(tmp_path / "fit")
    result = fit(jamlab, os.path.join(STUDIES, "idm-recovery.toml"), out, "--trials", "184", "-j", "2")
    assert result.returncode == 0, result.stderr
    with open(os.path.join(out, "best.toml"), "rb") as f:
        best = tomllib.load(f)["robot"]
    found = {"robot.accelerations[0]": best["accelerations"][0], "robot.braking_rate": best["braking_rate"],
             "robot.response_time": best["response_time"], "robot.min_safety_distance": best["min_safety_distance"]}
    for key, value in truths.items():
        assert abs(found[key] / value - 1) <= 0.05, (key, found[key], value)
