"""Analysis of runs: performance figures (metrics) and batch sweeps (sweep)."""

from .metrics import (SlopeAccumulator, blocked_force, load_line, max_power,
                      mean_velocity, steady_velocity)
from .sweep import CSV_COLUMNS, run_sweep, sweep_cases

__all__ = ['SlopeAccumulator', 'blocked_force', 'load_line', 'max_power',
           'mean_velocity', 'steady_velocity', 'CSV_COLUMNS', 'run_sweep', 'sweep_cases']
