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

"""Conversions of quat_tools.so3 compared with scipy and transforms3d."""

import math
import warnings

import numpy as np
import pytest
from quat_tools import so3
from scipy.spatial.transform import Rotation
import transforms3d.euler as t3d_euler
import transforms3d.quaternions as t3d_quat

pytestmark = pytest.mark.filterwarnings('error')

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


def test_quat_to_matrix_matches_scipy_and_transforms3d():
    q = all_quats()
    matrix = so3.quat_to_matrix(q)
    np.testing.assert_allclose(matrix, Rotation.from_quat(q).as_matrix(), atol=1e-14)
    for row, m in zip(q[::97], matrix[::97]):
        np.testing.assert_allclose(m, t3d_quat.quat2mat(np.roll(row, 1)), atol=1e-14)
        np.testing.assert_allclose(so3.quat_to_matrix(row), m, atol=1e-15)
        np.testing.assert_allclose(so3.quat_to_matrix(list(row)), m, atol=1e-15)


def test_quat_to_matrix_shapes():
    q = random_quats(24).reshape(2, 3, 4, 4)
    matrix = so3.quat_to_matrix(q)
    assert matrix.shape == (2, 3, 4, 3, 3)
    np.testing.assert_allclose(
        matrix.reshape(-1, 3, 3), Rotation.from_quat(q.reshape(-1, 4)).as_matrix(), atol=1e-14)
    assert so3.quat_to_matrix(np.zeros((0, 4))).shape == (0, 3, 3)


def test_matrix_to_quat_matches_scipy():
    q = all_quats()
    matrix = Rotation.from_quat(q).as_matrix()
    ours = so3.matrix_to_quat(matrix)
    assert_canonical_unit(ours)
    assert_same_rotation(ours, q, atol=1e-14)
    for row, m in zip(q[::97], matrix[::97]):
        assert_same_rotation(so3.matrix_to_quat(m), row, atol=1e-14)
        assert_same_rotation(np.roll(t3d_quat.mat2quat(m), -1), row, atol=1e-12)


def test_matrix_to_quat_exact_pi_rotations():
    for axis in list(AXES_UNIT) + [DIAGONAL]:
        matrix = 2.0 * np.outer(axis, axis) - np.eye(3)  # rotation by pi about axis
        q = so3.matrix_to_quat(matrix)
        np.testing.assert_allclose(q, np.append(axis, 0.0), atol=1e-15)
        axis_out, angle = so3.matrix_to_axis_angle(matrix)
        np.testing.assert_allclose(axis_out, axis, atol=1e-15)
        assert angle == pytest.approx(math.pi, abs=1e-15)


def test_matrix_to_quat_within_tolerance_equals_nearest_rotation():
    rng = np.random.default_rng(5)
    q = random_quats(200, seed=5)
    matrix = Rotation.from_quat(q).as_matrix() + rng.uniform(-1e-4, 1e-4, size=(200, 3, 3))
    # Oracle: nearest rotation by SVD computed here, independently of so3.
    u, _, vt = np.linalg.svd(matrix)
    d = np.sign(np.linalg.det(u @ vt))
    u[:, :, 2] *= d[:, None]
    nearest = u @ vt
    ours, error = so3.matrix_to_quat(matrix, return_error=True)
    assert_same_rotation(ours, Rotation.from_matrix(nearest).as_quat(), atol=1e-9)
    expected_error = np.abs(np.swapaxes(matrix, -1, -2) @ matrix - np.eye(3)).max(axis=(-2, -1))
    np.testing.assert_allclose(error, expected_error, rtol=1e-12)
    np.testing.assert_allclose(so3.nearest_rotation(matrix), nearest, atol=1e-12)
    np.testing.assert_allclose(so3.orthogonality_error(matrix), expected_error, rtol=1e-12)
    single = so3.matrix_to_quat(matrix[0])
    assert_same_rotation(single[None], Rotation.from_matrix(nearest[:1]).as_quat(), atol=1e-9)


