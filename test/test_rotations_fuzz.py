# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Property-based fuzzing of the rotation functions: any finite input, finite output or a refusal.

For every public conversion and all 12 sequences, one rotation (as a list or a float64 array)
and small batches of any finite floats (hypothesis draws huge, tiny, subnormal and signed-zero
values on purpose) must give finite results, or be refused with the ValueError the function
documents, and only for the input it documents (a zero quaternion, a matrix that is not a
rotation, a result beyond the float range, ...). Numpy warnings count as failures. Results
that are rotations are checked to be unit quaternions, orthonormal matrices or angles in range,
and one item agrees with the same item in a batch.

The examples are derandomised, so CI runs the same ones every time. Each test runs
``ATTITUDE_SIM_FUZZ_EXAMPLES`` examples (default 60: a few seconds in all); for a long hunt::

    ATTITUDE_SIM_FUZZ_EXAMPLES=100000 pytest test/test_*fuzz.py
"""

import math
import os
import warnings

from attitude_sim.core import rotations as rot
from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest
from test_rotations_support import SEQUENCES

EXAMPLES = int(os.environ.get('ATTITUDE_SIM_FUZZ_EXAMPLES', '60'))
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow])

FINITE = st.floats(allow_nan=False, allow_infinity=False)


def _items(size):
    """One item of ``size`` finite floats (list or float64 array) or a batch of 1 to 3."""
    row = st.lists(FINITE, min_size=size, max_size=size)
    return st.one_of(row, row.map(np.array),
                     st.lists(row, min_size=1, max_size=3).map(np.array))


def _numbers(result):
    """Yield every float array or float in a (nested tuple) result; skip flags and names."""
    if isinstance(result, tuple):
        for part in result:
            yield from _numbers(part)
    elif isinstance(result, np.ndarray) and result.dtype.kind == 'f' or type(result) is float:
        yield np.asarray(result)


def _outcome(function, *args, **kwargs):
    """Return ``function``'s result, or the ValueError it raised; check results are finite."""
    with warnings.catch_warnings():
        warnings.simplefilter('error')  # a numpy overflow or invalid warning fails the test
        try:
            result = function(*args, **kwargs)
        except ValueError as refusal:
            assert str(refusal), 'a refusal says why'
            return refusal
    for values in _numbers(result):
        assert np.all(np.isfinite(values)), (function.__name__, args, result)
    return result


def _largest(values):
    return float(np.max(np.abs(np.asarray(values, dtype=float)), initial=0.0))


def _rows(values):
    return np.atleast_2d(np.asarray(values, dtype=float))


def _assert_unit_quaternions(q):
    np.testing.assert_allclose(np.linalg.norm(_rows(q), axis=1), 1.0, rtol=0, atol=1e-14)


def _assert_rotation_matrices(C):
    C = np.asarray(C).reshape(-1, 3, 3)
    np.testing.assert_allclose(C @ np.swapaxes(C, 1, 2), np.broadcast_to(np.eye(3), C.shape),
                               rtol=0, atol=1e-13)


def _same_as_in_a_batch(function, item, result, *rest, **kwargs):
    """One item's result equals that item's row in a batch of two (checked for one item)."""
    batch = _outcome(function, np.array([item, item]), *rest, **kwargs)
    for one, many in zip(_numbers(result), _numbers(batch)):
        # Both run one kernel; math and numpy may round the last bit of a function apart.
        np.testing.assert_allclose(many[0], one, rtol=1e-13, atol=1e-15 * max(1.0, _largest(one)))


def _zero_rows(values):
    return np.any(np.all(_rows(values) == 0.0, axis=1))


# --- quaternions in ---------------------------------------------------------------------------

QUATERNION_FUNCTIONS = [
    rot.quaternion_normalize, rot.quaternion_to_dcm, rot.quaternion_to_rotation_matrix,
    rot.quaternion_to_axis_angle, rot.quaternion_to_rotation_vector,
    rot.quaternion_to_euler_parameters, rot.quaternion_canonical, rot.quaternion_conjugate,
]


@pytest.mark.parametrize('function', QUATERNION_FUNCTIONS, ids=lambda f: f.__name__)
@FUZZ
@given(q=_items(4))
def test_quaternion_functions(function, q):
    result = _outcome(function, q)
    if isinstance(result, ValueError):
        assert _zero_rows(q), result  # the only finite quaternion that is no rotation
        return
    if function is rot.quaternion_normalize:
        _assert_unit_quaternions(result)
    elif function in (rot.quaternion_to_dcm, rot.quaternion_to_rotation_matrix):
        _assert_rotation_matrices(result)
    elif function is rot.quaternion_to_rotation_vector:
        assert np.all(np.linalg.norm(_rows(result), axis=1) <= math.pi + 1e-15)
    if np.ndim(q) == 1:
        _same_as_in_a_batch(function, q, result)


