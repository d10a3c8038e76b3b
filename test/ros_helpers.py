"""
Real ROS 2 test helpers: start nodes as subprocesses, talk to them with an rclpy probe.

Every wait is bounded; nodes are stopped (SIGINT, then SIGKILL) even when a test fails.
"""

import contextlib
import os
import pathlib
import re
import signal
import subprocess
import sys
import time
import warnings

import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
import yaml

from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.nodes.actuator_node import DIAGNOSTICS_PERIOD_S
from hybrid_actuator_sim.plant import PlantSpec

#: What the probe records with: reliable, 1 s of history at 1 kHz. A probe that lags its
#: stream by more (a Python executor on a loaded host) loses the oldest samples: a test
#: that must see every tick counts them where the node does. 60 s of history was tried:
#: Fast DDS then matched the probe 2 s later and delivered about 500 samples a second,
#: half the stream, so the probe lagged without end.
RELIABLE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
#: The topics a recorder must have received before a test's commands (wait_for_recorder).
RECORDED_FIRST = ('/joint_states', '/pressure/chamber', '/trace')
BIN = os.path.dirname(sys.executable)
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: The shipped node config, what the README runs.
NODE_CONFIG = os.path.join(REPO, 'config', 'actuator.yaml')


def node_config_params(config=NODE_CONFIG):
    """
    Return the ActuatorParameters a node started with ``config`` runs: preset and physics.

    A direct run that a node is compared with must use these, not the bare preset: the
    shipped config sets ``physics.stick_model: hold``, and the preset's 'original' moves a
    stuck shaft on by up to 2e-7 m in the last ticks before a stop, on some load timings.
    """
    with open(config) as fh:
        (section,) = yaml.safe_load(fh).values()  # one node's section, '/**/hybrid_actuator'
    params = section['ros__parameters']
    return load_preset(params['preset'], **params.get('physics', {}))


def ros_env():
    """Return the environment for child nodes: loopback discovery, our domain (conftest)."""
    return dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')


@contextlib.contextmanager
def running(executable, *ros_args, log_path, cwd=REPO):
    """
    Run ``executable --ros-args ...`` for the block; yield the Popen; stop it after.

    ``executable`` is a path, or a list (e.g. ``[sys.executable, script]``).
    """
    prefix = list(executable) if isinstance(executable, (list, tuple)) else [executable]
    cmd = [*prefix, '--ros-args', *ros_args]
    with open(log_path, 'wb') as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=ros_env(),
                                cwd=cwd, start_new_session=True, preexec_fn=_interruptible)
        try:
            yield proc
        finally:
            stop(proc)


def _interruptible():
    """
    Give the child the default SIGINT, as a node started in a terminal has.

    A suite run as a background job (``cmd &``) has SIGINT ignored, and children inherit
    that; the nodes keep an ignored SIGINT ignored (POSIX practice), so Ctrl-C would not
    reach them.
    """
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def stop(proc, timeout=15.0, sig=signal.SIGINT):
    """
    Stop a node with ``sig`` (SIGKILL to its group after ``timeout``); return its exit code.

    A benchmark started as a background job passes SIGTERM: it inherits SIGINT ignored, and
    the nodes keep an ignored SIGINT ignored, as any Unix program does.
    """
    if proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(5)
    return proc.returncode


