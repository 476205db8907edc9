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
Rotations in 3-D (the group SO(3)) with unit quaternions, using numpy only.

This module has no ROS dependency; it needs only numpy (>= 1.22).

Conventions
-----------
* A quaternion is an array ``[x, y, z, w]`` (vector part first, scalar part
  last, as in ROS ``geometry_msgs/Quaternion`` and scipy).  In the notation of
  [1]_, ``q = q0 + q1 i + q2 j + q3 k`` is stored as ``[q1, q2, q3, q0]``.
* Every function is vectorized over leading dimensions: quaternions have shape
  ``(..., 4)``, rotation matrices ``(..., 3, 3)``, vectors and rotation vectors
  ``(..., 3)``, angles ``(...)``.  Leading dimensions broadcast.
* Angles are in radians.  Rotation angles are returned in ``[0, pi]``; Euler
  angles in ``(-pi, pi]`` (the middle one in ``[0, pi]`` or ``[-pi/2, pi/2]``).
* The rotation of a vector ``x`` by the unit quaternion ``q`` is
  ``x' = q x q*`` [1]_, i.e. active rotation, matrices act on column vectors.
  ``q = cos(theta/2) + sin(theta/2) n`` rotates by ``theta`` about the unit
  axis ``n``.  "Apply ``p`` first, then ``q``" is the product ``q p``.
* Input quaternions need not be unit: they are normalized.  ``q`` and ``-q``
  are the same rotation.  Every returned quaternion is unit and *canonical*:
  ``w >= 0`` and, if ``w == 0``, the first non-zero of ``x, y, z`` is positive.
* Normalization is exactly scale invariant (inputs are first scaled by a power
  of two), so any non-zero finite quaternion works, even with components like
  ``1e-300`` or ``1e300``.  Only a quaternion whose four components are all
  exactly zero is rejected as "zero norm".

Errors
------
Invalid input raises ``ValueError`` with a message that names the argument and
the problem: wrong shape, non-real or non-finite values, zero norm, a matrix
that is not a rotation (with its orthogonality error and determinant), an
unknown Euler axes string (listing the valid ones), bad sizes or weights.  No
numpy floating point warning is emitted for any input.

References
----------
.. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions,
   Carnegie Mellon University.
.. [2] S. W. Shepperd, "Quaternion from rotation matrix", Journal of Guidance
   and Control 1(3), 1978, pp. 223-224.
.. [3] E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: A
   direct, general and computationally efficient method", PLoS ONE 17(11),
   2022, e0276302.
.. [4] M. Alexa, "Super-Fibonacci Spirals: Fast, Low-Discrepancy Sampling of
   SO(3)", CVPR 2022, pp. 8291-8300.
.. [5] F. L. Markley, Y. Cheng, J. L. Crassidis and Y. Oshman, "Averaging
   Quaternions", Journal of Guidance, Control, and Dynamics 30(4), 2007,
   pp. 1193-1197.
.. [6] N. J. Higham, "Matrix nearness problems and applications", in
   Applications of Matrix Theory, Oxford University Press, 1989 (orthogonal
   Procrustes / polar decomposition).

