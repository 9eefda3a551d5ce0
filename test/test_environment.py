# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Orbit, LVLH, gravity gradient and the geomagnetic dipole against independent truths."""

import math

from attitude_sim.core.control import BDotController
from attitude_sim.core.dynamics import Inertia, Inputs
from attitude_sim.core.geomagnetic import IGRF14_2025_DIPOLE, IGRF_REFERENCE_RADIUS, TiltedDipole
from attitude_sim.core.orbit import CircularOrbit, EARTH_MU, EarthRotation
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.core.torques import GravityGradient, MagneticTorque
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

ORBIT = CircularOrbit.from_altitude(500e3, math.radians(51.6), 0.7, 0.2)
BODY = Inertia.from_values([12.0, 14.0, 9.0])  # I_x > I_z: pitch-stable in LVLH


def config(**overrides):
    settings = {'inertia': BODY, 'initial_quaternion': (0.0, 0.0, 0.0, 1.0),
                'initial_body_rates': (0.0, 0.0, 0.0), 'integration_step_ns': 1_000_000_000,
                'integrator': 'rk4', 'publish_rate': 0.1, 'orbit': ORBIT}
    settings.update(overrides)
    return SimulatorConfig(**settings)


# -- the orbit --------------------------------------------------------------------------------

def test_orbit_follows_kepler_in_closed_form():
    # Truth: scipy's R_z(Omega) R_x(i) R_z(u) applied to (r, 0, 0) and (0, n r, 0).
    n = math.sqrt(EARTH_MU / ORBIT.radius ** 3)
    assert ORBIT.mean_motion == pytest.approx(n, rel=1e-15)
    assert ORBIT.period == pytest.approx(2 * math.pi / n, rel=1e-15)
    for t in (0.0, 123.4, 2000.0, 5e5):
        u = 0.2 + n * t
        turn = Rotation.from_euler('ZXZ', [0.7, math.radians(51.6), u])
        np.testing.assert_allclose(ORBIT.position(t), turn.apply([ORBIT.radius, 0.0, 0.0]),
                                   rtol=0, atol=1e-8 * ORBIT.radius)
        np.testing.assert_allclose(ORBIT.velocity(t), turn.apply([0.0, n * ORBIT.radius, 0.0]),
                                   rtol=0, atol=1e-8 * n * ORBIT.radius)
    np.testing.assert_allclose(np.cross(ORBIT.position(50.0), ORBIT.velocity(50.0)) /
                               (n * ORBIT.radius ** 2), ORBIT.normal, atol=1e-12)
    assert math.degrees(math.acos(ORBIT.normal[2])) == pytest.approx(51.6, abs=1e-12)
    # The velocity is the derivative of the position.
    h = 1e-3
    np.testing.assert_allclose(
        (np.array(ORBIT.position(10.0 + h)) - ORBIT.position(10.0 - h)) / (2 * h),
        ORBIT.velocity(10.0), rtol=1e-9)


def test_lvlh_axes_are_velocity_negative_normal_and_nadir():
    for t in (0.0, 777.0):
        axes = Rotation.from_quat(ORBIT.lvlh_quaternion(t)).as_matrix()
        np.testing.assert_allclose(axes[:, 2], -np.array(ORBIT.position(t)) / ORBIT.radius,
                                   atol=1e-15)
        np.testing.assert_allclose(axes[:, 1], -np.array(ORBIT.normal), atol=1e-15)
        speed = ORBIT.mean_motion * ORBIT.radius
        np.testing.assert_allclose(axes[:, 0], np.array(ORBIT.velocity(t)) / speed, atol=1e-15)


def test_a_body_held_in_lvlh_stays_there_for_an_orbit():
    # LVLH turns at -n about its y axis: a body aligned with it, principal axes along its axes
    # and spinning at (0, -n, 0), is an exact relative equilibrium (no torque needed; gravity
    # gradient zero there).
    q0 = ORBIT.lvlh_quaternion(0.0)
    sim = AttitudeSimulator(config(initial_quaternion=q0, gravity_gradient=True,
                                   initial_body_rates=(0.0, -ORBIT.mean_motion, 0.0),
                                   integration_step_ns=100_000_000))
    samples = sim.advance(int(ORBIT.period * 1e9))
    worst = max(2 * math.asin(min(1.0, math.hypot(*s.attitude_lvlh[:3]))) for s in samples)
    assert worst < 1e-9
    # 3 n^2 (I_x - I_z) = 1.1e-5 N m per rad of offset: 1e-17 N m is 1e-12 rad.
    np.testing.assert_allclose(samples[-1].gravity_gradient_torque, 0.0, atol=1e-17)


