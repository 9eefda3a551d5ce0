# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The pure simulator state machine: time keeping, torque semantics, reset, determinism."""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.integrators import INTEGRATORS
from attitude_sim.core.rotations import euler_to_quaternion
from attitude_sim.core.simulator import (AttitudeSimulator, rate_limits, SimulatorConfig,
                                         startup_check)
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

MOMENTS = (4.0, 7.0, 9.0)


def make_simulator(**overrides):
    settings = {'inertia': Inertia.from_values(MOMENTS), 'initial_quaternion': (0, 0, 0, 1),
                'initial_body_rates': (0.0, 0.0, 0.0), 'integration_step_ns': 1_000_000,
                'integrator': 'rk4', 'publish_rate': 100.0}
    settings.update(overrides)
    return AttitudeSimulator(SimulatorConfig(**settings))


def test_first_advance_yields_the_initial_state_at_t0():
    simulator = make_simulator(initial_body_rates=(0.1, 0.2, 0.3))
    samples = simulator.advance(0)
    assert [s.time_ns for s in samples] == [0]
    assert samples[0].body_rates == (0.1, 0.2, 0.3)
    assert simulator.steps_taken == 0


def test_stamps_are_exact_multiples_of_the_period_for_an_hour():
    # 10 Hz samples, 0.1 s steps: one hour is 36 000 samples; a float running sum of 0.1 s
    # would be off by microseconds by then.
    simulator = make_simulator(integration_step_ns=100_000_000, publish_rate=10.0,
                               initial_body_rates=(0.01, 0.02, 0.0))
    stamps = [s.time_ns for s in simulator.advance(3600 * 10**9)]
    assert len(stamps) == 36001
    assert set(np.diff(stamps)) == {100_000_000}
    assert stamps[-1] == 3600 * 10**9


def test_publish_rate_that_does_not_divide_the_step_rate_lands_on_each_instant():
    # 3 Hz with 1 ms steps: instants floor(k 1e9 / 3) ns lie between grid points; the shortened
    # steps must still give the state at the stamp, i.e. the same trajectory as a 1 Hz run.
    rates = (0.3, -0.2, 0.5)
    odd = make_simulator(publish_rate=3.0, initial_body_rates=rates)
    even = make_simulator(publish_rate=1.0, initial_body_rates=rates)
    odd_samples = odd.advance(2 * 10**9)
    assert [s.time_ns for s in odd_samples] == [0, 333_333_333, 666_666_666, 1_000_000_000,
                                                1_333_333_333, 1_666_666_666, 2_000_000_000]
    even_final = even.advance(2 * 10**9)[-1]
    assert np.allclose(odd_samples[-1].quaternion, even_final.quaternion, atol=1e-12)
    assert np.allclose(odd_samples[-1].body_rates, even_final.body_rates, atol=1e-12)


def test_constant_body_torque_from_rest_gives_omega_equal_m_t_over_i():
    simulator = make_simulator()
    simulator.set_torque_command((0.0, 0.0, 0.45))
    final = simulator.advance(2 * 10**9)[-1]
    assert final.body_rates[2] == pytest.approx(0.45 * 2.0 / 9.0, rel=1e-14)
    assert final.body_rates[:2] == (0.0, 0.0)
    # Rotation about z by theta(t) = M t^2 / (2 I): yaw = 0.1 rad, named and first (digit order).
    assert final.euler.yaw == pytest.approx(0.45 * 4.0 / 18.0, rel=1e-12)
    assert final.euler[0] == final.euler.yaw and final.euler.pitch == final.euler.roll == 0.0


def test_torque_timeout_zeroes_an_old_command_from_the_next_step_on():
    simulator = make_simulator(torque_timeout_ns=500_000_000)
    simulator.set_torque_command((0.4, 0.0, 0.0))
    final = simulator.advance(10**9)[-1]
    # Steps starting at t <= 0.5 s see a command at most 0.5 s old: 501 steps of 1 ms.
    assert final.body_rates[0] == pytest.approx(0.4 * 0.501 / 4.0, rel=1e-13)


