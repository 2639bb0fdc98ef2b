#!/usr/bin/python3
"""Scores the paper's plant claims (IV-C on Fig. 7, IV-D on Fig. 9), one per sentence, strictly,
on a `jamlab sweep` of the plant.

    scripts/score_plant.py SWEEP_DIR [--json OUT.json] [--markdown OUT.md]

SWEEP_DIR's results.csv needs the axes `plant.probability` (0.3 light, 0.6 medium, 0.9 heavy
tasks), `control` (previous, acc1, acc2), `plant.robots` and `seed`, and the columns `status`,
`operation_time` and `mean_velocity`. Each claim names the loads and robot counts it reads (the
paper's: 2-20 robots by 2); a claim whose load or counts the sweep lacks, or that reads a run
that did not complete, is not met.

"A shorter / faster than B at N" is tested across the seeds, paired (seed k of A against seed k
of B, same tasks and stop times): a one-sided paired t-test of the per-seed differences at
significance PAIRED_ALPHA (scipy.stats.ttest_rel), so an advantage within the seeds' noise does
not count; every difference of one sign with no spread counts, none at all does not. The
claims about one control's own curve (rising, falling) and about similar velocities read the
means over the seeds, as the paper's figure does. The paper's one named exception, 12 robots
with heavy tasks, is the only exception any claim allows. Every definition and tolerance is a
named constant here, written down with its sentence (CLAIMS) before any result was looked at.

Bad input: one line on stderr, exit 2, nothing written.
"""

import argparse
import json
import math
import pathlib
import statistics
import sys

from scipy import stats

from jamlab_files import FileProblem, read_results

CONTROLS = ("previous", "acc1", "acc2")
NAMES = {"previous": "previous", "acc1": "ACC (I)", "acc2": "ACC (II)"}
REQUIRED = ("plant.probability", "control", "plant.robots", "seed", "status", "operation_time", "mean_velocity")
LOADS = {"light": 0.3, "medium": 0.6, "heavy": 0.9}
COUNTS = tuple(range(2, 21, 2))  # the paper's robot counts
PAIRED_ALPHA = 0.05  # one-sided paired t-test over the seeds at one robot count
SIMILAR = 0.05  # "similar", "almost the same": (max - min) / max of mean velocities at most this
EXCEPTION = ("heavy", 12)  # "except for the system with 12 robot" (heavy tasks), the paper's only one

CLAIMS = {
    "P1": ("IV-C: \"When the tasks were light ... the system with the use of the two ACCs finished the operation "
           "earlier than of the previous control as the number of robots increased, especially more than 4 robots\"",
           "light, N = 6-20: ACC (I) and ACC (II) each shorter than previous (paired)"),
    "P2": ("IV-C: \"For the medium tasks, while the operation time of the system with the previous control was "
           "worsened when the number of robots was more than 10, the two ACCs shortened the operation time up to 12 "
           "robots.\"",
           "medium: previous's mean time at every N = 12-20 above its time at 10; each ACC's mean time falls at every "
           "step from 2 to 12 robots"),
    "P3": ("IV-C: \"For more than 14 robots, although the operation time was increased, it was still better than the "
           "one obtained by applying the previous control\"",
           "medium, N = 16-20: each ACC's mean time above its shortest at N <= 14, and each ACC shorter than previous "
           "(paired)"),
    "P4": ("IV-C: \"For the heavy tasks, except for the system with 12 robot, ACC (I) shortened the operation time "
           "compared to others\"",
           "heavy, every N but 12: ACC (I) shorter than previous and than ACC (II) (paired)"),
    "P5": ("IV-C: \"These results indicate that, after the congestion occurred around stations, the two ACCs were "
           "more effective than the previous control.\"",
           "every load, N = 20 (congested in any reading): ACC (I) and ACC (II) each shorter than previous (paired)"),
    "P6": ("IV-C: \"Especially, ACC (I) improved the throughput most effectively regardless of the light, medium, or "
           "heavy tasks\"",
           "every load and N but (heavy, 12): ACC (I) shorter than previous and than ACC (II) (paired)"),
    "P7": ("IV-D: \"For the light tasks, we can see the effectiveness of ACC (I) in Fig. 9(a). The average velocity "
           "was, therefore, the highest.\"",
           "light, every N: ACC (I)'s mean velocity above previous's and ACC (II)'s (paired)"),
    "P8": ("IV-D: \"while the average velocity with the use of ACC (II) was similar to that of previous control (see "
           "Fig. 9(a))\"",
           f"light, every N: ACC (II)'s and previous's mean velocities within {SIMILAR:.0%} ((max - min) / max)"),
    "P9": ("IV-D: \"For the higher degree of a bottleneck, in Fig. 9(b), the average velocity with the use of ACC (I) "
           "was a slightly-high; thus, in Fig. 7(b), ACC (I) resulted in the most efficient system.\"",
           "medium, every N: ACC (I)'s mean velocity above both others' (paired), and its time shorter than both "
           "others' (paired)"),
    "P10": ("IV-D: \"In Fig. 9(c), finally, the three average velocities were almost the same.\"",
            f"heavy, every N: the three mean velocities within {SIMILAR:.0%} ((max - min) / max)"),
}


