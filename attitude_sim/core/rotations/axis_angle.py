# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Euler's eigen-axis theorem: axis-angle and composite rotations.

Every rotation is a rotation by ``phi`` about a unit axis ``a`` (the same in both frames)::

    C = cos(phi) I + (1 - cos(phi)) a a^T - sin(phi) [a x],    q = (a sin(phi/2), cos(phi/2)).

Conversions to axis-angle return ``phi`` in [0, pi] and a *regime*:

- ``'general'``: ``a^x = (C^T - C) / (2 sin phi)``, i.e. ``a = vee(C^T - C) / |vee(C^T - C)|``.
- ``'zero'``: ``phi < PHI_ZERO_TOLERANCE``; the axis is undefined: ``a = (1, 0, 0)``,
  ``phi = 0``.
- ``'pi'``: ``pi - phi < PHI_PI_TOLERANCE``; ``a`` and ``-a`` are the same rotation. The axis
  comes from the diagonal, ``a_i = +-sqrt((1 + c_ii) / 2)``, largest component first, the others'
  signs from the off-diagonal terms ``c_ij = 2 a_i a_j``; then ``phi = pi`` and the canonical sign
  makes the first component with ``|a_i| > 1e-12`` positive.

These three formulas are exactly Shepperd's largest-component branches for the quaternion
(``(C^T - C)`` gives ``4 w (x, y, z)``, the diagonal gives ``4 a_i^2``), so a matrix is read
through :func:`dcm_to_quaternion` (as its nearest rotation: see :mod:`.dcm`) and the angle is
``phi = 2 atan2(|epsilon|, eta)``: no ``acos`` of the trace, so the axis and angle keep full
accuracy within 1e-9 rad of either end. The rotation vector ``a phi`` is built from the same
axis and angle (:func:`axis_angle_parts_kernel`), so it follows the same rule at pi.

