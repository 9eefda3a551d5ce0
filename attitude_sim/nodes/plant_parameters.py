# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's parameters: the spec table and the simulator configuration built from it.

The ranges are physical: a sample at least every 1000 s and at most every 0.1 ms of simulation
time, a pace between a thousandth of and ten thousand times the wall clock (or 0, as fast as
possible), inertias a chip-sat to a space station could have. :func:`build_config` turns the
validated values into a :class:`~attitude_sim.core.simulator.SimulatorConfig`.

The spacecraft's parts are off unless configured, each with flat arrays (ROS parameters do not
nest): reaction wheels by ``wheel_names`` (one name per wheel; every other ``wheel_*`` array
holds one value per wheel in that order, or one value for all, ``wheel_axes`` three per wheel),
the orbit by ``orbit_altitude`` (0: none), its environment by ``gravity_gradient`` and
``magnetic_field``, magnetorquers by ``magnetorquer_max_dipole`` (empty: none).
"""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.geomagnetic import TiltedDipole
from attitude_sim.core.integrators import (DEFAULT_INTEGRATION_STEP, DEFAULT_INTEGRATOR,
                                           INTEGRATORS)
from attitude_sim.core.orbit import CircularOrbit, EarthRotation
from attitude_sim.core.rotations import (euler_to_quaternion, quaternion_angle_between,
                                         quaternion_normalize)
from attitude_sim.core.simulator import NANOSECONDS_PER_SECOND, SimulatorConfig, startup_check
from attitude_sim.core.wheels import ReactionWheel
from attitude_sim.nodes.parameters import ParameterError, ParameterSpec, Range

# Two initial attitudes given together must agree to this angle, rad.
INITIAL_ATTITUDE_AGREEMENT = 1e-9
# A given quaternion further than this from unit norm is normalised with a warning.
QUATERNION_NORM_TOLERANCE = 1e-6
# Inputs lockstep can wait for (topic names, relative to the node's namespace).
LOCKSTEP_INPUTS = ('torque', 'wheels/command', 'magnetorquers/command')
# A wheel axis further than this from unit norm is normalised with a warning.
AXIS_NORM_TOLERANCE = 1e-6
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


def non_empty_frame(value):
    """Return a frame id unless it is empty (refused)."""
    if not value:
        raise ValueError('must not be empty')
    return value


def _wheel_names(names):
    if not all(names):
        raise ValueError('a wheel name must not be empty')
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValueError(f'names must be unique: {", ".join(map(repr, repeated))} repeated')
    return names


def _axes(values):
    if len(values) % 3:
        raise ValueError(f'3 values per wheel (x, y, z of each axis in turn), got {len(values)}')
    for index in range(0, len(values), 3):
        if not any(values[index:index + 3]):
            raise ValueError(f'axis {index // 3} is zero')
    return values


# The spacecraft's parts, shared with the controllers (which need what they know of them).
WHEEL_NAMES = ParameterSpec(
    'wheel_names', 'strings', [],
    'Reaction wheel names, one per wheel, in the order of every wheel_* array (the names on '
    'wheels/command and wheels/state); empty = no wheels.', check=_wheel_names)
WHEEL_AXES = ParameterSpec(
    'wheel_axes', 'doubles', [],
    'Spin axis of each wheel in body axes, 3 values per wheel (x, y, z of each in turn); '
    'normalised with a warning if not unit. A positive motor torque accelerates the wheel '
    'about +axis; the body feels the opposite.', check=_axes)
WHEEL_INERTIA = ParameterSpec(
    'wheel_inertia', 'doubles', [],
    'Spin inertia of each wheel about its axis, kg m^2 (part of inertia, which is the whole '
    'spacecraft with the wheels locked): one value per wheel, or one for all.',
    bounds=Range(0.0, 1e3, low_open=True))
MAGNETORQUER_MAX_DIPOLE = ParameterSpec(
    'magnetorquer_max_dipole', 'doubles', [],
    'Magnetorquers: per body axis (x, y, z) limit of the dipole command, A m^2; empty = no '
    'magnetorquers (needs magnetic_field).', lengths=(0, 3),
    bounds=Range(0.0, 1e4, low_open=True))

# Per-wheel arrays after wheel_names: one value per wheel, or one for all; those with a value
# for an empty array may be left empty.
PER_WHEEL = {'wheel_inertia': None, 'wheel_max_torque': None, 'wheel_max_speed': None,
             'wheel_viscous_friction': 0.0, 'wheel_coulomb_friction': 0.0,
             'initial_wheel_speeds': 0.0}

INERTIAL_FRAME_ID = ParameterSpec(
    'inertial_frame_id', 'string', 'world',
    'frame_id of the inertial frame (torque commands in it are accepted); with an orbit it is '
    'ECI.', check=non_empty_frame)
BODY_FRAME_ID = ParameterSpec(
    'body_frame_id', 'string', 'body',
    'frame_id of the body frame (torque commands in it or empty are body axes).',
    check=non_empty_frame)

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
    INERTIAL_FRAME_ID,
    BODY_FRAME_ID,
    WHEEL_NAMES,
    WHEEL_AXES,
    WHEEL_INERTIA,
    ParameterSpec('wheel_max_torque', 'doubles', [],
                  'Motor torque limit of each wheel, N m: one value per wheel, or one for all.',
                  bounds=Range(0.0, 1e3, low_open=True)),
    ParameterSpec('wheel_max_speed', 'doubles', [],
                  'Speed limit of each wheel relative to the body, rad/s (no motor torque '
                  'beyond it that would speed it further): one value per wheel, or one for all.',
                  bounds=Range(0.0, 1e5, low_open=True)),
    ParameterSpec('wheel_viscous_friction', 'doubles', [],
                  'Viscous friction coefficient of each wheel, N m s/rad: one value per wheel, '
                  'or one for all; empty = 0.', bounds=Range(0.0, 1e3)),
    ParameterSpec('wheel_coulomb_friction', 'doubles', [],
                  'Coulomb friction torque of each wheel, N m: one value per wheel, or one for '
                  'all; empty = 0.', bounds=Range(0.0, 1e3)),
    ParameterSpec('initial_wheel_speeds', 'doubles', [],
                  'Initial speed of each wheel relative to the body, rad/s: one value per '
                  'wheel, or one for all; empty = at rest.'),
    ParameterSpec('orbit_altitude', 'double', 0.0,
                  'Circular orbit altitude above the WGS 84 equatorial radius, m; 0 = no orbit '
                  '(the inertial frame is then ECI).', bounds=Range(1e5, 1e9, zero_too=True)),
    ParameterSpec('orbit_inclination', 'double', 0.0, 'Orbit inclination, rad.',
                  bounds=Range(0.0, math.pi)),
    ParameterSpec('orbit_raan', 'double', 0.0,
                  'Right ascension of the ascending node, rad (from the ECI x axis).'),
    ParameterSpec('orbit_argument_of_latitude', 'double', 0.0,
                  'Argument of latitude at t = 0, rad (from the ascending node).'),
    ParameterSpec('earth_rotation_angle', 'double', 0.0,
                  'Earth rotation angle (ECI x to ECEF x about z) at t = 0, rad: turns the '
                  'geomagnetic field.'),
    ParameterSpec('gravity_gradient', 'bool', False,
                  'Apply the gravity-gradient torque (needs an orbit).'),
    ParameterSpec('magnetic_field', 'bool', False,
                  'Geomagnetic field (IGRF-14 dipole at epoch 2025.0) at the spacecraft (needs '
                  'an orbit): published, and acting on the magnetorquers and residual_dipole.'),
    MAGNETORQUER_MAX_DIPOLE,
    ParameterSpec('residual_dipole', 'doubles', [0.0, 0.0, 0.0],
                  "The spacecraft's own constant magnetic dipole, A m^2, body axes (needs "
                  'magnetic_field unless zero).', lengths=(3,)),
    ParameterSpec('lvlh_frame_id', 'string', 'lvlh',
                  'frame_id of the local-vertical local-horizontal frame (z nadir, y opposite '
                  'the orbit normal) of attitude/lvlh_quaternion.', check=non_empty_frame),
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


def per_wheel(values, name, count):
    """
    Return the per-wheel array ``name`` of ``values`` expanded to ``count`` floats.

    One value is for every wheel; an empty array stands for its :data:`PER_WHEEL` value where
    it has one. Raises :class:`ParameterError` for any other length.
    """
    given, empty = values[name], PER_WHEEL[name]
    wheels = f'{count} wheel' + 's' * (count != 1)
    if len(given) == count:
        return list(given)
    if len(given) == 1 and count:
        return list(given) * count
    if not given and empty is not None:
        return [empty] * count
    if not count:
        raise ParameterError(name, f'{len(given)} value{"s" * (len(given) != 1)} but no wheels '
                             '(wheel_names is empty)')
    accepted = f'{count} (one per wheel) or 1 (for all)'
    if empty is not None:
        accepted += ', or none'
    raise ParameterError(name, f'{len(given)} values for {wheels} (wheel_names); give '
                         f'{accepted}')


def check_wheels(values, arrays):
    """Refuse ``wheel_axes`` and the per-wheel ``arrays`` whose lengths disagree with the names."""
    count = len(values['wheel_names'])
    if len(values['wheel_axes']) != 3 * count:
        raise ParameterError('wheel_axes', f'{len(values["wheel_axes"])} values for {count} '
                             f'wheel{"s" * (count != 1)} (wheel_names); give 3 per wheel')
    for name in arrays:
        per_wheel(values, name, count)


def wheel_axes(values):
    """Return ``(axes, warnings)``: each wheel's axis (3 floats) and a warning if not unit."""
    names = values['wheel_names']
    axes = [values['wheel_axes'][3 * k:3 * k + 3] for k in range(len(names))]
    warnings = [f"wheel_axes: the axis of wheel '{name}' has norm {math.hypot(*axis):.9g}; "
                'normalised' for name, axis in zip(names, axes)
                if abs(math.hypot(*axis) - 1.0) > AXIS_NORM_TOLERANCE]
    return axes, warnings


