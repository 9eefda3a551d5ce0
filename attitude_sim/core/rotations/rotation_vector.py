# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Rotation vector ``a phi`` (axis times angle, rad): the exponential map of the quaternion.

``q = (a sin(phi/2), cos(phi/2))`` with ``phi = |v|``, ``a = v / |v|``. From a quaternion, ``a``
and ``phi`` are those of :func:`quaternion_to_axis_angle`: ``phi`` in [0, pi] (``q`` or ``-q``,
whichever has ``w >= 0``) and, within ``PHI_PI_TOLERANCE`` of a half turn, ``phi = pi`` with
the canonical axis sign (first non-zero component positive), so that a half turn has one
rotation vector whichever sign its quaternion (or the round-off in ``w``) had. Unlike
axis-angle, the rotation vector is continuous through the identity (``v -> 2 epsilon`` as
``phi -> 0``), so it has no zero regime.

"""

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.axis_angle import axis_angle_parts_kernel
from attitude_sim.core.rotations.quaternion import checked_quaternions
import numpy as np

_V = (3,)
_LONGEST = 1e150


def _rotation_vector_kernel(xp, x, y, z, w):
    ax, ay, az, angle, _ = axis_angle_parts_kernel(xp, x, y, z, w)
    return ax * angle + 0.0, ay * angle + 0.0, az * angle + 0.0  # (+ 0.0: no -0.0)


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
        rad; continuous through the identity (no regime switch: ``a phi -> 2 epsilon``); at
        ``phi = pi`` (within ``PHI_PI_TOLERANCE``) the canonical axis sign, length pi.

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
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
