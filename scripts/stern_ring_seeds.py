#!/usr/bin/python3
"""The one-AV ring's controllers over several seeds: runs each preset once per seed and prints
a Markdown table, one row a seed, of the whole flow's speed s.d. before and after the AV's
switch for each preset, beside its mean speed, braking events and collisions after it (the
metrics and windows of scripts/stern_ring.py, which measures each run).

    scripts/stern_ring_seeds.py --seeds 1-15 experiments/stern-ring/follower-stopper.toml \\
        experiments/stern-ring/ars.toml                      # the table of docs/python.md

Each run goes to OUT/<preset>-<seed> (`jamlab run <preset> --set seed=<seed>`); a run that
fails with collisions is measured as it is, one that cannot start stops the script.
"""

import argparse
import pathlib
import subprocess
import sys

from jamlab_files import FileProblem
from stern_ring import measure


def seed_list(text):
    """'1-15', '2,3,7' or '1-3,9' as the list of seeds."""
    seeds = []
    for part in text.split(","):
        first, _, last = part.partition("-")
        try:
            low, high = int(first), int(last or first)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}' is not a list of seeds (1-15, 2,3,7)") from None
        if low > high:
            raise argparse.ArgumentTypeError(f"'{part}': an empty range of seeds")
        seeds += range(low, high + 1)
    return seeds


def run(jamlab, preset, seed, out):
    """Runs preset on seed into out; exit 1 (a failed run, collisions say) still leaves its files."""
    status = subprocess.run([str(jamlab), "run", str(preset), "--set", f"seed={seed}", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if status.returncode not in (0, 1) or not (out / "summary.json").is_file():
        lines = status.stderr.strip().splitlines()
        raise SystemExit(f"stern_ring_seeds: {preset} on seed {seed} did not run: "
                         f"{lines[-1] if lines else f'exit {status.returncode}'}")


def table(names, rows):
    head = ["seed", "speed s.d. before [m/s]"] + [f"{n}: after [m/s], change" for n in names]
    head += [f"mean speed after [m/s], {' / '.join(names)}", f"braking events after, {' / '.join(names)}",
             f"collisions, {' / '.join(names)}"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for seed, results in rows:
        before = results[0]["before"]["speed_sd"]
        cells = [str(seed), f"{before:.2f}"]
        for r in results:
            after = r["after"]["speed_sd"]
            cells.append(f"{after:.2f}, {100.0 * (after - before) / before:+.0f} %")
        cells.append(" / ".join(f"{r['after']['speed_mean']:.2f}" for r in results))
        cells.append(" / ".join(str(r["after"]["braking_events"]) for r in results))
        cells.append(" / ".join(str(r["collisions"]) for r in results))
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("presets", nargs="+", type=pathlib.Path, help="experiment files of the one-AV ring")
    parser.add_argument("--seeds", type=seed_list, required=True, help="e.g. 1-15 or 2,3,7")
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/stern-ring-seeds"),
                        help="directory for the runs (default results/stern-ring-seeds)")
    parser.add_argument("--warm-up", type=float, default=60.0, help="s left out at the start (default 60)")
    parser.add_argument("--braking", type=float, default=1.0, help="m/s², deceleration of a braking event (default 1)")
    parser.add_argument("--jamlab", type=pathlib.Path,
                        default=pathlib.Path(__file__).resolve().parent.parent / "build" / "src" / "jamlab",
                        help="the jamlab binary (default: build/src/jamlab of this checkout)")
    args = parser.parse_args()
    for preset in args.presets:
        if not preset.is_file():
            parser.exit(2, f"stern_ring_seeds: {preset}: no such experiment file\n")
    names = [preset.stem for preset in args.presets]
    rows = []
    for seed in args.seeds:
        results = []
        for preset, name in zip(args.presets, names):
            out = args.out / f"{name}-{seed}"
            run(args.jamlab, preset, seed, out)
            try:
                results.append(measure(args.jamlab, out, args.warm_up, args.braking))
            except FileProblem as problem:
                raise SystemExit(f"stern_ring_seeds: {problem}") from None
        rows.append((seed, results))
    print("\n".join(table(names, rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
