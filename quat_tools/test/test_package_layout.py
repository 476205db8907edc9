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

"""The quat_tools modules outside so3: one concern each, each small and documented."""

import ast
from pathlib import Path

PACKAGE_DIR = Path(__file__).parent.parent / 'quat_tools'
MODULES = sorted(PACKAGE_DIR.glob('*.py'))
MODULE_LINES = 500
NODE_MODULE_LINES = 400  # the module of QuatToolsNode stays under this: the node and its handlers


def test_every_module_opens_with_what_it_owns():
    for path in MODULES:
        docstring = ast.get_docstring(ast.parse(path.read_text()))
        assert docstring and len(docstring) > 40, path.name


def test_modules_stay_small():
    sizes = {path.name: len(path.read_text().splitlines()) for path in MODULES}
    assert max(sizes.values()) <= MODULE_LINES, sizes
    assert sizes['node.py'] < NODE_MODULE_LINES, sizes['node.py']


def test_the_node_class_lives_in_node_py_alone():
    defining = [path.name for path in MODULES
                if any(isinstance(item, ast.ClassDef) and item.name == 'QuatToolsNode'
                       for item in ast.parse(path.read_text()).body)]
    assert defining == ['node.py']
