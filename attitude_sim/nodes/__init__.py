# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 nodes: thin rclpy shells that translate messages and parameters into core calls."""
