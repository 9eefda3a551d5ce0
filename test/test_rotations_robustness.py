# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Finite input at the edges of the float range, noisy matrices at singularities, half turns.

Truth is independent of the code under test: scipy's ``Rotation`` on the same rotation given
at an ordinary scale, the lecture's formulas typed out, and the contract's rules (canonical
axis sign at pi, angles reduced by whole multiples of 4 pi) written here.
"""

import math
import warnings

from attitude_sim.core import rotations as rot
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_rotations_support import (angle_error, lecture_dcm, PROPER, quaternion_error,
                                    random_axes, random_quaternions, scipy_dcm, scipy_sequence,
                                    SEQUENCES, TAIT_BRYAN)

EYE = np.eye(3)
HUGE = 1e308
TINY = 5e-324  # the smallest subnormal


@pytest.fixture(autouse=True)
def numpy_warnings_are_errors():
    """Make numpy's overflow or invalid-operation warnings fail the test, not pass quietly."""
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        yield


def _canonical_axis(axis):
    """Apply the contract's rule at phi = pi: the first component with |a_i| > 1e-12 > 0."""
    axis = np.asarray(axis, dtype=float)
    leading = next(v for v in axis if abs(v) > 1e-12)
    return axis * math.copysign(1.0, leading)


def _symmetric_noise(size, seed):
    """Return ``size`` random symmetric 3x3 matrices with largest entry 1."""
    noise = np.random.default_rng(seed).normal(size=(size, 3, 3))
    noise = noise + np.swapaxes(noise, 1, 2)
    return noise / np.max(np.abs(noise), axis=(1, 2), keepdims=True)


def _deviation(C):
    """max|C C^T - I| by numpy, per matrix."""
    return np.max(np.abs(C @ np.swapaxes(C, -1, -2) - EYE), axis=(-2, -1))


def _noisy(C, deviation, seed):
    """``C (I + S)``, S symmetric, scaled so that max|C C^T - I| is ``deviation``."""
    noise = _symmetric_noise(len(C), seed)
    probe = 1e-6 * deviation / _deviation(C @ (EYE + 1e-6 * noise))  # linear at this size
    return C @ (EYE + noise * probe[:, None, None])


# --- norms that over- or underflow when squared ---------------------------------------------

@pytest.mark.parametrize('scale', [HUGE, 1e200, 1e-200, 1e-310, TINY])
def test_quaternions_of_any_finite_norm_are_the_same_rotation(scale):
    # 1e308 * (1, 1, 1, 1) has norm 2e308, beyond the largest float; 1e-310 * q is subnormal.
    # Every function that normalises sees the rotation q / |q|, here computed from q scaled
    # exactly by a power of two into the ordinary range.
    for largest_one in (np.ones(4), np.array([0.0, 0.0, 0.75, 1.0]), np.array([1.0, 0, 0, 0])):
        q = largest_one * scale if scale != TINY else np.where(largest_one != 0.0, TINY, 0.0)
        ordinary = np.ldexp(q, -math.frexp(float(np.max(np.abs(q))))[1])
        expected = ordinary / np.linalg.norm(ordinary)
        oracle = Rotation.from_quat(expected)
        np.testing.assert_allclose(rot.quaternion_normalize(q), expected, rtol=0, atol=2e-16)
        np.testing.assert_allclose(rot.quaternion_to_dcm(q), oracle.as_matrix().T, atol=1e-15)
        np.testing.assert_allclose(rot.quaternion_rotate_vector(q, [1.0, 2.0, 3.0]),
                                   oracle.apply([1.0, 2.0, 3.0]), atol=1e-14)
        for sequence in SEQUENCES:
            angles = rot.quaternion_to_euler(q, sequence)
            np.testing.assert_allclose(rot.euler_to_dcm(angles, sequence),
                                       oracle.as_matrix().T, atol=1e-15)
        axis, angle, _ = rot.quaternion_to_axis_angle(q)
        np.testing.assert_allclose(axis * angle, rot.quaternion_to_axis_angle(expected)[0]
                                   * rot.quaternion_to_axis_angle(expected)[1], atol=1e-15)
        assert angle == pytest.approx(oracle.magnitude(), abs=1e-15)
        np.testing.assert_allclose(rot.quaternion_to_rotation_vector(q),
                                   rot.quaternion_to_rotation_vector(expected), atol=1e-15)
        assert rot.quaternion_angle_between(q, expected) < 1e-15
        epsilon, eta = rot.quaternion_to_euler_parameters(q)
        np.testing.assert_allclose(np.append(epsilon, eta), expected, atol=2e-16)
        # In a batch, beside rows of ordinary norm.
        batch = np.array([expected, q, expected])
        np.testing.assert_allclose(rot.quaternion_normalize(batch), [expected] * 3, atol=2e-16)
        np.testing.assert_allclose(rot.quaternion_to_dcm(batch)[1], oracle.as_matrix().T,
                                   atol=1e-15)


