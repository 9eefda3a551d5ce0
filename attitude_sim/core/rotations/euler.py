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

Gimbal lock: when ``t2`` is within :data:`GIMBAL_LOCK_TOLERANCE` of its singular value (+-pi/2
Tait-Bryan, 0 or pi proper) only ``t1 +- t3`` is defined; then ``t3 = 0``, ``t1`` carries the
whole rotation, and ``return_singular=True`` reports the flag. Never NaN.

"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import FLOAT64, MATH, SAFE_NORM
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
    u, v = 0.5 * (t1 + seq.sign3 * t3), 0.5 * (t1 - seq.sign3 * t3)
    c2, s2 = xp.cos_sin(0.5 * t2)
    if seq.proper:
        z1, z2 = xp.rect(c2, u), xp.rect(s2, v)
    else:
        zp, zq = xp.rect(c2 - s2, u), xp.rect(c2 + s2, v)
        z1, z2 = 0.5 * (zq + zp), 0.5 * (zq - zp)
    components = [z1.imag, z1.imag, z1.imag]
    components[seq.first] = z1.imag
    components[seq.second] = z2.real
    components[seq.other] = seq.parity * z2.imag
    return components[0], components[1], components[2], z1.real


def quaternion_euler_kernel(xp, seq, x, y, z, w):
    """Return the angles ``(t1, t2, t3)`` and the gimbal-lock flag of any non-zero ``q``."""
    v = (x, y, z)
    z1 = w + 1j * v[seq.first]
    z2 = v[seq.second] + 1j * (seq.parity * v[seq.other])
    zp, zq = (z1, z2) if seq.proper else (z1 - z2, z1 + z2)
    size_p, size_q = xp.modulus(zp), xp.modulus(zq)
    if seq.proper:
        middle = 2.0 * xp.atan2(size_q, size_p)
    else:
        # sin t2 = 2 Re(z1 conj z2), cos t2 = |P| |Q| (for unit q): accurate at t2 = 0 too.
        middle = xp.atan2(2.0 * (z1 * z2.conjugate()).real, size_p * size_q)
    # t2 is within GIMBAL_LOCK_TOLERANCE of singular iff atan2(smaller, larger) of |P|, |Q| is
    # within half of it. The argument of the vanishing one is undefined: t3 = 0, and t1 takes
    # the whole rotation, twice the argument of the other one (so replace the vanishing one).
    p_small, q_small = size_p < _LOCK_RATIO * size_q, size_q < _LOCK_RATIO * size_p
    singular = p_small | q_small
    zq = xp.where(q_small, zp, zq)
    zp = xp.where(p_small, zq, zp)
    # t1 = u + v = arg(P Q), s3 t3 = u - v = arg(P conj Q): in (-pi, pi] without wrapping,
    # except atan2's -pi (from -0.0 or a tiny negative imaginary part), which is +pi here.
    # (Booleans act as 0/1; adding 0.0 turns the -0.0 of a zero t3 into 0.0.)
    first = xp.phase(zp * zq)
    third = seq.sign3 * xp.phase(zp * zq.conjugate()) * (1.0 - singular)
    first = first + _TAU * (first <= -math.pi)
    third = third + _TAU * (third <= -math.pi)
    return first, middle + 0.0, third, singular


