"""jamlab.Session: a run driven step by step from Python through the one run loop."""

import os
import sys

import numpy
import pytest

import jamlab
from conftest import HERE, RING, summary_without_run_facts
from wave_law import wave

AV = 7  # the ring's last car, of group "av": IDM until 20 s, then ACC (I)
HUMAN = 0


def read(path):
    with open(path, "rb") as file:
        return file.read()


def test_a_session_that_commands_nothing_is_the_normal_run(tmp_path):
    experiment = jamlab.load(RING)
    normal = jamlab.run(experiment, out=tmp_path / "run")
    with jamlab.Session(experiment, out=tmp_path / "session") as s:
        steps = 0
        while s.step():
            steps += 1
    assert steps == int(60.0 / 0.5)
    assert read(s.result.trajectory_path) == read(normal.trajectory_path)
    assert summary_without_run_facts(s.result.summary) == summary_without_run_facts(normal.summary)


def test_observations_are_the_step_about_to_be_taken():
    with jamlab.Session(jamlab.load(RING)) as s:
        o = s.observations()
        assert o["time"] == 0.0 == s.time
        assert list(o["group"]) == ["human"] * 6 + ["av"] * 2
        for name in ("speed", "gap", "leader_speed", "destination", "command"):
            assert o[name].shape == (8,) and o[name].dtype == numpy.float64
        assert o["leader"].dtype == numpy.int32 and o["present"].all()
        assert numpy.all(o["speed"] == 0.0)  # inserted at rest
        # In a queue, each car's leader is the next one round the ring.
        assert sorted(o["leader"]) == list(range(8))
        assert not o["law_driven"].any() and numpy.isnan(o["command"]).all()  # IDM drives everyone until 20 s
        s.step(int(20.0 / 0.5))
        o = s.observations()
        assert o["time"] == 20.0
        assert list(o["law_driven"]) == [False] * 6 + [True] * 2
        assert numpy.isfinite(o["command"][6:]).all() and numpy.isnan(o["command"][:6]).all()
        o["speed"][:] = -1.0  # a copy: the session's own stay as they were
        assert (s.observations()["speed"] >= 0.0).all()


def test_a_commanded_law_driven_car_drives_at_the_commanded_speed(tmp_path):
    with jamlab.Session(jamlab.load(RING), out=tmp_path / "run") as s:
        s.step(int(30.0 / 0.5))
        commanded = []
        for k in range(10):
            speed = 3.0 + 0.1 * k
            s.command([AV], [speed])
            commanded.append((s.time, speed))
            s.step()
        s.run_to_end()
    frame = s.result.trajectory
    av = frame[frame["robot"] == AV].set_index("time")
    for time, speed in commanded:
        assert av.loc[time, "command"] == pytest.approx(speed, abs=1e-6)
        assert av.loc[time + 0.5, "speed"] == pytest.approx(speed, abs=1e-6)  # Euler: driven the next step
        assert numpy.isnan(av.loc[time, "mode"])  # mode 0: no mode shown
    # The rest of the run: its law again.
    assert av.loc[40.0, "command"] != pytest.approx(3.9, abs=1e-3)


def test_a_commanded_sumo_driven_car_keeps_sumo_limits(tmp_path):
    with jamlab.Session(jamlab.load(RING), out=tmp_path / "run") as s:
        s.step(int(30.0 / 0.5))
        before = s.observations()["speed"][HUMAN]
        assert before > 2.0
        for _ in range(4):
            s.command(HUMAN, 0.0)  # a full stop at once is beyond its braking of 3 m/s^2
            s.step()
        after = s.observations()["speed"][HUMAN]
        assert after == pytest.approx(max(0.0, before - 4 * 0.5 * 3.0), abs=1e-6)


def test_bad_commands_are_input_errors():
    with jamlab.Session(jamlab.load(RING)) as s:
        with pytest.raises(jamlab.InputError, match="vehicle 8: the run holds vehicles 0 to 7"):
            s.command([8], [1.0])
        with pytest.raises(jamlab.InputError, match="vehicle 2: speed -1 is not a finite speed"):
            s.command([2], [-1.0])
        with pytest.raises(jamlab.InputError, match="not a finite speed"):
            s.command([2], [float("nan")])
        with pytest.raises(jamlab.InputError, match="2 vehicles but 1 speeds"):
            s.command([1, 2], [1.0])


