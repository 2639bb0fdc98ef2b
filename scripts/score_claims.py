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
ranked last. Every definition and tolerance is a named constant here, written down with the
paper's sentence it scores (CLAIMS) before any result was looked at.

Prints a compact table; --json writes everything, --markdown a report section. Bad input:
one line on stderr, exit 2, nothing written. Uses python3 and numpy only.
"""

import argparse
import concurrent.futures
import json
import math
import pathlib
import sys

import numpy as np

import jamlab_files
from jamlab_files import FileProblem

CONTROLS = ("previous", "acc1", "acc2")
REQUIRED_AXES = ("control", "circuit.robots")
REQUIRED_COLUMNS = ("status", "mean_velocity", "collisions", "run")
ONE_SEED = "-"  # the label of the one seed of a sweep without a seed axis

# S1 (IV-D): at every N in EQUAL_COUNTS, (max - min) / max of the three mean velocities <= EQUAL_SPREAD.
EQUAL_COUNTS = range(1, 7)
EQUAL_SPREAD = 0.01
# S2 (IV-D): at >= LOWEST_MAJORITY of the N in LOWEST_COUNTS, v_acc2 < (1 - LOWEST_MARGIN) min(v_prev, v_acc1).
LOWEST_COUNTS = range(7, 13)
LOWEST_MARGIN = 0.01
LOWEST_MAJORITY = 4
# S3 (IV-B, IV-D): the breakdown count N_b is the smallest N from which v_prev < BROKEN_RATIO v_acc1 at every
# N up to DENSE_ROBOTS; met when N_b lies in BREAKDOWN_RANGE and both ACCs are faster than the previous control
# at every N >= N_b. Scored over BREAKDOWN_COUNTS (N_b >= 12 needs 11 to be there and not broken down).
BROKEN_RATIO = 0.8
BREAKDOWN_RANGE = (12, 15)
DENSE_ROBOTS = 20
BREAKDOWN_COUNTS = range(BREAKDOWN_RANGE[0] - 1, DENSE_ROBOTS + 1)
# S4 (IV-B): at DENSE_ROBOTS, v_prev < v_acc2 < v_acc1, each within DENSE_TOLERANCE (relative) of the paper's.
PAPER_DENSE_VELOCITY = {"previous": 0.21, "acc1": 0.89, "acc2": 0.75}  # m/s
DENSE_TOLERANCE = 0.10
# The jam claims read the 20-robot runs' first WINDOW_END s (Fig. 6). A congestion is at least
# CONGESTION_SIZE robots stopped together: `jamlab analyze` clusters of robots slower than the run's
# damper.stopped_speed, neighbours within the run's jam.cluster_gap, counted from their first step
# (minimum duration 0).
WINDOW_END = 1000.0  # s
CONGESTION_SIZE = 3  # robots
# S5 (IV-B): the previous control's first congestion appears within JAM_START_RANGE, after a flow in which no
# robot that had moved stopped and moved again (the robots forming it stop before t_jam and stand to t_jam); a
# congestion is
# there in every window of PERSIST_WINDOW s from then to WINDOW_END; its front moves at JAM_FRONT_SPEED
# +- JAM_FRONT_TOLERANCE m/s (analyze's duration-weighted front speed; negative = upstream).
JAM_START_RANGE = (100.0, 300.0)  # s
PERSIST_WINDOW = 20.0  # s
JAM_FRONT_SPEED = -0.2  # m/s
JAM_FRONT_TOLERANCE = 0.1  # m/s
# S6 (IV-B): ACC (I) has a congestion after the start-up; the last one ends within SOLVED_RANGE; no robot is
# stopped after NO_STOP_AFTER (to WINDOW_END); the coefficient of variation of the distances between
# neighbours (front to front around the loop), averaged over the times in SPACING_WINDOW, is at most SPACING_CV.
SOLVED_RANGE = (300.0, 500.0)  # s
NO_STOP_AFTER = 500.0  # s
SPACING_WINDOW = (900.0, 1000.0)  # s
SPACING_CV = 0.05
# S7 (IV-B): ACC (II) has no congestion after the start-up, and its moving-leader damper acts (trajectory
# column damper = MOVING_DAMPER) in at least one robot-step after it.
MOVING_DAMPER = "moving"
# The start-up ends when every robot of the run (circuit.robots) has entered and moved (driven at least
# damper.stopped_speed).
THRESHOLDS = {  # as written into --json
    "equal_counts": list(EQUAL_COUNTS), "equal_spread": EQUAL_SPREAD, "lowest_counts": list(LOWEST_COUNTS),
    "lowest_margin": LOWEST_MARGIN, "lowest_majority": LOWEST_MAJORITY, "broken_ratio": BROKEN_RATIO,
    "breakdown_range": BREAKDOWN_RANGE, "dense_robots": DENSE_ROBOTS, "paper_dense_velocity": PAPER_DENSE_VELOCITY,
    "dense_tolerance": DENSE_TOLERANCE, "window_end": WINDOW_END, "congestion_size": CONGESTION_SIZE,
    "jam_start_range": JAM_START_RANGE, "persist_window": PERSIST_WINDOW, "jam_front_speed": JAM_FRONT_SPEED,
    "jam_front_tolerance": JAM_FRONT_TOLERANCE, "solved_range": SOLVED_RANGE, "no_stop_after": NO_STOP_AFTER,
    "spacing_window": SPACING_WINDOW, "spacing_cv": SPACING_CV, "moving_damper": MOVING_DAMPER,
}
# Each claim: the paper's sentence(s) it scores, and the definition scored (docs/reproduction.md shows both).
CLAIMS = {
    "S1": ("IV-D: \"Up to 6 robots, ... three control techniques resulted in the same average velocities.\"",
           f"at every N = 1-6, (max - min) / max of the three mean velocities <= {EQUAL_SPREAD:.0%}"),
    "S2": ("IV-D: \"After that up to 12 robots, ACC (II) resulted in the lowest average velocity due to the damping "
           "force by the preceding moving robot.\"",
           f"at >= {LOWEST_MAJORITY} of N = 7-12, v_acc2 < (1 - {LOWEST_MARGIN:.0%}) x min(v_prev, v_acc1)"),
    "S3": ("IV-B: \"when the number of robots was more than 12, the robots finished circulating earlier than they "
           "did in the result of the previous control ... the congestion ... emerged spontaneously at the so-called "
           "phase transition point\"; IV-D: \"For more than 12 robots ... the average velocity was drastically "
           "decreased.\"",
           f"N_b = the smallest N from which v_prev < {BROKEN_RATIO:g} x v_acc1 at every N up to {DENSE_ROBOTS}: "
           f"{BREAKDOWN_RANGE[0]} <= N_b <= {BREAKDOWN_RANGE[1]}, and v_acc1 > v_prev and v_acc2 > v_prev at every "
           f"N >= N_b"),
    "S4": ("IV-B: \"The average velocities of the 20 robots were 0.21 (previous control), 0.89 (ACC (I)), and 0.75 "
           "(ACC (II)) [m/s].\"",
           f"at {DENSE_ROBOTS} robots v_prev < v_acc2 < v_acc1, each within +-{DENSE_TOLERANCE:.0%} of 0.21 / 0.89 / "
           f"0.75 m/s"),
    "S5": ("IV-B: \"The previous control resulted in the congestion of the robots around 200 seconds later as shown "
           "in Fig. 6(a); then, the congestion was not solved until the end of the simulation. ... The congestion, "
           "then, moved in the opposite direction at a velocity of 0.2 [m/s] while maintaining its size.\"",
           f"previous, {DENSE_ROBOTS} robots, first {WINDOW_END:g} s: the first congestion (>= {CONGESTION_SIZE} "
           f"robots stopped together) appears at t_jam in [{JAM_START_RANGE[0]:g}, {JAM_START_RANGE[1]:g}] s; before "
           f"t_jam no robot that had moved stopped and moved again (the robots forming it stand from their stop to "
           f"t_jam); a congestion in every {PERSIST_WINDOW:g} s window from t_jam to {WINDOW_END:g} s; its front at "
           f"{JAM_FRONT_SPEED:g} +- {JAM_FRONT_TOLERANCE:g} m/s"),
    "S6": ("IV-B: \"In Fig. 6(b), on the other hand, the proposed ACC (I) solved the congestion around 400 seconds "
           "later; after that, each robot circulated while maintaining equal intervals.\"",
           f"ACC (I), {DENSE_ROBOTS} robots: a congestion after the start-up; the last congestion ends in "
           f"[{SOLVED_RANGE[0]:g}, {SOLVED_RANGE[1]:g}] s; no robot stopped after {NO_STOP_AFTER:g} s (to "
           f"{WINDOW_END:g} s); spacing CV over {SPACING_WINDOW[0]:g}-{SPACING_WINDOW[1]:g} s <= {SPACING_CV:g}"),
    "S7": ("IV-B: \"Fig. 6(c) shows the result with the use of the ACC (II). As can be seen in this figure, the "
           "congestion was not formed. ... In fact, deceleration behavior was sometimes observed\"",
           f"ACC (II), {DENSE_ROBOTS} robots: no congestion after the start-up (every robot entered and moved), to "
           f"{WINDOW_END:g} s; the moving-leader damper acts (damper = {MOVING_DAMPER}) in at least one robot-step "
           f"after it"),
}
CLAIM_NAMES = tuple(CLAIMS)


class InputProblem(Exception):
    """Input the scorer cannot score: one line, exit 2."""


def default_jamlab():
    return pathlib.Path(__file__).resolve().parent.parent / "build" / "src" / "jamlab"


# --- reading a sweep ---------------------------------------------------------------------

def read_sweep(directory):
    """The rows of results.csv, each with its run directory, grouped into combinations."""
    results = directory / "results.csv"
    if not results.is_file():
        raise InputProblem(f"{directory}: no results.csv (not a jamlab sweep directory)")
    try:
        header, rows = jamlab_files.read_results(results)
    except FileProblem as problem:
        raise InputProblem(str(problem)) from None
    axes = header[:header.index("status")]
    for name in REQUIRED_AXES:
        if name not in axes:
            raise InputProblem(f"{results}: no '{name}' axis (the sweep must vary {', '.join(REQUIRED_AXES)})")
    for name in REQUIRED_COLUMNS:
        if name not in header:
            raise InputProblem(f"{results}: no '{name}' column")
    other_axes = [a for a in axes if a not in REQUIRED_AXES + ("seed",)]
    combinations = {}
    for line, row in enumerate(rows, start=2):
        if None in row or None in row.values():  # more cells than the header (under None), or fewer
            cells = len(header) + len(row.get(None, [])) - sum(v is None for k, v in row.items() if k is not None)
            raise InputProblem(f"{results}:{line}: {cells} cells, the header has {len(header)}")
        where = f"{results}:{line}"
        if row["control"] not in CONTROLS:
            raise InputProblem(f"{where}: control '{row['control']}' is none of {', '.join(CONTROLS)}")
        try:
            robots = int(row["circuit.robots"])
        except ValueError:
            raise InputProblem(f"{where}: circuit.robots '{row['circuit.robots']}' is not a whole number") from None
        values = tuple((a, row[a]) for a in other_axes)
        combination = combinations.setdefault(values, {})
        key = (row["control"], robots, row.get("seed", ONE_SEED))
        if key in combination:
            raise InputProblem(f"{where}: a second run of control {key[0]}, {robots} robots, seed {key[2]}"
                               f"{'' if 'seed' in axes else ' (the sweep has no seed axis)'}")
        combination[key] = read_run(row, directory, where)
    if not combinations:
        raise InputProblem(f"{results}: no runs")
    return [(name_of(directory, values), values, runs) for values, runs in combinations.items()]


def name_of(directory, values):
    label = ", ".join(f"{a}={v}" for a, v in values)
    return f"{directory}: {label}" if label else str(directory)


def number(row, column, where):
    try:
        value = float(row[column])
    except ValueError:
        raise InputProblem(f"{where}: {column} '{row[column]}' is not a number") from None
    if not math.isfinite(value):
        raise InputProblem(f"{where}: {column} is {row[column]}")
    return value


def read_run(row, directory, where):
    completed = row["status"] == "completed"
    return {
        "status": row["status"],
        "error": row.get("error", ""),
        "directory": directory / row["run"],
        "mean_velocity": number(row, "mean_velocity", where) if completed else None,
        "collisions": int(number(row, "collisions", where)) if row["collisions"] else 0,
    }


def check_grid(name, runs):
    """Every control at every robot count for every seed; returns (robot counts, seeds)."""
    robot_counts = sorted({n for _, n, _ in runs})
    seeds = sorted({s for _, _, s in runs}, key=seed_order)
    for control in CONTROLS:
        for n in robot_counts:
            for seed in seeds:
                if (control, n, seed) not in runs:
                    raise InputProblem(f"{name}: no run of control {control} with {n} robots, seed {seed} "
                                       f"(every control needs every robot count and seed)")
    return robot_counts, seeds


def seed_order(seed):
    try:
        return (0, int(seed), seed)
    except ValueError:
        return (1, 0, seed)


# --- the 20-robot runs' trajectories -------------------------------------------------------

def read_configuration(run_directory):
    """(perimeter [m], robots, damper.stopped_speed [m/s]) from the run's summary.json."""
    path = run_directory / "summary.json"
    if not path.is_file():
        raise InputProblem(f"{path}: missing")
    try:
        configuration = jamlab_files.read_summary(run_directory)["configuration"]
        perimeter = float(configuration["circuit"]["perimeter"])
        robots = int(configuration["circuit"]["robots"])
        stopped_speed = float(configuration["damper"]["stopped_speed"])
    except (FileProblem, ValueError, KeyError, TypeError):
        raise InputProblem(f"{path}: no configuration with circuit.perimeter, circuit.robots and "
                           f"damper.stopped_speed") from None
    if stopped_speed <= 0.0:
        raise InputProblem(f"{path}: damper.stopped_speed is {stopped_speed:g}: no robot would count as stopped")
    return perimeter, robots, stopped_speed


