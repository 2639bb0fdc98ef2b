"""jamlab.sweep against `jamlab sweep` on the same sweep file: the same results.csv and run
directories; the same reuse of finished runs; errors as exceptions naming the key."""

import os
import signal
import subprocess
import sys
import time

import numpy
import pytest

import jamlab
from jamlab.jamlab_files import read_results as read_results_text
from conftest import HERE, RING, SOURCE, cli

SWEEP = os.path.join(HERE, "sweep.toml")
RUNS = ["duration=20.0_av.control=acc1", "duration=20.0_av.control=acc2",
        "duration=30.0_av.control=acc1", "duration=30.0_av.control=acc2"]


def results_less_wall_time(directory):
    """results.csv's header and rows, each cell's text as written, but for the wall time."""
    header, rows = read_results_text(os.path.join(directory, "results.csv"))
    assert "wall_time" in header
    return ([name for name in header if name != "wall_time"],
            [{name: cell for name, cell in row.items() if name != "wall_time"} for row in rows])


def read(path):
    with open(path, "rb") as file:
        return file.read()


def run_files(directory):
    """Each run's summary.json as the file it is (inode, modification time): a run redone is a new file."""
    files = {}
    for name in sorted(os.listdir(os.path.join(directory, "runs"))):
        status = os.stat(os.path.join(directory, "runs", name, "summary.json"))
        files[name] = (status.st_ino, status.st_mtime_ns)
    return files


def test_sweep_writes_what_the_program_writes(tmp_path):
    cli("sweep", SWEEP, "--out", str(tmp_path / "program"), "-j", "2")
    result = jamlab.sweep(SWEEP, out=tmp_path / "module", jobs=2)
    assert result.directory == str(tmp_path / "module")
    assert results_less_wall_time(result.directory) == results_less_wall_time(tmp_path / "program")
    header, rows = results_less_wall_time(result.directory)
    assert header[:3] == ["duration", "fleet.av.control", "status"] and header[-2:] == ["error", "run"]
    assert [row["run"] for row in rows] == [f"runs/{name}" for name in RUNS]
    assert {row["status"] for row in rows} == {"completed"}
    for name in RUNS:
        trajectory = os.path.join("runs", name, "trajectories.csv")
        assert read(tmp_path / "module" / trajectory) == read(tmp_path / "program" / trajectory)


def test_python_laws_run_in_the_forked_workers(tmp_path):
    # A python: law runs in the interpreter the worker was forked from (its GIL held by the
    # forking thread); the interpreter's Ctrl-C handler is back once the sweep has ended.
    law = os.path.join(SOURCE, "examples", "laws", "follower_stopper.py")
    sweep = tmp_path / "python-law.toml"
    sweep.write_text(f'experiment = "{RING}"\n[set]\nfleet.av.control = "python:{law}:FollowerStopper"\n'
                     '[[vary]]\nkey = "duration"\nvalues = [20.0, 30.0]\n')
    cli("sweep", str(sweep), "--out", str(tmp_path / "program"), "-j", "2")
    result = jamlab.sweep(sweep, out=tmp_path / "module", jobs=2)
    assert list(result.results["status"]) == ["completed", "completed"]
    assert results_less_wall_time(result.directory) == results_less_wall_time(tmp_path / "program")
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# Runs of about 3 million steps, minutes each: only a signal ends them within the test.
LONG_SWEEP = ('experiment = "{}"\n[set]\nstep_length = 0.1\ncircuit.laps = 5000\noutput.trajectory = false\n'
              '[[vary]]\nkey = "seed"\nfrom = 1\nto = 3\n').format(os.path.join(SOURCE, "experiments", "sugiyama-ring.toml"))
MODULE_SWEEP = """
import sys, jamlab
try:
    jamlab.sweep(sys.argv[1], out=sys.argv[2], jobs=2)
except KeyboardInterrupt:
    print("KeyboardInterrupt")
"""


@pytest.mark.parametrize("by, stop", [("module", signal.SIGINT), ("program", signal.SIGTERM)])
def test_a_signal_to_the_sweep_alone_stops_it(tmp_path, by, stop):
    # As a notebook's interrupt does: the signal goes to the sweeping process, not its
    # workers, which it stops then (their partial directories removed), keeping what finished.
    sweep, out = tmp_path / "long.toml", tmp_path / "long"
    sweep.write_text(LONG_SWEEP)
    command = ([sys.executable, "-c", MODULE_SWEEP, str(sweep), str(out)] if by == "module"
               else [os.environ["JAMLAB_BINARY"], "sweep", str(sweep), "--out", str(out), "-j", "2"])
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not all((out / "runs" / f"seed={seed}.partial").is_dir() for seed in (1, 2)):
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    process.send_signal(stop)
    try:
        stdout, stderr = process.communicate(timeout=120)  # a safety net: the runs would take far longer
    finally:
        process.kill()  # the sweep and, by their parent-death signal, its workers
    assert "interrupted; run it again to finish the remaining runs" in stderr
    if by == "module":
        assert process.returncode == 0 and stdout == "KeyboardInterrupt\n"
    else:
        assert process.returncode == 130
    assert os.listdir(out / "runs") == [] and not (out / "results.csv").exists()


