"""The objective of a study: its parts scored on one run, and the runs of a trial aggregated.

A run's score is the weighted sum of its parts (docs/fit.md):
  target      |x - value| / tolerance for a summary.json result x (`missing` when x is null);
  trajectory  RMSE of speed [m/s] or gap [m] against the reference, over the reference's
              (time, vehicle) rows in the window, divided by `scale`;
  python      what the user's function(summary, trajectory_path) returns.
Seeds are aggregated by mean, worst (largest) or a quantile of the run scores.
"""

import importlib.util
import math
import os
import xml.etree.ElementTree as ElementTree

import numpy

import jamlab_files  # jamlab's one Python reader of its files (python/jamlab_files.py)

# The results a run's summary.json may hold (docs/file-formats.md, summary.json), so that a
# target naming none of them stops the fit before any run. tests/fit/test_fields.py checks
# this list against real circuit and plant runs, so it cannot drift from what jamlab writes.
RESULTS = {
    "circuit": ["circulating_time", "mean_velocity", "stopped_fraction", "stop_events", "collisions", "teleports",
                "steps", "laps.min", "laps.max", "step_oscillation.robot_steps", "step_oscillation.fraction",
                "cut_at", "wall_time"],  # cut_at: a run its duration cut short of its laps (circulating_time null)
    "plant": ["operation_time", "mean_velocity", "products", "products_per_hour", "stop_events",
              "congestion_stop_events", "collisions", "teleports", "steps", "wall_time"],
}
JAM_METRICS = ["jam_present", "jam_front_speed", "jam_front_speed_kmh", "jammed_fraction", "speed_stddev", "mean_speed",
               "stop_events", "braking_events", "throughput", "density", "flow"]
GROUP_RESULTS = ["vehicles", "mean_velocity", "stopped_fraction", "stop_events", "laps"]  # groups.<fleet group>.*
STATION_RESULTS = ["visits", "utilisation", "busy_time", "queueing_time"]  # the plant's stations.<station>.*


class TrialFailure(Exception):
    """A trial that cannot be scored (a run failed, a part could not be computed): recorded failed, with this reason."""


class ValuesFailed(TrialFailure):
    """A trial whose values failed (jamlab refused them, or a run of theirs collided, deadlocked, ...): the values
    are to blame, not the machinery, so the sampler is to steer away from them."""


def check_field(name):
    """The reason a target field can never be in a summary, or None if it may be."""
    parts = name.split(".")
    known = sorted(set(RESULTS["circuit"]) | set(RESULTS["plant"]))
    if parts[0] == "jam_metrics":
        if len(parts) == 4 and parts[1] == "groups" and parts[3] in JAM_METRICS:
            return None
        if len(parts) == 2 and parts[1] in JAM_METRICS:
            return None
        return (f"'{name}' is no result field: jam_metrics.<name> or jam_metrics.groups.<group>.<name>, "
                f"with <name> one of {', '.join(JAM_METRICS)}")
    for table, fields in (("groups", GROUP_RESULTS), ("stations", STATION_RESULTS)):
        if parts[0] == table:
            if len(parts) == 3 and parts[2] in fields:
                return None
            return f"'{name}' is no result field: {table}.<name>.<field>, with <field> one of {', '.join(fields)}"
    if name in known:
        return None
    return (f"'{name}' is no result field; the results are {', '.join(known)}, jam_metrics.<name>, "
            f"groups.<group>.<name> and the plant's stations.<station>.<name>")


def result_value(summary, name):
    """The field's value in a summary's results (None when null); KeyError when there is no such field."""
    value = summary["results"]
    for part in name.split("."):
        if not isinstance(value, dict) or part not in value:
            raise KeyError(name)
        value = value[part]
    if isinstance(value, bool):
        return float(value)
    if value is None or isinstance(value, (int, float)):
        return value
    raise KeyError(name)


def _key(time, vehicle):
    return (round(float(time) * 100.0), vehicle)


def read_trajectory(path, quantity, sumo_ids=False):
    """(time in centiseconds, vehicle id) -> quantity from a jamlab trajectories.csv; with sumo_ids
    a robot index i is named as SUMO names it, r<i>."""
    try:
        header, rows = jamlab_files.read_trajectory(path)
    except jamlab_files.FileProblem as problem:
        raise TrialFailure(str(problem)) from None
    if not {"time", "robot", quantity} <= set(header):
        raise TrialFailure(f"{path}: needs the columns time, robot and {quantity}")
    values = {}
    for row in rows:
        if row["time"] is None or row["robot"] is None or row[quantity] in (None, ""):
            continue  # a short row: the cells it lacks
        values[_key(row["time"], f"r{row['robot']}" if sumo_ids else row["robot"])] = float(row[quantity])
    return values


def read_fcd(path):
    """(time in centiseconds, vehicle id) -> speed from SUMO's fcd-output."""
    values = {}
    time = None
    for event, element in ElementTree.iterparse(path, events=("start", "end")):
        if event == "start" and element.tag == "timestep":
            time = element.get("time")
        elif event == "end" and element.tag == "vehicle":
            values[_key(time, element.get("id"))] = float(element.get("speed"))
        elif event == "end" and element.tag == "timestep":
            element.clear()
    return values


