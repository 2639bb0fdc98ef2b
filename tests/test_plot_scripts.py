#!/usr/bin/python3
"""scripts/plot_tracks.py and scripts/plot_figures.py on hand-made inputs (no SUMO): a bare
trajectory CSV's perimeter as `jamlab analyze` infers it, the colour scale from the data, the
fleet groups drawn apart, the time unit of Figs. 5 and 7 from the data, and bad input as one
line with exit status 2.

    tests/test_plot_scripts.py JAMLAB_BINARY
"""

import csv
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parent.parent
TRACKS = ROOT / "scripts" / "plot_tracks.py"
FIGURES = ROOT / "scripts" / "plot_figures.py"
JAMLAB = None  # from the command line


def write_ring(path, perimeter=100.0, speeds=(5.0, 4.0), seconds=60, groups=None):
    """Vehicles driving a loop at constant speeds, 1 s steps: each passes s = 0 every perimeter / speed s."""
    with path.open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["time", "robot", "s", "distance", "speed"] + (["group"] if groups else []))
        for t in range(seconds + 1):
            for robot, speed in enumerate(speeds):
                start = robot * perimeter / len(speeds)
                distance = speed * t
                row = [t, robot, f"{(start + distance) % perimeter:.4f}", f"{distance:.4f}", speed]
                out.writerow(row + ([groups[robot]] if groups else []))


def run(script, *arguments):
    return subprocess.run([str(script), *map(str, arguments)], capture_output=True, text=True)


class PlotTracks(unittest.TestCase):
    def setUp(self):
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="jamlab-plot-"))

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_a_bare_csv_takes_the_perimeter_analyze_infers(self):
        write_ring(self.dir / "ring.csv", perimeter=100.0)
        done = run(TRACKS, self.dir / "ring.csv", "-o", self.dir / "tracks", "--jamlab", JAMLAB)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("Position on the 100 m loop [m]", (self.dir / "tracks.svg").read_text())

    def test_a_perimeter_that_cannot_be_inferred_is_one_line_and_exit_two(self):
        write_ring(self.dir / "short.csv", perimeter=100.0, seconds=5)  # nobody reaches s = 0 again
        done = run(TRACKS, self.dir / "short.csv", "-o", self.dir / "tracks", "--jamlab", JAMLAB)
        self.assertEqual(done.returncode, 2)
        self.assertEqual(done.stderr.count("\n"), 1, done.stderr)
        self.assertTrue(done.stderr.startswith(f"plot_tracks: error: {self.dir / 'short.csv'}: the loop's length cannot "
                                               "be inferred (no robot passes s = 0"), done.stderr)
        self.assertFalse((self.dir / "tracks.svg").exists())

    def test_bad_input_is_one_line_and_exit_two(self):
        done = run(TRACKS, self.dir / "nothing", "-o", self.dir / "tracks")
        self.assertEqual(done.returncode, 2)
        self.assertEqual(done.stderr, f"plot_tracks: error: {self.dir / 'nothing'}: no such run directory or trajectory "
                                      "file\n")

    def test_the_colour_scale_follows_the_data_unless_given(self):
        run_dir = self.dir / "run"
        run_dir.mkdir()
        write_ring(run_dir / "trajectories.csv", perimeter=100.0, speeds=(10.0, 8.0))
        # A speed limit of 30 m/s, three times the fastest speed driven.
        (run_dir / "summary.json").write_text(json.dumps(
            {"configuration": {"circuit": {"perimeter": 100.0, "robots": 2}, "robot": {"speed_limit": 30.0}}}))
        done = run(TRACKS, run_dir, "-o", self.dir / "tracks", "--speed-unit", "kmh")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("(colour scale 0 to 36 km/h)", done.stdout)
        done = run(TRACKS, run_dir, "-o", self.dir / "tracks", "--speed-unit", "kmh", "--speed-max", "108")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("(colour scale 0 to 108 km/h)", done.stdout)

    def test_fleet_groups_but_the_largest_are_named_in_a_legend(self):
        write_ring(self.dir / "mixed.csv", perimeter=100.0, speeds=(5.0, 5.0, 5.0, 5.0),
                   groups=["human", "human", "av", "human"])
        done = run(TRACKS, self.dir / "mixed.csv", "-o", self.dir / "tracks", "--perimeter", "100")
        self.assertEqual(done.returncode, 0, done.stderr)
        svg = (self.dir / "tracks.svg").read_text()
        self.assertIn("av (robot 2)", svg)
        self.assertNotIn("human (", svg)


class PlotFigures(unittest.TestCase):
    def setUp(self):
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="jamlab-plot-"))

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write_results(self, circulating_times):
        path = self.dir / "results.csv"
        with path.open("w", newline="") as f:
            out = csv.writer(f, lineterminator="\n")
            out.writerow(["control", "circuit.robots", "status", "circulating_time", "mean_velocity", "run"])
            for robots, seconds in circulating_times.items():
                out.writerow(["acc1", robots, "completed", seconds, 1.0, f"runs/robots={robots}"])
        return path

    def test_the_circulating_time_axis_takes_its_unit_from_the_data(self):
        for times, unit in (({10: 250.0, 20: 380.0}, "s"), ({10: 1200.0, 20: 3000.0}, "min"),
                            ({10: 20000.0, 20: 30000.0}, "h")):
            with self.subTest(unit=unit):
                done = run(FIGURES, "circuit", self.write_results(times), "-o", self.dir / unit)
                self.assertEqual(done.returncode, 0, done.stderr)
                self.assertIn(f"Circulating time [{unit}]", (self.dir / unit / "fig5-circulating-time.svg").read_text())

    def test_bad_input_is_one_line_and_exit_two(self):
        done = run(FIGURES, "plant", self.write_results({10: 250.0}), "-o", self.dir / "out")
        self.assertEqual(done.returncode, 2)
        self.assertEqual(done.stderr.count("\n"), 1, done.stderr)
        self.assertTrue(done.stderr.startswith("plot_figures: error: "), done.stderr)
        self.assertFalse((self.dir / "out").exists())


if __name__ == "__main__":
    JAMLAB = pathlib.Path(sys.argv.pop(1)).resolve()
    unittest.main()