@FUZZ
@given(q=_items(4), sequence=st.sampled_from(SEQUENCES))
def test_quaternion_to_euler(q, sequence):
    result = _outcome(rot.quaternion_to_euler, q, sequence, return_singular=True)
    if isinstance(result, ValueError):
        assert _zero_rows(q), result
        return
    angles = _rows(result[0])
    assert np.all((angles[:, [0, 2]] > -math.pi) & (angles[:, [0, 2]] <= math.pi))
    low, high = (-math.pi / 2, math.pi / 2) if sequence[0] != sequence[2] else (0.0, math.pi)
    assert np.all((angles[:, 1] >= low) & (angles[:, 1] <= high))
    # The angles are the rotation: back to a quaternion, the same one up to sign.
    back = rot.euler_to_quaternion(angles, sequence)
    unit = rot.quaternion_normalize(q).reshape(-1, 4)
    assert np.all(np.abs(np.sum(back * unit, axis=1)) > 1.0 - 1e-12)
    if np.ndim(q) == 1:
        _same_as_in_a_batch(rot.quaternion_to_euler, q, result, sequence, return_singular=True)


@pytest.mark.parametrize('function', [rot.quaternion_multiply, rot.quaternion_relative,
                                      rot.quaternion_angle_between],
                         ids=lambda f: f.__name__)
@FUZZ
@given(p=_items(4), q=_items(4))
def test_functions_of_two_quaternions(function, p, q):
    result = _outcome(function, p, q)
    if isinstance(result, ValueError):
        sizes = {len(x) for x in (p, q) if np.ndim(x) == 2}
        if len(sizes) > 1:
            assert 'batch sizes differ' in str(result)
        elif function is rot.quaternion_multiply:  # algebra: refused only if it does not fit
            assert isinstance(result, rot.OutOfRangeError), result
            assert _largest(p) * _largest(q) > 1e307
        else:
            assert _zero_rows(p) or _zero_rows(q), result


@FUZZ
@given(q=_items(4), v=_items(3))
def test_quaternion_rotate_vector(q, v):
    result = _outcome(rot.quaternion_rotate_vector, q, v)
    if isinstance(result, ValueError):
        if isinstance(result, rot.OutOfRangeError):
            assert _largest(v) > 1e308 / 2.0  # |R v| = |v|: only entries near the range
        else:
            assert _zero_rows(q) or 'batch sizes differ' in str(result), result
        return
    # |R v| = |v|, checked on vectors scaled into the ordinary range (subnormal results keep
    # fewer bits than the check asks for).
    scale = _largest(v)
    if scale < 1e-290:
        return
    lengths = np.linalg.norm(_rows(result) / scale, axis=1)
    np.testing.assert_allclose(lengths, np.broadcast_to(
        np.linalg.norm(_rows(v) / scale, axis=1), lengths.shape), rtol=1e-13, atol=1e-300)


# --- angles, axes and vectors in ----------------------------------------------------------------

@pytest.mark.parametrize('function', [rot.euler_to_quaternion, rot.euler_to_dcm],
                         ids=lambda f: f.__name__)
@FUZZ
@given(angles=_items(3), sequence=st.sampled_from(SEQUENCES))
def test_euler_angles_in(function, angles, sequence):
    result = _outcome(function, angles, sequence)
    assert not isinstance(result, ValueError), result  # every finite triple is a rotation
    if function is rot.euler_to_quaternion:
        _assert_unit_quaternions(result)
    else:
        _assert_rotation_matrices(result)
    if np.ndim(angles) == 1:
        _same_as_in_a_batch(function, angles, result, sequence)


@pytest.mark.parametrize('function', [rot.axis_angle_to_quaternion, rot.axis_angle_to_dcm],
                         ids=lambda f: f.__name__)
@FUZZ
@given(axis=_items(3), angle=FINITE)
def test_axis_angle_in(function, axis, angle):
    result = _outcome(function, axis, angle)
    if isinstance(result, ValueError):
        assert _zero_rows(axis), result
        return
    if function is rot.axis_angle_to_quaternion:
        _assert_unit_quaternions(result)
    else:
        _assert_rotation_matrices(result)


@FUZZ
@given(axis1=_items(3), angle1=FINITE, axis2=st.lists(FINITE, min_size=3, max_size=3),
       angle2=FINITE)
def test_composite_axis_angle(axis1, angle1, axis2, angle2):
    result = _outcome(rot.composite_axis_angle, axis1, angle1, axis2, angle2)
    if isinstance(result, ValueError):
        assert _zero_rows(axis1) or _zero_rows(axis2), result
        return
    assert np.all((np.asarray(result[1]) >= 0.0) & (np.asarray(result[1]) <= math.pi))


@FUZZ
@given(v=_items(3))
def test_rotation_vector_in(v):
    result = _outcome(rot.rotation_vector_to_quaternion, v)
    if isinstance(result, ValueError):
        assert _largest(v) >= 1e150, result  # documented: 1e150 rad and more are refused
        return
    _assert_unit_quaternions(result)


