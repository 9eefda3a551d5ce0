# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node with reaction wheels, an orbit, the magnetic field and magnetorquers, in-process.

The truths: the pure simulator fed the same commands (bit for bit, in lockstep), conservation of
the total angular momentum under motor torques alone (computed here with scipy from the
published states), the closed-form spin-up of one wheel, and ``m x B`` from the published field;
bad commands leave the trajectory untouched. The controllers close the loop in lockstep and must
equal the pure closed loop of their laws.
"""

import math

from attitude_sim.core.control import BDotController, SlewController
from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.geomagnetic import TiltedDipole
from attitude_sim.core.orbit import CircularOrbit, EarthRotation
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.core.wheels import ReactionWheel, WheelArray
from attitude_sim.nodes.attitude_node import AttitudeNode
from attitude_sim.nodes.bdot_controller import BDotControllerNode
from attitude_sim.nodes.slew_controller import SlewControllerNode, target_from
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import (Collector, DEADLINE_S, ros_context, spin_until, stamp_ns, status_values,
                         statuses)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState, MagneticField
from std_srvs.srv import SetBool

INERTIA = [0.30, -0.002, 0.001, -0.002, 0.28, 0.0015, 0.001, 0.0015, 0.16]
RATES = [0.02, -0.015, 0.03]
NAMES = ['rw1', 'rw2', 'rw3', 'rw4']
TILT = math.acos(1.0 / math.sqrt(3.0))
AXES = [(math.sin(TILT) * math.cos(k * math.pi / 2), math.sin(TILT) * math.sin(k * math.pi / 2),
         math.cos(TILT)) for k in range(4)]
SPIN, MAX_TORQUE, MAX_SPEED, VISCOUS, COULOMB = 5e-5, 0.003, 628.0, 2e-8, 5e-6
SPEEDS = [100.0, -100.0, 100.0, -100.0]
WHEEL_PARAMETERS = {
    'wheel_names': NAMES, 'wheel_axes': [v for axis in AXES for v in axis],
    'wheel_inertia': [SPIN], 'wheel_max_torque': [MAX_TORQUE], 'wheel_max_speed': [MAX_SPEED],
    'wheel_viscous_friction': [VISCOUS], 'wheel_coulomb_friction': [COULOMB],
    'initial_wheel_speeds': SPEEDS}
WHEELS = tuple(ReactionWheel(axis, SPIN, MAX_TORQUE, MAX_SPEED, VISCOUS, COULOMB)
               for axis in AXES)
ORBIT_PARAMETERS = {'orbit_altitude': 500e3, 'orbit_inclination': 1.7, 'orbit_raan': 0.4,
                    'orbit_argument_of_latitude': 0.3, 'earth_rotation_angle': 1.2,
                    'magnetic_field': True}
ORBIT = CircularOrbit.from_altitude(500e3, 1.7, 0.4, 0.3)
STEP_NS = 1_000_000


def plant_settings(**extra):
    settings = {'inertia': INERTIA, 'initial_body_rates': RATES, 'integration_step': 0.001,
                'publish_rate': 100.0, 'lockstep': True, 'real_time_factor': 0.0,
                'publish_clock': True, 'start_paused': True, 'lockstep_timeout': 0.0}
    settings.update(extra)
    return settings


def overrides(settings):
    return [Parameter(name, value=value) for name, value in settings.items()]


def pure_simulator(**parts):
    return AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(INERTIA), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=tuple(RATES), integration_step_ns=STEP_NS, integrator='rk4',
        publish_rate=100.0, **parts))


def vector(message):
    return (message.vector.x, message.vector.y, message.vector.z)


def quaternion(message):
    q = message.quaternion
    return (q.x, q.y, q.z, q.w)


class HandController:
    """Answers the plant's samples: ``script(k) -> [message to publish, ...]``, stamped."""

    def __init__(self, context, topics, script):
        self.node = rclpy.create_node('hand_controller', context=context)
        self.script = script
        self.publishers = {topic: self.node.create_publisher(kind, topic, 10)
                           for topic, kind in topics.items()}
        self.samples = 0
        self.node.create_subscription(QuaternionStamped, 'attitude/quaternion', self._on_sample,
                                      1000)

    def _on_sample(self, message):
        for topic, command in self.script(self.samples):
            command.header.stamp = message.header.stamp
            self.publishers[topic].publish(command)
        self.samples += 1