def test_max_torque_clips_each_component():
    simulator = make_simulator(max_torque=0.1)
    simulator.set_torque_command((1.0, -0.05, -3.0))
    assert simulator.applied_torque() == ((0.1, -0.05, -0.1), False)
    simulator.set_torque_limits(max_torque=0.0)
    assert simulator.applied_torque() == ((1.0, -0.05, -3.0), False)


def test_non_finite_torque_is_refused_and_the_last_good_command_stays():
    simulator = make_simulator()
    simulator.set_torque_command((0.1, 0.2, 0.3))
    for bad in ((math.nan, 0, 0), (0, math.inf, 0), (1, 2)):
        with pytest.raises(ValueError):
            simulator.set_torque_command(bad)
    assert simulator.applied_torque() == ((0.1, 0.2, 0.3), False)


def test_inertial_torque_is_held_constant_in_the_inertial_frame():
    # Independent truth: solve_ivp of the same equations with the torque rotated by R(q)^T
    # inside the right-hand side.
    inertia = np.diag(MOMENTS)
    torque_inertial = np.array([0.3, -0.2, 0.1])
    q0 = Rotation.from_euler('ZYX', [0.4, -0.3, 0.2]).as_quat()
    w0 = np.array([0.05, -0.1, 0.2])

    def rhs(_, y):
        q, w = y[:4], y[4:]
        torque = Rotation.from_quat(q).inv().apply(torque_inertial)
        dw = np.linalg.solve(inertia, torque - np.cross(w, inertia @ w))
        x, y_, z, s = q
        dq = 0.5 * np.array([s * w[0] + y_ * w[2] - z * w[1], s * w[1] + z * w[0] - x * w[2],
                             s * w[2] + x * w[1] - y_ * w[0], -x * w[0] - y_ * w[1] - z * w[2]])
        return np.concatenate([dq, dw])

    reference = solve_ivp(rhs, (0, 5), np.concatenate([q0, w0]), method='DOP853',
                          rtol=1e-12, atol=1e-13).y[:, -1]
    simulator = make_simulator(initial_quaternion=tuple(q0), initial_body_rates=tuple(w0))
    simulator.set_torque_command(tuple(torque_inertial), inertial=True)
    final = simulator.advance(5 * 10**9)[-1]
    assert np.allclose(final.body_rates, reference[4:], atol=1e-9)
    sign = np.sign(np.dot(final.quaternion, reference[:4]))
    assert np.allclose(final.quaternion, sign * reference[:4], atol=1e-9)
    # The same command taken as a body torque gives a visibly different motion.
    body = make_simulator(initial_quaternion=tuple(q0), initial_body_rates=tuple(w0))
    body.set_torque_command(tuple(torque_inertial))
    assert not np.allclose(body.advance(5 * 10**9)[-1].body_rates, reference[4:], atol=1e-3)


def test_reset_returns_to_t0_with_no_torque_and_republishes_the_initial_state():
    simulator = make_simulator(initial_body_rates=(0.1, 0.0, 0.0))
    simulator.set_torque_command((1.0, 1.0, 1.0))
    simulator.advance(10**9)
    simulator.reset()
    assert simulator.time_ns == 0 and simulator.steps_taken == 0
    assert simulator.applied_torque() == ((0.0, 0.0, 0.0), False)
    samples = simulator.advance(0)
    assert [s.time_ns for s in samples] == [0]
    assert samples[0].body_rates == (0.1, 0.0, 0.0)


def test_same_schedule_gives_bit_identical_states():
    def run():
        simulator = make_simulator(initial_body_rates=(0.2, -0.1, 0.3), publish_rate=50.0)
        states = []
        for k, torque in enumerate([(0.1, 0, 0), (0, -0.2, 0.05), (0, 0, 0)]):
            simulator.set_torque_command(torque, inertial=k == 1)
            states += [s.quaternion + s.body_rates for s in simulator.advance((k + 1) * 10**9)]
        return states
    assert run() == run()


