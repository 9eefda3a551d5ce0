# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Launch the attitude_sim plant and converter, and optionally the slew controller.

    ros2 launch attitude_sim attitude_sim.launch.py
    ros2 launch attitude_sim attitude_sim.launch.py namespace:=sat1 use_controller:=true \
        target_euler_321:='[0.5236, -0.3491, 1.0472]'

Every node reads ``params_file`` (default: the installed ``config/attitude_sim.yaml``, whose
``/**`` section also gives the controller the plant's ``inertia`` and ``max_torque``). The
converter's ``~/quaternion_in`` is remapped to the plant's ``attitude/quaternion`` in the same
namespace, so ``<namespace>/attitude_converter/euler_out`` mirrors ``attitude/euler``. Set
``use_sim_time:=true`` when the plant publishes ``/clock`` (``publish_clock``).
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration, PathJoinSubstitution
from launch_ros.actions import Node
from launch_ros.substitutions import FindPackageShare

PACKAGE = 'attitude_sim'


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
                              description='Converter and controller follow /clock.'),
        Node(package=PACKAGE, executable='attitude_node', namespace=namespace,
             parameters=[params_file], output='screen'),
        Node(package=PACKAGE, executable='conversion_node', namespace=namespace,
             parameters=[params_file, use_sim_time],
             remappings=[('~/quaternion_in', 'attitude/quaternion')], output='screen'),
        Node(package=PACKAGE, executable='slew_controller', namespace=namespace,
             parameters=[params_file, use_sim_time,
                         {'target_euler_321': LaunchConfiguration('target_euler_321')}],
             condition=IfCondition(LaunchConfiguration('use_controller')), output='screen'),
    ])