def joint_command(names, efforts):
    return JointState(name=list(names), effort=[float(v) for v in efforts])


def wheel_script(k):
    """Full commands, subsets in another order, nameless ones, and saturating ones."""
    efforts = [0.002 * math.sin(0.1 * k + i) for i in range(4)]
    if k % 3 == 1:
        return [('wheels/command', joint_command(['rw3', 'rw1'], [efforts[2], efforts[0]]))]
    if k % 3 == 2:
        return [('wheels/command', joint_command([], efforts))]
    if k == 30:
        efforts[1] = 0.01  # beyond max_torque: clipped, flagged
    return [('wheels/command', joint_command(reversed(NAMES), reversed(efforts)))]


def wheel_truth(samples):
    """Return the samples of the pure simulator fed wheel_script's commands."""
    simulator = pure_simulator(wheels=WHEELS, initial_wheel_speeds=tuple(SPEEDS))
    truth = simulator.advance(0)
    held = [0.0] * 4
    while len(truth) < samples:
        for _, command in wheel_script(len(truth) - 1):
            names = command.name or NAMES
            for name, effort in zip(names, command.effort):
                held[NAMES.index(name)] = effort
        simulator.set_wheel_torque_command(held)
        truth.append(simulator.advance_to_next_sample())
    return truth


def run_lockstep(context, executor, plant, controllers, got, samples):
    """Un-pause ``plant`` once everything matched; spin until ``samples`` quaternions."""
    probe = got.node
    pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
    nodes = (plant, *controllers, probe)
    for node in nodes:
        executor.add_node(node)
    readers = [s for node in nodes[1:] for s in node.subscriptions]
    writers = [p for node in controllers for p in node.publishers
               if p.topic_name.startswith(('/wheels', '/magnetorquers', '/torque'))]
    spin_until(executor, lambda: pause.service_is_ready() and all(
        s.get_publisher_count() > 0 for s in readers) and all(
        p.get_subscription_count() > 0 for p in writers), DEADLINE_S, 'matched')
    pause.call_async(SetBool.Request(data=False))
    spin_until(executor, lambda: got.count('attitude/quaternion') >= samples, DEADLINE_S,
               f'{samples} samples')


class Probe(Collector):
    def __init__(self, context, topics):
        self.node = rclpy.create_node('probe', context=context)
        super().__init__(self.node, topics)


def test_wheels_in_lockstep_are_the_pure_simulator_and_keep_the_total_momentum():
    samples = 150
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            lockstep_inputs=['wheels/command'], sim_time_limit=(samples - 1) / 100.0,
            **WHEEL_PARAMETERS)))
        hand = HandController(context, {'wheels/command': JointState}, wheel_script)
        got = Probe(context, {'attitude/quaternion': QuaternionStamped,
                              'attitude/body_rates': Vector3Stamped,
                              'attitude/angular_momentum': Vector3Stamped,
                              'wheels/state': JointState, '/diagnostics': DiagnosticArray})
        run_lockstep(context, executor, plant, [hand.node], got, samples)
        spin_until(executor, lambda: got.count('wheels/state') >= samples, DEADLINE_S,
                   'the wheel states')
    truth = wheel_truth(samples)
    assert [stamp_ns(m) for m in got.messages['attitude/quaternion']] == \
        [s.time_ns for s in truth]
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [s.quaternion for s in truth]
    assert [vector(m) for m in got.messages['attitude/body_rates']] == \
        [s.body_rates for s in truth]
    states = got.messages['wheels/state']
    assert [stamp_ns(m) for m in states] == [s.time_ns for s in truth]
    assert all(list(m.name) == NAMES and len(m.position) == 0 and m.header.frame_id == 'body'
               for m in states)
    assert [tuple(m.velocity) for m in states] == [s.wheel_speeds for s in truth]
    assert [tuple(m.effort) for m in states] == [s.wheel_torques for s in truth]
    # Motor torques and friction are internal: H_I = R(q) (I w + sum J W g) is constant.
    tensor = Inertia.from_values(INERTIA).tensor
    momenta = np.array([
        Rotation.from_quat(quaternion(q)).apply(
            tensor @ vector(w) + sum(SPIN * speed * np.array(axis)
                                     for speed, axis in zip(wheels.velocity, AXES)))
        for q, w, wheels in zip(got.messages['attitude/quaternion'],
                                got.messages['attitude/body_rates'], states)])
    assert np.max(np.linalg.norm(momenta - momenta[0], axis=1)) <= 1e-12 * \
        np.linalg.norm(momenta[0])
    np.testing.assert_allclose([vector(m) for m in got.messages['attitude/angular_momentum']],
                               momenta, rtol=0, atol=1e-14)
    # The wheels did exchange momentum with the body, and saturation was flagged at k = 30.
    assert np.linalg.norm(np.subtract(truth[-1].body_rates, RATES)) > 1e-3
    plant_status = [status_values(s) for s in statuses(got.messages['/diagnostics'],
                                                       'attitude plant')]
    assert plant_status[0]['wheel_rw1_speed_rad_s'] == repr(100.0)
    assert float(plant_status[-1]['wheel_momentum_norm_Nms']) == pytest.approx(
        np.linalg.norm(truth[100].wheel_momentum), rel=1e-15)
    assert truth[31].wheel_saturated == (False, True, False, False)


