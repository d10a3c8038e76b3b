"""
What made a log: the actuator node's parameters, read through its parameter services.

:class:`RunRecord` waits for the node's services (up to ``wait_for_node`` seconds), lists
and gets every parameter, and writes them into the log as the metadata record
``hybrid_actuator_sim`` (INTERFACE.md, "Self-describing logs") with the resolved preset
attached as ``preset.yaml``. It follows ``/parameter_events`` of that node and writes the
record again at the end if anything changed, so the last record is the state at the end
and a killed recorder still leaves the one from the start.
"""

import json
import time

from rcl_interfaces.msg import ParameterEvent
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient

from .. import __version__
from ..logs.record import PRESET_ATTACHMENT, RECORD_NAME
from ..model.parameters import preset_text

__all__ = ['RunRecord', 'write_run_record']
POLL_PERIOD_S = 0.2


class RunRecord:
    """Read ``target``'s parameters for ``writer`` (an McapLogWriter) on ``node``'s executor."""

    def __init__(self, node, writer, target, wait_s):
        self.node, self.writer, self.wait_s = node, writer, wait_s
        self.client = AsyncParameterClient(node, target)
        self.fq_name = node.resolve_service_name(target, only_expand=True) \
            if not target.startswith('/') else target
        self.parameters = None  # {name: value} once read
        self._started = time.monotonic()
        self._asked = False
        self._timer = node.create_timer(POLL_PERIOD_S, self._poll)
        node.create_subscription(ParameterEvent, '/parameter_events', self._on_event, 100)

    def _poll(self):
        if self._asked:
            return
        if self.client.services_are_ready():
            self._asked = True
            self.client.list_parameters(depth=0).add_done_callback(self._on_list)
        elif time.monotonic() - self._started > self.wait_s:
            self._timer.cancel()
            self.node.get_logger().warning(
                f'node {self.fq_name} not found within wait_for_node = {self.wait_s:g} s: '
                f'the log has no {RECORD_NAME} record of what made it (recording anyway)')

    def _on_list(self, future):
        names = list(future.result().result.names)
        self.client.get_parameters(names).add_done_callback(
            lambda f: self._on_values(names, f))

    def _on_values(self, names, future):
        self._timer.cancel()
        values = [parameter_value_to_python(v) for v in future.result().values]
        self.parameters = dict(zip(names, values))
        self.write()
        self.node.get_logger().info(f'{RECORD_NAME} record: {len(names)} parameters of '
                                    f'{self.fq_name}')

    def _on_event(self, event):
        if self.parameters is None or event.node != self.fq_name:
            return
        for p in list(event.new_parameters) + list(event.changed_parameters):
            self.parameters[p.name] = parameter_value_to_python(p.value)
        for p in event.deleted_parameters:
            self.parameters.pop(p.name, None)

    def write(self):
        """Write the record and the attachment (the writer skips them if unchanged)."""
        if self.parameters is not None:
            write_run_record(self.writer, self.fq_name, self.parameters, 'recorder_node')


def write_run_record(writer, fq_name, parameters, made_by):
    """
    Write node ``fq_name``'s ``parameters`` ({name: value}) as the log's run record.

    The metadata record ``hybrid_actuator_sim`` and, where there are ``physics.*``
    parameters, the resolved preset as ``preset.yaml``; ``made_by`` names the writer.
    """
    p = parameters
    physics = {k[len('physics.'):]: v for k, v in p.items() if k.startswith('physics.')}
    writer.set_metadata(RECORD_NAME, {
        'version': __version__, 'node': fq_name, 'preset': p.get('preset', ''),
        'parameters': json.dumps(p, sort_keys=True),
        'integrator': p.get('integrator.method', ''),
        'step_s': repr(p.get('integrator.step_in_use', p.get('integrator.step', ''))),
        'publish_rate': repr(p.get('publish_rate', '')),
        'clock_mode': p.get('clock_mode', '')})
    if physics:
        text = preset_text(
            f'{p.get("preset", "")}_resolved', physics,
            description=f'the physical parameter set {fq_name} ran with: preset '
                        f'{p.get("preset", "")} and its overrides',
            source=f'recorded by {made_by} (hybrid_actuator_sim {__version__}) from '
                   'the physics.* parameters', writer=made_by)
        writer.set_attachment(PRESET_ATTACHMENT, 'application/yaml', text.encode())
