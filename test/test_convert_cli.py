# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_convert as a user runs it: subprocesses, --json checked against scipy, bad input.

scipy's ``Rotation`` is the oracle: ``as_matrix()`` is ``R`` (our ``C`` is its transpose),
quaternions scalar-last, our intrinsic ``'321'`` its uppercase ``'ZYX'``.
"""

import contextlib
import io
import json
import math
import os
from pathlib import Path
import subprocess
import sys

from attitude_sim.core.rotations import EULER_SEQUENCES
from attitude_sim.tools import convert_cli
import numpy as np
import pytest
from ros_harness import EXECUTABLES, INSTALLED_SITE_PACKAGES
from scipy.spatial.transform import Rotation
from test_rotations_support import scipy_sequence

ROOT = Path(__file__).resolve().parents[1]


def run(*args, executable=None):
    """Run the CLI (the source tree's module unless ``executable``); return the process."""
    command = [str(executable)] if executable else [sys.executable, '-m',
                                                    'attitude_sim.tools.convert_cli']
    # The source tree's module runs the sources; an installed script its own install.
    first = INSTALLED_SITE_PACKAGES if executable else ROOT
    env = {**os.environ, 'PYTHONPATH': os.pathsep.join(
        [str(first), os.environ.get('PYTHONPATH', '')])}
    return subprocess.run(command + [str(a) for a in args], capture_output=True, text=True,
                          timeout=30, env=env)


def convert(*args):
    done = run(*args, '--json')
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def assert_all_match(result, rotation, sequence='321', degrees=False):
    """Every representation in ``result`` is ``rotation`` (scipy), by independent formulas."""
    q = rotation.as_quat()
    q = q * (1.0 if q[3] >= 0 else -1.0)
    assert np.allclose(result['quaternion'], q, atol=1e-12)
    assert np.allclose(result['euler_parameters']['epsilon'], q[:3], atol=1e-12)
    assert result['euler_parameters']['eta'] == pytest.approx(q[3], abs=1e-12)
    assert np.allclose(result['rotation_matrix'], rotation.as_matrix(), atol=1e-12)
    assert np.allclose(result['dcm'], rotation.as_matrix().T, atol=1e-12)
    for key, seq in (('euler', sequence), ('euler_321', '321')):
        euler = result[key]
        assert euler['sequence'] == seq and euler['degrees'] is degrees
        assert np.allclose(euler['angles'], rotation.as_euler(scipy_sequence(seq), degrees),
                           atol=1e-9)
    axis_angle = result['axis_angle']
    rotvec = rotation.as_rotvec()
    angle = np.linalg.norm(rotvec)
    assert axis_angle['regime'] == 'general'
    assert axis_angle['angle'] == pytest.approx(math.degrees(angle) if degrees else angle,
                                                abs=1e-9)
    assert np.allclose(axis_angle['axis'], rotvec / angle, atol=1e-12)
    assert np.allclose(result['rotation_vector'], rotvec, atol=1e-12)
    assert result['warnings'] == []


@pytest.mark.parametrize('sequence', sorted(EULER_SEQUENCES))
def test_euler_input_of_every_sequence_matches_scipy(sequence):
    rng = np.random.default_rng(int(sequence))
    rotation = Rotation.random(random_state=rng)
    angles = rotation.as_euler(scipy_sequence(sequence), degrees=True)
    result = convert('euler', sequence, *angles, '--degrees')
    # Without --sequence, `euler` holds the input's own sequence.
    assert_all_match(result, rotation, sequence, degrees=True)


def test_quaternion_dcm_and_axis_angle_inputs_match_scipy():
    rotation = Rotation.from_rotvec([0.3, -1.1, 0.7])
    q = rotation.as_quat()
    assert_all_match(convert('quaternion', *q), rotation)
    assert_all_match(convert('quaternion', *q, '--sequence', '231'), rotation, '231')
    assert_all_match(convert('dcm', *rotation.as_matrix().T.ravel(), '--sequence', '313'),
                     rotation, '313')
    rotvec = rotation.as_rotvec()
    angle = np.linalg.norm(rotvec)
    assert_all_match(convert('axis-angle', *(rotvec / angle), math.degrees(angle), '--degrees'),
                     rotation, degrees=True)


def test_the_lecture_rotation_about_x_gives_its_dcm_in_text_and_json():
    phi = 30.0
    c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))
    expected = [[1, 0, 0], [0, c, s], [0, -s, c]]
    for args in (('axis-angle', 1, 0, 0, phi, '--degrees'), ('euler', 321, 0, 0, phi,
                                                             '--degrees')):
        assert np.allclose(convert(*args)['dcm'], expected, atol=1e-15), args
    text = run('axis-angle', 1, 0, 0, phi, '--degrees').stdout.splitlines()
    rows = text[text.index('DCM C = R^T (inertial -> body components):') + 1:][:3]
    assert np.allclose([[float(v) for v in row.split()] for row in rows], expected, rtol=0,
                       atol=1e-12)
    assert rows[0].split() == ['1', '0', '0']  # plain numbers, round-off zeros shown as 0


