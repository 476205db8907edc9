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

"""
package.xml checks (ament_xmllint is not on the wheel index).

catkin_pkg's parser enforces the format-3 rules that rosdep and colcon rely on (required tags,
valid e-mail, known dependency tags); on top of that the element order of the format-3 schema
is checked, and the versions of both packages and setup.py must agree.
"""

from pathlib import Path
import re
import xml.etree.ElementTree as ET

from catkin_pkg.package import parse_package
import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE_XMLS = [REPO / name / 'package.xml' for name in ('quat_tools', 'quat_tools_interfaces')]

# Element order of http://download.ros.org/schema/package_format3.xsd (a sequence of groups).
SCHEMA_ORDER = [
    {'name'}, {'version'}, {'description'}, {'maintainer'}, {'license'},
    {'url', 'author', 'build_depend', 'build_export_depend', 'buildtool_depend',
     'buildtool_export_depend', 'depend', 'doc_depend', 'exec_depend', 'test_depend',
     'conflict', 'replace', 'group_depend', 'member_of_group'},
    {'export'},
]


@pytest.mark.xmllint
@pytest.mark.linter
@pytest.mark.parametrize('path', PACKAGE_XMLS, ids=lambda p: p.parent.name)
def test_package_xml_is_valid_format_3(path):
    package = parse_package(str(path))  # raises InvalidPackage on any violation
    assert package.package_format == 3
    assert package.name == path.parent.name
    assert all(m.email and re.fullmatch(r'[^@\s]+@[^@\s]+\.[a-z]+', m.email)
               for m in package.maintainers)
    assert package.licenses == ['Apache-2.0']
    assert package.get_build_type() in ('ament_python', 'ament_cmake')


@pytest.mark.xmllint
@pytest.mark.linter
@pytest.mark.parametrize('path', PACKAGE_XMLS, ids=lambda p: p.parent.name)
def test_package_xml_follows_schema_element_order(path):
    group = 0
    for element in ET.parse(path).getroot():
        while element.tag not in SCHEMA_ORDER[group]:
            group += 1
            assert group < len(SCHEMA_ORDER), f'<{element.tag}> out of schema order in {path}'


def test_versions_agree():
    versions = {parse_package(str(p)).version for p in PACKAGE_XMLS}
    setup_py = (REPO / 'quat_tools' / 'setup.py').read_text()
    versions.add(re.search(r"version='([^']+)'", setup_py).group(1))
    assert len(versions) == 1, versions
