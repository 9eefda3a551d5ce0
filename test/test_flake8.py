# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""flake8 over the package, its tests and benchmarks, as `ros2 pkg create` sets up."""

from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    paths = [str(ROOT / p) for p in ('attitude_sim', 'test', 'bench', 'launch', 'setup.py')
             if (ROOT / p).exists()]
    rc, errors = main_with_errors(argv=paths)
    assert rc == 0, 'Found %d code style errors / warnings:\n' % len(errors) + '\n'.join(errors)
