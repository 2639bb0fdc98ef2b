"""Step-wise runs: the user's own loop holds the simulation (docs/python.md)."""

import numpy

from . import _jamlab
from .results import Result, RunFailed


class Session:
    """A run driven step by step, through the same run loop as `jamlab run`:

        with jamlab.Session(experiment) as s:
            while True:
                o = s.observations()          # the step about to be taken, as the laws see it
                s.command([21], [min(o["speed"][21] + 0.1, 8.0)])   # the user drives car 21
                if not s.step():              # the rest drive by their law or SUMO's model
                    break
        s.result.summary                      # summary.json, as a normal run writes it

    Commanding nothing, it is the normal run, byte for byte. Leaving the `with` block before
    the run's end drops it (nothing written, as an interrupted run); at its end, the run
    directory is written at `out` (a temporary one removed with the Result when None), and a
    failed run raises jamlab.RunFailed. One simulation per process (libsumo's rule): opening
    a second session, or calling jamlab.run, while one is open raises jamlab.SimulationError."""

    def __init__(self, experiment, out=None):
        from . import _destination
        self.experiment, out, self._scratch = _destination(experiment, out)
        self._session = _jamlab.Session(self.experiment._handle, out)
        self.result = None

    def step(self, steps=1):
        """Takes `steps` steps (the commands given apply to the first); False once the run has ended."""
        for _ in range(steps):
            if not self._session.step():
                return False
        return True

    @property
    def time(self):
        """s, the time of the step about to be taken."""
        return self._session.time

    @property
    def ended(self):
        return self._session.ended

    def observations(self):
        """The step about to be taken, one entry per vehicle (the trajectory's `robot`):
        speed [m/s], gap to the leader [m, inf without one], leader_speed [m/s], leader (index,
        -1 without one), destination [m], group (its [[fleet]] name), present (on the road),
        law_driven (a law drives it now, not SUMO's model) and command (the speed its law
        decided, NaN where SUMO's model drives), with time [s] and collisions (SUMO's count so
        far; a run that does not allow them fails at its end). Copies, the caller's to keep."""
        return self._session.observations()

    def command(self, vehicles, speeds):
        """Drives `vehicles` (indices) at `speeds` [m/s] during the step about to be taken, in
        place of their law or SUMO's model. On a vehicle a law drives, the speed takes the way
        a law's command takes (robot.max_deceleration, the perturbation, the robots' behaviour;
        as a python: law's returning speeds only, docs/python.md); one SUMO's model drives
        keeps SUMO's own limits on it. Give it again every step the user drives it. jamlab.InputError for an index out of range, a vehicle not on the
        road, or a speed not finite and >= 0."""
        vehicles = numpy.atleast_1d(numpy.asarray(vehicles)).astype(int, casting="same_kind").tolist()
        speeds = numpy.atleast_1d(numpy.asarray(speeds, dtype=float)).tolist()
        self._session.command(vehicles, speeds)

    def close(self):
        """Ends the session. At the run's end: the Result (summary and trajectory written),
        also kept as `result`; jamlab.RunFailed if the run failed. Before it: None, nothing written."""
        outcome = self._session.close()
        if outcome is None:
            return None
        self.result = Result(outcome, self._scratch)
        if outcome["status"] == "failed":
            raise RunFailed(self.result)
        return self.result

    def run_to_end(self):
        """Steps without commands until the run ends, then closes: the Result."""
        while self.step():
            pass
        return self.close()

    def __enter__(self):
        return self

    def __exit__(self, kind, value, trace):
        if kind is None:
            self.close()
        else:
            self._session.close()  # an exception on its way out: the run is dropped or finished, never raised over it
        return False
