# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The Sun's direction against published equinox and solstice instants; the Earth's shadow."""

import math

from attitude_sim.core.sun import EARTH_RADIUS, in_eclipse, Sun, sun_direction_at
import numpy as np
import pytest

# JD of 2025-03-20 00:00 UT; the March equinox was at 09:01 UT, the June solstice on 2025-06-21
# at 02:42 UT, the December one on 2025-12-21 at 15:03 UT (published instants).
JD_2025_03_20 = 2460754.5
OBLIQUITY = math.radians(23.4392)


def angle_deg(a, b):
    return math.degrees(math.acos(min(1.0, float(np.dot(a, b)))))


def test_equinox_and_solstices_point_where_the_season_says():
    equinox = sun_direction_at(JD_2025_03_20 + 9.0167 / 24.0)
    assert angle_deg(equinox, (1.0, 0.0, 0.0)) < 0.02
    june = sun_direction_at(JD_2025_03_20 + 93.0 + 2.7 / 24.0)
    assert angle_deg(june, (0.0, math.cos(OBLIQUITY), math.sin(OBLIQUITY))) < 0.02
    december = sun_direction_at(JD_2025_03_20 + 276.0 + 15.05 / 24.0)
    assert angle_deg(december, (0.0, -math.cos(OBLIQUITY), -math.sin(OBLIQUITY))) < 0.02
    for direction in (equinox, june, december):
        assert math.hypot(*direction) == pytest.approx(1.0, abs=1e-15)


def test_a_day_moves_the_sun_by_about_a_degree_of_longitude():
    sun = Sun(julian_date=JD_2025_03_20)
    step = angle_deg(sun.direction(0.0), sun.direction(86400.0))
    assert 0.95 < step < 1.03  # 360 deg per year, faster at perihelion (January)
    assert Sun(direction=(0.0, 0.0, 2.0)).direction(1e6) == (0.0, 0.0, 1.0)


def test_exactly_one_way_to_give_the_sun():
    with pytest.raises(ValueError):
        Sun()
    with pytest.raises(ValueError):
        Sun(direction=(1.0, 0.0, 0.0), julian_date=JD_2025_03_20)
    with pytest.raises(ValueError):
        Sun(direction=(0.0, 0.0, 0.0))


def test_the_shadow_is_the_cylinder_behind_the_earth():
    sun = (1.0, 0.0, 0.0)
    assert in_eclipse((-7.0e6, 0.0, 0.0), sun)
    assert not in_eclipse((7.0e6, 0.0, 0.0), sun)
    assert in_eclipse((-7.0e6, EARTH_RADIUS - 1.0, 0.0), sun)
    assert not in_eclipse((-7.0e6, EARTH_RADIUS + 1.0, 0.0), sun)
    assert not in_eclipse((0.0, 7.0e6, 0.0), sun)  # the terminator: lit


def test_a_low_orbit_in_the_sun_plane_spends_asin_r_over_a_over_pi_in_shadow():
    radius = EARTH_RADIUS + 500e3
    angles = np.linspace(0.0, 2.0 * math.pi, 200_000, endpoint=False)
    sun = (math.cos(0.3), math.sin(0.3), 0.0)
    dark = sum(in_eclipse((radius * math.cos(a), radius * math.sin(a), 0.0), sun)
               for a in angles)
    assert dark / len(angles) == pytest.approx(math.asin(EARTH_RADIUS / radius) / math.pi,
                                               abs=1e-4)
