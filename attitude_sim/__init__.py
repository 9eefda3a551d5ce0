# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Spacecraft rigid-body attitude plant and attitude conversions for ROS 2 Jazzy.

- :mod:`attitude_sim.core`: the math (rotations, dynamics, integrators, the simulator, pacing,
  control laws); numpy and scipy only, no ROS.
- :mod:`attitude_sim.nodes`: the ROS 2 nodes, thin rclpy shells around the core.
- :mod:`attitude_sim.tools`: the command-line converter, the bag recorder, the plot, the demo.
"""