def test_changing_publish_rate_never_schedules_into_the_past():
    simulator = make_simulator(publish_rate=10.0)
    simulator.advance(1_005_000_000)  # last sample at 1.0 s, state at 1.005 s
    simulator.set_publish_rate(1000.0)
    stamps = [s.time_ns for s in simulator.advance(1_010_000_000)]
    assert stamps == list(range(1_005_000_000, 1_010_000_001, 1_000_000))
    simulator.set_publish_rate(4.0)
    assert simulator.next_sample_ns == 1_250_000_000


def test_torque_free_invariants_hold_in_samples():
    simulator = make_simulator(initial_body_rates=(0.3, 0.01, 0.2), publish_rate=1.0)
    samples = simulator.advance(60 * 10**9)
    energy = np.array([s.kinetic_energy for s in samples])
    momentum = np.array([s.angular_momentum for s in samples])
    assert np.ptp(energy) / energy[0] < 1e-12
    assert np.max(np.abs(momentum - momentum[0])) / np.linalg.norm(momentum[0]) < 1e-11
    assert max(s.quaternion_norm_error for s in samples) < 1e-15


def test_euler_angles_are_named_in_digit_order():
    # Independent truth: the attitude built from known (yaw, pitch, roll) by the rotations API.
    angles = (0.7, -0.4, 1.1)
    q = tuple(float(v) for v in euler_to_quaternion(angles, '321'))
    euler = make_simulator(initial_quaternion=q).advance(0)[0].euler
    assert (euler.yaw, euler.pitch, euler.roll) == pytest.approx(angles, abs=1e-15)
    assert tuple(euler) == pytest.approx(angles, abs=1e-15)


def test_a_sample_at_pitch_90_degrees_is_flagged_with_the_whole_turn_in_yaw():
    # Hand-worked: yaw 0.3 then pitch +90 deg; at gimbal lock roll is 0 and yaw carries the
    # rotation about the (now common) axis. Away from it, no flag.
    q = tuple(float(v) for v in euler_to_quaternion((0.3, math.pi / 2, 0.0), '321'))
    locked = make_simulator(initial_quaternion=q).advance(0)[0]
    assert locked.gimbal_lock is True
    assert tuple(locked.euler) == pytest.approx((0.3, math.pi / 2, 0.0), abs=1e-12)
    free = make_simulator(initial_quaternion=(0.1, 0.2, 0.3, math.sqrt(0.86))).advance(0)[0]
    assert free.gimbal_lock is False


def test_a_zero_initial_quaternion_is_refused_at_construction():
    with pytest.raises(ValueError, match='initial_quaternion has zero norm'):
        make_simulator(initial_quaternion=(0.0, 0.0, 0.0, 0.0))


# -- halting instead of raising, the accuracy warning, the start-up check -----------------------

DEFAULT_PLANT = (0.185, 0.144, 0.061)


def rate_norm(simulator):
    return math.sqrt(sum(v * v for v in simulator.state[4:7]))


def test_inertial_torque_spin_up_halts_at_the_stability_limit_and_keeps_the_last_state():
    # 1 N m held in the world frame keeps adding inertial momentum: |w| grows until |w| dt
    # passes rk4's 2.83 (at 10 ms: 283 rad/s). Before that, the accuracy warning comes on.
    simulator = make_simulator(inertia=Inertia.from_values(DEFAULT_PLANT),
                               integration_step_ns=10_000_000, publish_rate=10.0)
    simulator.set_torque_command((1.0, 0.0, 0.0), inertial=True)
    warned_at = None
    while not simulator.halted and simulator.time_ns < 200 * 10**9:
        samples = simulator.advance(simulator.time_ns + 10**9)
        if warned_at is None and any(s.accuracy_exceeded for s in samples):
            warned_at = simulator.time_ns
    assert simulator.halted
    limit = rate_limits('rk4', 10_000_000)
    assert limit.stable == pytest.approx(INTEGRATORS['rk4'].stability_limit / 0.01)
    assert limit.accurate < rate_norm(simulator) <= limit.stable
    assert all(math.isfinite(v) for v in simulator.state)
    assert warned_at is not None and warned_at < simulator.time_ns
    reason = simulator.halt_reason
    assert 'stability limit' in reason and 'rk4' in reason and 'kept' in reason
    assert simulator.accuracy_warning is not None
    # Halted: nothing moves, no samples, no exception.
    halted_at, state = simulator.time_ns, simulator.state
    assert simulator.advance(halted_at + 10**9) == []
    assert simulator.advance_to_next_sample() is None
    assert (simulator.time_ns, simulator.state) == (halted_at, state)
    simulator.reset()
    assert not simulator.halted and simulator.halt_reason is None
    assert simulator.accuracy_warning is None
    assert [s.time_ns for s in simulator.advance(10**9)][-1] == 10**9


