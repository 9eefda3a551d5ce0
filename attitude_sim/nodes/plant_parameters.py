# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's parameters: the spec table and the simulator configuration built from it.

The ranges are physical: a sample at least every 1000 s and at most every 0.1 ms of simulation
time, a pace between a thousandth of and ten thousand times the wall clock (or 0, as fast as
possible), inertias a chip-sat to a space station could have. :func:`build_config` turns the
validated values into a :class:`~attitude_sim.core.simulator.SimulatorConfig`.
"""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.integrators import (DEFAULT_INTEGRATION_STEP, DEFAULT_INTEGRATOR,
                                           INTEGRATORS)
from attitude_sim.core.rotations import (euler_to_quaternion, quaternion_angle_between,
                                         quaternion_normalize)
from attitude_sim.core.simulator import NANOSECONDS_PER_SECOND, SimulatorConfig, startup_check
from attitude_sim.nodes.parameters import ParameterError, ParameterSpec, Range

# Two initial attitudes given together must agree to this angle, rad.
INITIAL_ATTITUDE_AGREEMENT = 1e-9
# A given quaternion further than this from unit norm is normalised with a warning.
QUATERNION_NORM_TOLERANCE = 1e-6
# Inputs lockstep can wait for (topic names, relative to the node's namespace).
LOCKSTEP_INPUTS = ('torque',)
# Principal moments outside this range (kg m^2) are no spacecraft: a 10 g chip-sat has ~1e-7,
# the ISS ~1e8.
INERTIA_RANGE = (1e-12, 1e12)


def _inertia(values):
    inertia = Inertia.from_values(values)
    low, high = INERTIA_RANGE
    moments = inertia.principal_moments
    if moments[0] < low or moments[-1] > high:
        raise ValueError(f'principal moments {", ".join(f"{m:.6g}" for m in moments)} kg m^2 '
                         f'are outside [{low:g}, {high:g}]')
    return values


def _norm(values):
    """
    Return the Euclidean norm of finite ``values`` and its text, neither over- nor underflowing.

    A norm beyond the float range (four components of 1e308) is written as a product.
    """
    largest = max(abs(v) for v in values)
    if not largest:
        return 0.0, '0'
    ratio = math.hypot(*(v / largest for v in values))
    norm = largest * ratio
    return norm, f'{norm:.9g}' if math.isfinite(norm) else f'{ratio:.9g} x {largest:.9g}'


def nonzero_quaternion(values):
    """Return ``values`` unless they are the zero quaternion (refused: not a rotation)."""
    if not _norm(values)[0] > 0.0:
        raise ValueError('the zero quaternion is not a rotation')
    return values


def _frame(value):
    if not value:
        raise ValueError('must not be empty')
    return value


INERTIA = ParameterSpec(
    'inertia', 'doubles', [0.185, 0.144, 0.061],
    'Inertia tensor in body axes, kg m^2: 9 values (row-major 3x3, symmetric, positive '
    'definite) or 3 principal moments; the triangle inequality must hold.',
    lengths=(3, 9), check=_inertia)

PLANT_PARAMETERS = (
    INERTIA,
    ParameterSpec('initial_quaternion', 'doubles', None,
                  'Initial attitude (x, y, z, w), body orientation in the inertial frame; '
                  'normalised with a warning if not unit. Not set: identity.',
                  lengths=(4,), check=nonzero_quaternion),
    ParameterSpec('initial_euler_321', 'doubles', None,
                  'Initial attitude as 3-2-1 Euler angles (roll, pitch, yaw), rad; may be given '
                  'with initial_quaternion only if both agree.', lengths=(3,)),
    ParameterSpec('initial_body_rates', 'doubles', [0.0, 0.0, 0.0],
                  'Initial angular velocity in body axes, rad/s.', lengths=(3,)),
    ParameterSpec('integration_step', 'double', DEFAULT_INTEGRATION_STEP,
                  'Fixed integration step, s (rounded to a whole nanosecond).',
                  bounds=Range(1e-6, 1.0)),
    ParameterSpec('integrator', 'string', DEFAULT_INTEGRATOR,
                  'Integration method: ' + ', '.join(sorted(INTEGRATORS)) + '.',
                  choices=tuple(sorted(INTEGRATORS))),
    ParameterSpec('publish_rate', 'double', 100.0,
                  'Samples published per second of simulation time, Hz.',
                  bounds=Range(0.001, 10000.0), read_only=False),
    ParameterSpec('real_time_factor', 'double', 1.0,
                  'Simulated seconds per wall-clock second; 0 = as fast as possible (requires '
                  'publish_clock).', bounds=Range(0.001, 10000.0, zero_too=True),
                  read_only=False),
    ParameterSpec('publish_clock', 'bool', False,
                  'Publish /clock with the simulation time (for use_sim_time graphs).'),
    ParameterSpec('start_paused', 'bool', False,
                  'Start paused; ~/pause false starts integration.'),
    ParameterSpec('torque_timeout', 'double', 0.0,
                  'A torque command older than this (simulation time, s) counts as zero; '
                  '0 = hold forever.', bounds=Range(0.0, 1e9), read_only=False),
    ParameterSpec('max_torque', 'double', 0.0,
                  'Per-component torque saturation, N m, in the frame the command is given in; '
                  '0 = none.', bounds=Range(0.0, 1e9), read_only=False),
    ParameterSpec('lockstep', 'bool', False,
                  'Lockstep: after publishing a sample, wait for a command stamped with its stamp '
                  'on every lockstep input before integrating on.'),
    ParameterSpec('lockstep_inputs', 'strings', ['torque'],
                  'The inputs whose commands lockstep waits for.', choices=LOCKSTEP_INPUTS),
    ParameterSpec('lockstep_timeout', 'double', 1.0,
                  'Wall-clock s lockstep waits before it goes on with the commands it holds; '
                  '0 = wait for ever.', bounds=Range(0.0, 3600.0), read_only=False),
    ParameterSpec('sim_time_limit', 'double', 0.0,
                  'Pause once simulation time reaches this, s (the last sample at or before it '
                  'is published); 0 = no limit.', bounds=Range(0.0, 1e9), read_only=False),
    ParameterSpec('inertial_frame_id', 'string', 'world',
                  'frame_id of the inertial frame (torque commands in it are accepted).',
                  check=_frame),
    ParameterSpec('body_frame_id', 'string', 'body',
                  'frame_id of the body frame (torque commands in it or empty are body axes).',
                  check=_frame),
)


def attitude_from_parameters(quaternion, roll_pitch_yaw,
                             names=('initial_quaternion', 'initial_euler_321')):
    """
    Return ``(quaternion, warnings)`` from an optional quaternion and optional 3-2-1 angles.

    ``roll_pitch_yaw`` are 3-2-1 angles in the order of the parameters. Either may be None;
    both given must agree within :data:`INITIAL_ATTITUDE_AGREEMENT`; neither means the
    identity. ``names`` are the two parameters' names, for the messages.
    """
    warnings = []
    result = (0.0, 0.0, 0.0, 1.0)
    if quaternion is not None:
        norm, text = _norm(quaternion)
        if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
            warnings.append(f'{names[0]} has norm {text}; normalised')
        result = tuple(float(v) for v in quaternion_normalize(quaternion))
    if roll_pitch_yaw is not None:
        roll, pitch, yaw = roll_pitch_yaw
        from_euler = tuple(float(v) for v in euler_to_quaternion((yaw, pitch, roll), '321'))
        if quaternion is not None:
            disagreement = float(quaternion_angle_between(result, from_euler))
            if disagreement > INITIAL_ATTITUDE_AGREEMENT:
                raise ParameterError(
                    names[1], f'disagrees with {names[0]} by {disagreement:.3g} rad; give '
                    'one of them, or both consistent')
        else:
            result = from_euler
    return result, warnings


def check_combination(values):
    """Refuse plant parameters that do not go together (start-up and run time)."""
    if values['real_time_factor'] == 0.0 and not values['publish_clock']:
        raise ParameterError(
            'real_time_factor', '0 (as fast as possible) requires publish_clock: true, '
            'or nothing else in the graph can follow the simulation time')
    if values['inertial_frame_id'] == values['body_frame_id']:
        raise ParameterError('body_frame_id', 'must differ from inertial_frame_id')
    attitude_from_parameters(values['initial_quaternion'], values['initial_euler_321'])


def build_config(values):
    """
    Return ``(SimulatorConfig, warnings)`` from validated, mutually consistent values.

    Refuses initial body rates that the integrator cannot integrate at the step.
    """
    quaternion, warnings = attitude_from_parameters(values['initial_quaternion'],
                                                    values['initial_euler_321'])
    config = SimulatorConfig(
        inertia=Inertia.from_values(values['inertia']),
        initial_quaternion=quaternion,
        initial_body_rates=tuple(values['initial_body_rates']),
        integration_step_ns=seconds_to_nanoseconds(values['integration_step']),
        integrator=values['integrator'],
        publish_rate=values['publish_rate'],
        torque_timeout_ns=seconds_to_nanoseconds(values['torque_timeout']),
        max_torque=values['max_torque'],
    )
    error, warning = startup_check(config)
    if error:
        raise ParameterError('initial_body_rates', error)
    if warning:
        warnings.append(warning)
    return config, warnings


def seconds_to_nanoseconds(seconds):
    """Round a duration in seconds to whole nanoseconds (an int)."""
    return int(round(seconds * NANOSECONDS_PER_SECOND))
