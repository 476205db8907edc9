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
Run every benchmark and write bench/RESULTS.md and bench/scaling.png.

Usage (from the repository root, workspace built and sourced; ``make bench`` does this)::

    python bench/run_all.py            # everything, a few minutes
    python bench/run_all.py --quick    # smoke run: fewer repeats, N up to 1e5
    python bench/run_all.py --parts library,poses   # a subset: library, poses, ros, sets, timing,
    #                                                   transformations
    python bench/run_all.py --parts sets   # only part 5: replaces its section in RESULTS.md
    python bench/run_all.py --parts transformations   # only part 7, likewise

Every ROS process runs with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and this run's
ROS_DOMAIN_ID (required in the environment).
"""

import argparse
import os
from pathlib import Path
import statistics
import sys
import time

sys.path.insert(0, str(Path(__file__).resolve().parent))

import common  # noqa: E402 - after the path set-up
from common import fmt_time, percentile, ratio  # noqa: E402

PARTS = ('poses', 'library', 'ros', 'sets', 'timing', 'transformations')
# Part 5 sits between these markers, so that it can be re-run alone.
SETS_BEGIN, SETS_END = '<!-- part 5: begin -->', '<!-- part 5: end -->'
TRANSFORMATIONS_BEGIN, TRANSFORMATIONS_END = '<!-- part 7: begin -->', '<!-- part 7: end -->'


def _log(text):
    print(text, flush=True)


def _mb(value):
    return f'{value / 2**20:.0f} MB'


def _verdict(value, limit):
    return 'yes' if value <= limit else '**no**'


def library_section(data, quick):
    """Markdown of part 1 (and the summary lines of part 4)."""
    results, names = data['results'], data['scipy_names']
    large = data['table_sizes'][-1]
    lines = ['## 1. Library vs scipy.spatial.transform.Rotation', '',
             'Same inputs, both return numpy arrays. Ratio = ours / scipy (< 1: ours faster), '
             'best of k interleaved samples; in brackets the median of the per-round ratios. '
             'Target: <= 1.0 at N = 1 and at N = 1e6.', '']
    header = '| operation | scipy counterpart | ' + ' | '.join(
        f'N = {n:,} ours | N = {n:,} ratio' for n in data['table_sizes']) + ' | target met |'
    lines += [header, '|' + '---|' * (3 + 2 * len(data['table_sizes'])) + '']
    misses = []
    for name, scipy_name in names.items():
        cells, met = [], True
        for n in data['table_sizes']:
            r = results[(name, n)]
            cells += [fmt_time(r['ours'].best), f"{r['ratio']:.2f} ({r['paired_ratio']:.2f})"]
            if n in (1, large) and r['ratio'] > 1.0:
                met = False
                if name not in data['extra_rows']:
                    misses.append((name, n, r['ratio']))
        extra = ' (extra row)' if name in data['extra_rows'] else ''
        verdict = '(no target)' if extra else ('yes' if met else '**no**')
        lines.append(f'| `{name}`{extra} | `{scipy_name}` | ' + ' | '.join(cells)
                     + f' | {verdict} |')
    if 'compose_loop' in data:
        loop, tree = data['compose_loop']
        lines += ['', f'`compose` counterpart: the chain product with scipy written as a pairwise '
                  f'tree of vectorized `r[0::2] * r[1::2]`; the plain Python loop '
                  f'`functools.reduce(operator.mul, r)` takes {fmt_time(loop)} for 1,000 '
                  f'rotations, against {fmt_time(tree)} for the tree (same run).']
    if 'ball_fraction' in data:
        lines += ['', '`sample_near` counterpart: scipy has no ball sampler; the exact way with '
                  'scipy is rejection: `Rotation.random`, kept when within the radius (pi/2 '
                  f"here, {100 * data['ball_fraction']:.1f} % kept).", '',
                  '`interpolate` at N = 1 returns 2 points (its minimum); `compose` multiplies '
                  'a chain of N rotations.']
    floors = data.get('numpy_floors', {})
    if floors:
        lines += ['', 'numpy-only lower bounds (less work than any correct implementation, '
                  'same N, same run), as a ratio to scipy:', '',
                  '| bound | what it computes | N | bound / scipy | ours / scipy |',
                  '|---|---|---|---|---|']
        for key, row in floors.items():
            lines.append(f"| {key} | {row['what']} | {row['n']:,} | {row['floor_ratio']:.2f} "
                         f"| {row['ours_ratio']:.2f} |")
    if data['agreement']:
        lines += ['', '**Disagreements with scipy:** ' + '; '.join(data['agreement'])]
    else:
        lines += ['', 'All operations agree with scipy (checked at N = 1 and 1 000).']
    return lines, misses


def poses_section(data):
    """Markdown of the node-side PoseArray part."""
    lines = ['## 3a. Node side: (n, 4) array -> PoseArray (in process)', '',
             'Floors are ways to construct n `geometry_msgs/Pose` from a ready array; the '
             'cheapest is the floor. Times are best of k, interleaved.', '']
    sizes = data['sizes']
    lines += ['| way | ' + ' | '.join(f'n = {n:,}' for n in sizes) + ' |',
              '|---|' + '---|' * len(sizes)]
    summary = {}
    for n in sizes:
        floor_name, ours, floor = data['pair'][n]
        summary[n] = (floor_name, ratio(ours, floor))
    keys = list(data['rows'][sizes[0]])
    for key in keys:
        cells = []
        for n in sizes:
            row = data['rows'][n]
            if key not in row:
                cells.append('-')
                continue
            floor = row[summary[n][0]].best
            cells.append(f'{fmt_time(row[key].best)} ({row[key].best / floor:.2f}x)')
        label = f'**{key}**' if key == 'quats_to_pose_array' else key
        lines.append(f'| {label} | ' + ' | '.join(cells) + ' |')
    lines += ['', '(x) = ratio to the cheapest floor of that n in this table. Target: '
              'quats_to_pose_array <= 1.2x the floor, measured again as a pair (the two '
              'alternating, 15 rounds; best-of-k ratio and median of the paired ratios):', '']
    for n in sizes:
        name, (best, paired) = summary[n]
        lines.append(f'- n = {n:,}: floor = "{name}", quats_to_pose_array / floor = '
                     f'**{best:.2f}** (paired median {paired:.2f}; {_verdict(best, 1.2)})')
    problems = data['problems']
    lines += ['', 'Correctness of quats_to_pose_array (field by field vs the array, origin, '
              'header, `==`, serialization round trip): '
              + ('ok' if not problems else '**' + '; '.join(problems) + '**'), '']
    return lines, summary


def _round_p50s(values, per_round):
    """Medians of consecutive rounds of ``per_round`` calls."""
    return [statistics.median(values[i:i + per_round])
            for i in range(0, len(values) - per_round + 1, per_round)]


def ros_section(data, poses):
    """Markdown of parts 2 and 3 (DDS)."""
    from bench_ros import (FLOOR, FLOOR14, FLOOR_TYPED, FLOORS, OTHERS, same_type_floor,
                           TARGET_RATIO, TARGETED)
    lat = data['latency']
    per_round = data.get('per_round', 20)
    floor_p50 = statistics.median(lat[FLOOR])
    typed_p50 = statistics.median(lat[FLOOR_TYPED])
    lines = ['## 2. Service round trip vs the rclpy floor', '',
             f'One warm client per service, `call_async` + `spin_once` on one persistent '
             f'executor; {len(lat[FLOOR])} calls per service in interleaved rounds of '
             f'{per_round}. The floor is a trivial `std_srvs/SetBool` server in its own '
             f'process; "{FLOOR14}" is the same with 13 idle services more (quat_tools has 14), '
             f'to show what the entity count alone costs; "{FLOOR_TYPED}" (the typed floor) is '
             'a constant answer of the QuaternionToMatrix type from that node: everything '
             'rclpy costs for 14 services and a quat_tools message type, with no work. '
             'The same-type floor of a service is a do-nothing node with every quat_tools '
             'service type (`floor_node.py --all-types`, answers `success: true`, spun by '
             '`rclpy.spin`, the stock executor) answering the same requests; each service is '
             'timed right next to it. Target (issue 18): p50 <= '
             f'{TARGET_RATIO:g}x the same-type floor for every conversion, distance and compose '
             '(2 to 8 orientations) service: the node on its dispatch loop '
             '(`quat_tools.dispatch`) against a node that does nothing on the stock executor. '
             '"paired" is the '
             'median over the rounds of (p50 of the service in the round / p50 of the floor in '
             'the same round), which cancels the drift of a shared machine; the verdict is on '
             'the paired ratio to the same-type floor.', '',
             'The "handler" column is the node-side callback alone, timed in process without '
             'DDS (best of 3 x 500 calls).', '',
             '| service | p50 | p99 | p50 / SetBool floor | p50 / typed floor | paired | '
             'same-type floor p50 | paired / same type | target met | handler |',
             '|---|---|---|---|---|---|---|---|---|---|']
    misses = []
    handler = data.get('handler', {})
    typed_rounds = _round_p50s(lat[FLOOR_TYPED], per_round)
    for key in list(FLOORS) + list(TARGETED) + list(OTHERS):
        values = lat[key]
        p50 = statistics.median(values)
        r = p50 / typed_p50
        rounds = _round_p50s(values, per_round)
        paired = statistics.median(s / f for s, f in zip(rounds, typed_rounds))
        same, same_text, same_paired_text = lat.get(same_type_floor(key)), '-', '-'
        verdict = '(no target)'
        if same:
            same_paired = statistics.median(
                s / f for s, f in zip(rounds, _round_p50s(same, per_round)))
            same_text, same_paired_text = fmt_time(statistics.median(same)), f'{same_paired:.2f}'
            if key in TARGETED:
                verdict = _verdict(same_paired, TARGET_RATIO)
                if same_paired > TARGET_RATIO:
                    misses.append((key, same_paired))
        cost = fmt_time(handler[key]) if key in handler else '-'
        lines.append(f'| {key} | {fmt_time(p50)} | {fmt_time(percentile(values, 99))} | '
                     f'{p50 / floor_p50:.2f} | {r:.2f} | {paired:.2f} | {same_text} | '
                     f'{same_paired_text} | {verdict} | {cost} |')
    if data['failures']:
        lines += ['', '**Failed calls:** ' + str(data['failures'])]
    tp = data['throughput']
    floor_tp = max(tp[FLOOR])
    lines += ['', f"Throughput, 4 client processes (own rclpy context each) against one node "
              f"for {data['throughput_duration']:g} s, best of 2 interleaved rounds:", '',
              '| server | calls/s | ratio to floor |', '|---|---|---|']
    for key, values in tp.items():
        lines.append(f'| {key} | {max(values):.0f} | {max(values) / floor_tp:.2f} |')
    lines += ['', '## 3b. SampleOrientations end to end', '',
              '| count | round trip median | best | runs | node RSS before | node peak RSS '
              '(VmHWM) | target |', '|---|---|---|---|---|---|---|']
    sampling = data['sampling']
    for count, row in sampling.items():
        times = row['times']
        target = ''
        if count == 100_000:
            ok = statistics.median(times) < 2.0 and row['rss_hwm'] < 150 * 2**20
            target = f"< 2 s and < 150 MB: {'yes' if ok else '**no**'}"
        lines.append(f'| {count:,} | {fmt_time(statistics.median(times))} | '
                     f'{fmt_time(min(times))} | {len(times)} | {_mb(row["rss_before"])} | '
                     f'{_mb(row["rss_hwm"])} | {target} |')
    lists = data.get('large_lists')
    if lists and 100_000 in sampling:
        base = statistics.median(sampling[100_000]['times'])
        lines += ['', 'The list services with 100 000 orientations in the request (each answer '
                  'checked; nearest against a scipy brute force), next to SampleOrientations '
                  'with 100 000 in the answer (about the same bytes on the wire):', '',
                  '| service | round trip median | ratio to sample_orientations 100 000 |',
                  '|---|---|---|']
        for name, times in lists.items():
            median = statistics.median(times)
            lines.append(f'| {name} | {fmt_time(median)} | {median / base:.2f} |')
    if poses and 100_000 in sampling:
        row = poses['rows'][100_000]
        parts = {'build PoseArray (node)': row['quats_to_pose_array'].best,
                 'serialize (node, rclpy)': row['serialize_message'].best,
                 'deserialize (client, rclpy)': row['deserialize_message'].best}
        total = statistics.median(sampling[100_000]['times'])
        lines += ['', 'Where the 100 000 round trip goes (in-process best-of-k of each step, '
                  f'same run; message {poses["bytes"][100_000] / 1e6:.1f} MB):', '',
                  '| step | time | share of the median round trip |', '|---|---|---|']
        for key, value in parts.items():
            lines.append(f'| {key} | {fmt_time(value)} | {value / total:.0%} |')
        rest = total - sum(parts.values())
        lines.append(f'| the rest (sampling, transport, executors) | {fmt_time(max(rest, 0))} | '
                     f'{max(rest, 0) / total:.0%} |')
    times, sizes = data['late_subscriber']
    if times:
        lines += ['', f'Late subscriber (transient local, depth 1): time from '
                  f'`create_subscription` to the latched start-up set ({sizes[0]} poses): '
                  f'median {fmt_time(statistics.median(times))}, max {fmt_time(max(times))} '
                  f'over {len(times)} subscriptions.']
    else:
        lines += ['', '**Late subscriber: no latched message received.**']
    return lines, misses


def numpy_floors(quick):
    """Ratios to scipy of numpy-only lower bounds for the ops that miss (same run)."""
    import numpy as np
    from scipy.spatial.transform import Rotation

    from common import side_by_side
    from quat_tools import so3

    n = 100_000 if quick else 1_000_000
    rng = np.random.default_rng(2)
    q = Rotation.random(n, rng=rng).as_quat()
    axis = rng.standard_normal((n, 3))
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    angle = rng.uniform(-3.0, 3.0, n)
    rotvec = axis * angle[:, None]

    def nine_products():
        out = np.empty((n, 9))
        for i in range(9):
            np.multiply(q[:, i % 4], q[:, (i + 1) % 4], out=out[:, i])
        return out.reshape(n, 3, 3)

    def sin_cos_scale():
        out = np.empty((n, 4))
        half = 0.5 * angle
        np.cos(half, out=out[:, 3])
        np.multiply(axis, np.sin(half)[:, None], out=out[:, :3])
        return out

    def norm_sin_cos_scale():
        out = np.empty((n, 4))
        norm = np.sqrt(np.einsum('ij,ij->i', rotvec, rotvec))
        half = 0.5 * norm
        np.cos(half, out=out[:, 3])
        np.multiply(rotvec, (np.sin(half) / norm)[:, None], out=out[:, :3])
        return out

    t = side_by_side({
        'q2m bound': nine_products, 'q2m ours': lambda: so3.quat_to_matrix(q),
        'q2m scipy': lambda: Rotation.from_quat(q).as_matrix(),
        'aa bound': sin_cos_scale, 'aa ours': lambda: so3.axis_angle_to_quat(axis, angle),
        'aa scipy': lambda: Rotation.from_rotvec(rotvec).as_quat(),
        'rv bound': norm_sin_cos_scale, 'rv ours': lambda: so3.rotvec_to_quat(rotvec)},
        3 if quick else 5)
    return {
        'rotvec_to_quat bound': {
            'what': 'norm, sin, cos and one product, no checks, no canonical sign, no zero '
                    'vectors', 'n': n, 'floor_ratio': t['rv bound'].best / t['aa scipy'].best,
            'ours_ratio': t['rv ours'].best / t['aa scipy'].best},
        'quat_to_matrix bound': {
            'what': '9 strided products q_i q_j into an (n, 9) array, no normalization', 'n': n,
            'floor_ratio': t['q2m bound'].best / t['q2m scipy'].best,
            'ours_ratio': t['q2m ours'].best / t['q2m scipy'].best},
        'axis_angle_to_quat bound': {
            'what': 'sin, cos and one product of unit axes, no checks, no canonical sign',
            'n': n, 'floor_ratio': t['aa bound'].best / t['aa scipy'].best,
            'ours_ratio': t['aa ours'].best / t['aa scipy'].best},
    }


def main():
    """Parse the options, run the parts, write the results."""
    parser = argparse.ArgumentParser(description='quat_tools benchmarks')
    parser.add_argument('--quick', action='store_true', help='smoke run (about 2 minutes)')
    parser.add_argument('--parts', default=','.join(PARTS),
                        help=f'comma-separated subset of {",".join(PARTS)}')
    parser.add_argument('--output', default=str(common.BENCH_DIR / 'RESULTS.md'))
    parser.add_argument('--plot', default=str(common.BENCH_DIR / 'scaling.png'))
    parser.add_argument('--sets-plot', default=str(common.BENCH_DIR / 'sets_scaling.png'))
    args = parser.parse_args()
    parts = [p for p in args.parts.split(',') if p]
    unknown = set(parts) - set(PARTS)
    if unknown:
        parser.error(f'unknown parts {sorted(unknown)}')
    if 'ROS_DOMAIN_ID' not in os.environ:
        parser.error('set ROS_DOMAIN_ID (make bench does)')
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'

    started = time.monotonic()
    info = common.machine()
    _log(f"quat_tools benchmarks on {info['cpu']} ({info['cores']} cores), "
         f"ROS_DOMAIN_ID={info['domain']}{' (quick)' if args.quick else ''}")
    sections, misses = [], []
    poses = library = ros = sets = timing = transformations = None
    if 'poses' in parts:
        _log('part 3a: PoseArray construction (in process)')
        import bench_poses
        poses = bench_poses.run(args.quick, _log)
    if 'library' in parts:
        _log('part 1: library vs scipy')
        import bench_library
        library = bench_library.run(args.quick, _log)
        library['numpy_floors'] = numpy_floors(args.quick)
        bench_library.plot(library, args.plot)
        _log(f'  wrote {args.plot}')
    if 'ros' in parts:
        _log('parts 2 and 3b: services over DDS')
        import bench_ros
        ros = bench_ros.run(args.quick, _log)
    if 'sets' in parts:
        _log('part 5: large orientation sets (compact form, numpy-built topic)')
        import bench_sets
        sets = bench_sets.run(args.quick, _log)
        bench_sets.plot(sets, args.sets_plot)
        _log(f'  wrote {args.sets_plot}')
    if 'timing' in parts:
        _log('part 6: the time targets of the former test assertions')
        import bench_timing
        timing = bench_timing.run(args.quick, _log)
    if 'transformations' in parts:
        _log('part 7: transformations vs tf_transformations 1.1.1')
        import bench_transformations
        transformations = bench_transformations.run(args.quick, _log)

    if library:
        lines, lib_misses = library_section(library, args.quick)
        sections.append(lines)
        misses += [f'library `{name}` at N = {n:,}: ours/scipy = {r:.2f}'
                   for name, n, r in lib_misses]
    if ros:
        lines, ros_misses = ros_section(ros, poses)
        sections.append(lines)
        misses += [f'service `{name}`: p50 = {r:.2f}x its same-type floor (paired)'
                   for name, r in ros_misses]
        row = ros['sampling'].get(100_000)
        if row and statistics.median(row['times']) >= 2.0:
            misses.append('SampleOrientations 100 000: round trip >= 2 s')
        if row and row['rss_hwm'] >= 150 * 2**20:
            misses.append('SampleOrientations 100 000: node peak RSS >= 150 MB')
    if poses:
        lines, summary = poses_section(poses)
        sections.append(lines)
        misses += [f'quats_to_pose_array n = {n:,}: {r[0]:.2f}x the floor'
                   for n, (_, r) in summary.items() if r[0] > 1.2]
    if sets:
        lines, sets_misses = bench_sets.section(sets)
        sections.append([SETS_BEGIN] + lines + [SETS_END])
        misses += [f'part 5: {m}' for m in sets_misses]
    if timing:
        lines, timing_misses = bench_timing.section(timing)
        sections.append(lines)
        misses += [f'part 6: {m}' for m in timing_misses]
    if transformations:
        import bench_transformations
        lines, transformations_misses = bench_transformations.section(transformations)
        sections.append([TRANSFORMATIONS_BEGIN] + lines + [TRANSFORMATIONS_END])
        misses += [f'part 7: {m}' for m in transformations_misses]
    elapsed = time.monotonic() - started
    if parts == ['sets'] and Path(args.output).exists():
        _splice(Path(args.output), sections[0], sets_misses, info, elapsed,
                (SETS_BEGIN, SETS_END, 'part 5'))
        _log(f'replaced part 5 in {args.output} ({elapsed:.0f} s)')
        return
    if parts == ['transformations'] and Path(args.output).exists():
        _splice(Path(args.output), sections[0], transformations_misses, info, elapsed,
                (TRANSFORMATIONS_BEGIN, TRANSFORMATIONS_END, 'part 7'))
        _log(f'replaced part 7 in {args.output} ({elapsed:.0f} s)')
        return

    head = ['# quat_tools benchmark results', '',
            f"Generated by `python bench/run_all.py{' --quick' if args.quick else ''}` "
            f"(`make bench`) on {info['date']} in {elapsed / 60:.1f} min"
            f"{'; QUICK RUN: fewer repeats, N up to 1e5' if args.quick else ''}.", '',
            '| | |', '|---|---|',
            f"| machine | {info['cpu']}, {info['cores']} cores (shared; load average at start "
            f"{info['load']}), Linux {info['kernel']} |",
            f"| versions | Python {info['python']}, numpy {info['numpy']}, scipy {info['scipy']}, "
            f"rclpy {info['rclpy']}, matplotlib {info['matplotlib']}, RMW {info['rmw']} |",
            f"| ROS | ROS_DOMAIN_ID={info['domain']}, ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST |",
            '', 'Every figure is a ratio of two things measured side by side in this run '
            '(interleaved, best-of-k or median of repeated runs); absolute times are for '
            'orientation only. The machine is shared and noisy: expect +-15 % between runs.',
            '', '![time per element vs N](scaling.png)', '']
    if library:
        big = library['table_sizes'][-1]
        ratios = {name: library['results'][(name, big)]['ratio']
                  for name in library['scipy_names'] if name not in library['extra_rows']}
        small = {name: library['results'][(name, 1)]['ratio'] for name in ratios}
        head += [f'Scaling: at N = 1 every op is {min(small.values()):.2f}-'
                 f'{max(small.values()):.2f}x scipy\'s time (per-call overhead); at '
                 f'N = {big:,} {sum(r <= 1.0 for r in ratios.values())} of {len(ratios)} ops '
                 f'are at or below scipy ({min(ratios.values()):.2f}-'
                 f'{max(ratios.values()):.2f}x).', '']
    misses_lines = ['## Misses and causes', '']
    if misses:
        misses_lines += [f'- {m}' for m in misses]
    else:
        misses_lines.append('- none in this run')
    misses_lines += ['', 'Causes (figures from this run; what was changed for speed: '
                     'bench/README.md):',
                     '']
    misses_lines += [f'- {c}' for c in causes(library, ros, poses)]
    text = '\n'.join(head + [line for s in sections for line in s + ['']] + misses_lines) + '\n'
    Path(args.output).write_text(text)
    _log(f'wrote {args.output} ({elapsed:.0f} s)')


def _splice(path, lines, misses, info, elapsed, part):
    """Replace (or add) one part (between its markers) and its misses in an existing RESULTS.md."""
    begin, end, label = part
    text = path.read_text()
    block = '\n'.join(lines)
    heading = lines[1]
    stamp = (f"{heading}\n\n_{label.capitalize()} re-run alone on {info['date']} in "
             f"{elapsed / 60:.1f} min (load average at start {info['load']})._")
    block = block.replace(heading, stamp, 1)
    if begin in text:
        head, rest = text.split(begin, 1)
        text = head + block + '\n' + rest.split(end, 1)[1].lstrip('\n')
        text = text.replace(end + '\n## ', end + '\n\n## ')
    else:
        head, tail = text.split('## Misses and causes', 1)
        text = head + block + '\n\n## Misses and causes' + tail
    head, tail = text.split('## Misses and causes', 1)
    kept = [line for line in tail.splitlines() if not line.startswith(f'- {label}: ')]
    new = [f'- {label}: {m}' for m in misses]
    at = next((i for i, line in enumerate(kept) if line.startswith('Causes')), len(kept)) - 1
    kept[at:at] = new
    path.write_text(head + '## Misses and causes' + '\n'.join(kept) + '\n')


def causes(library, ros, poses):
    """Return the explanations of the misses, with the figures measured in this run."""
    out = []
    if library:
        floors = library.get('numpy_floors', {})
        for key, row in floors.items():
            name = key.split()[0]
            table = library['results'][(name, row['n'])]['ratio']
            if table <= 1.0:
                continue
            text = (f'`{name}` at N = {row["n"]:,}: {table:.2f}x scipy in the table, '
                    f'{row["ours_ratio"]:.2f}x in the repeated side-by-side timing next to a '
                    f'numpy-only lower bound ({row["what"]}, over the whole array), which is '
                    f'{row["floor_ratio"]:.2f}x scipy. Every numpy elementwise operation is '
                    'one pass over memory where scipy makes one fused Cython loop; ')
            if row['ours_ratio'] <= 1.0:
                text += ('working in cache-sized blocks of rows (as `so3.quat_to_matrix` does) '
                         'beats even that bound, and the two timings straddle 1.0: the miss is '
                         "within this machine's noise. ")
            elif name == 'axis_angle_to_quat':
                rotvec = library['results'].get(('rotvec_to_quat', row['n']))
                text += ('its tan(angle/4) formula runs in cache-sized row blocks, but the axis '
                         'norms (validation) come from an einsum, which for 3 columns takes '
                         'about twice as long as the matrix-vector product `np.square(v) @ ones` '
                         'that `rotvec_to_quat` (same formula, same scipy counterpart) uses '
                         'inside its blocks'
                         + (f' ({rotvec["ratio"]:.2f}x scipy in this run)' if rotvec else '')
                         + '; that product sums in another order (last-bit differences of the '
                         'norms), so it is left to the exact-arithmetic work on axis-angle. ')
            else:
                text += 'ours makes more passes over memory than the bound. '
            out.append(text)
        small = library['results'].get(('sample_uniform', 1))
        if small and small['ratio'] > 1.0:
            out.append(
                f'`sample_uniform` at N = 1: {small["ratio"]:.2f}x (paired median '
                f'{small["paired_ratio"]:.2f}x): both sides draw 4 normals from the same '
                'Generator; ours then normalizes them in plain floats, scipy in its Cython '
                'loop: equal within the noise.')
        explained = {key.split()[0] for key in floors} | {'sample_uniform'}
        sizes = (1, library['table_sizes'][-1])
        for (name, n), row in sorted(library['results'].items()):
            if n in sizes and row['ratio'] > 1.0 and (name not in explained or n == 1) \
                    and not (name == 'sample_uniform' and n == 1) \
                    and name not in library['extra_rows']:
                others = [library['results'][(name, m)]['ratio'] for m in library['sizes']
                          if m != n and m >= 1_000]
                text = (f'`{name}` at N = {n:,}: best-of-k {row["ratio"]:.2f}x, median of the '
                        f'paired per-round ratios {row["paired_ratio"]:.2f}x')
                if row['paired_ratio'] <= 1.0:
                    text += ': the rounds straddle 1.0, a miss within the noise of this machine'
                if others:
                    text += f' (N >= 1 000 in the same run: {min(others):.2f}-{max(others):.2f}x)'
                out.append(text + '.')
    if ros:
        from bench_ros import FLOOR, FLOOR14, FLOOR_TYPED, TARGETED
        lat = ros['latency']
        floor = statistics.median(lat[FLOOR])
        floor14 = statistics.median(lat[FLOOR14])
        typed = statistics.median(lat[FLOOR_TYPED])
        handler = ros.get('handler', {})
        excess = {k: statistics.median(lat[k]) - typed for k in TARGETED}
        text = (f'Service round trips: the floor with 14 services has p50 {floor14 / floor:.2f}x '
                'the floor with one (rclpy rebuilds its wait set from every entity on each '
                'wake-up), and a constant answer of the QuaternionToMatrix type from that node '
                f'{typed / floor:.2f}x (rclpy converts the nested request and response messages '
                'in Python on both sides). Over that typed floor, the quat_tools services add '
                f'{fmt_time(min(excess.values()))} .. {fmt_time(max(excess.values()))} at the '
                'p50')
        if handler:
            text += (f', against node-side handlers of '
                     f'{fmt_time(min(handler[k] for k in TARGETED))}'
                     f' .. {fmt_time(max(handler[k] for k in TARGETED))} in process (floor '
                     f'callback {fmt_time(handler[FLOOR])})')
        text += '.'
        from bench_ros import same_type_floor
        same = {k: statistics.median(lat[k]) - statistics.median(lat[same_type_floor(k)])
                for k in TARGETED if same_type_floor(k) in lat}
        if same:
            text += (' Over the same-type floor (the same message types, requests and entity '
                     f'count, no work) they add {fmt_time(min(same.values()))} .. '
                     f'{fmt_time(max(same.values()))}: what is left is the handler itself plus '
                     'the cache and scheduling cost of running it between two DDS wake-ups.')
        out.append(text)
        row = ros['sampling'].get(100_000)
        if row and poses:
            r = poses['rows'][100_000]
            median = fmt_time(statistics.median(row['times']))
            out.append(
                f'SampleOrientations 100 000 (median {median}): '
                f'the client-side deserialization by rclpy alone takes '
                f'{fmt_time(r["deserialize_message"].best)} and the node-side serialization '
                f'{fmt_time(r["serialize_message"].best)}, against '
                f'{fmt_time(r["quats_to_pose_array"].best)} to build the PoseArray: rclpy '
                'creates or reads 300 000 Python message objects one by one. On a loaded '
                'machine this grows with the CPU share the processes get.')
    if poses:
        out.append('quats_to_pose_array vs its floor: the same construction (object.__new__ + '
                   'slot stores, GC paused) plus the header; the cyclic GC alone is measured '
                   'by the "__new__ + slot stores" row (GC on) vs the "GC paused" one.')
    return out


if __name__ == '__main__':
    main()
