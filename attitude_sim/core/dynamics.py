# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Rigid-body attitude dynamics: the inertia tensor, the state derivative and its invariants.

Conventions (those of ``docs/interface.md``)
---------------------------------------
- State vector ``x = (qx, qy, qz, qw, wx, wy, wz)``, shape ``(7,)`` (or ``(..., 7)`` for a batch):
  ``q`` is the body frame's orientation in the inertial frame, ROS order ``(x, y, z, w)``,
  Hamilton product, so that ``v_I = R(q) v_B``; ``w`` (omega) is the angular velocity of the body
  relative to the inertial frame, in body axes, rad/s.
- Kinematics: ``dq/dt = 1/2 q ⊗ (w, 0)`` (body rates act on the right).
- Euler's equations with the full symmetric tensor, body axes: ``I dw/dt = M - w × (I w)``,
  ``M`` the external torque in body axes, N m.
- Invariants of torque-free motion: kinetic energy ``T = 1/2 w·I w`` (J) and inertial angular
  momentum ``H_I = R(q) I w`` (N m s).
- Inertia in kg m^2, about the centre of mass, in body axes.

The numpy functions here are the reference model (batch friendly); the integrators' hot path in
:mod:`attitude_sim.core.integrators` evaluates the same equations on plain floats.

"""

from attitude_sim.core.rotations import quaternion_rotate_vector
import numpy as np

#: Largest accepted ``max|I - I^T|``, relative to ``max|I|``. Tensors typed from a CAD report
#: carry 6 to 10 significant digits; anything above this is a transcription error, not rounding.
SYMMETRY_TOLERANCE = 1e-9

#: Slack of the triangle inequality ``Ia + Ib >= Ic``, relative to the largest moment. The flat
#: plate (``I1 + I2 = I3``) sits exactly on the boundary and an eigen-decomposition of a rotated
#: plate's tensor misses it by a few ulp; 1e-9 forgives that and nothing physical.
TRIANGLE_TOLERANCE = 1e-9


class InertiaError(ValueError):
    """An inertia tensor that is malformed, asymmetric, not positive definite or unrealizable."""


def _read_only(array):
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


class Inertia:
    """
    An immutable, validated rigid-body inertia tensor (kg m^2) in body axes.

    Build it with :meth:`from_values`. All array attributes are read-only.

    Attributes
    ----------
    tensor : ndarray, shape (3, 3)
        The symmetric inertia tensor ``I`` in body axes (the symmetrised input), kg m^2.
    inverse : ndarray, shape (3, 3)
        ``I^-1``, 1/(kg m^2).
    principal_moments : ndarray, shape (3,)
        Principal moments ``I1 <= I2 <= I3`` (ascending), kg m^2.
    principal_axes : ndarray, shape (3, 3)
        Column ``k`` is the unit principal axis of ``principal_moments[k]`` in body axes; the
        columns form a right-handed frame (determinant +1). For a diagonal tensor the columns are
        (signed) coordinate axes exactly. Otherwise each of the first two columns has its largest
        component positive and the third is their cross product.
    body_to_principal : ndarray, shape (3, 3)
        ``A = principal_axes.T``: maps body-axis components to principal-axis components,
        ``v_P = A v_B``, and ``A I A^T = diag(principal_moments)``.
    is_diagonal : bool
        True when every off-diagonal element is exactly zero (principal axes = body axes, up to
        ordering): then Euler's equations are evaluated in their principal-axis form.

    """

    __slots__ = ('tensor', 'inverse', 'principal_moments', 'principal_axes',
                 'body_to_principal', 'is_diagonal')

    def __init__(self, tensor, inverse, moments, axes, is_diagonal):
        """Store already validated arrays; use :meth:`from_values` instead."""
        setter = super().__setattr__
        setter('tensor', _read_only(tensor))
        setter('inverse', _read_only(inverse))
        setter('principal_moments', _read_only(moments))
        setter('principal_axes', _read_only(axes))
        setter('body_to_principal', _read_only(np.transpose(axes)))
        setter('is_diagonal', bool(is_diagonal))

    def __setattr__(self, name, value):
        """Refuse every assignment: an Inertia is immutable."""
        raise AttributeError('Inertia is immutable')

    def __delattr__(self, name):
        """Refuse every deletion: an Inertia is immutable."""
        raise AttributeError('Inertia is immutable')

    def __repr__(self):
        """Return ``Inertia.from_values([...])`` with the 9 row-major elements."""
        return 'Inertia.from_values(%r)' % (self.tensor.ravel().tolist(),)

    def __eq__(self, other):
        """Compare tensors exactly."""
        if not isinstance(other, Inertia):
            return NotImplemented
        return bool(np.array_equal(self.tensor, other.tensor))

    def __hash__(self):
        """Hash the tensor's elements."""
        return hash(tuple(self.tensor.ravel().tolist()))

    @classmethod
    def from_values(cls, values):
        """
        Validate and build an inertia tensor.

        Parameters
        ----------
        values : sequence of float
            Either 3 principal moments ``(Ixx, Iyy, Izz)`` (a diagonal tensor), or 9 elements of
            the full tensor in row-major order (a ``(3, 3)`` array is accepted too), kg m^2.

        Returns
        -------
        Inertia

        Raises
        ------
        InertiaError
            With a message naming the failed check and by how much: wrong count or non-numeric
            input, non-finite elements, asymmetry beyond :data:`SYMMETRY_TOLERANCE`, a tensor
            that is not positive definite, or a violated triangle inequality (beyond
            :data:`TRIANGLE_TOLERANCE`).

        """
        try:
            flat = np.array(values, dtype=float).ravel()
        except (TypeError, ValueError) as error:
            raise InertiaError('inertia must be 3 or 9 numbers, kg m^2: %s' % error) from None
        if flat.size not in (3, 9):
            raise InertiaError(
                'inertia must have 3 (principal moments) or 9 (row-major 3x3) elements, '
                'got %d' % flat.size)
        if not np.all(np.isfinite(flat)):
            raise InertiaError('inertia elements must be finite, got %s' % flat.tolist())
        if flat.size == 3:
            return cls._from_diagonal(flat, ('Ixx', 'Iyy', 'Izz'))
        given = flat.reshape(3, 3)
        scale = float(np.max(np.abs(given)))
        skew = np.abs(given - given.T)
        i, j = np.unravel_index(int(np.argmax(skew)), skew.shape)
        if skew[i, j] > SYMMETRY_TOLERANCE * scale:
            raise InertiaError(
                'inertia tensor is not symmetric: I[%d][%d] = %r but I[%d][%d] = %r, they differ '
                'by %.3g kg m^2 (%.3g relative to the largest element; tolerance %.0e)'
                % (i, j, float(given[i, j]), j, i, float(given[j, i]), float(skew[i, j]),
                   float(skew[i, j]) / scale, SYMMETRY_TOLERANCE))
        tensor = 0.5 * (given + given.T)
        if not np.any(tensor - np.diag(np.diag(tensor))):
            return cls._from_diagonal(np.diag(tensor).copy(), ('Ixx', 'Iyy', 'Izz'))
        moments, vectors = np.linalg.eigh(tensor)
        if moments[0] <= 0.0:
            raise InertiaError(
                'inertia tensor is not positive definite: its eigenvalues are %s kg m^2'
                % ', '.join('%.6g' % m for m in moments))
        _check_triangle(moments, ('I1', 'I2', 'I3'), ' (principal moments, ascending)')
        axes = np.empty((3, 3))
        for k in range(2):
            axis = vectors[:, k]
            axes[:, k] = axis if axis[np.argmax(np.abs(axis))] > 0.0 else 0.0 - axis
        axes[:, 2] = np.cross(axes[:, 0], axes[:, 1])
        return cls(tensor, np.linalg.inv(tensor), moments, axes, False)

    @classmethod
    def _from_diagonal(cls, diagonal, labels):
        for label, value in zip(labels, diagonal):
            if not value > 0.0:
                raise InertiaError(
                    'inertia is not positive definite: principal moment %s = %.6g kg m^2 must be '
                    '> 0' % (label, value))
        _check_triangle(diagonal, labels, '')
        # A stable sort keeps equal moments in body order, so diag(a, a, b) has identity axes.
        order = np.argsort(diagonal, kind='stable')
        axes = np.eye(3)[:, order]
        if np.linalg.det(axes) < 0.0:
            axes[:, 2] = 0.0 - axes[:, 2]  # 0.0 - x, not -x: no negative zeros in the matrix
        return cls(np.diag(diagonal), np.diag(1.0 / diagonal), diagonal[order], axes, True)

    def __reduce__(self):
        """Pickle as the constructor call on the tensor (slots with a frozen setattr)."""
        return (Inertia.from_values, (self.tensor.ravel().tolist(),))