def read_trajectory(path):
    """Rows up to WINDOW_END: (times, robots, s, speed, damper or None per row) as arrays, in file order,
    and the last time of the file."""
    times, robots, positions, speeds, dampers = [], [], [], [], []
    last = -math.inf
    try:
        header, rows = jamlab_files.read_trajectory(path)
    except FileProblem as problem:
        raise InputProblem(str(problem)) from None
    if any(c not in header for c in ("time", "robot", "s", "speed")):
        raise InputProblem(f"{path}: the header lacks one of time, robot, s, speed")
    has_damper = "damper" in header
    for line, row in enumerate(rows, start=2):
        try:
            time = float(row["time"])
            last = max(last, time)
            if time > WINDOW_END:
                continue
            times.append(time)
            robots.append(int(row["robot"]))
            positions.append(float(row["s"]))
            speeds.append(float(row["speed"]))
            dampers.append(row["damper"] if has_damper else None)
        except (ValueError, TypeError):
            raise InputProblem(f"{path}:{line}: not a trajectory row") from None
    return {"time": np.array(times), "robot": np.array(robots, dtype=int), "s": np.array(positions),
            "speed": np.array(speeds), "damper": dampers if has_damper else None, "last": last}


def start_up_end(rows, robots, stopped_speed):
    """The first time by which every robot 0..robots-1 has a row and has moved; None if not by WINDOW_END."""
    moved = rows["speed"] >= stopped_speed
    ends = []
    for robot in range(robots):
        first = rows["time"][(rows["robot"] == robot) & moved]
        if first.size == 0:
            return None
        ends.append(first.min())
    return float(max(ends))


