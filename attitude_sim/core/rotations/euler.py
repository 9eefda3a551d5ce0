# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Euler angles of all 12 sequences, from one table and one pair of formulas.

A sequence is named by the digits of its axes, ``'abc'``: rotate by ``t1`` about body axis
``a``, then by ``t2`` about the new body axis ``b``, then by ``t3`` about the newest axis ``c``
(intrinsic). Angles are always given and returned in that (digit) order::

    C = Q_c(t3) Q_b(t2) Q_a(t1),    R = C^T = R_a(t1) R_b(t2) R_c(t3),
    q = q_a(t1) (x) q_b(t2) (x) q_c(t3),    q_k(t) = (sin(t/2) e_k, cos(t/2)).

So ``'321'`` takes ``(yaw psi, pitch theta, roll phi)`` with ``C = Q_phi Q_theta Q_psi``, and
``'313'`` takes ``(Omega, i, omega)``. Tait-Bryan sequences (three different axes) return
``t1, t3`` in (-pi, pi] and ``t2`` in [-pi/2, pi/2]; proper Euler sequences (``a == c``) return
``t1, t3`` in (-pi, pi] and ``t2`` in [0, pi].

Every sequence is one row of a table: its axes, whether it is proper, and the parity ``p`` of
the permutation (first, second, remaining axis); from it ``s3 = 1`` (proper) or ``-p``
(Tait-Bryan). Both directions go through two complex numbers built from the components
``(q_i, q_j, q_k)`` of ``q`` on the first, second and remaining axis (the idea of the direct
method of Bernardes and Viollet, PLoS ONE 17(11), 2022, derived here for intrinsic sequences)::

    z1 = w + i q_i,   z2 = q_j + i p q_k,   u = (t1 + s3 t3) / 2,   v = (t1 - s3 t3) / 2
    proper:      P = z1      = cos(t2/2) e^(iu),             Q = z2      = sin(t2/2) e^(iv)
    Tait-Bryan:  P = z1 - z2 = (cos - sin)(t2/2) e^(iu),     Q = z1 + z2 = (cos + sin)(t2/2) e^(iv)

so ``t1 = arg(P Q)``, ``t3 = s3 arg(P conj(Q))``, and ``t2`` follows from ``|P|``, ``|Q|``. Only
``atan2`` is used (nothing to clamp before ``asin``/``acos``), ``q`` need not be normalised, and
near gimbal lock the well-determined combination of ``t1`` and ``t3`` comes from the large one of
``P, Q``, so the angles reproduce the rotation to round-off right up to the singularity.

The kernels write the complex numbers as their real and imaginary parts, so that one
rotation runs on plain floats without complex objects.

Gimbal lock: when ``t2`` is within :data:`GIMBAL_LOCK_TOLERANCE` of its singular value (+-pi/2
Tait-Bryan, 0 or pi proper) only ``t1 +- t3`` is defined; then ``t3 = 0``, ``t1`` carries the
whole rotation, and ``return_singular=True`` reports the flag. Never NaN. Matrices are read as
their nearest rotation first (see :mod:`.dcm`), so noise that a DCM is accepted with does not
hide a lock.

Angles of any finite size are accepted and exact: from angles to ``q`` the kernel takes the cos
and sin of each half angle (``math`` and numpy reduce those arguments exactly) and forms
``e^(iu)``, ``e^(iv)`` as their products, so no sum of two angles is ever rounded (``t1 + t3``
of two angles near 1e300 would keep none of the rotation, or overflow).

"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.dcm import checked_matrices, dcm_kernel, shepperd_kernel
from attitude_sim.core.rotations.quaternion import checked_quaternions
import numpy as np

#: The 12 sequences: six Tait-Bryan, then six proper Euler.
EULER_SEQUENCES = ('123', '231', '312', '132', '213', '321',
                   '121', '131', '212', '232', '313', '323')

