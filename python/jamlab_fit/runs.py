"""A trial's runs through `jamlab sweep`: one generated sweep file per candidate (a set of values),
[set] for the values and [[vary]] over the study's own axes (if any) and the seeds, so the runs are ordinary run directories with
the sweep's reuse rules (never a stale result), its workers and its Slurm job arrays.

A batch's candidates run as one `jamlab sweep` of all their sweep files: locally they share its -j
workers, and jamlab's start-up (loading libsumo, about 0.3 s) is paid once a batch, not once a
candidate; with --slurm they are one job array (`jamlab sweep --slurm --wait`) over all their runs.
"""

import ctypes
import json
import math
import os
import signal
import subprocess
import time

import jamlab_files  # jamlab's one Python reader of its files (python/jamlab_files.py)

PR_SET_PDEATHSIG = 1


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string: the same escapes
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    raise TypeError(f"no TOML text for {value!r}")


def overrides(study, values):
    """Experiment key -> value for a candidate (its fitted values and the study's fixed ones);
    the elements of a list-valued key are gathered into the list."""
    result, lists = {}, {}
    for p in study.parameters:
        value = p.value if not p.fitted else values[p.name]
        if p.index is None:
            result[p.key] = value
        else:
            lists.setdefault(p.key, {})[p.index] = value
    for key, elements in lists.items():
        result[key] = [elements[i] for i in range(len(elements))]
    return result


def sweep_text(study, values, seeds, out=None):
    """The sweep file of a candidate; `out`, if given, its directory relative to the file."""
    lines = [f"# Written by jamlab fit for {study.path}: one candidate over its seeds.",
             f"experiment = {toml_value(study.experiment)}"]
    lines += [f"out = {toml_value(out)}"] if out is not None else []
    lines += ["", "[set]"]
    lines += [f"{key} = {toml_value(value)}" for key, value in overrides(study, values).items()]
    for axis in study.axes:
        lines += ["", "[[vary]]"] + [f"{key} = {toml_value(value)}" for key, value in axis.table.items()]
    lines += ["", "[[vary]]", 'key = "seed"', f"values = {toml_value(list(seeds))}", ""]
    return "\n".join(lines)


class Candidate:
    """One set of values of one trial ("base", or a robust mode's perturbed copy), run over the seeds."""

    def __init__(self, study, directory, variant, values, seeds):
        self.variant, self.values, self.seeds = variant, values, list(seeds)
        self.directory = os.path.join(directory, variant)
        self.sweep_file = self.directory + ".toml"
        self.text = sweep_text(study, values, seeds, out=variant)
        self.exit_status = None
        self.log = self.own_log()  # what its sweep printed: this, or the log of the batch's sweep it ran in

    def run_directories(self, seed):
        """The run directories of one seed, as the sweep's results.csv names them: one per point of the
        study's axes (one alone without axes)."""
        _, rows = jamlab_files.read_results(os.path.join(self.directory, "results.csv"))
        return [os.path.join(self.directory, row["run"]) for row in rows if int(row["seed"]) == seed]

    def prepare(self):
        os.makedirs(os.path.dirname(self.sweep_file), exist_ok=True)
        if not os.path.isfile(self.sweep_file) or open(self.sweep_file).read() != self.text:
            with open(self.sweep_file + ".partial", "w") as f:
                f.write(self.text)
            os.replace(self.sweep_file + ".partial", self.sweep_file)

    def errors(self):
        """seed -> why its run did not complete, from the sweep's results.csv (or its log)."""
        path = os.path.join(self.directory, "results.csv")
        if not os.path.isfile(path):
            return {s: f"the sweep wrote no results.csv ({self.log_line()})" for s in self.seeds}
        errors = {}
        for row in jamlab_files.read_results(path)[1]:
            if row["status"] != "completed":
                errors[int(row["seed"])] = f"{row['status']}: {row.get('error') or 'no error recorded'}"
        return errors

    def own_log(self):
        return self.directory + ".log"

    def log_line(self):
        try:
            with open(self.log) as f:
                lines = [line.strip() for line in f if line.strip()]
            return lines[-1] if lines else "its log is empty"
        except OSError:
            return "no log"


def _die_with_parent():
    # A fit killed outright (kill -9) takes its sweeps with it, as a sweep takes its runs.
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


class Interrupted(Exception):
    def __init__(self, signal_number):
        super().__init__(signal.Signals(signal_number).name)
        self.signal_number = signal_number


class Runner:
    """Runs candidates' sweeps as one sweep process: locally with `workers` slots, or as one Slurm array."""

    def __init__(self, jamlab, workers, slurm_arguments):
        self.jamlab, self.workers, self.slurm = jamlab, workers, slurm_arguments

    def sweeps(self, candidates):
        """(command, candidates, log) of each sweep process to start for `candidates`."""
        files = [c.sweep_file for c in candidates]
        where = ["--slurm", "--wait"] + self.slurm if self.slurm is not None else ["-j", str(self.workers)]
        first = candidates[0]
        log = first.own_log() if len(candidates) == 1 else os.path.join(os.path.dirname(first.directory), "batch.log")
        return [([self.jamlab, "sweep"] + files + where, candidates, log)]

    def run(self, candidates, stop):
        """Runs every candidate's sweep; `stop()` returns a signal number once the fit is asked to stop."""
        for candidate in candidates:
            candidate.prepare()
        self._wait(self.sweeps(candidates), stop)
        if len(candidates) > 1 and candidates[0].exit_status == 2:
            # A candidate jamlab refuses (bad input) stops the sweep of them all before any run:
            # each alone then, so that only that one fails, with its reason.
            for candidate in candidates:
                self._wait(self.sweeps([candidate]), stop)

    def _wait(self, sweeps, stop):
        running = {}  # Popen -> candidates
        try:
            for command, group, log in sweeps:
                with open(log, "w") as f:
                    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=f, stderr=subprocess.STDOUT,
                                               start_new_session=True, preexec_fn=_die_with_parent)
                for candidate in group:
                    candidate.log = log
                running[process] = group
            while running:
                if (signal_number := stop()) is not None:
                    raise Interrupted(signal_number)
                for process in [p for p in running if p.poll() is not None]:
                    for candidate in running.pop(process):
                        candidate.exit_status = process.returncode
                if running:
                    time.sleep(0.02)
        finally:
            # Interrupted: each sweep stops its runs (each removes its partial directory) and exits.
            for process in running:
                process.send_signal(signal.SIGINT)
            for process in running:
                process.wait()
