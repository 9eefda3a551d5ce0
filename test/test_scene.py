# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The plant's visual geometry (attitude_sim.core.scene) against scipy and box formulas."""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.scene import (arrow_points, body_pose, box_orientation, Decimator,
                                     equivalent_box, MIN_SIDE_FRACTION, momentum_arrow)
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

# The shipped 6U CubeSat (config/attitude_sim.yaml): a uniform 0.10 x 0.226 x 0.366 m, 12 kg box.
CUBESAT_SIDES = (0.10, 0.226, 0.366)
CUBESAT_MASS = 12.0
# Made-up reaction-wheel spin axes (a pyramid of four) and one skewed magnetorquer.
WHEEL_AXES = [(1.0, 0.0, 1.0), (0.0, 1.0, 1.0), (-1.0, 0.0, 1.0), (0.0, -1.0, 1.0)]


def a_sample(rates=(0.3, -0.1, 0.2), seconds=1.3):
    """Return a tumbling state's sample (not the identity), from the simulator itself."""
    simulator = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values([4.0, 7.0, 9.0]), initial_quaternion=(0.1, -0.2, 0.3, 0.9),
        initial_body_rates=rates, integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=10.0))
    return simulator.advance(int(seconds * 1e9))[-1]


def box_moments(sides, mass):
    """Principal moments of a uniform box, kg m^2, the textbook formula m (b^2 + c^2) / 12."""
    a, b, c = sides
    return np.array([b * b + c * c, a * a + c * c, a * a + b * b]) * mass / 12.0


def test_without_an_orbit_the_body_sits_at_rest_at_the_origin_with_the_sample_attitude():
    sample = a_sample()
    pose = body_pose(sample)
    assert pose.position == (0.0, 0.0, 0.0) and pose.linear_velocity == (0.0, 0.0, 0.0)
    assert pose.orientation == sample.quaternion
    assert pose.angular_velocity == sample.body_rates


def test_an_orbit_gives_the_position_and_the_velocity_in_body_axes():
    sample = a_sample()
    position, velocity = (6.9e6, -1.2e5, 3.0e4), (10.0, 7500.0, -40.0)
    pose = body_pose(sample, position, velocity)
    assert pose.position == position
    attitude = Rotation.from_quat(sample.quaternion)  # v_I = R v_B
    assert np.allclose(pose.linear_velocity, attitude.inv().apply(velocity), rtol=0, atol=1e-9)
    assert np.allclose(attitude.apply(pose.linear_velocity), velocity, rtol=0, atol=1e-9)


def test_the_cubesat_box_has_its_true_sides_along_its_principal_axes():
    # Sides a, b, c along body x, y, z give moments (0.185, 0.144, 0.061), ascending z, y, x.
    inertia = Inertia.from_values(box_moments(CUBESAT_SIDES, CUBESAT_MASS))
    box = equivalent_box(inertia, CUBESAT_MASS)
    assert np.allclose(box.sides, sorted(CUBESAT_SIDES, reverse=True), rtol=1e-12)
    # The box frame's x (longest side) is body z, and so on.
    in_body = Rotation.from_quat(box.orientation).as_matrix()
    assert np.allclose(np.abs(in_body), [[0, 0, 1], [0, 1, 0], [1, 0, 0]], atol=1e-12)


def test_a_full_tensor_box_has_the_same_inertia_tensor_in_body_axes():
    tensor = np.array([[0.185, -0.0015, 0.0008], [-0.0015, 0.144, 0.0011],
                       [0.0008, 0.0011, 0.061]])
    box = equivalent_box(Inertia.from_values(tensor.ravel()), CUBESAT_MASS)
    rotation = Rotation.from_quat(box.orientation).as_matrix()
    rebuilt = rotation @ np.diag(box_moments(box.sides, CUBESAT_MASS)) @ rotation.T
    assert np.allclose(rebuilt, tensor, rtol=0, atol=1e-12)
    # A lighter body of the same inertia is a bigger box: sides go as 1/sqrt(m).
    light = equivalent_box(Inertia.from_values(tensor.ravel()), CUBESAT_MASS / 4.0)
    assert np.allclose(light.sides, 2.0 * np.array(box.sides), rtol=1e-12)


