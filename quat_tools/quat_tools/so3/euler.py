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
Euler angles in the 24 tf/transforms3d conventions and the scipy-style sequences.

Convention: ``'sxyz'`` ... ``'rzyx'`` (``s`` static/extrinsic, ``r`` rotating/intrinsic, axes in
the order the rotations are applied, angles in the order of the letters), or ``'xyz'``
(extrinsic) / ``'XYZ'`` (intrinsic) as in scipy; the middle angle at a singular value is gimbal
lock (third angle 0).

The single-rotation float kernels ``_euler_to_quat_floats``, ``_quat_to_euler_floats`` and
``_matrix_to_euler_floats`` are also what :mod:`quat_tools.transformations` calls per rotation.

Imports: :mod:`._common`, :mod:`._angles`.
"""

import math
import reprlib

import numpy as np

from ._common import (
    _ARRAY_OPS, _FLOAT_OPS, _array_columns, _as_array, _blockwise, _canonical_floats,
    _canonicalize_unit, _check_finite, _float_moderate, _moderate_quat, _single_floats,
    _stack_last)
from ._angles import (
    _QUARTER_TURNS, _all_quarter_turns, _array_half_cos_sin, _float_half_cos_sin,
    _snap_cube_components)


# Middle Euler angle this close to its singular values counts as gimbal lock
# (same threshold as scipy.spatial.transform.Rotation.as_euler).
_GIMBAL_LOCK_EPS = 1e-7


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
    """Return :func:`_setup_of` `axes`, from the table of every valid string (or raise)."""
    setup = _SETUPS.get(axes) if isinstance(axes, str) else None
    return setup if setup is not None else _setup_of(axes)


def _setup_of(axes):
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


_SETUPS = {axes: _setup_of(axes) for axes in EULER_AXES}


def _euler_quat_components(ops, t1, t2, t3, i, j, m, eps, proper):
    """
    Components ``[x, y, z, w]`` of ``e_i(t1) e_j(t2) e_k(t3)`` (not canonical).

    ``e_a(t) = cos(t/2) + sin(t/2) e_a``; ``m`` is the axis other than
    ``i, j`` and ``eps`` the sign of ``(i, j, m)``; ``k == i`` for proper
    Euler, else ``k == m``.  Expanded with the Hamilton product and
    ``e_i e_j = eps e_m`` [1]_.
    """
    half_cos_sin = _float_half_cos_sin if ops is _FLOAT_OPS else _array_half_cos_sin
    c1, s1 = half_cos_sin(t1)
    c2, s2 = half_cos_sin(t2)
    c3, s3 = half_cos_sin(t3)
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
        Canonical unit quaternions; angles that are the floats of multiples
        of pi/2 (``np.pi / 2``, ``-np.pi``, ...) are taken as those multiples,
        so the cube rotations come out exact.  Extrinsic ``(a, b, c)`` with angles
        ``(t1, t2, t3)`` is ``e_c(t3) e_b(t2) e_a(t1)``, intrinsic is
        ``e_a(t1) e_b(t2) e_c(t3)``, with ``e_a(t)`` the rotation by ``t``
        about axis ``a``.

    References
    ----------
    .. [1] M. T. Mason, "Mechanics of Manipulation", Lecture 8: Quaternions
       (axis-angle to quaternion and composition by quaternion product).

    """
    single = _single_floats(angles, 3, allow_zero=True)
    if single is not None:
        q = np.array(_canonical_floats(_euler_to_quat_floats(*single, axes)))
        if all(0.5 * t in _QUARTER_TURNS for t in single):  # a cube rotation: exact
            q = _canonicalize_unit(_snap_cube_components(q)) + 0.0
        return q
    i, j, k, m, eps, proper, extrinsic, _ = _intrinsic_setup(axes)
    order = (2, 1, 0) if extrinsic else (0, 1, 2)
    a = _as_array(angles, 'angles', (3,))
    _check_finite(a, 'angles')

    def kernel(block):
        columns = _array_columns(block)
        q = _euler_quat_components(
            _ARRAY_OPS, *(columns[n] for n in order), i, j, m, eps, proper)
        q = _canonicalize_unit(_stack_last(q, (len(block),)))
        cube = _all_quarter_turns(block)
        if cube is not None:  # cube rotations: exact components
            q[cube] = _canonicalize_unit(_snap_cube_components(q[cube])) + 0.0
        return q

    return _blockwise(kernel, a, (4,))


def _euler_to_quat_floats(t1, t2, t3, axes):
    """
    Quaternion [x, y, z, w] of three float angles: the product of the half-angle turns.

    Not canonical: ``w`` is that of ``e_a(t1) e_b(t2) e_c(t3)`` (intrinsic order) with every
    ``e(t) = cos(t/2) + sin(t/2) n``, the sign transforms3d and tf return.
    """
    i, j, k, m, eps, proper, extrinsic, _ = _intrinsic_setup(axes)
    if extrinsic:
        t1, t3 = t3, t1
    return _euler_quat_components(_FLOAT_OPS, t1, t2, t3, i, j, m, eps, proper)


