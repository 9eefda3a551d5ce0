# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Closed-form torque-free solutions against Euler's equations, a tight DOP853 and invariants."""

from attitude_sim.core.analytic import (asymmetric_solution, axisymmetric_solution,
                                        intermediate_axis_flip_period)
from attitude_sim.core.dynamics import AttitudeModel, Inertia, Inputs
from attitude_sim.core.rotations import quaternion_angle_between
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

Q0 = tuple(np.array([0.1, -0.3, 0.2, 0.9]) / np.linalg.norm([0.1, -0.3, 0.2, 0.9]))


def rotated(moments, seed):
    matrix = Rotation.random(random_state=seed).as_matrix()
    return Inertia.from_values((matrix @ np.diag(moments) @ matrix.T).ravel())


def dop853(inertia, q0, omega0, times):
    """Torque-free reference: scipy's adaptive DOP853 at near-machine tolerances."""
    model, inputs = AttitudeModel(inertia), Inputs()
    solution = solve_ivp(lambda t, y: model.derivative(t, tuple(y), inputs),
                         (0.0, times[-1]), np.r_[q0, omega0], method='DOP853', rtol=1e-13,
                         atol=1e-15, t_eval=times)
    assert solution.success
    return solution.y.T


CASES = [
    # (inertia, omega0, regime)
    (Inertia.from_values([4, 7, 9]), (0.3, 0.1, 0.2), 'minor'),
    (Inertia.from_values([4, 7, 9]), (0.1, 0.1, 0.3), 'major'),
    (Inertia.from_values([4, 7, 9]), (0.01, -0.3, -0.02), 'major'),  # near the separatrix
    (Inertia.from_values([9, 4, 7]), (-0.05, 0.3, 0.01), 'minor'),
    (rotated([4, 7, 9], 3), (0.3, 0.1, 0.2), None),
]


@pytest.mark.parametrize('inertia, omega0, regime', CASES)
def test_elliptic_solution_matches_tight_dop853_over_600_s(inertia, omega0, regime):
    times = np.linspace(0.0, 600.0, 601)
    solution = asymmetric_solution(omega0, inertia, Q0)
    if regime is not None:
        assert solution.regime == regime
    reference = dop853(inertia, Q0, omega0, times)
    assert np.max(np.abs(solution.body_rates(times) - reference[:, 4:])) < 1e-11
    assert np.max(quaternion_angle_between(solution.attitude(times), reference[:, :4])) < 1e-10


@pytest.mark.parametrize('inertia, omega0, regime', CASES)
def test_elliptic_rates_satisfy_eulers_equations(inertia, omega0, regime):
    # Fourth-order central differences of the closed form against the model's derivative.
    solution = asymmetric_solution(omega0, inertia, Q0)
    times = np.linspace(0.0, 100.0, 41)
    h = 1e-2
    rates = solution.body_rates
    numeric = (8 * (rates(times + h) - rates(times - h))
               - (rates(times + 2 * h) - rates(times - 2 * h))) / (12 * h)
    states = np.column_stack([np.tile(Q0, (times.size, 1)), rates(times)])
    model, inputs = AttitudeModel(inertia), Inputs()
    exact = np.array([model.derivative(0.0, tuple(state), inputs) for state in states])[:, 4:]
    np.testing.assert_allclose(numeric, exact, rtol=0, atol=1e-9)


@pytest.mark.parametrize('inertia, omega0, regime', CASES)
def test_elliptic_solution_keeps_invariants_and_initial_state(inertia, omega0, regime):
    solution = asymmetric_solution(omega0, inertia, Q0)
    times = np.linspace(-50.0, 650.0, 701)
    rates = solution.body_rates(times)
    attitude = solution.attitude(times)
    model = AttitudeModel(inertia)
    energy = model.kinetic_energy(np.column_stack([attitude, rates]))
    assert np.max(np.abs(energy / model.kinetic_energy(tuple(Q0) + tuple(omega0)) - 1)) < 1e-13
    momentum = model.angular_momentum_inertial(np.column_stack([attitude, rates]))
    initial = model.angular_momentum_inertial(tuple(Q0) + tuple(omega0))
    assert np.max(np.abs(momentum - initial)) < 1e-12
    np.testing.assert_allclose(solution.body_rates(0.0), omega0, rtol=0, atol=1e-15)
    assert quaternion_angle_between(solution.attitude(0.0), Q0) < 1e-15
    assert solution.body_rates(times).shape == (701, 3)
    # The rates repeat after one period.
    np.testing.assert_allclose(solution.body_rates(times + solution.period), rates, atol=1e-12)
    assert solution.flip_period == pytest.approx(solution.period / 2)


