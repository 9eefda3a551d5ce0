# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
One rotation or a batch: input coercion, the two arithmetic backends and the batch driver.

Every public function of :mod:`attitude_sim.core.rotations` accepts one rotation (``q`` of shape
``(4,)``, ``C`` of shape ``(3, 3)``, angles ``(3,)``) or a batch (``(N, 4)``, ``(N, 3, 3)``,
``(N, 3)``). Each formula is written once, as a *kernel*: a function ``kernel(xp, *components)``
of scalar components that uses only real arithmetic (``+ - * /``, comparisons, booleans as 0
and 1) and the functions of the backend ``xp``. That one kernel is what runs, both ways:

- One rotation: the kernel on plain Python floats with :data:`MATH` (the ``math`` module).
  numpy's per-call overhead on arrays of 3 to 9 elements costs far more than the arithmetic,
  so this path makes no numpy temporaries; only the result is an array.
  :func:`plain_floats` takes a float64 array or a tuple/list of Python floats (a state tuple,
  message fields) with a few type checks; anything else goes through :func:`rows`.
- A batch: the kernel on numpy columns with :data:`NUMPY`, in chunks of :data:`CHUNK` rows
  (:func:`evaluate`), so that a formula's temporaries stay in the CPU cache.

Branches inside a kernel use ``xp.where`` (both sides are evaluated: a plain ``if`` for floats,
``numpy.where`` for columns), so a kernel keeps both sides finite and never divides by a zero
it does not select. Two functions of the numpy backend are not numpy's own, because those are
scalar loops here (~10-15 ns per element against ~1 ns for SIMD ones): ``cos_sin`` takes both
from one ``tan`` of the half angle, and ``hypot`` is ``sqrt(a^2 + b^2)`` (and ``norm`` is
``sqrt(a^2 + b^2 + c^2)``) on inputs scaled so that the squares stay finite.

Ranges: no finite input over- or underflows inside a kernel. Rows read as directions
(quaternions, axes) with norms outside :data:`SAFE_NORM` are scaled by a power of two, which is
exact (:func:`nonzero_rows`). Vectors a function is linear in (a vector to rotate, body rates,
the factors of a quaternion product) whose largest entry lies outside :data:`LINEAR_RANGE` are
split into a power of two and a part of order 1 (:func:`split_exponent`); the result is scaled
back, and one beyond the float range is refused with :class:`OutOfRangeError` (:func:`restore`).