def test_a_positive_wheel_command_turns_the_body_the_other_way():
    # One wheel along the principal z axis, all at rest: J (dW/dt + dw/dt) = u and
    # I_z dw/dt + J dW/dt = 0, so dw/dt = -u / (I_z - J) and dW/dt = I_z u / (J (I_z - J)).
    moments, spin, motor = [4.0, 7.0, 9.0], 0.5, 0.02
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides({
            'inertia': moments, 'initial_body_rates': [0.0, 0.0, 0.0], 'publish_rate': 100.0,
            'real_time_factor': 5.0, 'wheel_names': ['spin'], 'wheel_axes': [0.0, 0.0, 1.0],
            'wheel_inertia': [spin], 'wheel_max_torque': [1.0], 'wheel_max_speed': [1e4]}))
        got = Probe(context, {'attitude/body_rates': Vector3Stamped, 'wheels/state': JointState})
        publisher = got.node.create_publisher(JointState, 'wheels/command', 10)
        for node in (plant, got.node):
            executor.add_node(node)
        spin_until(executor, lambda: publisher.get_subscription_count() > 0, DEADLINE_S,
                   'discovery')
        publisher.publish(joint_command([], [motor]))  # no names: wheel_names order
        spin_until(executor, lambda: got.count('wheels/state') > 0 and
                   got.messages['wheels/state'][-1].velocity[0] > 1.0, DEADLINE_S, 'spin-up')
    by_stamp = {stamp_ns(m): m for m in got.messages['wheels/state']}
    moving = [(stamp_ns(m) * 1e-9, vector(m), by_stamp[stamp_ns(m)])
              for m in got.messages['attitude/body_rates']
              if stamp_ns(m) in by_stamp and by_stamp[stamp_ns(m)].velocity[0] > 0.0]
    (t0, w0, s0), (t1, w1, s1) = moving[1], moving[-1]
    reduced = moments[2] - spin
    assert (w1[2] - w0[2]) / (t1 - t0) == pytest.approx(-motor / reduced, rel=1e-9)
    assert w1[:2] == (0.0, 0.0) and w1[2] < 0.0
    assert (s1.velocity[0] - s0.velocity[0]) / (t1 - t0) == pytest.approx(
        moments[2] * motor / (spin * reduced), rel=1e-9)
    assert tuple(s1.effort) == (motor,)


def dipole_command(values, frame=''):
    command = Vector3Stamped()
    command.header.frame_id = frame
    command.vector.x, command.vector.y, command.vector.z = values
    return command


def dipole_script(k):
    return [('magnetorquers/command', dipole_command((0.8 if k >= 60 else 0.3, -0.2, 0.4)))]


