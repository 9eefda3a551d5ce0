# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Inertia validation, principal axes, the model's derivative and invariants by hand."""

import math

from attitude_sim.core.dynamics import (AttitudeModel, Inertia, InertiaError, Inputs,
                                        symmetric_product)
from attitude_sim.core.torques import InertialTorque
import numpy as np
import pytest
from scipy.spatial.transform import Rotation


def rotated_tensor(moments, seed):
    """Return a full tensor ``A diag(moments) A^T`` and the rotation ``A`` (scipy oracle)."""
    rotation = Rotation.random(random_state=seed)
    matrix = rotation.as_matrix()
    return matrix @ np.diag(moments) @ matrix.T, rotation


def derivative(inertia, state, torque=(0.0, 0.0, 0.0), torques=()):
    """Return the model's derivative at ``state`` with a held body torque, as an array."""
    model = AttitudeModel(inertia, torques=torques)
    return np.array(model.derivative(0.0, tuple(float(v) for v in state), Inputs(torque)))


# -- hand-worked derivatives -------------------------------------------------------------------

def test_derivative_identity_attitude_diagonal_tensor_by_hand():
    # q = identity: dq/dt = (w/2, 0). I = diag(1, 2, 3), w = (1, 2, 3), M = (0.5, 0, 0):
    # dw1 = (0.5 + (2 - 3) * 2 * 3) / 1 = -5.5, dw2 = (3 - 1) * 3 * 1 / 2 = 3,
    # dw3 = (1 - 2) * 1 * 2 / 3 = -2/3.
    got = derivative([1, 2, 3], [0, 0, 0, 1, 1, 2, 3], [0.5, 0, 0])
    np.testing.assert_allclose(got, [0.5, 1.0, 1.5, 0.0, -5.5, 3.0, -2.0 / 3.0], rtol=0,
                               atol=1e-15)


def test_derivative_quaternion_kinematics_by_hand():
    # q = (0, 0, 1, 0) (180 deg about z), w = (1, 2, 3): q ⊗ (w, 0) has vector part
    # (0, 0, 1) x (1, 2, 3) = (-2, 1, 0) and scalar -(0, 0, 1)·(1, 2, 3) = -3; half of it.
    got = derivative([2, 2, 2], [0, 0, 1, 0, 1, 2, 3])
    np.testing.assert_allclose(got[:4], [-1.0, 0.5, 0.0, -1.5], rtol=0, atol=1e-15)
    np.testing.assert_allclose(got[4:], [0, 0, 0], atol=1e-15)  # a sphere: no gyroscopic term


def test_derivative_full_tensor_by_hand():
    # I = [[2, 1, 0], [1, 2, 0], [0, 0, 3]], w = (1, 0, 0): I w = (2, 1, 0),
    # w x I w = (0, 0, 1), dw = I^-1 (-(0, 0, 1)) = (0, 0, -1/3).
    inertia = Inertia.from_values([2, 1, 0, 1, 2, 0, 0, 0, 3])
    got = derivative(inertia, [0, 0, 0, 1, 1, 0, 0])
    np.testing.assert_allclose(got[4:], [0, 0, -1.0 / 3.0], rtol=0, atol=1e-15)
    # With a torque M = (1, 1, 0): dw = I^-1 (1, 1, -1) = (1/3, 1/3, -1/3).
    got = derivative(inertia, [0, 0, 0, 1, 1, 0, 0], [1, 1, 0])
    np.testing.assert_allclose(got[4:], [1 / 3, 1 / 3, -1 / 3], rtol=0, atol=1e-15)


def test_symmetric_product_by_hand():
    # [[1, 2, 3], [2, 4, 5], [3, 5, 6]] (1, 10, 100) = (1 + 20 + 300, 2 + 40 + 500, 3 + 50 + 600)
    assert symmetric_product((1, 2, 3, 4, 5, 6), 1, 10, 100) == (321, 542, 653)


def test_derivative_is_covariant_under_a_change_of_body_axes():
    # Body axes B' with v_B' = A v_B: I' = A I A^T, w' = A w, M' = A M, and the attitude of B'
    # is q' = q ⊗ conj(q_A) (R(q') = R(q) A^T). Then dw'/dt = A dw/dt, dq'/dt = dq/dt ⊗ conj(q_A).
    rng = np.random.default_rng(7)
    moments = np.array([4.0, 7.0, 9.0])
    for seed in range(5):
        tensor, rotation = rotated_tensor(moments, seed)
        full = Inertia.from_values(tensor.ravel())
        a = rotation.as_matrix()
        q = Rotation.random(random_state=100 + seed)
        w = rng.normal(size=3)
        m = rng.normal(size=3)
        q_new = (q * rotation.inv()).as_quat()
        diagonal = derivative(moments, np.r_[q.as_quat(), w], m)
        rotated = derivative(full, np.r_[q_new, a @ w], a @ m)
        np.testing.assert_allclose(rotated[4:], a @ diagonal[4:], rtol=0, atol=1e-13)
        dq = diagonal[:4]
        conj = rotation.inv().as_quat()
        expected = np.r_[dq[3] * conj[:3] + conj[3] * dq[:3] + np.cross(dq[:3], conj[:3]),
                         dq[3] * conj[3] - dq[:3] @ conj[:3]]
        np.testing.assert_allclose(rotated[:4], expected, rtol=0, atol=1e-14)


