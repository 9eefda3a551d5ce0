# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Inertia validation, principal axes and the state derivative against hand-worked values."""

import math

from attitude_sim.core.dynamics import (angular_momentum_body, angular_momentum_inertial, Inertia,
                                        InertiaError, kinetic_energy, principal_axis_rates,
                                        state_derivative)
import numpy as np
import pytest
from scipy.spatial.transform import Rotation


def rotated_tensor(moments, seed):
    """Return a full tensor ``A diag(moments) A^T`` and the rotation ``A`` (scipy oracle)."""
    rotation = Rotation.random(random_state=seed)
    matrix = rotation.as_matrix()
    return matrix @ np.diag(moments) @ matrix.T, rotation


# -- hand-worked derivatives -------------------------------------------------------------------

def test_derivative_identity_attitude_diagonal_tensor_by_hand():
    # q = identity: dq/dt = (w/2, 0). I = diag(1, 2, 3), w = (1, 2, 3), M = (0.5, 0, 0):
    # dw1 = (0.5 + (2 - 3) * 2 * 3) / 1 = -5.5, dw2 = (3 - 1) * 3 * 1 / 2 = 3,
    # dw3 = (1 - 2) * 1 * 2 / 3 = -2/3.
    got = state_derivative(0.0, [0, 0, 0, 1, 1, 2, 3], [0.5, 0, 0], [1, 2, 3])
    np.testing.assert_allclose(got, [0.5, 1.0, 1.5, 0.0, -5.5, 3.0, -2.0 / 3.0], rtol=0,
                               atol=1e-15)


def test_derivative_quaternion_kinematics_by_hand():
    # q = (0, 0, 1, 0) (180 deg about z), w = (1, 2, 3): q ⊗ (w, 0) has vector part
    # (0, 0, 1) x (1, 2, 3) = (-2, 1, 0) and scalar -(0, 0, 1)·(1, 2, 3) = -3; half of it.
    got = state_derivative(0.0, [0, 0, 1, 0, 1, 2, 3], [0, 0, 0], [2, 2, 2])
    np.testing.assert_allclose(got[:4], [-1.0, 0.5, 0.0, -1.5], rtol=0, atol=1e-15)
    np.testing.assert_allclose(got[4:], [0, 0, 0], atol=1e-15)  # a sphere: no gyroscopic term


def test_derivative_full_tensor_by_hand():
    # I = [[2, 1, 0], [1, 2, 0], [0, 0, 3]], w = (1, 0, 0): I w = (2, 1, 0),
    # w x I w = (0, 0, 1), dw = I^-1 (-(0, 0, 1)) = (0, 0, -1/3).
    inertia = Inertia.from_values([2, 1, 0, 1, 2, 0, 0, 0, 3])
    got = state_derivative(0.0, [0, 0, 0, 1, 1, 0, 0], [0, 0, 0], inertia)
    np.testing.assert_allclose(got[4:], [0, 0, -1.0 / 3.0], rtol=0, atol=1e-15)
    # With a torque M = (1, 1, 0): dw = I^-1 (1, 1, -1) = (1/3, 1/3, -1/3).
    got = state_derivative(0.0, [0, 0, 0, 1, 1, 0, 0], [1, 1, 0], inertia)
    np.testing.assert_allclose(got[4:], [1 / 3, 1 / 3, -1 / 3], rtol=0, atol=1e-15)


def test_derivative_batch_matches_single():
    rng = np.random.default_rng(1)
    states = rng.normal(size=(5, 7))
    torques = rng.normal(size=(5, 3))
    for inertia in (Inertia.from_values([4, 7, 9]),
                    Inertia.from_values(rotated_tensor([4, 7, 9], 2)[0].ravel())):
        batch = state_derivative(0.0, states, torques, inertia)
        assert batch.shape == (5, 7)
        for k in range(5):
            np.testing.assert_allclose(batch[k], state_derivative(0.0, states[k], torques[k],
                                                                  inertia), rtol=0, atol=1e-15)


