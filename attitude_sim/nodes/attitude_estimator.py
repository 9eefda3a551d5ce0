# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_estimator: attitude and gyro bias from attitude_node's gyro and star tracker (MEKF).

A thin ROS shell around :class:`attitude_sim.core.sensors.AttitudeEstimator` (the filter, its
equations and its tuning are documented there), fed in stamp order by
:class:`attitude_sim.nodes.estimator_inputs.OrderedEstimator`. Start it next to a plant with
``sensors: [gyro, star_tracker]``, with the same parameter file::

    ros2 run attitude_sim attitude_estimator --ros-args --params-file plant.yaml

Inputs (reliable, keep-last 1000: every gyro sample counts, a plant may publish in bursts):

- ``sensors/gyro`` (``sensor_msgs/Imu``, ``angular_velocity`` rad/s, gyro axes = body axes,
  ``header.frame_id`` = ``gyro.frame_id``),
- ``sensors/star_tracker`` (``sensor_msgs/Imu``: ``orientation`` = the tracker frame in the
  inertial frame, ``orientation_covariance`` rad^2, tracker axes; ``header.frame_id`` =
  ``star_tracker.frame_id``), turned into the body attitude with ``star_tracker.mounting_
  quaternion`` (``q_BS``): ``q_IB = q_IS (x) conj(q_BS)``, covariance ``R(q_BS) P R(q_BS)^T``.

