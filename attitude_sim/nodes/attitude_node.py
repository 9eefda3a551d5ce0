# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node: the ROS 2 shell around :class:`attitude_sim.core.simulator.AttitudeSimulator`.

Torque in (``torque``), attitude out (``attitude/*``, ``/diagnostics``, ``/clock``); the ROS API
is the contract in ``docs/interface.md`` and the README. All the physics and all the
time-keeping live in the simulator and the pacer; this module translates.
"""

import functools
import sys
import time

from attitude_sim.core.pacing import Pacer
from attitude_sim.core.simulator import AttitudeSimulator, NANOSECONDS_PER_SECOND
from attitude_sim.nodes.messages import (all_finite, set_quaternion, set_vector3,
                                         stamp_from_nanoseconds, vector3_values)
from attitude_sim.nodes.node_main import run_node
from attitude_sim.nodes.parameters import (build_config, ParameterError, PARAMETERS,
                                           seconds_to_nanoseconds, validate_value)
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMessage
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool, Trigger

# Reliable, volatile, keep-last 10: what `ros2 bag record`, RViz and PlotJuggler ask by default.
STATE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Only the newest time matters; reliable publishers also serve best-effort /clock readers.
CLOCK_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
# Wall-clock pacing wakes at least this often, so torque commands take effect promptly even
# when the publish period is long.
MAX_WAKE_PERIOD_S = 0.01
# A step integrated later than one wake period plus this after it fell due counts as late.
LATE_MARGIN_NS = 2_000_000
WARN_THROTTLE_S = 2.0
# As fast as possible: wall time per timer callback, s.
BURST_BUDGET_S = 0.002


def _descriptor(spec):
    descriptor = ParameterDescriptor(
        name=spec.name, description=spec.description, read_only=spec.read_only,
        # Numbers are accepted as int or float (YAML `publish_rate: 100`); validate_value
        # checks the type and the range itself.
        dynamic_typing=spec.kind in ('double', 'doubles'))
    if spec.kind == 'double':
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(spec.minimum), to_value=float(spec.maximum), step=0.0)]
    return descriptor


class AttitudeNode(Node):
    """The attitude plant: integrates Euler's equations, publishes the attitude."""

    def __init__(self, **kwargs):
        super().__init__('attitude_dynamics', **kwargs)
        # One validator for start-up and run time, registered before the declarations.
        self.add_on_set_parameters_callback(self._validate_parameters)
        values = {}
        for spec in PARAMETERS:
            self.declare_parameter(spec.name, spec.default, _descriptor(spec))
            values[spec.name] = validate_value(spec.name, self.get_parameter(spec.name).value)
        config, warnings = build_config(values)
        for warning in warnings:
            self.get_logger().warning(warning)
        self._inertial_frame = values['inertial_frame_id']
        self._body_frame = values['body_frame_id']
        self._publish_clock = values['publish_clock']
        self._real_time_factor = values['real_time_factor']
        self._paused = values['start_paused']

        self._simulator = AttitudeSimulator(config)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._pacer = None
        self._steps_late = 0
        self._gimbal_lock_reported = False
        self._rejected_commands = 0
        self._next_diagnostics_ns = 0
        self._make_messages()

        publish = functools.partial(
            self.create_publisher, qos_profile=STATE_QOS,
            # No QoS-event handlers on the outputs: each is one more entity in every executor
            # cycle (measured ~40 % of the cycle's cost); an incompatible subscriber still
            # warns on its own side.
            event_callbacks=PublisherEventCallbacks(use_default_callbacks=False))
        self._pub_quaternion = publish(QuaternionStamped, 'attitude/quaternion')
        self._pub_euler = publish(Vector3Stamped, 'attitude/euler')
        self._pub_rates = publish(Vector3Stamped, 'attitude/body_rates')
        self._pub_imu = publish(Imu, 'attitude/imu')
        self._pub_momentum = publish(Vector3Stamped, 'attitude/angular_momentum')
        self._pub_diagnostics = publish(DiagnosticArray, '/diagnostics')
        self._pub_clock = (publish(ClockMessage, '/clock', qos_profile=CLOCK_QOS)
                           if self._publish_clock else None)
        self.create_subscription(Vector3Stamped, 'torque', self._on_torque, STATE_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        self.add_post_set_parameters_callback(self._apply_parameters)
        # The stepping timer runs on the steady clock: it must never wait on a /clock that this
        # node itself publishes (use_sim_time), nor jump with the system clock.
        self._timer = self.create_timer(self._wake_period_ns() / NANOSECONDS_PER_SECOND,
                                        self._on_timer, clock=self._steady,
                                        autostart=not self._paused)
        self._restart_pacing()
        self.get_logger().info(
            f'integrating with {config.integrator} at {config.integration_step_ns} ns, '
            f'publishing at {values["publish_rate"]:g} Hz, real_time_factor '
            f'{self._real_time_factor:g}' + (' (paused)' if self._paused else ''))

    # -- parameters ---------------------------------------------------------------------------
    def _validate_parameters(self, parameters):
        for parameter in parameters:
            try:
                value = validate_value(parameter.name, parameter.value)
                if parameter.name == 'real_time_factor' and value == 0.0 and \
                        self.has_parameter('publish_clock') and \
                        not self.get_parameter('publish_clock').value:
                    raise ParameterError(parameter.name, '0 requires publish_clock: true')
            except ParameterError as error:
                return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters):
        # Registered after __init__ has read the declared values: only run-time changes.
        for parameter in parameters:
            name, value = parameter.name, validate_value(parameter.name, parameter.value)
            if name == 'publish_rate':
                self._simulator.set_publish_rate(value)
                self._timer.timer_period_ns = self._wake_period_ns()
            elif name == 'real_time_factor':
                self._real_time_factor = value
                self._timer.timer_period_ns = self._wake_period_ns()
                self._restart_pacing()
            elif name == 'max_torque':
                self._simulator.set_torque_limits(max_torque=value)
            elif name == 'torque_timeout':
                self._simulator.set_torque_limits(
                    torque_timeout_ns=seconds_to_nanoseconds(value))

    def _wake_period_ns(self):
        if self._real_time_factor == 0.0:
            return 0
        publish_rate = self.get_parameter('publish_rate').value
        return int(min(MAX_WAKE_PERIOD_S, 1.0 / (publish_rate * self._real_time_factor)) *
                   NANOSECONDS_PER_SECOND)

    # -- time ---------------------------------------------------------------------------------
    def _restart_pacing(self):
        """Anchor wall-clock pacing at now (start, resume, reset, new real_time_factor)."""
        if not self._paused:
            self._timer.reset()  # also aligns the wake-ups with the new anchor
        if self._real_time_factor > 0.0:
            self._pacer = Pacer(self._real_time_factor, self._steady.now().nanoseconds,
                                self._simulator.time_ns)
        else:
            self._pacer = None

    def _catch_up(self):
        """Integrate to the simulation time due now and publish every sample crossed."""
        if self._paused or self._pacer is None:
            return
        simulator = self._simulator
        wall_ns = self._steady.now().nanoseconds
        start_steps, start_ns = simulator.steps_taken, simulator.time_ns
        samples = simulator.advance(self._pacer.due_sim_ns(wall_ns))
        if simulator.steps_taken > start_steps:
            allowance = self._timer.timer_period_ns + LATE_MARGIN_NS
            self._steps_late += self._pacer.late_steps(
                start_ns + 1, simulator.time_ns, simulator.integration_step_ns, wall_ns,
                allowance)
        for sample in samples:
            self._publish(sample)

    def _on_timer(self):
        if self._paused:
            return
        if self._pacer is not None:
            self._catch_up()
            return
        # As fast as possible: a burst of samples per callback. One executor cycle costs about
        # as much as two samples, so one sample per callback would halve the speed; the budget
        # bounds how long torque commands and service calls wait.
        deadline = time.perf_counter() + BURST_BUDGET_S
        simulator = self._simulator
        while time.perf_counter() < deadline:
            for sample in simulator.advance(simulator.next_sample_ns):
                self._publish(sample)

    # -- inputs -------------------------------------------------------------------------------
    def _on_torque(self, message):
        frame = message.header.frame_id
        torque = vector3_values(message.vector)
        if frame not in ('', self._body_frame, self._inertial_frame):
            self._reject(f"torque in unknown frame '{frame}' (expected '{self._body_frame}', "
                         f"'{self._inertial_frame}' or empty) dropped; last good torque kept")
            return
        if not all_finite(torque):
            self._reject(f'non-finite torque {torque} dropped; last good torque kept')
            return
        # Bring the simulation up to now first, so the command acts from the next step after
        # its arrival: latency at most one integration step.
        self._catch_up()
        self._simulator.set_torque_command(torque, inertial=frame == self._inertial_frame)

    def _reject(self, text):
        self._rejected_commands += 1
        self.get_logger().warning(text, throttle_duration_sec=WARN_THROTTLE_S)

    def _on_reset(self, request, response):
        self._simulator.reset()
        self._next_diagnostics_ns = 0
        self._restart_pacing()
        response.success = True
        response.message = 'reset to the initial state at t = 0'
        return response

    def _on_pause(self, request, response):
        if request.data and not self._paused:
            self._catch_up()
            self._paused = True
            self._timer.cancel()  # nothing to do until resumed; a 0 s timer would spin
        elif not request.data and self._paused:
            self._paused = False
            self._restart_pacing()
        response.success = True
        response.message = 'paused' if self._paused else 'running'
        return response

    # -- outputs ------------------------------------------------------------------------------
    def _make_messages(self):
        # One message object per topic, refilled for every sample: publish() serialises it at
        # once, and building fresh messages costs more than the rest of a sample.
        self._msg_quaternion = QuaternionStamped()
        self._msg_euler = Vector3Stamped()
        self._msg_rates = Vector3Stamped()
        self._msg_momentum = Vector3Stamped()
        self._msg_imu = Imu()
        self._msg_imu.linear_acceleration_covariance[0] = -1.0  # no acceleration data
        self._msg_clock = ClockMessage()
        for message, frame in ((self._msg_quaternion, self._inertial_frame),
                               (self._msg_euler, self._inertial_frame),
                               (self._msg_rates, self._body_frame),
                               (self._msg_momentum, self._inertial_frame),
                               (self._msg_imu, self._body_frame)):
            message.header.frame_id = frame

    def _publish(self, sample):
        if self._pub_clock is not None:
            stamp_from_nanoseconds(sample.time_ns, self._msg_clock.clock)
            self._pub_clock.publish(self._msg_clock)
        stamp = stamp_from_nanoseconds(sample.time_ns, self._msg_quaternion.header.stamp)
        set_quaternion(self._msg_quaternion.quaternion, sample.quaternion)
        self._pub_quaternion.publish(self._msg_quaternion)
        for message, publisher, values in ((self._msg_euler, self._pub_euler, sample.euler[::-1]),
                                           (self._msg_rates, self._pub_rates, sample.body_rates),
                                           (self._msg_momentum, self._pub_momentum,
                                            sample.angular_momentum)):
            message.header.stamp = stamp
            set_vector3(message.vector, values)
            publisher.publish(message)
        imu = self._msg_imu
        imu.header.stamp = stamp
        set_quaternion(imu.orientation, sample.quaternion)
        set_vector3(imu.angular_velocity, sample.body_rates)
        self._pub_imu.publish(imu)
        if sample.gimbal_lock and not self._gimbal_lock_reported:
            self.get_logger().warning(
                f'gimbal lock at t = {sample.time_ns * 1e-9:.3f} s: pitch is +-90 deg, roll '
                'reported as 0 and yaw carries the rotation', throttle_duration_sec=10.0)
        self._gimbal_lock_reported = sample.gimbal_lock
        if sample.time_ns >= self._next_diagnostics_ns:
            self._publish_diagnostics(sample)
            self._next_diagnostics_ns = (sample.time_ns // NANOSECONDS_PER_SECOND + 1) * \
                NANOSECONDS_PER_SECOND

    def _publish_diagnostics(self, sample):
        momentum = sum(v * v for v in sample.angular_momentum) ** 0.5
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if sample.gimbal_lock else DiagnosticStatus.OK,
            name=f'{self.get_fully_qualified_name()}: attitude plant',
            hardware_id=self.get_fully_qualified_name(),
            message='gimbal lock (pitch +-90 deg)' if sample.gimbal_lock else 'integrating')
        status.values = [KeyValue(key=key, value=value) for key, value in (
            ('simulation_time_s', f'{sample.time_ns * 1e-9:.9f}'),
            ('kinetic_energy_J', repr(sample.kinetic_energy)),
            ('angular_momentum_norm_Nms', repr(momentum)),
            ('quaternion_norm_error', repr(sample.quaternion_norm_error)),
            ('steps_taken', str(self._simulator.steps_taken)),
            ('steps_late', str(self._steps_late)),
            ('gimbal_lock', str(sample.gimbal_lock).lower()),
            ('torque_commands_rejected', str(self._rejected_commands)),
        )]
        message = DiagnosticArray(status=[status])
        stamp_from_nanoseconds(sample.time_ns, message.header.stamp)
        self._pub_diagnostics.publish(message)


def main(args=None):
    """Run attitude_node; exit 2 with one line on a bad start-up parameter."""
    return run_node('attitude_node', AttitudeNode, (ParameterError,), args=args)


if __name__ == '__main__':
    sys.exit(main())
