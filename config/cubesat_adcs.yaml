# attitude_sim example: a 12U CubeSat (0.226 x 0.226 x 0.366 m, 20 kg) with a full ADCS: four
# reaction wheels on a pyramid, three magnetorquers, on a 500 km sun-synchronous orbit with
# gravity gradient and the geomagnetic field. Next to attitude_sim.yaml, the free body.
# Load with: ros2 run attitude_sim attitude_node --ros-args --params-file config/cubesat_adcs.yaml
# The same file serves slew_controller (wheel mode, its own section below) and bdot_controller.
#
# Inertia (whole spacecraft, wheels locked): a uniform box of that size and mass gives
# Ixx = Iyy = m (b^2 + c^2) / 12 = 0.309 and Izz = m (a^2 + b^2) / 12 = 0.171 kg m^2; a real stack
# is denser in the middle and not quite symmetric (battery and payload off-centre): 0.30, 0.28,
# 0.16 kg m^2 with products of inertia of a few g m^2, in the structure's axes.
#
# Reaction wheels: four CubeSat-class wheels (30 mN m s at 6000 rpm: J = 5e-5 kg m^2,
# max speed 628 rad/s; 3 mN m motor torque), spin axes on a pyramid 54.74 deg from +z
# (cos = 1/sqrt(3)) at azimuths 0, 90, 180, 270 deg: every axis sees at least two wheels and any
# one may fail. Friction: bearing and windage drag of 2e-8 N m s/rad (13 uN m at full speed)
# plus 5 uN m Coulomb. The wheels start biased at +-100 rad/s (about 950 rpm) in the pyramid's
# null space (+, -, +, -: no net momentum), so they do not idle at zero speed, where Coulomb
# friction switches sign (a large slew may still take one through zero). Friction spins the
# bias down over minutes (a wheel's speed loop would hold it; the plant has none).
#
# Orbit: 500 km circular, sun-synchronous: inclination 97.40 deg = 1.7000 rad, where the J2
# precession of the node keeps pace with the Sun, cos i = -2 dOmega/dt / (3 n J2 (R_E / r)^2)
# with dOmega/dt = 2 pi per 365.2422 days, n = 1.107e-3 rad/s, J2 = 1.0826e-3, R_E = 6378 km.
# (The plant's orbit is Keplerian: the node itself does not move.) Ascending node on the ECI x
# axis, starting over it; the Earth rotation angle at t = 0 is 0 (ECEF = ECI then).
# Environment: gravity gradient (~1e-7 N m at these inertias) and the IGRF-14 dipole field
# (about 20-50 uT at 500 km).
#
# Magnetorquers: three torque rods/air coils of 0.2 A m^2 each (a typical 12U set); the
# spacecraft's residual dipole of a few mA m^2 (harness loops, battery), which acts whether or
# not the torquers are on.
#
# Sensors (attitude_node publishes them on sensors/*; the estimator reads the same numbers):
# - gyro: a tactical-grade MEMS unit at the control rate (50 Hz): angle random walk
#   0.15 deg/sqrt(h) = 0.15 * pi/180 / 60 = 4.4e-5 rad/sqrt(s); rate random walk 3e-8 rad/s^1.5
#   (the bias wanders ~0.4 deg/h per sqrt(h)); turn-on bias of ~20 deg/h (1e-4 rad/s) per axis,
#   500 ppm scale factor, 1e-6 rad/s LSB, 400 deg/s range.
# - star tracker: a CubeSat tracker, 5 Hz, 6 arcsec across and 40 arcsec about the boresight,
#   30 deg Sun exclusion; boresight (its z) along body -z, away from the wheels' pyramid:
#   mounted turned 180 deg about body x, q_BS = (1, 0, 0, 0).
# - magnetometer: 10 Hz, 50 nT 1-sigma per axis, a residual bias of 100-200 nT after
#   calibration; aligned with the body.
# - sun sensor: a fine sun sensor on +x, 10 Hz, 0.5 deg = 0.0087 rad 1-sigma, 60 deg half-angle
#   field of view: its z turned onto body +x, 90 deg about body y, q_BS = (0, 0.7071, 0, 0.7071).
# The Sun moves with the date: simulation time 0 is 2026-01-01 0h UT (Julian date 2461041.5);
# eclipse from the orbit. noise_seed fixes the noise: the same seed, the same measurements.
#
# Rates: a deployer tip-off tumble of about 1-2 deg/s.
/**:
  ros__parameters:
    inertia: [0.30, -0.002, 0.001,
              -0.002, 0.28, 0.0015,
              0.001, 0.0015, 0.16]
    initial_euler_321: [0.0, 0.0, 0.0]          # roll, pitch, yaw (rad), relative to ECI
    initial_body_rates: [0.02, -0.015, 0.03]    # rad/s, body axes
    integration_step: 0.001                     # s (1 kHz)
    integrator: rk4
    publish_rate: 50.0                          # Hz of simulation time (the control rate)
    real_time_factor: 1.0                       # 1 = wall-clock pace, 0 = as fast as possible
    publish_clock: false
    start_paused: false
    torque_timeout: 0.5                         # s, for the torque input (not used here)
    max_torque: 0.002                           # N m per axis: torque input clip, and the
                                                # controller's body-torque limit
    inertial_frame_id: world                    # ECI (an orbit is configured)
    body_frame_id: body
    lvlh_frame_id: lvlh
    wheel_names: [rw1, rw2, rw3, rw4]
    wheel_axes: [0.816496580927726, 0.0, 0.577350269189626,     # rw1: azimuth 0 deg
                 0.0, 0.816496580927726, 0.577350269189626,     # rw2: 90 deg
                 -0.816496580927726, 0.0, 0.577350269189626,    # rw3: 180 deg
                 0.0, -0.816496580927726, 0.577350269189626]    # rw4: 270 deg
    wheel_inertia: [5.0e-5]                     # kg m^2 about the spin axis, all four
    wheel_max_torque: [0.003]                   # N m
    wheel_max_speed: [628.0]                    # rad/s (6000 rpm)
    wheel_viscous_friction: [2.0e-8]            # N m s/rad
    wheel_coulomb_friction: [5.0e-6]            # N m
    initial_wheel_speeds: [100.0, -100.0, 100.0, -100.0]   # rad/s, null-space bias
    orbit_altitude: 500000.0                    # m
    orbit_inclination: 1.7                      # rad (97.40 deg, sun-synchronous)
    orbit_raan: 0.0                             # rad
    orbit_argument_of_latitude: 0.0             # rad at t = 0
    earth_rotation_angle: 0.0                   # rad at t = 0
    gravity_gradient: true
    magnetic_field: true
    magnetorquer_max_dipole: [0.2, 0.2, 0.2]    # A m^2 per body axis
    residual_dipole: [0.002, -0.001, 0.0015]    # A m^2, body axes
    bdot_gain: 2.0e5                            # bdot_controller: A m^2 s/T
    sensors: [gyro, star_tracker, magnetometer, sun]
    noise_seed: 1
    sun_julian_date: 2461041.5                  # 2026-01-01 0h UT at t = 0
    gyro.rate: 50.0                             # Hz
    gyro.angle_random_walk: 4.4e-5              # rad/sqrt(s)
    gyro.rate_random_walk: 3.0e-8               # rad/s^1.5
    gyro.bias: [1.0e-4, -6.0e-5, 8.0e-5]        # rad/s, gyro axes
    gyro.scale_factor_error: [5.0e-4, -3.0e-4, 4.0e-4]
    gyro.quantization: 1.0e-6                   # rad/s
    gyro.saturation: 6.98                       # rad/s (400 deg/s)
    star_tracker.rate: 5.0                      # Hz
    star_tracker.cross_boresight_noise_arcsec: 6.0
    star_tracker.about_boresight_noise_arcsec: 40.0
    star_tracker.sun_exclusion_half_angle_deg: 30.0
    star_tracker.mounting_quaternion: [1.0, 0.0, 0.0, 0.0]
    magnetometer.rate: 10.0                     # Hz
    magnetometer.noise: [5.0e-8]                # T, each axis
    magnetometer.bias: [1.5e-7, -1.0e-7, 2.0e-7]   # T, sensor axes
    sun.rate: 10.0                              # Hz
    sun.angular_noise: 0.0087                   # rad
    sun.fov_half_angle_deg: 60.0
    sun.mounting_quaternion: [0.0, 0.7071067811865476, 0.0, 0.7071067811865476]
/**/slew_controller:                            # in any namespace
  ros__parameters:
    actuator: wheels                            # command wheels/command from wheels/state
    # rad/s: the wheels' friction (~1e-5 N m on the body once the speeds are no longer
    # symmetric) is a disturbance the PD holds at an error of T / (wn^2 I); at 0.3 rad/s that
    # is ~0.04 deg, at the default 0.2 ~0.08.
    natural_frequency: 0.3