@FUZZ
@given(axis=st.sampled_from([1, 2, 3]), angle=st.one_of(FINITE, st.lists(FINITE, max_size=3)))
def test_elementary_dcm(axis, angle):
    result = _outcome(rot.elementary_dcm, axis, angle)
    assert not isinstance(result, ValueError), result
    _assert_rotation_matrices(result)


@FUZZ
@given(epsilon=_items(3), eta=FINITE)
def test_euler_parameters_in(epsilon, eta):
    result = _outcome(rot.euler_parameters_to_quaternion, epsilon, eta)
    if isinstance(result, ValueError):
        assert eta == 0.0 and _zero_rows(epsilon), result
        return
    _assert_unit_quaternions(result)


@pytest.mark.parametrize('function', [rot.euler_rates_to_body_rates,
                                      rot.body_rates_to_euler_rates],
                         ids=lambda f: f.__name__)
@FUZZ
@given(angles=_items(3), rates=_items(3), sequence=st.sampled_from(SEQUENCES),
       flag=st.booleans())
def test_euler_rates(function, angles, rates, sequence, flag):
    kwargs = {'return_singular': flag} if function is rot.body_rates_to_euler_rates else {}
    result = _outcome(function, angles, rates, sequence, **kwargs)
    if isinstance(result, ValueError):
        sizes = {len(x) for x in (angles, rates) if np.ndim(x) == 2}
        assert (isinstance(result, (rot.OutOfRangeError, rot.EulerRateSingularityError))
                or len(sizes) > 1 and 'batch sizes differ' in str(result)), result
        if isinstance(result, rot.OutOfRangeError):
            # Rates grow by at most 3 / EULER_RATE_SINGULARITY_TOLERANCE.
            assert _largest(rates) > 1e308 * rot.EULER_RATE_SINGULARITY_TOLERANCE / 4.0
        if isinstance(result, rot.EulerRateSingularityError):
            assert not flag


# --- matrices in ------------------------------------------------------------------------------

MATRIX_FUNCTIONS = [rot.dcm_to_quaternion, rot.rotation_matrix_to_quaternion,
                    rot.dcm_to_axis_angle, rot.validate_dcm]


def _matrices():
    """Any nine finite floats, or a rotation (of a fuzzed quaternion) plus fuzzed small noise."""
    anything = _items(9).map(lambda m: np.asarray(m, dtype=float).reshape(
        (3, 3) if np.ndim(m) == 1 else (-1, 3, 3)))
    noise = st.floats(min_value=-1e-9, max_value=1e-9).map(
        lambda size: size * np.sin(np.arange(9.0)).reshape(3, 3))
    near = st.tuples(st.lists(FINITE, min_size=4, max_size=4), noise).filter(
        lambda pair: any(pair[0])).map(
        lambda pair: rot.quaternion_to_dcm(pair[0]) + pair[1])
    return st.one_of(anything, near)


@pytest.mark.parametrize('function', MATRIX_FUNCTIONS, ids=lambda f: f.__name__)
@FUZZ
@given(C=_matrices())
def test_matrix_functions(function, C):
    result = _outcome(function, C)
    if isinstance(result, ValueError):
        assert isinstance(result, rot.NotARotationError), result
        deviation = rot.orthonormality_error(C)
        assert np.any(~(deviation <= rot.ORTHONORMALITY_TOLERANCE)
                      | ~(np.linalg.det(np.clip(C, -2.0, 2.0)) > 0.0)), (C, result)
        return
    if function is not rot.validate_dcm:
        if C.ndim == 2:
            _same_as_in_a_batch(function, C, result)
    if function in (rot.dcm_to_quaternion, rot.rotation_matrix_to_quaternion):
        _assert_unit_quaternions(result)


@FUZZ
@given(C=_matrices(), sequence=st.sampled_from(SEQUENCES), project=st.booleans())
def test_dcm_to_euler(C, sequence, project):
    if project:
        C = _outcome(rot.validate_dcm, C, tolerance=1e300, project=True)
        if isinstance(C, ValueError):
            assert isinstance(C, rot.NotARotationError)
            return
    result = _outcome(rot.dcm_to_euler, C, sequence, return_singular=True)
    if isinstance(result, ValueError):
        assert isinstance(result, rot.NotARotationError) and not project, result
        return
    # The angles are the rotation the matrix stands for (its nearest rotation).
    rebuilt = rot.euler_to_dcm(result[0], sequence)
    nearest = rot.validate_dcm(C, tolerance=1.0, project=True)
    # At gimbal lock the angles give a rotation up to 2 GIMBAL_LOCK_TOLERANCE away.
    np.testing.assert_allclose(rebuilt, nearest, rtol=0, atol=3e-12)
