"""The fit's own logic without SUMO: study checks, what-changed, objective parts worked out by hand."""

import math
import os
import textwrap
import tomllib

import pytest

from jamlab_fit import driver, objective, runs, study

BASE = """
experiment = "ring.toml"
seeds = 3
[[parameter]]
key = "robot.accelerations[0]"
low = 0.5
high = 2.0
[[parameter]]
key = "robot.response_time"
type = "int"
low = 1
high = 4
[[parameter]]
key = "control"
type = "categorical"
choices = ["sumo:IDM", "sumo:Krauss"]
[objective]
aggregate = "quantile"
quantile = 0.5
[[objective.target]]
field = "jam_metrics.jam_front_speed"
value = -5.5
tolerance = 0.5
"""


def write(tmp_path, text, name="study.toml"):
    (tmp_path / "ring.toml").write_text("")
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return str(path)


def test_a_study_reads_as_written(tmp_path):
    s = study.load(write(tmp_path, BASE))
    assert s.seeds == [1, 2, 3]
    assert [(p.key, p.index, p.kind) for p in s.parameters] == [
        ("robot.accelerations", 0, "float"), ("robot.response_time", None, "int"), ("control", None, "categorical")]
    assert s.parts == ["target:jam_metrics.jam_front_speed"]
    assert (s.sampler, s.batch, s.aggregate, s.quantile) == ("tpe", 2, "quantile", 0.5)


@pytest.mark.parametrize("old, new, message", [
    ("seeds = 3", "seeds = 3\nsead = 1", "sead: unknown key"),
    ("low = 0.5", "low = 2.5", "parameter[0].high: must exceed low (2.5), got 2.0"),
    ("low = 1\n", "low = 1.5\n", "parameter[1].low: must be an integer"),
    ('choices = ["sumo:IDM", "sumo:Krauss"]', 'choices = ["sumo:IDM"]', "needs at least two values"),
    ("quantile = 0.5", "quantile = 1.5", "quantile: must lie in [0, 1]"),
    ('aggregate = "quantile"\n', 'aggregate = "median"\n', "aggregate: must be one of mean, worst, quantile"),
    ('field = "jam_metrics.jam_front_speed"', 'field = "jam_metrics.front"', None),
    ("tolerance = 0.5", "tolerance = 0", "tolerance: must be positive"),
    ('key = "control"', 'key = "robot.accelerations[0]"', "fitted twice"),
    ('key = "robot.accelerations[0]"', 'key = "robot.accelerations[1]"', "give every element from [0] up"),
])
def test_bad_studies_name_the_key(tmp_path, old, new, message):
    assert old in BASE
    path = write(tmp_path, BASE.replace(old, new, 1))
    if message is None:  # checked by the driver against the result fields
        s = study.load(path)
        assert "no result field" in objective.check_field(s.targets[0].field)
        return
    with pytest.raises(study.StudyError, match=None) as error:
        study.load(path)
    assert message in str(error.value) and path in str(error.value)


def test_result_fields_are_checked_by_their_shape():
    assert objective.check_field("mean_velocity") is None
    assert objective.check_field("laps.min") is None
    assert objective.check_field("jam_metrics.jam_front_speed_kmh") is None
    assert objective.check_field("jam_metrics.groups.av.speed_stddev") is None
    assert objective.check_field("groups.human.mean_velocity") is None
    assert "no result field" in objective.check_field("mean_speed")  # a jam metric, not a result
    assert "no result field" in objective.check_field("groups.av.flow")


def test_what_changed_is_named_key_by_key(tmp_path):
    path = write(tmp_path, BASE)
    before = study.load(path)
    record = {"content": before.content, "digests": before.digests}
    assert study.changes(record, study.load(path)) == []
    write(tmp_path, BASE.replace("high = 2.0", "high = 3.0").replace("seeds = 3", "seeds = 3\ntrials = 50"))
    assert study.changes(record, study.load(path)) == ["parameter[0].high: 2.0 -> 3.0"]  # the budget may change
    (tmp_path / "ring.toml").write_text("seed = 2\n")
    assert study.changes(record, study.load(path))[-1] == f"{tmp_path / 'ring.toml'} changed"


def test_a_candidate_is_a_sweep_over_the_seeds(tmp_path):
    s = study.load(write(tmp_path, BASE))
    text = runs.sweep_text(s, {"robot.accelerations[0]": 1.25, "robot.response_time": 2, "control": "sumo:IDM"}, s.seeds)
    sweep = tomllib.loads(text)
    assert sweep["experiment"] == str(tmp_path / "ring.toml")
    assert sweep["set"] == {"robot": {"accelerations": [1.25], "response_time": 2}, "control": "sumo:IDM"}
    assert sweep["vary"] == [{"key": "seed", "values": [1, 2, 3]}]


