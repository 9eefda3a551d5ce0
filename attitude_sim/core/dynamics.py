# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Rigid-body attitude dynamics: the inertia tensor, the equations of motion and their invariants.

Conventions
-----------
- State ``x = (qx, qy, qz, qw, wx, wy, wz, s...)``, a tuple of Python floats: ``q`` is the body
  frame's orientation in the inertial frame, ROS order ``(x, y, z, w)``, Hamilton product, so
  that ``v_I = R(q) v_B``; ``w`` (omega) is the angular velocity of the body relative to the
  inertial frame, in body axes, rad/s; ``s`` are the states of the internal-momentum effectors,
  in the order the model lists them (see :class:`AttitudeModel`).
- Kinematics: ``dq/dt = 1/2 q ⊗ (w, 0)`` (body rates act on the right).
- Euler's equations with the full symmetric tensor, body axes::

      (I - sum_e L_e) dw/dt = M - w × H - sum_e tau_e,     H = I w + sum_e h_e

  ``I`` (kg m^2, about the centre of mass, body axes) is the whole spacecraft's inertia with
  every effector locked to the body; effector ``e`` adds ``h_e``, its angular momentum relative
  to the body (N m s), ``L_e``, the part of ``I`` that can turn relative to the body (for
  reaction wheels ``sum J g g^T``), and ``tau_e``, the torque the body applies to it (the body
  feels ``-tau_e``). Without effectors: ``I dw/dt = M - w × (I w)``.
- ``M`` (N m, body axes) is the commanded body torque plus the sum of the model's torque terms,
  each evaluated at the stage's time, attitude and rates.
- Invariants of torque-free motion: kinetic energy ``T = 1/2 w·I w + sum_e T_e`` (J) and
  inertial angular momentum ``H_I = R(q) H`` (N m s).

The model
---------
:class:`AttitudeModel` is the one derivative ``f(t, x, inputs)``; the integrators of
:mod:`attitude_sim.core.integrators` only combine its evaluations. It is composed of

- *torque terms*: objects with ``torque(t, state, inputs) -> (mx, my, mz)``, body axes, N m
  (:mod:`attitude_sim.core.torques`: the inertial-frame torque command, ...), summed;
- *effectors*: objects with internal momentum and states of their own (``size``,
  ``free_inertia``, ``exchange``, ``rates``, ``momentum``, ``energy``; see
  :class:`AttitudeModel`).

A new physical effect is one such object, tested on its own, passed to the model.
"""

from attitude_sim.core.integrators import UnitQuaternionBlock
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import _rotate_kernel, multiply_kernel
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

    """

    __slots__ = ('tensor', 'inverse', 'principal_moments', 'principal_axes',
                 'body_to_principal')

    def __init__(self, tensor, inverse, moments, axes):
        """Store already validated arrays; use :meth:`from_values` instead."""
        setter = super().__setattr__
        setter('tensor', _read_only(tensor))
        setter('inverse', _read_only(inverse))
        setter('principal_moments', _read_only(moments))
        setter('principal_axes', _read_only(axes))
        setter('body_to_principal', _read_only(np.transpose(axes)))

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
        return cls(tensor, np.linalg.inv(tensor), moments, axes)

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
        return cls(np.diag(diagonal), np.diag(1.0 / diagonal), diagonal[order], axes)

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


def symmetric_product(elements, x, y, z):
    """
    Return ``S v`` for the symmetric ``S`` given by its upper triangle.

    Parameters
    ----------
    elements : tuple of 6 float
        ``(Sxx, Sxy, Sxz, Syy, Syz, Szz)``.
    x, y, z : float or ndarray
        Components of ``v`` (floats, or numpy columns of a batch).

    Returns
    -------
    tuple of 3
        The components of ``S v``.

    """
    sxx, sxy, sxz, syy, syz, szz = elements
    return (sxx * x + sxy * y + sxz * z, sxy * x + syy * y + syz * z,
            sxz * x + syz * y + szz * z)


def upper_triangle(tensor):
    """Return ``(Sxx, Sxy, Sxz, Syy, Syz, Szz)`` of a symmetric ``(3, 3)`` tensor, as floats."""
    return tuple(float(tensor[i][j]) for i, j in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)))


