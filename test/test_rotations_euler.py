# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Euler angles of all 12 sequences: closed forms, scipy, 1e5 round trips, gimbal lock."""

import math

from attitude_sim.core import rotations as rot
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from test_rotations_support import (angle_error, ANGLE_LIMIT, lecture_dcm, lecture_q, PROPER,
                                    quaternion_error, QUATERNION_LIMIT, random_axes,
                                    random_quaternions, ROUND_TRIP_COUNT, scipy_dcm,
                                    scipy_sequence, SEQUENCES, TAIT_BRYAN)

RNG = np.random.default_rng(31)
ANGLES_321 = np.column_stack([RNG.uniform(-np.pi, np.pi, 50), RNG.uniform(-1.5, 1.5, 50),
                              RNG.uniform(-np.pi, np.pi, 50)])


def _singular_values(sequence):
    return (-np.pi / 2, np.pi / 2) if sequence in TAIT_BRYAN else (0.0, np.pi)


def _outer_angles(count, seed):
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, size=(count, 2))


def _with_middle(outer, middle):
    return np.column_stack([outer[:, 0], np.full(len(outer), middle), outer[:, 1]])


def test_sequence_table_lists_all_twelve():
    assert sorted(rot.EULER_SEQUENCES) == sorted(SEQUENCES)
    assert len(set(rot.EULER_SEQUENCES)) == 12


def test_321_closed_form_entry_by_entry():
    # The lecture's eq. (18) for C = Q_phi Q_theta Q_psi, angles (psi, theta, phi).
    for psi, theta, phi in ANGLES_321:
        cps, sps, cth, sth = math.cos(psi), math.sin(psi), math.cos(theta), math.sin(theta)
        cph, sph = math.cos(phi), math.sin(phi)
        expected = np.array([
            [cth * cps, cth * sps, -sth],
            [sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth],
            [cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth]])
        np.testing.assert_allclose(rot.euler_to_dcm([psi, theta, phi]), expected,
                                   rtol=0, atol=1e-15)
        np.testing.assert_allclose(
            lecture_q(1, phi) @ lecture_q(2, theta) @ lecture_q(3, psi), expected, atol=1e-15)
    np.testing.assert_allclose(rot.euler_to_dcm(ANGLES_321, '321'),
                               [lecture_dcm(a, '321') for a in ANGLES_321], atol=1e-15)


def test_321_is_r_equals_rz_ry_rx():
    # R(q) = Rz(psi) Ry(theta) Rx(phi): yaw about z, pitch about the new y, roll about x.
    psi, theta, phi = ANGLES_321[0]
    expected = Rotation.from_rotvec([0, 0, psi]) * Rotation.from_rotvec(
        [0, theta, 0]) * Rotation.from_rotvec([phi, 0, 0])
    assert quaternion_error(rot.euler_to_quaternion(ANGLES_321[0]), expected.as_quat()) < 1e-15


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_every_sequence_matches_the_lecture_product_and_scipy(sequence):
    q = random_quaternions(2000, seed=32)
    expected = Rotation.from_quat(q).as_euler(scipy_sequence(sequence))
    angles = rot.quaternion_to_euler(q, sequence)
    assert angle_error(angles, expected) < 1e-13
    np.testing.assert_allclose(rot.euler_to_dcm(expected, sequence),
                               scipy_dcm(expected, sequence), rtol=0, atol=3e-15)
    assert quaternion_error(rot.euler_to_quaternion(expected, sequence), q) < 1e-15
    for row in expected[:20]:
        np.testing.assert_allclose(rot.euler_to_dcm(row, sequence), lecture_dcm(row, sequence),
                                   rtol=0, atol=3e-15)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_round_trips_of_1e5_rotations(sequence):
    q = random_quaternions(ROUND_TRIP_COUNT, seed=33 + SEQUENCES.index(sequence))
    angles, singular = rot.quaternion_to_euler(q, sequence, return_singular=True)
    assert not singular.any()
    # Ranges of the contract.
    assert np.all((angles[:, [0, 2]] > -np.pi) & (angles[:, [0, 2]] <= np.pi))
    low, high = _singular_values(sequence)
    assert np.all((angles[:, 1] >= low) & (angles[:, 1] <= high))
    # angles -> quaternion -> angles, quaternion -> angles -> quaternion
    q_back = rot.euler_to_quaternion(angles, sequence)
    assert quaternion_error(q_back, q) <= QUATERNION_LIMIT
    assert angle_error(rot.quaternion_to_euler(q_back, sequence), angles) <= ANGLE_LIMIT
    # angles -> DCM -> angles, DCM -> angles -> DCM
    C = rot.euler_to_dcm(angles, sequence)
    np.testing.assert_allclose(C, rot.quaternion_to_dcm(q), rtol=0, atol=QUATERNION_LIMIT)
    assert angle_error(rot.dcm_to_euler(C, sequence), angles) <= ANGLE_LIMIT


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_gimbal_lock_exactly_and_within_tolerance(sequence):
    outer = _outer_angles(40, seed=34)
    for middle in _singular_values(sequence):
        for offset, locked in ((0.0, True), (1e-13, True), (1e-11, False), (1e-9, False)):
            inside = middle + (offset if middle <= 0.0 else -offset)
            angles = _with_middle(outer, inside)
            C = scipy_dcm(angles, sequence)
            q = rot.euler_to_quaternion(angles, sequence)
            for result, singular in (rot.quaternion_to_euler(q, sequence, return_singular=True),
                                     rot.dcm_to_euler(C, sequence, return_singular=True)):
                assert np.all(np.isfinite(result))
                assert np.all(singular == locked), (middle, offset)
                # Compare matrices, not angles: only t1 +- t3 is defined near the lock. Inside
                # the lock band, zeroing t3 costs a rotation of at most twice the distance.
                error = np.max(np.abs(rot.euler_to_dcm(result, sequence) - C))
                assert error <= (3e-15 if not locked else 3e-15 + 2.1 * offset), (middle, offset)
                turned = rot.quaternion_angle_between(q, rot.euler_to_quaternion(result, sequence))
                # (1.0e-15 seen with numpy 1.26's tan, 0.9e-15 with numpy 2.4's.)
                assert np.max(turned) <= 1.5e-15 + 2.0 * offset, (middle, offset)
                assert np.max(np.abs(result[:, 1] - inside)) < 1e-15 + 1e-7 * offset
                if locked:
                    assert np.all(result[:, 2] == 0.0)
                    assert np.all((result[:, 0] > -np.pi) & (result[:, 0] <= np.pi))


