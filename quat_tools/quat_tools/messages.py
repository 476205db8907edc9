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

Large sets have two zero-copy forms besides the message objects:

* ``quat_tools_interfaces/QuaternionArray`` objects: :func:`quats_to_array_msg` fills the
  ``float64[]`` field with one memory copy, :func:`quats_from_array_msg` views it as (n, 4).
* Serialized CDR bytes of a ``PoseArray`` or ``QuaternionArray`` (what ``Publisher.publish``
  accepts and a ``raw=True`` subscription receives): :func:`pose_array_cdr` and
  :func:`quaternion_array_cdr` write them with numpy, :func:`pose_array_view` and
  :func:`quaternion_array_view` read them as arrays. The bytes are exactly those of
  ``rclpy.serialization.serialize_message`` (little-endian plain CDR, the encoding of ROS 2 RMWs).
"""

import array
import gc
import struct

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion, Vector3
import numpy as np
from quat_tools_interfaces.msg import QuaternionArray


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


def vectors_from_msgs(msgs):
    """Return a sequence of ``geometry_msgs/Vector3`` as an array of shape (n, 3)."""
    return np.array([(m.x, m.y, m.z) for m in msgs], dtype=float).reshape(-1, 3)


def vectors_to_msgs(vectors):
    """Return an array of shape (n, 3) as a list of ``geometry_msgs/Vector3``."""
    return [Vector3(x=x, y=y, z=z) for x, y, z in vectors.tolist()]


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


# ---------------------------------------------------------------- compact form (QuaternionArray)

def float64_field(values):
    """
    Return a flat float64 array as the ``array.array('d')`` a ``float64[]`` field stores.

    ``array.array('d', [0.0]) * n`` then a numpy copy into its buffer: the fastest of the ways
    measured in bench/bench_sets.py (bench/RESULTS.md, part 5); assigning the ndarray to the
    field converts it element by element instead (about 10-30x slower for 4e6 values).
    """
    flat = np.ascontiguousarray(values, dtype=float).reshape(-1)
    field = array.array('d', [0.0]) * flat.size
    if flat.size:
        np.frombuffer(field, dtype=float)[:] = flat
    return field


def set_float64_field(msg, name, field):
    """
    Store an ``array.array('d')`` (say, from :func:`float64_field`) as the field `name` of `msg`.

    The generated setter of a ``float64[]`` field copies an ``array.array`` once more
    (``array.array('d', value)``) unless ``ROS_PYTHON_CHECK_FIELDS=1``; while the message has
    the slot ``_<name>`` and does not check its fields, the array is stored there directly
    (what the setter stores, without the copy). Otherwise the setter does its checks.
    """
    if (isinstance(field, array.array) and field.typecode == 'd'
            and not getattr(msg, '_check_fields', True)
            and '_' + name in getattr(type(msg), '__slots__', ())):
        setattr(msg, '_' + name, field)
    else:
        setattr(msg, name, field)


def quats_to_array_msg(quats, frame_id='', stamp=None):
    """Return orientations of shape (n, 4) as a ``QuaternionArray`` (row-major ``xyzw``)."""
    msg = QuaternionArray()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    set_float64_field(msg, 'xyzw', float64_field(quats))
    return msg


def quats_from_array_msg(msg):
    """
    Return the ``xyzw`` of a ``QuaternionArray`` as an (n, 4) array, without a copy.

    The array shares memory with the message (writable). Raises ``ValueError`` when the length
    is not a multiple of 4.
    """
    values = np.frombuffer(msg.xyzw, dtype=float) if len(msg.xyzw) else np.empty(0)
    if values.size % 4:
        raise ValueError(f'xyzw has {values.size} values, not a multiple of 4')
    return values.reshape(-1, 4)


# ---------------------------------------------------------------- CDR bytes of the large sets

# Encapsulation of little-endian plain CDR (XCDR1), as rclpy's serialize_message writes it.
_CDR_LE = b'\x00\x01\x00\x00'
# CDR aligns each primitive to its size, counted from the end of the 4-byte encapsulation.
_ORIGIN = len(_CDR_LE)


def _pad(offset, alignment):
    return offset + (-(offset - _ORIGIN) % alignment)


def _stamped_prefix(frame_id, stamp, count, primitive):
    """
    Return the CDR bytes up to the float64 data of ``Header header`` + ``T[count]``.

    A sequence of float64 (``primitive``) is aligned to 8 even when empty; a sequence of
    messages (``Pose``) only before its first element, as rclpy's serializer does.
    """
    name = frame_id.encode() + b'\x00'
    head = _CDR_LE + struct.pack('<iII', stamp.sec, stamp.nanosec, len(name)) + name
    head += bytes(_pad(len(head), 4) - len(head)) + struct.pack('<I', count)
    if not count and not primitive:
        return head
    return head + bytes(_pad(len(head), 8) - len(head))


def _stamped_doubles_cdr(frame_id, stamp, count, rows, columns, fill, primitive):
    """
    Return the CDR bytes of a header, a sequence length ``count`` and rows x columns doubles.

    ``fill(view)`` writes the (rows, columns) float64 view of the zeroed data in place. The
    buffer is allocated 4 bytes early so that the data (at an offset of 4 mod 8 in the bytes)
    is 8-byte aligned in memory while it is written.
    """
    prefix = _stamped_prefix(frame_id, stamp or Time(), count, primitive)
    size = len(prefix) + 8 * rows * columns
    buffer = np.zeros(size + 4, dtype=np.uint8)
    body = buffer[4:]
    body[:len(prefix)] = np.frombuffer(prefix, dtype=np.uint8)
    fill(body[len(prefix):].view(np.float64).reshape(rows, columns))
    return body.tobytes()


def pose_array_cdr(quats, frame_id, stamp):
    """
    Return the serialized ``geometry_msgs/PoseArray`` of orientations (n, 4) at the origin.

    Equal byte for byte to ``serialize_message(quats_to_pose_array(quats, frame_id, stamp))``,
    without creating n ``Pose`` objects; ``Publisher.publish`` accepts these bytes.
    """
    quats = np.asarray(quats, dtype=float).reshape(-1, 4)

    def fill(poses):
        poses[:, 3:] = quats  # positions stay zero
    return _stamped_doubles_cdr(frame_id, stamp, len(quats), len(quats), 7, fill, False)


def quaternion_array_cdr(quats, frame_id, stamp):
    """Return the serialized ``QuaternionArray`` of orientations (n, 4) (see pose_array_cdr)."""
    quats = np.asarray(quats, dtype=float).reshape(-1, 4)

    def fill(values):
        values[:] = quats
    return _stamped_doubles_cdr(frame_id, stamp, 4 * len(quats), len(quats), 4, fill, True)


def _stamped_doubles_view(data, columns, per_row):
    """Return (header, (n, columns) float64 view) of CDR bytes laid out as _stamped_prefix."""
    view = memoryview(data)
    if bytes(view[:4]) != _CDR_LE:
        raise ValueError(f'not little-endian plain CDR: encapsulation {bytes(view[:4])!r}')
    sec, nanosec, length = struct.unpack_from('<iII', view, 4)
    start = 16
    frame_id = bytes(view[start:start + length - 1]).decode()
    offset = _pad(start + length, 4)
    (count,) = struct.unpack_from('<I', view, offset)
    if count % per_row:
        raise ValueError(f'sequence of {count} values, not a multiple of {per_row}')
    rows = count // per_row
    if not rows:
        values = np.empty(0)
    else:
        values = np.frombuffer(view, dtype='<f8', count=rows * columns,
                               offset=_pad(offset + 4, 8))
    header = dict(frame_id=frame_id, stamp=Time(sec=sec, nanosec=nanosec))
    return header, values.reshape(rows, columns)


def pose_array_view(data):
    """
    Return (header, poses) of a serialized ``geometry_msgs/PoseArray`` without a copy.

    ``data`` is what a subscription created with ``raw=True`` receives. ``header`` is a dict
    with ``frame_id`` and ``stamp``; ``poses`` an (n, 7) read-only float64 array of rows
    ``[px, py, pz, qx, qy, qz, qw]``, so ``poses[:, 3:]`` are the (n, 4) orientations.
    """
    return _stamped_doubles_view(data, 7, 1)


def quaternion_array_view(data):
    """Return (header, (n, 4) quaternions) of a serialized ``QuaternionArray`` (no copy)."""
    return _stamped_doubles_view(data, 4, 4)
