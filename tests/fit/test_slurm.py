"""`jamlab fit --slurm` on the single-node test cluster (tests/slurm/cluster, CTest fixture
slurm_cluster): each candidate a job array, and the same trials as a local fit of the same study."""

import csv
import os

from conftest import fit, write_study
from test_cli import STUDY


def read_trials(out):
    with open(os.path.join(out, "trials.csv"), newline="") as f:
        return list(csv.DictReader(f))


def test_a_fit_on_slurm_equals_the_local_one(jamlab, tmp_path):
    assert os.environ.get("SLURM_CONF"), "SLURM_CONF names the test cluster's slurm.conf (set by CTest)"
    study = write_study(tmp_path, STUDY.replace("trials = 4", "trials = 2"))
    local = str(tmp_path / "local")
    assert fit(jamlab, study, local, "-j", "2").returncode == 0
    cluster = str(tmp_path / "slurm")
    result = fit(jamlab, study, cluster, "--slurm", "--poll", "1")
    assert result.returncode == 0, result.stderr
    assert os.path.isfile(os.path.join(cluster, "trials", "0000", "base", "slurm", "sweep.sbatch"))
    assert read_trials(cluster) == read_trials(local)
