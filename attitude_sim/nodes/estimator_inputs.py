# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_estimator's inputs in stamp order: the rule that makes its outputs arrival-order free.

No ROS here: :mod:`attitude_sim.nodes.attitude_estimator` is the ROS shell around
:class:`OrderedEstimator`, and the tests drive the class directly. The inputs are gyro samples
``(time_ns, rate)`` (rad/s, gyro axes = body axes) and star tracker measurements ``(time_ns,
quaternion, covariance)`` (the tracker frame's orientation in the inertial frame, ``x, y, z,
w``, and the covariance of its error, rad^2, tracker axes); the filter is the core
:class:`~attitude_sim.core.sensors.AttitudeEstimator` (MEKF), fed the body attitude
:meth:`~attitude_sim.core.sensors.StarTracker.body_attitude` gives with the mounting ``q_BS``.

The ordering rule
-----------------
Measurements are processed in stamp order; the filter's time is the stamp of the last gyro
sample processed.

- A gyro sample stamped ``t_k`` (later than the previous one) first applies the tracker
  measurements held with stamps before ``t_k``, in stamp order, each at its own stamp (the
  filter is carried there with this sample's rate: the sample is the average rate over the
  whole interval ending at ``t_k``); then carries the filter to ``t_k``, takes the estimate for
  ``t_k`` (what the node publishes: attitude, and the rate minus the estimated bias), and only
  then applies the tracker measurements held with the stamp ``t_k``.
- A tracker measurement stamped after the filter's time (or before any gyro sample) is held
  until that gyro sample has been processed; one stamped at the filter's time is applied at
  once; one stamped before it (it arrived after the filter moved past it) is dropped and
  counted (``tracker_stale``).

So the estimate for ``t_k`` uses the tracker measurements stamped before ``t_k`` only, and the
published estimates do not depend on how the two topics interleave, provided each tracker
measurement arrives before the gyro sample following its stamp (in attitude_node's lockstep it
always does: that sample is published only after the answer to ``t_k``). The filter is
initialised by the first tracker measurement applied (or by an ``initial_quaternion``); until
then a gyro sample only moves the filter's time and no estimate is taken.

