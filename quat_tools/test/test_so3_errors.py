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

"""Invalid input, extreme magnitudes, warnings and the ROS-free import of so3."""

import math

import numpy as np
import pytest
from quat_tools import so3
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.filterwarnings('error')


QUAT_FUNCTIONS = [
    so3.normalize, so3.canonicalize, so3.conjugate, so3.inverse, so3.quat_to_matrix,
    so3.quat_to_axis_angle, so3.quat_to_rotvec, so3.quat_to_euler,
    lambda q: so3.multiply(q, [0.0, 0.0, 0.0, 1.0]),
    lambda q: so3.multiply([0.0, 0.0, 0.0, 1.0], q),
    lambda q: so3.distance(q, [0.0, 0.0, 0.0, 1.0]),
    lambda q: so3.rotate(q, [1.0, 2.0, 3.0]),
    lambda q: so3.compose([q, q]),
    lambda q: so3.slerp(q, [0.0, 0.0, 0.0, 1.0], 0.5),
    lambda q: so3.nearest(q, [[0.0, 0.0, 0.0, 1.0]]),
]


@pytest.mark.parametrize('function', QUAT_FUNCTIONS)
@pytest.mark.parametrize('bad, message', [
    ([0.0, math.nan, 0.0, 1.0], 'finite'),
    ([0.0, 0.0, math.inf, 1.0], 'finite'),
    ([0.0, 0.0, 0.0, -math.inf], 'finite'),
    ([0.0, 0.0, 0.0, 0.0], 'non-zero norm'),
    ([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]], 'non-zero norm'),
    ([1.0, 0.0, 0.0], r'shape \(\.\.\., 4\), got \(3,\)'),
    ([[1.0, 0.0, 0.0, 0.0, 0.0]], r'shape \(\.\.\., 4\), got \(1, 5\)'),
    (np.float64(1.0), r'shape \(\.\.\., 4\), got \(\)'),
    (['a', 'b', 'c', 'd'], 'real numbers'),
    (np.array([1j, 0, 0, 1]), 'real numbers'),
])
def test_bad_quaternions_raise(function, bad, message):
    with pytest.raises(ValueError, match=message):
        function(bad)


def test_error_names_the_argument_and_index():
    q = np.zeros((3, 4))
    q[:, 3] = 1.0
    q[2, 1] = math.nan
    with pytest.raises(ValueError, match=r'`q2`.*finite.*index \(2, 1\)'):
        so3.distance(np.array([0.0, 0.0, 0.0, 1.0]), q)
    q[2, 1] = 0.0
    q[1] = 0.0
    with pytest.raises(ValueError, match=r'`q`.*non-zero norm.*index \(1,\)'):
        so3.quat_to_matrix(q)


@pytest.mark.parametrize('function', [so3.matrix_to_quat, so3.matrix_to_axis_angle,
                                      lambda m: so3.matrix_distance(m, np.eye(3))])
def test_bad_matrices_raise(function):
    with pytest.raises(ValueError, match=r'shape \(\.\.\., 3, 3\), got \(3,\)'):
        function(np.ones(3))
    with pytest.raises(ValueError, match=r'shape \(\.\.\., 3, 3\), got \(2, 3\)'):
        function(np.ones((2, 3)))
    with pytest.raises(ValueError, match='finite'):
        function(np.full((3, 3), math.nan))
    reflection = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match=r'orthogonality error 0 and det -1'):
        function(reflection)
    with pytest.raises(ValueError, match=r'det 0'):
        function(np.zeros((3, 3)))
    scaled = np.eye(3) * 1.01
    with pytest.raises(ValueError, match=r'orthogonality error 0\.0201 and det 1\.0303'):
        function(scaled)
    batch = np.stack([np.eye(3), np.eye(3), reflection])
    with pytest.raises(ValueError, match=r'det -1 at index \(2,\)'):
        function(batch)


