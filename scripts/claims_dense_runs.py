"""What the jam claims S5-S7 read of the completed 20-robot runs (scripts/score_claims.py): each run's
configuration and trajectory over the first WINDOW_END s, and jamlab's own congestions (`jamlab analyze`)."""

import concurrent.futures
import math

import numpy as np

import jamlab_files
from jamlab_files import FileProblem

from claims_definitions import (CONGESTION_SIZE, CONTROLS, DENSE_ROBOTS, MOVING_DAMPER, NO_STOP_AFTER,
                                SPACING_WINDOW, WINDOW_END)
from claims_sweep import InputProblem, check_grid


def read_configuration(run_directory):
    """(perimeter [m], robots, damper.stopped_speed [m/s]) from the run's summary.json."""
    path = run_directory / "summary.json"
    if not path.is_file():
        raise InputProblem(f"{path}: missing")
    try:
        configuration = jamlab_files.read_summary(run_directory)["configuration"]
        perimeter = float(configuration["circuit"]["perimeter"])
        robots = int(configuration["circuit"]["robots"])
        stopped_speed = float(configuration["damper"]["stopped_speed"])
    except (FileProblem, ValueError, KeyError, TypeError):
        raise InputProblem(f"{path}: no configuration with circuit.perimeter, circuit.robots and "
                           f"damper.stopped_speed") from None
    if stopped_speed <= 0.0:
        raise InputProblem(f"{path}: damper.stopped_speed is {stopped_speed:g}: no robot would count as stopped")
    return perimeter, robots, stopped_speed


def read_trajectory(path):
    """Rows up to WINDOW_END: (times, robots, s, speed, damper or None per row) as arrays, in file order,
    and the last time of the file."""
    times, robots, positions, speeds, dampers = [], [], [], [], []
    last = -math.inf
    try:
        header, rows = jamlab_files.read_trajectory(path)
    except FileProblem as problem:
        raise InputProblem(str(problem)) from None
    if any(c not in header for c in ("time", "robot", "s", "speed")):
        raise InputProblem(f"{path}: the header lacks one of time, robot, s, speed")
    has_damper = "damper" in header
    for line, row in enumerate(rows, start=2):
        try:
            time = float(row["time"])
            last = max(last, time)
            if time > WINDOW_END:
                continue
            times.append(time)
            robots.append(int(row["robot"]))
            positions.append(float(row["s"]))
            speeds.append(float(row["speed"]))
            dampers.append(row["damper"] if has_damper else None)
        except (ValueError, TypeError):
            raise InputProblem(f"{path}:{line}: not a trajectory row") from None
    return {"time": np.array(times), "robot": np.array(robots, dtype=int), "s": np.array(positions),
            "speed": np.array(speeds), "damper": dampers if has_damper else None, "last": last}


def start_up_end(rows, robots, stopped_speed):
    """The first time by which every robot 0..robots-1 has a row and has moved; None if not by WINDOW_END."""
    moved = rows["speed"] >= stopped_speed
    ends = []
    for robot in range(robots):
        first = rows["time"][(rows["robot"] == robot) & moved]
        if first.size == 0:
            return None
        ends.append(first.min())
    return float(max(ends))


def stops_before(rows, stopped_speed, t_jam):
    """Robots that had moved, stopped before t_jam and moved again before it: (robot, stop time) of each."""
    restarted = []
    early = rows["time"] < t_jam
    for robot in np.unique(rows["robot"][early]):
        mine = early & (rows["robot"] == robot)
        order = np.argsort(rows["time"][mine])
        times, speeds = rows["time"][mine][order], rows["speed"][mine][order]
        stopped = speeds < stopped_speed
        has_moved = np.maximum.accumulate(~stopped)
        stops = np.flatnonzero(stopped & np.concatenate(([False], has_moved[:-1])))
        if stops.size and (~stopped[stops[0]:]).any():
            restarted.append((int(robot), float(times[stops[0]])))
    return restarted


