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
quat_tools.transformations against independent oracles, and properties.

Oracles: transforms3d 0.4.2 called the way tf_transformations 1.1.1 calls it (quaternions
reordered to its ``[w, x, y, z]``), and Christoph Gohlke's ``transformations`` package (the code
tf forked; also ``[w, x, y, z]``) for the functions tf implements itself.  Properties:
``R R^T = I``, ``M M^-1 = I``, ``decompose(compose(x)) = x``.  Run with warnings as errors.
"""

import math

import numpy
import pytest
from quat_tools import transformations as tft
import transformations as gohlke
import transforms3d

pytestmark = pytest.mark.filterwarnings('error')

AXES = sorted(tft._AXES2TUPLE)
RNG = numpy.random.default_rng(20260117)
ANGLES = [tuple(a) for a in RNG.uniform(-math.pi, math.pi, (40, 3))] + [
    (0.0, 0.0, 0.0), (math.pi, 0.0, 0.0), (0.1, math.pi / 2, 0.3), (0.1, -math.pi / 2, 0.3),
    (0.2, math.pi, -0.7), (3.5, -4.0, 7.0), (0.3, math.pi / 2 - 1e-9, 0.5),
    (0.3, 1e-9, 0.5)]
QUATS = [list(q / numpy.linalg.norm(q)) for q in RNG.normal(size=(40, 4))] + [
    [0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.5, 0.5], [1e-9, 0.0, 0.0, -1.0],
    [0.5, 0.5, 0.5, 0.5], [3.0, -1.0, 2.0, 0.5]]


def wxyz(q):
    x, y, z, w = q
    return [w, x, y, z]


def xyzw(q):
    w, x, y, z = q
    return [x, y, z, w]


def t3d_affine(block, translation=(0.0, 0.0, 0.0)):
    return transforms3d.affines.compose(translation, block, [1.0, 1.0, 1.0])


def same_rotation(q0, q1, tol=1e-14):
    q0, q1 = numpy.asarray(q0) / numpy.linalg.norm(q0), numpy.asarray(q1) / numpy.linalg.norm(q1)
    return min(numpy.abs(q0 - q1).max(), numpy.abs(q0 + q1).max()) <= tol


def angle_difference(a, b):
    return float(numpy.abs((numpy.subtract(a, b) + math.pi) % (2 * math.pi) - math.pi).max())


def random_affine(rng):
    matrix = tft.compose_matrix(scale=rng.uniform(0.5, 2.0, 3), shear=rng.uniform(-0.5, 0.5, 3),
                                angles=rng.uniform(-3, 3, 3), translate=rng.normal(size=3))
    return matrix


# ---- rotations: tf 1.1.1 = transforms3d ----

@pytest.mark.parametrize('axes', AXES)
def test_quaternion_from_euler_is_tfs_with_its_sign(axes):
    for angles in ANGLES:
        ours = tft.quaternion_from_euler(*angles, axes=axes)
        expected = xyzw(transforms3d.euler.euler2quat(*angles, axes=axes))
        assert type(ours) is tuple and len(ours) == 4
        numpy.testing.assert_allclose(ours, expected, rtol=0, atol=4e-16)
        code = tft._AXES2TUPLE[axes]
        assert tft.quaternion_from_euler(*angles, axes=code) == ours


@pytest.mark.parametrize('axes', AXES)
def test_euler_matrix_is_tfs(axes):
    for angles in ANGLES:
        expected = t3d_affine(transforms3d.euler.euler2mat(*angles, axes=axes))
        numpy.testing.assert_allclose(tft.euler_matrix(*angles, axes=axes), expected,
                                      rtol=0, atol=1e-15)


def _t3d_lock(angles, axes):
    """Whether transforms3d's mat2euler takes its gimbal lock branch for these angles."""
    matrix = transforms3d.euler.euler2mat(*angles, axes=axes)
    first, parity, repetition, frame = tft._AXES2TUPLE[axes]
    i, j = first, [1, 2, 0, 1][first + parity]
    k = [1, 2, 0, 1][first - parity + 1]
    if repetition:
        return math.hypot(matrix[i, j], matrix[i, k]) <= 4 * numpy.finfo(float).eps
    return math.hypot(matrix[i, i], matrix[j, i]) <= 4 * numpy.finfo(float).eps


