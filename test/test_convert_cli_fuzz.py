# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Property-based fuzzing of attitude_convert: any argv, exit 0 or one error line with exit 2.

Whatever the arguments (well-formed inputs of every kind with numbers of any size, ``nan`` and
``inf`` spelled every way, options in any place, random text with line breaks), the CLI exits
0 with output on stdout and nothing on stderr, or exits 2 with exactly one line on stderr,
``attitude_convert: error: ...``, and nothing on stdout: never a traceback, never a numpy
warning. ``main(argv)`` runs in this process (output captured, warnings made errors) for
speed; a few runs of the installed executable check the same for the real process.

The examples are derandomised, so CI runs the same ones every time. The test runs
``ATTITUDE_SIM_FUZZ_EXAMPLES`` examples (default 300: about a second); for a long hunt::

    ATTITUDE_SIM_FUZZ_EXAMPLES=100000 pytest test/test_*fuzz.py
"""

import contextlib
import io
import os
import subprocess
import warnings

from attitude_sim.core.rotations import EULER_SEQUENCES
from attitude_sim.tools import convert_cli
from hypothesis import given, HealthCheck, settings, strategies as st
from ros_harness import EXECUTABLES

EXAMPLES = int(os.environ.get('ATTITUDE_SIM_FUZZ_EXAMPLES', '300'))
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow])

KINDS = ('quaternion', 'euler', 'dcm', 'axis-angle')
VALUE_COUNTS = {'quaternion': 4, 'euler': 3, 'dcm': 9, 'axis-angle': 4}
NUMBER_WORDS = ('nan', '-nan', 'NaN', 'inf', '-inf', 'Infinity', '-infinity', '1e309', '-1e309',
                '1e-400', '-0', '0x1p3', '1_000', '', ' ', '.', '-', 'e5', '1e', '--1')
OPTIONS = ('--json', '--degrees', '--sequence', '--tolerance', '--help', '-h', '--', '--json=1',
           '--seq', '--deg', '-x', '--tolerance=0', '--tolerance=1e300')

NUMBERS = st.one_of(st.floats().map(repr), st.floats(min_value=-400, max_value=400).map(str),
                    st.integers(min_value=-10 ** 400, max_value=10 ** 400).map(str),
                    st.sampled_from(NUMBER_WORDS))
TEXT = st.text(max_size=6)  # any characters, line breaks and surrogates included
TOKENS = st.one_of(NUMBERS, st.sampled_from(KINDS + OPTIONS + EULER_SEQUENCES), TEXT)


@st.composite
def arguments(draw):
    """argv: mostly a well-formed input with options (to reach the conversions), or anything."""
    if draw(st.integers(0, 4)) == 0:
        return draw(st.lists(TOKENS, max_size=14))
    kind = draw(st.sampled_from(KINDS))
    values = [draw(st.sampled_from(EULER_SEQUENCES) | TEXT)] if kind == 'euler' else []
    count = VALUE_COUNTS[kind] + draw(st.sampled_from((0, 0, 0, 0, -1, 1)))
    values += draw(st.lists(NUMBERS, min_size=count, max_size=count))
    options = draw(st.lists(st.sampled_from(OPTIONS) | st.sampled_from(EULER_SEQUENCES)
                            | NUMBERS, max_size=4))
    before = draw(st.integers(0, len(options)))
    return options[:before] + [kind] + values + options[before:]


def run_main(argv):
    """Run ``main(argv)`` here; return (status, stdout, stderr). Warnings raise."""
    stdout, stderr = io.StringIO(), io.StringIO()
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                status = convert_cli.main(argv)
            except SystemExit as done:  # main returns its status; this would be a bug too
                status = f'SystemExit({done.code}) escaped main'
    return status, stdout.getvalue(), stderr.getvalue()


def assert_well_behaved(status, stdout, stderr):
    """Exit 0 with output and a quiet stderr, or exit 2 with one error line only."""
    assert 'Traceback' not in stderr
    if status == 0:
        assert stderr == '' and stdout.strip() != ''
    else:
        assert status == 2, status
        lines = stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith('attitude_convert: error: '), stderr
        assert stdout == ''


@FUZZ
@given(argv=arguments())
def test_any_arguments_exit_0_or_2_with_one_error_line(argv):
    assert_well_behaved(*run_main(argv))


def test_the_installed_executable_behaves_the_same():
    executable = EXECUTABLES / 'attitude_convert'
    for argv in (['quaternion', '1e308', '1e308', '1e308', '1e308'],
                 ['euler', '321', '1e308', '0', '1e308', '--degrees'],
                 ['axis-angle', '1.5e308', '1.5e308', '0', '1'],
                 ['dcm', '1e200', '0', '0', '0', '1e200', '0', '0', '0', '1e200'],
                 ['euler', '3\n21', '1', '2', '3'], ['dcm', *['1e-320'] * 9],
                 ['quaternion', 'nan', '-inf', '1e309', '0x1p3'], ['--tolerance', '1e300',
                                                                   'dcm', *['7'] * 9]):
        done = subprocess.run([str(executable), *argv], capture_output=True, text=True,
                              timeout=30)
        assert_well_behaved(done.returncode, done.stdout, done.stderr)
        assert (done.returncode, done.stdout, done.stderr) == run_main(argv), argv
