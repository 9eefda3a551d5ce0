# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's sensor topics, ``sensors/<name>``, and the sensors' diagnostics.

One message per sensor output, stamped with its sample instant, ``frame_id`` the sensor's
``<name>.frame_id``; the types follow REP 145 where it applies (a field a sensor does not
measure has covariance ``[-1, 0, ...]``):

- ``sensors/gyro``: ``sensor_msgs/Imu``, rates only (rad/s, gyro axes), the model's white-noise
  covariance at the output rate.
- ``sensors/star_tracker``: ``sensor_msgs/Imu``, orientation only: the tracker frame in the
  inertial frame and the covariance of its error (rad^2, tracker axes). ``Imu`` rather than
  ``PoseWithCovarianceStamped``: it carries an orientation with a 3x3 covariance and nothing
  else that would have to be faked (a position and its variance), and estimators
  (robot_localization among them) take orientation from it.
- ``sensors/magnetometer``: ``sensor_msgs/MagneticField``, T, sensor axes, with covariance.
- ``sensors/sun``: ``geometry_msgs/Vector3Stamped``, the unit vector towards the Sun in sensor
  axes; no standard type carries a vector with a covariance, so its 1-sigma is the
  parameter's (``sun.angular_noise``, rad).

A sensor with no output at an instant (an outage, a dropout fault) publishes nothing there; its
status in ``/diagnostics`` says why.
"""

from attitude_sim.nodes.messages import message_class, stamp_values
from attitude_sim.nodes.plant_topics import row_of

#: Diagnostic level names of the sensor model's levels (OK, WARN, ERROR = 0, 1, 2).
LEVEL_NAMES = ('OK', 'WARN', 'ERROR')


def sensor_topic(name):
    """Return the topic of sensor ``name``."""
    return f'sensors/{name}'


def _imu_without(*fields):
    """Return ``fill(message)`` marking the Imu ``fields`` as not measured (REP 145)."""
    def mark(message):
        for field in fields:
            getattr(message, f'{field}_covariance')[0] = -1.0
    return mark


# Per sensor: (the fields that change, their values(stamp, measurement) in field order, what
# the template sets once).
_WRITERS = {
    'gyro': (('angular_velocity', 'angular_velocity_covariance'),
             lambda stamp, m: (*stamp, *m.angular_velocity, *m.covariance),
             _imu_without('orientation', 'linear_acceleration')),
    'star_tracker': (('orientation', 'orientation_covariance'),
                     lambda stamp, m: (*stamp, *m.quaternion, *m.covariance),
                     _imu_without('angular_velocity', 'linear_acceleration')),
    'magnetometer': (('magnetic_field', 'magnetic_field_covariance'),
                     lambda stamp, m: (*stamp, *m.magnetic_field, *m.covariance), None),
    'sun': (('vector',), lambda stamp, m: (*stamp, *m.direction), None),
}


class SensorOutputs:
    """
    The publishers of the sensors on, one template message each (packed per output).

    Parameters
    ----------
    node : rclpy.node.Node
        The plant.
    sensors : sequence of (name, frame_id)
        The sensors on (names of ``sensors``).
    writer : callable
        ``writer(node, row, message, changing)`` returns ``(send(values), listened)`` for a
        topic-table row and its template (the plant's
        :func:`~attitude_sim.nodes.plant_outputs.table_writer` with its outbox): the values
        are computed and sent only while ``listened.heard``.

    """

    def __init__(self, node, sensors, writer):
        self._writers = {}
        for name, frame_id in sensors:
            row = row_of(sensor_topic(name))
            message = message_class(row.type_name)()
            message.header.frame_id = frame_id
            changing, output_values, prepare = _WRITERS[name]
            if prepare is not None:
                prepare(message)
            self._writers[name] = (*writer(node, row, message, changing), output_values)

    def publish(self, measurements):
        """Publish the outputs of one sample heard: ``(sensor, measurement or None)`` pairs."""
        for sensor, measurement in measurements:
            if measurement is None:
                continue
            send, listened, output_values = self._writers[sensor.name]
            if listened.heard:
                send(output_values(stamp_values(measurement.time_ns), measurement))


def sensor_diagnostics(status):
    """
    Return ``(level, message, values)`` of a sensor's status for ``/diagnostics``.

    A function of the simulated run alone (the sample instants and the seed), like the plant's
    own status, so two runs publish the same.
    """
    return LEVEL_NAMES[status.level], status.message, (
        ('condition', status.condition),
        ('model', status.kind),
        ('last_sample_time_s', 'n/a' if status.time_ns < 0 else f'{status.time_ns * 1e-9:.9f}'),
        ('samples', str(status.samples)),
        ('outputs', str(status.outputs)),
        ('active_faults', ', '.join(status.active_faults) or 'none'),
    )