def spacing_cv(rows, perimeter):
    """Mean coefficient of variation of the distances between neighbours (front to front around the loop) over
    the times in SPACING_WINDOW with at least two robots; None without such a time."""
    cvs = []
    inside = (rows["time"] >= SPACING_WINDOW[0]) & (rows["time"] <= SPACING_WINDOW[1])
    for time in np.unique(rows["time"][inside]):
        s = np.sort(rows["s"][rows["time"] == time])
        if s.size < 2:
            continue
        distances = np.diff(np.append(s, s[0] + perimeter))
        cvs.append(float(distances.std() / distances.mean()))
    return float(np.mean(cvs)) if cvs else None


def congestions(jamlab, run_directory, stopped_speed):
    """jamlab's own congestions in the first WINDOW_END s: (jams, duration-weighted front speed or None)."""
    trajectory = run_directory / "trajectories.csv"
    try:
        options = ["--slow-speed", repr(stopped_speed), "--min-size", CONGESTION_SIZE, "--min-duration", 0]
        metrics = jamlab_files.analyze(jamlab, trajectory, None, WINDOW_END, options)
    except FileProblem as problem:
        raise InputProblem(f"{run_directory}: jamlab analyze failed: {problem}") from None
    try:
        jams = [{"start": float(j["start"]), "end": float(j["end"]), "max_size": int(j["max_size"]),
                 "front_speed": float(j["front_speed"])} for j in metrics["jams"]]
        front = metrics["jam_front_speed"]
        front = None if front is None else float(front)
    except (ValueError, KeyError, TypeError):
        raise InputProblem(f"{run_directory}: jamlab analyze --json gave no jams with start, end, max_size and "
                           f"front_speed") from None
    return sorted(jams, key=lambda j: j["start"]), front


def dense_run(jamlab, run):
    """What the jam claims read of a completed 20-robot run."""
    directory = run["directory"]
    trajectory = directory / "trajectories.csv"
    if not trajectory.is_file():
        raise InputProblem(f"{trajectory}: missing (the jam claims need the {DENSE_ROBOTS}-robot runs' trajectories)")
    perimeter, robots, stopped_speed = read_configuration(directory)
    rows = read_trajectory(trajectory)
    if rows["last"] < WINDOW_END:
        span = f"up to {rows['last']:g} s" if rows["time"].size else "no rows"
        raise InputProblem(f"{trajectory}: covers {span}; the jam claims need 0-{WINDOW_END:g} s "
                           f"(more laps, output.trajectory_from = 0, output.trajectory_until >= {WINDOW_END:g})")
    jams, front = congestions(jamlab, directory, stopped_speed)
    t_up = start_up_end(rows, robots, stopped_speed)
    after_up = rows["time"] > (t_up if t_up is not None else math.inf)
    late = rows["time"] > NO_STOP_AFTER
    return {
        "stopped_speed": stopped_speed,
        "congestions": jams,
        "front_speed": front,
        "start_up_end": t_up,
        "restarted_before_first": stops_before(rows, stopped_speed, jams[0]["start"]) if jams else [],
        "slowest_after_no_stop": float(rows["speed"][late].min()) if late.any() else None,
        "spacing_cv": spacing_cv(rows, perimeter),
        "moving_damper_steps": (None if rows["damper"] is None else
                                int(sum(1 for d, a in zip(rows["damper"], after_up) if a and d == MOVING_DAMPER))),
    }


def analyze_dense_runs(jamlab, combinations, jobs):
    """Checks every combination's grid, then analyzes its completed 20-robot runs, `jobs` at a time."""
    dense_runs = []
    for name, _, runs in combinations:
        robot_counts, seeds = check_grid(name, runs)
        if DENSE_ROBOTS in robot_counts:
            dense_runs += [runs[(c, DENSE_ROBOTS, s)] for c in CONTROLS for s in seeds]
    dense_runs = [run for run in dense_runs if run["status"] == "completed"]
    if jobs == 1:
        for run in dense_runs:
            run["analysis"] = dense_run(jamlab, run)
        return
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(dense_run, jamlab, run) for run in dense_runs]
        for run, future in zip(dense_runs, futures):
            run["analysis"] = future.result()  # the first problem in run order is the one reported