"""

import functools
import math
import operator
import reprlib
import types

import numpy as np

__all__ = [
    'EULER_AXES',
    'normalize', 'canonicalize', 'conjugate', 'inverse', 'multiply', 'compose', 'rotate',
    'quat_to_matrix', 'matrix_to_quat', 'quat_to_axis_angle', 'axis_angle_to_quat',
    'matrix_to_axis_angle', 'axis_angle_to_matrix', 'quat_to_rotvec', 'rotvec_to_quat',
    'quat_to_euler', 'euler_to_quat',
    'distance', 'matrix_distance', 'orthogonality_error', 'nearest_rotation',
    'sample_uniform', 'sample_super_fibonacci', 'sample_near',
    'slerp', 'interpolate', 'average', 'nearest',
]

# Squared norms inside this range are computed without overflow or harmful
# underflow, so no rescaling is needed there (the common, fast case).
_SAFE_NORM2_MIN = 1e-200
_SAFE_NORM2_MAX = 1e200

# Middle Euler angle this close to its singular values counts as gimbal lock
# (same threshold as scipy.spatial.transform.Rotation.as_euler).
_GIMBAL_LOCK_EPS = 1e-7

# Matrices with an orthogonality error above this are projected onto SO(3)
# before conversion, so the result is that of the nearest rotation.
_PROJECT_ABOVE = 1e-10

_IDENTITY = (0.0, 0.0, 0.0, 1.0)

_TF_AXES = (
    'sxyz', 'sxyx', 'sxzy', 'sxzx', 'syzx', 'syzy', 'syxz', 'syxy',
    'szxy', 'szxz', 'szyx', 'szyz', 'rzyx', 'rxyx', 'ryzx', 'rxzx',
    'rxzy', 'ryzy', 'rzxy', 'ryxy', 'ryxz', 'rzxz', 'rxyz', 'rzyz',
)
_SEQUENCES = (
    'xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx', 'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz',
)

#: All accepted Euler axes strings: the 24 tf/transforms3d names ('s' = static
#: or extrinsic, 'r' = rotating or intrinsic, then the axes in the order the
#: rotations are applied) and the scipy-style sequences ('xyz' extrinsic,
#: 'XYZ' intrinsic).
EULER_AXES = _TF_AXES + _SEQUENCES + tuple(s.upper() for s in _SEQUENCES)


# --------------------------------------------------------------------------
# Validation and normalization helpers
# --------------------------------------------------------------------------

def _shape_text(tail):
    return '(' + ', '.join(['...'] + [str(n) for n in tail]) + ')'


def _as_array(x, name, tail):
    """Convert `x` to a float64 array whose shape ends with `tail`."""
    if isinstance(x, np.ndarray) and x.dtype.kind not in 'biuf':
        raise ValueError(
            f'Expected `{name}` to contain real numbers, got an array of dtype {x.dtype}.')
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f'Expected `{name}` to be an array of real numbers: {exc}') from None
    if a.ndim < len(tail) or a.shape[a.ndim - len(tail):] != tail:
        raise ValueError(
            f'Expected `{name}` to have shape {_shape_text(tail)}, got {a.shape}.')
    return a


def _first_index(mask):
    """Index tuple of the first True entry of `mask` (for error messages)."""
    return tuple(int(i) for i in np.argwhere(mask)[0])


def _where_text(mask):
    return f' at index {_first_index(mask)}' if mask.ndim else ''


def _check_finite(a, name):
    if not np.isfinite(a).all():
        raise ValueError(
            f'Expected `{name}` to be finite, got NaN or inf{_where_text(~np.isfinite(a))}.')


def _single_floats(x, size, allow_zero=False):
    """
    Return `x` as a list of `size` finite Python floats, or None.

    This recognizes the common single-rotation input (a list, tuple or 1-D
    array of length `size`; all zeros only with `allow_zero`) so that it can
    take the plain-float path; any other or invalid input returns None and
    goes through the array path, which also produces the error messages.
    """
    if type(x) is np.ndarray:
        if x.shape != (size,) or x.dtype.kind not in 'iuf':
            return None
        values = x.tolist()
    elif type(x) in (list, tuple) and len(x) == size:
        values = x
    else:
        return None
    try:
        values = list(map(float, values))
    except (TypeError, ValueError):
        return None
    if not all(map(math.isfinite, values)):
        return None
    return values if allow_zero or any(values) else None


def _power_of_two_scale(maxabs):
    """Exponents e so that maxabs * 2**-e lies in [0.5, 1) (0 for zeros)."""
    return np.frexp(maxabs)[1]


# --------------------------------------------------------------------------
# Operations the formulas are written over: numpy arrays or Python floats
# --------------------------------------------------------------------------
#
# Every formula below is written once, as a function of a namespace `ops`
# (_ARRAY_OPS or _FLOAT_OPS) and of components or vectors.  With _ARRAY_OPS
# the components are arrays (vectors along the last axis); with _FLOAT_OPS
# they are Python floats (vectors are lists) and the operations are those of
# the math module, several times faster than numpy for a single rotation.

def _float_where(condition, if_true, if_false):
    return if_true if condition else if_false


def _float_sum_squares(values):
    total = 0.0
    for v in values:
        total += v * v
    return total


def _float_scale(values, factor):
    return [v * factor for v in values]


def _float_add(a, b):
    return list(map(operator.add, a, b))


def _float_subtract(a, b):
    return list(map(operator.sub, a, b))


def _float_columns(values):
    return values


def _float_split_norm(values, sign=1.0):
    """Float version of :func:`_split_norm` (zero or extreme: via the array one)."""
    result = _direct_unit(_FLOAT_OPS, values, sign)
    if result is None:
        unit, norm = _split_norm(np.array(values), sign)
        return unit.tolist(), float(norm)
    return result


def _float_gram(m):
    """``R^T R`` entries 00, 11, 22, 01, 02, 12 of a matrix of 9 floats, row major."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = m
    return (r00 * r00 + r10 * r10 + r20 * r20, r01 * r01 + r11 * r11 + r21 * r21,
            r02 * r02 + r12 * r12 + r22 * r22, r00 * r01 + r10 * r11 + r20 * r21,
            r00 * r02 + r10 * r12 + r20 * r22, r01 * r02 + r11 * r12 + r21 * r22)


def _array_all(condition):
    return condition.all()


def _array_sum_squares(a):
    return np.einsum('...i,...i->...', a, a)


def _array_scale(a, factor):
    return a * np.asarray(factor)[..., None]


def _array_columns(a):
    return tuple(a[..., n] for n in range(a.shape[-1]))


def _array_gram(m):
    """``R^T R`` entries 00, 11, 22, 01, 02, 12 of matrices (..., 3, 3)."""
    with np.errstate(over='ignore', invalid='ignore'):
        gram = np.matmul(np.swapaxes(m, -1, -2), m)
    return tuple(gram[..., i, j] for i, j in ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))


def _array_max_of(*values):
    return functools.reduce(np.maximum, values)


def _array_any(condition):
    return condition.any()


def _array_component(a, n):
    return a[..., n]


def _array_select_rows(condition, row, vectors):
    """`vectors` with the rows where `condition` holds replaced by `row`."""
    if not condition.any():
        return vectors
    return np.where(condition[..., None], row, vectors)


_FLOAT_OPS = types.SimpleNamespace(
    atan2=math.atan2, hypot=math.hypot, sqrt=math.sqrt, sin=math.sin, cos=math.cos,
    copysign=math.copysign, tan=math.tan,
    abs=abs, max_of=max, minimum=min, maximum=max, where=_float_where, any=bool, all=bool,
    sum_squares=_float_sum_squares, scale=_float_scale, add=_float_add, subtract=_float_subtract,
    columns=_float_columns, component=operator.getitem,
    select_rows=_float_where, split_norm=_float_split_norm, gram=_float_gram)

_ARRAY_OPS = types.SimpleNamespace(
    atan2=np.arctan2, hypot=np.hypot, sqrt=np.sqrt, sin=np.sin, cos=np.cos,
    copysign=np.copysign, tan=np.tan,
    abs=np.abs, max_of=_array_max_of, minimum=np.minimum, maximum=np.maximum, where=np.where,
    any=_array_any, all=_array_all,
    sum_squares=_array_sum_squares, scale=_array_scale, add=np.add, subtract=np.subtract,
    columns=_array_columns, component=_array_component, select_rows=_array_select_rows,
    split_norm=None, gram=_array_gram)


