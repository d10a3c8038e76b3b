"""
The plant process: integrate, take commands at tick boundaries, keep wall-clock deadlines.

Started by :class:`~hybrid_actuator_sim.plant.client.PlantProcess` as
``python -m hybrid_actuator_sim.plant.process NOTIFY_FD``. The handshake runs over
stdin/stdout (pickles): the spec comes in, ``('ready', PlantFacts)`` or ``('error', text)``
goes out, then one byte on stdin starts the clock. After that stdout is silent and stdin
only tells the plant its parent is gone (end of file), as do ``PR_SET_PDEATHSIG`` and
``getppid()``: the plant never outlives its node. SIGINT is the node's to handle; a
SIGTERM while the node lives came to the whole process group, so the plant runs on for
the node to stop it (at most ``_TERM_GRACE_S``) and the node exits cleanly, not on a
plant that died under it.

The loop, in wall mode, for tick k (1-based) due at ``origin + k * tick_s``:

1. take the command block if it changed (it applies to this tick: the first boundary
   after it reached the plant), and a reset if one was asked;
2. integrate the tick and write its record;
3. sleep until the tick's due time, then commit the record and write one byte to the
   notify pipe. A record is never released before its time, as a sensor sample is not.

Computing past the due time is an overrun. Falling more than ``max_catchup_ticks`` behind
drops that many ticks (the clock origin moves on): the only way the plant loses time, and
it is counted. In sim mode there is no deadline; the plant waits instead while the ring
is full (back-pressure), so the node never misses a tick.
"""

import ctypes
import gc
import os
import pickle
import signal
import sys
import time

import numpy as np

from ..simulator import ActuatorSimulator, COMMAND_FIELDS, MONITORED_PRESSURES, OUTPUT_FIELDS
from .governor import StepGovernor
from .priority import hold_cpus_awake, raise_priority
from .ring import STATUS, RecordLayout, SharedTicks
from .spec import PlantFacts

__all__ = ['main']

_PR_SET_PDEATHSIG = 1
_FULL_RING_POLL_S = 2e-4  # how often a sim-mode plant looks whether the node read on
_GC_YOUNG_LIMIT = 50_000  # collect the young generation past this many allocations
#: A SIGTERM while the node lives came to the whole group (systemd, ``kill -- -PGID``): the
#: node got it too and stops us cleanly within this many wall seconds [s], or we stop.
_TERM_GRACE_S = 1.0
# The mass balance is read from the state every this many ticks (10 ms at 1 kHz; each read
# is 2-3 % of a Terfenol-D tick): the monitor's 1 s windows see 100 readings.
_BALANCE_EVERY = 10


