"""
Start actuator_node and, unless record:=false, recorder_node, in an optional namespace.

    ros2 launch hybrid_actuator_sim sim.launch.py
    ros2 launch hybrid_actuator_sim sim.launch.py params_file:=/path/to.yaml \
        record:=false namespace:=left_blade
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    share = get_package_share_directory('hybrid_actuator_sim')
    params_file = LaunchConfiguration('params_file')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('params_file',
                              default_value=os.path.join(share, 'config', 'pmn_pt.yaml'),
                              description='actuator_node parameter YAML'),
        DeclareLaunchArgument('record', default_value='true',
                              description='also run recorder_node (MCAP in the cwd)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of both nodes'),
        Node(package='hybrid_actuator_sim', executable='actuator_node',
             name='hybrid_actuator', namespace=namespace, parameters=[params_file],
             output='screen'),
        Node(package='hybrid_actuator_sim', executable='recorder_node',
             name='actuator_recorder', namespace=namespace, output='screen',
             condition=IfCondition(LaunchConfiguration('record'))),
    ])
