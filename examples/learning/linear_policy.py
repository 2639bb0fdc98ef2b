"""A linear policy for the one-AV ring's AV, as a jamlab Python law (docs/python-laws.md):
the controller examples/learning/train_ars.py trains in jamlab.RingEnv, driving an ordinary
jamlab run (experiments/stern-ring/ars.toml).

    a = w . [(v - mu_v) / sd_v, (v_lead - mu_l) / sd_l, (gap - mu_g) / sd_g, 1]   [m/s^2]

on the AV's speed v, its leader's speed v_lead and the bumper gap [m], each standardized by
the state statistics gathered in training (ARS V2's normalization), clipped to
[-braking_rate, acceleration] as the environment's action space is; the AV then commands
v + a * step_length each simulation step, and a is decided anew every control_step s (the
environment's action repeat), so the law drives exactly as the agent did in training.

With gap_guard = 1 that speed is then capped by jamlab's gap guard (src/python/jamlab/gap_guard.py,
docs/python.md "The gap guard": the AV can always stop behind its leader), every simulation
step, as jamlab.RingEnv(safety=GapGuard(...)) caps the agent's: guard_deceleration and
guard_leader_deceleration [m/s²] are the AV's and its leader's braking rates, guard_margin [m]
the room left, guard_reaction [s] the reaction time. The guard is loaded from that file by its
path: a python: law runs in jamlab's own interpreter, where the jamlab package (its extension)
cannot be imported.
"""

import importlib.util
import os
import sys

import numpy as np

GUARD_SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src", "python", "jamlab",
                            "gap_guard.py")


def gap_guard_class():
    """jamlab's GapGuard, from its one definition."""
    if "jamlab_gap_guard" not in sys.modules:
        spec = importlib.util.spec_from_file_location("jamlab_gap_guard", GUARD_SOURCE)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        sys.modules["jamlab_gap_guard"] = module
    return sys.modules["jamlab_gap_guard"].GapGuard


FEATURES = ("v", "lead", "gap")


class LinearPolicy:
    parameters = {
        **{f"w_{name}": 0.0 for name in FEATURES},
        "w_bias": 0.0,
        **{f"mu_{name}": 0.0 for name in FEATURES},
        **{f"sd_{name}": 1.0 for name in FEATURES},
        "a_min": -4.5,         # m/s^2, the action space's bounds (-braking_rate, acceleration)
        "a_max": 1.0,
        "control_step": 0.5,   # s between decisions
        "perimeter": 260.0,    # m, the gap's bound without a leader
        "gap_guard": 1.0,      # 1: the speed is capped by the gap guard; 0: as the policy commands
        "guard_deceleration": 4.5,         # m/s², b: the AV's braking rate (robot.braking_rate)
        "guard_leader_deceleration": 4.5,  # m/s², b_leader: its leader's
        "guard_margin": 2.0,   # m, left to the leader stopped (robot.min_safety_distance, SUMO's minGap)
        "guard_reaction": 0.1, # s, tau: at least the simulation step
    }

    def __init__(self, parameters, run):
        p = parameters
        self.weights = np.array([p[f"w_{n}"] for n in FEATURES] + [p["w_bias"]])
        self.mean = np.array([p[f"mu_{n}"] for n in FEATURES])
        self.sd = np.array([p[f"sd_{n}"] for n in FEATURES])
        if np.any(self.sd <= 0.0):
            raise ValueError("sd_v, sd_lead and sd_gap must be positive")
        self.bounds = (p["a_min"], p["a_max"])
        self.perimeter = p["perimeter"]
        self.speed_limit = run["speed_limit"]
        self.every = max(1, round(p["control_step"] / run["step_length"]))
        self.steps = 0
        self.acceleration = None
        if p["gap_guard"] not in (0.0, 1.0):
            raise ValueError(f"gap_guard = {p['gap_guard']}: 1 (on) or 0 (off)")
        self.guard = gap_guard_class()(p["guard_deceleration"], p["guard_leader_deceleration"], p["guard_margin"],
                                       p["guard_reaction"]) if p["gap_guard"] else None

    def act(self, state):
        """The acceleration for states (rows of v, v_lead, gap)."""
        features = np.concatenate([(state - self.mean) / self.sd, np.ones((len(state), 1))], axis=1)
        return np.clip(features @ self.weights, *self.bounds)

    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        if self.steps % self.every == 0:
            lead = np.where(np.isfinite(gap), leader_speed, speed)  # no leader: free road
            state = np.stack([speed, lead, np.clip(gap, 0.0, self.perimeter)], axis=1)
            self.acceleration = self.act(state)
        self.steps += 1
        command = np.clip(speed + self.acceleration * step_length, 0.0, self.speed_limit)
        return command if self.guard is None else self.guard(command, gap, leader_speed)
