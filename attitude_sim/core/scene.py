# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
What the plant looks like: the body's pose, the box that stands for it, the arrows to draw.

Plain numbers, no ROS: ``attitude_node``'s visual outputs (``attitude/odometry``,
``attitude/pose``, ``attitude/markers``, TF) fill their messages from these functions, and the
tests check them without a ROS graph.

Conventions (``docs/interface.md``): positions in m and velocities in m/s; the quaternion
``(x, y, z, w)`` is the body frame's orientation in the inertial frame, ``v_I = R(q) v_B``.

- :func:`body_pose` is *the* pose of the body: the one function behind Odometry, PoseStamped
  and the TF transform ``inertial -> body``. Its position (and linear velocity) come from an
  orbit when one is given; without one the body sits at rest at the inertial origin.
- :func:`equivalent_box` sizes the body's box: the uniform box of a nominal mass with the same
  principal moments of inertia, along the principal axes.
- :func:`arrow_points` places arrows along body-axis directions (body axes, reaction-wheel or
  magnetorquer axes) in the inertial frame; :func:`momentum_arrow` places the angular momentum.
"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations import (quaternion_conjugate, quaternion_multiply,
                                         quaternion_rotate_vector, rotation_matrix_to_quaternion)
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import _rotate_kernel

_ZERO = (0.0, 0.0, 0.0)
NANOSECONDS_PER_SECOND = 1_000_000_000
#: The box's thinnest side is at least this fraction of its longest: a flat plate (``I3 = I1 +
#: I2``, zero thickness for a uniform box) still shows as a thin slab.
MIN_SIDE_FRACTION = 0.01


class BodyPose(NamedTuple):
    """
    The body frame's pose and velocity, the contents of ``nav_msgs/Odometry``.

    Attributes
    ----------
    position : tuple of 3 float
        Origin of the body frame in the inertial frame, m, inertial axes.
    orientation : tuple of 4 float
        ``(x, y, z, w)``, the body frame's orientation in the inertial frame.
    linear_velocity : tuple of 3 float
        Velocity of the body origin relative to the inertial frame, m/s, **body axes** (the
        Odometry twist's frame is the child frame).
    angular_velocity : tuple of 3 float
        Body rates ``omega``, rad/s, body axes.

    """

    position: tuple
    orientation: tuple
    linear_velocity: tuple
    angular_velocity: tuple


def body_pose(sample, orbit_position=None, orbit_velocity=None):
    """
    Return the :class:`BodyPose` of a simulator sample.

    Parameters
    ----------
    sample : attitude_sim.core.simulator.Sample
        Its ``quaternion`` (body in inertial) and ``body_rates`` (rad/s, body axes).
    orbit_position : sequence of 3 float, optional
        Position of the body origin in the inertial frame, m, inertial axes. None (no orbit):
        the origin.
    orbit_velocity : sequence of 3 float, optional
        Its velocity relative to the inertial frame, m/s, inertial axes; rotated into body axes
        here. None: at rest.

    Returns
    -------
    BodyPose

    """
    position = _ZERO if orbit_position is None else tuple(float(v) for v in orbit_position)
    if orbit_velocity is None:
        velocity = _ZERO
    else:
        # v_B = C v_I = R(q)^T v_I.
        velocity = tuple(float(v) for v in quaternion_rotate_vector(
            quaternion_conjugate(sample.quaternion), orbit_velocity))
    return BodyPose(position, sample.quaternion, velocity, sample.body_rates)


class BodyBox(NamedTuple):
    """
    The box drawn for the body: sides along the principal axes.

    Attributes
    ----------
    sides : tuple of 3 float
        Side lengths, m, along the box frame's x, y, z (the principal axes of the smallest,
        middle and largest moment: the longest side lies along the axis of least inertia).
    orientation : tuple of 4 float
        ``(x, y, z, w)``, the box frame's orientation in the body frame (identity when the body
        axes are principal axes in ascending order of moment).

    """

    sides: tuple
    orientation: tuple