@pytest.mark.parametrize('axes', AXES)
def test_euler_from_matrix_and_quaternion_are_tfs(axes):
    for angles in ANGLES:
        matrix = tft.euler_matrix(*angles, axes=axes)
        expected = transforms3d.euler.mat2euler(matrix, axes=axes)
        ours = tft.euler_from_matrix(matrix, axes)
        assert type(ours) is tuple and len(ours) == 3
        near_lock = (abs(abs(expected[1]) - math.pi / 2) < 1e-6 if axes[1] != axes[3]
                     else min(abs(expected[1]), abs(abs(expected[1]) - math.pi)) < 1e-6)
        if near_lock and not _t3d_lock(angles, axes):
            # tf splits the lock angle by rounding noise; the rotation is what is defined
            numpy.testing.assert_allclose(tft.euler_matrix(*ours, axes=axes), matrix,
                                          atol=1e-14)
        else:
            assert angle_difference(ours, expected) <= 1e-14, (angles, ours, expected)
        q = tft.quaternion_from_euler(*angles, axes=axes)
        from_quat = tft.euler_from_quaternion(q, axes)
        if near_lock:
            numpy.testing.assert_allclose(tft.euler_matrix(*from_quat, axes=axes), matrix,
                                          atol=1e-14)
        else:
            assert angle_difference(from_quat, expected) <= 1e-14


def test_gimbal_lock_zeroes_the_angle_tf_zeroes():
    # tf: the third angle of a static name, the first of a rotating one
    for axes, angles in (('sxyz', (0.4, math.pi / 2, 0.0)), ('rzyx', (0.0, math.pi / 2, 0.4)),
                         ('szxz', (0.0, 0.0, 0.0)), ('rxyz', (0.0, -math.pi / 2, 0.4))):
        matrix = tft.euler_matrix(*angles, axes=axes)
        expected = transforms3d.euler.mat2euler(matrix, axes=axes)
        assert angle_difference(tft.euler_from_matrix(matrix, axes), expected) <= 1e-15
        q = tft.quaternion_from_euler(*angles, axes=axes)
        assert angle_difference(tft.euler_from_quaternion(q, axes), expected) <= 1e-15


def test_quaternion_matrix_and_back_are_tfs():
    for q in QUATS:
        expected = t3d_affine(transforms3d.quaternions.quat2mat(wxyz(q)))
        matrix = tft.quaternion_matrix(q)
        numpy.testing.assert_allclose(matrix, expected, rtol=0, atol=1e-15)
        numpy.testing.assert_allclose(matrix, gohlke.quaternion_matrix(wxyz(q)), atol=1e-15)
        ours = tft.quaternion_from_matrix(matrix)
        assert type(ours) is tuple and ours[3] >= 0.0
        tf = xyzw(transforms3d.quaternions.mat2quat(transforms3d.affines.decompose(matrix)[1]))
        assert same_rotation(ours, tf, 1e-14) and same_rotation(ours, q, 1e-14)


