#!/usr/bin/python3
"""scripts/score_claims.py's strict claims S1-S7 on hand-made sweep outputs whose outcomes are
worked out by hand: results.csv with chosen mean velocities at 1-20 robots, and 20-robot runs'
trajectories.csv (20 robots on a 120 m loop, 1 s steps, 0-1000 s) built from piecewise-linear
paths. Every claim is met by the combination "meets" and missed by a combination that changes
one thing; congestions are found by the real `jamlab analyze`.

    tests/test_score_claims.py JAMLAB_BINARY
"""

import csv
import importlib.util
import json
import math
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCORER = ROOT / "scripts" / "score_claims.py"
JAMLAB = None  # from the command line

PERIMETER = 120.0  # m
ROBOTS = 20
LENGTH = 0.5  # m, front to back bumper
STOPPED_SPEED = 0.001  # m/s, damper.stopped_speed of the runs
UNTIL = 1000  # s, last time written, step 1 s
TIMES = np.arange(0, UNTIL + 1, dtype=float)
CLAIMS = ("S1", "S2", "S3", "S4", "S5", "S6", "S7")

# Flow before any congestion: FLOW_SPEED, FLOW_SPACING front to front (120 m / 20 robots).
FLOW_SPEED, FLOW_SPACING = 1.2, 6.0  # m/s, m


# --- paths -------------------------------------------------------------------------------
# A path is a list of (time, unwrapped position) knots, interpolated linearly; robot r starts
# FLOW_SPACING x r behind robot 0, so robot 0 leads and robot 19 is 6 m behind it a loop on.

def interpolate(paths):
    return np.stack([np.interp(TIMES, *np.array(p).T) for p in paths], axis=1)


def flow(robot, t):
    return -FLOW_SPACING * robot + FLOW_SPEED * t


def uniform_paths():
    return [[(0.0, flow(r, 0.0)), (UNTIL, flow(r, UNTIL))] for r in range(ROBOTS)]


# The persistent jam: robot 0 stops at t0 and stands HOLD s; robots join the tail JAM_SPACING
# behind each other, one leaves the front every `discharge` s at `free_speed`, so the front steps
# upstream by JAM_SPACING every `discharge` s: -0.2 m/s at 5 s. A robot leaves every 20 x 5 =
# 100 s, drives 120 - 20 x 1 = 100 m at 2 m/s (50 s) to the tail and stands 50 s: the jam keeps
# 10 robots to the end. Robot 1 stands behind robot 0 from t0 + 5 / 1.2 = t0 + 4.2 s, robot 2
# from t0 + 8.3 s; a row's speed is the step ending there, so the third stopped robot is first
# seen at t0 + 10: the congestion appears at t0 + 10 s.
JAM_SPACING, HOLD = 1.0, 30.0  # m, s


def jam_paths(t0, discharge=5.0, free_speed=2.0, hold=HOLD):
    paths = []
    for robot in range(ROBOTS):
        front = flow(0, t0)
        stand = front - JAM_SPACING * robot
        arrive = t0 + (FLOW_SPACING - JAM_SPACING) * robot / FLOW_SPEED
        knots, visit = [(0.0, flow(robot, 0.0)), (arrive, stand)], robot
        while arrive <= UNTIL:
            leave = t0 + hold + discharge * visit
            drive = PERIMETER - ROBOTS * JAM_SPACING
            stand, arrive, visit = stand + drive, leave + drive / free_speed, visit + ROBOTS
            knots += [(leave, stand - drive), (arrive, stand)]
        paths.append(knots)
    return paths


# The solved congestion (ACC (I)): robot 0 stops at 150 s; robots 1 and 2 close up to 1 m
# behind it and stop (from 150 + 4.2 and 150 + 8.3 s: the congestion is first seen at 160 s);
# robots 3-19 creep at CREEP m/s (moving, not stopped). Robot 0 leaves at `release`, robots 1
# and 2 as soon as they are 6 m behind (5 k / 1.2 s later), all at 1.2 m/s; the creepers rejoin
# their place in the flow (`catch_up`) when it reaches them, 2.1 s after the release, else they
# keep the 0.01 x (release - 150) m they crept ahead. The congestion is last seen at `release`.
CREEP = 0.01  # m/s