def test_axes_of_any_finite_norm_give_the_rotation_about_their_direction():
    for axis, unit in (([1.5e308, 1.5e308, 0.0], [1.0, 1.0, 0.0]),
                       ([TINY, 0.0, -TINY], [1.0, 0.0, -1.0])):
        unit = np.array(unit) / np.linalg.norm(unit)
        oracle = Rotation.from_rotvec(unit * 1.0)
        q = rot.axis_angle_to_quaternion(axis, 1.0)
        assert quaternion_error(q, oracle.as_quat()) < 2e-16
        np.testing.assert_allclose(rot.axis_angle_to_dcm(axis, 1.0), oracle.as_matrix().T,
                                   atol=1e-15)
        axis3, angle3 = rot.composite_axis_angle(axis, 0.5, axis, 0.5)
        np.testing.assert_allclose(axis3 * angle3, unit, atol=1e-15)
        batch = rot.axis_angle_to_quaternion(np.array([axis, unit]), [1.0, 1.0])
        assert quaternion_error(batch, [oracle.as_quat()] * 2) < 2e-16


def test_vectors_and_products_near_the_float_range():
    # R(q) v keeps |v|: 45 deg about z turns (1e308, 1e308, 0) into (0, 1.41e308, 0).
    quarter = [0.0, 0.0, math.sin(math.pi / 8), math.cos(math.pi / 8)]
    rotated = rot.quaternion_rotate_vector(quarter, [HUGE, HUGE, 0.0])
    np.testing.assert_allclose(rotated, [0.0, math.sqrt(2.0) * HUGE, 0.0], rtol=1e-15,
                               atol=1e293)
    np.testing.assert_allclose(rot.quaternion_rotate_vector(quarter, [TINY * 2 ** 60, 0, 0]),
                               Rotation.from_quat(quarter).apply([TINY * 2 ** 60, 0, 0]),
                               rtol=1e-15, atol=0)
    # Both directions of the rotation by 90 deg about z: exact to round-off.
    batch = rot.quaternion_rotate_vector(np.array([quarter, quarter]), [[HUGE, 0, 0], [1, 0, 0]])
    np.testing.assert_allclose(batch, [[HUGE / math.sqrt(2), HUGE / math.sqrt(2), 0],
                                       [1 / math.sqrt(2), 1 / math.sqrt(2), 0]], rtol=1e-15)
    # A product that fits is exact; one that does not is refused, not inf.
    assert rot.quaternion_multiply([HUGE, 0, 0, 0], [0, 0, 0, 1.0]).tolist() == [HUGE, 0, 0, 0]
    assert rot.quaternion_multiply([1e-200, 0, 0, 0], [1e-200, 0, 0, 0]).tolist() == [
        0.0, 0.0, 0.0, -0.0]  # -(1e-400) underflows to -0.0, as in any float arithmetic
    for p in ([1e200] * 4, np.array([[1.0, 0, 0, 0], [1e200] * 4])):
        with pytest.raises(rot.OutOfRangeError, match='beyond the float range'):
            rot.quaternion_multiply(p, [1e200] * 4)
    with pytest.raises(rot.OutOfRangeError):  # its y would be 2.1e308
        rot.quaternion_rotate_vector(quarter, [1.5e308, 1.5e308, 0.0])
    assert issubclass(rot.OutOfRangeError, ValueError)


# --- angles of any size -----------------------------------------------------------------------

