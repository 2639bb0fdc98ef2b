#!/usr/bin/python3
"""Curve figures from sweep results (results.csv of `jamlab sweep`), in the paper's forms.

    scripts/plot_figures.py circuit results/fig5-fig8-circuit/results.csv -o results
        -> fig5-circulating-time.{png,svg}, fig8-mean-velocity.{png,svg}
    scripts/plot_figures.py plant results/fig7-fig9-plant/results.csv -o results
        -> fig7-operation-time.{png,svg}, fig9-mean-velocity.{png,svg}
    scripts/plot_figures.py fd results/fundamental-diagram/results.csv -o results [--perimeter 300]
        -> fundamental-diagram.{png,svg}: flow against density, one curve per control

The axes come from the data: the vehicle counts swept, the loop's perimeter and laps (from
the runs' summary.json files the `run` column names, or --perimeter), every control in
the file, SUMO's models (`sumo:<model>`) included, and the unit of a time axis (h from 3 h
up, as in the paper; min from 10 min; else s). One marker style per control. Curves
are the mean over the runs at each count (seeds, say), with bars from the smallest to the
largest. What cannot be drawn (a column missing, no completed run, runs on loops of
different lengths) is refused with one line naming the problem, exit status 2. Uses Debian's
python3-matplotlib.
"""

import argparse
import math
import pathlib
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"  # SVG text stays text: searchable, editable
import matplotlib.pyplot as plt  # noqa: E402

from jamlab_files import FileProblem, read_results, read_summary  # noqa: E402

# The paper's three controls keep their names, markers and colours; any other control
# (a SUMO model) takes the next free style.
KNOWN = {"acc1": ("Proposed ACC (I)", "o", "tab:blue"),
         "acc2": ("Proposed ACC (II)", "s", "tab:orange"),
         "previous": ("Previous control", "^", "tab:green")}
OTHER_STYLES = [("D", "tab:red"), ("v", "tab:purple"), ("P", "tab:brown"), ("X", "tab:pink"), ("*", "tab:gray"),
                ("<", "tab:olive"), (">", "tab:cyan"), ("h", "black")]
LOADS = {"0.3": "light tasks (p = 0.3)", "0.6": "medium tasks (p = 0.6)", "0.9": "heavy tasks (p = 0.9)"}


def fail(message):
    print(f"plot_figures: error: {message}", file=sys.stderr)
    sys.exit(2)


def time_unit(seconds):
    """The unit a time axis reads best in for these durations [s]: h from 3 h up (the paper's
    Figs. 5 and 7), min from 10 min, else s (a ring of cars laps in seconds)."""
    longest = max(seconds, default=0.0)
    if longest >= 3 * 3600.0:
        return 3600.0, "h"
    if longest >= 600.0:
        return 60.0, "min"
    return 1.0, "s"


def read_rows(path):
    try:
        columns, rows = read_results(path)
    except FileProblem as problem:
        fail(str(problem))
    bad = [r for r in rows if r["status"] != "completed"]
    if bad:
        print(f"plot_figures: warning: {len(bad)} runs did not complete; they are left out", file=sys.stderr)
    rows = [r for r in rows if r["status"] == "completed"]
    if not rows:
        fail(f"{path}: no completed run to draw")
    return rows, columns


def require(path, columns, *needed, why):
    missing = [c for c in needed if c not in columns]
    if missing:
        fail(f"{path}: no column {', '.join(missing)}; {why}")


def number(row, key, path):
    try:
        value = float(row[key])
    except (TypeError, ValueError):
        fail(f"{path}: run {row.get('run', '?')}: {key} is '{row[key]}', not a number")
    if not math.isfinite(value):
        fail(f"{path}: run {row.get('run', '?')}: {key} is {row[key]}")
    return value


def summaries(rows, path):
    """Each completed run's summary.json (via the run column), or None where there is none."""
    found = []
    for r in rows:
        try:
            found.append(read_summary(path.parent / r["run"])["configuration"] if r.get("run") else None)
        except FileProblem:
            found.append(None)
    return found


