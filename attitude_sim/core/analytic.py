# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form torque-free rigid-body motion: the truth the integrators are tested against.

Conventions are those of :mod:`attitude_sim.core.dynamics`: quaternions ``(x, y, z, w)``, Hamilton,
body orientation in inertial axes (``v_I = R(q) v_B``); body rates ``w`` in body axes, rad/s;
inertia in body axes, kg m^2. Times in s, relative to the initial state (``t = 0``); any real
``t`` (also negative, unordered) is accepted.

Contents
--------
- :func:`axisymmetric_solution`: two equal principal moments; body rates and attitude in closed
  form (a rotation about the fixed inertial angular momentum composed with a rotation about the
  body's symmetry axis).
- :func:`asymmetric_solution` -> :class:`EllipticSolution`: three distinct moments; body rates by
  Jacobi elliptic functions (``scipy.special.ellipj``) in both regimes, and the attitude from
  conservation of ``H_I`` plus a one-dimensional quadrature for the precession angle (composite
  Gauss-Legendre, accurate to rounding).
- :func:`intermediate_axis_flip_period`: the Dzhanibekov flip interval ``2 K(m) / lambda``.

Parameterisation of the elliptic solution (Landau & Lifshitz, Mechanics, section 37)
-------------------------------------------------------------------------------------
In principal axes with ``I1 < I2 < I3`` (``Inertia.principal_axes``, a right-handed frame), with
``2T = sum Ii wi^2`` and ``H^2 = sum Ii^2 wi^2``, and the non-negative combinations
``D1 = H^2 - 2T I1``, ``D3 = 2T I3 - H^2``, ``D2 = H^2 - 2T I2``:

- ``D2 > 0``, rotation about the major axis (``I3``; ``w3`` keeps its sign ``s``)::

      w1 = A1 cn(u), w2 = s A2 sn(u), w3 = s A3 dn(u)
      A1^2 = D3 / (I1 (I3 - I1)), A2^2 = D3 / (I2 (I3 - I2)), A3^2 = D1 / (I3 (I3 - I1))
      lambda^2 = (I3 - I2) D1 / (I1 I2 I3), m = (I2 - I1) D3 / ((I3 - I2) D1)

- ``D2 < 0``, rotation about the minor axis (``I1``; ``w1`` keeps its sign ``s``)::

      w1 = s A1 dn(u), w2 = s A2 sn(u), w3 = A3 cn(u)
      A1^2 = D3 / (I1 (I3 - I1)), A2^2 = D1 / (I2 (I2 - I1)), A3^2 = D1 / (I3 (I3 - I1))
      lambda^2 = (I2 - I1) D3 / (I1 I2 I3), m = (I3 - I2) D1 / ((I2 - I1) D3)

with ``u = lambda t + u0`` and parameter ``m = k^2`` in ``[0, 1]``. The phase ``u0 = F(phi0 | m)``
comes from the initial rates: ``phi0 = atan2(s w2(0) / A2, w1(0) / A1)`` (major) or
``atan2(s w2(0) / A2, w3(0) / A3)`` (minor), so any initial condition is reproduced, not only the
textbook one with ``w2(0) = 0``. ``D2 = 0`` (the separatrix, ``m = 1``) uses the major-axis form;
a pure spin about the intermediate axis is the (unstable) equilibrium and stays constant.
The rates repeat with period ``4 K(m) / lambda``; the intermediate-axis rate ``w2 ~ sn(u)``
changes sign every ``2 K(m) / lambda`` (the flip interval). Differences such as ``D3`` are
formed from non-negative terms (``D3 = I1 (I3 - I1) w1^2 + I2 (I3 - I2) w2^2``), not as
``2T I3 - H^2``, so a near-pure spin keeps its digits.

"""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.rotations import (quaternion_conjugate, quaternion_multiply,
                                         quaternion_rotate_vector, rotation_vector_to_quaternion)
import numpy as np
from scipy.special import ellipj, ellipk, ellipkinc

#: Two principal moments closer than this (relative) make a body axisymmetric.
AXISYMMETRY_TOLERANCE = 1e-12

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(20)


def _inertia(inertia):
    return inertia if isinstance(inertia, Inertia) else Inertia.from_values(inertia)


def _times(t):
    t = np.asarray(t, dtype=float)
    return t.reshape(-1), t.ndim == 0


def axisymmetric_solution(t, q0, omega0, inertia):
    """
    Torque-free motion of an axisymmetric body, in closed form.

    With symmetry axis ``a`` (body axes), axial moment ``Ia``, transverse moment ``It`` and
    ``H_I = R(q0) I w0``::

        q(t) = exp(t H_I / (2 It)) ⊗ q0 ⊗ exp(nu t a / 2),  nu = (1 - Ia / It) (a · w0)
        w(t) = rotation of w0 about a by the angle -nu t

    where ``exp(v / 2)`` is the unit quaternion of the rotation vector ``v``. The body rates cone
    about ``a`` at ``lambda = (Ia - It) / It (a · w0)``; ``H_I`` is fixed.

    Parameters
    ----------
    t : float or array_like, shape (N,)
        Times, s.
    q0 : array_like, shape (4,)
        Initial attitude ``(x, y, z, w)`` (normalised here).
    omega0 : array_like, shape (3,)
        Initial body rates, rad/s.
    inertia : Inertia or sequence of float
        Two principal moments equal within :data:`AXISYMMETRY_TOLERANCE` (a sphere also works).

    Returns
    -------
    q : ndarray, shape (N, 4) or (4,)
        Attitude at ``t``.
    omega : ndarray, shape (N, 3) or (3,)
        Body rates at ``t``, rad/s.

    Raises
    ------
    ValueError
        If no two principal moments are equal.

    """
    inertia = _inertia(inertia)
    times, scalar = _times(t)
    moments = inertia.principal_moments
    q0 = np.asarray(q0, dtype=float)
    q0 = q0 / np.linalg.norm(q0)
    omega0 = np.asarray(omega0, dtype=float)
    close = [abs(moments[j] - moments[i]) <= AXISYMMETRY_TOLERANCE * moments[2]
             for i, j in ((0, 1), (1, 2))]
    if close[0]:
        axial, transverse, axis = moments[2], 0.5 * (moments[0] + moments[1]), 2
    elif close[1]:
        axial, transverse, axis = moments[0], 0.5 * (moments[1] + moments[2]), 0
    else:
        raise ValueError(
            'axisymmetric_solution needs two equal principal moments, got %s kg m^2; use '
            'asymmetric_solution' % moments.tolist())
    a = inertia.principal_axes[:, axis]
    nu = (1.0 - axial / transverse) * float(np.dot(a, omega0))
    h_inertial = quaternion_rotate_vector(q0, inertia.tensor @ omega0)
    left = rotation_vector_to_quaternion(times[:, None] * (h_inertial / transverse))
    right = rotation_vector_to_quaternion(times[:, None] * (nu * a))
    q = quaternion_multiply(quaternion_multiply(left, q0), right)
    # w(t) = B(t)^T w0 with B(t) = R(right): w0 turned about a by -nu t.
    omega = quaternion_rotate_vector(quaternion_conjugate(right), omega0)
    return (q[0], omega[0]) if scalar else (q, omega)


class EllipticSolution:
    """
    Torque-free motion of a body with three distinct principal moments.

    Build it with :func:`asymmetric_solution`; see the module docstring for the formulas.

    Attributes
    ----------
    regime : str
        ``'major'`` (rotation about the axis of largest moment, ``D2 > 0``; also the separatrix
        ``D2 = 0``), ``'minor'`` (``D2 < 0``) or ``'equilibrium'`` (at rest, or a pure spin about
        the intermediate axis, unstable but exact; the rates are then constant). Pure spins
        about the other two axes are ``'major'``/``'minor'`` with ``m = 0``.
    parameter : float
        ``m = k^2`` of the Jacobi functions, in [0, 1].
    rate : float
        ``lambda``, rad/s: ``u = lambda t + u0``.
    phase : float
        ``u0``.
    period : float
        Period of the body rates ``4 K(m) / lambda``, s (inf on the separatrix or at rest).
    flip_period : float
        Time between successive sign changes of the intermediate-axis rate, ``2 K(m) / lambda``, s.
    kinetic_energy : float
        ``T``, J.
    angular_momentum : float
        ``|H|``, N m s.

    """

    def __init__(self, omega0, inertia, q0=None):
        """Compute the parameters; use :func:`asymmetric_solution` instead."""
        inertia = _inertia(inertia)
        i1, i2, i3 = (float(v) for v in inertia.principal_moments)
        if not (i1 < i2 < i3) or min(i2 - i1, i3 - i2) <= AXISYMMETRY_TOLERANCE * i3:
            raise ValueError(
                'asymmetric_solution needs three distinct principal moments, got %s kg m^2; use '
                'axisymmetric_solution' % ([i1, i2, i3],))
        self._inertia = inertia
        self._moments = (i1, i2, i3)
        omega0 = np.asarray(omega0, dtype=float)
        self._omega0 = omega0
        self._q0 = None if q0 is None else np.asarray(q0, dtype=float) / np.linalg.norm(q0)
        w1, w2, w3 = (float(v) for v in inertia.principal_axes.T @ omega0)
        self._w0 = (w1, w2, w3)
        self.kinetic_energy = 0.5 * (i1 * w1 * w1 + i2 * w2 * w2 + i3 * w3 * w3)
        self.angular_momentum = math.sqrt((i1 * w1) ** 2 + (i2 * w2) ** 2 + (i3 * w3) ** 2)
        d1 = i2 * (i2 - i1) * w2 * w2 + i3 * (i3 - i1) * w3 * w3
        d3 = i1 * (i3 - i1) * w1 * w1 + i2 * (i3 - i2) * w2 * w2
        d2 = i3 * (i3 - i2) * w3 * w3 - i1 * (i2 - i1) * w1 * w1
        self.regime = 'major' if d2 >= 0.0 else 'minor'
        if self.regime == 'major':
            sign = 1.0 if w3 >= 0.0 else -1.0
            amplitudes = (math.sqrt(d3 / (i1 * (i3 - i1))), math.sqrt(d3 / (i2 * (i3 - i2))),
                          math.sqrt(d1 / (i3 * (i3 - i1))))
            rate_sq = (i3 - i2) * d1 / (i1 * i2 * i3)
            numerator, denominator = (i2 - i1) * d3, (i3 - i2) * d1
            cos_index = 0
        else:
            sign = 1.0 if w1 >= 0.0 else -1.0
            amplitudes = (math.sqrt(d3 / (i1 * (i3 - i1))), math.sqrt(d1 / (i2 * (i2 - i1))),
                          math.sqrt(d1 / (i3 * (i3 - i1))))
            rate_sq = (i2 - i1) * d3 / (i1 * i2 * i3)
            numerator, denominator = (i3 - i2) * d1, (i2 - i1) * d3
            cos_index = 2
        self._sign = sign
        self._amplitudes = amplitudes
        self._cos_index = cos_index
        # Pure spins about the minor/major axis give m = 0 and constant rates through the same
        # formulas; only rest and the intermediate-axis spin have no elliptic form.
        if denominator <= 0.0 or rate_sq <= 0.0 or (
                d2 == 0.0 and w1 == 0.0 and w3 == 0.0):
            self.regime = 'equilibrium'
            self.parameter, self.rate, self.phase = 0.0, 0.0, 0.0
            self.period = self.flip_period = math.inf
            self._quarter = 0.0
            return
        self.parameter = min(1.0, numerator / denominator)
        self.rate = math.sqrt(rate_sq)
        w_cos = (w1, w2, w3)[cos_index]
        a_cos = amplitudes[cos_index]
        phi0 = math.atan2(sign * w2 / amplitudes[1] if amplitudes[1] > 0.0 else 0.0,
                          w_cos / a_cos if a_cos > 0.0 else 1.0)
        self.phase = float(ellipkinc(phi0, self.parameter))
        quarter = float(ellipk(self.parameter))
        self._quarter = quarter if math.isfinite(quarter) else 0.0
        self.period = 4.0 * quarter / self.rate
        self.flip_period = 2.0 * quarter / self.rate

    def principal_rates(self, t):
        """
        Body rates in principal axes (ascending moments).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times, s.

        Returns
        -------
        ndarray, shape (N, 3) or (3,)
            rad/s.

        """
        times, scalar = _times(t)
        if self.regime == 'equilibrium':
            rates = np.tile(self._w0, (times.size, 1))
        else:
            # scipy's ellipj loses digits as |u| grows (dn^2 + m sn^2 - 1 ~ 2e-13 at u ~ 200):
            # reduce u by whole periods 4 K first, which keeps the identities to ~1e-15.
            u = self.rate * times + self.phase
            if self._quarter > 0.0:
                u = u - (4.0 * self._quarter) * np.round(u / (4.0 * self._quarter))
            sn, cn, dn, _ = ellipj(u, self.parameter)
            a1, a2, a3 = self._amplitudes
            s = self._sign
            if self.regime == 'major':
                rates = np.stack([a1 * cn, s * a2 * sn, s * a3 * dn], axis=-1)
            else:
                rates = np.stack([s * a1 * dn, s * a2 * sn, a3 * cn], axis=-1)
        return rates[0] if scalar else rates

    def body_rates(self, t):
        """
        Body rates in the given body axes.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times, s.

        Returns
        -------
        ndarray, shape (N, 3) or (3,)
            rad/s.

        """
        return self.principal_rates(t) @ self._inertia.body_to_principal

    def attitude(self, t):
        """
        Attitude quaternion at ``t``, from ``H_I`` conservation and the precession quadrature.

        Requires ``q0`` given to :func:`asymmetric_solution`.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times, s.

        Returns
        -------
        ndarray, shape (N, 4) or (4,)
            ``(x, y, z, w)``, unit norm.

        Notes
        -----
        In principal axes permuted cyclically to ``(a, b, c)`` so that ``H`` stays away from the
        ``c`` axis (``c = 1`` in the major-axis regime, ``c = 3`` otherwise), the principal frame
        in an inertial frame whose ``c`` axis is along ``H_I`` is
        ``R_c(psi) R_a(theta) R_c(phi)`` with ``H_P = |H| (sin theta sin phi,
        sin theta cos phi, cos theta)`` and ``dpsi/dt = |H| (Ia wa^2 + Ib wb^2) / (Ha^2 + Hb^2)``
        (Landau & Lifshitz, section 37). The rotation since ``t = 0`` is expressed in body axes
        and appended to ``q0``.

        """
        if self._q0 is None:
            raise ValueError('attitude needs q0: pass it to asymmetric_solution')
        times, scalar = _times(t)
        moments = np.array(self._moments)
        c = 0 if self.regime == 'major' else 2
        a, b = (c + 1) % 3, (c + 2) % 3
        h = self.angular_momentum
        if h == 0.0:
            q = np.tile(self._q0, (times.size, 1))
            return q[0] if scalar else q

        def precession_rate(s):
            rates = self.principal_rates(s)
            ha = moments[a] * rates[:, a]
            hb = moments[b] * rates[:, b]
            return h * (ha * rates[:, a] + hb * rates[:, b]) / (ha * ha + hb * hb)

        def frame(s, psi):
            rates = self.principal_rates(s).reshape(-1, 3)
            hp = rates * moments
            theta = np.arctan2(np.hypot(hp[:, a], hp[:, b]), hp[:, c])
            phi = np.arctan2(hp[:, a], hp[:, b])
            return _axis_quaternions(psi, theta, phi, a, c)

        psi = self._precession_angle(precession_rate, times)
        start = frame(np.zeros(1), np.zeros(1))[0]
        now = frame(times, psi)
        delta = quaternion_multiply(quaternion_conjugate(start), now)
        # A^T (body <- principal) applied to the rotation axis: the same rotation in body axes.
        delta_body = np.concatenate(
            [delta[:, :3] @ self._inertia.body_to_principal, delta[:, 3:]], axis=-1)
        q = quaternion_multiply(self._q0, delta_body)
        return q[0] if scalar else q

    def _precession_angle(self, rate, times):
        """
        ``psi(t) = integral_0^t rate``: composite 20-point Gauss-Legendre between sorted times.

        The integrand is analytic with poles at imaginary distance ``K(1 - m) / lambda``; panels
        no longer than ``min(K(m), K(1 - m)) / (2 lambda)`` make the rule exact to rounding.
        """
        if self.regime == 'equilibrium':
            panel = math.inf
        else:
            panel = min(float(ellipk(self.parameter)), float(ellipk(1.0 - self.parameter)))
            panel /= 2.0 * self.rate
        knots, inverse = np.unique(np.append(times, 0.0), return_inverse=True)
        inverse = inverse.ravel()
        if knots.size == 1:
            return np.zeros(times.size)
        gaps = np.diff(knots)
        counts = np.maximum(1, np.ceil(gaps / panel)).astype(int)
        firsts = np.cumsum(counts) - counts
        lengths = np.repeat(gaps / counts, counts)
        within = np.arange(int(counts.sum())) - np.repeat(firsts, counts)
        left = np.repeat(knots[:-1], counts) + within * lengths
        nodes = left[:, None] + (0.5 * lengths)[:, None] * (_GAUSS_NODES + 1.0)
        panels = (rate(nodes.ravel()).reshape(nodes.shape) @ _GAUSS_WEIGHTS) * (0.5 * lengths)
        cumulative = np.concatenate([[0.0], np.cumsum(np.add.reduceat(panels, firsts))])
        cumulative -= cumulative[inverse[-1]]
        return cumulative[inverse[:-1]]


def _axis_quaternions(psi, theta, phi, a, c):
    """Quaternions of ``R_c(psi) R_a(theta) R_c(phi)`` (rotations about principal axes a, c)."""
    def about(axis, angle):
        vector = np.zeros((angle.size, 3))
        vector[:, axis] = angle
        return rotation_vector_to_quaternion(vector)

    return quaternion_multiply(quaternion_multiply(about(c, psi), about(a, theta)),
                               about(c, phi))


def asymmetric_solution(omega0, inertia, q0=None):
    """
    Torque-free solution of a body with three distinct principal moments.

    Parameters
    ----------
    omega0 : array_like, shape (3,)
        Initial body rates in body axes, rad/s.
    inertia : Inertia or sequence of float
        Any valid tensor (diagonal or not) with distinct principal moments.
    q0 : array_like, shape (4,), optional
        Initial attitude ``(x, y, z, w)``; needed only for :meth:`EllipticSolution.attitude`.

    Returns
    -------
    EllipticSolution

    Raises
    ------
    ValueError
        If two principal moments are equal (use :func:`axisymmetric_solution`).

    """
    return EllipticSolution(omega0, inertia, q0)


def intermediate_axis_flip_period(omega0, inertia):
    """
    Dzhanibekov flip interval: time between sign changes of the intermediate-axis rate.

    ``2 K(m) / lambda`` (see the module docstring); half the period of the body rates. For a
    spin close to the intermediate axis this is the interval between the visible flips.

    Parameters
    ----------
    omega0 : array_like, shape (3,)
        Initial body rates, rad/s.
    inertia : Inertia or sequence of float
        Three distinct principal moments.

    Returns
    -------
    float
        s (inf on the separatrix or at an equilibrium).

    """
    return asymmetric_solution(omega0, inertia).flip_period