@pytest.mark.parametrize('torque, inertial', [((1e3, 0.0, 0.0), True), ((0.0, 0.0, 1e60), False)])
def test_huge_torques_halt_instead_of_raising(torque, inertial):
    simulator = make_simulator(inertia=Inertia.from_values(DEFAULT_PLANT))
    simulator.set_torque_command(torque, inertial=inertial)
    samples = simulator.advance(3 * 10**9)
    assert simulator.halted
    assert all(math.isfinite(v) for v in simulator.state)
    assert rate_norm(simulator) <= simulator.rate_limits.stable
    assert all(s.time_ns <= simulator.time_ns for s in samples)
    assert simulator.time_ns < 3 * 10**9


def test_a_step_that_gives_non_finite_values_is_refused():
    # 1e300 N m about z: one step takes w_z past the largest float.
    simulator = make_simulator()
    simulator.set_torque_command((0.0, 0.0, 1e300))
    simulator.advance(10**9)
    assert simulator.halted and simulator.time_ns == 0
    assert simulator.state == (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    assert 'non-finite' in simulator.halt_reason


def config_with(**overrides):
    settings = {'inertia': Inertia.from_values(MOMENTS), 'initial_quaternion': (0, 0, 0, 1),
                'initial_body_rates': (0.0, 0.0, 0.0), 'integration_step_ns': 1_000_000,
                'integrator': 'rk4', 'publish_rate': 100.0}
    settings.update(overrides)
    return SimulatorConfig(**settings)


def test_initial_rates_beyond_the_stability_limit_halt_at_start_and_are_refused():
    config = config_with(inertia=Inertia.from_values(DEFAULT_PLANT),
                         initial_body_rates=(3000.0, 2000.0, 1000.0))
    simulator = AttitudeSimulator(config)
    assert simulator.halted and simulator.advance(10**9) == []
    assert 'initial state' in simulator.halt_reason
    simulator.reset()
    assert simulator.halted
    error, warning = startup_check(config)
    assert warning is None
    assert '3741.66 rad/s' in error and 'rk4' in error and 'integration_step' in error
    # A step ten times shorter integrates the same rates stably, if not to the promise.
    error, warning = startup_check(config_with(initial_body_rates=(3000.0, 2000.0, 1000.0),
                                               integration_step_ns=100_000))
    assert error is None and '3741.66 rad/s' in warning


def test_startup_check_and_accuracy_warning_follow_the_documented_rates():
    limits = rate_limits('rk4', 1_000_000)
    assert 3.5 < limits.accurate < 4.5 and limits.stable == pytest.approx(2828.4, abs=1.0)
    fast = config_with(initial_body_rates=(5.0, 0.0, 0.0))
    error, warning = startup_check(fast)
    assert error is None and '5 rad/s' in warning
    simulator = AttitudeSimulator(fast)
    assert simulator.accuracy_warning is not None and simulator.advance(0)[0].accuracy_exceeded
    slow = config_with(initial_body_rates=(3.0, 0.0, 0.0))
    assert startup_check(slow) == (None, None)
    simulator = AttitudeSimulator(slow)
    assert simulator.accuracy_warning is None and not simulator.advance(0)[0].accuracy_exceeded
