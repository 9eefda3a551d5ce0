# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Quaternion <-> DCM / rotation matrix, elementary matrices and validation."""

import math
import warnings

from attitude_sim.core import rotations as rot
from attitude_sim.core.rotations._dispatch import NUMPY
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_rotations_support import (lecture_q, quaternion_error, QUATERNION_LIMIT, random_axes,
                                    random_quaternions, ROUND_TRIP_COUNT)

Q = random_quaternions(ROUND_TRIP_COUNT, seed=21)
EYE = np.eye(3)


def test_x_axis_example_of_the_lecture():
    # A rotation by a about x (q = (sin(a/2), 0, 0, cos(a/2))) has C = [[1,0,0],[0,c,s],[0,-s,c]].
    a = 0.7
    c, s = math.cos(a), math.sin(a)
    expected = np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    q = np.array([math.sin(a / 2), 0.0, 0.0, math.cos(a / 2)])
    np.testing.assert_allclose(rot.quaternion_to_dcm(q), expected, rtol=0, atol=2e-16)
    np.testing.assert_allclose(rot.elementary_dcm(1, a), expected, rtol=0, atol=0)
    np.testing.assert_allclose(rot.axis_angle_to_dcm([1.0, 0.0, 0.0], a), expected, atol=2e-16)
    # C maps inertial components to body components: the inertial y axis seen from the body.
    np.testing.assert_allclose(expected @ [0.0, 1.0, 0.0], [0.0, c, -s])


