"""The gap guard: a safety filter on a car's commanded speed, so that whatever its controller
asks for, the car can still stop behind its leader (docs/python.md, "The gap guard").

It caps the command at the fastest speed v from which the car, holding v for its reaction
time tau and braking at b after it, stops at least `margin` short of the point where its
leader, braking at b_leader from its speed v_l, can stop at the earliest:

    v * tau + v^2 / (2 b)  <=  gap - margin + v_l^2 / (2 b_leader)

    v_safe = -b tau + sqrt((b tau)^2 + 2 b max(0, gap - margin + v_l^2 / (2 b_leader)))    [m/s]

with the bumper gap [m] and the speeds as the car's law sees them. A command below v_safe is
left as it is; without a leader (gap inf) nothing is capped. v_safe may ask for harder braking
than b when the car is already too close (after its leader braked harder than b_leader, say).

This file is the rule's one definition: jamlab.RingEnv applies it to the agent's command
(RingEnv(safety=GapGuard(...))), and examples/learning/linear_policy.py, a python: law that
runs in jamlab's own interpreter where the jamlab package cannot be imported, loads this file
by its path; so it imports nothing but numpy.
"""

import numpy


class GapGuard:
    """The gap guard with the car's braking rate b [m/s²], the leader's b_leader [m/s²], the
    margin [m] and the reaction time tau [s] (at least the simulation step: a command holds
    for one)."""

    def __init__(self, deceleration, leader_deceleration, margin, reaction):
        for name, value in (("deceleration", deceleration), ("leader_deceleration", leader_deceleration),
                            ("reaction", reaction)):
            if not value > 0.0:
                raise ValueError(f"gap guard: {name} must be positive, got {value}")
        if not margin >= 0.0:
            raise ValueError(f"gap guard: margin must be >= 0 m, got {margin}")
        self.deceleration = float(deceleration)
        self.leader_deceleration = float(leader_deceleration)
        self.margin = float(margin)
        self.reaction = float(reaction)

    def safe_speed(self, gap, leader_speed):
        """v_safe [m/s] for bumper gaps [m] and leader speeds [m/s] (numbers or arrays)."""
        b, tau = self.deceleration, self.reaction
        gap = numpy.asarray(gap, dtype=float)
        lead = numpy.where(numpy.isinf(gap), 0.0, leader_speed)  # no leader (gap inf): its speed means nothing
        room = numpy.maximum(0.0, gap - self.margin + numpy.square(lead) / (2.0 * self.leader_deceleration))
        return numpy.sqrt((b * tau) ** 2 + 2.0 * b * room) - b * tau

    def __call__(self, command, gap, leader_speed):
        """The commanded speeds [m/s], capped at v_safe."""
        return numpy.minimum(command, self.safe_speed(gap, leader_speed))

    def parameters(self):
        """The guard as keyword arguments of GapGuard (a law's parameter table)."""
        return {"deceleration": self.deceleration, "leader_deceleration": self.leader_deceleration,
                "margin": self.margin, "reaction": self.reaction}

    def __repr__(self):
        return "GapGuard(" + ", ".join(f"{k}={v!r}" for k, v in self.parameters().items()) + ")"