"""

import functools
import math
import struct
import types

import numpy as np

#: The dtype of the cheap one-rotation inputs (compared by identity: ``a.dtype is FLOAT64``).
FLOAT64 = np.dtype(np.float64)

#: Rows with norms inside this range are used as they are (others are rescaled first): the
#: product of two such norms can still be squared without under- or overflow.
SAFE_NORM = (1e-75, 1e75)

#: Vectors whose largest entry is inside this range go into linear kernels as they are; others
#: are scaled by a power of two first (a kernel's products of them with factors of order 1 and
#: up to SAFE_NORM stay finite).
LINEAR_RANGE = (2.0 ** -500, 2.0 ** 500)

#: Rows per chunk of a batch: 8192 rows x ~20 temporaries of 8 bytes stay within a core's L2.
CHUNK = 8192

# Outputs up to this many columns are written column by column (see evaluate).
_STRIDED_WIDTH = 4

_NDARRAY = np.ndarray
_MATRIX = (3, 3)
_PACK_MATRIX = struct.Struct('9d').pack


class OutOfRangeError(ValueError):
    """A finite input whose result lies beyond the float64 range (magnitude above 1.8e308)."""


def _select(condition, if_true, if_false):
    return if_true if condition else if_false


def _argmax(values):
    return values.index(max(values))


def _choose(index, builders, arguments):
    return builders[index](*arguments)


def _choose_columns(index, builders, arguments):
    candidates = [build(*arguments) for build in builders]
    return tuple(np.choose(index, column) for column in zip(*candidates))


def _first_nonzero(*values):
    return next(filter(None, values), values[-1])  # 0.0 and -0.0 are false


def _numpy_first_nonzero(*values):
    chosen = values[-1]
    for value in values[-2::-1]:
        chosen = np.where(value != 0.0, value, chosen)
    return chosen


def _cos_sin(angle):
    return math.cos(angle), math.sin(angle)


def _numpy_cos_sin(angle):
    # numpy's float64 sin and cos are scalar loops, its tan is SIMD (several times faster per
    # element): both from t = tan(angle / 2), cos = (1 - t)(1 + t) / (1 + t^2) and
    # sin = 2 t / (1 + t^2). Absolute error <= 4e-16 for any finite angle (tan reduces the
    # argument exactly; the test suite checks it), relative error <= 6e-16 for sin (numpy 1.26's
    # tan is a little less accurate than 2.4's); only cos near +-pi/2 is merely
    # absolute-accurate, which no formula here needs more than.
    t = np.tan(0.5 * angle)
    scale = 1.0 / (1.0 + t * t)
    return (1.0 - t) * (1.0 + t) * scale, 2.0 * t * scale


def _numpy_hypot(a, b):
    # numpy's hypot is a scalar loop; the kernels' inputs are scaled (see the module
    # docstring), so squares stay finite.
    return np.sqrt(a * a + b * b)


def _numpy_norm(a, b, c):
    # |(a, b, c)| in one pass: cheaper than two hypots (one sqrt); the same scaling argument.
    return np.sqrt(a * a + b * b + c * c)


#: Backend for one rotation: plain floats and the ``math`` module.
MATH = types.SimpleNamespace(
    cos_sin=_cos_sin, sqrt=math.sqrt, atan2=math.atan2, hypot=math.hypot, norm=math.hypot,
    fabs=abs, largest=max, where=_select, first_nonzero=_first_nonzero,
    argmax=_argmax, choose=_choose)

#: Backend for a batch: numpy columns. ``choose(index, builders, arguments)`` returns
#: ``builders[index](*arguments)`` per row: ``MATH`` calls only the chosen builder, ``NUMPY``
#: calls them all and picks per row.
NUMPY = types.SimpleNamespace(
    cos_sin=_numpy_cos_sin, sqrt=np.sqrt, atan2=np.arctan2, hypot=_numpy_hypot,
    norm=_numpy_norm, fabs=np.abs,
    largest=lambda *values: functools.reduce(np.maximum, values), where=np.where,
    first_nonzero=_numpy_first_nonzero,
    argmax=lambda values: np.argmax(np.stack(values), axis=0), choose=_choose_columns)


def plain_floats(value, shape):
    """
    Return one item's entries as Python floats (row-major), if that is cheap; else None.

    Cheap: a float64 array of exactly ``shape``, a Python float for shape ``()``, or (for a
    vector shape) a tuple or list of that many Python floats, which is returned as it is.
    Anything else (other dtypes, nested lists, numpy scalars, batches) is for :func:`rows`.
    """
    kind = type(value)
    if kind is _NDARRAY:
        if value.dtype is FLOAT64 and value.shape == shape:
            return value.tolist() if len(shape) == 1 else value.ravel().tolist()
    elif kind is tuple or kind is list:
        if len(shape) == 1 and len(value) == shape[0]:
            for entry in value:
                if type(entry) is not float:
                    return None
            return value
    elif kind is float and shape == ():
        return [value]
    return None


def rows(value, shape, name):
    """
    Coerce ``value`` to one item of ``shape`` or a batch ``(N,) + shape``.

    Returns
    -------
    values : list of float or numpy.ndarray
        One item: its entries as Python floats, row-major. A batch: a float64 array of shape
        ``(N, prod(shape))``.
    count : int or None
        ``N`` for a batch, None for one item.

    """
    if type(value) is not np.ndarray or value.dtype is not FLOAT64:
        try:
            value = np.asarray(value, dtype=float)
        except (TypeError, ValueError, OverflowError) as error:
            raise ValueError(f'{name} must be an array of real numbers: {error}') from None
    if value.shape == shape:
        return value.ravel().tolist(), None
    if value.ndim == len(shape) + 1 and value.shape[1:] == shape:
        return value.reshape(value.shape[0], math.prod(shape)), value.shape[0]
    dims = ', '.join(str(d) for d in shape)
    expected = f'({dims},) or (N, {dims})' if len(shape) == 1 else f'({dims}) or (N, {dims})'
    if not shape:
        expected = 'a scalar or (N,)'
    raise ValueError(f'{name} must have shape {expected}; got {value.shape}')


def _refuse_non_finite(values, count, name, what=''):
    """Raise a ValueError naming ``name`` (and the first bad row) unless all is finite."""
    if count is None:
        # sum() is NaN or inf if an entry is (or if huge entries overflow: then look closer).
        if not math.isfinite(sum(values)) and not all(map(math.isfinite, values)):
            raise ValueError(f'{name} has non-finite entries {list(values)}' + (
                f': not a {what}' if what else ''))
    elif not np.isfinite(values).all():  # one pass over the batch when all is well
        bad = ~np.isfinite(values).all(axis=1)
        index = int(np.argmax(bad))
        raise ValueError(f'{name}: {int(bad.sum())} of {count} rows have non-finite entries '
                         f'(first at index {index}: {values[index].tolist()})')


def finite_rows(value, shape, name):
    """:func:`rows`, refusing NaN and infinity with a ValueError naming ``name``."""
    values = plain_floats(value, shape)
    count = None
    if values is None:
        values, count = rows(value, shape, name)
    _refuse_non_finite(values, count, name)
    return values, count


def nonzero_rows(value, shape, name, what):
    """
    :func:`finite_rows` that also refuses rows of zero norm (``what`` names the row).

    Rows with norms outside :data:`SAFE_NORM` are scaled by a power of two (exact: the
    direction is unchanged, whatever the norm, up to the largest float), so kernels may form
    ``|v|^2`` (and ``|p|^2 |q|^2``) freely.

    """
    values = plain_floats(value, shape)
    if values is not None and SAFE_NORM[0] < math.hypot(*values) < SAFE_NORM[1]:
        return values, None  # the common case, in one range check (NaN and inf fail it)
    values, count = rows(value, shape, name)
    if count is None:
        if SAFE_NORM[0] < math.hypot(*values) < SAFE_NORM[1]:
            return values, None
        _refuse_non_finite(values, None, name, what)
        largest = max(map(abs, values))
        if largest == 0.0:
            raise ValueError(f'{name} has zero norm: not a {what}')
        exponent = math.frexp(largest)[1]
        return [math.ldexp(v, -exponent) for v in values], None
    # NaN or inf anywhere makes min() or max() of the squared norms fail the range test; only
    # then is each row looked at (two reductions instead of a sqrt, two compares and any()).
    # The squares summed by BLAS: as fast as einsum for 4 columns, 1.7x faster for 3.
    with np.errstate(over='ignore', invalid='ignore'):  # such rows are looked at below
        squares = np.square(values) @ np.ones(values.shape[1])
    if count == 0 or squares.min() > SAFE_NORM[0] ** 2 and squares.max() < SAFE_NORM[1] ** 2:
        return values, count
    unsafe = ~((squares > SAFE_NORM[0] ** 2) & (squares < SAFE_NORM[1] ** 2))
    largest = np.max(np.abs(values[unsafe]), axis=1)
    refused = ~((largest > 0.0) & (largest < math.inf))  # zero, or a NaN or inf entry
    if refused.any():
        index = int(np.flatnonzero(unsafe)[np.argmax(refused)])
        raise ValueError(f'{name}: {int(refused.sum())} of {count} rows have zero norm or '
                         f'non-finite entries (first at index {index}: '
                         f'{values[index].tolist()}): not a {what}')
    values = values.copy()
    values[unsafe] = np.ldexp(values[unsafe], -np.frexp(largest)[1][:, None])
    return values, count


def split_exponent(values, count):
    """
    Split finite vectors into ``(mantissas, exponents)``: ``values = mantissas * 2**exponents``.

    Vectors whose largest entry lies in :data:`LINEAR_RANGE` (and zero) keep exponent 0; the
    others are scaled exactly to a largest entry in [0.5, 1). ``exponents`` is an int for one
    item, an int array of shape ``(N,)`` for a batch.
    """
    if count is None:
        largest = max(map(abs, values))
        if LINEAR_RANGE[0] < largest < LINEAR_RANGE[1] or largest == 0.0:
            return values, 0
        exponent = math.frexp(largest)[1]
        return [math.ldexp(v, -exponent) for v in values], exponent
    exponents = np.zeros(count, dtype=int)
    if count == 0:
        return values, exponents
    largest = np.max(np.abs(values), axis=1)
    outside = (largest != 0.0) & ~((largest > LINEAR_RANGE[0]) & (largest < LINEAR_RANGE[1]))
    if outside.any():
        exponents[outside] = np.frexp(largest[outside])[1]
        values = np.ldexp(values, -exponents[:, None])
    return values, exponents


def restore(result, exponents, what):
    """
    Undo :func:`split_exponent` on a result linear in the split input: ``result * 2**exponents``.

    ``result`` is a float array (one item or ``(N, ...)``). Raises :class:`OutOfRangeError`
    (naming ``what`` and the first row) if a value lies beyond the float range.
    """
    if np.ndim(exponents) == 0:
        if exponents == 0:
            return result
        with np.errstate(over='ignore'):  # refused just below
            result = np.ldexp(result, exponents)
        if not np.isfinite(result).all():
            raise OutOfRangeError(f'{what} lies beyond the float range (|x| > 1.8e308)')
        return result
    if not exponents.any():
        return result
    with np.errstate(over='ignore'):
        result = np.ldexp(result, exponents.reshape((-1,) + (1,) * (result.ndim - 1)))
    bad = ~np.isfinite(result.reshape(len(result), -1)).all(axis=1)
    if bad.any():
        raise OutOfRangeError(f'{what}: {int(bad.sum())} of {len(result)} rows lie beyond the '
                              f'float range (first at index {int(np.argmax(bad))})')
    return result


def common_count(*named_counts):
    """Return the batch size shared by the batch inputs (None if all are single), else raise."""
    counts = {count for _, count in named_counts if count is not None}
    if len(counts) > 1:
        sizes = ', '.join(f'{name}: {count}' for name, count in named_counts
                          if count is not None)
        raise ValueError(f'batch sizes differ ({sizes})')
    return counts.pop() if counts else None


def bind(kernel, *leading):
    """``kernel`` with its first arguments after ``xp`` fixed (e.g. a sequence's table row)."""
    return lambda xp, *columns: kernel(xp, *leading, *columns)


def evaluate(kernel, inputs, widths, count):
    """
    Run ``kernel(NUMPY, *columns)`` over a batch of ``count`` rows, chunk by chunk.

    Parameters
    ----------
    kernel : callable
        Returns a flat tuple of output columns (arrays of the chunk's length, or scalars).
    inputs : sequence
        Each a batch array ``(count, k)`` from :func:`rows` (passed as ``k`` columns) or a
        sequence of floats (one item broadcast over the batch).
    widths : sequence of int
        Columns per output; the kernel's outputs fill them in order.
    count : int
        Rows of the batch.

    Returns
    -------
    list of numpy.ndarray
        One ``(count, width)`` float array per entry of ``widths``.

    """
    outputs = [np.empty((count, width)) for width in widths]
    # Wide outputs go through contiguous rows and one transposing copy: writing 9 columns of a
    # (N, 9) array one by one (a 72-byte stride) costs 2.5x as much; up to 4 columns, it does not.
    staging = np.empty((max(widths), min(CHUNK, count))) if max(widths) > _STRIDED_WIDTH else None
    for start in range(0, count, CHUNK):
        stop = min(start + CHUNK, count)
        columns = []
        for values in inputs:
            # Contiguous columns: numpy's SIMD loops (tan, arctan2) run ~3x slower when strided.
            columns.extend(np.ascontiguousarray(values[start:stop].T)
                           if isinstance(values, np.ndarray) else values)
        results = iter(kernel(NUMPY, *columns))
        for output in outputs:
            block, width = output[start:stop], output.shape[1]
            staged = width > _STRIDED_WIDTH
            targets = staging[:width, :stop - start] if staged else block.T
            for row in targets:
                row[...] = next(results)
            if staged:
                np.copyto(block, targets.T)
    return outputs


def matrix_of(entries):
    """Return one 3x3 float64 array of nine row-major floats (writable, C-contiguous)."""
    # An array over the nine packed entries: numpy's cheapest 3x3 of nine Python floats
    # (np.array followed by reshape makes two arrays).
    return np.ndarray(_MATRIX, FLOAT64, bytearray(_PACK_MATRIX(*entries)))


def run(kernel, inputs, shapes, names=None):
    """
    Evaluate ``kernel`` on coerced ``(values, count)`` inputs, one item or a batch.

    Returns one result per entry of ``shapes``: for one item a float (shape ``()``) or an array
    of that shape; for a batch an array of shape ``(N,) + shape``. ``names`` label the inputs
    in the error raised when their batch sizes differ.

    """
    if len(inputs) == 1:
        values, count = inputs[0]
    else:
        names = names or [f'argument {index + 1}' for index in range(len(inputs))]
        count = common_count(*((name, n) for name, (_, n) in zip(names, inputs)))
        values = [v for item, _ in inputs for v in item] if count is None else None
    if count is None:
        return single(kernel(MATH, *values), shapes)
    outputs = evaluate(kernel, [item for item, _ in inputs],
                       [math.prod(shape) for shape in shapes], count)
    return [output.reshape((count,) + shape) for output, shape in zip(outputs, shapes)]


def single(flat, shapes):
    """Split one item's flat kernel output into a float (shape ``()``) or array per shape."""
    if len(shapes) == 1 and shapes[0]:
        return [matrix_of(flat) if shapes[0] == _MATRIX else np.array(flat)]
    results, start = [], 0
    for shape in shapes:
        width = math.prod(shape)
        part = flat[start:start + width]
        results.append(float(part[0]) if not shape else
                       matrix_of(part) if shape == _MATRIX else np.array(part))
        start += width
    return results
