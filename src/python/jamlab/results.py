"""What a run leaves: its summary and trajectory (docs/file-formats.md), read as Python objects."""

import csv
import json
import os

import numpy

from . import _jamlab

# trajectories.csv's columns that hold text; every other one is a number (empty: NaN).
_TEXT_COLUMNS = {"edge", "damper", "group"}


def read_summary(run_directory):
    """A run's summary.json as a dict, read by its one reader (output::RunSummary, through the
    extension); jamlab.InputError if there is none or it is not one jamlab wrote."""
    return json.loads(_jamlab.summary_json(os.fspath(run_directory)))


def read_trajectory(path):
    """A trajectories.csv as a pandas DataFrame when pandas is installed, else as a dict of
    numpy arrays (text columns as arrays of str, numbers as float64 with NaN for empty cells
    but time, robot and lap as in the file)."""
    try:
        import pandas
    except ImportError:
        pandas = None
    if pandas is not None:
        return pandas.read_csv(path, dtype={name: str for name in _TEXT_COLUMNS}, keep_default_na=False,
                               na_values={name: [""] for name in _numeric_columns(path)})
    with open(path, newline="") as file:
        rows = csv.reader(file)
        header = next(rows)
        columns = list(zip(*rows)) or [()] * len(header)
    arrays = {}
    for name, cells in zip(header, columns):
        if name in _TEXT_COLUMNS:
            arrays[name] = numpy.array(cells, dtype=str)
        elif name in ("robot", "lap"):
            arrays[name] = numpy.array(cells, dtype=numpy.int64)
        else:
            arrays[name] = numpy.array([float(c) if c else numpy.nan for c in cells], dtype=numpy.float64)
    return arrays


def _numeric_columns(path):
    with open(path, newline="") as file:
        header = next(csv.reader(file))
    return [name for name in header if name not in _TEXT_COLUMNS]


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