#: rad. When the middle angle is closer than this to its singular value (+-pi/2 Tait-Bryan,
#: 0 or pi proper), the conversions to angles report gimbal lock and set the third angle to 0.
#: The rotation so returned differs from the input by at most twice this angle. The value sits
#: well above the round-off of an exact lock (~1e-16) and below anything physical: rotations of
#: 1e-10 rad keep exact proper-Euler angles. Just outside it the split of the rotation between
#: the first and third angle is ill-conditioned (round-off ~1e-16 / distance, so up to ~1e-4 rad
#: each) but the angles still reproduce the rotation to round-off.
GIMBAL_LOCK_TOLERANCE = 1e-12

_TAU = 2.0 * math.pi
_MINUS_PI = -math.pi
# atan2(small pair, large pair) < GIMBAL_LOCK_TOLERANCE / 2  <=>  small < ratio * large.
_LOCK_RATIO = math.tan(0.5 * GIMBAL_LOCK_TOLERANCE)


class _Sequence(NamedTuple):
    first: int      # axes, 0-based
    second: int
    third: int
    other: int      # the axis that is neither first nor second (== third for Tait-Bryan)
    parity: float   # +1 if (first, second, other) is an even permutation of (0, 1, 2), else -1
    proper: bool    # first == third
    sign3: float    # t3 = sign3 (u - v): +1 proper, -parity Tait-Bryan


def _parse(digits):
    first, second, third = (int(d) - 1 for d in digits)
    parity = 1.0 if (second - first) % 3 == 1 else -1.0
    return _Sequence(first, second, third, 3 - first - second, parity, first == third,
                     1.0 if first == third else -parity)


_TABLE = {name: _parse(name) for name in EULER_SEQUENCES}


def sequence_row(sequence):
    """Return the table row of ``sequence`` (one of :data:`EULER_SEQUENCES`), else raise."""
    try:
        return _TABLE[sequence]
    except (KeyError, TypeError):
        raise ValueError(f'unknown Euler sequence {sequence!r}; expected one of '
                         f'{", ".join(EULER_SEQUENCES)}') from None


def euler_quaternion_kernel(xp, seq, t1, t2, t3):
    """Return ``q_a(t1) (x) q_b(t2) (x) q_c(t3)`` from the two complex numbers of the docstring."""
    # e^(iu) = e^(i t1/2) e^(i s3 t3/2) and e^(iv) = e^(i t1/2) e^(-i s3 t3/2): products of each
    # half angle's cos and sin rather than the cos and sin of (t1 +- s3 t3) / 2, so that no sum
    # of angles rounds away (or overflows) for angles near 1e300; math and numpy reduce the
    # argument of each cos and sin exactly.
    c1, s1 = xp.cos_sin(0.5 * t1)
    c2, s2 = xp.cos_sin(0.5 * t2)
    c3, s3 = xp.cos_sin(0.5 * t3)
    s3 = seq.sign3 * s3
    cc, ss, sc, cs = c1 * c3, s1 * s3, s1 * c3, c1 * s3
    cos_u, sin_u = cc - ss, sc + cs
    cos_v, sin_v = cc + ss, sc - cs
    if seq.proper:  # z1 = P = cos(t2/2) e^(iu), z2 = Q = sin(t2/2) e^(iv)
        z1_real, z1_imag, z2_real, z2_imag = c2 * cos_u, c2 * sin_u, s2 * cos_v, s2 * sin_v
    else:  # z1 = (Q + P) / 2, z2 = (Q - P) / 2 with |P| = cos - sin, |Q| = cos + sin (t2/2)
        size_p, size_q = c2 - s2, c2 + s2
        z1_real = 0.5 * (size_q * cos_v + size_p * cos_u)
        z1_imag = 0.5 * (size_q * sin_v + size_p * sin_u)
        z2_real = 0.5 * (size_q * cos_v - size_p * cos_u)
        z2_imag = 0.5 * (size_q * sin_v - size_p * sin_u)
    components = [0.0, 0.0, 0.0]
    components[seq.first] = z1_imag
    components[seq.second] = z2_real
    components[seq.other] = seq.parity * z2_imag
    return components[0], components[1], components[2], z1_real


