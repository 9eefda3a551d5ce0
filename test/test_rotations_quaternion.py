# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Quaternion algebra against scipy and hand-worked values: product, rotation, sign, angle."""

import math

from attitude_sim.core import rotations as rot
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_rotations_support import quaternion_error, random_axes, random_quaternions

Q = random_quaternions(2000, seed=11)
P = random_quaternions(2000, seed=12)


def test_hamilton_product_by_hand():
    i, j, k, one = np.eye(4)
    # i j = k, j k = i, k i = j, i i = -1 (Hamilton), and 1 is the unit.
    np.testing.assert_array_equal(rot.quaternion_multiply(i, j), k)
    np.testing.assert_array_equal(rot.quaternion_multiply(j, k), i)
    np.testing.assert_array_equal(rot.quaternion_multiply(k, i), j)
    np.testing.assert_array_equal(rot.quaternion_multiply(i, i), -one)
    np.testing.assert_array_equal(rot.quaternion_multiply(j, i), -k)
    np.testing.assert_array_equal(rot.quaternion_multiply(one, Q[0]), Q[0])


def test_product_composes_like_scipy_and_matrices():
    # R(p (x) q) = R(p) R(q): p first, then q about the body axes p produced.
    product = rot.quaternion_multiply(P, Q)
    expected = (Rotation.from_quat(P) * Rotation.from_quat(Q)).as_quat()
    assert quaternion_error(product, expected) < 1e-15
    np.testing.assert_allclose(rot.quaternion_to_rotation_matrix(product),
                               rot.quaternion_to_rotation_matrix(P)
                               @ rot.quaternion_to_rotation_matrix(Q), rtol=0, atol=2e-15)


def test_single_and_batch_and_broadcast_agree():
    batch = rot.quaternion_multiply(P[:50], Q[:50])
    singles = np.array([rot.quaternion_multiply(p, q) for p, q in zip(P[:50], Q[:50])])
    np.testing.assert_allclose(singles, batch, rtol=0, atol=1e-16)
    broadcast = rot.quaternion_multiply(P[0], Q[:50])
    assert broadcast.shape == (50, 4)
    np.testing.assert_allclose(broadcast[7], rot.quaternion_multiply(P[0], Q[7]), atol=1e-16)
    assert rot.quaternion_multiply(list(P[0]), tuple(Q[0])).shape == (4,)


def test_conjugate_inverts_and_normalize_is_unit():
    np.testing.assert_allclose(rot.quaternion_multiply(Q, rot.quaternion_conjugate(Q)),
                               np.tile([0.0, 0.0, 0.0, 1.0], (len(Q), 1)), atol=2e-16)
    assert rot.quaternion_conjugate(Q[0]).tolist() == [-Q[0, 0], -Q[0, 1], -Q[0, 2], Q[0, 3]]
    scaled = Q * np.linspace(1e-3, 1e3, len(Q))[:, None]
    np.testing.assert_allclose(rot.quaternion_normalize(scaled), Q, rtol=0, atol=3e-16)
    np.testing.assert_allclose(rot.quaternion_normalize(scaled[3]), Q[3], rtol=0, atol=3e-16)
    # Norms whose square under- or overflows still normalise.
    np.testing.assert_allclose(rot.quaternion_normalize(Q[5] * 1e-200), Q[5], atol=3e-16)
    np.testing.assert_allclose(rot.quaternion_normalize(Q[:3] * 1e200), Q[:3], atol=3e-16)


@pytest.mark.parametrize('bad', [[0.0, 0.0, 0.0, 0.0], [math.nan, 0.0, 0.0, 1.0],
                                 [0.0, math.inf, 0.0, 1.0]])
def test_zero_or_non_finite_quaternions_are_refused(bad):
    for function in (rot.quaternion_normalize, rot.quaternion_to_dcm, rot.quaternion_to_euler,
                     rot.quaternion_to_axis_angle, rot.quaternion_to_rotation_vector,
                     lambda q: rot.quaternion_rotate_vector(q, [1.0, 0.0, 0.0])):
        with pytest.raises(ValueError, match='zero norm|non-finite'):
            function(np.array(bad))
    batch = np.array([Q[0], bad, Q[1]])
    with pytest.raises(ValueError, match='1 of 3 rows.*index 1'):
        rot.quaternion_normalize(batch)