@pytest.mark.parametrize('sequence', SEQUENCES)
def test_euler_angles_of_any_size_are_the_rotation_they_name(sequence):
    # scipy and the lecture's matrices take the cos and sin of each angle itself (reduced
    # exactly by the math library): the truth for angles of any size. The sum of two angles
    # near 1e300 would overflow or keep nothing of the rotation.
    for big in ([HUGE, 0.0, HUGE], [1e300, -1e300, 3.0], [-HUGE, HUGE, -HUGE],
                [1e16 + 2.0, 0.5, -7e22], [HUGE, TINY, -1e-300]):
        expected = Rotation.from_euler(scipy_sequence(sequence), big).as_quat()
        q = rot.euler_to_quaternion(big, sequence)
        assert abs(np.linalg.norm(q) - 1.0) < 1e-15
        assert quaternion_error(q, expected) < 1e-15, big
        np.testing.assert_allclose(rot.euler_to_dcm(big, sequence), lecture_dcm(big, sequence),
                                   rtol=0, atol=2e-15)
        np.testing.assert_allclose(rot.euler_to_quaternion(np.array([big, big]), sequence),
                                   [q, q], rtol=0, atol=1e-15)
    # The sign of q follows the product of the half-angle quaternions, also beyond 2 pi.
    q = rot.euler_to_quaternion([3.5, 0.0, 0.0], sequence)
    assert q[3] == pytest.approx(math.cos(1.75), abs=1e-16)


def test_huge_angles_elsewhere_are_the_rotation_they_name():
    for angle in (HUGE, -HUGE, 1e300, 1e-300):
        c, s = math.cos(angle), math.sin(angle)
        about_z = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # the lecture's Q_3
        half = [0.0, 0.0, math.sin(0.5 * angle), math.cos(0.5 * angle)]
        assert quaternion_error(rot.axis_angle_to_quaternion([0, 0, 1.0], angle), half) < 2e-16
        np.testing.assert_allclose(rot.axis_angle_to_dcm([0, 0, 1.0], angle), about_z,
                                   rtol=0, atol=1e-15)
        np.testing.assert_allclose(rot.elementary_dcm(3, angle), about_z, rtol=0, atol=1e-15)
        np.testing.assert_allclose(rot.euler_to_dcm([angle, 0.0, 0.0], '321'), about_z,
                                   rtol=0, atol=1e-15)
        body = rot.euler_rates_to_body_rates([angle, 0.3, angle], [0.1, 0.2, 0.3])
        assert np.all(np.isfinite(body))


# --- Euler-angle rates that do not fit ---------------------------------------------------------

def test_euler_rates_near_the_singularity_refuse_what_overflows():
    # 2e-6 from the rate singularity (not flagged): eq. (31) for 3-2-1 written out, on the
    # rates scaled down by 2^1000 and the result scaled back up, is the truth where it fits.
    angles = [0.4, math.pi / 2 - 2e-6, -0.3]
    psi, theta, phi = angles

    def eq_31(w1, w2, w3):
        common = math.sin(phi) * w2 + math.cos(phi) * w3
        return [common / math.cos(theta), math.cos(phi) * w2 - math.sin(phi) * w3,
                w1 + common * math.tan(theta)]

    omega = [1e300, -2e300, 3e300]
    scale = 2.0 ** 1000
    expected = [v * scale for v in eq_31(*(w / scale for w in omega))]
    rates, singular = rot.body_rates_to_euler_rates(angles, omega, return_singular=True)
    assert not singular
    np.testing.assert_allclose(rates, expected, rtol=1e-9)
    # 1e305 rad/s there gives rates above 1e308: refused, with or without return_singular.
    for kwargs in ({}, {'return_singular': True}):
        with pytest.raises(rot.OutOfRangeError, match='rates computed from omega'):
            rot.body_rates_to_euler_rates(angles, [1e305, 1e305, 1e305], **kwargs)
        with pytest.raises(rot.OutOfRangeError, match='1 of 2 rows.*index 1'):
            rot.body_rates_to_euler_rates(np.array([[0.4, 0.1, -0.3], angles]),
                                          np.array([[1.0, 2.0, 3.0], [1e305] * 3]), **kwargs)
    # Flagged rows stay 0.0 at any rate; HUGE rates elsewhere (cos theta = 1) fit.
    rates, singular = rot.body_rates_to_euler_rates([0.4, math.pi / 2, -0.3], [HUGE] * 3,
                                                    return_singular=True)
    assert singular and rates.tolist() == [0.0, 0.0, 0.0]
    rates = rot.body_rates_to_euler_rates([0.0, 0.0, 0.0], [HUGE, 0.0, 0.0])
    assert rates.tolist() == [0.0, 0.0, HUGE]


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_euler_rates_of_huge_finite_rates_are_finite_or_refused(sequence):
    middle = 0.7 if sequence in TAIT_BRYAN else 1.2
    angles = np.array([[0.3, middle, -1.1]] * 3)
    omega = np.array([[1e307, -1e307, 1e307], [HUGE, HUGE, -HUGE], [1e-320, 0.0, TINY]])
    for function in (rot.body_rates_to_euler_rates, rot.euler_rates_to_body_rates):
        for row, rates in zip(angles, omega):
            try:
                result = function(row, rates, sequence)
            except rot.OutOfRangeError:
                continue
            assert np.all(np.isfinite(result))
            # Linear in the rates: the same as the rates at an ordinary scale, scaled back.
            exponent = math.frexp(float(np.max(np.abs(rates))))[1]
            small = function(row, np.ldexp(rates, -exponent), sequence)
            np.testing.assert_allclose(result, np.ldexp(small, exponent), rtol=1e-15,
                                       atol=1e-320)


