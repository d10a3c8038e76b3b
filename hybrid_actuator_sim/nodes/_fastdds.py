"""
On request, give our nodes a shared-memory transport that outlasts a host stall.

Fast DDS declares a shared-memory port dead when its reader has not answered its health
check for ``healthy_check_timeout_ms`` (1 s by default). A recorder that the host stopped
for 1.5-3 s then sometimes resumed to a stream that never came back, on any topic and
with no error: 10 of 42 trials at 3 s, against 0 of 30 with this profile
(``benchmarks/recorder_stall.py``). The timeout is written into the port by the participant
that creates it, the reader, so each node's own profile protects what that node receives:
the recorder its log, the actuator its commands.

:data:`PROFILE` (beside this file) keeps Fast DDS's two built-in transports, shared memory
and UDPv4 (with rmw_fastrtps's LOCALHOST peer range, 32), and sets that timeout to 30 s.

It is not the default, because the timeout cuts both ways: a port left behind by a
process killed with SIGKILL is only reclaimed after it, and the next participant that
takes the same port held its writers up to that long (seen: 8 s of silence in the test
after a killed recorder). So it is used only where :data:`REQUEST` is ``1`` in the
environment, and the user left Fast DDS to its defaults: no profile file of their own, no
built-in transport choice, Fast DDS as the rmw.
"""

import os

__all__ = ['PROFILE', 'PROFILE_VARIABLE', 'REQUEST', 'use_patient_shared_memory']

PROFILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'fastdds_patient_shm.xml')
PROFILE_VARIABLE = 'FASTDDS_DEFAULT_PROFILES_FILE'
REQUEST = 'HYBRID_ACTUATOR_SIM_PATIENT_SHM'  # '1': use PROFILE
#: Environment variables by which a user configures Fast DDS; any of them set: hands off.
_USER_CHOICES = (PROFILE_VARIABLE, 'FASTRTPS_DEFAULT_PROFILES_FILE',
                 'FASTDDS_BUILTIN_TRANSPORTS', 'SKIP_DEFAULT_XML')
#: The file Fast DDS loads from the working directory when no variable names one.
_WORKING_DIRECTORY_PROFILE = 'DEFAULT_FASTDDS_PROFILES.xml'
_FAST_DDS_RMWS = ('', 'rmw_fastrtps_cpp', 'rmw_fastrtps_dynamic_cpp')


def use_patient_shared_memory(environ=os.environ, cwd='.'):
    """
    Point Fast DDS at :data:`PROFILE` if asked to, before rclpy starts; return why not, or None.

    Call it before ``rclpy.init``: Fast DDS reads its profiles when the first participant is
    made. The reason returned says which choice of the user's was left alone.
    """
    if environ.get(REQUEST) != '1':
        return f'{REQUEST} is not 1'
    rmw = environ.get('RMW_IMPLEMENTATION', '')
    if rmw not in _FAST_DDS_RMWS:
        return f'RMW_IMPLEMENTATION is {rmw}'
    for name in _USER_CHOICES:
        if environ.get(name):
            return f'{name} is set'
    if os.path.exists(os.path.join(cwd, _WORKING_DIRECTORY_PROFILE)):
        return f'{_WORKING_DIRECTORY_PROFILE} is in the working directory'
    environ[PROFILE_VARIABLE] = PROFILE
    return None