def test_gimbal_lock_puts_the_rotation_into_the_first_angle():
    # 3-2-1 at theta = +90 deg: only psi - phi is defined (R = Rz(psi - phi) Ry(90)).
    angles, singular = rot.quaternion_to_euler(
        rot.euler_to_quaternion([0.5, np.pi / 2, 0.2]), return_singular=True)
    assert singular
    np.testing.assert_allclose(angles, [0.3, np.pi / 2, 0.0], atol=1e-15)
    angles, singular = rot.quaternion_to_euler(
        rot.euler_to_quaternion([0.5, -np.pi / 2, 0.2]), return_singular=True)
    np.testing.assert_allclose(angles, [0.7, -np.pi / 2, 0.0], atol=1e-15)
    # 3-1-3 at i = 0: only Omega + omega is defined.
    angles, singular = rot.quaternion_to_euler(
        rot.euler_to_quaternion([0.5, 0.0, 0.2], '313'), '313', return_singular=True)
    assert singular
    np.testing.assert_allclose(angles, [0.7, 0.0, 0.0], atol=1e-15)
    assert isinstance(singular, bool)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_identity_half_turns_and_tiny_rotations(sequence):
    angles, singular = rot.quaternion_to_euler([0.0, 0.0, 0.0, 1.0], sequence,
                                               return_singular=True)
    assert angles.tolist() == [0.0, 0.0, 0.0]
    assert singular == (sequence in PROPER)   # the middle angle 0 is the proper lock
    axes = np.vstack([np.eye(3), random_axes(50, seed=35)])
    for phi in (np.pi, 1e-10):
        q = rot.axis_angle_to_quaternion(axes, phi)
        result = rot.quaternion_to_euler(q, sequence)
        np.testing.assert_allclose(rot.euler_to_dcm(result, sequence), rot.quaternion_to_dcm(q),
                                   rtol=0, atol=2e-15)
        # scipy's angles lose ~1e-10 here (its lock threshold is wider), so its matrix is the
        # oracle.
        np.testing.assert_allclose(rot.euler_to_dcm(result, sequence),
                                   Rotation.from_quat(q).inv().as_matrix(), rtol=0, atol=3e-15)
        assert np.all((result[:, [0, 2]] > -np.pi) & (result[:, [0, 2]] <= np.pi))


