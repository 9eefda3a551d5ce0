# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Reaction wheels against conservation of angular momentum and closed-form spin-up and decay."""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig, startup_check
from attitude_sim.core.wheels import ReactionWheel, ReactionWheels
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

# Four wheels on a pyramid: spin axes 54.74 deg from +z, 90 deg apart in azimuth.
TILT = math.acos(1.0 / math.sqrt(3.0))
PYRAMID = tuple((math.sin(TILT) * math.cos(k * math.pi / 2), math.sin(TILT) *
                 math.sin(k * math.pi / 2), math.cos(TILT)) for k in range(4))
FULL_TENSOR = Inertia.from_values([12.0, 0.4, -0.3, 0.4, 14.0, 0.6, -0.3, 0.6, 9.0])


def simulator(inertia, wheels, speeds=(), rates=(0.0, 0.0, 0.0), step_ns=10_000_000,
              publish_rate=1.0, quaternion=(0.0, 0.0, 0.0, 1.0)):
    return AttitudeSimulator(SimulatorConfig(
        inertia=inertia, initial_quaternion=quaternion, initial_body_rates=rates,
        integration_step_ns=step_ns, integrator='rk4', publish_rate=publish_rate,
        wheels=tuple(wheels), initial_wheel_speeds=tuple(speeds)))


def test_motor_torques_keep_the_total_inertial_momentum_for_ten_minutes():
    # Internal torques only: H_I = R(q) (I w + sum J W g) is constant. Truth: conservation,
    # computed here by scipy from the sampled states (not by the model's own invariant).
    wheels = [ReactionWheel(axis, 0.02, 0.05, 600.0) for axis in PYRAMID]
    q0 = tuple(Rotation.from_euler('ZYX', [0.3, -0.2, 0.5]).as_quat())
    # 5 ms: RK4's truncation leaves H_I constant to 1e-12 (at 10 ms it drifts by 1e-11).
    sim = simulator(FULL_TENSOR, wheels, (100.0, -80.0, 60.0, 40.0), (0.02, -0.01, 0.03),
                    quaternion=q0, step_ns=5_000_000)
    rng = np.random.default_rng(4)
    momenta = []
    for _ in range(60):
        sim.set_wheel_torque_command(tuple(rng.uniform(-0.04, 0.04, 4)))
        for sample in sim.advance(sim.time_ns + 10 * 10**9):
            body = FULL_TENSOR.tensor @ sample.body_rates + sum(
                0.02 * speed * np.array(axis) for speed, axis in zip(sample.wheel_speeds, PYRAMID))
            momenta.append(Rotation.from_quat(sample.quaternion).apply(body))
    momenta = np.array(momenta)
    assert sim.time_ns == 600 * 10**9 and not sim.halted
    scale = np.linalg.norm(momenta[0])
    assert np.max(np.linalg.norm(momenta - momenta[0], axis=1)) / scale <= 1e-12
    # The wheels did move momentum around: the body's rates changed a lot.
    last = sim.sample()
    assert np.linalg.norm(np.subtract(last.body_rates, (0.02, -0.01, 0.03))) > 1e-2
    # The sample's wheel share and total agree with the conserved value.
    np.testing.assert_allclose(last.angular_momentum, momenta[0], rtol=0, atol=1e-12 * scale)
    wheel_share = Rotation.from_quat(last.quaternion).apply(
        sum(0.02 * speed * np.array(axis) for speed, axis in zip(last.wheel_speeds, PYRAMID)))
    np.testing.assert_allclose(last.wheel_momentum, wheel_share, rtol=0, atol=1e-14)


