"""
The node as people use it: actuator_node, recorder_node and the example controller, 60 s.

For each config (``config/actuator.yaml``, or those given) and each preset (every shipped
preset through ``-p preset:=NAME``, or those of ``--presets``; ``--presets ''`` runs each
config as it is): start the recorder
(default topics), the node with a 2 kg hung load, and ``examples/position_controller.py``
stepping through a setpoint sequence; stop all after DURATION seconds of wall time; read
the recorded MCAP and print:

- the real-time factor over the run (joint_states stamps against their reception times)
  and the plant's worst 1 s window (its ``/diagnostics``);
- dropped ticks and overruns (ticks the plant computed past their due time);
- the longest gap between consecutive joint_states stamps;
- the plant's load, its compute time per tick over the tick (``plant_load_*`` of
  ``/diagnostics``): the median over the 1 s windows of their p50 and p99, and the max;
- the node's publish latency (wall publish time minus the tick's due time), p50 / p99 /
  max over the run (its last ``/diagnostics``) and the worst 1 s window's p99, the
  longest single publish call and its topic (a stall inside DDS shows there), and the
  delivery latency to the recorder (reception minus due time) from the log itself, with
  the clock origin each dropped tick moves on (``delivery_latency_ms``);
- with ``integrator.overload_step`` set, the ticks the plant ran at it (a host too
  slow for the step: plant/governor.py);
- where the latency went: the 1 s windows whose publish latency p99 is past the 2 ms
  target, put down to the plant (it committed those ticks late: its part of the latency,
  ``publish_latency_plant_p99_ms``, is past the target too), with the count of those in
  which the host held the plant process (a tick of 5 ticks or more), or else to the ROS
  side (``late_window_causes``);
- messages recorded against those published (the node's count at exit) from the
  recorder's first tick on: state topics are volatile, so ticks before the recorder
  matched are not its loss; ``commands`` is transient-local and complete;
- the host's speed just before and after the run: pmn_pt's bare tick in this process
  (600 Hz, the 20 kHz trace, best of 5 x 40 ticks). On these shared machines it moves by
  a factor of two within minutes, so a run's figures say little without it.

Usage::

    python benchmarks/node_scenario.py [CONFIG.yaml ...] [--presets a,b] [--duration 60]
                                       [--burn] [--log recorder|node] [--keep DIR]

``--burn`` adds a CPU burner pinned to core 1 for the whole run (figures only);
``-p NAME:=VALUE`` passes a further parameter to actuator_node. ``--log node`` runs no
recorder: the node writes the log itself (``log.output``), and the figures that name the
recorder are then the node's log's (its log time is the publish's wall time).
"""

import argparse
import contextlib
import math
import os
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'test'))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))

from ros_helpers import BIN, REPO, closing_counts, ros_env, stop  # noqa: E402

from hybrid_actuator_sim.logs.reader import read_messages  # noqa: E402
from hybrid_actuator_sim.model import load_preset  # noqa: E402
from hybrid_actuator_sim.model.parameters import preset_names  # noqa: E402
from hybrid_actuator_sim.simulator import ActuatorSimulator  # noqa: E402

SEQUENCE = '[0.02, 0.045, 0.01, 0.03, 0.05, 0.015, 0.04, 0.025, 0.055, 0.01, 0.035, 0.02]'
DWELL_S = 5.0
TICK_S = 1e-3  # every shipped config publishes at 1 kHz
STATE_TOPICS = ('/joint_states', '/valves', '/commands', '/pressure/chamber',
                '/pressure/manifold', '/pressure/return', '/pressure/accumulator', '/trace')


def host_tick_ms(rounds=5, ticks=40):
    """Return pmn_pt's bare 1 ms tick [ms] here: the host's speed now (best of rounds)."""
    sim = ActuatorSimulator(load_preset('pmn_pt'), trace_rate_hz=20000.0)
    sim.apply_commands(frequency_hz=600.0, amplitude=1.0)
    for _ in range(20):
        sim.tick()
    best = math.inf
    for _ in range(rounds):
        tic = time.perf_counter()
        for _ in range(ticks):
            sim.tick()
        best = min(best, (time.perf_counter() - tic) / ticks)
    return best * 1e3


def _start(cmd, log):
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=ros_env(),
                            cwd=REPO, start_new_session=True)


def run_name(config, preset=None):
    """Return the name of a run's files: its preset's (``-p preset:=``), else its config's."""
    return preset or os.path.splitext(os.path.basename(config))[0]


