# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_node in-process: outputs, torque semantics, services, bad input, parameters."""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.nodes.attitude_node import AttitudeNode
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import (call, Collector, DEADLINE_S, ros_context, spin_for, spin_until,
                         stamp_ns, status_values, statuses)
from rosgraph_msgs.msg import Clock
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool, Trigger

MOMENTS = [4.0, 7.0, 9.0]
RATES = [0.3, 0.02, -0.2]
TOPICS = {'attitude/quaternion': QuaternionStamped, 'attitude/euler': Vector3Stamped,
          'attitude/body_rates': Vector3Stamped, 'attitude/imu': Imu,
          'attitude/angular_momentum': Vector3Stamped, '/diagnostics': DiagnosticArray,
          '/clock': Clock}
# Paced at 5x: one sample per wake-up, so a collector in the same executor misses none. (As
# fast as possible, samples come in bursts that only another process can keep up with: see
# test_attitude_node_process.py.)
FAST = {'real_time_factor': 5.0, 'publish_clock': True}


def plant(context, **parameters):
    settings = {'inertia': MOMENTS, 'initial_body_rates': RATES, 'integration_step': 0.001,
                'integrator': 'rk4', 'publish_rate': 100.0}
    settings.update(parameters)
    return AttitudeNode(context=context, parameter_overrides=[
        Parameter(name, value=value) for name, value in settings.items()])


def rig(context, executor, topics=TOPICS, **parameters):
    node = plant(context, **parameters)
    probe = rclpy_node(context)
    collector = Collector(probe, topics)
    executor.add_node(node)
    executor.add_node(probe)
    return node, probe, collector


def rclpy_node(context, name='probe'):
    return rclpy.create_node(name, context=context)


def vector(message):
    return np.array([message.vector.x, message.vector.y, message.vector.z])


def test_torque_free_outputs_agree_with_each_other_and_with_the_pure_simulator():
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, **FAST)
        spin_until(executor, lambda: got.count('attitude/imu') >= 300, DEADLINE_S, '300 samples')
        executor.remove_node(node)
        node.destroy_node()
    n = min(got.count(t) for t in TOPICS if t != '/diagnostics')
    stamps = [stamp_ns(m) for m in got.messages['attitude/quaternion'][:n]]
    assert stamps == [k * 10_000_000 for k in range(n)]
    for topic in ('attitude/euler', 'attitude/body_rates', 'attitude/imu',
                  'attitude/angular_momentum'):
        assert [stamp_ns(m) for m in got.messages[topic][:n]] == stamps, topic
    assert [m.clock.sec * 10**9 + m.clock.nanosec for m in got.messages['/clock'][:n]] == stamps

    reference = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(MOMENTS), initial_quaternion=(0, 0, 0, 1),
        initial_body_rates=tuple(RATES), integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=100.0)).advance(stamps[-1])
    momentum0 = vector(got.messages['attitude/angular_momentum'][0])
    for k in range(n):
        q_msg = got.messages['attitude/quaternion'][k].quaternion
        q = (q_msg.x, q_msg.y, q_msg.z, q_msg.w)
        assert q == reference[k].quaternion  # same code path: bit for bit
        rates = vector(got.messages['attitude/body_rates'][k])
        assert tuple(rates) == reference[k].body_rates
        imu = got.messages['attitude/imu'][k]
        assert (imu.orientation.x, imu.orientation.y, imu.orientation.z,
                imu.orientation.w) == q
        assert (imu.angular_velocity.x, imu.angular_velocity.y,
                imu.angular_velocity.z) == tuple(rates)
        # Euler angles vs an independent oracle: x = roll, y = pitch, z = yaw.
        yaw, pitch, roll = Rotation.from_quat(q).as_euler('ZYX')
        assert np.allclose(vector(got.messages['attitude/euler'][k]), [roll, pitch, yaw],
                           atol=1e-12)
        # H_I = R(q) I w: constant to the integrator's accuracy.
        momentum = vector(got.messages['attitude/angular_momentum'][k])
        assert np.allclose(momentum, Rotation.from_quat(q).apply(np.multiply(MOMENTS, rates)),
                           atol=1e-14)
        assert np.linalg.norm(momentum - momentum0) < 1e-12
    energies = [float(status_values(status)['kinetic_energy_J'])
                for status in statuses(got.messages['/diagnostics'], 'attitude plant')]
    assert len(energies) >= 3 and np.ptp(energies) < 1e-13
    imu = got.messages['attitude/imu'][0]
    assert imu.header.frame_id == 'body' and imu.linear_acceleration_covariance[0] == -1.0
    assert got.messages['attitude/quaternion'][0].header.frame_id == 'world'


