"""Replay a recorded run through the model, tick for tick, and compare (no ROS)."""

from .run import (SIGNALS, FaultState, LoggedRun, Replayed, deviations, fault_events,
                  logged_run, logged_signals, replay, timeline)

__all__ = ['SIGNALS', 'FaultState', 'LoggedRun', 'Replayed', 'deviations', 'fault_events',
           'logged_run', 'logged_signals', 'replay', 'timeline']