def stops_before(rows, stopped_speed, t_jam):
    """Robots that had moved, stopped before t_jam and moved again before it: (robot, stop time) of each."""
    restarted = []
    early = rows["time"] < t_jam
    for robot in np.unique(rows["robot"][early]):
        mine = early & (rows["robot"] == robot)
        order = np.argsort(rows["time"][mine])
        times, speeds = rows["time"][mine][order], rows["speed"][mine][order]
        stopped = speeds < stopped_speed
        has_moved = np.maximum.accumulate(~stopped)
        stops = np.flatnonzero(stopped & np.concatenate(([False], has_moved[:-1])))
        if stops.size and (~stopped[stops[0]:]).any():
            restarted.append((int(robot), float(times[stops[0]])))
    return restarted


def spacing_cv(rows, perimeter):
    """Mean coefficient of variation of the distances between neighbours (front to front around the loop) over
    the times in SPACING_WINDOW with at least two robots; None without such a time."""
    cvs = []
    inside = (rows["time"] >= SPACING_WINDOW[0]) & (rows["time"] <= SPACING_WINDOW[1])
    for time in np.unique(rows["time"][inside]):
        s = np.sort(rows["s"][rows["time"] == time])
        if s.size < 2:
            continue
        distances = np.diff(np.append(s, s[0] + perimeter))
        cvs.append(float(distances.std() / distances.mean()))
    return float(np.mean(cvs)) if cvs else None