def publish_torque(probe, values, frame=''):
    publisher = probe.create_publisher(Vector3Stamped, 'torque', 10)
    message = Vector3Stamped()
    message.header.frame_id = frame
    message.vector.x, message.vector.y, message.vector.z = values
    return publisher, message


def test_torque_step_about_a_principal_axis_from_rest_gives_m_t_over_i():
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, initial_body_rates=[0.0, 0.0, 0.0],
                               real_time_factor=5.0)
        publisher, message = publish_torque(probe, (0.0, 0.7, 0.0))
        spin_until(executor, lambda: publisher.get_subscription_count() > 0,
                   DEADLINE_S, 'discovery')
        publisher.publish(message)
        spin_until(executor, lambda: got.count('attitude/body_rates') > 0 and
                   vector(got.messages['attitude/body_rates'][-1])[1] > 0.05,
                   DEADLINE_S, 'spin-up')
    rates = [(stamp_ns(m) * 1e-9, vector(m)) for m in got.messages['attitude/body_rates']]
    moving = [(t, w) for t, w in rates if w[1] > 0]
    # Slope between any two samples under torque is exactly M / I_y.
    (t0, w0), (t1, w1) = moving[1], moving[-1]
    assert (w1[1] - w0[1]) / (t1 - t0) == pytest.approx(0.7 / 7.0, rel=1e-9)
    assert np.all(w1[[0, 2]] == 0.0)


def test_inertial_torque_acts_as_its_body_frame_rotation():
    # Body yawed +90 deg: inertial x is body -y, so an inertial-x torque spins about body -y.
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, initial_body_rates=[0.0, 0.0, 0.0],
                               initial_euler_321=[0.0, 0.0, math.pi / 2], real_time_factor=5.0)
        publisher, message = publish_torque(probe, (0.7, 0.0, 0.0), frame='world')
        spin_until(executor, lambda: publisher.get_subscription_count() > 0,
                   DEADLINE_S, 'discovery')
        publisher.publish(message)
        spin_until(executor, lambda: got.count('attitude/body_rates') > 0 and
                   abs(vector(got.messages['attitude/body_rates'][-1])[1]) > 0.05,
                   DEADLINE_S, 'spin')
    w = vector(got.messages['attitude/body_rates'][-1])
    assert w[1] < 0 and abs(w[0]) < 1e-12 * abs(w[1]) and abs(w[2]) < 1e-12 * abs(w[1])


def test_a_step_whose_sample_cannot_be_integrated_answers_false_and_so_do_later_ones():
    with ros_context() as (context, executor):
        node = plant(context, start_paused=True, **FAST)
        probe = rclpy_node(context)
        for each in (node, probe):
            executor.add_node(each)
        publisher = probe.create_publisher(Vector3Stamped, 'torque', 10)
        spin_until(executor, lambda: publisher.get_subscription_count() > 0, DEADLINE_S,
                   'the torque input')
        command = Vector3Stamped()
        command.header.frame_id = 'body'
        command.vector.x = 1e60  # no step survives it: the plant halts
        answers = []
        for _ in range(20):  # the first step publishes t = 0; until the torque is in, more
            publisher.publish(command)
            answers.append(call(executor, probe, Trigger, '/attitude_dynamics/step',
                                Trigger.Request()))
            if not answers[-1].success:
                break
        later = call(executor, probe, Trigger, '/attitude_dynamics/step', Trigger.Request())
    assert answers[0].success and not answers[-1].success
    assert answers[-1].message.startswith('halted at t = ')
    assert (later.success, later.message) == (False, answers[-1].message)