"""

import math

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.dcm import checked_matrices, shepperd_kernel
from attitude_sim.core.rotations.quaternion import checked_quaternions
import numpy as np

#: rad. Rotations smaller than this are classified ``'zero'`` (axis (1, 0, 0), angle 0): the
#: rotation returned is off by at most this angle; 1e-10 rad rotations keep their axis.
PHI_ZERO_TOLERANCE = 1e-12
#: rad. Rotations within this of pi are classified ``'pi'`` (angle pi, canonical axis sign).
PHI_PI_TOLERANCE = 1e-12
# Axis components below this count as zero when choosing the canonical sign at phi = pi, so that
# round-off (~1e-17) on an exactly-zero component does not decide the sign.
_SIGN_TOLERANCE = 1e-12

#: Regime names, indexed by the kernels' regime codes.
REGIMES = ('general', 'zero', 'pi')
_REGIME_NAMES = np.array(REGIMES)

_V = (3,)


def axis_angle_parts_kernel(xp, x, y, z, w):
    """
    Return the unit axis, ``phi`` and the half-turn flag of any non-zero ``q``.

    ``phi`` in [0, pi] (``q`` or ``-q``, whichever has ``w >= 0``); within
    :data:`PHI_PI_TOLERANCE` of pi: ``phi = pi`` and the axis has the canonical sign. The axis is
    ``(0, 0, 0)`` for the identity; the zero regime is the caller's (the rotation vector needs
    none).
    """
    # Booleans act as 0/1 below: a branch without a call where both sides are exact.
    sign = 1.0 - 2.0 * (w < 0.0)  # q and -q: take w >= 0, so that phi <= pi
    norm = xp.norm(x, y, z)
    angle = 2.0 * xp.atan2(norm, w * sign)
    half_turn = math.pi - angle < PHI_PI_TOLERANCE
    # x / |v| rather than x * (1 / |v|): the reciprocal of a subnormal |v| overflows.
    divisor = sign * (norm + (norm == 0.0))
    ax, ay, az = x / divisor, y / divisor, z / divisor
    leading = xp.where(xp.fabs(ax) > _SIGN_TOLERANCE, ax,
                       xp.where(xp.fabs(ay) > _SIGN_TOLERANCE, ay, az))
    flip = 1.0 - 2.0 * (half_turn & (leading < 0.0))  # at pi, flip to the canonical sign
    return ax * flip, ay * flip, az * flip, xp.where(half_turn, math.pi, angle), half_turn


def quaternion_axis_angle_kernel(xp, x, y, z, w):
    """Return axis, angle and regime code (index into :data:`REGIMES`) of any non-zero ``q``."""
    ax, ay, az, angle, half_turn = axis_angle_parts_kernel(xp, x, y, z, w)
    # At zero, axis (1, 0, 0) and angle 0 (+ 0.0: no -0.0).
    zero = angle < PHI_ZERO_TOLERANCE
    keep = 1.0 - zero
    return (ax * keep + zero, ay * keep + 0.0, az * keep + 0.0, angle * keep,
            zero + 2.0 * half_turn)


def axis_angle_quaternion_kernel(xp, ax, ay, az, angle):
    """Return ``(a sin(phi/2), cos(phi/2))`` for any non-zero axis (normalised here)."""
    cosine, sine = xp.cos_sin(0.5 * angle)
    scale = sine / xp.norm(ax, ay, az)
    return ax * scale, ay * scale, az * scale, cosine


def _dcm_axis_angle_kernel(xp, *c):
    x, y, z, w = shepperd_kernel(xp, *c)  # R(q') = C, so q = conj(q')
    return quaternion_axis_angle_kernel(xp, -x, -y, -z, w)


def _axis_angle_dcm_kernel(xp, ax, ay, az, angle):
    # The theorem as written, with 1 - cos(phi) = 2 sin^2(phi/2) (no cancellation at small phi).
    norm = xp.norm(ax, ay, az)
    ax, ay, az = ax / norm, ay / norm, az / norm
    cosine, sine = xp.cos_sin(angle)
    half = xp.cos_sin(0.5 * angle)[1]
    k = 2.0 * half * half
    return (cosine + k * ax * ax, k * ax * ay + sine * az, k * ax * az - sine * ay,
            k * ax * ay - sine * az, cosine + k * ay * ay, k * ay * az + sine * ax,
            k * ax * az + sine * ay, k * ay * az - sine * ax, cosine + k * az * az)


def _composite_kernel(xp, a1x, a1y, a1z, angle1, a2x, a2y, a2z, angle2):
    # The lecture's composition: cos(phi3/2) = c1 c2 - s1 s2 cos(gamma) and
    # a3 sin(phi3/2) = s1 c2 a1 + c1 s2 a2 + s1 s2 (a1 x a2), the Hamilton product q1 (x) q2.
    n1, n2 = xp.norm(a1x, a1y, a1z), xp.norm(a2x, a2y, a2z)
    a1x, a1y, a1z, a2x, a2y, a2z = a1x / n1, a1y / n1, a1z / n1, a2x / n2, a2y / n2, a2z / n2
    c1, s1 = xp.cos_sin(0.5 * angle1)
    c2, s2 = xp.cos_sin(0.5 * angle2)
    cos_gamma = a1x * a2x + a1y * a2y + a1z * a2z
    w3 = c1 * c2 - s1 * s2 * cos_gamma
    e3 = (s1 * c2 * a1x + c1 * s2 * a2x + s1 * s2 * (a1y * a2z - a1z * a2y),
          s1 * c2 * a1y + c1 * s2 * a2y + s1 * s2 * (a1z * a2x - a1x * a2z),
          s1 * c2 * a1z + c1 * s2 * a2z + s1 * s2 * (a1x * a2y - a1y * a2x))
    return quaternion_axis_angle_kernel(xp, *e3, w3)[:4]


def _one_axis_angle(ax, ay, az, angle, regime):
    return np.array((ax, ay, az)), angle, REGIMES[int(regime)]


def _axis_angle_result(axis, angle, regime):
    return axis, angle, _REGIME_NAMES[regime.astype(np.intp)]


def _axis_angle_inputs(axis, angle, name='axis', angle_name='angle'):
    return (_dispatch.nonzero_rows(axis, _V, name, 'rotation axis'),
            _dispatch.finite_rows(angle, (), angle_name))


def quaternion_to_axis_angle(q):
    """
    Eigen-axis and angle of a quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        ``(x, y, z, w)``, any non-zero norm; ``q`` and ``-q`` give the same result.

    Returns
    -------
    axis : numpy.ndarray, shape (3,) or (N, 3)
        Unit axis; ``(1, 0, 0)`` in regime ``'zero'``; canonical sign in regime ``'pi'``.
    angle : float or numpy.ndarray, shape (N,)
        ``phi`` in [0, pi], rad.
    regime : str or numpy.ndarray of str, shape (N,)
        ``'general'``, ``'zero'`` or ``'pi'`` (see the module docstring).

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
    values, count = checked_quaternions(q)
    if count is None:
        return _one_axis_angle(*quaternion_axis_angle_kernel(MATH, *values))
    return _axis_angle_result(*_dispatch.run(quaternion_axis_angle_kernel, ((values, count),),
                                             (_V, (), ())))


