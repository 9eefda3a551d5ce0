# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Direction cosine matrices: quaternion <-> DCM and rotation matrix, validation.

``R = R(q)`` maps body components to inertial components (``v_I = R v_B``); the lecture's
direction cosine matrix is its transpose, ``C = ^B Q ^I = R^T`` (inertial to body). A matrix is
accepted as a rotation when ``max|C C^T - I| <= tolerance`` and ``det C > 0``; every function
that reads a matrix checks this (:func:`validate_dcm` can project onto the rotations instead).

A matrix accepted within the tolerance is read as the rotation nearest to it (the orthogonal
polar factor: the nearest in the Frobenius norm, ``U V^T`` for ``C = U S V^T``). Noise that
makes a matrix non-orthonormal would otherwise move Shepperd's quaternion by about as much as
the noise, and near a singularity (gimbal lock, phi = 0 or pi) that decides whether the
attitude is flagged: a DCM at 3-2-1 pitch 90 deg with 4e-10 of noise on ``C13`` would come back
unflagged, with a yaw and roll of +-2.6 rad of which only the difference means anything. So the
conversions from a matrix first take one step of the polar iteration, ``C <- (3 I - C C^T) C / 2``,
when ``max|C C^T - I|`` exceeds :data:`NEAREST_ROTATION_THRESHOLD`: for ``C = P Q`` with ``P``
symmetric and within ``e`` of ``I`` the step leaves ``Q`` with an error of ``(3/2) e^2``, below
1e-18 for any accepted matrix. Their singularity flags then use the same tolerances as
quaternion input, applied to that rotation (the rotation a matrix approximates is the one it
stands for; noise that is itself a rotation cannot be told from one, as for a quaternion).

