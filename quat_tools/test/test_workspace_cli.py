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
``tools/workspace.sh``: a build prints no warning, and a CLI call after a build is quick.

The build is forced once (the source hash in install/ is removed; the sources are the same, so
the install is rebuilt identical). Then ``tools/workspace.sh cli call`` against a running node
must not build again: it answers within 1.5 s (the best of up to five calls: a fresh process
waits for DDS discovery, 0-2 s on a loaded machine), and prints no warning either.
"""

import math
from pathlib import Path
import subprocess
import time

from node_harness import NodeProcess, ros_child_env
import yaml

ROOT = Path(__file__).resolve().parents[2]
WORKSPACE = ROOT / 'tools' / 'workspace.sh'
STAMP = ROOT / 'install' / '.quat_tools_source_hash'
CLI_CALL_TARGET_S = 1.5


def workspace(*args, timeout=300):
    """Run tools/workspace.sh; return (exit code, stdout, stderr, seconds)."""
    start = time.monotonic()
    result = subprocess.run(['bash', str(WORKSPACE), *args], env=ros_child_env(),
                            capture_output=True, text=True, timeout=timeout)
    return result.returncode, result.stdout, result.stderr, time.monotonic() - start


def warnings_in(text):
    return [line for line in text.splitlines() if 'warn' in line.lower()]


def test_build_prints_no_warning():
    STAMP.unlink(missing_ok=True)  # present after any tools/workspace.sh build
    code, out, err, _ = workspace('build')
    assert code == 0, err
    assert warnings_in(out + err) == [], out + err
    assert STAMP.is_file()


def test_cli_call_after_a_build_is_fast_and_quiet():
    name = 'cli_timing'
    request = '{quaternion: {z: 0.3826834323650898, w: 0.9238795325112867}}'
    with NodeProcess(name=name) as node:
        # the first call waits for the node to come up
        code, out, err, _ = workspace('cli', '--server', '/' + name, '--timeout', '30',
                                      'call', 'quaternion_to_matrix', request)
        assert code == 0, (out, err, node.output())
        seconds = []
        while len(seconds) < 5 and min(seconds, default=math.inf) > CLI_CALL_TARGET_S:
            code, out, err, elapsed = workspace('cli', '--server', '/' + name, 'call',
                                                'quaternion_to_matrix', request)
            assert code == 0, (out, err)
            assert warnings_in(out + err) == [], out + err
            response = yaml.safe_load(out)
            assert response['success'] is True
            assert abs(response['matrix'][0] - 0.7071067811865476) < 1e-12  # cos 45 deg
            seconds.append(elapsed)
    assert min(seconds) <= CLI_CALL_TARGET_S, seconds
