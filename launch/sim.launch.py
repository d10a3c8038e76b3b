"""
Start actuator_node, in an optional namespace, logging to MCAP unless record:=false.

    ros2 launch hybrid_actuator_sim sim.launch.py
    ros2 launch hybrid_actuator_sim sim.launch.py preset:=terfenol_51mm_lvc623 \
        record:=false namespace:=left_blade
    ros2 launch hybrid_actuator_sim sim.launch.py params_file:=/path/to.yaml recorder:=true

``preset`` (when given) overrides the params file's, as ``-p preset:=NAME`` does. The node
writes its own log (``log.output``: ``log`` or ``actuator_<date>_<time>.mcap`` in the
working directory); ``recorder:=true`` adds recorder_node (``<log>_recorder.mcap``), for
other nodes' topics too.
"""

import datetime
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _nodes(context):
    parameters = [LaunchConfiguration('params_file').perform(context)]
    preset = LaunchConfiguration('preset').perform(context)
    if preset:  # after the file: it wins
        parameters.append({'preset': preset})
    log = os.path.abspath(LaunchConfiguration('log').perform(context) or
                          datetime.datetime.now().strftime('actuator_%Y%m%d_%H%M%S.mcap'))
    if LaunchConfiguration('record').perform(context).lower() == 'true':
        parameters.append({'log.output': log})
    namespace = LaunchConfiguration('namespace')
    return [
        Node(package='hybrid_actuator_sim', executable='actuator_node',
             name='hybrid_actuator', namespace=namespace, parameters=parameters,
             output='screen'),
        Node(package='hybrid_actuator_sim', executable='recorder_node',
             name='actuator_recorder', namespace=namespace, output='screen',
             parameters=[{'output': os.path.splitext(log)[0] + '_recorder.mcap'}],
             condition=IfCondition(LaunchConfiguration('recorder'))),
    ]


def generate_launch_description():
    share = get_package_share_directory('hybrid_actuator_sim')
    return LaunchDescription([
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'actuator.yaml'),
                              description='actuator_node parameter YAML'),
        DeclareLaunchArgument('preset', default_value='',
                              description="preset name or YAML path (empty: the file's)"),
        DeclareLaunchArgument('record', default_value='true',
                              description="the node writes its own MCAP log (log.output)"),
        DeclareLaunchArgument('log', default_value='',
                              description='its path (empty: actuator_<date>_<time>.mcap in '
                              'the cwd)'),
        DeclareLaunchArgument('recorder', default_value='false',
                              description='also run recorder_node (to <log>_recorder.mcap)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of both nodes'),
        OpaqueFunction(function=_nodes),
    ])