"""

import math

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import canonical_kernel, checked_quaternions
import numpy as np

#: Default ``tolerance`` of :func:`validate_dcm` and of every function that reads a DCM:
#: largest accepted ``max|C C^T - I|``. Round-off of products of a few rotations is ~1e-15;
#: matrices typed with 6 to 10 digits miss by far more and must be projected explicitly.
ORTHONORMALITY_TOLERANCE = 1e-9

#: max|C C^T - I| above which a matrix is replaced by its nearest rotation before it is
#: converted (see the module docstring); below it, the step would change entries by round-off.
NEAREST_ROTATION_THRESHOLD = 1e-14

_M = (3, 3)


class NotARotationError(ValueError):
    """A matrix that is not a proper rotation: not orthonormal, a reflection, or non-finite."""


def rotation_matrix_kernel(xp, x, y, z, w):
    """Entries of ``R(q)``, row-major, for any non-zero ``q`` (normalised by ``2 / |q|^2``)."""
    scale = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * scale, y * scale, z * scale
    xx, yy, zz = x * xs, y * ys, z * zs
    xy, xz, yz = x * ys, x * zs, y * zs
    wx, wy, wz = w * xs, w * ys, w * zs
    return (1.0 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1.0 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1.0 - (xx + yy))


def dcm_kernel(xp, x, y, z, w):
    """Entries of ``C(q) = R(q)^T``, row-major."""
    # R(conj(q)) = R(-x, -y, -z, w) = R(x, y, z, -w): R is even in q (one negation, not three).
    return rotation_matrix_kernel(xp, x, y, z, -w)


# Shepperd's method: four formulas for 4 q_m q, each exact when its |q_m| is the largest
# (1 + trace = 4 w^2, 1 + 2 r_ii - trace = 4 q_i^2); picking the largest keeps every division
# well away from zero. Each builder takes the nine entries of R, row-major.
_SHEPPERD = (
    lambda r00, r01, r02, r10, r11, r12, r20, r21, r22: (
        r21 - r12, r02 - r20, r10 - r01, 1.0 + r00 + r11 + r22),
    lambda r00, r01, r02, r10, r11, r12, r20, r21, r22: (
        1.0 + r00 - r11 - r22, r01 + r10, r02 + r20, r21 - r12),
    lambda r00, r01, r02, r10, r11, r12, r20, r21, r22: (
        r01 + r10, 1.0 - r00 + r11 - r22, r12 + r21, r02 - r20),
    lambda r00, r01, r02, r10, r11, r12, r20, r21, r22: (
        r02 + r20, r12 + r21, 1.0 - r00 - r11 + r22, r10 - r01),
)


def shepperd_kernel(xp, *r):
    """Return the unit quaternion (either sign) of the rotation matrix ``R`` given row-major."""
    case = xp.argmax((r[0] + r[4] + r[8], r[0], r[4], r[8]))
    x, y, z, w = xp.choose(case, _SHEPPERD, r)
    scale = 1.0 / xp.sqrt(x * x + y * y + z * z + w * w)
    return x * scale, y * scale, z * scale, w * scale


def _rotation_matrix_quaternion_kernel(xp, *r):
    return canonical_kernel(xp, *shepperd_kernel(xp, *r))


def _dcm_quaternion_kernel(xp, *c):
    # Shepperd on C gives q' with R(q') = C = R(q)^T, so q = conj(q').
    x, y, z, w = shepperd_kernel(xp, *c)
    return canonical_kernel(xp, -x, -y, -z, w)


def _gram_kernel(xp, c00, c01, c02, c10, c11, c12, c20, c21, c22):
    """Return the six distinct entries of ``G = C C^T``: ``g00, g11, g22, g01, g02, g12``."""
    return (c00 * c00 + c01 * c01 + c02 * c02, c10 * c10 + c11 * c11 + c12 * c12,
            c20 * c20 + c21 * c21 + c22 * c22, c00 * c10 + c01 * c11 + c02 * c12,
            c00 * c20 + c01 * c21 + c02 * c22, c10 * c20 + c11 * c21 + c12 * c22)


def _orthonormality_kernel(xp, *c):
    # max|C C^T - I| over the six distinct entries, and det C = r0 . (r1 x r2). (Entries whose
    # squares overflow make a diagonal term inf, so the maximum is inf or NaN: refused.)
    g00, g11, g22, g01, g02, g12 = _gram_kernel(xp, *c)
    deviation = xp.largest(xp.fabs(g00 - 1.0), xp.fabs(g11 - 1.0), xp.fabs(g22 - 1.0),
                           xp.fabs(g01), xp.fabs(g02), xp.fabs(g12))
    c00, c01, c02, c10, c11, c12, c20, c21, c22 = c
    determinant = (c00 * (c11 * c22 - c12 * c21) - c01 * (c10 * c22 - c12 * c20)
                   + c02 * (c10 * c21 - c11 * c20))
    return deviation, determinant


def _nearest_rotation_kernel(xp, *c):
    # One step of the polar iteration, C (3 I - C^T C) / 2 = A C with A = (3 I - C C^T) / 2.
    g00, g11, g22, g01, g02, g12 = _gram_kernel(xp, *c)
    a = ((1.5 - 0.5 * g00, -0.5 * g01, -0.5 * g02),
         (-0.5 * g01, 1.5 - 0.5 * g11, -0.5 * g12),
         (-0.5 * g02, -0.5 * g12, 1.5 - 0.5 * g22))
    return tuple(a[i][0] * c[j] + a[i][1] * c[3 + j] + a[i][2] * c[6 + j]
                 for i in range(3) for j in range(3))


def _defects(deviation, determinant, tolerance, check_orthonormal=True):
    """Why one matrix is not a rotation, or '' if it is."""
    reasons = []
    if check_orthonormal and not deviation <= tolerance:
        reasons.append(f'not orthonormal: max|C C^T - I| = {deviation:.3g} > tolerance '
                       f'{tolerance:g}')
    if not determinant > 0.0:
        reasons.append(f'det = {determinant:.6g}' + (
            ' < 0: a reflection, not a rotation' if determinant < 0.0 else ': degenerate'))
    return '; '.join(reasons)


def checked_matrices(matrix, name='C', tolerance=ORTHONORMALITY_TOLERANCE,
                     check_orthonormal=True, nearest=True):
    """
    Coerce ``matrix`` to one 3x3 or a batch of row-major entries; refuse non-rotations.

    Returns ``(values, count)`` as :func:`_dispatch.rows`; with ``nearest``, each matrix
    farther than :data:`NEAREST_ROTATION_THRESHOLD` from orthonormal is replaced by its
    nearest rotation (see the module docstring).

    Raises
    ------
    NotARotationError
        Non-finite entries, ``max|C C^T - I| > tolerance`` (unless ``check_orthonormal`` is
        False), or ``det <= 0``; the message names the first offending matrix and its defect.

    """
    values = _dispatch.plain_floats(matrix, _M)
    count = None
    if values is None:
        values, count = _dispatch.rows(matrix, _M, name)
    if count is None:
        # sum() is NaN or inf if any entry is (or if huge entries overflow: then the
        # orthonormality check below refuses the matrix anyway).
        if not math.isfinite(sum(values)) and not all(map(math.isfinite, values)):
            raise NotARotationError(f'{name} has non-finite entries: {values}')
        deviation, determinant = _orthonormality_kernel(MATH, *values)
        if not ((deviation <= tolerance or not check_orthonormal) and determinant > 0.0):
            reasons = _defects(deviation, determinant, tolerance, check_orthonormal)
            raise NotARotationError(f'{name} is not a rotation matrix: {reasons}')
        if nearest and deviation > NEAREST_ROTATION_THRESHOLD:
            values = _nearest_rotation_kernel(MATH, *values)
        return values, count
    with np.errstate(invalid='ignore', over='ignore'):  # non-finite rows are reported below
        deviation, determinant = _dispatch.evaluate(_orthonormality_kernel, (values,), (1, 1),
                                                    count)
    deviation, determinant = deviation[:, 0], determinant[:, 0]
    finite = np.isfinite(values).all(axis=1)
    bad = ~(finite & (determinant > 0.0))
    if check_orthonormal:
        bad |= ~(deviation <= tolerance)
    if bad.any():
        index = int(np.argmax(bad))
        reasons = 'non-finite entries' if not finite[index] else _defects(
            deviation[index], determinant[index], tolerance, check_orthonormal)
        raise NotARotationError(f'{name}: {int(bad.sum())} of {count} matrices are not rotations '
                                f'(first at index {index}: {reasons})')
    noisy = deviation > NEAREST_ROTATION_THRESHOLD if nearest else None
    if nearest and noisy.any():
        values = values.copy()
        values[noisy] = _dispatch.evaluate(_nearest_rotation_kernel, (values[noisy],), (9,),
                                           int(noisy.sum()))[0]
    return values, count


def orthonormality_error(C):
    """
    Return ``max|C C^T - I|`` of one matrix (a float) or a batch (shape ``(N,)``).

    Non-finite entries, or entries whose squares overflow, give ``inf``.
    """
    values, count = _dispatch.rows(C, _M, 'C')
    with np.errstate(invalid='ignore', over='ignore'):
        deviation = _dispatch.run(_orthonormality_kernel, ((values, count),), ((), ()))[0]
    return np.where(np.isnan(deviation), math.inf, deviation) if count is not None else (
        deviation if deviation == deviation else math.inf)  # NaN: overflowed or non-finite


def validate_dcm(C, tolerance=ORTHONORMALITY_TOLERANCE, project=False):
    """
    Check that ``C`` is a rotation matrix (DCM); optionally project it onto the rotations.

    Parameters
    ----------
    C : array_like, shape (3, 3) or (N, 3, 3)
        Also valid for ``R``: a matrix is a rotation iff its transpose is.
    tolerance : float
        Largest accepted ``max|C C^T - I|`` (dimensionless).
    project : bool
        If True, return the nearest rotation in the Frobenius norm (polar decomposition by SVD:
        ``U V^T`` for ``C = U S V^T``) of every matrix instead of refusing non-orthonormal ones.
        Matrices with ``det <= 0`` are still refused (their nearest rotation is not near).

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)
        ``C`` as float64 (unchanged), or its projection.

    Raises
    ------
    NotARotationError
        Naming the defect: ``max|C C^T - I|`` and the tolerance, ``det < 0`` (a reflection),
        ``det = 0`` or non-finite entries; for a batch, how many and the first index.

    """
    values, count = checked_matrices(C, 'C', tolerance, check_orthonormal=not project,
                                     nearest=False)
    matrices = np.array(values).reshape(_M) if count is None else values.reshape(-1, 3, 3)
    if not project:
        return matrices
    u, _, vt = np.linalg.svd(matrices)
    # U V^T has det +1 for det C > 0, except where C is so close to singular that round-off
    # decides: then flip the direction of the smallest singular value (the nearest rotation).
    u[..., :, 2] *= np.sign(np.linalg.det(u @ vt))[..., None]
    return u @ vt


def _quaternion_matrix(kernel, q):
    """``kernel``'s matrix (``R`` or ``C``) of one quaternion or a batch."""
    values, count = checked_quaternions(q)
    if count is None:
        return _dispatch.matrix_of(kernel(MATH, *values))
    return _dispatch.evaluate(kernel, (values,), (9,), count)[0].reshape(count, 3, 3)


