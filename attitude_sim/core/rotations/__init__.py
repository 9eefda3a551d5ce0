# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Attitude representations and conversions: pure numpy, no ROS.

Conventions (one set, everywhere; those of ``docs/interface.md``)
------------------------------------------------------------
- Quaternion ``q = (x, y, z, w)``: ROS order (scalar last), Hamilton product, unit norm.
  ``q`` is the body frame's orientation in the inertial frame (REP 103): ``v_I = R(q) v_B``.
  ``q`` and ``-q`` are the same rotation; "canonical" means ``w >= 0`` (at ``w == 0`` the first
  non-zero of ``x, y, z`` positive). Conversions from ``q`` normalise it; zero or non-finite
  input raises ValueError.
- Direction cosine matrix ``C = ^B Q ^I = R(q)^T``: maps inertial components to body
  components. Elementary (passive) matrices ``Q_1(a) = [[1,0,0],[0,c,s],[0,-s,c]]``,
  ``Q_2(a) = [[c,0,-s],[0,1,0],[s,0,c]]``, ``Q_3(a) = [[c,s,0],[-s,c,0],[0,0,1]]``.
  A matrix read as a rotation must be orthonormal within :data:`ORTHONORMALITY_TOLERANCE` with
  ``det > 0``, else :class:`NotARotationError` (:func:`validate_dcm` can project instead); it is
  read as the rotation nearest to it.