def equivalent_box(inertia, mass):
    """
    Return the uniform box of ``mass`` with the principal moments of ``inertia``.

    A uniform box of mass ``m`` and sides ``a, b, c`` has the principal moments
    ``I_a = m (b^2 + c^2) / 12`` (and cyclic), so ``a^2 = 6 (I_b + I_c - I_a) / m``: the sides
    follow from the moments, real by the triangle inequality. A side is at least
    :data:`MIN_SIDE_FRACTION` of the longest (a plate still shows).

    Parameters
    ----------
    inertia : attitude_sim.core.dynamics.Inertia
        The body's inertia, kg m^2, body axes.
    mass : float
        Nominal mass, kg (> 0): sizes the box only (``I`` is what the dynamics use).

    Returns
    -------
    BodyBox

    """
    if not mass > 0.0:
        raise ValueError(f'mass must be positive, got {mass!r}')
    moments = [float(m) for m in inertia.principal_moments]
    total = sum(moments)
    sides = [math.sqrt(max(0.0, 6.0 * (total - 2.0 * moment) / mass)) for moment in moments]
    floor = MIN_SIDE_FRACTION * max(sides)
    sides = tuple(max(side, floor) for side in sides)
    # principal_axes maps principal components to body components, v_B = P v_P: the rotation
    # of the box frame in the body frame (right-handed by construction).
    orientation = tuple(float(v) for v in rotation_matrix_to_quaternion(inertia.principal_axes))
    return BodyBox(sides, orientation)


def box_orientation(pose, box):
    """Return the box frame's orientation in the inertial frame, ``q_body (x) q_box``."""
    return tuple(float(v) for v in quaternion_multiply(pose.orientation, box.orientation))


def arrow_points(pose, directions, length):
    """
    Place arrows of ``length`` along body-axis ``directions``, starting at the body origin.

    Parameters
    ----------
    pose : BodyPose
        Where the body is: the arrows start at its origin and turn with it.
    directions : sequence of 3-sequences
        Directions in body axes (any non-zero length; normalised here), e.g. the body axes,
        reaction-wheel spin axes or magnetorquer dipole axes.
    length : float
        Arrow length, m.

    Returns
    -------
    list of (start, end)
        Points (tuples of 3 floats) in the inertial frame, m.

    Raises
    ------
    ValueError
        A zero or non-finite direction.

    """
    # Plain floats: a handful of arrows a few times a second, where numpy's per-call cost (cold,
    # between samples) was most of the markers' time.
    origin = tuple(float(p) for p in pose.position)
    arrows = []
    for direction in directions:
        x, y, z = (float(v) for v in direction)
        norm = math.hypot(x, y, z)
        if not 0.0 < norm < math.inf:  # zero, infinite or NaN
            raise ValueError(f'directions must be finite and non-zero, got {directions!r}')
        scale = length / norm
        rotated = _rotate_kernel(MATH, *pose.orientation, x * scale, y * scale, z * scale)
        arrows.append((origin, tuple(p + r for p, r in zip(origin, rotated))))
    return arrows


def momentum_arrow(pose, momentum, scale, length):
    """
    Place the angular-momentum arrow: from the body origin along ``H_I``.

    Parameters
    ----------
    pose : BodyPose
        The arrow starts at its origin.
    momentum : sequence of 3 float
        ``H_I``, N m s, inertial axes.
    scale : float
        m per N m s; 0 draws the direction only, ``length`` long.
    length : float
        m, the length of a direction-only arrow.

    Returns
    -------
    (start, end) or None
        Points in the inertial frame, m; None when ``H_I`` is zero (no direction to draw).

    """
    magnitude = math.sqrt(sum(float(h) * float(h) for h in momentum))
    if not magnitude > 0.0:
        return None
    factor = scale if scale > 0.0 else length / magnitude
    origin = tuple(pose.position)
    return origin, tuple(p + factor * float(h) for p, h in zip(origin, momentum))


class Decimator:
    """
    Picks the samples that fall due at ``rate`` Hz of simulation time.

    A sample is due when its time has reached the next multiple of the period
    (``round(1e9 / rate)`` ns) after the last due one; the first sample, and the first after
    time went back (a reset), is always due. So the choice depends on the sample times alone:
    the same run picks the same samples.
    """

    def __init__(self, rate):
        if not rate > 0.0:
            raise ValueError(f'rate must be positive, got {rate!r}')
        self.period_ns = max(1, round(NANOSECONDS_PER_SECOND / rate))
        self._next_ns = None
        self._last_ns = None

    def restart(self):
        """Forget the samples taken: the next one is due (a reset, even to the same time)."""
        self._next_ns = self._last_ns = None

    def due(self, time_ns):
        """Return True when the sample at ``time_ns`` (ns) is one to take."""
        if self._next_ns is not None and self._last_ns <= time_ns < self._next_ns:
            return False
        self._last_ns = time_ns
        self._next_ns = (time_ns // self.period_ns + 1) * self.period_ns
        return True