def test_principal_form_equals_full_form_on_a_rotated_tensor():
    # Body axes B' with v_B' = A v_B: I' = A I A^T, w' = A w, M' = A M, and the attitude of B'
    # is q' = q ⊗ conj(q_A) (R(q') = R(q) A^T). Then dw'/dt = A dw/dt, dq'/dt = dq/dt ⊗ conj(q_A).
    rng = np.random.default_rng(7)
    moments = np.array([4.0, 7.0, 9.0])
    for seed in range(5):
        tensor, rotation = rotated_tensor(moments, seed)
        full = Inertia.from_values(tensor.ravel())
        assert not full.is_diagonal
        a = rotation.as_matrix()
        q = Rotation.random(random_state=100 + seed)
        w = rng.normal(size=3)
        m = rng.normal(size=3)
        q_new = (q * rotation.inv()).as_quat()
        diagonal = state_derivative(0.0, np.r_[q.as_quat(), w], m, moments)
        rotated = state_derivative(0.0, np.r_[q_new, a @ w], a @ m, full)
        np.testing.assert_allclose(rotated[4:], a @ diagonal[4:], rtol=0, atol=1e-13)
        dq = diagonal[:4]
        conj = rotation.inv().as_quat()
        expected = np.r_[dq[3] * conj[:3] + conj[3] * dq[:3] + np.cross(dq[:3], conj[:3]),
                         dq[3] * conj[3] - dq[:3] @ conj[:3]]
        np.testing.assert_allclose(rotated[:4], expected, rtol=0, atol=1e-14)


# -- invariants ---------------------------------------------------------------------------------

def test_invariants_by_hand_and_batch():
    inertia = Inertia.from_values([2, 1, 0, 1, 2, 0, 0, 0, 3])
    assert kinetic_energy([1, 0, 0], inertia) == pytest.approx(1.0)  # 1/2 * 2
    np.testing.assert_allclose(angular_momentum_body([1, 0, 0], inertia), [2, 1, 0])
    # 90 deg about z maps body (2, 1, 0) to inertial (-1, 2, 0).
    q = [0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)]
    np.testing.assert_allclose(angular_momentum_inertial(q, [1, 0, 0], inertia), [-1, 2, 0],
                               atol=1e-15)
    omegas = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 2.0]])
    np.testing.assert_allclose(kinetic_energy(omegas, inertia), [1.0, 1.0, 6.0])
    assert angular_momentum_inertial(np.tile(q, (3, 1)), omegas, inertia).shape == (3, 3)


# -- inertia validation and principal axes ------------------------------------------------------

def test_principal_decomposition_reproduces_the_tensor():
    rng = np.random.default_rng(3)
    for seed in range(50):
        moments = np.sort(rng.uniform(1.0, 2.0, size=3))
        moments[2] = min(moments[2], moments[0] + moments[1])
        tensor, _ = rotated_tensor(moments, seed)
        inertia = Inertia.from_values(tensor.ravel())
        axes = inertia.principal_axes
        np.testing.assert_allclose(axes @ np.diag(inertia.principal_moments) @ axes.T, tensor,
                                   rtol=0, atol=1e-14)
        np.testing.assert_allclose(axes.T @ axes, np.eye(3), atol=1e-15)
        assert np.linalg.det(axes) == pytest.approx(1.0, abs=1e-14)
        assert np.all(np.diff(inertia.principal_moments) >= 0.0)
        np.testing.assert_allclose(inertia.principal_moments, moments, rtol=1e-14)
        a = inertia.body_to_principal
        np.testing.assert_allclose(a @ tensor @ a.T, np.diag(inertia.principal_moments),
                                   atol=1e-14)
        np.testing.assert_allclose(inertia.inverse @ tensor, np.eye(3), atol=1e-14)
        w = rng.normal(size=3)
        np.testing.assert_allclose(principal_axis_rates(w, inertia), a @ w, atol=1e-15)


