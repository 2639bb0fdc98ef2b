"""`jamlab fit STUDY.toml`: the optimisation loop (docs/fit.md).

Trials go `batch` at a time: ask them of Optuna, run their candidates' sweeps, score the runs,
tell Optuna. The Optuna study lives in <out>/study.sqlite3 with the study file's content and
the digests of the files it reads, so a killed fit resumes (a trial that was running is run
again with its values, its finished runs reused by the sweep) and a changed study refuses to.
"""

import argparse
import fcntl
import functools
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
import warnings

from . import objective as objective_module
from . import outputs
from . import runs
from . import study as study_module
from .study import StudyError

STUDY_NAME = "jamlab-fit"
EXIT_INPUT_ERROR = 2


def parse_arguments(argv):
    parser = argparse.ArgumentParser(prog="jamlab fit", description="Fit a study (see docs/fit.md)")
    parser.add_argument("study")
    parser.add_argument("--jamlab", required=True, help="the jamlab binary that runs the sweeps")
    parser.add_argument("--trials", type=int, help="trials in all, counting those already done (default: the study's)")
    parser.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out")
    parser.add_argument("--slurm", action="store_true")
    parser.add_argument("--slurm-arg", action="append", default=[], help="passed to each `jamlab sweep --slurm`")
    return parser.parse_args(argv)


class Stop:
    """SIGINT and SIGTERM ask the fit to stop: the runs under way stop, nothing is told."""

    def __init__(self):
        self.signal_number = None
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, self.handle)

    def handle(self, signal_number, _frame):
        if self.signal_number is not None:  # a second signal: at once
            signal.signal(signal_number, signal.SIG_DFL)
            os.kill(os.getpid(), signal_number)
        self.signal_number = signal_number

    def __call__(self):
        return self.signal_number


def check_configurations(study, jamlab):
    """Every corner of the search space is valid input to jamlab (`jamlab sweep --check`), before any run."""
    corners = {}
    numeric = [p for p in study.fitted if p.kind != "categorical"]
    categorical = [p for p in study.fitted if p.kind == "categorical"]
    for end in ("low", "high"):
        values = {p.name: getattr(p, end) for p in numeric}
        values.update({p.name: (p.choices[0] if end == "low" else p.choices[-1]) for p in categorical})
        corners[end] = values
    for p in categorical:
        for n, choice in enumerate(p.choices[1:-1], start=1):
            values = dict(corners["low"])
            values[p.name] = choice
            corners[f"{p.name}-{n}"] = values
    with tempfile.TemporaryDirectory(prefix="jamlab-fit-check-") as directory:
        paths = {}
        for name, values in corners.items():
            paths[name] = os.path.join(directory, f"{name}.toml")
            with open(paths[name], "w") as f:
                f.write(runs.sweep_text(study, values, study.seeds, out=name))
        # One `jamlab sweep --check` of every corner: jamlab starts once.
        checked = subprocess.run([jamlab, "sweep", *paths.values(), "--check"], capture_output=True, text=True)
        if checked.returncode != 0:
            lines = [line for line in checked.stderr.splitlines() if line.strip()] or ["(no message)"]
            message = lines[-1].removeprefix("jamlab: error: ")
            for name, path in paths.items():
                message = message.replace(path, f"{study.path} at its {name} corner")
            raise StudyError(message)


def make_sampler(optuna, study, seed):
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    if study.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    if study.sampler == "tpe":
        return optuna.samplers.TPESampler(seed=seed, n_startup_trials=study.startup, constant_liar=study.batch > 1)
    if study.sampler == "cmaes":
        x0 = {p.name: p.value for p in study.fitted if p.kind != "categorical" and p.value is not None}
        return optuna.samplers.CmaEsSampler(x0=x0 or None, seed=seed, n_startup_trials=min(study.startup, 1),
                                            warn_independent_sampling=False)
    return _grid_sampler(optuna)(outputs.grid(study), seed=seed)


def _grid_sampler(optuna):
    class Grid(optuna.samplers.GridSampler):
        """Optuna's grid sampler, except that telling the grid's last trial does not raise: Optuna's
        calls study.stop(), which is refused outside study.optimize(). The fit stops at the end of
        the grid itself (outputs.grid_exhausted)."""

        def after_trial(self, study, trial, state, values):
            pass

    return Grid


