# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Quaternion algebra: Hamilton product, conjugate, normalisation, rotation of vectors, sign.

Quaternions are ``(x, y, z, w)`` (ROS order, scalar last) with the Hamilton product
``(p_w + p) (q_w + q) = p_w q_w - p.q + p_w q + q_w p + p x q``; ``q`` is the body frame's
orientation in the inertial frame, ``v_I = R(q) v_B``. Successive rotations about body axes
compose to the right: attitude ``q1`` followed by a rotation ``r`` about the new body axes is
``q1 (x) r``.

:func:`quaternion_multiply` and :func:`quaternion_conjugate` are plain algebra (any input, no
normalisation). The functions that interpret ``q`` as a rotation normalise it and refuse zero or
non-finite input with a ValueError.

"""

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import MATH
import numpy as np

_Q = (4,)
_V = (3,)


def checked_quaternions(q, name='q'):
    """Coerce ``q`` to one quaternion or a batch, refusing zero norm and non-finite entries."""
    return _dispatch.nonzero_rows(q, _Q, name, 'rotation quaternion')


def multiply_kernel(xp, px, py, pz, pw, qx, qy, qz, qw):
    """Hamilton product ``p (x) q`` of quaternions given by components."""
    return (pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz)


def canonical_kernel(xp, x, y, z, w):
    """``q`` or ``-q``, whichever has ``w > 0`` (``w == 0``: first non-zero of x, y, z > 0)."""
    leading = xp.first_nonzero(w, x, y, z)
    sign = xp.where(leading < 0.0, -1.0, 1.0)
    return x * sign, y * sign, z * sign, w * sign


def _normalize_kernel(xp, x, y, z, w):
    scale = 1.0 / xp.sqrt(x * x + y * y + z * z + w * w)
    return x * scale, y * scale, z * scale, w * scale


def _rotate_kernel(xp, x, y, z, w, vx, vy, vz):
    # v' = v + w t + u x t with t = 2 u x v / |q|^2: R(q) v for any non-zero q, one division.
    scale = 2.0 / (x * x + y * y + z * z + w * w)
    tx = (y * vz - z * vy) * scale
    ty = (z * vx - x * vz) * scale
    tz = (x * vy - y * vx) * scale
    return (vx + w * tx + y * tz - z * ty,
            vy + w * ty + z * tx - x * tz,
            vz + w * tz + x * ty - y * tx)


def _relative_kernel(xp, fx, fy, fz, fw, tx, ty, tz, tw):
    # Unnormalised conj(q_from) (x) q_to.
    return multiply_kernel(xp, -fx, -fy, -fz, fw, tx, ty, tz, tw)


def _relative_unit_kernel(xp, *components):
    return _normalize_kernel(xp, *_relative_kernel(xp, *components))


def _angle_between_kernel(xp, *components):
    # 2 atan2(|vector|, |scalar|) of the relative rotation: exact for tiny angles (no acos of a
    # number near 1), independent of the norms and of the signs of q1 and q2.
    rx, ry, rz, rw = _relative_kernel(xp, *components)
    return (2.0 * xp.atan2(xp.norm(rx, ry, rz), xp.fabs(rw)),)


def quaternion_multiply(p, q):
    """
    Hamilton product ``p (x) q``.

    Parameters
    ----------
    p, q : array_like, shape (4,) or (N, 4)
        Quaternions ``(x, y, z, w)``, any finite values; one of them may be a single quaternion
        broadcast over the other's batch. Not normalised (this is algebra, not a rotation
        check).

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        ``p (x) q``: the rotation ``p`` followed by ``q`` about the body axes ``p`` produced
        (``R(p (x) q) = R(p) R(q)``).

    Raises
    ------
    ValueError
        Non-finite entries, a wrong shape or batch sizes that differ;
        :class:`OutOfRangeError` if the product lies beyond the float range (``|p| |q|`` above
        about 1.8e308).

    """
    (p_values, p_count), (q_values, q_count) = (_dispatch.finite_rows(p, _Q, 'p'),
                                                _dispatch.finite_rows(q, _Q, 'q'))
    p_values, p_exponent = _dispatch.split_exponent(p_values, p_count)
    q_values, q_exponent = _dispatch.split_exponent(q_values, q_count)
    if p_count is None and q_count is None:
        product = np.array(multiply_kernel(MATH, *p_values, *q_values))
    else:
        product = _dispatch.run(multiply_kernel, ((p_values, p_count), (q_values, q_count)),
                                (_Q,), ('p', 'q'))[0]
    return _dispatch.restore(product, p_exponent + q_exponent, 'p (x) q')


def quaternion_conjugate(q):
    """
    Conjugate ``(-x, -y, -z, w)``: the inverse rotation for a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``(x, y, z, w)``, any norm.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)

    """
    values, count = _dispatch.rows(q, _Q, 'q')
    if count is None:
        x, y, z, w = values
        return np.array((-x, -y, -z, w))
    return values * np.array((-1.0, -1.0, -1.0, 1.0))


def quaternion_normalize(q):
    """
    Normalise: ``q / |q|``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``(x, y, z, w)``, any non-zero finite norm.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)

    Raises
    ------
    ValueError
        ``q`` (or a row of it) has zero norm or a non-finite entry; the message names the row.

    """
    values, count = checked_quaternions(q)
    if count is None:
        return np.array(_normalize_kernel(MATH, *values))
    return values / np.sqrt(np.einsum('ij,ij->i', values, values))[:, None]


def quaternion_rotate_vector(q, v):
    """
    Rotate ``v`` by ``q``: ``R(q) v`` (body components to inertial components).

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Attitude; normalised internally.
    v : array_like, shape (3,) or (N, 3)
        Vector(s); a single ``q`` or ``v`` is broadcast over the other's batch.

    Returns
    -------
    numpy.ndarray, shape (3,) or (N, 3)
        ``R(q) v``, in the units of ``v``. Use :func:`quaternion_conjugate` for ``C v``.

    Raises
    ------
    ValueError
        Zero or non-finite ``q``, non-finite ``v``; :class:`OutOfRangeError` if a rotated
        vector's entry would exceed the float range (only for ``|v|`` near 1.8e308).

    """
    q_values, q_count = checked_quaternions(q)
    v_values, v_count = _dispatch.finite_rows(v, _V, 'v')
    v_values, v_exponent = _dispatch.split_exponent(v_values, v_count)
    if q_count is None and v_count is None:  # once per published sample: no batch machinery
        rotated = np.array(_rotate_kernel(MATH, *q_values, *v_values))
    else:
        rotated = _dispatch.run(_rotate_kernel, ((q_values, q_count), (v_values, v_count)),
                                (_V,), ('q', 'v'))[0]
    return _dispatch.restore(rotated, v_exponent, 'R(q) v')


def quaternion_canonical(q):
    """
    Pick the sign representative of ``q`` with ``w >= 0``.

    ``q`` and ``-q`` are the same rotation. Canonical: ``w > 0``; when ``w == 0`` (a rotation by
    exactly pi) the first non-zero of ``x, y, z`` is positive. The norm is kept.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Quaternion(s) ``(x, y, z, w)``.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)

    """
    values, count = _dispatch.rows(q, _Q, 'q')
    if count is None:
        return np.array(canonical_kernel(MATH, *values))
    return _dispatch.run(canonical_kernel, ((values, count),), (_Q,))[0]


def quaternion_relative(q_from, q_to):
    """
    Rotation from attitude ``q_from`` to ``q_to``, in ``q_from``'s body axes.

    ``r = conj(q_from) (x) q_to``, so that ``q_to = q_from (x) r`` (inputs normalised first).

    Parameters
    ----------
    q_from, q_to : array_like, shape (4,) or (N, 4)
        Attitudes; a single one is broadcast over the other's batch.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        Unit quaternion ``r``.

    Raises
    ------
    ValueError
        Zero or non-finite input.

    """
    inputs = (checked_quaternions(q_from, 'q_from'), checked_quaternions(q_to, 'q_to'))
    return _dispatch.run(_relative_unit_kernel, inputs, (_Q,), ('q_from', 'q_to'))[0]


def quaternion_angle_between(q1, q2):
    """
    Angle of the rotation taking attitude ``q1`` to ``q2``.

    Parameters
    ----------
    q1, q2 : array_like, shape (4,) or (N, 4)
        Attitudes (any non-zero norm; ``q`` and ``-q`` are the same attitude).

    Returns
    -------
    float or numpy.ndarray, shape (N,)
        rad, in [0, pi]; accurate to round-off also for tiny angles.

    Raises
    ------
    ValueError
        Zero or non-finite input.

    """
    inputs = (checked_quaternions(q1, 'q1'), checked_quaternions(q2, 'q2'))
    return _dispatch.run(_angle_between_kernel, inputs, ((),), ('q1', 'q2'))[0]


def quaternion_to_euler_parameters(q):
    """
    Euler parameters ``(epsilon, eta) = (a sin(phi/2), cos(phi/2))`` of Euler's theorem.

    Numerically ``epsilon = (x, y, z)`` and ``eta = w`` of the normalised ``q``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Attitude(s), any non-zero finite norm.

    Returns
    -------
    epsilon : numpy.ndarray, shape (3,) or (N, 3)
    eta : float or numpy.ndarray, shape (N,)

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
    unit = quaternion_normalize(q)
    if unit.ndim == 1:
        return unit[:3].copy(), float(unit[3])
    return unit[:, :3].copy(), unit[:, 3].copy()


