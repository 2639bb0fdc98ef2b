"""What a run leaves: its summary and trajectory (docs/file-formats.md), read as Python objects."""

import json
import os

import numpy

from . import _jamlab, jamlab_files

# trajectories.csv's columns that hold text; every other one is a number (empty: NaN).
_TEXT_COLUMNS = {"edge", "damper", "group"}


def read_summary(run_directory):
    """A run's summary.json as a dict, read by its one reader (output::RunSummary, through the
    extension); jamlab.InputError if there is none or it is not one jamlab wrote."""
    return json.loads(_jamlab.summary_json(os.fspath(run_directory)))


def read_trajectory(path):
    """A trajectories.csv, read by the project's one reader of it (python/jamlab_files.py), as a
    pandas DataFrame when pandas is installed (text columns as str; numbers as int64, or float64
    with NaN for empty cells, as pandas.read_csv would type them), else as a dict of numpy arrays
    (text columns as arrays of str, numbers as float64 with NaN for empty cells but robot and lap
    as int64). jamlab_files.FileProblem if it is missing or not CSV."""
    header, rows = jamlab_files.read_trajectory(path)
    cells = {name: [row[name] for row in rows] for name in header}
    try:
        import pandas
    except ImportError:
        return {name: _column(name, cells[name]) for name in header}
    return pandas.DataFrame({name: _series(pandas, name, cells[name]) for name in header}, columns=header)


def _series(pandas, name, cells):
    """One trajectories.csv column as pandas.read_csv types it: text columns as str; numbers as
    int64 when every cell is a whole number, else float64 with NaN for the empty cells."""
    if name in _TEXT_COLUMNS:
        return pandas.Series(cells, dtype=str)
    return pandas.to_numeric(pandas.Series([cell or None for cell in cells], dtype=object))


def _column(name, cells):
    """One trajectories.csv column as a numpy array, for the dict read_trajectory gives without pandas."""
    if name in _TEXT_COLUMNS:
        return numpy.array(cells, dtype=str)
    if name in ("robot", "lap"):
        return numpy.array(cells, dtype=numpy.int64)
    return numpy.array([float(c) if c else numpy.nan for c in cells], dtype=numpy.float64)


class Result:
    """A finished run: its directory, summary.json as a dict, and its trajectory."""

    def __init__(self, outcome, scratch=None):
        self.status = outcome["status"]          # "completed" or "failed"
        self.error = outcome["error"]            # why it failed; "" otherwise
        self.directory = outcome["directory"]    # the run directory
        self.warnings = list(outcome["warnings"])
        self._scratch = scratch                  # a temporary directory removed with this Result
        self._trajectory = None
        self.summary = read_summary(self.directory)

    @property
    def trajectory_path(self):
        return os.path.join(self.directory, "trajectories.csv")

    @property
    def trajectory(self):
        """The trajectory (read once, on first use); output.trajectory = false leaves none."""
        if self._trajectory is None:
            if not os.path.exists(self.trajectory_path):
                raise FileNotFoundError(f"{self.trajectory_path}: the run wrote no trajectory (output.trajectory = false)")
            self._trajectory = read_trajectory(self.trajectory_path)
        return self._trajectory

    def jam_metrics(self, **options):
        """The jam metrics of this run's trajectory (jamlab.analyze's options; without any,
        what summary.json's results.jam_metrics holds)."""
        from . import analyze
        return analyze(self.trajectory_path, **options)

    def __repr__(self):
        return f"<jamlab.Result {self.status} at {self.directory}>"


class RunFailed(RuntimeError):
    """A run that ended as failed; `result` holds its directory and summary."""

    def __init__(self, result):
        super().__init__(f"run failed: {result.error} (see {os.path.join(result.directory, 'summary.json')})")
        self.result = result
