# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's parameters as data: names, defaults, units, ranges and validation.

No ROS import: the node turns :data:`PARAMETERS` into ``ParameterDescriptor`` declarations and
calls :func:`validate_value` from its one on-set-parameters callback (start-up and run time
alike), then :func:`build_config` once for the cross-parameter checks. A bad value raises
:class:`ParameterError`, whose message names the parameter and says why.
"""

from dataclasses import dataclass
import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.integrators import DEFAULT_INTEGRATION_STEP, DEFAULT_INTEGRATOR, INTEGRATORS
from attitude_sim.core.rotations import (euler_to_quaternion, quaternion_angle_between,
                                         quaternion_normalize)
from attitude_sim.core.simulator import NANOSECONDS_PER_SECOND, SimulatorConfig

# Two initial attitudes given together must agree to this angle, rad.
INITIAL_ATTITUDE_AGREEMENT = 1e-9
# A given quaternion further than this from unit norm is normalised with a warning.
QUATERNION_NORM_TOLERANCE = 1e-6


# `ros2 param dump` writes an unset parameter as `null`, which rcl's YAML parser reads back as
# the string 'null': for a parameter without a default that means "not given", so that a dumped
# file loads again.
_DUMPED_NULLS = ('null', 'Null', 'NULL', '~')


def is_dumped_null(value):
    """Return True for what a dumped ``null`` reloads as (the string ``'null'``, ``'~'``)."""
    return type(value) is str and value in _DUMPED_NULLS


class ParameterError(ValueError):
    """A parameter value that cannot be used: ``str()`` is one line naming it."""

    def __init__(self, name, reason):
        super().__init__(f"parameter '{name}': {reason}")
        self.name = name
        self.reason = reason


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter: ``kind`` is 'double', 'doubles', 'string' or 'bool'.

    ``default`` None means declared without a value (statically typed, "not given");
    ``minimum``/``maximum`` bound scalars (``minimum_exclusive`` makes the lower bound open);
    ``read_only`` parameters cannot change once the node runs.
    """

    name: str
    kind: str
    default: object
    description: str
    minimum: float = None
    maximum: float = None
    minimum_exclusive: bool = False
    read_only: bool = True


PARAMETERS = (
    ParameterSpec('inertia', 'doubles', [0.185, 0.144, 0.061],
                  'Inertia tensor in body axes, kg m^2: 9 values (row-major 3x3, symmetric, '
                  'positive definite) or 3 principal moments; triangle inequality must hold.'),
    ParameterSpec('initial_quaternion', 'doubles', None,
                  'Initial attitude (x, y, z, w), body orientation in the inertial frame; '
                  'normalised with a warning if not unit. Default: identity.'),
    ParameterSpec('initial_euler_321', 'doubles', None,
                  'Initial attitude as 3-2-1 Euler angles (roll, pitch, yaw), rad; may be '
                  'given with initial_quaternion only if both agree.'),
    ParameterSpec('initial_body_rates', 'doubles', [0.0, 0.0, 0.0],
                  'Initial angular velocity in body axes, rad/s.'),
    ParameterSpec('integration_step', 'double', DEFAULT_INTEGRATION_STEP,
                  'Fixed integration step, s (rounded to a whole nanosecond).',
                  minimum=1e-6, maximum=1.0),
    ParameterSpec('integrator', 'string', DEFAULT_INTEGRATOR,
                  'Integration method: ' + ', '.join(sorted(INTEGRATORS)) + '.'),
    ParameterSpec('publish_rate', 'double', 100.0,
                  'Samples published per second of simulation time, Hz.',
                  minimum=0.0, maximum=10000.0, minimum_exclusive=True, read_only=False),
    ParameterSpec('real_time_factor', 'double', 1.0,
                  'Simulated seconds per wall-clock second; 0 = as fast as possible '
                  '(requires publish_clock).', minimum=0.0, maximum=10000.0, read_only=False),
    ParameterSpec('publish_clock', 'bool', False,
                  'Publish /clock with the simulation time (for use_sim_time graphs).'),
    ParameterSpec('start_paused', 'bool', False,
                  'Start paused; ~/pause false starts integration.'),
    ParameterSpec('torque_timeout', 'double', 0.0,
                  'A torque command older than this (simulation time, s) counts as zero; '
                  '0 = hold forever.', minimum=0.0, maximum=1e9, read_only=False),
    ParameterSpec('max_torque', 'double', 0.0,
                  'Per-component torque saturation, N m, in the frame the command is given '
                  'in; 0 = none.', minimum=0.0, maximum=1e9, read_only=False),
    ParameterSpec('inertial_frame_id', 'string', 'world',
                  'frame_id of the inertial frame (torque commands in it are accepted).'),
    ParameterSpec('body_frame_id', 'string', 'body',
                  'frame_id of the body frame (torque commands in it or empty are body axes).'),
)
SPECS = {spec.name: spec for spec in PARAMETERS}


