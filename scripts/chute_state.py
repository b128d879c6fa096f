"""The state of a spillway run's chute over time, from its output files.

    python scripts/chute_state.py RUN_DIR [--every N | --times T ...]
        [--x-from 0.45] [--x-to 1.38] [--bins DX]

One line per output file (every N-th, or those at the times T): time;
the chute's wall particles' density (median, 99th percentile, maximum,
and how many are above 1,010 kg/m^3: the dynamic walls' density ratchet
of docs/scenes.md, Walls); the
water's mass on the chute and its mean speed; the outflow against q
over the windows between the printed files, from ``flow_budget.json``;
and the discharge over the crest against q, averaged over every output in
that window (``probes.section_discharge`` at x = --crest-x with the
scene's width 4 dp, as results.json's ``crest``). With --bins DX, under
each printed line the water's mass and mean speed in bins DX wide in x
(where along the chute the water is stored and slows).
Written to see whether the chute's walls ratchet up as the viscous-film
Cheng flow stalls (docs/validation.md, item 8).
"""
import argparse
import glob
import json
import os

import numpy as np
from pysph.solver.utils import get_files, load

from sphreaer_pysph.probes import section_discharge


def chute_state(data, x_from, x_to):
    """The chute's state in an output file's ``data`` (``load``'s)."""
    arrays = data['arrays']
    t = data['solver_data']['t']
    wall = arrays['wall']
    wx, wrho = wall.get('x').copy(), wall.get('rho').copy()
    on = (wx >= x_from) & (wx < x_to)
    rho = wrho[on]
    water = arrays['water']
    x, m = water.get('x').copy(), water.get('m').copy()
    u, v = water.get('u').copy(), water.get('v').copy()
    w = (x >= x_from) & (x < x_to)
    speed = np.sqrt(u[w]**2 + v[w]**2)
    air = arrays['air']
    ax, ap = air.get('x').copy(), air.get('p').copy()
    wp = water.get('p').copy()
    a = (ax >= x_from) & (ax < x_to)
    return dict(t=t, wall_median=float(np.median(rho)),
                wall_p99=float(np.percentile(rho, 99)),
                wall_max=float(rho.max()),
                wall_above_1010=int((rho > 1010.0).sum()),
                water_mass=float(m[w].sum()),
                water_speed=float(speed.mean()) if speed.size else 0.0,
                water_p=float(np.median(wp[w])) if w.any() else 0.0,
                air_p=float(np.median(ap[a])) if a.any() else 0.0)


def water_bins(water, dx):
    """(x0, x1, mass kg/m, mean speed m/s) of the ``water`` array in bins
    dx wide from the leftmost particle's bin to the rightmost's."""
    x, m = water.get('x'), water.get('m')
    speed = np.hypot(water.get('u'), water.get('v'))
    k = np.floor(x/dx).astype(int)
    rows = []
    for b in range(k.min(), k.max() + 1):
        s = k == b
        rows.append((b*dx, (b + 1)*dx, float(m[s].sum()),
                     float(speed[s].mean()) if s.any() else 0.0))
    return rows


def outflow_between(budget, q, t0, t1):
    """The water out of the domain over [t0, t1] against q (None without
    both records)."""
    recs = dict((round(r['t'], 9), r) for r in budget)
    if not recs:
        return None
    ts = sorted(recs)

    def at(t):
        near = min(ts, key=lambda s: abs(s - t))
        return recs[near] if abs(near - t) < 1e-6 else None
    a, b = at(t0), at(t1)
    if a is None or b is None or t1 <= t0:
        return None
    out = b['mass_out']['water'] - a['mass_out']['water']
    return out/(1000.0*q*(t1 - t0))


def run_files(run_dir):
    """The run's output files in time order (also in a folder without its
    .info file, such as a resume point)."""
    names = sorted(glob.glob(os.path.join(run_dir, '*.hdf5')))
    if not names:
        return []
    prefix = os.path.basename(names[0]).rsplit('_', 1)[0]
    return get_files(run_dir, prefix)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('run_dir')
    parser.add_argument('--every', type=int, default=10)
    parser.add_argument('--times', type=float, nargs='+', default=None,
                        help='print the outputs at these times (s) only, '
                        'as window edges')
    parser.add_argument('--x-from', type=float, default=0.45)
    parser.add_argument('--x-to', type=float, default=1.38)
    parser.add_argument('--q', type=float, default=0.0168,
                        help="the scene's discharge (m^2/s; Cheng's)")
    parser.add_argument('--dp', type=float, default=0.008)
    parser.add_argument('--bins', type=float, default=None,
                        help="bin width (m) of the water's mass and speed "
                        'along x')
    parser.add_argument('--crest-x', type=float, default=0.0,
                        help="the crest's section (m; Cheng's is x = 0)")
    args = parser.parse_args(argv)
    files = run_files(args.run_dir)
    budget, q = [], args.q
    path = os.path.join(args.run_dir, 'flow_budget.json')
    if os.path.exists(path):
        with open(path) as f:
            budget = json.load(f).get('history', [])
    print('t_s wall_rho_median wall_rho_p99 wall_rho_max walls_above_1010 '
          'chute_water_kg_per_m chute_water_speed_m_per_s '
          'water_p_median_Pa air_p_median_Pa outflow_over_q crest_over_q')
    last_t, crest = None, []
    for i, fname in enumerate(files):
        data = load(fname)
        crest.append(section_discharge(data['arrays'], args.crest_x,
                                       4*args.dp))
        if args.times is not None:
            t = data['solver_data']['t']
            printed = any(abs(t - T) < 1e-6 for T in args.times)
        else:
            printed = not i % args.every or i == len(files) - 1
        if not printed:
            continue
        s = chute_state(data, args.x_from, args.x_to)
        out = (outflow_between(budget, q, last_t, s['t'])
               if q and last_t is not None else None)
        qc = np.mean(crest[1:])/q if last_t is not None else None
        print('%.3f %.1f %.1f %.1f %d %.2f %.3f %.0f %.0f %s %s' % (
            s['t'], s['wall_median'], s['wall_p99'], s['wall_max'],
            s['wall_above_1010'], s['water_mass'], s['water_speed'],
            s['water_p'], s['air_p'],
            '-' if out is None else '%.2f' % out,
            '-' if qc is None else '%.2f' % qc))
        if args.bins:
            for x0, x1, mass, speed in water_bins(data['arrays']['water'],
                                                  args.bins):
                print('    x %.2f-%.2f m: %.2f kg/m at %.3f m/s' % (
                    x0, x1, mass, speed))
        last_t, crest = s['t'], crest[-1:]


if __name__ == '__main__':
    main()
