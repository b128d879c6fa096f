"""The water's flux across Cheng's monitoring stations, three ways, from a
run's output files (docs/accuracy_cost.md, stop 44):

* the kernel samples' line (``probes.bulk_do``, results.json ``bulk``);
* the particles crossing it (``probes.section_do``, ``section``);
* and, between consecutive stations 2-7, the rate at which the water
  there changes (least-squares slope of its mass), which a steady chute
  has at zero: the flux differences between stations must match it;
* with the same line's flux without bulk_do's normalisation by the
  kernel sum of the fluid's volumes, and that sum on the line (flux-
  weighted; 1 in an ordered fluid whose kernel the wall does not cut;
  docs/stability.md, clumping).

    python scripts/station_fluxes.py outputs/accuracy_cost/accuracy_cost/dp0.006 \\
        --dp 0.006 --t-from 2.6

prints each, in m^2/s, averaged over the outputs from --t-from on.
"""
import argparse
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(
    __file__))))

from sphreaer_pysph import probes  # noqa: E402
from sphreaer_pysph.geometry import ChengSpillway  # noqa: E402


def _kernel_flux(arrays, px, py, tx, ty, ds):
    """(the water's smoothed flux across the line (px, py) without
    bulk_do's normalisation, integral of sum_j V_j u_t,j W ds; the kernel
    sum of the fluid's volumes, water's and air's, sum V W, on the line
    weighted by bulk_do's flux phi u_t). bulk_do's phi u_t is the first's
    integrand over that sum, which is 1 only in an ordered fluid whose
    kernel the wall does not cut."""
    s = probes.sample(arrays, px, py)
    # sample's u_t is the water's sum V u_t W over its sum V W (NaN
    # where no water is; a non-finite velocity stays so)
    raw = np.where(s['water_volume'] > 0,
                   s['water_volume']*(s['u']*tx + s['v']*ty), 0.0)
    with np.errstate(invalid='ignore', divide='ignore'):
        phi_u = np.where(s['fluid_volume'] > 0, raw/s['fluid_volume'], 0.0)
    return (float(np.sum(raw)*ds),
            float(np.sum(phi_u*s['fluid_volume'])/np.sum(phi_u))
            if np.sum(phi_u) else float('nan'))


def station_fluxes(folder, dp, q=0.168, tank_depth=0.3, t_from=0.0):
    from pysph.solver.utils import load
    # the scene's geometry and readings (examples/cheng_spillway.py:
    # make_geometry, bulk_do, section_do)
    g = ChengSpillway(dp=dp, q=q, tank_depth=tank_depth,
                      reservoir_length=0.15, back_wall=False)
    stations = g.stations()
    chute = [st for st in stations if st.point.anchor != 'crest']
    ds = 0.5*dp
    s = np.arange(0.5*ds, 2.0*g.dc, ds)
    t, line, box, mass, volume, raw = [], [], [], [], [], []
    files = sorted(glob.glob(os.path.join(folder, '*_[0-9]*.hdf5')),
                   key=lambda f: int(f.rsplit('_', 1)[1].split('.')[0]))
    for f in files:
        data = load(f)
        if data['solver_data']['t'] < t_from - 1e-9:
            continue
        arrays = data['arrays']
        t.append(data['solver_data']['t'])
        line.append([probes.bulk_do([arrays], *st.line(s), *st.tangent)[1]
                     * ds for st in stations])
        kf = [_kernel_flux(arrays, *st.line(s), *st.tangent, ds)
              for st in stations]
        raw.append([a for a, _ in kf])
        volume.append([b for _, b in kf])
        box.append([probes.section_do(
            [arrays], st.origin, st.normal, st.tangent, 4*dp, 2.0*g.dc,
            st.section_start(dp))[1]
            for st in stations])
        water = [arrays[n] for n in probes.WATER_ARRAYS if n in arrays]
        x = np.concatenate([pa.get('x') for pa in water])
        y = np.concatenate([pa.get('y') for pa in water])
        m = np.concatenate([pa.get('m') for pa in water])
        mass.append([m[(a.along_flow(x, y) >= 0) &
                       (b.along_flow(x, y) < 0)].sum()
                     for a, b in zip(chute[:-1], chute[1:])])
    if len(t) < 2:
        raise SystemExit('%s: fewer than two outputs from t = %g' % (
            folder, t_from))
    rho0 = 1000.0
    return dict(t=(t[0], t[-1], len(t)),
                stations=[st.point.step for st in chute],
                line=np.mean(line, axis=0), box=np.mean(box, axis=0),
                volume=np.mean(volume, axis=0), raw=np.mean(raw, axis=0),
                storage=np.polyfit(t, np.array(mass), 1)[0]/rho0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('folder')
    ap.add_argument('--dp', type=float, required=True)
    ap.add_argument('--q', type=float, default=0.168)
    ap.add_argument('--tank-depth', type=float, default=0.3)
    ap.add_argument('--t-from', type=float, default=0.0)
    a = ap.parse_args(argv)
    r = station_fluxes(a.folder, a.dp, a.q, a.tank_depth, a.t_from)
    print('%d outputs over t = %.3f-%.3f s; the crest, then the stations '
          'at steps %s' % (r['t'][2], r['t'][0], r['t'][1], r['stations']))
    print('kernel line flux      ', np.round(r['line'], 4))
    print('particles across      ', np.round(r['box'], 4))
    print('line differences, stations', np.round(r['line'][1:-1] -
                                                 r['line'][2:], 4))
    print('storage between them  ', np.round(r['storage'], 4))
    print('kernel line, not normalised', np.round(r['raw'], 4))
    print('fluid volume sum on the lines (flux-weighted; 1 if ordered)',
          np.round(r['volume'], 3))


if __name__ == '__main__':
    main()