def solved_paths(release, catch_up=True):
    paths = []
    front = flow(0, 150.0)
    for robot in range(ROBOTS):
        start = (0.0, flow(robot, 0.0))
        if robot == 0:
            knots = [start, (150.0, front), (release, front)]
        elif robot < 3:
            closed = 150.0 + (FLOW_SPACING - JAM_SPACING) * robot / FLOW_SPEED
            leave = release + (FLOW_SPACING - JAM_SPACING) * robot / FLOW_SPEED
            knots = [start, (closed, front - robot), (leave, front - robot)]
        else:
            crept = flow(robot, 150.0) + CREEP * (release - 150.0)
            if catch_up:  # the flow's place, flow(robot, 150) + 1.2 (t - release), meets the creep
                rejoin = release + CREEP * (release - 150.0) / (FLOW_SPEED - CREEP)
                knots = [start, (150.0, flow(robot, 150.0)), (rejoin, crept + CREEP * (rejoin - release))]
            else:
                knots = [start, (150.0, flow(robot, 150.0)), (release, crept)]
        t, x = knots[-1]
        paths.append(knots + [(UNTIL, x + FLOW_SPEED * (UNTIL - t))])
    return paths


def brief_stop(paths, robot, at):
    """Robot `robot` stands 2 s from `at` (in uniform flow there) and catches up at 1.8 m/s for 4 s: its
    follower closes to within 6 - 2.4 - 0.5 = 3.1 m, then all is as before."""
    x = float(np.interp(at, *np.array(paths[robot]).T))
    knots = [k for k in paths[robot] if k[0] < at] + [(at, x), (at + 2.0, x), (at + 6.0, x + FLOW_SPEED * 6.0)]
    paths[robot] = knots + [k for k in paths[robot] if k[0] > at + 6.0]
    return paths


# A start from a queue (ACC (II)'s start-up): robots 0-2 stand 1 m apart at rest at s = 2, 1, 0 m
# from 0 s (a congestion of robots that never moved, seen to 40 s) and leave from 40 s, 6 m apart
# at 1.2 m/s; robot k of 3-19 has no rows until it enters at s = 0, 6k m behind robot 0, at
# 40 + (6k - 2) / 1.2 s, its first row standing (speed 0). Robot 19 enters at 133.3 s: its first
# row at 134 s stands, at 135 s it has moved, so the start-up ends at 135 s.
def queued_start_positions():
    positions = np.full((TIMES.size, ROBOTS), np.nan)
    for robot in range(ROBOTS):
        ahead = 2.0 + FLOW_SPEED * np.maximum(TIMES - 40.0, 0.0)  # robot 0
        if robot < 3:
            leave = 40.0 + (FLOW_SPACING - JAM_SPACING) * robot / FLOW_SPEED
            positions[:, robot] = np.maximum(ahead - FLOW_SPACING * robot, 2.0 - robot) * (TIMES < leave) + \
                (ahead - FLOW_SPACING * robot) * (TIMES >= leave)
        else:
            present = ahead - FLOW_SPACING * robot >= 0.0
            positions[present, robot] = ahead[present] - FLOW_SPACING * robot
    return positions


def smallest_gap(positions):
    """Bumper gap to the robot ahead (robot r - 1; robot 0's is robot 19 a loop on) over the times every robot
    is there: negative on an overlap or an overtaking."""
    present = ~np.isnan(positions).any(axis=1)
    ahead = np.roll(positions[present], 1, axis=1)
    ahead[:, 0] += PERIMETER
    return (ahead - positions[present]).min() - LENGTH


