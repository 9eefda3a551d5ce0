# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The main job end to end: ``attitude_demo`` as installed, its bag and plot; the launch file.

The demo slews the 12U CubeSat of ``config/cubesat_adcs.yaml`` with its reaction wheels.

The demo runs twice (module fixture) as a user runs it, a subprocess of the installed console
script; its bags are then checked with ``rosbags`` -- every sample answered, no gap, the two runs
bit-identical -- and its final attitude against the target with scipy's ``Rotation``
(independent of the controller's own error). Once more with ``--estimator``: the loop closed on
attitude_estimator, whose recorded estimates are checked against the ordering rule run on the
recorded sensors.
"""

import ast
import importlib.util
import math
import os
import re
import subprocess

from attitude_sim.core.sensors import AttitudeEstimator
from attitude_sim.nodes.estimator_inputs import checked_attitude, OrderedEstimator
from attitude_sim.tools.demo import last_sample_index, SettlingMonitor
import pytest
from ros_harness import EXECUTABLES, INSTALL_ENV, ROOT, statuses
from rosbags.highlevel import AnyReader
from scipy.spatial.transform import Rotation
from test_recorder_plot import read_bag, stamp_of
import yaml

RUN_LIMIT_S = 240.0  # the demo's own wall limit is 50 s; this only catches a hang
TARGET_DEG = (30.0, -20.0, 60.0)  # the demo's default (roll, pitch, yaw)
PERIOD_NS = 20_000_000  # the configuration's 50 Hz
SAMPLE_TOPICS = ('/attitude/quaternion', '/attitude/euler', '/attitude/body_rates',
                 '/attitude/imu', '/attitude/angular_momentum', '/attitude/odometry',
                 '/attitude/pose', '/clock', '/wheels/state', '/orbit/position',
                 '/orbit/velocity', '/attitude/lvlh_quaternion', '/environment/magnetic_field')
# What the plant and the controller (on the wheels) publish; with the converter's outputs, all
# deterministic.
DETERMINISTIC_TOPICS = (*SAMPLE_TOPICS, '/wheels/command', '/slew/error',
                        '/attitude_converter/euler_out', '/attitude_converter/axis_angle_out')
LAUNCH_FILE = ROOT / 'launch' / 'attitude_sim.launch.py'
CONFIG = ROOT / 'config' / 'cubesat_adcs.yaml'


@pytest.fixture(scope='module')
def demos(tmp_path_factory):
    """Run the installed attitude_demo twice; return [(completed process, run dir), ...]."""
    runs = []
    for number in range(2):
        output = tmp_path_factory.mktemp(f'demo{number}')
        result = subprocess.run([str(EXECUTABLES / 'attitude_demo'), '--output-dir',
                                 str(output)], capture_output=True, text=True,
                                timeout=RUN_LIMIT_S, env={**os.environ, **INSTALL_ENV})
        directories = list(output.glob('demo_*'))
        assert len(directories) == 1, result.stdout + result.stderr
        runs.append((result, directories[0]))
    return runs


def raw_messages(bag):
    """Return ``{topic: [serialized bytes, ...]}`` of a bag, in log order."""
    messages = {}
    with AnyReader([bag]) as reader:
        for connection, _, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(bytes(raw))
    return messages


def test_demo_settles_and_says_where_everything_is(demos):
    for result, run_dir in demos:
        assert result.returncode == 0, result.stdout + result.stderr
        report = result.stdout
        settled = re.search(r'settled at t = ([0-9.]+) s \(simulation time\); final pointing '
                            r'error ([0-9.]+) deg', report)
        assert settled, report
        assert 0.0 < float(settled.group(1)) < 120.0 and float(settled.group(2)) < 0.1
        assert f'bag:  {run_dir / "bag"}' in report and f'plot: {run_dir / "plot.png"}' in report
        png = (run_dir / 'plot.png').read_bytes()
        assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 50_000
        # With the wheels' row of panels (speeds, applied torques) and the sensors' (truth
        # against measured).
        assert (int.from_bytes(png[16:20], 'big'), int.from_bytes(png[20:24], 'big')) == \
            (1300, 1600)


def test_demo_bag_holds_every_sample_answered_without_a_gap(demos):
    _, run_dir = demos[0]
    bag = run_dir / 'bag'
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['storage_identifier'] == 'mcap'
    messages = read_bag(bag)
    assert {'/diagnostics', *DETERMINISTIC_TOPICS} <= set(messages)
    n = len(messages['/attitude/quaternion'])
    last_s = (n - 1) * PERIOD_NS * 1e-9
    assert last_s > 30.0  # a slew, not a stub
    # The run stopped at the end of a 5 s stretch: the last sample at or before it.
    assert n == last_sample_index(round(math.ceil(last_s / 5.0) * 5e9), 50.0) + 1
    for topic in DETERMINISTIC_TOPICS:
        # Every sample from t = 0, exactly one control period apart; in lockstep the controller
        # (and the converter) answered each one, with its stamp.
        assert [stamp_of(m) for _, m in messages[topic]] == \
            [k * PERIOD_NS for k in range(n)], topic
    # The markers at their own 5 Hz of simulation time, each the state of one sample.
    markers = [{stamp_of(m) for m in message.markers} for _, message in
               messages['/attitude/markers']]
    assert all(len(stamps) == 1 for stamps in markers)
    marker_stamps = [stamps.pop() for stamps in markers]
    assert len(marker_stamps) > 5 * 30
    assert marker_stamps == [k * 200_000_000 for k in range(len(marker_stamps))]
    # The plant's state status once per simulated second (its pace status is on wall time).
    assert [stamp_of(m) for _, m in messages['/diagnostics'] if statuses([m], 'attitude plant')] \
        == [k * 1_000_000_000 for k in range(math.floor(last_s) + 1)]


def test_two_demo_runs_record_bit_identical_plant_and_controller_messages(demos):
    first, second = (raw_messages(run_dir / 'bag') for _, run_dir in demos)
    for topic in DETERMINISTIC_TOPICS:
        assert first[topic] == second[topic], topic
    # The plant's state status too; its pace status (achieved factor, ...) and the converter's
    # status measure the wall clock and are not expected to repeat.
    plant = [read_bag_statuses(run_dir / 'bag') for _, run_dir in demos]
    assert plant[0] == plant[1] and len(plant[0]) > 30


def read_bag_statuses(bag):
    """Return the plant's state statuses of a bag as (name, level, message, values)."""
    return [(s.name, s.level, s.message, tuple((kv.key, kv.value) for kv in s.values))
            for s in statuses([m for _, m in read_bag(bag)['/diagnostics']], 'attitude plant')]


def test_demo_final_attitude_is_the_target_within_a_tenth_of_a_degree(demos):
    _, run_dir = demos[0]
    messages = read_bag(run_dir / 'bag')
    roll, pitch, yaw = (math.radians(v) for v in TARGET_DEG)
    target = Rotation.from_euler('ZYX', [yaw, pitch, roll])
    q = messages['/attitude/quaternion'][-1][1].quaternion
    assert math.degrees((target.inv() * Rotation.from_quat([q.x, q.y, q.z, q.w])).magnitude()) \
        < 0.1
    rates = messages['/attitude/body_rates'][-1][1].vector
    assert math.degrees(math.hypot(rates.x, rates.y, rates.z)) < 0.01
    # The wheels did it: nothing used the torque input, and the wheels left their bias.
    assert '/torque' not in messages
    speeds = messages['/wheels/state'][-1][1].velocity
    assert max(abs(v - w) for v, w in zip(speeds, (100.0, -100.0, 100.0, -100.0))) > 50.0


@pytest.fixture(scope='module')
def estimator_demo(tmp_path_factory):
    """Run the installed attitude_demo once with --estimator; return (process, run dir)."""
    output = tmp_path_factory.mktemp('estimator')
    result = subprocess.run([str(EXECUTABLES / 'attitude_demo'), '--estimator', '--output-dir',
                             str(output)], capture_output=True, text=True, timeout=RUN_LIMIT_S,
                            env={**os.environ, **INSTALL_ENV})
    directories = list(output.glob('demo_*'))
    assert len(directories) == 1, result.stdout + result.stderr
    return result, directories[0]


def test_demo_on_the_estimator_settles_every_sample_answered_with_the_rules_estimates(
        estimator_demo):
    result, run_dir = estimator_demo
    assert result.returncode == 0, result.stdout + result.stderr
    settled = re.search(r'settled at t = ([0-9.]+) s \(simulation time\); final pointing '
                        r'error ([0-9.]+) deg', result.stdout)
    assert settled and float(settled.group(2)) < 0.1, result.stdout
    assert 'attitude error against the truth: estimate rms' in result.stdout
    png = (run_dir / 'plot.png').read_bytes()
    # The wheels' row and the row of truth against measured against estimated.
    assert (int.from_bytes(png[16:20], 'big'), int.from_bytes(png[20:24], 'big')) == \
        (1300, 1600)
    messages = read_bag(run_dir / 'bag')
    n = len(messages['/attitude/quaternion'])
    for topic in (*DETERMINISTIC_TOPICS, '/sensors/gyro', '/estimate/quaternion',
                  '/estimate/body_rates'):
        # In lockstep through the estimator: the gyro, the estimate and the controller's answer
        # at every sample from t = 0.
        assert [stamp_of(m) for _, m in messages[topic]] == \
            [k * PERIOD_NS for k in range(n)], topic
    # The tracker at its 5 Hz, but for its outages (the Sun in its exclusion cone).
    trackers = messages['/sensors/star_tracker']
    stamps = [stamp_of(m) for _, m in trackers]
    assert set(stamps) <= {k * 200_000_000 for k in range(n)} and len(stamps) > 5 * 10

    # The estimates are the ordering rule's on the recorded sensors, to the last bit: none was
    # stale or lost in the live graph.
    sensors = yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters']
    inputs = OrderedEstimator(lambda: AttitudeEstimator(
        sensors['gyro.angle_random_walk'], sensors['gyro.rate_random_walk'],
        initial_quaternion=(0.0, 0.0, 0.0, 1.0)), sensors['star_tracker.mounting_quaternion'])
    events = sorted([(stamp_of(m), 1, m) for _, m in trackers] +
                    [(stamp_of(m), 0, m) for _, m in messages['/sensors/gyro']],
                    key=lambda event: event[:2])
    estimates = []
    for stamp, is_tracker, m in events:
        if is_tracker:
            q = m.orientation
            inputs.tracker(stamp, *checked_attitude((q.x, q.y, q.z, q.w),
                                                    m.orientation_covariance))
        else:
            w = m.angular_velocity
            estimates.append(inputs.gyro(stamp, (w.x, w.y, w.z)))
    assert [(q.x, q.y, q.z, q.w) for q in (m.quaternion for _, m in
                                           messages['/estimate/quaternion'])] == \
        [e.quaternion for e in estimates]
    assert [(v.x, v.y, v.z) for v in (m.vector for _, m in messages['/estimate/body_rates'])] \
        == [e.body_rates for e in estimates]

    # Close to the truth once the first tracker measurements are in, and the truth settled.
    arcsec = math.degrees(1.0) * 3600
    truth = [m.quaternion for _, m in messages['/attitude/quaternion']]
    errors = [(Rotation.from_quat(e.quaternion).inv() *
               Rotation.from_quat([q.x, q.y, q.z, q.w])).magnitude() * arcsec
              for e, q in zip(estimates, truth)][50:]  # from t = 1 s
    assert max(errors) < 120 and math.sqrt(sum(e * e for e in errors) / len(errors)) < 30
    roll, pitch, yaw = (math.radians(v) for v in TARGET_DEG)
    target = Rotation.from_euler('ZYX', [yaw, pitch, roll])
    q = messages['/attitude/quaternion'][-1][1].quaternion
    assert math.degrees((target.inv() * Rotation.from_quat([q.x, q.y, q.z, q.w])).magnitude()) \
        < 0.1


def test_last_sample_index_follows_the_plant_grid():
    # Samples at floor(k 1e9 / rate) ns: at 3 Hz 0, 333333333, 666666666, 1000000000, ...
    assert last_sample_index(0, 3.0) == 0
    assert last_sample_index(333_333_332, 3.0) == 0
    assert last_sample_index(333_333_333, 3.0) == 1
    assert last_sample_index(999_999_999, 3.0) == 2
    assert last_sample_index(5_000_000_000, 50.0) == 250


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
    assert executables == {'attitude_node', 'conversion_node', 'slew_controller', 'rviz2'}
    assert {'namespace', 'use_controller', 'params_file', 'rviz'} <= _launch_arguments(tree)
    compile(tree, str(LAUNCH_FILE), 'exec')
    # Where ROS 2 launch is installed, also load it the way `ros2 launch` does.
    if importlib.util.find_spec('launch_ros') is not None:
        from launch import launch_description_sources
        description = launch_description_sources.get_launch_description_from_python_launch_file(
            str(LAUNCH_FILE))
        assert {argument.name for argument in description.get_launch_arguments()} == \
            _launch_arguments(tree)