class BadInput(Exception):
    pass


def read_rows(sweep):
    path = sweep / "results.csv"
    if not path.is_file():
        raise BadInput(f"{path}: no such file (not a jamlab sweep directory)")
    try:
        rows = read_results(path)[1]
    except FileProblem as problem:
        raise BadInput(str(problem)) from None
    if not rows:
        raise BadInput(f"{path}: no runs")
    missing = [c for c in REQUIRED if c not in rows[0]]
    if missing:
        raise BadInput(f"{path}: missing column(s) {', '.join(missing)} (the sweep must vary "
                       "plant.probability, control, plant.robots and seed)")
    unknown = sorted({r["control"] for r in rows} - set(CONTROLS))
    if unknown:
        raise BadInput(f"{path}: control(s) {', '.join(unknown)} are not previous, acc1 or acc2")
    return rows


def measurements(rows):
    """{(load probability, robots, control): {seed: (operation time [s], mean velocity [m/s]) or None}}."""
    runs = {}
    for line, r in enumerate(rows, start=2):
        try:
            key = (float(r["plant.probability"]), int(r["plant.robots"]), r["control"])
            seed = int(r["seed"])
            values = (float(r["operation_time"]), float(r["mean_velocity"])) if r["status"] == "completed" else None
        except ValueError:
            raise BadInput(f"results.csv:{line}: not a number where one belongs") from None
        if values is not None and not all(math.isfinite(x) for x in values):
            raise BadInput(f"results.csv:{line}: a non-finite operation time or velocity")
        if seed in runs.setdefault(key, {}):
            raise BadInput(f"results.csv:{line}: a second run of {key[2]}, {key[1]} robots, p = {key[0]}, seed {seed}")
        runs[key][seed] = values
    return runs


class Missing(Exception):
    """A claim reads a run the sweep lacks or that did not complete: the claim is not met."""


class Plant:
    """The sweep's runs, read per load, robot count and control."""

    def __init__(self, runs):
        self.runs = runs
        self.seeds = sorted({s for by_seed in runs.values() for s in by_seed})

    def values(self, load, n, control, which):
        by_seed = self.runs.get((LOADS[load], n, control))
        if by_seed is None:
            raise Missing(f"no {NAMES[control]} runs at {n} robots, {load} tasks")
        if sorted(by_seed) != self.seeds or None in by_seed.values():
            raise Missing(f"{NAMES[control]} at {n} robots, {load} tasks: a run not completed or a seed missing")
        return [by_seed[s][0 if which == "time" else 1] for s in self.seeds]

    def mean(self, load, n, control, which):
        return statistics.fmean(self.values(load, n, control, which))

    def better(self, load, n, a, b, which):
        """a shorter (time) or faster (velocity) than b at n: the paired one-sided test; (bool, p)."""
        x, y = self.values(load, n, a, which), self.values(load, n, b, which)
        differences = [(q - p) if which == "time" else (p - q) for p, q in zip(x, y)]  # > 0: a better
        if len(set(differences)) == 1:  # no spread: decided by the sign alone
            return differences[0] > 0.0, 0.0 if differences[0] > 0.0 else 1.0
        p = float(stats.ttest_rel(differences, [0.0] * len(differences), alternative="greater").pvalue)
        return p < PAIRED_ALPHA, p


def counts(first=2, last=20, skip=None):
    return [n for n in COUNTS if first <= n <= last and n != skip]