def check_combination(values):
    """Refuse plant parameters that do not go together (start-up and run time)."""
    if values['real_time_factor'] == 0.0 and not values['publish_clock']:
        raise ParameterError(
            'real_time_factor', '0 (as fast as possible) requires publish_clock: true, '
            'or nothing else in the graph can follow the simulation time')
    frames = ('inertial_frame_id', 'body_frame_id', 'lvlh_frame_id')
    for index, name in enumerate(frames[1:], 1):
        for other in frames[:index]:
            if values[name] == values[other]:
                raise ParameterError(name, f'must differ from {other}')
    attitude_from_parameters(values['initial_quaternion'], values['initial_euler_321'])
    check_wheels(values, PER_WHEEL)
    count = len(values['wheel_names'])
    orbit = values['orbit_altitude'] > 0.0
    for name in ('gravity_gradient', 'magnetic_field'):
        if values[name] and not orbit:
            raise ParameterError(name, 'needs an orbit (orbit_altitude > 0)')
    for name, given in (('magnetorquer_max_dipole', bool(values['magnetorquer_max_dipole'])),
                        ('residual_dipole', any(values['residual_dipole']))):
        if given and not values['magnetic_field']:
            raise ParameterError(name, 'needs magnetic_field: true (and an orbit)')
    configured = {'torque': True, 'wheels/command': bool(count),
                  'magnetorquers/command': bool(values['magnetorquer_max_dipole'])}
    missing = [name for name in values['lockstep_inputs'] if not configured[name]]
    if missing:
        raise ParameterError('lockstep_inputs', f'{", ".join(missing)} not configured (no '
                             + ' and no '.join('wheels' if name.startswith('wheels') else
                                               'magnetorquers' for name in missing) + ')')


