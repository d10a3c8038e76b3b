"""The plant in its own OS process, paced to the wall clock, sharing memory with its node."""

from .client import PlantError, PlantProcess
from .spec import CLOCK_MODES, PlantFacts, PlantSpec

__all__ = ['CLOCK_MODES', 'PlantError', 'PlantFacts', 'PlantProcess', 'PlantSpec']