def quaternion_to_rotation_matrix(q):
    """
    Rotation matrix ``R(q)``: body components to inertial components, ``v_I = R v_B``.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        ``(x, y, z, w)``, any non-zero norm (normalised).

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
    return _quaternion_matrix(rotation_matrix_kernel, q)


def quaternion_to_dcm(q):
    """
    Direction cosine matrix ``C = R(q)^T``: inertial components to body components.

    Parameters
    ----------
    q : array_like, shape (4,) or (N, 4)
        ``(x, y, z, w)``, any non-zero norm (normalised).

    Returns
    -------
    numpy.ndarray, shape (3, 3) or (N, 3, 3)

    Raises
    ------
    ValueError
        Zero or non-finite ``q``.

    """
    return _quaternion_matrix(dcm_kernel, q)


def rotation_matrix_to_quaternion(R):
    """
    Convert a rotation matrix ``R`` to its quaternion (Shepperd's largest-component method).

    Parameters
    ----------
    R : array_like, shape (3, 3) or (N, 3, 3)
        Rotation matrix, orthonormal within :data:`ORTHONORMALITY_TOLERANCE`, ``det > 0``.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        ``(x, y, z, w)``, canonical sign (see :func:`quaternion_canonical`: ``w >= 0``).

    Raises
    ------
    NotARotationError
        ``R`` is not a rotation (see :func:`validate_dcm`; project it first if it is close).

    """
    values, count = checked_matrices(R, 'R')
    if count is None:
        return np.array(_rotation_matrix_quaternion_kernel(MATH, *values))
    return _dispatch.evaluate(_rotation_matrix_quaternion_kernel, (values,), (4,), count)[0]


def dcm_to_quaternion(C):
    """
    Convert a DCM to the quaternion ``q`` with ``C = R(q)^T`` (Shepperd's method).

    Parameters
    ----------
    C : array_like, shape (3, 3) or (N, 3, 3)
        Direction cosine matrix, orthonormal within :data:`ORTHONORMALITY_TOLERANCE`,
        ``det > 0``.

    Returns
    -------
    numpy.ndarray, shape (4,) or (N, 4)
        ``(x, y, z, w)``, canonical sign (``w >= 0``).

    Raises
    ------
    NotARotationError
        ``C`` is not a rotation (see :func:`validate_dcm`; project it first if it is close).

    """
    values, count = checked_matrices(C, 'C')
    if count is None:
        return np.array(_dcm_quaternion_kernel(MATH, *values))
    return _dispatch.evaluate(_dcm_quaternion_kernel, (values,), (4,), count)[0]


__all__ = ['NEAREST_ROTATION_THRESHOLD', 'NotARotationError', 'ORTHONORMALITY_TOLERANCE',
           'orthonormality_error', 'quaternion_to_rotation_matrix', 'quaternion_to_dcm',
           'dcm_to_quaternion', 'rotation_matrix_to_quaternion', 'validate_dcm']