def test_pause_stops_publishing_and_reset_republishes_the_initial_state():
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, **FAST)
        spin_until(executor, lambda: got.count('attitude/quaternion') > 50, DEADLINE_S, 'samples')
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=True)).success
        spin_for(executor, 0.2)
        paused_count = got.count('attitude/quaternion')
        spin_for(executor, 0.5)
        assert got.count('attitude/quaternion') == paused_count
        result = call(executor, probe, Trigger, '/attitude_dynamics/reset', Trigger.Request())
        assert result.success
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=False)).success
        spin_until(executor, lambda: got.count('attitude/quaternion') > paused_count + 10, 20,
                   'samples after resume')
    after = got.messages['attitude/body_rates'][paused_count:]
    assert stamp_ns(after[0]) == 0
    assert list(vector(after[0])) == RATES
    assert [stamp_ns(m) for m in after[:10]] == [k * 10_000_000 for k in range(10)]


def test_the_achieved_factor_falls_to_zero_while_paused():
    def pace():
        return statuses(got.messages['/diagnostics'], 'pace and inputs')

    def achieved(status):
        return float(status_values(status)['real_time_factor_achieved'])

    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, **FAST)
        spin_until(executor, lambda: any(achieved(s) > 1.0 for s in pace()
                                         if status_values(s)['real_time_factor_achieved'] !=
                                         'n/a'), DEADLINE_S, 'the factor achieved running')
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=True)).success
        count = len(pace())
        # The factor is over whole windows of at least a second, and the window open at the
        # pause holds some running time: a report or two may still show that; then 0.
        spin_until(executor, lambda: any(achieved(s) == 0.0 for s in pace()[count:]),
                   DEADLINE_S, 'a paused report with the factor 0')
        zero = next(k for k, s in enumerate(pace()) if k >= count and achieved(s) == 0.0)
        spin_until(executor, lambda: len(pace()) >= zero + 3, DEADLINE_S, 'two reports more')
    assert all(s.message == 'paused' and achieved(s) == 0.0 for s in pace()[zero:])


def test_the_pace_status_says_how_much_wall_time_the_simulator_and_the_writes_take():
    def shares():
        return [(float(v['wall_share_simulating']), float(v['wall_share_writing']))
                for v in map(status_values, statuses(got.messages['/diagnostics'],
                                                     'pace and inputs'))]

    with ros_context() as (context, executor):
        # As fast as possible, the probe subscribed to the state topics: both take time.
        node, probe, got = rig(context, executor, real_time_factor=0.0, publish_clock=True)
        spin_until(executor, lambda: any(s > 0.0 and w > 0.0 for s, w in shares()),
                   DEADLINE_S, 'a status with time simulating and writing')
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=True)).success
        count = len(shares())
        # One status written before the pause may arrive after its answer (another topic), and
        # the window open at the pause holds some running time: from the third on, none.
        spin_until(executor, lambda: len(shares()) >= count + 4, DEADLINE_S, 'four reports more')
    running, paused = shares()[:count], shares()[count + 2:]
    # Shares of the same window of wall time, of things that never overlap.
    assert all(0.0 <= s and 0.0 <= w and s + w <= 1.0 for s, w in running + paused)
    assert all(s == 0.0 and w < 0.01 for s, w in paused), paused  # the status's own write


def test_bad_torque_input_is_dropped_without_touching_the_state():
    # NaN, inf and unknown frames, flooded: the trajectory must stay the torque-free one.
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, real_time_factor=2.0)
        publisher, message = publish_torque(probe, (math.nan, 0.0, 0.0))
        spin_until(executor, lambda: publisher.get_subscription_count() > 0,
                   DEADLINE_S, 'discovery')
        bad = [((math.nan, 0.0, 0.0), ''), ((0.0, math.inf, 0.0), 'body'),
               ((1.0, 1.0, 1.0), 'moon'), ((-math.inf, 0.0, 1.0), 'world')]
        for k in range(2000):
            (message.vector.x, message.vector.y, message.vector.z), frame = bad[k % len(bad)]
            message.header.frame_id = frame
            publisher.publish(message)
            if k % 20 == 0:
                executor.spin_once(timeout_sec=0)
        spin_until(executor, lambda: got.count('attitude/quaternion') > 100, DEADLINE_S, 'samples')
        assert node._inputs[0].rejected > 0
    reference = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(MOMENTS), initial_quaternion=(0, 0, 0, 1),
        initial_body_rates=tuple(RATES), integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=100.0))
    for message in got.messages['attitude/body_rates']:
        expected = reference.advance(stamp_ns(message))[-1]
        assert tuple(vector(message)) == expected.body_rates


