"""The one-AV ring (experiments/stern-ring/ring.toml; Stern et al. 2018) as a learning
environment with the Gymnasium API (reset, step, observation_space, action_space), without
depending on gymnasium. docs/python.md, "The environment".

An episode: the humans warm up alone (the AV driven as a human by SUMO's model until the AV
fleet's human_until, as in the field experiment), then each env step the agent's action
drives the AV for `control_step` s; the episode is truncated at the run's duration and
terminated at the first collision, or if the run fails otherwise.

Observation (float64, shape (3,)): the AV's speed [m/s], its leader's speed [m/s] and the
bumper gap to it [m], as a law would see them (after any robot.sensing_delay).
Action (float64, shape (1,)): the AV's acceleration [m/s^2] in [-braking_rate, acceleration]
of the AV's vehicle type (action="acceleration"), or its speed [m/s] in [0, speed_limit]
(action="speed"); values beyond the bounds are clipped. A safety filter (`safety`) then caps
the speed commanded each simulation step: "gap_guard" is jamlab.GapGuard with the AV's
robot.braking_rate, the hardest braking rate of the other fleets for its leader's,
robot.min_safety_distance as the margin and the simulation step (plus robot.sensing_delay and
robot.actuation_delay) as the reaction time; or any
callable (command, gap, leader_speed) -> speed, a GapGuard of other parameters, say.
info["guarded"] counts the simulation steps of an env step whose command it lowered.
Reward per env step, the mean over its simulation steps of

    speed_weight * mean(v) - spread_weight * std(v)        (v: the speeds of all cars, m/s)

so the agent is paid for a fast flow without waves; a collision (or another failure) adds
failure_reward and ends the episode.
"""

import math
import os

import numpy

from . import _jamlab
from .results import RunFailed
from .gap_guard import GapGuard
from .session import Session