def test_diagonal_tensor_keeps_coordinate_axes_and_orders_ascending():
    inertia = Inertia.from_values([4, 7, 9])
    assert inertia.is_diagonal
    np.testing.assert_array_equal(inertia.principal_axes, np.eye(3))
    np.testing.assert_array_equal(inertia.tensor, np.diag([4.0, 7.0, 9.0]))
    swapped = Inertia.from_values([9, 7, 4])
    np.testing.assert_array_equal(swapped.principal_moments, [4, 7, 9])
    axes = swapped.principal_axes
    assert np.linalg.det(axes) == 1.0
    np.testing.assert_array_equal(np.abs(axes), [[0, 0, 1], [0, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(axes @ np.diag([4.0, 7, 9]) @ axes.T, swapped.tensor)
    # Nine values that happen to be diagonal take the principal-axis form too.
    assert Inertia.from_values(np.diag([4.0, 7, 9]).ravel()).is_diagonal


def test_inertia_is_immutable():
    inertia = Inertia.from_values([4, 7, 9])
    with pytest.raises(AttributeError):
        inertia.tensor = np.eye(3)
    with pytest.raises(ValueError):
        inertia.tensor[0, 0] = 1.0
    with pytest.raises(ValueError):
        inertia.principal_axes[0, 0] = 2.0
    assert inertia == Inertia.from_values([4, 0, 0, 0, 7, 0, 0, 0, 9])
    assert 'Inertia.from_values' in repr(inertia)


def test_physical_limits_are_accepted():
    # A flat plate sits exactly on I1 + I2 = I3; rotated, its eigenvalues miss it by rounding.
    assert Inertia.from_values([1, 2, 3]).principal_moments[2] == 3.0
    for seed in range(20):
        tensor, _ = rotated_tensor([1.0, 2.0, 3.0], seed)
        Inertia.from_values(tensor.ravel())
    # Asymmetry at the rounding level of a printed tensor is symmetrised, not refused.
    tensor, _ = rotated_tensor([4.0, 7.0, 9.0], 1)
    tensor[0, 1] *= 1 + 1e-12
    inertia = Inertia.from_values(tensor.ravel())
    np.testing.assert_array_equal(inertia.tensor, inertia.tensor.T)


@pytest.mark.parametrize('values, fragments', [
    ([1, 2], ['3 (principal moments) or 9', 'got 2']),
    ([1, 2, 'a'], ['3 or 9 numbers']),
    ([1, math.nan, 3], ['finite']),
    ([1, math.inf, 3], ['finite']),
    ([1, -2, 3], ['positive definite', 'Iyy = -2']),
    ([0, 1, 1], ['positive definite', 'Ixx = 0']),
    ([1, 2, 4], ['triangle inequality Ixx + Iyy >= Izz', '1 + 2 = 3 < 4', 'short by 1']),
    ([5, 1, 2], ['Iyy + Izz >= Ixx', 'short by 2']),
    ([1, 0.5, 0, 0, 2, 0, 0, 0, 3], ['not symmetric', 'I[0][1] = 0.5', 'I[1][0] = 0.0',
                                     'differ by 0.5']),
    ([1, 2, 0, 2, 1, 0, 0, 0, 1], ['not positive definite', '-1']),
    ([1, 0.1, 0, 0.1, 2, 0, 0, 0, 3.5],
     ['triangle inequality I1 + I2 >= I3', 'principal moments', 'short by 0.5']),
])
def test_bad_inertia_is_refused_with_a_reason(values, fragments):
    with pytest.raises(InertiaError) as caught:
        Inertia.from_values(values)
    for fragment in fragments:
        assert fragment in str(caught.value)
    assert isinstance(caught.value, ValueError)


def test_triangle_tolerance_is_tiny():
    Inertia.from_values([1, 2, 3 * (1 + 1e-10)])
    with pytest.raises(InertiaError, match='triangle'):
        Inertia.from_values([1, 2, 3 * (1 + 1e-8)])