class Reference:
    """A reference trajectory, read once, restricted to a part's window."""

    def __init__(self, part):
        self.part = part
        self.fcd = part.reference.endswith(".xml")
        try:
            rows = read_fcd(part.reference) if self.fcd else read_trajectory(part.reference, part.quantity)
        except (OSError, ElementTree.ParseError, ValueError, TrialFailure) as error:
            raise ValueError(f"{part.reference}: cannot read the reference trajectory: {error}") from None
        low, high = part.time_from * 100.0, part.time_until * 100.0
        self.rows = {k: v for k, v in rows.items() if low <= k[0] <= high}
        if not self.rows:
            raise ValueError(f"{part.reference}: no {part.quantity} in [{part.time_from}, {part.time_until}] s")

    def rmse(self, trajectory_path):
        run = read_trajectory(trajectory_path, self.part.quantity, sumo_ids=self.fcd)
        missing = [k for k in self.rows if k not in run]
        if missing:
            t, vehicle = missing[0]
            raise TrialFailure(f"{trajectory_path} lacks {len(missing)} of the reference's {len(self.rows)} "
                               f"(time, vehicle) rows, e.g. vehicle {vehicle} at {t / 100:g} s")
        keys = list(self.rows)
        difference = numpy.array([run[k] for k in keys]) - numpy.array([self.rows[k] for k in keys])
        return float(numpy.sqrt(numpy.mean(difference * difference)))


def read_summary(run_directory):
    """The run's summary.json; TrialFailure, naming the file, when it is missing or not jamlab's."""
    try:
        return jamlab_files.read_summary(run_directory)
    except jamlab_files.FileProblem as problem:
        raise TrialFailure(str(problem)) from None


def load_function(part):
    spec = importlib.util.spec_from_file_location(f"jamlab_fit_objective_{part.name}", part.script)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as error:  # the user's module: whatever it raises is theirs, named here
        raise ValueError(f"{part.script}: cannot load it: {type(error).__name__}: {error}") from None
    function = getattr(module, part.function, None)
    if not callable(function):
        raise ValueError(f"{part.script}: defines no function '{part.function}'")
    return function


class Objective:
    def __init__(self, study):
        self.study = study
        self.references = [Reference(p) for p in study.trajectories]
        self.functions = [(p, load_function(p)) for p in study.functions]
        self.sweep_functions = [(p, load_function(p)) for p in study.sweep_functions]

    def score_run(self, run_directory):
        """The parts of one completed run: part name -> value (unweighted)."""
        summary = read_summary(run_directory)
        results = summary.get("results", {})
        if results.get("status") != "completed":
            raise TrialFailure(f"{run_directory}: failed: {results.get('error', 'no error recorded')}")
        trajectory = os.path.join(run_directory, "trajectories.csv")
        parts = {}
        for target in self.study.targets:
            try:
                value = result_value(summary, target.field)
            except KeyError:
                raise FieldMissing(target.field, run_directory, summary) from None
            parts[target.part] = target.missing if value is None else abs(value - target.value) / target.tolerance
        for reference in self.references:
            if not os.path.isfile(trajectory):
                raise TrialFailure(f"{run_directory} has no trajectories.csv (output.trajectory = false?)")
            parts[reference.part.part] = reference.rmse(trajectory) / reference.part.scale
        for part, function in self.functions:
            try:
                value = float(function(summary, trajectory))
            except Exception as error:  # the user's function: its failure fails the trial, with its reason
                raise TrialFailure(f"Python objective {part.name}: {type(error).__name__}: {error}") from None
            if not math.isfinite(value):
                raise TrialFailure(f"Python objective {part.name} returned {value}")
            parts[part.part] = value
        return parts

    def score_sweep(self, directory, seeds):
        """The sweep parts of one candidate: seed -> part name -> value (unweighted), each function called once
        with the candidate's sweep directory and its seeds, returning a value per seed."""
        per_seed = {seed: {} for seed in seeds}
        for part, function in self.sweep_functions:
            try:
                returned = function(directory, list(seeds))
                values = {int(seed): float(value) for seed, value in dict(returned).items()}
            except Exception as error:  # the user's function: its failure fails the trial, with its reason
                raise TrialFailure(f"sweep objective {part.name}: {type(error).__name__}: {error}") from None
            for seed in seeds:
                if seed not in values:
                    raise TrialFailure(f"sweep objective {part.name} returned no value for seed {seed}")
                if not math.isfinite(values[seed]):
                    raise TrialFailure(f"sweep objective {part.name} returned {values[seed]} for seed {seed}")
                per_seed[seed][part.part] = values[seed]
        return per_seed

    def weights(self):
        w = {t.part: t.weight for t in self.study.targets}
        w.update({r.part.part: r.part.weight for r in self.references})
        w.update({p.part: p.weight for p, _ in self.functions + self.sweep_functions})
        return w

    def total(self, parts):
        w = self.weights()
        return sum(w[name] * value for name, value in parts.items())

    def aggregate(self, values):
        values = sorted(values)
        if self.study.aggregate == "mean":
            return float(numpy.mean(values))
        if self.study.aggregate == "worst":
            return values[-1]
        return float(numpy.quantile(values, self.study.quantile))


class FieldMissing(Exception):
    """A target names a field a completed run does not have: bad input, exit 2."""

    def __init__(self, name, run_directory, summary):
        fields = []

        def walk(value, prefix):
            for k, v in value.items():
                if isinstance(v, dict) and k != "units":
                    walk(v, f"{prefix}{k}.")
                elif isinstance(v, (int, float)) or v is None:
                    fields.append(prefix + k)

        walk(summary.get("results", {}), "")
        super().__init__(f"target '{name}': no such result in {run_directory}/summary.json "
                         f"(it has {', '.join(fields)})")