def _die_with_parent():
    """Ask Linux to SIGTERM us when the parent exits (no-op elsewhere)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass


class _Plant:
    """The loop of the module text, around one ActuatorSimulator."""

    def __init__(self, spec, notify_fd):
        self.spec = spec
        sim = ActuatorSimulator(spec.params, method=spec.method, step_s=spec.step_s or None,
                                lumps=spec.lumps, tick_s=spec.tick_s,
                                trace_rate_hz=spec.trace_rate_hz)
        self.sim = sim
        self.governor = self._governor(spec, sim)  # at rest: it checks the step, not them
        self._coarse_refused = False  # the last switch to it was refused (logged once)
        sim.apply_commands(**spec.commands)
        # Room for the trace rows of a tick at either step: their count may differ by one.
        self.layout = RecordLayout(max(sim.trace_rows_per_tick(), sim.trace_rows_per_tick(
            spec.overload_step_s) if self.governor else 0))
        self.shared = SharedTicks.create(self.layout, spec.ring_capacity)
        self.notify_fd = notify_fd
        os.set_blocking(notify_fd, False)
        self.record = np.zeros(self.layout.width)
        self.record[self.layout.faults] = sim.faults.to_vector()  # none yet
        self._sequence = 0.0
        self._resets = 0.0
        self._balance = 0.0
        self.stop = False
        self.stop_at = float('inf')  # monotonic time [s] a SIGTERM stops the loop at

    @staticmethod
    def _governor(spec, sim):
        """Return the overload step's StepGovernor (None: off), its step checked here."""
        if not spec.overload_step_s:
            return None
        per_tick = 1.0 / spec.tick_s  # the governor's windows, in ticks
        try:
            governor = StepGovernor(
                sim.step_s, spec.overload_step_s, spec.max_catchup_ticks,
                high=spec.overload_load, window_ticks=round(0.25 * per_tick),
                dwell_ticks=round(2.0 * per_tick), relapse_ticks=round(10.0 * per_tick),
                max_dwell_ticks=round(64.0 * per_tick))
            sim.set_step(spec.overload_step_s)  # compiled now, not in an overloaded tick
        except ValueError as exc:
            raise ValueError(f'integrator.overload_step: {exc}') from None
        sim.set_step(governor.fine_s)
        return governor if spec.clock_mode == 'wall' else None  # sim time has no deadline

    def facts(self, priority_note):
        sim = self.sim
        return PlantFacts(limits=sim.limits, method=sim.method, step_s=sim.step_s,
                          steps_per_tick=sim.steps_per_tick, tick_s=sim.tick_s,
                          lumps=tuple(sim.derived.layout.lumps), trace_every=sim.trace_every,
                          layout=self.layout, capacity=self.shared.capacity,
                          mass_balance_limit=sim.mass_balance_limit,
                          pressure_rating_pa=sim.derived.P_rated,
                          stroke_m=sim.derived.stroke,
                          path=self.shared.path,
                          priority_note=priority_note)

    # --- one tick ---------------------------------------------------------------------
    def _take_commands(self):
        if self.shared.command_sequence == self._sequence:  # most ticks: nothing new
            return
        got = self.shared.read_commands()
        if got is None or got[0] == self._sequence:
            return
        self._sequence, values, faults, resets = got
        commands = dict(zip(COMMAND_FIELDS, values.tolist()))
        try:
            self.sim.apply_commands(**commands)
        except ValueError:  # the node checked them at the fine step: the coarse one is out
            if not self.governor or self.sim.step_s == self.governor.fine_s:
                raise
            self.sim.set_step(self.governor.fall_back())  # the command wins over the time
            self.sim.apply_commands(**commands)
        if faults != self.sim.faults:  # a new loop is compiled: one tick late at most
            try:
                self.sim.set_faults(faults)
            except ValueError as exc:  # the node checks first; never end the plant for it
                print(f'hybrid_actuator plant: faults refused: {exc}', file=sys.stderr,
                      flush=True)
            else:  # each record from this tick on says so (the node logs it: a replay)
                self.record[self.layout.faults] = faults.to_vector()
        if resets != self._resets:
            self._resets = resets
            self.sim.reset()
            self._balance = 0.0  # the balance counts from the reset
            self.shared.set('reset_t', self.sim.t)
            self.shared.set('reset_done', resets)

    def _integrate(self, k):
        sim = self.sim
        healthy = sim.healthy
        rows = sim.tick()
        if healthy and not sim.healthy:
            print(f'hybrid_actuator plant: integration diverged: {sim.last_error}; drive '
                  'stopped, call ~/reset', file=sys.stderr, flush=True)
        rec, lay = self.record, self.layout
        col = lay.col
        out = sim.outputs()
        rec[col['tick']] = k
        rec[col['t']] = out.t
        rec[col['command_sequence']] = self._sequence
        rec[col['resets']] = self._resets  # resets applied so far: the log shows each
        rec[col['healthy']] = 1.0 if sim.healthy else 0.0
        if k % _BALANCE_EVERY == 0 or k == 1 or not sim.healthy:
            self._balance = sim.mass_balance_error
        rec[col['mass_balance_error']] = self._balance
        rec[col['step_s']] = sim.step_s
        # The governor counts this tick when it sees it, after the record: count it here.
        rec[col['overload_ticks']] = (self.governor.coarse_ticks + (
            sim.step_s == self.governor.coarse_s)) if self.governor else 0
        rec[lay.outputs] = [getattr(out, name) for name in OUTPUT_FIELDS]
        values = sim.command_values()
        rec[lay.commands] = [values[name] for name in COMMAND_FIELDS]
        peaks = sim.take_peak_pressures()
        rec[lay.peaks] = [peaks.get(name, np.nan) for name in MONITORED_PRESSURES]
        n = 0 if rows is None else len(rows)
        rec[lay.trace_count] = n
        if n:
            rec[lay.trace][:rows.size] = rows.ravel()

    def _commit(self, k, due, now):
        shared = self.shared
        self.record[self.layout.col['due_wall']] = due
        self.record[self.layout.col['commit_wall']] = now
        shared.ring[(k - 1) % shared.capacity] = self.record  # the record, then its count
        shared.set('committed', k)
        try:
            os.write(self.notify_fd, b'.')
        except BlockingIOError:  # the node is far behind; it reads the count anyway
            pass
        except BrokenPipeError:  # the node is gone
            self.stop = True

    def _govern(self, late_s):
        """Give the governor this tick's load and lag; switch the step for the next tick."""
        step = self.governor.observe(self.record[self.layout.col['compute_s']] / self.spec.tick_s,
                                     max(late_s, 0.0) / self.spec.tick_s)
        if step is None:
            return
        try:
            self.sim.set_step(step)
        except ValueError as exc:  # a command the coarse step cannot resolve: stay
            self.governor.fall_back()
            if not self._coarse_refused:
                print(f'hybrid_actuator plant: overload step refused ({exc}); the plant '
                      'stays on its step', file=sys.stderr, flush=True)
            self._coarse_refused = True
        else:
            self._coarse_refused = False

    # --- the loop ---------------------------------------------------------------------
    def run(self, parent_pid):
        shared, spec = self.shared, self.spec
        tick = spec.tick_s
        wall = spec.clock_mode == 'wall'
        origin = time.monotonic()
        shared.set('wall_origin', origin)
        shared.set('status', STATUS['running'])
        k = 0
        while not (self.stop or shared.get('stop') or os.getppid() != parent_pid):
            k += 1
            started = time.perf_counter()
            self._take_commands()
            self._integrate(k)
            self.record[self.layout.col['compute_s']] = time.perf_counter() - started
            if gc.get_count()[0] > _GC_YOUNG_LIMIT:
                gc.collect(0)
            now = time.monotonic()
            if now > self.stop_at:
                break
            if wall:
                due = origin + k * tick
                if now > due:
                    shared.set('overruns', shared.get('overruns') + 1)
                    behind = int((now - due) / tick)
                    if behind > spec.max_catchup_ticks:  # give up on wall time: count it
                        shared.set('dropped', shared.get('dropped') + behind)
                        origin += behind * tick
                        shared.set('wall_origin', origin)
                        due += behind * tick
                else:
                    time.sleep(due - now)
                    now = time.monotonic()
                if self.governor:
                    self._govern(now - due)
            else:
                while k - shared.get('read') > shared.capacity and not shared.get('stop'):
                    time.sleep(_FULL_RING_POLL_S)
                now = due = time.monotonic()
            self._commit(k, due, now)
        shared.set('status', STATUS['stopped'])


