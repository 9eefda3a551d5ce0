# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_convert: one rotation in, every representation out, no ROS graph needed.

Conventions are those of ``docs/interface.md`` (see :mod:`attitude_sim.core.representations`):
quaternion ``(x, y, z, w)``, ``v_I = R(q) v_B``, the lecture's DCM ``C = R^T``, Euler angles
in the order their sequence's digits name them (``euler 321 YAW PITCH ROLL``, the reverse of
the x, y, z order on the topics).

Every error (wrong count, a non-number, a zero quaternion, a DCM that is not a rotation, an
unknown sequence, a bad option) is one line on stderr and exit status 2; success is 0.
"""

import argparse
import json
import math
import os
import re
import sys

from attitude_sim.core.representations import (all_representations, ANGLE_NAMES, check_sequence,
                                               DCM_TOLERANCE, InputError,
                                               quaternion_from_axis_angle, quaternion_from_dcm,
                                               quaternion_from_euler, quaternion_from_quaternion)

PROG = 'attitude_convert'
EXIT_BAD_INPUT = 2
# Text output prints 12 significant digits and shows |v| below this as 0, so that
# cos(90 deg) = 6e-17 reads as the 0 it is; --json keeps every bit.
TEXT_ZERO = 1e-15
# Python 3.11's argparse takes only -1 and -1.5 for negative numbers; '-1e-3' would be read as
# an unknown option. Any float literal counts as a value here (no option looks like a number).
NUMBER = re.compile(r'^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|nan)', re.IGNORECASE)
# Every character str.splitlines() breaks a line at, mapped to its escape: an error message
# that quotes what was typed stays one line whatever the argument held.
LINE_BREAKS = str.maketrans({c: repr(c)[1:-1] for c in '\n\r\v\f\x1c\x1d\x1e\x85\u2028\u2029'})

EPILOG = """\
examples:
  attitude_convert quaternion 0 0 0.7071067811865476 0.7071067811865476
  attitude_convert euler 321 90 0 0 --degrees             yaw 90 deg (YAW PITCH ROLL)
  attitude_convert euler 313 30 60 10 --degrees --json    Omega, i, omega
  attitude_convert dcm 1 0 0  0 0.866 0.5  0 -0.5 0.866   about x by 30 deg (projected)
  attitude_convert axis-angle 1 1 0 180 --degrees --sequence 313

output: quaternion (x, y, z, w); Euler parameters (epsilon, eta); the DCM C (inertial ->
body components) and R = C^T; 3-2-1 angles and the --sequence ones; axis-angle with its
regime (general, zero: axis undefined, pi: axis sign first non-zero component positive);
warnings (gimbal lock, non-unit quaternion or axis normalised, non-orthonormal DCM projected).

