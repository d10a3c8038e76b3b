"""
The plant in its own process: commands at tick boundaries, stalls, crashes, sim clock.

The plant-level tests drive a PlantProcess directly (no ROS); the node-level ones run the
real actuator_node (or test/stalling_node.py) as a subprocess and talk to it over ROS.
"""

import math
import os
import signal
import struct
import subprocess
import sys
import time
import warnings

import numpy as np
import pytest

from hybrid_actuator_sim.model import load_preset
from hybrid_actuator_sim.plant import PlantProcess, PlantSpec
from hybrid_actuator_sim.plant.priority import CPU_LATENCY_DEVICE, hold_cpus_awake
from hybrid_actuator_sim.simulator import ActuatorSimulator, COMMAND_FIELDS, OUTPUT_FIELDS

#: The tests that start a node, or whose checks keep time (ticks on their deadlines, none
#: dropped): they run alone, never beside a parallel test (scripts/test.sh). The others
#: start plants too, but check what a process does (takes, refuses, exits, holds open, waits
#: for its reader on a sim clock), and run in the parallel pass.
keeps_time = pytest.mark.wall_clock
TICK_S = 1e-3
START = dict(frequency_hz=0.0, amplitude=0.0, external_force_n=0.0, load_mass_kg=0.0,
             return_valve=0.0, direction=1.0)
SLEEP_OVERSHOOT_S = 2e-3  # how late a sleeping plant may wake on a busy 2-core machine


def _collect(plant, seconds, act=None, at_least=0):
    """
    Take records for ``seconds`` of wall time; call ``act()`` once, halfway.

    With ``at_least``, go on until that many records came, for up to 30 s more: a plant
    process still starting beside a busy suite may commit its first tick late.
    """
    now = time.monotonic()
    chunks, end, half, limit = [], now + seconds, now + seconds / 2, now + seconds + 30.0
    acted, taken = None, 0
    while time.monotonic() < end or (taken < at_least and time.monotonic() < limit):
        plant.wait(0.05)
        chunks.append(plant.take())
        taken += len(chunks[-1])
        if act is not None and acted is None and time.monotonic() > half:
            acted = act()
    chunks.append(plant.take())
    return np.vstack(chunks), acted


@pytest.fixture
def plant():
    p = PlantProcess(PlantSpec(load_preset('pmn_pt'), tick_s=TICK_S, commands=START))
    yield p
    p.close()


@keeps_time
def test_a_command_applies_at_the_first_tick_boundary_after_it_arrives(plant):
    """
    Check the tick that first carries a command against the wall times of the write.

    The plant takes the command block when it starts a tick, after it committed the tick
    before: at that tick's due time, or later when it ran late (an overrun), or later still
    when the host did not run it in between. So the first record carrying the new command
    is tick k with:
    - tick k computed after the write began: its compute ended (its commit less its
      compute time) after that, else it could not have taken the command;
    - tick k-1 started (after tick k-2's commit) before the write ended: else k-1 would
      have started after the write, and carried it;
    - tick k-1 was due no later than one tick after the write: a due time is at most one
      tick after the tick's start, as a commit is never before its due time.
    """
    plant.start()

    def command():
        before = time.monotonic()
        plant.command(frequency_hz=600.0, amplitude=1.0)
        return before, time.monotonic()

    records, (before, after) = _collect(plant, 1.0, command)
    col = plant.facts.layout.column
    assert plant.lost == 0
    ticks = records[:, col('tick')]
    assert np.array_equal(ticks, np.arange(ticks[0], ticks[0] + len(ticks)))  # every tick
    k = np.argmax(records[:, col('command_sequence')] > 0)
    assert k >= 2
    commit = records[:, col('commit_wall')]
    # Not commit[k - 1] >= before: on a shared host the plant can be held between a commit
    # and the next tick's start, and took the command 4 ms after commit[k - 1] once.
    assert commit[k] - records[k, col('compute_s')] >= before
    assert commit[k - 2] <= after + SLEEP_OVERSHOOT_S  # tick k-1 started before the write
    assert records[k - 1, col('due_wall')] <= after + TICK_S + SLEEP_OVERSHOOT_S
    commands = records[k, plant.facts.layout.slice('commands')]
    assert dict(zip(COMMAND_FIELDS, commands))['frequency_hz'] == 600.0
    assert records[k - 1, plant.facts.layout.slice('commands')][0] == 0.0
    # The plant's compute time per tick (its load, in /diagnostics) is measured inside the
    # tick: after the commit before it and before its own, on another clock call.
    compute = records[1:, col('compute_s')]
    assert np.all(compute > 0.0)
    assert np.all(compute <= np.diff(records[:, col('commit_wall')]) + 1e-6)


