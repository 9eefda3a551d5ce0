# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ROS-free core: rotations, dynamics, integrators, the simulator, pacing and control laws.

Everything here imports numpy and scipy only (a test imports it with ``rclpy`` made
unimportable), so it can be used, and is tested, without a ROS installation.
"""