def _check_triangle(moments, labels, note):
    """Raise if some ``Ia + Ib < Ic`` beyond the tolerance (a body no mass distribution has)."""
    largest = float(np.max(moments))
    for c in range(3):
        a, b = [k for k in range(3) if k != c]
        excess = float(moments[a] + moments[b] - moments[c])
        if excess < -TRIANGLE_TOLERANCE * largest:
            raise InertiaError(
                'inertia is not physically realizable: triangle inequality %s + %s >= %s%s fails: '
                '%.6g + %.6g = %.6g < %.6g, short by %.3g kg m^2 (%.3g relative; tolerance %.0e)'
                % (labels[a], labels[b], labels[c], note, moments[a], moments[b],
                   moments[a] + moments[b], moments[c], -excess, -excess / largest,
                   TRIANGLE_TOLERANCE))


def _as_inertia(inertia):
    return inertia if isinstance(inertia, Inertia) else Inertia.from_values(inertia)


def state_derivative(t, state, torque_body, inertia):
    """
    Time derivative of the attitude state: quaternion kinematics and Euler's equations.

    Parameters
    ----------
    t : float
        Time, s (unused: the model is autonomous; kept for the ``f(t, y)`` signature of ODE
        solvers).
    state : array_like, shape (7,) or (..., 7)
        ``(qx, qy, qz, qw, wx, wy, wz)``; rad/s for the rates. The quaternion is used as given
        (not normalised), as an integrator's stage values require.
    torque_body : array_like, shape (3,) or (..., 3)
        External torque in body axes, N m (broadcast against ``state``).
    inertia : Inertia or sequence of float
        The inertia tensor (an :class:`Inertia`, or values for :meth:`Inertia.from_values`).

    Returns
    -------
    ndarray, shape (7,) or (..., 7)
        ``(dq/dt, dw/dt)``: 1/s and rad/s^2.

    Notes
    -----
    A diagonal tensor uses the principal-axis form
    ``I1 dw1/dt = M1 + (I2 - I3) w2 w3`` (and cyclic); otherwise ``dw/dt = I^-1 (M - w × I w)``.
    Both give the same result to rounding for the same tensor.

    """
    inertia = _as_inertia(inertia)
    state = np.asarray(state, dtype=float)
    torque = np.asarray(torque_body, dtype=float)
    q = state[..., :4]
    w = state[..., 4:]
    x, y, z, s = np.moveaxis(q, -1, 0)
    wx, wy, wz = np.moveaxis(w, -1, 0)
    dq = 0.5 * np.stack([s * wx + y * wz - z * wy,
                         s * wy + z * wx - x * wz,
                         s * wz + x * wy - y * wx,
                         -(x * wx + y * wy + z * wz)], axis=-1)
    if inertia.is_diagonal:
        i1, i2, i3 = np.diag(inertia.tensor)
        mx, my, mz = np.moveaxis(np.broadcast_to(torque, w.shape), -1, 0)
        dw = np.stack([(mx + (i2 - i3) * wy * wz) / i1,
                       (my + (i3 - i1) * wz * wx) / i2,
                       (mz + (i1 - i2) * wx * wy) / i3], axis=-1)
    else:
        h = w @ inertia.tensor.T
        dw = (torque - np.cross(w, h)) @ inertia.inverse.T
    return np.concatenate([dq, dw], axis=-1)


