"""The study file of `jamlab fit` (docs/fit.md): what the user wrote, checked whole before any run.

A study names a base experiment, the parameters to fit (each a key of the experiment, with
bounds, scale and type, or a fixed value), the seeds each trial runs, the objective and the
sampler. Every problem is a StudyError: one line naming the file and the key, exit status 2.
"""

import hashlib
import math
import os
import re
import tomllib
from dataclasses import dataclass, field


class StudyError(Exception):
    """Bad input in a study file (or on the command line): one line, exit status 2."""


SAMPLERS = ("tpe", "cmaes", "random", "grid")
AGGREGATES = ("mean", "worst", "quantile")
QUANTITIES = ("speed", "gap")

# A key may name one element of a list-valued experiment key, e.g. robot.accelerations[0].
INDEXED_KEY = re.compile(r"^(?P<key>[A-Za-z_][\w.]*)\[(?P<index>\d+)\]$")
PLAIN_KEY = re.compile(r"^[A-Za-z_][\w.]*$")


@dataclass
class Parameter:
    name: str  # as Optuna and trials.csv know it: the key as written
    key: str  # the experiment key it sets
    index: int | None  # its element, for a list-valued key
    kind: str  # float | int | categorical | fixed
    low: float | None = None
    high: float | None = None
    log: bool = False
    choices: list = field(default_factory=list)
    value: object = None  # fixed: the value; otherwise the optional start
    fitted: bool = True


@dataclass
class Target:
    field: str  # a result of summary.json, dotted: jam_metrics.jam_front_speed, groups.av.mean_velocity
    value: float
    tolerance: float
    weight: float
    missing: float  # the distance a run scores when the field is null (no jam, say)

    @property
    def part(self):
        return f"target:{self.field}"


@dataclass
class TrajectoryPart:
    reference: str  # absolute path: a jamlab trajectories.csv or SUMO's fcd.xml
    quantity: str  # speed | gap
    scale: float  # m/s or m: the RMSE is divided by it
    weight: float
    time_from: float
    time_until: float

    @property
    def part(self):
        return f"rmse:{self.quantity}"


@dataclass
class PythonPart:
    script: str  # absolute path
    function: str
    weight: float
    name: str

    @property
    def part(self):
        return f"python:{self.name}"


class SweepPart(PythonPart):
    """A Python objective over a candidate's whole sweep, for claims about many runs at once (a phase
    transition across robot counts): function(sweep_directory, seeds) -> {seed: value}."""

    @property
    def part(self):
        return f"sweep:{self.name}"


@dataclass
class Axis:
    """A [[vary]] axis every candidate's sweep also runs (not fitted), as a sweep file's [[vary]]."""
    key: str
    table: dict  # key and values, or from/to/step, as written


