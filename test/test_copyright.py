# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Every source file carries the copyright line and the SPDX licence id of package.xml."""

from pathlib import Path
import re
import xml.etree.ElementTree as ElementTree

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCE_DIRS = ('attitude_sim', 'test', 'bench', 'launch', 'scripts', '.ci')
SOURCE_FILES = ('setup.py', 'env.sh', 'Makefile')
HEADER_LINES = 6  # the header sits at the top, after an optional shebang


def _package_licence():
    return ElementTree.parse(ROOT / 'package.xml').getroot().findtext('license').strip()


def _sources():
    files = [ROOT / name for name in SOURCE_FILES]
    for folder in SOURCE_DIRS:
        for path in sorted((ROOT / folder).rglob('*')):
            if path.is_file() and '__pycache__' not in path.parts and '.site' not in path.parts \
                    and (path.suffix in ('.py', '.sh') or path.parent.name == '.ci'):
                files.append(path)
    return files


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright_headers():
    licence = _package_licence()
    copyright_line = re.compile(r'^# Copyright (19|20)\d\d The attitude_sim authors$')
    missing = []
    for path in _sources():
        head = path.read_text(encoding='utf-8').splitlines()[:HEADER_LINES]
        if not any(copyright_line.match(line) for line in head) or \
                f'# SPDX-License-Identifier: {licence}' not in head:
            missing.append(str(path.relative_to(ROOT)))
    assert not missing, 'missing copyright/SPDX header: ' + ', '.join(missing)


def test_header_check_sees_the_tree():
    # Guards the check above against silently scanning nothing.
    names = {p.name for p in _sources()}
    assert {'setup.py', 'env.sh', 'run', 'test_copyright.py'} <= names
