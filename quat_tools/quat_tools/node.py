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
The quat_tools node: rotation services and a latched topic of sampled orientations.

Every service is a thin adapter: message -> numpy (:mod:`quat_tools.messages`) -> math
(:mod:`quat_tools.so3`) -> message. :meth:`QuatToolsNode._serve` is the one place that turns a
``ValueError`` from validation into ``success: false`` with its message, so no handler has
error code of its own; the input helpers name the request field (and element) in every
refusal. Refusals are logged through :class:`RefusalLog` (at most one line per second, with the
count of the ones left out). Bad start-up parameters end in one FATAL line and
:class:`StartupError` (exit code 1 from :func:`main`). Conventions: quaternions ``[x, y, z, w]``,
matrices row-major, radians, output quaternions unit with w >= 0, output angles in [0, pi].
"""

from contextlib import contextmanager
from dataclasses import dataclass
import gc
import math
import os
import reprlib
import signal
import sys
import threading
import time

import numpy as np
import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from geometry_msgs.msg import PoseArray
from quat_tools_interfaces.msg import QuaternionArray
from rcl_interfaces.msg import (
    FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult)

from quat_tools import messages, so3
from quat_tools.publication import SetPublisher
from quat_tools.services import (
    QOS_OVERRIDE_CHOICES, QOS_OVERRIDES, QUATERNIONS_QOS, QUATERNIONS_TOPIC, SAMPLES_QOS,
    SAMPLES_TOPIC, SERVICE_TYPES)

SAMPLING_METHODS = ('random', 'super_fibonacci')
MAX_SAMPLE_COUNT_LIMIT = 1_000_000
MAX_COMPACT_COUNT_LIMIT = 10_000_000
# Shortest time between two warnings that publish_period is shorter than a set's build (s).
SLOW_SET_WARNING_PERIOD = 5.0
# Quaternions shorter than this are refused as zero: their direction is noise, not intent.
ZERO_NORM = 1e-12
# Refused requests are logged at most once per this many seconds (with a count of the rest).
REFUSAL_LOG_PERIOD = 1.0
# Longest time the spin loop blocks in one wait (seconds).
SPIN_TIMEOUT = 0.1
QUATERNION_COMPONENTS = ('x', 'y', 'z', 'w')
VECTOR_COMPONENTS = ('x', 'y', 'z')
TYPE_NAMES = {bool: 'a boolean', int: 'an integer', float: 'a double', str: 'a string'}


def _integer(description, low, high):
    return ParameterDescriptor(description=description, integer_range=[
        IntegerRange(from_value=low, to_value=high, step=1)])


def _floating(description, low, high):
    return ParameterDescriptor(description=description, floating_point_range=[
        FloatingPointRange(from_value=low, to_value=high, step=0.0)])


# name -> (default, descriptor). config/quat_tools.yaml holds the same defaults for users.
PARAMETERS = {
    'frame_id': ('map', ParameterDescriptor(
        description='header.frame_id of every PoseArray (non-empty)')),
    'sample_count': (1000, _integer(
        'Orientations in the start-up and periodic PoseArray (<= max_sample_count)',
        1, MAX_SAMPLE_COUNT_LIMIT)),
    'sampling_method': ('random', ParameterDescriptor(
        description="Method of the start-up and periodic PoseArray: 'random' or "
                    "'super_fibonacci'")),
    'seed': (-1, ParameterDescriptor(
        description='>= 0 seeds the random stream of the topic; < 0 uses fresh entropy')),
    'publish_period': (0.0, _floating(
        'Seconds between fresh PoseArray publications; 0 = only at start-up and on request',
        0.0, 86400.0)),
    'max_sample_count': (100_000, _integer(
        'Largest count of a SampleOrientations request, sample_count, and any list in a '
        'request', 1, MAX_SAMPLE_COUNT_LIMIT)),
    'max_compact_count': (1_000_000, _integer(
        'Largest number of orientations in a compact (QuaternionArray) request or response',
        1, MAX_COMPACT_COUNT_LIMIT)),
    'matrix_tolerance': (1e-3, _floating(
        'Largest |R^T R - I| entry accepted from an input matrix unless project_to_nearest',
        0.0, 1.0)),
    'quaternion_norm_tolerance': (1e-6, _floating(
        'An input quaternion whose norm is off 1 by more than this is noted as normalized',
        0.0, 1.0)),
}


@dataclass(frozen=True)
class Settings:
    """The node's parameter values, read once per change instead of once per request."""

    frame_id: str
    sample_count: int
    sampling_method: str
    seed: int
    publish_period: float
    max_sample_count: int
    max_compact_count: int
    matrix_tolerance: float
    quaternion_norm_tolerance: float

    def problems(self):
        """Return what is wrong with these values, or an empty list."""
        found = []
        if not self.frame_id:
            found.append("frame_id '' must not be empty")
        if self.sampling_method not in SAMPLING_METHODS:
            found.append(f'sampling_method {self.sampling_method!r} is not one of '
                         f'{", ".join(SAMPLING_METHODS)}')
        if self.sample_count > self.max_sample_count:
            found.append(f'sample_count {self.sample_count} exceeds max_sample_count '
                         f'{self.max_sample_count}')
        return found