Outputs (reliable, volatile, keep-last 10, as the plant's), one pair per gyro message once the
filter is initialised (by the first star tracker measurement, or ``initial_quaternion``), both
stamped with that gyro message's stamp, so a controller remapped onto them answers with the
plant's own stamps (``slew_controller --ros-args -r attitude/quaternion:=estimate/quaternion
-r attitude/body_rates:=estimate/body_rates``, also in the plant's lockstep):

- ``estimate/quaternion`` (``geometry_msgs/QuaternionStamped``, ``q_IB`` (x, y, z, w), body in
  inertial, ``frame_id`` = ``inertial_frame_id``),
- ``estimate/body_rates`` (``geometry_msgs/Vector3Stamped``, rad/s, body axes, ``frame_id`` =
  ``body_frame_id``): the gyro's rate minus the estimated bias,
- ``/diagnostics``, once a second of wall time: the status ``<node>: attitude estimator`` with
  the attitude 1-sigma (deg, per body axis), the bias estimate and its 1-sigma (rad/s), the
  counts of gyro and tracker messages used, stale and dropped, the estimates published, the
  restarts and the tracker mounting (what ``attitude_plot`` reads it from).

Determinism (the ordering rule of :mod:`attitude_sim.nodes.estimator_inputs`): measurements
are processed in stamp order; the estimate published for the gyro stamp ``t_k`` uses tracker
measurements stamped before ``t_k`` only; a tracker measurement stamped ``t_k`` that arrives
before the gyro message of ``t_k`` is held until that gyro message has been processed and
published, then applied; one stamped at or before the filter's time that arrives after the
filter moved past it is dropped and counted (``tracker_stale``). So the published estimates do
not depend on the arrival order of the two topics.

Bad input is dropped with a throttled warning and counted (``gyro_dropped``,
``tracker_dropped``), never a crash: a wrong ``frame_id``, non-finite values, a field marked
"no data" (REP 145: covariance element 0 = -1), a zero quaternion, an orientation covariance
that is not symmetric positive definite (a noise-free tracker publishes zeros: give it noise).

Restarts: ``~/reset`` (``std_srvs/Trigger``) restarts the filter uninitialised (from
``initial_quaternion`` when that is set), forgetting held measurements; the counts are kept.
Stamps going back on either topic (the plant's ``~/reset`` goes back to t = 0) restart it too,
logged once per restart, and the message is taken as the first of the new run.

Parameters: the sensors' own, under their names, so one parameter file configures the plant
and the estimator: ``gyro.angle_random_walk`` and ``gyro.rate_random_walk`` (the filter's
process noise), ``gyro.frame_id``, ``star_tracker.frame_id``, ``star_tracker.mounting_
quaternion``; the plant's ``inertial_frame_id`` and ``body_frame_id``; and the filter's start:
``initial_bias`` (rad/s), ``initial_bias_std`` (rad/s), ``initial_quaternion`` (x, y, z, w) and
``initial_attitude_std`` (rad). The numbers can be changed at run time and take effect at the
next restart (the filter is built with them); frames and mounting cannot.
"""

import dataclasses
import math
import sys

from attitude_sim.core.sensors import AttitudeEstimator, Gyro
from attitude_sim.nodes.estimator_inputs import checked_attitude, checked_rate, OrderedEstimator
from attitude_sim.nodes.log_throttle import Throttle
from attitude_sim.nodes.messages import (nanoseconds_from_stamp, quaternion_values,
                                         set_quaternion, set_vector3, vector3_values)
from attitude_sim.nodes.node_main import events_executor, run_node
from attitude_sim.nodes.parameters import DeclaredParameters, ParameterSpec, Range
from attitude_sim.nodes.plant_parameters import (BODY_FRAME_ID, INERTIAL_FRAME_ID,
                                                 nonzero_quaternion)
from attitude_sim.nodes.sensor_parameters import SENSOR_PARAMETERS
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu
from std_srvs.srv import Trigger

NODE_NAME = 'attitude_estimator'
# Outputs: the plant's QoS (reliable, volatile, keep-last 10).
OUTPUT_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
# Inputs: unlike a controller, a filter must see every gyro sample (a lost one is a lost piece
# of the integrated rotation), and a plant as fast as possible publishes in bursts.
INPUT_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
WARN_THROTTLE_S = 2.0
LOG_PERIOD_S = 5.0
DIAGNOSTICS_PERIOD_S = 1.0
# REP 145: element 0 of a covariance = -1 means "this field holds no data".
NO_DATA = -1.0

_SENSOR_SPECS = {spec.name: spec for spec in SENSOR_PARAMETERS}
#: The sensor parameters the estimator shares with attitude_node (the same specs).
SHARED_SENSOR_PARAMETERS = ('gyro.angle_random_walk', 'gyro.rate_random_walk', 'gyro.frame_id',
                            'star_tracker.frame_id', 'star_tracker.mounting_quaternion')
_GYRO_BIAS = next(parameter for parameter in Gyro.PARAMETERS if parameter.name == 'bias')
#: The parameters that build the filter (read at each restart).
FILTER_PARAMETERS = ('gyro.angle_random_walk', 'gyro.rate_random_walk', 'initial_bias',
                     'initial_bias_std', 'initial_quaternion', 'initial_attitude_std')

ESTIMATOR_PARAMETERS = (
    *(_SENSOR_SPECS[name] for name in SHARED_SENSOR_PARAMETERS),
    dataclasses.replace(INERTIAL_FRAME_ID, description='frame_id of estimate/quaternion: the '
                        "inertial frame (the plant's inertial_frame_id)."),
    dataclasses.replace(BODY_FRAME_ID, description='frame_id of estimate/body_rates: the body '
                        "frame (the plant's body_frame_id)."),
    ParameterSpec('initial_bias', 'doubles', [0.0, 0.0, 0.0],
                  'Gyro bias the filter starts from, rad/s, gyro axes (from the next restart).',
                  lengths=(3,), bounds=Range(*_GYRO_BIAS.bounds), read_only=False),
    ParameterSpec('initial_bias_std', 'double', 1e-3,
                  '1-sigma of the initial bias error per axis, rad/s: make it cover the '
                  "gyro's bias (from the next restart).",
                  bounds=Range(0.0, 10.0, low_open=True), read_only=False),
    ParameterSpec('initial_quaternion', 'doubles', None,
                  'Attitude (x, y, z, w) the filter starts from, body in inertial, normalised. '
                  'Not set: the first star tracker measurement (from the next restart).',
                  lengths=(4,), check=nonzero_quaternion, read_only=False),
    ParameterSpec('initial_attitude_std', 'double', 0.1,
                  "1-sigma of initial_quaternion's error per axis, rad (only with it; from the "
                  'next restart).', bounds=Range(0.0, math.pi), read_only=False),
)


def make_filter(values):
    """Return a new core filter built from the parameter values (see the module)."""
    return AttitudeEstimator(
        values['gyro.angle_random_walk'], values['gyro.rate_random_walk'],
        initial_bias=values['initial_bias'], initial_bias_std=values['initial_bias_std'],
        initial_quaternion=values['initial_quaternion'],
        initial_attitude_std=values['initial_attitude_std'])


def _triple(values, scale=1.0, digits=6):
    return ', '.join(f'{v * scale:.{digits}g}' for v in values)


class AttitudeEstimatorNode(Node):
    """Publishes ``estimate/*`` from ``sensors/gyro`` and ``sensors/star_tracker``."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._values = DeclaredParameters(self, ESTIMATOR_PARAMETERS,
                                          on_change=self._apply_parameters).values
        values = self._values
        self._logger = self.get_logger()
        self._warning = Throttle(WARN_THROTTLE_S)
        self._state_log = Throttle(LOG_PERIOD_S)
        self._frames = {'gyro': values['gyro.frame_id'],
                        'tracker': values['star_tracker.frame_id']}
        self._inputs = OrderedEstimator(lambda: make_filter(self._values),
                                        values['star_tracker.mounting_quaternion'],
                                        self._on_event)
        self._quaternion = QuaternionStamped()
        self._quaternion.header.frame_id = values['inertial_frame_id']
        self._rates = Vector3Stamped()
        self._rates.header.frame_id = values['body_frame_id']
        self._pub_quaternion = self.create_publisher(QuaternionStamped, 'estimate/quaternion',
                                                     OUTPUT_QOS)
        self._pub_rates = self.create_publisher(Vector3Stamped, 'estimate/body_rates',
                                                OUTPUT_QOS)
        self._pub_diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics',
                                                      OUTPUT_QOS)
        self.create_subscription(Imu, 'sensors/gyro', self._on_gyro, INPUT_QOS)
        self.create_subscription(Imu, 'sensors/star_tracker', self._on_tracker, INPUT_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self._dropped_reported = 0
        # Wall time (steady), as the other nodes' request counts: also under use_sim_time,
        # where a ROS-time timer would stop with /clock.
        self.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._logger.info(
            f'estimating from sensors/gyro ({self._frames["gyro"]}) and sensors/star_tracker '
            f'({self._frames["tracker"]}, mounting q_BS '
            f'{values["star_tracker.mounting_quaternion"]}); ARW '
            f'{values["gyro.angle_random_walk"]:g} rad/sqrt(s), RRW '
            f'{values["gyro.rate_random_walk"]:g} rad/s^(3/2), initial bias std '
            f'{values["initial_bias_std"]:g} rad/s')

    # -- parameters and restarts --------------------------------------------------------------
    def _apply_parameters(self, changes):
        self._logger.info(f'{", ".join(sorted(changes))} changed: in effect from the next '
                          'restart (~/reset, or stamps going back)')

    def _on_reset(self, request, response):
        self._inputs.reset('~/reset')
        response.success = True
        response.message = 'filter restarted'
        return response

    def _on_event(self, kind, text):
        if kind == 'reset':
            self._logger.info(text)  # once per restart: never throttled away
        elif self._warning.due():
            self._logger.warning(text)

    # -- measurements in, estimates out -------------------------------------------------------
    def _wrong_frame(self, sensor, message):
        if message.header.frame_id == self._frames[sensor]:
            return False
        self._inputs.drop(sensor, f'frame_id {message.header.frame_id!r}, expected '
                          f'{self._frames[sensor]!r}')
        return True

    def _on_gyro(self, message):
        if self._wrong_frame('gyro', message):
            return
        if message.angular_velocity_covariance[0] == NO_DATA:
            self._inputs.drop('gyro', 'no angular velocity (covariance[0] = -1)')
            return
        try:
            rate = checked_rate(vector3_values(message.angular_velocity))
        except ValueError as error:
            self._inputs.drop('gyro', str(error))
            return
        estimate = self._inputs.gyro(nanoseconds_from_stamp(message.header.stamp), rate)
        if estimate is None:
            return
        self._quaternion.header.stamp = message.header.stamp
        set_quaternion(self._quaternion.quaternion, estimate.quaternion)
        self._rates.header.stamp = message.header.stamp
        set_vector3(self._rates.vector, estimate.body_rates)
        self._pub_quaternion.publish(self._quaternion)
        self._pub_rates.publish(self._rates)
        if not self._state_log.due():
            return
        sigma = self._inputs.estimator.attitude_std
        self._logger.info(
            f'attitude 1-sigma {_triple(sigma, math.degrees(1.0), 3)} deg, bias '
            f'{_triple(estimate.bias, digits=3)} rad/s at t = {estimate.time_ns * 1e-9:.2f} s')

    def _on_tracker(self, message):
        if self._wrong_frame('tracker', message):
            return
        if message.orientation_covariance[0] == NO_DATA:
            self._inputs.drop('tracker', 'no orientation (covariance[0] = -1)')
            return
        try:
            quaternion, covariance = checked_attitude(quaternion_values(message.orientation),
                                                      message.orientation_covariance)
        except ValueError as error:
            self._inputs.drop('tracker', str(error))
            return
        self._inputs.tracker(nanoseconds_from_stamp(message.header.stamp), quaternion,
                             covariance)

    # -- diagnostics --------------------------------------------------------------------------
    def _publish_diagnostics(self):
        counts = self._inputs.counts
        estimator = self._inputs.estimator
        dropped = sum(counts[k] for k in ('gyro_stale', 'gyro_dropped', 'tracker_stale',
                                          'tracker_dropped'))
        name = self.get_fully_qualified_name()
        if dropped > self._dropped_reported:
            level, text = DiagnosticStatus.WARN, \
                f'{dropped - self._dropped_reported} inputs not used since the previous status'
        elif not estimator.initialized:
            level, text = DiagnosticStatus.WARN, 'waiting for a star tracker measurement'
        else:
            level, text = DiagnosticStatus.OK, 'estimating'
        self._dropped_reported = dropped
        initialized = estimator.initialized
        values = [
            ('initialized', str(initialized).lower()),
            ('time_s', 'n/a' if estimator.time_ns is None else f'{estimator.time_ns * 1e-9:.9f}'),
            ('attitude_std_deg', _triple(estimator.attitude_std, math.degrees(1.0))
             if initialized else 'n/a'),
            ('bias_rad_s', _triple(estimator.bias)),
            ('bias_std_rad_s', _triple(estimator.bias_std)),
            *((key, str(value)) for key, value in counts.items()),
            ('tracker_held', str(self._inputs.held)),
            ('star_tracker_mounting_quaternion',
             _triple(self._values['star_tracker.mounting_quaternion'], digits=17)),
        ]
        status = DiagnosticStatus(level=level, name=f'{name}: attitude estimator',
                                  hardware_id=name, message=text,
                                  values=[KeyValue(key=k, value=v) for k, v in values])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._pub_diagnostics.publish(array)


def main(args=None):
    """Run attitude_estimator; exit 2 with one line on a bad start-up parameter."""
    return run_node(NODE_NAME, AttitudeEstimatorNode, events_executor, args=args)


if __name__ == '__main__':
    sys.exit(main())
