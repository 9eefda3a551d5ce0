# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
What every sensor model shares: truth in, parameters, schedule, noise stream, faults, status.

A sensor is fed the true values at its own sample instants (see :mod:`.schedule` for the rule
that puts those instants on the plant's samples) and returns a measurement, or None when it
outputs nothing; :attr:`Sensor.status` says why, for diagnostics. Frames: the body frame and the
inertial frame of ``docs/interface.md``; a sensor's own frame ``S`` is given by its mounting
quaternion ``q_BS`` (``x, y, z, w``: the sensor frame's orientation in the body frame,
``v_B = R(q_BS) v_S``), so the sensor's attitude in the inertial frame is
``q_IS = q_IB (x) q_BS`` and an inertial vector reads ``v_S = R(q_IS)^T v_I`` in sensor axes.

Parameters are validated on construction and by :meth:`Sensor.set_parameters` (all or nothing);
a change takes effect from the next sample and changes no random draw. Every parameter is
described by a :class:`Parameter` (name, default, unit, meaning, accepted values), the one place
a node can declare its ROS parameters from.
"""

import math
from typing import Callable, NamedTuple, Optional

from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.axis_angle import axis_angle_quaternion_kernel
from attitude_sim.core.rotations.dcm import rotation_matrix_kernel
from attitude_sim.core.rotations.quaternion import _rotate_kernel, multiply_kernel
from attitude_sim.core.sensors.faults import checked_fault, fault_state, NO_FAULT
from attitude_sim.core.sensors.noise import NoiseStream
from attitude_sim.core.sensors.schedule import SampleGrid

#: Status levels, those of ``diagnostic_msgs/DiagnosticStatus``.
OK, WARN, ERROR = 0, 1, 2

IDENTITY_QUATERNION = (0.0, 0.0, 0.0, 1.0)


class Truth(NamedTuple):
    """
    The true values at one sample instant, as the plant and the environment models give them.

    Attributes
    ----------
    time_ns : int
        Simulation time, ns.
    quaternion : tuple of 4 float
        ``q_IB = (x, y, z, w)``, body in inertial, unit norm.
    body_rates : tuple of 3 float
        rad/s, body axes.
    magnetic_field : tuple of 3 float or None
        True field at the spacecraft, T, inertial axes (None: not modelled).
    sun_direction : tuple of 3 float or None
        Direction from the spacecraft to the Sun, inertial axes, any non-zero length
        (None: not modelled, treated as no Sun).
    eclipse : bool
        The Sun is hidden (its direction is then ignored).

    """

    time_ns: int
    quaternion: tuple
    body_rates: tuple
    magnetic_field: Optional[tuple] = None
    sun_direction: Optional[tuple] = None
    eclipse: bool = False

    @classmethod
    def from_sample(cls, sample, magnetic_field=None, sun_direction=None, eclipse=False):
        """Build from a simulator ``Sample`` and the environment's values."""
        return cls(sample.time_ns, sample.quaternion, sample.body_rates, magnetic_field,
                   sun_direction, eclipse)


class SensorStatus(NamedTuple):
    """
    A sensor's state at its last sample instant, for diagnostics.

    Attributes
    ----------
    name, kind : str
        The sensor's name and model (``gyro``, ``star_tracker``, ``magnetometer``,
        ``sun_sensor``).
    level : int
        :data:`OK`; :data:`WARN` when it gave no output for a physical reason (an outage);
        :data:`ERROR` while an injected fault is active.
    condition : str
        ``idle`` (no sample yet), ``ok``, ``outage``, ``dropout`` or ``stuck``.
    message : str
        One sentence: what the sensor output and why.
    time_ns : int
        The last sample instant, ns (-1 before the first).
    active_faults : tuple of str
        Kinds of the faults active at that instant.
    samples, outputs : int
        Sample instants taken, and those with an output, since the start or a reset.

    """

    name: str
    kind: str
    level: int
    condition: str
    message: str
    time_ns: int
    active_faults: tuple
    samples: int
    outputs: int


class Parameter(NamedTuple):
    """
    One sensor parameter: name, default, unit, meaning and its check.

    ``check(value)`` returns the value as stored (floats, tuples of floats) or raises
    ValueError with the accepted values (``accepted``, the words a refusal uses). ``bounds``
    (``(low, high)`` of every number, or None) and ``lengths`` (the accepted counts of a list;
    ``()`` for one number) say the same for a caller that declares the parameter elsewhere (a
    ROS node), so the range is written here once.
    """

    name: str
    default: object
    unit: str
    meaning: str
    accepted: str
    check: Callable
    bounds: Optional[tuple] = None
    lengths: tuple = ()


def _finite(value):
    if isinstance(value, (bool, str)):
        raise ValueError
    number = float(value)
    if not math.isfinite(number):
        raise ValueError
    return number


def number(name, default, low, high, unit, meaning):
    """Return a :class:`Parameter` for a real number in ``[low, high]``."""
    accepted = f'a number in [{low:g}, {high:g}]'

    def check(value):
        result = _finite(value)
        if not low <= result <= high:
            raise ValueError
        return result

    return Parameter(name, float(default), unit, meaning, accepted, check, (low, high))


def vector(name, default, low, high, unit, meaning, scalar=False):
    """
    Return a :class:`Parameter` for 3 numbers in ``[low, high]``.

    With ``scalar`` one number is accepted too and stands for all three axes.
    """
    accepted = f'3 numbers{" (or one for all axes)" if scalar else ""} in [{low:g}, {high:g}]'

    def check(value):
        values = list(value) if hasattr(value, '__len__') else [value]
        if scalar and len(values) == 1:
            values *= 3
        result = tuple(_finite(v) for v in values)
        if len(result) != 3 or not all(low <= v <= high for v in result):
            raise ValueError
        return result

    return Parameter(name, check(default), unit, meaning, accepted, check, (low, high),
                     (1, 3) if scalar else (3,))


def matrix(name, bound, unit, meaning):
    """Return a :class:`Parameter` for a 3x3 matrix, 9 numbers row-major, each within ``bound``."""
    def check(value):
        result = tuple(_finite(v) for v in (value.ravel() if hasattr(value, 'ravel') else value))
        if len(result) != 9 or not all(abs(v) <= bound for v in result):
            raise ValueError
        return result

    return Parameter(name, (0.0,) * 9, unit, meaning,
                     f'9 numbers (3x3 row-major) in [-{bound:g}, {bound:g}]', check,
                     (-bound, bound), (9,))


def _normalised(size):
    """Return a check: ``size`` finite numbers, not all zero, returned divided by their norm."""
    def check(value):
        result = tuple(_finite(v) for v in value)
        norm = math.hypot(*result) if len(result) == size else 0.0
        if not 1e-150 < norm < 1e150:
            raise ValueError
        return tuple(v / norm for v in result)

    return check


def direction(name, default, meaning):
    """Return a :class:`Parameter` for a direction: 3 finite numbers, not all zero (normalised)."""
    check = _normalised(3)
    return Parameter(name, check(default), '1', meaning,
                     '3 finite numbers, not all zero (normalised)', check, lengths=(3,))


def mounting():
    """Return the :class:`Parameter` ``mounting_quaternion`` (``q_BS``, normalised)."""
    return Parameter('mounting_quaternion', IDENTITY_QUATERNION, '1',
                     'q_BS = (x, y, z, w): the sensor frame in the body frame, '
                     'v_B = R(q_BS) v_S', '4 finite numbers, not all zero (normalised)',
                     _normalised(4), lengths=(4,))


def pointing(meaning):
    """Return the :class:`Parameter` pair ``boresight`` (default +z, ``meaning``), ``mounting``."""
    return direction('boresight', (0.0, 0.0, 1.0), meaning), mounting()


def perpendicular_basis(ux, uy, uz):
    """
    Return two unit vectors ``e1, e2`` with ``(e1, e2, u)`` right-handed orthonormal.

    ``u`` must be a unit vector. ``e1`` is ``u x a`` normalised, ``a`` the coordinate axis least
    aligned with ``u`` (so the cross product is never short), and ``e2 = u x e1``.
    """
    ax, ay, az = abs(ux), abs(uy), abs(uz)
    if ax <= ay and ax <= az:
        cx, cy, cz = 0.0, uz, -uy          # u x (1, 0, 0)
    elif ay <= az:
        cx, cy, cz = -uz, 0.0, ux          # u x (0, 1, 0)
    else:
        cx, cy, cz = uy, -ux, 0.0          # u x (0, 0, 1)
    scale = 1.0 / math.hypot(cx, cy, cz)
    e1 = (cx * scale, cy * scale, cz * scale)
    e2 = (uy * e1[2] - uz * e1[1], uz * e1[0] - ux * e1[2], ux * e1[1] - uy * e1[0])
    return e1, e2


def rotation_vector_quaternion(vx, vy, vz):
    """Return the unit quaternion ``exp(v / 2)`` of the rotation vector ``v`` (rad), floats."""
    angle = math.hypot(vx, vy, vz)
    if angle == 0.0:
        return IDENTITY_QUATERNION
    return axis_angle_quaternion_kernel(MATH, vx, vy, vz, angle)


def rotate(q, v):
    """Return ``R(q) v`` for float tuples ``q`` (unit) and ``v``."""
    return _rotate_kernel(MATH, *q, *v)


def rotate_inverse(q, v):
    """Return ``R(q)^T v`` for float tuples ``q`` (unit) and ``v``."""
    x, y, z, w = q
    return _rotate_kernel(MATH, -x, -y, -z, w, *v)


def compose(p, q):
    """Return the Hamilton product ``p (x) q`` of float tuples."""
    return multiply_kernel(MATH, *p, *q)


def rotation_matrix(q):
    """Return ``R(q)`` of a unit float quaternion as a 9-tuple, row-major."""
    return rotation_matrix_kernel(MATH, *q)


def checked_name(name):
    """Return ``name`` if it is a non-empty string, else raise ValueError."""
    if not isinstance(name, str) or not name:
        raise ValueError(f'a sensor name must be a non-empty string; got {name!r}')
    return name


class Sensor:
    """
    Base of the sensor models: schedule, random stream, parameters, faults and status.

    Parameters
    ----------
    name : str
        Unique within a run; selects the random stream (see :mod:`.noise`).
    rate_hz : float
        Samples per second of simulation time (see :mod:`.schedule`).
    noise_seed : int
        The run's seed, in [0, 2^63 - 1].
    faults : iterable of Fault
        Injected from the start (see :mod:`.faults`; more with :meth:`inject_fault`).
    **parameters
        The model's parameters (its ``PARAMETERS``); defaults for the others.

    """

    #: Model name, as in :attr:`SensorStatus.kind`.
    KIND = 'sensor'
    #: Standard normal deviates drawn per sample instant.
    DRAWS = 0
    #: The model's :class:`Parameter` descriptions.
    PARAMETERS = ()

    def __init__(self, name, rate_hz, noise_seed=0, faults=(), **parameters):
        self._name = checked_name(name)
        self._grid = SampleGrid(rate_hz)
        self._noise_seed = noise_seed
        self._stream = NoiseStream(noise_seed, self._name, self.DRAWS)
        self._parameters = {}
        self.set_parameters(**{**{p.name: p.default for p in self.PARAMETERS}, **parameters})
        self._faults = ()
        self._fault_span = (0, 0)
        for fault in faults:
            self.inject_fault(fault)
        self.reset()

    # -- identity and settings ----------------------------------------------------------------
    @property
    def name(self):
        """Return the sensor's name."""
        return self._name

    @property
    def kind(self):
        """Return the model name."""
        return self.KIND

    @property
    def noise_seed(self):
        """Return the run's seed this sensor's stream derives from."""
        return self._noise_seed

    @property
    def rate(self):
        """Return the sample rate as an exact fraction, Hz."""
        return self._grid.rate

    @property
    def next_time_ns(self):
        """When the next sample falls due, ns (the ``time_ns`` :meth:`measure` expects)."""
        return self._grid.next_ns

    @property
    def parameters(self):
        """Return a copy of the current values, by parameter name."""
        return dict(self._parameters)

    def _refuse(self, what, reason):
        raise ValueError(f"{self.KIND} '{self._name}': {what}: {reason}")

    def set_parameters(self, **changes):
        """
        Change parameters from the next sample on, all or none; no random draw changes.

        Raises
        ------
        ValueError
            An unknown name or a refused value (the message names it and the accepted values);
            nothing is changed then.

        """
        specs = {p.name: p for p in self.PARAMETERS}
        updated = dict(self._parameters)
        for key, value in changes.items():
            spec = specs.get(key)
            if spec is None:
                self._refuse(f'parameter {key!r}', 'unknown; the parameters are '
                             + ', '.join(specs))
            try:
                updated[key] = spec.check(value)
            except (TypeError, ValueError):
                self._refuse(f'parameter {key!r}',
                             f'must be {spec.accepted} ({spec.unit}); got {value!r}')
        derived = self._derive(updated)
        self._parameters = updated
        self.__dict__.update(derived)

    def _derive(self, parameters):
        """Return the attributes a model computes from its parameters (may refuse)."""
        return {}

    def set_rate(self, rate_hz, after_ns=None):
        """
        Sample at ``rate_hz`` Hz from now on (see :meth:`SampleGrid.set_rate`).

        The next instant is the first of the new rate after ``after_ns`` (default: the last
        instant taken); pass the current simulation time when instants up to it are past.
        """
        self._grid.set_rate(rate_hz, after_ns)

    def inject_fault(self, fault):
        """Add a :class:`~attitude_sim.core.sensors.faults.Fault` (validated)."""
        self._faults = self._faults + (checked_fault(fault),)
        self._fault_span = (0, 0)  # look again at the next sample

    def clear_faults(self):
        """Remove every injected fault."""
        self._faults = ()
        self._fault_span = (0, 0)

    @property
    def faults(self):
        """Return the injected faults."""
        return self._faults

    def reset(self):
        """Back to t = 0: first instant, first random set, no output yet; faults are kept."""
        self._grid.reset()
        self._stream.reset()
        self._samples = 0
        self._outputs = 0
        self._last_value = None
        self._last_value_ns = -1
        self._condition = 'idle'
        self._outage = None
        self._state = NO_FAULT
        self._fault_span = (0, 0)
        self._reset_model()

    def _reset_model(self):
        """Reset the model's own state (e.g. the gyro's bias walk)."""

    # -- sampling -----------------------------------------------------------------------------
    def observe(self, truth):
        """Take the measurement due at ``truth.time_ns`` from a :class:`Truth` (None: none)."""
        raise NotImplementedError

    def _begin(self, time_ns):
        """Check that ``time_ns`` is due, evaluate the faults there, draw this instant's set."""
        if time_ns != self._grid.next_ns:
            raise ValueError(f"{self.KIND} '{self._name}': a sample at {time_ns!r} ns is not "
                             f'due; the next instant is {self._grid.next_ns} ns')
        if not self._faults:
            self._state = NO_FAULT
        elif not self._fault_span[0] <= time_ns < self._fault_span[1]:
            self._state, *self._fault_span = fault_state(self._faults, time_ns)
        return self._stream.draw()

    def _fault_biased(self, x, y, z):
        """Return the error ``(x, y, z)`` plus the active bias steps (output frame and units)."""
        bias = self._state.bias
        if bias is None:
            return x, y, z
        return x + bias[0], y + bias[1], z + bias[2]

    def _finish(self, value, outage=None):
        """
        Decide the output of the instant begun (faults, then ``outage``) and advance.

        Returns the value to output (``value``, the held value when stuck) or None.
        """
        self._grid.advance()
        self._samples += 1
        state = self._state
        if state is not NO_FAULT:
            if state.dropout:
                self._condition, self._outage = 'dropout', None
                return None
            if state.stuck:
                self._condition, self._outage = 'stuck', None
                if self._last_value is not None:
                    self._outputs += 1
                return self._last_value
        if outage is not None:
            self._condition, self._outage = 'outage', outage
            return None
        self._condition = 'ok'
        self._outputs += 1
        self._last_value = value
        self._last_value_ns = self._grid.last_ns
        return value

    @property
    def status(self):
        """Return the :class:`SensorStatus` at the last sample instant."""
        condition, kinds = self._condition, self._state.kinds
        time_ns = -1 if self._grid.last_ns is None else self._grid.last_ns
        if condition == 'idle':
            message = 'no sample taken yet'
        elif condition == 'dropout':
            message = 'no output: dropout fault'
        elif condition == 'stuck':
            message = ('stuck fault: holding the value output at t = %d ns' % self._last_value_ns
                       if self._last_value is not None
                       else 'stuck fault: no output yet to hold, no output')
        elif condition == 'outage':
            message = f'no output: {self._outage}'
        else:
            message = 'output'
        if 'bias_step' in kinds:
            message += '; bias step fault %r added' % (self._state.bias,)
        level = ERROR if kinds else WARN if condition == 'outage' else OK
        return SensorStatus(self._name, self.KIND, level, condition, message, time_ns, kinds,
                            self._samples, self._outputs)


__all__ = ['ERROR', 'IDENTITY_QUATERNION', 'OK', 'Parameter', 'Sensor', 'SensorStatus',
           'Truth', 'WARN', 'compose', 'direction', 'matrix', 'mounting', 'number',
           'perpendicular_basis', 'pointing', 'rotate', 'rotate_inverse', 'rotation_matrix',
           'rotation_vector_quaternion', 'vector']