def test_spin_up_about_a_principal_axis_counter_rotates_the_body():
    # From rest, wheel along the principal z axis, motor torque u: H = I_z w + J W = 0 and
    # J (dw/dt + dW/dt) = u, so dw/dt = -u / (I_z - J), W = I_z u t / (J (I_z - J)), and the
    # body turns about z by -u t^2 / (2 (I_z - J)).
    moments, spin, motor = (4.0, 7.0, 9.0), 0.5, 0.02
    sim = simulator(Inertia.from_values(moments), [ReactionWheel((0.0, 0.0, 1.0), spin, 1.0,
                                                                 1e4)])
    sim.set_wheel_torque_command((motor,))
    final = sim.advance(20 * 10**9)[-1]
    t, reduced = 20.0, moments[2] - spin
    assert final.body_rates[2] == pytest.approx(-motor * t / reduced, rel=1e-13)
    assert final.body_rates[:2] == (0.0, 0.0)
    assert final.wheel_speeds[0] == pytest.approx(moments[2] * motor * t / (spin * reduced),
                                                  rel=1e-13)
    assert final.euler.yaw == pytest.approx(-motor * t * t / (2.0 * reduced), rel=1e-12)
    # |I_z w| = |J W| = 0.4 N m s cancel to rounding (a few ulp of 0.4).
    assert final.wheel_torques == (motor,) and final.angular_momentum[2] == pytest.approx(
        0.0, abs=1e-13)


def test_friction_decays_a_free_wheel_as_the_closed_form_says():
    # Wheel along principal z, body at rest, wheel at W0, no motor torque. Momentum stays
    # J W0 along z, so the relative speed obeys J_r dW/dt = -c W - f (W > 0) with the reduced
    # inertia J_r = J (I_z - J) / I_z: W(t) = (W0 + f / c) exp(-c t / J_r) - f / c.
    moments, spin, viscous, coulomb, w0 = (4.0, 7.0, 9.0), 0.5, 0.01, 0.002, 50.0
    sim = simulator(Inertia.from_values(moments),
                    [ReactionWheel((0.0, 0.0, 1.0), spin, 1.0, 1e4, viscous, coulomb)],
                    speeds=(w0,))
    reduced = spin * (moments[2] - spin) / moments[2]
    for sample in sim.advance(60 * 10**9):
        t = sample.time_ns * 1e-9
        expected = (w0 + coulomb / viscous) * math.exp(-viscous * t / reduced) - \
            coulomb / viscous
        assert sample.wheel_speeds[0] == pytest.approx(expected, rel=1e-10)
        assert sample.wheel_torques[0] == pytest.approx(
            -viscous * sample.wheel_speeds[0] - coulomb, rel=1e-14)
    assert sample.wheel_speeds[0] < 0.5 * w0  # decayed a lot, still positive
    # The body took up what the wheel lost.
    assert moments[2] * sample.body_rates[2] + spin * sample.wheel_speeds[0] == pytest.approx(
        spin * w0, rel=1e-12)


def test_a_wheel_at_its_speed_limit_gets_no_torque_that_would_speed_it_further():
    top = 30.0
    sim = simulator(Inertia.from_values((4.0, 7.0, 9.0)),
                    [ReactionWheel((0.0, 0.0, 1.0), 0.05, 0.01, top)], publish_rate=10.0)
    sim.set_wheel_torque_command((0.5,))  # 50 x the motor's limit
    samples = sim.advance(400 * 10**9)
    speeds = np.array([s.wheel_speeds[0] for s in samples])
    # Saturated at 0.01 N m it reaches the limit in ~150 s (the body takes part of it), then
    # holds there: at most one step's increment of 0.01 / J * dt above it.
    assert speeds.max() <= top + 0.01 / 0.05 * 0.01 * 1.01
    # Spin-up takes I_z J top / (I_z - J) / 0.01 = 150 s.
    assert speeds[-1] >= top and speeds[1000] < top
    last = samples[-1]
    assert last.wheel_saturated == (True,) and last.wheel_speed_limited == (True,)
    assert last.wheel_torques == (0.0,)
    early = samples[10]
    assert early.wheel_saturated == (True,) and early.wheel_speed_limited == (False,)
    assert early.wheel_torques == (0.01,)
    # A command that slows it is applied at once.
    sim.set_wheel_torque_command((-0.004,))
    after = sim.advance(sim.time_ns + 10**9)[-1]
    assert after.wheel_torques == (-0.004,) and after.wheel_speeds[0] < top
    assert after.wheel_saturated == (False,) and after.wheel_speed_limited == (False,)