AXES = """
[[vary]]
key = "circuit.robots"
from = 4
to = 6
[[vary]]
key = "robot.speed_limit"
values = [10.0, 12.0]
[[objective.sweep]]
function = "claims.py:unmet"
weight = 2.0
"""


def test_a_candidate_also_runs_the_studys_axes_before_the_seeds(tmp_path):
    (tmp_path / "claims.py").write_text("def unmet(directory, seeds):\n    return {s: 0.0 for s in seeds}\n")
    s = study.load(write(tmp_path, BASE + AXES))
    assert s.parts == ["target:jam_metrics.jam_front_speed", "sweep:unmet"]
    assert [a.key for a in s.axes] == ["circuit.robots", "robot.speed_limit"]
    sweep = tomllib.loads(runs.sweep_text(s, {"robot.accelerations[0]": 1.0, "robot.response_time": 2,
                                              "control": "sumo:IDM"}, s.seeds))
    assert sweep["vary"] == [{"key": "circuit.robots", "from": 4, "to": 6},
                             {"key": "robot.speed_limit", "values": [10.0, 12.0]}, {"key": "seed", "values": [1, 2, 3]}]


@pytest.mark.parametrize("old, new, message", [
    ('key = "circuit.robots"', 'key = "seed"', "vary[0].key: the seeds are the study's own `seeds`"),
    ('key = "circuit.robots"', 'key = "robot.response_time"', "is a [[parameter]]: fit it or vary it, not both"),
    ('key = "circuit.robots"', 'key = "robot.speed_limit"', "varies a key twice"),
    ("to = 6", "to = 3", "vary[0].to: must be at least from (4), got 3"),
    ("values = [10.0, 12.0]", "values = []", "vary[1].values: must list at least one value"),
    ("values = [10.0, 12.0]", "values = [10.0]\nfrom = 1", "give values, or from and to, not both"),
    ('function = "claims.py:unmet"', 'function = "nowhere.py:unmet"', "objective.sweep[0].function: no such file"),
    ('function = "claims.py:unmet"', 'function = "claims.py"', "must be file.py:function"),
])
def test_bad_axes_and_sweep_objectives_name_the_key(tmp_path, old, new, message):
    (tmp_path / "claims.py").write_text("def unmet(directory, seeds):\n    return {}\n")
    text = BASE + AXES
    assert old in text
    with pytest.raises(study.StudyError) as error:
        study.load(write(tmp_path, text.replace(old, new, 1)))
    assert message in str(error.value)


def test_a_sweep_objective_gives_each_seed_its_value_or_fails_the_trial(tmp_path):
    (tmp_path / "claims.py").write_text(textwrap.dedent("""
        def unmet(directory, seeds):
            return {str(s): 7 - s for s in seeds if s != 3} | ({3: float("nan")} if "nan" in directory else {})
        """))
    o = objective.Objective(study.load(write(tmp_path, BASE + AXES)))
    with pytest.raises(objective.TrialFailure, match="returned no value for seed 3"):
        o.score_sweep("/a/candidate", [1, 2, 3])
    assert o.score_sweep("/a/candidate", [1, 2]) == {1: {"sweep:unmet": 6.0}, 2: {"sweep:unmet": 5.0}}
    with pytest.raises(objective.TrialFailure, match="returned nan for seed 3"):
        o.score_sweep("/a/nan", [1, 2, 3])
    assert o.total({"target:jam_metrics.jam_front_speed": 1.5, "sweep:unmet": 6.0}) == 13.5
    assert driver.mean_parts([{"a": 1.0, "b": 4.0}, {"a": 2.0, "b": 0.0}]) == {"a": 1.5, "b": 2.0}


def test_robust_copies_move_one_value_at_a_time_within_bounds(tmp_path):
    s = study.load(write(tmp_path, BASE + "[objective.robust]\nperturbation = 0.1\n"))
    copies = driver.robust_copies(s, {"robot.accelerations[0]": 1.9, "robot.response_time": 2, "control": "sumo:IDM"})
    assert copies == {
        "robot.accelerations[0]-minus": {"robot.accelerations[0]": pytest.approx(1.71), "robot.response_time": 2,
                                         "control": "sumo:IDM"},
        "robot.accelerations[0]-plus": {"robot.accelerations[0]": 2.0, "robot.response_time": 2, "control": "sumo:IDM"},
        "robot.response_time-minus": {"robot.accelerations[0]": 1.9, "robot.response_time": 1, "control": "sumo:IDM"},
        "robot.response_time-plus": {"robot.accelerations[0]": 1.9, "robot.response_time": 3, "control": "sumo:IDM"},
    }


