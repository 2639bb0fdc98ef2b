"""`jamlab fit` end to end on a small ring: outputs, bad input, failed trials, resume and refusal."""

import csv
import os
import signal
import subprocess
import time
import tomllib

import pytest

import jamlab_files
from conftest import fit, write_study

STUDY = """
seeds = [1, 2]
trials = 4
batch = 2

[sampler]
name = "random"
seed = 7

[[parameter]]
key = "robot.accelerations[0]"
low = 0.5
high = 2.5

[[parameter]]
key = "robot.response_time"
low = 0.8
high = 2.0

[[parameter]]
key = "circuit.robots"
fixed = 5

[objective]
[[objective.target]]
field = "mean_velocity"
value = 6.0
tolerance = 0.5
"""


def read_trials(out):
    with open(os.path.join(out, "trials.csv"), newline="") as f:
        return list(csv.DictReader(f))


def test_a_fit_writes_its_trials_and_a_runnable_best(jamlab, tmp_path):
    study = write_study(tmp_path, STUDY)
    out = str(tmp_path / "fit")
    result = fit(jamlab, study, out, "-j", "2")
    assert result.returncode == 0, result.stderr
    trials = read_trials(out)
    assert [t["trial"] for t in trials] == ["0", "1", "2", "3"]
    assert all(t["status"] == "completed" for t in trials)
    for t in trials:
        assert 0.5 <= float(t["robot.accelerations[0]"]) <= 2.5
        # The score is the target's distance, mean over the two seeds, from the runs' own summaries.
        distances = []
        for seed in (1, 2):
            summary = jamlab_files.read_summary(os.path.join(out, t["directory"], "runs", f"seed={seed}"))
            assert summary["configuration"]["circuit"]["robots"] == 5
            assert summary["configuration"]["robot"]["accelerations"] == [float(t["robot.accelerations[0]"])]
            distances.append(abs(summary["results"]["mean_velocity"] - 6.0) / 0.5)
        assert float(t["score"]) == pytest.approx(sum(distances) / 2, rel=1e-12)
    best = min(trials, key=lambda t: float(t["score"]))
    with open(os.path.join(out, "best.toml"), "rb") as f:
        values = tomllib.load(f)
    assert values["robot"]["accelerations"] == [float(best["robot.accelerations[0]"])]
    assert values["robot"]["response_time"] == float(best["robot.response_time"])
    assert values["circuit"]["robots"] == 5
    # best.toml runs as it is, and gives the best trial's seed-1 run (the base experiment's seed is 1).
    rerun = subprocess.run([jamlab, "run", os.path.join(out, "best.toml"), "--out", str(tmp_path / "best")],
                           capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr
    with open(tmp_path / "best" / "trajectories.csv") as a, \
            open(os.path.join(out, best["directory"], "runs", "seed=1", "trajectories.csv")) as b:
        assert a.read() == b.read()
    assert os.path.isfile(os.path.join(out, "fit.md"))
    assert os.path.isfile(os.path.join(out, "plots", "history.png"))
    # Each batch (2 trials of 2 seeds) ran as one `jamlab sweep` of its candidates' sweep files.
    with open(os.path.join(out, "trials", "0002", "batch.log")) as f:
        assert "sweep base and 1 more: 4/4 runs done" in f.read()

    # Run again: nothing to do, the same trials.
    again = fit(jamlab, study, out, "-j", "2")
    assert again.returncode == 0, again.stderr
    assert read_trials(out) == trials
    # A larger budget continues the same study.
    more = fit(jamlab, study, out, "-j", "2", "--trials", "6")
    assert more.returncode == 0, more.stderr
    assert read_trials(out)[:4] == trials and len(read_trials(out)) == 6


def test_a_changed_study_file_refuses_to_resume_naming_the_change(jamlab, tmp_path):
    study = write_study(tmp_path, STUDY.replace("trials = 4", "trials = 2"))
    out = str(tmp_path / "fit")
    assert fit(jamlab, study, out).returncode == 0
    write_study(tmp_path, STUDY.replace("trials = 4", "trials = 2").replace("high = 2.0", "high = 2.2"))
    refused = fit(jamlab, study, out)
    assert refused.returncode == 2
    assert "parameter[1].high: 2.0 -> 2.2" in refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("old, new, message", [
    ("key = \"robot.response_time\"", "key = \"robot.response_time\"\nbounds = 3", "parameter[1].bounds: unknown key"),
    ("low = 0.8\nhigh = 2.0", "low = 2.0\nhigh = 0.8", "parameter[1].high: must exceed low (2.0), got 0.8"),
    ("field = \"mean_velocity\"", "field = \"mean_velocitty\"", "'mean_velocitty' is no result field"),
    ("low = 0.8\nhigh = 2.0", "type = \"categorical\"\nchoices = [1.0]", "choices: needs at least two values"),
    ("seeds = [1, 2]", "seeds = [1, 1]", "seeds: lists a seed twice"),
    ("key = \"robot.response_time\"", "key = \"robot.reaction_time\"", "robot.reaction_time"),  # jamlab's own message
    ("low = 0.8", "low = -2.0", "robot.response_time"),  # a corner jamlab refuses (a negative t_r)
    ("[objective]", "[objective]\n[[objective.trajectory]]\nreference = \"none.csv\"", "no such file"),
])
def test_bad_input_is_one_line_exit_2_and_nothing_written(jamlab, tmp_path, old, new, message):
    assert old in STUDY
    study = write_study(tmp_path, STUDY.replace(old, new, 1))
    out = tmp_path / "fit"
    result = fit(jamlab, study, str(out))
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("jamlab: error: ") and message in lines[0], result.stderr
    assert not out.exists()


def test_a_failing_run_fails_its_trial_with_the_reason(jamlab, tmp_path):
    # A run longer than max_time fails; those trials are recorded failed, never as the best.
    study = write_study(tmp_path, STUDY.replace("key = \"robot.response_time\"\nlow = 0.8\nhigh = 2.0",
                                                "key = \"max_time\"\nlow = 5.0\nhigh = 60.0").replace("trials = 4", "trials = 6"))
    out = str(tmp_path / "fit")
    result = fit(jamlab, study, out, "-j", "2")
    trials = read_trials(out)
    failed = [t for t in trials if t["status"] == "failed"]
    completed = [t for t in trials if t["status"] == "completed"]
    assert failed and completed, trials
    for t in failed:
        assert float(t["max_time"]) < 30.0 and "max_time" in t["reason"] and t["score"] == ""
    for t in completed:
        assert float(t["max_time"]) >= 30.0
    assert result.returncode == 0, result.stderr
    with open(os.path.join(out, "best.toml"), "rb") as f:
        assert tomllib.load(f)["max_time"] >= 30.0
    # Their runs failed, so Optuna was told they were pruned, as for values jamlab refuses (below): TPE models a pruned trial as worse than every
    # completed one (a failed one it would leave out, and keep proposing its values).
    states = told_states(out)
    assert {states[int(t["trial"])] for t in failed} == {"PRUNED"}, states
    assert {states[int(t["trial"])] for t in completed} == {"COMPLETE"}, states


def told_states(out):
    """trial number -> the state the fit told Optuna, read from the fit's study database."""
    import optuna

    storage = f"sqlite:///{os.path.join(out, 'study.sqlite3')}"
    (summary,) = optuna.get_all_study_summaries(storage)
    return {t.number: t.state.name for t in optuna.load_study(study_name=summary.study_name, storage=storage).trials}


def test_a_candidate_jamlab_refuses_fails_its_own_trial_not_its_batch(jamlab, tmp_path):
    # ring.toml's steps are 1 s: under acc1 a sensing delay of 0.5 s or 1.5 s is refused by jamlab (a whole
    # number of steps), 0, 1 and 2 s are not; the grid asks all five in one batch.
    study = write_study(tmp_path, """
        trials = 5
        batch = 5
        sampler = { name = "grid", points = 5 }
        [[parameter]]
        key = "robot.sensing_delay"
        low = 0.0
        high = 2.0
        [[parameter]]
        key = "control"
        fixed = "acc1"
        [objective]
        [[objective.target]]
        field = "mean_velocity"
        value = 6.0
        tolerance = 0.5
        """)
    out = str(tmp_path / "fit")
    result = fit(jamlab, study, out, "-j", "2")
    assert result.returncode == 0, result.stderr
    trials = {float(t["robot.sensing_delay"]): t for t in read_trials(out)}
    assert sorted(trials) == [0.0, 0.5, 1.0, 1.5, 2.0]
    for delay, t in trials.items():
        if delay in (0.5, 1.5):
            assert t["status"] == "failed" and "robot.sensing_delay: must be a whole number of steps" in t["reason"], t
            assert told_states(out)[int(t["trial"])] == "PRUNED", t
        else:
            assert t["status"] == "completed" and t["score"] != "", t


def _wait_for(path, timeout=300):
    deadline = time.monotonic() + timeout
    while not os.path.exists(path):
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.05)


