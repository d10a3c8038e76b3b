"""Packaging for pip and colcon (ament_python)."""

from glob import glob
import os
import sys

from setuptools import find_packages, setup

package_name = 'hybrid_actuator_sim'

# PyPI wheels of ROS 2 (Kilted) for machines without a ROS install. Optional, so that a
# sourced ROS install is never shadowed by wheels.
ROS_WHEELS = [
    'ros-rclpy', 'ros-std-msgs', 'ros-sensor-msgs', 'ros-diagnostic-msgs',
    'ros-rosgraph-msgs', 'ros-std-srvs', 'ros-rmw-fastrtps-cpp',
    'ros-ament-flake8', 'ros-ament-pep257',  # the ament_python linter tests
]

DATA_FILES = [
    ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
    ('share/' + package_name, ['package.xml']),
    ('share/' + package_name + '/config', glob('config/*.yaml')),
    ('share/' + package_name + '/config/presets', glob('config/presets/*.yaml')),
    ('share/' + package_name + '/config/studies', glob('config/studies/*.yaml')),
    ('share/' + package_name + '/config/foxglove', glob('config/foxglove/*.json')),
    ('share/' + package_name + '/config/plotjuggler', glob('config/plotjuggler/*.xml')),
    ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
]
# A wheel (pip) puts console scripts in bin/, but 'ros2 run' looks in lib/<package>/: ship
# small wrappers there. colcon builds with setup.cfg's install_scripts into lib/<package>/
# already, so they are left out of its (non-wheel) builds.
if any(cmd in sys.argv for cmd in ('bdist_wheel', 'editable_wheel')):
    DATA_FILES.append(('lib/' + package_name, glob('scripts/lib/*')))

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*']),
    package_data={'hybrid_actuator_sim.nodes': ['*.xml']},  # the Fast DDS profile
    data_files=DATA_FILES,
    install_requires=['setuptools', 'numpy', 'scipy', 'PyYAML'],
    extras_require={
        # flake8/pydocstyle: what the ament_flake8/ament_pep257 wheels run but do not pull in;
        # pytest-xdist: scripts/test.sh runs the tests that keep no wall clock on both cores.
        'test': ['pytest', 'pytest-xdist', 'colcon-common-extensions', 'rosbags', 'flake8',
                 'pydocstyle'],
        'plot': ['matplotlib', 'plotly'],  # PNG plots; the report's HTML page
        'mcap': ['mcap', 'mcap-ros2-support'],
        # Distributed sweeps, calibration and studies (hybrid_actuator_sim.execution).
        'study': ['dask[distributed]'],
        'ros': ROS_WHEELS,
    },
    zip_safe=True,
    maintainer='hybrid_actuator_sim developers',
    maintainer_email='hybrid-actuator-sim@example.org',
    description='Real-time simulator of a compact hybrid electro-hydraulic actuator '
                '(smart-material pump, reed valves, output cylinder) as a ROS 2 node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'hybrid-actuator-sweep = hybrid_actuator_sim.cli.sweep:main',
            'actuator_node = hybrid_actuator_sim.nodes.start_actuator:main',
            'recorder_node = hybrid_actuator_sim.nodes.recorder_node:main',
            'hybrid-actuator-report = hybrid_actuator_sim.cli.report:main',
            'hybrid-actuator-calibrate = hybrid_actuator_sim.cli.calibrate:main',
            'hybrid-actuator-study = hybrid_actuator_sim.cli.study:main',
            'hybrid-actuator-replay = hybrid_actuator_sim.cli.replay:main',
            'hybrid-actuator-command = hybrid_actuator_sim.nodes.command_cli:main',
        ],
    },
    python_requires='>=3.10',
    long_description=open(os.path.join(os.path.dirname(__file__), 'README.md'),
                          encoding='utf-8').read() if os.path.exists('README.md') else '',
    long_description_content_type='text/markdown',
)