def kinetic_energy(omega, inertia):
    """
    Rotational kinetic energy ``T = 1/2 w·I w``.

    Parameters
    ----------
    omega : array_like, shape (3,) or (..., 3)
        Body rates in body axes, rad/s.
    inertia : Inertia or sequence of float
        The body's inertia tensor, kg m^2.

    Returns
    -------
    float or ndarray, shape (...)
        J.

    """
    inertia = _as_inertia(inertia)
    omega = np.asarray(omega, dtype=float)
    return 0.5 * np.einsum('...i,ij,...j->...', omega, inertia.tensor, omega)


def angular_momentum_body(omega, inertia):
    """
    Angular momentum in body axes ``H_B = I w``.

    Parameters
    ----------
    omega : array_like, shape (3,) or (..., 3)
        Body rates in body axes, rad/s.
    inertia : Inertia or sequence of float
        The body's inertia tensor, kg m^2.

    Returns
    -------
    ndarray, shape (3,) or (..., 3)
        N m s.

    """
    inertia = _as_inertia(inertia)
    return np.asarray(omega, dtype=float) @ inertia.tensor.T


def angular_momentum_inertial(q, omega, inertia):
    """
    Angular momentum in inertial axes ``H_I = R(q) I w``, constant when no torque acts.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Attitude ``(x, y, z, w)`` (body in inertial; normalised before use).
    omega : array_like, shape (3,) or (N, 3)
        Body rates in body axes, rad/s.
    inertia : Inertia or sequence of float
        The body's inertia tensor, kg m^2.

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        N m s.

    """
    # quaternion_rotate_vector normalises q (and refuses a zero or non-finite one).
    return quaternion_rotate_vector(q, angular_momentum_body(omega, inertia))


def principal_axis_rates(omega, inertia):
    """
    Body rates in principal axes, ``w_P = A w_B`` with ``A = inertia.body_to_principal``.

    Parameters
    ----------
    omega : array_like, shape (3,) or (..., 3)
        Rates in body axes, rad/s.
    inertia : Inertia or sequence of float
        The body's inertia tensor, kg m^2.

    Returns
    -------
    ndarray, shape (3,) or (..., 3)
        Rates in principal axes (ascending moments), rad/s.

    """
    return np.asarray(omega, dtype=float) @ _as_inertia(inertia).principal_axes