def run(config, duration, folder, node_args=(), name=None, writer='recorder',
        recorder_args=()):
    """
    Run the scenario for one config; return the MCAP path, the node's log text, CPU shares.

    ``writer``: 'recorder' (recorder_node writes the MCAP) or 'node' (log.output).
    ``recorder_args``: further recorder_node arguments (``-p name:=value``).
    """
    name = run_name(config, name)
    mcap = os.path.join(folder, f'{name}.mcap')
    logs = {k: open(os.path.join(folder, f'{name}.{k}.log'), 'wb')
            for k in ('recorder', 'node', 'controller')}
    procs = []
    try:
        if writer == 'recorder':
            procs.append(_start([os.path.join(BIN, 'recorder_node'), '--ros-args', '-p',
                                 f'output:={mcap}', *recorder_args], logs['recorder']))
            time.sleep(2.0)  # the recorder's subscriptions first, so it holds every command
        else:
            procs.append(None)
            node_args = [*node_args, '-p', f'log.output:={mcap}']
        procs.append(_start([os.path.join(BIN, 'actuator_node'), '--ros-args',
                             '--params-file', config, '-p', 'load.mass:=2.0',
                             *node_args], logs['node']))
        time.sleep(2.0)
        procs.append(_start([sys.executable, os.path.join(REPO, 'examples',
                                                          'position_controller.py'),
                             '--ros-args', '-p', f'sequence:={SEQUENCE}', '-p',
                             f'dwell:={DWELL_S}'], logs['controller']))
        time.sleep(duration)
        cpu = _cpu_shares(procs, duration)
    finally:
        codes = []
        for proc in reversed(procs):  # controller, node (its counts), recorder last
            time.sleep(0.5)
            codes.append(stop(proc, 20.0, signal.SIGTERM) if proc is not None else 0)
        for fh in logs.values():
            fh.close()
    if any(codes):
        with open(os.path.join(folder, f'{name}.recorder.log'), encoding='utf-8') as fh:
            tail = fh.read()[-600:]
        cpu += f'; exit codes controller/node/recorder {codes}; recorder log ends: {tail!r}'
    with open(os.path.join(folder, f'{name}.node.log'), encoding='utf-8') as fh:
        return mcap, fh.read(), cpu


def _cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as fh:
        fields = fh.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _cpu_shares(procs, duration):
    """Return 'name x.xx cores' over the run for the recorder, node, plant, controller."""
    recorder, node, controller = (p and p.pid for p in procs)
    children = subprocess.run(['pgrep', '-P', str(node)], capture_output=True,
                              text=True).stdout.split()
    named = (('recorder', recorder), ('node', node),
             ('plant', int(children[0]) if children else None), ('controller', controller))
    return ', '.join(f'{n} {_cpu_seconds(pid) / duration:.2f}' if pid and
                     os.path.exists(f'/proc/{pid}') else f'{n} (not running)'
                     for n, pid in named)


def delivery_latency_ms(stamps, received, diag_times, origins):
    """
    Return each message's reception minus its tick's due time [ms].

    A tick is due at the plant's wall-clock origin plus its stamp, and a dropped tick moves
    that origin on (``/diagnostics`` carries it each second, at ``diag_times``). A message
    received between two of them has the origin of one or the other; it is the later one
    if the tick was due by then (a tick is never published before it is due). Two drops
    within one second leave the first one's window an upper bound.
    """
    diag_times, origins = np.asarray(diag_times), np.asarray(origins)
    i = np.clip(np.searchsorted(diag_times, received), 0, len(origins) - 1)
    before, after = origins[np.maximum(i - 1, 0)], origins[i]
    due = np.where(after + stamps <= received, after + stamps, before + stamps)
    return (received - due) * 1e3


#: The issue's target for a window's publish latency p99 [ms].
LATENCY_P99_TARGET_MS = 2.0
#: A tick computed in this many ticks or more is a stall of the plant process (the host).
PLANT_STALL_TICKS = 5.0


