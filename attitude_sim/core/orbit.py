# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A circular Keplerian orbit in closed form, its LVLH frame, and the Earth's rotation.

Frames and conventions
----------------------
- ECI: the Earth-centred inertial frame; when an orbit is configured it is the plant's inertial
  frame (the frame of ``q``). Its z axis is the Earth's rotation axis.
- ECEF: Earth-fixed, turned from ECI by the Earth rotation angle ``theta(t)`` about z:
  ``r_ECEF = R_z(-theta) r_ECI``, ``theta(t) = theta_0 + omega_E t`` (:class:`EarthRotation`;
  ``theta_0`` is the Earth rotation angle or GMST at t = 0, rad).
- The orbit: radius ``r`` (m), inclination ``i``, right ascension of the ascending node
  ``Omega`` and argument of latitude ``u_0`` at t = 0 (rad), ``mu`` (m^3/s^2). The orbit frame
  ``(r_hat, t_hat, n_hat)`` (radial, along-track, orbit normal) is the 3-1-3 rotation
  ``(Omega, i, u)`` of ECI, with ``u(t) = u_0 + n t`` and ``n = sqrt(mu / r^3)`` (rad/s):
  ``r_hat = cos u P + sin u Q`` with ``P``, ``Q`` the node and the in-plane normal to it.
- LVLH: ``z`` to nadir (``-r_hat``), ``y`` opposite the orbit normal (``-n_hat``), ``x = y × z``
  (along the velocity on a circular orbit). It turns at ``-n`` about its own ``y``: a body held
  in LVLH has body rates ``(0, -n, 0)`` in LVLH-aligned axes. The attitude relative to LVLH is
  ``conj(q_LVLH) ⊗ q``.