def _single_quaternion_to_euler_function(seq):
    """
    Build the one-quaternion fast path of :func:`quaternion_euler_kernel` for ``seq``.

    The per-sample path (nodes convert every published attitude): the kernel's formulas in
    real arithmetic (``zp = a + ib``, ``zq = c + id`` written out; the same results to
    round-off, the moduli from ``math.hypot``) with the sequence's axes bound, without the
    general path's layers, complex objects or the backend's ``where`` calls. The
    function ``(q, return_singular)`` returns what :func:`quaternion_to_euler` returns, or None
    for anything but one finite, safely-scaled quaternion (a float64 array or a tuple/list of
    Python floats): the general path then coerces the input or raises.
    """
    first, second, _, other, parity, proper, sign3 = seq
    # Names the function uses, bound here: a closure cell is read faster than a global (or a
    # module attribute), which is a tenth of this function's 1 us.
    hypot, atan2, array, ndarray, float64 = math.hypot, math.atan2, np.array, np.ndarray, FLOAT64
    low, high, ratio, tau, minus_pi = SAFE_NORM[0], SAFE_NORM[1], _LOCK_RATIO, _TAU, -math.pi
    four_floats = (float,) * 4

    def quaternion_to_euler_single(q, return_singular):
        if type(q) is ndarray and q.shape == (4,) and q.dtype is float64:
            values = q.tolist()
        elif (type(q) in (tuple, list) and len(q) == 4
              and (type(q[0]), type(q[1]), type(q[2]), type(q[3])) == four_floats):
            values = q  # a state tuple or message fields: no array needed
        else:
            return None
        w, z1_imag, z2_real, z2_imag = (values[3], values[first], values[second],
                                        parity * values[other])
        if proper:
            a, b, c, d = w, z1_imag, z2_real, z2_imag
        else:
            a, b, c, d = w - z2_real, z1_imag - z2_imag, w + z2_real, z1_imag + z2_imag
        size_p, size_q = hypot(a, b), hypot(c, d)
        # |q| <= |P| + |Q| <= 2 |q|: the range check of checked_quaternions, up to a factor 2
        # (and NaN or inf fail it).
        if not low < size_p + size_q < high:
            return None
        if proper:
            middle = 2.0 * atan2(size_q, size_p)
        else:
            middle = atan2(2.0 * (w * z2_real + z1_imag * z2_imag), size_p * size_q)
        if size_p < ratio * size_q:
            t1, t3, singular = atan2(c * d + d * c, c * c - d * d), 0.0, True
        elif size_q < ratio * size_p:
            t1, t3, singular = atan2(a * b + b * a, a * a - b * b), 0.0, True
        else:
            t1 = atan2(a * d + b * c, a * c - b * d)
            t3, singular = sign3 * atan2(b * c - a * d, a * c + b * d), False
        # atan2's -pi (from -0.0 or a tiny negative imaginary part) is +pi here; + 0.0 turns
        # a -0.0 angle into 0.0, as in the kernel.
        angles = array((t1 + tau if t1 <= minus_pi else t1 + 0.0, middle + 0.0,
                        t3 + tau if t3 <= minus_pi else t3 + 0.0))
        return (angles, singular) if return_singular else angles

    return quaternion_to_euler_single


_SINGLE_TO_EULER = {name: _single_quaternion_to_euler_function(row)
                    for name, row in _TABLE.items()}


def _single_euler_to_quaternion_function(seq):
    """
    Build the one-triple fast path of :func:`euler_quaternion_kernel` for ``seq``.

    The kernel's operations in real arithmetic (``cmath.rect(r, a)`` is ``(r cos a, r sin a)``)
    with the sequence bound, like :func:`_single_quaternion_to_euler_function`. The function
    returns the quaternion of one finite float64 angle triple, or None for anything else.
    """
    first, second, _, other, parity, proper, sign3 = seq
    # Where x, y, z are among (z1.imag, z2.real, parity z2.imag): for '321' (first axis z,
    # second y, other x) x = parity z2.imag, y = z2.real, z = z1.imag, so slot = [2, 1, 0].
    slot = [0, 0, 0]
    slot[first], slot[second], slot[other] = 0, 1, 2
    slot_x, slot_y, slot_z = slot
    cos, sin, isfinite, array, ndarray, float64 = (math.cos, math.sin, math.isfinite, np.array,
                                                   np.ndarray, FLOAT64)

    def euler_to_quaternion_single(angles):
        if type(angles) is not ndarray or angles.shape != (3,) or angles.dtype is not float64:
            return None
        t1, t2, t3 = angles.tolist()
        if not isfinite(t1 + t2 + t3):
            return None
        u, v = 0.5 * (t1 + sign3 * t3), 0.5 * (t1 - sign3 * t3)
        half = 0.5 * t2
        c2, s2 = cos(half), sin(half)
        if proper:
            z1_real, z1_imag, z2_real, z2_imag = c2 * cos(u), c2 * sin(u), s2 * cos(v), s2 * sin(v)
        else:
            p, q = c2 - s2, c2 + s2
            zp_real, zp_imag, zq_real, zq_imag = p * cos(u), p * sin(u), q * cos(v), q * sin(v)
            z1_real, z1_imag = 0.5 * (zq_real + zp_real), 0.5 * (zq_imag + zp_imag)
            z2_real, z2_imag = 0.5 * (zq_real - zp_real), 0.5 * (zq_imag - zp_imag)
        parts = (z1_imag, z2_real, parity * z2_imag)
        return array((parts[slot_x], parts[slot_y], parts[slot_z], z1_real))

    return euler_to_quaternion_single


_SINGLE_TO_QUATERNION = {name: _single_euler_to_quaternion_function(row)
                         for name, row in _TABLE.items()}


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
        rad, in digit order ``(t1, t2, t3)`` (for ``'321'``: yaw, pitch, roll); any real values.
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
    try:
        single = _SINGLE_TO_QUATERNION[sequence]
    except (KeyError, TypeError):  # not a sequence's name: sequence_row says why
        single = None
    fast = single(angles) if single else None
    if fast is not None:
        return fast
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
    try:
        single = _SINGLE_TO_EULER[sequence]
    except (KeyError, TypeError):  # not a sequence's name: sequence_row says why
        single = None
    fast = single(q, return_singular) if single else None
    if fast is not None:
        return fast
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
