"""The seven claim rules of scripts/score_claims.py (claims_definitions.py holds their definitions): each claim
true or false per seed, then a combination's score over its seeds and the ranking of combinations."""

import numpy as np

from claims_definitions import (BREAKDOWN_COUNTS, BREAKDOWN_RANGE, BROKEN_RATIO, CLAIM_NAMES, CONTROLS,
                                DENSE_ROBOTS, DENSE_TOLERANCE, EQUAL_COUNTS, EQUAL_SPREAD, JAM_FRONT_SPEED,
                                JAM_FRONT_TOLERANCE, JAM_START_RANGE, LOWEST_COUNTS, LOWEST_MAJORITY,
                                LOWEST_MARGIN, NO_STOP_AFTER, PAPER_DENSE_VELOCITY, PERSIST_WINDOW,
                                SOLVED_RANGE, SPACING_CV, WINDOW_END)
from claims_sweep import check_grid


def outcome(met, reason):
    return {"met": bool(met), "reason": reason}


def within(value, centre, relative):
    return abs(value - centre) <= relative * centre + 1e-12


def longest_gap(intervals, start, end):
    """The longest time in [start, end] covered by none of the (from, to) intervals: before the first, between
    them (merged) and after the last."""
    gap, reached = 0.0, start
    for a, b in sorted(intervals):
        gap = max(gap, a - reached)
        reached = max(reached, b)
    return max(gap, end - reached)


def score_seed(runs, robot_counts):
    """runs: (control, N) -> run of one seed, the 20-robot ones with their trajectory analysis."""
    v = {key: run["mean_velocity"] for key, run in runs.items()}
    claims = {}

    def judged(name, counts, judge, controls=CONTROLS):
        missing = [n for n in counts if n not in robot_counts]
        failed = [f"{c} N={n}" for c in controls for n in counts if n in robot_counts and
                  runs[(c, n)]["status"] != "completed"]
        if missing:
            claims[name] = outcome(False, "not in the sweep: N = " + ", ".join(map(str, missing)))
        elif failed:
            claims[name] = outcome(False, "run not completed: " + ", ".join(failed))
        else:
            claims[name] = judge()

    def s1():
        spreads = {}
        for n in EQUAL_COUNTS:
            fastest, slowest = max(v[(c, n)] for c in CONTROLS), min(v[(c, n)] for c in CONTROLS)
            spreads[n] = (fastest - slowest) / fastest if fastest > 0.0 else 0.0  # all standing: equal
        worst = max(spreads, key=spreads.get)
        return outcome(all(s <= EQUAL_SPREAD + 1e-12 for s in spreads.values()),
                       f"largest spread {spreads[worst]:.2%} at N={worst}")
    judged("S1", EQUAL_COUNTS, s1)

    def s2():
        lowest = [n for n in LOWEST_COUNTS if v[("acc2", n)] < (1.0 - LOWEST_MARGIN) * min(v[("previous", n)],
                                                                                          v[("acc1", n)])]
        return outcome(len(lowest) >= LOWEST_MAJORITY,
                       f"ACC (II) lowest by {LOWEST_MARGIN:.0%} at {len(lowest)} of {len(LOWEST_COUNTS)} "
                       f"(N = {', '.join(map(str, lowest)) or 'none'})")
    judged("S2", LOWEST_COUNTS, s2)

    breakdown = None
    if all(n in robot_counts and v[(c, n)] is not None for c in ("previous", "acc1") for n in BREAKDOWN_COUNTS):
        for n in reversed(BREAKDOWN_COUNTS):
            if not v[("previous", n)] < BROKEN_RATIO * v[("acc1", n)]:
                break
            breakdown = n

    def s3():
        if breakdown is None:
            return outcome(False, f"not broken down at {DENSE_ROBOTS} (v_prev {v[('previous', DENSE_ROBOTS)]:.3f} >= "
                                  f"{BROKEN_RATIO:g} x v_acc1 {v[('acc1', DENSE_ROBOTS)]:.3f})")
        slower = [n for n in range(breakdown, DENSE_ROBOTS + 1)
                  if not (v[("acc1", n)] > v[("previous", n)] and v[("acc2", n)] > v[("previous", n)])]
        in_range = BREAKDOWN_RANGE[0] <= breakdown <= BREAKDOWN_RANGE[1]
        return outcome(in_range and not slower,
                       f"N_b {'<=' if breakdown == BREAKDOWN_COUNTS[0] else '='} {breakdown}"
                       f"{'' if in_range else ' (outside the range)'}" +
                       (f"; an ACC not faster than previous at N = {', '.join(map(str, slower))}" if slower else ""))
    judged("S3", BREAKDOWN_COUNTS, s3)

    def s4():
        d = {c: v[(c, DENSE_ROBOTS)] for c in CONTROLS}
        ordered = d["previous"] < d["acc2"] < d["acc1"]
        off = [c for c in CONTROLS if not within(d[c], PAPER_DENSE_VELOCITY[c], DENSE_TOLERANCE)]
        return outcome(ordered and not off,
                       f"{d['previous']:.3f} / {d['acc1']:.3f} / {d['acc2']:.3f} m/s (prev / I / II)"
                       f"{'' if ordered else ', not in the order prev < II < I'}"
                       f"{'; outside +-10 %: ' + ', '.join(off) if off else ''}")
    judged("S4", [DENSE_ROBOTS], s4)

    def analysis(control):
        return runs[(control, DENSE_ROBOTS)]["analysis"]

    def s5():
        a = analysis("previous")
        if not a["congestions"]:
            return outcome(False, "no congestion")
        t_jam = a["congestions"][0]["start"]
        problems = []
        if not JAM_START_RANGE[0] <= t_jam <= JAM_START_RANGE[1]:
            problems.append("outside the window")
        if a["restarted_before_first"]:
            robot, at = a["restarted_before_first"][0]
            problems.append(f"robot {robot} stopped at {at:g} s and moved again before it")
        gap = longest_gap([(j["start"], j["end"]) for j in a["congestions"]], t_jam, WINDOW_END)
        if gap > PERSIST_WINDOW:
            problems.append(f"no congestion for {gap:g} s")
        front = a["front_speed"]
        if front is None or abs(front - JAM_FRONT_SPEED) > JAM_FRONT_TOLERANCE + 1e-12:
            problems.append("front off")
        return outcome(not problems, f"first congestion at {t_jam:g} s, longest gap after it {gap:g} s, front "
                                     f"{'-' if front is None else f'{front:.3f}'} m/s" +
                       (" (" + "; ".join(problems) + ")" if problems else ""))
    judged("S5", [DENSE_ROBOTS], s5, ("previous",))

    def s6():
        a = analysis("acc1")
        t_up = a["start_up_end"]
        problems = []
        if t_up is None:
            problems.append(f"start-up not over by {WINDOW_END:g} s")
        formed = t_up is not None and any(j["end"] > t_up for j in a["congestions"])
        if not formed:
            problems.append("no congestion after the start-up")
        last_end = max((j["end"] for j in a["congestions"]), default=None)
        if last_end is not None and not SOLVED_RANGE[0] <= last_end <= SOLVED_RANGE[1]:
            problems.append(f"last congestion ends outside {SOLVED_RANGE[0]:g}-{SOLVED_RANGE[1]:g} s")
        slowest, cv = a["slowest_after_no_stop"], a["spacing_cv"]
        if slowest is None or slowest < a["stopped_speed"]:
            problems.append(f"a robot stopped after {NO_STOP_AFTER:g} s")
        if cv is None or cv > SPACING_CV:
            problems.append("unequal intervals")
        return outcome(not problems,
                       f"last congestion ends {'-' if last_end is None else f'{last_end:g} s'}, slowest after "
                       f"{NO_STOP_AFTER:g} s {'-' if slowest is None else f'{slowest:.3f}'} m/s, spacing CV "
                       f"{'-' if cv is None else f'{cv:.3f}'}" + (" (" + "; ".join(problems) + ")" if problems else ""))
    judged("S6", [DENSE_ROBOTS], s6, ("acc1",))

    def s7():
        a = analysis("acc2")
        t_up = a["start_up_end"]
        if t_up is None:
            return outcome(False, f"start-up not over by {WINDOW_END:g} s")
        after = [j for j in a["congestions"] if j["end"] > t_up]
        steps = a["moving_damper_steps"]
        problems = ([f"{len(after)} congestion(s) after it"] if after else []) + \
            (["no damper column"] if steps is None else ["the moving-leader damper never acts"] if steps == 0 else [])
        return outcome(not problems, f"start-up over at {t_up:g} s; {len(after)} congestion(s) after it; "
                                     f"moving-leader damper in {'-' if steps is None else steps} robot-steps")
    judged("S7", [DENSE_ROBOTS], s7, ("acc2",))

    dense = {c: runs[(c, DENSE_ROBOTS)].get("analysis") for c in CONTROLS} if DENSE_ROBOTS in robot_counts else {}
    quantities = {
        "velocities": {c: {str(n): v[(c, n)] for n in robot_counts} for c in CONTROLS},
        "breakdown_robots": breakdown,
        "dense": {c: a for c, a in dense.items() if a is not None},
        "collisions": sum(run["collisions"] for run in runs.values()),
        "not_completed": [{"control": c, "robots": n, "status": run["status"], "error": run["error"]}
                          for (c, n), run in sorted(runs.items()) if run["status"] != "completed"],
    }
    return {"claims": claims, "quantities": quantities}