def suggest(trial, p):
    if p.kind == "categorical":
        return trial.suggest_categorical(p.name, p.choices)
    if p.kind == "int":
        return trial.suggest_int(p.name, p.low, p.high, log=p.log)
    return trial.suggest_float(p.name, float(p.low), float(p.high), log=p.log)


def open_storage(optuna, path):
    """The study's SQLite database, one connection kept open (SQLAlchemy's default for a file opens
    and closes one per query), in write-ahead-log mode with commits not synced one by one: each
    commit cost about 20 ms of fsync otherwise, and a trial makes five or more. A killed fit loses
    nothing (the log is written before a commit returns); a power cut may lose the last commits,
    and those trials run again, their finished runs reused."""
    import sqlalchemy.pool

    def connect():
        connection = sqlite3.connect(path)
        connection.execute("PRAGMA journal_mode = WAL")
        connection.execute("PRAGMA synchronous = NORMAL")
        return connection

    return optuna.storages.RDBStorage(f"sqlite:///{path}", engine_kwargs={
        "creator": connect, "poolclass": sqlalchemy.pool.SingletonThreadPool})


def stored_study(optuna, study, storage, sampler, out):
    """The fit's Optuna study: created with the study file's content, or loaded if it matches it."""
    names = [s.study_name for s in optuna.get_all_study_summaries(storage)]
    if STUDY_NAME in names:
        stored = optuna.load_study(study_name=STUDY_NAME, storage=storage, sampler=sampler)
        record = stored.user_attrs.get("study")
        if record is not None:
            changed = study_module.changes(record, study)
            if changed:
                raise StudyError(f"{study.path} changed since the fit in {out} "
                                 f"started ({'; '.join(changed)}); fit into another --out, or remove that directory")
            return stored
    else:
        stored = optuna.create_study(study_name=STUDY_NAME, storage=storage, sampler=sampler, direction="minimize")
    if any(p.value is not None for p in study.fitted):
        stored.enqueue_trial({p.name: p.value for p in study.fitted if p.value is not None})
    stored.set_user_attr("study", {"content": study.content, "digests": study.digests})
    return stored


def robust_copies(study, values):
    """The perturbed copies of a candidate: each numeric fitted value at (1 ± x) times itself, one at a time,
    kept within its bounds (an int moves at least by 1)."""
    copies = {}
    for p in study.fitted:
        if p.kind == "categorical":
            continue
        for sign, label in ((-1, "minus"), (1, "plus")):
            moved = values[p.name] * (1 + sign * study.robust_fraction)
            if p.kind == "int":
                moved = int(round(moved))
                if moved == values[p.name]:
                    moved += sign
            moved = min(max(moved, p.low), p.high)
            if moved != values[p.name]:
                copy = dict(values)
                copy[p.name] = moved
                copies[f"{p.name}-{label}"] = copy
    return copies


class TrialRuns:
    def __init__(self, study, out, trial):
        self.trial = trial
        directory = os.path.join(out, "trials", f"{trial.number:04d}")
        values = {p.name: trial.params[p.name] for p in study.fitted}
        self.base = runs.Candidate(study, directory, "base", values, study.seeds)
        self.copies = []
        if study.robust_fraction > 0:
            self.copies = [runs.Candidate(study, directory, _safe(name), copy, study.seeds)
                           for name, copy in robust_copies(study, values).items()]

    @property
    def candidates(self):
        return [self.base] + self.copies


def _safe(name):
    return "".join(c if c.isalnum() or c in ".-_" else "-" for c in name)


def mean_parts(runs_parts):
    """One seed's run-level parts: each part's mean over the seed's runs (the run's own with one run a seed)."""
    return {name: sum(parts[name] for parts in runs_parts) / len(runs_parts) for name in runs_parts[0]}