def test_quaternion_from_matrix_of_scaled_sheared_and_noisy_matrices_is_tfs():
    rng = numpy.random.default_rng(3)
    for _ in range(20):
        matrix = random_affine(rng)
        tf = xyzw(transforms3d.quaternions.mat2quat(transforms3d.affines.decompose(matrix)[1]))
        assert same_rotation(tft.quaternion_from_matrix(matrix), tf, 1e-13)
        # tf reads Euler angles from the raw entries of such a matrix, and so does this
        assert angle_difference(tft.euler_from_matrix(matrix),
                                transforms3d.euler.mat2euler(matrix)) <= 1e-14
        noisy = tft.quaternion_matrix(tft.random_quaternion(rng.random(3)))
        noisy[:3, :3] += rng.normal(scale=1e-9, size=(3, 3))
        tf = xyzw(transforms3d.quaternions.mat2quat(noisy[:3, :3]))  # nearest rotation
        assert same_rotation(tft.quaternion_from_matrix(noisy), tf, 1e-12)


def test_quaternion_multiply_is_tfs_unnormalized():
    for q1, q0 in zip(QUATS, QUATS[::-1]):
        expected = xyzw(transforms3d.quaternions.qmult(wxyz(q1), wxyz(q0)))
        numpy.testing.assert_allclose(tft.quaternion_multiply(q1, q0), expected, atol=1e-15)
    assert tft.quaternion_multiply([1, -2, 3, 4], [-5, 6, 7, 8]) == (-44, -14, 48, 28)


def test_quaternion_about_axis_and_rotation_matrix_are_tfs():
    for angle, axis in zip(RNG.uniform(-7, 7, 30), RNG.normal(size=(30, 3))):
        expected = xyzw(transforms3d.quaternions.axangle2quat(axis, angle))
        numpy.testing.assert_allclose(tft.quaternion_about_axis(angle, axis), expected,
                                      atol=1e-15)
        point = RNG.normal(size=3)
        expected = transforms3d.axangles.axangle2aff(axis, angle, point=point)
        matrix = tft.rotation_matrix(angle, axis, point)
        numpy.testing.assert_allclose(matrix, expected, atol=1e-14)
        angle2, direction, point2 = tft.rotation_from_matrix(matrix)
        assert 0.0 <= angle2 <= math.pi and point2[3] == 1.0
        assert tft.is_same_transform(tft.rotation_matrix(angle2, direction, point2), matrix)
        t3d_direction, t3d_angle, _ = transforms3d.axangles.aff2axangle(matrix)
        assert same_rotation(tft.quaternion_about_axis(angle2, direction),
                             tft.quaternion_about_axis(t3d_angle, t3d_direction), 1e-9)


def test_quaternion_slerp_is_tfs():
    for q0, q1 in zip(QUATS[:40], QUATS[1:41]):
        for fraction in (0.0, 0.25, 0.5, 1.0, 1.5, -0.3):
            for spin, shortest in ((0, True), (0, False), (1, True)):
                ours = tft.quaternion_slerp(q0, q1, fraction, spin, shortest)
                expected = xyzw(gohlke.quaternion_slerp_py(
                    wxyz(q0), wxyz(q1), fraction, spin, shortestpath=shortest))
                numpy.testing.assert_allclose(ours, expected, atol=1e-13)


def test_random_quaternion_and_matrix_are_tfs():
    for rand in RNG.random((20, 3)):
        numpy.testing.assert_allclose(tft.random_quaternion(rand),
                                      xyzw(gohlke.random_quaternion(rand)), atol=1e-15)
        numpy.testing.assert_allclose(tft.random_rotation_matrix(rand),
                                      gohlke.random_rotation_matrix(rand), atol=1e-15)
    numpy.random.seed(5)
    first = tft.random_quaternion()
    numpy.random.seed(5)
    assert (tft.random_quaternion(numpy.random.rand(3)) == first).all()


def test_conjugate_and_inverse():
    for q in QUATS:
        numpy.testing.assert_allclose(tft.quaternion_conjugate(q),
                                      xyzw(gohlke.quaternion_conjugate(wxyz(q))), atol=0)
        numpy.testing.assert_allclose(tft.quaternion_inverse(q),
                                      xyzw(gohlke.quaternion_inverse(wxyz(q))), rtol=1e-15)
    big = [3e200, -1e200, 2e200, 5e199]
    numpy.testing.assert_allclose(tft.quaternion_multiply(tft.quaternion_inverse(big),
                                                          numpy.array(big) / 1e200),
                                  [0, 0, 0, 1e-200], atol=1e-215)


