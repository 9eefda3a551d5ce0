# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Timing and table helpers shared by the benchmark scripts in ``bench/``."""

import time


def microseconds_per_call(function, number=2000, repeat=7):
    """
    Return the best-of-``repeat`` mean wall time of ``function()`` in microseconds.

    The minimum over repeats is the least noisy estimate of the cost on a shared machine.
    """
    best = float('inf')
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            function()
        best = min(best, (time.perf_counter() - start) / number)
    return best * 1e6


def print_table(headers, rows, title=None):
    """Print ``rows`` (sequences of cells) as a Markdown table under an optional title."""
    cells = [[str(c) for c in headers]] + [[str(c) for c in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(headers))]
    if title:
        print(f'\n### {title}\n')

    def line(row):
        return '| ' + ' | '.join(c.ljust(w) for c, w in zip(row, widths)) + ' |'

    print(line(cells[0]))
    print('|' + '|'.join('-' * (w + 2) for w in widths) + '|')
    for row in cells[1:]:
        print(line(row))
