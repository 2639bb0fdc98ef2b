#!/usr/bin/python3
"""scripts/make_report.py and scripts/run_sensitivity.py on hand-made results: two main jobs (a
literal reading and a preset differing in two values), their strict scores, a scored +-20 % move,
and a report configuration naming them.

    tests/test_make_report.py
"""

import csv
import importlib.util
import json
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
CLAIMS = ("S1", "S2", "S3", "S4", "S5", "S6", "S7")


def write_main_job(results, configuration, met, seeds=("1", "2", "3")):
    """A main job's sweep (only its ACC (I) run at 20 robots, with the resolved configuration) and claims.json in
    which claim c is met in met[c] of the seeds."""
    sweep = results / "fig5-fig8-circuit"
    run = sweep / "runs" / "control=acc1_robots=20_seed=1"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"jamlab_build": "0123456789abcdef", "configuration": configuration,
                                                 "results": {"status": "completed"}}))
    with (sweep / "results.csv").open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["control", "circuit.robots", "seed", "status", "mean_velocity", "collisions", "run"])
        out.writerow(["acc1", 20, 1, "completed", 0.8, 0, "runs/control=acc1_robots=20_seed=1"])
    write_claims(results / "claims.json", met, seeds)


def combination(axes, met, seeds):
    per_seed = {s: {"claims": {c: {"met": k < met.get(c, 0), "reason": f"{c} in seed {s}"} for c in CLAIMS}}
                for k, s in enumerate(seeds)}
    return {"combination": "x", "axes": axes, "seeds": list(seeds), "collisions": 0,
            "claims_met": {c: met.get(c, 0) for c in CLAIMS},
            "claims_met_in_majority": sum(2 * met.get(c, 0) > len(seeds) for c in CLAIMS),
            "mean_velocities": {c: {"20": v} for c, v in (("previous", 0.2), ("acc1", 0.9), ("acc2", 0.7))},
            "per_seed": per_seed}


def write_claims(path, met, seeds, axes=None):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"combinations": [combination(axes or {}, met, seeds)]}))


LITERAL = {"control": "acc1", "seed": 1, "robot": {"restart_wait": 0.0, "length": 0.5},
           "damper": {"trigger": "stopped_leader"}, "output": {"trajectory_until": 1000.0}}
