#!/usr/bin/python3
"""The one-AV ring (experiments/stern-ring/) before and after the AV's switch, from run outputs.

For each run directory (its summary.json and trajectories.csv) it finds the fleet that
switches from SUMO's human model to a law (`human_until`) and measures the whole flow (every
vehicle) in two windows of equal length: before the switch, [warm-up, human_until], and at the
end of the run, the same length up to its last row (the AV's law has had the time between to
settle the ring). The metrics are `jamlab analyze --from --until`'s (docs/file-formats.md) over
each window, with the run's own loop and --braking:

- speed s.d.: the standard deviation of every vehicle's speed over the window's rows [m/s];
- braking events: a vehicle starting to decelerate harder than --braking [m/s²], counted once
  per braking;
- throughput: vehicles passing s = 0, per hour [vehicles/h].

    scripts/stern_ring.py runs/stern-ring-acc1 runs/stern-ring-acc2 ...      # prints a table
    scripts/stern_ring.py --json DIR...                                       # the numbers as JSON
    scripts/stern_ring.py --docs docs DIR...   # (re)writes the section in docs/comparison.md

jamlab is build/src/jamlab of this checkout unless --jamlab names another. scripts/run-stern-ring
runs the presets and calls this with --docs.
"""

import argparse
import json
import pathlib
import sys

from jamlab_files import FileProblem, analyze, read_summary, read_trajectory

MARKER = "<!-- one-AV ring: written by scripts/stern_ring.py -->"


def switching_fleet(configuration):
    for fleet in configuration.get("fleet", []):
        if "human_until" in fleet:
            return fleet
    raise SystemExit("stern_ring: no fleet switches from a human model to a law (human_until) in this run")


def window_metrics(jamlab, trajectory, start, end, braking):
    """The whole flow's metrics over [start, end] s, by `jamlab analyze`."""
    m = analyze(jamlab, trajectory, start, end, ["--braking", braking])
    return {"speed_mean": m["mean_speed"], "speed_sd": m["speed_stddev"], "braking_events": m["braking_events"],
            "throughput": m["throughput"]}


def measure(jamlab, directory, warm_up, braking):
    summary = read_summary(directory)
    configuration = summary["configuration"]
    fleet = switching_fleet(configuration)
    switch = fleet["human_until"]
    trajectory = directory / "trajectories.csv"
    last_time = max(float(row["time"]) for row in read_trajectory(trajectory)[1])
    length = switch - warm_up
    if length <= 0 or last_time - length < switch:
        raise SystemExit(f"stern_ring: {directory}: the run ({last_time} s) is too short for two windows of "
                         f"{length} s around the switch at {switch} s")
    control = fleet["control"]
    if control.startswith("plugin:"):
        control = "plugin " + pathlib.Path(control[len("plugin:"):]).stem
    if control.startswith("python:"):
        script, class_name = control[len("python:"):].rsplit(":", 1)
        control = f"python {pathlib.Path(script).stem}:{class_name}"
    law = fleet.get("law", {})
    # A law of many parameters (a trained policy's weights) is named by their number: its preset holds them.
    parameters = (f"{len(law)} parameters, in the preset" if len(law) > 6 else
                  ", ".join(f"{k} = {v:g}" if isinstance(v, (int, float)) else f"{k} = {v}" for k, v in law.items()))
    others = sorted({f["control"] for f in configuration["fleet"] if f is not fleet})
    return {"run": directory.name, "controller": control + (f" ({parameters})" if parameters else ""),
            "note": preset_note(summary["experiment"]),
            "human_model": fleet["human_model"], "others": others, "switch": switch, "windows": [warm_up, switch,
            last_time - length, last_time], "status": summary["results"]["status"],
            "collisions": summary["results"]["collisions"],
            "before": window_metrics(jamlab, trajectory, warm_up, switch, braking),
            "after": window_metrics(jamlab, trajectory, last_time - length, last_time, braking)}


def preset_note(experiment):
    """What a preset says of itself for this comparison: its comment lines from one starting
    `# comparison:` to the next blank comment (how a trained controller was trained, say)."""
    path = pathlib.Path(experiment)
    if not path.is_file():
        return ""
    note, inside = [], False
    for line in path.read_text().splitlines():
        text = line[1:].strip() if line.startswith("#") else None
        if text is not None and text.startswith("comparison:"):
            inside, text = True, text[len("comparison:"):].strip()
        if inside and not text:
            break
        if inside:
            note.append(text)
    return " ".join(note)