def late_window_causes(diags):
    """
    Return the counts (late windows, the plant's, of those with a stall, the ROS side's).

    A window is late when its publish latency p99 is past LATENCY_P99_TARGET_MS. It is the
    plant's when the plant's own part (commit minus due, ``publish_latency_plant_p99_ms``)
    is past the target too: the plant computed past its deadlines, and with a tick of
    PLANT_STALL_TICKS or more the host held it (a stall). Else the ROS side's: the plant
    committed in time and the publish came late. Logs of nodes before 2026-12-25 lack the
    split: None.
    """
    if diags and 'publish_latency_plant_p99_ms' not in diags[-1]:
        return None
    late = [d for d in diags if float(d['publish_latency_p99_ms']) > LATENCY_P99_TARGET_MS]
    plant = [d for d in late
             if float(d['publish_latency_plant_p99_ms']) > LATENCY_P99_TARGET_MS]
    stalled = [d for d in plant if float(d['plant_load_max']) >= PLANT_STALL_TICKS]
    return len(late), len(plant), len(stalled), len(late) - len(plant)


def analyse(mcap, node_log, mono_to_real, writer='recorder'):
    """Return the figures of the module text, as printable lines (``writer``: of the log)."""
    who = 'the recorder' if writer == 'recorder' else "the node's log"
    stamps, received, diags, diag_times, counts, first_tick = [], [], [], [], {}, {}
    for topic, log_ns, _, msg in read_messages(mcap):
        counts[topic] = counts.get(topic, 0) + 1
        if topic in STATE_TOPICS and topic not in first_tick:
            t = msg.data[0] if topic == '/trace' else \
                msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            first_tick[topic] = int(t / TICK_S + 1e-6) + (topic == '/trace')
        if topic == '/joint_states':
            stamps.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
            received.append(log_ns * 1e-9)
        elif topic == '/diagnostics':
            values = {kv.key: kv.value for kv in msg.status[0].values}
            if 'real_time_factor' in values:
                diags.append(values)
                diag_times.append(log_ns * 1e-9)
    stamps, received = np.array(stamps), np.array(received)
    rtf = (stamps[-1] - stamps[0]) / (received[-1] - received[0])
    windows = [float(d['real_time_factor']) for d in diags[1:]]
    load = {q: [float(d[f'plant_load_{q}']) for d in diags[1:]] for q in ('p50', 'p99', 'max')}
    last = diags[-1]
    p50, p99, top = (float(last[f'publish_latency_run_{k}_ms']) for k in ('p50', 'p99', 'max'))
    worst_p99 = max(float(d['publish_latency_p99_ms']) for d in diags)
    calls = [(float(d['publish_call_max_ms']), d['publish_call_max_topic'])
             for d in diags if 'publish_call_max_ms' in d]  # logs of older nodes lack it
    slowest = max(calls, default=(math.nan, 'not reported'))
    delivery = delivery_latency_ms(stamps, received, diag_times,
                                   [float(d['wall_clock_origin_s']) + mono_to_real
                                    for d in diags])
    published, lost = closing_counts(node_log)
    lines = [f'  real-time factor over the run {rtf:.4f}; plant, worst 1 s window '
             f'{min(windows):.3f} (of {len(windows)})',
             f'  dropped ticks {last["dropped_ticks"]}, overruns {last["overruns"]}, ring '
             f'lost {lost}',
             f'  longest gap between joint_states stamps {np.diff(stamps).max() * 1e3:.3f} ms',
             f'  plant load (compute per tick / tick), median of 1 s windows: p50 '
             f'{np.median(load["p50"]):.3f}, p99 {np.median(load["p99"]):.3f}; max '
             f'{max(load["max"]):.3f}',
             f'  publish latency over the run p50 {p50:.1f} ms, p99 {p99:.1f} ms, max '
             f'{top:.3f} ms; worst 1 s window p99 {worst_p99:.3f} ms; longest publish call '
             f'{slowest[0]:.1f} ms ({slowest[1]})',
             f'  delivery latency to {who} p50 {np.percentile(delivery, 50):.3f} ms, '
             f'p99 {np.percentile(delivery, 99):.3f} ms, max {delivery.max():.3f} ms'
             + (' (with dropped ticks: an upper bound in a second of two drops or more)'
                if float(last['dropped_ticks']) else '')]
    causes = late_window_causes(diags[1:])
    if causes:
        late, plant, stalled, ros = causes
        lines.append(f'  windows with latency p99 over {LATENCY_P99_TARGET_MS:g} ms: {late} of '
                     f'{len(diags) - 1}; the plant late in {plant} ({stalled} with a stall '
                     f'of the plant process, a tick of {PLANT_STALL_TICKS:g} ticks or more), '
                     f'the ROS side in {ros}')
    if float(last.get('overload_step_s', '0')):  # logs of older nodes lack it
        lines.append(f'  overload step {last["overload_step_s"]} s: '
                     f'{last["overload_ticks"]} ticks at it '
                     f'({int(last["overload_ticks"]) / int(last["ticks"]):.1%} of the run)')
    # State topics are volatile: the recorder holds every tick from its first (its match).
    # commands is transient-local: all of it.
    expected = {t: published[t] - (first_tick[t] - 1 if t != '/commands' else 0)
                for t in STATE_TOPICS if t in published and t in first_tick}
    lines.append(f'  recorded / expected from {who}\'s first tick (published): ' + ', '.join(
        f'{t} {counts.get(t, 0)}/{n} ({published[t]})' for t, n in expected.items()))
    lines.append(f'  messages lost by {who}: '
                 f'{sum(n - counts.get(t, 0) for t, n in expected.items())}')
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('configs', nargs='*')
    parser.add_argument('--presets', default=None,
                        help="comma-separated presets (default: every shipped preset; '' for "
                        'the configs as they are)')
    parser.add_argument('--duration', type=float, default=60.0)
    parser.add_argument('--burn', action='store_true')
    parser.add_argument('--log', choices=('recorder', 'node'), default='recorder',
                        help='who writes the MCAP: recorder_node, or the node (log.output)')
    parser.add_argument('-p', dest='node_params', action='append', default=[],
                        metavar='NAME:=VALUE', help='a further actuator_node parameter')
    parser.add_argument('--keep', metavar='DIR', default=None,
                        help='write the logs into DIR and keep them (default: a temporary '
                        'folder, removed)')
    parser.add_argument('-r', dest='recorder_params', action='append', default=[],
                        metavar='NAME:=VALUE', help='a further recorder_node parameter '
                        '(-r realtime_priority:=8)')
    args = parser.parse_args()
    # A SIGTERM (a timeout, a kill) runs the finally blocks too, so no node is left behind.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    configs = args.configs or [os.path.join(REPO, 'config', 'actuator.yaml')]
    missing = [c for c in configs if not os.path.isfile(c)]
    if missing:  # before a minute of running nodes for nothing
        parser.error(f'config {", ".join(missing)}: no such file (the shipped ones are in '
                     f'{os.path.join(REPO, "config")})')
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
    presets = preset_names() if args.presets is None else \
        [p for p in args.presets.split(',') if p]
    mono_to_real = time.time() - time.monotonic()
    burner = None
    if args.burn:
        burner = subprocess.Popen([sys.executable, '-c', 'import os; os.sched_setaffinity(0, '
                                   '{1}); exec("while True: pass")'])
    print(f'node_scenario: actuator_node + '
          f'{"recorder_node" if args.log == "recorder" else "its own log (log.output)"} + '
          f'position_controller (2 kg, '
          f'{SEQUENCE.count(",") + 1} setpoints, {DWELL_S:g} s each), {args.duration:g} s '
          f'wall each, {os.cpu_count()} cores{", CPU burner on core 1" if burner else ""}')
    try:
        with (contextlib.nullcontext(args.keep) if args.keep else
              tempfile.TemporaryDirectory()) as folder:
            runs = [(config, preset) for config in configs for preset in presets or [None]]
            kept = [os.path.join(folder, f'{run_name(c, preset)}.mcap') for c, preset in runs]
            if args.keep and any(map(os.path.exists, kept)):  # the recorder never overwrites
                parser.error(f'--keep {args.keep}: it holds '
                             f'{next(filter(os.path.exists, kept))} already; use another folder')
            for config, preset in runs:
                label = os.path.basename(config) + (f' preset:={preset}' if preset else '')
                extra = [f'preset:={preset}'] if preset else []
                before = host_tick_ms()
                mcap, node_log, cpu = run(
                    config, args.duration, folder,
                    [a for p in extra + args.node_params for a in ('-p', p)],
                    name=preset, writer=args.log,
                    recorder_args=[a for p in args.recorder_params for a in ('-p', p)])
                after = host_tick_ms()
                print(f'{label}: cores used: {cpu}')
                print(f'  host: pmn_pt\'s bare tick {before:.3f} ms before the run, '
                      f'{after:.3f} ms after')
                try:
                    lines = analyse(mcap, node_log, mono_to_real, args.log)
                except Exception as exc:  # one unreadable run must not end the others
                    lines = [f'  cannot analyse the run ({exc!r}); the node log ends:',
                             *('    ' + line for line in node_log.splitlines()[-8:])]
                for line in lines:
                    print(line, flush=True)
    finally:
        if burner is not None:
            burner.kill()
    return 0


if __name__ == '__main__':
    sys.exit(main())