@pytest.mark.parametrize('axis', [(-1, -2, 2), (0, -1, 0), (0, 0, -5), (0, 3, -4)])
def test_a_half_turn_recovers_its_axis_with_the_sign_rule(axis):
    unit = np.array(axis, dtype=float) / np.linalg.norm(axis)
    canonical = unit * np.sign(unit[np.flatnonzero(unit)[0]])  # first non-zero positive
    dcm = 2.0 * np.outer(unit, unit) - np.eye(3)  # C = -I + 2 a a^T at phi = pi
    for result in (convert('axis-angle', *axis, math.pi), convert('dcm', *dcm.ravel())):
        axis_angle = result['axis_angle']
        assert axis_angle['regime'] == 'pi'
        assert axis_angle['angle'] == pytest.approx(math.pi, abs=1e-12)
        assert np.allclose(axis_angle['axis'], canonical, atol=1e-12)
        assert np.allclose(result['dcm'], dcm, atol=1e-12)


def test_identity_names_the_zero_regime():
    result = convert('quaternion', 0, 0, 0, 1)
    assert result['axis_angle']['regime'] == 'zero' and result['axis_angle']['angle'] == 0.0
    assert np.linalg.norm(result['axis_angle']['axis']) == pytest.approx(1.0)
    assert result['dcm'] == [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    assert 'axis undefined' in run('quaternion', 0, 0, 0, 1).stdout


def test_gimbal_lock_is_flagged_and_the_angles_still_give_the_rotation():
    result = convert('euler', 321, 30, 90, 10, '--degrees')
    yaw, pitch, roll = result['euler_321']['angles']
    assert result['euler_321']['singular'] and roll == 0.0 and pitch == pytest.approx(90.0)
    rebuilt = Rotation.from_euler('ZYX', [yaw, pitch, roll], degrees=True).as_matrix()
    assert np.allclose(rebuilt.T, result['dcm'], atol=1e-12)  # matrices, not angles
    assert any('gimbal lock' in w for w in result['warnings'])
    assert 'gimbal lock' in run('euler', 321, 30, 90, 10, '--degrees').stdout


def test_warnings_for_non_unit_quaternion_and_slightly_non_orthonormal_dcm():
    result = convert('quaternion', 0, 0, 2, 0)
    assert np.allclose(result['quaternion'], [0, 0, 1, 0])
    assert any('normalised' in w for w in result['warnings'])
    # Typed with three decimals: projected to the nearest rotation, with a warning.
    result = convert('dcm', 1, 0, 0, 0, 0.866, 0.5, 0, -0.5, 0.866)
    assert any('projected' in w for w in result['warnings'])
    assert result['axis_angle']['angle'] == pytest.approx(math.radians(30), abs=1e-3)
    assert np.allclose(np.array(result['dcm']) @ np.array(result['dcm']).T, np.eye(3),
                       atol=1e-14)
    # Negative numbers in scientific notation are values, not options.
    result = convert('quaternion', '-1e-3', '-0', '-.5E-1', 1)
    assert np.allclose(result['quaternion'], np.array([-1e-3, 0, -0.05, 1]) /
                       math.hypot(1e-3, 0.05, 1), rtol=0, atol=1e-15)


@pytest.mark.parametrize('args, words', [
    (('quaternion', 0, 0, 1), ('quaternion takes 4 values', 'got 3')),
    (('quaternion', 0, 0, 'one', 1), ("'one' is not a number",)),
    (('quaternion', 0, 0, 0, 0), ('zero quaternion',)),
    (('quaternion', 'nan', 0, 0, 1), ('finite',)),
    (('euler', 322, 1, 2, 3), ("unknown Euler sequence '322'",)),
    (('euler', 321, 1, 2, 3, '--sequence', 'zyx'), ("unknown Euler sequence 'zyx'",)),
    (('dcm', 1, 0, 0, 0, 1, 0, 0, 0, -1), ('det', 'reflection')),
    (('dcm', 1, 0.1, 0, 0, 1, 0, 0, 0, 1), ('not orthonormal',)),
    (('dcm', 1, 0, 0, 0, 1, 0, 0, 0), ('dcm takes 9 values',)),
    (('axis-angle', 0, 0, 0, 1), ('zero axis',)),
    (('rotor', 1, 2), ('invalid choice',)),
    (('quaternion', 0, 0, 0, 1, '--frobnicate'), ('unrecognized arguments',)),
    ((), ('KIND',)),
])
def test_bad_input_is_one_line_on_stderr_and_exit_2(args, words):
    done = run(*args)
    assert done.returncode == 2 and done.stdout == ''
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith('attitude_convert: error: ')
    assert all(word in lines[0] for word in words), lines[0]


def test_options_may_come_before_or_after_the_input_kind():
    before = json.loads(run('--json', '--degrees', '--sequence', '313', 'euler', 321, 10, 20,
                            30).stdout)
    after = convert('euler', 321, 10, 20, 30, '--degrees', '--sequence', '313')
    assert before == after and after['euler']['sequence'] == '313'
    assert after['euler_321']['angles'] == pytest.approx([10, 20, 30])


def test_help_shows_examples_and_the_json_keys():
    done = run('--help')
    assert done.returncode == 0
    for text in ('examples:', 'euler 321', '--json keys', 'euler_321', 'exit status'):
        assert text in done.stdout, text
    sub = run('euler', '--help')
    assert sub.returncode == 0 and '--degrees' in sub.stdout and '--sequence' in sub.stdout


def test_the_installed_console_script_runs_without_a_ros_graph():
    executable = EXECUTABLES / 'attitude_convert'
    done = run('euler', 321, 90, 0, 0, '--degrees', '--json', executable=executable)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert np.allclose(result['quaternion'], [0, 0, math.sqrt(0.5), math.sqrt(0.5)],
                       atol=1e-15)
    assert run('quaternion', 0, 0, 0, 0, executable=executable).returncode == 2


def run_main(*args):
    """Run the CLI's main() in this process; return (exit status, stdout, stderr)."""
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = convert_cli.main([str(a) for a in args])
    return status, stdout.getvalue(), stderr.getvalue()


def test_numbers_at_the_edges_of_the_float_range_convert():
    # Norms beyond 1.8e308 (scaled before squaring), angles near 1e308 (no sum of two angles is
    # formed): the same rotation as at an ordinary scale, by scipy.
    result = convert('quaternion', 1e308, 1e308, 1e308, 1e308)
    assert result['quaternion'] == pytest.approx([0.5] * 4, abs=1e-16)
    assert any('normalised' in w for w in result['warnings'])
    assert_all_match({**result, 'warnings': []}, Rotation.from_quat([0.5] * 4))
    result = convert('euler', 321, 1e308, 0, 1e308)
    assert_all_match(result, Rotation.from_euler('ZYX', [1e308, 0.0, 1e308]))
    result = convert('axis-angle', 1.5e308, 1.5e308, 0, 1)
    assert_all_match({**result, 'warnings': []},
                     Rotation.from_rotvec(np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)))
    done = run('dcm', 1e200, 0, 0, 0, 1e200, 0, 0, 0, 1e200)
    assert done.returncode == 2 and done.stdout == ''
    assert done.stderr.splitlines() == [
        'attitude_convert: error: dcm is not orthonormal: max|C C^T - I| = inf > 0.001']