@keeps_time
def test_a_node_that_does_not_read_loses_no_plant_time():
    """
    Check that the plant keeps its deadlines while nobody reads.

    Nobody takes records for 1.5 s (a stalled ROS side): the plant keeps its deadlines,
    and every record is still in the ring, due one tick apart, with simulation time
    advancing exactly as the wall clock. The host itself may pause the plant on a shared
    machine: with a catch-up allowance of 1 s such a pause is overrun and caught up, not
    dropped, so a dropped tick here can only come from the reader. 1.5 s is at least 1400
    ticks, less the ticks by which the plant's compute overran its ticks (its own measure,
    wall time: what the host took from it is in it).
    """
    plant = PlantProcess(PlantSpec(load_preset('pmn_pt'), tick_s=TICK_S, commands=START,
                                   max_catchup_ticks=1000))
    try:
        plant.start()
        time.sleep(1.5)
        committed = plant.shared.get('committed')
        records = plant.take()
        col = plant.facts.layout.column
        assert plant.lost == 0 and plant.shared.get('dropped') == 0
        assert len(records) >= committed  # from the first tick on, none lost
        assert np.array_equal(records[:, col('tick')], np.arange(1, len(records) + 1))
        # 1500 ticks were due: 100 of slack, and what its own compute overran the ticks by.
        overrun = np.maximum(records[:, col('compute_s')] - TICK_S, 0.0).sum() / TICK_S
        if overrun > 10:
            warnings.warn(f'the host starved the plant: its compute overran the ticks by '
                          f'{overrun:.0f} ticks in all ({len(records)} ticks in 1.5 s)')
        assert len(records) >= 1400 - overrun
        due = records[:, col('due_wall')]
        t = records[:, col('t')]
        assert np.allclose(np.diff(due), TICK_S, atol=1e-9)
        assert np.allclose(due - t, due[0] - t[0], atol=1e-9)  # sim time = wall - origin
    finally:
        plant.close()


def test_a_refused_run_says_why_and_leaves_no_process():
    with pytest.raises(ValueError, match='must be a whole number of steps'):
        PlantProcess(PlantSpec(load_preset('pmn_pt'), tick_s=1.0 / 300.0, commands=START))


def test_sim_clock_waits_for_the_reader_and_matches_a_direct_run():
    """
    Check back-pressure and bit-for-bit ticks in sim mode.

    In sim mode the plant runs only as far ahead as the ring holds, and its ticks are
    those of a direct ActuatorSimulator with the same commands, to the last bit.
    """
    spec = PlantSpec(load_preset('pmn_pt'), tick_s=TICK_S, clock_mode='sim',
                     ring_duration_s=0.05, commands=dict(START, frequency_hz=600.0,
                                                         amplitude=1.0))
    plant = PlantProcess(spec)
    try:
        plant.start()
        time.sleep(0.5)  # far longer than 50 ticks take
        assert plant.shared.get('committed') == plant.facts.capacity  # waiting for us
        records = np.vstack([plant.take() for _ in range(40) if plant.wait(1.0)])
    finally:
        plant.close()
    assert plant.lost == 0
    sim = ActuatorSimulator(spec.params, tick_s=TICK_S)
    sim.apply_commands(**spec.commands)
    x = plant.facts.layout.slice('outputs').start + OUTPUT_FIELDS.index('shaft_position')
    direct = []
    for _ in range(len(records)):
        sim.tick()
        direct.append(sim.outputs().shaft_position)
    assert np.array_equal(records[:, x], direct)
    assert records[-1, x] > 1e-3  # it pumped


def test_a_plant_whose_parent_is_killed_exits():
    """The plant dies with its parent even after SIGKILL (no orphan is left)."""
    code = ('import sys, time; from hybrid_actuator_sim.model import load_preset;'
            'from hybrid_actuator_sim.plant import PlantProcess, PlantSpec;'
            'p = PlantProcess(PlantSpec(load_preset("pmn_pt"), commands=%r)); p.start();'
            'print(p.pid, flush=True); time.sleep(60)' % START)
    parent = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE, text=True)
    try:
        plant_pid = int(parent.stdout.readline())
        assert _running(plant_pid)
        parent.kill()
        parent.wait(5)
        assert _gone_within(plant_pid, 5.0)
    finally:
        parent.kill()
        parent.wait(5)