- Units: m, m/s, s, rad.
"""

import math

from attitude_sim.core.rotations import (euler_to_quaternion, quaternion_rotate_vector,
                                         rotation_matrix_to_quaternion)
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import multiply_kernel
import numpy as np

#: Earth's gravitational parameter (IERS / WGS 84), m^3/s^2.
EARTH_MU = 3.986004418e14
#: WGS 84 equatorial radius, m (for altitudes).
EARTH_EQUATORIAL_RADIUS = 6378137.0
#: Earth's sidereal rotation rate (IERS), rad/s.
EARTH_ROTATION_RATE = 7.292115e-5

# LVLH axes in orbit-frame (r_hat, t_hat, n_hat) components, as columns: x = t_hat,
# y = -n_hat, z = -r_hat.
_LVLH_IN_ORBIT_FRAME = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


class EarthRotation:
    """
    The Earth rotation angle ``theta(t) = theta_0 + omega_E t`` (ECI to ECEF about z).

    Parameters
    ----------
    angle_at_start : float, optional
        ``theta_0``, rad: the Earth rotation angle (or GMST) at t = 0.
    rate : float, optional
        ``omega_E``, rad/s.

    """

    def __init__(self, angle_at_start=0.0, rate=EARTH_ROTATION_RATE):
        self.angle_at_start = float(angle_at_start)
        self.rate = float(rate)

    def angle(self, t):
        """Return ``theta(t)``, rad."""
        return self.angle_at_start + self.rate * t

    def __repr__(self):
        """Return ``EarthRotation(angle_at_start, rate)``."""
        return 'EarthRotation(%r, %r)' % (self.angle_at_start, self.rate)


class CircularOrbit:
    """
    A circular Keplerian orbit, evaluated in closed form at any time.

    Parameters
    ----------
    radius : float
        Orbit radius ``r``, m (> 0). See :meth:`from_altitude`.
    inclination, raan, argument_of_latitude : float, optional
        ``i``, ``Omega`` and ``u_0`` (at t = 0), rad.
    mu : float, optional
        Gravitational parameter, m^3/s^2.

    Attributes
    ----------
    radius, inclination, raan, argument_of_latitude, mu : float
    mean_motion : float
        ``n``, rad/s.
    period : float
        ``2 pi / n``, s.
    normal : tuple of 3 float
        The orbit normal ``n_hat`` in ECI (the direction of the orbital angular momentum).

    """

    def __init__(self, radius, inclination=0.0, raan=0.0, argument_of_latitude=0.0, mu=EARTH_MU):
        self.radius = float(radius)
        self.mu = float(mu)
        if not (0.0 < self.radius < math.inf and 0.0 < self.mu < math.inf):
            raise ValueError('orbit radius and mu must be positive and finite, got %r, %r'
                             % (radius, mu))
        self.inclination = float(inclination)
        self.raan = float(raan)
        self.argument_of_latitude = float(argument_of_latitude)
        self.mean_motion = math.sqrt(self.mu / self.radius ** 3)
        self.period = 2.0 * math.pi / self.mean_motion
        node = euler_to_quaternion((self.raan, self.inclination, 0.0), '313')
        self._p, self._q, self.normal = (tuple(quaternion_rotate_vector(node, axis).tolist())
                                         for axis in np.eye(3))
        self._node = tuple(node.tolist())
        self._lvlh_in_orbit = tuple(rotation_matrix_to_quaternion(_LVLH_IN_ORBIT_FRAME).tolist())
        self._cached_time = None
        self._cached_angle = (1.0, 0.0)
        self._direction_time = None
        self._direction = (1.0, 0.0, 0.0)

    @classmethod
    def from_altitude(cls, altitude, inclination=0.0, raan=0.0, argument_of_latitude=0.0,
                      mu=EARTH_MU, earth_radius=EARTH_EQUATORIAL_RADIUS):
        """Build the orbit of radius ``earth_radius + altitude`` (m)."""
        return cls(earth_radius + altitude, inclination, raan, argument_of_latitude, mu)

    def argument_of_latitude_at(self, t):
        """Return ``u(t) = u_0 + n t``, rad."""
        return self.argument_of_latitude + self.mean_motion * t

    def _cos_sin(self, t):
        # The stages of a step share their times (RK4: two of four), so the last one is kept.
        if t != self._cached_time:
            u = self.argument_of_latitude_at(t)
            self._cached_angle = (math.cos(u), math.sin(u))
            self._cached_time = t
        return self._cached_angle

    def direction(self, t):
        """Return ``r_hat(t) = cos u P + sin u Q``, the unit position in ECI."""
        # Kept for the stage times a step shares, as the angle is (one call fewer per term).
        if t != self._direction_time:
            c, s = self._cos_sin(t)
            (px, py, pz), (qx, qy, qz) = self._p, self._q
            self._direction = c * px + s * qx, c * py + s * qy, c * pz + s * qz
            self._direction_time = t
        return self._direction

    def position(self, t):
        """Return ``r r_hat(t)``, m, ECI."""
        r = self.radius
        x, y, z = self.direction(t)
        return r * x, r * y, r * z

    def velocity(self, t):
        """Return ``n r (-sin u P + cos u Q)``, m/s, ECI."""
        c, s = self._cos_sin(t)
        (px, py, pz), (qx, qy, qz) = self._p, self._q
        speed = self.mean_motion * self.radius
        return speed * (c * qx - s * px), speed * (c * qy - s * py), speed * (c * qz - s * pz)

    def lvlh_quaternion(self, t):
        """Return the LVLH frame's orientation in ECI, ``(x, y, z, w)``."""
        # The 3-1-3 rotation (Omega, i, u) is the node's (Omega, i, 0) then u about the new z.
        half = 0.5 * self.argument_of_latitude_at(t)
        orbit_frame = multiply_kernel(MATH, *self._node, 0.0, 0.0, math.sin(half),
                                      math.cos(half))
        return multiply_kernel(MATH, *orbit_frame, *self._lvlh_in_orbit)

    def attitude_in_lvlh(self, q, t):
        """Return the body's orientation relative to LVLH, ``conj(q_LVLH) ⊗ q`` (q unit)."""
        x, y, z, w = self.lvlh_quaternion(t)
        return multiply_kernel(MATH, -x, -y, -z, w, *q)

    def __repr__(self):
        """Return ``CircularOrbit(radius, inclination, raan, argument_of_latitude, mu)``."""
        return 'CircularOrbit(%r, %r, %r, %r, mu=%r)' % (
            self.radius, self.inclination, self.raan, self.argument_of_latitude, self.mu)
