# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node: the ROS 2 shell around :class:`attitude_sim.core.simulator.AttitudeSimulator`.

Torque in (``torque``), attitude out (``attitude/*``, ``/diagnostics``, ``/clock``); the ROS API
is the contract in ``docs/interface.md``. The physics lives in the simulator, the pace in the
pacer; this module translates messages and parameters into calls on them and decides when to
integrate.

Stepping: the timer (steady clock) integrates in bursts of at most :data:`BURST_BUDGET_S` of
wall time per callback, towards the simulation time the pacer says is due (or without a limit
as fast as possible), so torque commands, services and parameter calls are served between
bursts whatever the factor asks of the machine.
"""

import math
import sys
import time

from attitude_sim.core.commands import SendingOrder
from attitude_sim.core.pacing import Pacer
from attitude_sim.core.simulator import AttitudeSimulator, NANOSECONDS_PER_SECOND
from attitude_sim.nodes.messages import all_finite, vector3_values
from attitude_sim.nodes.node_main import run_node
from attitude_sim.nodes.parameters import DeclaredParameters
from attitude_sim.nodes.plant_outputs import DiagnosticsOutput, SampleOutputs, STATE_QOS
from attitude_sim.nodes.plant_parameters import (build_config, check_combination,
                                                 PLANT_PARAMETERS, seconds_to_nanoseconds)
from geometry_msgs.msg import Vector3Stamped
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_srvs.srv import SetBool, Trigger

# Wall-clock pacing wakes at least this often, so torque commands take effect promptly even
# when the publish period is long.
MAX_WAKE_PERIOD_S = 0.01
# A step integrated later than one wake period plus this after it fell due counts as late.
LATE_MARGIN_NS = 2_000_000
# Wall time of integration per timer callback, s. One executor cycle costs about as much as two
# samples, so one sample per callback would halve the speed as fast as possible; the budget
# bounds how long torque commands and service calls wait.
BURST_BUDGET_S = 0.002
# Steps integrated between two looks at the clock within a burst.
CHUNK_STEPS = 32
WARN_THROTTLE_S = 2.0


class AttitudeNode(Node):
    """The attitude plant: integrates Euler's equations, publishes the attitude."""

    def __init__(self, **kwargs):
        super().__init__('attitude_dynamics', **kwargs)
        self._settings = DeclaredParameters(self, PLANT_PARAMETERS, check_combination,
                                            self._apply_parameters)
        values = self._settings.values
        config, warnings = build_config(values)
        for warning in warnings:
            self.get_logger().warning(warning)
        self._inertial_frame = values['inertial_frame_id']
        self._body_frame = values['body_frame_id']
        self._paused = values['start_paused']

        self._simulator = AttitudeSimulator(config)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._gimbal_lock_reported = False
        self._rejected_commands = 0
        self._torque_order = SendingOrder()  # by DDS source timestamps
        self._next_diagnostics_ns = 0

        self._outputs = SampleOutputs(self, self._inertial_frame, self._body_frame,
                                      values['publish_clock'])
        self._diagnostics = DiagnosticsOutput(self)
        self.create_subscription(Vector3Stamped, 'torque', self._on_torque, STATE_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        # The stepping timer runs on the steady clock: it must never wait on a /clock that this
        # node itself publishes (use_sim_time), nor jump with the system clock.
        self._timer = self.create_timer(1.0, self._on_timer, clock=self._steady,
                                        autostart=not self._paused)
        self._pacer = Pacer(values['real_time_factor'], 0)
        self._set_pace(values['real_time_factor'])
        self.get_logger().info(
            f'integrating with {config.integrator} at {config.integration_step_ns} ns, '
            f'publishing at {values["publish_rate"]:g} Hz, real_time_factor '
            f'{values["real_time_factor"]:g}' + (' (paused)' if self._paused else ''))

    # -- parameters ---------------------------------------------------------------------------
    def _apply_parameters(self, changes):
        for name, value in changes.items():
            if name == 'publish_rate':
                self._simulator.set_publish_rate(value)
                self._set_pace(self._pacer.real_time_factor)
            elif name == 'real_time_factor':
                self._set_pace(value)
            elif name == 'max_torque':
                self._simulator.set_torque_limits(max_torque=value)
            elif name == 'torque_timeout':
                self._simulator.set_torque_limits(
                    torque_timeout_ns=seconds_to_nanoseconds(value))

    # -- time ---------------------------------------------------------------------------------
    def _set_pace(self, real_time_factor):
        """Wake period and pacer for ``real_time_factor``, anchored at now."""
        if real_time_factor:
            publish_rate = self._settings.values['publish_rate']
            period_s = min(MAX_WAKE_PERIOD_S, 1.0 / (publish_rate * real_time_factor))
        else:
            period_s = 0.0
        self._timer.timer_period_ns = int(period_s * NANOSECONDS_PER_SECOND)
        self._pacer.configure(real_time_factor, self._timer.timer_period_ns + LATE_MARGIN_NS)
        self._restart_pacing()

    def _restart_pacing(self):
        """Anchor the pace at now (start, resume, reset, a new factor or rate)."""
        if not self._paused:
            self._timer.reset()  # also aligns the wake-ups with the new anchor
        self._pacer.anchor(self._steady.now().nanoseconds, self._simulator.time_ns)

    def _integrate(self):
        """Integrate towards the due simulation time for one burst; publish every sample."""
        simulator, pacer = self._simulator, self._pacer
        start_ns = simulator.time_ns
        target_ns = pacer.target_ns(self._steady.now().nanoseconds, start_ns)
        chunk_ns = CHUNK_STEPS * simulator.integration_step_ns
        deadline = time.perf_counter() + BURST_BUDGET_S
        while True:
            until_ns = simulator.time_ns + chunk_ns
            if target_ns is not None:
                until_ns = min(until_ns, target_ns)
            before_ns = simulator.time_ns
            for sample in simulator.advance(until_ns):
                self._publish(sample)
            if simulator.time_ns == before_ns or time.perf_counter() >= deadline:
                break
        pacer.account(self._steady.now().nanoseconds, start_ns, simulator.time_ns,
                      simulator.integration_step_ns)

    def _on_timer(self):
        if not self._paused:
            self._integrate()

    # -- inputs -------------------------------------------------------------------------------
    def _on_torque(self, message, info):
        frame = message.header.frame_id
        torque = vector3_values(message.vector)
        if frame not in ('', self._body_frame, self._inertial_frame):
            self._reject(f"torque in unknown frame '{frame}' (expected '{self._body_frame}', "
                         f"'{self._inertial_frame}' or empty) dropped; last good torque kept")
            return
        if not all_finite(torque):
            self._reject(f'non-finite torque {torque} dropped; last good torque kept')
            return
        if not self._torque_order.admit(info['source_timestamp']):
            return  # sent before the command in force (a flood's backlog trailing in)
        # Bring the simulation up to now first, so the command acts from the next step after
        # its arrival: latency at most one integration step.
        if not self._paused and self._pacer.real_time_factor:
            self._integrate()
        self._simulator.set_torque_command(torque, inertial=frame == self._inertial_frame)

    def _reject(self, text):
        self._rejected_commands += 1
        self.get_logger().warning(text, throttle_duration_sec=WARN_THROTTLE_S)

    def _on_reset(self, request, response):
        self._simulator.reset()
        self._torque_order.forget()
        self._next_diagnostics_ns = 0
        self._restart_pacing()
        response.success = True
        response.message = 'reset to the initial state at t = 0'
        return response

    def _on_pause(self, request, response):
        if request.data and not self._paused:
            if self._pacer.real_time_factor:
                self._integrate()
            self._paused = True
            self._timer.cancel()  # nothing to do until resumed; a 0 s timer would spin
        elif not request.data and self._paused:
            self._paused = False
            self._restart_pacing()
        response.success = True
        response.message = 'paused' if self._paused else 'running'
        return response

    # -- outputs ------------------------------------------------------------------------------
    def _publish(self, sample):
        self._outputs.publish(sample)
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
        pacer = self._pacer
        achieved = pacer.achieved_factor
        level, message = 'OK', 'integrating'
        if sample.gimbal_lock:
            level, message = 'WARN', 'gimbal lock (pitch +-90 deg)'
        if pacer.dropped_ns:
            level, message = 'WARN', (
                f'cannot keep real_time_factor {pacer.real_time_factor:g}: achieved '
                f'{achieved:.3g}' if achieved is not None else 'falling behind the pace')
        self._diagnostics.publish(sample.time_ns, level, message, (
            ('simulation_time_s', f'{sample.time_ns * 1e-9:.9f}'),
            ('kinetic_energy_J', repr(sample.kinetic_energy)),
            ('angular_momentum_norm_Nms', repr(math.hypot(*sample.angular_momentum))),
            ('quaternion_norm_error', repr(sample.quaternion_norm_error)),
            ('steps_taken', str(self._simulator.steps_taken)),
            ('steps_late', str(pacer.steps_late)),
            ('real_time_factor_requested', f'{pacer.real_time_factor:g}'),
            ('real_time_factor_achieved', 'n/a' if achieved is None else f'{achieved:.4g}'),
            ('pace_dropped_s', f'{pacer.dropped_ns * 1e-9:.9f}'),
            ('gimbal_lock', str(sample.gimbal_lock).lower()),
            ('torque_commands_rejected', str(self._rejected_commands)),
            ('torque_commands_stale', str(self._torque_order.stale)),
        ))


def main(args=None):
    """Run attitude_node; exit 2 with one line on a bad start-up parameter or --ros-args."""
    return run_node('attitude_node', AttitudeNode, args=args)


if __name__ == '__main__':
    sys.exit(main())