def test_principal_half_turns_321():
    # pi about x is roll pi; about z is yaw pi; about y is (pi, 0, pi): ranges say +pi, not -pi.
    for axis, expected in (([1, 0, 0], [0, 0, np.pi]), ([0, 0, 1], [np.pi, 0, 0]),
                           ([0, 1, 0], [np.pi, 0, np.pi])):
        np.testing.assert_allclose(rot.quaternion_to_euler(
            rot.axis_angle_to_quaternion(axis, np.pi)), expected, atol=2e-16)
        np.testing.assert_allclose(rot.dcm_to_euler(
            rot.axis_angle_to_dcm(axis, np.pi)), expected, atol=2e-16)


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_sign_and_scale_of_q_do_not_matter(sequence):
    q = random_quaternions(500, seed=36)
    angles = rot.quaternion_to_euler(q, sequence)
    np.testing.assert_array_equal(rot.quaternion_to_euler(-q, sequence), angles)
    for scale in (1e-3, 7.0, 1e-200):
        assert angle_error(rot.quaternion_to_euler(scale * q, sequence), angles) <= ANGLE_LIMIT


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_no_angle_is_negative_zero(sequence):
    # Identity, half and quarter turns about the axes, with signed zeros in q: an angle of zero
    # is +0.0 on both paths (a -0.0 would print as "-0" and flip copysign-based code).
    values = (-1.0, -0.0, 0.0, 1.0)
    grid = np.array([(x, y, z, w) for x in values for y in values for z in values
                     for w in values if abs(x) + abs(y) + abs(z) + abs(w) > 0.0])
    batch = rot.quaternion_to_euler(grid, sequence)
    singles = np.array([rot.quaternion_to_euler(q, sequence) for q in grid])
    for angles in (batch, singles):
        assert not np.any((angles == 0.0) & np.signbit(angles)), grid[
            np.any((angles == 0.0) & np.signbit(angles), axis=1)][:3]


@pytest.mark.parametrize('sequence', SEQUENCES)
def test_one_rotation_path_agrees_with_the_batch_path(sequence):
    q = np.vstack([random_quaternions(200, seed=37), [[0.0, 0.0, 0.0, 1.0]],
                   rot.euler_to_quaternion(_with_middle(_outer_angles(5, 38),
                                                        _singular_values(sequence)[1]),
                                           sequence)])
    angles, singular = rot.quaternion_to_euler(q, sequence, return_singular=True)
    for row, expected, flag in zip(q, angles, singular):
        single, single_flag = rot.quaternion_to_euler(row, sequence, return_singular=True)
        np.testing.assert_allclose(single, expected, rtol=0, atol=1e-15)
        assert single_flag == flag
        assert rot.quaternion_to_euler(list(row), sequence).shape == (3,)   # general path
        floats, floats_flag = rot.quaternion_to_euler(tuple(row.tolist()), sequence,
                                                      return_singular=True)  # the state tuple
        np.testing.assert_array_equal(floats, single)
        assert floats_flag == single_flag
    back = rot.euler_to_quaternion(angles, sequence)
    for row, expected in zip(angles, back):
        np.testing.assert_allclose(rot.euler_to_quaternion(row, sequence), expected, atol=1e-16)
    C = rot.euler_to_dcm(angles[:20], sequence)
    for row, matrix in zip(angles[:20], C):
        np.testing.assert_allclose(rot.euler_to_dcm(row, sequence), matrix, atol=1e-16)
        np.testing.assert_allclose(rot.dcm_to_euler(matrix, sequence),
                                   rot.dcm_to_euler(matrix[None], sequence)[0], atol=1e-15)


def test_orbit_elements_are_the_313_matrix():
    raan, inclination, periapsis = 0.4, 0.9, -2.1
    expected = lecture_q(3, periapsis) @ lecture_q(1, inclination) @ lecture_q(3, raan)
    np.testing.assert_allclose(rot.orbit_elements_to_dcm(raan, inclination, periapsis),
                               expected, rtol=0, atol=1e-15)
    batch = rot.orbit_elements_to_dcm([raan, 0.0], inclination, periapsis)
    assert batch.shape == (2, 3, 3)
    np.testing.assert_allclose(batch[0], expected, atol=1e-15)
    angles = rot.dcm_to_euler(expected, '313')
    np.testing.assert_allclose(angles, [raan, inclination, periapsis], atol=1e-15)


def test_bad_input_is_refused():
    for sequence in ('322', '1234', 321, 'zyx', None):
        with pytest.raises(ValueError, match='unknown Euler sequence'):
            rot.euler_to_quaternion([0.0, 0.0, 0.0], sequence)
    with pytest.raises(ValueError, match='non-finite'):
        rot.euler_to_quaternion([0.0, math.nan, 0.0])
    with pytest.raises(ValueError, match='non-finite'):
        rot.euler_to_dcm([[0.0, 0.0, 0.0], [math.inf, 0.0, 0.0]])
    with pytest.raises(ValueError, match='zero norm'):
        rot.quaternion_to_euler([0.0, 0.0, 0.0, 0.0], '313')
    with pytest.raises(rot.NotARotationError, match='reflection'):
        rot.dcm_to_euler(-np.eye(3))


def test_return_types():
    angles, singular = rot.quaternion_to_euler(random_quaternions(4, seed=39),
                                               return_singular=True)
    assert angles.shape == (4, 3) and singular.dtype == bool and singular.shape == (4,)
    assert rot.quaternion_to_euler(random_quaternions(1, seed=39)[0]).shape == (3,)
    assert rot.euler_to_dcm([0.1, 0.2, 0.3]).shape == (3, 3)
    assert rot.GIMBAL_LOCK_TOLERANCE == 1e-12