def _finite_numbers(name, value, lengths):
    if isinstance(value, (str, bytes, bool)) or not hasattr(value, '__len__'):
        raise ParameterError(name, f'expected a list of {" or ".join(map(str, lengths))} numbers')
    numbers = [float(v) for v in value]
    if len(numbers) not in lengths:
        raise ParameterError(
            name, f'expected {" or ".join(map(str, lengths))} values, got {len(numbers)}')
    if not all(math.isfinite(v) for v in numbers):
        raise ParameterError(name, f'values must be finite, got {numbers}')
    return numbers


def validate_value(name, value):
    """
    Check one value against its spec and return it in canonical Python form.

    Unknown names are returned unchanged (the validator owns only its own parameters);
    ``None`` means "not given" and is allowed only for parameters without a default (for them,
    a dumped ``null`` too: :func:`is_dumped_null`).
    """
    spec = SPECS.get(name)
    if spec is None:
        return value
    if value is None or (spec.default is None and is_dumped_null(value)):
        if spec.default is not None:
            raise ParameterError(name, 'a value is required')
        return None
    if spec.kind == 'doubles':
        lengths = {'inertia': (3, 9), 'initial_quaternion': (4,)}.get(name, (3,))
        numbers = _finite_numbers(name, value, lengths)
        if name == 'inertia':
            try:
                Inertia.from_values(numbers)
            except ValueError as error:
                raise ParameterError(name, str(error)) from None
        if name == 'initial_quaternion' and not math.hypot(*numbers) > 0.0:
            raise ParameterError(name, 'the zero quaternion is not a rotation')
        return numbers
    if spec.kind == 'double':
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(name, f'expected a number, got {value!r}')
        number = float(value)
        if not math.isfinite(number):
            raise ParameterError(name, f'must be finite, got {number}')
        low, high = spec.minimum, spec.maximum
        if low is not None and (number < low or (spec.minimum_exclusive and number == low)):
            raise ParameterError(
                name, f'{number} is below the range {"(" if spec.minimum_exclusive else "["}'
                f'{low}, {high}]')
        if high is not None and number > high:
            raise ParameterError(name, f'{number} is above the range [{low}, {high}]')
        return number
    if spec.kind == 'bool':
        if not isinstance(value, bool):
            raise ParameterError(name, f'expected true or false, got {value!r}')
        return value
    if not isinstance(value, str):
        raise ParameterError(name, f'expected a string, got {value!r}')
    if name == 'integrator' and value not in INTEGRATORS:
        raise ParameterError(
            name, f'unknown integrator {value!r}; choose one of {", ".join(sorted(INTEGRATORS))}')
    if name.endswith('_frame_id') and not value:
        raise ParameterError(name, 'must not be empty')
    return value


def attitude_from_parameters(quaternion, euler_321, names=('initial_quaternion',
                                                           'initial_euler_321')):
    """
    Return ``(quaternion, warnings)`` from an optional quaternion and optional 3-2-1 angles.

    Either may be None; both given must agree within :data:`INITIAL_ATTITUDE_AGREEMENT`;
    neither means the identity. ``names`` are the two parameters' names, for the messages.
    """
    warnings = []
    result = (0.0, 0.0, 0.0, 1.0)
    if quaternion is not None:
        norm = math.sqrt(sum(v * v for v in quaternion))
        if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
            warnings.append(f'{names[0]} has norm {norm:.9g}; normalised')
        result = tuple(float(v) for v in quaternion_normalize(quaternion))
    if euler_321 is not None:
        roll, pitch, yaw = euler_321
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


def build_config(values):
    """Return ``(SimulatorConfig, warnings)`` from validated values, checking combinations."""
    if values['real_time_factor'] == 0.0 and not values['publish_clock']:
        raise ParameterError(
            'real_time_factor', '0 (as fast as possible) requires publish_clock: true, '
            'or nothing else in the graph can follow the simulation time')
    if values['inertial_frame_id'] == values['body_frame_id']:
        raise ParameterError('body_frame_id', 'must differ from inertial_frame_id')
    quaternion, warnings = attitude_from_parameters(values.get('initial_quaternion'),
                                                    values.get('initial_euler_321'))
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
    return config, warnings


def seconds_to_nanoseconds(seconds):
    """Round a duration in seconds to whole nanoseconds (an int)."""
    return int(round(seconds * NANOSECONDS_PER_SECOND))
