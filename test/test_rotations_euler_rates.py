# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Euler-angle rates <-> body rates: eq. (30)/(31), kinematics as oracle, the singularity."""

import math

from attitude_sim.core import rotations as rot
import numpy as np
import pytest
from test_rotations_support import SEQUENCES, TAIT_BRYAN

RNG = np.random.default_rng(41)


def _angles(sequence, count):
    middle = (RNG.uniform(-1.5, 1.5, count) if sequence in TAIT_BRYAN
              else RNG.uniform(0.07, 3.07, count))
    return np.column_stack([RNG.uniform(-np.pi, np.pi, count), middle,
                            RNG.uniform(-np.pi, np.pi, count)])


def test_eq_30_for_321():
    # omega_1 = phi' - s_theta psi', omega_2 = c_phi theta' + s_phi c_theta psi',
    # omega_3 = -s_phi theta' + c_phi c_theta psi'; angles and rates in digit order.
    for psi, theta, phi in _angles('321', 20):
        rates = RNG.normal(size=3)
        dpsi, dtheta, dphi = rates
        expected = [dphi - math.sin(theta) * dpsi,
                    math.cos(phi) * dtheta + math.sin(phi) * math.cos(theta) * dpsi,
                    -math.sin(phi) * dtheta + math.cos(phi) * math.cos(theta) * dpsi]
        np.testing.assert_allclose(rot.euler_rates_to_body_rates([psi, theta, phi], rates),
                                   expected, rtol=0, atol=1e-15)


def test_eq_31_for_321():
    # psi' = (s_phi w2 + c_phi w3) / c_theta, theta' = c_phi w2 - s_phi w3,
    # phi' = w1 + (s_phi w2 + c_phi w3) tan(theta).
    for psi, theta, phi in _angles('321', 20):
        w1, w2, w3 = omega = RNG.normal(size=3)
        common = math.sin(phi) * w2 + math.cos(phi) * w3
        expected = [common / math.cos(theta), math.cos(phi) * w2 - math.sin(phi) * w3,
                    w1 + common * math.tan(theta)]
        np.testing.assert_allclose(rot.body_rates_to_euler_rates([psi, theta, phi], omega),
                                   expected, rtol=1e-13, atol=1e-14)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_eq_30_times_eq_31_is_the_identity(sequence):
    angles = _angles(sequence, 2000)
    omega = RNG.normal(size=(2000, 3))
    rates = rot.body_rates_to_euler_rates(angles, omega, sequence)
    np.testing.assert_allclose(rot.euler_rates_to_body_rates(angles, rates, sequence), omega,
                               rtol=0, atol=1e-11)
    # As matrices: B(angles) applied to the unit rates, then inverted, column by column.
    for column in np.eye(3):
        body = rot.euler_rates_to_body_rates(angles[:50], column, sequence)
        np.testing.assert_allclose(rot.body_rates_to_euler_rates(angles[:50], body, sequence),
                                   np.broadcast_to(column, (50, 3)), rtol=0, atol=1e-12)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_body_rates_match_quaternion_kinematics(sequence):
    # Independent truth: omega (body axes) = 2 vec(conj(q) dq/dt) of q(t) = q(angles + t rates),
    # by a central difference of step h (error ~ h^2).
    angles = _angles(sequence, 200)
    rates = RNG.normal(size=(200, 3))
    h = 1e-5
    ahead = rot.euler_to_quaternion(angles + h * rates, sequence)
    behind = rot.euler_to_quaternion(angles - h * rates, sequence)
    now = rot.euler_to_quaternion(angles, sequence)
    derivative = (ahead - behind) / (2.0 * h)
    expected = 2.0 * rot.quaternion_multiply(rot.quaternion_conjugate(now), derivative)[:, :3]
    np.testing.assert_allclose(rot.euler_rates_to_body_rates(angles, rates, sequence),
                               expected, rtol=0, atol=1e-8)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_singularity_is_reported_not_divided_by(sequence):
    singular_middle = np.pi / 2 if sequence in TAIT_BRYAN else np.pi
    tolerance = rot.EULER_RATE_SINGULARITY_TOLERANCE
    omega = np.array([0.3, -0.2, 0.1])
    for offset, expected in ((0.0, True), (0.5 * tolerance, True), (2.0 * tolerance, False)):
        angles = [0.4, singular_middle - offset, -0.3]
        rates, singular = rot.body_rates_to_euler_rates(angles, omega, sequence,
                                                        return_singular=True)
        assert singular is expected and np.all(np.isfinite(rates))
        if expected:
            assert rates.tolist() == [0.0, 0.0, 0.0]
            with pytest.raises(rot.EulerRateSingularityError, match='gimbal lock'):
                rot.body_rates_to_euler_rates(angles, omega, sequence)
        else:
            np.testing.assert_allclose(rot.euler_rates_to_body_rates(angles, rates, sequence),
                                       omega, atol=1e-9)
    batch = np.array([[0.4, 0.3 + (sequence not in TAIT_BRYAN), -0.3],
                      [0.4, singular_middle, -0.3]])
    rates, singular = rot.body_rates_to_euler_rates(batch, omega, sequence, return_singular=True)
    assert singular.tolist() == [False, True]
    assert rates[1].tolist() == [0.0, 0.0, 0.0] and np.all(rates[0] != 0.0)
    with pytest.raises(rot.EulerRateSingularityError, match='1 of 2 rows.*index 1'):
        rot.body_rates_to_euler_rates(batch, omega, sequence)
    assert issubclass(rot.EulerRateSingularityError, ValueError)


def test_shapes_and_bad_input():
    assert rot.euler_rates_to_body_rates([0.1, 0.2, 0.3], np.ones((4, 3))).shape == (4, 3)
    assert rot.body_rates_to_euler_rates(np.zeros((4, 3)), [1.0, 2.0, 3.0]).shape == (4, 3)
    with pytest.raises(ValueError, match='batch sizes differ'):
        rot.euler_rates_to_body_rates(np.zeros((4, 3)), np.ones((5, 3)))
    with pytest.raises(ValueError, match='non-finite'):
        rot.body_rates_to_euler_rates([0.0, 0.0, 0.0], [math.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match='unknown Euler sequence'):
        rot.euler_rates_to_body_rates([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], '3-2-1')