def _direct_unit(ops, a, sign=1.0):
    """
    Return ``(sign * a / |a|, |a|)`` along the last axis, or None.

    None unless every squared norm lies in the safe range, where nothing
    overflows or underflows harmfully, so the result is exactly invariant
    under power-of-two scaling of `a`.
    """
    norm2 = ops.sum_squares(a)
    if not (ops.all(norm2 >= _SAFE_NORM2_MIN) and ops.all(norm2 <= _SAFE_NORM2_MAX)):
        return None
    norm = ops.sqrt(norm2)
    return ops.scale(a, sign / norm), norm


def _split_norm(a, sign=1.0):
    """
    Euclidean norm and direction along the last axis, for finite arrays `a`.

    Returns ``(sign * unit, norm)``.  Rows that are exactly zero give a zero
    `unit` row and a zero `norm`.  The computation is exactly invariant under
    power-of-two scaling and never overflows or underflows in between; the
    returned `norm` itself may overflow to inf.
    """
    result = _direct_unit(_ARRAY_OPS, a, sign)
    if result is not None:
        return result
    maxabs = np.abs(a).max(axis=-1)
    exponent = _power_of_two_scale(maxabs)
    zero = (maxabs == 0.0)[..., None]
    # Scaled rows have squared norms in [0.25, 4); zero rows get a stand-in.
    unit, scaled_norm = _direct_unit(
        _ARRAY_OPS, np.where(zero, 1.0, np.ldexp(a, -exponent[..., None])), sign)
    with np.errstate(over='ignore'):
        norm = np.ldexp(scaled_norm, exponent)
    return np.where(zero, 0.0, unit), np.where(zero[..., 0], 0.0, norm)


_ARRAY_OPS.split_norm = _split_norm


def _canonical_sign(ops, q):
    """
    Return the factor, +1.0 or -1.0, that makes quaternions `q` canonical.

    That is the sign of ``w`` or, where ``w == 0``, of the first non-zero of
    ``x, y, z``.  Applying it gives ``|w|`` as the scalar part.
    """
    key = w = ops.component(q, 3)
    if ops.any(w == 0.0):
        x, y, z = (ops.component(q, n) for n in range(3))
        key = ops.where(w != 0.0, w, ops.where(x != 0.0, x, ops.where(y != 0.0, y, z)))
    return ops.where(key < 0.0, -1.0, 1.0)


def _canonicalize_unit(q):
    """Canonical sign of unit quaternions `q` (modified in place and returned)."""
    sign = _canonical_sign(_ARRAY_OPS, q)
    np.multiply(q[..., :3], sign[..., None], out=q[..., :3])
    np.abs(q[..., 3], out=q[..., 3])  # also turns a possible -0.0 into +0.0
    return q


def _canonical_floats(q):
    """Canonical sign of a unit quaternion [x, y, z, w] of Python floats."""
    sign = _canonical_sign(_FLOAT_OPS, q)
    x, y, z, w = q
    return [x * sign, y * sign, z * sign, abs(w)]


def _unit_quat(q, name, canonical=True, return_norm=False):
    """
    Validate quaternions `q` and return them as unit quaternions.

    Inputs whose squared norms leave a safe range (also zeros and non-finite
    values) are first validated and scaled by powers of two, so the result is
    exactly the same as for any power-of-two multiple of the input.  With
    `return_norm`, also return the norms (which may overflow to inf).
    """
    a = _as_array(q, name, (4,))
    sign = _canonical_sign(_ARRAY_OPS, a) if canonical else 1.0
    result = _direct_unit(_ARRAY_OPS, a, sign)
    if result is None:
        # Rare: extreme magnitudes, zeros or non-finite values.
        _check_finite(a, name)
        maxabs = np.abs(a).max(axis=-1)
        if not maxabs.all():
            raise ValueError(
                f'Expected `{name}` to have non-zero norm, got a zero quaternion'
                f'{_where_text(maxabs == 0.0)}.')
        result = _split_norm(a, sign)
    unit, norm = result
    if canonical and (unit[..., 3] == 0.0).any():
        # w == 0 (or underflowed to 0): the sign is decided by x, y, z.
        _canonicalize_unit(unit)
    return (unit, norm) if return_norm else unit


def _canonical_unit_floats(values):
    """Canonical unit quaternion [x, y, z, w] of 4 finite floats, not all zero."""
    return _canonical_floats(_float_split_norm(values)[0])


def _as_generator(rng):
    if rng is None:
        global _DEFAULT_RNG
        if _DEFAULT_RNG is None:
            _DEFAULT_RNG = np.random.default_rng()
        return _DEFAULT_RNG
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool) and rng >= 0:
        return np.random.default_rng(int(rng))
    raise ValueError(
        f'Expected `rng` to be None, a numpy.random.Generator or a non-negative int seed, '
        f'got {rng!r}.')


_DEFAULT_RNG = None


def _as_count(n, name='n'):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValueError(f'Expected `{name}` to be a non-negative integer, got {n!r}.')
    return int(n)


def _as_angle_array(angle, name):
    a = _as_array(angle, name, ())
    _check_finite(a, name)
    return a


# --------------------------------------------------------------------------
# Elementwise formulas, written once for Python floats and numpy arrays alike
# --------------------------------------------------------------------------

def _hamilton(p, q):
    """
    Hamilton product of quaternions given as (x, y, z, w) component tuples [1]_.

    pq = (p0 q0 - p.q, p0 q + q0 p + p x q), with p0, q0 the scalar parts.
    """
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (pw * qx + qw * px + (py * qz - pz * qy),
            pw * qy + qw * py + (pz * qx - px * qz),
            pw * qz + qw * pz + (px * qy - py * qx),
            pw * qw - (px * qx + py * qy + pz * qz))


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


# Large arrays are processed in blocks of this many rows, so that the many
# temporaries of the elementwise formulas stay in cache (several times faster
# than whole-array temporaries at a million rotations).
_BLOCK_ROWS = 16384