def test_trajectory_rmse_aligns_vehicles_by_id_and_time(tmp_path):
    reference = tmp_path / "reference.csv"
    reference.write_text("time,robot,speed,gap\n0.00,0,1.0,5\n0.00,1,2.0,6\n1.00,0,3.0,7\n1.00,1,4.0,8\n")
    run = tmp_path / "run.csv"  # rows in another order, one vehicle faster by 1 and 3 m/s; an extra time
    run.write_text("time,robot,lap,speed,gap\n1.00,1,0,7.0,8\n0.00,1,0,3.0,6\n0.00,0,0,1.0,5\n1.00,0,0,3.0,7\n"
                   "2.00,0,0,9.0,7\n")
    part = study.TrajectoryPart(reference=str(reference), quantity="speed", scale=1.0, weight=1.0, time_from=0.0,
                                time_until=math.inf)
    assert objective.Reference(part).rmse(str(run)) == pytest.approx(math.sqrt((0 + 1 + 0 + 9) / 4))
    part.quantity = "gap"
    assert objective.Reference(part).rmse(str(run)) == 0.0
    part.quantity, part.time_from = "speed", 0.5  # only t = 1: errors 0 and 3
    assert objective.Reference(part).rmse(str(run)) == pytest.approx(math.sqrt(9 / 2))
    run.write_text("time,robot,speed,gap\n1.00,0,3.0,7\n")  # vehicle 1 is missing
    with pytest.raises(objective.TrialFailure, match="lacks 1 of the reference's 2"):
        objective.Reference(part).rmse(str(run))


def test_an_fcd_reference_names_vehicles_as_sumo_does(tmp_path):
    fcd = tmp_path / "fcd.xml"
    fcd.write_text('<fcd-export><timestep time="0.00"><vehicle id="r0" speed="1.00"/><vehicle id="r1" speed="2.00"/>'
                   '</timestep><timestep time="1.00"><vehicle id="r0" speed="2.00"/><vehicle id="r1" speed="2.00"/>'
                   '</timestep></fcd-export>')
    run = tmp_path / "run.csv"
    run.write_text("time,robot,speed\n0.00,0,1.0\n0.00,1,2.0\n1.00,0,2.0\n1.00,1,4.0\n")
    part = study.TrajectoryPart(reference=str(fcd), quantity="speed", scale=2.0, weight=1.0, time_from=0.0,
                                time_until=math.inf)
    assert objective.Reference(part).rmse(str(run)) == pytest.approx(math.sqrt(4 / 4))


def test_seeds_aggregate_by_mean_worst_or_quantile(tmp_path):
    s = study.load(write(tmp_path, BASE))
    o = objective.Objective.__new__(objective.Objective)
    o.study = s
    assert o.aggregate([3.0, 1.0, 2.0]) == 2.0  # the median, q = 0.5
    s.aggregate = "worst"
    assert o.aggregate([3.0, 1.0, 2.0]) == 3.0
    s.aggregate = "mean"
    assert o.aggregate([3.0, 1.0, 5.0]) == 3.0


def test_the_paper_mechanism_study_is_the_mechanism_presets_main_job_per_candidate():
    shipped = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "experiments", "fit")
    s = study.load(os.path.join(shipped, "paper-mechanism.toml"))
    assert s.parts == ["sweep:unmet_claims"] and s.robust_fraction == 0.2
    assert [(a.key, a.table.get("values", [a.table.get("from"), a.table.get("to")])) for a in s.axes] == [
        ("control", ["previous", "acc1", "acc2"]), ("circuit.robots", [1, 20])]
    assert s.seeds == [1, 2, 3, 4, 5]
    # Its start is the preset itself: every fitted value's start is the preset's value (the insertion
    # interval and the dwell's spread are jamlab's defaults, 8 s and 0, which its file does not write).
    with open(os.path.join(shipped, "..", "mechanism", "circuit-acc1-20.toml"), "rb") as f:
        preset = tomllib.load(f)
    defaults = {"circuit.insert_interval": 8, "robot.protective_stop_dwell_spread": 0.0}
    for p in s.fitted:
        section, name = p.key.split(".")
        assert preset[section].get(name, defaults.get(p.key)) == p.value, p.key