class Probe:
    """An rclpy node in the test process that records topics and sends commands."""

    def __init__(self, name='test_probe'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = Node(name, context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.received = {}
        self._pubs = {}

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def record(self, topic, msg_type, qos=RELIABLE):
        """Start recording ``(wall time, msg)`` of a topic into ``received[topic]``."""
        self.received[topic] = []
        self.node.create_subscription(
            msg_type, topic, lambda m: self.received[topic].append((time.monotonic(), m)), qos)

    def spin(self, seconds):
        """Process callbacks for ``seconds`` of wall time."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.01)

    def wait_for(self, predicate, timeout, what, period=0.02):
        """
        Spin until ``predicate()`` holds; fail after ``timeout`` seconds naming ``what``.

        The predicate is asked every ``period`` seconds of spinning, not after every
        message: most scan what was received, and asked per message at 1 kHz they made the
        probe fall behind its streams.
        """
        end = time.monotonic() + timeout
        while not predicate():
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError(f'timed out after {timeout} s waiting for {what}')
            self.spin(min(period, left))

    def publish(self, topic, msg):
        """Publish ``msg`` on ``topic`` (reliable, publisher created once)."""
        if topic not in self._pubs:
            self._pubs[topic] = self.node.create_publisher(type(msg), topic, 10)
        self._pubs[topic].publish(msg)

    def wait_for_subscribers(self, topic, msg_type, count=1, timeout=10.0):
        """
        Wait until our publisher on ``topic`` is matched by ``count`` subscriptions.

        Matching (not just graph presence) is what makes the first message arrive.
        """
        if topic not in self._pubs:
            self._pubs[topic] = self.node.create_publisher(msg_type, topic, 10)
        pub = self._pubs[topic]
        self.wait_for(lambda: pub.get_subscription_count() >= count, timeout,
                      f'{count} subscription(s) matched on {topic}')

    def wait_for_recorder(self, log_path, topics=RECORDED_FIRST, timeout=30.0):
        """
        Wait until the recorder logging to ``log_path`` has received each of ``topics``.

        Commands sent before the recorder matched the node's state publishers would act on
        a shaft the log never saw. Graph presence is not enough on a loaded host: endpoint
        matching can lag it by a second, so this waits for the recorder's own
        'first message on <topic>' lines.
        """
        for topic in topics:
            self.wait_for(lambda t=topic: f'first message on {t}\n' in
                          pathlib.Path(log_path).read_text(), timeout,
                          f'the recorder to receive {topic}')

    def call(self, srv_type, name, request, timeout=10.0):
        """Call a service and return its response."""
        client = self.node.create_client(srv_type, name)
        self.wait_for(client.service_is_ready, timeout, f'service {name}')
        future = client.call_async(request)
        self.wait_for(future.done, timeout, f'a response from {name}')
        return future.result()


def stamp_s(msg):
    """Return a message's header stamp in seconds."""
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def closing_counts(node_log):
    """
    Return ({topic: messages published}, plant records lost) from actuator_node's log.

    Its closing line: ``actuator_node: published /commands 1, /joint_states 2860, ...;
    plant lost 0 records``.
    """
    line = re.search(r'published (.*); plant lost (\d+) records', node_log)
    counts = {t: int(n) for t, n in (item.rsplit(' ', 1) for item in line.group(1).split(', '))}
    return counts, int(line.group(2))


def mcap_message_counts(path):
    """Return {topic: messages} of an MCAP file, from mcap's own reader, without decoding."""
    from mcap.reader import make_reader

    counts = {}
    with open(path, 'rb') as f:
        for _, channel, _ in make_reader(f).iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts


def closing_refusals(node_log):
    """Return {topic: publishes the middleware refused} from actuator_node's closing line."""
    line = re.search(r'refused by the middleware: ([^;\n]*)', node_log)
    return {t: int(n) for t, n in (item.rsplit(' ', 1) for item in line.group(1).split(', '))} \
        if line else {}


#: The plant's default ``max_catchup_ticks`` (actuator_node declares the same): a plant that
#: falls this many ticks behind its wall-clock deadlines drops them (plant/process.py).
MAX_CATCHUP_TICKS = PlantSpec.max_catchup_ticks


def starved_windows(windows, max_catchup_ticks=MAX_CATCHUP_TICKS):
    """
    Return the simulation times of the /diagnostics windows the host starved the plant in.

    ``windows`` are /diagnostics values (dicts). The plant measures its own compute time
    per tick, as wall time: whatever the host took from it (another process, another
    guest on the hypervisor) is in it. A window is starved where a hundredth of its ticks
    took longer to compute than a tick lasts (plant load p99 >= 1: the plant falls behind
    whatever the node does), or where one tick took longer than the catch-up allowance
    (the plant was not run for that long). Ticks dropped in such a window, or in the one
    after it (a drop is counted when the plant notices), are the host's; anywhere else
    they are ours.
    """
    return [float(v['simulation_time_s']) for v in windows
            if float(v['plant_load_p99']) >= 1.0
            or float(v['plant_load_max']) >= max_catchup_ticks]


def assert_drops_only_where_starved(windows, max_catchup_ticks=MAX_CATCHUP_TICKS):
    """
    Assert that the node dropped no tick outside the windows the host starved the plant in.

    On a host that gives the plant its CPU this is "no tick dropped"; on a loaded shared
    machine it still fails for a drop the plant's own load does not explain. Windows with
    drops that are explained are returned, for a test that checks more where none were.
    """
    starved = starved_windows(windows, max_catchup_ticks)
    unexplained = [(v['simulation_time_s'], v['dropped_ticks_window'], v['plant_load_p99'],
                    v['plant_load_max']) for v in windows
                   if int(v['dropped_ticks_window']) > 0
                   and not any(0.0 <= float(v['simulation_time_s']) - s
                               <= 1.5 * DIAGNOSTICS_PERIOD_S for s in starved)]
    assert not unexplained, ('ticks dropped in windows whose plant load does not explain '
                             f'them (time, dropped, load p99, max): {unexplained}')
    explained = [v['simulation_time_s'] for v in windows if int(v['dropped_ticks_window']) > 0]
    if explained:  # passed, but say so: the zero-drop check could not be made there
        warnings.warn(f'the host starved the plant: ticks dropped in the windows ending at '
                      f'{", ".join(explained)} s of simulation time (plant load p99 >= 1)')
    return explained