def congestions(jamlab, run_directory, stopped_speed):
    """jamlab's own congestions in the first WINDOW_END s: (jams, duration-weighted front speed or None)."""
    trajectory = run_directory / "trajectories.csv"
    try:
        options = ["--slow-speed", repr(stopped_speed), "--min-size", CONGESTION_SIZE, "--min-duration", 0]
        metrics = jamlab_files.analyze(jamlab, trajectory, None, WINDOW_END, options)
    except FileProblem as problem:
        raise InputProblem(f"{run_directory}: jamlab analyze failed: {problem}") from None
    try:
        jams = [{"start": float(j["start"]), "end": float(j["end"]), "max_size": int(j["max_size"]),
                 "front_speed": float(j["front_speed"])} for j in metrics["jams"]]
        front = metrics["jam_front_speed"]
        front = None if front is None else float(front)
    except (ValueError, KeyError, TypeError):
        raise InputProblem(f"{run_directory}: jamlab analyze --json gave no jams with start, end, max_size and "
                           f"front_speed") from None
    return sorted(jams, key=lambda j: j["start"]), front


def dense_run(jamlab, run):
    """What the jam claims read of a completed 20-robot run."""
    directory = run["directory"]
    trajectory = directory / "trajectories.csv"
    if not trajectory.is_file():
        raise InputProblem(f"{trajectory}: missing (the jam claims need the {DENSE_ROBOTS}-robot runs' trajectories)")
    perimeter, robots, stopped_speed = read_configuration(directory)
    rows = read_trajectory(trajectory)
    if rows["last"] < WINDOW_END:
        span = f"up to {rows['last']:g} s" if rows["time"].size else "no rows"
        raise InputProblem(f"{trajectory}: covers {span}; the jam claims need 0-{WINDOW_END:g} s "
                           f"(more laps, output.trajectory_from = 0, output.trajectory_until >= {WINDOW_END:g})")
    jams, front = congestions(jamlab, directory, stopped_speed)
    t_up = start_up_end(rows, robots, stopped_speed)
    after_up = rows["time"] > (t_up if t_up is not None else math.inf)
    late = rows["time"] > NO_STOP_AFTER
    return {
        "stopped_speed": stopped_speed,
        "congestions": jams,
        "front_speed": front,
        "start_up_end": t_up,
        "restarted_before_first": stops_before(rows, stopped_speed, jams[0]["start"]) if jams else [],
        "slowest_after_no_stop": float(rows["speed"][late].min()) if late.any() else None,
        "spacing_cv": spacing_cv(rows, perimeter),
        "moving_damper_steps": (None if rows["damper"] is None else
                                int(sum(1 for d, a in zip(rows["damper"], after_up) if a and d == MOVING_DAMPER))),
    }