def test_a_dumped_null_leaves_the_initial_attitude_unset():
    # `ros2 param dump` writes the unset initial attitudes as null; rcl reads 'null' back.
    with ros_context() as (context, _):
        node = plant(context, initial_quaternion='null', initial_euler_321='~')
        for name in ('initial_quaternion', 'initial_euler_321'):
            assert node.get_parameter(name).type_ == Parameter.Type.NOT_SET
            assert node.describe_parameter(name).read_only
        assert node.get_parameter('inertia').value == MOMENTS


def test_run_time_parameters_change_and_bad_values_are_refused():
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, real_time_factor=5.0)
        executor.remove_node(probe)  # only the node's own parameter service is needed here
        results = node.set_parameters([Parameter('publish_rate', value=20.0)])
        assert results[0].successful
        refused = node.set_parameters([Parameter('publish_rate', value=-5.0),
                                       Parameter('publish_rate', value=0.0),
                                       Parameter('integration_step', value=0.01),
                                       Parameter('real_time_factor', value=0.0)])
        assert [r.successful for r in refused] == [False] * 4
        # The node's own reason, quoting the range `ros2 param describe` shows.
        described = node.describe_parameter('publish_rate').additional_constraints
        assert described == '[0.001, 10000]'
        assert refused[0].reason == f"parameter 'publish_rate': -5 is outside {described}"
        assert refused[1].reason == f"parameter 'publish_rate': 0 is outside {described}"
        assert 'read-only' in refused[2].reason
        assert 'publish_clock' in refused[3].reason
        for bad in (math.nan, math.inf):
            (result,) = node.set_parameters([Parameter('publish_rate', value=bad)])
            assert result.reason == f"parameter 'publish_rate': must be finite, got {bad}"
        executor.add_node(probe)
        spin_until(executor, lambda: got.count('attitude/quaternion') > 20, DEADLINE_S, 'samples')
    stamps = [stamp_ns(m) for m in got.messages['attitude/quaternion']]
    assert set(np.diff(stamps[-10:])) == {50_000_000}


def test_empty_arrays_survive_any_number_of_dump_and_reload_cycles(tmp_path):
    # `ros2 param dump` writes an empty array as `[]`, which rcl reads back as "not set" (then
    # dumped as null, read back as 'null'): each must leave the declared empty array, so the
    # next dump writes `[]` again instead of drifting to the string 'null'.
    names = ('sensors', 'wheel_names', 'magnetorquer_max_dipole', 'initial_wheel_speeds')
    for dumped in ('[]', 'null', "'null'"):
        path = tmp_path / 'dump.yaml'
        path.write_text('/**:\n  ros__parameters:\n' +
                        ''.join(f'    {name}: {dumped}\n' for name in names))
        with ros_context() as (context, _):
            node = AttitudeNode(context=context, cli_args=['--ros-args', '--params-file',
                                                           str(path)])
            for name in names:
                parameter = node.get_parameter(name)
                assert parameter.value == [] and \
                    parameter.type_ != Parameter.Type.STRING, (dumped, name, parameter.value)
            node.destroy_node()


def test_a_command_sent_before_the_one_in_force_is_stale_whatever_its_arrival():
    # What reliable delivery does after a flood (the backlog trails in behind a newer command
    # from another publisher), made deterministic: the node hands each message with its DDS
    # source timestamp to the torque input's sending order.
    with ros_context() as (context, executor):
        node = plant(context, start_paused=True)
        torque = next(i for i in node._inputs if i.topic == 'torque')

        def arrive(z, sent_ns):
            message = Vector3Stamped()
            message.vector.z = z
            node._on_command(torque, message, {'source_timestamp': sent_ns})

        arrive(0.5, 2_000)
        arrive(9.0, 1_000)  # sent earlier, arrived later: dropped
        assert node._simulator.applied_torque()[0] == (0.0, 0.0, 0.5)
        assert dict(torque.counts())['torque_commands_stale'] == '1'
        arrive(-0.5, 3_000)
        assert node._simulator.applied_torque()[0] == (0.0, 0.0, -0.5)
        node.destroy_node()
