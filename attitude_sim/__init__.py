# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Spacecraft rigid-body attitude plant and attitude conversions for ROS 2 Jazzy.

The math (``rotations``, ``dynamics``, ``integrators``, ``simulator``) imports numpy and scipy
only; the nodes are thin rclpy shells around it.
"""
