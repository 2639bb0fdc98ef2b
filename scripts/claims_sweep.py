"""Reading what `jamlab sweep` wrote, for scripts/score_claims.py: the rows of results.csv, each with its run
directory, grouped into combinations, and the check that a combination has every control at every robot count
for every seed."""

import math

import jamlab_files
from jamlab_files import FileProblem

from claims_definitions import CONTROLS

REQUIRED_AXES = ("control", "circuit.robots")
REQUIRED_COLUMNS = ("status", "mean_velocity", "collisions", "run")
ONE_SEED = "-"  # the label of the one seed of a sweep without a seed axis


class InputProblem(Exception):
    """Input the scorer cannot score: one line, exit 2."""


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