def wheels_from_parameters(values):
    """
    Return ``(wheels, initial speeds, warnings)`` from checked plant values.

    ``wheels`` is a tuple of :class:`~attitude_sim.core.wheels.ReactionWheel` (axes
    normalised; a warning for each that was not unit).
    """
    axes, warnings = wheel_axes(values)
    columns = [per_wheel(values, name, len(axes)) for name in PER_WHEEL]
    wheels = tuple(ReactionWheel(axis, *row[:5]) for axis, row in zip(axes, zip(*columns)))
    return wheels, tuple(columns[-1]), warnings


# startup_check's fields, as the parameters a user changes to fix them.
_STARTUP_PARAMETERS = {'initial_body_rates': 'initial_body_rates',
                       'initial_wheel_speeds': 'initial_wheel_speeds',
                       'wheels.spin_inertia': 'wheel_inertia',
                       'wheels.viscous_friction': 'wheel_viscous_friction'}


def build_config(values):
    """
    Return ``(SimulatorConfig, warnings)`` from validated, mutually consistent values.

    Refuses initial body rates that the integrator cannot integrate at the step.
    """
    quaternion, warnings = attitude_from_parameters(values['initial_quaternion'],
                                                    values['initial_euler_321'])
    wheels, speeds, wheel_warnings = wheels_from_parameters(values)
    warnings += wheel_warnings
    orbit = None
    if values['orbit_altitude'] > 0.0:
        orbit = CircularOrbit.from_altitude(
            values['orbit_altitude'], values['orbit_inclination'], values['orbit_raan'],
            values['orbit_argument_of_latitude'])
    field = TiltedDipole(earth_rotation=EarthRotation(values['earth_rotation_angle'])) \
        if values['magnetic_field'] else None
    config = SimulatorConfig(
        inertia=Inertia.from_values(values['inertia']),
        initial_quaternion=quaternion,
        initial_body_rates=tuple(values['initial_body_rates']),
        integration_step_ns=seconds_to_nanoseconds(values['integration_step']),
        integrator=values['integrator'],
        publish_rate=values['publish_rate'],
        torque_timeout_ns=seconds_to_nanoseconds(values['torque_timeout']),
        max_torque=values['max_torque'],
        wheels=wheels,
        initial_wheel_speeds=speeds,
        orbit=orbit,
        gravity_gradient=values['gravity_gradient'],
        magnetic_field=field,
        max_dipole=tuple(values['magnetorquer_max_dipole']) or None,
        residual_dipole=tuple(values['residual_dipole']),
    )
    error, warning = startup_check(config)
    if error:
        raise ParameterError(_STARTUP_PARAMETERS[error.field], error)
    if warning:
        warnings.append(warning)
    return config, warnings


def seconds_to_nanoseconds(seconds):
    """Round a duration in seconds to whole nanoseconds (an int)."""
    return int(round(seconds * NANOSECONDS_PER_SECOND))
