# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
One rotation or a batch: input coercion, the two arithmetic backends and the batch driver.

Every public function of :mod:`attitude_sim.core.rotations` accepts one rotation (``q`` of shape
``(4,)``, ``C`` of shape ``(3, 3)``, angles ``(3,)``) or a batch (``(N, 4)``, ``(N, 3, 3)``,
``(N, 3)``). The formulas are written once, as *kernels*: functions ``kernel(xp, *components)``
of scalar components that use only arithmetic (real or complex, ``+ - * / abs``) and the
functions of the backend ``xp``.

- One rotation runs the kernel on plain Python floats with :data:`MATH` (the ``math`` module).
  numpy's per-call overhead on arrays of 3 to 9 elements (~1 us per operation) costs far more
  than the arithmetic, so this path creates no numpy temporaries; only the result is an array.
  The conversions a node makes per sample (quaternion to Euler angles, DCM or rotation vector,
  Euler angles or axis-angle to quaternion) also have a one-rotation function of their own in
  their module: the kernel's operations with native branches (and, where that pays, its names
  bound in a closure), about 1 us; the tests hold each to the batch path.
- A batch runs the same kernel on numpy columns with :data:`NUMPY`, in chunks of
  :data:`CHUNK` rows (:func:`evaluate`), so that a formula's temporaries stay in the CPU cache;
  on 1e5 rotations that is about twice as fast as whole-column temporaries. (Quaternion to
  matrix batches instead go through one BLAS product: see :mod:`.dcm`.)

Branches inside a kernel use ``xp.where`` (both sides are evaluated: a plain ``if`` for floats,
``numpy.where`` for columns), so a kernel must keep both sides finite. Two functions of the
numpy backend are not numpy's own, because those are scalar loops here (~10-15 ns per element
against ~1 ns for SIMD ones): ``cos_sin`` takes both from one ``tan`` of the half angle, and
``hypot`` is ``sqrt(a^2 + b^2)`` (and ``norm`` is ``sqrt(a^2 + b^2 + c^2)``) on inputs scaled
so that the squares stay finite.