Repeats and resets
------------------
Each topic has one publisher and arrives in order. A stamp equal to the previous one on the same
topic is a repeat: dropped and counted (``gyro_stale``, ``tracker_stale``). A stamp *before* the
previous one on the same topic means the stamps went back (the plant's reset goes back to
t = 0): the filter restarts uninitialised, held measurements are forgotten, the event is
reported once through ``on_event('reset', text)`` and the input is the first of the new run.
:meth:`OrderedEstimator.reset` restarts the same way on request.
"""

import bisect
import math
from typing import NamedTuple

from attitude_sim.core.sensors import StarTracker, StarTrackerMeasurement
import numpy as np

#: Tracker measurements held at most (waiting for a gyro sample); beyond, the oldest is dropped.
MAX_HELD = 1000
#: Relative asymmetry of a covariance accepted (float32 round trips, printed matrices).
SYMMETRY_TOLERANCE = 1e-6
COUNTS = ('gyro_used', 'gyro_stale', 'gyro_dropped', 'tracker_used', 'tracker_stale',
          'tracker_dropped', 'estimates', 'resets')


class Estimate(NamedTuple):
    """
    The estimate taken for one gyro sample.

    Attributes
    ----------
    time_ns : int
        The gyro sample's stamp, ns.
    quaternion : tuple of 4 float
        ``q_IB`` (x, y, z, w), body in inertial, unit.
    body_rates : tuple of 3 float
        The gyro's rate minus the estimated bias, rad/s, body axes.
    bias : tuple of 3 float
        The estimated gyro bias, rad/s, gyro axes.

    """

    time_ns: int
    quaternion: tuple
    body_rates: tuple
    bias: tuple


def checked_rate(values):
    """Return 3 finite rates (rad/s) as floats, or raise ValueError with the reason."""
    rate = tuple(float(v) for v in values)
    if len(rate) != 3 or not all(math.isfinite(v) for v in rate):
        raise ValueError(f'angular velocity {rate} is not 3 finite numbers')
    return rate


def checked_attitude(quaternion, covariance):
    """
    Return ``(unit quaternion, covariance 9-tuple)`` of a tracker output, or raise ValueError.

    The quaternion must be finite and non-zero (it is normalised); the covariance 9 finite
    numbers, row-major, symmetric and positive definite (a perfect tracker's zero matrix is
    refused: the filter would trust it without limit).
    """
    q = tuple(float(v) for v in quaternion)
    if len(q) != 4 or not all(math.isfinite(v) for v in q):
        raise ValueError(f'quaternion {q} is not 4 finite numbers')
    norm = math.hypot(*q)
    if not norm > 0.0:
        raise ValueError('the zero quaternion is not a rotation')
    p = np.array([float(v) for v in covariance])
    if p.size != 9 or not np.all(np.isfinite(p)):
        raise ValueError('orientation covariance is not 9 finite numbers')
    p = p.reshape(3, 3)
    if np.max(np.abs(p - p.T)) > SYMMETRY_TOLERANCE * np.max(np.abs(p)):
        raise ValueError('orientation covariance is not symmetric')
    p = 0.5 * (p + p.T)
    try:
        np.linalg.cholesky(p)
    except np.linalg.LinAlgError:
        raise ValueError('orientation covariance is not positive definite') from None
    return tuple(v / norm for v in q), tuple(p.ravel().tolist())


class OrderedEstimator:
    """
    The MEKF fed in stamp order (see the module for the rule); counts what it used and dropped.

    Parameters
    ----------
    make_filter : callable
        ``make_filter()`` returns a new :class:`~attitude_sim.core.sensors.AttitudeEstimator`:
        at the start and at every restart (so it can read parameters changed since).
    mounting_quaternion : sequence of 4 float
        The tracker's ``q_BS`` (x, y, z, w; ``v_B = R(q_BS) v_S``), unit.
    on_event : callable, optional
        ``on_event(kind, text)`` for ``'reset'`` (once per restart), ``'stale'`` and
        ``'dropped'`` (each input not used).

    Attributes
    ----------
    counts : dict
        :data:`COUNTS` -> int, since construction (restarts do not clear them).

    """

    def __init__(self, make_filter, mounting_quaternion, on_event=None):
        self._make_filter = make_filter
        # The core model holds the mounting geometry (body_attitude); it measures nothing here.
        self._tracker = StarTracker(mounting_quaternion=tuple(mounting_quaternion))
        self._on_event = on_event or (lambda kind, text: None)
        self.counts = dict.fromkeys(COUNTS, 0)
        self._start()

    def _start(self):
        self._filter = self._make_filter()
        self._gyro_ns = None  # the filter's time: the last gyro stamp processed
        self._tracker_ns = None  # the last tracker stamp received
        self._held_stamps = []  # sorted; _held[i] has stamp _held_stamps[i]
        self._held = []

    @property
    def estimator(self):
        """Return the core filter (its estimate, covariance and time)."""
        return self._filter

    @property
    def held(self):
        """Return how many tracker measurements wait for their gyro sample."""
        return len(self._held)

    def reset(self, reason):
        """Restart the filter uninitialised (as at construction), forgetting held inputs."""
        self.counts['resets'] += 1
        self._start()
        self._on_event('reset', f'filter restarted ({reason}); waiting for a star tracker '
                       'measurement' if not self._filter.initialized else
                       f'filter restarted ({reason}) from its initial_quaternion')

    def drop(self, sensor, reason):
        """Count a bad ``'gyro'`` or ``'tracker'`` input (checked by the caller) as dropped."""
        self.counts[f'{sensor}_dropped'] += 1
        self._on_event('dropped', f'{sensor} input dropped: {reason}')

    def gyro(self, time_ns, rate):
        """
        Process a gyro sample; return its :class:`Estimate`, or None (uninitialised, repeat).

        ``rate``: 3 finite floats, rad/s, gyro axes (see :func:`checked_rate`).
        """
        if self._gyro_ns is not None and time_ns <= self._gyro_ns:
            if time_ns == self._gyro_ns:
                self.counts['gyro_stale'] += 1
                self._on_event('stale', f'gyro sample at {time_ns * 1e-9:.9f} s repeated; '
                               'dropped')
                return None
            self.reset(f'gyro stamps went back from {self._gyro_ns * 1e-9:.9f} s to '
                       f'{time_ns * 1e-9:.9f} s')
        self.counts['gyro_used'] += 1
        earlier = bisect.bisect_left(self._held_stamps, time_ns)
        for stamp_ns, measurement in self._take_held(earlier):
            self._filter.propagate(stamp_ns, rate)
            self._apply(measurement)
        self._filter.propagate(time_ns, rate)
        self._gyro_ns = time_ns
        estimate = None
        if self._filter.initialized:
            bias = self._filter.bias
            estimate = Estimate(time_ns, self._filter.quaternion,
                                tuple(r - b for r, b in zip(rate, bias)), bias)
            self.counts['estimates'] += 1
        at = bisect.bisect_right(self._held_stamps, time_ns)
        for _, measurement in self._take_held(at):
            self._apply(measurement)
        return estimate

    def tracker(self, time_ns, quaternion, covariance):
        """
        Process a tracker measurement: apply it, hold it or drop it (see the module).

        ``quaternion``, ``covariance``: as :func:`checked_attitude` returns them (tracker
        frame).
        """
        if self._tracker_ns is not None and time_ns <= self._tracker_ns:
            if time_ns == self._tracker_ns:
                self.counts['tracker_stale'] += 1
                self._on_event('stale', f'star tracker measurement at {time_ns * 1e-9:.9f} s '
                               'repeated; dropped')
                return
            self.reset(f'star tracker stamps went back from {self._tracker_ns * 1e-9:.9f} s to '
                       f'{time_ns * 1e-9:.9f} s')
        self._tracker_ns = time_ns
        measurement = StarTrackerMeasurement(time_ns, quaternion, covariance)
        if self._gyro_ns is None or time_ns > self._gyro_ns:
            index = bisect.bisect_right(self._held_stamps, time_ns)
            self._held_stamps.insert(index, time_ns)
            self._held.insert(index, measurement)
            if len(self._held) > MAX_HELD:
                self._take_held(1)
                self.drop('tracker', f'more than {MAX_HELD} measurements wait for a gyro '
                          'sample; the oldest goes')
        elif time_ns == self._gyro_ns:
            self._apply(measurement)
        else:
            self.counts['tracker_stale'] += 1
            self._on_event('stale', f'star tracker measurement at {time_ns * 1e-9:.9f} s '
                           f'arrived after the gyro sample at {self._gyro_ns * 1e-9:.9f} s had '
                           'been processed; dropped')

    def _take_held(self, count):
        """Remove and return the first ``count`` held ``(stamp, measurement)`` pairs."""
        taken = list(zip(self._held_stamps[:count], self._held[:count]))
        del self._held_stamps[:count], self._held[:count]
        return taken

    def _apply(self, measurement):
        quaternion, covariance = self._tracker.body_attitude(measurement)
        try:
            self._filter.update(measurement.time_ns, quaternion, covariance)
        except np.linalg.LinAlgError:
            # P + R singular: only reachable with a singular filter covariance, never from R.
            self.drop('tracker', 'the filter could not take it (singular innovation)')
            return
        self.counts['tracker_used'] += 1


__all__ = ['checked_attitude', 'checked_rate', 'COUNTS', 'Estimate', 'MAX_HELD',
           'OrderedEstimator']
