"""
The actuator node's ``/diagnostics``: what one message says of the second since the last.

:class:`DiagnosticsWindow` reads the plant's shared header and last record, the tick
publisher's window (latencies, compute times, peaks) and the node's log, and returns the
level, the message and the key-value pairs INTERFACE.md lists. The node only publishes them.
"""

import numpy as np

from . import _messages as msgs

__all__ = ['DiagnosticsWindow', 'SLOW_PUBLISH_S']

SLOW_PUBLISH_S = 0.1  # a publish call this long [s] is logged: the middleware stalled the node


class DiagnosticsWindow:
    """
    The figures of each /diagnostics window, and the counters they are differences of.

    ``plant`` (a PlantProcess), ``ticks`` (its TickPublisher), ``node_log`` (a NodeLog or
    NO_LOG), ``plant_faults`` (PlantFaultParameters), ``clock_mode`` ('wall' or 'sim') and
    ``logger``, which gets a line when a publish call stalls and when the plant takes or
    gives back its overload step.
    """

    def __init__(self, plant, ticks, node_log, plant_faults, clock_mode, logger):
        self._plant, self._ticks, self._log = plant, ticks, node_log
        self._plant_faults, self._clock_mode, self._logger = plant_faults, clock_mode, logger
        # (commit wall, sim time, dropped, lost, refused, log dropped) at the last window
        self._last = None
        self._step_seen = plant.facts.step_s  # the step of the last window's tick
        # The first np.percentile imports numpy.ma: 30 ms with the GIL held, in the first
        # /diagnostics under the running plant, were it not done here.
        msgs.quantiles(np.zeros(2))

    def take(self):
        """Return ``(level, message, values)`` of the window since the last call."""
        facts, shared, rec = self._plant.facts, self._plant.shared, self._ticks.latest
        col = facts.layout.column
        wall, sim_t = rec[col('commit_wall')], rec[col('t')]
        dropped, lost = int(shared.get('dropped')), self._plant.lost
        refused = sum(self._ticks.refused.values())
        log = self._log.diagnostic_values()
        log_dropped = log['log_dropped']
        last = self._last or (shared.get('wall_origin'), 0.0, 0, 0, 0, 0)
        self._last = (wall, sim_t, dropped, lost, refused, log_dropped)
        latencies, ros_delays, compute, peaks, (slowest, slowest_topic) = \
            self._ticks.take_window()
        if slowest > SLOW_PUBLISH_S:
            self._logger.warning(f'a publish on {slowest_topic} took {slowest * 1e3:.0f} ms '
                                 '(the middleware held the node: its messages go late)')
        # The plant's own cost per tick, as a fraction of the tick: near 1 it cannot keep
        # real time whatever ROS does.
        load = {q: v / facts.tick_s for q, v in msgs.quantiles(compute).items()}
        balance, step = rec[col('mass_balance_error')], rec[col('step_s')]
        healthy = rec[col('healthy')] == 1.0
        faults = msgs.faults_text(self._plant_faults.faults, self._ticks.sensors.active_faults())
        if step != self._step_seen:  # the overload step taken or given back: say it once
            self._logger.warning(
                f'the plant runs at its overload step {step:g} s: the host is too slow for '
                f'{facts.step_s:g} s' if step != facts.step_s else
                f'the plant is back at its step {step:g} s')
            self._step_seen = step
        level, text = msgs.diagnostic_level(
            healthy=healthy, error='drive stopped, call ~/reset',
            dropped_in_window=dropped - last[2], lost_in_window=lost - last[3],
            refused_in_window=refused - last[4], plant_load=load['p50'],
            mass_balance_error=balance, mass_balance_limit=facts.mass_balance_limit,
            peaks=peaks, rating=facts.pressure_rating_pa, faults=faults,
            log_failure=self._log.failure_text,
            log_dropped_in_window=log_dropped - last[5],
            overload_step=step if step != facts.step_s else 0.0, step=facts.step_s)
        values = {'real_time_factor': f'{(sim_t - last[1]) / max(wall - last[0], 1e-9):.3f}',
                  'clock_mode': self._clock_mode, 'method': facts.method,
                  'step_s': f'{step:g}',  # the step of the last tick (the overload step?)
                  'substeps_per_tick': round(facts.tick_s / step),
                  'overload_step_s': f'{self._plant.spec.overload_step_s:g}',
                  'overload_ticks': int(rec[col('overload_ticks')]),
                  'ticks': int(rec[col('tick')]), 'overruns': int(shared.get('overruns')),
                  'dropped_ticks': dropped, 'dropped_ticks_window': dropped - last[2],
                  'lost_messages': lost, 'lost_messages_window': lost - last[3],
                  'publish_refused': refused, 'publish_refused_window': refused - last[4],
                  **msgs.latency_values(latencies, ros_delays),
                  # the longest single publish call, and its topic: a stall inside DDS
                  'publish_call_max_ms': f'{slowest * 1e3:.3f}',
                  'publish_call_max_topic': slowest_topic or 'none',
                  # the same over the whole run (quantiles to 0.1 ms)
                  'publish_latency_run_p50_ms': f'{self._ticks.run_latency_ms(0.5):.1f}',
                  'publish_latency_run_p99_ms': f'{self._ticks.run_latency_ms(0.99):.1f}',
                  'publish_latency_run_max_ms': f'{self._ticks.latency_max * 1e3:.3f}',
                  **{f'plant_load_{q}': f'{v:.3f}' for q, v in load.items()},
                  'mass_balance_error': f'{balance:.3e}',
                  'pressure_rating_pa': f'{facts.pressure_rating_pa:.6g}',
                  'stroke_m': f'{facts.stroke_m:.9g}',  # where the end stops are, for logs
                  **{f'peak_{name}_pa': f'{value:.6g}' for name, value in peaks.items()},
                  'integrator_status': 'running' if healthy else 'failed',
                  'plant_pid': self._plant.pid, 'plant_status': self._plant.status,
                  # CLOCK_MONOTONIC [s] at which simulation time 0 is due (wall mode)
                  'wall_clock_origin_s': f'{shared.get("wall_origin"):.6f}',
                  'simulation_time_s': f'{sim_t:.6f}',
                  'faults': faults or 'none',
                  **log}  # the node's own log: its path, what it dropped, what waits
        return level, text, values
