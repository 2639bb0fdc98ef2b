"""jamlab.load / run / analyze against the jamlab program on the same experiments: the same
bytes, the same errors (as exceptions naming the key), the same metrics."""

import json
import os
import sys

import numpy
import pytest

import jamlab
from jamlab.jamlab_files import read_summary
from conftest import RING, SOURCE, cli, summary_without_run_facts

SUGIYAMA = os.path.join(SOURCE, "experiments", "sugiyama-ring.toml")
SHORT = {"duration": 40.0}


def read(path):
    with open(path, "rb") as file:
        return file.read()


@pytest.mark.parametrize("experiment, overrides", [(RING, {}), (SUGIYAMA, SHORT)])
def test_run_writes_what_the_program_writes(tmp_path, experiment, overrides):
    by_program = tmp_path / "program"
    sets = [f"--set={key}={value}" for key, value in overrides.items()]
    cli("run", experiment, *sets, "--out", str(by_program))
    result = jamlab.run(jamlab.load(experiment, set=overrides), out=tmp_path / "module")
    assert result.status == "completed"
    assert read(result.trajectory_path) == read(by_program / "trajectories.csv")
    assert summary_without_run_facts(result.summary) == summary_without_run_facts(read_summary(by_program))
    assert result.summary["jamlab_build"] == jamlab.version()["build"] != ""


def test_summary_and_trajectory_as_python_objects(tmp_path):
    result = jamlab.run(jamlab.load(RING), out=tmp_path / "run")
    frame = result.trajectory
    assert list(frame.columns[:4]) == ["time", "robot", "lap", "s"]
    assert set(frame["group"]) == {"human", "av"}
    assert len(frame) == 8 * (int(60.0 / 0.5) + 1)  # every car at every step, 0 s to 60 s
    assert frame["command"].isna().sum() > 0  # SUMO-driven rows have no command
    assert result.summary["results"]["status"] == "completed"
    assert result.summary["configuration"]["circuit"]["robots"] == 8
    # Read through output::RunSummary, the summary is the file's, key for key and value for value.
    assert result.summary == read_summary(result.directory)
    assert list(result.summary) == list(read_summary(result.directory))


def test_a_directory_without_a_summary_jamlab_wrote_is_an_input_error(tmp_path):
    with pytest.raises(jamlab.InputError, match="summary.json: no summary jamlab wrote"):
        jamlab.results.read_summary(tmp_path)
    (tmp_path / "summary.json").write_text('{"results": {}}')
    with pytest.raises(jamlab.InputError, match="summary.json: no summary jamlab wrote"):
        jamlab.results.read_summary(tmp_path)


def test_trajectory_without_pandas(tmp_path, monkeypatch):
    result = jamlab.run(jamlab.load(RING, set={"duration": 5.0}), out=tmp_path / "run")
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    arrays = result.trajectory
    assert isinstance(arrays, dict)
    assert arrays["time"].dtype == numpy.float64 and arrays["robot"].dtype == numpy.int64
    assert arrays["group"][0] in ("human", "av")
    assert numpy.isnan(arrays["command"]).any()
    assert len(arrays["speed"]) == 8 * 11


def test_the_package_reads_a_trajectory_through_the_scripts_reader(tmp_path, monkeypatch):
    # One reader of trajectories.csv for the package, the scripts and jamlab fit: python/jamlab_files.py
    # itself (the build links it into the package, scripts/jamlab_files.py links to it), no copy, is
    # what jamlab.read_trajectory parses the file with.
    source = os.path.join(SOURCE, "python", "jamlab_files.py")
    assert os.path.samefile(jamlab.jamlab_files.__file__, source)
    assert os.path.samefile(os.path.join(SOURCE, "scripts", "jamlab_files.py"), source)
    result = jamlab.run(jamlab.load(RING, set={"duration": 5.0}), out=tmp_path / "run")
    header, rows = jamlab.jamlab_files.read_trajectory(result.trajectory_path)
    read_by_the_scripts_reader = []
    reader = jamlab.jamlab_files.read_trajectory
    monkeypatch.setattr(jamlab.jamlab_files, "read_trajectory",
                        lambda path: read_by_the_scripts_reader.append(path) or reader(path))
    frame = jamlab.read_trajectory(result.trajectory_path)
    assert read_by_the_scripts_reader == [result.trajectory_path]
    assert list(frame.columns) == header and len(frame) == len(rows) == 8 * 11
    assert list(frame["edge"]) == [row["edge"] for row in rows]
    assert list(frame["s"]) == [float(row["s"]) for row in rows]
    with pytest.raises(jamlab.jamlab_files.FileProblem, match="trajectories.csv: no such file"):
        jamlab.read_trajectory(tmp_path / "trajectories.csv")