def judge(plant, claim):
    """(met, reason) of one claim."""
    failures = []

    def better(load, n, a, b, which="time"):
        ok, p = plant.better(load, n, a, b, which)
        if not ok:
            word = "shorter" if which == "time" else "faster"
            failures.append(f"{NAMES[a]} not {word} than {NAMES[b]} at {n} ({load}, p = {p:.2g})")

    def similar(load, n, controls):
        v = [plant.mean(load, n, c, "velocity") for c in controls]
        spread = (max(v) - min(v)) / max(v) if max(v) > 0.0 else 0.0
        if spread > SIMILAR + 1e-12:
            failures.append(f"spread {spread:.1%} at {n} ({load})")

    if claim == "P1":
        for n in counts(6):
            for acc in ("acc1", "acc2"):
                better("light", n, acc, "previous")
    elif claim == "P2":
        at10 = plant.mean("medium", 10, "previous", "time")
        for n in counts(12):
            if not plant.mean("medium", n, "previous", "time") > at10:
                failures.append(f"previous not above its 10-robot time at {n}")
        for acc in ("acc1", "acc2"):
            for n in counts(4, 12):
                if not plant.mean("medium", n, acc, "time") < plant.mean("medium", n - 2, acc, "time"):
                    failures.append(f"{NAMES[acc]} not shorter at {n} than at {n - 2}")
    elif claim == "P3":
        for acc in ("acc1", "acc2"):
            best = min(plant.mean("medium", n, acc, "time") for n in counts(2, 14))
            for n in counts(16):
                if not plant.mean("medium", n, acc, "time") > best:
                    failures.append(f"{NAMES[acc]} not above its shortest (N <= 14) at {n}")
                better("medium", n, acc, "previous")
    elif claim == "P4":
        for n in counts(skip=EXCEPTION[1]):
            for other in ("previous", "acc2"):
                better("heavy", n, "acc1", other)
    elif claim == "P5":
        for load in LOADS:
            for acc in ("acc1", "acc2"):
                better(load, 20, acc, "previous")
    elif claim == "P6":
        for load in LOADS:
            for n in counts(skip=EXCEPTION[1] if load == EXCEPTION[0] else None):
                for other in ("previous", "acc2"):
                    better(load, n, "acc1", other)
    elif claim == "P7":
        for n in counts():
            for other in ("previous", "acc2"):
                better("light", n, "acc1", other, "velocity")
    elif claim == "P8":
        for n in counts():
            similar("light", n, ("previous", "acc2"))
    elif claim == "P9":
        for n in counts():
            for other in ("previous", "acc2"):
                better("medium", n, "acc1", other, "velocity")
                better("medium", n, "acc1", other, "time")
    elif claim == "P10":
        for n in counts():
            similar("heavy", n, CONTROLS)
    if failures:
        more = f" (and {len(failures) - 3} more)" if len(failures) > 3 else ""
        return False, "; ".join(failures[:3]) + more
    return True, "holds at every robot count it reads"


def score(rows):
    plant = Plant(measurements(rows))
    claims = {}
    for claim in CLAIMS:
        try:
            met, reason = judge(plant, claim)
        except Missing as missing:
            met, reason = False, str(missing)
        claims[claim] = {"met": met, "reason": reason}
    means = {}
    for (p, n, control), by_seed in sorted(plant.runs.items()):
        done = [v for v in by_seed.values() if v is not None]
        means.setdefault(str(p), {}).setdefault(str(n), {})[control] = {
            "operation_time": statistics.fmean(v[0] for v in done) if done else None,
            "mean_velocity": statistics.fmean(v[1] for v in done) if done else None,
            "completed": len(done), "runs": len(by_seed)}
    return {"paired_alpha": PAIRED_ALPHA, "similar": SIMILAR, "exception": EXCEPTION, "seeds": plant.seeds,
            "claims": claims, "claims_met": sum(c["met"] for c in claims.values()), "means": means,
            "not_completed": sum(v is None for by_seed in plant.runs.values() for v in by_seed.values())}


def definitions_markdown():
    lines = ["| claim | the paper | met when |", "|---|---|---|"]
    lines += [f"| **{c}** | {sentence} | {definition} |" for c, (sentence, definition) in CLAIMS.items()]
    return "\n".join(lines) + "\n"


def markdown(result):
    lines = ["| claim | met | why |", "|---|---|---|"]
    for claim, r in result["claims"].items():
        lines.append(f"| {claim} | {'**yes**' if r['met'] else 'no'} | {r['reason']} |")
    lines += ["", f"{result['claims_met']} of {len(CLAIMS)} plant claims met over seeds "
              f"{', '.join(map(str, result['seeds']))} (paired one-sided t-test at {PAIRED_ALPHA:g}; "
              f"{result['not_completed']} runs not completed)."]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=pathlib.Path)
    parser.add_argument("--json", type=pathlib.Path)
    parser.add_argument("--markdown", type=pathlib.Path)
    args = parser.parse_args()
    try:
        result = score(read_rows(args.sweep))
    except BadInput as error:
        print(f"score_plant: {error}", file=sys.stderr)
        return 2
    result["definitions"] = {c: {"paper": s, "definition": d} for c, (s, d) in CLAIMS.items()}
    table = markdown(result)
    print(table, end="")
    for path, text in ((args.json, json.dumps(result, indent=2) + "\n"), (args.markdown, table)):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            temporary = path.with_name(path.name + ".partial")
            temporary.write_text(text)
            temporary.replace(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
