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
Fixtures shared by the tests: a real quat_tools node over real DDS on localhost.

Discovery is limited to localhost and every run uses its own ROS_DOMAIN_ID (set by
tools/workspace.sh, or derived from the process id here), so parallel runs never meet.
"""

import os

import pytest

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(os.getpid() % 100 + 1))


def pytest_addoption(parser):
    parser.addoption('--soak', action='store_true',
                     help='run the long reliability run (10x counts, 10 minutes of traffic)')
    parser.addoption('--accuracy-slow', action='store_true',
                     help='test_so3_accuracy with 10x the cases (a few minutes)')


@pytest.fixture(scope='session')
def ros():
    """Initialize rclpy once for the test process and shut it down at the end."""
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    context.try_shutdown()


@pytest.fixture(scope='module')
def node_process(ros):
    """Start the node with the installed default config; stop it after the module."""
    from node_harness import NodeProcess
    process = NodeProcess()
    yield process
    process.stop()


@pytest.fixture(scope='module')
def caller(ros, node_process):
    """Return a ServiceCaller bound to the node of this module."""
    import rclpy
    from quat_tools.client import ServiceCaller
    node = rclpy.create_node(f'test_client_{os.getpid()}', context=ros)
    service_caller = ServiceCaller(node)
    assert service_caller.wait_for_service('quaternion_to_matrix', 20.0), \
        'node did not come up: ' + node_process.output()
    yield service_caller
    service_caller.executor.shutdown()
    node.destroy_node()