def test_earth_rotation_angle():
    earth = EarthRotation(1.5, 7.292115e-5)
    assert earth.angle(86164.0905) == pytest.approx(1.5 + 2 * math.pi, abs=1e-4)


# -- gravity gradient ---------------------------------------------------------------------------

def gravity_gradient_potential(q, t):
    """``V = 3/2 n^2 r_B^T I r_B`` (the attitude part of MacCullagh's formula), scipy rotation."""
    r_body = Rotation.from_quat(q).inv().apply(ORBIT.direction(t))
    return 1.5 * ORBIT.mean_motion ** 2 * r_body @ BODY.tensor @ r_body


def test_gravity_gradient_is_minus_the_gradient_of_its_potential():
    # Truth: a central difference of the potential under small body-axis rotations,
    # tau_k = -dV(q ⊗ exp(e e_k)) / de.
    term = GravityGradient(ORBIT, BODY)
    for seed in range(5):
        q = Rotation.random(random_state=seed)
        torque = term.torque(300.0, tuple(q.as_quat()) + (0.0, 0.0, 0.0), Inputs())
        expected = []
        for axis in np.eye(3):
            plus = (q * Rotation.from_rotvec(1e-5 * axis)).as_quat()
            minus = (q * Rotation.from_rotvec(-1e-5 * axis)).as_quat()
            expected.append(-(gravity_gradient_potential(plus, 300.0) -
                              gravity_gradient_potential(minus, 300.0)) / 2e-5)
        np.testing.assert_allclose(torque, expected, rtol=1e-7, atol=1e-16)
        assert np.linalg.norm(torque) > 1e-7


def test_gravity_gradient_vanishes_with_a_principal_axis_along_nadir():
    inertia = Inertia.from_values([12.0, 0.4, -0.3, 0.4, 14.0, 0.6, -0.3, 0.6, 9.0])
    term = GravityGradient(ORBIT, inertia)
    nadir = -np.array(ORBIT.direction(40.0))
    for k in range(3):
        axis = inertia.principal_axes[:, k]
        # An attitude that puts body axis `axis` along nadir, turned about it arbitrarily.
        align = Rotation.align_vectors([nadir], [axis])[0] * Rotation.from_rotvec(0.7 * axis)
        torque = term.torque(40.0, tuple(align.as_quat()) + (0.0, 0.0, 0.0), Inputs())
        # Rounding of the alignment only: 3 n^2 * 14 kg m^2 * 1e-15 rad is 5e-20 N m.
        assert np.linalg.norm(torque) < 1e-19
        tilted = align * Rotation.from_rotvec([0.01, 0.02, -0.01])
        assert np.linalg.norm(term.torque(40.0, tuple(tilted.as_quat()) + (0.0,) * 3,
                                          Inputs())) > 1e-9


def pitch_angle(sample):
    """Rotation about LVLH y of the body relative to LVLH, rad (small-angle libration)."""
    x, y, z, w = sample.attitude_lvlh
    return 2.0 * math.atan2(y, w)


def test_small_pitch_libration_at_the_linearised_frequency():
    # Principal axes on LVLH, pitched by 1 mrad about y: theta'' = -3 n^2 (I_x - I_z) / I_y
    # theta, so the pitch oscillates at n sqrt(3 (I_x - I_z) / I_y).
    pitch = Rotation.from_rotvec([0.0, 1e-3, 0.0])
    q0 = tuple((Rotation.from_quat(ORBIT.lvlh_quaternion(0.0)) * pitch).as_quat())
    sim = AttitudeSimulator(config(initial_quaternion=q0, gravity_gradient=True,
                                   initial_body_rates=(0.0, -ORBIT.mean_motion, 0.0),
                                   publish_rate=1.0))
    samples = sim.advance(int(4 * ORBIT.period * 1e9))
    angles = np.array([pitch_angle(s) for s in samples])
    times = np.array([s.time_ns * 1e-9 for s in samples])
    assert abs(angles[0] - 1e-3) < 1e-12 and np.max(np.abs(angles)) < 1.01e-3
    crossings = [times[k] - angles[k] * (times[k + 1] - times[k]) / (angles[k + 1] - angles[k])
                 for k in range(len(angles) - 1) if angles[k] * angles[k + 1] < 0.0]
    period = 2.0 * np.mean(np.diff(crossings))
    expected = ORBIT.mean_motion * math.sqrt(3.0 * (12.0 - 9.0) / 14.0)
    assert len(crossings) >= 5
    assert 2 * math.pi / period == pytest.approx(expected, rel=0.01)


