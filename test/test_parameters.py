# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_node parameter specs and validation, without a node: every refusal names it."""

import math

from attitude_sim.nodes.parameters import ParameterError
from attitude_sim.nodes.plant_parameters import (build_config, check_combination,
                                                 PLANT_PARAMETERS)
import pytest

SPECS = {spec.name: spec for spec in PLANT_PARAMETERS}


def validate_value(name, value):
    return SPECS[name].validate(value)


def defaults(**overrides):
    values = {spec.name: spec.default for spec in PLANT_PARAMETERS}
    values.update(overrides)
    values = {name: validate_value(name, value) for name, value in values.items()}
    check_combination(values)
    return values


def test_defaults_build_a_valid_config():
    config, warnings = build_config(defaults())
    assert config.initial_quaternion == (0.0, 0.0, 0.0, 1.0)
    assert warnings == []
    assert config.integration_step_ns == round(SPECS['integration_step'].default * 1e9)


@pytest.mark.parametrize('name, value, fragment', [
    ('inertia', [1.0, 2.0], '3 or 9 values'),
    ('inertia', [1, 2, 3, 4, 5, 6, 7, 8, 9], 'symmetric'),
    ('inertia', [1.0, 1.0, 5.0], 'triangle'),
    ('inertia', [1.0, -2.0, 2.0], 'positive'),
    ('inertia', [1.0, math.nan, 1.0], 'finite'),
    ('initial_quaternion', [0.0, 0.0, 0.0, 0.0], 'zero quaternion'),
    ('initial_quaternion', [0.0, 0.0, 1.0], '4 values'),
    ('initial_body_rates', 'fast', 'list'),
    ('inertia', [1e-13, 1e-13, 1e-13], 'outside [1e-12, 1e+12]'),
    ('inertia', [2e12, 2e12, 2e12], 'outside'),
    ('integration_step', 0.0, 'outside [1e-06, 1]'),
    ('integration_step', math.inf, 'finite'),
    ('integration_step', math.nan, 'finite'),
    ('publish_rate', 0.0, 'outside [0.001, 10000]'),
    ('publish_rate', 1e-200, 'outside [0.001, 10000]'),
    ('real_time_factor', -1.0, 'outside 0, or [0.001, 10000]'),
    ('real_time_factor', 1e-200, 'outside 0, or [0.001, 10000]'),
    ('max_torque', True, 'number'),
    # What `ros2 param set ... 1e-3` sends: YAML 1.1 reads it as a string; the refusal says so.
    ('max_torque', '1e-3', "got '1e-3' (YAML reads an exponent without a decimal point as text"),
    ('integrator', 'euler_forward', "'euler_forward' is not one of"),
    ('body_frame_id', '', 'empty'),
    ('publish_clock', 'yes', 'true or false'),
])
def test_bad_values_are_refused_with_the_parameter_named(name, value, fragment):
    with pytest.raises(ParameterError) as error:
        validate_value(name, value)
    assert f"parameter '{name}'" in str(error.value)
    assert fragment in str(error.value)
    assert '\n' not in str(error.value)


def test_integers_are_accepted_for_doubles():
    assert validate_value('publish_rate', 100) == 100.0
    assert validate_value('inertia', [4, 7, 9]) == [4.0, 7.0, 9.0]


def test_a_dumped_null_means_not_given_only_where_there_is_no_default():
    # `ros2 param dump` writes unset parameters as null; rcl reads that back as 'null'.
    for value in ('null', '~'):
        assert validate_value('initial_quaternion', value) is None
        assert validate_value('initial_euler_321', value) is None
    assert validate_value('body_frame_id', 'null') == 'null'  # a frame may be called that
    with pytest.raises(ParameterError, match='list'):
        validate_value('initial_body_rates', 'null')
    with pytest.raises(ParameterError, match='list'):
        validate_value('initial_quaternion', 'none of these')


def test_the_described_constraints_are_the_range_the_refusal_states():
    spec = SPECS['publish_rate']
    with pytest.raises(ParameterError) as error:
        spec.validate(0.0)
    assert spec.constraints() == '[0.001, 10000]'
    assert spec.constraints() in str(error.value)
    assert SPECS['real_time_factor'].constraints() == '0, or [0.001, 10000]'
    assert SPECS['initial_quaternion'].constraints() == '4 values; optional'
    assert validate_value('real_time_factor', 0) == 0.0


def test_huge_finite_quaternions_are_a_rotation_not_an_overflow():
    config, warnings = build_config(defaults(initial_quaternion=[1e308, 1e308, 1e308, 1e308]))
    assert config.initial_quaternion == pytest.approx((0.5, 0.5, 0.5, 0.5), abs=1e-15)
    assert 'normalised' in warnings[0] and 'inf' not in warnings[0]
    config, _ = build_config(defaults(initial_quaternion=[1e-300, 0.0, 0.0, 1e-300]))
    assert config.initial_quaternion == pytest.approx((0.5 ** 0.5, 0, 0, 0.5 ** 0.5))


