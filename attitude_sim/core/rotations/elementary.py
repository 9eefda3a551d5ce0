# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Elementary rotations of the lecture, ``Q_1``, ``Q_2``, ``Q_3`` (passive: they map components).

::

    Q_1(a) = [[1, 0, 0], [0, c, s], [0, -s, c]]
    Q_2(a) = [[c, 0, -s], [0, 1, 0], [s, 0, c]]
    Q_3(a) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]

All three follow one rule: with ``(m, n)`` the two axes after ``k`` in cyclic order,
``Q_k`` keeps ``v_k`` and maps ``(v_m, v_n)`` to ``(c v_m + s v_n, c v_n - s v_m)``. The 3-2-1
DCM is ``C = Q_1(phi) Q_2(theta) Q_3(psi)``; any sequence ``'abc'`` is
``Q_c(t3) Q_b(t2) Q_a(t1)``.

"""

import operator

from attitude_sim.core.rotations import _dispatch


def _axis_index(axis):
    try:
        index = operator.index(axis)
    except TypeError:
        index = None
    if index not in (1, 2, 3):
        raise ValueError(f'axis must be 1, 2 or 3; got {axis!r}')
    return index - 1


def _plane(axis):
    # The two axes m, n following ``axis`` cyclically: Q_axis acts on (v_m, v_n).
    return (axis + 1) % 3, (axis + 2) % 3


def apply_elementary(axis, cosine, sine, v):
    """Return ``Q_axis(a) v`` for ``v`` given as 3 components (0-based ``axis``)."""
    m, n = _plane(axis)
    out = list(v)
    out[m] = cosine * v[m] + sine * v[n]
    out[n] = cosine * v[n] - sine * v[m]
    return out


def _elementary_kernel(axis):
    m, n = _plane(axis)

    def kernel(xp, angle):
        cosine, sine = xp.cos_sin(angle)
        entries = [0.0] * 9
        entries[4 * axis] = 1.0
        entries[4 * m], entries[3 * m + n] = cosine, sine
        entries[3 * n + m], entries[4 * n] = -sine, cosine
        return entries
    return kernel


def elementary_dcm(axis, angle):
    """
    Build the elementary rotation matrix ``Q_axis(angle)`` of the lecture (passive).

    Parameters
    ----------
    axis : int
        1, 2 or 3 (x, y, z).
    angle : float or array_like, shape (N,)
        rad.

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)
        ``Q_axis(angle)``; ``R_axis(angle) = Q_axis(angle)^T`` is the active rotation.

    """
    kernel = _elementary_kernel(_axis_index(axis))
    return _dispatch.run(kernel, (_dispatch.finite_rows(angle, (), 'angle'),), ((3, 3),))[0]


__all__ = ['elementary_dcm']