# --- the claims --------------------------------------------------------------------------

def outcome(met, reason):
    return {"met": bool(met), "reason": reason}


def within(value, centre, relative):
    return abs(value - centre) <= relative * centre + 1e-12


def longest_gap(intervals, start, end):
    """The longest time in [start, end] covered by none of the (from, to) intervals: before the first, between
    them (merged) and after the last."""
    gap, reached = 0.0, start
    for a, b in sorted(intervals):
        gap = max(gap, a - reached)
        reached = max(reached, b)
    return max(gap, end - reached)


def score_seed(runs, robot_counts):
    """runs: (control, N) -> run of one seed, the 20-robot ones with their trajectory analysis."""
    v = {key: run["mean_velocity"] for key, run in runs.items()}
    claims = {}

    def judged(name, counts, judge, controls=CONTROLS):
        missing = [n for n in counts if n not in robot_counts]
        failed = [f"{c} N={n}" for c in controls for n in counts if n in robot_counts and
                  runs[(c, n)]["status"] != "completed"]
        if missing:
            claims[name] = outcome(False, "not in the sweep: N = " + ", ".join(map(str, missing)))
        elif failed:
            claims[name] = outcome(False, "run not completed: " + ", ".join(failed))
        else:
            claims[name] = judge()

    def s1():
        spreads = {}
        for n in EQUAL_COUNTS:
            fastest, slowest = max(v[(c, n)] for c in CONTROLS), min(v[(c, n)] for c in CONTROLS)
            spreads[n] = (fastest - slowest) / fastest if fastest > 0.0 else 0.0  # all standing: equal
        worst = max(spreads, key=spreads.get)
        return outcome(all(s <= EQUAL_SPREAD + 1e-12 for s in spreads.values()),
                       f"largest spread {spreads[worst]:.2%} at N={worst}")
    judged("S1", EQUAL_COUNTS, s1)

    def s2():
        lowest = [n for n in LOWEST_COUNTS if v[("acc2", n)] < (1.0 - LOWEST_MARGIN) * min(v[("previous", n)],
                                                                                          v[("acc1", n)])]
        return outcome(len(lowest) >= LOWEST_MAJORITY,
                       f"ACC (II) lowest by {LOWEST_MARGIN:.0%} at {len(lowest)} of {len(LOWEST_COUNTS)} "
                       f"(N = {', '.join(map(str, lowest)) or 'none'})")
    judged("S2", LOWEST_COUNTS, s2)

    breakdown = None
    if all(n in robot_counts and v[(c, n)] is not None for c in ("previous", "acc1") for n in BREAKDOWN_COUNTS):
        for n in reversed(BREAKDOWN_COUNTS):
            if not v[("previous", n)] < BROKEN_RATIO * v[("acc1", n)]:
                break
            breakdown = n

    def s3():
        if breakdown is None:
            return outcome(False, f"not broken down at {DENSE_ROBOTS} (v_prev {v[('previous', DENSE_ROBOTS)]:.3f} >= "
                                  f"{BROKEN_RATIO:g} x v_acc1 {v[('acc1', DENSE_ROBOTS)]:.3f})")
        slower = [n for n in range(breakdown, DENSE_ROBOTS + 1)
                  if not (v[("acc1", n)] > v[("previous", n)] and v[("acc2", n)] > v[("previous", n)])]
        in_range = BREAKDOWN_RANGE[0] <= breakdown <= BREAKDOWN_RANGE[1]
        return outcome(in_range and not slower,
                       f"N_b {'<=' if breakdown == BREAKDOWN_COUNTS[0] else '='} {breakdown}"
                       f"{'' if in_range else ' (outside the range)'}" +
                       (f"; an ACC not faster than previous at N = {', '.join(map(str, slower))}" if slower else ""))
    judged("S3", BREAKDOWN_COUNTS, s3)

    def s4():
        d = {c: v[(c, DENSE_ROBOTS)] for c in CONTROLS}
        ordered = d["previous"] < d["acc2"] < d["acc1"]
        off = [c for c in CONTROLS if not within(d[c], PAPER_DENSE_VELOCITY[c], DENSE_TOLERANCE)]
        return outcome(ordered and not off,
                       f"{d['previous']:.3f} / {d['acc1']:.3f} / {d['acc2']:.3f} m/s (prev / I / II)"
                       f"{'' if ordered else ', not in the order prev < II < I'}"
                       f"{'; outside +-10 %: ' + ', '.join(off) if off else ''}")
    judged("S4", [DENSE_ROBOTS], s4)

    def analysis(control):
        return runs[(control, DENSE_ROBOTS)]["analysis"]

    def s5():
        a = analysis("previous")
        if not a["congestions"]:
            return outcome(False, "no congestion")
        t_jam = a["congestions"][0]["start"]
        problems = []
        if not JAM_START_RANGE[0] <= t_jam <= JAM_START_RANGE[1]:
            problems.append("outside the window")
        if a["restarted_before_first"]:
            robot, at = a["restarted_before_first"][0]
            problems.append(f"robot {robot} stopped at {at:g} s and moved again before it")
        gap = longest_gap([(j["start"], j["end"]) for j in a["congestions"]], t_jam, WINDOW_END)
        if gap > PERSIST_WINDOW:
            problems.append(f"no congestion for {gap:g} s")
        front = a["front_speed"]
        if front is None or abs(front - JAM_FRONT_SPEED) > JAM_FRONT_TOLERANCE + 1e-12:
            problems.append("front off")
        return outcome(not problems, f"first congestion at {t_jam:g} s, longest gap after it {gap:g} s, front "
                                     f"{'-' if front is None else f'{front:.3f}'} m/s" +
                       (" (" + "; ".join(problems) + ")" if problems else ""))
    judged("S5", [DENSE_ROBOTS], s5, ("previous",))

    def s6():
        a = analysis("acc1")
        t_up = a["start_up_end"]
        problems = []
        if t_up is None:
            problems.append(f"start-up not over by {WINDOW_END:g} s")
        formed = t_up is not None and any(j["end"] > t_up for j in a["congestions"])
        if not formed:
            problems.append("no congestion after the start-up")
        last_end = max((j["end"] for j in a["congestions"]), default=None)
        if last_end is not None and not SOLVED_RANGE[0] <= last_end <= SOLVED_RANGE[1]:
            problems.append(f"last congestion ends outside {SOLVED_RANGE[0]:g}-{SOLVED_RANGE[1]:g} s")
        slowest, cv = a["slowest_after_no_stop"], a["spacing_cv"]
        if slowest is None or slowest < a["stopped_speed"]:
            problems.append(f"a robot stopped after {NO_STOP_AFTER:g} s")
        if cv is None or cv > SPACING_CV:
            problems.append("unequal intervals")
        return outcome(not problems,
                       f"last congestion ends {'-' if last_end is None else f'{last_end:g} s'}, slowest after "
                       f"{NO_STOP_AFTER:g} s {'-' if slowest is None else f'{slowest:.3f}'} m/s, spacing CV "
                       f"{'-' if cv is None else f'{cv:.3f}'}" + (" (" + "; ".join(problems) + ")" if problems else ""))
    judged("S6", [DENSE_ROBOTS], s6, ("acc1",))

    def s7():
        a = analysis("acc2")
        t_up = a["start_up_end"]
        if t_up is None:
            return outcome(False, f"start-up not over by {WINDOW_END:g} s")
        after = [j for j in a["congestions"] if j["end"] > t_up]
        steps = a["moving_damper_steps"]
        problems = ([f"{len(after)} congestion(s) after it"] if after else []) + \
            (["no damper column"] if steps is None else ["the moving-leader damper never acts"] if steps == 0 else [])
        return outcome(not problems, f"start-up over at {t_up:g} s; {len(after)} congestion(s) after it; "
                                     f"moving-leader damper in {'-' if steps is None else steps} robot-steps")
    judged("S7", [DENSE_ROBOTS], s7, ("acc2",))

    dense = {c: runs[(c, DENSE_ROBOTS)].get("analysis") for c in CONTROLS} if DENSE_ROBOTS in robot_counts else {}
    quantities = {
        "velocities": {c: {str(n): v[(c, n)] for n in robot_counts} for c in CONTROLS},
        "breakdown_robots": breakdown,
        "dense": {c: a for c, a in dense.items() if a is not None},
        "collisions": sum(run["collisions"] for run in runs.values()),
        "not_completed": [{"control": c, "robots": n, "status": run["status"], "error": run["error"]}
                          for (c, n), run in sorted(runs.items()) if run["status"] != "completed"],
    }
    return {"claims": claims, "quantities": quantities}