def test_wrong_shapes_are_refused_with_the_expected_shape():
    with pytest.raises(ValueError, match=r'\(4,\) or \(N, 4\)'):
        rot.quaternion_normalize([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match='batch sizes differ'):
        rot.quaternion_multiply(P[:3], Q[:4])
    with pytest.raises(ValueError, match='real numbers'):
        rot.quaternion_normalize(['a', 'b', 'c', 'd'])


def test_rotate_vector_is_r_of_q_times_v():
    v = random_axes(len(Q), seed=13) * 7.0
    expected = Rotation.from_quat(Q).apply(v)
    np.testing.assert_allclose(rot.quaternion_rotate_vector(Q, v), expected, rtol=0, atol=1e-14)
    # Non-unit q: still the rotation (normalised internally); single q broadcast over v.
    np.testing.assert_allclose(rot.quaternion_rotate_vector(3.0 * Q[0], v[:5]),
                               Rotation.from_quat(Q[0]).apply(v[:5]), rtol=0, atol=1e-14)
    # 90 deg about z maps x to y: v_I = R(q) v_B.
    quarter = [0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)]
    np.testing.assert_allclose(rot.quaternion_rotate_vector(quarter, [1.0, 0.0, 0.0]),
                               [0.0, 1.0, 0.0], atol=3e-16)


def test_canonical_sign():
    canonical = rot.quaternion_canonical(-np.abs(Q) * [1, 1, 1, 1])
    assert np.all(canonical[:, 3] >= 0.0)
    np.testing.assert_array_equal(rot.quaternion_canonical(np.abs(Q)), np.abs(Q))
    # w == 0: the first non-zero of x, y, z decides; the norm is kept.
    assert rot.quaternion_canonical([0.0, -2.0, 1.0, 0.0]).tolist() == [0.0, 2.0, -1.0, 0.0]
    assert rot.quaternion_canonical([0.0, 0.0, -1.0, -0.0]).tolist() == [0.0, 0.0, 1.0, 0.0]
    assert rot.quaternion_canonical([-1.0, 0.0, 0.0, 0.0]).tolist() == [1.0, 0.0, 0.0, 0.0]
    assert rot.quaternion_canonical([-1.0, 2.0, 0.0, 0.0]).tolist() == [1.0, -2.0, 0.0, 0.0]
    batch = rot.quaternion_canonical([[0.0, -2.0, 1.0, 0.0], [0.1, 0.2, 0.3, -0.9]])
    np.testing.assert_array_equal(batch, [[0.0, 2.0, -1.0, 0.0], [-0.1, -0.2, -0.3, 0.9]])


def test_relative_rotation_takes_one_attitude_to_the_other():
    relative = rot.quaternion_relative(P, Q)
    # q_to = q_from (x) r
    assert quaternion_error(rot.quaternion_multiply(P, relative), Q) < 1e-15
    expected = (Rotation.from_quat(P).inv() * Rotation.from_quat(Q)).as_quat()
    assert quaternion_error(relative, expected) < 1e-15
    assert quaternion_error(rot.quaternion_relative(2.0 * P[0], 0.5 * Q[0]), expected[0]) < 1e-15


def test_angle_between_matches_scipy_and_is_exact_for_tiny_angles():
    angles = rot.quaternion_angle_between(P, Q)
    expected = (Rotation.from_quat(P).inv() * Rotation.from_quat(Q)).magnitude()
    np.testing.assert_allclose(angles, expected, rtol=0, atol=2e-15)
    assert np.all((angles >= 0.0) & (angles <= np.pi))
    for tiny in (1e-10, 1e-14, 1e-300):
        axis = random_axes(1, seed=14)[0]
        turned = rot.quaternion_multiply(Q[0], rot.axis_angle_to_quaternion(axis, tiny))
        assert rot.quaternion_angle_between(Q[0], turned) == pytest.approx(tiny, rel=1e-6)
    assert rot.quaternion_angle_between(Q[0], -Q[0]) < 1e-15
    assert rot.quaternion_angle_between(Q[0], 5.0 * Q[0]) < 1e-15
    assert isinstance(rot.quaternion_angle_between(Q[0], Q[1]), float)


def test_euler_parameters_are_the_normalised_quaternion():
    epsilon, eta = rot.quaternion_to_euler_parameters(2.0 * Q[0])
    np.testing.assert_allclose(epsilon, Q[0, :3], atol=1e-16)
    assert eta == pytest.approx(Q[0, 3], abs=1e-16) and isinstance(eta, float)
    # Euler's theorem: epsilon = a sin(phi/2), eta = cos(phi/2).
    axis = random_axes(1, seed=15)[0]
    epsilon, eta = rot.quaternion_to_euler_parameters(rot.axis_angle_to_quaternion(axis, 1.2))
    np.testing.assert_allclose(epsilon, axis * math.sin(0.6), atol=1e-16)
    assert eta == pytest.approx(math.cos(0.6), abs=1e-16)
    epsilons, etas = rot.quaternion_to_euler_parameters(Q)
    assert epsilons.shape == (len(Q), 3) and etas.shape == (len(Q),)
    np.testing.assert_allclose(rot.euler_parameters_to_quaternion(epsilons, etas), Q, atol=1e-16)
    np.testing.assert_allclose(rot.euler_parameters_to_quaternion([0.0, 0.0, 2.0], 2.0),
                               [0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)], atol=1e-16)
    with pytest.raises(ValueError, match='zero norm'):
        rot.euler_parameters_to_quaternion([0.0, 0.0, 0.0], 0.0)
