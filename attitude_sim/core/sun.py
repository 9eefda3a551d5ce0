# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Sun as the sensors see it: its direction in the Earth-centred inertial frame, and eclipses.

Frames: the Earth-centred inertial frame of :mod:`attitude_sim.core.orbit` (x to the vernal
equinox, z to the north pole, equator and equinox of date: the precession of a few decades is
below this model's accuracy). Directions are unit vectors; positions in m.

- **Direction**: either fixed (a configured unit vector) or computed from the date with the
  low-precision solar coordinates of the Astronomical Almanac (section C, "Low precision
  formulas for the Sun", accurate to about 0.01 deg between 1950 and 2050)::

      n = JD - 2451545.0                      (days from J2000.0, UT)
      L = 280.460 deg + 0.9856474 deg n       (mean longitude)
      g = 357.528 deg + 0.9856003 deg n       (mean anomaly)
      lambda = L + 1.915 deg sin g + 0.020 deg sin 2g      (ecliptic longitude)
      epsilon = 23.439 deg - 0.0000004 deg n               (obliquity)
      s = (cos lambda, cos epsilon sin lambda, sin epsilon sin lambda)

  The direction from the Earth's centre is used for a spacecraft too: the parallax of a low
  orbit is below 2e-4 deg.
- **Eclipse**: the cylindrical shadow, the model of most attitude simulators: a position ``r``
  is in eclipse when it is behind the Earth (``r . s < 0``) and within one Earth radius of the
  shadow's axis (``|r - (r . s) s| < R_E``). Penumbra (~8 s per pass in LEO) is not modelled.
"""

import math

#: Equatorial radius of the Earth (WGS 84), m: the shadow cylinder's radius.
EARTH_RADIUS = 6_378_137.0
#: Julian date of J2000.0 (2000-01-01 12:00 TT; the almanac's formulas take UT).
J2000 = 2451545.0
SECONDS_PER_DAY = 86400.0


def sun_direction_at(julian_date):
    """
    Return the unit vector from the Earth's centre to the Sun at ``julian_date`` (UT), ECI.

    The Astronomical Almanac's low-precision formulas (module docstring): ~0.01 deg.
    """
    n = julian_date - J2000
    mean_longitude = math.radians(280.460 + 0.9856474 * n)
    mean_anomaly = math.radians(357.528 + 0.9856003 * n)
    longitude = mean_longitude + math.radians(1.915 * math.sin(mean_anomaly) +
                                              0.020 * math.sin(2.0 * mean_anomaly))
    obliquity = math.radians(23.439 - 0.0000004 * n)
    cos_l, sin_l = math.cos(longitude), math.sin(longitude)
    return (cos_l, math.cos(obliquity) * sin_l, math.sin(obliquity) * sin_l)


def in_eclipse(position, sun):
    """
    Return True when ``position`` (ECI, m) is in the Earth's cylindrical shadow.

    ``sun``: the unit vector to the Sun (ECI).
    """
    x, y, z = position
    sx, sy, sz = sun
    along = x * sx + y * sy + z * sz
    if along >= 0.0:
        return False
    across = math.hypot(x - along * sx, y - along * sy, z - along * sz)
    return across < EARTH_RADIUS


class Sun:
    """
    The Sun's direction over simulation time: fixed, or from a date.

    Parameters
    ----------
    direction : sequence of 3 float, optional
        A fixed direction (ECI; normalised). Used when given.
    julian_date : float, optional
        The date (UT, days) at simulation time 0, for the computed direction.

    Exactly one of the two must be given.

    """

    def __init__(self, direction=None, julian_date=None):
        if (direction is None) == (julian_date is None):
            raise ValueError('give either a fixed Sun direction or the date at t = 0')
        self._direction = None
        if direction is not None:
            norm = math.hypot(*direction)
            if not norm > 0.0 or not math.isfinite(norm):
                raise ValueError(f'the Sun direction must be a non-zero vector, got {direction}')
            self._direction = tuple(float(v) / norm for v in direction)
        self._julian_date = julian_date

    def direction(self, t):
        """Return the unit vector to the Sun at ``t`` s of simulation time (ECI)."""
        if self._direction is not None:
            return self._direction
        return sun_direction_at(self._julian_date + t / SECONDS_PER_DAY)