def write_run(directory, positions, moving_damper=(), status="completed"):
    """trajectories.csv and summary.json of a run; moving_damper: (robot, time) rows with damper = moving."""
    directory.mkdir(parents=True)
    marked = set(moving_damper)
    with (directory / "trajectories.csv").open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["time", "robot", "lap", "s", "distance", "speed", "damper"])
        for k, t in enumerate(TIMES):
            for r in range(ROBOTS):
                x = positions[k, r]
                if np.isnan(x):
                    continue  # not entered yet
                first = k == 0 or np.isnan(positions[k - 1, r])
                speed = 0.0 if first else x - positions[k - 1, r]
                entered = positions[~np.isnan(positions[:, r]), r][0]
                out.writerow([f"{t:.2f}", r, int((x - entered) // PERIMETER), f"{x % PERIMETER:.4f}",
                              f"{x - entered:.4f}", f"{speed:.6f}", "moving" if (r, t) in marked else "none"])
    summary = {"configuration": {"control": "x", "circuit": {"robots": ROBOTS, "perimeter": PERIMETER},
                                 "robot": {"length": LENGTH}, "damper": {"stopped_speed": STOPPED_SPEED}},
               "results": {"status": status}}
    (directory / "summary.json").write_text(json.dumps(summary))


DAMPED = [(3, 300.0), (7, 301.0)]  # ACC (II)'s occasional moving-leader damper, after any start-up
FIXTURES = {
    "jam_200": (lambda: interpolate(jam_paths(200.0)), ()),  # congestion from 210 s, to the end, front -0.2
    "jam_20": (lambda: interpolate(jam_paths(20.0)), ()),  # the same from 30 s
    # front -0.4 m/s: one leaves every 2.5 s at 4 m/s, from 60 s after the first stop (when all have queued)
    "jam_fast_front": (lambda: interpolate(jam_paths(200.0, discharge=2.5, free_speed=4.0, hold=60.0)), ()),
    "jam_prior_stop": (lambda: interpolate(brief_stop(jam_paths(200.0), 10, 100.0)), ()),  # robot 10 stops at 101 s
    "jam_200_damped": (lambda: interpolate(jam_paths(200.0)), DAMPED),
    "solved_400": (lambda: interpolate(solved_paths(400.0)), ()),  # congestion 160-400 s, then equal intervals
    "solved_600": (lambda: interpolate(solved_paths(600.0)), ()),  # ... to 600 s
    "solved_stop_700": (lambda: interpolate(brief_stop(solved_paths(400.0), 10, 700.0)), ()),
    "solved_unequal": (lambda: interpolate(solved_paths(400.0, catch_up=False)), ()),
    "uniform": (lambda: interpolate(uniform_paths()), ()),
    "uniform_damped": (lambda: interpolate(uniform_paths()), DAMPED),
    "queued_start_damped": (queued_start_positions, DAMPED),
    "queued_start_early_damper": (queued_start_positions, [(0, 100.0)]),  # before the start-up ends at 135 s
}
RUN_CACHE = tempfile.TemporaryDirectory(prefix="test_score_claims.")


def cached_run(fixture, status="completed"):
    """A run directory of a fixture, written once and linked into every sweep that uses it."""
    directory = pathlib.Path(RUN_CACHE.name) / f"{fixture}-{status}"
    if not directory.exists():
        make, damper = FIXTURES[fixture]
        write_run(directory, make(), damper, status)
    return directory


# --- velocities ----------------------------------------------------------------------------
# "meets": equal (ACC (II) 0.5 % below) up to 6; ACC (II) 5.6 % below at 7-12; the previous
# control broken down from 13 (0.30 < 0.8 x 1.00) to 20, both ACCs faster there; 0.21 / 0.89 /
# 0.75 m/s at 20.

def meets_velocities():
    v = {c: {} for c in ("previous", "acc1", "acc2")}
    for n in range(1, 21):
        if n <= 6:
            v["previous"][n], v["acc1"][n], v["acc2"][n] = 2.00, 2.00, 1.99
        elif n <= 12:
            v["previous"][n], v["acc1"][n], v["acc2"][n] = 1.80, 1.80, 1.70
        else:
            v["previous"][n], v["acc1"][n], v["acc2"][n] = 0.30, 1.00, 0.90
    v["previous"][20], v["acc1"][20], v["acc2"][20] = 0.21, 0.89, 0.75
    return v


def changed(**changes):
    """meets_velocities with control_N=value changes, e.g. acc2_4=1.97."""
    v = meets_velocities()
    for key, value in changes.items():
        control, n = key.rsplit("_", 1)
        v[control][int(n)] = value
    return v


MEETS_RUNS = {"previous": "jam_200", "acc1": "solved_400", "acc2": "uniform_damped"}
# option: (velocities, the 20-robot runs that differ from MEETS_RUNS, the claims it misses)
OPTIONS = {
    "meets": (meets_velocities(), {}, set()),
    "s1_spread": (changed(acc2_4=1.97), {}, {"S1"}),  # 1.5 % at 4 robots
    "s1_edge": (changed(acc2_4=1.98), {}, set()),  # exactly 1 %
    "s2_three": (changed(acc2_10=1.79, acc2_11=1.79, acc2_12=1.79), {}, {"S2"}),  # 0.56 % below at 10-12
    "s3_late": (changed(previous_13=1.5, previous_14=1.5, previous_15=1.5), {}, {"S3"}),  # N_b = 16
    "s3_edge": (changed(previous_12=1.0), {}, set()),  # N_b = 12 (1.0 < 0.8 x 1.8)
    "s3_early": (changed(previous_11=1.0, previous_12=1.0), {}, {"S3"}),  # N_b <= 11
    "s3_recovers": (changed(previous_17=0.9), {}, {"S3"}),  # 0.9 >= 0.8 x 1.0: N_b = 18
    "s3_acc2_slower": (changed(acc2_16=0.25), {}, {"S3"}),
    "s4_order": (changed(acc1_20=0.82, acc2_20=0.824), {}, {"S4"}),  # both within 10 %, II above I
    "s4_tolerance": (changed(previous_20=0.24), {}, {"S4"}),  # 0.21 + 10 % = 0.231
    "s4_edge": (changed(previous_20=0.23), {}, set()),
    "s5_early": (meets_velocities(), {"previous": "jam_20"}, {"S5"}),
    "s5_prior_stop": (meets_velocities(), {"previous": "jam_prior_stop"}, {"S5"}),
    "s5_front": (meets_velocities(), {"previous": "jam_fast_front"}, {"S5"}),
    "s5_dissolves": (meets_velocities(), {"previous": "solved_400"}, {"S5"}),
    "s5_queued_start": (meets_velocities(), {"previous": "queued_start_damped"}, {"S5"}),  # first at 0 s
    "s6_late": (meets_velocities(), {"acc1": "solved_600"}, {"S6"}),
    "s6_stop": (meets_velocities(), {"acc1": "solved_stop_700"}, {"S6"}),
    "s6_unequal": (meets_velocities(), {"acc1": "solved_unequal"}, {"S6"}),
    "s6_none": (meets_velocities(), {"acc1": "uniform"}, {"S6"}),
    "s7_jam": (meets_velocities(), {"acc2": "jam_200_damped"}, {"S7"}),
    "s7_no_damper": (meets_velocities(), {"acc2": "uniform"}, {"S7"}),
    "s7_queued_start": (meets_velocities(), {"acc2": "queued_start_damped"}, set()),
    "s7_early_damper": (meets_velocities(), {"acc2": "queued_start_early_damper"}, {"S7"}),
}
RESULTS_HEADER = ["control", "circuit.robots", "seed", "option", "status", "circulating_time", "mean_velocity",
                  "collisions", "error", "run"]


def make_sweep(root, options=OPTIONS, seeds=("1",), runs_of=None, drop_column=None, rows_filter=None,
               collisions=None, failed=()):
    """A sweep directory: results.csv of option x control x robots x seed, the 20-robot runs linked to
    fixtures (runs_of(option, control, seed) -> fixture, else the option's)."""
    sweep = root / "sweep"
    rows = []
    for option, (velocities, dense, _) in options.items():
        for control in ("previous", "acc1", "acc2"):
            for robots in range(1, 21):
                for seed in seeds:
                    run = f"runs/option={option}_control={control}_robots={robots}_seed={seed}"
                    key = (option, control, robots, seed)
                    status = "failed" if key in failed else "completed"
                    if robots == 20:
                        fixture = (runs_of and runs_of(option, control, seed)) or dense.get(control, MEETS_RUNS[control])
                        (sweep / run).parent.mkdir(parents=True, exist_ok=True)
                        (sweep / run).symlink_to(cached_run(fixture, status))
                    rows.append([control, robots, seed, option, status, 1000.0, velocities[control][robots],
                                 (collisions or {}).get(key, 0), "collision" if key in failed else "", run])
    rows = [r for r in rows if rows_filter is None or rows_filter(r)]
    header = list(RESULTS_HEADER)
    if drop_column:
        at = header.index(drop_column)
        header.pop(at)
        rows = [r[:at] + r[at + 1:] for r in rows]
    sweep.mkdir(parents=True, exist_ok=True)
    with (sweep / "results.csv").open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        out.writerows(rows)
    return sweep


def score(*arguments):
    return subprocess.run([str(SCORER), *map(str, arguments), "--jamlab", str(JAMLAB)], capture_output=True, text=True)


def scored(sweep, root, *extra):
    done = score(sweep, "--json", root / "scores.json", *extra)
    if done.returncode != 0:
        raise AssertionError(done.stderr)
    return {c["axes"].get("option", ""): c for c in json.loads((root / "scores.json").read_text())["combinations"]}


class Fixtures(unittest.TestCase):
    def test_the_constructions_are_physical(self):
        for name, (make, _) in FIXTURES.items():
            self.assertGreaterEqual(smallest_gap(make()), -1e-9, name)

    def test_what_jamlab_analyze_sees(self):
        def congestions(fixture):
            trajectory = cached_run(fixture) / "trajectories.csv"
            done = subprocess.run([str(JAMLAB), "analyze", "--json", str(trajectory), "--slow-speed", "0.001",
                                   "--min-size", "3", "--min-duration", "0"], capture_output=True, text=True,
                                  check=True)
            return json.loads(done.stdout)
        jam = congestions("jam_200")
        self.assertEqual(jam["jams"][0]["start"], 210.0)
        self.assertEqual(max(j["end"] for j in jam["jams"]), 1000.0)
        self.assertAlmostEqual(jam["jam_front_speed"], -0.2, delta=0.02)
        self.assertAlmostEqual(congestions("jam_fast_front")["jam_front_speed"], -0.4, delta=0.04)
        solved = congestions("solved_400")
        self.assertEqual([(j["start"], j["end"], j["max_size"]) for j in solved["jams"]], [(160.0, 400.0, 3)])
        self.assertEqual([(j["start"], j["end"]) for j in congestions("queued_start_damped")["jams"]], [(0.0, 40.0)])
        self.assertEqual(congestions("uniform")["jams"], [])


class Claims(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory()
        root = pathlib.Path(cls.scratch.name)
        cls.sweep = make_sweep(root)
        cls.combinations = scored(cls.sweep, root, "--markdown", root / "scores.md")
        cls.markdown = (root / "scores.md").read_text()

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_each_claim_is_met_and_missed_as_worked_out(self):
        for option, (_, _, missed) in OPTIONS.items():
            met = self.combinations[option]["claims_met"]
            self.assertEqual({c for c in CLAIMS if met[c] == 0}, missed,
                             f"{option}: " + "; ".join(f"{c} {r['reason']}" for c, r in
                                                       self.combinations[option]["per_seed"]["1"]["claims"].items()))

    def reason(self, option, claim):
        return self.combinations[option]["per_seed"]["1"]["claims"][claim]["reason"]

    def test_the_quantities_behind_them(self):
        self.assertEqual(self.reason("meets", "S1"), "largest spread 0.50% at N=1")
        self.assertIn("at 6 of 6", self.reason("meets", "S2"))
        self.assertEqual(self.reason("meets", "S3"), "N_b = 13")
        self.assertEqual(self.reason("s3_late", "S3"), "N_b = 16 (outside the range)")
        self.assertEqual(self.reason("s3_early", "S3"), "N_b <= 11 (outside the range)")
        self.assertEqual(self.reason("s3_recovers", "S3"), "N_b = 18 (outside the range)")
        self.assertIn("not faster than previous at N = 16", self.reason("s3_acc2_slower", "S3"))
        self.assertIn("not in the order", self.reason("s4_order", "S4"))
        self.assertIn("outside +-10 %: previous", self.reason("s4_tolerance", "S4"))
        self.assertIn("first congestion at 210 s, longest gap after it 0 s", self.reason("meets", "S5"))
        self.assertIn("first congestion at 30 s", self.reason("s5_early", "S5"))
        self.assertIn("robot 10 stopped at 101 s and moved again", self.reason("s5_prior_stop", "S5"))
        self.assertIn("no congestion for 600 s", self.reason("s5_dissolves", "S5"))
        self.assertIn("front off", self.reason("s5_front", "S5"))
        self.assertIn("first congestion at 0 s", self.reason("s5_queued_start", "S5"))
        self.assertEqual(self.reason("meets", "S6"), "last congestion ends 400 s, slowest after 500 s 1.200 m/s, "
                                                     "spacing CV 0.000")
        self.assertIn("last congestion ends 600 s", self.reason("s6_late", "S6"))
        self.assertIn("slowest after 500 s 0.000 m/s", self.reason("s6_stop", "S6"))
        # Creepers 0.01 x 250 = 2.5 m ahead: two distances of 3.5 and 8.5 m among 6 m ones, CV sqrt(2 x 2.5^2 / 20) / 6.
        self.assertIn(f"spacing CV {math.sqrt(2 * 2.5 ** 2 / 20) / 6:.3f}", self.reason("s6_unequal", "S6"))
        self.assertIn("no congestion after the start-up", self.reason("s6_none", "S6"))
        # Every robot's first row stands (speed 0, write_run): all have moved at 1 s.
        self.assertEqual(self.reason("meets", "S7"), "start-up over at 1 s; 0 congestion(s) after it; "
                                                     "moving-leader damper in 2 robot-steps")
        self.assertEqual(self.reason("s7_queued_start", "S7"), "start-up over at 135 s; 0 congestion(s) after it; "
                                                               "moving-leader damper in 2 robot-steps")
        self.assertIn("moving-leader damper in 0 robot-steps", self.reason("s7_early_damper", "S7"))
        self.assertIn("1 congestion(s) after it", self.reason("s7_jam", "S7"))

    def test_the_report_section_quotes_the_paper_beside_each_definition(self):
        self.assertIn("| **S4** | IV-B: \"The average velocities of the 20 robots were 0.21", self.markdown)
        self.assertIn("| 1 | **yes**: largest spread 0.50% at N=1 |", self.markdown)


class FitObjective(unittest.TestCase):
    """experiments/fit/paper-mechanism/claims.py, study 3's objective: the scorer's claims a seed
    misses, in a fit's process (not the scorer's own), on one combination at a time."""

    def unmet(self, option, seeds=(1,)):
        spec = importlib.util.spec_from_file_location(
            "paper_mechanism_claims", ROOT / "experiments" / "fit" / "paper-mechanism" / "claims.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        with tempfile.TemporaryDirectory() as scratch:
            sweep = make_sweep(pathlib.Path(scratch), options={option: OPTIONS[option]})
            return module.unmet_claims(sweep, list(seeds))

    def test_it_counts_the_claims_a_seed_misses(self):
        self.assertEqual(self.unmet("meets"), {1: 0.0})
        self.assertEqual(self.unmet("s3_late"), {1: 1.0})


class Seeds(unittest.TestCase):
    def test_a_claim_is_met_when_most_seeds_meet_it(self):
        options = {k: OPTIONS[k] for k in ("meets",)}
        late_in = {"2": "solved_600", "3": "solved_600"}
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            for late_seeds, majority in ((("2",), 7), (("2", "3"), 6)):
                sweep = make_sweep(root / str(len(late_seeds)), options, seeds=("1", "2", "3"),
                                   runs_of=lambda o, c, s: late_in[s] if c == "acc1" and s in late_seeds else None)
                meets = scored(sweep, root / str(len(late_seeds)))["meets"]
                self.assertEqual(meets["claims_met"]["S6"], 3 - len(late_seeds))
                self.assertEqual(meets["claims_met_in_majority"], majority)
                self.assertAlmostEqual(meets["score"], 7 - len(late_seeds) / 3)

    def test_a_sweep_without_a_seed_axis_is_one_seed(self):
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            sweep = make_sweep(root, {"meets": OPTIONS["meets"]}, drop_column="seed")
            meets = scored(sweep, root)["meets"]
        self.assertEqual(meets["seeds"], ["-"])
        self.assertEqual(meets["claims_met_in_majority"], 7)


class Ranking(unittest.TestCase):
    def test_a_collision_ranks_last_and_a_failed_run_misses_its_claims(self):
        options = {k: OPTIONS[k] for k in ("meets", "s6_none")}
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            collided = ("meets", "acc1", 20, "1")
            sweep = make_sweep(root, options, collisions={collided: 1}, failed={collided})
            done = score(sweep, "--json", root / "scores.json", "--markdown", root / "scores.md", "-j", "1")
            self.assertEqual(done.returncode, 0, done.stderr)
            report = json.loads((root / "scores.json").read_text())
            self.assertIn("- seed 1: acc1 with 20 robots failed: collision", (root / "scores.md").read_text())
        meets = next(c for c in report["combinations"] if c["axes"] == {"option": "meets"})
        self.assertEqual(meets["rank"], 2)  # below the one that misses S6 but never collided
        self.assertEqual(meets["collisions"], 1)
        # The failed ACC (I) run at 20 robots costs S3, S4 and S6.
        self.assertEqual({c for c, k in meets["claims_met"].items() if k == 0}, {"S3", "S4", "S6"})
        self.assertIn("run not completed: acc1 N=20", meets["per_seed"]["1"]["claims"]["S4"]["reason"])
        self.assertIn("COLLISION", done.stdout)

    def test_a_claim_whose_robot_counts_are_not_in_the_sweep_is_missed(self):
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            sweep = make_sweep(root, {"meets": OPTIONS["meets"]}, rows_filter=lambda r: r[1] != 9)
            meets = scored(sweep, root)["meets"]
        self.assertEqual({c for c, k in meets["claims_met"].items() if k == 0}, {"S2"})
        self.assertEqual(meets["per_seed"]["1"]["claims"]["S2"]["reason"], "not in the sweep: N = 9")


class Refusals(unittest.TestCase):
    def refused(self, **sweep):
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            made = make_sweep(root, sweep.pop("options", {"meets": OPTIONS["meets"]}), **sweep)
            done = score(made, "--json", root / "scores.json", "--markdown", root / "scores.md")
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertEqual(len(done.stderr.splitlines()), 1, done.stderr)
            self.assertFalse((root / "scores.json").exists() or (root / "scores.md").exists())
            self.assertEqual(done.stdout, "")
            return done.stderr

    def test_no_control_axis(self):
        self.assertIn("no 'control' axis", self.refused(drop_column="control"))

    def test_no_mean_velocity(self):
        self.assertIn("no 'mean_velocity' column", self.refused(drop_column="mean_velocity"))

    def test_a_combination_without_acc2_at_some_count(self):
        error = self.refused(rows_filter=lambda r: not (r[0] == "acc2" and r[1] == 6))
        self.assertIn("no run of control acc2 with 6 robots, seed 1", error)

    def test_a_trajectory_shorter_than_the_window(self):
        FIXTURES["uniform_short"] = (lambda: interpolate(uniform_paths())[:800], ())
        global TIMES
        whole, TIMES = TIMES, TIMES[:800]
        try:
            cached_run("uniform_short")
        finally:
            TIMES = whole
        error = self.refused(runs_of=lambda o, c, s: "uniform_short" if c == "acc2" else None)
        self.assertIn("covers up to 799 s; the jam claims need 0-1000 s", error)

    def test_no_jamlab(self):
        with tempfile.TemporaryDirectory() as scratch:
            done = subprocess.run([str(SCORER), scratch, "--jamlab", str(pathlib.Path(scratch) / "nothing")],
                                  capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn("no jamlab binary there", done.stderr)


if __name__ == "__main__":
    JAMLAB = pathlib.Path(sys.argv.pop(1)).resolve()
    unittest.main()
