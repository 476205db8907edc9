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
Conversions between ROS messages and the numpy arrays of :mod:`quat_tools.so3`.

Quaternion arrays are ``[x, y, z, w]`` like ``geometry_msgs/Quaternion``; vectors are
``[x, y, z]``; matrices travel as ``float64[9]`` in row-major order. Nothing here validates
values: that is the job of :mod:`quat_tools.so3`.
"""

import gc

from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion, Vector3
import numpy as np


def quat_tuple_from_msg(msg):
    """Return a ``geometry_msgs/Quaternion`` as a tuple ``(x, y, z, w)`` of floats."""
    return (msg.x, msg.y, msg.z, msg.w)


def quats_from_msgs(msgs):
    """Return a sequence of ``geometry_msgs/Quaternion`` as an array of shape (n, 4)."""
    return np.array([(m.x, m.y, m.z, m.w) for m in msgs], dtype=float).reshape(-1, 4)


def quat_to_msg(q):
    """Return an array ``[x, y, z, w]`` of shape (4,) as a ``geometry_msgs/Quaternion``."""
    x, y, z, w = q.tolist()
    return Quaternion(x=x, y=y, z=z, w=w)


def quats_to_msgs(quats):
    """Return an array of shape (n, 4) as a list of ``geometry_msgs/Quaternion``."""
    return [Quaternion(x=x, y=y, z=z, w=w) for x, y, z, w in quats.tolist()]


def vector_from_msg(msg):
    """Return a ``geometry_msgs/Vector3`` as an array of shape (3,)."""
    return np.array((msg.x, msg.y, msg.z))


def vector_to_msg(v):
    """Return an array of shape (3,) as a ``geometry_msgs/Vector3``."""
    x, y, z = v.tolist()
    return Vector3(x=x, y=y, z=z)


def matrix_from_msg(values):
    """Return a row-major ``float64[9]`` field as an array of shape (3, 3)."""
    return np.asarray(values, dtype=float).reshape(3, 3)


def matrix_to_msg(matrix):
    """Return an array of shape (3, 3) as a row-major ``float64[9]`` field value."""
    return np.ascontiguousarray(matrix, dtype=float).reshape(9)


def _slots_are(cls, *names):
    return tuple(getattr(cls, '__slots__', ())) == names + ('_check_fields',)


# The fast path of :func:`quats_to_pose_array` fills the private slots of the generated message
# classes directly; it is used only while those slots are exactly the ones it knows.
_FAST_POSES = (_slots_are(Pose, '_position', '_orientation')
               and _slots_are(Point, '_x', '_y', '_z')
               and _slots_are(Quaternion, '_x', '_y', '_z', '_w'))


def _poses_checked(rows):
    """Build ``Pose`` objects with the public constructors (field checks included)."""
    return [Pose(orientation=Quaternion(x=x, y=y, z=z, w=w)) for x, y, z, w in rows]


def _poses_fast(rows):
    """
    Build ``Pose`` objects at the origin by filling their slots.

    The result equals that of the constructors (``Pose(orientation=Quaternion(...))``) field
    by field, with ``_check_fields`` False as the constructors set it unless
    ``ROS_PYTHON_CHECK_FIELDS=1``; it skips the per-object keyword and property overhead,
    which is about 8x faster for large arrays.
    """
    new = object.__new__
    pose_type, point_type, quat_type = Pose, Point, Quaternion
    poses = []
    append = poses.append
    for x, y, z, w in rows:
        orientation = new(quat_type)
        orientation._x = x
        orientation._y = y
        orientation._z = z
        orientation._w = w
        orientation._check_fields = False
        position = new(point_type)
        position._x = 0.0
        position._y = 0.0
        position._z = 0.0
        position._check_fields = False
        pose = new(pose_type)
        pose._position = position
        pose._orientation = orientation
        pose._check_fields = False
        append(pose)
    return poses


def quats_to_pose_array(quats, frame_id, stamp):
    """
    Return orientations of shape (n, 4) as a ``geometry_msgs/PoseArray`` at the origin.

    Parameters
    ----------
    quats : ndarray, shape (n, 4)
        Unit quaternions ``[x, y, z, w]``.
    frame_id : str
        ``header.frame_id`` of the result.
    stamp : builtin_interfaces.msg.Time
        ``header.stamp`` of the result.

    Notes
    -----
    Building n poses allocates 4 n tracked objects (with the rows of ``tolist()``), and the
    cyclic garbage collector, triggered by allocations, would rescan the growing heap again and
    again (more than half of the time for n = 100 000); it is paused while the list is built
    (none of these objects form cycles).

    """
    poses = PoseArray()
    poses.header.frame_id = frame_id
    poses.header.stamp = stamp
    build = _poses_fast if _FAST_POSES and not poses._check_fields else _poses_checked
    collecting = gc.isenabled()
    gc.disable()
    try:
        # tolist() makes n tracked lists: inside the pause too.
        poses.poses = build(np.asarray(quats, dtype=float).reshape(-1, 4).tolist())
    finally:
        if collecting:
            gc.enable()
    return poses
