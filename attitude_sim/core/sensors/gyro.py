# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Rate gyro: Farrenkopf noise (angle and rate random walk), bias, scale, misalignment, LSB, limit.

Model (per axis, gyro axes; the gyro's nominal axes are the body axes)
---------------------------------------------------------------------
The continuous model (Farrenkopf 1978) is ``w_meas(t) = G w(t) + b + beta(t) + eta_v(t)``,
``d beta / dt = eta_u(t)``, with independent white noises of two-sided densities
``E[eta_v(t) eta_v(s)] = sigma_v^2 delta(t - s)`` and ``E[eta_u(t) eta_u(s)] = sigma_u^2
delta(t - s)``:

- ``sigma_v`` = ``angle_random_walk``, ARW, rad/sqrt(s) (= rad/s/sqrt(Hz));
- ``sigma_u`` = ``rate_random_walk``, RRW, rad/s^(3/2) (= rad/s/sqrt(s));
- ``b`` = ``bias``, rad/s, constant;
- ``G = (I + diag(scale_factor_error)) (I + M)``, ``M`` = ``misalignment`` (3x3, row-major,
  dimensionless: small angles in rad; a rotation ``theta`` of the sensor triad gives
  ``M = R(theta)^T - I``, see :func:`misalignment_from_rotation_vector`).

Sample ``k`` at ``t_k`` (see :mod:`.schedule`) covers ``(t_(k-1), t_k]``, ``dt_k = (t_k -
t_(k-1)) * 1e-9`` s in exact integer ns (the interval before the first sample is one nominal
period, ``t_(-1) = floor(-1e9 / rate)``; across a change of rate it is the actual interval).
The output is the *average* of the measured rate over the interval (what a rate-integrating
gyro's angle increment divided by ``dt`` is), which the discrete Farrenkopf formulas give
exactly for the noise (Crassidis & Junkins, *Optimal Estimation of Dynamic Systems*)::

    beta_k = beta_(k-1) + sigma_u sqrt(dt_k) N_u,k                        beta_(-1) = 0
    y_k    = G wbar_k + b + (beta_(k-1) + beta_k) / 2 + s_k N_v,k [+ fault bias]
    s_k^2  = sigma_v^2 / dt_k + sigma_u^2 dt_k / 12
    wbar_k = (w(t_(k-1)) + w(t_k)) / 2

``wbar_k``, the true mean rate over the interval, is the trapezoid of the true rates the gyro was
given at both ends (exact for a rate linear in time, error ``-w'' dt^2 / 12``; at the first
sample, or after a reset, ``w(t_0)``). Taking the rate at ``t_k`` instead would add a bias-like
error ``w' dt / 2`` (1.8e-5 rad/s at 100 Hz for an angular acceleration of 3.6e-3 rad/s^2,
above a good gyro's bias stability) that an estimator integrating the samples cannot remove.

``N_u, N_v`` are independent N(0, 1) per axis. ``sigma_v^2 / dt`` is the variance of the mean of
``eta_v`` over the interval; ``sigma_u^2 dt / 12`` that of the mean of the random walk about the
mean of its end values (a Brownian bridge), independent of both ends and of every other interval,
so the two white terms add into one draw. A static gyro's Allan variance is then exactly
``AVAR(tau) = sigma_v^2 / tau + sigma_u^2 tau / 3`` at ``tau = m dt``: ARW is the Allan
deviation at tau = 1 s (slope -1/2), RRW the slope +1/2 line at ``tau = 3 s``.

Then, in this order: quantization to ``quantization`` rad/s (round half to even; 0: none) and
saturation to ``[-saturation, saturation]`` rad/s per axis (0: none). With every error zero the
output is ``wbar_k`` to the last bit (for a constant rate: the true rate itself).

Datasheet units and what is not modelled
----------------------------------------
ARW in deg/sqrt(h) times :data:`DEG_PER_SQRT_HOUR` is rad/sqrt(s); RRW in deg/h/sqrt(h) times
:data:`DEG_PER_HOUR_PER_SQRT_HOUR` is rad/s^(3/2). A datasheet's *bias instability* is the flat
(flicker, 1/f) floor of the Allan deviation; that process is not modelled. This model's Allan
deviation has its minimum ``sqrt(2 sigma_v sigma_u / sqrt(3))`` at ``tau = sqrt(3) sigma_v /
sigma_u``: choosing ``sigma_u`` to put it at the datasheet value matches the level, not the
shape. There is no turn-on bias draw (``b`` is given), no temperature model, no g-sensitivity.

Covariance reported (``sensor_msgs/Imu.angular_velocity_covariance``)
-------------------------------------------------------------------
``diag(s_k^2 + q^2 / 12)`` in (rad/s)^2, gyro axes, row-major 9 values: the per-sample
variance of the measurement error about ``G w + b + (beta_(k-1) + beta_k) / 2``: the white
terms at the output rate (including the bridge term) and uniform quantization noise (``q`` =
``quantization``; a good model when the noise spans several LSB). It *excludes* the bias ``b +
beta`` and the scale and misalignment errors: they are slowly varying or systematic, strongly
correlated from sample to sample, so as per-sample variance they would be averaged away by a
consumer that treats the covariance as white; the random walk's variance also grows without bound
and has no stationary value. An estimator models the bias as a state with ``sigma_u`` instead
(as :mod:`.estimator` does). Saturation is not in it.
"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations.dcm import quaternion_to_dcm
from attitude_sim.core.rotations.rotation_vector import rotation_vector_to_quaternion
from attitude_sim.core.sensors import base
from attitude_sim.core.sensors.base import number, vector
from attitude_sim.core.sensors.faults import NO_FAULT
import numpy as np

#: 1 deg/sqrt(h) in rad/sqrt(s): (pi / 180) / sqrt(3600 s).
DEG_PER_SQRT_HOUR = math.pi / 180.0 / 60.0
#: 1 deg/h/sqrt(h) in rad/s^(3/2): (pi / 180) / 3600 s / sqrt(3600 s).
DEG_PER_HOUR_PER_SQRT_HOUR = math.pi / 180.0 / 3600.0 / 60.0

_IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


class GyroMeasurement(NamedTuple):
    """
    One gyro output.

    Attributes
    ----------
    time_ns : int
        The sample instant, ns.
    angular_velocity : tuple of 3 float
        rad/s, gyro axes (nominally the body axes).
    covariance : tuple of 9 float
        (rad/s)^2, row-major, diagonal: see the module's *Covariance reported*.

    """

    time_ns: int
    angular_velocity: tuple
    covariance: tuple


def farrenkopf_white_variance(angle_random_walk, rate_random_walk, dt):
    """
    Return ``sigma_v^2 / dt + sigma_u^2 dt / 12``, (rad/s)^2: the white part of a sample.

    Parameters
    ----------
    angle_random_walk : float
        ``sigma_v``, rad/sqrt(s).
    rate_random_walk : float
        ``sigma_u``, rad/s^(3/2).
    dt : float
        The sample's interval, s (> 0).

    """
    return (angle_random_walk * angle_random_walk / dt
            + rate_random_walk * rate_random_walk * dt / 12.0)


def misalignment_from_rotation_vector(rotation_vector):
    """
    Return ``M = R(theta)^T - I`` (9 floats, row-major) for a rotation of the sensor triad.

    The triad turned by the rotation vector ``theta`` (rad, body axes) from the body axes reads a
    body vector ``w`` as ``R(theta)^T w = (I + M) w``.
    """
    c = quaternion_to_dcm(rotation_vector_to_quaternion(np.asarray(rotation_vector, float)))
    return tuple((c - np.eye(3)).ravel().tolist())


class Gyro(base.Sensor):
    """
    Three-axis rate gyro; see the module for the model, the formulas and the covariance.

    Parameters
    ----------
    name : str
        Default ``'gyro'``.
    rate_hz : float
        Output rate, Hz (default 100).
    noise_seed : int
        The run's seed.
    faults : iterable of Fault
        ``bias_step`` biases are rad/s, gyro axes.
    **parameters
        ``angle_random_walk`` (rad/sqrt(s)), ``rate_random_walk`` (rad/s^(3/2)), ``bias``
        (rad/s), ``scale_factor_error`` (1), ``misalignment`` (9, row-major), ``quantization``
        (rad/s), ``saturation`` (rad/s); see :attr:`PARAMETERS`.

    """

    KIND = 'gyro'
    DRAWS = 6
    PARAMETERS = (
        number('angle_random_walk', 0.0, 0.0, 1.0, 'rad/sqrt(s)',
               'ARW sigma_v: white rate noise density; rate noise 1-sigma = ARW / sqrt(dt)'),
        number('rate_random_walk', 0.0, 0.0, 1.0, 'rad/s^(3/2)',
               'RRW sigma_u: bias random walk, bias 1-sigma grows as RRW sqrt(t)'),
        vector('bias', (0.0, 0.0, 0.0), -10.0, 10.0, 'rad/s', 'constant bias, gyro axes'),
        vector('scale_factor_error', (0.0, 0.0, 0.0), -0.5, 0.5, '1',
               'per axis; 1e-4 = 100 ppm; G = (I + diag(s)) (I + M)'),
        base.matrix('misalignment', 0.5, '1 (small angles, rad)',
                    'M, 3x3 row-major; G = (I + diag(s)) (I + M)'),
        number('quantization', 0.0, 0.0, 1.0, 'rad/s', 'output LSB; 0: none'),
        number('saturation', 0.0, 0.0, 1000.0, 'rad/s', 'largest |rate| per axis; 0: none'),
    )

    def __init__(self, name='gyro', rate_hz=100.0, noise_seed=0, faults=(), **parameters):
        super().__init__(name, rate_hz, noise_seed, faults, **parameters)

    def _derive(self, p):
        sx, sy, sz = p['scale_factor_error']
        m = p['misalignment']
        scaled = (1.0 + sx, 1.0 + sy, 1.0 + sz)
        # G = (I + S)(I + M), row i scaled by 1 + s_i.
        g = tuple(scaled[i // 3] * ((1.0 if i % 4 == 0 else 0.0) + m[i]) for i in range(9))
        return {'_sigma_v': p['angle_random_walk'], '_sigma_u': p['rate_random_walk'],
                '_bias': p['bias'], '_g': None if g == _IDENTITY else g,
                '_lsb': p['quantization'], '_limit': p['saturation'], '_interval_ns': None}

    def _reset_model(self):
        self._walk = (0.0, 0.0, 0.0)
        self._previous_rates = None
        self._previous_ns = self._grid.instant_ns(-1)
        self._interval_ns = None

    @property
    def true_bias(self):
        """``b + beta_k`` at the last instant, rad/s, gyro axes (truth; without fault biases)."""
        return tuple(b + w for b, w in zip(self._bias, self._walk))

    def _interval(self, interval_ns):
        """Cache the standard deviations and the covariance of an interval of ``interval_ns``."""
        dt = interval_ns * 1e-9
        white = farrenkopf_white_variance(self._sigma_v, self._sigma_u, dt)
        variance = white + self._lsb * self._lsb / 12.0
        self._interval_ns = interval_ns
        self._white_std = math.sqrt(white)
        self._step_std = self._sigma_u * math.sqrt(dt)
        self._covariance = (variance, 0.0, 0.0, 0.0, variance, 0.0, 0.0, 0.0, variance)

    def observe(self, truth):
        """Take the measurement due at ``truth.time_ns`` (uses ``truth.body_rates``)."""
        return self.measure(truth.time_ns, truth.body_rates)

    def measure(self, time_ns, body_rates):
        """
        Measure at the due instant ``time_ns``.

        Parameters
        ----------
        time_ns : int
            Must be :attr:`next_time_ns`.
        body_rates : sequence of 3 float
            True ``w`` at ``time_ns``, rad/s, body axes (averaged with the previous sample's:
            see the module).

        Returns
        -------
        GyroMeasurement or None
            None when a fault suppresses the output (see :attr:`status`).

        """
        nvx, nvy, nvz, nux, nuy, nuz = self._begin(time_ns)
        interval_ns = time_ns - self._previous_ns
        if interval_ns != self._interval_ns:
            self._interval(interval_ns)
        self._previous_ns = time_ns
        step, white = self._step_std, self._white_std
        bx, by, bz = self._bias
        px, py, pz = self._walk
        qx, qy, qz = px + step * nux, py + step * nuy, pz + step * nuz
        self._walk = (qx, qy, qz)
        ex = bx + 0.5 * (px + qx) + white * nvx
        ey = by + 0.5 * (py + qy) + white * nvy
        ez = bz + 0.5 * (pz + qz) + white * nvz
        if self._state.bias is not None:
            ex, ey, ez = self._fault_biased(ex, ey, ez)
        wx, wy, wz = body_rates
        px, py, pz = self._previous_rates or body_rates
        self._previous_rates = (wx, wy, wz)
        wx, wy, wz = 0.5 * (px + wx), 0.5 * (py + wy), 0.5 * (pz + wz)
        g = self._g
        if g is not None:
            wx, wy, wz = (g[0] * wx + g[1] * wy + g[2] * wz, g[3] * wx + g[4] * wy + g[5] * wz,
                          g[6] * wx + g[7] * wy + g[8] * wz)
        # An error of exactly zero leaves the truth as it is (w + 0.0 would turn -0.0 into 0.0).
        if ex:
            wx += ex
        if ey:
            wy += ey
        if ez:
            wz += ez
        lsb, limit = self._lsb, self._limit
        if lsb:
            wx, wy, wz = lsb * round(wx / lsb), lsb * round(wy / lsb), lsb * round(wz / lsb)
        if limit:
            wx = -limit if wx < -limit else limit if wx > limit else wx
            wy = -limit if wy < -limit else limit if wy > limit else wy
            wz = -limit if wz < -limit else limit if wz > limit else wz
        rates = (wx, wy, wz)
        rates = self._finish(rates)
        if rates is None:
            return None
        return GyroMeasurement(time_ns, rates, self._covariance)

    def measure_batch(self, body_rates):
        """
        Take the next ``N`` samples at once (vectorised), for long offline records.

        The same formulas, operations and random sets as ``N`` calls of :meth:`measure` (the
        results agree to the last bit; a test holds this); no fault may act on the span.

        Parameters
        ----------
        body_rates : array_like, shape (N, 3)
            True rates at the next ``N`` instants, rad/s, body axes.

        Returns
        -------
        time_ns : list of int
            The ``N`` instants.
        angular_velocity : numpy.ndarray, shape (N, 3)
            rad/s, gyro axes.
        variance : numpy.ndarray, shape (N,)
            The diagonal of each sample's reported covariance, (rad/s)^2.

        """
        rates = np.asarray(body_rates, dtype=float)
        if rates.ndim != 2 or rates.shape[1] != 3:
            raise ValueError(f'body_rates must have shape (N, 3); got {rates.shape}')
        count = rates.shape[0]
        times = self._grid.instants_ns(count)
        if any(f.start_ns <= times[-1] and (f.end_ns is None or f.end_ns > times[0])
               for f in self._faults):
            raise ValueError(f"gyro '{self._name}': measure_batch does not apply faults, and "
                             'one acts within the batch; use measure')
        intervals = np.array([b - a for a, b in zip([self._previous_ns] + times, times)])
        unique, inverse = np.unique(intervals, return_inverse=True)
        white = np.empty(unique.size)
        step = np.empty(unique.size)
        variance = np.empty(unique.size)
        for index, interval_ns in enumerate(unique.tolist()):
            self._interval(interval_ns)
            white[index], step[index] = self._white_std, self._step_std
            variance[index] = self._covariance[0]
        white, step, variance = white[inverse], step[inverse], variance[inverse]
        normals = self._stream.take(count)
        walk = np.empty((count + 1, 3))
        walk[0] = self._walk
        walk[1:] = step[:, None] * normals[:, 3:]
        np.cumsum(walk, axis=0, out=walk)  # sequential sums: the same as beta += step N
        errors = np.asarray(self._bias) + 0.5 * (walk[:-1] + walk[1:]) + white[:, None] * \
            normals[:, :3]
        ends = np.concatenate((np.array([self._previous_rates or rates[0]]), rates))
        self._previous_rates = tuple(rates[-1].tolist())
        rates = 0.5 * (ends[:-1] + ends[1:])
        g = self._g
        if g is not None:
            wx, wy, wz = rates.T
            rates = np.stack([g[3 * i] * wx + g[3 * i + 1] * wy + g[3 * i + 2] * wz
                              for i in range(3)], axis=1)
        out = np.where(errors != 0.0, rates + errors, rates)
        if self._lsb:
            out = self._lsb * np.round(out / self._lsb)
        if self._limit:
            out = np.clip(out, -self._limit, self._limit)
        self._walk = tuple(walk[-1].tolist())
        self._previous_ns = times[-1]
        self._grid.advance(count)
        self._state = NO_FAULT
        self._stream_tail(out[-1], count)
        return times, out, variance

    def _stream_tail(self, last, count):
        """Book ``count`` fault-free outputs ending with ``last`` (as :meth:`_finish` would)."""
        self._samples += count
        self._outputs += count
        self._condition = 'ok'
        self._last_value = tuple(last.tolist())
        self._last_value_ns = self._grid.last_ns


__all__ = ['DEG_PER_HOUR_PER_SQRT_HOUR', 'DEG_PER_SQRT_HOUR', 'Gyro', 'GyroMeasurement',
           'farrenkopf_white_variance', 'misalignment_from_rotation_vector']