def test_magnetorquers_apply_m_cross_b_and_saturate_per_axis():
    samples, limit = 120, (0.5, 0.5, 0.5)
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            lockstep_inputs=['magnetorquers/command'], sim_time_limit=(samples - 1) / 100.0,
            magnetorquer_max_dipole=list(limit), **ORBIT_PARAMETERS)))
        hand = HandController(context, {'magnetorquers/command': Vector3Stamped}, dipole_script)
        got = Probe(context, {'attitude/quaternion': QuaternionStamped,
                              'attitude/body_rates': Vector3Stamped,
                              'environment/magnetic_field': MagneticField,
                              'orbit/position': PointStamped, 'orbit/velocity': Vector3Stamped,
                              'attitude/lvlh_quaternion': QuaternionStamped,
                              '/diagnostics': DiagnosticArray})
        run_lockstep(context, executor, plant, [hand.node], got, samples)
        spin_until(executor, lambda: got.count('environment/magnetic_field') >= samples and
                   got.count('attitude/lvlh_quaternion') >= samples, DEADLINE_S, 'the field')
    simulator = pure_simulator(orbit=ORBIT, magnetic_field=TiltedDipole(
        earth_rotation=EarthRotation(1.2)), max_dipole=limit)
    truth = simulator.advance(0)
    while len(truth) < samples:
        simulator.set_dipole_command(vector(dipole_script(len(truth) - 1)[0][1]))
        truth.append(simulator.advance_to_next_sample())
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [s.quaternion for s in truth]
    fields = got.messages['environment/magnetic_field']
    assert [(m.magnetic_field.x, m.magnetic_field.y, m.magnetic_field.z) for m in fields] == \
        [s.magnetic_field for s in truth]
    assert fields[0].header.frame_id == 'body' and not any(fields[0].magnetic_field_covariance)
    positions = got.messages['orbit/position']
    assert positions[0].header.frame_id == 'world'
    assert [(m.point.x, m.point.y, m.point.z) for m in positions] == [s.position for s in truth]
    assert [vector(m) for m in got.messages['orbit/velocity']] == [s.velocity for s in truth]
    lvlh = got.messages['attitude/lvlh_quaternion']
    assert lvlh[0].header.frame_id == 'lvlh'
    assert [quaternion(m) for m in lvlh] == [s.attitude_lvlh for s in truth]
    # m x B, from the published field and the commanded dipole (clipped to 0.5 on x from
    # k = 60): dH_I/dt = R(q) (m x B_B), held over each sample period: its trapezoid.
    tensor = Inertia.from_values(INERTIA).tensor
    rotations = [Rotation.from_quat(quaternion(m)) for m in got.messages['attitude/quaternion']]
    momenta = [r.apply(tensor @ vector(w))
               for r, w in zip(rotations, got.messages['attitude/body_rates'])]
    fields_body = [(m.magnetic_field.x, m.magnetic_field.y, m.magnetic_field.z) for m in fields]
    for k in range(samples - 1):
        dipole = (0.5 if k >= 60 else 0.3, -0.2, 0.4)
        expected = 0.5 * (rotations[k].apply(np.cross(dipole, fields_body[k])) +
                          rotations[k + 1].apply(np.cross(dipole, fields_body[k + 1])))
        rate = (momenta[k + 1] - momenta[k]) / 0.01
        np.testing.assert_allclose(rate, expected, rtol=0, atol=1e-6 * np.linalg.norm(expected))
    flags = [status_values(s) for s in statuses(got.messages['/diagnostics'],
                                                'attitude plant')]
    assert [f['magnetorquer_x_saturated'] for f in flags] == ['false', 'true']
    assert flags[-1]['magnetorquer_y_saturated'] == 'false'


