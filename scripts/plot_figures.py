#!/usr/bin/python3
"""The paper's curve figures from sweep results (results.csv of `jamlab sweep`).

    scripts/plot_figures.py circuit results/fig5-fig8-circuit/results.csv -o results
        -> fig5-circulating-time.{png,svg}, fig8-mean-velocity.{png,svg}
    scripts/plot_figures.py plant results/fig7-fig9-plant/results.csv -o results
        -> fig7-operation-time.{png,svg}, fig9-mean-velocity.{png,svg}
    scripts/plot_figures.py fd results/fundamental-diagram/results.csv -o results
        -> fundamental-diagram.{png,svg}: flow against density, one curve per control

One marker style per control, as in the paper. Plant curves are the mean over seeds, with
bars from the smallest to the largest seed. Uses Debian's python3-matplotlib.
"""

import argparse
import csv
import pathlib
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONTROLS = [("acc1", "Proposed ACC (I)", "o", "tab:blue"),
            ("acc2", "Proposed ACC (II)", "s", "tab:orange"),
            ("previous", "Previous control", "^", "tab:green")]
LOADS = {"0.3": "light tasks (p = 0.3)", "0.6": "medium tasks (p = 0.6)", "0.9": "heavy tasks (p = 0.9)"}


def read_rows(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f)]
    bad = [r for r in rows if r["status"] != "completed"]
    if bad:
        print(f"plot_figures: warning: {len(bad)} runs did not complete; they are left out", file=sys.stderr)
    return [r for r in rows if r["status"] == "completed"]


def save(fig, out, name):
    out.mkdir(parents=True, exist_ok=True)
    for suffix in ("png", "svg"):
        fig.savefig(out / f"{name}.{suffix}", dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {out / name}.png and .svg")


def curve(axis, rows, x_key, y_of, label_filter=None):
    for control, label, marker, colour in CONTROLS:
        groups = defaultdict(list)
        for r in rows:
            if r["control"] == control and (label_filter is None or label_filter(r)):
                groups[int(r[x_key])].append(y_of(r))
        if not groups:
            continue
        xs = sorted(groups)
        means = [statistics.fmean(groups[x]) for x in xs]
        low = [m - min(groups[x]) for m, x in zip(means, xs)]
        high = [max(groups[x]) - m for m, x in zip(means, xs)]
        spread = any(len(groups[x]) > 1 for x in xs)
        axis.errorbar(xs, means, yerr=[low, high] if spread else None, marker=marker, color=colour, label=label,
                      capsize=3 if spread else 0, linewidth=1.2, markersize=5, markerfacecolor="none")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)


def circuit(rows, out):
    fig, axis = plt.subplots(figsize=(7, 4))
    curve(axis, rows, "circuit.robots", lambda r: float(r["circulating_time"]) / 3600.0)
    axis.set_xlabel("Number of Robots")
    axis.set_ylabel("Circulating time [h]")
    axis.set_xticks(range(1, 21))
    axis.set_title("Fig. 5: circulating time, 200 laps", fontsize=10)
    save(fig, out, "fig5-circulating-time")

    fig, axis = plt.subplots(figsize=(7, 4))
    curve(axis, rows, "circuit.robots", lambda r: float(r["mean_velocity"]))
    axis.set_xlabel("Number of Robots")
    axis.set_ylabel("Average velocity [m/s]")
    axis.set_xticks(range(1, 21))
    axis.set_ylim(0, 2.5)
    axis.set_title("Fig. 8: average velocity in the circuit", fontsize=10)
    save(fig, out, "fig8-mean-velocity")


def plant(rows, out):
    for name, key, label, scale, title in [
            ("fig7-operation-time", "operation_time", "Operation time [h]", 1 / 3600.0, "Fig. 7: operation time"),
            ("fig9-mean-velocity", "mean_velocity", "Average velocity [m/s]", 1.0, "Fig. 9: average velocity")]:
        loads = [p for p in LOADS if any(r["plant.probability"] == p for r in rows)]
        fig, axes = plt.subplots(1, len(loads), figsize=(5 * len(loads), 4), squeeze=False)
        for axis, p in zip(axes[0], loads):
            curve(axis, rows, "plant.robots", lambda r, k=key: float(r[k]) * scale,
                  label_filter=lambda r, p=p: r["plant.probability"] == p)
            axis.set_xlabel("Number of Robots")
            axis.set_xticks(sorted({int(r["plant.robots"]) for r in rows}))
            axis.set_ylabel(label)
            axis.set_title(f"{title}, {LOADS[p]}", fontsize=10)
        save(fig, out, name)


def fundamental_diagram(rows, out, perimeter=120.0):
    fig, axis = plt.subplots(figsize=(7, 4.5))
    markers = "o^sDvP*X"
    controls = list(dict.fromkeys(r["control"] for r in rows))
    for k, control in enumerate(controls):
        points = sorted((int(r["circuit.robots"]), float(r["mean_velocity"])) for r in rows if r["control"] == control)
        density = [n / (perimeter / 1000.0) for n, _ in points]               # robots per km
        flow = [d * v * 3.6 for d, (_, v) in zip(density, points)]             # robots per hour
        label = next((name for c, name, _, _ in CONTROLS if c == control), control)
        axis.plot(density, flow, marker=markers[k % len(markers)], label=label, linewidth=1.2, markersize=5,
                  markerfacecolor="none")
    axis.set_xlabel("Density [robots/km]")
    axis.set_ylabel("Flow [robots/h]")
    axis.set_title(f"Fundamental diagram, {perimeter:.0f} m circuit (runs that failed are left out)", fontsize=10)
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    save(fig, out, "fundamental-diagram")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kind", choices=["circuit", "plant", "fd"])
    parser.add_argument("results", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("results"))
    args = parser.parse_args()
    if not args.results.is_file():
        sys.exit(f"plot_figures: error: {args.results}: no such results file")
    rows = read_rows(args.results)
    {"circuit": circuit, "plant": plant, "fd": fundamental_diagram}[args.kind](rows, args.output)


if __name__ == "__main__":
    main()