def _number(value):
    return f'{value:g}' if isinstance(value, float) else str(value)


def _allowed(default, descriptor):
    """Say what a parameter accepts: its default's type and its descriptor's range."""
    kind = TYPE_NAMES[type(default)]
    for limits in (*descriptor.integer_range, *descriptor.floating_point_range):
        return f'{kind} in {_number(limits.from_value)} .. {_number(limits.to_value)}'
    return kind


def _refused_start_up_value(name, given, default, descriptor):
    """Describe a refused start-up value: the value, its type if wrong, what is allowed."""
    text = f'{name} {given!r}'
    if type(given) is not type(default):
        text += f' ({TYPE_NAMES.get(type(given), "an array")})'
    text += f' is not {_allowed(default, descriptor)}'
    if isinstance(default, float) and type(given) is int:
        text += f' (write {float(given)!r})'
    return text


class StartupError(Exception):
    """The node cannot start with its parameters; the message names every bad one, on one line."""


class RefusalLog:
    """
    Log refused requests at most once per ``period`` seconds without losing count of the rest.

    A line ends with ``(and N more refusals in the last T s)`` when N refusals since the
    previous line were left out. :meth:`flush` logs the latest left-out refusal once the period
    has passed, so the tail of a burst is counted too: the lines plus their N always add up to
    every refusal. ``on_left_out()`` is called when a refusal is left out after none were: the
    node starts a one-period timer there that calls :meth:`flush` (no timer runs while idle).
    """

    def __init__(self, logger, period, clock=time.monotonic, on_left_out=None):
        """Write to ``logger`` (its ``warn``) at most once per ``period`` s of ``clock()``."""
        self._logger, self._period, self._clock = logger, period, clock
        self._on_left_out = on_left_out
        self._lock = threading.Lock()
        self._last_line = -math.inf
        self._left_out = 0
        self._latest = None  # the latest refusal that was left out

    def refused(self, text):
        """Log ``text`` now, or count it if a line was written less than a period ago."""
        with self._lock:
            now = self._clock()
            if now - self._last_line >= self._period:
                self._write(text, self._left_out, now)
                return
            self._left_out += 1
            self._latest = text
            if self._left_out == 1 and self._on_left_out is not None:
                self._on_left_out()

    def flush(self):
        """Log the latest left-out refusal if the period has passed; True if none is left."""
        with self._lock:
            now = self._clock()
            if self._left_out and now - self._last_line >= self._period:
                self._write(self._latest, self._left_out - 1, now)
            return self._left_out == 0

    def _write(self, text, more, now):
        if more:
            text += f' (and {more} more refusals in the last {now - self._last_line:.1f} s)'
        self._logger.warn(text)
        self._last_line, self._left_out, self._latest = now, 0, None


