"""
Reading a log exactly as Foxglove does: its npm libraries, run by Node.js (test tools).

``scripts/test.sh`` installs them into :data:`NPM_CACHE` in the background; the tests that
use them are marked ``test_tools`` and run after the install.
"""

import json
import os
import shutil
import subprocess

import pytest

from hybrid_actuator_sim.logs.reader import read_messages

from ros_helpers import REPO

NPM_CACHE = os.path.join(os.environ.get('XDG_CACHE_HOME', os.path.expanduser('~/.cache')),
                         'hybrid_actuator_sim', 'npm')
DECODE_JS = os.path.join(REPO, 'test', 'foxglove', 'decode.cjs')
HAS_FOXGLOVE = shutil.which('node') is not None and os.path.isdir(
    os.path.join(NPM_CACHE, 'node_modules', '@foxglove', 'rosmsg2-serialization'))
#: Skip where the tools are missing (a run outside scripts/test.sh).
needs_foxglove = pytest.mark.skipif(
    not HAS_FOXGLOVE, reason='Node.js or the Foxglove npm packages are missing '
    f'(scripts/test.sh installs them into {NPM_CACHE})')


def foxglove(path):
    """Decode ``path`` with Foxglove's npm libraries; return {topic: result}."""
    env = dict(os.environ, NODE_PATH=os.path.join(NPM_CACHE, 'node_modules'))
    done = subprocess.run(['node', DECODE_JS, path], capture_output=True, text=True,
                          env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def assert_foxglove_reads_as_python(path, counts):
    """
    Assert that Foxglove decodes every message of ``path`` without error, as Python does.

    ``counts``: {topic: messages} that the log holds; each topic's first message is
    compared field by field with ``mcap_ros2``'s.
    """
    decoded = foxglove(path)
    python_first = {}
    for topic, _, _, m in read_messages(path):
        python_first.setdefault(topic, m)
    for topic, n in counts.items():
        entry = decoded[topic]
        assert entry['count'] == n and entry['errors'] == 0, (topic, entry['error'])
        first, ref = entry['first'], python_first[topic]
        if hasattr(ref, 'position'):
            assert first['name'] == list(ref.name) and first['position'] == list(ref.position)
        if hasattr(ref, 'fluid_pressure'):
            assert first['fluid_pressure'] == ref.fluid_pressure
        if hasattr(ref, 'header'):
            assert first['header']['stamp'] == {'sec': ref.header.stamp.sec,
                                                'nanosec': ref.header.stamp.nanosec}
        if topic.endswith('/trace'):
            assert first['data'] == list(ref.data)
            assert first['layout']['dim'][1]['label'] == ref.layout.dim[1].label
        if topic == '/diagnostics':
            assert [kv['key'] for kv in first['status'][0]['values']] == \
                [kv.key for kv in ref.status[0].values]
        if hasattr(ref, 'data') and not topic.endswith('/trace'):
            assert first['data'] == ref.data
