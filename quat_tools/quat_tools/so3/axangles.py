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
Axis-angle pairs and rotation vectors, to and from quaternions and matrices.

Convention: ``q = cos(theta/2) + sin(theta/2) n`` with unit axis ``n``; returned angles are
``theta = 2 atan2(|q_vec|, w)`` in ``[0, pi]`` and the axis of the identity is ``(1, 0, 0)``;
a rotation vector is ``theta n``.

Imports: :mod:`._common`, :mod:`._angles`, :mod:`.matrices`.
"""

import math

import numpy as np

from ._common import (
    _ARRAY_OPS, _FLOAT_OPS, _SAFE_NORM2_MAX, _SAFE_NORM2_MIN, _array_sum_squares, _as_array,
    _blockwise, _broadcast_view, _canonical_floats, _canonical_sign, _canonical_unit_floats,
    _canonicalize_unit, _check_finite, _float_moderate, _float_scale, _float_split_norm,
    _moderate_quat, _single_floats, _split_norm, _unit_quat, _where_text)
from ._angles import (
    _CUBE_AXIS_LENGTHS, _CUBE_ROTVEC_LENGTHS, _CUBE_TURNS, _cube_half_angles,
    _exact_cube_axes)
from .matrices import matrix_to_quat, quat_to_matrix


_X_AXIS = (1.0, 0.0, 0.0)


_ONES = np.ones(3)


_ROOT_HALF = math.sqrt(0.5)


def _axis_angle_from_unit(ops, vector, w):
    """Axis and angle of canonical unit quaternions, given as vector part and w."""
    axis, sin_half = ops.split_norm(vector)
    angle = 2.0 * ops.atan2(sin_half, w)
    return ops.select_rows(sin_half == 0.0, _X_AXIS, axis), angle


def _axis_factor_and_w(ops, angle, norm=1.0):
    """
    Return ``(f, w)`` with ``[f axis, w]`` the quaternion of `angle` about `axis`.

    ``f = +-sin(angle/2) / norm`` (`norm` the length of the axis) and
    ``w = |cos(angle/2)| >= 0``: the sign is already the canonical one unless
    ``w == 0``.  With ``t = tan(angle/4)`` (one transcendental function, much
    faster for arrays than sin and cos): ``sin(angle/2) = 2 t / (1 + t^2)``,
    ``cos(angle/2) = (1 - t^2) / (1 + t^2)``; ``|t| < 1e19`` for finite angles.
    """
    t = ops.tan(0.25 * angle)
    t2 = t * t
    one_plus, one_minus = 1.0 + t2, 1.0 - t2
    return (t + t) / (one_plus * ops.copysign(norm, one_minus)), ops.abs(one_minus) / one_plus


def quat_to_axis_angle(q):
    """
    Return the rotation axes and angles of quaternions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` (normalized first).

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes ``n = v / |v|`` (``v`` the vector part of the canonical
        quaternion); ``(1, 0, 0)`` for the identity.
    angle : ndarray, shape (...)
        ``theta = 2 atan2(|v|, w)`` in ``[0, pi]``; accurate near 0 and pi
        (unlike ``2 acos(w)``).

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (from quaternion to axis-angle).

    """
    single = _single_floats(q, 4)
    if single is not None:
        unit = _canonical_unit_floats(single)
        axis, angle = _axis_angle_from_unit(_FLOAT_OPS, unit[:3], unit[3])
        return _cube_rows(np.array([unit]), np.array([axis]), _CUBE_AXIS_LENGTHS)[0], \
            np.float64(angle)
    unit = _unit_quat(q, 'q')
    axis, angle = _axis_angle_from_unit(_ARRAY_OPS, unit[..., :3], unit[..., 3])
    return _cube_rows(unit, axis, _CUBE_AXIS_LENGTHS), angle


def _quat_from_unit_axis(axis, angle, norm=1.0):
    """Canonical quaternions [sin(angle/2) axis, cos(angle/2)] (unit axis, or of length `norm`)."""
    lead = np.broadcast_shapes(axis.shape[:-1], np.shape(angle))
    q = np.empty(lead + (4,))
    factor, q[..., 3] = _axis_factor_and_w(_ARRAY_OPS, angle, norm)
    for i in range(3):  # faster than one broadcast multiply (inner loops of 3)
        np.multiply(axis[..., i], factor, out=q[..., i])
    if (q[..., 3] == 0.0).any():
        _canonicalize_unit(q)
    return q


def axis_angle_to_quat(axis, angle):
    """
    Return the quaternions of rotations by `angle` about `axis`.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes; normalized first (any non-zero finite length).  A zero
        axis is accepted only with a zero angle (identity).
    angle : array_like, shape (...)
        Finite angles in radians, any value (the result is made canonical).
        Leading dimensions broadcast with those of `axis`.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical ``[sin(theta/2) n, cos(theta/2)]``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (``q = cos(theta/2) + sin(theta/2) n``).

    """
    single = _single_axis_angle(axis, angle)
    if single is not None:
        values = _CUBE_TURNS.get(0.5 * single[1])
        if values is not None and any(single[0]):
            return _cube_turn_rows(np.array([single[0]]), np.array([values]))[0]
        return np.array(_canonical_floats(_axis_angle_floats(*single)))
    q = _axis_angle_array(axis, angle)
    return _with_cube_turns(q, axis, angle)


def _with_cube_turns(q, axis, angle):
    """`q` (validated quaternions of `axis`, `angle`) with the cube turns' exact rows."""
    lead = q.shape[:-1]
    mask, values = _cube_half_angles(
        np.broadcast_to(np.asarray(angle, dtype=np.float64), lead), _CUBE_TURNS)
    if mask is not None:
        rows = q.reshape(-1, 4)  # a view of the new array q
        axis = np.broadcast_to(np.asarray(axis, dtype=np.float64), lead + (3,)).reshape(-1, 3)
        flat = mask.reshape(-1)
        nonzero = (axis[flat] != 0.0).any(axis=-1)  # a zero axis (zero angle) stays identity
        flat[flat] = nonzero
        rows[flat] = _cube_turn_rows(axis[flat], values[nonzero])
    return q


def _axis_angle_array(axis, angle):
    """Return :func:`axis_angle_to_quat` of arrays (validates)."""
    axis = _as_array(axis, 'axis', (3,))
    angle = _as_array(angle, 'angle', ())
    norm2 = _array_sum_squares(axis)
    # Common case (this also validates): every axis norm in the safe range, finite angles.
    safe = (norm2.min(initial=_SAFE_NORM2_MAX) >= _SAFE_NORM2_MIN
            and norm2.max(initial=_SAFE_NORM2_MIN) <= _SAFE_NORM2_MAX
            and np.isfinite(angle).all())
    if not safe:
        _check_finite(axis, 'axis')
        _check_finite(angle, 'angle')
        zero_axis = ~(axis != 0.0).any(axis=-1)
        if zero_axis.any():
            bad = zero_axis & (angle != 0.0)
            if bad.any():
                raise ValueError(
                    'Expected `axis` to be non-zero where `angle` is non-zero, got a zero axis'
                    f'{_where_text(bad)}.')
    lead = np.broadcast_shapes(axis.shape[:-1], angle.shape)
    axis, angle, norm2 = (_broadcast_view(axis, lead + (3,)), _broadcast_view(angle, lead),
                          _broadcast_view(norm2, lead))
    if safe:
        return _blockwise(_axis_angle_block_safe, axis, (4,), angle, norm2)
    return _blockwise(_axis_angle_block, axis, (4,), angle)


def _single_axis_angle(axis, angle):
    """``(axis floats, angle)`` for a single non-zero axis and finite angle, else None."""
    axis_single = _single_floats(axis, 3)
    if axis_single is not None and type(angle) in (float, int) and math.isfinite(angle):
        return axis_single, angle
    return None


def _axis_angle_floats(axis, angle):
    """Quaternion [x, y, z, w] (not canonical) of 3 axis floats and an angle."""
    factor, w = _axis_factor_and_w(_FLOAT_OPS, angle)
    return _float_scale(_float_split_norm(axis)[0], factor) + [w]


def _axis_angle_block_safe(axis, angle, norm2):
    """Quaternions (n, 4) of axes (n, 3) of squared norms in the safe range, finite angles."""
    return _quat_from_unit_axis(axis, angle, np.sqrt(norm2))


def _axis_angle_block(axis, angle):
    """Quaternions (n, 4) of axes (n, 3) (not unit, zero only for zero angles) and angles."""
    unit, _ = _split_norm(axis)
    return _quat_from_unit_axis(unit, angle)


def matrix_to_axis_angle(R, tolerance=1e-3, project=False):
    """
    Return the rotation axes and angles of rotation matrices.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    tolerance, project
        As in :func:`matrix_to_quat`.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes; ``(1, 0, 0)`` for the identity.
    angle : ndarray, shape (...)
        Angles in ``[0, pi]``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.
    .. [2] S. W. Shepperd, "Quaternion from rotation matrix", 1978.

    """
    return quat_to_axis_angle(matrix_to_quat(R, tolerance=tolerance, project=project))


def axis_angle_to_matrix(axis, angle):
    """
    Return the rotation matrices of rotations by `angle` about `axis`.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes (normalized first).
    angle : array_like, shape (...)
        Angles in radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.

    Notes
    -----
    The matrix of :func:`axis_angle_to_quat`, except that angles which are
    the floats of multiples of 90 degrees (``np.pi / 2``, ``np.pi``, ...) or
    of 120 degrees (``2 * np.pi / 3``, ...) are taken as those multiples: the
    half-angle sine and cosine are exact, and the vector part is
    ``axis * sqrt(sin^2 / |axis|^2)``, so the turns of the cube group about
    axes like ``[0, 0, 1]``, ``[1, 1, 0]`` or ``[1, 1, 1]`` give exact 0 and
    +-1 entries.  This moves the result by less than the rounding of
    ``np.pi`` (< 0.3 eps).

    """
    return quat_to_matrix(axis_angle_to_quat(axis, angle))


def _cube_turn_rows(axis, values):
    """
    Canonical quaternions (k, 4) of axes (k, 3) and exact half-angle ``cos, sin, sin^2``.

    ``[axis sqrt(sin^2 / |axis|^2) sign(sin), cos]``: correctly rounded for the cube turns
    (e.g. ``sqrt(0.5 / 1)``, ``sqrt(0.75 / 3)``).  An axis along one of the cube's axes
    (its non-zero components equal in magnitude, e.g. a rounded ``(1, 1, 1) / sqrt(3)``) is
    taken as its exact direction, the signs of its components.  A zero or extreme axis
    keeps the general formula.
    """
    axis = _exact_cube_axes(axis)
    norm2 = _array_sum_squares(axis)
    safe = (norm2 >= _SAFE_NORM2_MIN) & (norm2 <= _SAFE_NORM2_MAX)
    norm2 = np.where(safe, norm2, 1.0)
    factor = np.copysign(np.sqrt(values[:, 2] / norm2), values[:, 1])
    rows = np.concatenate([axis * factor[:, None], values[:, :1]], axis=1)
    rows[~safe] = _unit_quat(_quat_from_unit_axis(
        _split_norm(axis[~safe])[0], 2.0 * np.arctan2(values[~safe, 1], values[~safe, 0])),
        'axis')
    return _canonicalize_unit(rows * np.where(rows[:, 3:] < 0.0, -1.0, 1.0))


def quat_to_rotvec(q):
    """
    Return rotation vectors ``theta n`` of quaternions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` to convert (normalized first).

    Returns
    -------
    ndarray, shape (..., 3)
        Axis times angle, with the angle in ``[0, pi]``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.

    """
    single = _single_floats(q, 4)
    if single is not None:
        x, y, z, w = _float_moderate(single)
        sign = _canonical_sign(_FLOAT_OPS, single)
        rotvec = np.array(_float_scale([x, y, z], _rotvec_factor(_FLOAT_OPS, x, y, z, w, sign)))
        return _cube_rows(np.array([single]), rotvec[None], _CUBE_ROTVEC_LENGTHS)[0]
    q = _moderate_quat(q, 'q')
    x, y, z, w = (q[..., n] for n in range(4))
    with np.errstate(invalid='ignore', divide='ignore'):  # v = 0: factor 0 below
        factor = _rotvec_factor(_ARRAY_OPS, x, y, z, w, _canonical_sign(_ARRAY_OPS, q))
    return _cube_rows(q, q[..., :3] * np.where(np.isfinite(factor), factor, 0.0)[..., None],
                      _CUBE_ROTVEC_LENGTHS)


def _cube_rows(q, rotvec, table):
    """
    `rotvec` (axes or rotation vectors of quaternions `q`) with the cube rotations' exact rows.

    Rows of the unit cube rotations become ``sign(v) * length``, the length from `table`
    by the number of non-zero components of ``v`` and ``|w|``.
    """
    w = np.abs(q[..., 3])
    candidates = (w == 0.0) | (w == 0.5) | (w == _ROOT_HALF)  # |w| of a unit cube rotation
    if not candidates.any():
        return rotvec
    v, scale = q[candidates][..., :3], np.abs(q[candidates]).max(axis=-1)
    magnitude = np.abs(v)
    top = magnitude.max(axis=-1)
    count = (magnitude > 0.0).sum(axis=-1)
    # exact cube rotations: equal non-zero magnitudes of v, and the unit quaternion's w
    unit_w = np.where(scale == top, w[candidates], 0.0)  # only unit quaternions (top = max)
    lengths = np.array([table.get((int(k), float(ww)), 0.0)
                        for k, ww in zip(count.tolist(), unit_w.tolist())])
    exact = ((magnitude == top[:, None]) | (magnitude == 0.0)).all(axis=-1) & (lengths > 0.0)
    exact &= np.abs(top * top * count + w[candidates] ** 2 - 1.0) <= 4e-16
    if exact.any():
        sign = _canonical_sign(_ARRAY_OPS, q[candidates][exact])[..., None]
        rows = rotvec[candidates]
        rows[exact] = np.sign(v[exact]) * sign * lengths[exact][:, None]
        rotvec[candidates] = rows
    return rotvec


def _rotvec_factor(ops, x, y, z, w, sign):
    """
    ``+-theta / |v|`` of a quaternion of any moderate norm (v its vector part).

    ``theta = 2 atan2(|v|, |w|)`` and ``v / |v|`` are invariant under scaling, so the rotation
    vector is ``v`` times this one factor: fewer roundings than ``axis * angle``.  For
    ``v = 0`` the float version returns 0 and the array version NaN (set to 0 by the caller).
    """
    s = ops.sqrt(x * x + y * y + z * z)
    if not ops.any(s):
        return 0.0 * s
    return (2.0 * sign) * ops.atan2(s, ops.abs(w)) / s


def rotvec_to_quat(rotvec):
    """
    Return quaternions of rotation vectors ``theta n``.

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
        Rotation vectors, angle ``|rotvec|`` about ``rotvec / |rotvec|``; the
        zero vector is the identity.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternions.

    Raises
    ------
    ValueError
        Wrong shape, non-finite values, or a norm that overflows.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.

    """
    single = _single_floats(rotvec, 3, allow_zero=True)
    if single is not None:
        unit, angle = _float_split_norm(single)
        if math.isfinite(angle):
            factor, w = _axis_factor_and_w(_FLOAT_OPS, angle)
            q = np.array(_canonical_floats(_float_scale(unit, factor) + [w]))
            ratio = angle * (6.0 / math.pi)
            if abs(ratio - round(ratio)) <= 1e-14 * ratio:  # near a cube turn: check it
                return _rotvec_cube_turns(q[None], np.array([single]))[0]
            return q
    v = _as_array(rotvec, 'rotvec', (3,))
    q = _blockwise(_rotvec_block, v, (4,))
    if q is not None:
        return q
    # Rare: extreme magnitudes or non-finite values (validated here).
    _check_finite(v, 'rotvec')
    axis, angle = _split_norm(v)
    if not np.isfinite(angle).all():
        raise ValueError(
            f'Expected `rotvec` to have a finite norm, got an overflowing norm'
            f'{_where_text(~np.isfinite(angle))}.')
    return _quat_from_unit_axis(axis, angle)


# Rotation vectors along a cube axis whose length is within this many ulps of a cube turn
# (a user's ``(1, 1, 1) / sqrt(3) * 2 pi / 3`` has a rounded length) are taken as that turn.
_CUBE_LENGTH_ULPS = 4


_CUBE_ANGLES = np.array(sorted(2.0 * k for k in _CUBE_TURNS if k > 0.0))


def _rotvec_cube_turns(q, v):
    """`q` (quaternions of rotation vectors `v`) with the exact rows of the cube turns."""
    flat, rows = v.reshape(-1, 3), q.reshape(-1, 4)
    magnitude = np.abs(flat)
    top = magnitude.max(axis=-1)
    cube = ((magnitude == top[:, None]) | (magnitude == 0.0)).all(axis=-1) & (top > 0.0)
    if not cube.any():
        return q
    count = (magnitude[cube] > 0.0).sum(axis=-1)
    length = top[cube] * np.sqrt(count)
    index = np.clip(np.searchsorted(_CUBE_ANGLES, length), 1, len(_CUBE_ANGLES) - 1)
    nearest = np.where(np.abs(_CUBE_ANGLES[index - 1] - length)
                       < np.abs(_CUBE_ANGLES[index] - length), index - 1, index)
    angle = _CUBE_ANGLES[nearest]
    hit = np.abs(angle - length) <= _CUBE_LENGTH_ULPS * np.spacing(angle)
    if hit.any():
        which = np.flatnonzero(cube)[hit]
        values = np.array([_CUBE_TURNS[0.5 * a] for a in angle[hit].tolist()])
        rows[which] = _cube_turn_rows(flat[which], values)
    return q


def _safe_or_zero(v, norm2):
    """Return True if each squared norm `norm2` of vectors `v` is safe or the vector zero."""
    if not norm2.max(initial=0.0) <= _SAFE_NORM2_MAX:  # also NaN
        return False
    small = norm2 < _SAFE_NORM2_MIN
    return not small.any() or not (v[small] != 0.0).any()


def _rotvec_block(v):
    """
    Quaternions (n, 4) of rotation vectors (n, 3); None if some squared norm is unsafe.

    The angle is the plain norm (validated: zero or in the safe range), and the rotation vector
    itself is the axis of that length.
    """
    with np.errstate(over='ignore'):  # an overflow is unsafe
        norm2 = np.square(v) @ _ONES  # a matrix-vector product: faster than einsum here
    if not _safe_or_zero(v, norm2):
        return None
    angle = np.sqrt(norm2)
    # Zero vectors: any non-zero stand-in length gives the factor 0, the identity.
    q = _quat_from_unit_axis(v, angle, np.maximum(angle, _SAFE_NORM2_MIN))
    # Lengths near a multiple of pi / 6 (the cube turns, within a few ulps; a cheap pass in
    # cache) are checked for the cube rotations
    ratio = angle * (6.0 / math.pi)
    near = np.abs(ratio - np.rint(ratio)) <= 1e-14 * ratio
    if near.any():
        q[near] = _rotvec_cube_turns(q[near], v[near])
    return q
