#!/usr/bin/python3
"""Time-space diagrams of runs on a closed loop, in the form of the paper's Fig. 6.

Each panel draws every vehicle's position on the loop against time as one line, broken
where it wraps from the end of the loop to its start, and coloured by speed; a stopped
vehicle draws a flat line. One panel per run directory (or trajectories.csv file).

    scripts/plot_tracks.py RUN [RUN ...] -o results/fig6-tracks [--from 0] [--until 1000]
        [--speed-unit kmh] [--speed-max 36] [--perimeter 300] [--jamlab build/src/jamlab]

writes results/fig6-tracks.png and .svg. A RUN is a run directory or any trajectory CSV
with the columns time [s], robot, s [m along the loop] and speed [m/s] (docs/file-formats.md);
the loop's perimeter comes from --perimeter, else the summary.json beside it, else from the
data as `jamlab analyze` infers it (the robots passing s = 0). The colour scale runs from 0
to the fastest speed shown, or to --speed-max (in the --speed-unit). With [[fleet]] groups
(the trajectory's `group` column), every group but the largest is outlined (black, then
red, ...) and named in a legend: the AVs among the human drivers. Bad input is one line on
stderr and exit status 2. Uses Debian's python3-matplotlib (hence /usr/bin/python3 rather
than whatever python3 comes first on PATH).
"""

import argparse
import io
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"  # SVG text stays text: searchable, editable
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import patheffects  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from PIL import Image  # noqa: E402  (Debian's python3-pil, which python3-matplotlib depends on)

from jamlab_files import FileProblem, analyze, read_summary, read_trajectory  # noqa: E402

LABELS = {"previous": "Previous control", "acc1": "Proposed ACC (I)", "acc2": "Proposed ACC (II)"}
COLUMNS = ("time", "robot", "s", "speed")
SPEED_UNITS = {"ms": (1.0, "m/s"), "kmh": (3.6, "km/h")}
OUTLINES = ["black", "tab:red", "tab:orange", "tab:pink", "tab:brown"]  # the groups drawn apart, in turn


def fail(message):
    print(f"plot_tracks: error: {message}", file=sys.stderr)
    sys.exit(2)


def trajectory_file(run):
    if run.is_dir():
        path = run / "trajectories.csv"
        if not path.is_file():
            fail(f"{run}: no trajectories.csv (was the trajectory switched off?)")
        return path
    if not run.is_file():
        fail(f"{run}: no such run directory or trajectory file")
    return run


def summary_beside(path):
    """The summary.json beside a trajectory, or None where there is none jamlab wrote (as `jamlab analyze` takes it)."""
    try:
        return read_summary(path.parent)
    except FileProblem:
        return None


def number(text, path, line, column):
    try:
        value = float(text)
    except ValueError:
        fail(f"{path}:{line}: column {column}: expected a number, got '{text}'")
    if not math.isfinite(value):
        fail(f"{path}:{line}: column {column}: expected a finite number, got '{text}'")
    return value


def read_tracks(path, start, until):
    """Per vehicle, its (time, s, speed) rows inside [start, until], in time order; and per
    vehicle its group (the trajectory's `group` column; "" without fleets)."""
    tracks, groups = {}, {}
    try:
        header, rows = read_trajectory(path)
    except FileProblem as problem:
        fail(str(problem))
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        fail(f"{path}: no column {', '.join(missing)} (a trajectory needs {', '.join(COLUMNS)})")
    for line, row in enumerate(rows, start=2):
        t = number(row["time"], path, line, "time")
        if t < start or t > until:
            continue
        tracks.setdefault(row["robot"], []).append(
            (t, number(row["s"], path, line, "s"), number(row["speed"], path, line, "speed")))
        groups[row["robot"]] = row.get("group") or ""
    for rows in tracks.values():
        rows.sort()
    return tracks, groups


def inferred_perimeter(jamlab, path):
    """The loop's length as `jamlab analyze` infers it from the trajectory (its one rule)."""
    if not jamlab.is_file():
        fail(f"{path}: no summary.json beside it says circuit.perimeter, and there is no {jamlab} to infer it "
             "(build jamlab, or give --jamlab or --perimeter)")
    try:
        perimeter = analyze(jamlab, path).get("perimeter")
    except FileProblem as problem:
        reason = str(problem).removeprefix("jamlab: error: ").removeprefix(f"{path}: ")
        fail(f"{path}: the loop's length cannot be inferred ({reason})")
    if perimeter is None:
        fail(f"{path}: {jamlab} does not say the loop's length it infers (an older build?); give --perimeter")
    return perimeter


def apart(groups):
    """The groups drawn apart, each with its outline colour: every group but the largest."""
    sizes = {}
    for group in groups.values():
        sizes[group] = sizes.get(group, 0) + 1
    if len(sizes) < 2:
        return {}
    largest = max(sizes, key=lambda g: (sizes[g], g == ""))
    others = [g for g in sizes if g != largest]
    return {g: OUTLINES[k % len(OUTLINES)] for k, g in enumerate(others)}


def segments(rows, perimeter):
    """Line pieces between consecutive rows, leaving out the jump where the loop wraps."""
    pieces, speeds = [], []
    for (t0, s0, _), (t1, s1, v1) in zip(rows, rows[1:]):
        if abs(s1 - s0) > perimeter / 2.0:
            continue
        pieces.append([(t0, s0), (t1, s1)])
        speeds.append(v1)
    return pieces, speeds


def control_label(control):
    if control.startswith("sumo:"):
        return f"SUMO's {control[5:]}"
    return LABELS.get(control, control)


