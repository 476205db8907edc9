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
Draw docs/sampling.png: what the three sampling modes of quat_tools.so3 produce.

Left: rotation angles of 'random' samples against the Haar density (1 - cos t) / pi, and of
'within max_angle' samples against (1 - cos t) / (m - sin m). Middle and right: where each
sample sends the x-axis, in an equal-area map of the sphere (longitude, sine of latitude), for
random and super-Fibonacci sets of the same size. Far right: each sample's geodesic distance
to its nearest neighbour in SO(3): super-Fibonacci's is nearly constant (even coverage, no
clumps or holes), random's is spread out.

Run: python docs/make_sampling_figure.py (matplotlib is a development dependency).
"""

from pathlib import Path

import matplotlib
import numpy as np

from quat_tools import so3

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

OUT = Path(__file__).resolve().parent / 'sampling.png'
HIST_COUNT = 20000
MAP_COUNT = 1500
MAX_ANGLE = 1.0


def angle_histogram(ax):
    """Histogram the rotation angles of uniform and ball samples against their densities."""
    theta = np.linspace(0.0, np.pi, 400)
    _, uniform_angles = so3.quat_to_axis_angle(so3.sample_uniform(HIST_COUNT, rng=1))
    _, near_angles = so3.quat_to_axis_angle(
        so3.sample_near([0.0, 0.0, 0.0, 1.0], MAX_ANGLE, HIST_COUNT, rng=2))
    ax.hist(uniform_angles, bins=60, range=(0, np.pi), density=True, alpha=0.55,
            label=f"'random' ({HIST_COUNT})")
    ax.plot(theta, (1 - np.cos(theta)) / np.pi, 'k', lw=1.5, label='Haar (1 - cos θ)/π')
    ax.hist(near_angles, bins=30, range=(0, MAX_ANGLE), density=True, alpha=0.55,
            color='tab:green', label=f'max_angle = {MAX_ANGLE}')
    inside = theta[theta <= MAX_ANGLE]
    ax.plot(inside, (1 - np.cos(inside)) / (MAX_ANGLE - np.sin(MAX_ANGLE)), 'k--', lw=1.5,
            label='(1 - cos θ)/(m - sin m)')
    ax.set_xlabel('rotation angle θ [rad]')
    ax.set_ylabel('density')
    ax.set_title('rotation angle of the samples')
    ax.legend(fontsize=8)


def x_axis_map(ax, quats, title):
    """Plot where each rotation sends the x-axis, on an equal-area map of the sphere."""
    x_axes = so3.quat_to_matrix(quats)[..., :, 0]
    longitude = np.arctan2(x_axes[:, 1], x_axes[:, 0])
    ax.scatter(longitude, x_axes[:, 2], s=3, color='tab:blue')
    ax.set_xlim(-np.pi, np.pi)
    ax.set_ylim(-1, 1)
    ax.set_xlabel('longitude of R x̂ [rad]')
    ax.set_ylabel('z of R x̂ (= sin latitude)')
    ax.set_title(title)
    ax.set_aspect(np.pi / 2)


def nearest_neighbour_angles(quats):
    """Return each sample's geodesic distance to its nearest other sample."""
    angles = so3.distance(quats[:, None, :], quats[None, :, :])
    np.fill_diagonal(angles, np.inf)
    return angles.min(axis=1)


def spacing_histogram(ax, sets):
    """Histogram the nearest-neighbour distances of several sample sets."""
    spacings = [(label, nearest_neighbour_angles(quats)) for label, quats in sets]
    bins = np.linspace(0.0, max(s.max() for _, s in spacings), 50)
    for label, spacing in spacings:
        ax.hist(spacing, bins=bins, alpha=0.6, label=label)
    ax.set_xlabel('distance to nearest neighbour [rad]')
    ax.set_ylabel('samples')
    ax.set_title(f'spacing in SO(3), n = {MAP_COUNT}')
    ax.legend(fontsize=8)


def main():
    """Write docs/sampling.png."""
    random_set = so3.sample_uniform(MAP_COUNT, rng=3)
    fibonacci_set = so3.sample_super_fibonacci(MAP_COUNT)
    fig, axes = plt.subplots(1, 4, figsize=(19, 4.4))
    angle_histogram(axes[0])
    x_axis_map(axes[1], random_set, f"'random', n = {MAP_COUNT}")
    x_axis_map(axes[2], fibonacci_set, f"'super_fibonacci', n = {MAP_COUNT}")
    spacing_histogram(axes[3], [("'random'", random_set), ("'super_fibonacci'", fibonacci_set)])
    fig.tight_layout()
    fig.savefig(OUT, dpi=90)
    print(f'wrote {OUT}')


if __name__ == '__main__':
    main()
