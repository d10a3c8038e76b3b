"""The plant in its own OS process, paced to the wall clock, sharing memory with its node."""

import importlib

__all__ = ['CLOCK_MODES', 'PlantError', 'PlantFacts', 'PlantProcess', 'PlantSpec']
#: Where each name lives. Imported on first use (PEP 562), so that ``plant.launch`` can
#: start a plant process before numpy and the model are imported.
_HOME = {'PlantError': 'client', 'PlantProcess': 'client', 'CLOCK_MODES': 'spec',
         'PlantFacts': 'spec', 'PlantSpec': 'spec'}


def __getattr__(name):
    if name not in _HOME:
        raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
    return getattr(importlib.import_module(f'.{_HOME[name]}', __name__), name)