def _quat_to_euler_floats(q, axes, lock_eps=_GIMBAL_LOCK_EPS):
    """
    Euler angles and gimbal lock flag ``(t1, t2, t3, lock)`` of 4 finite floats, not all 0.

    Gimbal lock is declared for a middle angle within `lock_eps` of a singular value.
    """
    setup = _intrinsic_setup(axes)
    i, j, m = setup[0], setup[1], setup[3]
    # Only ratios of the components matter: no normalization, whose rounding the
    # cancellations near gimbal lock would amplify.
    q = _float_moderate(q)
    return _euler_from_components(_FLOAT_OPS, q[3], q[i], q[j], q[m], *setup[4:], lock_eps)


def _matrix_to_euler_floats(m, axes, ratio=None, stride=3):
    """
    Euler angles ``(t1, t2, t3)`` of a matrix given as floats (row major), or None.

    Entry ``(r, c)`` is ``m[stride * r + c]``: 9 floats of a 3x3 block, or with `stride` 4
    the 16 of a 4x4 matrix.

    For a static (extrinsic) 4-letter name ``'sabc'`` (``R = R_c(t3) R_b(t2) R_a(t1)``), by
    atan2 of the entries (transforms3d's formulas, exact to an ulp or two for the float
    entries as given and invariant under a positive scale factor), with ``e = +-1`` the sign
    of the axes' permutation and ``m`` the third axis of a proper sequence ``'saba'``::

        Tait-Bryan:  t1 = atan2(R_cb, R_cc), t2 = atan2(-R_ca, hypot(R_aa, R_ba)),
                     t3 = atan2(R_ba, R_aa)
        proper:      t1 = atan2(R_ab, R_am), t2 = atan2(hypot(R_ab, R_am), R_aa),
                     t3 = atan2(R_ba, -R_ma)

    all three negated for ``e < 0``.  Only 5 entries are read, so the rounding of a matrix
    that is not exactly orthogonal moves the first and third angles by up to that error
    divided by the hypot: near gimbal lock (the hypot below :data:`_ATAN2_RATIO` times the
    other entry, within about 7 degrees of the lock; `ratio` sets another fraction) and for
    non-finite entries this returns
    None, and the caller takes :func:`_quat_to_euler_floats` of the matrix's (nearest
    rotation's) quaternion, which reproduces the rotation to a few eps.
    """
    a, b, c, odd = _STATIC_AXES[axes]
    s, d = stride, stride + 1  # row step, diagonal step
    atan2, hypot = math.atan2, math.hypot
    ratio = _ATAN2_RATIO if ratio is None else ratio
    if a == c:
        n = 3 - a - b
        first, second = m[s * a + b], m[s * a + n]
        across = hypot(first, second)
        if not across > ratio * abs(m[d * a]):
            return None
        angles = (atan2(first, second), atan2(across, m[d * a]),
                  atan2(m[s * b + a], -m[s * n + a]))
    else:
        across = hypot(m[d * a], m[s * b + a])
        if not across > ratio * abs(m[s * c + a]):
            return None
        angles = (atan2(m[s * c + b], m[d * c]), atan2(-m[s * c + a], across),
                  atan2(m[s * b + a], m[d * a]))
    if not math.isfinite(angles[0] + angles[1] + angles[2]):
        return None
    if odd:
        return -angles[0], -angles[1], -angles[2]
    return angles


# _matrix_to_euler_floats reads the angles from the entries while the hypot is above this
# fraction of the other entry (|tan| < 8 from the lock, about 7 degrees).
_ATAN2_RATIO = 0.125


# The axes (a, b, c) of each static 4-letter name, in the order the rotations apply, and
# whether (a, b, the third axis) is an odd permutation.
_STATIC_AXES = {axes: (a, b, c, _permutation_sign(a, b, 3 - a - b) < 0.0)
                for axes, (a, b, c) in ((axes, tuple('xyz'.index(ch) for ch in axes[1:]))
                                        for axes in _TF_AXES if axes[0] == 's')}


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
    Direct method of [3]_ derived for this convention, on the quaternion as
    given (only ratios of its components matter, so it is not normalized,
    which keeps full accuracy near gimbal lock): for intrinsic axes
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
        first, middle, third, lock = _quat_to_euler_floats(single, axes)
        angles = np.array([first, middle, third])
        return (angles, np.bool_(lock)) if return_gimbal_lock else angles
    q = _moderate_quat(q, 'q')
    result = _blockwise(lambda block: _stack_last(_euler_from_components(
        _ARRAY_OPS, block[:, 3], block[:, i], block[:, j], block[:, m], *setup), (len(block),)),
        q, (4,))
    angles = result[..., :3]
    return (angles, result[..., 3] > 0.0) if return_gimbal_lock else angles


def _euler_from_components(ops, w, q_i, q_j, q_m, eps, proper, extrinsic, negative_middle,
                           lock_eps=_GIMBAL_LOCK_EPS):
    """
    Euler angles (in the order of the axes) and gimbal lock flag.

    Of unit quaternions given by the components ``w, q_i, q_j, q_m``, with
    the intrinsic axes and signs of :func:`_intrinsic_setup` (method of
    :func:`quat_to_euler`); gimbal lock within `lock_eps` of a singular middle angle.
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
    lock_zero = middle <= lock_eps
    lock_pi = middle >= math.pi - lock_eps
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
