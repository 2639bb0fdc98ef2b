"""What a fit writes into its directory (docs/fit.md): trials.csv, best.toml, fit.md and plots/.
Each is written whole and renamed into place."""

import csv
import glob
import io
import math
import os
import statistics

import numpy

import jamlab_files  # jamlab's one Python reader of its files (python/jamlab_files.py)

from . import objective as objective_module
from . import runs


def _write(path, text):
    with open(path + ".partial", "w", newline="") as f:
        f.write(text)
    os.replace(path + ".partial", path)


def grid(study):
    """The grid sampler's points: every choice, every int in range (at most `points` of them), and
    `points` values of a float, evenly spaced on its scale."""
    space = {}
    for p in study.fitted:
        if p.kind == "categorical":
            space[p.name] = list(p.choices)
        else:
            ends = (math.log(p.low), math.log(p.high)) if p.log else (p.low, p.high)
            points = [float(v) for v in numpy.linspace(ends[0], ends[1], study.grid_points)]
            points = [math.exp(v) for v in points] if p.log else points
            space[p.name] = sorted({int(round(v)) for v in points}) if p.kind == "int" else points
    return space


def grid_exhausted(study, stored):
    if study.sampler != "grid":
        return False
    size = math.prod(len(v) for v in grid(study).values())
    return len(stored.trials) >= size


def seed_results(study, candidate):
    """seed -> the value of each target's field in its run(s) (None when null), for fit.md's spread."""
    values = {}
    for seed in candidate.seeds:
        found = {t.field: [] for t in study.targets}
        for run in candidate.run_directories(seed):
            summary = objective_module.read_summary(run)
            for t in study.targets:
                found[t.field].append(objective_module.result_value(summary, t.field))
        values[str(seed)] = {name: _mean_of_known(found[name]) for name in found}
    return values


def _mean_of_known(values):
    """A field's value in one seed: the run's own, or with several runs a seed (the study's axes) the mean of
    the runs that have one (None when none has)."""
    known = [v for v in values if v is not None]
    return sum(known) / len(known) if known else None


def finished(stored):
    import optuna

    states = (optuna.trial.TrialState.COMPLETE,) + failed_states()
    return [t for t in stored.get_trials(deepcopy=False) if t.state in states]


def failed_states():
    """How a failed trial is told to Optuna: FAIL, or PRUNED when its values failed (driver.tell)."""
    import optuna

    return (optuna.trial.TrialState.FAIL, optuna.trial.TrialState.PRUNED)


def complete(stored):
    import optuna

    return [t for t in stored.get_trials(deepcopy=False) if t.state == optuna.trial.TrialState.COMPLETE]


def write_trials(study, stored, out):
    """trials.csv: one row per finished trial, in trial order."""
    names = [p.name for p in study.fitted]
    parts = study.parts
    robust = study.robust_fraction > 0
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["trial", "status"] + names + parts + ["score"] + (["robust_score"] if robust else []) +
                    ["reason", "directory"])
    for t in finished(stored):
        status = "completed" if t.state.name == "COMPLETE" else "failed"
        attrs = t.user_attrs.get("result", {})
        row = [t.number, status] + [_cell(t.params.get(n)) for n in names]
        row += [_cell(attrs.get("parts", {}).get(part)) for part in parts]
        row += [_cell(attrs.get("score"))]
        if robust:
            row += [_cell(t.value if status == "completed" else None)]
        row += [attrs.get("reason", ""), attrs.get("directory", "")]
        writer.writerow(row)
    _write(os.path.join(out, "trials.csv"), buffer.getvalue())


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def best_trial(stored):
    trials = complete(stored)
    return min(trials, key=lambda t: (t.value, t.number)) if trials else None


def best_toml(study, trial, out):
    """An experiment file with the best values: the base experiment included, the values over it."""
    include = os.path.relpath(study.experiment, out)
    values = {p.name: trial.params[p.name] for p in study.fitted}
    score = trial.user_attrs["result"]["score"]
    lines = [f"# The best trial of `jamlab fit {os.path.relpath(study.path, out)}`: trial {trial.number}, "
             f"objective {trial.value:.6g}" + (f" (robust; {score:.6g} unperturbed)" if study.robust_fraction else ""),
             f"# over seeds {', '.join(map(str, study.seeds))} ({study.aggregate}). These values were chosen by "
             "searching against the study's objective.",
             f"include = {runs.toml_value(include)}"]
    lines += [f"{key} = {runs.toml_value(value)}" for key, value in runs.overrides(study, values).items()]
    _write(os.path.join(out, "best.toml"), "\n".join(lines) + "\n")