def test_a_temporary_run_directory_goes_with_its_result():
    result = jamlab.run(jamlab.load(RING, set={"duration": 5.0}))
    directory = result.directory
    assert os.path.exists(os.path.join(directory, "summary.json"))
    del result
    assert not os.path.exists(directory)


def test_jam_metrics_and_analyze_agree_with_the_program(tmp_path):
    result = jamlab.run(jamlab.load(SUGIYAMA, set=SHORT), out=tmp_path / "run")
    assert result.jam_metrics() == result.summary["results"]["jam_metrics"]
    options = ["--slow-speed", "3", "--from", "10", "--until", "35", "--json"]
    by_program = json.loads(cli("analyze", result.trajectory_path, *options).stdout)
    # The program's --json also gives the loop length it used; the metrics are what analyze() returns.
    assert by_program.pop("perimeter") == 230.0
    assert jamlab.analyze(result.trajectory_path, slow_speed=3, window=(10, 35)) == by_program
    assert result.jam_metrics(slow_speed=3, window=(10, 35)) == by_program
    # A DataFrame alone carries no run definition: the perimeter and [jam] table are given.
    jam = result.summary["configuration"]["jam"]
    in_memory = jamlab.analyze(result.trajectory, perimeter=230.0, slow_speed=3, cluster_gap=jam["cluster_gap"],
                               min_duration=jam["min_duration"], min_size=jam["min_size"], braking=jam["braking"],
                               window=(10, 35))
    assert in_memory == by_program  # pandas writes each number back as the double it read


def test_load_errors_are_exceptions_naming_the_key():
    with pytest.raises(jamlab.InputError, match=r"circuit\.robots") as error:
        jamlab.load(RING, set={"circuit.robots": -3})
    assert isinstance(error.value, ValueError)
    with pytest.raises(jamlab.InputError, match="no_such_key"):
        jamlab.load(RING, set={"no_such_key": 1})
    with pytest.raises(jamlab.InputError, match="no_such_file.toml"):
        jamlab.load("no_such_file.toml")


def test_load_errors_match_the_program(tmp_path):
    by_program = cli("run", RING, "--set", "step_length=-1", "--out", str(tmp_path / "x"), check=False)
    assert by_program.returncode == 2
    with pytest.raises(jamlab.InputError) as error:
        jamlab.load(RING, set={"step_length": -1})
    assert by_program.stderr.strip() == f"jamlab: error: {error.value}"


def test_set_values_keep_their_types():
    experiment = jamlab.load(RING, set={"seed": 9, "circuit.laps": 50, "output.fcd": True, "control": "acc2",
                                        "robot.accelerations": [0.5, 1.0], "robot.acceleration_band_speeds": [2.0]})
    configuration = experiment.configuration
    assert configuration["seed"] == 9
    assert configuration["output"]["fcd"] is True
    with pytest.raises(jamlab.InputError, match="dict"):
        jamlab.load(RING, set={"seed": {}})


def test_a_failed_run_raises_with_its_result(tmp_path):
    with pytest.raises(jamlab.RunFailed, match="max_time") as failed:
        jamlab.run(jamlab.load(RING, set={"max_time": 10.0, "duration": 30.0}), out=tmp_path / "run")
    result = failed.value.result
    assert result.status == "failed"
    assert result.summary["results"]["status"] == "failed"
    assert os.path.exists(result.trajectory_path)


def test_analyze_errors_name_the_file(tmp_path):
    bad = tmp_path / "trajectories.csv"
    bad.write_text("time,robot\n0,0\n")
    with pytest.raises(jamlab.InputError, match="trajectories.csv"):
        jamlab.analyze(bad)
