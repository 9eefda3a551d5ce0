# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_node's sensor topics: types, frames, grids, covariances, seeds, faults, parameters."""

from attitude_sim.core.sensors import StarTracker
from attitude_sim.core.sensors.gyro import farrenkopf_white_variance
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
from rclpy.parameter import Parameter
from ros_harness import (DEADLINE_S, ros_context, spin_for, spin_until, stamp_ns,
                         status_values, statuses)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu, MagneticField
from test_attitude_node import FAST, rig
from test_visual_outputs import by_stamp, published_by, xyz, xyzw

SENSOR_TOPICS = {'sensors/gyro': Imu, 'sensors/star_tracker': Imu,
                 'sensors/magnetometer': MagneticField, 'sensors/sun': Vector3Stamped,
                 'attitude/quaternion': QuaternionStamped, 'attitude/body_rates': Vector3Stamped,
                 '/diagnostics': DiagnosticArray}
ARW, RRW = 2e-4, 1e-6
CROSS, ABOUT = 5.0, 40.0
FIELD_NOISE = [1e-7, 2e-7, 3e-7]
MOUNT = tuple(Rotation.from_euler('y', 90, degrees=True).as_quat())  # boresight z_S -> x_B
# A 500 km orbit with the field (the magnetometer needs it); gyro at twice publish_rate.
ALL_SENSORS = {
    **FAST, 'publish_rate': 50.0, 'orbit_altitude': 500e3, 'orbit_inclination': 1.7,
    'magnetic_field': True, 'sensors': ['gyro', 'star_tracker', 'magnetometer', 'sun'],
    'noise_seed': 7, 'gyro.rate': 100.0, 'gyro.angle_random_walk': ARW,
    'gyro.rate_random_walk': RRW, 'star_tracker.cross_boresight_noise_arcsec': CROSS,
    'star_tracker.about_boresight_noise_arcsec': ABOUT,
    'star_tracker.mounting_quaternion': list(MOUNT), 'magnetometer.noise': FIELD_NOISE,
    'sun.rate': 10.0, 'sun.angular_noise': 0.01, 'sun.fov_half_angle_deg': 180.0,
}


def collect(until, **parameters):
    """Run the plant in-process until ``until(got)``; return the node's topics and messages."""
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, SENSOR_TOPICS, **parameters)
        spin_until(executor, lambda: until(got), DEADLINE_S, 'sensor samples')
        # The node's graph cache learns of its own publishers asynchronously: wait until it
        # lists every topic the probe has received from it (seen missing after slow tests).
        received = {topic if topic.startswith('/') else '/' + topic
                    for topic in list(got.messages) if got.count(topic)}
        spin_until(executor, lambda: received <= set(published_by(node)), DEADLINE_S,
                   'the graph to list the topics received')
        topics = published_by(node)
        executor.remove_node(node)
        node.destroy_node()
    return topics, got


def stamps(got, topic):
    return [stamp_ns(m) for m in got.messages[topic]]


