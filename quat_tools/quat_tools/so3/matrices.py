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
Rotation matrices: quat_to_matrix, matrix_to_quat, orthogonality_error, nearest_rotation.

Convention: ``R`` (..., 3, 3) acts on column vectors, ``R v`` = vector part of ``q v q*``;
matrix -> quaternion by Shepperd's method (pivot on the largest of trace, R11, R22, R33);
inexact input matrices are projected onto SO(3) (SVD, orthogonal Procrustes) first.

Imports: :mod:`._common`.
"""

import math

import numpy as np

from ._common import (
    _ARRAY_OPS, _FLOAT_OPS, _as_array, _blockwise, _canonical_unit_floats, _check_finite,
    _direct_unit, _first_index, _float_split_norm, _power_of_two_scale, _single_floats,
    _unit_quat)


# Matrices with an orthogonality error above this are projected onto SO(3)
# before conversion, so the result is that of the nearest rotation.
_PROJECT_ABOVE = 1e-10


# Quaternions scaled by this (times 1 / norm) give the matrix entries as plain
# products: (sqrt(2) x)^2 = 2 x^2 and so on.
_SQRT2 = math.sqrt(2.0)


def _matrix_entries(x, y, z, w):
    """Rotation matrix entries (row major) of sqrt(2) times a unit quaternion [1]_."""
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return (1.0 - (yy + zz), xy - wz, xz + wy,
            xy + wz, 1.0 - (xx + zz), yz - wx,
            xz - wy, yz + wx, 1.0 - (xx + yy))


def quat_to_matrix(q):
    """
    Return the rotation matrices of quaternions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` of the rotations (normalized first).

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``R`` with ``R v`` the vector part of ``q v q*``, e.g.
        ``R[0, 1] = 2 (x y - w z)``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (from quaternion to rotation matrix).

    """
    single = _single_floats(q, 4)
    if single is not None:
        return np.array(_matrix_entries(*_float_split_norm(single, _SQRT2)[0])).reshape(3, 3)
    q = _as_array(q, 'q', (4,))
    flat = q.reshape(-1, 4)
    out = np.empty((len(flat), 9))
    rows = min(len(flat), _MATRIX_BLOCK_ROWS)
    columns, entries = np.empty((4, rows)), np.empty((9, rows))
    starts = range(0, len(flat), _MATRIX_BLOCK_ROWS)
    if not all(_matrix_block(flat, start, out, columns, entries) for start in starts):
        # Rare: extreme magnitudes, zeros or non-finite values somewhere.
        flat = _unit_quat(flat, 'q', canonical=False)
        for start in starts:
            _matrix_block(flat, start, out, columns, entries)
    return out.reshape(q.shape[:-1] + (3, 3))


# Rows per block of quat_to_matrix: its component columns, temporaries and
# entries then stay in the L2 cache.
_MATRIX_BLOCK_ROWS = 4096


def _matrix_block(flat, start, out, columns, entries):
    """
    Write the matrices of quaternions ``flat[start:start + block]`` (n, 4) to `out` (n, 9).

    `columns` (4, block) and `entries` (9, block) are work space.  Returns
    False, having written nothing, if some squared norm leaves the safe range.
    """
    q = flat[start:start + _MATRIX_BLOCK_ROWS]
    n = len(q)
    np.copyto(columns[:, :n], q.T)  # contiguous components, fast products
    result = _direct_unit(_ARRAY_OPS, columns[:, :n].T, _SQRT2)
    if result is None:
        return False
    for i, entry in enumerate(_matrix_entries(*result[0].T)):
        entries[i, :n] = entry
    out[start:start + n] = entries[:, :n].T
    return True


def _det3_entries(r00, r01, r02, r10, r11, r12, r20, r21, r22):
    """Return the determinant of a 3x3 matrix given by its entries, row major."""
    return (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
            + r02 * (r10 * r21 - r11 * r20))


def _matrix_entries_of(m):
    """Return the nine entries (row major) of matrices (..., 3, 3) as arrays."""
    return tuple(m[..., row, column] for row in range(3) for column in range(3))


def _det3(m):
    return _det3_entries(*_matrix_entries_of(m))


def _orthogonality_error(ops, m):
    """``max |R^T R - I|`` entry of matrices `m` (NaN if any entry is NaN)."""
    g00, g11, g22, g01, g02, g12 = ops.gram(m)
    # The diagonal first: for floats, max() passes over a NaN that follows an
    # inf, and NaN off the diagonal comes only with an inf on it.
    return ops.max_of(ops.abs(g00 - 1.0), ops.abs(g11 - 1.0), ops.abs(g22 - 1.0),
                      ops.abs(g01), ops.abs(g02), ops.abs(g12))


def orthogonality_error(R):
    """
    Return how far matrices are from orthogonal: ``max |R^T R - I|`` entry.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Finite matrices to measure.

    Returns
    -------
    ndarray, shape (...)
        0 for an exactly orthogonal matrix (rotation or reflection); may be
        inf for matrices with entries near the largest float.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (rotation matrices are orthogonal with determinant +1).

    """
    m = _as_array(R, 'R', (3, 3))
    _check_finite(m, 'R')
    return _orthogonality_error(_ARRAY_OPS, m)


def _nearest_rotation(m):
    """SVD projection of finite matrices onto SO(3) (no validation)."""
    exponent = _power_of_two_scale(np.abs(m).max(axis=(-2, -1)))
    scaled = np.ldexp(m, -exponent[..., None, None])
    u, _, vt = np.linalg.svd(scaled)
    flip = _det3(u) * _det3(vt) < 0.0
    u[..., :, 2] *= np.where(flip, -1.0, 1.0)[..., None]
    return np.matmul(u, vt)


def nearest_rotation(M):
    """
    Return the rotation matrices nearest to `M` in the Frobenius norm.

    With the SVD ``M = U S V^T`` the answer is ``U diag(1, 1, d) V^T``, with
    ``d = det(U V^T) = +-1`` so that the determinant is +1 (orthogonal
    Procrustes problem).  The input is scaled by a power of two first, so any
    finite magnitude works.  For ``rank(M) < 2`` the nearest rotation is not
    unique and one of them is returned.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)
        Finite matrices to project.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    References
    ----------
    .. [1] N. J. Higham, "Matrix nearness problems and applications", 1989.

    """
    m = _as_array(M, 'M', (3, 3))
    _check_finite(m, 'M')
    return _nearest_rotation(m)


def _error_and_det_block(flat):
    """Orthogonality errors and determinants (n, 2) of matrices given as (n, 9)."""
    m = flat.reshape(-1, 3, 3)
    out = np.empty((len(m), 2))
    out[:, 0] = _orthogonality_error(_ARRAY_OPS, m)
    with np.errstate(over='ignore', invalid='ignore'):
        out[:, 1] = _det3(m)
    return out


def _check_rotation_matrix(m, name, tolerance, project):
    """Return the orthogonality errors of `m`; raise unless rotations."""
    flat = m.reshape(m.shape[:-2] + (9,))
    error_and_det = _blockwise(_error_and_det_block, flat, (2,))
    error, det = error_and_det[..., 0], error_and_det[..., 1]
    bad = ~(det > 0.0)
    if not project:
        bad |= ~(error <= tolerance)
    if bad.any():
        index = _first_index(bad) if bad.ndim else ()
        where = f' at index {index}' if index else ''
        required = 'det > 0' if project else f'orthogonality error <= {tolerance:g} and det > 0'
        raise ValueError(
            f'Expected `{name}` to be a rotation matrix ({required}), got orthogonality '
            f'error {float(error[index]):.3g} and det {float(det[index]):.6g}{where}.')
    return error


def _shepperd_rows(r00, r01, r02, r10, r11, r12, r20, r21, r22):
    """
    Rows of ``K = 4 q q^T`` (order x, y, z, w) of a rotation matrix [2]_.

    The entries of the symmetric matrix ``K`` are linear in ``R``; its row
    with the largest diagonal entry ``4 q_i^2`` (the pivot, on the largest of
    trace, R11, R22, R33) is ``4 q_i q``, the quaternion not normalized.
    """
    xy, xz, yz = r01 + r10, r02 + r20, r12 + r21
    wx, wy, wz = r21 - r12, r02 - r20, r10 - r01
    return ((1.0 + r00 - r11 - r22, xy, xz, wx),
            (xy, 1.0 - r00 + r11 - r22, yz, wy),
            (xz, yz, 1.0 - r00 - r11 + r22, wz),
            (wx, wy, wz, 1.0 + r00 + r11 + r22))


def _shepperd(m):
    """Quaternions (not normalized) of rotation matrices `m` (..., 3, 3)."""
    k = np.empty(m.shape[:-2] + (4, 4))
    for i, row in enumerate(_shepperd_rows(*_matrix_entries_of(m))):
        for j, entry in enumerate(row):
            k[..., i, j] = entry
    pivot = k.diagonal(axis1=-2, axis2=-1).argmax(axis=-1)
    return np.take_along_axis(k, pivot[..., None, None], axis=-2)[..., 0, :]


def matrix_to_quat(R, tolerance=1e-3, project=False, return_error=False):
    """
    Return the quaternions of rotation matrices (Shepperd's method).

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    tolerance : float, optional
        Largest accepted orthogonality error ``max |R^T R - I|``.  Matrices
        within it but not exactly orthogonal (error > 1e-10) are first
        projected onto the nearest rotation, so the result is that of
        :func:`nearest_rotation`.
    project : bool, optional
        If True, project every matrix with :func:`nearest_rotation` first and
        ignore `tolerance`.  A determinant <= 0 is rejected in any case.
    return_error : bool, optional
        If True, also return the orthogonality errors of the input.

    Returns
    -------
    q : ndarray, shape (..., 4)
        Canonical unit quaternions ``[x, y, z, w]``.
    error : ndarray, shape (...)
        Only if `return_error`: :func:`orthogonality_error` of `R`.

    Raises
    ------
    ValueError
        Wrong shape, non-finite values, ``det(R) <= 0``, or an orthogonality
        error above `tolerance` (the message gives the error and det).

    Notes
    -----
    Shepperd's method takes the square root of the largest of ``4 q_i^2``,
    i.e. pivots on the largest of ``trace, R11, R22, R33``, and gets the other
    components from the off-diagonal sums and differences, so it never divides
    by a small number and stays accurate near 180 degrees.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (from rotation matrix to quaternion).
    .. [2] S. W. Shepperd, "Quaternion from rotation matrix", Journal of
       Guidance and Control 1(3), 1978.

    """
    if not (isinstance(tolerance, (int, float, np.floating, np.integer))
            and not isinstance(tolerance, bool) and tolerance >= 0):
        raise ValueError(f'Expected `tolerance` to be a non-negative number, got {tolerance!r}.')
    if not project and type(R) is np.ndarray and R.shape == (3, 3):
        single = _single_floats(R.reshape(9), 9)
        if single is not None:
            result = _matrix_to_quat_floats(single, tolerance)
            if result is not None:
                q, error = np.array(result[0]), np.float64(result[1])
                return (q, error) if return_error else q
    m = _as_array(R, 'R', (3, 3))
    _check_finite(m, 'R')
    error = _check_rotation_matrix(m, 'R', tolerance, project)
    if project:
        m = _nearest_rotation(m)
    elif m.size and error.max() > _PROJECT_ABOVE:
        m = m.copy()
        inexact = error > _PROJECT_ABOVE
        m[inexact] = _nearest_rotation(m[inexact])
    flat = m.reshape(m.shape[:-2] + (9,))
    q = _blockwise(lambda block: _unit_quat(_shepperd(block.reshape(-1, 3, 3)), 'R'),
                   flat, (4,))
    return (q, error) if return_error else q


def _matrix_to_quat_floats(m, tolerance):
    """Single-matrix fast path: (q, orthogonality error), or None unless exactly orthogonal."""
    if not _det3_entries(*m) > 0.0:
        return None
    error = _orthogonality_error(_FLOAT_OPS, m)
    if not error <= min(tolerance, _PROJECT_ABOVE):
        return None
    rows = _shepperd_rows(*m)
    diagonal = [row[i] for i, row in enumerate(rows)]
    return _canonical_unit_floats(rows[diagonal.index(max(diagonal))]), error
