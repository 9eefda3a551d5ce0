# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Direction cosine matrices: quaternion <-> DCM and rotation matrix, validation.

``R = R(q)`` maps body components to inertial components (``v_I = R v_B``); the lecture's
direction cosine matrix is its transpose, ``C = ^B Q ^I = R^T`` (inertial to body). A matrix is
accepted as a rotation when ``max|C C^T - I| <= tolerance`` and ``det C > 0``; every function
that reads a matrix checks this (:func:`validate_dcm` can project onto the rotations instead).

"""

import math
import struct

from attitude_sim.core.rotations import _dispatch
from attitude_sim.core.rotations._dispatch import FLOAT64, MATH, SAFE_NORM
from attitude_sim.core.rotations.quaternion import canonical_kernel, checked_quaternions
import numpy as np

#: Default ``tolerance`` of :func:`validate_dcm` and of every function that reads a DCM:
#: largest accepted ``max|C C^T - I|``. Round-off of products of a few rotations is ~1e-15;
#: matrices typed with 6 to 10 digits miss by far more and must be projected explicitly.
ORTHONORMALITY_TOLERANCE = 1e-9

_M = (3, 3)


class NotARotationError(ValueError):
    """A matrix that is not a proper rotation: not orthonormal, a reflection, or non-finite."""


def rotation_matrix_kernel(xp, x, y, z, w):
    """Entries of ``R(q)``, row-major, for any non-zero ``q`` (normalised by ``2 / |q|^2``)."""
    return _rotation_matrix_entries(x, y, z, w, 2.0 / (x * x + y * y + z * z + w * w))


def _rotation_matrix_entries(x, y, z, w, scale):
    # scale = 2 / |q|^2, from the caller (the single path has |q| from its range check).
    xs, ys, zs = x * scale, y * scale, z * scale
    xx, yy, zz = x * xs, y * ys, z * zs
    xy, xz, yz = x * ys, x * zs, y * zs
    wx, wy, wz = w * xs, w * ys, w * zs
    return (1.0 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1.0 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1.0 - (xx + yy))


def dcm_kernel(xp, x, y, z, w):
    """Entries of ``C(q) = R(q)^T = R(conj(q))``, row-major."""
    return rotation_matrix_kernel(xp, -x, -y, -z, w)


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


def _orthonormality_kernel(xp, c00, c01, c02, c10, c11, c12, c20, c21, c22):
    # max|C C^T - I| over the six distinct entries, and det C = r0 . (r1 x r2).
    deviation = xp.largest(xp.fabs(c00 * c00 + c01 * c01 + c02 * c02 - 1.0),
                           xp.fabs(c10 * c10 + c11 * c11 + c12 * c12 - 1.0),
                           xp.fabs(c20 * c20 + c21 * c21 + c22 * c22 - 1.0),
                           xp.fabs(c00 * c10 + c01 * c11 + c02 * c12),
                           xp.fabs(c00 * c20 + c01 * c21 + c02 * c22),
                           xp.fabs(c10 * c20 + c11 * c21 + c12 * c22))
    determinant = (c00 * (c11 * c22 - c12 * c21) - c01 * (c10 * c22 - c12 * c20)
                   + c02 * (c10 * c21 - c11 * c20))
    return deviation, determinant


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
                     check_orthonormal=True):
    """
    Coerce ``matrix`` to one 3x3 or a batch of row-major entries; refuse non-rotations.

    Returns ``(values, count)`` as :func:`_dispatch.rows`.

    Raises
    ------
    NotARotationError
        Non-finite entries, ``max|C C^T - I| > tolerance`` (unless ``check_orthonormal`` is
        False), or ``det <= 0``; the message names the first offending matrix and its defect.

    """
    if type(matrix) is np.ndarray and matrix.shape == _M and matrix.dtype is FLOAT64:
        values, count = matrix.ravel().tolist(), None  # inlined: every one-matrix call
    else:
        values, count = _dispatch.rows(matrix, _M, name)
    if count is None:
        # sum() is NaN or inf if any entry is (or if huge entries overflow: then the
        # orthonormality check below refuses the matrix anyway).
        if not math.isfinite(sum(values)) and not all(map(math.isfinite, values)):
            raise NotARotationError(f'{name} has non-finite entries: {values}')
        deviation, determinant = _orthonormality_kernel(MATH, *values)
        if (deviation <= tolerance or not check_orthonormal) and determinant > 0.0:
            return values, count
        reasons = _defects(deviation, determinant, tolerance, check_orthonormal)
        raise NotARotationError(f'{name} is not a rotation matrix: {reasons}')
    with np.errstate(invalid='ignore', over='ignore'):  # non-finite rows are reported below
        deviation, determinant = _dispatch.evaluate(_orthonormality_kernel, (values,), (1, 1),
                                                    count)
    finite = np.isfinite(values).all(axis=1)
    bad = ~(finite & (determinant[:, 0] > 0.0))
    if check_orthonormal:
        bad |= ~(deviation[:, 0] <= tolerance)
    if bad.any():
        index = int(np.argmax(bad))
        reasons = 'non-finite entries' if not finite[index] else _defects(
            deviation[index, 0], determinant[index, 0], tolerance, check_orthonormal)
        raise NotARotationError(f'{name}: {int(bad.sum())} of {count} matrices are not rotations '
                                f'(first at index {index}: {reasons})')
    return values, count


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
    values, count = checked_matrices(C, 'C', tolerance, check_orthonormal=not project)
    matrices = np.array(values).reshape(_M) if count is None else values.reshape(-1, 3, 3)
    if not project:
        return matrices
    u, _, vt = np.linalg.svd(matrices)
    return u @ vt


# R(q) as ten products p = (xx, yy, zz, ww, xy, xz, yz, wx, wy, wz) times a constant 10 x 9
# matrix, over |q|^2: R00 = (ww + xx - yy - zz) / |q|^2, R01 = 2 (xy - wz) / |q|^2, ... A batch
# then costs 4 numpy operations for the products and one BLAS product that also writes the
# (N, 9) rows in place (a column-wise kernel costs 1.8x as much, half of it storing 9 strided
# columns). C(q) = R(conj(q)) flips the signs of the w products.
_PRODUCTS = ('xx', 'yy', 'zz', 'ww', 'xy', 'xz', 'yz', 'wx', 'wy', 'wz')
_R_ENTRIES = (
    {'ww': 1, 'xx': 1, 'yy': -1, 'zz': -1}, {'xy': 2, 'wz': -2}, {'xz': 2, 'wy': 2},
    {'xy': 2, 'wz': 2}, {'ww': 1, 'xx': -1, 'yy': 1, 'zz': -1}, {'yz': 2, 'wx': -2},
    {'xz': 2, 'wy': -2}, {'yz': 2, 'wx': 2}, {'ww': 1, 'xx': -1, 'yy': -1, 'zz': 1})


def _quadratic_form(conjugate):
    form = np.zeros((len(_PRODUCTS), len(_R_ENTRIES)))
    for column, entry in enumerate(_R_ENTRIES):
        for product, coefficient in entry.items():
            flip = -1 if conjugate and product.startswith('w') and product != 'ww' else 1
            form[_PRODUCTS.index(product), column] = flip * coefficient
    return form


_R_FORM, _C_FORM = _quadratic_form(False), _quadratic_form(True)


def _quadratic_chunk(c, form, products, inverse, out):
    # c: the chunk's quaternions as 4 (strided) rows; multiplying strided rows beats copying.
    p = products[:, :c.shape[1]]
    np.multiply(c, c, out=p[:4])
    np.multiply(c[0], c[1:3], out=p[4:6])
    np.multiply(c[1], c[2], out=p[6])
    np.multiply(c[3], c[:3], out=p[7:])
    np.divide(1.0, np.add.reduce(p[:4], axis=0, out=inverse), out=inverse)
    p *= inverse
    np.matmul(p.T, form, out=out)


def _quadratic_matrices(q, form, check_norms):
    """
    ``R(q)`` or ``C(q)`` (by ``form``) of a float64 ``(N, 4)`` batch, ``(N, 3, 3)``.

    With ``check_norms``, returns None if a quaternion's squared norm is non-finite or outside
    ``SAFE_NORM**2`` (the caller then refuses or rescales it).
    """
    count = len(q)
    matrices = np.empty((count, 9))
    products = np.empty((len(_PRODUCTS), min(_dispatch.CHUNK, count)))
    inverse_norms = np.empty(count)  # 1 / |q|^2, checked once at the end
    with np.errstate(over='ignore', divide='ignore', invalid='ignore'):  # refused below
        for start in range(0, count, _dispatch.CHUNK):
            _quadratic_chunk(q[start:start + _dispatch.CHUNK].T, form, products,
                             inverse_norms[start:start + _dispatch.CHUNK],
                             matrices[start:start + _dispatch.CHUNK])
    # |q|^2 within SAFE_NORM**2 <=> 1 / |q|^2 within (1 / SAFE_NORM[1]**2, 1 / SAFE_NORM[0]**2).
    if check_norms and count and not (inverse_norms.min() > 1.0 / SAFE_NORM[1] ** 2
                                      and inverse_norms.max() < 1.0 / SAFE_NORM[0] ** 2):
        return None
    return matrices.reshape(count, 3, 3)


def _single_matrix_function(conjugate):
    """
    Build the one-quaternion fast path of ``R(q)`` (``C(q)`` if ``conjugate``).

    The function takes one float64 quaternion with a norm in ``SAFE_NORM`` and returns its
    matrix, or None for anything else (the general path then coerces or raises). Its names are
    bound here (closure cells are read faster than globals).
    """
    # C(q) = R(conj(q)) = R(x, y, z, -w): R is even in q, and (-x, -y, -z, w) = -(x, y, z, -w).
    sign = -1.0 if conjugate else 1.0
    hypot, ndarray, float64, low, high = math.hypot, np.ndarray, FLOAT64, *SAFE_NORM
    pack, entries = struct.Struct('9d').pack, _rotation_matrix_entries

    def quaternion_matrix_single(q):
        if type(q) is ndarray and q.shape == (4,) and q.dtype is float64:
            x, y, z, w = q.tolist()
            norm = hypot(x, y, z, w)
            if low < norm < high:
                # An array over the nine packed entries: numpy's cheapest 3x3 of nine floats
                # (0.39 us; np.array + reshape 0.50 us).
                return ndarray(_M, float64, bytearray(pack(*entries(
                    x, y, z, sign * w, 2.0 / (norm * norm)))))
        return None

    return quaternion_matrix_single


_SINGLE_R, _SINGLE_C = _single_matrix_function(False), _single_matrix_function(True)


def _quaternion_matrix(q, conjugate):
    """``R(q)`` (or ``C(q)`` if ``conjugate``) of one quaternion or a batch."""
    form = _C_FORM if conjugate else _R_FORM
    if type(q) is np.ndarray and q.dtype is FLOAT64 and q.ndim == 2 and q.shape[1] == 4:
        matrices = _quadratic_matrices(q, form, True)
        if matrices is not None:
            return matrices
    values, count = checked_quaternions(q)
    if count is None:
        kernel = dcm_kernel if conjugate else rotation_matrix_kernel
        return np.array(kernel(MATH, *values)).reshape(_M)
    return _quadratic_matrices(values, form, False)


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
    matrix = _SINGLE_R(q)
    return _quaternion_matrix(q, conjugate=False) if matrix is None else matrix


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
    matrix = _SINGLE_C(q)
    return _quaternion_matrix(q, conjugate=True) if matrix is None else matrix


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


__all__ = ['NotARotationError', 'ORTHONORMALITY_TOLERANCE', 'quaternion_to_rotation_matrix',
           'quaternion_to_dcm', 'dcm_to_quaternion', 'rotation_matrix_to_quaternion',
           'validate_dcm']