def analyze_dense_runs(jamlab, combinations, jobs):
    """Checks every combination's grid, then analyzes its completed 20-robot runs, `jobs` at a time."""
    dense_runs = []
    for name, _, runs in combinations:
        robot_counts, seeds = check_grid(name, runs)
        if DENSE_ROBOTS in robot_counts:
            dense_runs += [runs[(c, DENSE_ROBOTS, s)] for c in CONTROLS for s in seeds]
    dense_runs = [run for run in dense_runs if run["status"] == "completed"]
    if jobs == 1:
        for run in dense_runs:
            run["analysis"] = dense_run(jamlab, run)
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(dense_run, jamlab, run) for run in dense_runs]
        for run, future in zip(dense_runs, futures):
            run["analysis"] = future.result()  # the first problem in run order is the one reported


def score_combination(name, values, runs):
    robot_counts, seeds = check_grid(name, runs)
    per_seed = {}
    for seed in seeds:
        seed_runs = {(c, n): runs[(c, n, seed)] for c in CONTROLS for n in robot_counts}
        per_seed[seed] = score_seed(seed_runs, robot_counts)
    met = {claim: sum(per_seed[s]["claims"][claim]["met"] for s in seeds) for claim in CLAIM_NAMES}
    mean_velocities = {}
    for control in CONTROLS:
        mean_velocities[control] = {}
        for n in robot_counts:
            completed = [runs[(control, n, s)]["mean_velocity"] for s in seeds
                         if runs[(control, n, s)]["status"] == "completed"]
            mean_velocities[control][str(n)] = float(np.mean(completed)) if completed else None
    return {
        "combination": name,
        "axes": dict(values),
        "robot_counts": robot_counts,
        "seeds": seeds,
        "claims_met": met,
        "mean_velocities": mean_velocities,  # m/s, over the completed seeds
        "score": sum(met[c] / len(seeds) for c in CLAIM_NAMES),
        "claims_met_in_majority": sum(2 * met[c] > len(seeds) for c in CLAIM_NAMES),
        "collisions": sum(run["collisions"] for run in runs.values()),
        "not_completed": sum(run["status"] != "completed" for run in runs.values()),
        "per_seed": per_seed,
    }


