# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Timing and table helpers shared by the benchmark scripts in ``bench/``."""

import json
import os
from pathlib import Path
import subprocess
import sys
import time

#: Where the benchmarks install Basilisk (git-ignored; never the runtime venv).
BASILISK_SITE = Path(__file__).resolve().parent / '.site'


def run_basilisk_script(name, job):
    """
    Run ``bench/<name>`` on ``job`` in a subprocess that sees Basilisk; return its JSON line.

    The script reads the job as JSON on stdin and prints one JSON line last; Basilisk is on its
    ``PYTHONPATH`` (:data:`BASILISK_SITE`) and nowhere else. A failure raises RuntimeError
    with the end of its standard error.
    """
    environment = dict(os.environ, PYTHONPATH=str(BASILISK_SITE))
    result = subprocess.run([sys.executable, str(Path(__file__).resolve().parent / name)],
                            input=json.dumps(job), capture_output=True, text=True,
                            env=environment, timeout=1800)
    if result.returncode:
        raise RuntimeError(' '.join(result.stderr.strip().splitlines()[-3:]))
    return json.loads(result.stdout.strip().splitlines()[-1])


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


def start_in_own_graph(executable):
    """
    Prepare a run that starts ``executable`` (a path); return False if it is not installed.

    The run gets a DDS domain of its own on this machine only, inherited by the processes it
    starts: tests or a developer's graph here neither disturb the numbers nor see the traffic.
    """
    if not os.access(executable, os.X_OK):
        print(f'{executable} is missing: run `make setup` first', file=sys.stderr)
        return False
    os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    print(f'{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the start')
    return True