def test_a_flat_plate_still_has_a_thickness():
    plate = equivalent_box(Inertia.from_values([1.0, 2.0, 3.0]), 10.0)  # I3 = I1 + I2
    assert min(plate.sides) == pytest.approx(MIN_SIDE_FRACTION * max(plate.sides))
    with pytest.raises(ValueError):
        equivalent_box(Inertia.from_values([1.0, 2.0, 3.0]), 0.0)


def test_box_orientation_is_the_body_attitude_composed_with_the_principal_frame():
    sample = a_sample()
    box = equivalent_box(Inertia.from_values([0.2, 0.1, 0.25]), 5.0)
    expected = Rotation.from_quat(sample.quaternion) * Rotation.from_quat(box.orientation)
    got = Rotation.from_quat(box_orientation(body_pose(sample), box))
    assert (got.inv() * expected).magnitude() < 1e-12


@pytest.mark.parametrize('orbit', [None, (1.0, -2.0, 0.5)])
def test_arrows_point_along_the_body_directions_turned_into_the_inertial_frame(orbit):
    sample = a_sample()
    pose = body_pose(sample, orbit)
    arrows = arrow_points(pose, WHEEL_AXES, 0.4)
    assert len(arrows) == len(WHEEL_AXES)
    attitude = Rotation.from_quat(sample.quaternion)
    for (start, end), axis in zip(arrows, WHEEL_AXES):
        assert start == pose.position
        unit = np.array(axis) / np.linalg.norm(axis)
        assert np.allclose(np.subtract(end, start), 0.4 * attitude.apply(unit), atol=1e-12)
    assert arrow_points(pose, [], 1.0) == []
    with pytest.raises(ValueError):
        arrow_points(pose, [(0.0, 0.0, 0.0)], 1.0)


def test_the_momentum_arrow_is_scaled_or_of_fixed_length_and_absent_at_zero():
    pose = body_pose(a_sample(), (1.0, 2.0, 3.0))
    momentum = (0.3, -0.4, 1.2)  # |H| = 1.3
    start, end = momentum_arrow(pose, momentum, 0.0, 0.65)
    assert start == (1.0, 2.0, 3.0)
    assert np.allclose(np.subtract(end, start), np.multiply(momentum, 0.5), atol=1e-15)
    _, scaled = momentum_arrow(pose, momentum, 2.0, 0.65)
    assert np.allclose(np.subtract(scaled, start), np.multiply(momentum, 2.0), atol=1e-15)
    assert momentum_arrow(pose, (0.0, 0.0, 0.0), 0.0, 1.0) is None


def test_the_decimator_takes_samples_on_its_own_grid_and_starts_again_after_a_reset():
    decimator = Decimator(5.0)
    times = [k * 10_000_000 for k in range(101)]  # 100 Hz for 1 s
    assert [t for t in times if decimator.due(t)] == [k * 200_000_000 for k in range(6)]
    assert not decimator.due(1_000_000_000)  # the same sample again (a lockstep repeat)
    assert decimator.due(0)  # time went back: a reset
    # Samples coarser than the rate: every one.
    coarse = Decimator(50.0)
    assert all(coarse.due(k * 100_000_000) for k in range(10))
    # Off-grid samples: the first at or after each multiple of the period.
    odd = Decimator(3.0)
    picked = [t for t in (0, 200_000_000, 333_333_334, 500_000_000, 700_000_000)
              if odd.due(t)]
    assert picked == [0, 333_333_334, 700_000_000]
    with pytest.raises(ValueError):
        Decimator(0.0)
    assert math.isclose(Decimator(3.0).period_ns, 333_333_333)
