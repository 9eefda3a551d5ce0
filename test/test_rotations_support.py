# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Independent truth for the rotations tests: the lecture's matrices written out, scipy names.

Nothing here calls :mod:`attitude_sim.core.rotations`: random rotations come from normalised
Gaussian 4-vectors (uniform on SO(3)), elementary matrices are typed from the lecture, and
scipy's ``Rotation`` is the oracle (its quaternions are ``(x, y, z, w)`` like ours, its
``as_matrix()`` is ``R = C^T``, and its *uppercase* sequences are intrinsic, so ``'ZYX'`` is our
``'321'``). The tests at the bottom check these helpers themselves.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

TAIT_BRYAN = ('123', '231', '312', '132', '213', '321')
PROPER = ('121', '131', '212', '232', '313', '323')
SEQUENCES = TAIT_BRYAN + PROPER

#: Round-trip sizes and the accuracy limits they are held to.
ROUND_TRIP_COUNT = 100_000
ANGLE_LIMIT = 1e-12
QUATERNION_LIMIT = 1e-13


def random_quaternions(count, seed):
    """Return ``count`` unit quaternions uniform on SO(3), ``(x, y, z, w)``, seeded."""
    q = np.random.default_rng(seed).normal(size=(count, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def random_axes(count, seed):
    """Return ``count`` unit vectors uniform on the sphere."""
    v = np.random.default_rng(seed).normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def quaternion_error(a, b):
    """Return the largest component error between quaternions, up to sign (q ~ -q)."""
    a, b = np.atleast_2d(a), np.atleast_2d(b)
    return float(np.max(np.minimum(np.abs(a - b).max(axis=1), np.abs(a + b).max(axis=1))))


def angle_error(a, b):
    """Return the largest difference of angles modulo 2 pi (so pi and -pi agree)."""
    difference = np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2.0 * np.pi) - np.pi
    return float(np.max(np.abs(difference)))


def scipy_sequence(sequence):
    """Return scipy's intrinsic (uppercase) name of an axis-digit sequence: '321' -> 'ZYX'."""
    return ''.join('XYZ'[int(d) - 1] for d in sequence)


def scipy_dcm(angles, sequence):
    """Return C = R^T of Euler angles (digit order) according to scipy."""
    matrix = Rotation.from_euler(scipy_sequence(sequence), angles).as_matrix()
    return np.swapaxes(matrix, -1, -2)


def lecture_q(axis, angle):
    """Return the lecture's elementary matrix Q_axis(angle), typed out (axis 1, 2 or 3)."""
    c, s = np.cos(angle), np.sin(angle)
    return {1: np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]),
            2: np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]),
            3: np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])}[axis]


def lecture_dcm(angles, sequence):
    """Return C = Q_c(t3) Q_b(t2) Q_a(t1) for sequence 'abc', one rotation."""
    a, b, c = (int(d) for d in sequence)
    t1, t2, t3 = angles
    return lecture_q(c, t3) @ lecture_q(b, t2) @ lecture_q(a, t1)


def canonical_range_angles(q, sequence):
    """Return scipy's angles of ``q`` in digit order (valid, in our ranges away from lock)."""
    return Rotation.from_quat(q).as_euler(scipy_sequence(sequence))


# --- the helpers themselves ----------------------------------------------------------------

def test_quaternion_error_is_blind_to_sign_only():
    q = random_quaternions(3, seed=1)
    assert quaternion_error(q, -q) == 0.0
    assert quaternion_error(q, q[::-1]) > 0.1


def test_angle_error_wraps_at_pi_only():
    assert angle_error(np.pi, -np.pi) < 1e-15
    assert angle_error(0.1, 0.1 + 2.0 * np.pi) < 1e-15
    assert angle_error(0.1, 0.2) == pytest.approx(0.1)


def test_random_quaternions_are_uniform_and_seeded():
    q = random_quaternions(20_000, seed=2)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, rtol=0, atol=1e-15)
    # Uniform on SO(3): E[w^2] = 1/4 for every component.
    np.testing.assert_allclose(np.mean(q ** 2, axis=0), 0.25, atol=0.01)
    assert np.array_equal(q, random_quaternions(20_000, seed=2))


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_lecture_dcm_agrees_with_scipy(sequence):
    # Two independent sources of the convention: if they disagree, neither can be the oracle.
    angles = np.array([0.3, -0.7, 1.1])
    np.testing.assert_allclose(lecture_dcm(angles, sequence), scipy_dcm(angles, sequence),
                               rtol=0, atol=1e-15)