def test_a_spare_plant_is_taken_once_and_else_exits_quietly_with_its_parent():
    """
    The plant process actuator_node starts before its imports (plant/launch.py).

    The first PlantProcess takes the spare (the same process runs the plant); the second
    starts its own. A spare nobody takes reads end of file when its parent exits, and exits
    without a word: a node that refuses its params file prints one line, not a traceback.
    """
    code = ('from hybrid_actuator_sim.model import load_preset;'
            'from hybrid_actuator_sim.plant import PlantProcess, PlantSpec, launch;'
            'launch.start_spare(); spare = launch._spare[0].pid;'
            'spec = PlantSpec(load_preset("pmn_pt"), commands=%r);'
            'first, second = PlantProcess(spec), PlantProcess(spec);'
            'print(spare == first.pid, spare != second.pid); first.close(); second.close()'
            % START)
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ['True', 'True']
    untaken = ('import sys; from hybrid_actuator_sim.plant import launch;'
               'launch.start_spare(); print(launch._spare[0].pid, flush=True); sys.exit(2)')
    # run() returns once the spare too has closed the stderr it inherited: it has exited.
    done = subprocess.run([sys.executable, '-c', untaken], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 2 and done.stderr == ''
    assert _gone_within(int(done.stdout), 5.0)


@pytest.mark.parametrize('priority', [0, 10])
def test_a_real_time_plant_keeps_the_cpus_out_of_deep_idle(priority):
    """
    With ``realtime_priority`` the plant holds Linux's PM QoS request open while it runs.

    /dev/cpu_dma_latency with 0 written keeps idle CPUs polling, not halting: a plant that
    sleeps part of each tick otherwise computes the next 10-30 % slower (a cold core). The
    request lasts while the descriptor is open, so the plant's open files show it; without
    the priority there is none, and where the device is refused the plant says why.
    """
    spec = PlantSpec(load_preset('pmn_pt'), tick_s=TICK_S, commands=START,
                     realtime_priority=priority)
    plant = PlantProcess(spec)
    try:
        held = [os.readlink(f'/proc/{plant.pid}/fd/{fd}')
                for fd in os.listdir(f'/proc/{plant.pid}/fd')]
        permitted = os.access(CPU_LATENCY_DEVICE, os.W_OK)
        assert (CPU_LATENCY_DEVICE in held) == (priority > 0 and permitted)
        if priority and not permitted:
            assert CPU_LATENCY_DEVICE in plant.facts.priority_note
    finally:
        plant.stop()
        plant.close()


def test_the_cpu_latency_request_names_a_device_it_cannot_open(tmp_path):
    fd, note = hold_cpus_awake(str(tmp_path / 'missing' / 'cpu_dma_latency'))
    assert fd is None and 'missing/cpu_dma_latency' in note
    target = tmp_path / 'latency'
    target.write_bytes(b'')
    fd, note = hold_cpus_awake(str(target))
    os.close(fd)
    assert note == '' and target.read_bytes() == struct.pack('i', 0)  # int32 microseconds


def _running(pid):
    """Return whether ``pid`` runs (exists and is not a zombie)."""
    try:
        with open(f'/proc/{pid}/stat') as f:
            return f.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def _gone_within(pid, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if not _running(pid):
            return True
        time.sleep(0.05)
    return False


# --- through ROS ------------------------------------------------------------------------
rclpy = pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from ros_helpers import (BIN, NODE_CONFIG as CONFIG, REPO, Probe,  # noqa: E402
                         assert_drops_only_where_starved, closing_counts,
                         node_config_params, running, stamp_s, starved_windows)
from hybrid_actuator_sim.nodes._topics import COMMANDS_QOS, STATE_TOPICS  # noqa: E402

NODE = os.path.join(BIN, 'actuator_node')
STALLING_NODE = [sys.executable, os.path.join(REPO, 'test', 'stalling_node.py')]


@pytest.fixture
def probe():
    p = Probe('plant_probe')
    p.record('joint_states', JointState)
    p.record('commands', JointState)
    p.record('/diagnostics', DiagnosticArray)
    yield p
    p.close()


def _diagnostics(probe):
    return [({kv.key: kv.value for kv in m.status[0].values}, m.status[0])
            for _, m in probe.received['/diagnostics']]


def _wait_running(probe):
    probe.wait_for(lambda: len(_diagnostics(probe)) >= 1 and
                   'plant_pid' in _diagnostics(probe)[-1][0], 30.0, 'the first /diagnostics')
    return int(_diagnostics(probe)[-1][0]['plant_pid'])


@keeps_time
@pytest.mark.ros
def test_node_command_applies_at_the_first_tick_after_it_is_published(probe, tmp_path):
    """
    Check, through ROS, that a command applies at the first tick after its publish.

    The ``commands`` stamp T is the end of the tick that applied the command: a later tick
    than any the probe had received when it published. In wall time the tick started at
    origin + T - tick, with the origin the node reports for T's /diagnostics window. That
    start is after the publish, and within the transport time plus one tick of it: 50 ms,
    or the node's own worst publish latency in that window where the host made it longer
    (the host that delays the node's messages out delays ours in). Where the plant dropped
    ticks in that window its origin moved on within it, and only the order is checked.
    """
    with running(NODE, '--params-file', CONFIG, '-p', 'trace.rate:=0.0',
                 log_path=tmp_path / 'node.log'):
        _wait_running(probe)
        probe.wait_for_subscribers('drive/frequency', Float64, timeout=30.0)
        probe.spin(0.5)
        seen = stamp_s(probe.received['joint_states'][-1][1])
        published = time.monotonic()
        probe.publish('drive/frequency', Float64(data=300.0))
        probe.wait_for(lambda: any(m.position[0] == 300.0 for _, m in
                                   probe.received['commands']), 10.0, 'the command applied')
        applied = stamp_s(next(m for _, m in probe.received['commands']
                               if m.position[0] == 300.0))
        probe.wait_for(lambda: float(_diagnostics(probe)[-1][0].get('simulation_time_s', 0.0))
                       >= applied, 10.0, "the applying tick's /diagnostics window")
    assert applied > seen
    window = next(v for v, _ in _diagnostics(probe)
                  if float(v.get('simulation_time_s', 0.0)) >= applied)
    assert_drops_only_where_starved([window])
    if window['dropped_ticks_window'] == '0':
        tick_start = float(window['wall_clock_origin_s']) + applied - TICK_S
        transport = max(0.05, float(window['publish_latency_max_ms']) * 1e-3)
        assert published - SLEEP_OVERSHOOT_S <= tick_start <= published + transport + TICK_S
    # The plant's load quantiles are in order.
    p50, p99, top = (float(window[f'plant_load_{q}']) for q in ('p50', 'p99', 'max'))
    assert 0.0 < p50 <= p99 <= top


@keeps_time
@pytest.mark.ros
@pytest.mark.parametrize('kind', ['sleep', 'gil'])
def test_a_stalled_node_process_loses_no_plant_tick(probe, tmp_path, kind):
    """
    Check that a stalled node process delays messages but loses no tick.

    A callback stalls the node process for 200 ms at 2 s. The plant runs on: the node
    publishes every tick on every state topic (its closing counts, all equal, none lost
    from the plant's ring), none is dropped but where the host starved the plant (its own
    load says so: ``starved_windows``), the probe receives them in order, and the ticks of
    the stall arrive late (the GIL case) with the latency reported. The probe's own count
    is not the node's: on a loaded host a Python probe lags its 1 kHz stream by more than
    the 1 s of history and loses the oldest (CI, 2026-12-21).
    """
    with running(STALLING_NODE, '--params-file', CONFIG, '-p', f'stall.kind:={kind}',
                 log_path=tmp_path / 'node.log'):
        _wait_running(probe)
        probe.wait_for(lambda: stamp_s(probe.received['joint_states'][-1][1]) > 4.0, 30.0,
                       '4 s of simulation')
        probe.spin(1.2)
    steps = np.diff([stamp_s(m) for _, m in probe.received['joint_states']]) / TICK_S
    assert np.all(steps >= 1.0 - 1e-6) and np.allclose(steps, np.round(steps))  # in order
    log = (tmp_path / 'node.log').read_text()
    counts, plant_lost = closing_counts(log)
    assert plant_lost == 0
    assert {counts[f'/{t}'] for t in STATE_TOPICS} == {max(counts.values())}  # every tick
    values = [v for v, _ in _diagnostics(probe) if 'dropped_ticks' in v]
    assert values[-1]['lost_messages'] == '0'
    assert counts['/joint_states'] >= int(values[-1]['ticks'])
    assert_drops_only_where_starved(values)  # none on a host that runs the plant in time
    worst = max(float(v['publish_latency_max_ms']) for v in values)
    assert 'stalling' in log
    if kind == 'gil':
        assert worst >= 150.0  # the stall's ticks went out late, and it says so
        # ... and says whose: the ROS side's, not the plant's, which committed on time.
        window = max(values, key=lambda v: float(v['publish_latency_max_ms']))
        assert float(window['publish_latency_ros_max_ms']) >= 150.0
        if not starved_windows([window]):
            assert float(window['publish_latency_plant_max_ms']) < 100.0
    else:  # the executor stalled, not the publisher thread: no publish call waited
        assert max(float(v['publish_call_max_ms']) for v in values) < 100.0
    assert {v['publish_call_max_topic'] for v in values} <= {
        f'/{t}' for t in STATE_TOPICS} | {'/commands', '/faults', 'none'}


@keeps_time
@pytest.mark.ros
def test_kill_9_of_the_node_leaves_no_plant_process(probe, tmp_path):
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log') as proc:
        plant_pid = _wait_running(probe)
        assert _running(plant_pid)
        proc.send_signal(signal.SIGKILL)
        proc.wait(5)
        assert _gone_within(plant_pid, 5.0)


@keeps_time
@pytest.mark.ros
def test_a_plant_crash_is_an_error_and_a_nonzero_exit(probe, tmp_path):
    with running(NODE, '--params-file', CONFIG, log_path=tmp_path / 'node.log') as proc:
        plant_pid = _wait_running(probe)
        os.kill(plant_pid, signal.SIGKILL)
        probe.wait_for(lambda: _diagnostics(probe)[-1][1].level == DiagnosticStatus.ERROR,
                       10.0, 'an ERROR /diagnostics')
        assert proc.wait(10) == 1
    status = _diagnostics(probe)[-1][1]
    assert 'plant process exited unexpectedly (exit code -9)' in status.message


def _below_rating(values):
    """Return whether a /diagnostics window's pressure peaks stay at its reported rating."""
    rating = float(values['pressure_rating_pa'])
    return all(float(value) <= rating for key, value in values.items()
               if key.startswith('peak_') and key.endswith('_pa'))


def _coarse_window(probe):
    """
    Return the first /diagnostics window past 500 overload ticks, or None.

    One with no tick dropped and no pressure above the rating in it: either WARN comes
    first, and at 600 Hz the set's chamber can pass the rating in a transient (7.3 MPa
    against 6.89 seen; RK4's start from rest peaks at 7.2 MPa, with its 10.5 % air).
    """
    return next(((v, status) for v, status in _diagnostics(probe)
                 if int(v.get('overload_ticks', 0)) > 500 and v['dropped_ticks_window'] == '0'
                 and _below_rating(v)),
                None)


@keeps_time
@pytest.mark.ros
def test_a_node_on_its_overload_step_warns_keeps_every_tick_and_replays(probe, tmp_path):
    """
    Through ROS: a plant past its overload load runs coarser, says so, and replays exactly.

    ``config/terfenol_51mm_hardware.yaml`` runs 6.25 us and arms 1/120 ms. With
    ``integrator.overload_load`` at 1 % any host overloads the fine step within the first
    250 ms (test_overload_step.py has the policy). Then the node's windows report the
    step in use (120 steps a tick) beside the overload step and the ticks at it, at WARN
    with the reason. The stream goes on: every tick in order. The node's output says it
    once, and its own log too: the report's plant line, in the text and the HTML, counts
    the ticks at the step.

    Then 7 kHz, which 6.25 us resolves and 8.33 us does not (20 steps a cycle at 8 and
    6 kHz), puts the plant back on its step for as long as it holds, and 600 Hz lets the
    governor take the overload step again. ``commands`` logs each switch at its tick, so
    the log replays to the bit: the same ticks at each step, the same states (INTERFACE.md
    asks 1e-9 m). Before, the replay ran the fine step throughout.
    """
    from hybrid_actuator_sim.logs.html import write_html
    from hybrid_actuator_sim.logs.report import format_summary, load_log, summarize
    from hybrid_actuator_sim.replay import deviations, logged_run, replay, timeline
    fine, coarse = 6.25e-6, 1e-3 / 120
    log = tmp_path / 'run.mcap'
    with running(NODE, '--params-file', os.path.join(REPO, 'config',
                                                     'terfenol_51mm_hardware.yaml'),
                 '-p', 'integrator.overload_load:=0.01', '-p', 'drive.frequency:=600.0',
                 '-p', 'drive.amplitude:=1.0', '-p', f'log.output:={log}',
                 log_path=tmp_path / 'node.log'):
        _wait_running(probe)
        # A window on the overload step, and none dropped in it (the 6.25 us start can
        # drop a few ticks on a slow host before the governor's first window; that WARN
        # then says so first).
        probe.wait_for(lambda: _coarse_window(probe) is not None, 30.0,
                       'a /diagnostics window on the overload step')
        values, status = _coarse_window(probe)
        probe.wait_for_subscribers('drive/frequency', Float64, timeout=10.0)
        for frequency, step in ((7000.0, fine), (600.0, coarse)):
            probe.publish('drive/frequency', Float64(data=frequency))
            probe.wait_for(lambda: _diagnostics(probe)[-1][0]['step_s'] == f'{step:g}', 30.0,
                           f'the plant at {step:g} s after {frequency:g} Hz')
    assert status.level == DiagnosticStatus.WARN
    assert 'overload step 8.33333e-06 s' in status.message
    assert 'step 6.25e-06 s' in status.message
    assert (values['step_s'], values['substeps_per_tick']) == ('8.33333e-06', '120')
    assert values['overload_step_s'] == '8.33333e-06'
    assert abs(float(values['mass_balance_error'])) < 1e-9
    steps = np.diff([stamp_s(m) for _, m in probe.received['joint_states']]) / TICK_S
    assert np.all(steps >= 1.0 - 1e-6) and np.allclose(steps, np.round(steps))
    text = (tmp_path / 'node.log').read_text()
    assert text.count('the plant runs at its overload step 8.33333e-06 s') == 2  # each time
    assert 'diverged' not in text
    recorded = load_log(str(log))
    summary = summarize(recorded)
    plant = summary['plant']
    assert plant['overload_step_s'] == pytest.approx(coarse, rel=1e-5)
    # 7 kHz holds the plant on 6.25 us, which a slow host cannot always afford: a drop
    # there is the host's (the replay is exact either way: dropped ticks are wall time).
    assert_drops_only_where_starved([v for v, _ in _diagnostics(probe) if 'dropped_ticks' in v])
    assert 500 < plant['overload_ticks'] < plant['ticks']  # the first 250 ran fine
    said = (f'{int(plant["overload_ticks"])} ({plant["overload_ticks"] / plant["ticks"]:.1%})'
            ' at the overload step 8.33333e-06 s')
    assert said in format_summary(summary)
    write_html(recorded, tmp_path / 'report.html', summary=summary)
    assert said in (tmp_path / 'report.html').read_text()  # the HTML report says it too
    run = logged_run(recorded)
    events = timeline(recorded, run.tick_s)
    logged_steps = [e.step_s for e in events.values()]
    switches = [b for a, b in zip(logged_steps, logged_steps[1:]) if b != a]
    assert switches[:3] == [coarse, fine, coarse]  # coarse, back for 7 kHz, coarse again
    replayed = replay(run, events, int(plant['ticks']))
    assert replayed.step_ticks[coarse] == plant['overload_ticks']  # tick for tick
    dev = deviations(recorded, replayed, run.tick_s)
    assert dev['shaft_position'][0] <= 1e-9 and dev['chamber_pressure'][0] <= 1e-3


@keeps_time
@pytest.mark.ros
def test_a_sigterm_to_the_whole_group_is_a_clean_stop(probe, tmp_path):
    """
    A systemd stop, or ``kill -TERM -- -PGID``: node and plant get SIGTERM at once.

    The plant runs on for the node to stop it (plant/process.py), so the node exits 0 and
    never reports a plant that died under it; the plant is gone after.
    """
    log = tmp_path / 'node.log'
    with running(NODE, '--params-file', CONFIG, log_path=log) as proc:
        plant_pid = _wait_running(probe)
        os.killpg(proc.pid, signal.SIGTERM)
        assert proc.wait(10) == 0
    assert 'exited unexpectedly' not in log.read_text()
    assert _gone_within(plant_pid, 5.0)


@keeps_time
@pytest.mark.ros
def test_sim_clock_node_matches_a_direct_run_with_its_command_timeline(tmp_path):
    """
    Check sim mode against a direct run with the command timeline from ``commands``.

    Sim mode, 600 Hz full drive from the start, and a 30 N load commanded while it runs.
    ``commands`` says at which tick each command applied; a direct ActuatorSimulator given
    the same commands at the same ticks gives every received shaft position to the bit.
    The probe takes ``commands`` as a recorder does, transient-local: a sim clock sends the
    start commands at once, maybe before discovery has matched a volatile subscriber.
    """
    probe = Probe('sim_probe')
    probe.record('joint_states', JointState)
    probe.record('commands', JointState, qos=COMMANDS_QOS)
    try:
        with running(NODE, '--params-file', CONFIG, '-p', 'clock_mode:=sim', '-p',
                     'trace.rate:=0.0', '-p', 'drive.frequency:=600.0', '-p',
                     'drive.amplitude:=1.0', log_path=tmp_path / 'node.log'):
            probe.wait_for(lambda: probe.received['joint_states'], 30.0, 'joint_states')
            probe.wait_for_subscribers('load/force', Float64, timeout=30.0)
            probe.spin(0.3)
            probe.publish('load/force', Float64(data=30.0))
            probe.wait_for(lambda: len(probe.received['commands']) >= 2, 10.0,
                           'the load applied')
            t_load = stamp_s(probe.received['commands'][-1][1])
            probe.wait_for(lambda: stamp_s(probe.received['joint_states'][-1][1]) >
                           t_load + 0.3, 30.0, '0.3 s under load')
        timeline = {round(stamp_s(m) / TICK_S): dict(zip(COMMAND_FIELDS, m.position))
                    for _, m in probe.received['commands']}
        received = {round(stamp_s(m) / TICK_S): m.position[0]
                    for _, m in probe.received['joint_states']}
    finally:
        probe.close()
    sim = ActuatorSimulator(node_config_params(), tick_s=TICK_S)  # the node's physics
    direct = {}
    for k in range(1, max(received) + 1):
        if k in timeline:
            sim.apply_commands(**timeline[k])
        sim.tick()
        direct[k] = sim.outputs().shaft_position
    assert len(timeline) == 2 and timeline[min(timeline)]['frequency_hz'] == 600.0, timeline
    # A sim clock outruns the probe, which keeps what it can take: enough on both sides.
    k_load = round(t_load / TICK_S)
    before, after = sum(k < k_load for k in received), sum(k > k_load for k in received)
    assert before > 20 and after > 20, (before, after, k_load)
    # Said in full where it fails.
    differ = [(k, x, direct[k]) for k, x in sorted(received.items()) if direct[k] != x]
    assert not differ, (f'{len(differ)} of {len(received)} ticks differ, the load at tick '
                        f'{k_load}; first (tick, node, direct): {differ[:3]}; timeline '
                        f'{timeline}')


def test_dropped_ticks_say_whether_the_plant_or_its_host_is_slow():
    """
    A WARN for dropped ticks names the cause a user can act on.

    A plant whose own tick costs 95 % of the tick cannot keep real time on this host at
    this step (the step is the remedy); one at 40 % was held up by other load.
    """
    from hybrid_actuator_sim.nodes._messages import WARN, diagnostic_level
    common = dict(healthy=True, error='', dropped_in_window=12, mass_balance_error=0.0,
                  mass_balance_limit=1e-6, peaks={}, rating=1e7)
    level, text = diagnostic_level(plant_load=0.95, **common)
    assert level == WARN and '12 ticks dropped' in text and '95%' in text
    assert 'integrator.step' in text and 'clock_mode sim' in text
    level, text = diagnostic_level(plant_load=0.4, **common)
    assert level == WARN and 'other load' in text


def test_publishes_the_middleware_refused_warn_only_in_their_second():
    """
    A second with publishes the middleware refused is a WARN naming the count.

    Fast DDS refuses a write whose history stays full of samples a reliable reader has not
    acknowledged; the tick publisher counts it and goes on. The next second is OK again.
    """
    from hybrid_actuator_sim.nodes._messages import OK, WARN, diagnostic_level
    common = dict(healthy=True, error='', dropped_in_window=0, mass_balance_error=0.0,
                  mass_balance_limit=1e-6, peaks={}, rating=1e7)
    level, text = diagnostic_level(refused_in_window=7, **common)
    assert level == WARN and text.startswith('7 messages refused by the middleware')
    assert diagnostic_level(refused_in_window=0, **common)[0] == OK


def test_the_publish_latency_is_split_into_the_plant_s_part_and_the_ros_side_s():
    """
    A window's latency figures say which side made it late.

    Ticks due at 0, 1, 2, 3 ms: the plant committed the third 5 ms late (a stall of its
    own), and the ROS side published the fourth 40 ms after its commit. Publish minus due
    is then 0.2, 0.2, 5.2 and 40.2 ms; the plant's part (commit minus due) 0, 0, 5, 0 ms;
    the ROS side's (publish minus commit) 0.2, 0.2, 0.2, 40.2 ms. Each max is its part's:
    5 and 40.2 ms, not the total's.
    """
    from hybrid_actuator_sim.nodes._messages import latency_values
    due = np.array([0.0, 1.0, 2.0, 3.0]) * 1e-3
    commit = due + np.array([0.0, 0.0, 5.0, 0.0]) * 1e-3
    publish = commit + np.array([0.2, 0.2, 0.2, 40.2]) * 1e-3
    values = {k: float(v) for k, v in latency_values(publish - due, publish - commit).items()}
    assert values['publish_latency_max_ms'] == pytest.approx(40.2)
    assert values['publish_latency_plant_max_ms'] == pytest.approx(5.0)
    assert values['publish_latency_ros_max_ms'] == pytest.approx(40.2)
    assert values['publish_latency_p50_ms'] == pytest.approx(2.7)  # between 0.2 and 5.2
    assert values['publish_latency_plant_p99_ms'] <= 5.0 <= values['publish_latency_p99_ms']
    assert set(values) == {'publish_latency_p50_ms', 'publish_latency_p99_ms',
                           'publish_latency_max_ms', 'publish_latency_plant_p99_ms',
                           'publish_latency_plant_max_ms', 'publish_latency_ros_p99_ms',
                           'publish_latency_ros_max_ms'}
    assert all(math.isnan(float(v)) for v in latency_values(np.array([]), np.array([])).values())


def _window_only_publisher():
    """Return a TickPublisher with only its window's bookkeeping: no node, no publishers."""
    import collections
    from types import SimpleNamespace

    from hybrid_actuator_sim.nodes._tick_publisher import LATENCY_BINS, TickPublisher
    ticks = TickPublisher.__new__(TickPublisher)
    ticks.latencies, ticks.compute, ticks.window_peaks = [], [], {}
    ticks.slowest_call, ticks.latency_max = (0.0, ''), 0.0
    ticks._histogram = np.zeros(LATENCY_BINS, dtype=np.int64)
    ticks.refused, ticks.sensors = collections.Counter(), SimpleNamespace(active_faults=dict)
    return ticks


def test_a_diagnostics_window_reports_the_differences_since_the_window_before():
    """
    /diagnostics figures each window from its records, the plant's and the publisher's.

    Two windows over a running plant (a sim clock, so no tick is dropped): each takes the
    ticks committed since the last, of which the publisher recorded every one 2 ms late,
    0.5 ms of that after the commit. The second window's real-time factor is then the
    simulation time between the two windows' last records over their commit wall times,
    (t2 - t1) / (w2 - w1); its tick count is the last record's; its dropped ticks the
    plant's counter less the first window's (0); the plant's part of the latency 1.5 ms,
    the ROS side's 0.5 ms; its plant load p50 the median compute time of its own ticks
    over the tick. No ROS: the window is the node's arithmetic, not its middleware.
    """
    from types import SimpleNamespace

    from hybrid_actuator_sim.model.faults import Faults
    from hybrid_actuator_sim.nodes._diagnostics import DiagnosticsWindow
    from hybrid_actuator_sim.nodes._messages import OK
    from hybrid_actuator_sim.nodes._node_log import NO_LOG
    ticks = _window_only_publisher()
    spec = PlantSpec(load_preset('pmn_pt'), tick_s=TICK_S, clock_mode='sim',
                     commands=dict(START, frequency_hz=600.0, amplitude=1.0))
    plant = PlantProcess(spec)
    said = []
    try:
        window = DiagnosticsWindow(plant, ticks, NO_LOG, SimpleNamespace(faults=Faults()),
                                   'sim', SimpleNamespace(warning=said.append))
        col = plant.facts.layout.column
        plant.start()
        taken = []
        for _ in range(2):
            records, _ = _collect(plant, 0.3, at_least=20)  # asserted > 10 below
            for rec in records:
                ticks.latencies.append((2e-3, 0.5e-3))
                ticks.compute.append(rec[col('compute_s')])
            ticks.latest = records[-1]
            taken.append((records, window.take()))
    finally:
        plant.close()
    (first, _), (second, (level, text, values)) = taken
    w1, w2 = first[-1][col('commit_wall')], second[-1][col('commit_wall')]
    t1, t2 = first[-1][col('t')], second[-1][col('t')]
    assert len(first) > 10 and len(second) > 10
    assert float(values['real_time_factor']) == pytest.approx((t2 - t1) / (w2 - w1), abs=6e-4)
    assert values['ticks'] == int(second[-1][col('tick')])
    assert values['dropped_ticks'] == 0 and values['dropped_ticks_window'] == 0
    assert float(values['publish_latency_plant_max_ms']) == pytest.approx(1.5)
    assert float(values['publish_latency_ros_max_ms']) == pytest.approx(0.5)
    assert float(values['publish_latency_max_ms']) == pytest.approx(2.0)
    load = np.median(second[:, col('compute_s')]) / TICK_S
    assert float(values['plant_load_p50']) == pytest.approx(load, abs=6e-4)
    assert values['clock_mode'] == 'sim' and values['faults'] == 'none'
    assert level == OK and not said, (level, text, said)


def test_a_window_taken_while_ticks_are_published_keeps_each_tick_s_two_latencies_together():
    """
    The executor takes a window while the publisher thread goes on publishing.

    Each tick's latency and its ROS part are one entry, so however the two threads
    interleave, a window holds as many of one as of the other. (Kept in two lists, a take
    between the two swaps parted them: the node died on a shape mismatch in its
    /diagnostics, 2026-12-25, pmn_pt_noisy.yaml. With the switch interval at 1 us, as
    here, two lists parted in 65 of 1 784 takes.) A tick can be lost to a take only if the
    publisher held the old list when it was taken: one per take at most.
    """
    import threading

    ticks = _window_only_publisher()
    n, done = 200_000, threading.Event()

    def publish():
        for _ in range(n):
            ticks.latencies.append((2e-3, 1e-3))
        done.set()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # the threads change hands as often as they can
    try:
        thread = threading.Thread(target=publish)
        thread.start()
        taken = takes = 0
        while not done.is_set() or ticks.latencies:
            latencies, ros_delays, *_ = ticks.take_window()
            assert len(latencies) == len(ros_delays)
            taken, takes = taken + len(latencies), takes + 1
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    assert n - takes <= taken <= n and takes > 1
