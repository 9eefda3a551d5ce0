# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The sensors of one plant: its sample grid, which samples carry the truth, what each sensor sees.

The rule of :mod:`.schedule` (every sensor instant is a plant sample instant) decides the
plant's grid: the simulator samples at :func:`plant_sample_rate`, the least common multiple of
``publish_rate`` and the sensor rates, and the truth (the plant's state topics) is published at
the ``publish_rate`` instants only, a subset of that grid (``floor(k m * 1e9 / (m p)) = floor(k *
1e9 / p)``). Without sensors the grid is ``publish_rate``'s own, so a plant without sensors
samples exactly as before. A combination whose common rate passes :data:`MAX_SAMPLE_RATE` (the
plant's largest ``publish_rate``) is refused: rates such as 100 and 0.3 Hz, whose ratio is no
simple fraction, would need ~1e17 samples per second.

A sensor instant off the integration grid is landed on by a shortened step, as any sample is
(see :mod:`attitude_sim.core.simulator`): the trajectory is as accurate, but no longer the same
to the last bit as one without that sensor. Rates that divide the integration rate (1 kHz: 1,
2, 4, 5, 10, ... Hz) keep it.

What the sensors see at a sample (:meth:`SensorSuite.truth`): the attitude and rates of the
simulator's sample; the geomagnetic field turned from the sample's body axes into inertial axes,
``B_I = R(q) B_B``, here and nowhere else; the Sun's direction from a :class:`~attitude_sim.core.
sun.Sun` at the sample's time; the eclipse from the orbit position when there is an orbit (the
cylindrical shadow of :func:`~attitude_sim.core.sun.in_eclipse`), else never.
"""

from attitude_sim.core.sensors.base import rotate, Truth
from attitude_sim.core.sensors.schedule import (checked_rate, common_sample_rate,
                                                MissedSampleError, NANOSECONDS_PER_SECOND,
                                                RATE_RANGE, SampleGrid, SensorScheduler)
from attitude_sim.core.sun import in_eclipse

#: The largest plant sample rate a combination of rates may need, Hz.
MAX_SAMPLE_RATE = RATE_RANGE[1]


class SampleRateError(ValueError):
    """A set of rates whose common grid is too fine; :attr:`name` is the sensor that made it so."""

    def __init__(self, name, reason):
        super().__init__(reason)
        self.name = name


def plant_sample_rate(publish_rate, sensor_rates):
    """
    Return the simulator's sample rate (Hz, exact) for ``publish_rate`` and the sensors.

    Parameters
    ----------
    publish_rate : float
        The truth's rate, Hz.
    sensor_rates : dict
        Sensor name -> rate (Hz), in the order the sensors are taken.

    Raises
    ------
    SampleRateError
        The least common multiple passes :data:`MAX_SAMPLE_RATE`; ``name`` is the first sensor
        whose rate takes it there.

    """
    base = rate = checked_rate(publish_rate, 'publish_rate')
    for name, sensor_rate in sensor_rates.items():
        combined = common_sample_rate([rate, sensor_rate])
        if combined > MAX_SAMPLE_RATE:
            others = ' and the sensor rates before it' if rate != base else ''
            raise SampleRateError(name, (
                f'{float(checked_rate(sensor_rate)):g} Hz with publish_rate {float(base):g} Hz'
                f'{others} needs plant samples at {float(combined):.6g} Hz (their least common '
                f'multiple), above {MAX_SAMPLE_RATE:g} Hz; make publish_rate a whole multiple '
                'of every sensor rate (e.g. 100 Hz with 4, 10 and 100 Hz sensors)'))
        rate = combined
    return rate


class SensorSuite:
    """
    A plant's sensors with the truth grid; see the module for the rule and the truth.

    Parameters
    ----------
    sensors : sequence of attitude_sim.core.sensors.base.Sensor
        Unique names; taken in this order at a shared instant.
    publish_rate : float
        The truth's rate, Hz.
    sun : attitude_sim.core.sun.Sun, optional
        The Sun's direction over time (None: no Sun; a sun sensor then has no output).

    """

    def __init__(self, sensors, publish_rate, sun=None):
        self._scheduler = SensorScheduler(sensors)
        self._sun = sun
        self._publish_rate = publish_rate
        self._truth_grid = SampleGrid(publish_rate)
        self.sample_rate = plant_sample_rate(publish_rate, self._rates())

    def _rates(self, **changes):
        return {s.name: changes.get(s.name, s.rate) for s in self._scheduler.sensors}

    @property
    def sensors(self):
        """Return the sensors, in their order."""
        return self._scheduler.sensors

    def __getitem__(self, name):
        """Return the sensor called ``name``."""
        return self._scheduler[name]

    @property
    def next_truth_ns(self):
        """Return the next truth (``publish_rate``) instant not taken yet, ns."""
        return self._truth_grid.next_ns

    def set_rates(self, after_ns, publish_rate=None, **sensor_rates):
        """
        Change the truth's and the sensors' rates, from their first instants after ``after_ns``.

        ``publish_rate`` (Hz, None: unchanged) and ``sensor_rates`` (name -> Hz) are checked as
        one combination, so changing both at once never passes through a refused one. Returns
        the new :attr:`sample_rate` (the simulator's; refused rates change nothing).
        """
        publish_rate = self._publish_rate if publish_rate is None else publish_rate
        self.sample_rate = plant_sample_rate(publish_rate, self._rates(**sensor_rates))
        if publish_rate != self._publish_rate:
            self._publish_rate = publish_rate
            self._truth_grid.set_rate(publish_rate, after_ns)
        for name, rate_hz in sensor_rates.items():
            self._scheduler[name].set_rate(rate_hz, after_ns)
        return self.sample_rate

    def reset(self):
        """Back to t = 0: every sensor (first instant, first random set) and the truth grid."""
        for sensor in self._scheduler.sensors:
            sensor.reset()
        self._truth_grid.reset()

    def truth(self, sample):
        """Return the :class:`~.base.Truth` of a simulator ``Sample`` (see the module)."""
        field = sample.magnetic_field
        if field is not None:
            field = rotate(sample.quaternion, field)  # body -> inertial axes: B_I = R(q) B_B
        sun = None if self._sun is None else \
            self._sun.direction(sample.time_ns / NANOSECONDS_PER_SECOND)
        eclipse = sun is not None and sample.position is not None and \
            in_eclipse(sample.position, sun)
        return Truth.from_sample(sample, field, sun, eclipse)

    def observe(self, sample):
        """
        Take a sample: say whether it is a truth sample and what the sensors due at it measure.

        Returns
        -------
        is_truth : bool
            The sample is on the ``publish_rate`` grid.
        measurements : list of (sensor, measurement or None)
            The sensors due at the sample, in order, and what each output (None: no output,
            its ``status`` says why).

        Raises
        ------
        MissedSampleError
            A truth or sensor instant lies before the sample and was not taken (the samples
            given are not the suite's grid).

        """
        time_ns, grid = sample.time_ns, self._truth_grid
        if grid.next_ns < time_ns:
            raise MissedSampleError(f'the truth sample at {grid.next_ns} ns was not taken before '
                                    f'{time_ns} ns')
        is_truth = grid.next_ns == time_ns
        if is_truth:
            grid.advance()
        due = self._scheduler.due(time_ns)
        if not due:
            return is_truth, []
        truth = self.truth(sample)
        return is_truth, [(sensor, sensor.observe(truth)) for sensor in due]


__all__ = ['MAX_SAMPLE_RATE', 'SampleRateError', 'SensorSuite', 'plant_sample_rate']
