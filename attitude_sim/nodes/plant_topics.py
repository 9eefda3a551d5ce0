# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's published topics: one table of names, topics, types and frames.

The single source for everything that names the plant's outputs: the node creates its
publishers from it (:mod:`attitude_sim.nodes.plant_outputs`), the ``outputs`` parameter takes
its output names, the recorder's default topics include it, and the tests check the shipped
RViz, Foxglove and PlotJuggler layouts against it. Pure data (no message import), so any module
can read it cheaply.
"""

import importlib.util
from typing import NamedTuple


class PlantTopic(NamedTuple):
    """
    One topic attitude_node publishes.

    Attributes
    ----------
    output : str or None
        Its name in the ``outputs`` parameter; None for the topics ``outputs`` does not govern
        (``/diagnostics`` always, ``/clock`` with ``publish_clock``, the spacecraft's parts when
        they are configured).
    topic : str
        Topic name, relative to the node's namespace unless absolute.
    type_name : str
        ``pkg/msg/Type``.
    frame : str
        What ``header.frame_id`` holds: ``'inertial'`` (``inertial_frame_id``), ``'body'``
        (``body_frame_id``), ``'lvlh'`` (``lvlh_frame_id``), ``'sensor'`` (the sensor's
        ``<name>.frame_id``) or ``''`` (no frame). For
        ``attitude/markers`` the frame of every marker; for TF the parent frame of the
        transforms.

    """

    output: str
    topic: str
    type_name: str
    frame: str


PLANT_TOPICS = (
    PlantTopic('quaternion', 'attitude/quaternion', 'geometry_msgs/msg/QuaternionStamped',
               'inertial'),
    PlantTopic('euler', 'attitude/euler', 'geometry_msgs/msg/Vector3Stamped', 'inertial'),
    PlantTopic('body_rates', 'attitude/body_rates', 'geometry_msgs/msg/Vector3Stamped', 'body'),
    PlantTopic('imu', 'attitude/imu', 'sensor_msgs/msg/Imu', 'body'),
    PlantTopic('angular_momentum', 'attitude/angular_momentum',
               'geometry_msgs/msg/Vector3Stamped', 'inertial'),
    PlantTopic('odometry', 'attitude/odometry', 'nav_msgs/msg/Odometry', 'inertial'),
    PlantTopic('pose', 'attitude/pose', 'geometry_msgs/msg/PoseStamped', 'inertial'),
    PlantTopic('markers', 'attitude/markers', 'visualization_msgs/msg/MarkerArray', 'inertial'),
    PlantTopic('tf', '/tf', 'tf2_msgs/msg/TFMessage', 'inertial'),
    PlantTopic('tf', '/tf_static', 'tf2_msgs/msg/TFMessage', 'body'),
    # The spacecraft's parts, published when they are configured (wheels, an orbit, the field).
    PlantTopic(None, 'wheels/state', 'sensor_msgs/msg/JointState', 'body'),
    PlantTopic(None, 'orbit/position', 'geometry_msgs/msg/PointStamped', 'inertial'),
    PlantTopic(None, 'orbit/velocity', 'geometry_msgs/msg/Vector3Stamped', 'inertial'),
    PlantTopic(None, 'attitude/lvlh_quaternion', 'geometry_msgs/msg/QuaternionStamped', 'lvlh'),
    PlantTopic(None, 'environment/magnetic_field', 'sensor_msgs/msg/MagneticField', 'body'),
    # The sensors, published when they are in ``sensors`` (frame: each sensor's frame_id).
    PlantTopic(None, 'sensors/gyro', 'sensor_msgs/msg/Imu', 'sensor'),
    PlantTopic(None, 'sensors/star_tracker', 'sensor_msgs/msg/Imu', 'sensor'),
    PlantTopic(None, 'sensors/magnetometer', 'sensor_msgs/msg/MagneticField', 'sensor'),
    PlantTopic(None, 'sensors/sun', 'geometry_msgs/msg/Vector3Stamped', 'sensor'),
    PlantTopic(None, '/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', ''),
    PlantTopic(None, '/clock', 'rosgraph_msgs/msg/Clock', ''),
)
#: The values the ``outputs`` parameter accepts, in table order (its default: all of them).
OUTPUT_NAMES = tuple(dict.fromkeys(t.output for t in PLANT_TOPICS if t.output))
#: The topics of the spacecraft's parts: published only when the part is configured.
PART_TOPICS = ('wheels/state', 'orbit/position', 'orbit/velocity', 'attitude/lvlh_quaternion',
               'environment/magnetic_field')
#: The sensor topics: published only for the sensors in ``sensors``.
SENSOR_TOPICS = tuple(t.topic for t in PLANT_TOPICS if t.topic.startswith('sensors/'))
#: The outputs attitude_node had before the visual ones (one message per sample each).
STATE_OUTPUTS = ('quaternion', 'euler', 'body_rates', 'imu', 'angular_momentum')
#: TF needs ``tf2_msgs``, part of every ROS 2 install but not of the PyPI wheels.
TF_AVAILABLE = importlib.util.find_spec('tf2_msgs') is not None


def topic_of(output):
    """Return the :class:`PlantTopic` of ``output`` (its first, for TF: ``/tf``)."""
    return next(t for t in PLANT_TOPICS if t.output == output)


def row_of(topic):
    """Return the :class:`PlantTopic` of the topic named ``topic``."""
    return next(t for t in PLANT_TOPICS if t.topic == topic)


def published_topics():
    """Return ``{topic: type_name}`` of every topic the plant can publish here (TF if any)."""
    return {t.topic: t.type_name for t in PLANT_TOPICS if t.output != 'tf' or TF_AVAILABLE}