# --- the rotation vector at a half turn --------------------------------------------------------

def test_rotation_vector_of_a_half_turn_follows_the_axis_angle_sign_rule():
    # 180 deg about (-1, 0, 0) is 180 deg about (1, 0, 0): the vector is (pi, 0, 0).
    for q in ([-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, -0.0], [-1.0, 0.0, 0.0, 6e-17],
              [1.0, 0.0, 0.0, -6e-17], [0.0, 0.0, 0.0, 1.0]):
        expected = [0.0, 0.0, 0.0] if q[3] == 1.0 else [math.pi, 0.0, 0.0]
        assert rot.quaternion_to_rotation_vector(q).tolist() == expected, q
    axes = np.vstack([-EYE, EYE, random_axes(100, seed=82), [[0.0, -0.6, 0.8]]])
    for a in axes:
        canonical = _canonical_axis(a) * math.pi
        # Half turns as they arrive from other conversions: w ~ 6e-17 of either sign.
        sources = (rot.axis_angle_to_quaternion(a, math.pi), np.append(-a, 0.0),
                   rot.dcm_to_quaternion(2.0 * np.outer(a, a) - EYE),
                   rot.euler_to_quaternion(rot.dcm_to_euler(2.0 * np.outer(a, a) - EYE)))
        for q in sources:
            vector = rot.quaternion_to_rotation_vector(q)
            np.testing.assert_allclose(vector, canonical, rtol=0, atol=1e-15)
            axis, angle, regime = rot.quaternion_to_axis_angle(q)
            assert regime == 'pi' and angle == math.pi
            np.testing.assert_array_equal(vector, axis * angle + 0.0)
        batch = rot.quaternion_to_rotation_vector(np.array(sources))
        np.testing.assert_allclose(batch, [canonical] * len(sources), rtol=0, atol=1e-15)
    # Just outside the pi regime the vector follows the rotation, as scipy's does.
    q = rot.axis_angle_to_quaternion([-1.0, 0.0, 0.0], math.pi - 1e-9)
    np.testing.assert_allclose(rot.quaternion_to_rotation_vector(q),
                               Rotation.from_quat(q).as_rotvec(), rtol=0, atol=1e-15)


# --- a matrix is read as the rotation nearest to it --------------------------------------------

def _lock_entry(sequence):
    """Index of the entry of C that is +-sin(t2) (Tait-Bryan) or cos(t2) (proper)."""
    first, third = int(sequence[0]) - 1, int(sequence[2]) - 1
    return (third, first) if sequence in TAIT_BRYAN else (first, first)


