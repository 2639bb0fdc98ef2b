"""Helpers of the jamlab Python module's tests: the jamlab program to compare against
(JAMLAB_BINARY, set by CTest, as the module is found through PYTHONPATH) and the checkout."""

import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
RING = os.path.join(HERE, "ring.toml")


def cli(*arguments, check=True):
    """The jamlab program under test, run with `arguments`."""
    if not os.environ.get("JAMLAB_BINARY"):
        pytest.fail("JAMLAB_BINARY is not set (CTest sets it to the jamlab under test)")
    return subprocess.run([os.environ["JAMLAB_BINARY"], *arguments], capture_output=True, text=True, check=check)


def summary_without_run_facts(summary):
    """summary.json but for what differs between two runs of the same experiment by nature:
    the wall time, and the build (the module's build-id is not the program's)."""
    summary = dict(summary)
    summary.pop("jamlab_build")
    results = dict(summary["results"])
    results.pop("wall_time")
    summary["results"] = results
    return summary