PRESET = {"control": "acc1", "seed": 1, "robot": {"restart_wait": 10.0, "length": 0.5},
          "damper": {"trigger": "braking_leader"}, "output": {"trajectory_until": 500.0}}


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.TemporaryDirectory()
        root = pathlib.Path(cls.scratch.name)
        write_main_job(root / "results" / "literal", LITERAL, {"S1": 3, "S7": 3})
        write_main_job(root / "results" / "preset", PRESET, {"S1": 3, "S5": 2, "S6": 2, "S7": 1})
        # restart_wait 8 s loses S5 (1 of 3 seeds) and gains S7; jamlab refused 12 s.
        write_claims(root / "results" / "sensitivity" / "robot.restart_wait" / "claims.json",
                     {"S1": 3, "S5": 1, "S6": 2, "S7": 3}, ("1", "2", "3"), {"robot.restart_wait": "8.0"})
        (root / "results" / "sensitivity" / "robot.restart_wait" / "moves.json").write_text(json.dumps(
            [{"factor": 0.8, "value": 8.0}, {"factor": 1.2, "value": 12.0, "refused": "must be at most 11 s"}]))
        # A search scored in two combinations, of which the exclusion names one, and one not scored yet.
        search = root / "results" / "searches" / "modes" / "claims.json"
        search.parent.mkdir(parents=True)
        search.write_text(json.dumps({"combinations": [
            combination({"damper.moving_modes": "mode_three"}, {"S1": 3, "S7": 3}, ("1", "2", "3")),
            combination({"damper.moving_modes": "modes_two_and_three"}, {"S1": 3, "S2": 3, "S7": 1}, ("1", "2", "3"))]}))
        (root / "experiments").mkdir()
        cls.config = root / "experiments" / "report.toml"
        cls.config.write_text('''preset_name = "the test preset"
figures = "../results/preset"
literal = "../results/literal"
sensitivity = "../results/sensitivity"
[[compare]]
name = "literal"
results = "../results/literal"
[[compare]]
name = "preset"
results = "../results/preset"
about = "A preset of two values."
[chosen]
"robot.restart_wait" = ["searched", "Against S5."]
[[exclusion]]
title = "A slow ACC (II) against a jam-free one"
claims = ["S2", "S7"]
argument = "Eq. (2) adds nothing to a uniform flow."
[[exclusion.search]]
name = "eq. (2) in mode 2 too"
results = "../results/searches/modes"
select = "damper.moving_modes=modes_two_and_three"
[[exclusion.search]]
name = "a noisier robot"
results = "../results/searches/noise"
how = "jamlab sweep noise.toml"
''')
        (root / "docs").mkdir()
        cls.done = subprocess.run([str(ROOT / "scripts" / "make_report.py"), "--config", str(cls.config), "--docs",
                                   str(root / "docs")], capture_output=True, text=True)
        cls.text = (root / "docs" / "reproduction.md").read_text() if cls.done.returncode == 0 else ""
        cls.root = root

    @classmethod
    def tearDownClass(cls):
        cls.scratch.cleanup()

    def test_what_is_reproduced(self):
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        self.assertIn("- **literal** (3 seeds): reproduces 2 of 7 strict circuit claims (S1, S7); does not reproduce "
                      "S2, S3, S4, S5, S6; plant not scored.", self.text)
        self.assertIn("- **preset** (3 seeds): reproduces 3 of 7 strict circuit claims (S1, S5, S6); does not "
                      "reproduce S2, S3, S4, S7", self.text)

    def test_scores_side_by_side_and_per_seed(self):
        self.assertIn("| S5 | 0/3 | **2/3** |", self.text)
        self.assertIn("| S7 | **3/3** | 1/3 |", self.text)
        self.assertIn("| 3 | **yes**: S1 in seed 3 | no: S2 in seed 3 |", self.text)
        self.assertIn("| jamlab build | `0123456789ab` | `0123456789ab` |", self.text)

    def test_the_values_that_differ_with_their_sensitivity(self):
        self.assertIn("differs from the literal reading in **2 values**", self.text)  # not output.*, seed, control
        self.assertIn("| `robot.restart_wait` | 0.0 | 10.0 | searched | Against S5. | 8: loses S5; gains S7 | "
                      "12: refused by jamlab (must be at most 11 s), not run |", self.text)
        self.assertIn("| `damper.trigger` | stopped_leader | braking_leader | not stated |  | – (not a finite number) |",
                      self.text)

    def test_a_move_run_at_a_whole_number_names_its_percentage(self):
        sys.path.insert(0, str(ROOT / "scripts"))  # its jamlab_files, as when it runs as a script
        spec = importlib.util.spec_from_file_location("make_report", ROOT / "scripts" / "make_report.py")
        report = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(report)
        centre = combination({}, {"S1": 3, "S5": 2}, ("1", "2", "3"))
        moved = {"robot.protective_stop_dwell": {
            "combinations": {22.0: combination({}, {"S1": 3, "S5": 2}, ("1", "2", "3"))},
            "moves": [{"factor": 0.8, "value": 22.0}, {"factor": 1.2, "value": 34.0}]}}
        self.assertEqual(report.sensitivity_cells(moved, "robot.protective_stop_dwell", 28.0, centre),
                         ["22 (-21 %): loses none", "34 (+21 %): not run"])

    def test_a_move_stopped_before_scoring_says_what_its_finished_runs_say(self):
        sys.path.insert(0, str(ROOT / "scripts"))
        spec = importlib.util.spec_from_file_location("make_report", ROOT / "scripts" / "make_report.py")
        report = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(report)
        with tempfile.TemporaryDirectory() as scratch:
            runs = pathlib.Path(scratch) / "circuit.insert_gap" / "sweep" / "runs"
            for name, status, error in (("a", "completed", None), ("b", "failed", "a robot could not enter"),
                                        ("c", "failed", "a robot could not enter")):
                (runs / name).mkdir(parents=True)
                (runs / name / "summary.json").write_text(json.dumps(
                    {"configuration": {"circuit": {"insert_gap": 3.6}},
                     "results": {"status": status, "error": error}}))
            (runs / "d.partial").mkdir()  # a run under way when the sweep stopped: not finished
            moved = {"circuit.insert_gap": {"combinations": {}, "moves": [{"factor": 1.2, "value": 3.6}],
                                            "unscored": report.unscored_runs(runs, "circuit.insert_gap")}}
            centre = combination({}, {"S1": 3}, ("1", "2", "3"))
            self.assertEqual(report.sensitivity_cells(moved, "circuit.insert_gap", 3.0, centre)[1],
                             "3.6: run in part and not scored (3 runs finished, 2 failed: a robot could not enter, "
                             "in b and 1 more)")

    def test_claims_that_pull_against_each_other_with_the_searches_that_failed(self):
        self.assertIn("### A slow ACC (II) against a jam-free one\n\nEq. (2) adds nothing to a uniform flow.\n", self.text)
        self.assertIn("| search | claims met in most seeds | S2 | S7 | at 20 robots, prev / I / II [m/s] |", self.text)
        self.assertIn("| eq. (2) in mode 2 too | 2 of 7 (S1, S2) | **3/3** | 1/3 | 0.20 / 0.90 / 0.70 |", self.text)
        self.assertIn("| a noisier robot | not scored yet (`jamlab sweep noise.toml`) |", self.text)

    def test_an_exclusion_without_a_search_or_naming_no_one_combination_is_bad_input(self):
        for tail, message in (('[[exclusion]]\ntitle = "t"\nclaims = ["S2"]\nargument = "a"\n', "no search"),
                              ('[[exclusion]]\ntitle = "t"\nclaims = ["S2"]\nargument = "a"\n[[exclusion.search]]\n'
                               'name = "n"\nresults = "../results/searches/modes"\n', "2 combinations match")):
            bad = self.root / "experiments" / "bad-exclusion.toml"
            bad.write_text(self.config.read_text().split("[[exclusion]]")[0] + tail)
            done = subprocess.run([str(ROOT / "scripts" / "make_report.py"), "--config", str(bad), "--docs",
                                   str(self.root / "docs-bad")], capture_output=True, text=True)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertEqual(len(done.stderr.splitlines()), 1)
            self.assertIn(message, done.stderr)
            self.assertFalse((self.root / "docs-bad" / "reproduction.md").exists())

    def test_the_claims_stand_beside_the_paper(self):
        self.assertIn("| **S6** | IV-B: \"In Fig. 6(b), on the other hand, the proposed ACC (I) solved the congestion",
                      self.text)
        self.assertIn("| **P4** | IV-C: \"For the heavy tasks, except for the system with 12 robot", self.text)

    def test_a_bad_configuration_is_one_line_and_exit_2(self):
        bad = self.root / "experiments" / "bad.toml"
        bad.write_text('[chosen]\n"robot.restart_wait" = "because"\n[[compare]]\nname = "x"\nresults = "."\n')
        done = subprocess.run([str(ROOT / "scripts" / "make_report.py"), "--config", str(bad), "--docs",
                               str(self.root / "nowhere")], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertEqual(len(done.stderr.splitlines()), 1)
        self.assertIn("chosen.\"robot.restart_wait\" must be", done.stderr)

    def test_the_sensitivity_plan(self):
        preset = self.root / "preset"
        preset.mkdir()
        (preset / "fig5-fig8-circuit.toml").write_text(
            'experiment = "circuit-acc1-20.toml"\n[set]\noutput.trajectory_until = 1000.0\n'
            '[[vary]]\nkey = "control"\nvalues = ["previous", "acc1", "acc2"]\n')
        done = subprocess.run([str(ROOT / "scripts" / "run_sensitivity.py"), str(preset), "--config", str(self.config),
                               "--out", str(self.root / "plan"), "--plan"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout, f"robot.restart_wait = 10: 8, 12 -> {self.root / 'plan' / 'robot.restart_wait'}\n")
        sweep = (self.root / "plan" / "robot.restart_wait" / "sweep.toml").read_text()
        self.assertIn(f'experiment = "{(preset / "circuit-acc1-20.toml").resolve()}"', sweep)
        self.assertIn('[set]\noutput.trajectory_until = 1000.0\n[[vary]]\nkey = "robot.restart_wait"\n'
                      'values = [8.0, 12.0]\n[[vary]]\nkey = "control"\nvalues = ["previous", "acc1", "acc2"]\n', sweep)
        done = subprocess.run([str(ROOT / "scripts" / "run_sensitivity.py"), str(preset), "--config", str(self.config),
                               "--only", "damper.trigger", "--plan"], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn("damper.trigger: not a numeric value that differs", done.stderr)


if __name__ == "__main__":
    unittest.main()