def score_combination(name, values, runs):
    robot_counts, seeds = check_grid(name, runs)
    per_seed = {}
    for seed in seeds:
        seed_runs = {(c, n): runs[(c, n, seed)] for c in CONTROLS for n in robot_counts}
        per_seed[seed] = score_seed(seed_runs, robot_counts)
    met = {claim: sum(per_seed[s]["claims"][claim]["met"] for s in seeds) for claim in CLAIM_NAMES}
    mean_velocities = {}
    for control in CONTROLS:
        mean_velocities[control] = {}
        for n in robot_counts:
            completed = [runs[(control, n, s)]["mean_velocity"] for s in seeds
                         if runs[(control, n, s)]["status"] == "completed"]
            mean_velocities[control][str(n)] = float(np.mean(completed)) if completed else None
    return {
        "combination": name,
        "axes": dict(values),
        "robot_counts": robot_counts,
        "seeds": seeds,
        "claims_met": met,
        "mean_velocities": mean_velocities,  # m/s, over the completed seeds
        "score": sum(met[c] / len(seeds) for c in CLAIM_NAMES),
        "claims_met_in_majority": sum(2 * met[c] > len(seeds) for c in CLAIM_NAMES),
        "collisions": sum(run["collisions"] for run in runs.values()),
        "not_completed": sum(run["status"] != "completed" for run in runs.values()),
        "per_seed": per_seed,
    }


def rank(scored):
    scored.sort(key=lambda r: (r["collisions"] > 0, -r["claims_met_in_majority"], -r["score"], r["combination"]))
    for place, result in enumerate(scored, start=1):
        result["rank"] = place
    return scored
