# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's sensors as parameters: which are on, their models, rates, frames and faults.

The models are :mod:`attitude_sim.core.sensors`; this module declares what they take as ROS
parameters and builds the :class:`~attitude_sim.core.sensors.suite.SensorSuite` from the values.

- ``sensors`` (which of :data:`SENSOR_NAMES` are on; none by default), ``noise_seed`` (the run's
  seed: each sensor draws from its own stream keyed by its name, see
  :mod:`attitude_sim.core.sensors.noise`), the Sun (``sun_direction`` or ``sun_julian_date``).
- Per sensor, under its name: ``<sensor>.rate`` (Hz), ``<sensor>.frame_id``, every parameter of
  its model (the model's own :class:`~attitude_sim.core.sensors.base.Parameter` descriptions:
  names, defaults, units and ranges are written there once), and one injected fault
  (``<sensor>.fault``, ``.fault_start``, ``.fault_end``, ``.fault_bias``).

Every sensor's parameters are declared whether or not it is on (they do nothing then), so a
parameter file can configure a sensor before it is switched on. Run time: the noise levels and
the other numbers of the models, the rates and the faults can be changed (validated like at
start-up; from the next sample; the random sequence stays the same); the geometry
(``boresight``, ``mounting_quaternion``: also the static TF) and the frame ids cannot.
"""

import inspect

from attitude_sim.core.sensors import (bias_step, dropout, FAULT_KINDS, Gyro, Magnetometer,
                                       StarTracker, stuck, SunSensor)
from attitude_sim.core.sensors.noise import MAX_SEED
from attitude_sim.core.sensors.schedule import RATE_RANGE
from attitude_sim.core.sensors.suite import plant_sample_rate, SampleRateError, SensorSuite
from attitude_sim.core.sun import Sun
from attitude_sim.nodes.parameters import ParameterError, ParameterSpec, Range
from attitude_sim.nodes.plant_parameters import non_empty_frame, seconds_to_nanoseconds

#: The sensors, by their name in ``sensors`` (also their parameters' prefix, their noise stream's
#: key and their status's name): the model and the default frame id (``sun_sensor``: ``sun``
#: would read as the Sun's own frame).
SENSORS = {
    'gyro': (Gyro, 'gyro'),
    'star_tracker': (StarTracker, 'star_tracker'),
    'magnetometer': (Magnetometer, 'magnetometer'),
    'sun': (SunSensor, 'sun_sensor'),
}
SENSOR_NAMES = tuple(SENSORS)
#: Model parameters fixed once the node runs: the sensor's geometry, also in ``/tf_static``.
GEOMETRY = ('boresight', 'mounting_quaternion')
#: The units of ``<sensor>.fault_bias``: the sensor's output frame and units.
FAULT_BIAS_UNITS = {
    'gyro': 'rad/s, gyro axes',
    'star_tracker': 'rad, a rotation vector in the tracker frame (added to its error)',
    'magnetometer': 'T, sensor axes',
    'sun': 'rad, a rotation vector in the sensor frame',
}
#: The Sun's direction when neither sun_direction nor sun_julian_date is given (ECI +x: the
#: March equinox).
DEFAULT_SUN_DIRECTION = (1.0, 0.0, 0.0)
#: The dates the Sun's formulas hold for (1950-01-01 to 2050-01-01, 0h UT), Julian days.
JULIAN_DATE_RANGE = Range(2433282.5, 2469807.5)
#: Fault times, s of simulation time.
FAULT_TIME_RANGE = Range(0.0, 1e9)


def model_spec(sensor, parameter, read_only=False):
    """
    Return the :class:`ParameterSpec` ``<sensor>.<name>`` of a model's ``Parameter``.

    The range and the accepted counts are the model's (``bounds``, ``lengths``); its own check
    runs after them (normalising directions and quaternions, refusing zero ones).
    """
    def check(value):
        try:
            return parameter.check(value)
        except (TypeError, ValueError):
            raise ValueError(f'must be {parameter.accepted}') from None

    default = parameter.default
    return ParameterSpec(
        f'{sensor}.{parameter.name}', 'doubles' if parameter.lengths else 'double',
        list(default) if parameter.lengths else default,
        f'{sensor}: {parameter.meaning} ({parameter.unit}).',
        bounds=Range(*parameter.bounds) if parameter.bounds else None,
        lengths=parameter.lengths, check=check, read_only=read_only)


def default_rate(model):
    """Return a model's default sample rate, Hz (its constructor's)."""
    return inspect.signature(model).parameters['rate_hz'].default


def sensor_specs(sensor):
    """Return the parameter specs of one sensor (see the module)."""
    model, frame = SENSORS[sensor]
    return (
        ParameterSpec(f'{sensor}.rate', 'double', default_rate(model),
                      f'{sensor}: samples per second of simulation time, Hz; its instants '
                      'floor(k 1e9 / rate) ns must be plant samples (see publish_rate).',
                      bounds=Range(*RATE_RANGE), read_only=False),
        ParameterSpec(f'{sensor}.frame_id', 'string', frame,
                      f'{sensor}: frame_id of its messages: the sensor frame, mounted in the body '
                      'frame by mounting_quaternion (identity for the gyro).',
                      check=non_empty_frame),
        *(model_spec(sensor, parameter, read_only=parameter.name in GEOMETRY)
          for parameter in model.PARAMETERS),
        ParameterSpec(f'{sensor}.fault', 'string', 'none',
                      f'{sensor}: injected fault over [fault_start, fault_end): none, dropout (no '
                      'output), stuck (the last output held) or bias_step (fault_bias added).',
                      choices=('none', *FAULT_KINDS), read_only=False),
        ParameterSpec(f'{sensor}.fault_start', 'double', 0.0,
                      f'{sensor}: first instant the fault acts on, s of simulation time.',
                      bounds=FAULT_TIME_RANGE, read_only=False),
        ParameterSpec(f'{sensor}.fault_end', 'double', 0.0,
                      f'{sensor}: first instant free of the fault again, s (after fault_start); '
                      '0 = until the end of the run.', bounds=FAULT_TIME_RANGE, read_only=False),
        ParameterSpec(f'{sensor}.fault_bias', 'doubles', [0.0, 0.0, 0.0],
                      f'{sensor}: the bias_step fault added to the output, '
                      f'{FAULT_BIAS_UNITS[sensor]}.', lengths=(3,), read_only=False),
    )


def _unique(names):
    repeated = sorted({name for name in names if names.count(name) > 1})
    if repeated:
        raise ValueError(f'{", ".join(map(repr, repeated))} named twice')
    return names


def _nonzero(values):
    if not any(values):
        raise ValueError('the zero vector is no direction')
    return values


SUN_PARAMETERS = (
    ParameterSpec('sun_direction', 'doubles', None,
                  "The Sun's fixed direction from the spacecraft, inertial (ECI) axes, "
                  'normalised. Not set: from sun_julian_date, or else +x (the March equinox).',
                  lengths=(3,), check=_nonzero),
    ParameterSpec('sun_julian_date', 'double', None,
                  'Julian date (UT, days) at simulation time 0: the Sun moves with the date '
                  "(the Astronomical Almanac's low-precision formulas, 1950-2050). Not set: a "
                  'fixed sun_direction.', bounds=JULIAN_DATE_RANGE),
)

#: Every sensor parameter of attitude_node (part of its table, next to ``PLANT_PARAMETERS``).
SENSOR_PARAMETERS = (
    ParameterSpec('sensors', 'strings', [],
                  'Sensors on (default none): ' + ', '.join(SENSOR_NAMES) + '; each publishes '
                  'sensors/<name>.', choices=SENSOR_NAMES, check=_unique),
    ParameterSpec('noise_seed', 'integer', 0,
                  'Seed of the sensor noise: the same seed gives the same noise; each sensor has '
                  'its own stream (keyed by its name), untouched by the others and their rates.',
                  bounds=Range(0, MAX_SEED)),
    *SUN_PARAMETERS,
    *(spec for sensor in SENSOR_NAMES for spec in sensor_specs(sensor)),
)


def enabled(values):
    """Return the names of the sensors on, in :data:`SENSOR_NAMES` order."""
    return [name for name in SENSOR_NAMES if name in values['sensors']]


def check_sensors(values):
    """Refuse sensor values that disagree, or disagree with the plant's (start-up, run time)."""
    on = enabled(values)
    if 'magnetometer' in on and not values['magnetic_field']:
        raise ParameterError('sensors', 'magnetometer needs magnetic_field: true (and an orbit)')
    if values['sun_direction'] is not None and values['sun_julian_date'] is not None:
        raise ParameterError('sun_julian_date', 'give sun_direction or sun_julian_date, not '
                             'both')
    for name in SENSOR_NAMES:
        start, end = values[f'{name}.fault_start'], values[f'{name}.fault_end']
        if end and end <= start:
            raise ParameterError(f'{name}.fault_end', f'{end:g} s must be after fault_start '
                                 f'({start:g} s), or 0 (until the end of the run)')
    taken = {values[key]: key for key in ('inertial_frame_id', 'body_frame_id', 'lvlh_frame_id')}
    for name in on:
        key = f'{name}.frame_id'
        if values[key] in taken:
            raise ParameterError(key, f'must differ from {taken[values[key]]}')
        taken[values[key]] = key
    try:
        plant_sample_rate(values['publish_rate'], {name: values[f'{name}.rate'] for name in on})
    except SampleRateError as error:
        raise ParameterError(f'{error.name}.rate', str(error)) from None


