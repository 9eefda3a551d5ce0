# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Euler's eigen-axis theorem: three regimes, accuracy at both ends, composite rotations."""

import math

from attitude_sim.core import rotations as rot
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_rotations_support import (quaternion_error, QUATERNION_LIMIT, random_axes,
                                    random_quaternions, ROUND_TRIP_COUNT)

EYE = np.eye(3)


def _theorem(axis, phi):
    """C = cos(phi) I + (1 - cos(phi)) a a^T - sin(phi) [a x], typed from the lecture."""
    a = np.asarray(axis, dtype=float)
    cross = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return math.cos(phi) * EYE + (1.0 - math.cos(phi)) * np.outer(a, a) - math.sin(phi) * cross


def _canonical_axis(axis):
    """Flip ``axis`` so that its first component with |a_i| > 1e-12 is positive."""
    leading = next(v for v in axis if abs(v) > 1e-12)
    return np.asarray(axis) * math.copysign(1.0, leading)


def test_theorem_matrix_and_scipy():
    axes = random_axes(500, seed=51)
    phis = np.random.default_rng(52).uniform(-4.0, 4.0, 500)
    C = rot.axis_angle_to_dcm(axes, phis)
    for a, phi, matrix in zip(axes[:50], phis, C):
        np.testing.assert_allclose(matrix, _theorem(a, phi), rtol=0, atol=2e-15)
    expected = Rotation.from_rotvec(axes * phis[:, None]).as_matrix()
    np.testing.assert_allclose(C, np.swapaxes(expected, 1, 2), rtol=0, atol=2e-15)
    q = rot.axis_angle_to_quaternion(axes, phis)
    assert quaternion_error(q, Rotation.from_rotvec(axes * phis[:, None]).as_quat()) < 1e-15
    # Small angles: the symmetric part (1 - cos(phi)) a a^T keeps its relative accuracy
    # (computed as 2 sin^2(phi/2), not 1 - cos(phi), which cancels).
    phi = 1e-6
    small = rot.axis_angle_to_dcm(axes[0], phi)
    off_diagonal = ~np.eye(3, dtype=bool)
    np.testing.assert_allclose(0.5 * (small + small.T)[off_diagonal],
                               (2.0 * math.sin(phi / 2) ** 2
                                * np.outer(axes[0], axes[0]))[off_diagonal], rtol=1e-8, atol=0)
    # The axis need not be unit.
    np.testing.assert_allclose(rot.axis_angle_to_dcm(3.0 * axes[0], phis[0]), C[0], atol=1e-15)


def test_general_regime_against_scipy_and_round_trips_of_1e5():
    q = random_quaternions(ROUND_TRIP_COUNT, seed=53)
    axis, angle, regime = rot.quaternion_to_axis_angle(q)
    assert set(regime.tolist()) == {'general'}
    rotvec = Rotation.from_quat(q).as_rotvec()
    np.testing.assert_allclose(axis * angle[:, None], rotvec, rtol=0, atol=2e-15)
    np.testing.assert_allclose(np.linalg.norm(axis, axis=1), 1.0, atol=2e-16)
    assert np.all((angle >= 0.0) & (angle <= np.pi))
    assert quaternion_error(rot.axis_angle_to_quaternion(axis, angle), q) <= QUATERNION_LIMIT
    C = rot.quaternion_to_dcm(q)
    axis_c, angle_c, _ = rot.dcm_to_axis_angle(C)
    np.testing.assert_allclose(axis_c, axis, rtol=0, atol=1e-13)
    np.testing.assert_allclose(angle_c, angle, rtol=0, atol=1e-13)
    np.testing.assert_allclose(rot.axis_angle_to_dcm(axis_c, angle_c), C, rtol=0,
                               atol=QUATERNION_LIMIT)
    v = rot.quaternion_to_rotation_vector(q)
    np.testing.assert_allclose(v, rotvec, rtol=0, atol=2e-15)
    assert quaternion_error(rot.rotation_vector_to_quaternion(v), q) <= QUATERNION_LIMIT
    # q and -q, and any scale, are the same rotation.
    for other in (-q[:1000], 0.01 * q[:1000], -300.0 * q[:1000]):
        axis_o, angle_o, _ = rot.quaternion_to_axis_angle(other)
        np.testing.assert_allclose(axis_o, axis[:1000], rtol=0, atol=1e-15)
        np.testing.assert_allclose(angle_o, angle[:1000], rtol=0, atol=1e-15)
        np.testing.assert_allclose(rot.quaternion_to_rotation_vector(other), v[:1000], rtol=0,
                                   atol=2e-15)


