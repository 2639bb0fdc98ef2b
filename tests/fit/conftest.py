"""Helpers of the `jamlab fit` tests: the binary under test (JAMLAB_BINARY, set by CTest),
study files written into each test's own directory, and python/ on the path for the fit package
and jamlab_files (jamlab's one Python reader of its files, through which the tests read them)."""

import os
import subprocess
import sys
import textwrap

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
RING = os.path.join(HERE, "ring.toml")
sys.path.insert(0, os.path.join(HERE, "..", "..", "python"))


@pytest.fixture
def jamlab():
    binary = os.environ.get("JAMLAB_BINARY")
    if not binary:
        pytest.fail("JAMLAB_BINARY is not set (CTest sets it to the jamlab under test)")
    return binary


def write_study(directory, body, experiment=RING):
    path = os.path.join(directory, "study.toml")
    with open(path, "w") as f:
        f.write(f"experiment = {experiment!r}\n".replace("'", '"') + textwrap.dedent(body))
    return path


def fit(jamlab, study, out, *options, **kwargs):
    return subprocess.run([jamlab, "fit", study, "--out", out, *options], capture_output=True, text=True, **kwargs)