def _blockwise(kernel, a, out_tail, *more):
    """
    Return ``kernel(a, *more)`` for ``a`` of shape (..., k), evaluated by row blocks.

    Each array of `more` has the leading shape of `a` (its own trailing shape, if any, follows).
    """
    flat = a.reshape(-1, a.shape[-1])
    more = [m.reshape((len(flat),) + m.shape[a.ndim - 1:]) for m in more]
    if len(flat) <= _BLOCK_ROWS:
        return kernel(flat, *more).reshape(a.shape[:-1] + out_tail)
    out = np.empty((len(flat),) + out_tail)
    for start in range(0, len(flat), _BLOCK_ROWS):
        rows = slice(start, start + _BLOCK_ROWS)
        out[rows] = kernel(flat[rows], *[m[rows] for m in more])
    return out.reshape(a.shape[:-1] + out_tail)


def _stack_last(parts, lead_shape):
    out = np.empty(lead_shape + (len(parts),))
    for i, part in enumerate(parts):
        out[..., i] = part
    return out


# --------------------------------------------------------------------------
# Quaternion algebra
# --------------------------------------------------------------------------

def normalize(q, return_norm=False):
    """
    Return the canonical unit quaternion of the same rotation as `q`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]``, any non-zero finite norm.
    return_norm : bool, optional
        If True, also return the norms of the input quaternions.

    Returns
    -------
    unit : ndarray, shape (..., 4)
        ``q / |q|`` or ``-q / |q|``, whichever is canonical.
    norm : ndarray, shape (...)
        Only if `return_norm`: ``|q|``, computed as ``m * |q / m|`` with ``m`` a
        power of two near ``max |q_i|``; it may overflow to inf for components
        near the largest float, while `unit` is still exact.

    Raises
    ------
    ValueError
        Wrong shape, non-finite values or a zero quaternion.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (length ``|q| = sqrt(q q*)``).

    """
    single = _single_floats(q, 4)
    if single is not None:
        unit, norm = _float_split_norm(single)
        unit = np.array(_canonical_floats(unit))
        return (unit, np.float64(norm)) if return_norm else unit
    return _unit_quat(q, 'q', return_norm=return_norm)


def canonicalize(q):
    """
    Return the canonical form of quaternions: unit, ``w >= 0``.

    If ``w == 0`` the first non-zero of ``x, y, z`` is made positive.  Since
    ``q`` and ``-q`` are the same rotation, this picks one representative.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` to canonicalize (normalized first).

    Returns
    -------
    ndarray, shape (..., 4)

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       ("quaternions q and -q represent the same rotation").

    """
    return _unit_quat(q, 'q')


def conjugate(q):
    """
    Return the conjugate ``q* = (q0, -q)`` of the normalized quaternions.

    For a unit quaternion the conjugate is the inverse rotation.  As all
    returned quaternions are unit and canonical, this equals :func:`inverse`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` to conjugate.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical ``[-x, -y, -z, w] / |q|``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (conjugate; "inverse of rotation q is the conjugate q*").

    """
    unit = _unit_quat(q, 'q')
    unit[..., :3] *= -1.0
    return _canonicalize_unit(unit)


def inverse(q):
    """
    Return the inverse rotation, ``q^-1 = q* / |q|^2``, as a unit quaternion.

    The algebraic inverse of a non-unit quaternion has norm ``1/|q|``; here,
    like every returned quaternion, it is normalized and canonical, so this
    equals :func:`conjugate`.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` to invert.

    Returns
    -------
    ndarray, shape (..., 4)

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (quaternion inverse).

    """
    return conjugate(q)


def multiply(p, q):
    """
    Return the Hamilton product ``p q`` of the normalized quaternions.

    ``p q`` is the rotation "apply `q` first, then `p`".

    Parameters
    ----------
    p, q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]``; leading dimensions broadcast.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternion of
        ``pq = (p0 q0 - p.q, p0 q + q0 p + p x q)``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (quaternion product; composition ``q (p x p*) q* = (qp) x (qp)*``).

    """
    p_single = _single_floats(p, 4)
    q_single = _single_floats(q, 4)
    if p_single is not None and q_single is not None:
        return np.array(_canonical_unit_floats(
            _hamilton(_float_split_norm(p_single)[0], _float_split_norm(q_single)[0])))
    p = _unit_quat(p, 'p', canonical=False)
    q = _unit_quat(q, 'q', canonical=False)
    lead = np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
    product = _stack_last(_hamilton(np.moveaxis(p, -1, 0), np.moveaxis(q, -1, 0)), lead)
    return _unit_quat(product, 'product')


# Up to this many single rotations, compose() multiplies in plain floats (cheaper than arrays).
_FLOAT_CHAIN_MAX = 512


def compose(qs):
    """
    Return the product ``q0 q1 ... qn`` of a sequence of rotations.

    The rotation ``qn`` is applied first and ``q0`` last.

    Parameters
    ----------
    qs : sequence of array_like (..., 4), or array_like, shape (n, ..., 4)
        The quaternions; leading dimensions of the elements broadcast.  An
        empty sequence gives the identity.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternion of the product.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (composition of rotations is the quaternion product).

    """
    if isinstance(qs, np.ndarray):
        items = _as_array(qs, 'qs', (4,))
    else:
        items = [_as_array(q, f'qs[{i}]', (4,)) for i, q in enumerate(qs)]
        if not items:
            return np.array(_IDENTITY)
        items = np.stack(np.broadcast_arrays(*items))
    if items.ndim < 2:
        raise ValueError(f'Expected `qs` to have shape (n, ..., 4), got {items.shape}.')
    if len(items) == 0:
        return np.broadcast_to(np.array(_IDENTITY), items.shape[1:]).copy()
    unit = _unit_quat(items, 'qs', canonical=False)
    if unit.ndim == 2 and len(unit) <= _FLOAT_CHAIN_MAX:
        # A short chain of single rotations: the product in plain floats is cheapest.
        product = unit[0].tolist()
        for q in unit[1:].tolist():
            product = _hamilton(product, q)
        return np.array(_canonical_unit_floats(list(product)))
    # Pairwise (tree) reduction keeps the order, q0 q1 ... qn = (q0 q1)(q2 q3)..., and takes
    # log2(n) vectorized products instead of n Python-level ones.
    product = np.moveaxis(unit, -1, 0)
    while product.shape[1] > 1:
        count = product.shape[1]
        pairs = np.stack(_hamilton(product[:, 0:count - 1:2], product[:, 1::2]))
        product = np.concatenate([pairs, product[:, count - 1:]], axis=1) if count % 2 else pairs
    return _unit_quat(np.moveaxis(product[:, 0], 0, -1), 'product')