def test_matrix_tolerance_and_project():
    scaled = np.eye(3) * 1.01
    with pytest.raises(ValueError, match=r'orthogonality error <= 0\.001'):
        so3.matrix_to_quat(scaled)
    np.testing.assert_allclose(so3.matrix_to_quat(scaled, tolerance=0.03), [0, 0, 0, 1])
    np.testing.assert_allclose(so3.matrix_to_quat(scaled * 5.0, project=True), [0, 0, 0, 1])
    with pytest.raises(ValueError, match='det > 0'):
        so3.matrix_to_quat(-scaled, project=True)
    with pytest.raises(ValueError, match='tolerance'):
        so3.matrix_to_quat(np.eye(3), tolerance=-1.0)
    with pytest.raises(ValueError, match='tolerance'):
        so3.matrix_to_quat(np.eye(3), tolerance='big')
    q, error = so3.matrix_to_quat(scaled, tolerance=0.1, return_error=True)
    assert error == pytest.approx(1.01 ** 2 - 1.0, rel=1e-12)


def test_bad_axis_angle_and_rotvec():
    with pytest.raises(ValueError, match='zero axis'):
        so3.axis_angle_to_quat([0.0, 0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match=r'zero axis at index \(1,\)'):
        so3.axis_angle_to_quat([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]], [0.0, 0.5])
    with pytest.raises(ValueError, match='`angle`.*finite'):
        so3.axis_angle_to_quat([1.0, 0.0, 0.0], math.inf)
    with pytest.raises(ValueError, match='`axis`.*finite'):
        so3.axis_angle_to_matrix([1.0, math.nan, 0.0], 1.0)
    with pytest.raises(ValueError, match=r'`axis`.*shape \(\.\.\., 3\), got \(4,\)'):
        so3.axis_angle_to_quat([1.0, 0.0, 0.0, 0.0], 1.0)
    with pytest.raises(ValueError, match='`rotvec`.*finite'):
        so3.rotvec_to_quat([math.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match='finite norm'):
        so3.rotvec_to_quat([1.7e308, 1.7e308, 0.0])
    with pytest.raises(ValueError, match=r'`v`.*shape'):
        so3.rotate([0.0, 0.0, 0.0, 1.0], [1.0, 2.0])


def test_unknown_euler_axes_lists_valid_ones():
    for bad in ('abc', 'sxyy', 'xYz', '', None, 'SXYZ'):
        with pytest.raises(ValueError, match=r"Unknown Euler axes.*'?sxyz, sxyx.*ZYZ"):
            so3.quat_to_euler([0.0, 0.0, 0.0, 1.0], bad)
        with pytest.raises(ValueError, match='Unknown Euler axes'):
            so3.euler_to_quat([0.0, 0.0, 0.0], bad)
    with pytest.raises(ValueError, match=r'`angles`.*shape \(\.\.\., 3\)'):
        so3.euler_to_quat([0.0, 0.0], 'sxyz')
    with pytest.raises(ValueError, match='`angles`.*finite'):
        so3.euler_to_quat([0.0, math.nan, 0.0], 'sxyz')


def test_bad_sampler_arguments():
    for bad_n in (-1, 1.5, '3', None, True):
        for sampler in (so3.sample_uniform, so3.sample_super_fibonacci):
            with pytest.raises(ValueError, match='`n`'):
                sampler(bad_n)
        with pytest.raises(ValueError, match='`n`'):
            so3.sample_near([0.0, 0.0, 0.0, 1.0], 0.1, bad_n)
    for bad_rng in ('seed', -3, 1.5):
        with pytest.raises(ValueError, match='`rng`'):
            so3.sample_uniform(3, rng=bad_rng)
    for bad_angle in (-0.1, math.nan, math.inf, 'x'):
        with pytest.raises(ValueError, match='`max_angle`'):
            so3.sample_near([0.0, 0.0, 0.0, 1.0], bad_angle, 3)
    with pytest.raises(ValueError, match='`center`.*shape'):
        so3.sample_near([[0.0, 0.0, 0.0, 1.0]] * 2, 0.1, 3)
    with pytest.raises(ValueError, match='`center`.*non-zero'):
        so3.sample_near([0.0, 0.0, 0.0, 0.0], 0.1, 3)


# ------------------------------------------------------------- extreme magnitudes

@pytest.mark.parametrize('scale', [1e-300, 1e300, 2.0 ** -1000, 2.0 ** 1000, 2.0 ** -500])
def test_extreme_magnitudes(scale):
    q = Rotation.random(200, random_state=30).as_quat()
    scaled = q * scale
    expected = so3.normalize(q)
    tol = 0.0 if math.log2(scale).is_integer() else 1e-15
    np.testing.assert_allclose(so3.normalize(scaled), expected, atol=tol, rtol=0)
    np.testing.assert_allclose(so3.quat_to_matrix(scaled), Rotation.from_quat(q).as_matrix(),
                               atol=1e-12)
    np.testing.assert_allclose(so3.distance(scaled, q), 0.0, atol=1e-7)
    axis, angle = so3.quat_to_axis_angle(scaled)
    np.testing.assert_allclose(angle, Rotation.from_quat(q).magnitude(), atol=1e-12)
    for row, exp in zip(scaled[:5], expected[:5]):
        np.testing.assert_allclose(so3.normalize(row), exp, atol=max(tol, 1e-15))
        np.testing.assert_allclose(so3.multiply(row, row), so3.multiply(exp, exp), atol=1e-12)
    unit, norm = so3.normalize(scaled, return_norm=True)
    with np.errstate(over='ignore'):
        np.testing.assert_allclose(norm, np.linalg.norm(q, axis=-1) * scale, rtol=1e-12)
    # axes and rotation vectors of extreme length
    np.testing.assert_allclose(so3.axis_angle_to_quat(q[:, :3] * scale, 0.7),
                               so3.axis_angle_to_quat(q[:, :3], 0.7), atol=1e-12)


def test_huge_components_norm_overflows_but_unit_is_exact():
    q = np.array([1.5e308, -1.5e308, 1e308, 0.0])
    unit, norm = so3.normalize(q, return_norm=True)
    assert norm == math.inf
    np.testing.assert_allclose(unit, q / np.linalg.norm(q / 1e308) / 1e308, atol=1e-15)
    tiny = np.array([5e-324, 0.0, 0.0, 5e-324])
    np.testing.assert_allclose(so3.normalize(tiny), [2 ** -0.5, 0, 0, 2 ** -0.5], atol=1e-16)
    axis, angle = so3.quat_to_axis_angle(tiny)
    assert angle == pytest.approx(math.pi / 2, abs=1e-15)


def test_tiny_rotation_vector_components():
    q = so3.rotvec_to_quat([1e-300, 2e-300, 0.0])
    assert q[0] == pytest.approx(0.5e-300, rel=1e-14)
    axis, angle = so3.quat_to_axis_angle(q)
    assert angle == pytest.approx(math.sqrt(5) * 1e-300, rel=1e-14)
    np.testing.assert_allclose(axis, np.array([1.0, 2.0, 0.0]) / math.sqrt(5), atol=1e-15)


# ------------------------------------------------------------- no warnings

def test_no_runtime_warnings_on_edge_input(recwarn):
    inputs = [np.zeros((0, 4)), np.array([0.0, 0.0, 0.0, 1.0]), np.array([1e308] * 4),
              np.array([5e-324, 0, 0, 0]), np.array([[0.0, 1.0, 0.0, 0.0]] * 3)]
    for q in inputs:
        so3.quat_to_matrix(q)
        so3.quat_to_axis_angle(q)
        so3.quat_to_euler(q, 'rzxz', return_gimbal_lock=True)
        so3.distance(q, q)
        so3.normalize(q, return_norm=True)
    for bad in (np.full(4, math.nan), np.zeros(4), np.full((2, 4), math.inf)):
        with pytest.raises(ValueError):
            so3.normalize(bad, return_norm=True)
    so3.matrix_to_quat(np.eye(3) * 1e300, project=True)
    so3.orthogonality_error(np.eye(3) * 1e300)
    so3.sample_near([0.0, 0.0, 0.0, 1.0], 0.0, 5, rng=1)
    so3.sample_near([0.0, 0.0, 0.0, 1.0], 1e-300, 5, rng=1)
    assert not recwarn.list


def test_long_bad_axes_string_is_abbreviated_in_the_message():
    with pytest.raises(ValueError, match='Unknown Euler axes') as error:
        so3.quat_to_euler([0.0, 0.0, 0.0, 1.0], 'q' * 5000)
    assert len(str(error.value)) < 1000
