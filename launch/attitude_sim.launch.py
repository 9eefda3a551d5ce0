# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Launch the attitude_sim plant and converter, and optionally the slew controller.

    ros2 launch attitude_sim attitude_sim.launch.py
    ros2 launch attitude_sim attitude_sim.launch.py namespace:=sat1 use_controller:=true \
        target_euler_321:='[0.5236, -0.3491, 1.0472]'
    ros2 launch attitude_sim attitude_sim.launch.py rviz:=true

Every node reads ``params_file`` (default: the installed ``config/attitude_sim.yaml``, whose
``/**`` section also gives the controller the plant's ``inertia`` and ``max_torque``). The
converter's ``~/quaternion_in`` is remapped to the plant's ``attitude/quaternion`` in the same
namespace, so ``<namespace>/attitude_converter/euler_out`` mirrors ``attitude/euler``. Set
``use_sim_time:=true`` when the plant publishes ``/clock`` (``publish_clock``).

``rviz:=true`` also starts ``rviz2`` with the installed ``layouts/attitude_sim.rviz`` (fixed
frame ``world``; the plant in the root namespace) when rviz2 is installed, and says how to get
it when it is not.
"""

import os

from ament_index_python.packages import get_package_share_directory, PackageNotFoundError
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, LogInfo, OpaqueFunction
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'attitude_sim'
RVIZ_CONFIG = 'layouts/attitude_sim.rviz'  # in the package's share directory


def rviz_or_message(context):
    """Start rviz2 with the shipped config when it is installed; else say how to get it."""
    try:
        get_package_share_directory('rviz2')
    except PackageNotFoundError:
        return [LogInfo(msg='rviz:=true, but rviz2 is not installed (Ubuntu: sudo apt install '
                            'ros-jazzy-rviz2); the plant runs without it. Or open the layout '
                            'in Foxglove: share/attitude_sim/layouts/attitude_sim.foxglove.json')]
    config = os.path.join(get_package_share_directory(PACKAGE), RVIZ_CONFIG)
    return [Node(package='rviz2', executable='rviz2', arguments=['-d', config],
                 parameters=[{'use_sim_time': LaunchConfiguration('use_sim_time')}],
                 output='screen')]


def generate_launch_description():
    """Return the plant + converter (+ controller) launch description."""
    namespace = LaunchConfiguration('namespace')
    params_file = LaunchConfiguration('params_file')
    use_sim_time = {'use_sim_time': LaunchConfiguration('use_sim_time')}
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of all nodes and their relative topics '
                                          '(e.g. sat1 for a second spacecraft).'),
        DeclareLaunchArgument('params_file', default_value=PathJoinSubstitution(
            [FindPackageShare(PACKAGE), 'config', 'attitude_sim.yaml']),
            description='Parameter file for every node.'),
        DeclareLaunchArgument('use_controller', default_value='false',
                              description='Also start slew_controller (true/false).'),
        DeclareLaunchArgument('target_euler_321', default_value='[0.0, 0.0, 0.0]',
                              description='Controller target (roll, pitch, yaw), rad.'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='Converter, controller and rviz2 follow /clock.'),
        DeclareLaunchArgument('rviz', default_value='false',
                              description='Also start rviz2 with the shipped layout '
                                          '(true/false).'),
        Node(package=PACKAGE, executable='attitude_node', namespace=namespace,
             parameters=[params_file], output='screen'),
        Node(package=PACKAGE, executable='conversion_node', namespace=namespace,
             parameters=[params_file, use_sim_time],
             remappings=[('~/quaternion_in', 'attitude/quaternion')], output='screen'),
        Node(package=PACKAGE, executable='slew_controller', namespace=namespace,
             parameters=[params_file, use_sim_time,
                         {'target_euler_321': LaunchConfiguration('target_euler_321')}],
             condition=IfCondition(LaunchConfiguration('use_controller')), output='screen'),
        OpaqueFunction(function=rviz_or_message,
                       condition=IfCondition(LaunchConfiguration('rviz'))),
    ])
