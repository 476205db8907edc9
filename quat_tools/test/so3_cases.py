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

"""Inputs and assertions shared by the so3 tests (scipy makes the random inputs)."""

import math

import numpy as np
from scipy.spatial.transform import Rotation

N_RANDOM = 10000


AXES_UNIT = np.eye(3)


DIAGONAL = np.ones(3) / math.sqrt(3.0)


def random_quats(n=N_RANDOM, seed=0):
    """Random non-unit quaternions from an independent generator (scipy's random)."""
    q = Rotation.random(n, random_state=seed).as_quat()
    scale = np.random.default_rng(seed).uniform(0.1, 10.0, size=(n, 1))
    return q * scale


def hard_quats():
    """Identity, tiny and near-pi angles, exact pi rotations, 90-degree multiples."""
    rotvecs = [np.zeros(3)]
    for axis in list(AXES_UNIT) + [DIAGONAL, -DIAGONAL, np.array([0.0, -1.0, 0.0])]:
        for angle in (1e-9, 1e-15, math.pi - 1e-9, math.pi, math.pi / 2, 3 * math.pi / 4):
            rotvecs.append(axis * angle)
    q = Rotation.from_rotvec(np.array(rotvecs)).as_quat()
    # 90-degree multiples: all 24 rotations of the cube
    cube = Rotation.create_group('O').as_quat()
    q = np.concatenate([q, cube, -q[:5], 3.0 * q[:5], 1e-3 * q[:5]])
    return q


def all_quats():
    return np.concatenate([random_quats(), hard_quats()])


def assert_same_rotation(q_ours, q_ref, atol=1e-12):
    """Quaternions equal up to sign (compared to unit reference)."""
    q_ref = q_ref / np.linalg.norm(q_ref, axis=-1, keepdims=True)
    error = np.minimum(np.abs(q_ours - q_ref).max(axis=-1), np.abs(q_ours + q_ref).max(axis=-1))
    assert error.max() <= atol


def assert_canonical_unit(q):
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-14)
    w = q[..., 3]
    assert np.all(w >= 0.0)
    zero_w = q[w == 0.0]
    for row in zero_w:
        nonzero = row[:3][row[:3] != 0.0]
        assert nonzero[0] > 0.0


def angle_difference(a, b):
    """Difference of angles modulo 2 pi, in [0, pi]."""
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))