def test_the_user_report_pitch_90_with_noise_on_c13():
    C = rot.euler_to_dcm([0.0, math.pi / 2, 0.0])
    C[0, 2] += 4e-10  # C13 = -sin(pitch) = -1 + 4e-10: max|C C^T - I| = 8e-10, accepted
    angles, singular = rot.dcm_to_euler(C, return_singular=True)
    assert singular
    np.testing.assert_allclose(angles, [0.0, math.pi / 2, 0.0], atol=1e-15)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_noise_a_matrix_is_accepted_with_does_not_hide_gimbal_lock(sequence):
    outer = np.random.default_rng(83 + SEQUENCES.index(sequence)).uniform(-3, 3, size=(20, 2))
    singular_values = (-math.pi / 2, math.pi / 2) if sequence in TAIT_BRYAN else (0.0, math.pi)
    tolerance = rot.ORTHONORMALITY_TOLERANCE
    for middle in singular_values:
        for offset, locked in ((0.0, True), (0.5 * rot.GIMBAL_LOCK_TOLERANCE, True),
                               (10.0 * rot.GIMBAL_LOCK_TOLERANCE, False)):
            inside = middle + (offset if middle <= 0.0 else -offset)
            angles = np.column_stack([outer[:, 0], np.full(len(outer), inside), outer[:, 1]])
            exact = scipy_dcm(angles, sequence)
            # Noise of the two kinds the check measures: on the lock entry alone (shrinking a
            # +-1 row entry, as in the user's report) and C (I + S) with S symmetric; either
            # way the nearest rotation is `exact` itself. Sized to sit at the tolerance.
            row, column = _lock_entry(sequence)
            on_entry = exact.copy()
            on_entry[:, row, column] -= np.sign(on_entry[:, row, column]) * 0.45 * tolerance
            symmetric = _noisy(exact, 0.9 * tolerance, 84)
            for noisy in (on_entry, symmetric):
                deviation = _deviation(noisy)
                assert np.all((deviation > 0.5 * tolerance) & (deviation <= tolerance))
                result, flags = rot.dcm_to_euler(noisy, sequence, return_singular=True)
                assert np.all(flags == locked), (middle, offset)
                error = np.max(np.abs(rot.euler_to_dcm(result, sequence) - exact))
                assert error <= 3e-15 + 2.1 * offset, (middle, offset, error)
                if locked:
                    assert np.all(result[:, 2] == 0.0)
                for one, expected, flag in zip(noisy[:3], result, flags):
                    single, single_flag = rot.dcm_to_euler(one, sequence, return_singular=True)
                    np.testing.assert_allclose(single, expected, rtol=0, atol=1e-15)
                    assert single_flag == flag
                assert quaternion_error(rot.dcm_to_quaternion(noisy),
                                        Rotation.from_matrix(np.swapaxes(exact, 1, 2)).as_quat()
                                        ) < 1e-15
    # Beyond the tolerance the matrix is refused; projected explicitly, it is flagged again.
    exact = scipy_dcm([0.3, singular_values[1], -0.4], sequence)
    beyond = _noisy(exact[None], 2.0 * tolerance, 85)[0]
    with pytest.raises(rot.NotARotationError, match='not orthonormal'):
        rot.dcm_to_euler(beyond, sequence)
    _, singular = rot.dcm_to_euler(rot.validate_dcm(beyond, project=True), sequence,
                                   return_singular=True)
    assert singular


def test_noise_a_matrix_is_accepted_with_does_not_hide_phi_zero_or_pi():
    tolerance = rot.ORTHONORMALITY_TOLERANCE
    axes = np.vstack([EYE, -EYE, random_axes(30, seed=86)])
    half_turns = np.array([2.0 * np.outer(a, a) - EYE for a in axes])
    for exact, expected_regime in ((half_turns, 'pi'), (np.array([EYE] * len(axes)), 'zero')):
        noisy = _noisy(exact, 0.9 * tolerance, 87)
        assert np.all(_deviation(noisy) <= tolerance)
        axis, angle, regime = rot.dcm_to_axis_angle(noisy)
        assert set(regime.tolist()) == {expected_regime}
        for k, a in enumerate(axes):
            if expected_regime == 'pi':
                np.testing.assert_allclose(axis[k], _canonical_axis(a), rtol=0, atol=1e-15)
                assert angle[k] == math.pi
                single = rot.dcm_to_axis_angle(noisy[k])
                assert single[2] == 'pi'
                np.testing.assert_allclose(single[0], axis[k], rtol=0, atol=1e-15)
            else:
                assert axis[k].tolist() == [1.0, 0.0, 0.0] and angle[k] == 0.0


def test_exact_matrices_are_used_as_they_are():
    # Round-off-level matrices are not touched: the conversions agree with scipy's to 1e-16.
    q = random_quaternions(2000, seed=88)
    C = rot.quaternion_to_dcm(q)
    assert np.all(_deviation(C) < rot.NEAREST_ROTATION_THRESHOLD)
    assert quaternion_error(rot.dcm_to_quaternion(C), q) < 1e-15
    for sequence in PROPER[:1] + TAIT_BRYAN[-1:]:
        assert angle_error(rot.dcm_to_euler(C, sequence), rot.quaternion_to_euler(q, sequence)
                           ) < 1e-13
    # orthonormality_error is numpy's max|C C^T - I|; inf where the squares overflow.
    noisy = C[:50] @ (EYE + 1e-6 * _symmetric_noise(50, 89))
    np.testing.assert_allclose(rot.orthonormality_error(noisy), _deviation(noisy), rtol=1e-6)
    assert rot.orthonormality_error(EYE * 1e200) == math.inf
    assert rot.orthonormality_error(np.full((3, 3), math.nan)) == math.inf


