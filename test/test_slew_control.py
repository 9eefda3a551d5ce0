# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The slew controller: the control law by hand and in closed loop, and its node in-process.

The closed loops run the pure :class:`attitude_sim.core.simulator.AttitudeSimulator` (no ROS), with
the command applied a few samples late as when the plant runs faster than real time; scipy's
``Rotation`` is the independent oracle for angles.
"""

import math

from attitude_sim.core.control import attitude_error, pd_gains, SlewController
from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.core.wheels import ReactionWheel, WheelArray
from attitude_sim.nodes.parameters import ParameterError
from attitude_sim.nodes.slew_controller import (CONTROLLER_PARAMETERS, SlewControllerNode,
                                                target_from)
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import Collector, DEADLINE_S, RELIABLE, ros_context, spin_until, stamp_ns
from scipy.spatial.transform import Rotation

# The example CubeSat of config/attitude_sim.yaml: full tensor, tip-off tumble, 2 mN m.
CUBESAT = [0.185, -0.0015, 0.0008, -0.0015, 0.144, 0.0011, 0.0008, 0.0011, 0.061]
TUMBLE = (0.02, -0.015, 0.03)
MAX_TORQUE = 0.002
DIAGONAL = [0.185, 0.144, 0.061]


def quaternion_321(roll, pitch, yaw):
    """(x, y, z, w) of intrinsic 3-2-1 angles, from scipy (the oracle)."""
    return tuple(Rotation.from_euler('ZYX', [yaw, pitch, roll]).as_quat())


def angle_deg(a, b):
    return math.degrees((Rotation.from_quat(a).inv() * Rotation.from_quat(b)).magnitude())


def closed_loop(controller, inertia, rates, seconds, delay_samples=0, rate_hz=10.0):
    """Yield (sample, torque) with the command applied ``delay_samples`` samples late."""
    simulator = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(inertia), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=rates, integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=rate_hz))
    pending = []
    sample = simulator.advance(0)[0]
    for _ in range(int(seconds * rate_hz)):
        torque = controller.torque(sample.quaternion, sample.body_rates)
        pending.append(torque)
        if len(pending) > delay_samples:
            simulator.set_torque_command(pending.pop(0))
        yield sample, torque
        sample = simulator.advance_to_next_sample()


def test_demo_slew_of_the_cubesat_settles_within_a_tenth_of_a_degree_despite_delay():
    target = quaternion_321(math.radians(30), math.radians(-20), math.radians(60))
    controller = SlewController(CUBESAT, target, 0.2, 1.0, max_torque=MAX_TORQUE)
    # 0.3 s of command delay: what the demo sees at real_time_factor 10 and worse.
    run = list(closed_loop(controller, CUBESAT, TUMBLE, 70.0, delay_samples=3))
    assert max(abs(v) for _, torque in run for v in torque) == MAX_TORQUE  # it saturated
    errors = [angle_deg(target, sample.quaternion) for sample, _ in run]
    assert errors[0] > 73.0
    settled = [e < 0.1 for e in errors]
    first_inside = settled.index(True)
    assert all(settled[first_inside:]), 'left the 0.1 deg band after entering it'
    assert first_inside / 10.0 < 60.0  # s
    assert errors[-1] < 0.01
    assert np.linalg.norm(run[-1][0].body_rates) < math.radians(0.01)


def test_gains_give_the_documented_second_order_response_without_saturation():
    # Small error from rest about a skew axis, full tensor: with Kp = wn^2 I, Kd = 2 zeta wn I
    # and the gyroscopic term every axis follows e(t) = e0 (1 + wn t) exp(-wn t) (zeta = 1).
    wn, e0 = 0.5, 1e-3
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    start = tuple(Rotation.from_rotvec(e0 * axis).as_quat())
    controller = SlewController(CUBESAT, (0.0, 0.0, 0.0, 1.0), wn, 1.0)
    simulator = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(CUBESAT), initial_quaternion=start,
        initial_body_rates=(0.0, 0.0, 0.0), integration_step_ns=1_000_000,
        integrator='rk4', publish_rate=1000.0))
    sample = simulator.advance(0)[0]
    for _ in range(4000):  # 4 s, commands at every integration step
        simulator.set_torque_command(controller.torque(sample.quaternion, sample.body_rates))
        sample = simulator.advance_to_next_sample()
    t = sample.time_ns * 1e-9
    expected = e0 * (1 + wn * t) * math.exp(-wn * t) * axis
    # The zero-order hold over 1 ms and the small-angle terms are a few 1e-4 relative.
    assert np.allclose(controller.error(sample.quaternion), expected, rtol=0, atol=1e-6)


def test_torque_by_hand_sign_saturation_gyroscopic_term_and_shorter_rotation():
    wn, zeta = 0.2, 1.0
    controller = SlewController(DIAGONAL, (0.0, 0.0, 0.0, 1.0), wn, zeta)
    theta = math.radians(10)
    rolled = (math.sin(theta / 2), 0.0, 0.0, math.cos(theta / 2))
    # Rolled +10 deg about x from the target: push back about -x, Kp_x e = I_x wn^2 2 sin(th/2).
    torque = controller.torque(rolled, (0.0, 0.0, 0.0))
    assert torque[0] == pytest.approx(-DIAGONAL[0] * wn ** 2 * 2 * math.sin(theta / 2))
    assert torque[1:] == (0.0, 0.0)
    # -q is the same attitude: same torque, never the long way round.
    assert controller.torque(tuple(-v for v in rolled), (0.0, 0.0, 0.0)) == \
        pytest.approx(torque)
    # At the target: -Kd w + w x (I w).
    w = np.array([0.1, -0.2, 0.3])
    expected = -2 * zeta * wn * np.array(DIAGONAL) * w + np.cross(w, np.array(DIAGONAL) * w)
    assert controller.torque((0.0, 0.0, 0.0, 1.0), w) == pytest.approx(tuple(expected))
    # Saturation per axis: each component clipped, signs kept.
    controller.set_max_torque(1e-4)
    assert controller.torque((0.0, 0.0, 0.0, 1.0), w) == \
        pytest.approx(tuple(np.clip(expected, -1e-4, 1e-4)))
    kp, kd = pd_gains(CUBESAT, wn, zeta)
    assert np.array_equal(kp, wn ** 2 * Inertia.from_values(CUBESAT).tensor)
    assert np.array_equal(kd, 2 * zeta * wn * Inertia.from_values(CUBESAT).tensor)


def test_attitude_error_is_the_eigen_axis_rotation_vector_up_to_pi():
    rng = np.random.default_rng(7)
    for target, attitude in zip(Rotation.random(200, rng), Rotation.random(200, rng)):
        expected = (target.inv() * attitude).as_rotvec()  # scipy: angle in [0, pi]
        error = attitude_error(target.as_quat(), attitude.as_quat())
        assert np.allclose(error, expected, atol=1e-12)
    assert np.array_equal(attitude_error((0, 0, 0, 1), (0, 0, 0, -1)), np.zeros(3))


def targets(quaternion, roll_pitch_yaw):
    return target_from({'target_quaternion': quaternion, 'target_euler_321': roll_pitch_yaw})


def test_target_parameters_follow_the_either_or_rule():
    from_euler = targets(None, [0.1, -0.2, 0.3])
    assert angle_deg(from_euler, quaternion_321(0.1, -0.2, 0.3)) < 1e-9
    assert targets(list(from_euler), [0.1, -0.2, 0.3]) == pytest.approx(from_euler)
    assert targets(None, None) == (0.0, 0.0, 0.0, 1.0)
    with pytest.raises(ParameterError, match="'target_euler_321'.*disagrees"):
        targets([0.0, 0.0, 0.0, 1.0], [0.1, -0.2, 0.3])
    # A `ros2 param dump` file writes the unset one as null, read back as the string 'null'.
    specs = {spec.name: spec for spec in CONTROLLER_PARAMETERS}
    assert specs['target_quaternion'].validate('null') is None
    with pytest.raises(ParameterError, match='natural_frequency'):
        specs['natural_frequency'].validate('null')


def test_node_pairs_states_by_stamp_and_answers_each_with_a_stamped_torque():
    target = quaternion_321(0.0, 0.0, 0.5)
    with ros_context() as (context, executor):
        node = SlewControllerNode(context=context, parameter_overrides=[
            Parameter('inertia', value=DIAGONAL), Parameter('max_torque', value=MAX_TORQUE),
            Parameter('target_quaternion', value=list(target))])
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'torque': Vector3Stamped, 'slew/error': Vector3Stamped})
        quaternion_pub = probe.create_publisher(QuaternionStamped, 'attitude/quaternion',
                                                RELIABLE)
        rates_pub = probe.create_publisher(Vector3Stamped, 'attitude/body_rates', RELIABLE)
        executor.add_node(node)
        executor.add_node(probe)
        spin_until(executor, lambda: node.count_publishers('attitude/body_rates') and
                   probe.count_subscribers('attitude/body_rates'), DEADLINE_S, 'matching')
        state = QuaternionStamped()
        state.header.stamp.sec = 3
        state.quaternion.w = 1.0
        rates = Vector3Stamped()
        rates.header.stamp.sec = 4  # a different stamp: no pair, no command
        rates.header.frame_id = 'body'
        rates.vector.z = 0.01
        quaternion_pub.publish(state)
        rates_pub.publish(rates)
        rates.header.stamp.sec = 3
        rates_pub.publish(rates)
        spin_until(executor, lambda: got.count('slew/error') >= 1, DEADLINE_S, 'the command')
        for _ in range(20):
            executor.spin_once(timeout_sec=0.01)
        # A runtime target change is validated against the other target parameter.
        refused = node.set_parameters([Parameter('target_euler_321', value=[0.0, 0.0, 1.0])])
    assert [stamp_ns(m) for m in got.messages['torque']] == [3_000_000_000]
    torque = got.messages['torque'][0]
    assert torque.header.frame_id == ''
    expected = SlewController(DIAGONAL, target, 0.2, 1.0, MAX_TORQUE).torque(
        (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.01))
    assert (torque.vector.x, torque.vector.y, torque.vector.z) == pytest.approx(expected)
    error = got.messages['slew/error'][0]
    assert error.header.frame_id == 'body'
    assert math.hypot(error.vector.x, error.vector.y, error.vector.z) == pytest.approx(0.5)
    assert not refused[0].successful and 'disagrees' in refused[0].reason


def test_the_docstring_example_runs():
    import doctest

    import attitude_sim.core.control
    assert doctest.testmod(attitude_sim.core.control).failed == 0


@pytest.mark.parametrize('overrides, message', [
    ({'target_quaternion': [0.0, 0.0, 0.0, 1.0], 'target_euler_321': [0.1, 0.0, 0.0]},
     "parameter 'target_euler_321': disagrees with target_quaternion by 0.1 rad"),
    ({'target_quaternion': [0.0, 0.0, 0.0, 0.0]},
     "parameter 'target_quaternion': the zero quaternion is not a rotation"),
    ({'inertia': [1.0, 1.0, 5.0]}, "parameter 'inertia': inertia is not physically realizable"),
    ({'damping_ratio': 0.0}, "parameter 'damping_ratio': "),
])
def test_node_refuses_bad_start_up_parameters_with_one_line(overrides, message):
    with ros_context() as (context, _):
        with pytest.raises(ParameterError) as refused:
            SlewControllerNode(context=context, parameter_overrides=[
                Parameter(name, value=value) for name, value in overrides.items()])
    assert str(refused.value).startswith(message)
    assert '\n' not in str(refused.value)


# -- wheel mode -------------------------------------------------------------------------------

def pyramid(tilt=math.acos(1.0 / math.sqrt(3.0))):
    return [(math.sin(tilt) * math.cos(k * math.pi / 2),
             math.sin(tilt) * math.sin(k * math.pi / 2), math.cos(tilt)) for k in range(4)]


def test_wheel_allocation_by_hand():
    # Pyramid at 54.74 deg: G G^T = 4/3 I, so pinv(G) = 3/4 G^T and u = -3/4 G^T T.
    axes = pyramid()
    wheels = WheelArray(axes, [5e-5] * 4)
    torque = (1e-3, -2e-3, 0.5e-3)
    by_hand = [-0.75 * float(np.dot(axis, torque)) for axis in axes]
    assert wheels.motor_torques(torque) == pytest.approx(by_hand, rel=1e-12, abs=1e-18)
    # The body feels -G u = T, and u has no null-space part (+, -, +, - spins nothing).
    reaction = -np.array(axes).T @ np.array(wheels.motor_torques(torque))
    np.testing.assert_allclose(reaction, torque, rtol=0, atol=1e-18)
    assert abs(np.dot(wheels.motor_torques(torque), [1, -1, 1, -1])) < 1e-18
    # Three wheels along the body axes: u = -T; one along z only: the z part, x and y lost.
    assert WheelArray(np.eye(3), [1e-4] * 3).motor_torques(torque) == \
        pytest.approx((-1e-3, 2e-3, -0.5e-3), abs=1e-18)
    assert WheelArray([(0.0, 0.0, 2.0)], [1e-4]).motor_torques(torque) == \
        pytest.approx((-0.5e-3,), abs=1e-18)


def test_wheel_mode_gyroscopic_term_holds_the_wheels_momentum_and_gains_the_rate_inertia():
    wn, zeta, spin = 0.2, 1.0, 5e-5
    axes = pyramid()
    wheels = WheelArray(axes, [spin] * 4)
    controller = SlewController(CUBESAT, (0.0, 0.0, 0.0, 1.0), wn, zeta, wheels=wheels)
    w, speeds = np.array([0.01, -0.02, 0.015]), [300.0, -120.0, 50.0, 10.0]
    inertia = Inertia.from_values(CUBESAT).tensor
    h = sum(spin * speed * np.array(axis) for speed, axis in zip(speeds, axes))
    rate_inertia = inertia - sum(spin * np.outer(axis, axis) for axis in axes)
    # At the target: T = -Kd w + w x (I w + h), Kd = 2 zeta wn (I - L).
    expected = -2 * zeta * wn * rate_inertia @ w + np.cross(w, inertia @ w + h)
    torque = controller.torque((0.0, 0.0, 0.0, 1.0), w, speeds)
    np.testing.assert_allclose(torque, expected, rtol=1e-12, atol=1e-18)
    assert controller.wheel_torques((0.0, 0.0, 0.0, 1.0), w, speeds) == pytest.approx(
        [-0.75 * float(np.dot(axis, expected)) for axis in axes], rel=1e-12, abs=1e-18)
    with pytest.raises(ValueError, match='4 wheels'):
        controller.wheel_torques((0.0, 0.0, 0.0, 1.0), w, speeds[:3])
    with pytest.raises(ValueError, match='no wheels'):
        SlewController(CUBESAT, (0.0, 0.0, 0.0, 1.0), wn, zeta).wheel_torques(
            (0.0, 0.0, 0.0, 1.0), w, speeds)


def test_wheel_mode_gives_the_documented_second_order_response():
    # Three big wheels (a third of the inertia spins with them): only with the gains of I - L
    # and the wheels' momentum in the gyroscopic term is the error e0 (1 + wn t) exp(-wn t).
    wn, e0 = 0.5, 1e-3
    moments = (0.185, 0.144, 0.061)
    spins = tuple(m / 3 for m in moments)
    wheels = tuple(ReactionWheel(axis, spin, 1.0, 1e4) for axis, spin in zip(np.eye(3), spins))
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    simulator = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(moments), initial_quaternion=tuple(
            Rotation.from_rotvec(e0 * axis).as_quat()), initial_body_rates=(0.0, 0.0, 0.0),
        integration_step_ns=1_000_000, integrator='rk4', publish_rate=1000.0, wheels=wheels,
        initial_wheel_speeds=(20.0, -30.0, 40.0)))
    controller = SlewController(moments, (0.0, 0.0, 0.0, 1.0), wn, 1.0,
                                wheels=WheelArray(np.eye(3), spins))
    sample = simulator.advance(0)[0]
    for _ in range(4000):
        simulator.set_wheel_torque_command(controller.wheel_torques(
            sample.quaternion, sample.body_rates, sample.wheel_speeds))
        sample = simulator.advance_to_next_sample()
    t = sample.time_ns * 1e-9
    expected = e0 * (1 + wn * t) * math.exp(-wn * t) * axis
    assert np.allclose(controller.error(sample.quaternion), expected, rtol=0, atol=1e-6)
    # The same loop with the locked inertia in the gains (a plain torque controller's) is off.
    plain = SlewController(moments, (0.0, 0.0, 0.0, 1.0), wn, 1.0)
    gains = np.diag(plain._kp) / np.diag(controller._kp)
    np.testing.assert_allclose(gains, 1.5)


def test_a_run_time_target_change_starts_a_new_slew():
    # The change reaches the law once (it once also went to a second callback that took the
    # parameter list for a dict and raised).
    with ros_context() as (context, _):
        node = SlewControllerNode(context=context, parameter_overrides=[
            Parameter('inertia', value=DIAGONAL)])
        (result,) = node.set_parameters([Parameter('target_euler_321', value=[0.1, -0.2, 0.3])])
        assert result.successful, result.reason
        assert angle_deg(node._law.target_quaternion, quaternion_321(0.1, -0.2, 0.3)) < 1e-9
        (result,) = node.set_parameters([Parameter('natural_frequency', value=0.4)])
        kp, _ = pd_gains(DIAGONAL, 0.4, 1.0)
        assert result.successful and np.array_equal(node._law._kp, kp)