def test_non_unit_quaternion_is_normalised_with_a_warning():
    config, warnings = build_config(defaults(initial_quaternion=[0.0, 0.0, 2.0, 0.0]))
    assert config.initial_quaternion == (0.0, 0.0, 1.0, 0.0)
    assert len(warnings) == 1 and 'normalised' in warnings[0]


def test_euler_initial_attitude_is_used_and_must_agree_with_a_quaternion():
    half = math.sqrt(0.5)
    config, _ = build_config(defaults(initial_euler_321=[0.0, 0.0, math.pi / 2]))
    assert config.initial_quaternion == pytest.approx((0.0, 0.0, half, half), abs=1e-15)
    build_config(defaults(initial_euler_321=[0.0, 0.0, math.pi / 2],
                          initial_quaternion=[0.0, 0.0, half, half]))
    with pytest.raises(ParameterError, match='initial_euler_321.*disagrees'):
        build_config(defaults(initial_euler_321=[0.1, 0.0, 0.0],
                              initial_quaternion=[0.0, 0.0, 0.0, 1.0]))


def test_as_fast_as_possible_requires_publish_clock():
    with pytest.raises(ParameterError, match="'real_time_factor'.*publish_clock"):
        defaults(real_time_factor=0.0)
    build_config(defaults(real_time_factor=0.0, publish_clock=True))


def test_frames_must_differ():
    with pytest.raises(ParameterError, match='body_frame_id'):
        defaults(body_frame_id='world')


# -- the spacecraft's parts -----------------------------------------------------------------------

PYRAMID_AXES = [0.8, 0.0, 0.6, 0.0, 0.8, 0.6, -0.8, 0.0, 0.6, 0.0, -0.8, 0.6]
WHEELS = {'wheel_names': ['a', 'b', 'c', 'd'], 'wheel_axes': PYRAMID_AXES,
          'wheel_inertia': [1e-4], 'wheel_max_torque': [0.01], 'wheel_max_speed': [600.0]}
ORBIT = {'orbit_altitude': 500e3, 'orbit_inclination': 1.7}


def test_defaults_configure_the_free_body_of_before():
    config, _ = build_config(defaults())
    assert (config.wheels, config.initial_wheel_speeds, config.orbit, config.gravity_gradient,
            config.magnetic_field, config.max_dipole, config.residual_dipole) == \
        ((), (), None, False, None, None, (0.0, 0.0, 0.0))


def test_per_wheel_arrays_take_one_value_per_wheel_or_one_for_all():
    config, warnings = build_config(defaults(**{
        **WHEELS, 'wheel_max_torque': [0.01, 0.02, 0.03, 0.04], 'wheel_coulomb_friction': [1e-5],
        'initial_wheel_speeds': [10.0, -10.0, 10.0, -10.0]}))
    assert warnings == []
    assert [w.max_torque for w in config.wheels] == [0.01, 0.02, 0.03, 0.04]
    assert [w.spin_inertia for w in config.wheels] == [1e-4] * 4
    assert [w.coulomb_friction for w in config.wheels] == [1e-5] * 4
    assert [w.viscous_friction for w in config.wheels] == [0.0] * 4  # empty: none
    assert config.initial_wheel_speeds == (10.0, -10.0, 10.0, -10.0)
    assert config.wheels[2].axis == (-0.8, 0.0, 0.6)
    config, _ = build_config(defaults(**WHEELS))
    assert config.initial_wheel_speeds == (0.0,) * 4  # empty: at rest


def test_non_unit_wheel_axes_are_normalised_with_a_warning():
    config, warnings = build_config(defaults(**dict(WHEELS, wheel_names=['a'],
                                                    wheel_axes=[0.0, 0.0, 2.0])))
    assert config.wheels[0].axis == (0.0, 0.0, 1.0)
    assert warnings == ["wheel_axes: the axis of wheel 'a' has norm 2; normalised"]