def test_projecting_a_nearly_singular_matrix_gives_a_rotation():
    # det C = 7.2e16 > 0, but relative to its size (singular values 7.2e16, 1, ~1e-17) C is
    # singular and round-off picked det(U V^T) = -1: the nearest rotation flips the direction
    # of the smallest singular value (found by the fuzz test).
    C = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 7.196964392901066e16], [1.0, 0.0, 0.0]])
    projected = rot.validate_dcm(C, tolerance=1e300, project=True)
    np.testing.assert_allclose(projected @ projected.T, EYE, rtol=0, atol=1e-15)
    assert np.linalg.det(projected) == pytest.approx(1.0, abs=1e-15)
    u, _, vt = np.linalg.svd(C)
    expected = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt  # Kabsch's nearest rotation
    np.testing.assert_allclose(projected, expected, rtol=0, atol=1e-15)
    assert np.all(np.isfinite(rot.dcm_to_euler(projected)))


def test_rotations_below_the_smallest_normal_float_have_finite_axes():
    # |epsilon| subnormal (found by the fuzz test): 1 / |epsilon| overflows, the axis did not.
    for q in ([0.0, 0.0, 1.0, 8.98846567431158e307], [0.0, 0.0, 2.2250738585e-313, 1.0],
              [TINY, 0.0, 0.0, 1.0]):
        axis, angle, regime = rot.quaternion_to_axis_angle(q)
        assert (axis.tolist(), angle, regime) == ([1.0, 0.0, 0.0], 0.0, 'zero'), q
        vector = rot.quaternion_to_rotation_vector(q)
        assert np.all(np.isfinite(vector)) and np.max(np.abs(vector)) < 1e-300
    axis, angle = rot.composite_axis_angle([0.0, 0.0, 1.0], 0.0, [0.0, 0.0, 1.0], 2.2e-313)
    assert (axis.tolist(), angle) == ([1.0, 0.0, 0.0], 0.0)
    # The rotation vector keeps its direction down there: 2 epsilon / w.
    np.testing.assert_allclose(rot.quaternion_to_rotation_vector([0.0, 3e-310, 4e-310, 1.0]),
                               [0.0, 6e-310, 8e-310], rtol=1e-6, atol=0)


def test_one_rotation_as_floats_list_or_array_gives_the_same_result():
    # Tuples of Python floats (a state tuple, message fields) take the cheap coercion, lists of
    # numpy scalars and integer arrays the general one: the results are the same bits.
    q = random_quaternions(1, seed=90)[0]
    angles, v = np.array([0.3, -1.2, 2.8]), np.array([1.0, -2.0, 0.5])
    calls = [(rot.quaternion_to_euler, (q, '313'), {'return_singular': True}),
             (rot.quaternion_to_rotation_vector, (q,), {}), (rot.quaternion_canonical, (-q,), {}),
             (rot.quaternion_to_dcm, (q,), {}), (rot.quaternion_to_axis_angle, (q,), {}),
             (rot.quaternion_rotate_vector, (q, v), {}), (rot.euler_to_quaternion, (angles,), {}),
             (rot.body_rates_to_euler_rates, (angles, v), {'return_singular': True}),
             (rot.axis_angle_to_quaternion, (v, 0.7), {})]
    for function, args, kwargs in calls:
        expected = function(*args, **kwargs)
        for form in (lambda a: tuple(a.tolist()), lambda a: a.tolist(), list):
            converted = [form(a) if isinstance(a, np.ndarray) else a for a in args]
            result = function(*converted, **kwargs)
            for got, want in zip(result if isinstance(result, tuple) else (result,),
                                 expected if isinstance(expected, tuple) else (expected,)):
                assert np.array_equal(got, want), (function.__name__, form)
    assert rot.quaternion_to_dcm(np.array([0, 0, 0, 2])).tolist() == EYE.tolist()  # ints