def test_jacobi_integral_of_the_circular_orbit_problem_is_conserved():
    # J = 1/2 w_r^T I w_r - 1/2 n^2 h_B^T I h_B + 3/2 n^2 r_B^T I r_B, w_r = w - n h_B: the
    # energy in the orbiting frame. Computed here by scipy from the samples.
    inertia = Inertia.from_values([12.0, 0.4, -0.3, 0.4, 14.0, 0.6, -0.3, 0.6, 9.0])
    sim = AttitudeSimulator(config(inertia=inertia, gravity_gradient=True,
                                   initial_quaternion=tuple(Rotation.random(
                                       random_state=2).as_quat()),
                                   initial_body_rates=(0.004, -0.003, 0.002),
                                   integration_step_ns=200_000_000, publish_rate=0.01))
    values, kinetic = [], []
    n, tensor = ORBIT.mean_motion, inertia.tensor
    for sample in sim.advance(int(3 * ORBIT.period * 1e9)):
        to_body = Rotation.from_quat(sample.quaternion).inv()
        normal = to_body.apply(ORBIT.normal)
        radial = to_body.apply(np.array(sample.position) / ORBIT.radius)
        relative = np.array(sample.body_rates) - n * normal
        kinetic.append(0.5 * relative @ tensor @ relative)
        values.append(kinetic[-1] - 0.5 * n * n * normal @ tensor @ normal +
                      1.5 * n * n * radial @ tensor @ radial)
    values = np.array(values)
    assert np.ptp(values) / np.max(np.abs(values)) < 1e-9
    # Not trivially constant: gravity gradient trades the relative kinetic energy away.
    assert np.ptp(kinetic) > 1e-3 * np.max(np.abs(values))


# -- the geomagnetic dipole ---------------------------------------------------------------------

def igrf_degree_one_potential(x, y, z):
    """``V = a (a/r)^2 (g10 cos theta + (g11 cos phi + h11 sin phi) sin theta)``, nT m."""
    g10, g11, h11 = IGRF14_2025_DIPOLE
    a = IGRF_REFERENCE_RADIUS
    r = math.sqrt(x * x + y * y + z * z)
    theta, phi = math.acos(z / r), math.atan2(y, x)
    return a * (a / r) ** 2 * (g10 * math.cos(theta) +
                               (g11 * math.cos(phi) + h11 * math.sin(phi)) * math.sin(theta))


def test_dipole_field_is_minus_the_gradient_of_the_igrf_potential():
    field = TiltedDipole()
    rng = np.random.default_rng(5)
    for _ in range(5):
        position = rng.normal(size=3) * 7e6
        h = 1.0
        gradient = [(igrf_degree_one_potential(*(position + h * e)) -
                     igrf_degree_one_potential(*(position - h * e))) / (2 * h) for e in np.eye(3)]
        np.testing.assert_allclose(field.field_ecef(*position), -np.array(gradient) * 1e-9,
                                   rtol=1e-6, atol=1e-14)


def test_dipole_magnitude_and_direction_at_the_poles_and_the_equator():
    field = TiltedDipole()
    d = np.array(field.dipole_ecef)
    d_hat = d / np.linalg.norm(d)
    b0 = math.sqrt(29350.0 ** 2 + 1410.3 ** 2 + 4545.5 ** 2) * 1e-9
    assert field.equatorial_field == pytest.approx(b0, rel=1e-15)
    r = IGRF_REFERENCE_RADIUS + 500e3
    scale = (IGRF_REFERENCE_RADIUS / r) ** 3
    for sign in (1.0, -1.0):  # both dipole poles: 2 B0 (a/r)^3 along d
        np.testing.assert_allclose(field.field_ecef(*(sign * r * d_hat)), 2 * scale * d,
                                   rtol=1e-14, atol=0)
    equator = np.cross(d_hat, [1.0, 0.0, 0.0])
    equator /= np.linalg.norm(equator)
    np.testing.assert_allclose(field.field_ecef(*(r * equator)), -scale * d, rtol=1e-13,
                               atol=1e-20)
    # The geographic north pole at r = a: B_z = 2 g10 (down, -58.7 uT).
    assert field.field_ecef(0.0, 0.0, IGRF_REFERENCE_RADIUS)[2] == pytest.approx(
        2 * -29350.0e-9, rel=1e-14)


