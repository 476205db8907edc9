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

from geometry_msgs.msg import Pose, PoseArray, Quaternion, Vector3
import numpy as np


def quat_from_msg(msg):
    """Return a ``geometry_msgs/Quaternion`` as an array ``[x, y, z, w]`` of shape (4,)."""
    return np.array((msg.x, msg.y, msg.z, msg.w))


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

    """
    poses = PoseArray()
    poses.header.frame_id = frame_id
    poses.header.stamp = stamp
    poses.poses = [Pose(orientation=q) for q in quats_to_msgs(quats)]
    return poses
