# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's outputs: the per-sample topics, ``/clock`` and ``/diagnostics``.

Which topics exist is the ``outputs`` parameter (names from the table in
:mod:`attitude_sim.nodes.plant_topics`, which also gives every topic's name and type); the
visual ones (Odometry, Pose, markers, TF) are filled by :mod:`attitude_sim.nodes.visualization`.
Every message of one sample carries the same stamp, the sample's simulation time. Each topic
has a template message (frames and constants set once) and a function of the sample giving the
values of its changing fields, which :mod:`attitude_sim.nodes.cdr` packs into the template's
CDR bytes: rclpy's conversion of a message object costs more than the rest of a sample, and
filling one and reading it back costs more than the packing. The markers, a few times a second,
are filled as a message and packed from it. A topic with no subscriber is neither computed nor
written, and the writes are queued in the node's outbox, which sends them when the callback
ends (:mod:`attitude_sim.nodes.outbox`).
"""

import copy
import math

from attitude_sim.core.scene import body_pose, Decimator
from attitude_sim.nodes.cdr import message_sender, output_sender
from attitude_sim.nodes.messages import message_class, stamp_from_nanoseconds, stamp_values
from attitude_sim.nodes.parameters import ParameterSpec, Range
from attitude_sim.nodes.plant_parameters import wheel_axes
from attitude_sim.nodes.plant_topics import OUTPUT_NAMES, row_of, TF_AVAILABLE, topic_of
from attitude_sim.nodes.visualization import (MARKERS_CHANGING, mount_transforms,
                                              part_arrow_sets, POSE_CHANGING, POSE_VALUES,
                                              PoseMessages, SceneMarkers, TF_CHANGING)
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, QuaternionStamped, Vector3Stamped
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState, MagneticField

try:
    from tf2_msgs.msg import TFMessage
except ImportError:  # not in the PyPI ROS 2 wheels: TF is off there (said once at start-up)
    TFMessage = None

# Reliable, volatile, keep-last 10: what `ros2 bag record`, RViz and PlotJuggler ask by default.
STATE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Only the newest time matters; reliable publishers also serve best-effort /clock readers.
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
# As tf2_ros's TransformBroadcaster and StaticTransformBroadcaster.
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
TF_STATIC_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                           durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Diagnostic levels by name, for the statuses the node composes.
LEVELS = {'OK': DiagnosticStatus.OK, 'WARN': DiagnosticStatus.WARN,
          'ERROR': DiagnosticStatus.ERROR}

#: The parameters of the outputs (part of attitude_node's table, see ``plant_parameters``).
OUTPUT_PARAMETERS = (
    ParameterSpec('outputs', 'strings', list(OUTPUT_NAMES),
                  'Outputs to publish (default: all): ' + ', '.join(OUTPUT_NAMES) + '. '
                  '/diagnostics is always published, /clock with publish_clock.',
                  choices=OUTPUT_NAMES),
    ParameterSpec('markers_rate', 'double', 5.0,
                  'attitude/markers updates per second of simulation time, Hz (at most one per '
                  'sample).', bounds=Range(0.001, 10000.0)),
    ParameterSpec('marker_mass', 'double', 12.0,
                  'Nominal mass that sizes the body box of attitude/markers, kg: the uniform box '
                  'of this mass with the principal moments of inertia.', bounds=Range(1e-6, 1e9)),
    ParameterSpec('markers_momentum_scale', 'double', 0.0,
                  'Length of the angular-momentum arrow of attitude/markers per N m s, m; 0 = '
                  'direction only, 1.5 times the body axes long.', bounds=Range(0.0, 1e9)),
)


def create_output_publisher(node, message_type, topic, qos=STATE_QOS):
    """Create a publisher without QoS-event handlers (each is one more entity per cycle)."""
    return node.create_publisher(
        message_type, topic, qos,
        # An incompatible subscriber still warns on its own side.
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))


def table_publisher(node, row, qos=STATE_QOS):
    """Return the publisher of a :class:`~attitude_sim.nodes.plant_topics.PlantTopic` row."""
    return create_output_publisher(node, message_class(row.type_name), row.topic, qos)


def output_writer(node, publisher, message, changing, outbox):
    """
    Return ``(send(values), listened)`` for a publisher's per-sample message.

    ``send`` as :func:`~attitude_sim.nodes.cdr.output_sender` makes it from the template
    ``message``, into ``outbox``; ``listened`` is the publisher's
    :class:`~attitude_sim.nodes.outbox.Listened`: compute the values and send only while
    ``listened.heard``.
    """
    return (output_sender(publisher, message, changing, outbox, node.get_logger().info),
            outbox.track(publisher))


def table_writer(node, row, message, changing, outbox, qos=STATE_QOS):
    """
    Return :func:`output_writer`'s pair for a row's per-sample message, stamp first.

    ``message`` is the template, complete but for ``header.stamp`` and the fields ``changing``
    names: every other field is fixed from now on. ``send`` takes the stamp's two values
    (:func:`~attitude_sim.nodes.messages.stamp_values`) and then those of ``changing``.
    """
    return output_writer(node, table_publisher(node, row, qos), message,
                         ('header.stamp',) + tuple(changing), outbox)


class SampleOutputs:
    """
    The topics of every sample that ``outputs`` selects, and ``/clock`` when published.

    ``attitude/euler`` holds the 3-2-1 angles reversed from the Python API's digit order:
    ``x`` = roll, ``y`` = pitch, ``z`` = yaw.

    Parameters
    ----------
    node : rclpy.node.Node
        The plant; logs once whether TF is on.
    values : dict
        The plant's parameter values: ``outputs``, ``inertial_frame_id``, ``body_frame_id``,
        ``publish_clock``, ``markers_rate``, ``marker_mass``, ``markers_momentum_scale``, and
        the parts the markers show (``wheel_names``, ``wheel_axes``,
        ``magnetorquer_max_dipole``).
    inertia : attitude_sim.core.dynamics.Inertia
        Sizes the body's box in ``attitude/markers``.
    outbox : attitude_sim.nodes.outbox.Outbox
        Takes the writes and tracks these topics' subscribers; the node refreshes and flushes
        it.
    mounts : sequence of (frame_id, translation, rotation)
        Frames fixed in the body (sensors) for ``/tf_static``, see
        :func:`~attitude_sim.nodes.visualization.mount_transforms`.

    """

    def __init__(self, node, values, inertia, outbox, mounts=()):
        selected = set(values['outputs'])
        inertial, body = values['inertial_frame_id'], values['body_frame_id']
        frames = {'inertial': inertial, 'body': body}
        self._state_writers = []  # (send(values), values(stamp, sample), Listened)
        self._pose_writers = []  # (send(values), values(stamp, body pose), Listened)

        for output, (changing, output_values) in _STATE_WRITERS.items():
            if output not in selected:
                continue
            row = topic_of(output)
            message = message_class(row.type_name)()
            message.header.frame_id = frames[row.frame]
            if output == 'imu':
                message.linear_acceleration_covariance[0] = -1.0  # REP 145: no acceleration
            send, listened = table_writer(node, row, message, changing, outbox)
            self._state_writers.append((send, output_values, listened))

        poses = PoseMessages(inertial, body)
        for output in ('odometry', 'pose'):
            if output in selected:
                send, listened = table_writer(node, topic_of(output), getattr(poses, output),
                                              POSE_CHANGING[output], outbox)
                self._pose_writers.append((send, POSE_VALUES[output], listened))
        self._outbox = outbox
        self._mounts = ()
        if 'tf' not in selected:
            node.get_logger().info("TF off: 'tf' is not in outputs")
        elif not TF_AVAILABLE:
            node.get_logger().info(
                'TF off: tf2_msgs cannot be imported here (the PyPI ROS 2 wheels lack it); '
                'attitude/odometry and attitude/pose carry the same pose')
        else:
            send, listened = output_writer(node, table_publisher(node, row_of('/tf'), TF_QOS),
                                           TFMessage(transforms=[poses.transform]),
                                           TF_CHANGING, outbox)
            self._pose_writers.append((send, POSE_VALUES['tf'], listened))
            if mounts:
                self._mounts, self._body_frame = mounts, body
                self._pub_static = table_publisher(node, row_of('/tf_static'), TF_STATIC_QOS)
            node.get_logger().info(f'TF on: {inertial} -> {body} on /tf')

        self._markers = self._marker_schedule = None
        if 'markers' in selected:
            arrow_sets = part_arrow_sets(wheel_axes(values)[0],
                                         bool(values['magnetorquer_max_dipole']))
            self._marker_stamp = Time()  # every marker's stamp: one object, refilled
            self._markers = SceneMarkers(self._marker_stamp, inertial, inertia,
                                         values['marker_mass'],
                                         values['markers_momentum_scale'], arrow_sets)
            self._pub_markers = table_publisher(node, topic_of('markers'))
            self._send_markers = message_sender(self._pub_markers, self._markers.array,
                                                MARKERS_CHANGING, outbox,
                                                node.get_logger().info)
            self._markers_listened = outbox.track(self._pub_markers)
            self._marker_schedule = Decimator(values['markers_rate'])

        clock = row_of('/clock')
        self._send_clock = None
        if values['publish_clock']:
            self._send_clock, self._clock_listened = output_writer(
                node, table_publisher(node, clock, CLOCK_QOS), message_class(clock.type_name)(),
                ('clock',), outbox)

    def reset(self):
        """Start over at t = 0: the markers show the first sample after a reset again."""
        if self._marker_schedule is not None:
            self._marker_schedule.restart()

    def publish(self, sample):
        """Publish one sample on every selected topic heard (``/clock`` first: its time)."""
        stamp = stamp_values(sample.time_ns)
        if self._send_clock is not None and self._clock_listened.heard:
            self._send_clock(stamp)
        for send, output_values, listened in self._state_writers:
            if listened.heard:
                send(output_values(stamp, sample))
        pose = None
        for send, output_values, listened in self._pose_writers:
            if listened.heard:
                if pose is None:
                    pose = body_pose(sample, sample.position, sample.velocity)  # None: no orbit
                send(output_values(stamp, pose))
        if self._mounts:
            # Once, with the first sample.
            static = TFMessage(transforms=mount_transforms(
                self._body_frame, self._mounts, Time(sec=stamp[0], nanosec=stamp[1])))
            self._outbox.put(self._pub_static.publish, static)
            self._mounts = ()
        # The schedule runs whoever listens, so the markers keep their sample times.
        if self._markers is not None and self._marker_schedule.due(sample.time_ns) and \
                self._markers_listened.heard:
            self._marker_stamp.sec, self._marker_stamp.nanosec = stamp
            array = self._markers.fill(pose or body_pose(sample, sample.position),
                                       sample.angular_momentum)
            if array is self._markers.array:
                self._send_markers(array)
            else:  # the first array, with its DELETEALL: a shape of its own, sent as a copy
                self._outbox.put(self._pub_markers.publish, copy.deepcopy(array))


# The state outputs in table order: (the fields that change, their values(stamp, sample)),
# each in the message's field order (CdrLayout.pack).
_STATE_WRITERS = {
    'quaternion': (('quaternion',), lambda stamp, sample: (*stamp, *sample.quaternion)),
    # Euler321 is (yaw, pitch, roll): the topic's x, y, z is the reverse.
    'euler': (('vector',), lambda stamp, sample: (*stamp, *reversed(sample.euler))),
    'body_rates': (('vector',), lambda stamp, sample: (*stamp, *sample.body_rates)),
    'imu': (('orientation', 'angular_velocity'),
            lambda stamp, sample: (*stamp, *sample.quaternion, *sample.body_rates)),
    'angular_momentum': (('vector',),
                         lambda stamp, sample: (*stamp, *sample.angular_momentum)),
}


class DiagnosticsOutput:
    """
    ``/diagnostics``: the plant's statuses, one ``DiagnosticArray`` each, stamped with sim time.

    Two statuses, named ``<node>: attitude plant`` (the simulated state: a function of the
    trajectory alone, so two runs with the same inputs publish the same messages) and
    ``<node>: pace and inputs`` (the wall clock and the other processes: achieved factor, late
    steps, commands refused, lockstep waits).
    """

    def __init__(self, node, outbox):
        self._publish = table_publisher(node, row_of('/diagnostics')).publish
        self._outbox = outbox
        self._hardware_id = node.get_fully_qualified_name()

    def publish(self, status_name, time_ns, level, message, values):
        """Publish ``'<node>: <status_name>'`` at ``level`` ('OK', 'WARN', 'ERROR')."""
        status = DiagnosticStatus(level=LEVELS[level], name=f'{self._hardware_id}: {status_name}',
                                  hardware_id=self._hardware_id, message=message)
        status.values = [KeyValue(key=key, value=value) for key, value in values]
        array = DiagnosticArray(status=[status])
        stamp_from_nanoseconds(time_ns, array.header.stamp)
        self._outbox.put(self._publish, array)  # a message of its own: queued as it is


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

    def __init__(self, node, sample, wheel_names, frames, outbox):
        inertial_frame, body_frame, lvlh_frame = frames
        self._outbox = outbox
        self._topics = []  # (send(values), values(stamp, sample), Listened)
        if sample.wheel_speeds:
            wheels = JointState(name=list(wheel_names), velocity=sample.wheel_speeds,
                                effort=sample.wheel_torques)
            self._add(node, 'wheels/state', wheels, body_frame, ('velocity', 'effort'),
                      lambda stamp, s: (*stamp, *s.wheel_speeds, *s.wheel_torques))
        if sample.position is not None:
            self._add(node, 'orbit/position', PointStamped(), inertial_frame, ('point',),
                      lambda stamp, s: (*stamp, *s.position))
            self._add(node, 'orbit/velocity', Vector3Stamped(), inertial_frame, ('vector',),
                      lambda stamp, s: (*stamp, *s.velocity))
            self._add(node, 'attitude/lvlh_quaternion', QuaternionStamped(), lvlh_frame,
                      ('quaternion',), lambda stamp, s: (*stamp, *s.attitude_lvlh))
        if sample.magnetic_field is not None:
            self._add(node, 'environment/magnetic_field', MagneticField(), body_frame,
                      ('magnetic_field',), lambda stamp, s: (*stamp, *s.magnetic_field))

    def _add(self, node, topic, message, frame_id, changing, output_values):
        message.header.frame_id = frame_id
        send, listened = table_writer(node, row_of(topic), message, changing, self._outbox)
        self._topics.append((send, output_values, listened))

    def publish(self, sample):
        """Publish one sample on each of these topics heard (after the state topics)."""
        if not self._topics:
            return
        stamp = stamp_values(sample.time_ns)
        for send, output_values, listened in self._topics:
            if listened.heard:
                send(output_values(stamp, sample))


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
