# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The ROS-free core imports, every module of it, with rclpy and the ROS messages unimportable."""

import subprocess
import sys

from ros_harness import ROOT

# Run in a fresh interpreter: this one has rclpy loaded already (other tests, conftest).
PROBE = r"""
import importlib, pkgutil, sys

BLOCKED = ('rclpy', 'rosidl_runtime_py', 'builtin_interfaces', 'geometry_msgs', 'sensor_msgs',
           'std_msgs', 'std_srvs', 'rosgraph_msgs', 'diagnostic_msgs', 'rcl_interfaces',
           'nav_msgs', 'visualization_msgs', 'tf2_msgs', 'ament_index_python', 'rosbags')


class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in BLOCKED:
            raise ImportError(f'{name} is blocked: the core must not need ROS')
        return None


sys.meta_path.insert(0, Blocker())
import attitude_sim.core
names = [info.name for info in pkgutil.walk_packages(attitude_sim.core.__path__,
                                                      'attitude_sim.core.')]
for name in names:
    importlib.import_module(name)
loaded = sorted(m for m in sys.modules if m.split('.')[0] in BLOCKED)
assert not loaded, loaded
print(len(names))
"""


def test_every_core_module_imports_without_ros():
    result = subprocess.run([sys.executable, '-c', PROBE], capture_output=True, text=True,
                            cwd=str(ROOT), timeout=120)
    assert result.returncode == 0, result.stderr
    # rotations (a package and its modules), dynamics, integrators, simulator, pacing, control...
    assert int(result.stdout.strip()) >= 15, result.stdout
