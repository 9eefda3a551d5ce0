# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node: the ROS 2 shell around :class:`attitude_sim.core.simulator.AttitudeSimulator`.

Commands in (``torque``; with the spacecraft's parts configured also ``wheels/command`` and
``magnetorquers/command``), state out (``attitude/*``, the parts' topics, ``/diagnostics``,
``/clock``), measurements out (``sensors/*``, the sensors in ``sensors``); the ROS API is the
contract in ``docs/interface.md``. The physics lives in the simulator, the sensors in their
suite, the pace in the pacer, pause/step/limit/lockstep in the run control; this module
translates messages and parameters into calls on them. Every command input takes one path
(:meth:`AttitudeNode._on_command`, the inputs in :mod:`attitude_sim.nodes.plant_inputs`).

Stepping: the timer (steady clock) integrates in bursts of at most :data:`BURST_BUDGET_S` of
wall time per callback, towards the simulation time the pacer says is due (or without a limit
as fast as possible) and no further than the run control allows, so torque commands, services
and parameter calls are served between bursts whatever the factor asks of the machine. The
timer is cancelled while nothing may be integrated (paused, or waiting in lockstep) and reset by
whatever ends the wait. Each burst first reads which outputs have a subscriber: one nobody
listens to is neither filled nor written; a callback's writes are queued and sent when it ends
(:mod:`attitude_sim.nodes.outbox`).

Sensors: with any on, the simulator samples on the suite's grid (the least common multiple of
``publish_rate`` and the sensor rates, :mod:`attitude_sim.core.sensors.suite`); every sample
goes to the sensors due at it, and only the ``publish_rate`` samples are the plant's samples
(state topics, ``~/step``, ``sim_time_limit``, lockstep waits, diagnostics). With the sensor
rates dividing ``publish_rate`` the two grids are one and the trajectory is the same as without
sensors.
"""

import dataclasses
import functools
import math
import sys
import time

from attitude_sim.core.lockstep import LockstepGate
from attitude_sim.core.pacing import Pacer
from attitude_sim.core.run_control import RunControl
from attitude_sim.core.simulator import AttitudeSimulator, NANOSECONDS_PER_SECOND
from attitude_sim.nodes.log_throttle import Throttle
from attitude_sim.nodes.messages import nanoseconds_from_stamp
from attitude_sim.nodes.node_main import run_node
from attitude_sim.nodes.outbox import Outbox
from attitude_sim.nodes.parameters import DeclaredParameters
from attitude_sim.nodes.plant_inputs import (CommandInput, CommandRejected, dipole_reader,
                                             merged_wheel_command, torque_reader,
                                             wheel_command_reader)
from attitude_sim.nodes.plant_outputs import (DiagnosticsOutput, OUTPUT_PARAMETERS,
                                              SampleOutputs, spacecraft_status,
                                              SpacecraftOutputs, STATE_QOS, table_writer)
from attitude_sim.nodes.plant_parameters import (build_config, check_combination,
                                                 PLANT_PARAMETERS, seconds_to_nanoseconds)
from attitude_sim.nodes.sensor_outputs import sensor_diagnostics, SensorOutputs
from attitude_sim.nodes.sensor_parameters import (apply_sensor_changes, build_sensor_suite,
                                                  check_sensors, enabled, sensor_mounts,
                                                  SENSOR_PARAMETERS)
from geometry_msgs.msg import Vector3Stamped
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.task import Future
from sensor_msgs.msg import JointState
from std_srvs.srv import SetBool, Trigger

# Wall-clock pacing wakes at least this often, so torque commands take effect promptly even
# when the publish period is long.
MAX_WAKE_PERIOD_S = 0.01
# A step integrated later than one wake period plus this after it fell due counts as late.
LATE_MARGIN_NS = 2_000_000
# Wall time of integration and writing per timer callback, s. One executor cycle (~0.3 ms)
# costs about as much as a sample: with 2 ms bursts it took ~12 % of the node's time as fast as
# possible, with 4 ms ~6 %. The budget bounds how long torque commands and service calls wait.
BURST_BUDGET_S = 0.004
# Steps integrated between two looks at the clock within a burst.
CHUNK_STEPS = 32
WARN_THROTTLE_S = 2.0
# Warnings about the state (accuracy, gimbal lock) repeat at most this often (wall s).
STATE_WARNING_THROTTLE_S = 10.0
# The pace and inputs status is published this often (wall s).
PACE_REPORT_PERIOD_S = 1.0
# A halted plant repeats its ERROR log and diagnostics this often (wall s).
HALT_REPORT_PERIOD_S = 1.0
# Lockstep waiting for ever repeats the sample it waits for this often (wall s).
LOCKSTEP_REPEAT_PERIOD_S = 1.0


def check_parameters(values):
    """Refuse plant and sensor values that do not go together (start-up and run time)."""
    check_combination(values)
    check_sensors(values)


class AttitudeNode(Node):
    """The attitude plant: integrates Euler's equations, publishes the attitude."""

    def __init__(self, **kwargs):
        super().__init__('attitude_dynamics', **kwargs)
        # Throttled lines, one per call site (log_throttle: rclpy's throttle costs 0.2 ms a call).
        self._log_limit = Throttle(WARN_THROTTLE_S)
        self._log_halt = Throttle(HALT_REPORT_PERIOD_S)
        self._warn_timeout = Throttle(WARN_THROTTLE_S)
        self._warn_waiting = Throttle(WARN_THROTTLE_S)
        self._warn_accuracy = Throttle(STATE_WARNING_THROTTLE_S)
        self._warn_gimbal_lock = Throttle(STATE_WARNING_THROTTLE_S)
        self._settings = DeclaredParameters(
            self, PLANT_PARAMETERS + OUTPUT_PARAMETERS + SENSOR_PARAMETERS, check_parameters,
            self._apply_parameters)
        values = self._settings.values
        config, warnings = build_config(values)
        for warning in warnings:
            self.get_logger().warning(warning)
        self._inertial_frame = values['inertial_frame_id']
        self._body_frame = values['body_frame_id']
        self._sensors = self._sensor_outputs = None
        self._outbox = Outbox()  # the writes of a callback, sent when it ends
        self._sensor_conditions = {}  # name -> (condition, faults) last reported
        if enabled(values):
            self._sensors = build_sensor_suite(values)
            config = dataclasses.replace(config, publish_rate=self._sensors.sample_rate)
            self._sensor_outputs = SensorOutputs(
                self, [(name, values[f'{name}.frame_id']) for name in enabled(values)],
                functools.partial(table_writer, outbox=self._outbox))

        self._simulator = AttitudeSimulator(config)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        gate = (LockstepGate(values['lockstep_inputs'],
                             seconds_to_nanoseconds(values['lockstep_timeout']))
                if values['lockstep'] else None)
        self._run = RunControl(paused=values['start_paused'], gate=gate)
        self._run.time_limit_ns = seconds_to_nanoseconds(values['sim_time_limit'])
        self._step_answers = []  # futures of ~/step calls, resolved by the next sample
        self._last_sample = None  # the last truth sample, and its sensor outputs
        self._last_measurements = ()
        self._gimbal_lock_reported = False
        self._next_diagnostics_ns = 0

        self._outputs = SampleOutputs(self, values, config.inertia, self._outbox,
                                      mounts=sensor_mounts(values))
        self._wheel_names = values['wheel_names']
        self._spacecraft_outputs = SpacecraftOutputs(
            self, self._simulator.sample(), self._wheel_names,
            (self._inertial_frame, self._body_frame, values['lvlh_frame_id']), self._outbox)
        self._diagnostics = DiagnosticsOutput(self, self._outbox)
        self._reported_timeouts = 0
        # Wall s in the simulator since the last pace status, and when that was (perf_counter).
        self._simulating_s, self._shares_since = 0.0, time.perf_counter()
        self.create_timer(PACE_REPORT_PERIOD_S, self._on_pace_timer, clock=self._steady)
        self._inputs = self._command_inputs(values)
        for command_input in self._inputs:
            self.create_subscription(
                command_input.message_type, command_input.topic,
                lambda message, info, command_input=command_input:
                    self._on_command(command_input, message, info), STATE_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/pause', self._on_pause)
        # A step's answer waits for its sample: in a group of its own, so that the default
        # (mutually exclusive) group stays free for the timer and inputs that produce it.
        self.create_service(Trigger, '~/step', self._on_step,
                            callback_group=MutuallyExclusiveCallbackGroup())
        # The stepping timer runs on the steady clock: it must never wait on a /clock that this
        # node itself publishes (use_sim_time), nor jump with the system clock.
        self._timer = self.create_timer(1.0, self._on_timer, clock=self._steady,
                                        autostart=not self._run.paused)
        self._timeout_timer = None
        if gate is not None:
            self._set_timeout_timer(values['lockstep_timeout'])
        self._pacer = Pacer(values['real_time_factor'], 0)
        self._set_pace(values['real_time_factor'])
        self.get_logger().info(
            f'integrating with {config.integrator} at {config.integration_step_ns} ns, '
            f'publishing at {values["publish_rate"]:g} Hz, real_time_factor '
            f'{values["real_time_factor"]:g}' + (', lockstep' if gate else '') +
            (f', sensors {", ".join(enabled(values))}' if self._sensors else '') +
            (' (paused)' if self._run.paused else ''))

    def _command_inputs(self, values):
        """Return the configured command inputs (see :mod:`attitude_sim.nodes.plant_inputs`)."""
        simulator, logger = self._simulator, self.get_logger()

        inputs = [CommandInput(
            'torque', 'torque', Vector3Stamped,
            torque_reader(self._body_frame, self._inertial_frame),
            lambda command: simulator.set_torque_command(command[0], inertial=command[1]),
            logger, Throttle(WARN_THROTTLE_S))]
        if self._wheel_names:
            inputs.append(CommandInput(
                'wheels/command', 'wheel', JointState, wheel_command_reader(self._wheel_names),
                lambda command: simulator.set_wheel_torque_command(
                    merged_wheel_command(simulator.wheel_torque_command, command)),
                logger.get_child('wheels'), Throttle(WARN_THROTTLE_S)))
        if values['magnetorquer_max_dipole']:
            inputs.append(CommandInput(
                'magnetorquers/command', 'magnetorquer', Vector3Stamped,
                dipole_reader(self._body_frame), simulator.set_dipole_command,
                logger.get_child('magnetorquers'), Throttle(WARN_THROTTLE_S)))
        return tuple(inputs)

    # -- parameters ---------------------------------------------------------------------------
    def _apply_parameters(self, changes):
        simulator, sensors = self._simulator, self._sensors
        if sensors is not None:
            sample_rate = apply_sensor_changes(sensors, self._settings.values, changes,
                                               simulator.resample_after_ns)
            if sample_rate is not None:
                simulator.set_publish_rate(sample_rate)
        for name, value in changes.items():
            if name == 'publish_rate':
                if sensors is None:  # with sensors: their sample rate, set above
                    simulator.set_publish_rate(value)
                self._set_pace(self._pacer.real_time_factor)
            elif name == 'real_time_factor':
                self._set_pace(value)
            elif name == 'max_torque':
                self._simulator.set_torque_limits(max_torque=value)
            elif name == 'torque_timeout':
                self._simulator.set_torque_limits(
                    torque_timeout_ns=seconds_to_nanoseconds(value))
            elif name == 'lockstep_timeout' and self._run.gate is not None:
                self._run.gate.timeout_ns = seconds_to_nanoseconds(value)
                self._set_timeout_timer(value)
            elif name == 'sim_time_limit':
                self._run.time_limit_ns = seconds_to_nanoseconds(value)
                self._wake()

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
        self._pacer.anchor(self._steady.now().nanoseconds, self._simulator.time_ns)
        self._wake()

    def _set_timeout_timer(self, timeout_s):
        """
        Make the lockstep timer: its timeout, or the repeat period if it waits for ever.

        Made during a wait (a new ``lockstep_timeout``), it runs at once, from now: the wait
        has no other way to end without a command.
        """
        if self._timeout_timer is not None:
            self.destroy_timer(self._timeout_timer)
        self._timeout_timer = self.create_timer(timeout_s or LOCKSTEP_REPEAT_PERIOD_S,
                                                self._on_lockstep_timer, clock=self._steady,
                                                autostart=self._run.gate.waiting())

    def _wake(self):
        """Let the stepping timer run again (it cancels itself when it is blocked)."""
        self._timer.reset()

    def _integrate(self):
        """Integrate for one burst, as far as pace and run control allow; publish the samples."""
        try:
            self._integrate_burst()
        finally:
            self._outbox.flush()  # the burst's writes, a halt's status, the steps' answers

    def _integrate_burst(self):
        simulator, pacer, run = self._simulator, self._pacer, self._run
        start_ns = simulator.time_ns
        wall_ns = self._steady.now().nanoseconds
        chunk_ns = CHUNK_STEPS * simulator.integration_step_ns
        deadline = time.perf_counter() + BURST_BUDGET_S
        blocked = None
        first = True
        self._outbox.refresh()
        while True:
            blocked, limit_ns = run.allowance(
                simulator.time_ns, simulator.next_sample_ns, wall_ns,
                None if self._sensors is None else self._sensors.next_truth_ns)
            if blocked:
                break
            if run.wait_ended is not None:  # the time blocked in lockstep is not owed
                pacer.waited(*run.wait_ended, simulator.next_sample_ns)
            if first or run.wait_ended is not None:
                target_ns = None if run.stepping else pacer.target_ns(wall_ns, simulator.time_ns)
                first = False
            until_ns = simulator.time_ns + chunk_ns
            for bound in (target_ns, limit_ns):
                if bound is not None and bound < until_ns:
                    until_ns = bound
            before_ns = simulator.time_ns
            advance_start = time.perf_counter()
            samples = simulator.advance(until_ns)
            self._simulating_s += time.perf_counter() - advance_start
            for sample in samples:
                self._publish(sample, wall_ns)
            # The queued writes count: they are made when the burst ends.
            if (simulator.time_ns == before_ns and not samples) or \
                    time.perf_counter() + self._outbox.pending_s() >= deadline:
                break
            wall_ns = self._steady.now().nanoseconds
        pacer.account(self._steady.now().nanoseconds, start_ns, simulator.time_ns,
                      simulator.integration_step_ns)
        if simulator.halted:
            self._report_halt()
        elif not blocked:
            # The budget ran out on the way: go on at the next wake-up. (A command that ends a
            # lockstep wait integrates from its callback, with the timer cancelled by the wait.)
            if self._timer.is_canceled():
                self._wake()
        elif blocked:
            self._timer.cancel()  # nothing to do until something ends the block
            if blocked == 'waiting':
                self._timeout_timer.reset()
            if run.limit_reached:
                if self._log_limit.due():
                    self.get_logger().info(f'paused at t = {simulator.time_ns * 1e-9:.9f} s: '
                                           'sim_time_limit reached')

    def _report_halt(self):
        """Say loudly that the state can no longer be integrated; repeat it once a second."""
        if self._log_halt.due():
            self.get_logger().error(self._simulator.halt_reason)
        self._answer_steps(False, self._simulator.halt_reason)  # their sample will not come
        self._publish_diagnostics(self._simulator.sample())
        self._timer.timer_period_ns = int(HALT_REPORT_PERIOD_S * NANOSECONDS_PER_SECOND)

    def _on_timer(self):
        self._integrate()

    def _on_lockstep_timer(self):
        gate = self._run.gate
        if not gate.waiting() or gate.complete() or self._run.paused and not self._run.stepping:
            self._timeout_timer.cancel()  # answered in time, reset or paused meanwhile
            return
        stamp_s = gate.stamp_ns * 1e-9
        if gate.timeout_ns:
            self._timeout_timer.cancel()
            if self._warn_timeout.due():
                self.get_logger().warning(
                    f'lockstep: no command for the sample at t = {stamp_s:.9f} s within '
                    'lockstep_timeout; going on with the commands held')
            self._wake()
            return
        # Waiting for ever: repeat the sample (same stamp, same state) so that a controller
        # that (re)starts meanwhile, and so missed it on the volatile topics, can answer it.
        self._repeat_last_sample()
        if self._warn_waiting.due():
            self.get_logger().warning(
                f'lockstep: still waiting for the commands of the sample at t = {stamp_s:.9f} s; '
                'sample repeated')

    # -- inputs -------------------------------------------------------------------------------
    def _on_command(self, command_input, message, info):
        """Read one command on any input, order it (or classify it, in lockstep), apply it."""
        try:
            command = command_input.read(message)
        except CommandRejected as refusal:
            command_input.rejected += 1
            if command_input.refusals.due():
                command_input.logger.warning(str(refusal))
            return
        gate = self._run.gate
        if gate is not None and command_input.topic in gate.inputs:
            # Lockstep: the stamp says which sample the command answers.
            if gate.classify(command_input.topic,
                             nanoseconds_from_stamp(message.header.stamp)) != 'current':
                return
        elif not command_input.order.admit(info['source_timestamp']):
            return  # sent before the command in force (a flood's backlog trailing in)
        elif not self._run.paused and self._pacer.real_time_factor:
            # Bring the simulation up to now first, so the command acts from the next step
            # after its arrival: latency at most one integration step.
            self._integrate()
        command_input.apply(command)
        if gate is not None and gate.complete():
            if self._pacer.real_time_factor:
                self._wake()  # the pace decides when the next sample is due
            else:
                self._integrate()  # now: the loop's latency is the cycle's whole cost

    # -- services -----------------------------------------------------------------------------
    def _on_reset(self, request, response):
        self._simulator.reset()
        if self._sensors is not None:
            self._sensors.reset()
            self._sensor_conditions.clear()
        self._run.reset()
        for command_input in self._inputs:
            command_input.order.forget()
        self._outputs.reset()
        self._next_diagnostics_ns = 0
        self._set_pace(self._pacer.real_time_factor)  # also ends a halt's slow report timer
        response.success = True
        response.message = 'reset to the initial state at t = 0'
        return response

    def _on_pause(self, request, response):
        run = self._run
        if request.data and not run.paused:
            if self._pacer.real_time_factor and not run.stepping:
                self._integrate()
            run.pause()
        elif not request.data and run.paused:
            run.resume()
            self._restart_pacing()
        response.success = True
        response.message = 'paused' if run.paused else 'running'
        return response

    async def _on_step(self, request, response):
        if self._simulator.halted:
            response.success, response.message = False, self._simulator.halt_reason
            return response
        if not self._run.request_step():
            response.success = False
            response.message = 'not paused: ~/step advances one sample of a paused plant'
            return response
        answer = Future()
        self._step_answers.append(answer)
        self._wake()
        response.success, response.message = await answer
        return response

    def _answer_steps(self, success, message):
        """Answer the waiting ``~/step`` calls: ``(success, message)``, after the writes queued."""
        for answer in self._step_answers:
            self._outbox.put(answer.set_result, (success, message))
        self._step_answers.clear()

    # -- outputs ------------------------------------------------------------------------------
    def _publish_outputs(self, sample):
        """Publish one sample on every output topic."""
        self._outputs.publish(sample)
        self._spacecraft_outputs.publish(sample)

    def _repeat_last_sample(self):
        """
        Publish the last truth sample again, as it was: its sensor messages, then its outputs.

        The measurements kept from that sample, not new ones: no noise is drawn, so the sensor
        streams stay the seed's whatever the repeats. ``attitude/markers`` are not repeated:
        they keep ``markers_rate`` (their schedule skips a sample time already taken).
        """
        self._outbox.refresh()  # a controller (re)started meanwhile is what it is for
        if self._last_measurements:
            self._sensor_outputs.publish(self._last_measurements)  # first, as in _publish
        self._publish_outputs(self._last_sample)
        self._outbox.flush()

    def _publish(self, sample, wall_ns):
        measurements = ()
        if self._sensors is not None:
            is_truth, measurements = self._sensors.observe(sample)
            self._sensor_outputs.publish(measurements)  # first: a sample's answer may need them
            for sensor, _ in measurements:
                self._report_sensor_change(sensor.status)
            if not is_truth:
                return
        self._publish_outputs(sample)
        self._last_sample, self._last_measurements = sample, measurements
        if self._run.published(sample.time_ns, wall_ns):
            self._answer_steps(True, f'sample at t = {sample.time_ns * 1e-9:.9f} s published')
        if sample.accuracy_exceeded and self._warn_accuracy.due():
            self.get_logger().warning(self._simulator.accuracy_warning)
        if sample.gimbal_lock and not self._gimbal_lock_reported and \
                self._warn_gimbal_lock.due():
            self.get_logger().warning(
                f'gimbal lock at t = {sample.time_ns * 1e-9:.3f} s: pitch is +-90 deg, roll '
                'reported as 0 and yaw carries the rotation')
        self._gimbal_lock_reported = sample.gimbal_lock
        if sample.time_ns >= self._next_diagnostics_ns:
            self._publish_diagnostics(sample)
            self._next_diagnostics_ns = (sample.time_ns // NANOSECONDS_PER_SECOND + 1) * \
                NANOSECONDS_PER_SECOND

    def _publish_diagnostics(self, sample):
        """Publish the state's status (once per simulated second, and while halted)."""
        simulator = self._simulator
        level, message = 'OK', 'integrating'
        warning, spacecraft = spacecraft_status(sample, self._wheel_names)
        if warning:
            level, message = 'WARN', warning
        if sample.gimbal_lock:
            level, message = 'WARN', 'gimbal lock (pitch +-90 deg)'
        if sample.accuracy_exceeded:
            level, message = 'WARN', simulator.accuracy_warning or 'accuracy exceeded'
        if simulator.halted:
            level, message = 'ERROR', simulator.halt_reason
        self._diagnostics.publish('attitude plant', sample.time_ns, level, message, (
            ('simulation_time_s', f'{sample.time_ns * 1e-9:.9f}'),
            ('kinetic_energy_J', repr(sample.kinetic_energy)),
            ('angular_momentum_norm_Nms', repr(math.hypot(*sample.angular_momentum))),
            ('quaternion_norm_error', repr(sample.quaternion_norm_error)),
            ('steps_taken', str(simulator.steps_taken)),
            ('gimbal_lock', str(sample.gimbal_lock).lower()),
            ('accuracy_exceeded', str(sample.accuracy_exceeded).lower()),
            ('halted', str(simulator.halted).lower()),
            *spacecraft,
        ))
        if self._sensors is not None:
            for sensor in self._sensors.sensors:
                self._publish_sensor_status(sensor.status)

    def _report_sensor_change(self, status):
        """Publish a sensor's status as soon as its condition or faults change."""
        key = (status.condition, status.active_faults)
        if self._sensor_conditions.get(status.name) != key:
            self._sensor_conditions[status.name] = key
            self._publish_sensor_status(status)

    def _publish_sensor_status(self, status):
        level, message, values = sensor_diagnostics(status)
        self._diagnostics.publish(f'sensor {status.name}', max(status.time_ns, 0), level,
                                  message, values)

    def _wall_shares(self):
        """Return the status values of the wall time simulating and writing since the last."""
        now = time.perf_counter()
        elapsed = max(now - self._shares_since, 1e-9)
        shares = (('wall_share_simulating', f'{self._simulating_s / elapsed:.3f}'),
                  ('wall_share_writing', f'{self._outbox.take_written_s() / elapsed:.3f}'))
        self._simulating_s, self._shares_since = 0.0, now
        return shares

    def _on_pace_timer(self):
        """Publish the pace and inputs status (once a second of wall time)."""
        pacer, run, gate = self._pacer, self._run, self._run.gate
        # No progress since the last burst counts too: paused or waiting, the factor goes to 0.
        time_ns = self._simulator.time_ns
        pacer.account(self._steady.now().nanoseconds, time_ns, time_ns,
                      self._simulator.integration_step_ns)
        achieved = pacer.achieved_factor
        level, message = 'OK', 'paused' if run.paused else 'running'
        if pacer.dropped_since_report():  # falling behind now, not once long ago
            level, message = 'WARN', (
                f'cannot keep real_time_factor {pacer.real_time_factor:g}: achieved '
                f'{achieved:.3g}' if achieved is not None else 'falling behind the pace')
        values = [
            ('simulation_time_s', f'{self._simulator.time_ns * 1e-9:.9f}'),
            ('paused', str(run.paused).lower()),
            ('real_time_factor_requested', f'{pacer.real_time_factor:g}'),
            ('real_time_factor_achieved', 'n/a' if achieved is None else f'{achieved:.4g}'),
            ('steps_late', str(pacer.steps_late)),
            ('pace_dropped_s', f'{pacer.dropped_ns * 1e-9:.9f}'),
            *self._wall_shares(),
        ]
        for command_input in self._inputs:
            values += command_input.counts()
        if gate is not None:
            if gate.timeouts > self._reported_timeouts and level == 'OK':
                level, message = 'WARN', 'lockstep timeouts: a controller did not answer'
            self._reported_timeouts = gate.timeouts
            values += [('lockstep_waiting', str(gate.waiting() and not gate.complete()).lower()),
                       ('lockstep_timeouts', str(gate.timeouts)),
                       ('lockstep_commands_stale', str(gate.stale)),
                       ('lockstep_commands_duplicate', str(gate.duplicates)),
                       ('lockstep_commands_future', str(gate.future))]
        self._diagnostics.publish('pace and inputs', self._simulator.time_ns, level, message,
                                  values)
        self._outbox.flush()


def main(args=None):
    """Run attitude_node; exit 2 with one line on a bad start-up parameter or --ros-args."""
    return run_node('attitude_node', AttitudeNode, args=args)


if __name__ == '__main__':
    sys.exit(main())