"""

import cmath
import functools
import math
import types

import numpy as np

#: The dtype of the fast paths' inputs (compared by identity: ``a.dtype is FLOAT64``).
FLOAT64 = np.dtype(np.float64)

#: Rows with norms inside this range are used as they are (others are rescaled first): the
#: product of two such norms can still be squared without under- or overflow.
SAFE_NORM = (1e-75, 1e75)

#: Rows per chunk of a batch: 8192 rows x ~20 temporaries of 8 bytes stay within a core's L2.
CHUNK = 8192

# Outputs up to this many columns are written column by column (see evaluate).
_STRIDED_WIDTH = 4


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
    # numpy's float64 sin and cos are scalar loops (~10 ns per element here), its tan is SIMD
    # (~1.3 ns): both from t = tan(angle / 2), cos = (1 - t)(1 + t) / (1 + t^2) and
    # sin = 2 t / (1 + t^2). Absolute error <= 4e-16 for any finite angle (tan reduces the
    # argument exactly; the test suite checks it), relative error <= 6e-16 for sin (numpy 1.26's
    # tan is a little less accurate than 2.4's); only cos near +-pi/2 is merely
    # absolute-accurate, which no formula here needs more than.
    t = np.tan(0.5 * angle)
    scale = 1.0 / (1.0 + t * t)
    return (1.0 - t) * (1.0 + t) * scale, 2.0 * t * scale


def _numpy_hypot(a, b):
    # numpy's hypot (and complex abs) is a scalar loop, ~15 ns per element; the kernels' inputs
    # are scaled (norms in SAFE_NORM, rotation vectors below 1e150), so squares stay finite.
    return np.sqrt(a * a + b * b)


def _numpy_norm(a, b, c):
    # |(a, b, c)| in one pass: cheaper than two hypots (one sqrt); the same scaling argument.
    return np.sqrt(a * a + b * b + c * c)


def _numpy_rect(radius, angle):
    cosine, sine = _numpy_cos_sin(angle)
    out = np.empty(np.broadcast(radius, angle).shape, dtype=complex)
    np.multiply(radius, cosine, out=out.real)
    np.multiply(radius, sine, out=out.imag)
    return out


#: Backend for one rotation: plain floats and the ``math`` module.
MATH = types.SimpleNamespace(
    cos_sin=_cos_sin, sqrt=math.sqrt, atan2=math.atan2, hypot=math.hypot, norm=math.hypot,
    modulus=abs, fabs=abs, largest=max, phase=cmath.phase, rect=cmath.rect,
    where=_select, first_nonzero=_first_nonzero, argmax=_argmax, choose=_choose)

#: Backend for a batch: numpy columns. ``choose(index, builders, arguments)`` returns
#: ``builders[index](*arguments)`` per row: ``MATH`` calls only the chosen builder, ``NUMPY``
#: calls them all and picks per row.
NUMPY = types.SimpleNamespace(
    cos_sin=_numpy_cos_sin, sqrt=np.sqrt, atan2=np.arctan2, hypot=_numpy_hypot,
    norm=_numpy_norm, modulus=lambda z: _numpy_hypot(z.real, z.imag),
    fabs=np.abs, largest=lambda *values: functools.reduce(np.maximum, values), phase=np.angle,
    rect=_numpy_rect, where=np.where, first_nonzero=_numpy_first_nonzero,
    argmax=lambda values: np.argmax(np.stack(values), axis=0), choose=_choose_columns)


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
        except (TypeError, ValueError) as error:
            raise ValueError(f'{name} must be an array of real numbers: {error}') from None
    if value.shape == shape:
        return (value.tolist() if len(shape) == 1 else value.ravel().tolist()), None
    if value.ndim == len(shape) + 1 and value.shape[1:] == shape:
        return value.reshape(value.shape[0], math.prod(shape)), value.shape[0]
    dims = ', '.join(str(d) for d in shape)
    expected = f'({dims},) or (N, {dims})' if len(shape) == 1 else f'({dims}) or (N, {dims})'
    if not shape:
        expected = 'a scalar or (N,)'
    raise ValueError(f'{name} must have shape {expected}; got {value.shape}')


def finite_rows(value, shape, name):
    """:func:`rows`, refusing NaN and infinity with a ValueError naming ``name``."""
    values, count = rows(value, shape, name)
    if count is None:
        # sum() is NaN or inf if an entry is (or if huge entries overflow: then look closer).
        if not math.isfinite(sum(values)) and not all(map(math.isfinite, values)):
            raise ValueError(f'{name} has non-finite entries: {values}')
    elif not np.isfinite(values).all():  # one pass over the batch when all is well
        bad = ~np.isfinite(values).all(axis=1)
        index = int(np.argmax(bad))
        raise ValueError(f'{name}: {int(bad.sum())} of {count} rows have non-finite entries '
                         f'(first at index {index}: {values[index].tolist()})')
    return values, count


def nonzero_rows(value, shape, name, what):
    """
    :func:`finite_rows` that also refuses rows of zero norm (``what`` names the row).

    Rows with norms outside :data:`SAFE_NORM` are divided by their norm, so kernels may form
    ``|v|^2`` (and ``|p|^2 |q|^2``) freely; the direction is unchanged.

    """
    values, count = rows(value, shape, name)
    if count is None:
        norm = math.hypot(*values)  # NaN or inf if any entry is; never over/underflows itself
        if not SAFE_NORM[0] < norm < SAFE_NORM[1]:
            if not math.isfinite(norm):
                raise ValueError(f'{name} has non-finite entries {list(values)}: not a {what}')
            if norm == 0.0:
                raise ValueError(f'{name} has zero norm: not a {what}')
            values = [v / norm for v in values]
        return values, count
    # NaN or inf anywhere makes min() or max() of the squared norms fail the range test; only
    # then is each row looked at (two reductions instead of a sqrt, two compares and any()).
    # The squares summed by BLAS: as fast as einsum for 4 columns, 1.7x faster for 3.
    with np.errstate(over='ignore', invalid='ignore'):  # such rows are looked at below
        squares = np.square(values) @ np.ones(values.shape[1])
    if count == 0 or squares.min() > SAFE_NORM[0] ** 2 and squares.max() < SAFE_NORM[1] ** 2:
        return values, count
    norm = np.sqrt(squares)
    unsafe = ~((norm > SAFE_NORM[0]) & (norm < SAFE_NORM[1]))
    if unsafe.any():
        norm = np.array([math.hypot(*row) for row in values[unsafe].tolist()])
        refused = ~((norm > 0.0) & (norm < math.inf))
        if refused.any():
            index = int(np.flatnonzero(unsafe)[np.argmax(refused)])
            raise ValueError(f'{name}: {int(refused.sum())} of {count} rows have zero norm or '
                             f'non-finite entries (first at index {index}: '
                             f'{values[index].tolist()}): not a {what}')
        values = values.copy()
        values[unsafe] /= norm[:, None]
    return values, count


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
        tuple of floats (one item broadcast over the batch).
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


def single(flat, shapes):
    """Split one item's flat kernel output into a float (shape ``()``) or array per shape."""
    if len(shapes) == 1 and len(shapes[0]) == 1:
        return [np.array(flat)]
    results, start = [], 0
    for shape in shapes:
        width = math.prod(shape)
        part = flat[start:start + width]
        results.append(float(part[0]) if not shape else np.array(part).reshape(shape))
        start += width
    return results


def run(kernel, inputs, shapes, names=None):
    """
    Evaluate ``kernel`` on coerced ``(values, count)`` inputs, one item or a batch.

    Returns one result per entry of ``shapes``: for one item a float (shape ``()``) or an array
    of that shape; for a batch an array of shape ``(N,) + shape``. ``names`` label the inputs
    in the error raised when their batch sizes differ.

    """
    if len(inputs) == 1:
        values, count = inputs[0]
        if count is None:
            return single(kernel(MATH, *values), shapes)
    else:
        names = names or [f'argument {index + 1}' for index in range(len(inputs))]
        count = common_count(*((name, n) for name, (_, n) in zip(names, inputs)))
        if count is None:
            return single(kernel(MATH, *(v for values, _ in inputs for v in values)), shapes)
    outputs = evaluate(kernel, [values for values, _ in inputs],
                       [math.prod(shape) for shape in shapes], count)
    return [output.reshape((count,) + shape) for output, shape in zip(outputs, shapes)]
