"""jamlab from Python (docs/python.md): the same loader, run loop and jam metrics as the
jamlab program, in this process.

    import jamlab
    experiment = jamlab.load("experiments/sugiyama-ring.toml", set={"duration": 120})
    result = jamlab.run(experiment)
    result.summary["results"]["mean_velocity"]
    result.trajectory                  # a pandas DataFrame (a dict of numpy arrays without pandas)
    result.jam_metrics(slow_speed=1.0)
    jamlab.sweep("experiments/fundamental-diagram.toml", jobs=2).results   # `jamlab sweep`; results.csv
"""

import json as _json
import math as _math
import os as _os
import tempfile as _tempfile

from . import _jamlab
from ._jamlab import InputError, SimulationError
from .results import Result, RunFailed, read_trajectory
from .session import Session
from .gap_guard import GapGuard
from .ring_env import RingEnv
from .sweep import SweepFailed, SweepResult, read_results, sweep

__all__ = ["Experiment", "GapGuard", "InputError", "Result", "RunFailed", "SimulationError", "SweepFailed", "SweepResult",
           "analyze", "load", "read_results", "read_trajectory", "RingEnv", "run", "Session", "sweep", "version"]

__version__ = _jamlab.version()


def version():
    """jamlab's version, its build (the extension's GNU build-id) and SUMO's version."""
    return {"jamlab": _jamlab.version(), "build": _jamlab.build(), "sumo": _jamlab.sumo_version()}


def _toml(value):
    """A Python value as the TOML text of a --set override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not _math.isfinite(value):
            raise InputError(f"{value!r}: not a finite number")
        return repr(value)
    if isinstance(value, (str, _os.PathLike)):
        return _json.dumps(_os.fspath(value))  # a TOML basic string: JSON's escapes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise InputError(f"{value!r}: a --set value is a bool, number, string or list of them, not {type(value).__name__}")


def _overrides(set):
    """A `set` dict as --set's key=value overrides."""
    return [] if set is None else [f"{key}={_toml(value)}" for key, value in dict(set).items()]


class Experiment:
    """An experiment as jamlab.load made it: the loader's checked, resolved parameters."""

    def __init__(self, handle):
        self._handle = handle

    @property
    def name(self):
        return self._handle.name

    @property
    def source(self):
        return self._handle.source

    @property
    def configuration(self):
        """Every parameter as resolved, keyed as in the experiment file (summary.json's `configuration`)."""
        return _json.loads(self._handle.configuration_json())

    def __repr__(self):
        return f"<jamlab.Experiment {self.name} from {self.source}>"


def _destination(experiment, out):
    """The experiment (loaded if a path), the run directory and the temporary directory that
    holds it when `out` is None (removed with the Result), for a run or a session."""
    if not isinstance(experiment, Experiment):
        experiment = load(experiment)
    if out is not None:
        return experiment, _os.fspath(out), None
    scratch = _tempfile.TemporaryDirectory(prefix="jamlab-run-")
    return experiment, _os.path.join(scratch.name, experiment.name), scratch


def load(path, set=None):
    """Loads an experiment file, as `jamlab run PATH --set key=value ...` does.

    `set` maps keys to values ({"circuit.robots": 12, "control": "acc2"}); a value is a bool,
    number, string or list. Bad input raises jamlab.InputError (a ValueError) with the
    file, the key and the problem in its message."""
    return Experiment(_jamlab.load(_os.fspath(path), _overrides(set)))


def run(experiment, out=None):
    """Runs an experiment (from jamlab.load, or a path to load) to its end, as `jamlab run`.

    Writes its run directory at `out` (replaced if it exists), or in a temporary directory
    removed with the Result when `out` is None. Returns a Result; a run that failed
    (collisions it does not allow, SUMO failing mid-run, max_time) raises jamlab.RunFailed,
    which holds the Result (its directory kept). Ctrl-C stops it between two steps with
    nothing written, raising KeyboardInterrupt."""
    experiment, out, scratch = _destination(experiment, out)
    outcome = _jamlab.run(experiment._handle, out)
    result = Result(outcome, scratch)
    if outcome["status"] == "failed":
        raise RunFailed(result)
    return result


def analyze(frame_or_path, perimeter=None, slow_speed=None, cluster_gap=None, min_duration=None, min_size=None,
            braking=None, window=(None, None)):
    """The jam metrics of a trajectory, as `jamlab analyze --json` prints them (a dict).

    `frame_or_path`: a trajectories.csv (its run's [jam] table and loop, from the summary.json
    beside it, apply unless given here), a Result, or a DataFrame / dict of arrays with at
    least the columns time, robot, s and speed. `window`: (from, until) in s, either None."""
    if isinstance(frame_or_path, Result):
        frame_or_path = frame_or_path.trajectory_path
    start, until = window
    options = dict(perimeter=perimeter, slow_speed=slow_speed, cluster_gap=cluster_gap, min_duration=min_duration,
                   min_size=min_size, braking=braking, from_time=start, until=until)
    if isinstance(frame_or_path, (str, _os.PathLike)):
        return _json.loads(_jamlab.analyze_json(_os.fspath(frame_or_path), **options))
    # Columns in memory: written as a CSV and read by the one trajectory reader.
    with _tempfile.TemporaryDirectory(prefix="jamlab-analyze-") as scratch:
        path = _os.path.join(scratch, "trajectories.csv")
        _write_columns(frame_or_path, path)
        return _json.loads(_jamlab.analyze_json(path, **options))


def _write_columns(columns, path):
    if hasattr(columns, "to_csv"):
        columns.to_csv(path, index=False)
        return
    import csv
    names = list(columns)
    with open(path, "w", newline="") as out:
        writer = csv.writer(out)
        writer.writerow(names)
        writer.writerows(zip(*(columns[name] for name in names)))