@dataclass
class Study:
    path: str  # absolute
    experiment: str  # absolute path of the base experiment
    out: str | None  # absolute, or None: runs/fit-<study name>
    seeds: list
    holdout: list  # seeds the best candidate is run on after the fit, never fitted on
    trials: int
    batch: int
    parameters: list
    targets: list
    trajectories: list
    functions: list
    sweep_functions: list
    axes: list
    aggregate: str
    quantile: float
    robust_fraction: float  # 0: no robust mode
    robust_score: str  # worst | mean
    sampler: str
    sampler_seed: int
    grid_points: int
    startup: int  # TPE's random trials before it models (CMA-ES: 1)
    content: dict  # the parsed file, for naming what changed on a resume
    digests: dict  # file -> sha256 of the files the study reads

    @property
    def name(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    @property
    def fitted(self):
        return [p for p in self.parameters if p.fitted]

    @property
    def parts(self):
        return ([t.part for t in self.targets] + [t.part for t in self.trajectories] + [f.part for f in self.functions]
                + [f.part for f in self.sweep_functions])


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class _Reader:
    """Typed access to one table of the study, with errors naming file and key."""

    def __init__(self, path, table, where):
        self.path, self.table, self.where = path, table, where
        self.used = set()

    def fail(self, key, problem):
        name = f"{self.where}.{key}" if self.where and key else (key or self.where)
        raise StudyError(f"{self.path}: {name}: {problem}")

    def has(self, key):
        return key in self.table

    def get(self, key, kinds, default=None, required=False):
        self.used.add(key)
        if key not in self.table:
            if required:
                self.fail(key, "is required")
            return default
        value = self.table[key]
        if isinstance(value, bool) and bool not in kinds:
            self.fail(key, f"must be {_kind_names(kinds)}, got {value!r}")
        if not isinstance(value, kinds):
            self.fail(key, f"must be {_kind_names(kinds)}, got {value!r}")
        return value

    def number(self, key, default=None, required=False):
        value = self.get(key, (int, float), default, required)
        if value is not None and not math.isfinite(value):
            self.fail(key, f"must be a finite number, got {value}")
        return value

    def positive(self, key, default=None, required=False):
        value = self.number(key, default, required)
        if value is not None and value <= 0:
            self.fail(key, f"must be positive, got {value}")
        return value

    def choice(self, key, options, default):
        value = self.get(key, (str,), default)
        if value not in options:
            self.fail(key, f"must be one of {', '.join(options)}, got '{value}'")
        return value

    def done(self):
        for key in self.table:
            if key not in self.used:
                self.fail(key, "unknown key")


def _kind_names(kinds):
    names = {int: "an integer", float: "a number", str: "a string", bool: "true or false", list: "a list", dict: "a table"}
    return " or ".join(dict.fromkeys(names[k] for k in kinds))


def _tables(reader, key):
    value = reader.get(key, (list, dict), [])
    if isinstance(value, dict):
        value = [value]
    if not all(isinstance(t, dict) for t in value):
        reader.fail(key, f"must be tables [[{reader.where + '.' if reader.where else ''}{key}]]")
    return value


def _relative(path, base_dir, reader, key, must_exist=True):
    absolute = os.path.normpath(os.path.join(base_dir, path))
    if must_exist and not os.path.isfile(absolute):
        reader.fail(key, f"no such file: {absolute}")
    return absolute


def _parameter(path, table, number, seen):
    r = _Reader(path, table, f"parameter[{number}]")
    key = r.get("key", (str,), required=True)
    m = INDEXED_KEY.match(key)
    if not m and not PLAIN_KEY.match(key):
        r.fail("key", f"'{key}' is no experiment key (a dotted name, or name[index] for one element of a list)")
    if key in seen:
        r.fail("key", f"'{key}' is fitted twice")
    seen.add(key)
    p = Parameter(name=key, key=m["key"] if m else key, index=int(m["index"]) if m else None, kind="float")
    if r.has("fixed"):
        p.kind, p.fitted = "fixed", False
        p.value = r.get("fixed", (int, float, str, bool, list))
        r.done()
        return p
    p.kind = r.choice("type", ("float", "int", "categorical"), "float")
    if p.kind == "categorical":
        p.choices = r.get("choices", (list,), required=True)
        if len(p.choices) < 2:
            r.fail("choices", f"needs at least two values to choose from, got {p.choices}")
        if len({repr(c) for c in p.choices}) != len(p.choices):
            r.fail("choices", f"lists a value twice: {p.choices}")
        if not all(isinstance(c, (int, float, str, bool)) for c in p.choices):
            r.fail("choices", "must be numbers, strings or booleans")
        p.value = r.get("start", (int, float, str, bool))
        if p.value is not None and p.value not in p.choices:
            r.fail("start", f"{p.value!r} is not one of the choices")
    else:
        kinds = (int,) if p.kind == "int" else (int, float)
        p.low = r.get("low", kinds, required=True)
        p.high = r.get("high", kinds, required=True)
        for bound in ("low", "high"):
            if not math.isfinite(getattr(p, bound)):
                r.fail(bound, "must be finite")
        if p.low >= p.high:
            r.fail("high", f"must exceed low ({p.low}), got {p.high}")
        p.log = r.choice("scale", ("linear", "log"), "linear") == "log"
        if p.log and p.low <= 0:
            r.fail("low", f"must be positive on a log scale, got {p.low}")
        p.value = r.get("start", kinds)
        if p.value is not None and not p.low <= p.value <= p.high:
            r.fail("start", f"{p.value} lies outside [{p.low}, {p.high}]")
    r.done()
    return p


def _function(reader, base_dir):
    """(absolute script, function name) of a `function = "file.py:function"`."""
    spec = reader.get("function", (str,), required=True)
    script, _, function = spec.rpartition(":")
    if not script or not function.isidentifier():
        reader.fail("function", f"must be file.py:function, got '{spec}'")
    return _relative(script, base_dir, reader, "function"), function


def _axis(path, table, number, parameters):
    r = _Reader(path, table, f"vary[{number}]")
    key = r.get("key", (str,), required=True)
    if not PLAIN_KEY.match(key):
        r.fail("key", f"'{key}' is no experiment key")
    if key == "seed":
        r.fail("key", "the seeds are the study's own `seeds`, not an axis")
    if any(p.key == key for p in parameters):
        r.fail("key", f"'{key}' is a [[parameter]]: fit it or vary it, not both")
    if r.has("values"):
        values = r.get("values", (list,))
        if not values:
            r.fail("values", "must list at least one value")
        if r.has("from") or r.has("to") or r.has("step"):
            r.fail("values", "give values, or from and to, not both")
    else:
        low, high = r.get("from", (int,), required=True), r.get("to", (int,), required=True)
        step = r.get("step", (int,), 1)
        if step < 1:
            r.fail("step", f"must be at least 1, got {step}")
        if high < low:
            r.fail("to", f"must be at least from ({low}), got {high}")
    r.done()
    return Axis(key=key, table=dict(table))


def _check_lists(path, parameters):
    """The elements of a list-valued key are all given, index 0 up (the list is written whole)."""
    by_key = {}
    for p in parameters:
        if p.index is not None:
            by_key.setdefault(p.key, []).append(p.index)
        elif p.key in by_key:
            raise StudyError(f"{path}: parameter '{p.key}' is set whole and by element")
    for key, indices in by_key.items():
        if any(p.key == key and p.index is None for p in parameters):
            raise StudyError(f"{path}: parameter '{key}' is set whole and by element")
        if sorted(indices) != list(range(len(indices))):
            raise StudyError(
                f"{path}: parameter {key}[...]: give every element from [0] up (the list is written whole), got {sorted(indices)}")


def load(path):
    path = os.path.abspath(path)
    if not os.path.isfile(path):
        raise StudyError(f"{path}: no such study file")
    with open(path, "rb") as f:
        raw = f.read()
    try:
        content = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as error:
        raise StudyError(f"{path}: not a TOML file: {error}") from None
    base_dir = os.path.dirname(path)
    r = _Reader(path, content, "")
    experiment = _relative(r.get("experiment", (str,), required=True), base_dir, r, "experiment")
    out = r.get("out", (str,))
    out = os.path.normpath(os.path.join(base_dir, out)) if out is not None else None

    seeds = r.get("seeds", (list, int), [1])
    if isinstance(seeds, int):
        seeds = list(range(1, seeds + 1)) if seeds > 0 else []
    if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
        r.fail("seeds", f"must be a positive count or a list of integer seeds, got {r.table['seeds']!r}")
    if len(set(seeds)) != len(seeds):
        r.fail("seeds", f"lists a seed twice: {seeds}")
    holdout = r.get("holdout_seeds", (list,), [])
    if not all(isinstance(h, int) and not isinstance(h, bool) for h in holdout) or len(set(holdout)) != len(holdout):
        r.fail("holdout_seeds", f"must be distinct integer seeds, got {holdout!r}")
    if set(holdout) & set(seeds):
        r.fail("holdout_seeds", f"seed {sorted(set(holdout) & set(seeds))[0]} is also a fitted seed")
    trials = int(r.positive("trials", 20))
    if trials != r.table.get("trials", 20):
        r.fail("trials", "must be a whole number")
    batch = r.get("batch", (int,), 2)
    if batch < 1:
        r.fail("batch", f"must be at least 1, got {batch}")

    seen = set()
    parameters = [_parameter(path, t, n, seen) for n, t in enumerate(_tables(r, "parameter"))]
    if not any(p.fitted for p in parameters):
        r.fail("parameter", "needs at least one parameter to fit ([[parameter]] with low and high, or choices)")
    _check_lists(path, parameters)
    axes = [_axis(path, t, n, parameters) for n, t in enumerate(_tables(r, "vary"))]
    if len({a.key for a in axes}) != len(axes):
        r.fail("vary", f"varies a key twice: {[a.key for a in axes]}")

    objective = r.get("objective", (dict,), required=True)
    o = _Reader(path, objective, "objective")
    targets = []
    for n, t in enumerate(_tables(o, "target")):
        tr = _Reader(path, t, f"objective.target[{n}]")
        targets.append(Target(field=tr.get("field", (str,), required=True), value=tr.number("value", required=True),
                              tolerance=tr.positive("tolerance", required=True), weight=tr.positive("weight", 1.0),
                              missing=tr.positive("missing", 10.0)))
        tr.done()
    trajectories = []
    for n, t in enumerate(_tables(o, "trajectory")):
        tr = _Reader(path, t, f"objective.trajectory[{n}]")
        reference = _relative(tr.get("reference", (str,), required=True), base_dir, tr, "reference")
        quantity = tr.choice("quantity", QUANTITIES, "speed")
        if quantity == "gap" and reference.endswith(".xml"):
            tr.fail("quantity", "SUMO's fcd output has no gaps: fit gap against a jamlab trajectories.csv")
        part = TrajectoryPart(reference=reference, quantity=quantity, scale=tr.positive("scale", 1.0),
                              weight=tr.positive("weight", 1.0), time_from=tr.number("from", 0.0),
                              time_until=_or_inf(tr.number("until")))
        if part.time_from >= part.time_until:
            tr.fail("until", f"must exceed from ({part.time_from}), got {part.time_until}")
        if any(p.quantity == quantity for p in trajectories):
            tr.fail("quantity", f"'{quantity}' is already an objective part")
        trajectories.append(part)
        tr.done()
    functions = []
    for n, t in enumerate(_tables(o, "python")):
        tr = _Reader(path, t, f"objective.python[{n}]")
        script, function = _function(tr, base_dir)
        name = tr.get("name", (str,), function)
        if any(f.name == name for f in functions):
            tr.fail("name", f"'{name}' names two Python objectives; give each its own name")
        functions.append(PythonPart(script=script, function=function, weight=tr.positive("weight", 1.0), name=name))
        tr.done()
    sweep_functions = []
    for n, t in enumerate(_tables(o, "sweep")):
        tr = _Reader(path, t, f"objective.sweep[{n}]")
        script, function = _function(tr, base_dir)
        name = tr.get("name", (str,), function)
        if any(f.name == name for f in functions + sweep_functions):
            tr.fail("name", f"'{name}' names two Python objectives; give each its own name")
        sweep_functions.append(SweepPart(script=script, function=function, weight=tr.positive("weight", 1.0),
                                         name=name))
        tr.done()
    if not targets and not trajectories and not functions and not sweep_functions:
        o.fail("", "needs at least one part: [[objective.target]], [[objective.trajectory]], [[objective.python]] "
                   "or [[objective.sweep]]")
    fields = [t.field for t in targets]
    if len(set(fields)) != len(fields):
        o.fail("target", f"names a field twice: {fields}")
    aggregate = o.choice("aggregate", AGGREGATES, "mean")
    quantile = o.number("quantile", 0.9)
    if not 0.0 <= quantile <= 1.0:
        o.fail("quantile", f"must lie in [0, 1], got {quantile}")
    if o.has("quantile") and aggregate != "quantile":
        o.fail("quantile", "needs aggregate = \"quantile\"")
    robust = o.get("robust", (dict,))
    robust_fraction, robust_score = 0.0, "worst"
    if robust is not None:
        rr = _Reader(path, robust, "objective.robust")
        robust_fraction = rr.positive("perturbation", required=True)
        if robust_fraction >= 1.0:
            rr.fail("perturbation", f"is a fraction of each value (0.05 for ±5 %), below 1, got {robust_fraction}")
        robust_score = rr.choice("score", ("worst", "mean"), "worst")
        rr.done()
        if not any(p.kind in ("float", "int") for p in parameters if p.fitted):
            rr.fail("", "perturbs numeric parameters, and this study fits none")
    o.done()

    sampler = r.get("sampler", (dict,), {})
    s = _Reader(path, sampler, "sampler")
    sampler_name = s.choice("name", SAMPLERS, "tpe")
    sampler_seed = s.get("seed", (int,), 1)
    grid_points = s.get("points", (int,), 5)
    if grid_points < 2:
        s.fail("points", f"must be at least 2, got {grid_points}")
    if s.has("points") and sampler_name != "grid":
        s.fail("points", "is for the grid sampler (name = \"grid\")")
    startup = s.get("startup", (int,), 10)
    if startup < 1:
        s.fail("startup", f"must be at least 1, got {startup}")
    s.done()
    r.done()

    digests = {experiment: sha256(experiment)}
    for t in trajectories:
        digests[t.reference] = sha256(t.reference)
    for f in functions + sweep_functions:
        digests[f.script] = sha256(f.script)
    return Study(path=path, experiment=experiment, out=out, seeds=seeds, holdout=holdout, trials=trials, batch=batch,
                 parameters=parameters, targets=targets, trajectories=trajectories, functions=functions,
                 sweep_functions=sweep_functions, axes=axes,
                 aggregate=aggregate, quantile=quantile, robust_fraction=robust_fraction, robust_score=robust_score,
                 sampler=sampler_name, sampler_seed=sampler_seed, grid_points=grid_points, startup=startup, content=content,
                 digests=digests)


def changes(stored, study):
    """What differs between the study a fit started with (its stored content and digests) and this one."""
    found = []

    def walk(a, b, where):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                walk(a.get(k), b.get(k), f"{where}.{k}" if where else k)
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b) and any(isinstance(x, dict) for x in a):
            for n, (x, y) in enumerate(zip(a, b)):
                walk(x, y, f"{where}[{n}]")
        elif a != b:
            found.append(f"{where}: {_show(a)} -> {_show(b)}")

    # The budget may grow or shrink: it changes how many trials run, not what one means.
    walk({k: v for k, v in stored["content"].items() if k != "trials"},
         {k: v for k, v in study.content.items() if k != "trials"}, "")
    for file in sorted(set(stored["digests"]) | set(study.digests)):
        if stored["digests"].get(file) != study.digests.get(file):
            found.append(f"{file} changed")
    return found


def _show(value):
    return "(none)" if value is None else repr(value)


def _or_inf(value):
    return math.inf if value is None else value