def test_general_regime_is_the_lecture_formula():
    # a^x = (C^T - C) / (2 sin phi), phi from the trace: fine away from 0 and pi.
    for a, phi in zip(random_axes(20, seed=54), np.linspace(0.2, 2.9, 20)):
        C = _theorem(a, phi)
        skew = (C.T - C) / (2.0 * math.sin(phi))
        axis, angle, regime = rot.dcm_to_axis_angle(C)
        assert regime == 'general'
        np.testing.assert_allclose(axis, [skew[2, 1], skew[0, 2], skew[1, 0]], atol=1e-14)
        assert angle == pytest.approx(math.acos((np.trace(C) - 1.0) / 2.0), abs=1e-14)


def test_zero_regime():
    for q in ([0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, -3.0], [1e-14, 0.0, 0.0, 1.0]):
        axis, angle, regime = rot.quaternion_to_axis_angle(q)
        assert (axis.tolist(), angle, regime) == ([1.0, 0.0, 0.0], 0.0, 'zero')
    axis, angle, regime = rot.dcm_to_axis_angle(EYE)
    assert (axis.tolist(), angle, regime) == ([1.0, 0.0, 0.0], 0.0, 'zero')
    assert rot.quaternion_to_rotation_vector([0.0, 0.0, 0.0, -1.0]).tolist() == [0.0, 0.0, 0.0]
    assert rot.rotation_vector_to_quaternion([0.0, 0.0, 0.0]).tolist() == [0.0, 0.0, 0.0, 1.0]


@pytest.mark.parametrize('phi', [1e-10, 1e-9, 1e-7])
def test_no_loss_of_accuracy_near_zero(phi):
    axes = random_axes(300, seed=55)
    C = np.array([_theorem(a, phi) for a in axes])
    axis, angle, regime = rot.dcm_to_axis_angle(C)
    assert set(regime.tolist()) == {'general'}
    np.testing.assert_allclose(axis, axes, rtol=0, atol=1e-13)
    np.testing.assert_allclose(angle, phi, rtol=1e-13, atol=0)
    q = rot.axis_angle_to_quaternion(axes, phi)
    axis_q, angle_q, _ = rot.quaternion_to_axis_angle(q)
    np.testing.assert_allclose(axis_q, axes, rtol=0, atol=1e-15)
    np.testing.assert_allclose(angle_q, phi, rtol=1e-15, atol=0)
    np.testing.assert_allclose(rot.quaternion_to_rotation_vector(q), axes * phi, rtol=1e-15,
                               atol=0)


def test_pi_regime_principal_and_random_axes():
    axes = np.vstack([EYE, -EYE, random_axes(100, seed=56), [[0.0, -0.6, 0.8]]])
    for a in axes:
        C = 2.0 * np.outer(a, a) - EYE                      # phi = pi exactly
        axis, angle, regime = rot.dcm_to_axis_angle(C)
        assert regime == 'pi' and angle == math.pi
        np.testing.assert_allclose(axis, _canonical_axis(a), rtol=0, atol=3e-16)
        # The lecture's method: a_i = +-sqrt((1 + c_ii) / 2), the largest first, the other
        # signs from c_ij = 2 a_i a_j.
        i = int(np.argmax(np.diag(C)))
        lecture = np.empty(3)
        lecture[i] = math.sqrt((1.0 + C[i, i]) / 2.0)
        for j in {0, 1, 2} - {i}:
            lecture[j] = C[i, j] / (2.0 * lecture[i])
        np.testing.assert_allclose(axis, _canonical_axis(lecture), rtol=0, atol=3e-16)
        axis_q, angle_q, regime_q = rot.quaternion_to_axis_angle(np.append(-a, 0.0))
        assert regime_q == 'pi' and angle_q == math.pi
        np.testing.assert_allclose(axis_q, _canonical_axis(a), rtol=0, atol=3e-16)
    # Round-off on an exact zero component does not pick the sign.
    axis, _, _ = rot.quaternion_to_axis_angle([-1e-17, -0.6, 0.8, 1e-17])
    assert axis[1] == pytest.approx(0.6)


@pytest.mark.parametrize('delta', [1e-9, 1e-7])
def test_no_loss_of_accuracy_near_pi(delta):
    axes = random_axes(300, seed=57)
    phi = math.pi - delta
    C = rot.axis_angle_to_dcm(axes, phi)
    axis, angle, regime = rot.dcm_to_axis_angle(C)
    assert set(regime.tolist()) == {'general'}
    # Not canonicalised: in the general regime the sign follows the rotation (phi < pi).
    np.testing.assert_allclose(axis, axes, rtol=0, atol=1e-15)
    np.testing.assert_allclose(angle, phi, rtol=0, atol=1e-15)
    assert np.all(angle < math.pi)


def test_regime_boundaries_are_the_documented_tolerances():
    for phi, expected in ((0.5 * rot.PHI_ZERO_TOLERANCE, 'zero'),
                          (2.0 * rot.PHI_ZERO_TOLERANCE, 'general'),
                          (math.pi - 0.5 * rot.PHI_PI_TOLERANCE, 'pi'),
                          (math.pi - 2.0 * rot.PHI_PI_TOLERANCE, 'general')):
        q = rot.axis_angle_to_quaternion([0.0, 0.6, -0.8], phi)
        assert rot.quaternion_to_axis_angle(q)[2] == expected, phi
        assert rot.quaternion_to_axis_angle(q[None])[2].tolist() == [expected]


