# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The shipped RViz2, Foxglove and PlotJuggler layouts name only what the package publishes.

Each layout is parsed as its tool reads it (YAML, JSON, Qt's XML), every topic it names must be
in the package's own topic table (the plant's, plus the controller's and converter's outputs)
with the type its display or panel expects, and every plotted field must exist in that type.
PlotJuggler's and Foxglove's diagnostics entries are checked against a status the plant really
publishes. So a renamed topic or field fails here instead of leaving a layout silently empty.
"""

import ast
import json
import xml.etree.ElementTree as ElementTree

from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.plant_topics import PLANT_TOPICS, published_topics
from attitude_sim.nodes.visualization import (AXES_NAMESPACE, BODY_NAMESPACE,
                                              MOMENTUM_NAMESPACE)
from attitude_sim.tools.recorder import DEFAULT_TOPICS
from diagnostic_msgs.msg import DiagnosticArray
import pytest
from ros_harness import Collector, DEADLINE_S, ROOT, ros_context, spin_until, statuses
from test_attitude_node import FAST, plant, rclpy_node
import yaml

LAYOUTS = ROOT / 'layouts'
RVIZ = LAYOUTS / 'attitude_sim.rviz'
FOXGLOVE = LAYOUTS / 'attitude_sim.foxglove.json'
PLOTJUGGLER = LAYOUTS / 'attitude_sim.plotjuggler.xml'
LAUNCH_FILE = ROOT / 'launch' / 'attitude_sim.launch.py'
# What the package publishes: the plant's table (TF included: where tf2_msgs exists it is
# published) and the recorder's list, which adds the controller's and converter's outputs.
PUBLISHED = {name if name.startswith('/') else '/' + name: kind for name, kind in
             {**DEFAULT_TOPICS, **{t.topic: t.type_name for t in PLANT_TOPICS}}.items()}
RVIZ_DISPLAY_TYPES = {'rviz_default_plugins/Odometry': 'nav_msgs/msg/Odometry',
                      'rviz_default_plugins/Pose': 'geometry_msgs/msg/PoseStamped',
                      'rviz_default_plugins/MarkerArray': 'visualization_msgs/msg/MarkerArray'}
# What Foxglove's 3D panel draws (of the types the package publishes).
FOXGLOVE_3D_TYPES = {'geometry_msgs/msg/PoseStamped', 'visualization_msgs/msg/MarkerArray',
                     'tf2_msgs/msg/TFMessage'}
DIAGNOSTICS_TYPE = 'diagnostic_msgs/msg/DiagnosticArray'


def field_value(type_name, fields):
    """Return the default value at ``fields`` (attribute names) of a fresh ``type_name``."""
    value = message_class(type_name)()
    for name in fields:
        assert name in value.get_fields_and_field_types(), (type_name, fields, name)
        value = getattr(value, name)
    return value


def assert_numeric_field(topic, fields):
    assert topic in PUBLISHED, f'{topic} is not a topic the package publishes'
    assert isinstance(field_value(PUBLISHED[topic], fields), float), (topic, fields)


@pytest.fixture(scope='module')
def plant_status():
    """Return ``(hardware_id, name, keys)`` of the plant's state status, as really published."""
    with ros_context() as (context, executor):
        executor.add_node(plant(context, **FAST))
        probe = rclpy_node(context)
        executor.add_node(probe)
        got = Collector(probe, {'/diagnostics': DiagnosticArray})
        spin_until(executor, lambda: statuses(got.messages['/diagnostics'], 'attitude plant'),
                   DEADLINE_S, 'the plant state status')
    status = statuses(got.messages['/diagnostics'], 'attitude plant')[0]
    return status.hardware_id, status.name, {kv.key for kv in status.values}


def test_the_rviz_config_shows_odometry_pose_and_markers_in_the_world_frame():
    config = yaml.safe_load(RVIZ.read_text())
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == 'world'  # the default inertial frame
    displays = {d['Class']: d for d in manager['Displays']}
    assert set(RVIZ_DISPLAY_TYPES) <= set(displays)
    for display in manager['Displays']:
        if 'Topic' not in display:
            continue
        topic = display['Topic']['Value']
        assert PUBLISHED.get(topic) == RVIZ_DISPLAY_TYPES[display['Class']], display['Name']
        # The plant's QoS: reliable, volatile.
        assert display['Topic']['Reliability Policy'] == 'Reliable'
        assert display['Topic']['Durability Policy'] == 'Volatile'
    assert displays['rviz_default_plugins/Odometry']['Shape']['Value'] == 'Axes'
    assert displays['rviz_default_plugins/Pose']['Shape'] == 'Axes'
    assert set(displays['rviz_default_plugins/MarkerArray']['Namespaces']) == \
        {BODY_NAMESPACE, AXES_NAMESPACE, MOMENTUM_NAMESPACE}