def test_bad_wheel_and_magnetorquer_commands_are_dropped_and_counted():
    bad_wheels = [joint_command(['rw9'], [0.001]), joint_command(['rw1'], [math.nan]),
                  joint_command(['rw1', 'rw2'], [0.001]), joint_command(['rw1', 'rw1'],
                                                                        [0.001, 0.001]),
                  joint_command([], [0.001, 0.002]), joint_command(['rw2'], [math.inf])]
    bad_dipoles = [dipole_command((0.1, 0.0, 0.0), 'world'),
                   dipole_command((math.nan, 0.0, 0.0)), dipole_command((0.0, -math.inf, 0.0))]
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides({
            'inertia': INERTIA, 'initial_body_rates': RATES, 'publish_rate': 100.0,
            'real_time_factor': 2.0, 'magnetorquer_max_dipole': [0.2, 0.2, 0.2],
            **WHEEL_PARAMETERS, **ORBIT_PARAMETERS}))
        got = Probe(context, {'attitude/quaternion': QuaternionStamped,
                              'wheels/state': JointState, '/diagnostics': DiagnosticArray})
        wheels = got.node.create_publisher(JointState, 'wheels/command', 10)
        dipoles = got.node.create_publisher(Vector3Stamped, 'magnetorquers/command', 10)
        for node in (plant, got.node):
            executor.add_node(node)
        spin_until(executor, lambda: wheels.get_subscription_count() > 0 and
                   dipoles.get_subscription_count() > 0, DEADLINE_S, 'discovery')
        rounds, refused = 10, 0
        for _ in range(rounds):
            for publisher, message in [*((wheels, m) for m in bad_wheels),
                                       *((dipoles, m) for m in bad_dipoles)]:
                publisher.publish(message)
                refused += 1
                spin_until(executor, lambda: sum(i.rejected for i in plant._inputs) == refused,
                           DEADLINE_S, f'refusal {refused}')

        def counts():
            pace = statuses(got.messages['/diagnostics'], 'pace and inputs')
            return status_values(pace[-1]) if pace else {}

        spin_until(executor, lambda: counts().get('wheel_commands_rejected') ==
                   str(rounds * len(bad_wheels)) and
                   counts().get('magnetorquer_commands_rejected') ==
                   str(rounds * len(bad_dipoles)), DEADLINE_S, 'the counts')
    values = counts()
    assert values['torque_commands_rejected'] == '0'
    assert values['wheel_commands_stale'] == '0' and values['magnetorquer_commands_stale'] == '0'
    # Nothing reached the simulator: the trajectory is the one without commands.
    simulator = pure_simulator(
        wheels=WHEELS, initial_wheel_speeds=tuple(SPEEDS), orbit=ORBIT,
        magnetic_field=TiltedDipole(earth_rotation=EarthRotation(1.2)), max_dipole=(0.2,) * 3)
    for message in got.messages['attitude/quaternion']:
        assert quaternion(message) == simulator.advance(stamp_ns(message))[-1].quaternion
    assert all(tuple(m.effort) == tuple(-VISCOUS * v - COULOMB * math.copysign(1.0, v)
                                        for v in m.velocity)
               for m in got.messages['wheels/state'])


def test_a_free_body_publishes_and_reports_exactly_what_it_did_before():
    old_state_keys = ['simulation_time_s', 'kinetic_energy_J', 'angular_momentum_norm_Nms',
                      'quaternion_norm_error', 'steps_taken', 'gimbal_lock', 'accuracy_exceeded',
                      'halted']
    old_pace_keys = ['simulation_time_s', 'paused', 'real_time_factor_requested',
                     'real_time_factor_achieved', 'steps_late', 'pace_dropped_s',
                     'wall_share_simulating', 'wall_share_writing',  # for every plant
                     'torque_commands_rejected', 'torque_commands_stale']
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides({
            'inertia': INERTIA, 'publish_rate': 100.0, 'real_time_factor': 5.0}))
        got = Probe(context, {'/diagnostics': DiagnosticArray})
        for node in (plant, got.node):
            executor.add_node(node)
        spin_until(executor, lambda: statuses(got.messages['/diagnostics'], 'pace and inputs'),
                   DEADLINE_S, 'a pace status')
        published = {p.topic_name for p in plant.publishers}
        subscribed = {s.topic_name for s in plant.subscriptions}
    assert published == {'/attitude/quaternion', '/attitude/euler', '/attitude/body_rates',
                         '/attitude/imu', '/attitude/angular_momentum', '/attitude/odometry',
                         '/attitude/pose', '/attitude/markers', '/diagnostics',
                         '/parameter_events'}
    assert subscribed == {'/torque'}
    assert [kv.key for kv in statuses(got.messages['/diagnostics'], 'attitude plant')[0].values] \
        == old_state_keys
    assert [kv.key for kv in statuses(got.messages['/diagnostics'],
                                      'pace and inputs')[0].values] == old_pace_keys


# -- the controllers in the loop ------------------------------------------------------------

TARGET_321 = [0.5, -0.3, 1.0]
GAINS = {'natural_frequency': 0.3, 'damping_ratio': 1.0, 'max_torque': 0.002}


