# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The main job end to end: ``attitude_demo`` as installed, its bag and plot; the launch file.

The demo runs once (module fixture) as a user runs it, a subprocess of the installed console
script; its bag is then checked with ``rosbags`` and its final attitude against the target with
scipy's ``Rotation`` (independent of the controller's own error).
"""

import ast
import importlib.util
import math
import os
import re
import subprocess
import time

from attitude_sim.tools.demo import SettlingMonitor
import pytest
from ros_harness import EXECUTABLES, INSTALL_ENV, ROOT
from scipy.spatial.transform import Rotation
from test_recorder_plot import read_bag, stamp_of
import yaml

CI_LIMIT_S = 60.0
TARGET_DEG = (30.0, -20.0, 60.0)  # the demo's default (roll, pitch, yaw)
PERIOD_NS = 100_000_000  # the demo's 10 Hz
SAMPLE_TOPICS = ('/attitude/quaternion', '/attitude/euler', '/attitude/body_rates',
                 '/attitude/imu', '/attitude/angular_momentum', '/clock')
LAUNCH_FILE = ROOT / 'launch' / 'attitude_sim.launch.py'


@pytest.fixture(scope='module')
def demo(tmp_path_factory):
    """Run the installed attitude_demo once; return (returncode, stdout, wall s, run dir)."""
    output = tmp_path_factory.mktemp('demo')
    start = time.monotonic()
    result = subprocess.run([str(EXECUTABLES / 'attitude_demo'), '--output-dir', str(output)],
                            capture_output=True, text=True, timeout=CI_LIMIT_S + 30,
                            env={**os.environ, **INSTALL_ENV})
    wall_s = time.monotonic() - start
    runs = list(output.glob('demo_*'))
    assert len(runs) == 1, result.stdout + result.stderr
    return result, wall_s, runs[0]


def test_demo_settles_in_ci_time_and_says_where_everything_is(demo):
    result, wall_s, run_dir = demo
    assert result.returncode == 0, result.stdout + result.stderr
    assert wall_s < CI_LIMIT_S
    report = result.stdout
    settled = re.search(r'settled at t = ([0-9.]+) s \(simulation time\); final pointing '
                        r'error ([0-9.]+) deg', report)
    assert settled, report
    assert 0.0 < float(settled.group(1)) < 120.0 and float(settled.group(2)) < 0.1
    assert f'bag:  {run_dir / "bag"}' in report and f'plot: {run_dir / "plot.png"}' in report
    png = (run_dir / 'plot.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 50_000


def test_demo_bag_holds_every_plant_topic_without_a_gap(demo):
    _, _, run_dir = demo
    bag = run_dir / 'bag'
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['storage_identifier'] == 'mcap'
    messages = read_bag(bag)
    assert {'/diagnostics', '/torque', '/slew/error', *SAMPLE_TOPICS} <= set(messages)
    n = len(messages['/attitude/quaternion'])
    last_s = (n - 1) * PERIOD_NS * 1e-9
    assert last_s > 30.0  # a slew, not a stub
    for topic in SAMPLE_TOPICS:
        # Every sample from t = 0, exactly one publish period apart: counts = run length.
        assert [stamp_of(m) for _, m in messages[topic]] == \
            [k * PERIOD_NS for k in range(n)], topic
    # /diagnostics is shared: the plant's status every simulated second (the converter's too).
    assert [stamp_of(m) for _, m in messages['/diagnostics']
            if m.status[0].name.endswith(': attitude plant')] == \
        [k * 1_000_000_000 for k in range(math.floor(last_s) + 1)]
    # The controller answers states with their own stamps (it may skip some when behind, and
    # the first if its subscriptions were still matching when the plant started).
    torque_stamps = [stamp_of(m) for _, m in messages['/torque']]
    assert torque_stamps == sorted(set(torque_stamps)) and torque_stamps[0] < 10 * PERIOD_NS
    assert all(stamp % PERIOD_NS == 0 for stamp in torque_stamps)
    assert len(torque_stamps) > n / 4


def test_demo_final_attitude_is_the_target_within_a_tenth_of_a_degree(demo):
    _, _, run_dir = demo
    messages = read_bag(run_dir / 'bag')
    roll, pitch, yaw = (math.radians(v) for v in TARGET_DEG)
    target = Rotation.from_euler('ZYX', [yaw, pitch, roll])
    q = messages['/attitude/quaternion'][-1][1].quaternion
    assert math.degrees((target.inv() * Rotation.from_quat([q.x, q.y, q.z, q.w])).magnitude()) \
        < 0.1
    rates = messages['/attitude/body_rates'][-1][1].vector
    assert math.degrees(math.hypot(rates.x, rates.y, rates.z)) < 0.01


def test_settling_monitor_needs_the_whole_hold_inside_the_band():
    monitor = SettlingMonitor(error_limit=0.1, rate_limit=1.0, hold=2.0)
    samples = [(0.0, 0.5), (1.0, 0.05), (2.0, 0.2), (3.0, 0.05), (4.0, 0.01), (5.0, 0.01)]
    verdicts = [monitor.update(t, error, 0.0) for t, error in samples]
    assert verdicts == [False, False, False, False, False, True]
    assert monitor.inside_since == 3.0  # the settling time: inside ever since
    assert not monitor.update(6.0, 0.01, 2.0)  # rates too: out again


def _launch_arguments(tree):
    return {node.args[0].value for node in ast.walk(tree) if isinstance(node, ast.Call) and
            getattr(node.func, 'id', None) == 'DeclareLaunchArgument'}


def test_launch_file_is_valid_python_with_the_documented_arguments():
    tree = ast.parse(LAUNCH_FILE.read_text(), str(LAUNCH_FILE))
    functions = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    assert 'generate_launch_description' in functions
    executables = {keyword.value.value for node in ast.walk(tree) if isinstance(node, ast.Call)
                   for keyword in node.keywords if keyword.arg == 'executable'}
    assert executables == {'attitude_node', 'conversion_node', 'slew_controller'}
    assert {'namespace', 'use_controller', 'params_file'} <= _launch_arguments(tree)
    compile(tree, str(LAUNCH_FILE), 'exec')
    # Where ROS 2 launch is installed, also load it the way `ros2 launch` does.
    if importlib.util.find_spec('launch_ros') is not None:
        from launch import launch_description_sources
        description = launch_description_sources.get_launch_description_from_python_launch_file(
            str(LAUNCH_FILE))
        assert {argument.name for argument in description.get_launch_arguments()} == \
            _launch_arguments(tree)