def test_applied_torques_by_hand():
    wheels = ReactionWheels([ReactionWheel((0.0, 0.0, 2.0), 0.1, 0.05, 100.0, 0.001, 0.002),
                             ReactionWheel((1.0, 0.0, 0.0), 0.1, 0.05, 100.0, 0.001, 0.002)])
    assert wheels.wheels[0].axis == (0.0, 0.0, 1.0)
    torques, limited, body = wheels.applied_torques((10.0, -100.0), (0.2, -0.01))
    # Wheel 0: 0.05 (clipped) - 0.001 * 10 - 0.002; wheel 1 at -limit, speeding it further:
    # no motor torque, friction only (+0.1 + 0.002).
    assert torques == (pytest.approx(0.038), pytest.approx(0.102)) and limited == (False, True)
    np.testing.assert_allclose(body, (-0.102, 0.0, -0.038))
    assert wheels.saturated((0.2, -0.01)) == (True, False)
    np.testing.assert_allclose(wheels.free_inertia, np.diag([0.1, 0.0, 0.1]))
    np.testing.assert_allclose(wheels.momentum((10.0, -100.0)), (-10.0, 0.0, 1.0))


@pytest.mark.parametrize('changes, fragment', [
    ({'axis': (0.0, 0.0, 0.0)}, 'axis'),
    ({'spin_inertia': 0.0}, 'spin_inertia'),
    ({'max_torque': -1.0}, 'max_torque'),
    ({'max_speed': math.inf}, 'max_speed'),
    ({'viscous_friction': -1e-3}, 'viscous_friction'),
    ({'coulomb_friction': math.nan}, 'coulomb_friction'),
])
def test_invalid_wheels_are_refused(changes, fragment):
    values = {'axis': (0.0, 0.0, 1.0), 'spin_inertia': 0.1, 'max_torque': 0.1, 'max_speed': 1.0}
    values.update(changes)
    with pytest.raises(ValueError, match=fragment):
        ReactionWheel(**values)


def test_commands_and_startup_checks_for_wheels():
    wheel = ReactionWheel((0.0, 0.0, 1.0), 1e-4, 0.01, 600.0, viscous_friction=1.0)
    config = SimulatorConfig(
        inertia=Inertia.from_values((4.0, 7.0, 9.0)), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=(0.0, 0.0, 0.0), integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=10.0, wheels=(wheel,), initial_wheel_speeds=(700.0,))
    error, _ = startup_check(config)
    assert 'wheel 0' in error and 'max_speed' in error
    slow = SimulatorConfig(**dict(vars(config), initial_wheel_speeds=(10.0,)))
    # viscous dt / J = 1 * 1e-3 / 1e-4 = 10, beyond rk4's 2.79 on the real axis.
    error, _ = startup_check(slow)
    assert 'viscous friction of wheel 0' in error and '2.79' in error
    sim = AttitudeSimulator(SimulatorConfig(**dict(vars(slow), wheels=(
        ReactionWheel((0.0, 0.0, 1.0), 1e-4, 0.01, 600.0),))))
    for bad in ((0.1, 0.2), (math.nan,)):
        with pytest.raises(ValueError, match='wheel torques'):
            sim.set_wheel_torque_command(bad)
    with pytest.raises(ValueError, match='initial_wheel_speeds'):
        AttitudeSimulator(SimulatorConfig(**dict(vars(slow), initial_wheel_speeds=(1.0, 2.0))))
    plain = AttitudeSimulator(SimulatorConfig(**dict(vars(slow), wheels=(),
                                                     initial_wheel_speeds=())))
    with pytest.raises(ValueError, match='no reaction wheels'):
        plain.set_wheel_torque_command((0.0,))
    sample = plain.advance(0)[0]
    assert sample.wheel_speeds == () and sample.position is None and len(plain.state) == 7
