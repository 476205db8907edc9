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
The virtual trackball of the tf_transformations API (Shoemake's arcball).

Owns ``Arcball`` and its helpers ``arcball_map_to_sphere``, ``arcball_constrain_to_axis`` and
``arcball_nearest_axis``.  Window points map to the unit sphere (y up); a drag from ``v0`` to
``v1`` turns by the quaternion ``[v0 x v1, v0 . v1]`` (twice the angle between them).

Imports: numpy, the standard library, :mod:`._common`, :mod:`.homogeneous`,
:mod:`.quaternions`, :mod:`.rotations`.
"""

import math

import numpy

from ._common import _EPS
from .homogeneous import unit_vector, vector_norm
from .quaternions import quaternion_multiply, quaternion_slerp
from .rotations import quaternion_from_matrix, quaternion_matrix


class Arcball(object):
    """
    Virtual trackball: rotations from mouse drags in a window.

    >>> ball = Arcball()
    >>> ball = Arcball(initial=numpy.identity(4))
    >>> ball.place([320, 320], 320)
    >>> ball.down([500, 250])
    >>> ball.drag([475, 275])
    >>> R = ball.matrix()
    >>> numpy.allclose(numpy.sum(R), 3.90583455)
    True
    >>> ball = Arcball(initial=[0, 0, 0, 1])
    >>> ball.place([320, 320], 320)
    >>> ball.setaxes([1, 1, 0], [-1, 1, 0])
    >>> ball.setconstrain(True)
    >>> ball.down([400, 200])
    >>> ball.drag([200, 400])
    >>> R = ball.matrix()
    >>> numpy.allclose(numpy.sum(R), 0.2055924)
    True
    >>> ball.next()

    """

    def __init__(self, initial=None):
        """Start at `initial`: a quaternion ``[x, y, z, w]`` or a 4x4 rotation (default none)."""
        self._axis = None
        self._axes = None
        self._radius = 1.0
        self._center = [0.0, 0.0]
        self._vdown = numpy.array([0.0, 0.0, 1.0])
        self._constrain = False
        if initial is None:
            self._qdown = numpy.array([0.0, 0.0, 0.0, 1.0])
        else:
            initial = numpy.array(initial, dtype=numpy.float64)
            if initial.shape == (4, 4):
                self._qdown = numpy.array(quaternion_from_matrix(initial))
            elif initial.shape == (4,):
                self._qdown = initial / vector_norm(initial)
            else:
                raise ValueError(
                    f'Expected `initial` to be a quaternion (4,) or a matrix (4, 4), got '
                    f'shape {initial.shape}.')
        self._qnow = self._qpre = self._qdown

    def place(self, center, radius):
        """Place the ball at window point `center` with window radius `radius`."""
        self._radius = float(radius)
        self._center[0] = center[0]
        self._center[1] = center[1]

    def setaxes(self, *axes):
        """Set the axes that constrained drags turn about (none: unconstrained)."""
        self._axes = [unit_vector(axis) for axis in axes] if axes else None

    def setconstrain(self, constrain):
        """Turn the constraint to the nearest axis on (True) or off."""
        self._constrain = constrain is True

    def getconstrain(self):
        """Return whether drags are constrained to an axis."""
        return self._constrain

    def down(self, point):
        """Start a drag at window `point` (and pick the constraint axis, if any)."""
        self._vdown = arcball_map_to_sphere(point, self._center, self._radius)
        self._qdown = self._qpre = self._qnow
        if self._constrain and self._axes is not None:
            self._axis = arcball_nearest_axis(self._vdown, self._axes)
            self._vdown = arcball_constrain_to_axis(self._vdown, self._axis)
        else:
            self._axis = None

    def drag(self, point):
        """Continue the drag to window `point`."""
        vnow = arcball_map_to_sphere(point, self._center, self._radius)
        if self._axis is not None:
            vnow = arcball_constrain_to_axis(vnow, self._axis)
        self._qpre = self._qnow
        cross = numpy.cross(self._vdown, vnow)
        if numpy.dot(cross, cross) < _EPS:
            self._qnow = self._qdown
        else:
            turn = [cross[0], cross[1], cross[2], numpy.dot(self._vdown, vnow)]
            self._qnow = numpy.array(quaternion_multiply(turn, self._qdown))

    def next(self, acceleration=0.0):  # noqa: A003 (the tf name)
        """Continue turning in the direction of the last drag."""
        q = quaternion_slerp(self._qpre, self._qnow, 2.0 + acceleration, False)
        self._qpre, self._qnow = self._qnow, q

    def matrix(self):
        """Return the homogeneous rotation matrix of the current orientation."""
        return quaternion_matrix(self._qnow)


def arcball_map_to_sphere(point, center, radius):
    """
    Return the unit sphere point under window `point` (outside the ball: on its rim).

    >>> arcball_map_to_sphere([320, 320], [320, 320], 320).tolist()
    [0.0, 0.0, 1.0]
    >>> arcball_map_to_sphere([960, 320], [320, 320], 320).tolist()
    [1.0, 0.0, 0.0]

    """
    x = (point[0] - center[0]) / radius
    y = (center[1] - point[1]) / radius
    n2 = x * x + y * y
    if n2 > 1.0:
        n = math.sqrt(n2)
        return numpy.array([x / n, y / n, 0.0])
    return numpy.array([x, y, math.sqrt(1.0 - n2)])


def arcball_constrain_to_axis(point, axis):
    """
    Return the unit sphere point nearest `point` on the great circle normal to unit `axis`.

    >>> arcball_constrain_to_axis([0.0, 0.6, 0.8], [0.0, 1.0, 0.0]).tolist()
    [0.0, 0.0, 1.0]

    """
    v = numpy.array(point, dtype=numpy.float64)
    a = numpy.array(axis, dtype=numpy.float64)
    v -= a * numpy.dot(a, v)
    n = vector_norm(v)
    if n > _EPS:
        if v[2] < 0.0:
            v = -v
        return v / n
    if a[2] == 1.0:
        return numpy.array([1.0, 0.0, 0.0])
    return unit_vector([-a[1], a[0], 0.0])


def arcball_nearest_axis(point, axes):
    """
    Return the axis of `axes` whose great circle passes nearest `point`.

    >>> arcball_nearest_axis([0.0, 0.0, 1.0], [[0, 0, 1], [1, 0, 0]])
    [1, 0, 0]

    """
    point = numpy.asarray(point, dtype=numpy.float64)
    nearest, best = None, -1.0
    for axis in axes:
        t = numpy.dot(arcball_constrain_to_axis(point, axis), point)
        if t > best:
            nearest, best = axis, t
    return nearest