--json keys: quaternion [x, y, z, w]; euler_parameters {epsilon [3], eta}; dcm (C, 3 rows);
rotation_matrix (R, 3 rows); euler {sequence, angles, degrees, singular}: the --sequence
angles (default: the input's sequence for `euler`, else 321), angles in digit order;
euler_321 {...}: always the 3-2-1 angles (yaw, pitch, roll); axis_angle {axis [3], angle,
degrees, regime}; rotation_vector (axis * angle, always rad); warnings [strings].

exit status: 0 converted; 2 bad input (one line on stderr saying what is wrong).
"""

# name: (value names, reader(values, options) -> (quaternion, warnings), help)
INPUTS = {
    'quaternion': (('X', 'Y', 'Z', 'W'),
                   lambda values, options: quaternion_from_quaternion(values),
                   'a quaternion, ROS order (normalised if not unit)'),
    'euler': (('SEQ', 'A1', 'A2', 'A3'),
              lambda values, options: quaternion_from_euler(values[1:], values[0],
                                                            options.degrees),
              'Euler angles of a sequence, in digit order: euler 321 YAW PITCH ROLL'),
    'dcm': (tuple(f'C{i}{j}' for i in (1, 2, 3) for j in (1, 2, 3)),
            lambda values, options: quaternion_from_dcm(values, options.tolerance),
            'the DCM C = R^T, row by row: C11 C12 C13 C21 ... C33'),
    'axis-angle': (('AX', 'AY', 'AZ', 'PHI'),
                   lambda values, options: quaternion_from_axis_angle(
                       values[:3], values[3], options.degrees),
                   'an eigen-axis (normalised if not unit) and the angle about it'),
}


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and scientific-notation negative numbers as values."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NUMBER

    def error(self, message):
        # argparse's usage block plus error is two screens for a typo; one line is greppable.
        self.exit(EXIT_BAD_INPUT, f'{PROG}: error: {one_line(message)} (see {PROG} --help)\n')


def one_line(text):
    """Return ``text`` with its line breaks escaped (a newline becomes backslash and n)."""
    return text.translate(LINE_BREAKS)


def _positive(text):
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f'{text!r} is not a positive number')
    return value


def _add_options(parser, defaults):
    """Add the options every input kind shares; ``defaults`` False: leave unset values out."""
    def default(value):
        # On the sub-commands the options default to "absent", so that one given before the
        # input kind (attitude_convert --json quaternion ...) is not reset by the sub-parser.
        return value if defaults else argparse.SUPPRESS

    parser.add_argument('--degrees', action='store_true', default=default(False),
                        help='angles given and printed in degrees (Euler, axis-angle); '
                        'rotation_vector stays in rad')
    parser.add_argument('--sequence', metavar='SEQ', default=default(None),
                        help='Euler sequence printed besides 3-2-1 (default: the input '
                        "sequence for 'euler', else 321); the json 'euler' key holds it")
    parser.add_argument('--json', action='store_true', default=default(False),
                        help='print one JSON object')
    parser.add_argument('--tolerance', type=_positive, default=default(DCM_TOLERANCE),
                        metavar='TOL', help='largest max|C C^T - I| of a dcm that is projected '
                        f'to the nearest rotation rather than refused (default {DCM_TOLERANCE:g})')


def build_parser():
    """Return the argument parser (one sub-command per input representation)."""
    parser = _Parser(prog=PROG, description='Convert one attitude to every representation.',
                     epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_options(parser, defaults=True)
    kinds = parser.add_subparsers(dest='kind', metavar='KIND', required=True,
                                  parser_class=_Parser)
    for name, (value_names, _, text) in INPUTS.items():
        sub = kinds.add_parser(name, help=text, description=text, epilog=EPILOG,
                               formatter_class=argparse.RawDescriptionHelpFormatter)
        _add_options(sub, defaults=False)
        # Values are taken as strings and checked here, so a wrong count or a typo gets one
        # line naming it rather than argparse's usage block.
        sub.add_argument('values', nargs='*', metavar=' '.join(value_names))
    return parser


def _numbers(kind, texts):
    value_names = INPUTS[kind][0]
    if len(texts) != len(value_names):
        raise InputError(f'{kind} takes {len(value_names)} values ({" ".join(value_names)}), '
                         f'got {len(texts)}')
    values = []
    for name, text in zip(value_names, texts):
        if name == 'SEQ':
            values.append(check_sequence(text))
            continue
        try:
            values.append(float(text))
        except ValueError:
            raise InputError(f'{kind}: {name} = {text!r} is not a number') from None
    return values


def convert(argv=None):
    """
    Parse ``argv``; return ``(representations dict, options)``.

    Raises :class:`InputError` on bad values and ``SystemExit`` on argparse errors or --help.
    """
    options = build_parser().parse_args(argv)
    values = _numbers(options.kind, options.values)
    quaternion, warnings = INPUTS[options.kind][1](values, options)
    if options.sequence is not None:
        sequence = check_sequence(options.sequence)
    else:
        sequence = values[0] if options.kind == 'euler' else '321'
    return all_representations(quaternion, sequence, options.degrees, warnings), options


def _number(value):
    value = 0.0 if abs(value) < TEXT_ZERO else value
    return f'{value:.12g}'


def _line(values):
    return '  '.join(_number(v) for v in values)


def _matrix(rows):
    cells = [[_number(v) for v in row] for row in rows]
    widths = [max(len(row[j]) for row in cells) for j in range(3)]
    return ['    ' + '  '.join(c.rjust(w) for c, w in zip(row, widths)) for row in cells]


def _euler_text(euler):
    sequence = euler['sequence']
    names = ANGLE_NAMES.get(sequence, ('first', 'second', 'third'))
    unit = 'deg' if euler['degrees'] else 'rad'
    flag = '  (gimbal lock)' if euler['singular'] else ''
    return (f'Euler {"-".join(sequence)} ({", ".join(names)}), {unit}:  '
            f'{_line(euler["angles"])}{flag}')


def format_text(result):
    """Return the human-readable report of an :func:`all_representations` ``dict``."""
    parameters = result['euler_parameters']
    axis_angle = result['axis_angle']
    unit = 'deg' if axis_angle['degrees'] else 'rad'
    regime = {'general': 'general', 'zero': 'phi = 0: axis undefined, (1, 0, 0) by convention',
              'pi': 'phi = pi: axis sign first non-zero component positive'}.get(
                  axis_angle['regime'], axis_angle['regime'])
    lines = [f'quaternion (x, y, z, w):  {_line(result["quaternion"])}',
             f'Euler parameters:  epsilon = [{_line(parameters["epsilon"])}]  '
             f'eta = {_number(parameters["eta"])}',
             'DCM C = R^T (inertial -> body components):', *_matrix(result['dcm']),
             'rotation matrix R = C^T (body -> inertial components):',
             *_matrix(result['rotation_matrix']),
             _euler_text(result['euler_321'])]
    if result['euler']['sequence'] != '321':
        lines.append(_euler_text(result['euler']))
    lines += [f'axis-angle:  axis = {_line(axis_angle["axis"])}  angle = '
              f'{_number(axis_angle["angle"])} {unit}  ({regime})',
              f'rotation vector (axis * angle), rad:  {_line(result["rotation_vector"])}']
    lines += [f'warning: {text}' for text in result['warnings']]
    return '\n'.join(lines)


def main(argv=None):
    """Run ``attitude_convert``; return the exit status (0, or 2 on bad input)."""
    try:
        result, options = convert(argv)
    except InputError as error:
        print(f'{PROG}: error: {one_line(str(error))}', file=sys.stderr)
        return EXIT_BAD_INPUT
    except SystemExit as done:  # --help (0) and argparse errors (2, already printed)
        return done.code
    try:
        print(json.dumps(result) if options.json else format_text(result), flush=True)
    except BrokenPipeError:
        # The reader (head, grep -m) went away: no traceback, and no second error at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
