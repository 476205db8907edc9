# Copyright 2026 The quat_tools Authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""Every source file carries the Apache-2.0 header (ament_copyright is not on the wheel index)."""

from pathlib import Path
import re

import pytest

REPO = Path(__file__).resolve().parents[2]
SOURCE_DIRS = ['quat_tools', 'bench', 'docs', 'tools', '.ci']
HEADER_LINES = [
    r'Copyright 20\d\d The quat_tools Authors',
    r'',
    r'Licensed under the Apache License, Version 2\.0 \(the "License"\);',
    r'you may not use this file except in compliance with the License\.',
    r'You may obtain a copy of the License at',
    r'',
    r'    http://www\.apache\.org/licenses/LICENSE-2\.0',
]


def source_files():
    files = []
    for directory in SOURCE_DIRS:
        files += sorted((REPO / directory).rglob('*.py'))
        files += sorted((REPO / directory).rglob('*.sh'))
    return [f for f in files if 'build' not in f.parts and '__pycache__' not in f.parts]


def comment_lines(path):
    """Return the leading '#' comment block of a file with the '# ' prefix stripped."""
    lines = path.read_text().splitlines()
    if lines and lines[0].startswith('#!'):
        lines = lines[1:]
    block = []
    for line in lines:
        if not line.startswith('#'):
            break
        block.append(line[2:] if line.startswith('# ') else line[1:])
    return block


def test_there_are_sources_to_check():
    assert len(source_files()) > 5


@pytest.mark.copyright
@pytest.mark.linter
@pytest.mark.parametrize('path', source_files(), ids=lambda p: str(p.relative_to(REPO)))
def test_apache_header(path):
    block = comment_lines(path)
    assert len(block) >= len(HEADER_LINES), f'{path}: no Apache-2.0 header'
    for expected, actual in zip(HEADER_LINES, block):
        assert re.fullmatch(expected, actual), f'{path}: header line {actual!r} != {expected!r}'


def test_license_file_is_apache_2():
    text = (REPO / 'LICENSE').read_text()
    assert 'Apache License' in text and 'Version 2.0, January 2004' in text