def rotate(q, v):
    """
    Rotate vectors `v` by the rotations `q`: the vector part of ``q v q*``.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` (normalized first).
    v : array_like, shape (..., 3)
        Vectors; leading dimensions broadcast with those of `q`.

    Returns
    -------
    ndarray, shape (..., 3)
        ``v + 2 w (u x v) + 2 u x (u x v)`` with ``u`` the vector part of the
        unit quaternion, which expands ``q v q*``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (rotation using unit quaternions, ``x' = q x q*``).

    """
    q = _unit_quat(q, 'q', canonical=False)
    v = _as_array(v, 'v', (3,))
    _check_finite(v, 'v')
    u, w = q[..., :3], q[..., 3:]
    t = np.cross(u, v)
    t += t
    return v + w * t + np.cross(u, t)


# --------------------------------------------------------------------------
# Conversions
# --------------------------------------------------------------------------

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


_X_AXIS = (1.0, 0.0, 0.0)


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
        return np.array(axis), np.float64(angle)
    unit = _unit_quat(q, 'q')
    return _axis_angle_from_unit(_ARRAY_OPS, unit[..., :3], unit[..., 3])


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
    axis_single = _single_floats(axis, 3)
    if axis_single is not None and type(angle) in (float, int) and math.isfinite(angle):
        unit_axis = _float_split_norm(axis_single)[0]
        factor, w = _axis_factor_and_w(_FLOAT_OPS, angle)
        return np.array(_canonical_floats(_float_scale(unit_axis, factor) + [w]))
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