def rank(scored):
    scored.sort(key=lambda r: (r["collisions"] > 0, -r["claims_met_in_majority"], -r["score"], r["combination"]))
    for place, result in enumerate(scored, start=1):
        result["rank"] = place
    return scored


# --- output ------------------------------------------------------------------------------

def fmt(value, digits=3):
    return "-" if value is None else f"{value:.{digits}f}"


def ranking_rows(scored):
    rows = []
    for r in scored:
        n = len(r["seeds"])
        dense = " / ".join(fmt(r["mean_velocities"][c].get(str(DENSE_ROBOTS)), 2) for c in CONTROLS)
        rows.append([str(r["rank"]), r["combination"]] + [f"{r['claims_met'][c]}/{n}" for c in CLAIM_NAMES] +
                    [str(r["claims_met_in_majority"]), f"{r['score']:.2f}", dense,
                     f"{r['collisions']} COLLISION" if r["collisions"] else "0", str(r["not_completed"])])
    return rows


RANKING_HEADER = (["rank", "combination"] + list(CLAIM_NAMES) +
                  ["majority", "score", f"v{DENSE_ROBOTS} prev / I / II [m/s]", "collisions", "not completed"])


def text_table(scored):
    rows = [RANKING_HEADER] + ranking_rows(scored)
    widths = [max(len(row[k]) for row in rows) for k in range(len(RANKING_HEADER))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows) + "\n"


