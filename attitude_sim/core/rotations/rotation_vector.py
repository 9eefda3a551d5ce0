# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Rotation vector ``a phi`` (axis times angle, rad): the exponential map of the quaternion.

``q = (a sin(phi/2), cos(phi/2))`` with ``phi = |v|``, ``a = v / |v|``. Unlike axis-angle, the
rotation vector is continuous through the identity (``v -> 2 epsilon`` as ``phi -> 0``), so it
needs no regimes: only ``q -> -q`` is resolved (``w >= 0``, hence ``|v| <= pi``).

"""

import math

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import FLOAT64, MATH, SAFE_NORM
from attitude_sim.core.rotations.quaternion import checked_quaternions
import numpy as np

_V = (3,)
_LONGEST = 1e150


def _rotation_vector_kernel(xp, x, y, z, w):
    sign = xp.where(w < 0.0, -1.0, 1.0)  # w >= 0, so phi <= pi
    norm = xp.norm(x, y, z)
    # a phi = epsilon phi / |epsilon|, phi = 2 atan2(|epsilon|, w); the identity maps to 0.
    defined = norm > 0.0
    scale = sign * xp.where(defined, 2.0 * xp.atan2(norm, w * sign), 0.0) / xp.where(
        defined, norm, 1.0)
    return x * scale + 0.0, y * scale + 0.0, z * scale + 0.0  # (+ 0.0: no -0.0)


def _single_rotation_vector(q):
    """
    Run :func:`_rotation_vector_kernel` on one float64 quaternion with native branches.

    The fast path for one rotation (no coercion layers, no backend ``where`` calls); returns
    None unless ``q`` is a float64 array of shape (4,) with a norm in ``SAFE_NORM``.
    """
    if type(q) is np.ndarray and q.shape == (4,) and q.dtype is FLOAT64:
        x, y, z, w = q.tolist()
        if SAFE_NORM[0] < math.hypot(x, y, z, w) < SAFE_NORM[1]:
            sign = -1.0 if w < 0.0 else 1.0
            norm = math.hypot(x, y, z)
            scale = sign * (2.0 * math.atan2(norm, w * sign)) / norm if norm > 0.0 else 0.0
            return np.array((x * scale + 0.0, y * scale + 0.0, z * scale + 0.0))
    return None


def _rotation_vector_quaternion_kernel(xp, vx, vy, vz):
    angle = xp.norm(vx, vy, vz)
    # sin(phi/2) / phi -> 1/2 as phi -> 0; the quotient itself is exact down to the smallest phi.
    cosine, sine = xp.cos_sin(0.5 * angle)
    scale = xp.where(angle > 0.0, sine / xp.where(angle > 0.0, angle, 1.0), 0.5)
    return vx * scale, vy * scale, vz * scale, cosine


def quaternion_to_rotation_vector(q):
    """
    Rotation vector ``a phi`` (``phi`` in [0, pi]) of a quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        Any non-zero norm; ``q`` and ``-q`` give the same vector.

    Returns
    -------
    numpy.ndarray, shape (3,) or (N, 3)
        rad; continuous through the identity (no regime switch: ``a phi -> 2 epsilon``).

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
    vector = _single_rotation_vector(q)
    if vector is not None:
        return vector
    values, count = checked_quaternions(q)
    if count is None:
        return np.array(_rotation_vector_kernel(MATH, *values))
    return _dispatch.evaluate(_rotation_vector_kernel, (values,), (3,), count)[0]


def rotation_vector_to_quaternion(v):
    """
    Quaternion of the rotation vector ``v = a phi`` (the exponential map).

    Parameters
    ----------
    v : array_like, shape (3,) or (N, 3)
        rad; any length (``|v| > pi`` gives ``w < 0``).

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        Unit ``(x, y, z, w)``; the zero vector gives the identity.

    Raises
    ------
    ValueError
        Non-finite ``v``, or entries of 1e150 rad or more (their squares would overflow).

    """
    values, count = _dispatch.finite_rows(v, _V, 'v')
    if not np.all(np.abs(values) < _LONGEST):
        raise ValueError(f'v has entries of {_LONGEST:g} rad or more: not a usable rotation')
    return _dispatch.run(_rotation_vector_quaternion_kernel, ((values, count),), ((4,),))[0]


__all__ = ['quaternion_to_rotation_vector', 'rotation_vector_to_quaternion']