@pytest.mark.parametrize('changes, name, fragment', [
    ({'wheel_inertia': [1e-4, 1e-4]}, 'wheel_inertia',
     '2 values for 4 wheels (wheel_names); give 4 (one per wheel) or 1 (for all)'),
    ({'wheel_max_speed': []}, 'wheel_max_speed', '0 values for 4 wheels'),
    ({'initial_wheel_speeds': [1.0, 2.0]}, 'initial_wheel_speeds', 'or 1 (for all), or none'),
    ({'wheel_axes': PYRAMID_AXES[:9]}, 'wheel_axes', '9 values for 4 wheels'),
    ({'wheel_names': []}, 'wheel_axes', '12 values for 0 wheels'),
    ({'wheel_names': [], 'wheel_axes': []}, 'wheel_inertia', 'but no wheels'),
    ({'gravity_gradient': True}, 'gravity_gradient', 'needs an orbit'),
    ({'magnetic_field': True}, 'magnetic_field', 'needs an orbit'),
    ({**ORBIT, 'magnetorquer_max_dipole': [0.2, 0.2, 0.2]}, 'magnetorquer_max_dipole',
     'needs magnetic_field'),
    ({**ORBIT, 'residual_dipole': [0.0, 0.001, 0.0]}, 'residual_dipole', 'needs magnetic_field'),
    ({'lockstep_inputs': ['magnetorquers/command']}, 'lockstep_inputs',
     'magnetorquers/command not configured (no magnetorquers)'),
    ({'wheel_names': [], 'wheel_axes': [], 'wheel_inertia': [], 'wheel_max_torque': [],
      'wheel_max_speed': [], 'lockstep_inputs': ['torque', 'wheels/command']},
     'lockstep_inputs', 'wheels/command not configured (no wheels)'),
    ({'lvlh_frame_id': 'body'}, 'lvlh_frame_id', 'must differ from body_frame_id'),
])
def test_combinations_that_cannot_work_are_refused_naming_the_parameter(changes, name,
                                                                        fragment):
    with pytest.raises(ParameterError) as error:
        defaults(**{**WHEELS, **changes})
    assert error.value.name == name and fragment in str(error.value), str(error.value)


@pytest.mark.parametrize('name, value, fragment', [
    ('wheel_names', ['a', 'b', 'a'], "names must be unique: 'a' repeated"),
    ('wheel_names', ['a', ''], 'must not be empty'),
    ('wheel_axes', [1.0, 0.0], '3 values per wheel'),
    ('wheel_axes', [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 'axis 1 is zero'),
    ('wheel_inertia', [1e-4, 0.0], 'value 1 (0) is outside (0, 1000]'),
    ('wheel_max_speed', [-1.0], 'outside (0, 100000]'),
    ('wheel_viscous_friction', [-1e-9], 'outside [0, 1000]'),
    ('magnetorquer_max_dipole', [0.2, 0.2], 'expected 0 or 3 values'),
    ('orbit_altitude', 1000.0, 'outside 0, or [100000, 1e+09]'),
    ('orbit_inclination', 4.0, 'outside [0, 3.14159]'),
])
def test_bad_spacecraft_values_are_refused(name, value, fragment):
    with pytest.raises(ParameterError) as error:
        validate_value(name, value)
    assert error.value.name == name and fragment in str(error.value), str(error.value)
    assert SPECS['wheel_inertia'].constraints() == 'each in (0, 1000]'


def test_an_empty_array_from_yaml_or_the_command_line_is_the_empty_array():
    # rcl passes `[]` (YAML or -p name:=[]) on as "not set".
    for name in ('wheel_names', 'wheel_axes', 'magnetorquer_max_dipole', 'initial_wheel_speeds'):
        assert validate_value(name, None) == []
        assert SPECS[name].descriptor().dynamic_typing


@pytest.mark.parametrize('changes, name, fragment', [
    ({'initial_wheel_speeds': [700.0]}, 'initial_wheel_speeds',
     'initial speed 700 rad/s of wheel 0 exceeds its max_speed 600 rad/s'),
    ({'wheel_inertia': [0.3], 'inertia': [0.3, 0.3, 0.3]}, 'wheel_inertia',
     'the effectors turn'),
    ({'wheel_viscous_friction': [1.0]}, 'wheel_viscous_friction',
     'viscous friction of wheel 0 decays'),
])
def test_wheels_that_cannot_start_are_refused_naming_the_parameter(changes, name, fragment):
    with pytest.raises(ParameterError) as error:
        build_config(defaults(**{**WHEELS, **changes}))
    assert error.value.name == name and fragment in str(error.value), str(error.value)


def test_orbit_environment_and_magnetorquers_are_configured():
    config, _ = build_config(defaults(
        **ORBIT, orbit_raan=0.3, orbit_argument_of_latitude=-0.2, earth_rotation_angle=1.1,
        gravity_gradient=True, magnetic_field=True, magnetorquer_max_dipole=[0.1, 0.2, 0.3],
        residual_dipole=[0.001, 0.0, -0.002], lockstep_inputs=['magnetorquers/command']))
    orbit = config.orbit
    assert orbit.radius == 6378137.0 + 500e3
    assert (orbit.inclination, orbit.raan, orbit.argument_of_latitude) == (1.7, 0.3, -0.2)
    assert config.gravity_gradient and config.magnetic_field.earth_rotation.angle(0.0) == 1.1
    assert config.max_dipole == (0.1, 0.2, 0.3)
    assert config.residual_dipole == (0.001, 0.0, -0.002)
