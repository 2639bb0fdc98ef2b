"""jamlab's one Python reader of its files (docs/file-formats.md), one reader each, which the
scripts (scripts/jamlab_files.py links here), the `jamlab` Python package (a link beside its
extension) and `jamlab fit` (python/jamlab_fit, installed beside it) all import:

- read_summary(run_directory): a run's summary.json as a dict;
- read_results(path): a sweep's results.csv as its header and one dict per row;
- read_trajectory(path): a trajectories.csv as its header and one dict per row;
- analyze(jamlab, trajectory, ...): `jamlab analyze --json` over a trajectory, in a time
  window, as the metrics' dict (jam metrics are jamlab's to compute, not each script's).
"""

import csv
import json
import pathlib
import subprocess


class FileProblem(Exception):
    """A file that is missing or not the one jamlab writes; the message names it."""


def read_summary(run_directory):
    """The run's summary.json; FileProblem if there is none or it is not jamlab's (a JSON object
    with the configuration and results objects)."""
    path = pathlib.Path(run_directory) / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        raise FileProblem(f"{path}: no such file") from None
    except (OSError, ValueError) as error:
        raise FileProblem(f"{path}: not readable as JSON ({error})") from None
    if not (isinstance(summary, dict) and isinstance(summary.get("configuration"), dict)
            and isinstance(summary.get("results"), dict)):
        raise FileProblem(f"{path}: not a summary jamlab wrote (no configuration and results)")
    return summary


def read_results(path):
    """(header, rows) of a sweep's results.csv, each row a dict of its text cells (an empty cell
    is a null); FileProblem if it is missing or has no status column."""
    path = pathlib.Path(path)
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            header = reader.fieldnames or []
    except FileNotFoundError:
        raise FileProblem(f"{path}: no such file") from None
    except (OSError, csv.Error, UnicodeDecodeError) as error:
        raise FileProblem(f"{path}: not readable as CSV ({error})") from None
    if "status" not in header:
        raise FileProblem(f"{path}: not a sweep's results.csv (no status column)")
    return header, rows


def read_trajectory(path):
    """(header, rows) of a trajectories.csv, each row a dict of its text cells, in the file's order;
    FileProblem if it is missing or not CSV."""
    path = pathlib.Path(path)
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            return reader.fieldnames or [], rows
    except FileNotFoundError:
        raise FileProblem(f"{path}: no such file") from None
    except (OSError, csv.Error, UnicodeDecodeError) as error:
        raise FileProblem(f"{path}: not readable as CSV ({error})") from None


def analyze(jamlab, trajectory, start=None, until=None, options=()):
    """`jamlab analyze TRAJECTORY --json` over the rows from `start` to `until` [s, both included;
    None: open], with more of its options (e.g. ["--braking", "1"]); its metrics as a dict.
    FileProblem with jamlab's own line if it refuses."""
    command = [str(jamlab), "analyze", str(trajectory), "--json", *map(str, options)]
    if start is not None:
        command += ["--from", repr(float(start))]
    if until is not None:
        command += ["--until", repr(float(until))]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise FileProblem(lines[-1] if lines else f"{' '.join(command)}: exit {done.returncode}")
    return json.loads(done.stdout)
