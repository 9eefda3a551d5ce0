# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Small translations between ROS messages and plain Python values, shared by the nodes."""

import importlib
import math

from builtin_interfaces.msg import Time

NANOSECONDS_PER_SECOND = 1_000_000_000


def message_class(type_name):
    """Import the rclpy message class named ``pkg/msg/Name``."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def stamp_values(nanoseconds):
    """Return ``(sec, nanosec)`` of a ``builtin_interfaces/Time`` holding ``nanoseconds``."""
    return divmod(int(nanoseconds), NANOSECONDS_PER_SECOND)


def stamp_from_nanoseconds(nanoseconds, stamp=None):
    """Fill (or make) a ``builtin_interfaces/Time`` holding exactly ``nanoseconds``."""
    stamp = Time() if stamp is None else stamp
    stamp.sec, stamp.nanosec = stamp_values(nanoseconds)
    return stamp


def nanoseconds_from_stamp(stamp):
    """Return a ``builtin_interfaces/Time`` as integer nanoseconds."""
    return stamp.sec * NANOSECONDS_PER_SECOND + stamp.nanosec


def vector3_values(vector):
    """Return a ``geometry_msgs/Vector3`` as a tuple ``(x, y, z)``."""
    return (vector.x, vector.y, vector.z)


def set_vector3(vector, values):
    """Write three floats into a ``geometry_msgs/Vector3``."""
    x, y, z = values  # unpacked, not a generator: this runs for every published sample
    vector.x, vector.y, vector.z = float(x), float(y), float(z)


def quaternion_values(quaternion):
    """Return a ``geometry_msgs/Quaternion`` as ``(x, y, z, w)``."""
    return (quaternion.x, quaternion.y, quaternion.z, quaternion.w)


def set_quaternion(quaternion, values):
    """Write ``(x, y, z, w)`` into a ``geometry_msgs/Quaternion``."""
    x, y, z, w = values
    quaternion.x, quaternion.y, quaternion.z, quaternion.w = float(x), float(y), float(z), float(w)


def all_finite(values):
    """Return True when every value is a finite float."""
    return all(math.isfinite(v) for v in values)
