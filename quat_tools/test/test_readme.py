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
The README's examples run: every `ros2 service call` line, the topic line, every Python block.

There is no ros2 CLI in the pip environment, so this test stands in for it: it parses each
`ros2 service call SERVICE TYPE 'YAML'` line, fills the request from the YAML with a generic
field setter (as `ros2 service call` does), calls the running node and asserts success. A
misspelled field, a wrong type name or a wrong service name fails here.
"""

import importlib
from pathlib import Path
import re
import subprocess
import sys

import pytest
import yaml

README = (Path(__file__).resolve().parents[2] / 'README.md').read_text()
SERVICE_CALLS = re.findall(r"^ros2 service call (\S+) (\S+) '(.*)'$", README, re.MULTILINE)
TOPIC_ECHOS = re.findall(r'^ros2 topic echo .*?(/\S+) (\S+)$', README, re.MULTILINE)
PYTHON_BLOCKS = re.findall(r'^```python\n(.*?)^```$', README, re.MULTILINE | re.DOTALL)


def import_type(name):
    """Return the class of 'pkg/srv/Name', 'pkg/msg/Name' or 'pkg/Name' (a message)."""
    parts = name.split('/')
    package, kind, type_name = parts if len(parts) == 3 else (parts[0], 'msg', parts[1])
    return getattr(importlib.import_module(f'{package}.{kind}'), type_name)


def fill(message, values):
    """Set the fields of ``message`` from a YAML mapping, like ``ros2 service call``."""
    field_types = message.get_fields_and_field_types()
    for name, value in values.items():
        assert name in field_types, f'{type(message).__name__} has no field {name!r}'
        field_type = field_types[name]
        nested = re.fullmatch(r'(?:sequence<)?([a-z0-9_]+/[A-Za-z0-9]+)>?', field_type)
        if nested and isinstance(value, dict):
            fill(getattr(message, name), value)
        elif nested and isinstance(value, list):
            element_type = import_type(nested.group(1))
            setattr(message, name, [fill(element_type(), v) for v in value])
        elif 'double' in field_type or 'float' in field_type:
            setattr(message, name, [float(v) for v in value] if isinstance(value, list)
                    else float(value))
        else:
            setattr(message, name, value)
    return message


def test_readme_lists_every_service():
    from quat_tools.services import SERVICE_TYPES
    called = {service.rsplit('/', 1)[1] for service, _, _ in SERVICE_CALLS}
    assert called == set(SERVICE_TYPES)


@pytest.mark.parametrize('service,type_name,request_yaml', SERVICE_CALLS,
                         ids=[f'{i}-{c[0].rsplit("/", 1)[1]}'
                              for i, c in enumerate(SERVICE_CALLS)])
def test_service_call_line(caller, service, type_name, request_yaml):
    from quat_tools.services import SERVICE_TYPES
    srv_type = import_type(type_name)
    name = service.rsplit('/', 1)[1]
    assert service == f'/quat_tools/{name}'
    assert SERVICE_TYPES[name] is srv_type, f'{type_name} is not the type of {service}'
    request = fill(srv_type.Request(), yaml.safe_load(request_yaml))
    response = caller.call(name, request)
    assert response.success, response.message


def test_topic_echo_line(node_process):
    from quat_tools.services import SAMPLES_TOPIC
    assert TOPIC_ECHOS, 'README has no ros2 topic echo line'
    for topic, type_name in TOPIC_ECHOS:
        assert topic == f'/quat_tools/{SAMPLES_TOPIC}'
        assert import_type(type_name).__name__ == 'PoseArray'


@pytest.mark.parametrize('code', PYTHON_BLOCKS,
                         ids=[f'block{i}' for i in range(len(PYTHON_BLOCKS))])
def test_python_block_runs(node_process, code):
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip(), 'the example printed nothing'


def test_rviz_config_shows_the_topic_in_frame_map():
    from quat_tools.services import SAMPLES_QOS, SAMPLES_TOPIC
    path = Path(__file__).resolve().parents[1] / 'config' / 'sampled_orientations.rviz'
    config = yaml.safe_load(path.read_text())['Visualization Manager']
    assert config['Global Options']['Fixed Frame'] == 'map'
    [display] = [d for d in config['Displays'] if d['Class'] == 'rviz_default_plugins/PoseArray']
    assert display['Topic']['Value'] == f'/quat_tools/{SAMPLES_TOPIC}'
    assert display['Topic']['Durability Policy'] == 'Transient Local'
    assert SAMPLES_QOS.durability.name == 'TRANSIENT_LOCAL'
