"""A Python law that ends its process, for the tests of how a run that dies says so
(tests/test_crash.cpp): from the time its parameter names on, decide() calls os._exit(3)
(exit_at) or reads address 0 through ctypes, a crash inside a C extension (crash_at).
Before that it commands `speed` to every vehicle."""

import ctypes
import math
import os
import sys

import numpy as np


class FaultyLaw:
    parameters = {"speed": 1.0, "exit_at": math.inf, "crash_at": math.inf}

    def __init__(self, parameters, run):
        self.p = parameters

    def decide(self, time, step_length, speed, gap, leader_speed, leader, destination):
        if time >= self.p["exit_at"]:
            print(f"faulty_law.py: calling os._exit(3) at t = {time:g} s", file=sys.stderr, flush=True)
            os._exit(3)
        if time >= self.p["crash_at"]:
            print(f"faulty_law.py: reading address 0 at t = {time:g} s", file=sys.stderr, flush=True)
            ctypes.string_at(0)
        return np.full(len(speed), self.p["speed"])