def test_one_simulation_per_process(tmp_path):
    experiment = jamlab.load(RING, set={"duration": 2.0})
    with jamlab.Session(experiment):
        with pytest.raises(jamlab.SimulationError, match="one per process"):
            jamlab.run(experiment)
        with pytest.raises(jamlab.SimulationError, match="one per process"):
            jamlab.Session(experiment)
    assert jamlab.run(experiment).status == "completed"  # the first one closed: free again


def test_leaving_before_the_end_writes_nothing(tmp_path):
    out = tmp_path / "run"
    with jamlab.Session(jamlab.load(RING), out=out) as s:
        s.step(10)
    assert s.result is None
    assert not os.path.exists(out) and not os.path.exists(f"{out}.partial")
    with pytest.raises(jamlab.SimulationError, match="closed"):
        s.step()


def test_a_python_law_in_a_session_runs_in_this_interpreter(tmp_path):
    law = tmp_path / "steady.py"
    law.write_text(
        "import sys\n"
        "calls = 0\n"
        "class Steady:\n"
        "    def __init__(self, parameters, run):\n"
        "        pass\n"
        "    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):\n"
        "        global calls\n"
        "        calls += 1\n"
        "        return speed * 0.0 + 2.0\n")
    experiment = jamlab.load(RING, set={"fleet.av.control": f"python:{law}:Steady", "duration": 30.0})
    with jamlab.Session(experiment, out=tmp_path / "run") as s:
        s.run_to_end()
    module = sys.modules["_jamlab_law_steady"]  # the law's module, in this very interpreter
    assert module.calls == int((30.0 - 20.0) / 0.5) + 1
    av = s.result.trajectory.query(f"robot == {AV} and time > 20.0")
    assert (av["command"] == 2.0).all()



AVS = [6, 7]  # the ring's "av" group


def drive_by_law_and_by_session(tmp_path, overrides):
    """The AVs driven at wave(t) from 20 s by a python: law, and by command() in a session
    (their law ACC (I)): the two Results."""
    law = os.path.join(HERE, "wave_law.py")
    by_law = jamlab.run(jamlab.load(RING, set={**overrides, "fleet.av.control": f"python:{law}:Wave"}),
                        out=tmp_path / "law")
    with jamlab.Session(jamlab.load(RING, set=overrides), out=tmp_path / "session") as s:
        s.step(int(20.0 / 0.5))  # the AVs' law drives them from 20 s
        while True:
            s.command(AVS, [wave(s.time)] * len(AVS))
            if not s.step():
                break
    assert s.result.summary["results"]["collisions"] == 0 == by_law.summary["results"]["collisions"]
    return by_law, s.result


def test_a_command_takes_the_way_of_a_law_command(tmp_path):
    # What the step does to a law's command (robot.max_deceleration's bound, the actuation
    # lag) it does to the session's, so the trajectories are the same bytes.
    by_law, by_session = drive_by_law_and_by_session(
        tmp_path, {"robot.actuation_delay": 1.0, "fleet.av.robot.max_deceleration": 1.0})  # s, m/s^2
    assert read(by_session.trajectory_path) == read(by_law.trajectory_path)
    # Both settings acted on these commands, so the equality above says something.
    av = by_session.trajectory.query("robot == 7 and time >= 20.0")
    waves = av["time"].map(wave)
    bounded = waves < av["speed"] - 0.5  # braking harder than 1 m/s^2 for 0.5 s
    assert bounded.sum() > 0
    assert numpy.allclose(av["command"][bounded], av["speed"][bounded] - 0.5)
    lagged = waves > av["speed"] + 0.1
    assert (av["command"][lagged] < waves[lagged] - 0.1).sum() > 0


def test_a_command_braking_harder_than_the_car_is_warned_of_as_a_law_command(tmp_path):
    # 8 to 1 m/s in a step of 0.5 s is 14 m/s^2 against braking_rate = 3.
    by_law, by_session = drive_by_law_and_by_session(tmp_path, {})
    assert read(by_session.trajectory_path) == read(by_law.trajectory_path)
    assert any(w.startswith("a law braked harder than robot.braking_rate") for w in by_law.warnings)
    assert by_session.warnings == by_law.warnings