def test_a_second_sweep_reuses_the_finished_runs(tmp_path, capfd):
    out = tmp_path / "sweep"
    first = jamlab.sweep(SWEEP, out=out, jobs=2)
    made = run_files(out)
    assert list(made) == RUNS
    capfd.readouterr()
    second = jamlab.sweep(SWEEP, out=out, jobs=2)
    assert run_files(out) == made  # not one run redone
    assert "4/4 runs done, 0 running, 0 pending, 0 failed, 4 skipped as finished" in capfd.readouterr().err
    assert second.results.equals(first.results)
    # A change that may make other numbers redoes the runs, as `jamlab sweep` would.
    jamlab.sweep(SWEEP, out=out, jobs=2, set={"circuit.laps": 999})
    assert "redoing 4 finished runs: 4 configuration changed: circuit.laps" in capfd.readouterr().err
    assert all(run_files(out)[name] != made[name] for name in RUNS)


def test_runs_of_the_program_are_redone_by_the_module(tmp_path, capfd):
    # The module is another build than the program (summary.json's jamlab_build), and a run is
    # reused only by the build that made it: the same rule as for a rebuilt jamlab.
    cli("sweep", SWEEP, "--out", str(tmp_path / "sweep"), "-j", "2")
    capfd.readouterr()
    jamlab.sweep(SWEEP, out=tmp_path / "sweep", jobs=2)
    assert "redoing 4 finished runs: 4 jamlab rebuilt" in capfd.readouterr().err


def test_results_as_a_table(tmp_path, monkeypatch):
    result = jamlab.sweep(SWEEP, out=tmp_path / "sweep", jobs=2)
    frame = result.results
    assert list(frame["duration"]) == [20.0, 20.0, 30.0, 30.0] and frame["duration"].dtype == numpy.float64
    assert list(frame["steps"]) == [40, 40, 60, 60] and frame["steps"].dtype == numpy.int64
    assert list(frame["fleet.av.control"]) == ["acc1", "acc2", "acc1", "acc2"]
    assert frame["mean_velocity"].dtype == numpy.float64 and (frame["mean_velocity"] > 0).all()
    assert os.path.isfile(os.path.join(result.run_directory(0), "summary.json"))
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    arrays = jamlab.read_results(result.results_path)
    assert isinstance(arrays, dict) and list(arrays) == list(frame.columns)
    assert arrays["steps"].dtype == numpy.int64 and arrays["status"][0] == "completed"
    assert numpy.array_equal(arrays["mean_velocity"], frame["mean_velocity"].to_numpy())


def test_a_sweep_given_as_a_dict(tmp_path):
    tables = {"name": "seeds", "experiment": RING, "set": {"duration": 20.0},
              "vary": [{"key": "seed", "from": 1, "to": 2}]}
    result = jamlab.sweep(tables, out=tmp_path / "seeds", set={"circuit.laps": 500})
    assert list(result.results["run"]) == ["runs/seed=1", "runs/seed=2"]
    run = result.run(1)
    assert run.status == "completed" and run.directory == result.run_directory("runs/seed=2")
    assert len(run.trajectory) == 8 * (int(20.0 / 0.5) + 1)
    summary = run.summary
    assert summary["configuration"]["duration"] == 20.0 and summary["configuration"]["seed"] == 2
    assert summary["configuration"]["circuit"]["laps"] == 500


@pytest.mark.parametrize("sweep, options, named", [
    (SWEEP, {"set": {"robot.braking_rate": -1.0}}, "robot.braking_rate"),
    (SWEEP, {"set": {"duration": 3.0}}, "set duration: varied by vary[0]"),
    (SWEEP, {"jobs": 0}, "jobs"),
    ({"experiment": RING, "vary": [{"key": "seed"}]}, {}, "vary[0]: needs values"),
    ({"experiment": RING, "colour": "red"}, {}, "colour: unknown key"),
    (os.path.join(HERE, "no-such-sweep.toml"), {}, "no such sweep file"),
])
def test_bad_input_is_an_exception_naming_the_key(tmp_path, sweep, options, named):
    with pytest.raises(jamlab.InputError, match=named.replace("[", r"\[").replace("]", r"\]")):
        jamlab.sweep(sweep, out=tmp_path / "sweep", **options)
    assert not (tmp_path / "sweep").exists()  # nothing ran, nothing written


def test_failed_runs_raise_with_the_results(tmp_path):
    # A run still going at max_time fails (docs/experiments.md).
    with pytest.raises(jamlab.SweepFailed, match="4 of 4 runs failed") as failed:
        jamlab.sweep(SWEEP, out=tmp_path / "sweep", jobs=2, set={"max_time": 10.0})
    assert list(failed.value.result.results["status"]) == ["failed"] * 4