# ---- the affine and projective rest ----

def test_reflection_scale_shear_are_transforms3ds():
    for _ in range(20):
        point, normal, direction = RNG.normal(size=(3, 3))
        matrix = tft.reflection_matrix(point, normal)
        numpy.testing.assert_allclose(
            matrix, transforms3d.reflections.rfnorm2aff(normal, point), atol=1e-14)
        assert tft.is_same_transform(tft.reflection_matrix(*tft.reflection_from_matrix(matrix)),
                                     matrix)
        factor = RNG.uniform(-3, 3)
        for d in (None, direction):
            matrix = tft.scale_matrix(factor, point, d)
            numpy.testing.assert_allclose(
                matrix, transforms3d.zooms.zfdir2aff(factor, d, point), atol=1e-14)
            assert tft.is_same_transform(tft.scale_matrix(*tft.scale_from_matrix(matrix)), matrix)
        angle = RNG.uniform(-1.5, 1.5)
        direction = numpy.cross(normal, direction)
        matrix = tft.shear_matrix(angle, direction, point, normal)
        numpy.testing.assert_allclose(
            matrix, transforms3d.shears.sadn2aff(angle, direction, normal, point), atol=1e-14)
        assert tft.is_same_transform(tft.shear_matrix(*tft.shear_from_matrix(matrix)), matrix)
    with pytest.raises(ValueError, match='orthogonal'):
        tft.shear_matrix(0.3, [1, 0, 0], [0, 0, 0], [1, 1, 0])


def test_projection_and_clip_are_gohlkes_and_work_on_lists():
    for _ in range(20):
        point, normal, direction, eye = (list(v) for v in RNG.normal(size=(4, 3)))
        for kwargs in ({}, {'direction': direction}, {'perspective': eye},
                       {'perspective': eye, 'pseudo': True}):
            matrix = tft.projection_matrix(point, normal, **kwargs)
            numpy.testing.assert_allclose(
                matrix, gohlke.projection_matrix_py(point, normal, **kwargs), atol=1e-13)
            back = tft.projection_from_matrix(matrix, pseudo=kwargs.get('pseudo', False))
            assert tft.is_same_transform(tft.projection_matrix(*back), matrix)
    frustum = sorted(RNG.uniform(0.1, 5, 2)) + sorted(RNG.uniform(0.1, 5, 2)) + \
        sorted(RNG.uniform(0.1, 5, 2))
    for perspective in (False, True):
        numpy.testing.assert_allclose(tft.clip_matrix(*frustum, perspective=perspective),
                                      gohlke.clip_matrix(*frustum, perspective=perspective),
                                      atol=1e-14)
    with pytest.raises(ValueError):
        tft.clip_matrix(1, 0, 0, 1, 0, 1)
    with pytest.raises(ValueError, match='near'):
        tft.clip_matrix(0, 1, 0, 1, 0, 1, perspective=True)


def test_orthogonalization_and_superimposition_are_gohlkes():
    numpy.testing.assert_allclose(
        tft.orthogonalization_matrix([9.8, 12.0, 15.5], [87.2, 80.7, 69.7]),
        gohlke.orthogonalization_matrix([9.8, 12.0, 15.5], [87.2, 80.7, 69.7]), atol=1e-13)
    v0 = RNG.normal(size=(3, 30))
    truth = tft.concatenate_matrices(tft.translation_matrix([1, -2, 3]),
                                     tft.random_rotation_matrix(RNG.random(3)),
                                     tft.scale_matrix(1.7))
    v1 = (truth @ numpy.vstack([v0, numpy.ones(30)]))[:3] + RNG.normal(scale=1e-3, size=(3, 30))
    for scaling in (False, True):
        for usesvd in (True, False):
            ours = tft.superimposition_matrix(v0.tolist(), v1.tolist(), scaling, usesvd)
            numpy.testing.assert_allclose(
                ours, gohlke.superimposition_matrix_py(v0, v1, scale=scaling, usesvd=usesvd),
                atol=1e-12)