def test_each_sensor_publishes_its_type_frame_grid_and_honest_covariance():
    topics, got = collect(lambda got: got.count('sensors/gyro') >= 120 and
                          got.count('sensors/star_tracker') >= 5, **ALL_SENSORS)
    assert {t: topics[t] for t in topics if t.startswith('/sensors/')} == {
        '/sensors/gyro': 'sensor_msgs/msg/Imu', '/sensors/star_tracker': 'sensor_msgs/msg/Imu',
        '/sensors/magnetometer': 'sensor_msgs/msg/MagneticField',
        '/sensors/sun': 'geometry_msgs/msg/Vector3Stamped'}
    # Each on its own grid; the truth on publish_rate's only (the plant samples at 100 Hz).
    for topic, period_ns in (('sensors/gyro', 10_000_000), ('sensors/star_tracker', 250_000_000),
                             ('sensors/magnetometer', 100_000_000), ('sensors/sun', 100_000_000),
                             ('attitude/quaternion', 20_000_000)):
        n = got.count(topic)
        assert stamps(got, topic) == [k * period_ns for k in range(n)], topic
    gyro, tracker = got.messages['sensors/gyro'][0], got.messages['sensors/star_tracker'][0]
    assert (gyro.header.frame_id, tracker.header.frame_id) == ('gyro', 'star_tracker')
    assert got.messages['sensors/magnetometer'][0].header.frame_id == 'magnetometer'
    assert got.messages['sensors/sun'][0].header.frame_id == 'sun_sensor'
    # REP 145: what a sensor does not measure has covariance[0] = -1.
    assert gyro.orientation_covariance[0] == gyro.linear_acceleration_covariance[0] == -1.0
    assert tracker.angular_velocity_covariance[0] == -1.0
    white = farrenkopf_white_variance(ARW, RRW, 0.01)
    np.testing.assert_array_equal(gyro.angular_velocity_covariance, np.diag([white] * 3).ravel())
    expected = StarTracker(cross_boresight_noise_arcsec=CROSS,
                           about_boresight_noise_arcsec=ABOUT).covariance
    np.testing.assert_array_equal(tracker.orientation_covariance, expected)
    np.testing.assert_array_equal(got.messages['sensors/magnetometer'][0]
                                  .magnetic_field_covariance,
                                  np.diag(np.square(FIELD_NOISE)).ravel())
    # What they measure is the truth within their noise: the tracker's body attitude within
    # 10 sigma of the truth at its stamp, the gyro within 10 sigma of the true rates.
    truth = by_stamp(got.messages['attitude/quaternion'])
    rates = by_stamp(got.messages['attitude/body_rates'])
    mount = Rotation.from_quat(MOUNT)
    compared = [m for m in got.messages['sensors/star_tracker'] if stamp_ns(m) in truth]
    assert len(compared) >= 3  # 4 Hz: every other instant is a truth instant (50 Hz)
    for message in compared:
        body = Rotation.from_quat(xyzw(message.orientation)) * mount.inv()
        error = (Rotation.from_quat(xyzw(truth[stamp_ns(message)].quaternion)).inv() * body)
        assert error.magnitude() < 10 * ABOUT * np.pi / 648000
    for message in got.messages['sensors/gyro']:
        if stamp_ns(message) in rates:
            assert np.abs(xyz(message.angular_velocity) -
                          xyz(rates[stamp_ns(message)].vector)).max() < 10 * white ** 0.5
    # Each sensor's deterministic status, with the plant's.
    for name in ('gyro', 'star_tracker', 'magnetometer', 'sun'):
        status = statuses(got.messages['/diagnostics'], f'sensor {name}')[-1]
        assert status_values(status)['condition'] == 'ok', (name, status)


def gyro_rates(got, count=60):
    return [tuple(xyz(m.angular_velocity)) for m in got.messages['sensors/gyro'][:count]]


def test_the_seed_alone_decides_the_noise_and_other_sensors_do_not_change_it():
    enough = (lambda got: got.count('sensors/gyro') >= 60)
    base = {**FAST, 'sensors': ['gyro'], 'gyro.angle_random_walk': ARW}
    _, first = collect(enough, noise_seed=3, **base)
    _, again = collect(enough, noise_seed=3, **{**base, 'sensors': ['gyro', 'star_tracker'],
                                                'star_tracker.rate': 20.0})
    _, other = collect(enough, noise_seed=4, **base)
    assert gyro_rates(first) == gyro_rates(again)
    assert gyro_rates(first) != gyro_rates(other)


