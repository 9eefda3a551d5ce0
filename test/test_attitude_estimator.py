# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_estimator: the stamp-order rule without ROS, then the installed node on the graph.

Truth: a constant-rate rotation ``q(t) = q0 (x) exp(w t / 2)``, ``w`` = (0.02, -0.01, 0.03)
rad/s. Sensors: the core models, gyro at 50 Hz (ARW 2e-5 rad/sqrt(s), RRW 1e-6 rad/s^(3/2), bias
(1e-3, -2e-3, 1.5e-3) rad/s), star tracker at 5 Hz (10 and 60 arcsec) with a tilted mounting.
The node's outputs are compared with :class:`OrderedEstimator` run here on the same inputs:
bit for bit, so the ROS shell adds nothing and loses nothing.
"""

import math
import random

from attitude_sim.core.rotations import quaternion_relative, quaternion_to_rotation_vector
from attitude_sim.core.sensors import ARCSEC, AttitudeEstimator, Gyro, StarTracker
from attitude_sim.core.sensors.base import compose, rotation_vector_quaternion
from attitude_sim.nodes.estimator_inputs import (checked_attitude, checked_rate,
                                                 OrderedEstimator)
from attitude_sim.nodes.messages import (nanoseconds_from_stamp, quaternion_values,
                                         set_quaternion, set_vector3, stamp_from_nanoseconds,
                                         vector3_values)
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from ros_harness import (assert_clean_exit, Collector, DEADLINE_S, RELIABLE, ros_context,
                         spin_for, spin_until, start_executable, status_values, statuses, stop)
from sensor_msgs.msg import Imu
from std_srvs.srv import Trigger

RATE = (0.02, -0.01, 0.03)
Q0 = (0.1, -0.2, 0.3, 0.9273618495495703)
BIAS = (1e-3, -2e-3, 1.5e-3)
ARW, RRW = 2e-5, 1e-6
CROSS_ARCSEC, ABOUT_ARCSEC = 10.0, 60.0
MOUNTING = (0.0, 0.3826834323650898, 0.0, 0.9238795325112867)  # 45 deg about body y
INITIAL_BIAS_STD = 5e-3
SEED = 11
#: Wall time given to the node's subscriptions to match ours before the first message, s.
MATCH_MARGIN_S = 1.0


def truth(time_ns):
    """Return the true ``q_IB`` at ``time_ns``."""
    t = time_ns * 1e-9
    return compose(Q0, rotation_vector_quaternion(*(w * t for w in RATE)))


def measurements(seconds, gyro_hz=50.0, tracker_hz=5.0):
    """
    Return the sensors' outputs over ``seconds``, in stamp order (tracker first at a tie).

    Each item is ``('gyro', time_ns, rate)`` or ``('tracker', time_ns, quaternion,
    covariance)`` (the tracker frame's, as published).
    """
    gyro = Gyro(rate_hz=gyro_hz, noise_seed=SEED, angle_random_walk=ARW, rate_random_walk=RRW,
                bias=BIAS)
    tracker = StarTracker(rate_hz=tracker_hz, noise_seed=SEED,
                          cross_boresight_noise_arcsec=CROSS_ARCSEC,
                          about_boresight_noise_arcsec=ABOUT_ARCSEC,
                          mounting_quaternion=MOUNTING)
    end_ns = int(seconds * 1e9)
    items = []
    while min(gyro.next_time_ns, tracker.next_time_ns) <= end_ns:
        if tracker.next_time_ns <= gyro.next_time_ns:
            m = tracker.measure(tracker.next_time_ns, truth(tracker.next_time_ns))
            items.append(('tracker', m.time_ns, m.quaternion, m.covariance))
        else:
            m = gyro.measure(gyro.next_time_ns, RATE)
            items.append(('gyro', m.time_ns, m.angular_velocity))
    return items, gyro


def new_filter():
    return AttitudeEstimator(ARW, RRW, initial_bias_std=INITIAL_BIAS_STD)


def feed(inputs, items):
    """Feed ``items`` in the order given, checked as the node does; return the estimates."""
    estimates = []
    for item in items:
        if item[0] == 'gyro':
            estimate = inputs.gyro(item[1], checked_rate(item[2]))
            if estimate is not None:
                estimates.append(estimate)
        else:
            inputs.tracker(item[1], *checked_attitude(*item[2:]))
    return estimates


def run(items):
    """Return the estimates of a new estimator fed ``items``, and the estimator."""
    inputs = OrderedEstimator(new_filter, MOUNTING)
    return feed(inputs, items), inputs


def gyro_first(items):
    """Reorder so that at a shared stamp the gyro message comes before the tracker's."""
    return sorted(items, key=lambda item: (item[1], item[0] != 'gyro'))


def shuffled(items, seed):
    """
    Interleave the two topics at random, each in its own order.

    Every tracker message arrives anywhere before the gyro message that follows its stamp.
    """
    rng = random.Random(seed)
    gyros = [item for item in items if item[0] == 'gyro']
    trackers = [item for item in items if item[0] == 'tracker']
    order, g, t = [], 0, 0
    while g < len(gyros) or t < len(trackers):
        due = t < len(trackers) and g < len(gyros) and gyros[g][1] > trackers[t][1]
        if t < len(trackers) and (due or g == len(gyros) or rng.random() < 0.3):
            order.append(trackers[t])
            t += 1
        else:
            order.append(gyros[g])
            g += 1
    return order


def error_angle(estimate):
    """Return the angle between the estimate and the truth at its stamp, rad."""
    return float(np.linalg.norm(quaternion_to_rotation_vector(quaternion_relative(
        np.array(estimate.quaternion), np.array(truth(estimate.time_ns))))))


# -- the ordering rule, without ROS -----------------------------------------------------------
@pytest.mark.parametrize('tracker_hz', [5.0, 3.0])  # 3 Hz: stamps between gyro samples
def test_arrival_order_does_not_change_the_estimates(tracker_hz):
    items, _ = measurements(20.0, tracker_hz=tracker_hz)
    reference, inputs = run(items)
    assert inputs.counts['tracker_used'] == sum(item[0] == 'tracker' for item in items)
    assert inputs.counts['tracker_stale'] == 0 and inputs.held == 0
    for order in (gyro_first(items), shuffled(items, 1), shuffled(items, 2)):
        assert order != items
        estimates, inputs = run(order)
        assert estimates == reference  # the same floats, to the last bit
        assert inputs.counts['tracker_stale'] == 0


def test_the_estimate_for_a_stamp_uses_only_earlier_tracker_measurements():
    items, _ = measurements(2.0)
    first_tracker = next(item for item in items if item[0] == 'tracker' and item[1] > 0)
    estimates, _ = run(items)
    # The first tracker measurement (t = 0) initialises the filter after the gyro at 0.
    assert estimates[0].time_ns == 20_000_000
    # Without the measurement at 200 ms the estimates up to 200 ms stay the same.
    without, _ = run([item for item in items if item is not first_tracker])
    by_stamp = {e.time_ns: e for e in without}
    for estimate in estimates:
        same = estimate == by_stamp[estimate.time_ns]
        assert same == (estimate.time_ns <= first_tracker[1]), estimate.time_ns


def test_a_tracker_measurement_after_the_filter_moved_past_it_is_stale():
    items, _ = measurements(4.0)
    late = next(item for item in items if item[0] == 'tracker' and item[1] == 1_000_000_000)
    index = items.index(late)
    order = items[:index] + items[index + 1:index + 3] + [late] + items[index + 3:]
    assert [item[0] for item in items[index:index + 3]] == ['tracker', 'gyro', 'gyro']
    estimates, inputs = run(order)
    assert inputs.counts['tracker_stale'] == 1
    assert inputs.counts['tracker_used'] == sum(item[0] == 'tracker' for item in items) - 1
    assert estimates == run([item for item in items if item is not late])[0]


def test_stamps_going_back_restart_the_filter_as_new():
    items, _ = measurements(2.0)
    fresh, _ = run(items)
    events = []
    inputs = OrderedEstimator(new_filter, MOUNTING, lambda kind, text: events.append(kind))
    for replay in (items, gyro_first(items)):  # the second run's first message: a gyro one
        assert feed(inputs, replay) == fresh
    # Once more with the tracker first (t = 0 < the last tracker stamp): one restart each.
    feed(inputs, items[:1])
    assert inputs.estimator.time_ns is None and inputs.held == 1
    assert inputs.counts['resets'] == 2 and events == ['reset', 'reset']


def test_repeated_stamps_are_stale_and_reset_restarts_uninitialised():
    items, _ = measurements(1.0)
    _, inputs = run(items)
    gyro = next(item for item in reversed(items) if item[0] == 'gyro')
    assert inputs.gyro(gyro[1], gyro[2]) is None
    assert inputs.counts['gyro_stale'] == 1
    inputs.reset('a test')
    assert not inputs.estimator.initialized and inputs.counts['resets'] == 1
    assert inputs.gyro(gyro[1] + 20_000_000, gyro[2]) is None  # uninitialised: no estimate


def test_bad_values_are_refused_with_the_reason():
    good = (0.0, 0.0, 0.0, 2.0), (1e-8, 0, 0, 0, 1e-8, 0, 0, 0, 1e-8)
    assert checked_attitude(*good)[0] == (0.0, 0.0, 0.0, 1.0)
    for quaternion, covariance, reason in (
            ((0.0, 0.0, 0.0, 0.0), good[1], 'zero quaternion'),
            ((math.nan, 0.0, 0.0, 1.0), good[1], 'finite'),
            (good[0], (0.0,) * 9, 'positive definite'),
            (good[0], (1e-8, 0, 0, 0, -1e-8, 0, 0, 0, 1e-8), 'positive definite'),
            (good[0], (1e-8, 1e-9, 0, 0, 1e-8, 0, 0, 0, 1e-8), 'symmetric'),
            (good[0], (1e-8, 0, 0, 0, math.inf, 0, 0, 0, 1e-8), 'finite')):
        with pytest.raises(ValueError, match=reason):
            checked_attitude(quaternion, covariance)
    with pytest.raises(ValueError, match='finite'):
        checked_rate((0.0, math.nan, 0.0))


# -- the installed node -----------------------------------------------------------------------
def _imu(sensor, item, frame_id=None):
    message = Imu()
    stamp_from_nanoseconds(item[1], message.header.stamp)
    message.header.frame_id = frame_id or sensor
    message.linear_acceleration_covariance[0] = -1.0
    if sensor == 'gyro':
        set_vector3(message.angular_velocity, item[2])
        message.orientation_covariance[0] = -1.0
    else:
        set_quaternion(message.orientation, item[2])
        message.orientation_covariance = [float(v) for v in item[3]]
        message.angular_velocity_covariance[0] = -1.0
    return message


def _bad_messages(time_ns):
    """Return (topic, message) pairs the node must drop: 2 gyro, 3 star tracker."""
    rate = ('gyro', time_ns, (math.nan, 0.0, 0.0))
    good = ('tracker', time_ns, (0.0, 0.0, 0.0, 1.0), (1e-8, 0, 0, 0, 1e-8, 0, 0, 0, 1e-8))
    return [('gyro', _imu('gyro', rate)),
            ('gyro', _imu('gyro', ('gyro', time_ns, RATE), frame_id='body')),
            ('star_tracker', _imu('star_tracker', good[:2] + ((0.0,) * 4,) + good[3:])),
            ('star_tracker', _imu('star_tracker', good[:3] + ((1e-8, 0, 0, 0, -1, 0, 0, 0, 1),))),
            ('star_tracker', _imu('star_tracker', good, frame_id='star_tracker_2'))]


def test_the_node_converges_recovers_the_bias_and_survives_bad_messages():
    seconds = 60.0
    items, gyro_model = measurements(seconds)
    bad_at = 30 * 10**9 + 10_000_000  # between two gyro samples, after the t = 30 s ones
    reference, reference_inputs = run(items)
    process = start_executable(
        'attitude_estimator', '-p', f'gyro.angle_random_walk:={ARW}',
        '-p', f'gyro.rate_random_walk:={RRW}', '-p', f'initial_bias_std:={INITIAL_BIAS_STD}',
        '-p', f'star_tracker.mounting_quaternion:={list(MOUNTING)}')
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, {'estimate/quaternion': QuaternionStamped,
                                    'estimate/body_rates': Vector3Stamped,
                                    '/diagnostics': DiagnosticArray})
            publishers = {name: probe.create_publisher(Imu, f'sensors/{name}', RELIABLE)
                          for name in ('gyro', 'star_tracker')}
            reset = probe.create_client(Trigger, 'attitude_estimator/reset')
            spin_until(executor, lambda: reset.service_is_ready() and
                       all(p.get_subscription_count() > 0 for p in publishers.values()) and
                       all(s.get_publisher_count() > 0 for s in probe.subscriptions),
                       DEADLINE_S, 'attitude_estimator')
            # Our publishers' matches are ours; the node's side can lag behind them.
            spin_for(executor, MATCH_MARGIN_S)
            published = 0
            for index, item in enumerate(items):
                if item[1] >= bad_at and bad_at > 0:
                    for topic, message in _bad_messages(bad_at):
                        publishers[topic].publish(message)
                    bad_at = 0
                sensor = 'gyro' if item[0] == 'gyro' else 'star_tracker'
                publishers[sensor].publish(_imu(sensor, item))
                published += item[0] == 'gyro'
                if item[0] == 'gyro' and published % 50 == 0 or index == len(items) - 1:
                    # Stay within the queues: wait for the answers so far.
                    expected = sum(e.time_ns <= item[1] for e in reference)
                    spin_until(executor, lambda: got.count('estimate/body_rates') >= expected,
                               DEADLINE_S, f'{expected} estimates')

            def counted():
                found = statuses(got.messages['/diagnostics'], 'attitude estimator')
                values = status_values(found[-1]) if found else {}
                return values if values.get('estimates') == str(len(reference)) else None
            spin_until(executor, counted, DEADLINE_S, 'the final diagnostics')
            values = counted()
            future = reset.call_async(Trigger.Request())
            spin_until(executor, future.done, DEADLINE_S, 'the reset')
            assert future.result().success
            # ~/reset, then a gyro sample stamped back at t = 0 (a plant reset): two restarts,
            # and no estimate until a tracker measurement comes again.
            last = items[-1][1] + 20_000_000
            publishers['gyro'].publish(_imu('gyro', ('gyro', last, RATE)))
            publishers['gyro'].publish(_imu('gyro', ('gyro', 0, RATE)))
            spin_until(executor, lambda: any(
                status_values(s).get('resets') == '2' and status_values(s).get(
                    'gyro_used') == str(reference_inputs.counts['gyro_used'] + 2) for s in
                statuses(got.messages['/diagnostics'], 'attitude estimator')),
                DEADLINE_S, 'the restarts in the diagnostics')
    finally:
        returncode, _, err = stop(process)
    assert_clean_exit(returncode, err)
    assert 'dropped' in err  # the throttled warnings
    assert err.count('filter restarted') == 2 and 'gyro stamps went back' in err

    # Exactly the rule's estimates, stamps and frames: nothing lost, nothing added.
    quaternions = got.messages['estimate/quaternion']
    rates = got.messages['estimate/body_rates']
    assert [nanoseconds_from_stamp(m.header.stamp) for m in quaternions] == \
        [e.time_ns for e in reference] == [nanoseconds_from_stamp(m.header.stamp) for m in rates]
    assert [quaternion_values(m.quaternion) for m in quaternions] == \
        [e.quaternion for e in reference]
    assert [vector3_values(m.vector) for m in rates] == [e.body_rates for e in reference]
    assert {m.header.frame_id for m in quaternions} == {'world'}
    assert {m.header.frame_id for m in rates} == {'body'}
    assert (values['gyro_dropped'], values['tracker_dropped'], values['tracker_stale']) == \
        ('2', '3', '0')
    assert values['gyro_used'] == str(len([i for i in items if i[0] == 'gyro']))
    assert values['tracker_used'] == str(len([i for i in items if i[0] == 'tracker']))

    # Converged from 20 s on: inside the tracker's 1-sigma about its boresight at every gyro
    # stamp, twice its cross-boresight one on average; the bias (2.8e-3 rad/s) to 1 %.
    settled = [e for e in reference if e.time_ns >= 20 * 10**9]
    errors = np.array([error_angle(e) for e in settled]) / ARCSEC
    assert errors.max() < ABOUT_ARCSEC and np.sqrt(np.mean(errors ** 2)) < 2 * CROSS_ARCSEC, \
        (errors.max(), np.sqrt(np.mean(errors ** 2)))
    bias_errors = np.array([e.bias for e in settled]) - gyro_model.true_bias
    assert np.abs(bias_errors).max() < 2.8e-5, np.abs(bias_errors).max(axis=0)
    # The published rates: the gyro's minus the bias, within the gyro's white noise.
    rate_errors = np.array([e.body_rates for e in settled]) - RATE
    assert np.abs(rate_errors).max() < 5 * math.sqrt(ARW ** 2 / 0.02), np.abs(rate_errors).max()
