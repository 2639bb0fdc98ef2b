#!/usr/bin/python3
"""scripts/score_plant.py's claims P1-P10 on hand-made results.csv files whose outcomes are worked
out by hand: "meets" meets every claim (with ACC (I) longer at 12 robots, heavy tasks, the
paper's exception); each other variant changes one value and misses the claims named with it.

    tests/test_score_plant.py
"""

import copy
import csv
import importlib.util
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCORER = ROOT / "scripts" / "score_plant.py"
LOADS = {"light": 0.3, "medium": 0.6, "heavy": 0.9}
COUNTS = range(2, 21, 2)
SEEDS = (1, 2, 3, 4, 5)
CLAIMS = tuple(f"P{k}" for k in range(1, 11))

# Per seed: the mean plus an offset shared by the controls (same tasks) and a jitter of each
# control's own that sums to zero, so the means are as written and the paired differences
# have a small spread.
TIME_OFFSET = (-40.0, -20.0, 0.0, 20.0, 40.0)  # s
TIME_JITTER = {"previous": (0.0,) * 5, "acc1": (3.0, -2.0, 1.0, -1.0, -1.0), "acc2": (-2.0, 2.0, 1.0, -1.0, 0.0)}
VELOCITY_OFFSET = (-0.004, -0.002, 0.0, 0.002, 0.004)  # m/s
VELOCITY_JITTER = {"previous": (0.0,) * 5, "acc1": (0.001, -0.001, 0.0, 0.0005, -0.0005), "acc2": (0.0,) * 5}


def meets():
    """{(load, control, n): [mean operation time s, mean velocity m/s]}."""
    m = {}
    medium_previous = {2: 6000, 4: 5000, 6: 4500, 8: 4200, 10: 4000, 12: 4300, 14: 4600, 16: 4900, 18: 5200, 20: 5500}
    medium_acc1 = {2: 5800, 4: 4800, 6: 4300, 8: 4000, 10: 3800, 12: 3600, 14: 3700, 16: 3900, 18: 4100, 20: 4300}
    for n in COUNTS:
        # light: ACC (I) 100 s and ACC (II) 50 s shorter than previous; ACC (II) 1.7 % slower than previous
        m[("light", "previous", n)] = [5000.0 - 100 * n, 0.300]
        m[("light", "acc2", n)] = [4950.0 - 100 * n, 0.295]
        m[("light", "acc1", n)] = [4900.0 - 100 * n, 0.320]
        # medium: previous best at 10, the ACCs falling to 12 and rising past 14
        m[("medium", "previous", n)] = [float(medium_previous[n]), 0.180]
        m[("medium", "acc1", n)] = [float(medium_acc1[n]), 0.200]
        m[("medium", "acc2", n)] = [medium_acc1[n] + 100.0, 0.190]
        # heavy: ACC (I) 100 s shorter but at 12 robots 100 s longer; velocities within 2 %
        m[("heavy", "previous", n)] = [8000.0 - 100 * n, 0.150]
        m[("heavy", "acc2", n)] = [7950.0 - 100 * n, 0.149]
        m[("heavy", "acc1", n)] = [(8100.0 if n == 12 else 7900.0) - 100 * n, 0.152]
    return m


def variant(*changes):
    m = copy.deepcopy(meets())
    for load, control, n, which, value in changes:
        m[(load, control, n)][0 if which == "time" else 1] = value
    return m


NOISY = {("light", "acc2", 10): (4000 - 30.0, 4000 + 25.0, 4000 - 20.0, 4000 + 20.0, 4000 - 5.0)}  # - previous's
# variant: (means, per-seed times that replace the construction's, failed runs, the claims it misses)
VARIANTS = {
    "meets": (meets(), {}, (), set()),
    "p1_within_noise": (meets(), NOISY, (), {"P1"}),  # ACC (II) 2 s shorter on average, p = 0.44
    "p2_previous_better_at_14": (variant(("medium", "previous", 14, "time", 3900.0)), {}, (), {"P2"}),
    "p2_acc2_flat_at_8": (variant(("medium", "acc2", 8, "time", 4400.0)), {}, (), {"P2"}),
    "p3_acc1_falls_at_16": (variant(("medium", "acc1", 16, "time", 3500.0)), {}, (), {"P3"}),
    "p3_acc2_behind_at_18": (variant(("medium", "acc2", 18, "time", 5250.0)), {}, (), {"P3"}),
    "p4_acc1_behind_at_8": (variant(("heavy", "acc1", 8, "time", 7300.0)), {}, (), {"P4", "P6"}),
    "p5_acc2_behind_at_20": (variant(("heavy", "acc2", 20, "time", 6010.0)), {}, (), {"P5"}),
    "p6_acc1_behind_acc2_at_2": (variant(("light", "acc1", 2, "time", 4760.0)), {}, (), {"P6"}),
    "p7_acc1_not_faster_at_14": (variant(("light", "acc1", 14, "velocity", 0.300)), {}, (), {"P7"}),
    "p8_acc2_slower_at_6": (variant(("light", "acc2", 6, "velocity", 0.280)), {}, (), {"P8"}),
    "p9_acc1_as_acc2_at_10": (variant(("medium", "acc1", 10, "velocity", 0.190)), {}, (), {"P9"}),
    "p10_spread_at_4": (variant(("heavy", "acc1", 4, "velocity", 0.160)), {}, (), {"P10"}),
    "failed_run": (meets(), {}, (("light", "acc1", 10, 3),), {"P1", "P6", "P7"}),
}
HEADER = ["plant.probability", "control", "plant.robots", "seed", "status", "operation_time", "mean_velocity", "run"]