@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGKILL])
def test_a_stopped_fit_resumes_to_what_an_uninterrupted_one_gives(jamlab, tmp_path, stop):
    study = write_study(tmp_path, STUDY.replace("trials = 4", "trials = 6"))
    whole = str(tmp_path / "whole")
    assert fit(jamlab, study, whole, "-j", "2").returncode == 0
    out = str(tmp_path / "stopped")
    process = subprocess.Popen([jamlab, "fit", study, "--out", out, "-j", "2"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    # Stop it while the second batch's runs are under way.
    _wait_for(os.path.join(out, "trials", "0002", "base", "logs"))
    process.send_signal(stop)
    _, stderr = process.communicate()
    assert process.returncode == (130 if stop == signal.SIGINT else -9), stderr
    if stop == signal.SIGINT:
        assert "resumes where it stopped" in stderr
    resumed = fit(jamlab, study, out, "-j", "2")
    assert resumed.returncode == 0, resumed.stderr
    strip = lambda rows: [{k: v for k, v in r.items()} for r in rows]
    assert strip(read_trials(out)) == strip(read_trials(whole))


def test_robust_mode_scores_the_worst_of_the_candidate_and_its_copies(jamlab, tmp_path):
    # A Python objective (the run's mean velocity, read from the trajectory it is given) beside a target.
    (tmp_path / "score.py").write_text(
        "import csv\n"
        "def speed(summary, trajectory):\n"
        "    with open(trajectory) as f:\n"
        "        speeds = [float(r['speed']) for r in csv.DictReader(f)]\n"
        "    assert summary['results']['status'] == 'completed'\n"
        "    return sum(speeds) / len(speeds)\n")
    study = write_study(tmp_path, """
        seeds = [1]
        trials = 2
        batch = 2
        [sampler]
        name = "random"
        [[parameter]]
        key = "robot.accelerations[0]"
        low = 0.5
        high = 2.5
        [objective]
        robust = { perturbation = 0.1 }
        [[objective.target]]
        field = "mean_velocity"
        value = 6.0
        tolerance = 0.5
        [[objective.python]]
        function = "score.py:speed"
        weight = 0.5
        """)
    out = str(tmp_path / "fit")
    result = fit(jamlab, study, out, "-j", "2")
    assert result.returncode == 0, result.stderr
    for t in read_trials(out):
        value = float(t["robot.accelerations[0]"])
        scores = {}
        for variant, factor in (("base", 1.0), ("robot.accelerations-0--minus", 0.9), ("robot.accelerations-0--plus", 1.1)):
            run = os.path.join(out, "trials", f"{int(t['trial']):04d}", variant, "runs", "seed=1")
            summary = jamlab_files.read_summary(run)
            assert summary["configuration"]["robot"]["accelerations"][0] == pytest.approx(min(max(value * factor, 0.5), 2.5))
            _, rows = jamlab_files.read_trajectory(os.path.join(run, "trajectories.csv"))
            speeds = [float(r["speed"]) for r in rows]
            scores[variant] = abs(summary["results"]["mean_velocity"] - 6.0) / 0.5 + 0.5 * sum(speeds) / len(speeds)
        assert float(t["score"]) == pytest.approx(scores["base"], rel=1e-12)
        assert float(t["python:speed"]) == pytest.approx(2 * (scores["base"] - float(t["target:mean_velocity"])))
        assert float(t["robust_score"]) == pytest.approx(max(scores.values()), rel=1e-12)
    with open(os.path.join(out, "fit.md")) as f:
        assert "Perturbed copies" in f.read()


def test_help_needs_no_python_and_a_missing_optuna_names_the_debian_package(jamlab, tmp_path):
    shown = subprocess.run([jamlab, "fit", "--help"], capture_output=True, text=True)
    assert shown.returncode == 0 and "--trials" in shown.stdout and "--slurm" in shown.stdout
    # The driver as `jamlab fit` runs it, in a Python where `import optuna` fails.
    driver = os.path.join(os.path.dirname(os.path.realpath(jamlab)), "..", "share", "jamlab", "python", "fit_driver.py")
    study = write_study(tmp_path, STUDY)
    out = tmp_path / "fit"
    code = ("import runpy, sys; sys.modules['optuna'] = None; "
            f"sys.argv = [{driver!r}, '--jamlab', {jamlab!r}, {study!r}, '--out', {str(out)!r}]; "
            f"sys.path.insert(0, {os.path.dirname(driver)!r}); runpy.run_path({driver!r}, run_name='__main__')")
    missing = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True)
    assert missing.returncode == 2, missing.stderr
    assert missing.stderr.strip().splitlines() == [
        "jamlab: error: jamlab fit needs Optuna: install Debian's python3-optuna (and python3-cmaes for the cmaes sampler)"]
    assert not out.exists()


def test_sweep_check_checks_every_run_and_writes_nothing(jamlab, tmp_path):
    from conftest import RING
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(f'experiment = "{RING}"\n[[vary]]\nkey = "robot.response_time"\nvalues = [1.0, 1.5, 2.0]\n')
    out = tmp_path / "out"
    checked = subprocess.run([jamlab, "sweep", str(sweep), "--check", "--out", str(out)], capture_output=True, text=True)
    assert checked.returncode == 0, checked.stderr
    assert "3 runs, every configuration valid" in checked.stdout and not out.exists()
    sweep.write_text(f'experiment = "{RING}"\n[[vary]]\nkey = "robot.response_time"\nvalues = [1.0, -1.0]\n')
    refused = subprocess.run([jamlab, "sweep", str(sweep), "--check", "--out", str(out)], capture_output=True, text=True)
    assert refused.returncode == 2 and "response_time=-1.0" in refused.stderr and not out.exists()


AXES_STUDY = """
seeds = [1, 2]
trials = 2
batch = 2

[sampler]
name = "random"
seed = 3

[[parameter]]
key = "robot.accelerations[0]"
low = 0.5
high = 2.5

[[vary]]
key = "circuit.robots"
values = [4, 6]

[objective]
[[objective.target]]
field = "mean_velocity"
value = 6.0
tolerance = 0.5

[[objective.sweep]]
function = "spread.py:spread"
weight = 2.0
"""

SPREAD = '''
import csv, os

def spread(directory, seeds):
    """Per seed: how far apart the mean velocities of 4 and 6 cars lie, from the candidate's results.csv."""
    with open(os.path.join(directory, "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return {s: abs(float(next(r["mean_velocity"] for r in rows if r["seed"] == str(s) and r["circuit.robots"] == "6"))
                   - float(next(r["mean_velocity"] for r in rows if r["seed"] == str(s) and r["circuit.robots"] == "4")))
            for s in seeds}
'''


def test_a_study_with_axes_scores_each_seed_over_its_runs_and_its_whole_sweep(jamlab, tmp_path):
    (tmp_path / "spread.py").write_text(SPREAD)
    study = write_study(tmp_path, AXES_STUDY)
    out = str(tmp_path / "fit")
    result = fit(jamlab, study, out, "-j", "2")
    assert result.returncode == 0, result.stderr
    trials = read_trials(out)
    assert len(trials) == 2 and all(t["status"] == "completed" for t in trials)
    for t in trials:
        scores = []
        for seed in (1, 2):
            velocity = {}
            for robots in (4, 6):
                run = os.path.join(out, t["directory"], "runs", f"robots={robots}_seed={seed}")
                summary = jamlab_files.read_summary(run)
                assert summary["configuration"]["circuit"]["robots"] == robots
                velocity[robots] = summary["results"]["mean_velocity"]
            # the target's distance, mean over the seed's two runs, plus 2 x the sweep objective's spread
            target = (abs(velocity[4] - 6.0) / 0.5 + abs(velocity[6] - 6.0) / 0.5) / 2
            scores.append(target + 2.0 * abs(velocity[6] - velocity[4]))
        assert float(t["score"]) == pytest.approx(sum(scores) / 2, rel=1e-12)
        assert float(t["sweep:spread"]) > 0