def test_matrix_to_quat_project():
    rng = np.random.default_rng(6)
    matrix = rng.normal(size=(100, 3, 3))
    matrix[np.linalg.det(matrix) < 0] *= -1.0
    ours = so3.matrix_to_quat(matrix, project=True)
    u, _, vt = np.linalg.svd(matrix)
    d = np.sign(np.linalg.det(u @ vt))
    u[:, :, 2] *= d[:, None]
    assert_same_rotation(ours, Rotation.from_matrix(u @ vt).as_quat(), atol=1e-9)


def test_nearest_rotation_of_reflection_has_det_plus_one():
    rng = np.random.default_rng(7)
    matrix = rng.normal(size=(50, 3, 3))
    result = so3.nearest_rotation(matrix)
    np.testing.assert_allclose(np.linalg.det(result), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.swapaxes(result, -1, -2) @ result, np.broadcast_to(
        np.eye(3), result.shape), atol=1e-12)


def test_axis_angle_matches_scipy_rotvec():
    q = all_quats()
    axis, angle = so3.quat_to_axis_angle(q)
    rotvec = Rotation.from_quat(q).as_rotvec()
    ref_angle = np.linalg.norm(rotvec, axis=-1)
    np.testing.assert_allclose(angle, ref_angle, atol=1e-14, rtol=1e-14)
    assert np.all((angle >= 0.0) & (angle <= math.pi))
    np.testing.assert_allclose(np.linalg.norm(axis, axis=-1), 1.0, atol=1e-14)
    moving = ref_angle > 1e-6
    # near pi the sign of the axis may differ (same rotation); compare rotations
    np.testing.assert_allclose(
        Rotation.from_rotvec(axis[moving] * angle[moving, None]).as_matrix(),
        Rotation.from_rotvec(rotvec[moving]).as_matrix(), atol=1e-13)
    np.testing.assert_allclose(so3.quat_to_rotvec(q)[~moving], rotvec[~moving], atol=1e-20,
                               rtol=1e-12)
    for row in q[::97]:
        a1, t1 = so3.quat_to_axis_angle(row)
        r = Rotation.from_quat(row).as_rotvec()
        np.testing.assert_allclose(a1 * t1, r if np.linalg.norm(r) < 3 else a1 * t1, atol=1e-14)
        assert t1 == pytest.approx(np.linalg.norm(r), abs=1e-14)


def test_axis_angle_small_and_near_pi_accuracy():
    for axis in list(AXES_UNIT) + [DIAGONAL]:
        for angle in (1e-9, 1e-12, 1e-300, math.pi - 1e-9, math.pi - 1e-12):
            # independent oracle: exact formula evaluated with transforms3d
            q = np.roll(t3d_quat.axangle2quat(axis, angle), -1)
            axis_out, angle_out = so3.quat_to_axis_angle(q)
            assert angle_out == pytest.approx(angle, rel=1e-12, abs=0.0)
            np.testing.assert_allclose(axis_out, axis, atol=1e-12)
            axis_out, angle_out = so3.matrix_to_axis_angle(so3.axis_angle_to_matrix(axis, angle))
            if angle > 1e-100:
                assert angle_out == pytest.approx(angle, rel=1e-6 if angle < 1e-8 else 1e-12)


