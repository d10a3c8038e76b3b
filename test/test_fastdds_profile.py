"""The nodes' Fast DDS profile: when it is used, and what it changes (nodes/_fastdds.py)."""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from hybrid_actuator_sim.nodes._fastdds import (PROFILE, PROFILE_VARIABLE, REQUEST,
                                                use_patient_shared_memory)

NS = {'dds': 'http://www.eprosima.com'}


def _transports():
    root = ET.parse(PROFILE).getroot()
    descriptors = {d.findtext('dds:transport_id', namespaces=NS): d
                   for d in root.iterfind('.//dds:transport_descriptor', NS)}
    participant, = root.iterfind('.//dds:participant', NS)
    used = [e.text for e in participant.iterfind('.//dds:userTransports/dds:transport_id', NS)]
    return participant, [descriptors[t] for t in used]


def test_an_untouched_environment_stays_untouched(tmp_path):
    environ = {}
    assert REQUEST in use_patient_shared_memory(environ, cwd=str(tmp_path))
    assert environ == {}


def test_asked_for_it_gets_the_profile(tmp_path):
    environ = {REQUEST: '1'}
    assert use_patient_shared_memory(environ, cwd=str(tmp_path)) is None
    assert environ == {REQUEST: '1', PROFILE_VARIABLE: PROFILE}
    assert os.path.isfile(PROFILE)


@pytest.mark.parametrize('name, value', [
    (PROFILE_VARIABLE, '/home/me/my_profile.xml'),
    ('FASTRTPS_DEFAULT_PROFILES_FILE', '/home/me/old_profile.xml'),
    ('FASTDDS_BUILTIN_TRANSPORTS', 'UDPv4'),
    ('SKIP_DEFAULT_XML', '1'),
    ('RMW_IMPLEMENTATION', 'rmw_cyclonedds_cpp'),
])
def test_a_choice_of_the_users_is_left_alone_and_named(tmp_path, name, value):
    environ = {REQUEST: '1', name: value}
    reason = use_patient_shared_memory(environ, cwd=str(tmp_path))
    assert environ == {REQUEST: '1', name: value}
    assert name in reason


def test_fast_dds_named_as_the_rmw_still_gets_it(tmp_path):
    environ = {REQUEST: '1', 'RMW_IMPLEMENTATION': 'rmw_fastrtps_cpp'}
    assert use_patient_shared_memory(environ, cwd=str(tmp_path)) is None
    assert environ[PROFILE_VARIABLE] == PROFILE


def test_a_profile_in_the_working_directory_is_left_alone(tmp_path):
    """Fast DDS loads DEFAULT_FASTDDS_PROFILES.xml from the working directory by itself."""
    (tmp_path / 'DEFAULT_FASTDDS_PROFILES.xml').write_text('<dds/>')
    environ = {REQUEST: '1'}
    reason = use_patient_shared_memory(environ, cwd=str(tmp_path))
    assert 'DEFAULT_FASTDDS_PROFILES.xml' in reason
    assert environ == {REQUEST: '1'}


def test_the_profile_keeps_both_built_in_transports_unrestricted():
    """
    Fast DDS's built-in transports are shared memory and UDPv4 on every interface.

    The profile replaces them (useBuiltinTransports false) by the same two, so that
    discovery reaches as far as without it; ROS_AUTOMATIC_DISCOVERY_RANGE still narrows it.
    Under LOCALHOST, rmw_fastrtps gives its UDP transport 32 initial peers (participants
    findable on this host); Fast DDS's default of 4 would hide the fifth process on.
    """
    participant, transports = _transports()
    assert participant.get('is_default_profile') == 'true'
    assert participant.findtext('.//dds:useBuiltinTransports', namespaces=NS) == 'false'
    assert sorted(t.findtext('dds:type', namespaces=NS) for t in transports) == ['SHM', 'UDPv4']
    for t in transports:
        assert t.find('dds:interfaceWhiteList', NS) is None
    udp, = [t for t in transports if t.findtext('dds:type', namespaces=NS) == 'UDPv4']
    assert int(udp.findtext('dds:maxInitialPeersRange', namespaces=NS)) >= 32


def test_the_shared_memory_health_check_outlasts_the_send_history():
    """
    A reader stopped for less than the state topics' send history must keep its stream.

    The history holds STATE_QOS.depth samples at the 1 kHz publish rate, 5 s: a recorder
    stopped that long catches up on every sample, if its port is not declared dead first.
    So the health check's timeout must be at least that long.
    """
    from hybrid_actuator_sim.nodes._topics import STATE_QOS

    shm, = [t for t in _transports()[1] if t.findtext('dds:type', namespaces=NS) == 'SHM']
    timeout_s = int(shm.findtext('dds:healthy_check_timeout_ms', namespaces=NS)) / 1000.0
    assert timeout_s >= STATE_QOS.depth / 1000.0


def test_the_installed_package_carries_the_profile(tmp_path):
    """The nodes run from the installed package (pip or colcon): the XML must be there."""
    code = ('from hybrid_actuator_sim.nodes._fastdds import PROFILE; import os; '
            'print(os.path.isfile(PROFILE), PROFILE)')
    env = {k: v for k, v in os.environ.items() if k != 'PYTHONPATH'}
    out = subprocess.run([sys.executable, '-c', code], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.stdout.startswith('True '), out.stdout + out.stderr
