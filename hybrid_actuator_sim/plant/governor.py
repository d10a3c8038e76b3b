"""
The overload step: a host too slow for the set's step keeps real time at a coarser one.

Real hardware never pauses when its host is busy. A plant that cannot compute a tick in
a tick loses time: past ``max_catchup_ticks`` it drops ticks (plant/process.py). On this
shared 2-core VM the same kernel runs 2-3 times slower at some hours than at others. The
51 mm Terfenol-D set at its 6.25 us step then needs more than a tick per tick, and drops
thousands of ticks a minute (README, "Known gaps").

With ``integrator.overload_step`` set, the plant trades accuracy for time instead. When
the fine step cannot keep up, it runs at the coarser step, and it goes back once the host
has room again. The coarse step is validated before the run: stable with the same lumps,
and a whole number of steps per tick (the trace keeps its rate to the nearest step). While
on the coarse step, ``/diagnostics`` says so (WARN), and every tick record carries its
step.

:class:`StepGovernor` is the policy alone, pure and testable without a clock:

- on the fine step, go coarse when the mean load (compute time over the tick) of a
  window of ``window_ticks`` passes ``high``, or as soon as the plant lags by more than
  half its catch-up allowance (but not within a window of the last switch);
- on the coarse step, stay for ``dwell_ticks`` at least. Then go back when the fine step
  would load a window below ``low``, predicted as the coarse load times the steps' cost
  ratio. The cost of a tick is its number of steps.
- A return that overloads again within ``relapse_ticks`` doubles the dwell, up to
  ``max_dwell_ticks``, so a host at the edge does not flap between the two.
- A command the coarse step does not resolve (a frequency the fine step allows) puts
  the plant back on the fine step at once (:meth:`StepGovernor.fall_back`): what the
  controller asked for comes before the time.
"""

__all__ = ['StepGovernor']


class StepGovernor:
    """
    Choose the plant's step per tick: the set's ``fine_s``, or ``coarse_s`` under overload.

    Parameters
    ----------
    fine_s, coarse_s : float
        The run's step and its overload step [s], coarse_s > fine_s.
    max_catchup_ticks : int
        The plant's catch-up allowance (ticks behind the wall clock before it drops).
    high : float
        Mean load over a window [1, of the tick] past which the fine step is given up.
    low : float
        Predicted fine-step load [1] below which it is taken back (default 3/4 of ``high``).

    """

    def __init__(self, fine_s, coarse_s, max_catchup_ticks, high=0.9, low=None,
                 window_ticks=250, dwell_ticks=2000, relapse_ticks=10000,
                 max_dwell_ticks=64000):
        if not coarse_s > fine_s > 0.0:
            raise ValueError(f'overload step {coarse_s:g} s: must be longer than the step '
                             f'{fine_s:g} s')
        if not 0.0 < high <= 1.0:
            raise ValueError(f'overload load = {high!r}: allowed (0, 1]')
        self.fine_s, self.coarse_s = float(fine_s), float(coarse_s)
        self.cost_ratio = self.coarse_s / self.fine_s  # fine steps per coarse step
        self.high = float(high)
        self.low = 0.75 * self.high if low is None else float(low)
        self.max_lag = 0.5 * max_catchup_ticks
        self.window_ticks = window_ticks
        self.base_dwell = self.dwell = dwell_ticks
        self.relapse_ticks, self.max_dwell = relapse_ticks, max_dwell_ticks
        self.step_s = self.fine_s
        self.coarse_ticks = 0  # ticks run at the overload step
        self.switches = 0  # to the overload step
        self._load_sum = 0.0
        self._in_window = 0
        self._on_step = 0  # ticks since the last switch
        self._since_return = None  # ticks since the last return to the fine step
        self._undo = (self.dwell, None)  # the dwell and _since_return before the last switch

    def observe(self, load, lag_ticks=0.0):
        """
        Take one tick's ``load`` [1] and how far behind the wall clock the plant is.

        ``lag_ticks``: ticks behind the wall clock after this one (0 when on time). Return
        the step [s] for the next tick when it changes, else None.
        """
        coarse = self.step_s == self.coarse_s
        self.coarse_ticks += coarse
        self._on_step += 1
        if self._since_return is not None:
            self._since_return += 1
        self._load_sum += load
        self._in_window += 1
        if not coarse and lag_ticks > self.max_lag and self._on_step > self.window_ticks:
            return self._switch(self.coarse_s)  # not within a window of the last switch
        if self._in_window < self.window_ticks:
            return None
        mean = self._load_sum / self._in_window
        self._load_sum, self._in_window = 0.0, 0
        if not coarse and mean > self.high:
            return self._switch(self.coarse_s)
        if coarse and self._on_step >= self.dwell and mean * self.cost_ratio < self.low:
            return self._switch(self.fine_s)
        return None

    def fall_back(self):
        """
        Return to the fine step at once, and return it: a command the coarse one cannot run.

        The node checks commands at the fine step; a frequency it allows may be past what
        the coarse step resolves. While that command holds, each switch the policy asks
        for is refused (plant/process.py) and undone here: the plant stays on its step,
        and a switch undone before any tick ran at it counts for nothing (no relapse).
        """
        if self.step_s == self.coarse_s and self._on_step == 0:  # refused: undo it
            self.switches -= 1
            self.dwell, since_return = self._undo
            self._switch(self.fine_s)
            self._since_return = since_return
            return self.fine_s
        return self._switch(self.fine_s)

    def _switch(self, step_s):
        if step_s == self.coarse_s:
            self.switches += 1
            self._undo = (self.dwell, self._since_return)
            relapse = self._since_return is not None and \
                self._since_return < self.relapse_ticks
            self.dwell = min(2 * self.dwell, self.max_dwell) if relapse else self.base_dwell
        else:
            self._since_return = 0
        self.step_s = step_s
        self._on_step = 0
        self._load_sum, self._in_window = 0.0, 0
        return step_s