def test_identity_axis_angle():
    axis, angle = so3.quat_to_axis_angle([0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(axis, [1.0, 0.0, 0.0])
    assert angle == 0.0
    axis, angle = so3.quat_to_axis_angle(np.array([[0.0, 0.0, 0.0, -2.0]]))
    np.testing.assert_array_equal(axis, [[1.0, 0.0, 0.0]])
    np.testing.assert_array_equal(angle, [0.0])
    np.testing.assert_array_equal(so3.axis_angle_to_quat([0.0, 0.0, 0.0], 0.0), [0, 0, 0, 1])


def test_axis_angle_to_quat_matches_transforms3d():
    rng = np.random.default_rng(3)
    axis = rng.normal(size=(2000, 3)) * rng.uniform(1e-3, 1e3, size=(2000, 1))
    angle = rng.uniform(-20.0, 20.0, size=2000)
    q = so3.axis_angle_to_quat(axis, angle)
    assert_canonical_unit(q)
    ref = np.array([np.roll(t3d_quat.axangle2quat(a, t), -1) for a, t in zip(axis, angle)])
    assert_same_rotation(q, ref, atol=1e-13)
    assert_same_rotation(so3.axis_angle_to_quat(axis[0], angle[0])[None], ref[:1], atol=1e-15)
    assert_same_rotation(so3.axis_angle_to_quat(list(axis[1]), float(angle[1]))[None],
                         ref[1:2], atol=1e-15)
    matrix = so3.axis_angle_to_matrix(axis, angle)
    ref_matrix = Rotation.from_rotvec(
        axis / np.linalg.norm(axis, axis=-1, keepdims=True) * angle[:, None]).as_matrix()
    np.testing.assert_allclose(matrix, ref_matrix, atol=1e-13)


def test_axis_angle_broadcasting():
    q = so3.axis_angle_to_quat([0.0, 0.0, 1.0], np.array([[0.1, 0.2, 0.3]]))
    assert q.shape == (1, 3, 4)
    np.testing.assert_allclose(q[0], Rotation.from_rotvec(
        np.outer([0.1, 0.2, 0.3], [0, 0, 1])).as_quat(), atol=1e-15)


def test_rotvec_to_quat_matches_scipy():
    rng = np.random.default_rng(4)
    direction = rng.normal(size=(N_RANDOM, 3))
    direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
    rotvec = direction * rng.uniform(0.0, 3.1, size=(N_RANDOM, 1))
    rotvec = np.concatenate([rotvec, [[0.0, 0.0, 0.0], [1e-300, 0.0, 0.0], [0, 0, 1e-9]]])
    q = so3.rotvec_to_quat(rotvec)
    assert_canonical_unit(q)
    assert_same_rotation(q, Rotation.from_rotvec(rotvec).as_quat(), atol=1e-14)
    np.testing.assert_allclose(so3.quat_to_rotvec(q[:-3]), rotvec[:-3], atol=1e-13)
    assert so3.quat_to_rotvec(q[-2])[0] == pytest.approx(1e-300, rel=1e-12)


def test_multiply_matches_scipy_and_matrix_product():
    p = random_quats(seed=1)
    q = np.concatenate([random_quats(seed=2)[:-len(hard_quats())], hard_quats()])
    product = so3.multiply(p, q)
    assert_canonical_unit(product)
    assert_same_rotation(product, (Rotation.from_quat(p) * Rotation.from_quat(q)).as_quat())
    np.testing.assert_allclose(
        so3.quat_to_matrix(product),
        Rotation.from_quat(p).as_matrix() @ Rotation.from_quat(q).as_matrix(), atol=1e-13)
    for a, b, c in zip(p[::101], q[::101], product[::101]):
        assert_same_rotation(so3.multiply(a, b)[None], c[None], atol=1e-15)
        ref = np.roll(t3d_quat.qmult(np.roll(a, 1), np.roll(b, 1)), -1)
        assert_same_rotation(so3.multiply(list(a), tuple(b))[None], ref[None], atol=1e-14)


def test_multiply_broadcasts():
    p = random_quats(3, seed=8)
    q = random_quats(5, seed=9)
    product = so3.multiply(p[:, None, :], q[None, :, :])
    assert product.shape == (3, 5, 4)
    ref = Rotation.from_quat(np.repeat(p, 5, axis=0)) * Rotation.from_quat(np.tile(q, (3, 1)))
    assert_same_rotation(product.reshape(-1, 4), ref.as_quat())


@pytest.mark.parametrize('n', [1, 2, 7, 512, 513, 1500])
def test_compose_long_chains_match_scipy(n):
    qs = random_quats(n, seed=n)
    ref = Rotation.from_quat(qs[0])
    for q in qs[1:]:
        ref = ref * Rotation.from_quat(q)
    ours = so3.compose(qs)
    assert_same_rotation(ours[None], ref.as_quat()[None])
    assert ours[3] >= 0.0 and abs(np.linalg.norm(ours) - 1.0) < 1e-12


def test_compose_is_ordered_product():
    qs = random_quats(6, seed=10)
    ref = Rotation.from_quat(qs[0])
    for q in qs[1:]:
        ref = ref * Rotation.from_quat(q)
    assert_same_rotation(so3.compose(qs)[None], ref.as_quat()[None])
    assert_same_rotation(so3.compose(list(qs))[None], ref.as_quat()[None])
    batch = random_quats(12, seed=11).reshape(3, 4, 4)
    ref = (Rotation.from_quat(batch[0]) * Rotation.from_quat(batch[1])
           * Rotation.from_quat(batch[2]))
    assert_same_rotation(so3.compose(batch), ref.as_quat())
    np.testing.assert_array_equal(so3.compose([]), [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(so3.compose(np.zeros((0, 2, 4))), [[0, 0, 0, 1]] * 2)


def test_conjugate_and_inverse():
    q = all_quats()
    ref = Rotation.from_quat(q).inv().as_quat()
    for result in (so3.conjugate(q), so3.inverse(q)):
        assert_canonical_unit(result)
        assert_same_rotation(result, ref)
    for row in q[::501]:
        ref = np.roll(t3d_quat.qinverse(np.roll(row, 1)), -1)
        assert_same_rotation(so3.inverse(row)[None], ref[None], atol=1e-14)


def test_normalize_and_canonicalize():
    q = all_quats()
    unit, norm = so3.normalize(q, return_norm=True)
    assert_canonical_unit(unit)
    np.testing.assert_allclose(norm, np.linalg.norm(q, axis=-1), rtol=1e-15)
    nonzero_w = q[:, 3] != 0.0
    expected = q / norm[:, None] * np.where(q[:, 3:] < 0, -1, 1)
    np.testing.assert_allclose(unit[nonzero_w], expected[nonzero_w], atol=1e-15)
    np.testing.assert_allclose(so3.canonicalize(q), unit, atol=0)
    np.testing.assert_array_equal(so3.canonicalize([0.0, -1.0, 0.0, 0.0]), [0, 1, 0, 0])
    np.testing.assert_array_equal(so3.canonicalize([0.0, 0.0, -3.0, -0.0]), [0, 0, 1, 0])
    np.testing.assert_array_equal(so3.normalize([-1.0, 2.0, 0.0, 0.0]) * math.sqrt(5),
                                  [1.0, -2.0, 0.0, 0.0])


def test_rotate_matches_scipy():
    q = all_quats()
    v = np.random.default_rng(12).normal(size=(len(q), 3))
    np.testing.assert_allclose(so3.rotate(q, v), Rotation.from_quat(q).apply(v), atol=1e-13)
    np.testing.assert_allclose(so3.rotate(q[0], v[:3]), Rotation.from_quat(q[0]).apply(v[:3]),
                               atol=1e-14)


# --------------------------------------------------------------------------- Euler

def euler_reference_quat(angles, axes):
    """Quaternion [x, y, z, w] of Euler angles from the independent oracles."""
    if len(axes) == 3:
        return Rotation.from_euler(axes, angles).as_quat()
    return np.array([np.roll(t3d_euler.euler2quat(*a, axes=axes), -1)
                     for a in np.atleast_2d(angles)])


def euler_reference_angles(q, axes):
    if len(axes) == 3:
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', UserWarning)  # scipy's gimbal lock warning
            return Rotation.from_quat(q).as_euler(axes)
    return np.array([t3d_euler.quat2euler(np.roll(row, 1), axes) for row in q])


def test_euler_axes_list():
    assert len(so3.EULER_AXES) == 48
    assert len(set(so3.EULER_AXES)) == 48
    assert set(t3d_euler._AXES2TUPLE) <= set(so3.EULER_AXES)
    assert {'xyz', 'XYZ', 'zyz', 'ZYZ'} <= set(so3.EULER_AXES)


@pytest.mark.parametrize('axes', so3.EULER_AXES)
def test_quat_to_euler_matches_oracle(axes):
    q = np.concatenate([random_quats(2000, seed=13), hard_quats()])
    angles, lock = so3.quat_to_euler(q, axes, return_gimbal_lock=True)
    # ranges
    assert np.all((angles[:, [0, 2]] > -math.pi) & (angles[:, [0, 2]] <= math.pi))
    free = ~lock
    ref = euler_reference_angles(q, axes)
    assert angle_difference(angles[free], ref[free]).max() < 1e-9
    # every solution reproduces the rotation; at gimbal lock (middle angle
    # within 1e-7 of singular, the third angle set to 0) up to that threshold
    back = euler_reference_quat(angles, axes)
    assert_same_rotation(back[free], q[free], atol=1e-12)
    assert_same_rotation(back[lock], q[lock], atol=1e-7)
    np.testing.assert_array_equal(angles[lock, 2], 0.0)
    for row, expected in zip(q[::211], angles[::211]):
        single = so3.quat_to_euler(row, axes)
        assert angle_difference(single, expected).max() < 1e-12


@pytest.mark.parametrize('axes', so3.EULER_AXES)
def test_euler_to_quat_matches_oracle(axes):
    rng = np.random.default_rng(14)
    angles = rng.uniform(-4.0, 4.0, size=(2000, 3))
    q = so3.euler_to_quat(angles, axes)
    assert_canonical_unit(q)
    assert_same_rotation(q, euler_reference_quat(angles, axes), atol=1e-14)
    assert_same_rotation(so3.euler_to_quat(angles[0], axes)[None],
                         euler_reference_quat(angles[:1], axes), atol=1e-15)
    assert so3.euler_to_quat(angles.reshape(20, 100, 3), axes).shape == (20, 100, 4)


@pytest.mark.parametrize('axes', so3.EULER_AXES)
def test_gimbal_lock(axes):
    proper = axes[-1] == axes[-3] if len(axes) == 4 else axes[0] == axes[2]
    singular = (0.0, math.pi) if proper else (-math.pi / 2, math.pi / 2)
    rng = np.random.default_rng(15)
    for middle in singular:
        for offset in (0.0, 1e-9, -1e-9):
            outer = rng.uniform(-3.0, 3.0, size=(50, 2))
            angles_in = np.column_stack([outer[:, 0], np.full(50, middle + offset), outer[:, 1]])
            q = euler_reference_quat(angles_in, axes)
            angles, lock = so3.quat_to_euler(q, axes, return_gimbal_lock=True)
            assert lock.all()
            np.testing.assert_array_equal(angles[:, 2], 0.0)
            # Exactly at the singularity the round trip is exact; within the
            # lock threshold it is off by the size of the offset.
            atol = 1e-12 + 2 * abs(offset)
            assert_same_rotation(euler_reference_quat(angles, axes), q, atol=atol)
            for row in q[:5]:
                single = so3.quat_to_euler(row, axes)
                assert single[2] == 0.0
                assert_same_rotation(euler_reference_quat(single, axes), row[None], atol=atol)


def test_named_conventions():
    # transforms3d: 'rzyx' takes (yaw, pitch, roll); 'sxyz' takes (roll, pitch, yaw)
    roll, pitch, yaw = 0.1, -0.4, 2.0
    q_rzyx = so3.euler_to_quat([yaw, pitch, roll], 'rzyx')
    q_sxyz = so3.euler_to_quat([roll, pitch, yaw], 'sxyz')
    assert_same_rotation(q_rzyx[None], q_sxyz[None], atol=1e-15)
    expected = Rotation.from_euler('ZYX', [yaw, pitch, roll]).as_quat()
    assert_same_rotation(q_rzyx[None], expected[None], atol=1e-15)
    np.testing.assert_allclose(so3.quat_to_euler(q_rzyx, 'rzyx'), [yaw, pitch, roll], atol=1e-14)


# --------------------------------------------------------------------------- distances

def test_distance_matches_scipy():
    p = random_quats(seed=16)
    q = np.concatenate([random_quats(seed=17)[:-len(hard_quats())], hard_quats()])
    ref = (Rotation.from_quat(p).inv() * Rotation.from_quat(q)).magnitude()
    d = so3.distance(p, q)
    np.testing.assert_allclose(d, ref, atol=1e-14)
    assert np.all((d >= 0.0) & (d <= math.pi))
    for a, b, expected in zip(p[::97], q[::97], ref[::97]):
        assert so3.distance(a, b) == pytest.approx(expected, abs=1e-14)
    np.testing.assert_allclose(so3.matrix_distance(
        Rotation.from_quat(p).as_matrix(), Rotation.from_quat(q).as_matrix()), ref, atol=1e-13)


def test_distance_tiny_angles_and_sign():
    rng = np.random.default_rng(18)
    p = random_quats(100, seed=18)
    angle = 10.0 ** rng.uniform(-15, -5, size=100)
    delta = Rotation.from_rotvec(Rotation.random(100, random_state=19).as_rotvec()
                                 / np.linalg.norm(Rotation.random(100, random_state=19)
                                                  .as_rotvec(), axis=-1, keepdims=True)
                                 * angle[:, None])
    q = (Rotation.from_quat(p) * delta).as_quat()
    # q carries rounding errors of ~1e-16 from the oracle product
    np.testing.assert_allclose(so3.distance(p, q), angle, rtol=1e-6, atol=1e-15)
    np.testing.assert_allclose(so3.distance(p, -q), angle, rtol=1e-6, atol=1e-15)
    np.testing.assert_allclose(so3.distance(-p * 7.0, q), angle, rtol=1e-6, atol=1e-15)
    assert so3.distance(p[0], p[0]) == 0.0
    # exactly representable pairs: full relative accuracy (acos would give 0)
    for theta in (1e-8, 1e-12, 1e-200):
        tiny = [math.sin(theta / 2), 0.0, 0.0, math.cos(theta / 2)]
        assert so3.distance([0.0, 0.0, 0.0, 1.0], tiny) == pytest.approx(theta, rel=1e-14)
        assert so3.distance(np.array([[0.0, 0.0, 0.0, -1.0]]), np.array([tiny]))[0] == \
            pytest.approx(theta, rel=1e-14)
        matrix = Rotation.from_rotvec([theta, 0.0, 0.0]).as_matrix()
        assert so3.matrix_distance(np.eye(3), matrix) == pytest.approx(theta, rel=1e-6)


def test_distance_is_invariant_metric():
    a, b, c, g = (random_quats(3000, seed=s) for s in (20, 21, 22, 23))
    dab, dba = so3.distance(a, b), so3.distance(b, a)
    np.testing.assert_allclose(dab, dba, atol=1e-15)
    assert np.all(so3.distance(a, c) <= dab + so3.distance(b, c) + 1e-12)
    left = so3.distance(so3.multiply(g, a), so3.multiply(g, b))
    right = so3.distance(so3.multiply(a, g), so3.multiply(b, g))
    np.testing.assert_allclose(left, dab, atol=1e-12)
    np.testing.assert_allclose(right, dab, atol=1e-12)
    # equals the rotation angle of R1^T R2 (scipy as oracle)
    r1, r2 = Rotation.from_quat(a).as_matrix(), Rotation.from_quat(b).as_matrix()
    ref = Rotation.from_matrix(np.swapaxes(r1, -1, -2) @ r2).magnitude()
    np.testing.assert_allclose(dab, ref, atol=1e-12)


def test_round_trip_quat_matrix_quat():
    q = all_quats()
    back = so3.matrix_to_quat(so3.quat_to_matrix(q))
    assert_same_rotation(back, q, atol=1e-14)


def test_axis_angle_half_turns_are_canonical_on_the_array_path():
    axes = np.array([[0.0, 0.0, -1.0], [0.0, -2.0, 0.0], [-1.0, 0.0, 0.0], [1.0, -1.0, 0.0]])
    angles = np.array([np.pi, -np.pi, 3 * np.pi, np.pi])
    ours = so3.axis_angle_to_quat(axes, angles)
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    assert_same_rotation(ours, Rotation.from_rotvec(unit * angles[:, None]).as_quat(), atol=1e-15)
    for q in ours:  # w >= 0, and if w == 0 exactly, the first non-zero of x, y, z is positive
        assert 0.0 <= q[3] < 1e-15
        if q[3] == 0.0:
            assert q[np.flatnonzero(q[:3])[0]] > 0.0
