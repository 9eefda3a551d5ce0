# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Every representation of one rotation, for people and scripts (``attitude_convert``).

Conventions (those of ``docs/interface.md``)
---------------------------------------
- Quaternion ``q = (x, y, z, w)``, ROS order, Hamilton product, unit norm: the body frame's
  orientation in the inertial frame, ``v_I = R(q) v_B``.
- DCM ``C = R(q)^T`` (the lecture's ``^B Q ^I``: inertial components to body components);
  ``rotation_matrix`` is ``R = C^T``.
- Euler parameters ``epsilon = a sin(phi/2)``, ``eta = cos(phi/2)``, numerically ``q``.
- Euler angles in *digit order* (the first rotation first: ``'321'`` gives
  ``(yaw, pitch, roll)``, ``'313'`` gives ``(Omega, i, omega)``), intrinsic; at a singular
  attitude the third angle is 0 and the first carries the rotation (flagged ``singular``).
- Axis-angle: ``phi`` in [0, pi]; regime ``'general'``, ``'zero'`` (axis undefined, the
  rotations module's documented axis is shown) or ``'pi'`` (axis sign: first non-zero
  component positive).

One rotation comes in through one of the ``quaternion_from_*`` readers (each returns the unit
quaternion, canonical sign ``w >= 0``, and a list of warnings, or raises :class:`InputError`
with a one-line message naming what is wrong); :func:`all_representations` then derives
everything else from that quaternion, so all outputs describe exactly the same rotation. Any
finite numbers are read: quaternions and axes of any norm up to the largest float are
normalised without overflow, angles of any size reduced (see :mod:`attitude_sim.core.rotations`).
Pure numpy, no ROS.
"""

import math

from attitude_sim.core.rotations import (axis_angle_to_quaternion, dcm_to_quaternion,
                                         EULER_SEQUENCES, euler_to_quaternion,
                                         orthonormality_error, quaternion_canonical,
                                         quaternion_normalize, quaternion_to_axis_angle,
                                         quaternion_to_dcm, quaternion_to_euler,
                                         quaternion_to_euler_parameters,
                                         quaternion_to_rotation_matrix,
                                         quaternion_to_rotation_vector, validate_dcm)
import numpy as np

#: A given quaternion or axis whose norm differs from 1 by more than this is reported as
#: normalised; typed values (``0.7071``) miss 1 by ~1e-5, round-off by ~1e-16.
NORM_TOLERANCE = 1e-9
#: A DCM whose ``max|C C^T - I|`` is within this is accepted silently (the rotations module then
#: reads it as its nearest rotation, as it does any matrix it accepts).
DCM_EXACT_TOLERANCE = 1e-9
#: Up to this orthonormality error a DCM (typed with a few digits, e.g. 0.866) is projected to
#: the nearest rotation with a warning; beyond it the input is refused as not a rotation.
DCM_TOLERANCE = 1e-3

#: Names of the angles of the sequences people name them for, in digit order.
ANGLE_NAMES = {
    '321': ('yaw psi', 'pitch theta', 'roll phi'),
    '313': ('node Omega', 'inclination i', 'periapsis argument omega'),
}


class InputError(ValueError):
    """Input that is not a rotation; ``str()`` is one line naming what is wrong."""


def check_sequence(sequence):
    """Return ``sequence`` as one of the 12 sequence strings or raise :class:`InputError`."""
    text = str(sequence)
    if text not in EULER_SEQUENCES:
        raise InputError(f'unknown Euler sequence {text!r}; choose one of '
                         f"{', '.join(sorted(EULER_SEQUENCES))}")
    return text


def _finite(name, values, count):
    numbers = [float(v) for v in values]
    if len(numbers) != count:
        raise InputError(f'{name} needs {count} numbers, got {len(numbers)}')
    if not all(math.isfinite(v) for v in numbers):
        raise InputError(f'{name} must be finite, got {numbers}')
    return numbers


def _norm(values):
    """Return ``|values|`` of finite floats; scaled first, so only a norm above 1.8e308 is inf."""
    largest = max(abs(v) for v in values)
    return largest * math.hypot(*(v / largest for v in values)) if largest else 0.0


def _norm_warnings(name, values, kind):
    """Refuse the zero vector; return the warning when ``values`` are not of unit norm."""
    norm = _norm(values)
    if norm == 0.0:
        raise InputError(f'the zero {kind} is not a rotation ({name} = {values})')
    if abs(norm - 1.0) > NORM_TOLERANCE:
        size = f'{norm:.12g}' if norm < math.inf else 'above 1.8e308'
        return [f'{kind} has norm {size}; normalised']
    return []


def _canonical(quaternion):
    return [float(v) for v in quaternion_canonical(quaternion)]


def quaternion_from_quaternion(values):
    """
    Read a quaternion ``(x, y, z, w)``.

    Parameters
    ----------
    values : sequence of 4 float
        Any non-zero finite quaternion, ROS order.

    Returns
    -------
    quaternion : list of 4 float
        Unit, canonical sign (``w >= 0``; ``q`` and ``-q`` are the same rotation).
    warnings : list of str
        Normalisation, and a note when the sign was flipped.

    """
    values = _finite('quaternion', values, 4)
    warnings = _norm_warnings('quaternion', values, 'quaternion')
    quaternion = [float(v) for v in quaternion_normalize(values)]
    canonical = _canonical(quaternion)
    if canonical != quaternion:
        warnings.append('quaternion with w < 0 given; -q shown (the same rotation)')
    return canonical, warnings


def quaternion_from_euler(angles, sequence, degrees=False):
    """
    Read Euler angles in digit order (``'321'``: yaw, pitch, roll).

    Parameters
    ----------
    angles : sequence of 3 float
        rad, or deg when ``degrees``; any real values.
    sequence : str
        One of the 12 sequences, e.g. ``'321'`` or ``'313'``.
    degrees : bool
        The angles are in degrees.

    Returns
    -------
    quaternion : list of 4 float
        Unit, ``w >= 0``.
    warnings : list of str
        Always empty (every triple of angles is a rotation).

    """
    sequence = check_sequence(sequence)
    angles = _finite(f'euler {sequence} angles', angles, 3)
    if degrees:
        angles = [math.radians(a) for a in angles]
    return _canonical(euler_to_quaternion(angles, sequence)), []


def quaternion_from_dcm(dcm, tolerance=DCM_TOLERANCE):
    """
    Read a DCM ``C`` (9 values row-major, or 3 rows): inertial to body components.

    Parameters
    ----------
    dcm : sequence of 9 float, or 3x3
        ``C = R^T``.
    tolerance : float
        Largest ``max|C C^T - I|`` accepted; between :data:`DCM_EXACT_TOLERANCE` and this the
        matrix is projected to the nearest rotation with a warning.

    Returns
    -------
    quaternion : list of 4 float
        Unit, ``w >= 0``.
    warnings : list of str
        Set when the matrix had to be projected.

    Raises
    ------
    InputError
        Non-finite, not orthonormal within ``tolerance``, or a reflection (``det C = -1``).

    """
    matrix = np.array(_finite('dcm', np.ravel(dcm), 9)).reshape(3, 3)
    error = orthonormality_error(matrix)  # inf if the entries' squares overflow
    if not error <= tolerance:
        raise InputError(f'dcm is not orthonormal: max|C C^T - I| = {error:.3g} > '
                         f'{tolerance:g}')
    project = error > DCM_EXACT_TOLERANCE
    try:
        # Refuses det <= 0 in either case: the nearest rotation of a reflection is not near.
        matrix = validate_dcm(matrix, tolerance=tolerance, project=project)
    except ValueError as failure:
        raise InputError(f'dcm: {failure}') from None
    warnings = [f'dcm is not orthonormal (max|C C^T - I| = {error:.3g}); projected to the '
                'nearest rotation'] if project else []
    return _canonical(dcm_to_quaternion(matrix)), warnings


def quaternion_from_axis_angle(axis, angle, degrees=False):
    """
    Read an eigen-axis and angle (Euler's theorem).

    Parameters
    ----------
    axis : sequence of 3 float
        Any non-zero vector (normalised, with a warning when not unit).
    angle : float
        rad, or deg when ``degrees``; any real value, the sense given by the right-hand rule
        about ``axis``.
    degrees : bool
        ``angle`` is in degrees.

    Returns
    -------
    quaternion : list of 4 float
        Unit, ``w >= 0``.
    warnings : list of str
        Normalisation of the axis.

    """
    axis = _finite('axis', axis, 3)
    warnings = _norm_warnings('axis', axis, 'axis')
    (phi,) = _finite('angle', [angle], 1)
    if degrees:
        phi = math.radians(phi)
    return _canonical(axis_angle_to_quaternion(axis, phi)), warnings


def _floats(values):
    # + 0.0 turns -0.0 into 0.0: the sign of a zero means nothing here and confuses readers.
    return [float(v) + 0.0 for v in np.ravel(values)]


def _rows(matrix):
    return [_floats(row) for row in np.asarray(matrix, dtype=float)]


def euler_angles(quaternion, sequence, degrees=False):
    """
    Return ``{'sequence', 'angles', 'degrees', 'singular'}`` for one sequence (digit order).

    Parameters
    ----------
    quaternion : sequence of 4 float
        Unit quaternion ``(x, y, z, w)``.
    sequence : str
        One of the 12 sequences.
    degrees : bool
        Angles in degrees instead of rad.

    """
    angles, singular = quaternion_to_euler(quaternion, sequence, return_singular=True)
    angles = _floats(angles)
    if degrees:
        angles = [math.degrees(a) for a in angles]
    return {'sequence': sequence, 'angles': angles, 'degrees': bool(degrees),
            'singular': bool(singular)}


def _singular_warning(euler):
    sequence = euler['sequence']
    if sequence[0] != sequence[2]:  # Tait-Bryan: singular at a middle angle of +-90 deg
        where = 'pitch at +-90 deg' if sequence == '321' else 'middle angle at +-90 deg'
    else:  # proper Euler: singular at a middle angle of 0 or 180 deg
        where = 'middle angle at 0 or 180 deg'
    return (f'{sequence} Euler angles at gimbal lock ({where}): the split between the first '
            'and third rotation is undefined; the third is reported as 0 and the first carries '
            'the whole rotation about that axis')


def all_representations(quaternion, sequence='321', degrees=False, warnings=()):
    """
    Return every representation of one rotation as a JSON-ready ``dict``.

    Parameters
    ----------
    quaternion : sequence of 4 float
        Unit quaternion ``(x, y, z, w)``, e.g. from a ``quaternion_from_*`` reader.
    sequence : str
        The Euler sequence of the ``euler`` entry (``euler_321`` is always there too).
    degrees : bool
        Euler angles and the axis-angle ``angle`` in degrees; ``rotation_vector`` stays in rad.
    warnings : iterable of str
        The reader's warnings, listed first.

    Returns
    -------
    dict
        ``quaternion`` [x, y, z, w]; ``euler_parameters`` {epsilon: [3], eta};
        ``dcm`` (C, 3 rows); ``rotation_matrix`` (R = C^T, 3 rows); ``euler`` and
        ``euler_321`` {sequence, angles (digit order), degrees, singular};
        ``axis_angle`` {axis: [3], angle, degrees, regime}; ``rotation_vector`` (rad, [3]);
        ``warnings`` (list of str).

    """
    sequence = check_sequence(sequence)
    q = _floats(quaternion)
    epsilon, eta = quaternion_to_euler_parameters(q)
    axis, angle, regime = quaternion_to_axis_angle(q)
    angle = float(angle)
    result = {
        'quaternion': q,
        'euler_parameters': {'epsilon': _floats(epsilon), 'eta': float(eta)},
        'dcm': _rows(quaternion_to_dcm(q)),
        'rotation_matrix': _rows(quaternion_to_rotation_matrix(q)),
        'euler': euler_angles(q, sequence, degrees),
        'euler_321': euler_angles(q, '321', degrees),
        'axis_angle': {'axis': _floats(axis), 'angle': math.degrees(angle) if degrees else angle,
                       'degrees': bool(degrees), 'regime': str(regime)},
        'rotation_vector': _floats(quaternion_to_rotation_vector(q)),
        'warnings': list(warnings),
    }
    for key in ('euler_321', 'euler') if sequence != '321' else ('euler',):
        if result[key]['singular']:
            result['warnings'].append(_singular_warning(result[key]))
    return result