def _broadcast_view(a, shape):
    """Return `a` itself if it has `shape`, else a read-only broadcast view of that shape."""
    return a if a.shape == shape else np.broadcast_to(a, shape)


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

    """
    return quat_to_matrix(axis_angle_to_quat(axis, angle))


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
    axis, angle = quat_to_axis_angle(q)
    return axis * angle[..., None]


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
    v = _as_array(rotvec, 'rotvec', (3,))
    _check_finite(v, 'rotvec')
    axis, angle = _split_norm(v)
    if not np.isfinite(angle).all():
        raise ValueError(
            f'Expected `rotvec` to have a finite norm, got an overflowing norm'
            f'{_where_text(~np.isfinite(angle))}.')
    return _quat_from_unit_axis(axis, angle)


# --------------------------------------------------------------------------
# Euler angles
# --------------------------------------------------------------------------

def _parse_axes(axes):
    """
    Return ``(i, j, k, extrinsic)`` for an Euler axes string.

    ``i, j, k`` (0 = x, 1 = y, 2 = z) are the axes in the order the rotations
    are applied.  An extrinsic sequence ``(a, b, c)`` with angles
    ``(t1, t2, t3)`` equals the intrinsic sequence ``(c, b, a)`` with angles
    ``(t3, t2, t1)``.
    """
    if not isinstance(axes, str) or axes not in EULER_AXES:
        raise ValueError(
            f'Unknown Euler axes {reprlib.repr(axes)}; expected one of: '
            f'{", ".join(EULER_AXES)}.')
    if len(axes) == 4:
        extrinsic = axes[0] == 's'
        letters = axes[1:]
    else:
        extrinsic = axes.islower()
        letters = axes.lower()
    return tuple('xyz'.index(c) for c in letters) + (extrinsic,)


def _permutation_sign(i, j, k):
    """Levi-Civita symbol of distinct axis indices."""
    return 1.0 if (i, j, k) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1.0


def _intrinsic_setup(axes):
    """
    Return the intrinsic form of an Euler axes string.

    That is the intrinsic axes ``(i, j, k)``, the axis ``m`` other than
    ``i, j``, the sign ``eps`` of the permutation ``(i, j, m)``, whether the
    sequence is a proper Euler one (``k == i``), whether it was extrinsic,
    and whether the middle angle is reported in ``[-pi, 0]``: transforms3d
    does that for the proper Euler names with an odd permutation
    ``(i, j, m)``, e.g. ``'szyz'``.
    """
    a, b, c, extrinsic = _parse_axes(axes)
    i, j, k = (c, b, a) if extrinsic else (a, b, c)
    proper = i == k
    m = 3 - i - j
    eps = _permutation_sign(i, j, m)
    negative_middle = proper and eps < 0.0 and len(axes) == 4
    return i, j, k, m, eps, proper, extrinsic, negative_middle


def _euler_quat_components(ops, t1, t2, t3, i, j, m, eps, proper):
    """
    Components ``[x, y, z, w]`` of ``e_i(t1) e_j(t2) e_k(t3)`` (not canonical).

    ``e_a(t) = cos(t/2) + sin(t/2) e_a``; ``m`` is the axis other than
    ``i, j`` and ``eps`` the sign of ``(i, j, m)``; ``k == i`` for proper
    Euler, else ``k == m``.  Expanded with the Hamilton product and
    ``e_i e_j = eps e_m`` [1]_.
    """
    c1, s1 = ops.cos(0.5 * t1), ops.sin(0.5 * t1)
    c2, s2 = ops.cos(0.5 * t2), ops.sin(0.5 * t2)
    c3, s3 = ops.cos(0.5 * t3), ops.sin(0.5 * t3)
    if proper:
        q_i = s1 * c2 * c3 + c1 * c2 * s3
        q_j = c1 * s2 * c3 + s1 * s2 * s3
        q_m = eps * (s1 * s2 * c3 - c1 * s2 * s3)
        w = c1 * c2 * c3 - s1 * c2 * s3
    else:
        q_i = s1 * c2 * c3 + eps * c1 * s2 * s3
        q_j = c1 * s2 * c3 - eps * s1 * c2 * s3
        q_m = eps * s1 * s2 * c3 + c1 * c2 * s3
        w = c1 * c2 * c3 - eps * s1 * s2 * s3
    q = [None, None, None, w]
    q[i], q[j], q[m] = q_i, q_j, q_m
    return q


def euler_to_quat(angles, axes='sxyz'):
    """
    Return quaternions of Euler angles.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles in radians, in the order of the axes in `axes`.
    axes : str, optional
        One of :data:`EULER_AXES`.  transforms3d/tf style: ``'s'`` (static,
        extrinsic) or ``'r'`` (rotating, intrinsic) followed by the axes in
        the order the rotations are applied, e.g. ``'sxyz'`` (roll about x,
        then pitch about fixed y, then yaw about fixed z) or ``'rzyx'``
        (angles yaw, pitch, roll about z, new y, newer x), same as
        ``transforms3d.euler``.  scipy style: ``'xyz'`` extrinsic, ``'XYZ'``
        intrinsic, same as ``scipy.spatial.transform.Rotation.from_euler``.

    Returns
    -------
    ndarray, shape (..., 4)
        Canonical unit quaternions.  Extrinsic ``(a, b, c)`` with angles
        ``(t1, t2, t3)`` is ``e_c(t3) e_b(t2) e_a(t1)``, intrinsic is
        ``e_a(t1) e_b(t2) e_c(t3)``, with ``e_a(t)`` the rotation by ``t``
        about axis ``a``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (axis-angle to quaternion and composition by quaternion product).

    """
    i, j, k, m, eps, proper, extrinsic, _ = _intrinsic_setup(axes)
    order = (2, 1, 0) if extrinsic else (0, 1, 2)
    single = _single_floats(angles, 3, allow_zero=True)
    if single is not None:
        q = _euler_quat_components(_FLOAT_OPS, *(single[n] for n in order), i, j, m, eps, proper)
        return np.array(_canonical_floats(q))
    a = _as_array(angles, 'angles', (3,))
    _check_finite(a, 'angles')
    columns = _array_columns(a)
    q = _euler_quat_components(_ARRAY_OPS, *(columns[n] for n in order), i, j, m, eps, proper)
    return _canonicalize_unit(_stack_last(q, a.shape[:-1]))


def _wrap_angle(ops, angle):
    """Map angles in (-2 pi, 2 pi] to (-pi, pi]."""
    angle = ops.where(angle > math.pi, angle - 2.0 * math.pi, angle)
    return ops.where(angle <= -math.pi, angle + 2.0 * math.pi, angle)


def quat_to_euler(q, axes='sxyz', return_gimbal_lock=False):
    """
    Return Euler angles of quaternions.

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Quaternions ``[x, y, z, w]`` (normalized first).
    axes : str, optional
        One of :data:`EULER_AXES`, with the meaning of :func:`euler_to_quat`.
        The angles match ``transforms3d.euler.quat2euler`` for the 4-letter
        names and ``Rotation.as_euler`` for the 3-letter ones (up to the
        ``pi`` / ``-pi`` choice and, at gimbal lock, the choice of solution).
    return_gimbal_lock : bool, optional
        If True, also return where gimbal lock was detected.

    Returns
    -------
    angles : ndarray, shape (..., 3)
        Angles in the order of `axes`.  The first and third are in
        ``(-pi, pi]``; the middle one in ``[-pi/2, pi/2]`` (Tait-Bryan, e.g.
        ``'sxyz'``) or, for proper Euler sequences, in ``[0, pi]`` (e.g.
        ``'rzxz'``, ``'zyz'``) except for the transforms3d names with an odd
        axis permutation (``'sxzx'``, ``'syxy'``, ``'szyz'``, ``'rxzx'``,
        ``'ryxy'``, ``'rzyz'``), where transforms3d reports ``[-pi, 0]``; at
        gimbal lock the middle angle keeps ``[0, pi]`` there.
    gimbal_lock : ndarray of bool, shape (...)
        Only if `return_gimbal_lock`: True where the middle angle is within
        1e-7 of a singular value (0 or pi for proper Euler, +-pi/2 for
        Tait-Bryan).  There the first and third axes coincide, only their sum
        or difference is defined, and the third angle is set to 0 (the
        returned angles still reproduce the rotation).

    Notes
    -----
    Direct method of [3]_ derived for this convention: for intrinsic axes
    ``(i, j, k)`` put ``a = w, b = q_i, c = q_j, d = eps q_m`` (proper Euler)
    and, for Tait-Bryan, ``(a, b, c, d) <- (a - c, b - d, a + c, b + d)``,
    which turns the problem into a proper Euler one with the middle angle
    shifted by ``pi/2``.  Then ``t2 = 2 atan2(hypot(c, d), hypot(a, b))``
    and with ``alpha = atan2(b, a)``, ``beta = atan2(d, c)``:
    ``t1 = alpha + beta`` and ``t3 = alpha - beta`` (proper) or
    ``eps (beta - alpha)`` (Tait-Bryan).

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions.
    .. [3] E. Bernardes and S. Viollet, "Quaternion to Euler angles
       conversion: A direct, general and computationally efficient method",
       PLoS ONE 17(11), 2022.

    """
    i, j, k, m, eps, proper, extrinsic, negative_middle = _intrinsic_setup(axes)
    setup = (eps, proper, extrinsic, negative_middle)
    single = _single_floats(q, 4)
    if single is not None:
        unit = _float_split_norm(single)[0]
        first, middle, third, lock = _euler_from_components(
            _FLOAT_OPS, unit[3], unit[i], unit[j], unit[m], *setup)
        angles = np.array([first, middle, third])
        return (angles, np.bool_(lock)) if return_gimbal_lock else angles
    q = _unit_quat(q, 'q', canonical=False)
    result = _blockwise(lambda block: _stack_last(_euler_from_components(
        _ARRAY_OPS, block[:, 3], block[:, i], block[:, j], block[:, m], *setup), (len(block),)),
        q, (4,))
    angles = result[..., :3]
    return (angles, result[..., 3] > 0.0) if return_gimbal_lock else angles


def _euler_from_components(ops, w, q_i, q_j, q_m, eps, proper, extrinsic, negative_middle):
    """
    Euler angles (in the order of the axes) and gimbal lock flag.

    Of unit quaternions given by the components ``w, q_i, q_j, q_m``, with
    the intrinsic axes and signs of :func:`_intrinsic_setup` (method of
    :func:`quat_to_euler`).
    """
    a, b, c, d = w, q_i, q_j, eps * q_m
    if not proper:
        a, b, c, d = a - c, b - d, a + c, b + d
    alpha = ops.atan2(b, a)
    beta = ops.atan2(d, c)
    middle = 2.0 * ops.atan2(ops.hypot(c, d), ops.hypot(a, b))
    sign3 = 1.0 if proper else -eps
    first = alpha + beta
    third = sign3 * (alpha - beta)
    lock_zero = middle <= _GIMBAL_LOCK_EPS
    lock_pi = middle >= math.pi - _GIMBAL_LOCK_EPS
    lock = lock_zero | lock_pi
    if ops.any(lock):
        # Only alpha (middle ~ 0) or beta (middle ~ pi) is defined: set the
        # last returned angle to zero and solve for the other one.
        if extrinsic:
            third = ops.where(lock_zero, 2.0 * sign3 * alpha,
                              ops.where(lock_pi, -2.0 * sign3 * beta, third))
            first = ops.where(lock, 0.0, first)
        else:
            first = ops.where(lock_zero, 2.0 * alpha, ops.where(lock_pi, 2.0 * beta, first))
            third = ops.where(lock, 0.0, third)
    if not proper:
        middle = middle - 0.5 * math.pi
    first, third = _wrap_angle(ops, first), _wrap_angle(ops, third)
    if negative_middle:
        # The other solution (first + pi, -middle, third + pi); not at gimbal
        # lock, where the third angle stays 0.
        first = ops.where(lock, first, _wrap_angle(ops, first + math.pi))
        third = ops.where(lock, third, _wrap_angle(ops, third + math.pi))
        middle = ops.where(lock, middle, -middle)
    if extrinsic:
        first, third = third, first
    return first, middle, third, lock


# --------------------------------------------------------------------------
# Distances
# --------------------------------------------------------------------------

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


# --------------------------------------------------------------------------
# Sampling
# --------------------------------------------------------------------------

def sample_uniform(n, rng=None):
    """
    Return `n` rotations drawn uniformly (Haar measure) from SO(3).

    A 4-D standard normal vector, normalized, is uniform on the unit sphere
    S^3, whose uniform measure is the Haar measure of SO(3).

    Parameters
    ----------
    n : int
        Number of samples (>= 0).
    rng : numpy.random.Generator or int or None, optional
        Random generator or seed.  None uses a module-level generator seeded
        from OS entropy on first use.

    Returns
    -------
    ndarray, shape (n, 4)
        Canonical unit quaternions.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (measure, probabilities, sampling).

    """
    n = _as_count(n)
    generator = _as_generator(rng)
    out = np.empty((n, 4))
    for start in range(0, n, _BLOCK_ROWS):
        block = out[start:start + _BLOCK_ROWS]
        block[...] = _unit_quat(generator.standard_normal(block.shape), 'sample')
    return out


# The real root of psi^4 = psi + 4 (Alexa 2022).
_SUPER_FIBONACCI_PSI = 1.533751168755204288118041


def sample_super_fibonacci(n):
    """
    Return `n` deterministic, low-discrepancy rotations (super-Fibonacci spiral).

    Sample ``i`` has ``s = i + 1/2``, ``r = sqrt(s/n)``, ``R = sqrt(1 - s/n)``,
    ``alpha = 2 pi s / sqrt(2)``, ``beta = 2 pi s / psi`` (``psi^4 = psi + 4``)
    and quaternion ``[r sin(alpha), r cos(alpha), R sin(beta), R cos(beta)]``
    (any fixed assignment of the four components keeps the properties).

    Parameters
    ----------
    n : int
        Number of samples (>= 0).

    Returns
    -------
    ndarray, shape (n, 4)
        Canonical unit quaternions, the same for the same `n`.

    References
    ----------
    .. [4] M. Alexa, "Super-Fibonacci Spirals: Fast, Low-Discrepancy Sampling
       of SO(3)", CVPR 2022.

    """
    n = _as_count(n)
    s = np.arange(n) + 0.5
    ratio = s / n if n else s
    r = np.sqrt(ratio)
    big_r = np.sqrt(1.0 - ratio)
    alpha = (2.0 * np.pi / math.sqrt(2.0)) * s
    beta = (2.0 * np.pi / _SUPER_FIBONACCI_PSI) * s
    q = np.stack([r * np.sin(alpha), r * np.cos(alpha),
                  big_r * np.sin(beta), big_r * np.cos(beta)], axis=-1)
    return _unit_quat(q, 'sample')


def _versine_ratio(phi):
    """``(phi - sin(phi)) / phi^3``, by its Taylor series below 0.5 (no cancellation)."""
    phi2 = phi * phi
    series = (1.0 - phi2 / 20.0 * (1.0 - phi2 / 42.0 * (1.0 - phi2 / 72.0 * (
        1.0 - phi2 / 110.0 * (1.0 - phi2 / 156.0 * (1.0 - phi2 / 210.0)))))) / 6.0
    big = np.maximum(phi, 0.5)
    return np.where(phi < 0.5, series, (big - np.sin(big)) / big ** 3)


def _sample_ball_angles(max_angle, u):
    """
    Angles with density proportional to ``1 - cos(theta)`` on [0, max_angle].

    Solves ``theta - sin(theta) = u (max_angle - sin(max_angle))`` for
    ``theta = max_angle x``, i.e. ``x^3 G(max_angle x) = u G(max_angle)``
    with ``G(phi) = (phi - sin(phi)) / phi^3`` (series for small ``phi``, so
    tiny `max_angle` keeps full relative accuracy).  The left side is convex
    and increasing in ``x`` and ``x = cbrt(u)`` lies right of the root, so
    Newton's method converges monotonically; it is clipped to [0, 1].
    """
    target = u * _versine_ratio(max_angle)
    x = np.cbrt(u)
    for _ in range(50):
        phi = max_angle * x
        residual = x ** 3 * _versine_ratio(phi) - target
        half_sinc = np.sinc(phi / (2.0 * np.pi))  # sin(phi/2) / (phi/2)
        slope = 0.5 * x * x * half_sinc * half_sinc
        step = np.divide(residual, slope, out=np.zeros_like(x), where=slope > 0.0)
        x = np.clip(x - step, 0.0, 1.0)
        if not (np.abs(step) > 1e-15 * x).any():
            break
    return max_angle * x


def sample_near(center, max_angle, n, rng=None):
    """
    Return `n` rotations uniform in the geodesic ball around `center`.

    Uniform means w.r.t. the Haar measure restricted to the rotations within
    `max_angle` of `center`: ``center * delta`` with ``delta`` a rotation about
    a uniform axis on S^2 by an angle with density proportional to
    ``1 - cos(theta)`` on ``[0, max_angle]`` (CDF
    ``(theta - sin theta) / (max_angle - sin max_angle)``).

    Parameters
    ----------
    center : array_like, shape (4,)
        Quaternion ``[x, y, z, w]`` of the ball center (normalized first).
    max_angle : float
        Ball radius in radians, >= 0; values above pi mean all of SO(3).
    n : int
        Number of samples (>= 0).
    rng : numpy.random.Generator or int or None, optional
        As in :func:`sample_uniform`.

    Returns
    -------
    ndarray, shape (n, 4)
        Canonical unit quaternions, each within `max_angle` of `center`.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (Haar measure).

    """
    center = _unit_quat(center, 'center')
    if center.shape != (4,):
        raise ValueError(f'Expected `center` to have shape (4,), got {center.shape}.')
    if isinstance(max_angle, bool) or not isinstance(max_angle, (int, float, np.number)) or \
            not (max_angle >= 0.0 and math.isfinite(max_angle)):
        raise ValueError(
            f'Expected `max_angle` to be a finite number >= 0, got {max_angle!r}.')
    max_angle = min(float(max_angle), math.pi)
    n = _as_count(n)
    generator = _as_generator(rng)
    axis = generator.standard_normal((n, 3))
    u = generator.random(n)
    unit_axis, norm = _split_norm(axis)
    unit_axis[norm == 0.0] = (1.0, 0.0, 0.0)
    delta = _quat_from_unit_axis(unit_axis, _sample_ball_angles(max_angle, u))
    return multiply(center, delta) if n else delta


# --------------------------------------------------------------------------
# Interpolation, averaging, nearest neighbour
# --------------------------------------------------------------------------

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
    q0 = _unit_quat(q0, 'q0')
    q1 = _unit_quat(q1, 'q1')
    t = _as_angle_array(t, 't')
    relative = quat_to_rotvec(multiply(conjugate(q0), q1))
    steps = t.reshape(t.shape + (1,) * relative.ndim) * relative
    return multiply(q0, rotvec_to_quat(steps))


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
    q = _unit_quat(q, 'qs', canonical=False)
    if weights is None:
        w = np.ones(len(q))
    else:
        w = _as_array(weights, 'weights', ())
        if w.shape != (len(q),):
            raise ValueError(
                f'Expected `weights` to have shape ({len(q)},) like `qs`, got {w.shape}.')
        _check_finite(w, 'weights')
        if (w < 0.0).any():
            raise ValueError(f'Expected `weights` to be >= 0, got {w.min():g}.')
        if not (w > 0.0).any():
            raise ValueError('Expected `weights` to have a positive entry, got all zeros.')
        w = w / w.max()
    m = np.einsum('n,n...i,n...j->...ij', w, q, q)
    _, vectors = np.linalg.eigh(m)
    return _unit_quat(vectors[..., :, -1], 'average')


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
    query = _unit_quat(query, 'query', canonical=False)
    candidates = _unit_quat(candidates, 'candidates', canonical=False)
    if candidates.ndim != 2 or len(candidates) == 0:
        raise ValueError(
            f'Expected `candidates` to have shape (m, 4) with m >= 1, got {candidates.shape}.')
    angles = distance(query[..., None, :], candidates)
    index = angles.argmin(axis=-1)
    angle = np.take_along_axis(angles, index[..., None], axis=-1)[..., 0]
    if index.ndim == 0:
        return int(index), float(angle), angles
    return index, angle, angles
