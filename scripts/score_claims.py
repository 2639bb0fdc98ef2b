#!/usr/bin/python3
"""Scores the paper's circuit claims S1-S7, read strictly from its sentences, on `jamlab sweep`
outputs, per combination and seed.

    scripts/score_claims.py SWEEP_DIR [SWEEP_DIR ...] [--json OUT.json] [--markdown OUT.md] [--jamlab PATH] [-j JOBS]

A SWEEP_DIR is what `jamlab sweep` wrote: results.csv (the sweep's axis columns, then
`status` and the summary columns, the last column `run` naming the run directory) and the
run directories. The axes `control` (previous, acc1, acc2) and `circuit.robots` are required;
`seed` is an axis too unless the sweep has one seed only (a deterministic reading). The
values of every other axis make a combination (a candidate option set), and each sweep
directory's combinations are scored on their own. A combination needs every control at
every robot count for every seed. The claims are the paper's, so their robot counts are the
paper's (1-20 robots); a claim whose counts the sweep lacks is not met. The 20-robot runs
must keep trajectories.csv over the first WINDOW_END seconds (a robot may enter late: it
has no rows before). Congestions are jamlab's own (`jamlab analyze --json`), with the
definition of CONGESTION_SIZE below.

Each claim is true or false per seed; a claim that uses a run that did not complete is false
for that seed; a claim is met when most seeds meet it. The score of a combination is the sum
over claims of the fraction of seeds meeting it; combinations are ranked by the claims met
in a majority of seeds, then by score, and any combination with a collision is marked and
ranked last. Every definition and tolerance is a named constant in claims_definitions.py,
written down with the paper's sentence it scores (CLAIMS) before any result was looked at.

Prints a compact table; --json writes everything, --markdown a report section. Bad input:
one line on stderr, exit 2, nothing written. Uses python3 and numpy only.

This file is the command; the modules beside it do one job each: claims_definitions.py (the
constants and CLAIMS), claims_sweep.py (reading a sweep), claims_dense_runs.py (what the jam
claims read of the 20-robot runs), claims_rules.py (the seven rules, the score and the ranking)
and claims_report.py (the table and the report section).
"""

import argparse
import json
import pathlib
import sys

from claims_definitions import CLAIM_NAMES, CLAIMS, THRESHOLDS
from claims_dense_runs import analyze_dense_runs
from claims_report import markdown, text_table, write_whole
from claims_rules import rank, score_combination
from claims_sweep import InputProblem, read_sweep

# Besides the command, what others import from here (experiments/fit/paper-mechanism/claims.py,
# scripts/make_report.py): the names kept from before the scorer was split into modules.
__all__ = ["CLAIMS", "CLAIM_NAMES", "THRESHOLDS", "InputProblem", "analyze_dense_runs", "default_jamlab", "main",
           "markdown", "rank", "read_sweep", "score_combination", "text_table"]


def default_jamlab():
    return pathlib.Path(__file__).resolve().parent.parent / "build" / "src" / "jamlab"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweeps", nargs="+", type=pathlib.Path, metavar="SWEEP_DIR")
    parser.add_argument("--json", type=pathlib.Path, metavar="OUT.json", help="write every score and quantity")
    parser.add_argument("--markdown", type=pathlib.Path, metavar="OUT.md", help="write a report section")
    parser.add_argument("--jamlab", type=pathlib.Path, default=default_jamlab(),
                        help="the jamlab binary for `analyze` (default: build/src/jamlab of this checkout)")
    parser.add_argument("-j", "--jobs", type=int, default=2, help="20-robot runs read and analyzed at once (default 2)")
    args = parser.parse_args()
    if args.jobs < 1:
        parser.error("--jobs must be at least 1")
    try:
        if not (args.jamlab.is_file() and args.jamlab.stat().st_mode & 0o111):
            raise InputProblem(f"{args.jamlab}: no jamlab binary there (build it, or pass --jamlab)")
        repeated = [d for k, d in enumerate(args.sweeps) if d.resolve() in (e.resolve() for e in args.sweeps[:k])]
        if repeated:
            raise InputProblem(f"{repeated[0]}: given twice")
        combinations = [c for directory in args.sweeps for c in read_sweep(directory)]
        analyze_dense_runs(args.jamlab, combinations, args.jobs)
        scored = rank([score_combination(*c) for c in combinations])
    except InputProblem as problem:
        print(f"score_claims: {problem}", file=sys.stderr)
        return 2
    report = {"claims": {c: {"paper": s, "definition": d} for c, (s, d) in CLAIMS.items()},
              "thresholds": THRESHOLDS, "combinations": scored}
    if args.json:
        write_whole(args.json, json.dumps(report, indent=2) + "\n")
    if args.markdown:
        write_whole(args.markdown, markdown(scored))
    print(text_table(scored), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
