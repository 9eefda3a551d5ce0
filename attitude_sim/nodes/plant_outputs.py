# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's outputs: the per-sample state topics, ``/clock`` and ``/diagnostics``.

Every message of one sample carries the same stamp, the sample's simulation time. One message
object per topic is refilled for every sample: ``publish()`` serialises it at once, and building
fresh messages would cost more than the rest of a sample.
"""

import math

from attitude_sim.nodes.messages import set_quaternion, set_vector3, stamp_from_nanoseconds
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, QuaternionStamped, Vector3Stamped
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, MagneticField

# Reliable, volatile, keep-last 10: what `ros2 bag record`, RViz and PlotJuggler ask by default.
STATE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Only the newest time matters; reliable publishers also serve best-effort /clock readers.
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
# Diagnostic levels by name, for the statuses the node composes.
LEVELS = {'OK': DiagnosticStatus.OK, 'WARN': DiagnosticStatus.WARN,
          'ERROR': DiagnosticStatus.ERROR}


def create_output_publisher(node, message_type, topic, qos=STATE_QOS):
    """Create a publisher without QoS-event handlers (each is one more entity per cycle)."""
    return node.create_publisher(
        message_type, topic, qos,
        # An incompatible subscriber still warns on its own side.
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))


class SampleOutputs:
    """
    The state topics of every sample, and ``/clock`` when the plant publishes it.

    ``attitude/euler`` holds the 3-2-1 angles reversed from the Python API's digit order:
    ``x`` = roll, ``y`` = pitch, ``z`` = yaw.
    """

    def __init__(self, node, inertial_frame, body_frame, publish_clock):
        self._quaternion = QuaternionStamped()
        self._euler = Vector3Stamped()
        self._rates = Vector3Stamped()
        self._momentum = Vector3Stamped()
        self._imu = Imu()
        self._imu.linear_acceleration_covariance[0] = -1.0  # REP 145: no acceleration data
        for message, frame in ((self._quaternion, inertial_frame), (self._euler, inertial_frame),
                               (self._rates, body_frame), (self._momentum, inertial_frame),
                               (self._imu, body_frame)):
            message.header.frame_id = frame
        self._pub_quaternion = create_output_publisher(node, QuaternionStamped,
                                                       'attitude/quaternion')
        self._pub_euler = create_output_publisher(node, Vector3Stamped, 'attitude/euler')
        self._pub_rates = create_output_publisher(node, Vector3Stamped, 'attitude/body_rates')
        self._pub_imu = create_output_publisher(node, Imu, 'attitude/imu')
        self._pub_momentum = create_output_publisher(node, Vector3Stamped,
                                                     'attitude/angular_momentum')
        self._clock = Clock()
        self._pub_clock = (create_output_publisher(node, Clock, '/clock', CLOCK_QOS)
                           if publish_clock else None)

    def publish(self, sample):
        """Publish one sample on every state topic (``/clock`` first: the time it belongs to)."""
        if self._pub_clock is not None:
            stamp_from_nanoseconds(sample.time_ns, self._clock.clock)
            self._pub_clock.publish(self._clock)
        stamp = stamp_from_nanoseconds(sample.time_ns, self._quaternion.header.stamp)
        set_quaternion(self._quaternion.quaternion, sample.quaternion)
        self._pub_quaternion.publish(self._quaternion)
        euler = sample.euler  # (yaw, pitch, roll): the topic's x, y, z is the reverse
        for message, publisher, values in (
                (self._euler, self._pub_euler, (euler.roll, euler.pitch, euler.yaw)),
                (self._rates, self._pub_rates, sample.body_rates),
                (self._momentum, self._pub_momentum, sample.angular_momentum)):
            message.header.stamp = stamp
            set_vector3(message.vector, values)
            publisher.publish(message)
        imu = self._imu
        imu.header.stamp = stamp
        set_quaternion(imu.orientation, sample.quaternion)
        set_vector3(imu.angular_velocity, sample.body_rates)
        self._pub_imu.publish(imu)


class DiagnosticsOutput:
    """
    ``/diagnostics``: the plant's statuses, one ``DiagnosticArray`` each, stamped with sim time.

    Two statuses, named ``<node>: attitude plant`` (the simulated state: a function of the
    trajectory alone, so two runs with the same inputs publish the same messages) and
    ``<node>: pace and inputs`` (the wall clock and the other processes: achieved factor, late
    steps, commands refused, lockstep waits).
    """

    def __init__(self, node):
        self._publisher = create_output_publisher(node, DiagnosticArray, '/diagnostics')
        self._hardware_id = node.get_fully_qualified_name()

    def publish(self, status_name, time_ns, level, message, values):
        """Publish ``'<node>: <status_name>'`` at ``level`` ('OK', 'WARN', 'ERROR')."""
        status = DiagnosticStatus(level=LEVELS[level], name=f'{self._hardware_id}: {status_name}',
                                  hardware_id=self._hardware_id, message=message)
        status.values = [KeyValue(key=key, value=value) for key, value in values]
        array = DiagnosticArray(status=[status])
        stamp_from_nanoseconds(time_ns, array.header.stamp)
        self._publisher.publish(array)


class SpacecraftOutputs:
    """
    The per-sample topics of the spacecraft's configured parts (nothing for a free body).

    - with wheels: ``wheels/state`` (``JointState``, ``frame_id`` the body frame: ``name`` the
      wheel names, ``velocity`` their speeds relative to the body, rad/s, ``effort`` the torque
      on each after saturation, the speed limit and friction, N m; ``position`` empty: the
      wheels' angles do not enter the dynamics and are not simulated);
    - with an orbit: ``orbit/position`` (``PointStamped``, m) and ``orbit/velocity``
      (``Vector3Stamped``, m/s) in the inertial frame (ECI), and ``attitude/lvlh_quaternion``
      (``QuaternionStamped``, ``frame_id`` the LVLH frame: the body's orientation relative to
      LVLH, ``conj(q_LVLH) ⊗ q``);
    - with the magnetic field: ``environment/magnetic_field`` (``MagneticField``, body frame, T,
      the true field; covariance 0).
    """

    def __init__(self, node, sample, wheel_names, frames):
        inertial_frame, body_frame, lvlh_frame = frames
        self._topics = []  # (publisher, message, fill(message, sample))
        if sample.wheel_speeds:
            wheels = JointState()
            wheels.header.frame_id = body_frame
            wheels.name = list(wheel_names)
            self._add(node, 'wheels/state', wheels, _fill_wheels)
        if sample.position is not None:
            position = PointStamped()
            position.header.frame_id = inertial_frame
            self._add(node, 'orbit/position', position, _fill_position)
            velocity = Vector3Stamped()
            velocity.header.frame_id = inertial_frame
            self._add(node, 'orbit/velocity', velocity, _fill_velocity)
            lvlh = QuaternionStamped()
            lvlh.header.frame_id = lvlh_frame
            self._add(node, 'attitude/lvlh_quaternion', lvlh, _fill_lvlh)
        if sample.magnetic_field is not None:
            field = MagneticField()
            field.header.frame_id = body_frame
            self._add(node, 'environment/magnetic_field', field, _fill_field)

    def _add(self, node, topic, message, fill):
        self._topics.append((create_output_publisher(node, type(message), topic), message, fill))

    def publish(self, sample):
        """Publish one sample on each of these topics (after the state topics)."""
        if not self._topics:
            return
        stamp = stamp_from_nanoseconds(sample.time_ns)
        for publisher, message, fill in self._topics:
            message.header.stamp = stamp
            fill(message, sample)
            publisher.publish(message)


def _fill_wheels(message, sample):
    message.velocity = sample.wheel_speeds
    message.effort = sample.wheel_torques


def _fill_position(message, sample):
    set_vector3(message.point, sample.position)


def _fill_velocity(message, sample):
    set_vector3(message.vector, sample.velocity)


def _fill_lvlh(message, sample):
    set_quaternion(message.quaternion, sample.attitude_lvlh)


def _fill_field(message, sample):
    set_vector3(message.magnetic_field, sample.magnetic_field)


def spacecraft_status(sample, wheel_names):
    """
    Return ``(warning, values)`` the spacecraft's parts add to the state status.

    ``values``: with wheels ``wheel_momentum_norm_Nms`` (the wheels' share of the angular
    momentum) and per wheel ``wheel_<name>_speed_rad_s``, ``wheel_<name>_torque_saturated``
    (the command exceeds ``max_torque``), ``wheel_<name>_speed_limited`` (at ``max_speed``);
    with magnetorquers ``magnetorquer_<axis>_saturated`` for x, y, z. ``warning``: a sentence
    when a wheel is at its speed limit (its momentum is saturated), else None.
    """
    values, limited = [], []
    if sample.wheel_speeds:
        values.append(('wheel_momentum_norm_Nms', repr(math.hypot(*sample.wheel_momentum))))
        for name, speed, saturated, at_limit in zip(
                wheel_names, sample.wheel_speeds, sample.wheel_saturated,
                sample.wheel_speed_limited):
            values += [(f'wheel_{name}_speed_rad_s', repr(speed)),
                       (f'wheel_{name}_torque_saturated', str(saturated).lower()),
                       (f'wheel_{name}_speed_limited', str(at_limit).lower())]
            if at_limit:
                limited.append(repr(name))
    if sample.dipole_saturated is not None:
        values += [(f'magnetorquer_{axis}_saturated', str(flag).lower())
                   for axis, flag in zip('xyz', sample.dipole_saturated)]
    warning = None
    if limited:
        warning = f'wheel {", ".join(limited)} at its speed limit (momentum saturated)'
    return warning, values
