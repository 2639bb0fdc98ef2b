#!/usr/bin/python3
"""Time-space diagrams of circuit runs, in the form of the paper's Fig. 6.

Each panel shows every robot's position on the loop against time, wrapping 120 -> 0 m,
coloured by speed; a stopped robot draws a flat line. One panel per run directory.

    scripts/plot_tracks.py RUN_DIR [RUN_DIR ...] -o results/fig6-tracks [--until 1000]

writes results/fig6-tracks.png and .svg. Uses Debian's python3-matplotlib (hence
/usr/bin/python3 rather than whatever python3 comes first on PATH).
"""

import argparse
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"previous": "Previous control", "acc1": "Proposed ACC (I)", "acc2": "Proposed ACC (II)"}


def read_run(run_dir, until):
    summary = json.loads((run_dir / "summary.json").read_text())
    times, positions, speeds = [], [], []
    with open(run_dir / "trajectories.csv", newline="") as f:
        for row in csv.DictReader(f):
            t = float(row["time"])
            if t > until:
                break
            times.append(t)
            positions.append(float(row["s"]))
            speeds.append(float(row["speed"]))
    return summary, times, positions, speeds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=pathlib.Path, help="run directories")
    parser.add_argument("-o", "--output", required=True, type=pathlib.Path, help="output path without extension")
    parser.add_argument("--until", type=float, default=1000.0, help="last time shown [s]")
    args = parser.parse_args()

    for run in args.runs:
        if not (run / "trajectories.csv").is_file():
            sys.exit(f"plot_tracks: error: {run}: no trajectories.csv (was the trajectory switched off?)")

    fig, axes = plt.subplots(len(args.runs), 1, figsize=(10, 3.2 * len(args.runs)), sharex=True, squeeze=False)
    scatter = None
    for axis, run in zip(axes[:, 0], args.runs):
        summary, times, positions, speeds = read_run(run, args.until)
        config = summary["configuration"]
        limit = config["robot"]["speed_limit"]
        scatter = axis.scatter(times, positions, c=speeds, s=0.6, cmap="viridis", vmin=0.0, vmax=limit,
                               rasterized=True)
        control = config["control"]
        axis.set_title(f"{LABELS.get(control, control)}: {config['circuit']['robots']} robots, "
                       f"mean velocity {summary['results']['mean_velocity']:.2f} m/s", fontsize=10)
        axis.set_ylim(0, config["circuit"]["perimeter"])
        axis.set_ylabel("Position on loop [m]")
        axis.set_xlim(0, args.until)
    axes[-1, 0].set_xlabel("Time [s]")
    fig.colorbar(scatter, ax=axes[:, 0].tolist(), label="Speed [m/s]", shrink=0.8)

    args.output.parent.mkdir(parents=True, exist_ok=True)
    for suffix in (".png", ".svg"):
        fig.savefig(args.output.with_suffix(suffix), dpi=130)
    print(f"wrote {args.output.with_suffix('.png')} and .svg")


if __name__ == "__main__":
    main()