def quaternion_euler_kernel(xp, seq, x, y, z, w):
    """Return the angles ``(t1, t2, t3)`` and the gimbal-lock flag of any non-zero ``q``."""
    first_axis, second_axis, _, other_axis, parity, proper, sign3 = seq
    v = (x, y, z)
    q_i, q_j, q_k = v[first_axis], v[second_axis], parity * v[other_axis]
    # z1 = w + i q_i, z2 = q_j + i p q_k; P = a + ib, Q = c + id.
    if proper:
        a, b, c, d = w, q_i, q_j, q_k
    else:
        a, b, c, d = w - q_j, q_i - q_k, w + q_j, q_i + q_k
    size_p, size_q = xp.hypot(a, b), xp.hypot(c, d)
    if proper:
        middle = 2.0 * xp.atan2(size_q, size_p)
    else:
        # sin t2 = 2 Re(z1 conj z2), cos t2 = |P| |Q| (for unit q): accurate at t2 = 0 too.
        middle = xp.atan2(2.0 * (w * q_j + q_i * q_k), size_p * size_q)
    # t2 is within GIMBAL_LOCK_TOLERANCE of singular iff atan2(smaller, larger) of |P|, |Q| is
    # within half of it. The argument of the vanishing one is undefined: t3 = 0, and t1 takes
    # the whole rotation, twice the argument of the other one (so replace the vanishing one).
    p_small, q_small = size_p < _LOCK_RATIO * size_q, size_q < _LOCK_RATIO * size_p
    singular = p_small | q_small
    c, d = xp.where(q_small, a, c), xp.where(q_small, b, d)
    a, b = xp.where(p_small, c, a), xp.where(p_small, d, b)
    # t1 = u + v = arg(P Q), s3 t3 = u - v = arg(P conj Q): in (-pi, pi] without wrapping,
    # except atan2's -pi (from -0.0 or a tiny negative imaginary part), which is +pi here.
    # (Booleans act as 0/1; adding 0.0 turns the -0.0 of a zero t3 into 0.0.)
    ac, bd, ad, bc = a * c, b * d, a * d, b * c
    first = xp.atan2(ad + bc, ac - bd)
    third = sign3 * xp.atan2(bc - ad, ac + bd) * (1.0 - singular)
    first = first + _TAU * (first <= _MINUS_PI)
    third = third + _TAU * (third <= _MINUS_PI)
    return first, middle + 0.0, third, singular


def _dcm_euler_kernel(xp, seq, *c):
    x, y, z, w = shepperd_kernel(xp, *c)  # R(q') = C, so q = conj(q')
    return quaternion_euler_kernel(xp, seq, -x, -y, -z, w)


def _euler_dcm_kernel(xp, seq, *angles):
    return dcm_kernel(xp, *euler_quaternion_kernel(xp, seq, *angles))


def euler_to_quaternion(angles, sequence='321'):
    """
    Quaternion of Euler angles.

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        rad, in digit order ``(t1, t2, t3)`` (for ``'321'``: yaw, pitch, roll); any finite
        values (see the module docstring).
    sequence : str
        One of :data:`EULER_SEQUENCES`.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        Unit ``(x, y, z, w)`` = ``q_a(t1) (x) q_b(t2) (x) q_c(t3)`` (the sign of ``w`` follows the
        product; apply :func:`quaternion_canonical` for ``w >= 0``).

    Raises
    ------
    ValueError
        Unknown sequence, non-finite angles or a wrong shape.

    """
    seq = sequence_row(sequence)
    values, count = _dispatch.finite_rows(angles, (3,), 'angles')
    if count is None:
        return np.array(euler_quaternion_kernel(MATH, seq, *values))
    kernel = _dispatch.bind(euler_quaternion_kernel, seq)
    return _dispatch.evaluate(kernel, (values,), (4,), count)[0]