def test_the_foxglove_layout_draws_and_plots_only_published_topics_and_fields(plant_status):
    layout = json.loads(FOXGLOVE.read_text())
    panels = layout['configById']
    kinds = {panel_id.split('!')[0] for panel_id in panels}
    assert {'3D', 'Plot', 'DiagnosticSummary', 'DiagnosticStatusPanel'} <= kinds

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node['first']) + \
            leaves(node['second'])
    assert sorted(leaves(layout['layout'])) == sorted(panels)  # every panel is placed
    plotted = set()
    for panel_id, config in panels.items():
        kind = panel_id.split('!')[0]
        if kind == '3D':
            assert config['followTf'] == 'world'
            for topic, settings in config['topics'].items():
                assert PUBLISHED.get(topic) in FOXGLOVE_3D_TYPES, topic
                assert settings['visible']
        elif kind == 'Plot':
            for path in config['paths']:
                topic, _, fields = path['value'].partition('.')
                assert_numeric_field(topic, fields.split('.'))
                assert path['timestampMethod'] == 'headerStamp'  # simulation time
                plotted.add(topic)
        else:
            assert PUBLISHED.get(config['topicToRender']) == DIAGNOSTICS_TYPE
            if kind == 'DiagnosticStatusPanel':
                hardware_id, name, _ = plant_status
                assert (config['selectedHardwareId'], config['selectedName']) == \
                    (hardware_id, name)
    assert {'/attitude/pose', '/attitude/markers'} <= set(panels['3D!attitude']['topics'])
    assert {'/attitude/euler', '/attitude/body_rates', '/torque', '/slew/error'} <= plotted


def plotjuggler_curves(root):
    return [curve.get('name') for curve in root.iter('curve')]


def split_curve(name):
    """Return ``(topic, fields)`` of a PlotJuggler series name: the longest published prefix."""
    topic = max((t for t in PUBLISHED if name.startswith(t + '/')), key=len, default=None)
    assert topic is not None, f'{name}: no topic the package publishes'
    return topic, name[len(topic) + 1:]


def test_the_plotjuggler_layout_plots_only_published_fields(plant_status):
    root = ElementTree.parse(PLOTJUGGLER).getroot()
    assert root.tag == 'root'
    (widget,) = root.iter('tabbed_widget')
    assert (widget.get('name'), widget.get('parent')) == ('Main Window', 'main_window')
    curves = plotjuggler_curves(root)
    assert len(curves) >= 12
    topics = set()
    hardware_id, name, keys = plant_status
    for curve in curves:
        topic, fields = split_curve(curve)
        topics.add(topic)
        if topic == '/diagnostics':
            # PlotJuggler names a status value /diagnostics/<hardware_id>/<name>/<key>.
            assert fields.startswith(f'{hardware_id}/{name}/'), curve
            assert fields[len(f'{hardware_id}/{name}/'):] in keys, curve
        else:
            assert_numeric_field(topic, fields.split('/'))
    for plugin in root.iter('plugin'):
        selected = plugin.find('selected_topics').get('value').split(';')
        assert set(selected) == topics, plugin.get('ID')
        assert plugin.find('use_header_stamp').get('value') == 'true'
    assert root.find('previouslyLoaded_Streamer').get('name') == 'ROS2 Topic Subscriber'


def test_a_renamed_field_or_topic_would_fail_the_checks():
    # The checks themselves, on names that do not exist.
    with pytest.raises(AssertionError):
        assert_numeric_field('/attitude/euler', ['vector', 'w'])
    with pytest.raises(AssertionError):
        assert_numeric_field('/attitude/eulers', ['vector', 'x'])
    with pytest.raises(AssertionError):
        split_curve('/attitude/gyro/vector/x')
    assert split_curve('/attitude/odometry/twist/twist/angular/x') == \
        ('/attitude/odometry', 'twist/twist/angular/x')


def test_what_the_layouts_show_of_the_plant_is_published_without_tf_too():
    # The views must work on an install without tf2_msgs (TF off): no plant topic they name
    # may be TF.
    rviz = [d['Topic']['Value'] for d in
            yaml.safe_load(RVIZ.read_text())['Visualization Manager']['Displays'] if 'Topic' in d]
    foxglove = [path['value'].partition('.')[0]
                for config in json.loads(FOXGLOVE.read_text())['configById'].values()
                for path in config.get('paths', [])]
    foxglove += list(json.loads(FOXGLOVE.read_text())['configById']['3D!attitude']['topics'])
    plotjuggler = [split_curve(c)[0]
                   for c in plotjuggler_curves(ElementTree.parse(PLOTJUGGLER).getroot())]
    plant = {'/' + t.topic.lstrip('/') for t in PLANT_TOPICS}
    without_tf = {'/' + t.lstrip('/') for t, _ in published_topics().items()
                  if not t.startswith('/tf')}
    for named in (rviz, foxglove, plotjuggler):
        shown = {t for t in named if t in plant}
        assert shown and shown <= without_tf, named


def test_the_launch_file_offers_rviz_with_the_shipped_config():
    tree = ast.parse(LAUNCH_FILE.read_text(), str(LAUNCH_FILE))
    arguments = {node.args[0].value: node for node in ast.walk(tree)
                 if isinstance(node, ast.Call) and
                 getattr(node.func, 'id', None) == 'DeclareLaunchArgument'}
    assert 'rviz' in arguments
    default = {k.arg: k.value.value for k in arguments['rviz'].keywords}['default_value']
    assert default == 'false'
    constants = {node.targets[0].id: node.value for node in tree.body
                 if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name)}
    # Installed from layouts/ by setup.py into share/attitude_sim/layouts/.
    assert ROOT / ast.literal_eval(constants['RVIZ_CONFIG']) == RVIZ
    strings = {node.value for node in ast.walk(tree) if isinstance(node, ast.Constant)}
    assert 'rviz2' in strings and any('not installed' in str(s) for s in strings)