class Inputs:
    """
    The commands a step holds constant (zero-order hold); the model's terms read them.

    Attributes
    ----------
    torque : tuple of 3 float
        Commanded torque in body axes, N m.
    torque_inertial : tuple of 3 float
        Commanded torque in inertial axes, N m (read by
        :class:`~attitude_sim.core.torques.InertialTorque`).
    wheel_torques : tuple of float
        Commanded motor torque per reaction wheel, N m (read by
        :class:`~attitude_sim.core.wheels.ReactionWheels`).
    dipole : tuple of 3 float
        Magnetic dipole, A m^2, body axes, after saturation and with the residual (read by
        :class:`~attitude_sim.core.torques.MagneticTorque`).

    """

    __slots__ = ('torque', 'torque_inertial', 'wheel_torques', 'dipole')

    def __init__(self, torque=(0.0, 0.0, 0.0), torque_inertial=(0.0, 0.0, 0.0), wheel_torques=(),
                 dipole=(0.0, 0.0, 0.0)):
        self.torque = tuple(torque)
        self.torque_inertial = tuple(torque_inertial)
        self.wheel_torques = tuple(wheel_torques)
        self.dipole = tuple(dipole)


class AttitudeModel:
    """
    The attitude equations of motion, composed of torque terms and effectors.

    Parameters
    ----------
    inertia : Inertia or sequence of float
        The spacecraft's inertia with every effector locked, kg m^2, body axes.
    torques : sequence, optional
        Torque terms: ``torque(t, state, inputs)`` returns a body torque ``(mx, my, mz)``, N m.
    effectors : sequence, optional
        Internal-momentum effectors, each with

        - ``size``: number of state entries it owns (they follow the rates, in this order);
        - ``free_inertia``: ``(3, 3)`` array, the part of ``inertia`` that turns relative to
          the body (``L_e``), kg m^2;
        - ``momentum(own) -> (hx, hy, hz)``: its angular momentum relative to the body (N m s,
          body axes) given its own state entries ``own`` (a tuple; floats or numpy columns);
        - ``exchange(t, own, inputs) -> (tx, ty, tz, detail)``: the torque it applies to the
          body (N m, ``-tau_e``) and anything ``rates`` needs;
        - ``rates(own, detail, ax, ay, az)``: the derivative of its entries given the body's
          angular acceleration ``(ax, ay, az)``, rad/s^2;
        - ``energy(w, own)``: its share of the kinetic energy, J (floats or numpy columns).

    Raises
    ------
    InertiaError
        For invalid inertia values, or effectors whose free inertia leaves ``I - sum L_e`` not
        positive definite.

    Attributes
    ----------
    inertia : Inertia
    torques, effectors : tuple
    size : int
        Floats in the state: 7 plus the effectors' entries.
    manifold : UnitQuaternionBlock
        The quaternion block at offset 0 (for the integrators).

    """

    def __init__(self, inertia, torques=(), effectors=()):
        self.inertia = _as_inertia(inertia)
        self.torques = tuple(torques)
        self.effectors = tuple(effectors)
        self.manifold = UnitQuaternionBlock(0)
        self._inertia_elements = upper_triangle(self.inertia.tensor)
        rate_tensor = self.inertia.tensor - sum(
            (np.asarray(effector.free_inertia, dtype=float) for effector in self.effectors),
            np.zeros((3, 3)))
        smallest = float(np.linalg.eigvalsh(rate_tensor)[0])
        if not smallest > 0.0:
            raise InertiaError(
                'the effectors turn %.6g kg m^2 or more of the inertia about some axis than the '
                'spacecraft has: I - sum L_e has eigenvalue %.6g' % (
                    float(np.linalg.eigvalsh(self.inertia.tensor)[0]) - smallest, smallest))
        self._rate_inverse_elements = upper_triangle(np.linalg.inv(rate_tensor))
        self._slices = []
        start = 7
        for effector in self.effectors:
            self._slices.append((effector, start, start + effector.size))
            start += effector.size
        self.size = start
        # The calls of every evaluation, bound once (attribute look-ups cost as much as the
        # arithmetic of a term).
        self._torque_calls = tuple(term.torque for term in self.torques)
        self._effector_calls = tuple((effector.momentum, effector.exchange, effector.rates,
                                      start, stop) for effector, start, stop in self._slices)

    def with_torques(self, *torques):
        """Return the same model with more torque terms (the effectors are shared)."""
        return AttitudeModel(self.inertia, self.torques + torques, self.effectors)

    def derivative(self, t, state, inputs):
        """
        Return the time derivative of ``state`` at ``t``: kinematics and Euler's equations.

        Parameters
        ----------
        t : float
            Time, s (the torque terms may depend on it).
        state : tuple of float
            ``size`` floats; the quaternion is used as given (not normalised), as an
            integrator's stage values require.
        inputs : Inputs
            The held commands.

        Returns
        -------
        tuple of float
            ``(dq/dt, dw/dt, ds/dt)``: 1/s, rad/s^2, then the effectors' derivatives.

        """
        qx, qy, qz, qw, wx, wy, wz = state[:7]
        mx, my, mz = inputs.torque
        for torque in self._torque_calls:
            tx, ty, tz = torque(t, state, inputs)
            mx += tx
            my += ty
            mz += tz
        hx, hy, hz = symmetric_product(self._inertia_elements, wx, wy, wz)
        if self._effector_calls:
            exchanges = ()
            for momentum, exchange, rates, start, stop in self._effector_calls:
                own = state[start:stop]
                ehx, ehy, ehz = momentum(own)
                etx, ety, etz, detail = exchange(t, own, inputs)
                hx += ehx
                hy += ehy
                hz += ehz
                mx += etx
                my += ety
                mz += etz
                exchanges += ((rates, own, detail),)
        ax, ay, az = symmetric_product(self._rate_inverse_elements, mx - (wy * hz - wz * hy),
                                       my - (wz * hx - wx * hz), mz - (wx * hy - wy * hx))
        derivative = multiply_kernel(MATH, qx, qy, qz, qw, 0.5 * wx, 0.5 * wy, 0.5 * wz,
                                     0.0) + (ax, ay, az)
        if self._effector_calls:
            for rates, own, detail in exchanges:
                derivative += rates(own, detail, ax, ay, az)
        return derivative

    # -- invariants: one state (a tuple of floats) or a batch (an (N, size) array) --------------
    def angular_momentum_body(self, state):
        """
        Return the total angular momentum in body axes ``H = I w + sum_e h_e``, N m s.

        A tuple of 3 floats for one state, an ``(N, 3)`` array for a batch.
        """
        components, count = _components(state)
        return _result(self._momentum(components), count)

    def angular_momentum_inertial(self, state):
        """Return ``H_I = R(q) H`` (constant when no external torque acts), N m s."""
        components, count = _components(state)
        qx, qy, qz, qw = components[:4]
        return _result(_rotate_kernel(MATH, qx, qy, qz, qw, *self._momentum(components)), count)

    def effector_momentum_body(self, state):
        """Return the effectors' share ``sum_e h_e`` of :meth:`angular_momentum_body`."""
        components, count = _components(state)
        return _result(self._effector_momentum(components), count)

    def kinetic_energy(self, state):
        """Return ``T = 1/2 w·I w + sum_e T_e``, J (a float, or an ``(N,)`` array)."""
        components, _ = _components(state)
        wx, wy, wz = components[4:7]
        hx, hy, hz = symmetric_product(self._inertia_elements, wx, wy, wz)
        energy = 0.5 * (wx * hx + wy * hy + wz * hz)
        for effector, start, stop in self._slices:
            energy = energy + effector.energy((wx, wy, wz), components[start:stop])
        return energy

    def _effector_momentum(self, components):
        hx = hy = hz = 0.0
        for effector, start, stop in self._slices:
            ehx, ehy, ehz = effector.momentum(components[start:stop])
            hx, hy, hz = hx + ehx, hy + ehy, hz + ehz
        return hx, hy, hz

    def _momentum(self, components):
        hx, hy, hz = symmetric_product(self._inertia_elements, *components[4:7])
        ehx, ehy, ehz = self._effector_momentum(components)
        return hx + ehx, hy + ehy, hz + ehz

    def __repr__(self):
        """Return ``AttitudeModel(Inertia..., torques=..., effectors=...)``."""
        return 'AttitudeModel(%r, torques=%r, effectors=%r)' % (
            self.inertia, self.torques, self.effectors)


def _components(state):
    """``(components, count)``: one state's floats (count None), or an (N, n) batch's columns."""
    if isinstance(state, tuple):
        return state, None
    array = np.asarray(state, dtype=float)
    if array.ndim == 1:
        return tuple(array.tolist()), None
    return tuple(array.T), array.shape[0]


def _result(values, count):
    if count is not None:
        return np.stack([np.broadcast_to(value, (count,)) for value in values], axis=-1)
    return tuple(values)