def _check_finite(values, field, components=None):
    """
    Refuse NaN and inf in a request field, naming the first bad element and its value.

    ``values`` has the field's shape: () for a number, (k,) for a message or an array field,
    (n, k) for a list of messages; ``components`` names the k members of a message (x, y, ...).
    """
    if type(values) is float and math.isfinite(values):
        return
    values = np.asarray(values, dtype=float)
    bad = ~np.isfinite(values)
    if not bad.any():
        return
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    value = float(values[index])
    if components is None:
        name = field + ''.join(f'[{i}]' for i in index)
        raise ValueError(f'`{name}` is {value!r}; give finite numbers')
    name = field + ''.join(f'[{i}]' for i in index[:-1])
    raise ValueError(f'`{name}` has {components[index[-1]]} = {value!r}; give finite numbers')


@contextmanager
def _as_fields(**fields):
    """Let a ``so3`` ValueError name request fields instead of arguments (``R='matrix'``)."""
    try:
        yield
    except ValueError as error:
        text = str(error)
        for argument, field in fields.items():
            text = text.replace(f'`{argument}`', f'`{field}`')
        raise ValueError(text) from None


class QuatToolsNode(Node):
    """Serve rotation conversions and publish sampled orientations (see the README)."""

    def __init__(self, **kwargs):
        super().__init__('quat_tools', **kwargs)
        problems = [problem for name, (default, descriptor) in PARAMETERS.items()
                    if (problem := self._declare(name, default, descriptor))]
        self.settings = self._read_settings({})
        problems += self.settings.problems()
        self._samples_publisher = self._latched_publisher(
            PoseArray, SAMPLES_TOPIC, SAMPLES_QOS, problems)
        self._quaternions_publisher = self._latched_publisher(
            QuaternionArray, QUATERNIONS_TOPIC, QUATERNIONS_QOS, problems)
        if problems:
            message = 'invalid parameters, not starting: ' + '; '.join(problems)
            self.get_logger().fatal(message)
            raise StartupError(message)
        self._rng = np.random.default_rng(self._seed_or_none(self.settings.seed))
        self._publish_timer = None
        self._slow_set_warned_at = -math.inf
        self._refusal_timer = self.create_timer(
            REFUSAL_LOG_PERIOD, self._flush_refusals, autostart=False)
        self._refusals = RefusalLog(self.get_logger(), REFUSAL_LOG_PERIOD,
                                    on_left_out=self._refusal_timer.reset)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)

        self._sets = SetPublisher(self._samples_publisher, self._quaternions_publisher,
                                  self._configured_set, self.get_logger().error)
        # The handler of service `name` is the method `_name`.
        for name, srv_type in SERVICE_TYPES.items():
            self.create_service(
                srv_type, '~/' + name, self._serve(name, srv_type, getattr(self, '_' + name)))

        self._sets.publish(*self._configured_set())
        self._restart_timer()
        self.get_logger().info(
            f'offering {len(SERVICE_TYPES)} services under {self.get_fully_qualified_name()}/'
            f' ({", ".join(SERVICE_TYPES)}); publishing {self._samples_publisher.topic_name} '
            f'and {self._quaternions_publisher.topic_name} (latched); parameters: '
            f'{self._describe_settings()}')

    def destroy_node(self):
        """Stop the publication worker, then destroy the node."""
        self._sets.close()
        return super().destroy_node()

    # ---------------------------------------------------------------- the one request wrapper

    def _serve(self, name, srv_type, handler):
        """
        Wrap ``handler(request, response, notes)`` into a service callback.

        ``ValueError`` means bad input: the client gets ``success: false`` with the message,
        a throttled warning is logged, and the node keeps serving. ``notes`` collects remarks
        for successful answers (e.g. normalized input).
        """
        logger = self.get_logger()

        def callback(request, response):
            notes = []
            try:
                handler(request, response, notes)
            except ValueError as error:
                return self._reject(srv_type, name, str(error))
            except Exception as error:  # noqa: B902 - a bug must not take the node down
                logger.error(f'{name}: internal error {error!r}')
                return self._reject(srv_type, name, f'internal error: {error!r}')
            response.success = True
            response.message = '; '.join(notes)
            logger.debug(f'{name}: ok {response.message}')
            return response

        return callback

    def _reject(self, srv_type, name, reason):
        self._refusals.refused(f'{name}: rejected: {reason}')
        return srv_type.Response(success=False, message=reason)

    def _flush_refusals(self):
        if self._refusals.flush():
            self._refusal_timer.cancel()

    # ---------------------------------------------------------------- start-up

    def _declare(self, name, default, descriptor):
        """Declare a parameter; return what is wrong with its start-up value, or None."""
        try:
            self.declare_parameter(name, default, descriptor)
            return None
        except ParameterException:  # a --params-file / -p value of the wrong type or range
            pass
        # rclpy keeps those values in _parameter_overrides (there is no public getter). Declare
        # the default instead, so that the other parameters are still checked.
        given = self._parameter_overrides[name].value
        self.declare_parameter(name, default, descriptor, ignore_override=True)
        return _refused_start_up_value(name, given, default, descriptor)

    def _latched_publisher(self, msg_type, topic, qos, problems):
        """
        Return a publisher of ``~/topic`` with ``qos``, overridable by parameters.

        The overrides are read-only parameters ``qos_overrides.<topic>.publisher.<policy>``
        (rclpy's QoSOverridingOptions); a bad one is added to ``problems``.
        """
        try:
            return self.create_publisher(
                msg_type, '~/' + topic, qos, qos_overriding_options=QOS_OVERRIDES)
        except (ParameterException, RuntimeError) as error:
            problems.append(f'qos_overrides.{self.resolve_topic_name("~/" + topic)}: {error} '
                            f'(allowed: {QOS_OVERRIDE_CHOICES})')
            return None

    # ---------------------------------------------------------------- validated inputs

    def _quaternion(self, msg, field, notes):
        """Return the unit quaternion of a message field, noting a normalization."""
        unit, norm = self._normalized(messages.quat_tuple_from_msg(msg), field)
        if abs(norm - 1.0) > self.settings.quaternion_norm_tolerance:
            notes.append(f'`{field}` had norm {norm:.9g}; normalized')
        return unit

    def _orientations(self, request, list_field, array_field, notes, unit=True):
        """
        Return the unit quaternions of a list field or of its compact alternative, (n, 4).

        The list (``geometry_msgs/Quaternion[]``, at most max_sample_count) and the
        ``QuaternionArray`` (at most max_compact_count) are alternatives: giving both is refused.
        With ``unit=False`` the rows are validated and noted the same way but returned as given,
        for so3 functions that normalize them anyway.
        """
        listed, packed = getattr(request, list_field), getattr(request, array_field).xyzw
        if len(packed) and len(listed):
            raise ValueError(f'give `{list_field}` ({len(listed)} orientations) or '
                             f'`{array_field}` ({len(packed)} values), not both')
        if not len(packed):
            self._check_length(list_field, len(listed))
            return self._unit_rows(messages.quats_from_msgs(listed), list_field, notes,
                                   unit=unit)
        if len(packed) % 4:
            raise ValueError(f'`{array_field}.xyzw` has {len(packed)} values, not a multiple '
                             f'of 4 (rows x, y, z, w); {len(packed) % 4} left over')
        self._check_length(array_field, len(packed) // 4, 'max_compact_count')
        return self._unit_rows(messages.quats_from_array_msg(getattr(request, array_field)),
                               array_field, notes, packed=True, unit=unit)

    def _unit_rows(self, quats, field, notes, packed=False, unit=True):
        """Return the rows (n, 4) normalized (or as given), noting those that were not unit."""
        if unit:
            quats, norm = self._normalized(quats, field, packed)
        else:
            norm = self._row_norms(quats, field, packed)
        off = np.abs(norm - 1.0) > self.settings.quaternion_norm_tolerance
        if off.any():
            notes.append(f'{np.count_nonzero(off)} of {len(quats)} `{field}` were not unit '
                         f'(norms {norm.min():.9g} .. {norm.max():.9g}); normalized')
        return quats

    def _row_norms(self, quats, field, packed=False):
        """
        Return the norms of rows (n, 4), refusing the rows :meth:`_normalized` refuses.

        The plain ``sqrt(sum of squares)`` (what so3 computes for finite, not extreme rows) in
        one pass, without the unit rows; anything else (non-finite, zero, extreme magnitudes)
        goes through :meth:`_normalized` for its checks and messages.
        """
        norm = np.sqrt(np.einsum('ij,ij->i', quats, quats))
        if norm.min() >= ZERO_NORM and norm.max() < math.inf:  # False for NaN
            return norm
        return self._normalized(quats, field, packed)[1]

    @staticmethod
    def _normalized(quats, field, packed=False):
        """
        Return (unit quaternions, norms); refuse non-finite and zero (norm < ZERO_NORM) ones.

        A refusal names the element: `quaternion` has x = nan, `orientations[3]` is a zero
        quaternion; with ``packed`` (rows of a QuaternionArray) `field.xyzw[13]` is nan,
        `field.xyzw[12:16]` is a zero quaternion.
        """
        if type(quats) is tuple:
            # One message's (x, y, z, w): finite and not zero (a finite sum of squares of at
            # least ZERO_NORM^2, NaN fails it) is the common case, checked without arrays.
            # Anything else gets the checks below and their messages.
            norm2 = sum(v * v for v in quats)
            if ZERO_NORM ** 2 <= norm2 < math.inf:
                return so3.normalize(quats, return_norm=True)
        values = np.asarray(quats, dtype=float)
        if packed:  # the rows of a QuaternionArray: name the values of its flat `xyzw`
            _check_finite(values.reshape(-1), field + '.xyzw')
        else:
            _check_finite(values, field, QUATERNION_COMPONENTS)
        with np.errstate(over='ignore', under='ignore'):  # huge: not zero; tiny: zero anyway
            zero = np.sum(values * values, axis=-1) < ZERO_NORM ** 2
        if zero.any():
            index = tuple(int(i) for i in np.argwhere(zero)[0])
            if packed:
                name = f'{field}.xyzw[{4 * index[0]}:{4 * index[0] + 4}]'
            else:
                name = field + ''.join(f'[{i}]' for i in index)
            raise ValueError(f'`{name}` is a zero quaternion: norm '
                             f'{float(np.linalg.norm(values[index])):.3g} < {ZERO_NORM:g}')
        return so3.normalize(quats, return_norm=True)

    def _check_length(self, field, length, limit='max_sample_count'):
        if length == 0:
            raise ValueError(f'`{field}` is empty; give at least one orientation')
        if length > getattr(self.settings, limit):
            raise ValueError(f'`{field}` has {length} elements, more than {limit} '
                             f'{getattr(self.settings, limit)}')

    def _matrix(self, request, response, notes):
        """Return the quaternion of a request's matrix, filling orthogonality_error."""
        _check_finite(request.matrix, 'matrix')
        with _as_fields(R='matrix'):
            quat, error = so3.matrix_to_quat(
                messages.matrix_from_msg(request.matrix),
                tolerance=self.settings.matrix_tolerance,
                project=request.project_to_nearest, return_error=True)
        response.orthogonality_error = float(error)
        if error > self.settings.matrix_tolerance:
            notes.append(f'orthogonality error {float(error):.3g} > matrix_tolerance '
                         f'{self.settings.matrix_tolerance:g}; used the nearest rotation')
        return quat

    @staticmethod
    def _axis_angle(request):
        axis, angle = messages.vector_from_msg(request.axis), request.angle
        _check_finite(axis, 'axis', VECTOR_COMPONENTS)
        _check_finite(angle, 'angle')
        return so3.axis_angle_to_quat(axis, angle)  # its arguments are named as the fields

    @staticmethod
    def _axes(request):
        axes = request.axes or 'sxyz'
        if axes not in so3.EULER_AXES:
            raise ValueError(f'`axes` {reprlib.repr(axes)} is unknown; use one of '
                             f'{", ".join(so3.EULER_AXES)} (empty = sxyz)')
        return axes

    # ---------------------------------------------------------------- handlers

    def _quaternion_to_matrix(self, request, response, notes):
        quat = self._quaternion(request.quaternion, 'quaternion', notes)
        response.matrix = messages.matrix_to_msg(so3.quat_to_matrix(quat))

    def _matrix_to_quaternion(self, request, response, notes):
        response.quaternion = messages.quat_to_msg(self._matrix(request, response, notes))

    def _quaternion_to_axis_angle(self, request, response, notes):
        quat = self._quaternion(request.quaternion, 'quaternion', notes)
        self._fill_axis_angle(response, quat)

    def _matrix_to_axis_angle(self, request, response, notes):
        self._fill_axis_angle(response, self._matrix(request, response, notes))

    @staticmethod
    def _fill_axis_angle(response, quat):
        axis, angle = so3.quat_to_axis_angle(quat)
        response.axis = messages.vector_to_msg(axis)
        response.angle = float(angle)

    def _axis_angle_to_quaternion(self, request, response, notes):
        response.quaternion = messages.quat_to_msg(self._axis_angle(request))

    def _axis_angle_to_matrix(self, request, response, notes):
        response.matrix = messages.matrix_to_msg(so3.quat_to_matrix(self._axis_angle(request)))

    def _quaternion_to_euler(self, request, response, notes):
        quat = self._quaternion(request.quaternion, 'quaternion', notes)
        angles, gimbal_lock = so3.quat_to_euler(
            quat, self._axes(request), return_gimbal_lock=True)
        response.angles = angles
        response.gimbal_lock = bool(gimbal_lock)
        if response.gimbal_lock:
            notes.append('gimbal lock: only the sum/difference of the first and third angles '
                         'is defined; the third was set to 0')

    def _euler_to_quaternion(self, request, response, notes):
        angles = np.asarray(request.angles, dtype=float)
        _check_finite(angles, 'angles')
        response.quaternion = messages.quat_to_msg(so3.euler_to_quat(angles, self._axes(request)))

    def _compose_orientations(self, request, response, notes):
        quats = self._orientations(request, 'orientations', 'orientations_array', notes,
                                   unit=False)  # so3 normalizes them
        response.orientation = messages.quat_to_msg(so3.compose(quats))

    def _orientation_distance(self, request, response, notes):
        a = self._quaternion(request.a, 'a', notes)
        b = self._quaternion(request.b, 'b', notes)
        response.angle = float(so3.distance(a, b))

    def _sample_orientations(self, request, response, notes):
        method = request.method or 'random'
        if method not in SAMPLING_METHODS:
            raise ValueError(f'`method` {reprlib.repr(method)} is unknown; use one of '
                             f'{", ".join(SAMPLING_METHODS)} (empty = random)')
        limit = self._count_limit(request.compact)
        self._check_count('count', request.count, limit)
        max_angle = request.max_angle
        if not 0.0 <= max_angle <= math.pi:  # also refuses NaN
            raise ValueError(f'`max_angle` must be in [0, pi], got {max_angle!r}')
        if max_angle > 0.0 and method != 'random':
            raise ValueError(f'`max_angle` {max_angle!r} needs method random, got {method!r}')
        center = None
        if max_angle > 0.0:
            center = self._quaternion(request.center, 'center', notes)
        rng = np.random.default_rng(self._seed_or_none(request.seed))
        quats = self._sample(request.count, method, rng, center, max_angle)
        frame_id, stamp = self.settings.frame_id, self.get_clock().now().to_msg()
        if request.compact:
            response.quaternions = messages.quats_to_array_msg(quats, frame_id, stamp)
        else:
            response.poses = messages.quats_to_pose_array(quats, frame_id, stamp)
        if request.publish:
            self._sets.publish(quats, frame_id, stamp, poses=not request.compact,
                               quaternions=request.compact)

    def _interpolate_orientations(self, request, response, notes):
        a = self._quaternion(request.a, 'a', notes)
        b = self._quaternion(request.b, 'b', notes)
        steps, max_step = request.steps, request.max_step_angle
        limit = self._count_limit(request.compact)
        if steps > 0 and max_step != 0.0:
            raise ValueError(f'give `steps` ({steps}) or `max_step_angle` ({max_step!r}), '
                             'not both')
        if steps > 0:
            self._check_count('steps', steps + 1, limit)
            path = so3.interpolate(a, b, n=steps + 1)
        else:
            if not max_step > 0.0 or not math.isfinite(max_step):
                raise ValueError('give `steps` > 0 or a finite `max_step_angle` > 0, got steps '
                                 f'{steps} and max_step_angle {max_step!r}')
            steps_needed = float(so3.distance(a, b)) / max_step  # inf for a subnormal step
            if steps_needed > getattr(self.settings, limit):
                raise ValueError(f'`max_step_angle` {max_step!r} needs {steps_needed:.3g} steps, '
                                 f'more than {limit} {getattr(self.settings, limit)}')
            self._check_count('steps', math.ceil(steps_needed) + 1, limit)
            with _as_fields(max_step='max_step_angle'):
                path = so3.interpolate(a, b, max_step=max_step)
        if request.compact:
            response.orientations_array = messages.quats_to_array_msg(
                path, self.settings.frame_id, self.get_clock().now().to_msg())
        else:
            response.orientations = messages.quats_to_msgs(path)

    def _average_orientations(self, request, response, notes):
        quats = self._orientations(request, 'orientations', 'orientations_array', notes,
                                   unit=False)  # so3 normalizes them
        weights = None
        if len(request.weights):
            weights = np.asarray(request.weights, dtype=float)
            _check_finite(weights, 'weights')
        with _as_fields(qs='orientations'):
            response.orientation = messages.quat_to_msg(so3.average(quats, weights))

    def _nearest_orientation(self, request, response, notes):
        query = self._quaternion(request.query, 'query', notes)
        # so3.nearest normalizes the candidates itself (by row blocks): validated only here.
        candidates = self._orientations(request, 'candidates', 'candidates_array', notes,
                                        unit=False)
        index, angle, angles = so3.nearest(query, candidates)
        response.index, response.angle = int(index), float(angle)
        messages.set_float64_field(response, 'angles', messages.float64_field(angles))

    # ---------------------------------------------------------------- sampling and the topic

    @staticmethod
    def _count_limit(compact):
        """Return the name of the parameter that limits a response's length."""
        return 'max_compact_count' if compact else 'max_sample_count'

    def _check_count(self, field, count, limit='max_sample_count'):
        if count < 1 or count > getattr(self.settings, limit):
            raise ValueError(f'`{field}` must be in 1 .. {limit} '
                             f'{getattr(self.settings, limit)}, got {count}')

    @staticmethod
    def _sample(count, method, rng, center=None, max_angle=0.0):
        if method == 'super_fibonacci':
            return so3.sample_super_fibonacci(count)
        if max_angle > 0.0:
            return so3.sample_near(center, max_angle, count, rng)
        return so3.sample_uniform(count, rng)

    @staticmethod
    def _seed_or_none(seed):
        return seed if seed >= 0 else None

    def _configured_set(self):
        """Return a fresh draw of sample_count orientations, frame_id and stamp (the topics')."""
        settings = self.settings
        quats = self._sample(settings.sample_count, settings.sampling_method, self._rng)
        return quats, settings.frame_id, self.get_clock().now().to_msg()

    def _on_publish_tick(self):
        """Wake the publication worker; warn when it is still busy with the previous set."""
        now = time.monotonic()
        if (not self._sets.request_set()
                and now - self._slow_set_warned_at >= SLOW_SET_WARNING_PERIOD):
            self._slow_set_warned_at = now  # the first at once, then one per period
            self.get_logger().warn(
                f'publish_period {self.settings.publish_period:g} s is shorter than building '
                f'and publishing a set of sample_count {self.settings.sample_count} takes '
                f'({self._sets.busy_seconds():.3f} s so far): skipped '
                f'{self._sets.skipped_ticks} ticks since start-up')

    def _restart_timer(self):
        if self._publish_timer is not None:
            self.destroy_timer(self._publish_timer)
            self._publish_timer = None
        if self.settings.publish_period > 0.0:
            self._publish_timer = self.create_timer(
                self.settings.publish_period, self._on_publish_tick)

    # ---------------------------------------------------------------- parameters

    def _read_settings(self, overrides):
        values = {name: self.get_parameter(name).value for name in PARAMETERS}
        values.update(overrides)
        return Settings(**values)

    def _validate_parameters(self, parameters):
        changed = {p.name: p.value for p in parameters if p.name in PARAMETERS}
        problems = self._read_settings(changed).problems()
        return SetParametersResult(successful=not problems, reason='; '.join(problems))

    def _apply_parameters(self, parameters):
        if not any(p.name in PARAMETERS for p in parameters):
            return
        old = self.settings
        self.settings = self._read_settings({})
        if self.settings.seed != old.seed:
            self._rng = np.random.default_rng(self._seed_or_none(self.settings.seed))
        if self.settings.publish_period != old.publish_period:
            self._restart_timer()
        self.get_logger().info(f'parameters now: {self._describe_settings()}')

    def _describe_settings(self):
        return ', '.join(f'{k}={v!r}' for k, v in vars(self.settings).items())


class _StopSignals:
    """
    SIGINT and SIGTERM as a stop flag plus an immediate wake-up of the executor.

    Python runs signal handlers only in the main thread and only between bytecodes, so a main
    thread blocked in ``rcl_wait`` would not see a signal before its wait ends. Instead the
    interpreter's C-level handler writes each signal to a pipe (``signal.set_wakeup_fd``); a
    watcher thread waiting on that pipe sets the flag and triggers a guard condition of the
    node, which wakes the executor at once.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self):
        """Install the handlers and start the watcher (call from the main thread)."""
        self.stop = threading.Event()
        self._guard = None
        self._lock = threading.Lock()
        self._read_fd, write_fd = os.pipe()
        os.set_blocking(write_fd, False)
        self._write_fd = write_fd
        for stop_signal in self.SIGNALS:
            signal.signal(stop_signal, lambda *_: None)  # the pipe carries the signal
        signal.set_wakeup_fd(write_fd, warn_on_full_buffer=False)
        threading.Thread(target=self._watch, name='stop_signals', daemon=True).start()

    def _watch(self):
        while True:
            data = os.read(self._read_fd, 64)
            if not data or any(byte in self.SIGNALS for byte in data):
                break
        self.stop.set()
        self._wake()

    def attach(self, node):
        """Create the guard condition on `node` that wakes its executor on a stop signal."""
        with self._lock:
            self._guard = node.create_guard_condition(lambda: None)
        if self.stop.is_set():
            self._wake()

    def detach(self):
        """Stop waking the node (before it is destroyed with its guard condition)."""
        with self._lock:
            self._guard = None

    def _wake(self):
        with self._lock:
            if self._guard is not None:
                self._guard.trigger()


def spin_node(make_node, args=None):
    """
    Create the node ``make_node()`` and spin it until SIGINT, SIGTERM or external shutdown.

    rclpy 7.1's own SIGTERM handling was seen to miss a signal now and then (the process kept
    spinning), so the node handles the signals itself (:class:`_StopSignals`). Return the exit
    code: 0 after a stop, 1 if the node raised :class:`StartupError` (it has logged why).
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    signals = _StopSignals()
    node = None
    executor = SingleThreadedExecutor()
    try:
        node = make_node()
        signals.attach(node)
        executor.add_node(node)
        # Move everything start-up made (modules, types, the node) out of the collector's
        # generations: each collection then scans only what requests left behind.
        gc.freeze()
        while not signals.stop.is_set() and rclpy.ok():
            # Never block without a timeout: with spin_once() alone (rclpy 7.1) a service was
            # seen to stop answering for more than 40 s after a client died with large answers
            # pending (test_killed_client_leaves_node_serving, 1 run in 2); with the timeout,
            # 3 runs of 3 passed. The timeout costs a fresh rcl timer per wake-up (~10 us).
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except ExternalShutdownException:
        pass
    except StartupError:
        return 1
    finally:
        signals.detach()
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(args=None):
    """Run the quat_tools node (``ros2 run quat_tools quat_tools_node``); return the exit code."""
    return spin_node(QuatToolsNode, args)


if __name__ == '__main__':
    sys.exit(main())
