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
Bad start-up parameters end the node cleanly, and the launch file makes that failure visible.

The installed node executable is run with a bad params file, as by ``ros2 run ... --params-file
bad.yaml``: exit code 1, one FATAL line naming each bad parameter, its value and what is allowed,
no traceback. (Only that file: after the default file, rcl was seen to drop a later value of
another type, and the node started with the first value.) The pip wheels hold no ``launch`` /
``launch_ros``, so the launch file is loaded with stand-ins of the few classes it uses (same names
and arguments as in Jazzy) and its exit handler is called the way the launch service calls it.
"""

import importlib.util
from pathlib import Path
import subprocess
import sys
import types

from ament_index_python.packages import get_package_share_directory
from node_harness import node_executable, ros_child_env
import pytest
import yaml

# (parameters of the bad file, words the FATAL line must contain)
BAD_START_UPS = {
    'unknown_method': (dict(sampling_method='nope'),
                       ['sampling_method', "'nope'", 'random', 'super_fibonacci']),
    'string_for_integer': (dict(sample_count='abc'),
                           ['sample_count', "'abc'", 'a string', 'an integer in 1 .. 1000000']),
    'integer_for_double': (dict(publish_period=2),
                           ['publish_period', '2', 'a double in 0 .. 86400', '2.0']),
    'count_out_of_range': (dict(sample_count=0), ['sample_count', '0', 'in 1 .. 1000000']),
    'count_above_max': (dict(sample_count=5000, max_sample_count=4000),
                        ['sample_count 5000', 'max_sample_count 4000']),
    'two_at_once': (dict(sampling_method='nope', matrix_tolerance=7.0),
                    ["sampling_method 'nope'", 'matrix_tolerance 7.0', 'a double in 0 .. 1']),
    'bad_qos_override': (
        {'qos_overrides': {'/quat_tools/sampled_orientations': {
            'publisher': {'reliability': 'sometimes'}}}},
        ['qos_overrides./quat_tools/sampled_orientations', 'reliability', 'sometimes',
         'best_effort']),
}


@pytest.mark.parametrize('case', sorted(BAD_START_UPS))
def test_bad_start_up_parameters_end_in_one_fatal_line(tmp_path, case):
    parameters, words = BAD_START_UPS[case]
    params_file = tmp_path / 'bad.yaml'
    params_file.write_text(yaml.safe_dump({'/**': {'ros__parameters': parameters}}))
    result = subprocess.run(
        [node_executable(), '--ros-args', '--params-file', str(params_file)],
        env=ros_child_env(), capture_output=True, text=True, timeout=60)
    output = result.stdout + result.stderr
    assert result.returncode == 1, output
    assert 'Traceback' not in output, output
    fatal = [line for line in output.splitlines() if '[FATAL]' in line]
    assert len(fatal) == 1, output
    for word in words:
        assert word in fatal[0], (word, fatal[0])
    assert 'offering' not in output  # it never started serving


# ------------------------------------------------------------------ the launch file

class Recorded:
    """A stand-in launch entity: keeps its arguments."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


def stand_in_modules():
    """Return stand-ins of the launch and launch_ros modules the launch file imports."""
    names = {
        'launch': ['LaunchDescription'],
        'launch.actions': ['DeclareLaunchArgument', 'RegisterEventHandler', 'Shutdown'],
        'launch.event_handlers': ['OnProcessExit'],
        'launch.substitutions': ['LaunchConfiguration'],
        'launch_ros': [],
        'launch_ros.actions': ['Node'],
    }
    modules = {}
    for module_name, class_names in names.items():
        module = types.ModuleType(module_name)
        for class_name in class_names:
            setattr(module, class_name, type(class_name, (Recorded,), {}))
        modules[module_name] = module
    return modules


@pytest.fixture
def launch_description(monkeypatch):
    """Return the installed launch file's module and its LaunchDescription (stand-ins)."""
    for name, module in stand_in_modules().items():
        monkeypatch.setitem(sys.modules, name, module)
    path = Path(get_package_share_directory('quat_tools')) / 'launch' / 'quat_tools.launch.py'
    spec = importlib.util.spec_from_file_location('quat_tools_launch', path)
    launch_file = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(launch_file)
    return launch_file, launch_file.generate_launch_description()


class Exited:
    """What the launch service hands an OnProcessExit handler (launch.events.ProcessExited)."""

    def __init__(self, returncode):
        self.returncode, self.process_name = returncode, 'quat_tools_node-1'


def test_launch_file_ends_with_the_node_and_fails_when_it_fails(launch_description):
    launch_file, description = launch_description
    (entities,) = description.args
    nodes = [e for e in entities if type(e).__name__ == 'Node']
    handlers = [e for e in entities if type(e).__name__ == 'RegisterEventHandler']
    assert len(nodes) == 1 and len(handlers) == 1
    node = nodes[0]
    assert node.kwargs['package'] == 'quat_tools'
    assert node.kwargs['executable'] == 'quat_tools_node'
    assert [p.args for p in node.kwargs['parameters']] == [('params_file',)]
    (on_exit,) = handlers[0].args
    assert type(on_exit).__name__ == 'OnProcessExit'
    assert on_exit.kwargs['target_action'] is node
    handler = on_exit.kwargs['on_exit']

    # The node failed (e.g. its FATAL line about parameters): raising from the handler is what
    # makes the Jazzy launch service log it, shut down and return exit code 1.
    with pytest.raises(RuntimeError, match='exited with code 1'):
        handler(Exited(1), context=None)
    # The node ended cleanly (SIGINT): shut the launch down, exit code 0.
    (shutdown,) = handler(Exited(0), context=None)
    assert type(shutdown).__name__ == 'Shutdown'
    assert shutdown.kwargs['reason']


def test_launch_file_declares_its_arguments(launch_description):
    _, description = launch_description
    (entities,) = description.args
    declared = {e.args[0]: e.kwargs for e in entities
                if type(e).__name__ == 'DeclareLaunchArgument'}
    assert set(declared) == {'params_file', 'namespace'}
    assert Path(declared['params_file']['default_value']).is_file()