def write_sweep(directory, means, times=None, failed=(), drop=None):
    directory.mkdir(parents=True)
    rows = []
    for (load, control, n), (time, velocity) in means.items():
        for k, seed in enumerate(SEEDS):
            t = time + TIME_OFFSET[k] + TIME_JITTER[control][k]
            if times and (load, control, n) in times:
                t = times[(load, control, n)][k] + TIME_OFFSET[k]
            v = velocity + VELOCITY_OFFSET[k] + VELOCITY_JITTER[control][k]
            status = "failed" if (load, control, n, seed) in failed else "completed"
            rows.append([LOADS[load], control, n, seed, status, f"{t:.3f}", f"{v:.5f}", "x"])
    header = [h for h in HEADER if h != drop]
    rows = [[c for h, c in zip(HEADER, r) if h != drop] for r in rows]
    with (directory / "results.csv").open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        out.writerows(rows)
    return directory


def score(directory, *extra):
    return subprocess.run([str(SCORER), str(directory), *map(str, extra)], capture_output=True, text=True)


def scorer_module():
    """The scorer as a module: the variants are scored in this process (scipy is imported once), the command
    line is run on "meets" and on bad input."""
    sys.path.insert(0, str(SCORER.parent))  # its jamlab_files, as when it runs as a script
    spec = importlib.util.spec_from_file_location("score_plant", SCORER)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class Claims(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory()
        module = scorer_module()
        cls.results = {}
        for name, (means, times, failed, _) in VARIANTS.items():
            directory = write_sweep(pathlib.Path(cls.scratch.name) / name, means, times, failed)
            cls.results[name] = module.score(module.read_rows(directory))
        directory = pathlib.Path(cls.scratch.name) / "meets"
        cls.done = score(directory, "--json", directory / "claims.json", "--markdown", directory / "claims.md")
        cls.written = json.loads((directory / "claims.json").read_text()) if cls.done.returncode == 0 else None

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_each_claim_is_met_and_missed_as_worked_out(self):
        for name, (_, _, _, missed) in VARIANTS.items():
            result = self.results[name]
            self.assertEqual({c for c in CLAIMS if not result["claims"][c]["met"]}, missed,
                             f"{name}: " + "; ".join(f"{c} {r['reason']}" for c, r in result["claims"].items()))

    def test_the_reasons(self):
        def reason(name, claim):
            return self.results[name]["claims"][claim]["reason"]
        self.assertEqual(reason("meets", "P4"), "holds at every robot count it reads")
        self.assertIn("ACC (II) not shorter than previous at 10 (light, p = 0.43)", reason("p1_within_noise", "P1"))
        self.assertIn("previous not above its 10-robot time at 14", reason("p2_previous_better_at_14", "P2"))
        self.assertIn("ACC (II) not shorter at 8 than at 6", reason("p2_acc2_flat_at_8", "P2"))
        self.assertIn("ACC (I) not above its shortest (N <= 14) at 16", reason("p3_acc1_falls_at_16", "P3"))
        self.assertIn("ACC (I) not shorter than previous at 8 (heavy", reason("p4_acc1_behind_at_8", "P4"))
        self.assertIn("spread 6.9% at 4 (heavy)", reason("p10_spread_at_4", "P10"))
        self.assertIn("ACC (I) at 10 robots, light tasks: a run not completed", reason("failed_run", "P1"))
        self.assertEqual(self.results["meets"]["claims_met"], 10)
        self.assertEqual(self.results["failed_run"]["not_completed"], 1)

    def test_the_command_line(self):
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        self.assertIn("| P6 | **yes** | holds at every robot count it reads |", self.done.stdout)
        self.assertIn("10 of 10 plant claims met over seeds 1, 2, 3, 4, 5", self.done.stdout)
        self.assertEqual(self.written["claims"], self.results["meets"]["claims"])
        self.assertIn("except for the system with 12 robot", self.written["definitions"]["P4"]["paper"])


class Refusals(unittest.TestCase):
    def test_bad_input_is_one_line_and_exit_2(self):
        with tempfile.TemporaryDirectory() as scratch:
            root = pathlib.Path(scratch)
            no_seed = write_sweep(root / "no-seed", meets(), drop="seed")
            done = score(no_seed, "--json", root / "out.json")
            self.assertEqual(done.returncode, 2)
            self.assertEqual(len(done.stderr.splitlines()), 1)
            self.assertIn("missing column(s) seed", done.stderr)
            self.assertFalse((root / "out.json").exists())
            done = score(root / "absent")
            self.assertEqual(done.returncode, 2)
            self.assertIn("not a jamlab sweep directory", done.stderr)


if __name__ == "__main__":
    unittest.main()
