"""recorder_node and the offline report, with the real nodes and real MCAP files."""

import csv
import io
import os
import re
import signal
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from std_msgs.msg import Float64  # noqa: E402

from hybrid_actuator_sim.cli import report as report_cli  # noqa: E402
from hybrid_actuator_sim.logs.reader import (is_complete, read_messages,  # noqa: E402
                                             recover_messages)
from hybrid_actuator_sim.logs.report import format_summary, load_log, summarize  # noqa: E402
from hybrid_actuator_sim.simulator import ActuatorSimulator  # noqa: E402

from ros_helpers import (BIN, NODE_CONFIG as CONFIG, RECORDED_FIRST, Probe,  # noqa: E402
                         closing_counts, mcap_message_counts, node_config_params, running)

pytestmark = [pytest.mark.ros, pytest.mark.wall_clock]
NODE = os.path.join(BIN, 'actuator_node')
RECORDER = os.path.join(BIN, 'recorder_node')
STATE_TOPICS = ('/joint_states', '/valves', '/pressure/chamber', '/pressure/manifold',
                '/pressure/return', '/pressure/accumulator', '/trace')  # trace: no header
#: The node's rate where the rate is not the point: a quarter of the messages of 1 kHz, so
#: a recorder beside the node and plant keeps up on a loaded host (chosen when it ran at
#: normal priority; SCHED_FIFO 8 now). The stall test runs at 1 kHz, where 3 s outlast
#: the 1000-sample history.
RATE_HZ = 250.0
#: The stall test's recording: two stamped 1 kHz state topics, and what its checks read.
STAMPED = ('/joint_states', '/pressure/chamber')
TOPICS = ('joint_states', 'pressure/chamber', 'commands', 'drive/frequency', 'drive/amplitude',
          '/diagnostics', '/parameter_events')