def configured(rows, path, section, key, override=None):
    """The one value of a configuration key over all runs: a column of results.csv if the
    sweep varied it, else the runs' summaries. None if unknown; refused if the runs differ."""
    if override is not None:
        return override
    column = f"{section}.{key}"
    if rows and column in rows[0]:
        values = {number(r, column, path) for r in rows}
    else:
        values = {c.get(section, {}).get(key) for c in summaries(rows, path) if c}
        values.discard(None)
    if len(values) > 1:
        fail(f"{path}: the runs differ in {column} ({', '.join(str(v) for v in sorted(values))}); "
             f"plot them apart")
    return values.pop() if values else None


def styles(controls):
    assigned, spare = {}, iter(OTHER_STYLES * (1 + len(controls) // len(OTHER_STYLES)))
    for control in controls:
        if control in KNOWN:
            assigned[control] = KNOWN[control]
        else:
            name = f"SUMO's {control[5:]}" if control.startswith("sumo:") else control
            marker, colour = next(spare)
            assigned[control] = (name, marker, colour)
    return assigned


def ordered_controls(rows):
    present = list(dict.fromkeys(r["control"] for r in rows))
    return [c for c in KNOWN if c in present] + [c for c in present if c not in KNOWN]


def save(fig, out, name):
    out.mkdir(parents=True, exist_ok=True)
    for suffix in ("png", "svg"):
        fig.savefig(out / f"{name}.{suffix}", dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {out / name}.png and .svg")


def curve(axis, rows, x_key, y_of, path, label_filter=None):
    controls = ordered_controls(rows)
    for control, (label, marker, colour) in styles(controls).items():
        groups = defaultdict(list)
        for r in rows:
            if r["control"] == control and (label_filter is None or label_filter(r)):
                groups[int(number(r, x_key, path))].append(y_of(r))
        if not groups:
            continue
        xs = sorted(groups)
        means = [statistics.fmean(groups[x]) for x in xs]
        # The mean of equal values can round past them (fmean of five 0.8930 gives 0.8930000000000001),
        # and matplotlib refuses a negative error bar: the range is never below 0.
        low = [max(0.0, m - min(groups[x])) for m, x in zip(means, xs)]
        high = [max(0.0, max(groups[x]) - m) for m, x in zip(means, xs)]
        spread = any(len(groups[x]) > 1 for x in xs)
        axis.errorbar(xs, means, yerr=[low, high] if spread else None, marker=marker, color=colour, label=label,
                      capsize=3 if spread else 0, linewidth=1.2, markersize=5, markerfacecolor="none")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)


def counts_ticks(axis, counts):
    counts = sorted(counts)
    if len(counts) <= 25:
        axis.set_xticks(counts)


def circuit(rows, columns, path, out, args):
    require(path, columns, "control", "circuit.robots", "circulating_time", "mean_velocity",
            why="the circuit figures need a sweep over control and circuit.robots")
    perimeter = configured(rows, path, "circuit", "perimeter", args.perimeter)
    laps = configured(rows, path, "circuit", "laps")
    limit = configured(rows, path, "robot", "speed_limit")
    loop = f"{perimeter:g} m loop" if perimeter else "loop"
    counts = {int(number(r, "circuit.robots", path)) for r in rows}

    def circulating_time(r):
        if r["circulating_time"] == "":  # null in summary.json: its duration cut the run short of its laps
            fail(f"{path}: run {r.get('run', '?')}: no circulating time (its duration cut it at {r.get('cut_at', '?')} s, "
                 "short of its laps); Fig. 5 needs runs that drove every lap")
        return number(r, "circulating_time", path)

    per_unit, unit = time_unit([circulating_time(r) for r in rows])
    fig, axis = plt.subplots(figsize=(7, 4))
    curve(axis, rows, "circuit.robots", lambda r: circulating_time(r) / per_unit, path)
    axis.set_xlabel("Number of Robots")
    axis.set_ylabel(f"Circulating time [{unit}]")
    counts_ticks(axis, counts)
    axis.set_title(f"Fig. 5: circulating time, {f'{laps:g} laps of the ' if laps else ''}{loop}", fontsize=10)
    save(fig, out, "fig5-circulating-time")

    fig, axis = plt.subplots(figsize=(7, 4))
    curve(axis, rows, "circuit.robots", lambda r: number(r, "mean_velocity", path), path)
    axis.set_xlabel("Number of Robots")
    axis.set_ylabel("Average velocity [m/s]")
    counts_ticks(axis, counts)
    top = max([number(r, "mean_velocity", path) for r in rows] + ([limit] if limit else []))
    axis.set_ylim(0, 1.2 * top if top > 0 else 1.0)
    axis.set_title(f"Fig. 8: average velocity on the {loop}", fontsize=10)
    save(fig, out, "fig8-mean-velocity")


def plant(rows, columns, path, out, args):
    require(path, columns, "control", "plant.robots", "plant.probability", "operation_time", "mean_velocity",
            why="the plant figures need a sweep over control, plant.robots and plant.probability")
    per_unit, unit = time_unit([number(r, "operation_time", path) for r in rows])
    for name, key, label, scale, title in [
            ("fig7-operation-time", "operation_time", f"Operation time [{unit}]", 1 / per_unit, "Fig. 7: operation time"),
            ("fig9-mean-velocity", "mean_velocity", "Average velocity [m/s]", 1.0, "Fig. 9: average velocity")]:
        loads = sorted({r["plant.probability"] for r in rows}, key=float)
        fig, axes = plt.subplots(1, len(loads), figsize=(5 * len(loads), 4), squeeze=False)
        for axis, p in zip(axes[0], loads):
            curve(axis, rows, "plant.robots", lambda r, k=key: number(r, k, path) * scale, path,
                  label_filter=lambda r, p=p: r["plant.probability"] == p)
            axis.set_xlabel("Number of Robots")
            counts_ticks(axis, {int(number(r, "plant.robots", path)) for r in rows})
            axis.set_ylabel(label)
            axis.set_title(f"{title}, {LOADS.get(p, f'p = {p}')}", fontsize=10)
        save(fig, out, name)


def fundamental_diagram(rows, columns, path, out, args):
    require(path, columns, "control", "circuit.robots", "mean_velocity",
            why="the fundamental diagram needs a sweep over control and circuit.robots")
    perimeter = configured(rows, path, "circuit", "perimeter", args.perimeter)
    if perimeter is None:
        fail(f"{path}: the loop's perimeter is in no column and no run's summary.json; give --perimeter")
    fig, axis = plt.subplots(figsize=(7, 4.5))
    for control, (label, marker, colour) in styles(ordered_controls(rows)).items():
        points = sorted((int(number(r, "circuit.robots", path)), number(r, "mean_velocity", path))
                        for r in rows if r["control"] == control)
        density = [n / (perimeter / 1000.0) for n, _ in points]               # vehicles per km
        flow = [d * v * 3.6 for d, (_, v) in zip(density, points)]             # vehicles per hour
        axis.plot(density, flow, marker=marker, color=colour, label=label, linewidth=1.2, markersize=5,
                  markerfacecolor="none")
    axis.set_xlabel("Density [vehicles/km]")
    axis.set_ylabel("Flow [vehicles/h]")
    axis.set_title(f"Fundamental diagram, {perimeter:g} m loop (runs that failed are left out)", fontsize=10)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    save(fig, out, "fundamental-diagram")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kind", choices=["circuit", "plant", "fd"])
    parser.add_argument("results", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("results"))
    parser.add_argument("--perimeter", type=float, help="the loop's length [m]; default: from the runs")
    args = parser.parse_args()
    if args.perimeter is not None and not (math.isfinite(args.perimeter) and args.perimeter > 0):
        fail(f"--perimeter must be a positive length in m, got {args.perimeter}")
    if not args.results.is_file():
        fail(f"{args.results}: no such results file")
    rows, columns = read_rows(args.results)
    {"circuit": circuit, "plant": plant, "fd": fundamental_diagram}[args.kind](rows, columns, args.results,
                                                                               args.output, args)


if __name__ == "__main__":
    main()
