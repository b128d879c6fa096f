"""Time-averaged DO at Cheng's monitoring points 1-7 at several depths in
the flow, from a finished run's output folder.

    python scripts/do_depth_profile.py RUN_DIR [--scales 0.5 1 2 4.64 8]
        [--json OUT.json]

Each scale multiplies every offset of ``cheng_points.json`` (the points'
distances from the crest and the pseudo-bottom, docs/geometry.md): 1 is
results.json's ``points``, ``dc_offset_scale()`` (4.64 at the hc reading)
its ``points_dc_scaled``. The averages are the scene's own
(``ChengScene.do_at_points`` over the run's averaging window, as
`sphreaer report` makes them), so the profile tells how much the Table 4
comparison depends on the points' depth. One line per scale: the offset of
points 2-7, DO at points 1-7 (mg/L, '-' where the point was never in the
water), the fraction of the window's outputs in which point 7 was in the
water, r'' and the Table 4 mean error.
"""
import argparse
import json

import numpy as np
from pysph.solver.utils import load

from sphreaer_pysph import probes
from sphreaer_pysph.examples.cheng_spillway import ChengScene


def depth_profile(run_dir, scales):
    """{scale: results of ``do_at_points``} for the run in ``run_dir``."""
    app = ChengScene()
    app.read_info(run_dir)
    data = [load(f) for f in app.output_files]
    times = np.array([d['solver_data']['t'] for d in data])
    window = probes.averaging_window(times, app.options.average_from,
                                     t_start=0.0)
    if len(window) == 0:
        raise SystemExit('%s: no output in the averaging window' % run_dir)
    arrays = [d['arrays'] for d in data]
    out = {}
    for scale in scales:
        out[scale] = app.do_at_points(
            app.geometry.monitoring_points(offset_scale=scale), arrays,
            window)
        out[scale]['offset_scale'] = scale
        out[scale]['offset'] = app.geometry.monitoring_points(
            offset_scale=scale)[1].normal_offset   # of points 2-7
    out['window'] = [float(times[window[0]]), float(times[window[-1]]),
                     int(len(window))]
    out['dc_offset_scale'] = app.geometry.dc_offset_scale()
    return out


def _plain(x):
    """numpy scalars as JSON numbers, NaN (a point never in the water) as
    null."""
    x = float(x)
    return None if not np.isfinite(x) else x


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('run_dir')
    parser.add_argument('--scales', type=float, nargs='+',
                        default=[0.5, 1.0, 2.0, 4.64, 8.0])
    parser.add_argument('--json', help='write the profile to this file')
    args = parser.parse_args(argv)
    prof = depth_profile(args.run_dir, args.scales)
    t0, t1, n = prof['window']
    print('%s: window %.3f-%.3f s (%d outputs); the rule\'s scale for this '
          'q: %.3f' % (args.run_dir, t0, t1, n, prof['dc_offset_scale']))
    print('scale  offset(m)  DO at points 1-7 (mg/L)               '
          'pt 7 wet   r\'\'   mean')
    for scale in args.scales:
        r = prof[scale]
        do = ' '.join('   -' if p['do'] is None or not np.isfinite(p['do'])
                      else '%4.2f' % p['do'] for p in r['points'])
        mean = r.get('table4', {}).get('mean_abs')
        print('%5.2f  %8.4f  %s  %8.2f  %5s  %5s' % (
            scale, r['offset'], do, r['points'][-1]['wet_fraction'],
            '%.2f' % r['r_double_prime'] if 'r_double_prime' in r else '-',
            '-' if mean is None else '%.1f%%' % (100*mean)))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump(dict((str(k), v) for k, v in prof.items()), f,
                      indent=1, default=_plain)
    return prof


if __name__ == '__main__':
    main()