def test_single_and_batch_paths_agree():
    q = np.vstack([random_quaternions(100, seed=58), [[0.0, 0.0, 0.0, 1.0]],
                   [[0.0, -0.6, 0.8, 0.0]]])
    axes, angles, regimes = rot.quaternion_to_axis_angle(q)
    C = rot.quaternion_to_dcm(q)
    axes_c, angles_c, regimes_c = rot.dcm_to_axis_angle(C)
    vectors = rot.quaternion_to_rotation_vector(q)
    for k, row in enumerate(q):
        axis, angle, regime = rot.quaternion_to_axis_angle(row)
        np.testing.assert_allclose(axis, axes[k], atol=1e-15)
        assert (angle, regime) == (pytest.approx(angles[k], abs=1e-15), regimes[k])
        assert isinstance(angle, float) and isinstance(regime, str)
        axis, angle, regime = rot.dcm_to_axis_angle(C[k])
        np.testing.assert_allclose(axis, axes_c[k], atol=1e-15)
        assert (angle, regime) == (pytest.approx(angles_c[k], abs=1e-15), regimes_c[k])
        np.testing.assert_allclose(rot.quaternion_to_rotation_vector(row), vectors[k], atol=1e-15)
        np.testing.assert_allclose(rot.axis_angle_to_quaternion(axes[k], angles[k]),
                                   rot.axis_angle_to_quaternion(axes[k:k + 1], angles[k:k + 1])[0],
                                   atol=1e-15)


def test_composite_rotation_is_q1_times_q2():
    # Rotation 1, then rotation 2 about the body axes rotation 1 produced:
    # q3 = q1 (x) q2, C3 = C2 C1.
    axes1, axes2 = random_axes(2000, seed=59), random_axes(2000, seed=60)
    rng = np.random.default_rng(61)
    phi1, phi2 = rng.uniform(0.0, np.pi, 2000), rng.uniform(0.0, np.pi, 2000)
    axis3, phi3 = rot.composite_axis_angle(axes1, phi1, axes2, phi2)
    q1 = rot.axis_angle_to_quaternion(axes1, phi1)
    q2 = rot.axis_angle_to_quaternion(axes2, phi2)
    expected = rot.quaternion_multiply(q1, q2)
    assert quaternion_error(rot.axis_angle_to_quaternion(axis3, phi3), expected) < 1e-15
    np.testing.assert_allclose(rot.axis_angle_to_dcm(axis3, phi3),
                               rot.axis_angle_to_dcm(axes2, phi2)
                               @ rot.axis_angle_to_dcm(axes1, phi1), rtol=0, atol=3e-15)
    assert np.all((phi3 >= 0.0) & (phi3 <= np.pi))
    # The lecture's angle formula with gamma the angle between the axes.
    cos_gamma = np.sum(axes1 * axes2, axis=1)
    expected_cos = (np.cos(phi1 / 2) * np.cos(phi2 / 2)
                    - np.sin(phi1 / 2) * np.sin(phi2 / 2) * cos_gamma)
    np.testing.assert_allclose(np.cos(phi3 / 2), np.abs(expected_cos), atol=1e-15)
    # Order matters: about x then y differs from y then x.
    x_then_y = rot.composite_axis_angle([1, 0, 0], 0.5, [0, 1, 0], 0.5)
    y_then_x = rot.composite_axis_angle([0, 1, 0], 0.5, [1, 0, 0], 0.5)
    assert abs(x_then_y[0][2] + y_then_x[0][2]) < 1e-15 and abs(x_then_y[0][2]) > 0.05
    # Same axis: angles add; opposite: cancel to the zero regime's axis.
    axis, angle = rot.composite_axis_angle([0, 0, 2], 0.3, [0, 0, 1], 0.4)
    np.testing.assert_allclose(axis, [0, 0, 1], atol=1e-16)
    assert angle == pytest.approx(0.7, abs=1e-15)
    axis, angle = rot.composite_axis_angle([0, 0, 1], 0.3, [0, 0, -1], 0.3)
    assert axis.tolist() == [1.0, 0.0, 0.0] and angle == 0.0


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match='zero norm: not a rotation axis'):
        rot.axis_angle_to_quaternion([0.0, 0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match='non-finite'):
        rot.axis_angle_to_dcm([1.0, 0.0, 0.0], math.inf)
    with pytest.raises(ValueError, match='non-finite'):
        rot.rotation_vector_to_quaternion([math.nan, 0.0, 0.0])
    with pytest.raises(rot.NotARotationError, match='reflection'):
        rot.dcm_to_axis_angle(np.diag([-1.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match='batch sizes differ'):
        rot.composite_axis_angle(np.eye(3), [1.0, 2.0, 3.0], np.eye(3)[:2], 1.0)
