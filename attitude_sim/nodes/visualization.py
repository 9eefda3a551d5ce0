# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's visual outputs: ``attitude/odometry``, ``attitude/pose``, ``attitude/markers``, TF.

The contents come from :mod:`attitude_sim.core.scene` (the body pose, the box, the arrows);
this module gives their templates and values (the markers: one message refilled per update).
Every message carries the stamp of the sample it shows and the frames of
``docs/interface.md``: poses in the inertial frame, twists in the body frame.

- Odometry (REP 105 / ``nav_msgs/Odometry``): ``header.frame_id`` inertial,
  ``child_frame_id`` body; the pose of the body in the inertial frame, the twist in body axes
  (angular = body rates). Covariances 0: the plant's state is exact.
- ``attitude/pose``: the same pose as a ``PoseStamped`` (the values of one pose go into both,
  :func:`pose_values`, so they always agree).
- ``attitude/markers``: the body's box, its axes (x red, y green, z blue), the angular momentum
  and any further arrow sets along body-axis directions (reaction wheels, magnetorquers), all in
  the inertial frame, so RViz and Foxglove draw them with the fixed frame set to the inertial
  frame and no TF.
- TF (only where ``tf2_msgs`` can be imported): ``inertial -> body`` on ``/tf`` for every
  sample, the same transform as the Odometry pose; ``body -> <mounted frame>`` on
  ``/tf_static`` once, with the first sample.