def dcm_to_axis_angle(C):
    """
    Eigen-axis and angle of a direction cosine matrix, in the three regimes of the theory.

    Parameters
    ----------
    C : array_like, shape (3, 3) or (N, 3, 3)
        ``C = R^T``, a rotation within :data:`ORTHONORMALITY_TOLERANCE`.

    Returns
    -------
    axis, angle, regime
        As :func:`quaternion_to_axis_angle`: ``C = cos(phi) I + (1 - cos(phi)) a a^T
        - sin(phi) [a x]``.

    Raises
    ------
    NotARotationError
        ``C`` is not a rotation.

    """
    values, count = checked_matrices(C, 'C')
    if count is None:
        return _one_axis_angle(*_dcm_axis_angle_kernel(MATH, *values))
    return _axis_angle_result(*_dispatch.run(_dcm_axis_angle_kernel, ((values, count),),
                                             (_V, (), ())))


def axis_angle_to_dcm(axis, angle):
    """
    Direction cosine matrix of a rotation by ``angle`` about ``axis`` (Euler's theorem).

    Parameters
    ----------
    axis : array_like, shape (3,) or (N, 3)
        Any non-zero vector (normalised).
    angle : float or array_like, shape (N,)
        rad, any real value (right-hand rule about ``axis``).

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)
        ``C = cos(phi) I + (1 - cos(phi)) a a^T - sin(phi) [a x]``.

    Raises
    ------
    ValueError
        Zero or non-finite axis, non-finite angle.

    """
    return _dispatch.run(_axis_angle_dcm_kernel, _axis_angle_inputs(axis, angle), ((3, 3),),
                         ('axis', 'angle'))[0]


def axis_angle_to_quaternion(axis, angle):
    """
    Quaternion ``(a sin(phi/2), cos(phi/2))`` of a rotation by ``angle`` about ``axis``.

    Parameters
    ----------
    axis : array_like, shape (3,) or (N, 3)
        Any non-zero vector (normalised).
    angle : float or array_like, shape (N,)
        rad, any real value.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        Unit ``(x, y, z, w)``; ``w < 0`` for ``|angle| > pi`` (not made canonical).

    Raises
    ------
    ValueError
        Zero or non-finite axis, non-finite angle.

    """
    (axis_values, axis_count), (angle_values, angle_count) = inputs = _axis_angle_inputs(
        axis, angle)
    if axis_count is None and angle_count is None:
        return np.array(axis_angle_quaternion_kernel(MATH, *axis_values, *angle_values))
    return _dispatch.run(axis_angle_quaternion_kernel, inputs, ((4,),), ('axis', 'angle'))[0]


def composite_axis_angle(axis1, angle1, axis2, angle2):
    """
    Eigen-axis and angle of rotation 1 followed by rotation 2 (lecture's composite rotation).

    "Followed by": the body is first rotated by ``angle1`` about ``axis1``, then by ``angle2``
    about ``axis2`` taken in the body axes that rotation 1 produced (successive body-frame
    rotations). In quaternions ``q3 = q1 (x) q2``; in direction cosine matrices
    ``C3 = C2 C1`` (``^C Q ^A = ^C Q ^B ^B Q ^A``). Computed with
    ``cos(phi3/2) = cos(phi1/2) cos(phi2/2) - sin(phi1/2) sin(phi2/2) cos(gamma)`` (``gamma`` the
    angle between the axes) and ``a3 sin(phi3/2) = sin(phi1/2) cos(phi2/2) a1
    + cos(phi1/2) sin(phi2/2) a2 + sin(phi1/2) sin(phi2/2) a1 x a2``.

    Parameters
    ----------
    axis1, axis2 : array_like, shape (3,) or (N, 3)
        Any non-zero vectors (normalised).
    angle1, angle2 : float or array_like, shape (N,)
        rad. Single items broadcast over the batch inputs.

    Returns
    -------
    axis3 : numpy.ndarray, shape (3,) or (N, 3)
        Unit; regimes and signs as :func:`quaternion_to_axis_angle`.
    angle3 : float or numpy.ndarray, shape (N,)
        rad, in [0, pi].

    Raises
    ------
    ValueError
        Zero or non-finite axes, non-finite angles, or batch sizes that differ.

    """
    inputs = (_axis_angle_inputs(axis1, angle1, 'axis1', 'angle1')
              + _axis_angle_inputs(axis2, angle2, 'axis2', 'angle2'))
    return tuple(_dispatch.run(_composite_kernel, inputs, (_V, ()),
                               ('axis1', 'angle1', 'axis2', 'angle2')))


__all__ = ['PHI_ZERO_TOLERANCE', 'PHI_PI_TOLERANCE', 'dcm_to_axis_angle', 'axis_angle_to_dcm',
           'quaternion_to_axis_angle', 'axis_angle_to_quaternion', 'composite_axis_angle']
