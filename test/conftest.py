# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Test-wide setup: keep DDS on this machine, in a domain of this run's own."""

import os

# Set before any test imports rclpy, and inherited by the node subprocesses the tests start,
# so parallel runs on one machine (or a developer's graph) never see each other.
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ['ROS_DOMAIN_ID'] = os.environ.get(
    'ATTITUDE_SIM_TEST_DOMAIN_ID', str(1 + os.getpid() % 100))