def test_the_slew_controller_on_the_wheels_is_the_pure_closed_loop():
    samples = 120
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            lockstep_inputs=['wheels/command'], sim_time_limit=(samples - 1) / 100.0,
            **WHEEL_PARAMETERS)))
        controller = SlewControllerNode(context=context, parameter_overrides=overrides({
            'inertia': INERTIA, 'target_euler_321': TARGET_321, 'actuator': 'wheels',
            'wheel_names': NAMES[::-1], 'wheel_axes': [v for a in AXES[::-1] for v in a],
            'wheel_inertia': [SPIN], **GAINS}))
        got = Probe(context, {'attitude/quaternion': QuaternionStamped,
                              'wheels/command': JointState})
        run_lockstep(context, executor, plant, [controller], got, samples)
        spin_until(executor, lambda: got.count('wheels/command') >= samples, DEADLINE_S,
                   'the answers')
        assert '/torque' not in {p.topic_name for p in controller.publishers}
    target = target_from({'target_quaternion': None, 'target_euler_321': TARGET_321})
    law = SlewController(INERTIA, target, GAINS['natural_frequency'], GAINS['damping_ratio'],
                         GAINS['max_torque'], wheels=WheelArray(AXES, [SPIN] * 4))
    simulator = pure_simulator(wheels=WHEELS, initial_wheel_speeds=tuple(SPEEDS))
    truth = simulator.advance(0)
    while len(truth) < samples:
        state = truth[-1]
        simulator.set_wheel_torque_command(law.wheel_torques(state.quaternion, state.body_rates,
                                                             state.wheel_speeds))
        truth.append(simulator.advance_to_next_sample())
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [s.quaternion for s in truth]
    commands = got.messages['wheels/command']
    assert [stamp_ns(m) for m in commands] == [s.time_ns for s in truth]
    assert list(commands[0].name) == NAMES[::-1]  # its own order, matched by name
    # The allocation by hand for one state: u = -3/4 G^T T (the pyramid's pinv).
    state = truth[40]
    torque = law.torque(state.quaternion, state.body_rates, state.wheel_speeds)
    assert list(commands[40].effort)[::-1] == pytest.approx(
        [-0.75 * float(np.dot(axis, torque)) for axis in AXES], rel=1e-12, abs=1e-18)


def test_b_dot_in_lockstep_is_the_pure_closed_loop_and_the_rates_fall():
    samples, rates = 1500, [0.1, -0.08, 0.12]
    settings = {**ORBIT_PARAMETERS, 'magnetorquer_max_dipole': [0.2, 0.2, 0.2],
                'initial_body_rates': rates, 'integration_step': 0.01, 'publish_rate': 10.0}
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            lockstep_inputs=['magnetorquers/command'], sim_time_limit=(samples - 1) / 10.0,
            **settings)))
        controller = BDotControllerNode(context=context, parameter_overrides=overrides({
            'bdot_gain': 2e5, 'magnetorquer_max_dipole': [0.2, 0.2, 0.2]}))
        got = Probe(context, {'attitude/quaternion': QuaternionStamped,
                              'attitude/body_rates': Vector3Stamped,
                              'magnetorquers/command': Vector3Stamped})
        run_lockstep(context, executor, plant, [controller], got, samples)
        spin_until(executor, lambda: got.count('magnetorquers/command') >= samples, DEADLINE_S,
                   'the answers')
    simulator = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(INERTIA), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=tuple(rates), integration_step_ns=10_000_000, integrator='rk4',
        publish_rate=10.0, orbit=ORBIT, magnetic_field=TiltedDipole(
            earth_rotation=EarthRotation(1.2)), max_dipole=(0.2,) * 3))
    law = BDotController(2e5, (0.2, 0.2, 0.2))
    truth = simulator.advance(0)
    while len(truth) < samples:
        state = truth[-1]
        simulator.set_dipole_command(law.dipole(state.time_ns * 1e-9, state.magnetic_field))
        truth.append(simulator.advance_to_next_sample())
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [s.quaternion for s in truth]
    commands = got.messages['magnetorquers/command']
    assert [stamp_ns(m) for m in commands] == [s.time_ns for s in truth]
    assert vector(commands[0]) == (0.0, 0.0, 0.0)  # no rate from one reading
    assert max(abs(v) for m in commands for v in vector(m)) == 0.2  # it saturated
    # Without gravity gradient or a residual dipole only the torquers change the energy: B-dot
    # takes it out (2 % of the rate in 150 s at 0.2 A m^2).
    energies = [s.kinetic_energy for s in truth]
    assert max(np.diff(energies[::10])) < 0.0
    speeds = [np.linalg.norm(vector(m)) for m in got.messages['attitude/body_rates']]
    assert speeds[-1] < 0.98 * speeds[0]
