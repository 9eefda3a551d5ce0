# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
slew_controller: a reference attitude controller node closing the loop around attitude_node.

A thin ROS shell around :class:`attitude_sim.core.control.SlewController` (the control law, its
gains and their meaning are documented there). Start it next to the plant::

    ros2 run attitude_sim slew_controller --ros-args \
        -p inertia:="[0.185, 0.144, 0.061]" -p max_torque:=0.002 \
        -p target_euler_321:="[0.5236, -0.3491, 1.0472]"

Subscribes ``attitude/quaternion`` (``QuaternionStamped``) and ``attitude/body_rates``
(``Vector3Stamped``) -- with ``actuator: wheels`` also ``wheels/state`` (``JointState``, the
wheel speeds) -- and pairs them by stamp; for every complete state it publishes

- ``torque`` (``Vector3Stamped``, N m, frame_id '' = body axes), stamped with the state's stamp;
  with ``actuator: wheels`` instead ``wheels/command`` (``JointState``: ``name`` the
  controller's ``wheel_names``, ``effort`` the motor torques ``u = -pinv(G) T``, N m, so that
  the body feels the law's torque ``T``), stamped likewise,
- ``slew/error`` (``Vector3Stamped``, rad, body axes, frame_id of the body rates): the error
  rotation vector from the target to the body attitude; its norm is the pointing error,

and logs the pointing error in degrees every few seconds. A user writing their own controller
replaces :meth:`SlewControllerNode._on_state` and keeps the rest.

Parameters: ``inertia`` (as the plant's), ``target_quaternion`` ``(x, y, z, w)`` or
``target_euler_321`` ``(roll, pitch, yaw)`` rad (give one, or both only if they agree; neither =
identity), ``natural_frequency`` (rad/s), ``damping_ratio``, ``max_torque`` (N m per axis of the
body torque, 0 = none), ``actuator`` (``torque`` or ``wheels``) and, for the wheels, the plant's
``wheel_names``, ``wheel_axes`` and ``wheel_inertia`` (the same parameter file serves both). All
but ``inertia``, ``actuator`` and the wheels can be changed at run time, e.g. ``ros2 param set
/slew_controller target_euler_321 "[0.0, 0.0, 1.0]"`` starts a new slew.
"""

import math
import sys

from attitude_sim.core.control import SlewController
from attitude_sim.core.wheels import WheelArray
from attitude_sim.nodes.log_throttle import Throttle
from attitude_sim.nodes.messages import (nanoseconds_from_stamp, quaternion_values, set_vector3,
                                         vector3_values)
from attitude_sim.nodes.node_main import events_executor, run_node
from attitude_sim.nodes.parameters import DeclaredParameters, ParameterError, ParameterSpec, Range
from attitude_sim.nodes.plant_parameters import (attitude_from_parameters, check_wheels, INERTIA,
                                                 nonzero_quaternion, per_wheel, WHEEL_AXES,
                                                 wheel_axes, WHEEL_INERTIA, WHEEL_NAMES)
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

# Outputs: the plant's QoS (reliable, volatile, keep-last 10), what recorders and RViz expect.
OUTPUT_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Inputs: a controller must act on the newest state. A deep queue would make a controller that
# falls behind (a plant faster than real time) work through stale samples, one sample of
# command delay per queued message; with 2 the delay stays under two publish periods and a
# quaternion still finds the body rates of its own stamp.
INPUT_QOS = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE)
# States whose other half never arrived are forgotten beyond this many (e.g. after a reset).
MAX_PENDING_STATES = 50
LOG_PERIOD_S = 5.0

CONTROLLER_PARAMETERS = (
    INERTIA,
    ParameterSpec('target_quaternion', 'doubles', None,
                  'Target attitude (x, y, z, w), body orientation in the inertial frame; '
                  'normalised. Not set: identity.', lengths=(4,), check=nonzero_quaternion,
                  read_only=False),
    ParameterSpec('target_euler_321', 'doubles', None,
                  'Target attitude as 3-2-1 Euler angles (roll, pitch, yaw), rad; may be given '
                  'with target_quaternion only if both agree.', lengths=(3,), read_only=False),
    ParameterSpec('natural_frequency', 'double', 0.2,
                  'Closed-loop natural frequency wn, rad/s (Kp = wn^2 I).',
                  bounds=Range(1e-6, 100.0), read_only=False),
    ParameterSpec('damping_ratio', 'double', 1.0,
                  'Closed-loop damping ratio zeta (Kd = 2 zeta wn I); 1 = critical.',
                  bounds=Range(1e-3, 10.0), read_only=False),
    ParameterSpec('max_torque', 'double', 0.0,
                  'Per-axis saturation of the body torque, N m; 0 = none.',
                  bounds=Range(0.0, 1e9), read_only=False),
    ParameterSpec('actuator', 'string', 'torque',
                  "What the controller commands: torque (the plant's torque input) or wheels "
                  '(wheels/command, from wheels/state; needs wheel_names, wheel_axes and '
                  "wheel_inertia as the plant's).", choices=('torque', 'wheels')),
    WHEEL_NAMES,
    WHEEL_AXES,
    WHEEL_INERTIA,
)


def target_from(values):
    """Return the target quaternion from the two optional parameters (either-or, as the plant)."""
    return attitude_from_parameters(values['target_quaternion'], values['target_euler_321'],
                                    ('target_quaternion', 'target_euler_321'))[0]


def check_controller(values):
    """Refuse controller parameters that do not go together (start-up and run time)."""
    target_from(values)
    if values['actuator'] == 'wheels' and not values['wheel_names']:
        raise ParameterError('actuator', 'wheels needs wheel_names, wheel_axes and wheel_inertia '
                             "(as the plant's)")
    check_wheels(values, ('wheel_inertia',))


def wheels_from(values):
    """Return ``(WheelArray or None, warnings)``: the wheels the controller commands."""
    if values['actuator'] != 'wheels':
        return None, []
    axes, warnings = wheel_axes(values)
    return WheelArray(axes, per_wheel(values, 'wheel_inertia', len(axes))), warnings


class SlewControllerNode(Node):
    """Commands ``torque`` from the plant's state to slew to and hold a target attitude."""

    def __init__(self, **kwargs):
        super().__init__('slew_controller', **kwargs)
        values = DeclaredParameters(self, CONTROLLER_PARAMETERS, check_controller,
                                    self._apply_parameters).values
        wheels, warnings = wheels_from(values)
        for warning in warnings:
            self.get_logger().warning(warning)
        self._law = SlewController(values['inertia'], target_from(values),
                                   values['natural_frequency'], values['damping_ratio'],
                                   values['max_torque'], wheels=wheels)
        self._values = values
        # stamp ns -> [quaternion, body rates(, wheel speeds)] messages
        self._pending = {}
        self._halves = 2 if wheels is None else 3
        self._error = Vector3Stamped()

        if wheels is None:
            self._command = Vector3Stamped()  # frame_id '' = body axes
            self._pub_command = self.create_publisher(Vector3Stamped, 'torque', OUTPUT_QOS)
        else:
            self._command = JointState(name=list(values['wheel_names']))
            self._wheel_index = {name: k for k, name in enumerate(values['wheel_names'])}
            self._pub_command = self.create_publisher(JointState, 'wheels/command', OUTPUT_QOS)
        self._pub_error = self.create_publisher(Vector3Stamped, 'slew/error', OUTPUT_QOS)
        self._state_log = Throttle(LOG_PERIOD_S)
        self._wheels_warning = Throttle(LOG_PERIOD_S)
        self.create_subscription(QuaternionStamped, 'attitude/quaternion',
                                 self._on_quaternion, INPUT_QOS)
        self.create_subscription(Vector3Stamped, 'attitude/body_rates', self._on_body_rates,
                                 INPUT_QOS)
        if wheels is not None:
            self.create_subscription(JointState, 'wheels/state', self._on_wheels, INPUT_QOS)
        self.get_logger().info(
            f'target {self._law.target_quaternion} (x, y, z, w), wn '
            f'{values["natural_frequency"]:g} rad/s, zeta {values["damping_ratio"]:g}, '
            f'max_torque {values["max_torque"]:g} N m' +
            ('' if wheels is None else f', commanding {wheels.size} wheels'))

    # -- parameters ---------------------------------------------------------------------------
    def _apply_parameters(self, changes):
        values = self._values  # already updated with the changes
        if {'target_quaternion', 'target_euler_321'} & changes.keys():
            self._law.set_target(target_from(values))
            self.get_logger().info(f'new target {self._law.target_quaternion} (x, y, z, w)')
        if {'natural_frequency', 'damping_ratio'} & changes.keys():
            self._law.set_gains(values['natural_frequency'], values['damping_ratio'])
        if 'max_torque' in changes:
            self._law.set_max_torque(values['max_torque'])

    # -- state in, torque out -----------------------------------------------------------------
    def _on_quaternion(self, message):
        self._pair(message, 0)

    def _on_body_rates(self, message):
        self._pair(message, 1)

    def _on_wheels(self, message):
        self._pair(message, 2)

    def _pair(self, message, slot):
        """Act on a state once all its parts with the same stamp have arrived."""
        stamp_ns = nanoseconds_from_stamp(message.header.stamp)
        halves = self._pending.setdefault(stamp_ns, [None] * self._halves)
        halves[slot] = message
        if None in halves:
            if len(self._pending) > MAX_PENDING_STATES:
                del self._pending[min(self._pending)]
            return
        # Samples older than a complete one are stale: the plant has moved on.
        for old in [s for s in self._pending if s <= stamp_ns]:
            del self._pending[old]
        self._on_state(*halves)

    def _on_state(self, quaternion_message, rates_message, wheels_message=None):
        quaternion = quaternion_values(quaternion_message.quaternion)
        body_rates = vector3_values(rates_message.vector)
        self._command.header.stamp = quaternion_message.header.stamp
        if wheels_message is None:
            set_vector3(self._command.vector, self._law.torque(quaternion, body_rates))
        else:
            speeds = self._wheel_speeds(wheels_message)
            if speeds is None:
                return
            self._command.effort = self._law.wheel_torques(quaternion, body_rates, speeds)
        self._pub_command.publish(self._command)
        error = self._law.error(quaternion)
        self._error.header = rates_message.header
        set_vector3(self._error.vector, error)
        self._pub_error.publish(self._error)
        if not self._state_log.due():
            return
        stamp_ns = nanoseconds_from_stamp(quaternion_message.header.stamp)
        # How far the plant has moved on by the time we act: the command delay a user needs to
        # know when the plant runs faster than real time. Only on simulation time (/clock):
        # without it the stamps and this node's clock do not share an origin.
        lag = ''
        if self.get_parameter('use_sim_time').value:
            lag_s = max(0, self.get_clock().now().nanoseconds - stamp_ns) * 1e-9
            lag = f' (acting {lag_s:.3f} s after the state)'
        self.get_logger().info(
            f'pointing error {math.degrees(math.sqrt(sum(e * e for e in error))):.4f} deg, '
            f'|w| {math.degrees(math.sqrt(sum(w * w for w in body_rates))):.4f} deg/s at '
            f't = {stamp_ns * 1e-9:.2f} s{lag}')

    def _wheel_speeds(self, message):
        """Return the speeds of this controller's wheels (its order) from ``wheels/state``."""
        speeds = dict(zip(message.name, message.velocity))
        missing = [name for name in self._wheel_index if name not in speeds]
        if missing:
            if self._wheels_warning.due():
                self.get_logger().warning(f'wheels/state lacks the speeds of '
                                          f'{", ".join(map(repr, missing))}; state skipped')
            return None
        return [speeds[name] for name in self._wheel_index]


def main(args=None):
    """Run slew_controller; exit 2 with one line on a bad start-up parameter."""
    return run_node('slew_controller', SlewControllerNode, events_executor, args=args)


if __name__ == '__main__':
    sys.exit(main())