- Euler angles: sequences named by axis digits (:data:`EULER_SEQUENCES`: ``'321'``, ``'313'``,
  ..., 6 Tait-Bryan and 6 proper), intrinsic (about the body's successive axes), angles always
  in digit order (first rotation first): sequence ``'abc'`` with ``(t1, t2, t3)`` is
  ``C = Q_c(t3) Q_b(t2) Q_a(t1)``. 3-2-1: ``(yaw psi, pitch theta, roll phi)``,
  ``C = Q_phi Q_theta Q_psi``, ``R = Rz(psi) Ry(theta) Rx(phi)``; 3-1-3: ``(Omega, i, omega)``.
  Ranges: first and third in (-pi, pi]; middle in [-pi/2, pi/2] (Tait-Bryan) or [0, pi]
  (proper). Gimbal lock (middle within :data:`GIMBAL_LOCK_TOLERANCE` rad of +-pi/2, resp. 0 or
  pi): third angle 0, the first carries the rotation, flag via ``return_singular``; never NaN.
- Euler parameters ``epsilon = a sin(phi/2)``, ``eta = cos(phi/2)``: numerically
  ``(q.x, q.y, q.z)`` and ``q.w``.
- Axis-angle (Euler's eigen-axis theorem) ``C = cos(phi) I + (1 - cos(phi)) a a^T
  - sin(phi) [a x]``, ``phi`` in [0, pi], regimes ``'general'``, ``'zero'`` (axis undefined:
  ``(1, 0, 0)``, below :data:`PHI_ZERO_TOLERANCE`) and ``'pi'`` (canonical axis sign: first
  non-zero component positive, within :data:`PHI_PI_TOLERANCE`). Rotation vector ``a phi``.
- Composition: rotation ``q1`` followed by ``q2`` about the new body axes is ``q1 (x) q2``
  (``C = C2 C1``).
- Body rates ``omega``: body relative to inertial, in body axes, rad/s; Euler-angle rates by the
  lecture's eq. (30)/(31), singular below :data:`EULER_RATE_SINGULARITY_TOLERANCE`.
- Units: rad, rad/s.

Tolerances (all documented where defined)
------------------------------------------
- :data:`ORTHONORMALITY_TOLERANCE` = 1e-9: largest accepted ``max|C C^T - I|``.
- :data:`NEAREST_ROTATION_THRESHOLD` = 1e-14: ``max|C C^T - I|`` above which an accepted matrix
  is replaced by its nearest rotation before it is converted.
- :data:`GIMBAL_LOCK_TOLERANCE` = 1e-12 rad: middle angle this close to singular is gimbal lock.
- :data:`EULER_RATE_SINGULARITY_TOLERANCE` = 1e-6: smallest ``|cos t2|`` (``|sin t2|``
  proper) for which Euler-angle rates are computed.
- :data:`PHI_ZERO_TOLERANCE` = :data:`PHI_PI_TOLERANCE` = 1e-12 rad: axis-angle regimes.

Every function takes one rotation (``q`` ``(4,)``, ``C`` ``(3, 3)``, angles ``(3,)``) or a
batch (``(N, 4)``, ``(N, 3, 3)``, ``(N, 3)``) and returns the matching shape. Each formula is
one kernel, run on plain floats for one rotation and on numpy columns for a batch (see
:mod:`attitude_sim.core.rotations._dispatch`). One rotation is cheapest as a float64 array or a
tuple/list of Python floats; other sequences and dtypes are converted first.

Finite input (:mod:`._dispatch`): quaternions and axes of any finite non-zero norm, angles of
any size, and vectors to rotate and rates up to the largest float are converted without
overflow; a result that does not fit in a float is refused, never returned as inf or NaN
(rotation vectors, whose length is an angle, are refused from 1e150 rad on). Matrices are read
as their nearest rotation (above :data:`NEAREST_ROTATION_THRESHOLD`), so their singularity flags
are those of the rotation they approximate (see :mod:`.dcm`).

Exceptions (all ValueError): ValueError for a wrong shape, a non-finite entry, a zero
quaternion or axis, an unknown sequence or batch sizes that differ; :class:`NotARotationError`
for a matrix that is not a rotation; :class:`EulerRateSingularityError` for Euler-angle rates at
the singularity (unless ``return_singular``); :class:`OutOfRangeError` for a finite input whose
result lies beyond the float range.

"""

from attitude_sim.core.rotations._dispatch import OutOfRangeError
from attitude_sim.core.rotations.axis_angle import (axis_angle_to_dcm, axis_angle_to_quaternion,
                                                    composite_axis_angle, dcm_to_axis_angle,
                                                    PHI_PI_TOLERANCE, PHI_ZERO_TOLERANCE,
                                                    quaternion_to_axis_angle)
from attitude_sim.core.rotations.dcm import (dcm_to_quaternion, NEAREST_ROTATION_THRESHOLD,
                                             NotARotationError, orthonormality_error,
                                             ORTHONORMALITY_TOLERANCE, quaternion_to_dcm,
                                             quaternion_to_rotation_matrix,
                                             rotation_matrix_to_quaternion, validate_dcm)
from attitude_sim.core.rotations.elementary import elementary_dcm
from attitude_sim.core.rotations.euler import (dcm_to_euler, EULER_SEQUENCES, euler_to_dcm,
                                               euler_to_quaternion, GIMBAL_LOCK_TOLERANCE,
                                               orbit_elements_to_dcm, quaternion_to_euler)
from attitude_sim.core.rotations.euler_rates import (body_rates_to_euler_rates,
                                                     EULER_RATE_SINGULARITY_TOLERANCE,
                                                     euler_rates_to_body_rates,
                                                     EulerRateSingularityError)
from attitude_sim.core.rotations.quaternion import (euler_parameters_to_quaternion,
                                                    quaternion_angle_between, quaternion_canonical,
                                                    quaternion_conjugate, quaternion_multiply,
                                                    quaternion_normalize, quaternion_relative,
                                                    quaternion_rotate_vector,
                                                    quaternion_to_euler_parameters)
from attitude_sim.core.rotations.rotation_vector import (quaternion_to_rotation_vector,
                                                         rotation_vector_to_quaternion)

__all__ = [
    'OutOfRangeError',
    # quaternion
    'quaternion_multiply', 'quaternion_conjugate', 'quaternion_normalize',
    'quaternion_rotate_vector', 'quaternion_canonical', 'quaternion_relative',
    'quaternion_angle_between', 'quaternion_to_euler_parameters',
    'euler_parameters_to_quaternion',
    # dcm
    'NEAREST_ROTATION_THRESHOLD', 'NotARotationError', 'ORTHONORMALITY_TOLERANCE',
    'orthonormality_error', 'quaternion_to_rotation_matrix', 'quaternion_to_dcm',
    'dcm_to_quaternion', 'rotation_matrix_to_quaternion', 'elementary_dcm', 'validate_dcm',
    # euler
    'EULER_SEQUENCES', 'GIMBAL_LOCK_TOLERANCE', 'euler_to_dcm', 'euler_to_quaternion',
    'dcm_to_euler', 'quaternion_to_euler', 'orbit_elements_to_dcm',
    # euler_rates
    'EULER_RATE_SINGULARITY_TOLERANCE', 'EulerRateSingularityError',
    'euler_rates_to_body_rates', 'body_rates_to_euler_rates',
    # axis_angle
    'PHI_ZERO_TOLERANCE', 'PHI_PI_TOLERANCE', 'dcm_to_axis_angle', 'axis_angle_to_dcm',
    'quaternion_to_axis_angle', 'axis_angle_to_quaternion', 'quaternion_to_rotation_vector',
    'rotation_vector_to_quaternion', 'composite_axis_angle',
]
