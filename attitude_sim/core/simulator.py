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
"""

from dataclasses import dataclass
from fractions import Fraction
import math

from attitude_sim.core.integrators import make_stepper
from attitude_sim.core.rotations import quaternion_rotate_vector, quaternion_to_euler

NANOSECONDS_PER_SECOND = 1_000_000_000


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

    """

    inertia: object
    initial_quaternion: tuple
    initial_body_rates: tuple
    integration_step_ns: int
    integrator: str
    publish_rate: float
    torque_timeout_ns: int = 0
    max_torque: float = 0.0


@dataclass(frozen=True)
class Sample:
    """
    One published state and the quantities derived from it.

    ``euler_321`` is ``(roll, pitch, yaw)`` in rad (the topic order x, y, z); ``gimbal_lock``
    says the pitch is at +-90 deg, where roll is reported as 0 and yaw carries the rotation.
    """

    time_ns: int
    quaternion: tuple
    body_rates: tuple
    euler_321: tuple
    gimbal_lock: bool
    angular_momentum: tuple
    kinetic_energy: float
    quaternion_norm_error: float  # | |q| - 1 | the last step left before renormalisation


class AttitudeSimulator:
    """Fixed-step rigid-body attitude simulation with sample scheduling in integer time."""

    def __init__(self, config):
        self._config = config
        self._stepper = make_stepper(config.integrator, config.inertia)
        self._inertia_rows = tuple(tuple(float(v) for v in row) for row in config.inertia.tensor)
        self._step_ns = int(config.integration_step_ns)
        if self._step_ns <= 0:
            raise ValueError('integration_step_ns must be a positive integer')
        self._torque_timeout_ns = int(config.torque_timeout_ns)
        self._max_torque = float(config.max_torque)
        self._publish_rate = self._checked_rate(config.publish_rate)
        self.reset()

    # -- state -----------------------------------------------------------------------------
    def reset(self):
        """Return to the initial state at t = 0 and forget the torque command."""
        self._state = tuple(float(v) for v in self._config.initial_quaternion) + \
            tuple(float(v) for v in self._config.initial_body_rates)
        self._time_ns = 0
        self._steps_taken = 0
        self._last_sample_ns = -1
        self._schedule_sample(0)
        self.clear_torque_command()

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
        """``(qx, qy, qz, qw, wx, wy, wz)`` as plain floats."""
        return self._state

    @property
    def integration_step_ns(self):
        """Return the fixed step, ns."""
        return self._step_ns

    # -- run-time settings -------------------------------------------------------------------
    def set_publish_rate(self, publish_rate):
        """
        Sample at ``publish_rate`` Hz of simulation time from now on.

        Sample instants stay multiples of the new period counted from t = 0; the next one is
        the first at or after the current time that has not been produced yet.
        """
        self._publish_rate = self._checked_rate(publish_rate)
        # Never schedule into the past: the state is already at time_ns.
        self._schedule_sample(self._first_sample_index_after(
            max(self._last_sample_ns, self._time_ns - 1)))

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

    def clear_torque_command(self):
        """Apply zero torque from the next step."""
        self._torque = (0.0, 0.0, 0.0)
        self._torque_inertial = False
        self._torque_received_ns = 0

    def applied_torque(self):
        """``(torque, inertial)`` the next step will apply, after timeout and saturation."""
        timeout = self._torque_timeout_ns
        if timeout and self._time_ns - self._torque_received_ns > timeout:
            return (0.0, 0.0, 0.0), False
        limit = self._max_torque
        if limit > 0.0:
            return tuple(min(limit, max(-limit, v)) for v in self._torque), self._torque_inertial
        return self._torque, self._torque_inertial

    # -- time --------------------------------------------------------------------------------
    def sample_time_ns(self, index):
        """Return the instant of sample ``index``, ``floor(index * 1e9 / publish_rate)`` ns."""
        return math.floor(index * NANOSECONDS_PER_SECOND / self._publish_rate)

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
        or after a reset) is produced without stepping.
        """
        samples = []
        step_ns = self._step_ns
        while True:
            sample_ns = self._next_sample_ns
            if sample_ns == self._time_ns:
                samples.append(self.sample())
                self._last_sample_ns = sample_ns
                self._schedule_sample(self._next_sample_index + 1)
                continue
            target_ns = min((self._time_ns // step_ns + 1) * step_ns, sample_ns)
            if target_ns > until_ns:
                return samples
            self._step_to(target_ns)

    def advance_to_next_sample(self):
        """Integrate to the next sample instant and return that sample."""
        samples = self.advance(self.next_sample_ns)
        return samples[-1]

    def _step_to(self, target_ns):
        torque, inertial = self.applied_torque()
        dt = (target_ns - self._time_ns) / NANOSECONDS_PER_SECOND
        self._state = self._stepper.step(self._state, dt, torque, inertial)
        self._time_ns = target_ns
        self._steps_taken += 1

    # -- outputs -----------------------------------------------------------------------------
    def sample(self):
        """Return the current state as a :class:`Sample` with its derived quantities."""
        state = self._state
        q, omega = state[:4], state[4:]
        (yaw, pitch, roll), gimbal_lock = quaternion_to_euler(q, '321', return_singular=True)
        # H_B = I w and T = w . H_B / 2 on floats: numpy would cost more than the sample.
        wx, wy, wz = omega
        body_momentum = tuple(a * wx + b * wy + c * wz for a, b, c in self._inertia_rows)
        return Sample(
            time_ns=self._time_ns,
            quaternion=q,
            body_rates=omega,
            euler_321=(float(roll), float(pitch), float(yaw)),
            gimbal_lock=bool(gimbal_lock),
            angular_momentum=tuple(quaternion_rotate_vector(q, body_momentum).tolist()),
            kinetic_energy=0.5 * (wx * body_momentum[0] + wy * body_momentum[1] +
                                  wz * body_momentum[2]),
            quaternion_norm_error=self._stepper.norm_error,
        )
