# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""package.xml declares every package the installed code imports, and nothing it does not."""

import ast
import sys
import xml.etree.ElementTree as ElementTree

from attitude_sim.nodes.plant_topics import PLANT_TOPICS
from ros_harness import ROOT

# Python distributions under their rosdep keys; ROS packages are their own keys.
ROSDEP_KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy',
               'matplotlib': 'python3-matplotlib', 'rosbags': 'python3-rosbags-pip'}
# Imported only where available, with a stated fallback: tf2_msgs (TF is off without it, as with
# the PyPI ROS 2 wheels; attitude/odometry and attitude/pose carry the same pose).
OPTIONAL = {'tf2_msgs'}


def imported_packages():
    names = set()
    for path in [*(ROOT / 'attitude_sim').rglob('*.py'), *(ROOT / 'launch').glob('*.py')]:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names.update(alias.name.split('.')[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names.add(node.module.split('.')[0])
    # The plant imports its message types by the names in its topic table.
    names.update(topic.type_name.split('/')[0] for topic in PLANT_TOPICS)
    return {name for name in names
            if name not in sys.stdlib_module_names and name != 'attitude_sim'}


def declared(tag):
    root = ElementTree.parse(ROOT / 'package.xml').getroot()
    return {element.text.strip() for element in root.iter(tag)}


def test_every_import_is_an_exec_dependency_and_every_exec_dependency_is_imported():
    needed = {ROSDEP_KEYS.get(name, name) for name in imported_packages()}
    exec_depends = declared('exec_depend')
    assert needed - OPTIONAL <= exec_depends, sorted(needed - exec_depends)
    assert exec_depends <= needed, sorted(exec_depends - needed)