def main():
    """Run one plant: handshake on stdin/stdout, then the loop (see the module text)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the node, which stops us
    plant = None

    def on_term(signum, frame):
        if plant is None:
            sys.exit(0)
        elif os.getppid() != parent_pid:  # the node is gone (PR_SET_PDEATHSIG)
            plant.stop = True
        else:  # the group's: the node stops us, as it would on its own SIGTERM
            plant.stop_at = time.monotonic() + _TERM_GRACE_S

    signal.signal(signal.SIGTERM, on_term)
    _die_with_parent()
    parent_pid = os.getppid()
    notify_fd = int(sys.argv[1])
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    try:
        spec = pickle.load(stdin)
    except EOFError:  # a spare its node never took (plant/launch.py): the node is gone
        return 0
    try:
        plant = _Plant(spec, notify_fd)
    except (ValueError, OverflowError) as exc:
        pickle.dump(('error', str(exc)), stdout)
        stdout.flush()
        return 2
    realtime = spec.realtime_priority if spec.clock_mode == 'wall' else 0
    note = raise_priority(realtime)
    if realtime:  # the descriptor is never closed: the request holds until we exit
        _, awake_note = hold_cpus_awake()
        note = '; '.join(filter(None, [note, awake_note]))
    pickle.dump(('ready', plant.facts(note)), stdout)
    stdout.flush()
    if not stdin.read(1):  # the node went away before starting us
        return 0
    gc.collect()
    gc.freeze()  # what set-up made is never scanned again
    gc.disable()  # and the loop collects only its young objects, between ticks
    try:
        plant.run(parent_pid)
    finally:
        plant.shared.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