def title_of(summary, path):
    if summary is None:
        return str(path)
    config = summary["configuration"]
    robots = config.get("circuit", {}).get("robots", "?")
    fleets = config.get("fleet")
    if fleets:
        # Mixed traffic: what drove each group, as the configuration records it.
        groups = []
        for f in fleets:
            driver = control_label(f.get("control", "?"))
            if "human_until" in f:
                driver = f"{control_label(f.get('human_model', '?'))}, {driver} from {f['human_until']:g} s"
            groups.append(f"{f.get('name', '?')} {f.get('count', '?')} × {driver}")
        title = f"{'; '.join(groups)}: {robots} vehicles"
    else:
        title = f"{control_label(config.get('control', '?'))}: {robots} robots"
    velocity = summary.get("results", {}).get("mean_velocity")
    if isinstance(velocity, (int, float)):
        title += f", mean velocity {velocity:.2f} m/s"
    return title


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=pathlib.Path, help="run directories or trajectory CSV files")
    parser.add_argument("-o", "--output", required=True, type=pathlib.Path, help="output path without extension")
    parser.add_argument("--from", dest="start", type=float, default=0.0, help="first time shown [s]")
    parser.add_argument("--until", type=float, default=math.inf, help="last time shown [s]; default: the end")
    parser.add_argument("--perimeter", type=float,
                        help="the loop's length [m]; default: from summary.json, else inferred from the data")
    parser.add_argument("--speed-unit", choices=sorted(SPEED_UNITS), default="ms", help="colour scale unit")
    parser.add_argument("--speed-max", type=float,
                        help="top of the colour scale, in the --speed-unit; default: the fastest speed shown")
    parser.add_argument("--jamlab", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parent.parent / "build" / "src" / "jamlab",
                        help="the jamlab that infers a bare trajectory's perimeter (default: this checkout's build)")
    args = parser.parse_args()
    if not args.start < args.until:
        fail(f"--from {args.start} must come before --until {args.until}")
    if args.perimeter is not None and not (math.isfinite(args.perimeter) and args.perimeter > 0):
        fail(f"--perimeter must be a positive length in m, got {args.perimeter}")
    if args.speed_max is not None and not (math.isfinite(args.speed_max) and args.speed_max > 0):
        fail(f"--speed-max must be a positive speed, got {args.speed_max}")
    scale, unit = SPEED_UNITS[args.speed_unit]

    panels = []
    for run in args.runs:
        path = trajectory_file(run)
        summary = summary_beside(path)
        perimeter = args.perimeter
        if perimeter is None and summary is not None:
            perimeter = summary["configuration"].get("circuit", {}).get("perimeter")
        if perimeter is None:
            perimeter = inferred_perimeter(args.jamlab, path)
        if not isinstance(perimeter, (int, float)) or perimeter <= 0:
            fail(f"{path}: the summary.json beside it gives no positive circuit.perimeter; give --perimeter")
        tracks, groups = read_tracks(path, args.start, args.until)
        if not tracks:
            fail(f"{path}: no rows between {args.start} s and {args.until} s")
        panels.append((path, summary, float(perimeter), tracks, groups))

    top_speed = max(max((v for rows in p[3].values() for _, _, v in rows), default=0.0) for p in panels)
    vmax = args.speed_max if args.speed_max is not None else scale * top_speed if top_speed > 0 else 1.0
    first = min(rows[0][0] for p in panels for rows in p[3].values())
    last = max(rows[-1][0] for p in panels for rows in p[3].values())

    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 3.2 * len(panels)), sharex=True, squeeze=False,
                             constrained_layout=True)
    lines = None
    for axis, (path, summary, perimeter, tracks, groups) in zip(axes[:, 0], panels):
        outlined = apart(groups)
        # The largest group first, so that the others' outlines lie on top.
        for robot, rows in sorted(tracks.items(), key=lambda item: groups[item[0]] in outlined):
            pieces, speeds = segments(rows, perimeter)
            if not pieces:
                continue
            outline = outlined.get(groups[robot])
            lines = LineCollection(pieces, cmap="viridis", linewidths=1.6 if outline else 0.9, rasterized=True)
            if outline:
                lines.set_path_effects([patheffects.Stroke(linewidth=3.2, foreground=outline), patheffects.Normal()])
            lines.set_array([v * scale for v in speeds])
            lines.set_clim(0.0, vmax)
            axis.add_collection(lines)
        if outlined:
            legend = []
            for group, outline in outlined.items():
                members = sorted((r for r in tracks if groups[r] == group), key=int)
                who = f"robot {members[0]}" if len(members) == 1 else f"{len(members)} vehicles"
                legend.append(Line2D([], [], color="white", linewidth=1.6, label=f"{group} ({who})",
                                     path_effects=[patheffects.Stroke(linewidth=3.2, foreground=outline),
                                                   patheffects.Normal()]))
            axis.legend(handles=legend, fontsize=8, loc="upper right")
        axis.set_title(title_of(summary, path), fontsize=10)
        axis.set_ylim(0, perimeter)
        axis.set_ylabel(f"Position on the {perimeter:g} m loop [m]")
        axis.set_xlim(max(args.start, first), min(args.until, last) if last > first else first + 1.0)
    axes[-1, 0].set_xlabel("Time [s]")
    if lines is not None:
        fig.colorbar(lines, ax=axes[:, 0].tolist(), label=f"Speed [{unit}]", shrink=0.8)

    args.output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output.with_suffix(".svg"), bbox_inches="tight")
    # Thousands of antialiased line pieces make a PNG of millions of colours (1.8 MB for 40
    # vehicles); 256 colours look the same at a fifth of the size.
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=130, bbox_inches="tight")
    Image.open(png).convert("RGB").quantize(colors=256).save(args.output.with_suffix(".png"), optimize=True)
    print(f"wrote {args.output.with_suffix('.png')} and .svg (colour scale 0 to {vmax:.3g} {unit})")


if __name__ == "__main__":
    main()