def test_decompose_is_tfs_and_compose_inverts_it():
    rng = numpy.random.default_rng(11)
    for _ in range(30):
        scale = rng.uniform(0.3, 3.0, 3) * rng.choice([-1.0, 1.0], 3)
        shear, angles, translate = rng.uniform(-0.8, 0.8, 3), rng.uniform(-3, 3, 3), \
            rng.normal(size=3)
        matrix = tft.compose_matrix(scale, shear, angles, translate)
        expected = transforms3d.affines.compose(
            translate, transforms3d.euler.euler2mat(*angles), scale, shear)
        numpy.testing.assert_allclose(matrix, expected, atol=1e-13)
        z, s, a, t, p = tft.decompose_matrix(matrix)
        tz, tr, tzz, ts = transforms3d.affines.decompose(matrix)
        numpy.testing.assert_allclose(z, tzz, atol=1e-12)
        numpy.testing.assert_allclose(s, ts, atol=1e-12)
        numpy.testing.assert_allclose(t, tz, atol=0)
        assert angle_difference(a, transforms3d.euler.mat2euler(tr)) <= 1e-12 and p is None
        numpy.testing.assert_allclose(tft.compose_matrix(z, s, a, t, p), matrix, atol=1e-13)
        persp = rng.normal(size=4) * [0.1, 0.1, 0.1, 1] + [0, 0, 0, 1]
        with_perspective = tft.compose_matrix(scale, shear, angles, translate, persp)
        parts = tft.decompose_matrix(with_perspective)
        numpy.testing.assert_allclose(parts[4], persp, atol=1e-12)
        numpy.testing.assert_allclose(tft.compose_matrix(*parts), with_perspective, atol=1e-12)
    with pytest.raises(ValueError, match='singular'):
        tft.decompose_matrix(numpy.diag([1.0, 0.0, 1.0, 1.0]))


# ---- vectors and 4x4 basics ----

def test_vectors_and_basics_are_gohlkes():
    v = RNG.random((5, 4, 3))
    for axis in (None, 0, 1, -1):
        numpy.testing.assert_allclose(tft.vector_norm(v, axis=axis),
                                      gohlke.vector_norm_py(v, axis=axis), rtol=1e-15)
        numpy.testing.assert_allclose(tft.unit_vector(v, axis=axis),
                                      gohlke.unit_vector_py(v, axis=axis), rtol=1e-15)
    assert tft.vector_norm([3.0, 4.0]) == 5.0 and type(tft.vector_norm([3.0, 4.0])) is float
    assert numpy.isnan(tft.unit_vector([0.0, 0.0, 0.0])).all()
    matrices = [random_affine(RNG) for _ in range(3)]
    numpy.testing.assert_allclose(tft.concatenate_matrices(*matrices),
                                  matrices[0] @ matrices[1] @ matrices[2], rtol=1e-15)
    assert (tft.concatenate_matrices() == numpy.identity(4)).all()
    assert (tft.identity_matrix() == numpy.identity(4)).all()
    t = RNG.normal(size=3)
    assert (tft.translation_from_matrix(tft.translation_matrix(t)) == t).all()
    assert (tft.translation_matrix(t) == t3d_affine(numpy.identity(3), t)).all()
    assert tft.is_same_transform(2.0 * matrices[0], matrices[0])
    assert not tft.is_same_transform(matrices[0], matrices[1])


