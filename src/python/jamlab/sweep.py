"""Sweeps from Python (docs/python.md): `jamlab sweep` in this process, and its results.csv as
a table."""

import os

import numpy

from . import _jamlab
from .jamlab_files import read_results as _read_results_text
from .results import Result, read_summary

# results.csv's columns that hold text whatever their cells look like (docs/file-formats.md).
_TEXT_COLUMNS = {"status", "error", "run"}


def _column(name, cells):
    """One results.csv column as a numpy array: text columns as str; a column of true/false as
    bool; of whole numbers with none empty as int64; of numbers as float64 with NaN for the
    empty cells (a result without a value, a run without a summary); anything else as str."""
    if name in _TEXT_COLUMNS:
        return numpy.array(cells, dtype=str)
    given = [c for c in cells if c != ""]
    if given and len(given) == len(cells) and all(c in ("true", "false") for c in given):
        return numpy.array([c == "true" for c in cells], dtype=bool)
    try:
        if given and len(given) == len(cells):
            return numpy.array([int(c) for c in cells], dtype=numpy.int64)
    except ValueError:
        pass
    try:
        return numpy.array([float(c) if c else numpy.nan for c in cells], dtype=numpy.float64)
    except ValueError:
        return numpy.array(cells, dtype=str)


def read_results(path):
    """A sweep's results.csv, read by the project's one reader of it (python/jamlab_files.py),
    as a pandas DataFrame when pandas is installed, else a dict of numpy arrays, one per column
    in the file's order (types as _column gives them)."""
    header, rows = _read_results_text(path)
    columns = {name: _column(name, [row[name] for row in rows]) for name in header}
    try:
        import pandas
    except ImportError:
        return columns
    return pandas.DataFrame(columns, columns=header)


class SweepResult:
    """A sweep's directory (runs/, logs/, results.csv) and its results table."""

    def __init__(self, directory):
        self.directory = directory
        self.results_path = os.path.join(directory, "results.csv")
        self.results = read_results(self.results_path)

    def run_directory(self, run):
        """The run directory of a row's `run` cell ("runs/seed=1"), or of a row index."""
        if not isinstance(run, str):
            run = self.results["run"][run]
        return os.path.join(self.directory, run)

    def run(self, run):
        """The Result of a run (a row index or its `run` cell), as jamlab.run returns it: its
        summary, trajectory and jam metrics."""
        directory = self.run_directory(run)
        results = read_summary(directory)["results"]
        return Result({"status": results["status"], "error": results.get("error", ""), "directory": directory,
                       "warnings": results.get("warnings", [])})

    def __repr__(self):
        return f"<jamlab.SweepResult {len(self.results['run'])} runs at {self.directory}>"


class SweepFailed(RuntimeError):
    """A sweep some of whose runs failed; `result` holds its directory and results (their
    status and error columns say which and why; their logs are in logs/)."""

    def __init__(self, result):
        status, error, run = (result.results[c] for c in ("status", "error", "run"))
        failed = [(run[k], error[k]) for k in range(len(run)) if status[k] != "completed"]
        shown = "; ".join(f"{name}: {why or 'no reason given'}" for name, why in failed[:3])
        more = f"; and {len(failed) - 3} more" if len(failed) > 3 else ""
        super().__init__(f"sweep {result.directory}: {len(failed)} of {len(run)} runs failed: {shown}{more} "
                         f"(see {result.results_path})")
        self.result = result


def _sweep_text(tables):
    """A sweep given as a dict of the sweep file's tables, as the file's text: the file's name
    (a `name` key, default "sweep"; it names the sweep and its default directory runs/<name>)
    and TOML. Relative paths in it resolve against the current directory."""
    from . import _toml
    tables = dict(tables)
    name = str(tables.pop("name", "sweep"))
    fixed = tables.pop("set", {})
    axes = tables.pop("vary", [])
    lines = [f"{key} = {_toml(value)}" for key, value in tables.items()]
    lines.append("[set]")
    lines += [f"{key} = {_toml(value)}" for key, value in dict(fixed).items()]
    for axis in axes:
        lines.append("[[vary]]")
        lines += [f"{key} = {_toml(value)}" for key, value in dict(axis).items()]
    return os.path.join(os.getcwd(), name + ".toml"), "\n".join(lines) + "\n"


def sweep(path_or_sweep, out=None, jobs=None, set=None):
    """Runs a sweep as `jamlab sweep` does, in worker processes forked from this one, `jobs`
    at once (default: the number of cores), reusing the finished runs that may stand in for
    theirs (the same rules: same configuration, jamlab build and SUMO version).

    `path_or_sweep`: a sweep file, or a dict of its tables ({"experiment": "ring.toml",
    "set": {...}, "vary": [{"key": "seed", "values": [1, 2]}], "name": "seeds"}). `out`: the
    sweep directory (default: the file's `out`, else runs/<name>). `set`: more keys for every
    run, as in the file's [set] (replacing a key it sets; a key the sweep varies is refused).
    Returns a SweepResult; bad input raises jamlab.InputError naming the file and key before
    anything runs; failed runs raise jamlab.SweepFailed (which holds the SweepResult) once
    every run has ended; Ctrl-C stops the runs under way and raises KeyboardInterrupt, the
    finished ones kept for the next call."""
    from . import InputError, _overrides
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise InputError(f"jobs: must be a positive number of runs at once, got {jobs!r}")
    if isinstance(path_or_sweep, dict):
        file, text = _sweep_text(path_or_sweep)
    else:
        file, text = os.fspath(path_or_sweep), None
    outcome = _jamlab.sweep(file, text, "" if out is None else os.fspath(out), jobs or 0, _overrides(set))
    result = SweepResult(outcome["directory"])
    if outcome["status"] != 0:
        raise SweepFailed(result)
    return result
