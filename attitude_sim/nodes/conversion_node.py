# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
conversion_node: attitude streams converted between representations, stamp and frame kept.

Conventions (those of ``docs/interface.md``): quaternions ``(x, y, z, w)``, Hamilton, the body's
orientation in the frame named by ``header.frame_id`` (``v_I = R(q) v_B``); angles in rad
unless ``degrees`` says otherwise. Euler vectors on the topics hold the angles in *reverse*
order of application: ``x`` = third rotation, ``y`` = second, ``z`` = first, so for 3-2-1
``(x, y, z) = (roll, pitch, yaw)`` exactly as on ``attitude/euler``, and for 3-1-3
``(omega, i, Omega)``.

Topics (private, so ``-r __ns:=/x`` or ``-r __node:=...`` move them, and each can be remapped
onto any orientation stream, e.g. ``-r ~/quaternion_in:=/attitude/quaternion``); reliable,
volatile, keep-last 1000 (see ``QOS``); every output carries its
input's ``header`` (stamp and frame_id) unchanged:

- ``~/quaternion_in`` (QuaternionStamped) -> ``~/euler_out`` (Vector3Stamped) and
  ``~/axis_angle_out`` (Vector3Stamped, the rotation vector ``a * phi``, ``phi`` in [0, pi]).
- ``~/euler_in`` (Vector3Stamped) -> ``~/quaternion_out`` (QuaternionStamped).
- ``~/imu_in`` (sensor_msgs/Imu) -> ``~/euler_out`` and ``~/euler_rates_out`` (Vector3Stamped:
  the Euler-angle rates from the Imu's ``angular_velocity``, body rates, by eq. 31; same
  reverse order).

Parameters (both changeable at run time; a change applies from the next message)

- ``sequence`` -- one of the 12 sequences ``'321'``, ``'313'``, ...; the integer ``313`` that
  ``-p sequence:=313`` yields on a command line is accepted as the string ``'313'``.
- ``degrees`` -- ``euler_out``, ``euler_in`` in deg and ``euler_rates_out`` in deg/s.
  ``axis_angle_out`` stays in rad whatever ``degrees`` says: it is a vector whose length is
  the angle, not a triple of angles, and rad is what every other tool reading it expects.

Choices where the contract is silent

- ``quaternion_out`` is unit with the canonical sign ``w >= 0``.
- Input quaternions are normalised; one further than ``NORM_WARNING`` from unit norm is
  converted with a throttled warning (it is likely a broken source). Zero or non-finite
  quaternions and Euler vectors are dropped with a throttled warning.
- Imu: ``orientation_covariance[0] == -1`` (REP 145: no orientation) skips the message
  (throttled info). ``angular_velocity_covariance[0] == -1`` or a non-finite angular velocity
  publishes ``euler_out`` but no rates for that message.
- Singular attitudes (gimbal lock: the middle angle at +-90 deg for Tait-Bryan sequences, 0 or
  180 deg for proper Euler ones): ``euler_out`` carries the contract's convention (third angle
  0, the first carries the rotation) with a throttled warning; ``euler_rates_out`` publishes
  nothing for that message (eq. 31 divides by zero there), with a throttled warning. No NaN
  is ever published.

Request and reply (the converter used as a service, e.g. by
:class:`attitude_sim.nodes.conversion_client.ConversionClient`)

- Each message taken from an input gives exactly one message on each output that input feeds,
  with the input's stamp and frame_id, or none at all: a caller correlates a reply with its
  request by stamp (and frame_id). Nothing is merged, repeated or reordered within a topic.
- A message is *dropped* (nothing published) when its quaternion or Euler vector is zero or
  not finite, or an Imu has no orientation; it is *partial* when an Imu gives ``euler_out``
  but no ``euler_rates_out`` (no or non-finite angular velocity, Euler-rate singularity).
  The caller learns it from the missing reply (a timeout) and from the counts on
  ``/diagnostics``.
- ``/diagnostics`` (diagnostic_msgs/DiagnosticArray), every ``DIAGNOSTICS_PERIOD_S``: one
  status ``<node>: conversions`` with, per input, ``<input>_received``, ``<input>_converted``
  (every output it feeds published), ``<input>_partial`` and ``<input>_dropped`` since start;
  level WARN when something was dropped since the previous status, else OK.

