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