def euler_to_dcm(angles, sequence='321'):
    """
    Direction cosine matrix ``C = Q_c(t3) Q_b(t2) Q_a(t1)`` of Euler angles.

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        rad, digit order.
    sequence : str
        One of :data:`EULER_SEQUENCES`.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)
        ``C`` (inertial to body); computed through the quaternion, which is exact to round-off.

    """
    seq = sequence_row(sequence)
    angle_values = _dispatch.finite_rows(angles, (3,), 'angles')
    return _dispatch.run(_dispatch.bind(_euler_dcm_kernel, seq), (angle_values,), ((3, 3),))[0]


def _to_euler(kernel, seq, values, count, return_singular):
    if count is None:
        t1, t2, t3, singular = kernel(MATH, seq, *values)
        return (np.array((t1, t2, t3)), singular) if return_singular else np.array((t1, t2, t3))
    angles, flags = _dispatch.evaluate(_dispatch.bind(kernel, seq), (values,), (3, 1), count)
    return (angles, flags[:, 0] != 0.0) if return_singular else angles


def quaternion_to_euler(q, sequence='321', return_singular=False):
    """
    Euler angles of a quaternion.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        ``(x, y, z, w)``, any non-zero norm; ``q`` and ``-q`` give the same angles.
    sequence : str
        One of :data:`EULER_SEQUENCES`.
    return_singular : bool
        Also return the gimbal-lock flag.

    Returns
    -------
    angles : numpy.ndarray, shape (3,) or (N, 3)
        rad, digit order, in the ranges of the module docstring; at gimbal lock ``t3 = 0``.
    singular : bool or numpy.ndarray of bool, shape (N,)
        Only with ``return_singular``: the middle angle is within
        :data:`GIMBAL_LOCK_TOLERANCE` of its singular value.

    Raises
    ------
    ValueError
        Unknown sequence, zero or non-finite ``q``.

    """
    seq = sequence_row(sequence)
    values, count = checked_quaternions(q)
    return _to_euler(quaternion_euler_kernel, seq, values, count, return_singular)


def dcm_to_euler(C, sequence='321', return_singular=False):
    """
    Euler angles of a direction cosine matrix (through Shepperd's quaternion).

    Parameters
    ----------
    C : array_like, shape (3, 3) or (N, 3, 3)
        ``C = R^T``, a rotation within :data:`ORTHONORMALITY_TOLERANCE`.
    sequence : str
        One of :data:`EULER_SEQUENCES`.
    return_singular : bool
        Also return the gimbal-lock flag.

    Returns
    -------
    angles : numpy.ndarray, shape (3,) or (N, 3)
        rad, digit order (see :func:`quaternion_to_euler`).
    singular : bool or numpy.ndarray of bool, shape (N,)
        Only with ``return_singular``.

    Raises
    ------
    NotARotationError
        ``C`` is not a rotation.
    ValueError
        Unknown sequence.

    """
    seq = sequence_row(sequence)
    values, count = checked_matrices(C, 'C')
    return _to_euler(_dcm_euler_kernel, seq, values, count, return_singular)


def orbit_elements_to_dcm(raan, inclination, arg_periapsis):
    """
    Build the lecture's ``^PF Q ^GE``: geocentric-equatorial to perifocal components.

    ``Q_3(omega) Q_1(i) Q_3(Omega)``, i.e. :func:`euler_to_dcm` of ``(Omega, i, omega)``, 3-1-3.

    Parameters
    ----------
    raan : float or array_like, shape (N,)
        Right ascension of the ascending node ``Omega``, rad.
    inclination : float or array_like, shape (N,)
        ``i``, rad.
    arg_periapsis : float or array_like, shape (N,)
        Argument of periapsis ``omega``, rad.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)

    """
    angles = np.stack(np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                            for a in (raan, inclination, arg_periapsis))),
                      axis=-1)
    return euler_to_dcm(angles, '313')


__all__ = ['EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE', 'euler_to_quaternion', 'euler_to_dcm',
           'quaternion_to_euler', 'dcm_to_euler', 'orbit_elements_to_dcm']