def _wait_recording(log_path, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if log_path.exists() and 'recording' in log_path.read_text():
            return
        time.sleep(0.05)
    raise AssertionError(f'recorder did not start: {log_path.read_text()}')


def _record(tmp, seconds, commands=(), recorder_args=(), kill_recorder=False, stops=(),
            rate_hz=RATE_HZ, first=RECORDED_FIRST):
    """
    Run recorder + node (at ``rate_hz``) for ``seconds`` wall, publishing ``commands``.

    ``commands`` are [(delay [s], topic, value)].

    ``stops`` [(delay, 'recorder' or 'node', seconds)] stop that process with SIGSTOP for
    that long, as a host that does not schedule it would.

    ``first``: the topics the recorder must have received before the run's clock starts.

    Returns ({topic: messages the node published}, recorder exit code, node log, recorder
    log).
    """
    out = tmp / 'run.mcap'
    rec_log, node_log = tmp / 'recorder.log', tmp / 'node.log'
    probe = Probe('recorder_test_probe')
    try:
        with running(RECORDER, '-p', f'output:={out}', *recorder_args,
                     log_path=rec_log) as rec:
            _wait_recording(rec_log)
            time.sleep(1.0)  # discovery: the recorder's subscriptions match first
            with running(NODE, '--params-file', CONFIG, '-p', f'publish_rate:={rate_hz}',
                         log_path=node_log) as node:
                for topic in ('drive/frequency', 'drive/amplitude'):  # recorder and node
                    probe.wait_for_subscribers(topic, Float64, count=2, timeout=30.0)
                probe.wait_for_recorder(rec_log, first)
                pids = {'recorder': rec.pid, 'node': node.pid}
                events = [(delay, probe.publish, (topic, Float64(data=value)))
                          for delay, topic, value in commands]
                for delay, name, length in stops:
                    events += [(delay, os.kill, (pids[name], signal.SIGSTOP)),
                               (delay + length, os.kill, (pids[name], signal.SIGCONT))]
                start = time.monotonic()
                try:
                    for delay, act, args in sorted(events, key=lambda e: e[0]):
                        probe.spin(max(0.0, start + delay - time.monotonic()))
                        act(*args)
                finally:
                    for pid in pids.values():  # never leave a process stopped
                        os.kill(pid, signal.SIGCONT)
                probe.spin(max(0.0, start + seconds - time.monotonic()))
            assert node.returncode == 0
            time.sleep(1.0)  # let the last messages reach the recorder
            if kill_recorder:
                os.killpg(rec.pid, signal.SIGKILL)
                rec.wait(10)
        code = rec.returncode
    finally:
        probe.close()
    text = node_log.read_text()
    published, _ = closing_counts(text)
    return published, code, text, rec_log.read_text()


@pytest.fixture(scope='module')
def split_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('split')
    # 300 Hz, then 600 Hz, then stop: about 56 mm, inside the 61 mm stroke.
    commands = [(0.3, 'drive/amplitude', 0.15), (0.4, 'drive/frequency', 300.0),
                (1.4, 'drive/frequency', 600.0), (1.7, 'drive/frequency', 0.0)]
    split = ('-p', 'split.duration:=1.5', '-p', 'chunk_size:=65536')
    published, code, _, rec_log = _record(tmp, 5.0, commands, split)
    assert code == 0
    files = sorted(str(p) for p in tmp.glob('run*.mcap'))
    return published, files, commands


def _stamps(path, topic):
    """Return a topic's stamps [ns], decoded by mcap_ros2: a split file reads alone."""
    return [m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
            for t, _, _, m in read_messages(path, topics=[topic]) if t == topic]


def _tick_ns(rate_hz):
    return round(1e9 / rate_hz)


def _tick_stamps(log, topic, tick_ns):
    """
    Return a topic's tick stamps [ns] from a columnar ``log``; trace's from its data.

    A trace message carries no header: its first sample's time [s] lies in the tick it
    closes, so the tick's stamp is the end of the tick (``tick_ns`` long) holding it.
    """
    t = log.topics[topic]
    if topic == '/trace':
        return (np.floor_divide(t['data'][:, 0], tick_ns * 1e-9).astype(np.int64) + 1) \
            * tick_ns
    return t['header.stamp.sec'].astype(np.int64) * 1_000_000_000 + t['header.stamp.nanosec']


def _expected(published, first_stamp_ns, tick_ns=_tick_ns(RATE_HZ)):
    """
    Return how many of ``published`` ticks a recorder that matched at its first one holds.

    State topics are volatile (nodes/_topics.py): a recorder gets every tick from its
    match on, 1-2 s after the node started. The node counts ticks from its first tick's
    end (``tick_ns``).
    """
    return published - (round(first_stamp_ns / tick_ns) - 1)


def test_split_files_each_read_alone_and_lose_nothing(split_run):
    published, files, commands = split_run
    assert len(files) >= 3
    stamps = []
    for f in files:
        assert is_complete(f)
        stamps += _stamps(f, '/joint_states')
    steps = set(np.diff(stamps))
    assert steps == {_tick_ns(RATE_HZ)}  # every tick, none missing, none twice
    assert len(stamps) == _expected(published['/joint_states'], stamps[0])  # the node's count
    inputs = sum(1 for f in files for t, *_ in read_messages(f) if t.startswith('/drive/'))
    assert inputs == len(commands)


def test_every_reader_sees_identical_values(split_run):
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    _, files, _ = split_run
    # The file with the most samples. Not the largest: a file's size is mostly its
    # compressed trace, which a pump at rest shrinks to little (one run's largest file held
    # 65 of its 1733 samples).
    path = max(files, key=lambda f: mcap_message_counts(f).get('/joint_states', 0))
    ours = [(t, m.position[0], m.velocity[0], m.effort[0])
            for t, _, _, m in read_messages(path, topics=['/joint_states'])]
    with open(path, 'rb') as fh:
        raw = [(msg.log_time, len(msg.data)) for _, ch, msg in make_reader(fh).iter_messages()
               if ch.topic == '/joint_states']
    assert len(raw) == len(ours) > 0.5 * 1.5 * RATE_HZ  # half the ticks of one 1.5 s file
    with AnyReader([Path(path)], default_typestore=get_typestore(Stores.ROS2_KILTED)) as r:
        conns = [c for c in r.connections if c.topic == '/joint_states']
        theirs = [(c.topic, *(float(getattr(r.deserialize(d, c.msgtype), f)[0])
                              for f in ('position', 'velocity', 'effort')))
                  for c, _, d in r.messages(connections=conns)]
    assert theirs == ours
    pressures = [m.fluid_pressure for f in files
                 for _, _, _, m in read_messages(f, ['/pressure/chamber'])]
    assert max(pressures) > 1e5  # the pump ran


def test_report_summary_csv_and_plots(split_run, tmp_path, capsys):
    _, files, _ = split_run
    s = summarize(load_log(files))  # the split series reviewed as one run
    assert s['complete'] and s['counts']['/joint_states'] > 500
    assert s['peak_pressures_pa']['chamber'] > 1e5
    seg = [g for g in s['segments'] if g['commands'].get('drive_frequency') == 600.0]
    # The same command sequence offline, for the simulated time each command held in the
    # recording (about 1 s at 300 Hz, then 0.3 s at 600 Hz; less if the node lagged).
    ticks = {g['commands'].get('drive_frequency'): round((g['t_end'] - g['t_start']) / 1e-3)
             for g in s['segments'] if g['commands'].get('drive_amplitude') == 0.15}
    sim = ActuatorSimulator(node_config_params())
    sim.set_amplitude(0.15)
    sim.set_frequency(300.0)
    for _ in range(ticks[300.0]):
        sim.tick()
    sim.set_frequency(600.0)
    t, x = [], []
    for _ in range(ticks[600.0]):
        sim.tick()
        t.append(sim.t)
        x.append(sim.outputs().shaft_position)
    expected = float(np.polyfit(t, x, 1)[0])
    assert seg and seg[0]['mean_velocity_m_s'] == pytest.approx(expected, rel=0.1)
    assert report_cli.main([*files, '--csv', str(tmp_path / 'csv'), '--topics',
                            'joint_states,trace', '--plots', str(tmp_path / 'plots')]) == 0
    out = capsys.readouterr().out
    assert 'segments (from commands' in out and '600 Hz' in out
    assert 'missed: nothing' in out  # the recorder's own count, from the last file
    with open(tmp_path / 'csv' / 'joint_states.csv', newline='') as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ['t', 'output_shaft_position', 'output_shaft_velocity']
    assert len(rows) - 1 == s['counts']['/joint_states']
    for name in ('shaft.png', 'pressures.png', 'valves.png', 'trace.png'):
        assert (tmp_path / 'plots' / name).read_bytes()[:4] == b'\x89PNG'


def test_report_refuses_bad_input(tmp_path, capsys):
    bad = tmp_path / 'not.mcap'
    bad.write_text('hello')
    for argv, match in (([str(tmp_path / 'missing.mcap')], 'no such file'),
                        ([str(bad)], 'not an MCAP file')):
        with pytest.raises(SystemExit) as info:
            report_cli.main(argv)
        assert info.value.code == 2
        assert match in capsys.readouterr().err


def test_killed_recorder_leaves_every_complete_chunk_recoverable(tmp_path):
    from mcap.exceptions import EndOfFile
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader

    commands = [(0.3, 'drive/amplitude', 1.0), (0.4, 'drive/frequency', 600.0)]
    published, code, _, _ = _record(tmp_path, 3.0, commands, ('-p', 'chunk_size:=32768'),
                                    kill_recorder=True)
    assert code == -signal.SIGKILL
    path = str(tmp_path / 'run.mcap')
    assert not is_complete(path)
    # Independent count: message records inside the chunks the stream reader completes.
    in_chunks = 0
    with open(path, 'rb') as fh:
        records = StreamReader(fh, emit_chunks=True).records
        while True:
            try:
                record = next(records)
            except (EndOfFile, StopIteration):
                break  # the truncated tail
            if isinstance(record, Chunk):
                in_chunks += _messages_in(record)
    recovered = list(recover_messages(path))
    assert in_chunks > 1000 and len(recovered) == in_chunks
    stamps = [m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec
              for t, _, _, m in recovered if t == '/joint_states']
    # A prefix of the run, in order on the tick grid. A gap is a tick the plant dropped on
    # a loaded host (counted in /diagnostics), not a message lost here: the count below
    # holds the recovered messages to those published.
    gaps = np.diff(stamps)
    assert np.all(gaps > 0) and np.all(gaps % _tick_ns(RATE_HZ) == 0)
    # At most the last 32 KiB chunk is missing.
    assert len(stamps) > _expected(published['/joint_states'], stamps[0]) - 200
    s = summarize(load_log(path))  # the report reads it too
    assert not s['complete'] and s['counts']['/joint_states'] == len(stamps)


def _messages_in(chunk):
    """Count the Message records in one chunk (its records end without a footer)."""
    from mcap.exceptions import EndOfFile
    from mcap.records import Message
    from mcap.stream_reader import StreamReader

    records = StreamReader(io.BytesIO(_decompress(chunk)), skip_magic=True).records
    n = 0
    while True:
        try:
            n += isinstance(next(records), Message)
        except (EndOfFile, StopIteration):
            return n


def _decompress(chunk):
    if chunk.compression == 'zstd':
        import zstandard
        return zstandard.ZstdDecompressor().decompress(chunk.data,
                                                       max_output_size=chunk.uncompressed_size)
    if chunk.compression == 'lz4':
        import lz4.frame
        return lz4.frame.decompress(chunk.data)
    return chunk.data


@pytest.mark.slow
def test_both_processes_stopped_in_turn_go_on_and_count_their_losses(
        tmp_path, monkeypatch):
    """
    12 s at 1 kHz; the recorder, then the node, stopped (SIGSTOP) for 3 s, 2.5 s apart.

    - The recorder's stop outlasts the state topics' 1 s send history (nodes/_topics.py):
      the node drops about 2 s of samples the recorder has not acknowledged. The recorder
      counts the ticks its log misses from the stamps, per stamped topic, in its summary
      and in the log's ``recorder`` record: exactly the log's gaps. Both nodes run with
      the patient shared-memory profile (HYBRID_ACTUATOR_SIM_PATIENT_SHM=1,
      nodes/_fastdds.py): the recorder's port outlasts the stop, so the stream goes on
      after it (with Fast DDS's 1 s it died in 1-2 of 6 trials). Its own pause is not a
      silence. What follows the node's stop is DDS's repair, not ours to assert beyond
      the count.
    - The node's stop: the plant runs on in its own process (a 5 s ring), and the node
      sends those ticks late, in order, as fast as it can; a burst faster than the
      recorder can take loses part of it, counted likewise. The recorder sees 3 s of
      silence from a matched publisher, and says so (the catch-up can be a second one).

    Two of the 1 kHz state topics: with all seven the recorder at normal priority lagged
    the stream by seconds on a loaded host, so that it took the node's 3 s of silence
    while still working off its backlog, and saw none (2 of 7 trials once).
    benchmarks/node_scenario.py records every topic for 60 s and longer;
    benchmarks/recorder_stall.py counts, over many trials, how often a stop stalled the
    stream.
    """
    monkeypatch.setenv('HYBRID_ACTUATOR_SIM_PATIENT_SHM', '1')  # ros_env() passes it on
    tick_ns = _tick_ns(1000.0)
    published, code, _, rec_log = _record(tmp_path, 12.0, [(0.5, 'drive/amplitude', 0.3),
                                                           (0.6, 'drive/frequency', 200.0)],
                                          recorder_args=('-p', f'topics:={list(TOPICS)}'),
                                          stops=[(2.5, 'recorder', 3.0), (8.0, 'node', 3.0)],
                                          rate_hz=1000.0, first=STAMPED)
    assert code == 0
    silences = rec_log.count('no message for')
    assert silences >= 1, rec_log
    assert 'messages again after' in rec_log
    assert f'fell silent {silences} time(s)' in rec_log
    path = str(tmp_path / 'run.mcap')
    counts, log = mcap_message_counts(path), load_log(path)
    record = log.record('recorder')
    assert record['silences'] == str(silences)
    assert published['/joint_states'] > 9_000
    for topic in STAMPED:
        stamps = _tick_stamps(log, topic, tick_ns)
        missing = int(np.sum(np.diff(stamps) // tick_ns - 1))
        assert missing > 1_000, topic  # the recorder's stop, less the 1 s history
        # The stream went on after the recorder's stop: more than the 1 s of send history
        # came after it (2.5 s came before the node's stop; a recorder the host starves
        # takes fewer: 1921 of 3000 once, in CI).
        resumed = np.flatnonzero(np.diff(stamps) > 500_000_000)[0]  # the first gap > 0.5 s
        assert len(stamps) - resumed > 1_000, topic
        assert record[f'missing.{topic}'] == str(missing), topic
    assert re.search(r'ticks missing from the log: .*/joint_states '
                     f'{record["missing./joint_states"]}', rec_log)
    review = format_summary(summarize(log))  # and the report says so
    assert f'{record["missing./joint_states"]} ticks on /joint_states' in review
    assert f'{silences} silence(s) of a matched publisher' in review
    # commands are transient-local: every change from the first tick on.
    assert _tick_stamps(log, '/commands', tick_ns)[0] == tick_ns
    assert counts['/drive/amplitude'] == 1 and counts['/drive/frequency'] == 1


def test_a_recorder_asked_for_realtime_priority_runs_every_thread_at_it(tmp_path):
    """
    By default (``realtime_priority: 8``) SCHED_FIFO 8 for every thread, DDS's too.

    Below the plant (10) and the actuator node (9) of the shipped configs, above anything
    at normal priority. Taken once the executor is up, so its threads are among them.
    Where the OS does not permit it, one warning says so and the recorder records anyway.
    """
    out = tmp_path / 'rt.mcap'
    log = tmp_path / 'rec.log'
    with running(os.path.join(BIN, 'recorder_node'), '-p', f'output:={out}', '-p',
                 'wait_for_node:=0.5', log_path=log) as rec:
        end = time.monotonic() + 20
        while 'not found within' not in log.read_text():
            assert time.monotonic() < end, log.read_text()
            time.sleep(0.1)
        tids = [int(t) for t in os.listdir(f'/proc/{rec.pid}/task')]
        policies = {tid: (os.sched_getscheduler(tid), os.sched_getparam(tid).sched_priority)
                    for tid in tids}
    assert rec.returncode == 0
    if 'not permitted' in log.read_text():
        assert all(p == os.SCHED_OTHER for p, _ in policies.values())
    else:
        assert len(tids) > 3 and set(policies.values()) == {(os.SCHED_FIFO, 8)}, policies