# -- composition: torque terms and effectors ------------------------------------------------------

class ConstantTorque:
    """A torque term that always returns the same body torque."""

    def __init__(self, torque):
        self.value = tuple(torque)

    def torque(self, t, state, inputs):
        return self.value


def test_torque_terms_are_summed_with_the_command():
    inertia = rotated_tensor([4.0, 7.0, 9.0], 4)[0].ravel()
    state = [0.1, -0.3, 0.2, 0.9, 0.3, -0.1, 0.2]
    terms = (ConstantTorque((0.1, 0.0, -0.2)), ConstantTorque((0.0, 0.3, 0.05)))
    together = derivative(inertia, state, (0.2, 0.1, 0.0), torques=terms)
    np.testing.assert_allclose(together, derivative(inertia, state, (0.3, 0.4, -0.15)),
                               rtol=0, atol=1e-15)
    assert not np.allclose(together, derivative(inertia, state, (0.2, 0.1, 0.0)))


def test_inertial_torque_term_is_the_command_rotated_into_body_axes():
    # Truth: scipy's rotation of the inertial vector into body axes, C = R(q)^T.
    rng = np.random.default_rng(3)
    model = AttitudeModel([4.0, 7.0, 9.0], torques=(InertialTorque(),))
    for seed in range(5):
        q = Rotation.random(random_state=seed)
        torque = rng.normal(size=3)
        body = q.inv().apply(torque)
        np.testing.assert_allclose(InertialTorque().torque(0.0, tuple(q.as_quat()),
                                                           Inputs(torque_inertial=torque)),
                                   body, rtol=4e-16 * 4, atol=1e-15)
        # A stage quaternion off the unit sphere rotates as its direction does.
        scaled = tuple(1.3 * q.as_quat())
        np.testing.assert_allclose(InertialTorque().torque(0.0, scaled,
                                                           Inputs(torque_inertial=torque)),
                                   body, rtol=4e-16 * 4, atol=1e-15)
        state = tuple(q.as_quat()) + tuple(rng.normal(size=3))
        np.testing.assert_allclose(
            model.derivative(0.0, state, Inputs(torque_inertial=tuple(torque))),
            derivative([4.0, 7.0, 9.0], state, body), rtol=0, atol=1e-14)


class FreeRotor:
    """A toy effector: one rotor of spin inertia J about the unit axis g, speed W rel. body."""

    size = 1

    def __init__(self, spin_inertia, motor_torque, axis=(0.0, 0.0, 1.0)):
        self.spin_inertia = spin_inertia
        self.motor_torque = motor_torque
        self.axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
        self.free_inertia = spin_inertia * np.outer(self.axis, self.axis)

    def momentum(self, own):
        return tuple(self.spin_inertia * own[0] * g for g in self.axis)

    def energy(self, w, own):
        along = sum(g * v for g, v in zip(self.axis, w))
        return self.spin_inertia * own[0] * (along + 0.5 * own[0])

    def exchange(self, t, own, inputs):
        return tuple(-self.motor_torque * g for g in self.axis) + (None,)

    def rates(self, own, detail, ax, ay, az):
        along = sum(g * a for g, a in zip(self.axis, (ax, ay, az)))
        return (self.motor_torque / self.spin_inertia - along,)