def progress_line(study, stored, budget):
    done = finished(stored)
    failed = sum(1 for t in done if t.state in failed_states())
    best = best_trial(stored)
    best_text = f"best {best.value:.6g} (trial {best.number})" if best else "no trial completed yet"
    return f"jamlab fit {study.name}: {len(done)}/{budget} trials, {failed} failed, {best_text}"


def plots(study, stored, out):
    """Optimisation history, parameter importance and the objective over each parameter (Optuna's
    matplotlib plots), as PNG in plots/."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import optuna
    import warnings

    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    directory = os.path.join(out, "plots")
    os.makedirs(directory, exist_ok=True)
    vis = optuna.visualization.matplotlib
    drawn = []

    def save(name, draw):
        ax = draw()
        figure = ax.flat[0].figure if isinstance(ax, numpy.ndarray) else ax.figure
        figure.set_size_inches(max(6.4, figure.get_size_inches()[0]), 4.8)
        figure.tight_layout()
        figure.savefig(os.path.join(directory, f"{name}.png"), dpi=100)
        plt.close(figure)
        drawn.append(f"plots/{name}.png")

    save("history", lambda: vis.plot_optimization_history(stored))
    if len(study.fitted) > 1 and len(complete(stored)) > 1:
        save("importance", lambda: vis.plot_param_importances(stored))
    for p in study.fitted:
        save(f"objective-over-{_file_name(p.name)}", lambda p=p: vis.plot_slice(stored, params=[p.name]))
    return drawn


def _file_name(name):
    return "".join(c if c.isalnum() or c in ".-_" else "-" for c in name)


def importances(stored, study):
    import optuna

    if len(study.fitted) < 2 or len(complete(stored)) < 2:
        return {}
    try:
        return optuna.importance.get_param_importances(stored)
    except (RuntimeError, ValueError):  # too few distinct values to tell
        return {}


def fit_md(study, stored, out, budget, wall_time, drawn, holdout):
    trials = finished(stored)
    failed = [t for t in trials if t.state in failed_states()]
    best = best_trial(stored)
    lines = [f"# jamlab fit: {study.name}", "",
             f"Study `{study.path}` on the base experiment `{study.experiment}`; seeds "
             f"{', '.join(map(str, study.seeds))} per trial, aggregated by {study.aggregate}"
             + (f" (q = {study.quantile})" if study.aggregate == "quantile" else "")
             + f"; sampler {study.sampler} (seed {study.sampler_seed}).", "",
             "## Fitted", "", "| parameter | range | scale | best |", "|---|---|---|---|"]
    for p in study.parameters:
        if not p.fitted:
            lines.append(f"| {p.name} | fixed | | {p.value} |")
        elif p.kind == "categorical":
            lines.append(f"| {p.name} | {', '.join(map(str, p.choices))} | | {_show(best, p)} |")
        else:
            lines.append(f"| {p.name} | {p.low} – {p.high} | {'log' if p.log else 'linear'} | {_show(best, p)} |")
    lines += ["", "## Objective", ""]
    for t in study.targets:
        lines.append(f"- `{t.field}` = {t.value} ± {t.tolerance} (weight {t.weight}; |x − value| / tolerance, "
                     f"{t.missing} when the run has no value)")
    for r in study.trajectories:
        window = f" over {r.time_from}–{r.time_until} s" if r.time_from or math.isfinite(r.time_until) else ""
        lines.append(f"- RMSE of {r.quantity} against `{r.reference}`{window}, divided by {r.scale} "
                     f"(weight {r.weight})")
    for f in study.functions:
        lines.append(f"- `{f.script}:{f.function}` (weight {f.weight})")
    for f in study.sweep_functions:
        lines.append(f"- `{f.script}:{f.function}` over each candidate's whole sweep, a value per seed "
                     f"(weight {f.weight})")
    if study.axes:
        lines.append("- each seed's run-level parts are their mean over the runs of the study's axes ("
                     + ", ".join(f"`{a.key}`" for a in study.axes) + ")")
    if study.robust_fraction:
        lines.append(f"- robust: every fitted number also at ±{study.robust_fraction * 100:g} %, one at a time; "
                     f"the trial's objective is the {study.robust_score} of the candidate's and its copies' scores")
    lines += ["", "## Best", ""]
    if best is None:
        lines.append("No trial completed.")
    else:
        attrs = best.user_attrs["result"]
        lines.append(f"Trial {best.number}: objective {best.value:.6g}"
                     + (f" (robust score; unperturbed {attrs['score']:.6g})" if study.robust_fraction else "")
                     + f", runs in `{attrs.get('directory')}`; `best.toml` runs it.")
        columns = ["seed", "score"] + study.parts + [t.field for t in study.targets]
        lines += ["", "Per seed (the parts, then each target's field):", "", "| " + " | ".join(columns) + " |",
                  "|---" * len(columns) + "|"]
        for seed in study.seeds:
            parts = attrs["seed_parts"][str(seed)]
            results = attrs.get("seed_results", {}).get(str(seed), {})
            cells = [str(seed), f"{attrs['seed_scores'][str(seed)]:.6g}"] + [f"{parts[p]:.6g}" for p in study.parts]
            cells += [_number(results.get(t.field)) for t in study.targets]
            lines.append("| " + " | ".join(cells) + " |")
        spreads = []
        for t in study.targets:
            values = [v for v in (attrs.get("seed_results", {}).get(str(s), {}).get(t.field) for s in study.seeds)
                      if v is not None]
            if len(values) > 1:
                spreads.append(f"`{t.field}` {statistics.mean(values):.4g} (s.d. {statistics.stdev(values):.3g}, "
                               f"{min(values):.4g} to {max(values):.4g})")
        if spreads:
            lines += ["", "Across seeds: " + "; ".join(spreads) + "."]
        if "robust" in attrs:
            lines += ["", "Perturbed copies: " + ", ".join(f"{k} {v:.6g}" for k, v in attrs["robust"].items()) + "."]
    if holdout is not None:
        lines += ["", "## Unseen seeds", ""]
        if "reason" in holdout:
            lines.append(f"Trial {holdout['trial']} on seeds {', '.join(map(str, study.holdout))}, never fitted on: "
                         f"failed: {holdout['reason']}.")
        else:
            lines.append(f"Trial {holdout['trial']} on seeds {', '.join(map(str, study.holdout))}, never fitted on: "
                         f"score {holdout['score']:.6g} ({study.aggregate}; {best.user_attrs['result']['score']:.6g} on the "
                         f"fitted seeds).")
            columns = ["seed", "score"] + [t.field for t in study.targets]
            lines += ["", "| " + " | ".join(columns) + " |", "|---" * len(columns) + "|"]
            for seed in study.holdout:
                results = holdout["seed_results"][str(seed)]
                lines.append("| " + " | ".join([str(seed), f"{holdout['seed_scores'][seed]:.6g}"]
                                               + [_number(results.get(t.field)) for t in study.targets]) + " |")
    found = importances(stored, study)
    if found:
        lines += ["", "Parameter importance (Optuna's fANOVA over the completed trials): "
                  + ", ".join(f"{k} {v:.2f}" for k, v in found.items()) + "."]
    run_times = []
    for path in glob.glob(os.path.join(out, "trials", "*", "*", "runs", "*", "summary.json")):
        run_times.append(jamlab_files.read_summary(os.path.dirname(path))["results"].get("wall_time", 0.0))
    lines += ["", "## Budget", "",
              f"{len(trials)} of {budget} trials finished ({len(failed)} failed); {len(run_times)} runs"
              + (" of the candidates and their robust copies" if study.robust_fraction else "")
              + f", {sum(run_times):.1f} s of simulation in all; this session's wall time {wall_time:.1f} s."]
    for t in failed[:10]:
        lines.append(f"- trial {t.number} failed: {t.user_attrs.get('result', {}).get('reason', '')}")
    if drawn:
        lines += ["", "## Plots", ""] + [f"![{os.path.basename(d)}]({d})" for d in drawn]
    _write(os.path.join(out, "fit.md"), "\n".join(lines) + "\n")


def _show(best, p):
    return "" if best is None else _number(best.params[p.name])


def _number(value):
    if value is None:
        return "–"
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def write_all(study, stored, out, budget, wall_time, holdout):
    write_trials(study, stored, out)
    best = best_trial(stored)
    if best is not None:
        best_toml(study, best, out)
    drawn = plots(study, stored, out) if best is not None else []
    fit_md(study, stored, out, budget, wall_time, drawn, holdout)
    print(progress_line(study, stored, budget).replace("jamlab fit", "jamlab fit done:", 1)
          + f" -> {out}")
    return 0 if best is not None else 1