def test_inverse_matrix_m_m_inverse_is_identity():
    for matrix in [random_affine(RNG) for _ in range(10)] + [
            tft.concatenate_matrices(tft.translation_matrix(RNG.normal(size=3)),
                                     tft.random_rotation_matrix()) for _ in range(10)]:
        inverse = tft.inverse_matrix(matrix)
        numpy.testing.assert_allclose(inverse @ matrix, numpy.identity(4), atol=1e-13)
        numpy.testing.assert_allclose(inverse, numpy.linalg.inv(matrix), atol=1e-13)
    for size in range(1, 7):
        matrix = RNG.random((size, size)) + numpy.identity(size)
        numpy.testing.assert_allclose(tft.inverse_matrix(matrix), numpy.linalg.inv(matrix))


def test_rotation_matrices_are_orthogonal():
    for q, angles in zip(QUATS, ANGLES):
        for matrix in (tft.quaternion_matrix(q), tft.euler_matrix(*angles),
                       tft.rotation_matrix(angles[0], q[:3], angles),
                       tft.random_rotation_matrix()):
            numpy.testing.assert_allclose(matrix[:3, :3] @ matrix[:3, :3].T, numpy.identity(3),
                                          atol=1e-15)
            assert abs(numpy.linalg.det(matrix) - 1.0) < 1e-15
            assert matrix[3].tolist() == [0.0, 0.0, 0.0, 1.0]


def test_arcball_is_gohlkes():
    ours = tft.Arcball(initial=[0.2, 0.3, 0.1, 0.9])
    theirs = gohlke.transformations.Arcball(initial=[0.9, 0.2, 0.3, 0.1])
    ours.setconstrain(True)
    theirs.constrain = True
    for ball in (ours, theirs):
        ball.place([320, 320], 320)
        ball.setaxes([1, 1, 0], [-1, 1, 0])
        ball.down([400, 200])
        ball.drag([200, 400])
    numpy.testing.assert_allclose(ours.matrix(), theirs.matrix(), atol=1e-14)
    ours.next()
    theirs.next()
    numpy.testing.assert_allclose(ours.matrix(), theirs.matrix(), atol=1e-14)


# ---- corner cases: tf behaviour kept, clear errors ----

def test_zero_quaternion_is_the_identity_as_in_tf_and_bad_input_raises():
    assert (tft.quaternion_matrix([0, 0, 0, 0]) == numpy.identity(4)).all()
    assert tft.euler_from_quaternion([0, 0, 0, 0]) == (0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='quaternion'):
        tft.quaternion_inverse([0, 0, 0, 0])
    with pytest.raises(ValueError, match='finite'):
        tft.quaternion_matrix([0, 0, math.nan, 1])
    with pytest.raises(ValueError, match='finite'):
        tft.euler_from_matrix(numpy.full((4, 4), math.inf))
    with pytest.raises(ValueError, match='shape'):
        tft.quaternion_matrix([0, 0, 1])
    with pytest.raises(KeyError):
        tft.euler_matrix(0, 0, 0, 'xyz')
    with pytest.raises(ValueError, match='axes'):
        tft.quaternion_from_euler(0, 0, 0, (0, 0, 0, 2))
    assert tft.euler_matrix(0.1, 0.2, 0.3, 'SXYZ').tolist() == tft.euler_matrix(0.1, 0.2,
                                                                                0.3).tolist()


def test_cube_rotations_are_exact():
    for k in range(-4, 5):
        angle = k * math.pi / 2
        expected = numpy.rint(transforms3d.euler.euler2mat(0.0, 0.0, angle))
        assert (tft.euler_matrix(0.0, 0.0, angle)[:3, :3] == expected).all()
        assert (tft.rotation_matrix(angle, [0, 0, 1])[:3, :3] == expected).all()
        q = tft.quaternion_from_euler(0.0, 0.0, angle)
        assert (tft.quaternion_matrix(q)[:3, :3] == expected).all()
        assert set(numpy.abs(q)) <= {0.0, 1.0, math.sqrt(0.5)}
