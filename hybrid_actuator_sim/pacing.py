"""
Pacing a tick loop to the wall clock, without drift, and saying when it cannot keep up.

The pacer counts ticks against a fixed start time, so a late tick is caught up by running
the owed ticks back to back (an overrun) and the simulation does not drift behind the
clock. When more than ``max_catchup`` ticks are owed the backlog is dropped (a slip):
simulation time then falls behind wall time for good, and the caller reports it.
"""

__all__ = ['WallClockPacer']


class WallClockPacer:
    """
    Count the ticks due at wall time ``now`` [s] for a tick rate [Hz].

    ``ticks_per_call`` is how many ticks one on-time call runs (the caller's timer may fire
    less often than the tick rate); more than that owed is an overrun.
    """

    def __init__(self, rate_hz, max_catchup=50, ticks_per_call=1):
        if not rate_hz > 0:
            raise ValueError(f'rate_hz = {rate_hz!r}: must be > 0')
        self.period = 1.0 / rate_hz
        self.max_catchup = int(max_catchup)
        self.ticks_per_call = int(ticks_per_call)  # what one on-time call normally runs
        self.start = None
        self.done = 0  # ticks run since start
        self.overruns = 0  # calls that found more than one tick due
        self.slipped = 0  # ticks dropped because the loop fell too far behind

    def due(self, now):
        """Return how many ticks to run now (0 if none is due yet)."""
        if self.start is None:
            self.start = now
            self.done = 0
            return 1 if self._mark(1) else 0
        # The 1e-9 keeps a call exactly on a tick boundary from flooring to the tick before
        # (2 ms / 1 ms = 1.9999999...), which would count a false overrun next call.
        owed = int((now - self.start) / self.period + 1e-9) + 1 - self.done
        if owed > self.max_catchup:
            self.slipped += owed - self.max_catchup
            self.start += (owed - self.max_catchup) * self.period
            owed = self.max_catchup
        if owed > self.ticks_per_call:
            self.overruns += 1
        return self._mark(max(owed, 0))

    def _mark(self, n):
        self.done += n
        return n
