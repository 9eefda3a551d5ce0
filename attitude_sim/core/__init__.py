# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ROS-free core: rotations, dynamics and its terms, integrators, the simulator, control laws.

Dynamics: the attitude model (:mod:`.dynamics`), its torque terms (:mod:`.torques`), reaction
wheels (:mod:`.wheels`), the orbit (:mod:`.orbit`), the geomagnetic field (:mod:`.geomagnetic`),
and the spacecraft a configuration describes (:mod:`.spacecraft`).

Everything here imports numpy and scipy only (a test imports it with ``rclpy`` made
unimportable), so it can be used, and is tested, without a ROS installation.
"""
