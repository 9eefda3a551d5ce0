# attitude_sim example: a 6U CubeSat (0.10 x 0.226 x 0.366 m, 12 kg) just after deployment.
# Load with: ros2 run attitude_sim attitude_node --ros-args --params-file config/attitude_sim.yaml
#
# Inertia: a uniform box of that size and mass gives Ixx = m (b^2 + c^2) / 12 = 0.185,
# Iyy = m (a^2 + c^2) / 12 = 0.144, Izz = m (a^2 + b^2) / 12 = 0.061 kg m^2; the small products
# of inertia stand for an off-centre battery pack (body axes are the structure's axes, not the
# principal axes). Torque: a typical 6U reaction-wheel assembly gives about 2 mN m per axis.
# Rates: a deployer tip-off tumble of about 1-2 deg/s.
/**:
  ros__parameters:
    inertia: [0.185, -0.0015, 0.0008,
              -0.0015, 0.144, 0.0011,
              0.0008, 0.0011, 0.061]
    initial_euler_321: [0.0, 0.0, 0.0]    # roll, pitch, yaw (rad)
    initial_body_rates: [0.02, -0.015, 0.03]   # rad/s, body axes
    integration_step: 0.001               # s (1 kHz)
    integrator: rk4
    publish_rate: 50.0                    # Hz of simulation time
    real_time_factor: 1.0                 # 1 = wall-clock pace, 0 = as fast as possible
    publish_clock: false
    start_paused: false
    torque_timeout: 0.5                   # s: a controller that goes quiet stops torquing
    max_torque: 0.002                     # N m per axis (reaction-wheel authority)
    inertial_frame_id: world
    body_frame_id: body
