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
A drop-in for ``tf_transformations`` (1.1.1, the ROS 2 port of ``tf.transformations``).

Change ``import tf_transformations`` to ``from quat_tools import transformations as
tf_transformations`` (or ``from tf_transformations import X`` to
``from quat_tools.transformations import X``): every name of that module is here, with the
same signature, defaults and results, but numpy is the only dependency (no transforms3d),
nothing raises under numpy 2, and the rotations are so3's (a few eps from the exact result,
exact for the cube rotations, faster).

Conventions (those of tf_transformations)
-----------------------------------------
* Quaternions are ``[x, y, z, w]``; ``quaternion_from_euler``, ``quaternion_about_axis``,
  ``quaternion_from_matrix`` and ``quaternion_multiply`` return tuples ``(x, y, z, w)`` of
  floats, the other quaternion functions float64 arrays.
* Matrices are 4x4 homogeneous and act on column vectors ``[x, y, z, 1]``.
* Angles are in radians (except the cell angles of ``orthogonalization_matrix``, in degrees).
* Euler axes: one of the 24 names of ``_AXES2TUPLE`` (``'s'`` static or ``'r'`` rotating
  frame, then the axes in the order the rotations apply), or its encoded tuple.
* ``quaternion_multiply(q1, q0)`` is ``q1 q0``: ``q0`` first, then ``q1``.

Differences, all in corner cases where tf failed or was inaccurate, are listed in the
docstrings (and in the README's migration section): e.g. ``rotation_from_matrix`` returns the
angle in ``[0, pi]``, ``decompose_matrix`` / ``compose_matrix`` also handle a perspective row,
Euler angles near gimbal lock reproduce the rotation, and non-finite input, a zero quaternion
to ``quaternion_inverse`` or an unknown axes argument raise ValueError naming the argument
(``AxesError``, also a KeyError as tf raised) where tf returned NaN or divided by zero; the
zero quaternion still gives the identity in ``quaternion_matrix``.  The module ``math``
and ``numpy`` names of tf's namespace are kept (``from ... import *`` brings them); the name
``transforms3d`` is not.

Modules: :mod:`._common` (tables, readers), :mod:`.homogeneous` (vectors, 4x4 basics),
:mod:`.quaternions`, :mod:`.rotations`, :mod:`.geometry` (reflection, scale, projection,
clip, shear), :mod:`.decomposition`, :mod:`.arcball`.
"""

import math
import numpy

from ._common import ROTATION_IDENTITY, SHEAR_IDENTITY, TRANSLATION_IDENTITY, ZOOM_IDENTITY
# tf's underscore names, imported by name (``import *`` leaves them out, as in tf):
from ._common import _AXES2TUPLE, _EPS, _NEXT_AXIS, _TUPLE2AXES, AxesError  # noqa: F401
from .homogeneous import (
    concatenate_matrices, identity_matrix, inverse_matrix, is_same_transform, random_vector,
    translation_from_matrix, translation_matrix, unit_vector, vector_norm)
from .quaternions import _reorder_input_quaternion, _reorder_output_quaternion  # noqa: F401
from .quaternions import (
    quaternion_conjugate, quaternion_inverse, quaternion_multiply, quaternion_slerp,
    random_quaternion)
from .rotations import (
    euler_from_matrix, euler_from_quaternion, euler_matrix, quaternion_about_axis,
    quaternion_from_euler, quaternion_from_matrix, quaternion_matrix, random_rotation_matrix,
    rotation_from_matrix, rotation_matrix)
from .geometry import (
    clip_matrix, projection_from_matrix, projection_matrix, reflection_from_matrix,
    reflection_matrix, scale_from_matrix, scale_matrix, shear_from_matrix, shear_matrix)
from .decomposition import (
    compose_matrix, decompose_matrix, orthogonalization_matrix, superimposition_matrix)
from .arcball import (
    Arcball, arcball_constrain_to_axis, arcball_map_to_sphere, arcball_nearest_axis)

__all__ = [
    'math', 'numpy',
    'TRANSLATION_IDENTITY', 'ROTATION_IDENTITY', 'ZOOM_IDENTITY', 'SHEAR_IDENTITY',
    'identity_matrix', 'translation_matrix', 'translation_from_matrix', 'reflection_matrix',
    'reflection_from_matrix', 'rotation_matrix', 'rotation_from_matrix', 'scale_matrix',
    'scale_from_matrix', 'projection_matrix', 'projection_from_matrix', 'clip_matrix',
    'shear_matrix', 'shear_from_matrix', 'decompose_matrix', 'compose_matrix',
    'orthogonalization_matrix', 'superimposition_matrix', 'euler_matrix', 'euler_from_matrix',
    'euler_from_quaternion', 'quaternion_from_euler', 'quaternion_about_axis',
    'quaternion_matrix', 'quaternion_from_matrix', 'quaternion_multiply',
    'quaternion_conjugate', 'quaternion_inverse', 'quaternion_slerp', 'random_quaternion',
    'random_rotation_matrix', 'Arcball', 'arcball_map_to_sphere', 'arcball_constrain_to_axis',
    'arcball_nearest_axis', 'vector_norm', 'unit_vector', 'random_vector', 'inverse_matrix',
    'concatenate_matrices', 'is_same_transform',
]
