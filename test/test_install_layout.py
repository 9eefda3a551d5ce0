# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The colcon install is what `ros2 run attitude_sim <exe>` and the ament index need."""

import ast
import os
from pathlib import Path

from ament_index_python.packages import get_package_prefix, get_package_share_directory

ROOT = Path(__file__).resolve().parents[1]
INSTALL = ROOT / 'install' / 'attitude_sim'


def _console_scripts():
    """Return the console-script names declared in setup.py (parsed, not imported)."""
    tree = ast.parse((ROOT / 'setup.py').read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for key, value in zip(node.keys, node.values):
                if isinstance(key, ast.Constant) and key.value == 'console_scripts':
                    return [ast.literal_eval(item).split('=')[0].strip() for item in value.elts]
    raise AssertionError('setup.py declares no console_scripts')


def test_contract_executables_are_declared():
    assert {'attitude_node', 'conversion_node', 'attitude_convert'} <= set(_console_scripts())


def test_every_console_script_is_an_executable_in_lib_attitude_sim():
    for name in _console_scripts():
        exe = INSTALL / 'lib' / 'attitude_sim' / name
        assert exe.is_file(), f'{exe} missing: ros2 run would not find {name}'
        assert os.access(exe, os.X_OK), f'{exe} is not executable'


def test_ament_index_marker_package_xml_config_and_layouts_are_installed():
    share = INSTALL / 'share'
    assert (share / 'ament_index' / 'resource_index' / 'packages' / 'attitude_sim').is_file()
    assert (share / 'attitude_sim' / 'package.xml').read_bytes() == \
        (ROOT / 'package.xml').read_bytes()
    for source in (ROOT / 'config').glob('*.yaml'):
        assert (share / 'attitude_sim' / 'config' / source.name).read_bytes() == \
            source.read_bytes()
    assert list((ROOT / 'config').glob('*.yaml')), 'config/ has no parameter file'
    layouts = list((ROOT / 'layouts').iterdir())
    assert {p.suffix for p in layouts} == {'.rviz', '.json', '.xml'}
    for source in layouts:
        assert (share / 'attitude_sim' / 'layouts' / source.name).read_bytes() == \
            source.read_bytes(), source.name


def test_ament_index_resolves_to_this_install():
    # ros2 run looks the executable up under get_package_prefix(pkg)/lib/pkg.
    assert Path(get_package_prefix('attitude_sim')).resolve() == INSTALL.resolve()
    assert Path(get_package_share_directory('attitude_sim')).resolve() == \
        (INSTALL / 'share' / 'attitude_sim').resolve()
