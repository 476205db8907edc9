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
Interpolation and averaging of rotations: slerp, interpolate, average, power (``q^t``).

Convention: interpolation follows the shortest geodesic (``q`` vs ``-q`` chosen for an angle
<= pi); the average is Markley's eigenvector one, insensitive to the signs of the inputs.

Imports: :mod:`._common`, :mod:`._angles`, :mod:`.quaternions`, :mod:`.axangles`, :mod:`.metrics`.
"""

import math

import numpy as np

from ._common import (
    _BLOCK_ROWS, _IDENTITY, _SAFE_NORM2_MAX, _SAFE_NORM2_MIN, _as_angle_array, _as_array,
    _broadcast_lead, _canonical_floats, _canonicalize_unit, _check_finite, _shape_mismatch,
    _single_floats, _unit_quat)
from ._angles import _CUBE_TURNS, _array_half_cos_sin, _cube_half_angles, _float_half_cos_sin
from .quaternions import conjugate, multiply
from .axangles import _cube_turn_rows, quat_to_axis_angle
from .metrics import distance


def slerp(q0, q1, t):
    """
    Spherical linear interpolation along the shortest geodesic.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        End rotations (normalized first); leading dimensions broadcast.
    t : array_like, shape (m...)
        Interpolation parameters (0 gives `q0`, 1 gives `q1`; other finite
        values extrapolate along the same geodesic).

    Returns
    -------
    ndarray, shape (m..., ..., 4)
        ``q0 exp(t log(q0^-1 q1))``: the rotation ``q0`` followed (in the
        body frame) by the fraction ``t`` of the relative rotation, with the
        relative rotation taken with angle <= pi (shortest path).  Stable for
        ``q0 ~ +-q1`` (no division by ``sin`` of a small angle).

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (geodesics on the unit quaternion sphere).

    """
    if _single_floats(q0, 4) is None or _single_floats(q1, 4) is None:
        q0 = _unit_quat(q0, 'q0')
        q1 = _unit_quat(q1, 'q1')
        _broadcast_lead(('q0', q0, 1), ('q1', q1, 1))
    t = _as_angle_array(t, 't')
    axis, angle = quat_to_axis_angle(multiply(conjugate(q0), q1))
    # The fraction t of the relative rotation, [sin(t angle / 2) axis, cos(t angle / 2)]: sine
    # and cosine, rounded less than axis_angle_to_quat's tangent form.
    if angle.ndim == 0 and t.size <= _FLOAT_SLERP_MAX:
        # Single end rotations and a few steps: the same functions on floats are cheapest.
        axis = axis.tolist()
        rows = []
        for step in t.ravel().tolist():
            cos, sin = _float_half_cos_sin(step * float(angle))
            rows.append(multiply(q0, [sin * axis[0], sin * axis[1], sin * axis[2], cos]))
        return np.array(rows).reshape(t.shape + (4,))
    cos, sin = _array_half_cos_sin(t.reshape(t.shape + (1,) * angle.ndim) * angle)
    delta = np.empty(cos.shape + (4,))
    np.multiply(axis, sin[..., None], out=delta[..., :3])
    delta[..., 3] = cos
    return multiply(q0, delta)


# Up to this many steps between two single rotations, slerp() runs in plain floats.
_FLOAT_SLERP_MAX = 8


# interpolate() refuses a max_step that would need more points than this (memory bound).
_MAX_INTERPOLATION_STEPS = 10_000_000


def interpolate(q0, q1, n=None, max_step=None):
    """
    Return evenly spaced rotations on the shortest geodesic from q0 to q1.

    Exactly one of `n` and `max_step` must be given.

    Parameters
    ----------
    q0, q1 : array_like, shape (4,)
        End rotations (normalized first).
    n : int, optional
        Number of points, >= 2.
    max_step : float, optional
        Largest geodesic step in radians, > 0; then
        ``n = max(2, ceil(distance(q0, q1) / max_step) + 1)``.

    Returns
    -------
    ndarray, shape (n, 4)
        Canonical unit quaternions, first ``q0`` and last ``q1`` (canonical),
        consecutive ones separated by equal geodesic steps.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.

    """
    start = _unit_quat(q0, 'q0')
    end = _unit_quat(q1, 'q1')
    for name, value in (('q0', start), ('q1', end)):
        if value.shape != (4,):
            raise ValueError(f'Expected `{name}` to have shape (4,), got {value.shape}.')
    if (n is None) == (max_step is None):
        raise ValueError('Expected exactly one of `n` and `max_step` to be given.')
    if n is not None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise ValueError(f'Expected `n` to be an integer >= 2, got {n!r}.')
        count = int(n)
    else:
        if isinstance(max_step, bool) or not isinstance(max_step, (int, float, np.number)) \
                or not (max_step > 0.0 and math.isfinite(max_step)):
            raise ValueError(f'Expected `max_step` to be a finite number > 0, got {max_step!r}.')
        steps = float(distance(start, end)) / float(max_step)
        if steps > _MAX_INTERPOLATION_STEPS:  # also inf, for a subnormal max_step
            raise ValueError(f'Expected `max_step` to need at most {_MAX_INTERPOLATION_STEPS} '
                             f'steps, got {max_step!r} ({steps:.3g} steps).')
        count = max(2, math.ceil(steps) + 1)
    path = slerp(start, end, np.linspace(0.0, 1.0, count))
    path[0] = start
    path[-1] = end
    return path


def average(qs, weights=None):
    """
    Return the (weighted) average rotation of quaternions (Markley et al.).

    The average maximizes ``sum w_i (q . q_i)^2``: it is the eigenvector of
    the largest eigenvalue of ``M = sum w_i q_i q_i^T`` (unit ``q_i``), so the
    signs of the inputs do not matter.

    Parameters
    ----------
    qs : array_like, shape (n, ..., 4)
        Quaternions (normalized first), n >= 1.
    weights : array_like, shape (n,), optional
        Finite non-negative weights, not all zero; default all ones.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternion.  If the largest eigenvalue is repeated the
        average is not unique and one of the maximizers is returned.

    References
    ----------
    .. [5] F. L. Markley, Y. Cheng, J. L. Crassidis and Y. Oshman, "Averaging
       Quaternions", Journal of Guidance, Control, and Dynamics 30(4), 2007.

    """
    q = _as_array(qs, 'qs', (4,))
    if q.ndim < 2 or len(q) == 0:
        raise ValueError(f'Expected `qs` to have shape (n, ..., 4) with n >= 1, got {q.shape}.')
    if weights is None:
        w = None
    else:
        w = _as_array(weights, 'weights', ())
        if w.shape != (len(q),):
            raise ValueError(_shape_mismatch(
                'qs', q.shape, 'weights', w.shape,
                f'one weight per quaternion (weights of shape ({len(q)},))'))
        _check_finite(w, 'weights')
        if (w < 0.0).any():
            raise ValueError(f'Expected `weights` to be >= 0, got {w.min():g}.')
        if not (w > 0.0).any():
            raise ValueError('Expected `weights` to have a positive entry, got all zeros.')
        w = np.ldexp(w, -np.frexp(w.max())[1])  # scaled by a power of two: no rounding
    if len(q) == 1:
        # M = q q^T / |q|^2: its top eigenvector is the (canonical) unit quaternion itself.
        return _unit_quat(q, 'qs')[0]
    m = _outer_sum(q, w) if q.ndim == 2 else None
    if m is None:
        # Rare: extreme magnitudes, zeros or non-finite values (validated here); or (n, ..., 4).
        unit = _unit_quat(q, 'qs', canonical=False)
        m = np.einsum('n,n...i,n...j->...ij', np.ones(len(q)) if w is None else w, unit, unit)
    _, vectors = np.linalg.eigh(m)
    return _unit_quat(vectors[..., :, -1], 'average')


def _outer_sum(q, w):
    """
    Return ``M = sum w_i q_i q_i^T / |q_i|^2`` of quaternions (n, 4), weights (n,) or None.

    Returns None if some squared norm leaves the safe range.  Runs in cache-sized blocks of
    rows; each block adds one (4, n) x (n, 4) matrix product (BLAS).
    """
    m = np.zeros((4, 4))
    ones = np.ones(4)
    for start in range(0, len(q), _BLOCK_ROWS):
        rows = slice(start, start + _BLOCK_ROWS)
        block = q[rows]
        with np.errstate(over='ignore'):  # an overflow is unsafe
            norm2 = np.square(block) @ ones
        if not (norm2.min() >= _SAFE_NORM2_MIN and norm2.max() <= _SAFE_NORM2_MAX):  # also NaN
            return None
        m += (block.T * (1.0 / norm2 if w is None else w[rows] / norm2)) @ block
    return m


def power(q, t):
    """
    Return the rotations ``q^t``: the same axis, the angle times `t` (scipy's ``r ** t``).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions (normalized first).
    t : float or array_like, shape (...)
        Finite exponents; leading dimensions broadcast with those of `q`.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical ``rotvec_to_quat(t * quat_to_rotvec(q))``: the rotation angle in
        ``[0, pi]`` of the canonical ``q`` times `t` about its axis (so a 180 degree
        rotation keeps the axis whose first non-zero component is positive).  ``t = 0``
        gives the identity, ``t = 1`` the canonical ``q`` and ``t = -1`` its inverse,
        exactly; the cube rotations to the integer powers with ``|theta t| <= 2 pi`` are exact.

    Raises
    ------
    ValueError
        Invalid quaternions, non-finite `t`, shapes that do not broadcast.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (``q = cos(theta/2) + sin(theta/2) n``).

    """
    single = _single_floats(q, 4)
    if single is not None and type(t) in (float, int) and math.isfinite(t) and t not in (
            0, 1, -1):  # one rotation: in plain floats
        axis, angle = quat_to_axis_angle(single)
        full = float(angle) * t
        values = _CUBE_TURNS.get(0.5 * full)
        if values is not None and angle:
            return _cube_turn_rows(axis[None], np.array([values]))[0]
        sin, cos = math.sin(0.5 * full), math.cos(0.5 * full)
        return np.array(_canonical_floats([c * sin for c in axis.tolist()] + [cos]))
    unit = _unit_quat(q, 'q')
    exponent = _as_array(t, 't', ())
    _check_finite(exponent, 't')
    _broadcast_lead(('q', unit, 1), ('t', exponent, 0))
    # half-angle phi = atan2(|v|, w) of the canonical q, then [sin(phi t) v / |v|, cos(phi t)]
    axis, angle = quat_to_axis_angle(unit)
    half = 0.5 * angle * exponent
    result = np.empty(np.broadcast_shapes(half.shape, unit.shape[:-1]) + (4,))
    result[..., :3] = axis * np.sin(half)[..., None]
    result[..., 3] = np.cos(half)
    result *= np.where(result[..., 3:] < 0.0, -1.0, 1.0)
    full = np.broadcast_to(2.0 * half, result.shape[:-1])
    cube, values = _cube_half_angles(full, _CUBE_TURNS)  # cube turns: the exact rows
    if cube is not None:
        result[cube] = _cube_turn_rows(np.broadcast_to(axis, result.shape[:-1] + (3,))[cube],
                                       values)
    lead = result.shape[:-1]
    exponent = np.broadcast_to(exponent, lead)
    unit = np.broadcast_to(unit, lead + (4,))
    for value, rows in ((0.0, np.array(_IDENTITY)), (1.0, unit),
                        (-1.0, unit * np.array([-1.0, -1.0, -1.0, 1.0]))):
        hit = exponent == value
        if hit.any():
            result[hit] = np.broadcast_to(rows, lead + (4,))[hit]
    _canonicalize_unit(result)
    return result + 0.0