def table(results, braking):
    lines = ["| preset | AV's controller | speed s.d. before → after [m/s] | change | mean speed before → after [m/s] "
             f"| braking events (> {braking:g} m/s²) before → after | throughput before → after [vehicles/h] | "
             "collisions |",
             "|---|---|---|---|---|---|---|---|"]
    for r in results:
        b, a = r["before"], r["after"]
        change = 100.0 * (a["speed_sd"] - b["speed_sd"]) / b["speed_sd"]
        lines.append(f"| {r['run']} | {r['controller']} | {b['speed_sd']:.2f} → {a['speed_sd']:.2f} | {change:+.0f} % | "
                     f"{b['speed_mean']:.2f} → {a['speed_mean']:.2f} | "
                     f"{b['braking_events']} → {a['braking_events']} | {b['throughput']:.0f} → {a['throughput']:.0f} | "
                     f"{r['collisions']} |")
    return lines


def section(results, braking, warm_up):
    first = results[0]
    start, switch, end_start, end = first["windows"]
    out = [MARKER, "## The one-AV ring of Stern et al. (2018): 22 cars on 260 m, one AV switched on\n",
           f"Generated by `scripts/run-stern-ring` (`scripts/stern_ring.py`) from the presets in `experiments/stern-ring/`: "
           f"the human drivers driven by {', '.join(first['others'])}, one AV driven by {first['human_model']} until "
           f"{switch:g} s and by its controller after it. Whole flow (all 22 cars), before the switch [{start:g}, "
           f"{switch:g}] s against the end of the run [{end_start:g}, {end:g}] s (windows of equal length, the "
           f"first {warm_up:g} s left out as the start from rest). A braking event is a car starting to decelerate "
           f"harder than {braking:g} m/s²; the metrics are `jamlab analyze --from --until`'s over each window.\n"]
    out += table(results, braking)
    out.append("")
    for r in results:
        if r["note"]:
            out.append(f"- {r['run']}: {r['note']}")
    if any(r["note"] for r in results):
        out.append("")
    out.append("In the field (Stern et al. 2018: 21 human drivers and one AV on a 260 m ring, the AV driving as a "
               "human first and then by FollowerStopper or PI with saturation) the waves formed by themselves at "
               "0 to about 8 m/s, and once the AV's controller was on the standard deviation of the speed of all "
               "vehicles fell by up to about 80 %, with far fewer braking events and a better fuel economy. Here a "
               "change below 0 % is a smaller spread; the paper's robot laws (previous, acc1, acc2) are not made "
               "for a car among human drivers and are shown for comparison.")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", type=pathlib.Path, help="run directories")
    parser.add_argument("--warm-up", type=float, default=60.0, help="s left out at the start (default 60)")
    parser.add_argument("--braking", type=float, default=1.0, help="m/s², deceleration of a braking event (default 1)")
    parser.add_argument("--json", action="store_true", help="print the numbers as JSON")
    parser.add_argument("--docs", type=pathlib.Path, help="(re)write the section in DOCS/comparison.md")
    parser.add_argument("--jamlab", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parent.parent / "build" / "src" / "jamlab",
                        help="the jamlab binary (default: build/src/jamlab of this checkout)")
    args = parser.parse_args()
    try:
        results = [measure(args.jamlab, run, args.warm_up, args.braking) for run in args.runs]
    except FileProblem as problem:
        raise SystemExit(f"stern_ring: {problem}") from None
    if args.json:
        print(json.dumps(results, indent=2))
    elif args.docs:
        path = args.docs / "comparison.md"
        text = path.read_text() if path.exists() else ""
        kept = text.split(MARKER)[0].rstrip("\n")
        path.write_text((kept + "\n\n" if kept else "") + "\n".join(section(results, args.braking, args.warm_up)) + "\n")
        print(f"wrote {path}")
    else:
        print("\n".join(table(results, args.braking)))


if __name__ == "__main__":
    sys.exit(main())
