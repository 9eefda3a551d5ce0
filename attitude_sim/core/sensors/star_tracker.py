# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Star tracker: the sensor frame's attitude with noise about and across the boresight; Sun outage.

Model
-----
The tracker is mounted with ``q_BS`` (``mounting_quaternion``: sensor frame in body frame) and
measures the attitude of its own frame ``S`` in the inertial frame, ``q_IS = q_IB (x) q_BS``,
with a small rotation error ``dtheta`` (rad) expressed in ``S``, applied on the right (body
side)::

    q_meas = q_IS (x) exp(dtheta / 2)   [canonical sign: w >= 0]
    dtheta = L N [+ fault bias],   L = [sigma_c e1, sigma_c e2, sigma_a u],   N ~ N(0, I_3)

``u`` is the ``boresight`` (unit, sensor axes), ``(e1, e2, u)`` a right-handed orthonormal triad
(:func:`~attitude_sim.core.sensors.base.perpendicular_basis`), ``sigma_c`` =
``cross_boresight_noise_arcsec`` and ``sigma_a`` = ``about_boresight_noise_arcsec`` (1-sigma per
axis, arc-seconds, converted by ``pi / 648000`` rad per arc-second). ``exp`` is the exact
rotation-vector exponential (not a first-order approximation).

Covariance reported
-------------------
``P = L L^T = sigma_c^2 (I - u u^T) + sigma_a^2 u u^T`` (rad^2, 3x3 row-major, sensor axes): the
covariance of ``dtheta``, the very matrix the noise is drawn with. It is about the true attitude
and excludes injected bias steps. :meth:`StarTracker.body_attitude` turns a measurement into the
body attitude ``q_IB = q_meas (x) conj(q_BS)`` with the error ``R(q_BS) dtheta`` in body axes and
covariance ``R(q_BS) P R(q_BS)^T``.

Outage
------
No output while the Sun is within ``sun_exclusion_half_angle_deg`` (deg, 0: no exclusion) of the
boresight: ``angle(R(q_IS) u, s_I) < half angle`` with the true attitude, unless in eclipse or
with no Sun direction given.
"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import canonical_kernel
from attitude_sim.core.sensors import base
from attitude_sim.core.sensors.base import (compose, number, perpendicular_basis, rotate,
                                            rotation_vector_quaternion)
import numpy as np

#: rad per arc-second: pi / (180 * 3600).
ARCSEC = math.pi / 648000.0


class StarTrackerMeasurement(NamedTuple):
    """
    One star tracker output.

    Attributes
    ----------
    time_ns : int
        The sample instant, ns.
    quaternion : tuple of 4 float
        ``(x, y, z, w)``, the sensor frame's measured orientation in the inertial frame, unit,
        ``w >= 0``.
    covariance : tuple of 9 float
        rad^2, row-major, sensor axes: the covariance of ``dtheta`` (see the module).

    """

    time_ns: int
    quaternion: tuple
    covariance: tuple