def sensor_faults(values, name):
    """Return the faults ``<name>.fault*`` configure: none, or one :class:`Fault`."""
    kind = values[f'{name}.fault']
    if kind == 'none':
        return ()
    start_ns = seconds_to_nanoseconds(values[f'{name}.fault_start'])
    end = values[f'{name}.fault_end']
    end_ns = seconds_to_nanoseconds(end) if end else None
    if kind == 'bias_step':
        return (bias_step(values[f'{name}.fault_bias'], start_ns, end_ns),)
    return ((dropout if kind == 'dropout' else stuck)(start_ns, end_ns),)


def sun_model(values):
    """Return the :class:`~attitude_sim.core.sun.Sun` of the values (see the parameters)."""
    if values['sun_julian_date'] is not None:
        return Sun(julian_date=values['sun_julian_date'])
    return Sun(direction=values['sun_direction'] or DEFAULT_SUN_DIRECTION)


def build_sensor_suite(values):
    """Return the :class:`SensorSuite` of validated, consistent values (no sensors: empty)."""
    sensors = []
    for name in enabled(values):
        model, _ = SENSORS[name]
        sensors.append(model(name=name, rate_hz=values[f'{name}.rate'],
                             noise_seed=values['noise_seed'], faults=sensor_faults(values, name),
                             **{p.name: values[f'{name}.{p.name}'] for p in model.PARAMETERS}))
    return SensorSuite(sensors, values['publish_rate'], sun_model(values))


