# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The attitude plant as a pure state machine: time, state, torque command, samples.

No ROS here: ``attitude_node`` translates messages and parameters into calls on
:class:`AttitudeSimulator`, so the same torque schedule fed to either gives the same states.

Conventions (see ``docs/interface.md``): the state is ``q = (x, y, z, w)``, the body
frame's orientation in the inertial frame (``v_I = R(q) v_B``), and ``omega``, body rates in
body axes, rad/s.

Time is an integer count of nanoseconds, never a running float sum:

* integration steps lie on the grid ``n * step_ns`` (``step_ns`` = the step rounded to a whole
  nanosecond);
* samples (the states a node publishes) lie on ``t_k = floor(k * 1e9 / publish_rate)`` ns, so
  at 10 Hz consecutive stamps differ by exactly 100 000 000 ns however long the run.
  When a sample instant falls between two grid points (``publish_rate`` does not divide the
  step rate) the integrator takes a shortened step to land on it exactly and then completes
  the grid step, so every sample is the state at its stamp, not the nearest grid state.

Torque commands are a zero-order hold: a command given at simulation time ``t`` acts from the
next step that starts at or after ``t``. A command older than ``torque_timeout_ns`` is treated
as zero; ``max_torque`` clips each component of the command in the frame it was given in.

When the state can no longer be integrated honestly the simulator *halts* instead of raising:
before the first step and after every step it checks ``|w| dt`` against the method's stability
limit (:attr:`~attitude_sim.core.integrators.IntegratorMethod.stability_limit`) and the new
state for non-finite values. On a failure it keeps the last valid state, stops integrating
(:attr:`AttitudeSimulator.halted`, with a sentence in :attr:`AttitudeSimulator.halt_reason`;
:meth:`AttitudeSimulator.advance` then returns no samples) until :meth:`AttitudeSimulator.reset`.
Below that, :attr:`AttitudeSimulator.accuracy_warning` says when ``|w|`` passes the rate up to
which the method keeps its accuracy promise
(:meth:`~attitude_sim.core.integrators.IntegratorMethod.accurate_rate`: 1e-9 rad over 10
minutes). :func:`startup_check` refuses, before a simulator exists, initial values that would
halt at once.
"""

from dataclasses import dataclass
from fractions import Fraction
import math
from typing import NamedTuple

from attitude_sim.core.dynamics import InertiaError, Inputs
from attitude_sim.core.integrators import INTEGRATORS, make_stepper
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.euler import quaternion_euler_kernel, sequence_row
from attitude_sim.core.rotations.quaternion import checked_quaternions
from attitude_sim.core.spacecraft import Spacecraft

NANOSECONDS_PER_SECOND = 1_000_000_000
_ZERO = (0.0, 0.0, 0.0)
_SEQUENCE_321 = sequence_row('321')


@dataclass(frozen=True)
class SimulatorConfig:
    """
    Everything that defines a run; validated by the caller (see ``parameters``).

    Attributes
    ----------
    inertia : attitude_sim.core.dynamics.Inertia
        Body inertia, kg m^2, in body axes.
    initial_quaternion : tuple of 4 float
        ``(x, y, z, w)``, unit norm.
    initial_body_rates : tuple of 3 float
        rad/s, body axes.
    integration_step_ns : int
        Fixed integration step, ns (> 0).
    integrator : str
        A name from ``attitude_sim.core.integrators.INTEGRATORS``.
    publish_rate : float
        Samples per second of simulation time (> 0).
    torque_timeout_ns : int
        A command older than this is treated as zero; 0 holds it forever.
    max_torque : float
        Per-component saturation, N m; 0 means none.
    wheels : tuple of attitude_sim.core.wheels.ReactionWheel
        Reaction wheels, in the order of their speeds and commands; () = none. ``inertia`` is
        then the whole spacecraft with the wheels locked.
    initial_wheel_speeds : tuple of float
        rad/s relative to the body, one per wheel; () = all at rest.
    orbit : attitude_sim.core.orbit.CircularOrbit or None
        The orbit; the inertial frame is then ECI. Needed by the two below.
    gravity_gradient : bool
        Apply the gravity-gradient torque.
    magnetic_field : attitude_sim.core.geomagnetic.TiltedDipole or None
        The geomagnetic field (samples report it in body axes).
    max_dipole : tuple of 3 float or None
        Magnetorquers: per-axis limit of the commanded dipole, A m^2; None = no magnetorquers.
    residual_dipole : tuple of 3 float
        Constant spacecraft dipole, A m^2, body axes (acts whenever a field is configured).

    Every part after ``max_torque`` is off unless configured: a configuration without them
    integrates exactly the rigid body of the earlier releases, bit for bit.

    """

    inertia: object
    initial_quaternion: tuple
    initial_body_rates: tuple
    integration_step_ns: int
    integrator: str
    publish_rate: float
    torque_timeout_ns: int = 0
    max_torque: float = 0.0
    wheels: tuple = ()
    initial_wheel_speeds: tuple = ()
    orbit: object = None
    gravity_gradient: bool = False
    magnetic_field: object = None
    max_dipole: tuple = None
    residual_dipole: tuple = (0.0, 0.0, 0.0)


class Euler321(NamedTuple):
    """3-2-1 Euler angles in digit order (as the rotations API returns them), rad."""

    yaw: float
    pitch: float
    roll: float


class Sample(NamedTuple):
    """
    One published state and the quantities derived from it (immutable).

    Attributes
    ----------
    time_ns : int
        Simulation time, ns.
    quaternion : tuple of 4 float
        ``(x, y, z, w)``, body in inertial, unit norm.
    body_rates : tuple of 3 float
        ``w``, rad/s, body axes.
    euler : Euler321
        ``(yaw, pitch, roll)``, rad; at gimbal lock roll is 0 and yaw carries the rotation.
    gimbal_lock : bool
        Pitch at +-90 deg.
    angular_momentum : tuple of 3 float
        Total inertial angular momentum ``H_I``, N m s.
    kinetic_energy : float
        J.
    quaternion_norm_error : float
        ``| |q| - 1 |`` the last step left before renormalisation.
    accuracy_exceeded : bool
        ``|w|`` beyond the rate at which the integrator keeps its accuracy promise.

    The parts of the spacecraft that are configured add (else the defaults, () or None):

    wheel_speeds : tuple of float
        rad/s, relative to the body, about each wheel's axis.
    wheel_torques : tuple of float
        Torque on each wheel after saturation, the speed limit and friction, N m (the body
        feels the opposite, about the wheel's axis).
    wheel_saturated, wheel_speed_limited : tuple of bool
        Per wheel: the command exceeded ``max_torque``; the motor torque was cut at
        ``max_speed``.
    wheel_momentum : tuple of 3 float
        The wheels' share of ``angular_momentum`` (relative to the body), N m s, inertial axes.
    position, velocity : tuple of 3 float
        Orbit position and velocity, ECI, m and m/s.
    attitude_lvlh : tuple of 4 float
        The body's orientation relative to LVLH (z nadir, y opposite the orbit normal).
    magnetic_field : tuple of 3 float
        Geomagnetic field in body axes, T.
    dipole : tuple of 3 float
        Applied dipole (command after saturation, plus the residual), A m^2, body axes.
    dipole_saturated : tuple of 3 bool
        Per body axis: the magnetorquer command in force exceeded ``max_dipole`` (with
        magnetorquers only).
    gravity_gradient_torque, magnetic_torque : tuple of 3 float
        N m, body axes.

    """

    time_ns: int
    quaternion: tuple
    body_rates: tuple
    euler: Euler321
    gimbal_lock: bool
    angular_momentum: tuple
    kinetic_energy: float
    quaternion_norm_error: float
    accuracy_exceeded: bool
    wheel_speeds: tuple = ()
    wheel_torques: tuple = ()
    wheel_saturated: tuple = ()
    wheel_speed_limited: tuple = ()
    wheel_momentum: tuple = (0.0, 0.0, 0.0)
    position: tuple = None
    velocity: tuple = None
    attitude_lvlh: tuple = None
    magnetic_field: tuple = None
    dipole: tuple = None
    dipole_saturated: tuple = None
    gravity_gradient_torque: tuple = None
    magnetic_torque: tuple = None


class RateLimits(NamedTuple):
    """Body rates (rad/s) a method can integrate at a step: stable, and as accurate as promised."""

    stable: float
    accurate: float


def rate_limits(integrator, step_ns):
    """
    Return the :class:`RateLimits` of ``integrator`` at a step of ``step_ns`` ns.

    ``stable = stability_limit / dt`` (beyond it the simulator halts) and ``accurate`` from
    :meth:`~attitude_sim.core.integrators.IntegratorMethod.accurate_rate` (beyond it it warns).
    """
    method = INTEGRATORS[integrator]
    dt = step_ns / NANOSECONDS_PER_SECOND
    return RateLimits(method.stability_limit / dt, method.accurate_rate(dt))


class StartupError(str):
    """
    Why a configuration cannot start: the sentence, and :attr:`field`, the part it is about.

    ``field`` names the :class:`SimulatorConfig` field at fault: ``'initial_body_rates'``,
    ``'initial_wheel_speeds'``, ``'wheels.spin_inertia'`` or ``'wheels.viscous_friction'``.
    """

    def __new__(cls, text, field):
        """Make the sentence ``text`` about the config field ``field``."""
        error = super().__new__(cls, text)
        error.field = field
        return error


def startup_check(config):
    """
    Check that the initial state of ``config`` can be integrated.

    Returns
    -------
    error : StartupError or None
        Why the simulator would halt at once or integrate nonsense (initial rates beyond the
        stability limit; a wheel faster than its ``max_speed``; wheel friction too stiff for
        the step, ``viscous dt / J`` beyond the method's real-axis limit; wheels whose spin
        inertia the spacecraft's inertia cannot hold), in one sentence naming the values;
        None when it can start.
    warning : str or None
        Initial rates beyond the accuracy promise; None when within it.

    """
    method = INTEGRATORS[config.integrator]
    limits = rate_limits(config.integrator, config.integration_step_ns)
    rate = math.sqrt(sum(float(v) * float(v) for v in config.initial_body_rates))
    dt = config.integration_step_ns / NANOSECONDS_PER_SECOND
    dt_text = _seconds_text(config.integration_step_ns)
    if not rate <= limits.stable:
        return StartupError(
            'initial body rates |w| = %.6g rad/s cannot be integrated with %s at %s: the '
            'stability limit is %.6g rad/s (|w| dt <= %.3g); use a shorter integration_step'
            % (rate, config.integrator, dt_text, limits.stable, method.stability_limit),
            'initial_body_rates'), None
    try:
        Spacecraft(config)
    except InertiaError as error:
        return StartupError(str(error), 'wheels.spin_inertia'), None
    speeds = tuple(config.initial_wheel_speeds) or (0.0,) * len(config.wheels)
    for index, (wheel, speed) in enumerate(zip(config.wheels, speeds)):
        if not abs(float(speed)) <= wheel.max_speed:
            return StartupError('initial speed %.6g rad/s of wheel %d exceeds its max_speed '
                                '%.6g rad/s' % (speed, index, wheel.max_speed),
                                'initial_wheel_speeds'), None
        stiffness = wheel.viscous_friction * dt / wheel.spin_inertia
        if stiffness > method.real_stability_limit:
            return StartupError(
                'viscous friction of wheel %d decays at %.6g /s, too fast for %s at %s '
                '(viscous dt / J = %.3g > %.3g); use a shorter integration_step'
                % (index, stiffness / dt, config.integrator, dt_text, stiffness,
                   method.real_stability_limit), 'wheels.viscous_friction'), None
    if rate > limits.accurate:
        return None, ('initial body rates |w| = %.6g rad/s exceed %.6g rad/s, up to which %s at '
                      '%s holds the attitude to 1e-9 rad over 10 minutes' % (
                          rate, limits.accurate, config.integrator, dt_text))
    return None, None


def _seconds_text(nanoseconds):
    return '%g s' % (nanoseconds / NANOSECONDS_PER_SECOND)


class AttitudeSimulator:
    """Fixed-step rigid-body attitude simulation with sample scheduling in integer time."""

    def __init__(self, config):
        self._config = config
        self._step_ns = int(config.integration_step_ns)
        if self._step_ns <= 0:
            raise ValueError('integration_step_ns must be a positive integer')
        spacecraft = self._spacecraft = Spacecraft(config)
        self._model = spacecraft.model
        # One stepper per command frame: the inertial command is a torque term of the model,
        # evaluated only while such a command is in force.
        self._steppers = (make_stepper(config.integrator, spacecraft.model),
                          make_stepper(config.integrator, spacecraft.model_with_inertial_torque))
        self._limits = rate_limits(config.integrator, self._step_ns)
        self._stable_rate_square = self._limits.stable ** 2
        self._accurate_rate_square = self._limits.accurate ** 2
        self._inputs = Inputs()
        self._last_stepper = self._steppers[0]
        self._torque_timeout_ns = int(config.torque_timeout_ns)
        self._max_torque = float(config.max_torque)
        self._publish_rate = self._checked_rate(config.publish_rate)
        initial = tuple(float(v) for v in config.initial_quaternion)
        if all(map(math.isfinite, initial)):  # a non-finite one halts in reset(), as a step's
            # Refused here, once: sample() reads the state's quaternion with the kernel itself.
            checked_quaternions(initial, 'initial_quaternion')
        self.reset()

    # -- state -----------------------------------------------------------------------------
    def reset(self):
        """Return to the initial state at t = 0, forget the commands, clear a halt."""
        self._state = tuple(float(v) for v in self._config.initial_quaternion) + \
            tuple(float(v) for v in self._config.initial_body_rates) + \
            self._spacecraft.initial_wheel_speeds
        if self._spacecraft.wheels is not None:
            self.set_wheel_torque_command((0.0,) * self._spacecraft.wheels.size)
        if self._spacecraft.magnetic is not None:
            self._inputs.dipole, self._dipole_saturated = \
                self._spacecraft.magnetic.applied_dipole((0.0,) * 3)
        self._time_ns = 0
        self._steps_taken = 0
        self._last_sample_ns = -1
        self._schedule_sample(0)
        self.clear_torque_command()
        self._halt_reason = None
        self._accuracy_exceeded = False
        self._check(self._state, 'the initial state')

    @property
    def time_ns(self):
        """Return the simulation time, integer nanoseconds since t = 0."""
        return self._time_ns

    @property
    def steps_taken(self):
        """Integration steps since t = 0 (shortened steps landing on a sample count too)."""
        return self._steps_taken

    @property
    def state(self):
        """``(qx, qy, qz, qw, wx, wy, wz)`` then the wheel speeds (rad/s), as plain floats."""
        return self._state

    @property
    def integration_step_ns(self):
        """Return the fixed step, ns."""
        return self._step_ns

    @property
    def model(self):
        """Return the :class:`~attitude_sim.core.dynamics.AttitudeModel` being integrated."""
        return self._model

    @property
    def rate_limits(self):
        """:class:`RateLimits` (rad/s) of the method at the grid step."""
        return self._limits

    @property
    def halted(self):
        """Say whether the state could no longer be integrated honestly (until :meth:`reset`)."""
        return self._halt_reason is not None

    @property
    def halt_reason(self):
        """Why the simulator halted, one sentence with the time and the values; else None."""
        return self._halt_reason

    @property
    def accuracy_warning(self):
        """While ``|w|`` exceeds the method's accurate rate: a sentence saying so; else None."""
        if not self._accuracy_exceeded:
            return None
        wx, wy, wz = self._state[4:7]
        return ('|w| = %.6g rad/s exceeds %.6g rad/s, up to which %s at %s holds the attitude '
                'to 1e-9 rad over 10 minutes' % (
                    math.sqrt(wx * wx + wy * wy + wz * wz), self._limits.accurate,
                    self._config.integrator, _seconds_text(self._step_ns)))

    # -- run-time settings -------------------------------------------------------------------
    def set_publish_rate(self, publish_rate):
        """
        Sample at ``publish_rate`` Hz of simulation time from now on.

        Sample instants stay multiples of the new period counted from t = 0; the next one is
        the first at or after the current time that has not been produced yet.
        """
        self._publish_rate = self._checked_rate(publish_rate)
        self._schedule_sample(self._first_sample_index_after(self.resample_after_ns))

    @property
    def resample_after_ns(self):
        """
        Return the instant a new sample rate starts after, ns (see :meth:`set_publish_rate`).

        The last sample produced, or just before the current time when the state has moved on
        past it: never schedule into the past, the state is already at ``time_ns``.
        """
        return max(self._last_sample_ns, self._time_ns - 1)

    @staticmethod
    def _checked_rate(publish_rate):
        rate = Fraction(publish_rate)
        if not rate > 0:
            raise ValueError('publish_rate must be positive')
        return rate

    def set_torque_limits(self, max_torque=None, torque_timeout_ns=None):
        """Change the saturation (N m, 0 = none) and/or the timeout (ns, 0 = hold forever)."""
        if max_torque is not None:
            self._max_torque = float(max_torque)
        if torque_timeout_ns is not None:
            self._torque_timeout_ns = int(torque_timeout_ns)
        self._saturate()

    def set_torque_command(self, torque, inertial=False):
        """
        Hold ``torque`` (N m, 3 floats) from the next step on, in body or inertial axes.

        Raises ``ValueError`` for a non-finite or wrongly sized torque; the previous command
        then stays in force.
        """
        values = tuple(float(v) for v in torque)
        if len(values) != 3 or not all(math.isfinite(v) for v in values):
            raise ValueError(f'torque must be 3 finite numbers, got {values!r}')
        self._torque = values
        self._torque_inertial = bool(inertial)
        self._torque_received_ns = self._time_ns
        self._saturate()

    def clear_torque_command(self):
        """Apply zero torque from the next step."""
        self._torque = _ZERO
        self._torque_inertial = False
        self._torque_received_ns = 0
        self._saturate()

    def set_wheel_torque_command(self, torques):
        """
        Hold the motor torque commands (N m, one per wheel) from the next step on.

        Each is clipped to the wheel's ``max_torque`` and cut at its speed limit as it runs
        (see :mod:`attitude_sim.core.wheels`); held until the next command or :meth:`reset`.
        Raises ``ValueError`` without wheels, or for a wrong count or non-finite values (the
        previous command then stays).
        """
        wheels = self._spacecraft.wheels
        values = tuple(float(v) for v in torques)
        if wheels is None:
            raise ValueError('no reaction wheels are configured')
        if len(values) != wheels.size or not all(math.isfinite(v) for v in values):
            raise ValueError(f'wheel torques must be {wheels.size} finite numbers, got {values!r}')
        self._inputs.wheel_torques = values

    @property
    def wheel_torque_command(self):
        """Return the motor torque commands in force, N m, one per wheel, before saturation."""
        return self._inputs.wheel_torques

    def set_dipole_command(self, dipole):
        """
        Hold the magnetorquers' dipole command (A m^2, body axes) from the next step on.

        Clipped per axis to ``max_dipole``; the residual dipole is added. Returns the per-axis
        saturation flags. Raises ``ValueError`` without magnetorquers, or for a non-finite or
        wrongly sized dipole (the previous command then stays).
        """
        values = tuple(float(v) for v in dipole)
        if not self._spacecraft.has_magnetorquers:
            raise ValueError('no magnetorquers are configured (max_dipole)')
        if len(values) != 3 or not all(math.isfinite(v) for v in values):
            raise ValueError(f'dipole must be 3 finite numbers, got {values!r}')
        self._inputs.dipole, self._dipole_saturated = \
            self._spacecraft.magnetic.applied_dipole(values)
        return self._dipole_saturated

    def _saturate(self):
        limit = self._max_torque
        self._limited_torque = self._torque if limit <= 0.0 else tuple(
            min(limit, max(-limit, v)) for v in self._torque)

    def applied_torque(self):
        """``(torque, inertial)`` the next step will apply, after timeout and saturation."""
        timeout = self._torque_timeout_ns
        if timeout and self._time_ns - self._torque_received_ns > timeout:
            return _ZERO, False
        return self._limited_torque, self._torque_inertial

    # -- time --------------------------------------------------------------------------------
    def sample_time_ns(self, index):
        """Return the instant of sample ``index``, ``floor(index * 1e9 / publish_rate)`` ns."""
        rate = self._publish_rate  # a Fraction: its integers give the floor exactly, and fast
        return index * NANOSECONDS_PER_SECOND * rate.denominator // rate.numerator

    def _first_sample_index_after(self, time_ns):
        index = math.ceil(time_ns * self._publish_rate / NANOSECONDS_PER_SECOND)
        while self.sample_time_ns(index) <= time_ns:
            index += 1
        return index

    def _schedule_sample(self, index):
        # Cached: exact Fraction arithmetic is too slow to redo on every step.
        self._next_sample_index = index
        self._next_sample_ns = self.sample_time_ns(index)

    @property
    def next_sample_ns(self):
        """When the next sample falls due, ns of simulation time."""
        return self._next_sample_ns

    def advance(self, until_ns):
        """
        Integrate up to ``until_ns`` (not beyond) and return the samples produced, in order.

        The state only moves to grid points and sample instants, so ``time_ns`` may stay a
        little short of ``until_ns``. A sample due at the current time (t = 0 on the first call,
        or after a reset) is produced without stepping. Once :attr:`halted`, nothing moves and
        no samples come (the samples produced before the halt in this call are returned).
        """
        samples = []
        while self._halt_reason is None:
            sample_ns = self._next_sample_ns
            if sample_ns == self._time_ns:
                samples.append(self.sample())
                self._last_sample_ns = sample_ns
                self._schedule_sample(self._next_sample_index + 1)
                continue
            if sample_ns <= until_ns:
                self._integrate(sample_ns)
                continue
            last_grid_ns = until_ns - until_ns % self._step_ns
            if last_grid_ns > self._time_ns:
                self._integrate(last_grid_ns)
            break
        return samples

    def advance_to_next_sample(self):
        """Integrate to the next sample instant and return that sample (None once halted)."""
        samples = self.advance(self.next_sample_ns)
        return samples[-1] if samples else None

    def _integrate(self, end_ns):
        """Step along the grid to ``end_ns`` (a grid point, or a sample instant off it)."""
        step_ns = self._step_ns
        stable_square = self._stable_rate_square
        time_ns, state, steps = self._time_ns, self._state, self._steps_taken
        torque, inertial = self.applied_torque()
        inputs = self._inputs
        if inertial:
            inputs.torque, inputs.torque_inertial = _ZERO, torque
        else:
            inputs.torque = torque
        step = self._steppers[inertial].step
        # The command lapses for the steps that start after this (the timeout).
        expiry_ns = self._torque_received_ns + self._torque_timeout_ns \
            if self._torque_timeout_ns and torque is not _ZERO else end_ns
        rate_square = 0.0
        while time_ns < end_ns:
            if time_ns > expiry_ns:
                inputs.torque, inertial, expiry_ns = _ZERO, False, end_ns
                step = self._steppers[0].step
            target_ns = min(time_ns - time_ns % step_ns + step_ns, end_ns)
            new = step(time_ns / NANOSECONDS_PER_SECOND, state,
                       (target_ns - time_ns) / NANOSECONDS_PER_SECOND, inputs)
            wx, wy, wz = new[4:7]
            rate_square = wx * wx + wy * wy + wz * wz
            if not (rate_square <= stable_square and math.isfinite(sum(new))):
                self._halt('the step to t = %s' % _seconds_text(target_ns), new, time_ns)
                break
            state, time_ns, steps = new, target_ns, steps + 1
        self._time_ns, self._state, self._steps_taken = time_ns, state, steps
        self._last_stepper = self._steppers[inertial]
        self._accuracy_exceeded = rate_square > self._accurate_rate_square

    def _check(self, state, what):
        """Return whether ``state`` can be integrated further; else halt, saying why."""
        wx, wy, wz = state[4:7]
        rate_square = wx * wx + wy * wy + wz * wz
        if rate_square <= self._stable_rate_square and math.isfinite(sum(state)):
            self._accuracy_exceeded = rate_square > self._accurate_rate_square
            return True
        self._halt(what, state, self._time_ns)
        return False

    def _halt(self, what, state, kept_ns):
        """Halt: ``what`` (the initial state, a step) gave ``state``; keep the one at kept_ns."""
        wx, wy, wz = state[4:7]
        if not math.isfinite(sum(state)):
            problem = 'gave non-finite values %r' % (state,)
        else:
            problem = ('reached |w| = %.6g rad/s, beyond %.6g rad/s, the stability limit of %s '
                       'at %s (|w| dt <= %.3g)' % (
                           math.sqrt(wx * wx + wy * wy + wz * wz), self._limits.stable,
                           self._config.integrator, _seconds_text(self._step_ns),
                           INTEGRATORS[self._config.integrator].stability_limit))
        at = _seconds_text(kept_ns)
        self._halt_reason = ('halted at t = %s: %s %s; the state at t = %s is kept (reset to '
                             'start again)' % (at, what, problem, at))

    # -- outputs -----------------------------------------------------------------------------
    def sample(self):
        """Return the current state as a :class:`Sample` with its derived quantities."""
        state = self._state
        q = state[:4]
        # The kernel itself: the state's quaternion is non-zero from the start (refused in
        # __init__), finite (else halted: no sample) and unit after every step, which the
        # public function would check again (a third of a sample's own cost).
        yaw, pitch, roll, gimbal_lock = quaternion_euler_kernel(MATH, _SEQUENCE_321, *q)
        extra = self._spacecraft.outputs(self._time_ns / NANOSECONDS_PER_SECOND, state,
                                         self._inputs)
        if self._spacecraft.has_magnetorquers:
            extra['dipole_saturated'] = self._dipole_saturated
        return Sample(
            time_ns=self._time_ns,
            quaternion=q,
            body_rates=state[4:7],
            euler=Euler321(yaw, pitch, roll),
            gimbal_lock=gimbal_lock,
            angular_momentum=self._model.angular_momentum_inertial(state),
            kinetic_energy=self._model.kinetic_energy(state),
            quaternion_norm_error=self._last_stepper.norm_error,
            accuracy_exceeded=self._accuracy_exceeded,
            **extra,
        )