def test_pure_spins_are_steady():
    inertia = Inertia.from_values([4, 7, 9])
    for omega0 in ((0.0, 0.0, 0.5), (0.5, 0.0, 0.0), (0.0, 0.5, 0.0), (0.0, 0.0, 0.0)):
        solution = asymmetric_solution(omega0, inertia, Q0)
        times = np.linspace(0.0, 100.0, 11)
        np.testing.assert_allclose(solution.body_rates(times), np.tile(omega0, (11, 1)),
                                   atol=1e-15)
    # A spin about z: the attitude turns about the body z axis at the spin rate.
    solution = asymmetric_solution((0.0, 0.0, 0.5), inertia, (0, 0, 0, 1))
    np.testing.assert_allclose(solution.attitude(2.0), [0, 0, np.sin(0.5), np.cos(0.5)],
                               atol=1e-14)


@pytest.mark.parametrize('inertia', [
    Inertia.from_values([5, 5, 9]),  # oblate about z
    Inertia.from_values([5, 9, 9]),  # prolate about x
    rotated([5, 5, 9], 4),
    Inertia.from_values([6, 6, 6]),  # a sphere
])
def test_axisymmetric_closed_form_matches_tight_dop853(inertia):
    times = np.linspace(0.0, 600.0, 601)
    omega0 = np.array([0.2, -0.1, 0.3])
    q, omega = axisymmetric_solution(times, Q0, omega0, inertia)
    reference = dop853(inertia, Q0, omega0, times)
    assert np.max(np.abs(omega - reference[:, 4:])) < 1e-11
    assert np.max(quaternion_angle_between(q, reference[:, :4])) < 1e-10
    q1, omega1 = axisymmetric_solution(3.0, Q0, omega0, inertia)
    assert q1.shape == (4,) and omega1.shape == (3,)


def test_axisymmetric_body_rate_coning_by_hand():
    # I = diag(5, 5, 9), w0 = (0.2, 0, 0.3): the transverse rate turns at
    # lambda = (9 - 5) / 5 * 0.3 = 0.24 rad/s, w3 stays 0.3.
    _, omega = axisymmetric_solution(np.array([1.0, 10.0]), Q0, (0.2, 0.0, 0.3), [5, 5, 9])
    angles = 0.24 * np.array([1.0, 10.0])
    np.testing.assert_allclose(omega, np.column_stack(
        [0.2 * np.cos(angles), 0.2 * np.sin(angles), [0.3, 0.3]]), atol=1e-15)


def test_wrong_solution_for_the_body_is_refused():
    with pytest.raises(ValueError, match='two equal principal moments'):
        axisymmetric_solution(1.0, Q0, (0.1, 0.2, 0.3), [4, 7, 9])
    with pytest.raises(ValueError, match='three distinct principal moments'):
        asymmetric_solution((0.1, 0.2, 0.3), [5, 5, 9])
    with pytest.raises(ValueError, match='q0'):
        asymmetric_solution((0.1, 0.2, 0.3), [4, 7, 9]).attitude(1.0)


def test_flip_period_is_the_elliptic_integral():
    # Near the intermediate axis the flip interval is 2 K(m) / lambda; by hand for the
    # major-axis regime of diag(4, 7, 9) and w0 = (0.05, 1, 0.05).
    from scipy.special import ellipk
    i1, i2, i3 = 4.0, 7.0, 9.0
    w = np.array([0.05, 1.0, 0.05])
    two_t = i1 * w[0] ** 2 + i2 * w[1] ** 2 + i3 * w[2] ** 2
    h2 = (i1 * w[0]) ** 2 + (i2 * w[1]) ** 2 + (i3 * w[2]) ** 2
    assert h2 > two_t * i2  # major-axis side
    rate = np.sqrt((i3 - i2) * (h2 - two_t * i1) / (i1 * i2 * i3))
    m = (i2 - i1) * (two_t * i3 - h2) / ((i3 - i2) * (h2 - two_t * i1))
    assert intermediate_axis_flip_period(w, [4, 7, 9]) == pytest.approx(
        2 * ellipk(m) / rate, rel=1e-13)
