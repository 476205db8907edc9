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
Exact half-angle values of the cube turns, for exact cube rotations from float angles.

Owns the tables ``{half-angle: (cos, sin, sin^2)}`` of the floats ``k * np.pi / 2`` and
``k * np.pi / 3`` give when halved (the intended angles' exact values, rounded), their
detection in arrays, the half-angle cosine and sine that :mod:`.euler` uses, the exact
components of the cube group's quaternions (for results known to be in it), the correctly
rounded axes and rotation vector lengths of the group and the cube's axis directions.

Imports: :mod:`._common`.
"""

import math

import numpy as np

from ._common import _BLOCK_ROWS


def _half_angle_table(thirds):
    """
    ``{half: (cos(half), sin(half), sin(half)^2)}`` for the half-angles of the cube turns.

    The keys are the floats a user's ``k * np.pi / 2`` (|k| <= 4) and, with `thirds`,
    ``k * np.pi / 3`` (|k| <= 2, the 120 and 240 degree turns) give when halved; the values
    are the exact ones of the intended angles, rounded (0, +-1, +-1/2, +-sqrt(1/2),
    +-sqrt(3/4)).  Using them moves a result by less than the rounding of ``np.pi``
    (< 0.3 eps).
    """
    table = {}
    root = math.sqrt(0.5)
    for k in range(-4, 5):
        quarter = k % 8
        cos = (1.0, root, 0.0, -root, -1.0, -root, 0.0, root)[quarter]
        sin = (0.0, root, 1.0, root, 0.0, -root, -1.0, -root)[quarter]
        table[k * math.pi / 4] = (cos, sin, (0.0, 0.5, 1.0, 0.5)[quarter % 4])
    for k in (-2, -1, 1, 2) if thirds else ():
        cos = 0.5 if abs(k) == 1 else -0.5
        table[k * math.pi / 3] = (cos, math.copysign(math.sqrt(0.75), k), 0.75)
    return table


# Half-angles of multiples of pi/2 (Euler angles of the cube rotations) ...
_QUARTER_TURNS = _half_angle_table(thirds=False)


# ... and also of 120 and 240 degrees (axis-angle pairs of the cube rotations).
_CUBE_TURNS = _half_angle_table(thirds=True)


# Sorted keys and their values of both tables, for vectorized lookups.
_TABLE_ARRAYS = {id(table): (np.array(sorted(table)), np.array([table[k] for k in sorted(table)]))
                 for table in (_QUARTER_TURNS, _CUBE_TURNS)}


def _cube_half_angles(angle, table):
    """
    Where half the array `angle` is a key of `table` (a :func:`_half_angle_table`).

    Returns ``(mask, values)``, ``values`` (k, 3) the cos, sin and sin^2 of the k hits in
    order, or ``(None, None)`` if there is none (the common case: three elementwise passes,
    block by block).
    """
    # Every key is a multiple of pi/12 (of pi/4 for _QUARTER_TURNS), so twice it gives an
    # integer ratio to pi/6 (pi/2) (checked by the tests); the few other floats that do are
    # sorted out by a lookup.
    divisor = math.pi / 6.0 if table is _CUBE_TURNS else math.pi / 2.0
    flat = angle.reshape(-1)
    for start in range(0, flat.size, _BLOCK_ROWS):  # a first scan in cache-sized blocks
        ratio = flat[start:start + _BLOCK_ROWS] / divisor
        if (np.rint(ratio) == ratio).any():
            break
    else:
        return None, None
    ratio = angle / divisor
    candidates = np.rint(ratio) == ratio
    keys, values = _TABLE_ARRAYS[id(table)]
    half = 0.5 * angle[candidates]
    index = np.minimum(np.searchsorted(keys, half), len(keys) - 1)
    hit = keys[index] == half
    if not hit.any():
        return None, None
    mask = np.zeros(angle.shape, dtype=bool)
    mask[candidates] = hit
    return mask, values[index[hit]]


def _float_half_cos_sin(angle):
    """``cos(angle / 2), sin(angle / 2)``, exact for multiples of pi/2 (:data:`_QUARTER_TURNS`)."""
    half = 0.5 * angle
    values = _QUARTER_TURNS.get(half)
    if values is None:
        return math.cos(half), math.sin(half)
    return values[0], values[1]


def _array_half_cos_sin(angle):
    """Array version of :func:`_float_half_cos_sin`."""
    half = 0.5 * angle
    cos, sin = np.cos(half), np.sin(half)
    mask, values = _cube_half_angles(angle, _QUARTER_TURNS)
    if mask is not None:
        cos[mask], sin[mask] = values[:, 0], values[:, 1]
    return cos, sin


# The components of the canonical quaternions of the cube group: 0, 1/2, sqrt(1/2), 1.
_CUBE_COMPONENTS = np.array([0.0, 0.5, math.sqrt(0.5), 1.0])


def _snap_cube_components(q):
    """
    Rows (k, 4) of quaternions known to be cube-group elements, each component exact.

    The callers compute them from exact half-angle values (a few roundings away), so the
    nearest of ``0, +-1/2, +-sqrt(1/2), +-1`` is the exact component.
    """
    magnitude = np.abs(q)
    nearest = np.abs(magnitude[..., None] - _CUBE_COMPONENTS).argmin(axis=-1)
    return np.copysign(_CUBE_COMPONENTS[nearest], q)


def _all_quarter_turns(angles):
    """Mask (...) of angle triples (..., 3) that are all floats of multiples of pi/2."""
    mask = np.ones(angles.shape[:-1], dtype=bool)
    for n in range(3):
        hits, _ = _cube_half_angles(angles[..., n], _QUARTER_TURNS)
        if hits is None:
            return None
        mask &= hits
    return mask if mask.any() else None


# The correctly rounded lengths along the unit axis directions (k non-zero components) of
# the rotation vectors of the cube group: {(k, |w| of the unit quaternion): length}
_CUBE_ROTVEC_LENGTHS = {(1, math.sqrt(0.5)): 1.5707963267948966, (1, 0.0): 3.141592653589793,
                        (2, 0.0): 2.221441469079183, (3, 0.5): 1.2091995761561452}


# ... and the components of their unit axes, correctly rounded (1, sqrt(1/2), sqrt(1/3))
_CUBE_AXIS_LENGTHS = {(1, math.sqrt(0.5)): 1.0, (1, 0.0): 1.0, (2, 0.0): 0.7071067811865476,
                      (3, 0.5): 0.5773502691896257}


def _exact_cube_axes(axis):
    """Axes (k, 3) with the cube's axis directions (equal non-zero magnitudes) as signs."""
    magnitude = np.abs(axis)
    top = magnitude.max(axis=-1, keepdims=True)
    cube = ((magnitude == top) | (magnitude == 0.0)).all(axis=-1) & (top[:, 0] > 0.0)
    return np.where(cube[:, None], np.sign(axis), axis)