"""

from typing import NamedTuple

from attitude_sim.core.scene import (arrow_points, box_orientation, equivalent_box,
                                     momentum_arrow)
from attitude_sim.nodes.messages import set_quaternion, set_vector3
from geometry_msgs.msg import Point, PoseStamped, TransformStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

# Marker namespaces (RViz lists them; a user can switch each off).
BODY_NAMESPACE = 'body'
AXES_NAMESPACE = 'body_axes'
MOMENTUM_NAMESPACE = 'angular_momentum'
WHEELS_NAMESPACE = 'reaction_wheels'
MAGNETORQUERS_NAMESPACE = 'magnetorquers'
# The axes are as long as the box's longest side (they stick out of it); the other arrows
# relative to that length.
MOMENTUM_LENGTH_FACTOR = 1.5
SHAFT_FRACTION = 0.04   # shaft diameter / axis length
HEAD_LENGTH_FRACTION = 0.2
BODY_COLOR = (0.75, 0.75, 0.8, 0.5)  # translucent: the axes inside stay visible
AXIS_COLORS = ((1.0, 0.0, 0.0, 1.0), (0.0, 0.8, 0.0, 1.0), (0.0, 0.3, 1.0, 1.0))  # REP 103
MOMENTUM_COLOR = (1.0, 0.8, 0.0, 1.0)
WHEEL_COLOR = (0.0, 0.8, 0.8, 1.0)
MAGNETORQUER_COLOR = (0.8, 0.0, 0.8, 1.0)
_BODY_AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def mount_transforms(body_frame, mounts, stamp):
    """
    Return the static transforms ``body -> <frame>`` of mounted frames (sensors, actuators).

    Parameters
    ----------
    body_frame : str
        The body frame id (the parent).
    mounts : sequence of (frame_id, translation, rotation)
        ``translation``: the frame's origin in body axes, m; ``rotation``: ``(x, y, z, w)``,
        the frame's orientation in the body frame.
    stamp : builtin_interfaces/Time
        The stamp object their headers share (the first sample's, once filled).

    Returns
    -------
    list of geometry_msgs/TransformStamped

    """
    transforms = []
    for frame_id, translation, rotation in mounts:
        transform = TransformStamped()
        transform.header.stamp = stamp
        transform.header.frame_id = body_frame
        transform.child_frame_id = frame_id
        set_vector3(transform.transform.translation, translation)
        set_quaternion(transform.transform.rotation, rotation)
        transforms.append(transform)
    return transforms


#: The fields of the pose messages that change besides the stamp (values: ``POSE_VALUES``).
POSE_CHANGING = {'odometry': ('pose.pose', 'twist.twist'), 'pose': ('pose',)}
#: The fields of every marker that :meth:`SceneMarkers.fill` may change (the stamp included).
MARKERS_CHANGING = ('markers.header.stamp', 'markers.action', 'markers.pose', 'markers.points')
#: The fields of the TF message (``inertial -> body``) that change (values: ``POSE_VALUES``).
TF_CHANGING = ('transforms.header.stamp', 'transforms.transform')


def pose_values(stamp, body):
    """
    Return the values of a stamped pose of ``body`` (a :class:`~attitude_sim.core.scene.BodyPose`).

    ``(sec, nanosec, position x, y, z, orientation x, y, z, w)``, the flat values of
    :meth:`~attitude_sim.nodes.cdr.CdrLayout.pack` for a ``PoseStamped`` (``header.stamp``,
    ``pose``), and for the ``TransformStamped`` ``inertial -> body`` (``header.stamp``,
    ``transform``: translation, rotation), which is the same pose.
    """
    return (*stamp, *body.position, *body.orientation)


def odometry_values(stamp, body):
    """Return the values of an ``Odometry`` of ``body``: :func:`pose_values`, then the twist."""
    return (*pose_values(stamp, body), *body.linear_velocity, *body.angular_velocity)


#: Each pose topic's values(stamp, body pose): one pose for all, so they cannot disagree.
POSE_VALUES = {'odometry': odometry_values, 'pose': pose_values, 'tf': pose_values}


class PoseMessages:
    """
    The pose topics' templates: ``odometry``, ``pose`` and ``transform``, frames set.

    ``transform`` is the ``TransformStamped`` ``inertial -> body`` that the TF path sends. Per
    sample, each takes the :data:`POSE_VALUES` of the same body pose.
    """

    def __init__(self, inertial_frame, body_frame):
        self.odometry = Odometry()
        self.odometry.header.frame_id = inertial_frame
        self.odometry.child_frame_id = body_frame
        self.pose = PoseStamped()
        self.pose.header.frame_id = inertial_frame
        self.transform = TransformStamped()
        self.transform.header.frame_id = inertial_frame
        self.transform.child_frame_id = body_frame


class ArrowSet(NamedTuple):
    """
    Arrows along body-axis directions, one marker each, from the body origin.

    Attributes
    ----------
    namespace : str
        Marker namespace (e.g. ``reaction_wheels``); ids 0, 1, ... in the order given.
    directions : tuple of 3-tuples
        Directions in body axes (normalised when drawn).
    color : tuple of 4 float
        RGBA in [0, 1].
    length_factor : float
        Arrow length relative to the body axes' length.

    """

    namespace: str
    directions: tuple
    color: tuple = (0.0, 0.8, 0.8, 1.0)
    length_factor: float = 0.7


def part_arrow_sets(wheel_axes, magnetorquers):
    """
    Return the arrow sets of the spacecraft's parts, as ``attitude/markers`` draws them.

    Parameters
    ----------
    wheel_axes : sequence of 3-sequences
        Each reaction wheel's spin axis, body axes, in wheel order (empty: no wheels): ns
        ``reaction_wheels``, ids in that order, cyan, 0.7 body-axis lengths.
    magnetorquers : bool
        Whether the three magnetorquers (along body x, y, z) are configured: ns
        ``magnetorquers``, ids 0-2, magenta, 0.5 body-axis lengths.

    """
    sets = []
    if wheel_axes:
        sets.append(ArrowSet(WHEELS_NAMESPACE, tuple(tuple(axis) for axis in wheel_axes),
                             WHEEL_COLOR, 0.7))
    if magnetorquers:
        sets.append(ArrowSet(MAGNETORQUERS_NAMESPACE, _BODY_AXES, MAGNETORQUER_COLOR, 0.5))
    return sets


def _color(rgba):
    r, g, b, a = rgba
    return ColorRGBA(r=float(r), g=float(g), b=float(b), a=float(a))


class SceneMarkers:
    """
    The ``MarkerArray`` of ``attitude/markers``: built once, refilled for each sample shown.

    Parameters
    ----------
    stamp : builtin_interfaces/Time
        The stamp object every marker header shares (refilled by the caller per sample).
    inertial_frame : str
        Every marker's ``frame_id``.
    inertia : attitude_sim.core.dynamics.Inertia
        Sizes the box with ``mass`` (:func:`~attitude_sim.core.scene.equivalent_box`).
    mass : float
        Nominal mass, kg.
    momentum_scale : float
        Length of the angular-momentum arrow per N m s, m; 0: direction only.
    arrow_sets : sequence of ArrowSet
        Further arrows along body-axis directions (wheels, magnetorquers).

    """

    def __init__(self, stamp, inertial_frame, inertia, mass, momentum_scale, arrow_sets=()):
        self.box = equivalent_box(inertia, mass)
        self.axis_length = max(self.box.sides)
        self._momentum_scale = momentum_scale
        self._stamp, self._frame = stamp, inertial_frame
        self._body = self._marker(BODY_NAMESPACE, 0, Marker.CUBE, BODY_COLOR)
        set_vector3(self._body.scale, self.box.sides)
        self._axes = [self._arrow(AXES_NAMESPACE, i, color, self.axis_length)
                      for i, color in enumerate(AXIS_COLORS)]
        self._momentum = self._arrow(MOMENTUM_NAMESPACE, 0, MOMENTUM_COLOR,
                                     self.axis_length * MOMENTUM_LENGTH_FACTOR)
        self._sets = [(arrow_set, [self._arrow(arrow_set.namespace, i, arrow_set.color,
                                               self.axis_length * arrow_set.length_factor)
                                   for i in range(len(arrow_set.directions))])
                      for arrow_set in arrow_sets]
        markers = [self._body, *self._axes, self._momentum,
                   *(marker for _, markers in self._sets for marker in markers)]
        #: The array of every update after the first, always these markers (its shape is
        #: fixed: ``MARKERS_CHANGING`` names what changes).
        self.array = MarkerArray(markers=markers)
        # The first array clears what an earlier run (other arrow sets, say) left in a viewer.
        clear = Marker(action=Marker.DELETEALL)
        clear.header.stamp, clear.header.frame_id = stamp, inertial_frame
        self._first = MarkerArray(markers=[clear, *markers])

    def _marker(self, namespace, marker_id, kind, rgba):
        marker = Marker(ns=namespace, id=marker_id, type=kind, action=Marker.ADD)
        marker.header.stamp = self._stamp
        marker.header.frame_id = self._frame
        marker.color = _color(rgba)
        return marker

    def _arrow(self, namespace, marker_id, rgba, length):
        marker = self._marker(namespace, marker_id, Marker.ARROW, rgba)
        shaft = self.axis_length * SHAFT_FRACTION
        # ARROW from two points: x = shaft diameter, y = head diameter, z = head length.
        set_vector3(marker.scale, (shaft, 2.0 * shaft, length * HEAD_LENGTH_FRACTION))
        marker.points = [Point(), Point()]
        return marker

    def fill(self, body, momentum):
        """
        Show the body at pose ``body`` with angular momentum ``momentum`` (``H_I``, N m s).

        Returns the ``MarkerArray`` to publish: :attr:`array`, but the first time an array
        that begins with a DELETEALL.
        """
        array = self.array if self._first is None else self._first
        self._first = None
        set_vector3(self._body.pose.position, body.position)
        set_quaternion(self._body.pose.orientation, box_orientation(body, self.box))
        for marker, points in zip(self._axes, arrow_points(body, _BODY_AXES, self.axis_length)):
            _set_points(marker, points)
        arrow = momentum_arrow(body, momentum, self._momentum_scale,
                               self.axis_length * MOMENTUM_LENGTH_FACTOR)
        # No momentum, no direction: the arrow is removed until there is one.
        self._momentum.action = Marker.DELETE if arrow is None else Marker.ADD
        if arrow is not None:
            _set_points(self._momentum, arrow)
        for arrow_set, markers in self._sets:
            for marker, points in zip(markers, arrow_points(
                    body, arrow_set.directions, self.axis_length * arrow_set.length_factor)):
                _set_points(marker, points)
        return array


def _set_points(marker, points):
    for point, values in zip(marker.points, points):
        set_vector3(point, values)