def test_the_field_turns_with_the_earth():
    earth = EarthRotation(0.4, 7.292115e-5)
    field = TiltedDipole(earth_rotation=earth)
    position = np.array([5e6, -3e6, 4e6])
    for t in (0.0, 3600.0, 40000.0):
        spin = Rotation.from_rotvec([0.0, 0.0, earth.angle(t)])
        expected = spin.apply(field.field_ecef(*spin.inv().apply(position)))
        np.testing.assert_allclose(field.field_inertial(t, *position), expected, rtol=1e-13,
                                   atol=1e-20)


def test_magnetic_torque_is_m_cross_b_with_saturation_and_residual():
    term = MagneticTorque(ORBIT, TiltedDipole(), max_dipole=(0.2, 0.2, 0.1),
                          residual_dipole=(0.01, 0.0, 0.0))
    dipole, saturated = term.applied_dipole((0.5, -0.05, -0.3))
    assert dipole == pytest.approx((0.21, -0.05, -0.1), abs=1e-16)
    assert saturated == (True, False, True)
    q = Rotation.from_euler('ZYX', [0.4, 0.2, -0.3])
    state = tuple(q.as_quat()) + (0.0, 0.0, 0.0)
    field_body = q.inv().apply(term.field_inertial(100.0))
    np.testing.assert_allclose(term.field_body(100.0, state), field_body, rtol=1e-14)
    torque = term.torque(100.0, state, Inputs(dipole=dipole))
    np.testing.assert_allclose(torque, np.cross(dipole, field_body), rtol=1e-13, atol=1e-20)
    # The sign, by hand: m along x in a field along y gives a torque along +z.
    identity = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    bx, by, bz = term.field_body(0.0, identity)
    torque = term.torque(0.0, identity, Inputs(dipole=(1.0, 0.0, 0.0)))
    assert torque == pytest.approx((0.0, -bz, by), abs=1e-22)


def test_b_dot_detumbles_a_cubesat_over_a_few_orbits():
    # A 3U CubeSat tumbling at 6 deg/s with 0.2 A m^2 torquers and the IGRF dipole.
    cubesat = Inertia.from_values([0.033, 0.034, 0.0067])
    sim = AttitudeSimulator(config(
        inertia=cubesat, initial_body_rates=(0.06, -0.05, 0.08), integration_step_ns=100_000_000,
        publish_rate=1.0, magnetic_field=TiltedDipole(earth_rotation=EarthRotation(0.3)),
        max_dipole=(0.2, 0.2, 0.2)))
    controller = BDotController(gain=2e5, max_dipole=0.2)
    sample = sim.advance(0)[0]
    start_rate = np.linalg.norm(sample.body_rates)
    energies = [sample.kinetic_energy]
    end = int(3 * ORBIT.period * 1e9)
    while sim.time_ns < end:
        sim.set_dipole_command(controller.dipole(sample.time_ns * 1e-9, sample.magnetic_field))
        sample = sim.advance_to_next_sample()
        energies.append(sample.kinetic_energy)
    assert not sim.halted
    assert np.linalg.norm(sample.body_rates) < 0.05 * start_rate
    # Without the torquers the same tumble keeps its energy (the field alone exerts nothing).
    free = AttitudeSimulator(config(inertia=cubesat, initial_body_rates=(0.06, -0.05, 0.08),
                                    integration_step_ns=100_000_000, publish_rate=0.001,
                                    magnetic_field=TiltedDipole()))
    assert free.advance(int(ORBIT.period * 1e9))[-1].kinetic_energy == pytest.approx(
        energies[0], rel=1e-9)


def test_environment_parts_need_an_orbit_and_commands_need_actuators():
    with pytest.raises(ValueError, match='orbit'):
        AttitudeSimulator(config(orbit=None, gravity_gradient=True))
    with pytest.raises(ValueError, match='magnetic_field'):
        AttitudeSimulator(config(max_dipole=(0.1, 0.1, 0.1)))
    sim = AttitudeSimulator(config(magnetic_field=TiltedDipole()))
    with pytest.raises(ValueError, match='magnetorquers'):
        sim.set_dipole_command((0.1, 0.0, 0.0))
    sample = sim.advance(0)[0]
    assert sample.magnetic_field is not None and sample.dipole is None
    assert sample.gravity_gradient_torque is None and sample.position == ORBIT.position(0.0)