@pytest.mark.parametrize('sequence', sorted(EULER_SEQUENCES))
def test_a_noisy_dcm_at_gimbal_lock_is_flagged_at_and_beyond_the_exact_tolerance(sequence):
    # C at the lock of `sequence`, its +-1 entry shrunk by `noise`: max|C C^T - I| = 2 noise.
    # At 4e-10 (within the 1e-9 accepted as exact) and at 1e-6 (projected with a warning) the
    # rotation it stands for is at the lock: flagged, third angle 0, and the angles give the
    # exact matrix back.
    tait_bryan = sequence[0] != sequence[2]
    middle = 90.0 if tait_bryan else 180.0
    exact = Rotation.from_euler(scipy_sequence(sequence), [25.0, middle, -40.0],
                                degrees=True).as_matrix().T
    first, third = int(sequence[0]) - 1, int(sequence[2]) - 1
    row, column = (third, first) if tait_bryan else (first, first)
    for noise, projected in ((4e-10, False), (1e-6, True)):
        noisy = exact.copy()
        noisy[row, column] -= math.copysign(noise, noisy[row, column])
        status, stdout, stderr = run_main('dcm', *noisy.ravel(), '--sequence', sequence,
                                          '--json')
        assert (status, stderr) == (0, '')
        result = json.loads(stdout)
        euler = result['euler']
        assert euler['singular'] and euler['angles'][2] == 0.0, (noise, euler)
        rebuilt = Rotation.from_euler(scipy_sequence(sequence), euler['angles']).as_matrix().T
        assert np.allclose(rebuilt, exact, rtol=0, atol=1e-12)
        assert any('gimbal lock' in w for w in result['warnings'])
        assert any('projected' in w for w in result['warnings']) == projected


def test_the_user_report_in_text_output():
    # 3-2-1 at pitch 90 deg, C13 = -1 + 4e-10: flagged, yaw carries the rotation, roll 0.
    status, stdout, _ = run_main('dcm', 0, 0, -(1 - 4e-10), 0, 1, 0, 1, 0, 0)
    assert status == 0
    assert 'Euler 3-2-1 (yaw psi, pitch theta, roll phi), rad:  0  1.57079632679  0  ' \
        '(gimbal lock)' in stdout


@pytest.mark.parametrize('argument', ['3\n21', 'a\rb', '1\u2028x', '--x\ny'])
def test_an_argument_with_line_breaks_still_gives_one_line(argument):
    for args in (('euler', argument, 1, 2, 3), ('quaternion', 0, 0, 0, argument),
                 ('quaternion', 0, 0, 0, 1, argument), ('euler', 321, 1, 2, 3, '--sequence',
                                                        argument)):
        status, stdout, stderr = run_main(*args)
        assert status == 2 and stdout == ''
        assert len(stderr.splitlines()) == 1, stderr
