#!/usr/bin/python3
"""Sets circuit runs beside the numbers the paper states in its text (docs/model.md).

    scripts/compare_paper.py RUN_DIR [RUN_DIR ...] [-o results/circuit-comparison.md]

Prints a Markdown table and writes it to the output file.
"""

import argparse
import pathlib

from jamlab_files import read_summary

# Section IV-B: mean velocity of the 20 robots [m/s].
PAPER_MEAN_VELOCITY_20 = {"previous": 0.21, "acc1": 0.89, "acc2": 0.75}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=pathlib.Path)
    parser.add_argument("-o", "--output", type=pathlib.Path, default=pathlib.Path("results/circuit-comparison.md"))
    args = parser.parse_args()

    lines = [
        "| control | robots | laps | circulating time [h] | mean velocity [m/s] | paper's mean velocity [m/s] | stopped fraction | collisions |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for run in args.runs:
        summary = read_summary(run)
        config, results = summary["configuration"], summary["results"]
        # A fleet run: what drove each group (its configuration has no top-level control).
        control = config.get("control") or ", ".join(f"{f['name']} {f['control']}" for f in config["fleet"])
        robots = config["circuit"]["robots"]
        paper = PAPER_MEAN_VELOCITY_20.get(control) if robots == 20 else None
        # None where the run's duration cut it short of its laps: no circulating time to show
        hours = "" if results["circulating_time"] is None else f"{results['circulating_time'] / 3600:.2f}"
        lines.append(
            f"| {control} | {robots} | {config['circuit']['laps']} | {hours} | "
            f"{results['mean_velocity']:.3f} | {'' if paper is None else f'{paper:.2f}'} | "
            f"{results['stopped_fraction']:.3f} | {results['collisions']} |")
    table = "\n".join(lines) + "\n"
    print(table, end="")
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(table)


if __name__ == "__main__":
    main()
