# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Sample instants of the sensors and the scheduler that says which measurements fall due.

Sample instants
---------------
A sensor at ``rate`` Hz samples at ``t_k = floor(k * 1e9 / rate)`` ns of simulation time,
``k = 0, 1, ...`` (the simulator's rule for its own samples), computed in exact integer
arithmetic from the rate as a fraction (``fractions.Fraction(rate)``, the binary value of a
float), never by adding periods. After a change of rate the instants are those of the new rate,
counted from t = 0; the next one is the first strictly after a given time.

Where a sensor's truth comes from (the rule)
--------------------------------------------
A measurement is taken *at its own instant*, from the true state at that instant, never from a
neighbouring state. The plant (:class:`~attitude_sim.core.simulator.AttitudeSimulator`) lands
exactly on each of its sample instants, so the rule is: **every sensor instant must be a plant
sample instant**, i.e. the plant's sample rate must be a whole multiple of every sensor's rate
(``plant_rate / sensor_rate`` an integer, exactly): then ``floor(k * 1e9 / r_s) =
floor(k m * 1e9 / r_p)`` is the plant's sample ``k m``. :class:`SensorScheduler` refuses a
sensor rate that breaks the rule, and :func:`common_sample_rate` gives the smallest plant sample
rate that satisfies it for given rates (a node that publishes its truth topics at a lower rate
runs the simulator at that common rate and publishes the truth on a subset of its samples).
"""

from fractions import Fraction
import math

NANOSECONDS_PER_SECOND = 1_000_000_000

#: Accepted sample rates, Hz (the plant's ``publish_rate`` range).
RATE_RANGE = (0.001, 10_000.0)


def checked_rate(rate_hz, what='rate'):
    """
    Return ``rate_hz`` as an exact :class:`~fractions.Fraction`, refusing what is out of range.

    Raises
    ------
    ValueError
        Not a finite real number in :data:`RATE_RANGE` (Hz); the message names ``what``.

    """
    if isinstance(rate_hz, (bool, str)):
        raise ValueError(f'{what} must be a number of Hz; got {rate_hz!r}')
    try:
        rate = Fraction(rate_hz)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f'{what} must be a finite number of Hz in [{RATE_RANGE[0]:g}, '
                         f'{RATE_RANGE[1]:g}]; got {rate_hz!r}') from None
    if not RATE_RANGE[0] <= rate <= RATE_RANGE[1]:
        raise ValueError(f'{what} must be in [{RATE_RANGE[0]:g}, {RATE_RANGE[1]:g}] Hz; '
                         f'got {float(rate):g}')
    return rate


def common_sample_rate(rates):
    """
    Return the smallest rate (Hz, exact) that is a whole multiple of every one of ``rates``.

    The least common multiple of fractions: ``lcm(a/b, c/d) = lcm(a, c) / gcd(b, d)`` in
    lowest terms. A plant sampling at this rate has every instant of every sensor among its
    samples (see the module's rule).
    """
    numerator, denominator = 1, 0
    for rate in rates:
        rate = checked_rate(rate)
        numerator = math.lcm(numerator, rate.numerator)
        denominator = math.gcd(denominator, rate.denominator)
    if denominator == 0:
        raise ValueError('common_sample_rate needs at least one rate')
    return Fraction(numerator, denominator)


class SampleGrid:
    """
    The instants ``t_k = floor(k * 1e9 / rate)`` ns of one sensor and the position on them.

    Attributes
    ----------
    rate : fractions.Fraction
        Hz.
    next_ns : int
        The next instant due (not yet taken).
    last_ns : int or None
        The last instant taken, None before the first.

    """

    def __init__(self, rate_hz):
        self._set(checked_rate(rate_hz))
        self.reset()

    def _set(self, rate):
        self.rate = rate
        # t_k = (k * 1e9 * q) // p for rate = p / q: integers only (Fraction arithmetic per
        # sample would cost microseconds).
        self._scale = NANOSECONDS_PER_SECOND * rate.denominator
        self._numerator = rate.numerator

    def reset(self):
        """Back to instant 0, nothing taken."""
        self.last_ns = None
        self._index = 0
        self.next_ns = 0

    def instant_ns(self, index):
        """Return instant ``index``, ``floor(index * 1e9 / rate)`` ns (any integer index)."""
        return index * self._scale // self._numerator

    def instants_ns(self, count):
        """Return the next ``count`` instants (from :attr:`next_ns` on) as a list of ints."""
        scale, numerator = self._scale, self._numerator
        return [k * scale // numerator for k in range(self._index, self._index + count)]

    def period_before_first_ns(self):
        """Return ``t_0 - t_-1`` ns: the nominal interval a first sample covers."""
        return self.instant_ns(0) - self.instant_ns(-1)

    def advance(self, count=1):
        """Take ``count`` instants: :attr:`last_ns` becomes the last of them."""
        self._index += count
        self.last_ns = self.next_ns if count == 1 else self.instant_ns(self._index - 1)
        self.next_ns = self._index * self._scale // self._numerator

    def set_rate(self, rate_hz, after_ns=None):
        """
        Sample at ``rate_hz`` from now on; the next instant is the first after ``after_ns``.

        ``after_ns`` defaults to the last instant taken (-1 before any); instants stay those of
        the new rate counted from t = 0.
        """
        rate = checked_rate(rate_hz)
        if after_ns is None:
            after_ns = -1 if self.last_ns is None else self.last_ns
        self._set(rate)
        self._index = self.index_after(after_ns)
        self.next_ns = self.instant_ns(self._index)

    def index_after(self, after_ns):
        """Return the index of the first instant strictly after ``after_ns`` (>= 0)."""
        # The first k with floor(k * 1e9 / rate) > after_ns, i.e. k * 1e9 / rate >= after_ns + 1.
        return max(0, -(-(int(after_ns) + 1) * self._numerator // self._scale))

    def is_instant(self, time_ns):
        """Say whether ``time_ns`` is one of the instants (``floor(k * 1e9 / rate)`` for a k)."""
        return self.instant_ns(self.index_after(time_ns - 1)) == time_ns


class MissedSampleError(RuntimeError):
    """A sensor instant passed without being sampled (the plant's samples skipped it)."""


class SensorScheduler:
    """
    Says which sensors' measurements fall due at each plant sample instant.

    Parameters
    ----------
    sensors : iterable
        Sensors (see :class:`~attitude_sim.core.sensors.base.Sensor`), unique names.
    plant_sample_rate : float or fractions.Fraction, optional
        The plant's sample rate, Hz. When given, every sensor rate must divide it (the module's
        rule), checked now and at every later change; when None only the instants themselves
        are checked (a sensor instant skipped by :meth:`due` raises :class:`MissedSampleError`).

    """

    def __init__(self, sensors=(), plant_sample_rate=None):
        self._sensors = {}
        self._plant_rate = None
        for sensor in sensors:
            self.add(sensor)
        if plant_sample_rate is not None:
            self.set_plant_sample_rate(plant_sample_rate)

    @property
    def sensors(self):
        """Return the sensors, in the order they were added."""
        return tuple(self._sensors.values())

    def __getitem__(self, name):
        """Return the sensor called ``name``."""
        return self._sensors[name]

    @property
    def plant_sample_rate(self):
        """Return the plant sample rate the sensor rates are held to (Fraction, Hz), or None."""
        return self._plant_rate

    def _check(self, name, rate):
        if self._plant_rate is not None and (self._plant_rate / rate).denominator != 1:
            suggestion = common_sample_rate(
                [rate, self._plant_rate] + [s.rate for s in self._sensors.values()])
            raise ValueError(
                f"sensor '{name}' at {float(rate):g} Hz: its instants are not plant sample "
                f'instants at {float(self._plant_rate):g} Hz (the ratio '
                f'{float(self._plant_rate / rate):g} is not a whole number); sample the plant '
                f'at a multiple of every sensor rate, e.g. {float(suggestion):g} Hz')

    def add(self, sensor):
        """Add ``sensor`` (its name must be new; its rate must divide the plant's)."""
        if sensor.name in self._sensors:
            raise ValueError(f"a sensor named '{sensor.name}' is already scheduled")
        self._check(sensor.name, sensor.rate)
        self._sensors[sensor.name] = sensor

    def remove(self, name):
        """Stop scheduling the sensor called ``name`` and return it."""
        return self._sensors.pop(name)

    def set_plant_sample_rate(self, rate_hz):
        """Hold the sensor rates to a plant sample rate of ``rate_hz`` (Hz) from now on."""
        rate = checked_rate(rate_hz, 'plant_sample_rate')
        previous, self._plant_rate = self._plant_rate, rate
        try:
            for sensor in self._sensors.values():
                self._check(sensor.name, sensor.rate)
        except ValueError:
            self._plant_rate = previous
            raise

    def required_plant_sample_rate(self):
        """Return the smallest plant sample rate (Fraction, Hz) all sensor rates divide."""
        return common_sample_rate([s.rate for s in self._sensors.values()])

    def set_rate(self, name, rate_hz, after_ns=None):
        """Change sensor ``name``'s rate (checked against the plant's; see ``Sensor.set_rate``)."""
        self._check(name, checked_rate(rate_hz))
        self._sensors[name].set_rate(rate_hz, after_ns)

    @property
    def next_due_ns(self):
        """Return the earliest instant at which a measurement falls due (None: no sensors)."""
        return min((s.next_time_ns for s in self._sensors.values()), default=None)

    def due(self, time_ns):
        """
        Return the sensors whose next instant is ``time_ns``, in the order they were added.

        Call it at every plant sample instant, in order, and take (``measure``/``observe``)
        each returned sensor's measurement before the next call.

        Raises
        ------
        MissedSampleError
            A sensor's instant lies before ``time_ns`` and was not taken.

        """
        due = []
        for sensor in self._sensors.values():
            next_ns = sensor.next_time_ns
            if next_ns == time_ns:
                due.append(sensor)
            elif next_ns < time_ns:
                raise MissedSampleError(
                    f"sensor '{sensor.name}': its sample at {next_ns} ns was not taken before "
                    f'{time_ns} ns (every sensor instant must be a plant sample instant)')
        return due

    def observe(self, truth):
        """
        Take every measurement due at ``truth.time_ns``.

        Parameters
        ----------
        truth : attitude_sim.core.sensors.base.Truth
            The true state at a plant sample instant.

        Returns
        -------
        list of (sensor, measurement or None)
            The due sensors and what each output (None: no output; see its ``status``).

        """
        return [(sensor, sensor.observe(truth)) for sensor in self.due(truth.time_ns)]


__all__ = ['MissedSampleError', 'NANOSECONDS_PER_SECOND', 'RATE_RANGE', 'SampleGrid',
           'SensorScheduler', 'checked_rate', 'common_sample_rate']
