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
Distances on SO(3) and the nearest-candidate query.

Convention: the geodesic distance of two rotations is the rotation angle of ``R1^T R2`` (of
``q1^-1 q2``) in ``[0, pi]``, insensitive to ``q`` vs ``-q``.

Imports: :mod:`._common`, :mod:`.matrices`.
"""

import functools

import numpy as np

from ._common import (
    _ARRAY_OPS, _FLOAT_OPS, _as_array, _blockwise, _direct_unit, _float_split_norm,
    _single_floats, _unit_quat)
from .matrices import matrix_to_quat


def distance(q1, q2):
    """
    Return the geodesic distance on SO(3) between rotations.

    Parameters
    ----------
    q1, q2 : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` (normalized first); leading dimensions
        broadcast.  ``q`` and ``-q`` are the same rotation.

    Returns
    -------
    ndarray, shape (...)
        Rotation angle of ``q1^-1 q2`` (equivalently of ``R1^T R2``) in
        ``[0, pi]``, computed as ``4 atan2(|q1 - q2|, |q1 + q2|)`` after
        flipping ``q2`` to ``q1 . q2 >= 0``; accurate for tiny angles (no
        ``acos``).  It is a metric, invariant under left and right
        multiplication.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (metric on SO(3) and on the sphere of unit quaternions).

    """
    p_single = _single_floats(q1, 4)
    q_single = _single_floats(q2, 4)
    if p_single is not None and q_single is not None:
        return np.float64(_geodesic_distance(
            _FLOAT_OPS, _float_split_norm(p_single)[0], _float_split_norm(q_single)[0]))
    return _geodesic_distance(_ARRAY_OPS, _unit_quat(q1, 'q1', canonical=False),
                              _unit_quat(q2, 'q2', canonical=False))


def _geodesic_distance(ops, p, q):
    """
    Return ``4 atan2(|p - q|, |p + q|)`` of unit quaternions, ``q`` flipped to ``p . q >= 0``.

    Flipping ``q`` swaps the two norms, and ``p . q >= 0`` exactly when
    ``|p - q| <= |p + q|``, so this is ``4 atan2(smaller, larger)``.
    """
    difference = ops.subtract(p, q)
    total = ops.add(p, q)
    difference_norm = ops.sqrt(ops.sum_squares(difference))
    total_norm = ops.sqrt(ops.sum_squares(total))
    return 4.0 * ops.atan2(ops.minimum(difference_norm, total_norm),
                           ops.maximum(difference_norm, total_norm))


def matrix_distance(R1, R2, tolerance=1e-3, project=False):
    """
    Return the geodesic distance on SO(3) between rotation matrices.

    Parameters
    ----------
    R1, R2 : array_like, shape (..., 3, 3)
        Rotation matrices; leading dimensions broadcast.
    tolerance, project
        As in :func:`matrix_to_quat`.

    Returns
    -------
    ndarray, shape (...)
        Rotation angle of ``R1^T R2`` in ``[0, pi]``, via :func:`distance` of
        the quaternions (accurate for tiny angles).

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (``d(R1, R2)`` is the rotation angle of ``R1^-1 R2``).

    """
    q1 = matrix_to_quat(R1, tolerance=tolerance, project=project)
    q2 = matrix_to_quat(R2, tolerance=tolerance, project=project)
    return distance(q1, q2)


# Up to this many candidates for a single query, nearest() computes in plain floats.
_FLOAT_NEAREST_MAX = 8


def nearest(query, candidates):
    """
    Return the candidate rotation closest to `query` (geodesic distance).

    Parameters
    ----------
    query : array_like, shape (..., 4)
        Query quaternions (normalized first).
    candidates : array_like, shape (m, 4)
        Candidate quaternions, m >= 1.

    Returns
    -------
    index : int or ndarray of int, shape (...)
        Index of the closest candidate (the first one on ties).
    angle : float or ndarray, shape (...)
        Its distance, in ``[0, pi]``.
    angles : ndarray, shape (..., m)
        Distances to all candidates (see :func:`distance`).

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (metric on SO(3)).

    """
    single = _single_floats(query, 4)
    if single is None:
        query = _unit_quat(query, 'query', canonical=False)
    else:
        query = _float_split_norm(single)[0]
    candidates = _as_array(candidates, 'candidates', (4,))
    if candidates.ndim != 2 or len(candidates) == 0:
        raise ValueError(
            f'Expected `candidates` to have shape (m, 4) with m >= 1, got {candidates.shape}.')
    angles = None
    if single is not None and len(candidates) > _FLOAT_NEAREST_MAX:
        # One query, many candidates: normalized and measured by cache-sized row blocks
        # (None when a block needs the validation and rescaling of _unit_quat).
        angles = _blockwise(
            functools.partial(_unit_block_distances, np.array(query)), candidates, ())
    if angles is None:
        candidates = _unit_quat(candidates, 'candidates', canonical=False)
        if single is not None and len(candidates) <= _FLOAT_NEAREST_MAX:
            # One query, a few candidates: the distances in plain floats.
            angles = np.array([_geodesic_distance(_FLOAT_OPS, query, c)
                               for c in candidates.tolist()])
        else:
            query = np.asarray(query)
            angles = _geodesic_distance(_ARRAY_OPS, query[..., None, :], candidates)
    index = angles.argmin(axis=-1)
    angle = np.take_along_axis(angles, index[..., None], axis=-1)[..., 0]
    if index.ndim == 0:
        return int(index), float(angle), angles
    return index, angle, angles


def _unit_block_distances(query, rows):
    """Distances of a unit `query` (4,) to rows (k, 4) normalized first, or None (see nearest)."""
    result = _direct_unit(_ARRAY_OPS, rows)
    return None if result is None else _geodesic_distance(_ARRAY_OPS, query, result[0])