def test_an_effector_adds_state_and_momentum():
    # A rotor spun up from rest about a principal axis: the body counter-rotates so that the
    # total momentum stays zero, (I_z - J) w + J (w + W) = 0, and the rotor's absolute
    # acceleration is u / J.
    inertia, spin, motor = [4.0, 7.0, 9.0], 0.5, 0.2
    model = AttitudeModel(inertia, effectors=(FreeRotor(spin, motor),))
    assert model.size == 8
    state = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    got = model.derivative(0.0, state, Inputs())
    # (I - J e_z e_z^T) dw = -u e_z -> dw_z = -u / (I_z - J); dW = u / J - dw_z.
    np.testing.assert_allclose(got[4:], [0.0, 0.0, -motor / 8.5, motor / spin + motor / 8.5],
                               rtol=1e-15, atol=0)
    spinning = (0.0, 0.0, 0.0, 1.0, 0.1, 0.0, 0.2, 3.0)
    np.testing.assert_allclose(model.angular_momentum_body(spinning), (0.4, 0.0, 1.8 + 1.5))
    np.testing.assert_allclose(model.effector_momentum_body(spinning), (0.0, 0.0, 1.5))
    # T = 1/2 (4 0.01 + 9 0.04) + J W (w_z + W / 2) = 0.2 + 0.5 * 3 * 1.7
    assert model.kinetic_energy(spinning) == pytest.approx(0.2 + 2.55, rel=1e-15)


def test_an_effector_on_a_skew_axis_follows_the_gyrostat_equations():
    # Truth by numpy: H = I w + J W g, (I - J g g^T) dw = -u g - w x H, dW = u / J - g.dw.
    tensor, _ = rotated_tensor([4.0, 7.0, 9.0], 6)
    rotor = FreeRotor(0.3, 0.15, axis=(0.3, -0.5, 0.8))
    model = AttitudeModel(tensor.ravel(), effectors=(rotor,))
    w, speed = np.array([0.2, -0.4, 0.3]), 12.0
    state = (0.1, 0.2, -0.3, 0.9) + tuple(w) + (speed,)
    g, spin = rotor.axis, rotor.spin_inertia
    momentum = tensor @ w + spin * speed * g
    acceleration = np.linalg.solve(tensor - spin * np.outer(g, g),
                                   -rotor.motor_torque * g - np.cross(w, momentum))
    got = model.derivative(0.0, state, Inputs())
    np.testing.assert_allclose(got[4:7], acceleration, rtol=1e-14, atol=1e-15)
    assert got[7] == pytest.approx(rotor.motor_torque / spin - g @ acceleration, rel=1e-14)
    np.testing.assert_allclose(model.angular_momentum_body(state), momentum, rtol=1e-15)


def test_effectors_that_take_more_inertia_than_the_body_has_are_refused():
    with pytest.raises(InertiaError, match='eigenvalue'):
        AttitudeModel([4.0, 7.0, 9.0], effectors=(FreeRotor(9.0, 0.0),))


# -- invariants ---------------------------------------------------------------------------------

def test_invariants_by_hand_and_batch():
    model = AttitudeModel([2, 1, 0, 1, 2, 0, 0, 0, 3])
    identity = (0.0, 0.0, 0.0, 1.0)
    assert model.kinetic_energy(identity + (1.0, 0.0, 0.0)) == pytest.approx(1.0)  # 1/2 * 2
    np.testing.assert_allclose(model.angular_momentum_body(identity + (1.0, 0.0, 0.0)),
                               [2, 1, 0])
    # 90 deg about z maps body (2, 1, 0) to inertial (-1, 2, 0).
    q = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))
    np.testing.assert_allclose(model.angular_momentum_inertial(q + (1.0, 0.0, 0.0)), [-1, 2, 0],
                               atol=1e-15)
    omegas = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 2.0]])
    states = np.column_stack([np.tile(q, (3, 1)), omegas])
    np.testing.assert_allclose(model.kinetic_energy(states), [1.0, 1.0, 6.0])
    momentum = model.angular_momentum_inertial(states)
    assert momentum.shape == (3, 3)
    for row, state in zip(momentum, states):
        np.testing.assert_allclose(row, model.angular_momentum_inertial(tuple(state)),
                                   rtol=0, atol=1e-15)
    assert model.effector_momentum_body(states).shape == (3, 3)
    assert not np.any(model.effector_momentum_body(states))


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


def test_diagonal_tensor_keeps_coordinate_axes_and_orders_ascending():
    inertia = Inertia.from_values([4, 7, 9])
    np.testing.assert_array_equal(inertia.principal_axes, np.eye(3))
    np.testing.assert_array_equal(inertia.tensor, np.diag([4.0, 7.0, 9.0]))
    swapped = Inertia.from_values([9, 7, 4])
    np.testing.assert_array_equal(swapped.principal_moments, [4, 7, 9])
    axes = swapped.principal_axes
    assert np.linalg.det(axes) == 1.0
    np.testing.assert_array_equal(np.abs(axes), [[0, 0, 1], [0, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(axes @ np.diag([4.0, 7, 9]) @ axes.T, swapped.tensor)
    # Nine values that happen to be diagonal keep the coordinate axes too.
    np.testing.assert_array_equal(Inertia.from_values(np.diag([4.0, 7, 9]).ravel())
                                  .principal_axes, np.eye(3))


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
