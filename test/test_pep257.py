# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""PEP 257 docstring conventions over the package, as `ros2 pkg create` sets up."""

from pathlib import Path

from ament_pep257.main import main
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    # bench/*.py only: bench/.site holds the benchmark-only Basilisk install.
    rc = main(argv=[str(ROOT / 'attitude_sim'), str(ROOT / 'test')] +
              sorted(str(p) for p in (ROOT / 'bench').glob('*.py')))
    assert rc == 0, 'Found code style errors / warnings'