def score_candidate(objective, candidate):
    """(aggregated score, parts aggregated per part, per-seed run scores, per-seed parts)."""
    errors = candidate.errors()
    if candidate.exit_status not in (0, 1) and not errors:
        errors = {s: f"jamlab sweep exited {candidate.exit_status}: {candidate.log_line()}" for s in candidate.seeds}
    if errors:
        seed, reason = sorted(errors.items())[0]
        failure = objective_module.ValuesFailed if candidate.values_failed() else objective_module.TrialFailure
        raise failure(f"{candidate.variant}, seed {seed}: {reason}")
    per_seed = {seed: mean_parts([objective.score_run(run) for run in candidate.run_directories(seed)])
                for seed in candidate.seeds}
    for seed, parts in objective.score_sweep(candidate.directory, candidate.seeds).items():
        per_seed[seed].update(parts)
    totals = {seed: objective.total(parts) for seed, parts in per_seed.items()}
    names = list(next(iter(per_seed.values())))
    parts = {name: objective.aggregate([per_seed[s][name] for s in candidate.seeds]) for name in names}
    return objective.aggregate(list(totals.values())), parts, totals, per_seed


def tell(optuna, study, objective, out, b):
    """Tells Optuna a trial's score (its objective over its candidates), or that it failed and why."""
    try:
        score, parts, totals, per_seed = score_candidate(objective, b.base)
        robust = {}
        for copy in b.copies:
            robust[copy.variant] = score_candidate(objective, copy)[0]
        value = score
        if robust:
            scores = [score] + list(robust.values())
            value = max(scores) if study.robust_score == "worst" else sum(scores) / len(scores)
        result = {"parts": parts, "score": score, "seed_scores": {str(s): v for s, v in totals.items()},
                  "seed_parts": {str(s): v for s, v in per_seed.items()},
                  "seed_results": outputs.seed_results(study, b.base),
                  "directory": os.path.relpath(b.base.directory, out)}
        if robust:
            result["robust"] = robust
        # One attribute, one SQLite transaction: each is a commit (an fsync).
        b.trial.set_user_attr("result", result)
        b.trial.study.tell(b.trial, value)
    except objective_module.TrialFailure as failure:
        b.trial.set_user_attr("result", {"reason": str(failure),
                                         "directory": os.path.relpath(b.base.directory, out)})
        # Optuna's samplers leave failed trials out of their model, so TPE would keep proposing values that
        # fail; told as pruned (with no intermediate value) TPE ranks the trial below every completed one and
        # learns to avoid its values. CMA-ES, random and grid treat both alike. Either way the trial is a failed
        # one in trials.csv and fit.md, never a candidate for the best.
        State = optuna.trial.TrialState
        state = State.PRUNED if isinstance(failure, objective_module.ValuesFailed) else State.FAIL
        b.trial.study.tell(b.trial, state=state)


def evaluate(optuna, study, objective, runner, out, trials, stop, meanwhile=None):
    """Runs a batch of asked trials and tells Optuna each one's score, or that it failed and why: a trial
    as soon as its candidates' sweeps are done, while the batch's other runs go on, so that the
    loop's own work is not added to theirs; `meanwhile()`, if given, while the batch's runs go."""
    batch = [TrialRuns(study, out, t) for t in trials]
    untold = list(batch)

    def tell_finished(finished):
        for b in [b for b in untold if all(c in finished for c in b.candidates)]:
            untold.remove(b)
            tell(optuna, study, objective, out, b)

    runner.run([c for b in batch for c in b.candidates], stop, meanwhile, tell_finished)
    for b in untold:
        tell(optuna, study, objective, out, b)


def report_batch(study, stored, out, budget):
    """What a fit shows once a batch: trials.csv and the progress line."""
    outputs.write_trials(study, stored, out)
    print(outputs.progress_line(study, stored, budget), file=sys.stderr, flush=True)


def prepare(arguments):
    """The study, checked whole (and its search space's corners by jamlab) before anything is written."""
    study = study_module.load(arguments.study)
    if arguments.trials is not None and arguments.trials < 1:
        raise StudyError(f"--trials: must be at least 1, got {arguments.trials}")
    if arguments.jobs < 1:
        raise StudyError(f"-j: must be at least 1, got {arguments.jobs}")
    budget = arguments.trials or study.trials
    for target in study.targets:
        if (reason := objective_module.check_field(target.field)) is not None:
            raise StudyError(f"{study.path}: objective target {reason}")
    if study.sampler == "cmaes":
        try:
            import cmaes  # noqa: F401 (Optuna's CmaEsSampler imports it when it samples)
        except ImportError:
            raise StudyError("sampler cmaes needs the cmaes module: install Debian's python3-cmaes") from None
    try:
        objective = objective_module.Objective(study)
    except ValueError as error:
        raise StudyError(str(error)) from None
    check_configurations(study, arguments.jamlab)
    return study, objective, budget