def apply_sensor_changes(suite, values, changes, after_ns):
    """
    Hand accepted run-time changes to the sensors that are on; return the new sample rate.

    ``values`` are the current values (changes included); ``after_ns`` the instant a new rate
    starts after. ``publish_rate`` and the sensor rates change together (one combination, as
    validated). Returns None when no rate changed.
    """
    rates, refault = {}, set()
    for key, value in changes.items():
        name, _, field = key.partition('.')
        if name not in SENSORS or name not in values['sensors']:
            continue
        if field == 'rate':
            rates[name] = value
        elif field.startswith('fault'):
            refault.add(name)
        else:
            suite[name].set_parameters(**{field: value})
    for name in refault:
        sensor = suite[name]
        sensor.clear_faults()
        for fault in sensor_faults(values, name):
            sensor.inject_fault(fault)
    if rates or 'publish_rate' in changes:
        return suite.set_rates(after_ns, changes.get('publish_rate'), **rates)
    return None


def sensor_mounts(values):
    """Return ``(frame_id, translation, rotation)`` of each sensor on, for ``/tf_static``."""
    mounts = []
    for name in enabled(values):
        rotation = values.get(f'{name}.mounting_quaternion', (0.0, 0.0, 0.0, 1.0))
        mounts.append((values[f'{name}.frame_id'], (0.0, 0.0, 0.0), tuple(rotation)))
    return mounts
