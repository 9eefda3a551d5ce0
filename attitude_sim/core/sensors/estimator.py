# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A multiplicative extended Kalman filter: gyro propagation, attitude updates, gyro bias.

For a demo controller to run on sensor data instead of the true state. It is the standard MEKF
with a body-referenced attitude error (Lefferts, Markley & Shuster 1982; Crassidis & Junkins,
*Optimal Estimation of Dynamic Systems*, ch. 7), matched to the gyro model of :mod:`.gyro`.

State and errors
----------------
- Estimate: ``q`` (``x, y, z, w``, body in inertial, as the plant's) and the gyro bias ``beta``
  (rad/s, gyro axes = body axes; the gyro's ``bias`` plus its random walk).
- Error state ``x = (dtheta, dbeta)``: ``q_true = q (x) exp(dtheta / 2)`` with ``dtheta`` in
  rad, body axes; ``beta_true = beta + dbeta``; covariance ``P`` (6x6, rad^2, rad^2/s, rad^2/s^2).

Propagation (:meth:`AttitudeEstimator.propagate`, one call per gyro sample)
--------------------------------------------------------------------------
A gyro sample at ``t_k`` averages the rate over ``(t_(k-1), t_k]``, so it carries the estimate
from the filter's time to ``t_k`` with ``w = w_meas - beta`` held constant:
``q <- q (x) exp(w dt / 2)`` and ``P <- Phi P Phi^T + Q`` with the exact transition of
``d dtheta/dt = -[w x] dtheta - dbeta``, ``theta = |w| dt``::

    Phi_11 = I - [w x] sin(theta)/|w| + [w x]^2 (1 - cos(theta))/|w|^2
    Phi_12 = [w x] (1 - cos(theta))/|w|^2 - I dt - [w x]^2 (theta - sin(theta))/|w|^3
    Phi_21 = 0, Phi_22 = I
    Q = [[(sigma_v^2 dt + sigma_u^2 dt^3 / 3) I, -(sigma_u^2 dt^2 / 2) I],
         [-(sigma_u^2 dt^2 / 2) I,               sigma_u^2 dt I]]

(series in ``theta`` below 1e-4 rad).

Update (:meth:`AttitudeEstimator.update`, one call per attitude measurement)
----------------------------------------------------------------------------
An attitude measurement ``q_m`` of the body with covariance ``R`` (rad^2, body axes, of
``q_m = q_true (x) exp(v / 2)``: what :meth:`~.star_tracker.StarTracker.body_attitude` gives):
residual ``z`` = rotation vector of ``conj(q) (x) q_m``, ``H = [I 0]``,
``K = P H^T (H P H^T + R)^-1``, ``x = K z``, Joseph form ``P <- (I - K H) P (I - K H)^T +
K R K^T``, then the reset ``q <- q (x) exp(dtheta / 2)``, ``beta <- beta + dbeta``. A measurement
later than the filter's time first propagates with the last gyro rate held.

Tuning
------
``Q`` from the gyro's ``angle_random_walk`` and ``rate_random_walk`` (:meth:`for_gyro` takes
them from a :class:`~.gyro.Gyro`: the filter is then matched to the simulated gyro, whose scale
and misalignment errors it does not model), ``R`` from each measurement's own covariance. The
first measurement initialises ``q`` (attitude covariance ``R``) unless ``initial_quaternion`` is
given; the bias starts at ``initial_bias`` with ``initial_bias_std`` (rad/s, per axis, default
1e-3 = 0.057 deg/s: make it cover the gyro's bias).
"""

import math

from attitude_sim.core.rotations import quaternion_to_rotation_vector
from attitude_sim.core.sensors.base import compose, rotation_vector_quaternion
import numpy as np

_SERIES_ANGLE = 1e-4
_EYE3 = np.eye(3)
_EYE6 = np.eye(6)
_DIAGONAL = np.arange(3)


def _skew(x, y, z):
    return np.array(((0.0, -z, y), (z, 0.0, -x), (-y, x, 0.0)))


class AttitudeEstimator:
    """
    MEKF for attitude and gyro bias; see the module for the equations and the tuning.

    Parameters
    ----------
    angle_random_walk : float
        Gyro ``sigma_v``, rad/sqrt(s).
    rate_random_walk : float
        Gyro ``sigma_u``, rad/s^(3/2).
    initial_bias : sequence of 3 float
        rad/s.
    initial_bias_std : float
        1-sigma of the initial bias error per axis, rad/s (> 0).
    initial_quaternion : sequence of 4 float, optional
        ``q`` to start from (else the first measurement).
    initial_attitude_std : float
        1-sigma of ``initial_quaternion``'s error per axis, rad (used only with it).

    """

    def __init__(self, angle_random_walk, rate_random_walk, initial_bias=(0.0, 0.0, 0.0),
                 initial_bias_std=1e-3, initial_quaternion=None, initial_attitude_std=0.1):
        values = (angle_random_walk, rate_random_walk, initial_bias_std, initial_attitude_std)
        if not all(math.isfinite(v) and v >= 0.0 for v in values) or not initial_bias_std > 0:
            raise ValueError('noise levels and standard deviations must be finite and >= 0 '
                             '(initial_bias_std > 0)')
        self._sigma_v2 = float(angle_random_walk) ** 2
        self._sigma_u2 = float(rate_random_walk) ** 2
        self._bias = tuple(float(v) for v in initial_bias)
        self._covariance = np.zeros((6, 6))
        self._covariance[3:, 3:] = np.eye(3) * float(initial_bias_std) ** 2
        self._quaternion = None
        if initial_quaternion is not None:
            q = np.asarray(initial_quaternion, dtype=float)
            self._quaternion = tuple((q / np.linalg.norm(q)).tolist())
            self._covariance[:3, :3] = np.eye(3) * float(initial_attitude_std) ** 2
        self._time_ns = None
        self._rate = (0.0, 0.0, 0.0)

    @classmethod
    def for_gyro(cls, gyro, **options):
        """Return a filter tuned to ``gyro``'s noise (its current parameters); see the class."""
        parameters = gyro.parameters
        return cls(parameters['angle_random_walk'], parameters['rate_random_walk'], **options)

    @property
    def initialized(self):
        """Say whether an attitude estimate exists."""
        return self._quaternion is not None

    @property
    def time_ns(self):
        """Return the time of the estimate, ns (None before the first input)."""
        return self._time_ns

    @property
    def quaternion(self):
        """``q`` (x, y, z, w), body in inertial (None until initialised)."""
        return self._quaternion

    @property
    def bias(self):
        """Return the gyro bias estimate, rad/s, gyro axes."""
        return self._bias

    @property
    def covariance(self):
        """Return ``P`` (6x6 copy): attitude error (rad, body axes) then bias error (rad/s)."""
        return self._covariance.copy()

    @property
    def attitude_std(self):
        """Return the 1-sigma attitude error per body axis, rad."""
        return tuple(np.sqrt(np.diag(self._covariance)[:3]).tolist())

    @property
    def bias_std(self):
        """Return the 1-sigma bias error per axis, rad/s."""
        return tuple(np.sqrt(np.diag(self._covariance)[3:]).tolist())

    def _advance(self, time_ns):
        if self._time_ns is not None and time_ns < self._time_ns:
            raise ValueError(f'input at {time_ns} ns is older than the estimate '
                             f'({self._time_ns} ns)')
        dt = 0.0 if self._time_ns is None else (time_ns - self._time_ns) * 1e-9
        self._time_ns = time_ns
        if dt > 0.0 and self._quaternion is not None:
            self._propagate(dt)

    def _propagate(self, dt):
        wx, wy, wz = (r - b for r, b in zip(self._rate, self._bias))
        self._quaternion = compose(self._quaternion,
                                   rotation_vector_quaternion(wx * dt, wy * dt, wz * dt))
        rate = math.sqrt(wx * wx + wy * wy + wz * wz)
        theta = rate * dt
        if theta < _SERIES_ANGLE:
            t2 = theta * theta
            a, b = dt * (1.0 - t2 / 6.0), dt * dt * 0.5 * (1.0 - t2 / 12.0)
            d = dt ** 3 / 6.0 * (1.0 - t2 / 20.0)
        else:
            sine, cosine = math.sin(theta), math.cos(theta)
            a, b = sine / rate, (1.0 - cosine) / rate ** 2
            d = (theta - sine) / rate ** 3
        skew = _skew(wx, wy, wz)
        skew2 = skew @ skew
        phi = _EYE6.copy()
        phi[:3, :3] += b * skew2 - a * skew
        phi[:3, 3:] = b * skew - d * skew2 - dt * _EYE3
        sv2, su2 = self._sigma_v2, self._sigma_u2
        p = phi @ self._covariance @ phi.T
        # + Q: diagonal blocks times I, so only the diagonals of the four blocks change.
        diagonal = _DIAGONAL
        p[diagonal, diagonal] += sv2 * dt + su2 * dt ** 3 / 3.0
        p[diagonal, diagonal + 3] -= su2 * dt * dt / 2.0
        p[diagonal + 3, diagonal] -= su2 * dt * dt / 2.0
        p[diagonal + 3, diagonal + 3] += su2 * dt
        self._covariance = p

    def propagate(self, time_ns, angular_velocity):
        """
        Carry the estimate to ``time_ns`` with the gyro sample taken there.

        Parameters
        ----------
        time_ns : int
            The gyro sample's instant, ns (not older than the estimate).
        angular_velocity : sequence of 3 float
            Measured rate, rad/s, gyro axes (its average over the interval ending at
            ``time_ns``).

        """
        self._rate = tuple(float(v) for v in angular_velocity)
        self._advance(time_ns)

    def update(self, time_ns, quaternion, covariance):
        """
        Correct the estimate with an attitude measurement of the body.

        Parameters
        ----------
        time_ns : int
            The measurement's instant, ns (not older than the estimate).
        quaternion : sequence of 4 float
            Measured ``q_IB``.
        covariance : array_like, shape (3, 3) or (9,)
            rad^2, body axes (see the module).

        """
        self._advance(time_ns)
        r = np.asarray(covariance, dtype=float).reshape(3, 3)
        measured = tuple(float(v) for v in quaternion)
        if self._quaternion is None:
            self._quaternion = measured
            self._covariance[:3, :3] = r
            return
        x, y, z, w = self._quaternion
        residual = quaternion_to_rotation_vector(np.array(compose((-x, -y, -z, w), measured)))
        p = self._covariance
        gain = np.linalg.solve(p[:3, :3] + r, p[:3, :]).T  # P H^T S^-1 (S, P symmetric)
        correction = gain @ residual
        keep = _EYE6.copy()
        keep[:, :3] -= gain
        self._covariance = keep @ p @ keep.T + gain @ r @ gain.T
        self._quaternion = compose(self._quaternion, rotation_vector_quaternion(
            *correction[:3].tolist()))
        norm = math.hypot(*self._quaternion)
        self._quaternion = tuple(v / norm for v in self._quaternion)
        self._bias = tuple(b + c for b, c in zip(self._bias, correction[3:].tolist()))


__all__ = ['AttitudeEstimator']