def definitions_markdown():
    """The claims, each beside the sentence of the paper it scores."""
    lines = ["| claim | the paper | met in a seed when |", "|---|---|---|"]
    lines += [f"| **{c}** | {sentence} | {definition} |" for c, (sentence, definition) in CLAIMS.items()]
    return "\n".join(lines) + "\n"


def markdown(scored):
    lines = ["## Strict claim scores", "",
             "Per combination, how many seeds meet each claim; majority = claims met in more than half the seeds; "
             "score = sum over claims of the fraction of seeds; a combination with a collision is ranked last.", "",
             "| " + " | ".join(RANKING_HEADER) + " |", "|" + "---|" * len(RANKING_HEADER)]
    lines += ["| " + " | ".join(row) + " |" for row in ranking_rows(scored)]
    lines += ["", definitions_markdown()]
    for r in scored:
        lines += [f"### {r['rank']}. {r['combination']}", "", "| seed | " + " | ".join(CLAIM_NAMES) + " |",
                  "|---|" + "---|" * len(CLAIM_NAMES)]
        for seed, result in r["per_seed"].items():
            cells = [("**yes**: " if result["claims"][c]["met"] else "no: ") + result["claims"][c]["reason"]
                     for c in CLAIM_NAMES]
            lines.append(f"| {seed} | " + " | ".join(cells) + " |")
        lines.append("")
        for seed, result in r["per_seed"].items():
            for run in result["quantities"]["not_completed"]:
                lines.append(f"- seed {seed}: {run['control']} with {run['robots']} robots {run['status']}"
                             f"{': ' + run['error'] if run['error'] else ''}")
        if r["not_completed"]:
            lines.append("")
    return "\n".join(lines)


def write_whole(path, text):
    """Written beside and renamed into place, so no half-written output is left."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + ".partial")
    partial.write_text(text)
    partial.replace(path)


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