def euler_parameters_to_quaternion(epsilon, eta):
    """
    Quaternion ``(epsilon, eta)``, normalised (Euler parameters are unit by definition).

    Parameters
    ----------
    epsilon : array_like, shape (3,) or (N, 3)
        ``a sin(phi/2)``.
    eta : float or array_like, shape (N,)
        ``cos(phi/2)``; a single item of either input is broadcast over the other's batch.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)

    Raises
    ------
    ValueError
        All zero or non-finite, or the batch sizes differ.

    """
    e_values, e_count = _dispatch.rows(epsilon, _V, 'epsilon')
    w_values, w_count = _dispatch.rows(eta, (), 'eta')
    count = _dispatch.common_count(('epsilon', e_count), ('eta', w_count))
    if count is None:
        return quaternion_normalize(e_values + w_values)
    q = np.empty((count, 4))
    q[:, :3] = e_values
    q[:, 3] = w_values if w_count is None else w_values[:, 0]
    return quaternion_normalize(q)


__all__ = ['quaternion_multiply', 'quaternion_conjugate', 'quaternion_normalize',
           'quaternion_rotate_vector', 'quaternion_canonical', 'quaternion_relative',
           'quaternion_angle_between', 'quaternion_to_euler_parameters',
           'euler_parameters_to_quaternion']
