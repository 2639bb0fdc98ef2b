"""The result fields the fit accepts as targets before any run (jamlab_fit.objective.RESULTS) are
exactly those real circuit and plant runs write into summary.json."""

import os
import subprocess

import pytest

import jamlab_files
from conftest import HERE, RING
from jamlab_fit import objective

PLANT = os.path.join(HERE, "..", "..", "experiments", "plant-acc1-10.toml")


def leaves(value, prefix=""):
    found = set()
    for key, v in value.items():
        if key in ("units", "jam_metrics", "groups", "stations", "warnings", "status", "error"):
            continue
        if isinstance(v, dict):
            found |= leaves(v, f"{prefix}{key}.")
        else:
            found.add(prefix + key)
    return found


@pytest.mark.parametrize("scenario, experiment, settings", [
    ("circuit", RING, []),
    ("plant", PLANT, ["--set", "plant.robots=2", "--set", "plant.products=2"]),
])
def test_the_known_results_are_what_a_run_writes(jamlab, tmp_path, scenario, experiment, settings):
    out = tmp_path / scenario
    subprocess.run([jamlab, "run", experiment, *settings, "--out", str(out)], check=True, capture_output=True)
    results = jamlab_files.read_summary(out)["results"]
    assert leaves(results) == set(objective.RESULTS[scenario])
    if scenario == "plant":
        assert all(set(s) == set(objective.STATION_RESULTS) for s in results["stations"].values())
    if scenario == "circuit":
        metrics = {k for k in results["jam_metrics"] if k not in ("jams", "units", "groups")}
        assert metrics == set(objective.JAM_METRICS)