class Box:
    """A box in R^n, as gymnasium.spaces.Box describes one: low, high, shape, dtype."""

    def __init__(self, low, high, dtype=numpy.float64):
        self.low = numpy.asarray(low, dtype=dtype)
        self.high = numpy.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = numpy.dtype(dtype)
        self._random = numpy.random.default_rng()

    def seed(self, seed=None):
        self._random = numpy.random.default_rng(seed)

    def sample(self):
        return self._random.uniform(self.low, self.high).astype(self.dtype)

    def contains(self, x):
        x = numpy.asarray(x)
        return x.shape == self.shape and bool(numpy.all(x >= self.low) and numpy.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


def default_experiment():
    return os.path.join(_jamlab.data_dir(), "experiments", "stern-ring", "ring.toml")


class RingEnv:
    """The one-AV ring as an environment; `set` overrides experiment keys as jamlab.load's."""

    def __init__(self, experiment=None, set=None, fleet="av", action="acceleration", control_step=0.5,
                 speed_weight=1.0, spread_weight=0.5, failure_reward=-100.0, safety=None):
        from . import load
        if action not in ("acceleration", "speed"):
            raise ValueError(f"action={action!r}: 'acceleration' or 'speed'")
        self._path = default_experiment() if experiment is None else os.fspath(experiment)
        self._set = dict(set or {})
        self._set.setdefault("output.trajectory", False)  # an episode needs no files
        experiment = load(self._path, set=self._set)
        configuration = experiment.configuration
        fleets = {f["name"]: f for f in configuration.get("fleet", [])}
        if fleet not in fleets:
            raise ValueError(f"{self._path}: no [[fleet]] named {fleet!r} for the agent (fleets: {sorted(fleets)})")
        av = fleets[fleet]
        if av["count"] != 1:
            raise ValueError(f"{self._path}: fleet {fleet} has {av['count']} vehicles; the agent drives one")
        names = [f["name"] for f in configuration["fleet"]]
        self.vehicle = sum(fleets[name]["count"] for name in names[: names.index(fleet)])
        self.warmup = float(av.get("human_until", 0.0))  # s of humans only
        self.step_length = float(configuration["step_length"])
        self.duration = float(configuration["duration"])
        self.substeps = max(1, round(control_step / self.step_length))
        self.control_step = self.substeps * self.step_length
        robot = av.get("robot", configuration["robot"])
        self.speed_limit = float(robot["speed_limit"])
        self.perimeter = float(configuration["circuit"]["perimeter"])
        self.action = action
        if action == "acceleration":
            self.action_space = Box([-float(robot["braking_rate"])], [max(robot["accelerations"])])
        else:
            self.action_space = Box([0.0], [self.speed_limit])
        self.observation_space = Box([0.0, 0.0, 0.0], [self.speed_limit, self.speed_limit, self.perimeter])
        self.speed_weight = speed_weight
        self.spread_weight = spread_weight
        self.failure_reward = failure_reward
        # safety(command [m/s], gap [m], leader_speed [m/s]) -> the speed to command, or None.
        if safety == "gap_guard":
            safety = GapGuard(deceleration=float(robot["braking_rate"]),
                              leader_deceleration=max(float(f.get("robot", configuration["robot"])["braking_rate"])
                                                      for f in configuration["fleet"] if f is not av),
                              margin=float(robot["min_safety_distance"]),
                              # a command holds a step; readings and commands late by the delays
                              reaction=self.step_length + sum(float(configuration["robot"].get(delay, 0.0))
                                                              for delay in ("sensing_delay", "actuation_delay")))
        elif safety is not None and not callable(safety):
            raise ValueError(f"safety={safety!r}: 'gap_guard', a filter of the commanded speed (a jamlab.GapGuard, "
                             "say) or None")
        self.safety = safety
        self._session = None
        self._observations = None  # the session's, of the step about to be taken
        self._observation_vector = None

    def _observe(self):
        """The agent's observation from the session's observations (also kept for the action)."""
        o = self._observations = self._session.observations()
        i = self.vehicle
        gap = o["gap"][i]
        leader_speed = o["leader_speed"][i] if math.isfinite(gap) else o["speed"][i]  # no leader: free road
        return numpy.array([o["speed"][i], leader_speed, min(max(gap, 0.0), self.perimeter)], dtype=numpy.float64)

    def reset(self, seed=None, options=None):
        """A new episode after the warm-up: (observation, info). `seed` is the run's seed (SUMO's
        driver noise); None keeps the experiment's."""
        self.close()
        overrides = dict(self._set)
        if seed is not None:
            overrides["seed"] = int(seed)
            self.action_space.seed(seed)
        from . import load
        self._session = Session(load(self._path, set=overrides))
        while self._session.time < self.warmup - 1e-9:
            if not self._session.step():
                raise RuntimeError(f"the run ended during the warm-up at {self._session.time} s")
        self._observation_vector = self._observe()
        return self._observation_vector, {"time": self._session.time}

    def _command(self, action):
        value = float(numpy.clip(numpy.asarray(action, dtype=numpy.float64).reshape(-1)[0], self.action_space.low[0],
                                 self.action_space.high[0]))
        o, i = self._observations, self.vehicle
        if self.action == "acceleration":
            value = min(max(o["speed"][i] + value * self.step_length, 0.0), self.speed_limit)
        if self.safety is None:
            return value, False
        safe = float(self.safety(value, o["gap"][i], o["leader_speed"][i]))
        return safe, safe < value

    def step(self, action):
        if self._session is None:
            raise RuntimeError("call reset() first")
        reward = 0.0
        terminated = truncated = False
        info = {"guarded": 0}
        observation = None
        for _ in range(self.substeps):
            command, guarded = self._command(action)
            info["guarded"] += guarded
            self._session.command([self.vehicle], [command])
            if not self._session.step():
                try:
                    self._session.close()
                    truncated = True
                except RunFailed as failed:  # SUMO failed, say
                    terminated = True
                    reward += self.failure_reward
                    info["error"] = failed.result.error
                break
            observation = self._observe()
            speeds = self._observations["speed"]
            reward += (self.speed_weight * speeds.mean() - self.spread_weight * speeds.std()) / self.substeps
            if self._observations["collisions"] > 0:
                terminated = True
                reward += self.failure_reward
                info["error"] = f"a collision at t = {self._observations['time']} s"
                self.close()
                break
            if self._observations["time"] >= self.duration - 1e-9:  # the run's last state: nothing left to act on
                truncated = True
                self.close()
                break
        if observation is None:  # the run ended at once: the last observation stands
            observation = self._observation_vector
        self._observation_vector = observation
        info["time"] = self._observations["time"]
        return observation, reward, terminated, truncated, info

    def close(self):
        """Drops the episode's run (libsumo's one simulation per process is free again)."""
        if self._session is not None:
            self._session._session.close()
        self._session = None
