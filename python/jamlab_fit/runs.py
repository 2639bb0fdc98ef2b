"""A trial's runs through `jamlab sweep`: one generated sweep file per candidate (a set of values),
[set] for the values and [[vary]] over the study's own axes (if any) and the seeds, so the runs are ordinary run directories with
the sweep's reuse rules (never a stale result), its workers and its Slurm job arrays.

A batch's candidates run as one `jamlab sweep` of all their sweep files: locally they share its -j
workers; with --slurm they are one job array (`jamlab sweep --slurm --wait`) over all their runs.
Each such sweep is a request to the fit's one `jamlab sweep-server`, which forks it, so jamlab's
start-up (the loader mapping libsumo, 0.2-0.3 s) is paid once a fit, not once a batch.
"""

import ctypes
import json
import math
import os
import select
import signal
import subprocess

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

    def values_failed(self):
        """Whether its values are to blame, not the machinery: jamlab refused them (the sweep's exit status 2, bad
        input) or one of its runs ended failed (a collision, a deadlock, a value a run refuses)."""
        if self.exit_status == 2:
            return True
        path = os.path.join(self.directory, "results.csv")
        return os.path.isfile(path) and any(row["status"] == "failed" for row in jamlab_files.read_results(path)[1])

    def results_stamp(self):
        """Which results.csv the candidate has (none: None): a sweep writes a new file and renames it into place."""
        try:
            stat = os.stat(os.path.join(self.directory, "results.csv"))
        except FileNotFoundError:
            return None
        return stat.st_ino, stat.st_mtime_ns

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
    """Runs candidates' sweeps as one sweep each time (locally with `workers` slots, or as one Slurm
    array) through one `jamlab sweep-server` a fit: jamlab starts once a fit, each sweep being forked
    from the server as exactly what `jamlab sweep` runs (src/app/sweep_server.hpp)."""

    def __init__(self, jamlab, workers, slurm_arguments):
        self.jamlab, self.workers, self.slurm = jamlab, workers, slurm_arguments
        self.server = None

    def arguments(self, candidates):
        """The `jamlab sweep` arguments and the log of the sweep of `candidates`."""
        files = [c.sweep_file for c in candidates]
        where = ["--slurm", "--wait"] + self.slurm if self.slurm is not None else ["-j", str(self.workers)]
        first = candidates[0]
        log = first.own_log() if len(candidates) == 1 else os.path.join(os.path.dirname(first.directory), "batch.log")
        return files + where, log

    def run(self, candidates, stop, meanwhile=None, finished=None):
        """Runs every candidate's sweep; `stop()` returns a signal number once the fit is asked to stop;
        `meanwhile()`, if given, is called once while the first sweep runs; `finished(done)`, if given,
        each time more of the candidates are done while their sweep goes on (locally: a sweep writes
        each file's results.csv once its runs are done), `done` the set of them."""
        for candidate in candidates:
            candidate.prepare()
        submitted = [c for c in candidates if os.path.isfile(os.path.join(c.directory, "slurm", "job.json"))]
        if self.slurm is not None and submitted:
            # Resumed: the array of an interrupted fit may still be queued or running, and a new
            # submission is refused while it is; follow it to its end first (its result is read below).
            poll = [a for a in self.slurm if a.startswith("--poll=")]
            log = os.path.join(os.path.dirname(candidates[0].directory), "collect.log")
            self._request([c.sweep_file for c in submitted] + ["--collect", "--wait"] + poll, log, stop, meanwhile)
            meanwhile = None
        watch = self._watch(candidates, finished) if finished is not None and self.slurm is None else None
        self._sweep(candidates, stop, meanwhile, watch)
        if len(candidates) > 1 and candidates[0].exit_status == 2:
            # A candidate jamlab refuses (bad input) stops the sweep of them all before any run:
            # each alone then, so that only that one fails, with its reason.
            for candidate in candidates:
                self._sweep([candidate], stop)

    def close(self):
        """Ends the server (at the end of its input)."""
        if self.server is not None:
            self.server.stdin.close()
            self.server.wait()
            self.server = None

    @staticmethod
    def _watch(candidates, finished):
        """A poll that hands `finished` the candidates whose results.csv their sweep has written since."""
        before = {c: c.results_stamp() for c in candidates}
        done = set()

        def poll():
            new = [c for c in candidates if c not in done and c.results_stamp() != before[c]]
            if new:
                for candidate in new:
                    # Its sweep is done with it, whatever it exits with for the others (1 if some of
                    # their runs fail, which their own results.csv say).
                    candidate.exit_status = 0
                done.update(new)
                finished(done)

        return poll

    def _sweep(self, candidates, stop, meanwhile=None, watch=None):
        arguments, log = self.arguments(candidates)
        for candidate in candidates:
            candidate.log = log
        status = self._request(arguments, log, stop, meanwhile, watch)
        for candidate in candidates:
            candidate.exit_status = status

    def _request(self, arguments, log, stop, meanwhile=None, watch=None):
        """The exit status of `jamlab sweep ARGUMENTS`, run by the server with its output on `log`;
        `meanwhile()` is called once while it runs, `watch()` every 50 ms."""
        if self.server is None:
            self.server = subprocess.Popen([self.jamlab, "sweep-server"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                           text=True, start_new_session=True, preexec_fn=_die_with_parent)
        server = self.server
        server.stdin.write(json.dumps({"arguments": arguments, "log": log}) + "\n")
        server.stdin.flush()
        try:
            if meanwhile is not None:
                meanwhile()
            while not select.select([server.stdout], [], [], 0.05)[0]:
                if (signal_number := stop()) is not None:
                    raise Interrupted(signal_number)
                if watch is not None:
                    watch()
        except BaseException:
            # Asked to stop, or the fit cannot go on (what it told meanwhile failed): the server
            # passes SIGINT on to the sweep, which stops its runs (each removes its partial
            # directory); then it answers and exits.
            server.send_signal(signal.SIGINT)
            self.close()
            raise
        answer = server.stdout.readline()
        if not answer:  # the server died (a signal): the request's sweep with it
            status = server.wait()
            self.server = None
            return 128 - status if status < 0 else status
        return json.loads(answer)["status"]