def test_rotation_matrix_is_scipys_and_dcm_its_transpose():
    R = rot.quaternion_to_rotation_matrix(Q[:5000])
    np.testing.assert_allclose(R, Rotation.from_quat(Q[:5000]).as_matrix(), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(rot.quaternion_to_dcm(Q[:5000]), np.swapaxes(R, 1, 2))
    # One rotation (plain floats) and a batch (numpy columns) run the same kernel.
    for index in range(200):
        np.testing.assert_allclose(rot.quaternion_to_dcm(Q[index]), R[index].T, rtol=0,
                                   atol=1e-15)
    # Any non-zero norm is the same rotation.
    np.testing.assert_allclose(rot.quaternion_to_dcm(-4.0 * Q[7]), R[7].T, rtol=0, atol=1e-15)


def test_any_norm_of_q_gives_the_same_matrix_one_by_one_and_in_a_batch():
    # Scales outside the kernels' safe range (|q| beyond 1e+-75) are rescaled by a power of two
    # first; inside it, used as they are. Rows of both kinds in one batch.
    q = Q[:60]
    expected = rot.quaternion_to_dcm(q)
    scales = np.tile([1e-200, 1e-80, 1e-3, 7.0, 1e80, 1e200], 10)
    np.testing.assert_allclose(rot.quaternion_to_dcm(q * scales[:, None]), expected, rtol=0,
                               atol=1e-15)
    for row, scale, matrix in zip(q, scales, expected):
        np.testing.assert_allclose(rot.quaternion_to_dcm(row * scale), matrix, rtol=0,
                                   atol=1e-15)
        np.testing.assert_allclose(rot.quaternion_to_rotation_matrix(row * scale), matrix.T,
                                   rtol=0, atol=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter('error')  # refused, without numpy's overflow/divide warnings
        for bad in (0.0, math.nan, math.inf, 1e300):
            batch = q.copy()
            batch[17] = bad if bad != 1e300 else [1e300, 0.0, 0.0, math.inf]
            with pytest.raises(ValueError, match='index 17'):
                rot.quaternion_to_dcm(batch)
        assert rot.quaternion_to_dcm(np.zeros((0, 4))).shape == (0, 3, 3)


def test_one_matrix_is_an_ordinary_writable_array():
    # The one-rotation path builds its array over a bytearray: it must behave like any other.
    first, second = rot.quaternion_to_dcm(Q[3]), rot.quaternion_to_dcm(Q[3])
    for matrix in (first, rot.quaternion_to_rotation_matrix(Q[3])):
        assert matrix.shape == (3, 3) and matrix.dtype == np.float64
        assert matrix.flags.c_contiguous and matrix.flags.writeable and matrix.flags.aligned
    first[0, 0] = 2.0
    assert second[0, 0] != 2.0 and not np.shares_memory(first, second)


def test_quaternion_dcm_round_trip_of_1e5_rotations():
    C = rot.quaternion_to_dcm(Q)
    back = rot.dcm_to_quaternion(C)
    assert quaternion_error(back, Q) <= QUATERNION_LIMIT
    assert np.all(back[:, 3] >= 0.0)
    np.testing.assert_allclose(rot.quaternion_to_dcm(back), C, rtol=0, atol=QUATERNION_LIMIT)
    R = rot.quaternion_to_rotation_matrix(Q)
    assert quaternion_error(rot.rotation_matrix_to_quaternion(R), Q) <= QUATERNION_LIMIT
    # dcm_to_quaternion(C) and rotation_matrix_to_quaternion(C^T) are the same quaternion.
    np.testing.assert_array_equal(rot.rotation_matrix_to_quaternion(np.swapaxes(C, 1, 2)), back)


def test_dcm_to_quaternion_agrees_with_scipy_and_single_with_batch():
    C = rot.quaternion_to_dcm(Q[:2000])
    expected = Rotation.from_matrix(np.swapaxes(C, 1, 2)).as_quat()
    assert quaternion_error(rot.dcm_to_quaternion(C), expected) < 1e-15
    singles = np.array([rot.dcm_to_quaternion(c) for c in C[:300]])
    np.testing.assert_array_equal(singles, rot.dcm_to_quaternion(C[:300]))


def _half_turns():
    axes = np.vstack([EYE, -EYE, random_axes(200, seed=22),
                      [[0.0, 0.6, 0.8], [0.0, 0.6, -0.8], [1.0, 1.0, 0.0]]])
    return axes / np.linalg.norm(axes, axis=1, keepdims=True)


def test_half_turns_and_tiny_rotations_keep_full_accuracy():
    # Exactly pi about principal and random axes: only the largest-diagonal branch is exact.
    axes = _half_turns()
    C = np.array([2.0 * np.outer(a, a) - EYE for a in axes])   # phi = pi exactly
    q = rot.dcm_to_quaternion(C)
    expected = np.hstack([axes, np.zeros((len(axes), 1))])
    assert quaternion_error(q, expected) < 5e-16
    # Near the identity the vector part is as small as the rotation, and as accurate.
    for phi in (1e-10, 1e-15):
        small = rot.dcm_to_quaternion(rot.axis_angle_to_dcm(axes, phi))
        np.testing.assert_allclose(small[:, :3], axes * math.sin(phi / 2), rtol=1e-14, atol=0)
    identity = rot.dcm_to_quaternion(EYE)
    assert identity.tolist() == [0.0, 0.0, 0.0, 1.0]


def test_elementary_matrices_are_the_lecture_ones():
    angles = np.linspace(-4.0, 4.0, 9)
    for axis in (1, 2, 3):
        batch = rot.elementary_dcm(axis, angles)
        assert batch.shape == (9, 3, 3)
        for angle, matrix in zip(angles, batch):
            np.testing.assert_allclose(matrix, lecture_q(axis, angle), rtol=0, atol=4e-16)
            np.testing.assert_array_equal(rot.elementary_dcm(axis, angle), lecture_q(axis, angle))
        # Passive: Q_k(a) = R_k(a)^T, the transpose of scipy's active rotation about axis k.
        active = Rotation.from_rotvec(np.outer(angles, EYE[axis - 1])).as_matrix()
        np.testing.assert_allclose(batch, np.swapaxes(active, 1, 2), rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match='axis must be 1, 2 or 3'):
        rot.elementary_dcm(0, 0.1)
    with pytest.raises(ValueError, match='axis must be 1, 2 or 3'):
        rot.elementary_dcm(1.0, 0.1)


def test_batch_cos_sin_is_accurate_everywhere():
    # The batch backend takes cos and sin from one tan (numpy's sin/cos are 8x slower):
    # its accuracy is part of every batch result, so check it on its own.
    rng = np.random.default_rng(3)
    angles = np.concatenate([rng.uniform(-4.0, 4.0, 100_000), rng.uniform(-1e9, 1e9, 10_000),
                             np.pi + rng.normal(0.0, 1e-9, 1000), rng.normal(0.0, 1e-12, 1000),
                             [0.0, np.pi, -np.pi, 2.0 * np.pi, 0.5 * np.pi, 1e-300, 1e300]])
    cosine, sine = NUMPY.cos_sin(angles)
    np.testing.assert_allclose(cosine, np.cos(angles), rtol=0, atol=4e-16)
    # Relative 4e-16 with numpy 2.4's tan, 5.3e-16 with numpy 1.26's (Ubuntu 24.04's, which a
    # /opt/ros/jazzy install uses): bound both.
    np.testing.assert_allclose(sine, np.sin(angles), rtol=6e-16, atol=1e-300)


def test_validate_dcm_accepts_rotations_unchanged():
    C = rot.quaternion_to_dcm(Q[:100])
    np.testing.assert_array_equal(rot.validate_dcm(C), C)
    assert rot.validate_dcm(EYE.tolist()).shape == (3, 3)


@pytest.mark.parametrize('matrix, message', [
    (np.diag([1.0, 1.0, -1.0]), r'det = -1 < 0: a reflection'),
    (-EYE, r'det = -1 < 0: a reflection'),
    (EYE * 1.001, r'not orthonormal: max\|C C\^T - I\| = 0.002 > tolerance 1e-09'),
    (np.zeros((3, 3)), r'not orthonormal.*det = 0: degenerate'),
    (np.full((3, 3), math.nan), 'non-finite'),
    (np.array([[1.0, 0.0, 0.0], [0.0, math.inf, 0.0], [0.0, 0.0, 1.0]]), 'non-finite'),
])
def test_non_rotations_are_refused_naming_the_defect(matrix, message):
    with pytest.raises(rot.NotARotationError, match=message):
        rot.validate_dcm(matrix)
    for function in (rot.dcm_to_quaternion, rot.rotation_matrix_to_quaternion,
                     rot.dcm_to_euler, rot.dcm_to_axis_angle):
        with pytest.raises(ValueError, match=message):
            function(matrix)
    batch = np.array([EYE, EYE, matrix])
    with pytest.raises(rot.NotARotationError, match='1 of 3 matrices.*index 2'):
        rot.dcm_to_quaternion(batch)


def test_tolerance_is_honoured():
    nearly = EYE + 1e-10 * np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    rot.validate_dcm(nearly)                                   # 1e-10 <= 1e-9
    with pytest.raises(rot.NotARotationError):
        rot.validate_dcm(nearly, tolerance=1e-11)
    assert issubclass(rot.NotARotationError, ValueError)


def test_projection_returns_the_nearest_rotation():
    rng = np.random.default_rng(23)
    C = rot.quaternion_to_dcm(Q[:200])
    noisy = C + 1e-4 * rng.normal(size=C.shape)
    with pytest.raises(rot.NotARotationError, match='not orthonormal'):
        rot.validate_dcm(noisy)
    projected = rot.validate_dcm(noisy, project=True)
    # Orthonormal with det +1, and the polar factor: projected^T noisy is symmetric (that is
    # what makes it the Frobenius-nearest rotation).
    np.testing.assert_allclose(projected @ np.swapaxes(projected, 1, 2),
                               np.broadcast_to(EYE, C.shape), atol=3e-15)
    np.testing.assert_allclose(np.linalg.det(projected), 1.0, atol=1e-14)
    gram = np.swapaxes(projected, 1, 2) @ noisy
    np.testing.assert_allclose(gram, np.swapaxes(gram, 1, 2), atol=1e-15)
    assert np.max(np.abs(projected - C)) < 1e-3
    single = rot.validate_dcm(noisy[0], project=True)
    np.testing.assert_allclose(single, projected[0], atol=1e-15)
    with pytest.raises(rot.NotARotationError, match='reflection'):
        rot.validate_dcm(-noisy[0], project=True)


def test_shapes_are_checked():
    with pytest.raises(ValueError, match=r'\(3, 3\) or \(N, 3, 3\)'):
        rot.dcm_to_quaternion(np.eye(4))
    assert rot.dcm_to_quaternion(np.zeros((0, 3, 3)) + EYE).shape == (0, 4)