def fit(arguments, study, objective, budget, optuna, started):
    out = os.path.abspath(arguments.out or study.out or os.path.join("runs", f"fit-{study.name}"))
    os.makedirs(out, exist_ok=True)
    lock = open(os.path.join(out, "fit.lock"), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise StudyError(f"{out}: another jamlab fit is running into it") from None
    storage = open_storage(optuna, os.path.join(out, "study.sqlite3"))
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    stored = stored_study(optuna, study, storage, make_sampler(optuna, study, study.sampler_seed), out)
    runner = runs.Runner(arguments.jamlab, arguments.jobs, arguments.slurm_arg if arguments.slurm else None)
    stop = Stop()
    State = optuna.trial.TrialState
    try:
        # Trials a killed fit left running: run again with their values (finished runs are reused).
        orphans = [optuna.trial.Trial(stored, t._trial_id) for t in stored.get_trials(deepcopy=False, states=(State.RUNNING,))]
        for first in range(0, len(orphans), study.batch):
            evaluate(optuna, study, objective, runner, out, orphans[first:first + study.batch], stop)
        done = len(outputs.finished(stored))
        # trials.csv and the progress line of the batch told last, written while the next batch
        # runs (they read the study, which nothing else touches meanwhile), not between its runs.
        report = None
        while True:
            if done >= budget or outputs.grid_exhausted(study, stored):
                break
            # One sampler per batch, seeded by where the batch starts: the same study and seed ask
            # the same trials whether the fit ran through or was resumed between batches.
            stored.sampler = make_sampler(optuna, study, study.sampler_seed + done)
            count = min(study.batch - done % study.batch, budget - done)
            asked = []
            for _ in range(count):
                trial = stored.ask()
                for p in study.fitted:
                    suggest(trial, p)
                asked.append(trial)
            evaluate(optuna, study, objective, runner, out, asked, stop, meanwhile=report)
            done += count
            report = functools.partial(report_batch, study, stored, out, budget)
        if report is not None:
            report()
        holdout = check_holdout(optuna, study, objective, runner, out, stored, stop)
    except runs.Interrupted as interrupted:
        outputs.write_trials(study, stored, out)
        print(f"jamlab: fit interrupted by {interrupted}; {out} resumes where it stopped", file=sys.stderr)
        return 128 + interrupted.signal_number
    finally:
        runner.close()
    return outputs.write_all(study, stored, out, budget, time.monotonic() - started, holdout)


def check_holdout(optuna, study, objective, runner, out, stored, stop):
    """The best candidate on the study's holdout seeds: (score, per-seed scores, per-seed results), or a
    failure's reason, or None without holdout seeds or a best trial."""
    best = outputs.best_trial(stored)
    if not study.holdout or best is None:
        return None
    directory = os.path.join(out, "trials", f"{best.number:04d}")
    candidate = runs.Candidate(study, directory, "holdout", {p.name: best.params[p.name] for p in study.fitted},
                               study.holdout)
    runner.run([candidate], stop)
    try:
        score, _, totals, _ = score_candidate(objective, candidate)
    except objective_module.TrialFailure as failure:
        return {"trial": best.number, "reason": str(failure)}
    return {"trial": best.number, "score": score, "seed_scores": totals,
            "seed_results": outputs.seed_results(study, candidate)}


def main(argv):
    started = time.monotonic()
    arguments = parse_arguments(argv)
    try:
        study, objective, budget = prepare(arguments)
        try:
            import optuna
        except ImportError:
            raise StudyError("jamlab fit needs Optuna: install Debian's python3-optuna (and python3-cmaes "
                             "for the cmaes sampler)") from None
        return fit(arguments, study, objective, budget, optuna, started)
    except StudyError as error:
        print(f"jamlab: error: {error}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except objective_module.FieldMissing as error:
        print(f"jamlab: error: {error}", file=sys.stderr)
        return EXIT_INPUT_ERROR