class StarTracker(base.Sensor):
    """
    Star tracker; see the module for the model, the covariance and the outage.

    Parameters
    ----------
    name : str
        Default ``'star_tracker'``.
    rate_hz : float
        Update rate, Hz (default 4).
    noise_seed : int
        The run's seed.
    faults : iterable of Fault
        ``bias_step`` biases are rotation vectors, rad, sensor axes (added to ``dtheta``).
    **parameters
        ``cross_boresight_noise_arcsec``, ``about_boresight_noise_arcsec``, ``boresight``,
        ``mounting_quaternion``, ``sun_exclusion_half_angle_deg``; see :attr:`PARAMETERS`.

    """

    KIND = 'star_tracker'
    DRAWS = 3
    PARAMETERS = (
        number('cross_boresight_noise_arcsec', 0.0, 0.0, 3600.0, 'arcsec',
               '1-sigma about each axis across the boresight'),
        number('about_boresight_noise_arcsec', 0.0, 0.0, 36000.0, 'arcsec',
               '1-sigma about the boresight (roll)'),
        *base.pointing('boresight axis u, sensor axes'),
        number('sun_exclusion_half_angle_deg', 0.0, 0.0, 90.0, 'deg',
               'no output while the Sun is closer to the boresight; 0: no exclusion'),
    )

    def __init__(self, name='star_tracker', rate_hz=4.0, noise_seed=0, faults=(),
                 **parameters):
        super().__init__(name, rate_hz, noise_seed, faults, **parameters)

    def _derive(self, p):
        u = p['boresight']
        e1, e2 = perpendicular_basis(*u)
        cross = p['cross_boresight_noise_arcsec'] * ARCSEC
        about = p['about_boresight_noise_arcsec'] * ARCSEC
        # Columns of L, and P = L L^T from them: the reported matrix is the generating one.
        columns = tuple(tuple(scale * v for v in axis)
                        for scale, axis in ((cross, e1), (cross, e2), (about, u)))
        factor = np.array(columns).T
        covariance = factor @ factor.T
        half_angle = p['sun_exclusion_half_angle_deg']
        return {'_factor': tuple(factor.ravel().tolist()),
                '_covariance': tuple(covariance.ravel().tolist()),
                '_boresight': u, '_mounting': p['mounting_quaternion'],
                '_mounting_matrix': np.array(base.rotation_matrix(p['mounting_quaternion']))
                .reshape(3, 3),
                '_exclusion_cos': math.cos(math.radians(half_angle)) if half_angle else None}

    @property
    def covariance(self):
        """Return ``P`` (9 floats, rad^2, sensor axes), as published with every measurement."""
        return self._covariance

    def observe(self, truth):
        """Take the measurement due at ``truth.time_ns`` (attitude, Sun direction, eclipse)."""
        return self.measure(truth.time_ns, truth.quaternion, truth.sun_direction, truth.eclipse)

    def measure(self, time_ns, quaternion, sun_direction=None, eclipse=False):
        """
        Measure at the due instant ``time_ns``.

        Parameters
        ----------
        time_ns : int
            Must be :attr:`next_time_ns`.
        quaternion : sequence of 4 float
            True ``q_IB`` at ``time_ns``, unit.
        sun_direction : sequence of 3 float, optional
            Spacecraft-to-Sun direction, inertial axes, any non-zero length; None: no Sun.
        eclipse : bool
            The Sun is hidden (no exclusion then).

        Returns
        -------
        StarTrackerMeasurement or None
            None in an outage or when a fault suppresses the output (see :attr:`status`).

        """
        n1, n2, n3 = self._begin(time_ns)
        attitude = compose(quaternion, self._mounting)
        outage = None
        if self._exclusion_cos is not None and sun_direction is not None and not eclipse:
            bx, by, bz = rotate(attitude, self._boresight)
            sx, sy, sz = sun_direction
            cosine = (bx * sx + by * sy + bz * sz) / math.hypot(sx, sy, sz)
            if cosine > self._exclusion_cos:
                outage = 'Sun %.3f deg from the boresight, inside the exclusion cone' % (
                    math.degrees(math.acos(min(1.0, cosine))))
        f = self._factor
        dx = f[0] * n1 + f[1] * n2 + f[2] * n3
        dy = f[3] * n1 + f[4] * n2 + f[5] * n3
        dz = f[6] * n1 + f[7] * n2 + f[8] * n3
        dx, dy, dz = self._fault_biased(dx, dy, dz)
        value = self._finish(canonical_kernel(
            MATH, *compose(attitude, rotation_vector_quaternion(dx, dy, dz))), outage)
        if value is None:
            return None
        return StarTrackerMeasurement(time_ns, value, self._covariance)

    def body_attitude(self, measurement):
        """
        Return the body attitude a measurement implies, and its covariance in body axes.

        Returns
        -------
        quaternion : tuple of 4 float
            ``q_IB = q_meas (x) conj(q_BS)``, unit, ``w >= 0``.
        covariance : numpy.ndarray, shape (3, 3)
            ``R(q_BS) P R(q_BS)^T``, rad^2: of the error ``q_IB_meas = q_IB (x) exp(dtheta_B/2)``.

        """
        mx, my, mz, mw = self._mounting
        quaternion = canonical_kernel(MATH, *compose(measurement.quaternion, (-mx, -my, -mz, mw)))
        r = self._mounting_matrix
        return quaternion, r @ np.array(measurement.covariance).reshape(3, 3) @ r.T


__all__ = ['ARCSEC', 'StarTracker', 'StarTrackerMeasurement']
