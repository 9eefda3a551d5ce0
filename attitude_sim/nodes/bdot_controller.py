# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
bdot_controller: B-dot detumbling with magnetorquers, closing the loop around attitude_node.

A thin ROS shell around :class:`attitude_sim.core.control.BDotController` (the law
``m = -k dB/dt``, per-axis saturation, and why it detumbles are documented there). Start it next
to a plant that has an orbit, the magnetic field and magnetorquers, with the same parameter
file::

    ros2 run attitude_sim bdot_controller --ros-args \
        --params-file install/attitude_sim/share/attitude_sim/config/cubesat_adcs.yaml

Subscribes ``environment/magnetic_field`` (``sensor_msgs/MagneticField``, body axes, T: the
field it can measure; for now the plant's true field) and answers every reading with
``magnetorquers/command`` (``geometry_msgs/Vector3Stamped``, A m^2, body axes, ``frame_id``
empty), stamped with the reading's stamp, so that it works in lockstep. ``dB/dt`` is the
backward difference of successive readings by their stamps (simulation time); the first reading,
and the first after the stamps go back (a plant reset), give zero.

Parameters: ``bdot_gain`` (``k``, A m^2 s/T, run time) and ``magnetorquer_max_dipole`` (the
plant's: 3 per-axis limits, A m^2).
"""

import math
import sys

from attitude_sim.core.control import BDotController
from attitude_sim.nodes.log_throttle import Throttle
from attitude_sim.nodes.messages import nanoseconds_from_stamp, set_vector3, vector3_values
from attitude_sim.nodes.node_main import run_node
from attitude_sim.nodes.parameters import DeclaredParameters, ParameterError, ParameterSpec, Range
from attitude_sim.nodes.plant_parameters import MAGNETORQUER_MAX_DIPOLE
from geometry_msgs.msg import Vector3Stamped
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import MagneticField

# The plant's QoS (reliable, volatile, keep-last 10) out; in, the newest readings only (as the
# slew controller: a deep queue would make a controller that falls behind act on old fields).
OUTPUT_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
INPUT_QOS = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE)
LOG_PERIOD_S = 5.0

BDOT_PARAMETERS = (
    ParameterSpec('bdot_gain', 'double', 1e5, 'B-dot gain k of m = -k dB/dt, A m^2 s/T.',
                  bounds=Range(0.0, 1e12, low_open=True), read_only=False),
    MAGNETORQUER_MAX_DIPOLE,
)


def check_bdot(values):
    """Refuse a B-dot controller without magnetorquer limits."""
    if len(values['magnetorquer_max_dipole']) != 3:
        raise ParameterError('magnetorquer_max_dipole', 'the 3 per-axis limits (A m^2) are '
                             'needed, as the plant has them')


class BDotControllerNode(Node):
    """Commands ``magnetorquers/command`` from ``environment/magnetic_field`` to detumble."""

    def __init__(self, **kwargs):
        super().__init__('bdot_controller', **kwargs)
        values = DeclaredParameters(self, BDOT_PARAMETERS, check_bdot,
                                    self._apply_parameters).values
        self._law = BDotController(values['bdot_gain'], values['magnetorquer_max_dipole'])
        self._command = Vector3Stamped()  # frame_id '' = body axes
        self._publisher = self.create_publisher(Vector3Stamped, 'magnetorquers/command',
                                                OUTPUT_QOS)
        self.create_subscription(MagneticField, 'environment/magnetic_field', self._on_field,
                                 INPUT_QOS)
        self._state_log = Throttle(LOG_PERIOD_S)
        self.get_logger().info(f'B-dot gain {values["bdot_gain"]:g} A m^2 s/T, max dipole '
                               f'{values["magnetorquer_max_dipole"]} A m^2')

    def _apply_parameters(self, changes):
        if 'bdot_gain' in changes:
            self._law.gain = changes['bdot_gain']

    def _on_field(self, message):
        stamp_ns = nanoseconds_from_stamp(message.header.stamp)
        field = vector3_values(message.magnetic_field)
        dipole = self._law.dipole(stamp_ns * 1e-9, field)
        self._command.header.stamp = message.header.stamp
        set_vector3(self._command.vector, dipole)
        self._publisher.publish(self._command)
        if not self._state_log.due():
            return
        self.get_logger().info(
            f'|B| {math.hypot(*field) * 1e9:.0f} nT, dipole {math.hypot(*dipole):.3g} A m^2 at '
            f't = {stamp_ns * 1e-9:.2f} s')


def main(args=None):
    """Run bdot_controller; exit 2 with one line on a bad start-up parameter."""
    return run_node('bdot_controller', BDotControllerNode, args=args)


if __name__ == '__main__':
    sys.exit(main())
