"""
The node's physical fault parameters, fault.<name> (INTERFACE.md; docs/FAULTS.md).

They change at run time through the parameter services: a change is validated as a whole
:class:`~hybrid_actuator_sim.model.faults.Faults` and sent to the plant, which takes it at
its next tick. A refused change names the parameter and what is allowed, and the faults
stay as they were.
"""

from dataclasses import fields, replace

from rcl_interfaces.msg import SetParametersResult

from ..model.faults import (AMPLIFIER_FAULTS, FAULT_FIELDS, FAULT_RANGES, REED_FAULTS,
                            VALVE_FAULTS, Faults)
from ._declare import declare
from ._messages import faults_text

__all__ = ['PlantFaultParameters']

_HELP = {
    'discharge_reed': 'discharge reed: ' + ', '.join(REED_FAULTS),
    'intake_reed': 'intake reed: ' + ', '.join(REED_FAULTS),
    'reed_leak_diameter': "diameter of a 'leaky' reed's leak past its seat [m]",
    'piston_leak_diameter': 'worn output-piston seal: orifice between the cylinder sides '
                            '[m], 0 none',
    'air_ingress': 'fraction by which entrained air lowers the bulk modulus, 0 none',
    'amplifier': 'amplifier: ' + ', '.join(AMPLIFIER_FAULTS),
    'amplifier_limit': "a 'limited' amplifier's clipping level, fraction of the rated drive",
    'return_valve': 'return valve: ' + ', '.join(VALVE_FAULTS) + " ('stuck' freezes it at "
                    'its opening)',
}


class PlantFaultParameters:
    """Declare fault.<name> for every Faults field; apply changes to the plant."""

    def __init__(self, node, plant, supported):
        self.plant = plant
        self._log = node.get_logger()
        self.supported = supported  # whether the plant's method models faults
        values = {}
        for f in fields(Faults):
            low, high, _ = FAULT_RANGES.get(f.name, (None, None, ''))
            values[f.name] = declare(node, f'fault.{f.name}', f.default, _HELP[f.name], low,
                                     high)
        try:
            self.faults = self._checked(Faults(**values))
        except ValueError as exc:
            node.get_logger().error(f'{exc}; no faults')
            self.faults = Faults()
        if self.faults.active():
            plant.set_faults(self.faults)

    def _checked(self, faults):
        if faults.active() and not self.supported:
            raise ValueError('fault.*: only the staggered method models faults '
                             '(integrator.method)')
        return faults

    @staticmethod
    def handles(name):
        """Return whether ``name`` is one of these parameters."""
        return name.startswith('fault.') and name[len('fault.'):] in FAULT_FIELDS

    def apply(self, params):
        """Apply the fault.<name> changes among ``params``; return a refusal or None."""
        changes = {p.name[len('fault.'):]: p.value for p in params if self.handles(p.name)}
        if not changes:
            return None
        try:
            faults = self._checked(replace(self.faults, **changes))
        except (ValueError, TypeError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self.faults = faults
        self.plant.set_faults(faults)
        self._log.warning(f'faults now: {faults_text(faults) or "none"}')
        return None
