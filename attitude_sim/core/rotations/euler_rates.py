# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Euler-angle rates <-> body rates for all 12 sequences (the lecture's eq. (30) and (31)).

For a sequence ``'abc'`` with ``C = Q_c(t3) Q_b(t2) Q_a(t1)`` each angle rate spins the body
about the axis it belongs to, seen in the current body axes::

    omega = Q_c(t3) Q_b(t2) e_a t1' + Q_c(t3) e_b t2' + e_c t3' = B(t2, t3) t'

For 3-2-1 this is eq. (30): ``omega_1 = phi' - sin(theta) psi'``,
``omega_2 = cos(phi) theta' + sin(phi) cos(theta) psi'``,
``omega_3 = -sin(phi) theta' + cos(phi) cos(theta) psi'``. The inverse, eq. (31), is
``B^-1 = [b2 x b3, b3 x b1, b1 x b2]^T / det B`` with ``det B = +-cos(t2)`` (Tait-Bryan) or
``+-sin(t2)`` (proper Euler): singular at gimbal lock, which is detected with
:data:`EULER_RATE_SINGULARITY_TOLERANCE` rather than divided by.

"""

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations.elementary import apply_elementary
from attitude_sim.core.rotations.euler import sequence_row
import numpy as np

#: Smallest ``|det B|`` = ``|cos t2|`` (Tait-Bryan) or ``|sin t2|`` (proper) for which
#: :func:`body_rates_to_euler_rates` divides. The rates grow as ``|omega| / |det B|``, and the
#: first and third angles recovered from a quaternion carry round-off ~1e-16 / |det B|, so below
#: 1e-6 the rates (>= 1e6 |omega|) would carry relative errors beyond ~1e-4: flagged instead.
EULER_RATE_SINGULARITY_TOLERANCE = 1e-6

_V = (3,)


class EulerRateSingularityError(ValueError):
    """Euler-angle rates requested where they are undefined (gimbal lock)."""


def _columns(xp, seq, t2, t3):
    """Return the columns ``b1, b2, b3`` of ``B`` (each a list of 3 components)."""
    (c2, s2), (c3, s3) = xp.cos_sin(t2), xp.cos_sin(t3)
    unit = [[0.0, 0.0, 0.0] for _ in range(3)]
    for axis in range(3):
        unit[axis][axis] = 1.0
    b3 = unit[seq.third]
    b2 = apply_elementary(seq.third, c3, s3, unit[seq.second])
    b1 = apply_elementary(seq.third, c3, s3,
                          apply_elementary(seq.second, c2, s2, unit[seq.first]))
    return b1, b2, b3


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _body_rates_kernel(xp, seq, t1, t2, t3, r1, r2, r3):
    b1, b2, b3 = _columns(xp, seq, t2, t3)
    return tuple(b1[i] * r1 + b2[i] * r2 + b3[i] * r3 for i in range(3))


def _euler_rates_kernel(xp, seq, t1, t2, t3, w1, w2, w3):
    b1, b2, b3 = _columns(xp, seq, t2, t3)
    rows = (_cross(b2, b3), _cross(b3, b1), _cross(b1, b2))
    determinant = _dot(b1, rows[0])
    singular = xp.fabs(determinant) < EULER_RATE_SINGULARITY_TOLERANCE
    inverse = xp.where(singular, 0.0, 1.0 / xp.where(singular, 1.0, determinant))
    omega = (w1, w2, w3)
    return tuple(_dot(row, omega) * inverse + 0.0 for row in rows) + (singular,)


def _linear(kernel, sequence, angles, rates, names, shapes):
    """
    Run ``kernel`` on angles and rates; return its outputs, the first scaled back.

    The rates go in split into a power of two and the rest (see :mod:`._dispatch`), so that
    no finite rate overflows inside the kernel; the first output is scaled back, and one beyond
    the float range is refused with :class:`OutOfRangeError`.
    """
    seq = sequence_row(sequence)
    angle_values = _dispatch.finite_rows(angles, _V, names[0])
    rate_values, rate_count = _dispatch.finite_rows(rates, _V, names[1])
    rate_values, exponents = _dispatch.split_exponent(rate_values, rate_count)
    outputs = _dispatch.run(_dispatch.bind(kernel, seq),
                            (angle_values, (rate_values, rate_count)), shapes, names)
    outputs[0] = _dispatch.restore(outputs[0], exponents, f'the rates computed from {names[1]}')
    return outputs


def euler_rates_to_body_rates(angles, angle_rates, sequence='321'):
    """
    Body rates ``omega = B(angles) angle_rates`` (eq. (30) for 3-2-1).

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        rad, digit order (``'321'``: yaw, pitch, roll).
    angle_rates : array_like, shape (3,) or (N, 3)
        rad/s, digit order (``'321'``: ``(psi', theta', phi')``); a single row of either input
        is broadcast over the other's batch.
    sequence : str
        One of :data:`EULER_SEQUENCES`.

    Returns
    -------
    numpy.ndarray, shape (3,) or (N, 3)
        Angular velocity of the body relative to the inertial frame, body axes, rad/s.

    Raises
    ------
    ValueError
        Non-finite input, a wrong shape, an unknown sequence or batch sizes that differ.
    OutOfRangeError
        A body rate would exceed the float range (angle rates near 1e308 rad/s).

    """
    return _linear(_body_rates_kernel, sequence, angles, angle_rates, ('angles', 'angle_rates'),
                   (_V,))[0]


def body_rates_to_euler_rates(angles, omega, sequence='321', return_singular=False):
    """
    Euler-angle rates ``B(angles)^-1 omega`` (eq. (31) for 3-2-1).

    Parameters
    ----------
    angles : array_like, shape (3,) or (N, 3)
        rad, digit order.
    omega : array_like, shape (3,) or (N, 3)
        Body rates, body axes, rad/s; a single row of either input is broadcast.
    sequence : str
        One of :data:`EULER_SEQUENCES`.
    return_singular : bool
        Return ``(rates, singular)`` instead of raising at gimbal lock.

    Returns
    -------
    rates : numpy.ndarray, shape (3,) or (N, 3)
        rad/s, digit order. Rows flagged singular are 0.0 (not a rate: check the flag).
    singular : bool or numpy.ndarray of bool, shape (N,)
        Only with ``return_singular``: ``|cos t2|`` (Tait-Bryan) or ``|sin t2|`` (proper) is
        below :data:`EULER_RATE_SINGULARITY_TOLERANCE`.

    Raises
    ------
    EulerRateSingularityError
        Without ``return_singular``, if the input (any row of a batch) is singular.
    OutOfRangeError
        With or without ``return_singular``: a rate would exceed the float range (the rates
        grow as ``|omega| / |det B|``, so this takes ``|omega|`` above ~1e302 rad/s near the
        singularity, ~1e308 rad/s elsewhere). Both are ValueErrors.
    ValueError
        Non-finite input, a wrong shape, an unknown sequence or batch sizes that differ.

    """
    rates, singular = _linear(_euler_rates_kernel, sequence, angles, omega, ('angles', 'omega'),
                              (_V, ()))
    singular = bool(singular) if rates.ndim == 1 else singular != 0.0
    if return_singular:
        return rates, singular
    if np.any(singular):
        where = '' if rates.ndim == 1 else (
            f' in {int(np.sum(singular))} of {len(singular)} rows (first at index '
            f'{int(np.argmax(singular))})')
        raise EulerRateSingularityError(
            f'Euler-angle rates of sequence {sequence} are undefined at gimbal lock{where}: '
            f'the middle angle is within {EULER_RATE_SINGULARITY_TOLERANCE:g} of singular; '
            'pass return_singular=True to get a flag instead')
    return rates


__all__ = ['EULER_RATE_SINGULARITY_TOLERANCE', 'EulerRateSingularityError',
           'euler_rates_to_body_rates', 'body_rates_to_euler_rates']
