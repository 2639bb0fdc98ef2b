"""`jamlab fit --slurm` on the single-node test cluster (tests/slurm/cluster, CTest fixture
slurm_cluster): each batch's candidates, robust copies included, one job array, and the same
trials as a local fit of the same study (the same sampler seed), also when the fit was stopped
and resumed while its array ran."""

import json
import os
import signal
import subprocess

from conftest import fit, write_study
from test_cli import STUDY, _wait_for, read_trials

# Two batches of two trials, each trial a candidate and its four perturbed copies over two seeds:
# 20 runs a batch.
ROBUST_STUDY = STUDY.replace("[objective]\n", "[objective]\nrobust = { perturbation = 0.1 }\n")


def job_record(candidate_directory):
    with open(os.path.join(candidate_directory, "slurm", "job.json")) as f:
        return json.load(f)


def test_a_fit_on_slurm_runs_each_batch_as_one_array_and_equals_the_local_fit(jamlab, tmp_path):
    assert os.environ.get("SLURM_CONF"), "SLURM_CONF names the test cluster's slurm.conf (set by CTest)"
    assert ROBUST_STUDY != STUDY
    study = write_study(tmp_path, ROBUST_STUDY)
    local = str(tmp_path / "local")
    result = fit(jamlab, study, local, "-j", "2")
    assert result.returncode == 0, result.stderr
    cluster = str(tmp_path / "slurm")
    # Three runs a task: a task's slice spans two candidates.
    result = fit(jamlab, study, cluster, "--slurm", "--poll", "1", "--runs-per-task", "3")
    assert result.returncode == 0, result.stderr
    trials = read_trials(cluster)
    assert [t["status"] for t in trials] == ["completed"] * 4
    assert all(t["robust_score"] for t in trials)
    assert trials == read_trials(local)

    jobs = []
    for first in ("0000", "0002"):  # each batch's first trial
        batch = [os.path.join(cluster, "trials", f"{int(first) + n:04d}") for n in range(2)]
        candidates = [os.path.join(trial, c) for trial in batch for c in sorted(os.listdir(trial))
                      if os.path.isdir(os.path.join(trial, c))]
        assert len(candidates) == 10
        records = [job_record(c) for c in candidates]
        # One array: every candidate's record names it, each candidate's two runs after the previous ones'.
        assert {r["job_id"] for r in records} == {records[0]["job_id"]}
        assert sorted(r["first_run"] for r in records) == list(range(0, 20, 2))
        script = os.path.join(candidates[0], "slurm", "sweep.sbatch")
        with open(script) as f:
            assert "#SBATCH --array=0-6\n" in f.read()
        jobs.append(records[0]["job_id"])
    assert jobs[0] != jobs[1]


def test_a_slurm_fit_resumed_while_its_array_runs_follows_it_and_ends_as_the_local_fit(jamlab, tmp_path):
    study = write_study(tmp_path, ROBUST_STUDY.replace("trials = 4", "trials = 2"))
    local = str(tmp_path / "local")
    assert fit(jamlab, study, local, "-j", "2").returncode == 0
    cluster = str(tmp_path / "slurm")
    process = subprocess.Popen([jamlab, "fit", study, "--out", cluster, "--slurm", "--poll", "1"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Stopped once the batch's array is submitted: the array goes on running.
    _wait_for(os.path.join(cluster, "trials", "0000", "base", "slurm", "job.json"))
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate()
    assert process.returncode == 130, stderr
    resumed = fit(jamlab, study, cluster, "--slurm", "--poll", "1")
    assert resumed.returncode == 0, resumed.stderr
    assert read_trials(cluster) == read_trials(local)
    # The resumed fit followed the interrupted array before it submitted what was missing.
    with open(os.path.join(cluster, "trials", "0000", "collect.log")) as f:
        assert "sweep base and 9 more: " in f.read()
