# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The geomagnetic field: a tilted dipole from the IGRF degree-1 coefficients, turning with the Earth.

The degree-1 part of the IGRF scalar potential is
``V = a (a/r)^2 (g10 cos theta + (g11 cos phi + h11 sin phi) sin theta)`` (``theta`` colatitude,
``phi`` east longitude, ``a`` the reference radius), which is ``V = a^3 (d·r) / r^3`` with the
Earth-fixed vector ``d = (g11, h11, g10)``. Its field ``B = -grad V`` is the dipole field

    B(r) = (a / r)^3 (3 (d·r_hat) r_hat - d)

in any frame in which ``d`` and ``r`` are both expressed: at the dipole's poles
(``r_hat = +-d_hat``) ``B = 2 (a/r)^3 d`` and at its equator ``B = -(a/r)^3 d``, of magnitude
``B0 (a/r)^3`` with ``B0 = |d|`` (29 733 nT for IGRF-14 at 2025.0). ``d`` is along the Earth's
magnetic moment ``m`` (``B = mu_0 / (4 pi r^3) (3 (m·r_hat) r_hat - m)``, so
``d = mu_0 m / (4 pi a^3)``): it points into the southern hemisphere, and at the northern pole
the field points down. In ECI, ``d`` turns with the Earth: ``d_ECI = R_z(theta(t)) d``
(:class:`~attitude_sim.core.orbit.EarthRotation`).

Coefficients: IGRF-14 (IAGA Working Group V-MOD, released November 2024), main field at epoch
2025.0: ``g10 = -29350.0``, ``g11 = -1410.3``, ``h11 = 4545.5`` nT, reference radius
``a = 6371.2`` km (the published IGRF-14 coefficient table). The dipole holds them
fixed (no secular variation: the degree-1 terms drift by ~10-20 nT per year). Units: T for
fields (1 nT = 1e-9 T), m for positions.
"""

import math

from attitude_sim.core.orbit import EarthRotation

#: IGRF-14 degree-1 Gauss coefficients at epoch 2025.0, ``(g10, g11, h11)``, nT.
IGRF14_2025_DIPOLE = (-29350.0, -1410.3, 4545.5)
#: The IGRF reference radius ``a``, m.
IGRF_REFERENCE_RADIUS = 6371.2e3


def dipole_field(dx, dy, dz, x, y, z):
    """
    Return ``(a/r)^3 (3 (d·r_hat) r_hat - d)`` with ``d`` already scaled by ``a^3``.

    Parameters
    ----------
    dx, dy, dz : float
        ``a^3 d``, T m^3, in the frame of the position.
    x, y, z : float
        Position, m (not at the centre).

    Returns
    -------
    tuple of 3 float
        ``B``, T, in that frame.

    """
    r2 = x * x + y * y + z * z
    inverse_r3 = 1.0 / (r2 * math.sqrt(r2))
    projection = 3.0 * (dx * x + dy * y + dz * z) / r2
    return ((projection * x - dx) * inverse_r3, (projection * y - dy) * inverse_r3,
            (projection * z - dz) * inverse_r3)


class TiltedDipole:
    """
    The Earth's dipole field, fixed in the Earth and turning with it.

    Parameters
    ----------
    coefficients : tuple of 3 float, optional
        ``(g10, g11, h11)``, nT (default IGRF-14 at 2025.0).
    reference_radius : float, optional
        ``a``, m.
    earth_rotation : EarthRotation, optional
        ``theta(t)``; default ``theta_0 = 0``.

    Attributes
    ----------
    dipole_ecef : tuple of 3 float
        ``d = (g11, h11, g10)`` in T: along the Earth's magnetic moment, the direction of the
        field at both of the dipole's poles.
    equatorial_field : float
        ``B0 = |d|``, T, at ``r = a`` on the dipole's equator.

    """

    def __init__(self, coefficients=IGRF14_2025_DIPOLE, reference_radius=IGRF_REFERENCE_RADIUS,
                 earth_rotation=None):
        g10, g11, h11 = (float(v) for v in coefficients)
        self.coefficients = (g10, g11, h11)
        self.reference_radius = float(reference_radius)
        self.earth_rotation = EarthRotation() if earth_rotation is None else earth_rotation
        self.dipole_ecef = (g11 * 1e-9, h11 * 1e-9, g10 * 1e-9)
        self.equatorial_field = math.sqrt(sum(v * v for v in self.dipole_ecef))
        scale = self.reference_radius ** 3
        self._scaled = tuple(scale * v for v in self.dipole_ecef)

    def field_ecef(self, x, y, z):
        """Return ``B`` (T, ECEF) at the Earth-fixed position ``(x, y, z)`` (m)."""
        return dipole_field(*self._scaled, x, y, z)

    def field_inertial(self, t, x, y, z):
        """Return ``B`` (T, ECI) at the inertial position ``(x, y, z)`` (m) at time ``t`` (s)."""
        angle = self.earth_rotation.angle(t)
        c, s = math.cos(angle), math.sin(angle)
        dx, dy, dz = self._scaled
        return dipole_field(c * dx - s * dy, s * dx + c * dy, dz, x, y, z)

    def __repr__(self):
        """Return ``TiltedDipole(coefficients, reference_radius, earth_rotation)``."""
        return 'TiltedDipole(%r, %r, %r)' % (self.coefficients, self.reference_radius,
                                             self.earth_rotation)