The per-message path uses the rotations module's plain-float single-rotation path and one
reused message object per output topic, and :func:`main` spins with rclpy's C++
``EventsExecutor`` where available (see :func:`attitude_sim.nodes.node_main.events_executor`):
it keeps up with a 2 kHz stream (see ``bench/bench_conversion_node.py``).
"""

import functools
import math
import sys

from attitude_sim.core.rotations import (body_rates_to_euler_rates, EULER_SEQUENCES,
                                         euler_to_quaternion, OutOfRangeError,
                                         quaternion_canonical, quaternion_to_euler,
                                         quaternion_to_rotation_vector)
from attitude_sim.nodes.log_throttle import Throttle
from attitude_sim.nodes.messages import all_finite, set_quaternion, set_vector3
from attitude_sim.nodes.node_main import events_executor, run_node
from attitude_sim.nodes.parameters import DeclaredParameters, ParameterSpec
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu

NODE_NAME = 'attitude_converter'
DEFAULT_SEQUENCE = '321'
# Inputs and outputs: reliable, volatile, keep-last 1000 (every publisher and subscriber a
# depth-10 endpoint matches, this one matches: depth is not part of QoS matching). Deep on
# both sides: at 2 kHz 10 messages are 5 ms, less than one scheduling hiccup of a Python
# process (a plain rclpy echo loses a third of a 2 kHz stream at depth 10 on a 2-core machine,
# none at depth 1000: bench/bench_conversion_node.py); and a writer's keep-last history
# overwrites samples a reliable reader has not acknowledged yet, so at depth 10 a reader
# slowed by a busy machine lost replies that it would otherwise have been sent again.
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
# Input norms further than this from 1 are normalised with a warning; float32 sources and
# typed values miss 1 by ~1e-7 and are normalised silently.
NORM_WARNING = 1e-3
WARN_THROTTLE_S = 2.0
SINGULAR_THROTTLE_S = 10.0
# Period of the request counts on /diagnostics, s (diagnostic_updater's default rate).
DIAGNOSTICS_PERIOD_S = 1.0
# REP 145: element 0 of a covariance = -1 means "this field holds no data".
NO_DATA = -1.0


CONVERSION_PARAMETERS = (
    ParameterSpec('sequence', 'string', DEFAULT_SEQUENCE,
                  'Euler sequence of euler_out, euler_in and euler_rates_out; the topic vectors '
                  'hold the angles in reverse order (x = third rotation, z = first).',
                  choices=tuple(sorted(EULER_SEQUENCES)), read_only=False,
                  integers_as_strings=True),
    ParameterSpec('degrees', 'bool', False,
                  'Euler angles in deg (euler_out, euler_in) and rates in deg/s '
                  '(euler_rates_out) instead of rad and rad/s; axis_angle_out stays in rad.',
                  read_only=False),
)


class _Output:
    """One output topic: its publisher and the one message object refilled for every input."""

    __slots__ = ('publisher', 'message', 'body', 'fill')

    def __init__(self, node, message_type, topic, field, fill):
        self.publisher = node.create_publisher(message_type, topic, QOS)
        self.message = message_type()
        self.body = getattr(self.message, field)  # the nested Vector3/Quaternion, refilled
        self.fill = fill

    def publish(self, header, values):
        # publish() serialises at once, so reusing the object is safe, and saves building a
        # message (the largest cost after rclpy's own) per input.
        self.message.header = header
        self.fill(self.body, values)
        self.publisher.publish(self.message)


class _InputCounts:
    """Messages taken from one input since start, by outcome; ``outputs``: how many it feeds."""

    __slots__ = ('outputs', 'converted', 'partial', 'dropped')

    def __init__(self, outputs):
        self.outputs = outputs
        self.converted = self.partial = self.dropped = 0

    def count(self, published):
        """Count one message that gave ``published`` outputs."""
        if published == self.outputs:
            self.converted += 1
        elif published:
            self.partial += 1
        else:
            self.dropped += 1


class ConversionNode(Node):
    """Converts quaternion, Euler and Imu streams into the other representations."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._logger = self.get_logger()
        # One throttled line per call site, as rclpy keeps (see log_throttle for why not its own).
        self._failed = Throttle(WARN_THROTTLE_S)
        self._bad_quaternion = Throttle(WARN_THROTTLE_S)
        self._unnormalised = Throttle(WARN_THROTTLE_S)
        self._gimbal_lock = Throttle(SINGULAR_THROTTLE_S)
        self._bad_euler = Throttle(WARN_THROTTLE_S)
        self._no_orientation = Throttle(WARN_THROTTLE_S)
        self._no_rates = Throttle(WARN_THROTTLE_S)
        self._bad_rates = Throttle(WARN_THROTTLE_S)
        self._rates_overflow = Throttle(WARN_THROTTLE_S)
        self._rate_singularity = Throttle(SINGULAR_THROTTLE_S)
        self._sequence = DEFAULT_SEQUENCE
        self._to_user = self._from_user = 1.0
        parameters = DeclaredParameters(self, CONVERSION_PARAMETERS,
                                        on_change=self._apply_parameters)
        self._apply_parameters(parameters.values)

        self._euler_out = _Output(self, Vector3Stamped, '~/euler_out', 'vector', set_vector3)
        self._axis_angle_out = _Output(self, Vector3Stamped, '~/axis_angle_out', 'vector',
                                       set_vector3)
        self._rates_out = _Output(self, Vector3Stamped, '~/euler_rates_out', 'vector',
                                  set_vector3)
        self._quaternion_out = _Output(self, QuaternionStamped, '~/quaternion_out',
                                       'quaternion', set_quaternion)
        self._counts = {}
        for message_type, topic, convert, outputs in (
                (QuaternionStamped, '~/quaternion_in', self._from_quaternion, 2),
                (Vector3Stamped, '~/euler_in', self._from_euler, 1),
                (Imu, '~/imu_in', self._from_imu, 2)):
            counts = self._counts[topic[2:]] = _InputCounts(outputs)
            self.create_subscription(message_type, topic, functools.partial(
                self._on_input, topic[2:], convert, counts), QOS)
        self._dropped_reported = 0
        self._diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', QOS)
        self.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_diagnostics)
        self._logger.info(f'converting with sequence {self._sequence}, '
                          f'{"degrees" if self._to_user != 1.0 else "radians"}')

    # -- parameters ---------------------------------------------------------------------------
    def _apply_parameters(self, changes):
        if 'sequence' in changes:
            self._sequence = changes['sequence']
        if 'degrees' in changes:
            self._to_user = math.degrees(1.0) if changes['degrees'] else 1.0
            self._from_user = math.radians(1.0) if changes['degrees'] else 1.0

    # -- the one path every input takes ---------------------------------------------------------
    def _on_input(self, topic, convert, counts, message):
        """Convert ``message`` with ``convert``, publish each ``(output, values)`` it gives."""
        try:
            results = convert(message)
        except (ValueError, ArithmeticError) as error:
            # Inputs are checked before conversion; this is the last line of "never dies on
            # input" for a case nobody foresaw.
            if self._failed.due():
                self._logger.error(f'{topic}: conversion failed ({error}); message dropped')
            results = ()
        header = message.header
        for output, values in results:
            output.publish(header, values)
        counts.count(len(results))

    def _publish_diagnostics(self):
        """Publish the request counts of every input on ``/diagnostics``."""
        dropped = sum(counts.dropped for counts in self._counts.values())
        name = self.get_fully_qualified_name()
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if dropped > self._dropped_reported else
            DiagnosticStatus.OK, name=f'{name}: conversions', hardware_id=name,
            message=f'{dropped - self._dropped_reported} input messages dropped since the '
            'previous status' if dropped > self._dropped_reported else 'converting')
        self._dropped_reported = dropped
        for topic, counts in self._counts.items():
            received = counts.converted + counts.partial + counts.dropped
            status.values += [KeyValue(key=f'{topic}_{key}', value=str(value)) for key, value in (
                ('received', received), ('converted', counts.converted),
                ('partial', counts.partial), ('dropped', counts.dropped))]
        message = DiagnosticArray(status=[status])
        message.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics.publish(message)

    def _unit_quaternion(self, quaternion, topic):
        """Return the normalised ``(x, y, z, w)`` of a message field, or None to drop it."""
        q = (quaternion.x, quaternion.y, quaternion.z, quaternion.w)
        norm = math.hypot(*q)  # exact scaling inside: no underflow, overflow only past 1.8e308
        if norm == math.inf and all_finite(q):
            largest = max(abs(v) for v in q)
            q = tuple(v / largest for v in q)
            norm = math.hypot(*q)
        if not (norm > 0.0 and math.isfinite(norm)):
            if self._bad_quaternion.due():
                self._logger.warning(f'{topic}: quaternion {q} is zero or not finite: dropped')
            return None
        if abs(norm - 1.0) > NORM_WARNING:
            if self._unnormalised.due():
                self._logger.warning(f'{topic}: quaternion of norm {norm:.6g}: normalised and '
                                     'converted')
        return (q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm)

    def _euler_angles(self, q, topic):
        """Euler angles of ``q`` in digit order, rad; a singular attitude is logged."""
        angles, singular = quaternion_to_euler(q, self._sequence, return_singular=True)
        if singular:
            if self._gimbal_lock.due():
                self._logger.warning(
                    f'{topic}: gimbal lock in sequence {self._sequence} (middle angle '
                    f'{math.degrees(angles[1]):.6g} deg): third angle published as 0, the first '
                    'carries the rotation')
        return angles

    def _to_topic(self, values):
        """Digit order (first rotation first) to the topic's x, y, z (third rotation first)."""
        scale = self._to_user
        return (values[2] * scale, values[1] * scale, values[0] * scale)

    # -- the three conversions: each returns the (output, values) pairs to publish -------------
    def _from_quaternion(self, message):
        q = self._unit_quaternion(message.quaternion, 'quaternion_in')
        if q is None:
            return ()
        return ((self._euler_out, self._to_topic(self._euler_angles(q, 'quaternion_in'))),
                (self._axis_angle_out, quaternion_to_rotation_vector(q)))

    def _from_euler(self, message):
        vector = message.vector
        scale = self._from_user
        angles = (vector.z * scale, vector.y * scale, vector.x * scale)
        if not all_finite(angles):
            if self._bad_euler.due():
                self._logger.warning(f'euler_in: non-finite angles {angles} dropped')
            return ()
        q = quaternion_canonical(euler_to_quaternion(angles, self._sequence))
        return ((self._quaternion_out, q),)

    def _from_imu(self, message):
        if message.orientation_covariance[0] == NO_DATA:
            if self._no_orientation.due():
                self._logger.info('imu_in: orientation_covariance[0] = -1 (no orientation): '
                                  'message skipped')
            return ()
        q = self._unit_quaternion(message.orientation, 'imu_in')
        if q is None:
            return ()
        angles = self._euler_angles(q, 'imu_in')
        euler = (self._euler_out, self._to_topic(angles))
        if message.angular_velocity_covariance[0] == NO_DATA:
            if self._no_rates.due():
                self._logger.info('imu_in: angular_velocity_covariance[0] = -1 (no rates): '
                                  'euler_out only')
            return (euler,)
        velocity = message.angular_velocity
        omega = (velocity.x, velocity.y, velocity.z)
        if not all_finite(omega):
            if self._bad_rates.due():
                self._logger.warning(f'imu_in: non-finite angular_velocity {omega}: euler_out '
                                     'only, no rates')
            return (euler,)
        try:
            rates, singular = body_rates_to_euler_rates(angles, omega, self._sequence,
                                                        return_singular=True)
        except OutOfRangeError:
            # Finite rates whose Euler rates would not be (1e305 rad/s near the singularity).
            if self._rates_overflow.due():
                self._logger.warning(f'imu_in: Euler-angle rates of {omega} exceed the float '
                                     'range: euler_out only, no rates')
            return (euler,)
        if singular:
            if self._rate_singularity.due():
                self._logger.warning(
                    f'imu_in: Euler-rate singularity of sequence {self._sequence} (middle angle '
                    f'{math.degrees(angles[1]):.6g} deg): no euler_rates_out for this message')
            return (euler,)
        # Rates first: a caller waiting for both replies then mostly finds the rates there
        # when euler_out arrives, and need not check for the singularity (see
        # conversion_client); the order across topics is not part of the contract.
        return (self._rates_out, self._to_topic(rates)), euler


def main(args=None):
    """Run conversion_node; exit 2 with one line on a bad start-up parameter or --ros-args."""
    return run_node('conversion_node', ConversionNode, events_executor, args=args)


if __name__ == '__main__':
    sys.exit(main())
