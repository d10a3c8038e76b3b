"""What a plant process is asked to run (PlantSpec), and what it answers (PlantFacts)."""

from dataclasses import dataclass, field

from ..model.parameters import ActuatorParameters
from ..simulator import CommandLimits
from .ring import RecordLayout

__all__ = ['CLOCK_MODES', 'PlantSpec', 'PlantFacts']

CLOCK_MODES = ('wall', 'sim')


@dataclass(frozen=True)
class PlantSpec:
    """
    One run, as the node resolved it from its parameters (pickled to the plant process).

    ``commands`` are the initial commands (COMMAND_FIELDS names). ``clock_mode`` 'wall'
    paces ticks to the wall clock; 'sim' runs as fast as the node takes the ticks.
    ``ring_duration_s`` is how much plant time the ring holds for a stalled node [s].
    ``realtime_priority``: 0 leaves the scheduling alone, 1-99 asks for SCHED_FIFO at that
    priority (or, where that is not permitted, a raised nice level).
    """

    params: ActuatorParameters
    method: str = 'staggered'
    step_s: float = 0.0  # 0: the method's default (the preset's real-time step)
    lumps: str = 'realtime'
    tick_s: float = 1e-3
    trace_rate_hz: float = 0.0
    clock_mode: str = 'wall'
    max_catchup_ticks: int = 50
    ring_duration_s: float = 5.0
    realtime_priority: int = 0
    overload_step_s: float = 0.0  # the step a too slow host runs at (0: none; governor.py)
    overload_load: float = 0.9  # the mean load [1, of the tick] that gives the step up
    commands: dict = field(default_factory=dict)

    @property
    def ring_capacity(self):
        """Return the ring's length in ticks."""
        return max(16, int(round(self.ring_duration_s / self.tick_s)))


@dataclass(frozen=True)
class PlantFacts:
    """What the plant process built, for the node's validation, logs and diagnostics."""

    limits: CommandLimits
    method: str
    step_s: float  # [s]
    steps_per_tick: int
    tick_s: float  # [s]
    lumps: tuple
    trace_every: int  # steps per trace row (0: no trace)
    layout: RecordLayout
    capacity: int  # ticks in the ring
    mass_balance_limit: float  # [1]
    pressure_rating_pa: float
    stroke_m: float  # shaft travel between the end stops, L_o - 2 x_L0
    path: str  # the shared file, until the node has mapped it
    priority_note: str  # empty, or why the asked priority was not granted