def test_a_fault_starts_and_ends_at_its_times_and_shows_in_diagnostics():
    parameters = {**FAST, 'sensors': ['gyro'], 'gyro.fault': 'dropout', 'gyro.fault_start': 0.3,
                  'gyro.fault_end': 0.5}
    _, got = collect(lambda got: got.count('sensors/gyro') >= 80, **parameters)
    taken = stamps(got, 'sensors/gyro')
    assert taken[:80] == [k * 10_000_000 for k in range(100) if not 30 <= k < 50][:80]
    # Reported at the sample the condition changes (and once a simulated second).
    reports = [(stamp_ns(a), s.level, status_values(s)['condition'])
               for a in got.messages['/diagnostics'] for s in a.status
               if s.name.endswith(': sensor gyro')]
    assert (300_000_000, DiagnosticStatus.ERROR, 'dropout') in reports
    assert (500_000_000, DiagnosticStatus.OK, 'ok') in reports
    assert all(level == DiagnosticStatus.ERROR for _, level, condition in reports
               if condition == 'dropout')


def test_noise_levels_change_at_run_time_validated_and_the_geometry_is_fixed():
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, SENSOR_TOPICS,
                               **{**FAST, 'sensors': ['gyro', 'star_tracker'],
                                  'gyro.angle_random_walk': ARW})
        spin_until(executor, lambda: got.count('sensors/gyro') >= 5, DEADLINE_S, 'gyro')
        refused = node.set_parameters([
            Parameter('gyro.angle_random_walk', value=-1.0),
            Parameter('star_tracker.mounting_quaternion', value=[0.0, 0.0, 1.0, 0.0]),
            Parameter('sensors', value=['gyro'])])
        assert [r.successful for r in refused] == [False, False, False]
        assert 'gyro.angle_random_walk' in refused[0].reason
        assert node.set_parameters([Parameter('gyro.angle_random_walk', value=2 * ARW),
                                    Parameter('gyro.rate', value=20.0)])[0].successful
        new_level = farrenkopf_white_variance(2 * ARW, 0.0, 0.05)
        spin_until(executor, lambda: sum(m.angular_velocity_covariance[0] == new_level
                                         for m in got.messages['sensors/gyro']) >= 4,
                   DEADLINE_S, 'gyro at the new level and rate')
        executor.remove_node(node)
        node.destroy_node()
    messages = got.messages['sensors/gyro']
    variance = [m.angular_velocity_covariance[0] for m in messages]
    assert variance[0] == farrenkopf_white_variance(ARW, 0.0, 0.01)
    assert variance[-1] == new_level
    late = [stamp_ns(m) for m in messages[-4:]]  # on the 20 Hz grid from the change on
    assert all(t % 50_000_000 == 0 for t in late) and set(np.diff(late)) == {50_000_000}


def test_sim_time_limit_pauses_after_the_last_truth_sample_and_no_sensor_sample_after_it():
    # publish_rate 10 Hz, gyro 100 Hz: the plant samples at 100 Hz, but the limit counts the
    # truth samples only, so 0.95 s pauses it after the sample at 0.9 s, before the gyro's 0.91 s.
    parameters = {**FAST, 'publish_rate': 10.0, 'sensors': ['gyro'], 'gyro.rate': 100.0,
                  'sim_time_limit': 0.95}
    with ros_context() as (context, executor):
        node, probe, got = rig(context, executor, SENSOR_TOPICS, **parameters)

        def paused():
            return [status_values(s) for s in statuses(got.messages['/diagnostics'],
                                                       'pace and inputs')
                    if status_values(s)['paused'] == 'true']
        spin_until(executor, lambda: paused() and got.count('sensors/gyro') >= 91 and
                   got.count('attitude/quaternion') >= 10, DEADLINE_S, 'the pause at the limit')
        spin_for(executor, 0.3)  # anything published after the pause would arrive meanwhile
        executor.remove_node(node)
        node.destroy_node()
    assert paused()[0]['simulation_time_s'] == '0.900000000'
    assert stamps(got, 'attitude/quaternion')[-1] == 900_000_000
    assert max(stamps(got, 'sensors/gyro')) == 900_000_000
