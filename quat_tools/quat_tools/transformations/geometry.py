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
Reflections, scalings, projections, clip frusta and shears as 4x4 matrices, and back.

Owns ``reflection_matrix``, ``reflection_from_matrix``, ``scale_matrix``,
``scale_from_matrix``, ``projection_matrix``, ``projection_from_matrix``, ``clip_matrix``,
``shear_matrix`` and ``shear_from_matrix``: the same matrices and results as
tf_transformations, written for numpy 2 (no ``copy=False``, no warnings).  The ``*_from_matrix``
functions find the invariant points and directions as eigenvectors; where several are
possible they return one of them (the tests compare transforms, not parameters).

Imports: numpy, the standard library, :mod:`._common`.
"""

import math

import numpy

from ._common import _EPS, _vector3
from .homogeneous import unit_vector

# Eigenvalues this close to a wanted value count as that value.
_EIGEN_TOLERANCE = 1e-8


def _eigenvectors_for(matrix, value):
    """Real parts of the eigenvectors (columns) of `matrix` whose eigenvalue is `value`."""
    values, vectors = numpy.linalg.eig(matrix)
    return numpy.real(vectors[:, numpy.abs(values - value) < _EIGEN_TOLERANCE])


def _fixed_point(matrix, what):
    """Return a point ``[x, y, z]`` the 4x4 `matrix` leaves in place (eigenvalue 1, w != 0)."""
    vectors = _eigenvectors_for(matrix, 1.0)
    usable = numpy.abs(vectors[3]) > _EPS if vectors.size else numpy.zeros(0, dtype=bool)
    if not usable.any():
        raise ValueError(f'Expected `matrix` to be a {what}, got no fixed point.')
    vector = vectors[:, numpy.flatnonzero(usable)[-1]]
    return vector[:3] / vector[3]


def reflection_matrix(point, normal):
    """
    Return the matrix of the mirroring at the plane through `point` with normal `normal`.

    ``I - 2 n n^T`` with ``n`` the unit normal, moved to the plane: ``t = 2 (p . n) n``.

    >>> v0 = numpy.random.random(4) - 0.5
    >>> v0[3] = 1.0
    >>> v1 = numpy.random.random(3) - 0.5
    >>> R = reflection_matrix(v0, v1)
    >>> numpy.allclose(2., numpy.trace(R))
    True
    >>> numpy.allclose(v0, numpy.dot(R, v0))
    True

    """
    n = unit_vector(_vector3(normal, 'normal'))
    matrix = numpy.identity(4)
    matrix[:3, :3] -= 2.0 * numpy.outer(n, n)
    matrix[:3, 3] = (2.0 * numpy.dot(_vector3(point, 'point'), n)) * n
    return matrix


def reflection_from_matrix(matrix):
    """
    Return ``(point, normal)`` of the mirror plane of a reflection matrix.

    `point` ``[x, y, z]`` lies on the plane, `normal` is a unit normal (either sign).  Raises
    ValueError if `matrix` is not a reflection.

    >>> M0 = reflection_matrix([1, 2, 3], [0, 0, 2])
    >>> point, normal = reflection_from_matrix(M0)
    >>> is_same_transform(M0, reflection_matrix(point, normal))
    True

    """
    matrix = numpy.asarray(matrix, dtype=numpy.float64)
    normals = _eigenvectors_for(matrix[:3, :3], -1.0)
    if normals.shape[1] == 0 or abs(numpy.linalg.det(matrix[:3, :3]) + 1.0) > _EIGEN_TOLERANCE:
        raise ValueError('Expected `matrix` to be a reflection, got no eigenvalue -1 or a '
                         'determinant other than -1.')
    return _fixed_point(matrix, 'reflection'), unit_vector(normals[:, 0])


def scale_matrix(factor, origin=None, direction=None):
    """
    Return the matrix of the scaling by `factor` about `origin`, along `direction` or uniform.

    Factor -1 without a direction is the point symmetry about `origin` (default the origin).

    >>> v = (numpy.random.rand(4, 5) - 0.5) * 20.0
    >>> v[3] = 1.0
    >>> S = scale_matrix(-1.234)
    >>> numpy.allclose(numpy.dot(S, v)[:3], -1.234 * v[:3])
    True

    """
    factor = float(factor)
    matrix = numpy.identity(4)
    if direction is None:
        matrix[:3, :3] *= factor
        if origin is not None:
            matrix[:3, 3] = (1.0 - factor) * _vector3(origin, 'origin')
        return matrix
    d = unit_vector(_vector3(direction, 'direction'))
    matrix[:3, :3] -= (1.0 - factor) * numpy.outer(d, d)
    if origin is not None:
        matrix[:3, 3] = ((1.0 - factor) * numpy.dot(_vector3(origin, 'origin'), d)) * d
    return matrix


def scale_from_matrix(matrix):
    """
    Return ``(factor, origin, direction)`` of a scaling matrix (`direction` None if uniform).

    >>> S0 = scale_matrix(2.5, [1, 2, 3], [0, 1, 1])
    >>> factor, origin, direction = scale_from_matrix(S0)
    >>> is_same_transform(S0, scale_matrix(factor, origin, direction))
    True
    >>> float(scale_from_matrix(scale_matrix(0.5))[0])
    0.5

    """
    matrix = numpy.asarray(matrix, dtype=numpy.float64)
    block = matrix[:3, :3]
    # Along a direction the eigenvalues are (factor, 1, 1): the trace is factor + 2.
    factor = float(numpy.trace(block)) - 2.0
    directions = _eigenvectors_for(block, factor)
    if directions.shape[1] == 0:
        factor = (factor + 2.0) / 3.0
        direction = None
    else:
        direction = unit_vector(directions[:, 0])
    return factor, _fixed_point(matrix, 'scaling'), direction


def projection_matrix(point, normal, direction=None, perspective=None, pseudo=False):
    """
    Return the matrix of the projection onto the plane through `point` with normal `normal`.

    Orthogonal without `direction` and `perspective`; parallel along `direction`; or
    perspective from the point `perspective`.  With `pseudo`, a perspective projection keeps
    the relative depth: ``perspective = orthogonal . pseudo_perspective``.

    >>> P = projection_matrix((0, 0, 0), (1, 0, 0))
    >>> numpy.allclose(P[1:, 1:], numpy.identity(4)[1:, 1:])
    True
    >>> P = projection_matrix((3, 0, 0), (1, 1, 0), (1, 0, 0))
    >>> numpy.dot(P, [4.0, 2.0, 5.0, 1.0]).tolist()
    [1.0, 2.0, 5.0, 1.0]

    """
    matrix = numpy.identity(4)
    p = _vector3(point, 'point')
    n = unit_vector(_vector3(normal, 'normal'))
    if perspective is not None:
        eye = _vector3(perspective, 'perspective')
        matrix[:3, :3] *= numpy.dot(eye - p, n)
        matrix[:3, :3] -= numpy.outer(eye, n)
        if pseudo:
            matrix[:3, :3] -= numpy.outer(n, n)
            matrix[:3, 3] = numpy.dot(p, n) * (eye + n)
        else:
            matrix[:3, 3] = numpy.dot(p, n) * eye
        matrix[3, :3] = -n
        matrix[3, 3] = numpy.dot(eye, n)
    elif direction is not None:
        d = _vector3(direction, 'direction')
        along = numpy.dot(d, n)
        matrix[:3, :3] -= numpy.outer(d, n) / along
        matrix[:3, 3] = d * (numpy.dot(p, n) / along)
    else:
        matrix[:3, :3] -= numpy.outer(n, n)
        matrix[:3, 3] = numpy.dot(p, n) * n
    return matrix


def projection_from_matrix(matrix, pseudo=False):
    """
    Return ``(point, normal, direction, perspective, pseudo)`` of a projection matrix.

    The arguments of :func:`projection_matrix` that give the same projection (`point` as
    ``[x, y, z, 1]``); `pseudo` says how to read a perspective matrix.

    >>> P0 = projection_matrix([1, 2, 3], [0, 1, 1], perspective=[5, 5, 5])
    >>> P1 = projection_matrix(*projection_from_matrix(P0))
    >>> is_same_transform(P0, P1)
    True

    """
    matrix = numpy.asarray(matrix, dtype=numpy.float64)
    block = matrix[:3, :3]
    values, vectors = numpy.linalg.eig(matrix)
    unit = numpy.abs(numpy.real(values) - 1.0) < _EIGEN_TOLERANCE
    if not pseudo and unit.any():
        point = numpy.real(vectors[:, numpy.flatnonzero(unit)[-1]])
        point = point / point[3]
        directions = _eigenvectors_for(block, 0.0)
        if directions.shape[1] == 0:
            raise ValueError('Expected `matrix` to be a projection, got no eigenvalue 0.')
        direction = unit_vector(directions[:, 0])
        normals = _eigenvectors_for(block.T, 0.0)
        if normals.shape[1]:
            return point, unit_vector(normals[:, 0]), direction, None, False
        return point, direction, None, None, False
    nonzero = numpy.abs(numpy.real(values)) > _EIGEN_TOLERANCE
    if not nonzero.any():
        raise ValueError('Expected `matrix` to be a projection, got only eigenvalues 0.')
    point = numpy.real(vectors[:, numpy.flatnonzero(nonzero)[-1]])
    point = point / point[3]
    normal = -matrix[3, :3]
    perspective = matrix[:3, 3] / numpy.dot(point[:3], normal)
    if pseudo:
        perspective = perspective - normal
    return point, normal, None, perspective, pseudo


def clip_matrix(left, right, bottom, top, near, far, perspective=False):
    """
    Return the matrix from the frustum to normalized device coordinates in [-1, 1].

    The frustum is bounded along x by `left`, `right`, along y by `bottom`, `top`, along z by
    `near`, `far`.  With `perspective` it is a truncated pyramid with its apex at the origin
    looking along z (dehomogenize the result by its w), else a box.

    >>> M = clip_matrix(0.0, 2.0, 0.0, 4.0, 1.0, 3.0)
    >>> numpy.dot(M, [0.0, 0.0, 1.0, 1.0]).tolist(), numpy.dot(M, [2.0, 4.0, 3.0, 1.0]).tolist()
    ([-1.0, -1.0, -1.0, 1.0], [1.0, 1.0, 1.0, 1.0])
    >>> v = numpy.dot(clip_matrix(0.0, 2.0, 0.0, 4.0, 1.0, 3.0, perspective=True),
    ...               [2.0, 4.0, 1.0, 1.0])
    >>> (v / v[3]).tolist()
    [1.0, 1.0, -1.0, 1.0]

    """
    if not (left < right and bottom < top and near < far):
        raise ValueError(
            f'Expected left < right, bottom < top and near < far, got ({left}, {right}), '
            f'({bottom}, {top}) and ({near}, {far}).')
    width, height, depth = right - left, top - bottom, far - near
    if perspective:
        if near <= _EPS:
            raise ValueError(f'Expected `near` > 0 for a perspective frustum, got {near}.')
        twice_near = 2.0 * near
        rows = ((-twice_near / width, 0.0, (right + left) / width, 0.0),
                (0.0, -twice_near / height, (top + bottom) / height, 0.0),
                (0.0, 0.0, -(far + near) / depth, twice_near * far / depth),
                (0.0, 0.0, -1.0, 0.0))
    else:
        rows = ((2.0 / width, 0.0, 0.0, -(right + left) / width),
                (0.0, 2.0 / height, 0.0, -(top + bottom) / height),
                (0.0, 0.0, 2.0 / depth, -(far + near) / depth),
                (0.0, 0.0, 0.0, 1.0))
    return numpy.array(rows, dtype=numpy.float64)


def shear_matrix(angle, direction, point, normal):
    """
    Return the matrix of the shear by `angle` along `direction` on the plane (`point`, `normal`).

    A point ``P`` goes to ``P''`` with ``P - P''`` along `direction` and the angle
    ``P - P' - P''`` equal to `angle`, ``P'`` the projection of ``P`` on the plane.
    `direction` must be orthogonal to `normal` (ValueError otherwise).

    >>> S = shear_matrix(0.3, [1, 0, 0], [0, 0, 0], [0, 1, 0])
    >>> numpy.allclose(1.0, numpy.linalg.det(S)), numpy.allclose(S[0, 1], math.tan(0.3))
    (True, True)

    """
    n = unit_vector(_vector3(normal, 'normal'))
    d = unit_vector(_vector3(direction, 'direction'))
    if abs(numpy.dot(n, d)) > 1e-6:
        raise ValueError(f'Expected `direction` orthogonal to `normal`, got a cosine of '
                         f'{float(numpy.dot(n, d)):.3g} between them.')
    tangent = math.tan(float(angle))
    matrix = numpy.identity(4)
    matrix[:3, :3] += tangent * numpy.outer(d, n)
    matrix[:3, 3] = (-tangent * numpy.dot(_vector3(point, 'point'), n)) * d
    return matrix


def shear_from_matrix(matrix):
    """
    Return ``(angle, direction, point, normal)`` of a shear matrix.

    ``block - I = tan(angle) d n^T`` is of rank one: its largest singular value and vectors.

    >>> S0 = shear_matrix(0.7, [1, 2, 0], [1, 1, 1], [0, 0, 1])
    >>> angle, direction, point, normal = shear_from_matrix(S0)
    >>> is_same_transform(S0, shear_matrix(angle, direction, point, normal))
    True

    """
    matrix = numpy.asarray(matrix, dtype=numpy.float64)
    left, singular, right = numpy.linalg.svd(matrix[:3, :3] - numpy.identity(3))
    tangent, direction, normal = float(singular[0]), left[:, 0], right[0]
    if tangent == 0.0:
        return 0.0, direction, numpy.zeros(3), normal
    largest = int(numpy.argmax(numpy.abs(direction)))
    offset = matrix[largest, 3] / (tangent * direction[largest])
    return math.atan(tangent), direction, -offset * normal, normal
