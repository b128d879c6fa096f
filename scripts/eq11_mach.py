"""Eq. (11) on a finished or parked run: the water's largest speed over the
output files of its folder against its c0_water (results.json's ``mach``,
docs/results.md), for a run recorded before results.json carried it.

    python scripts/eq11_mach.py RUN_DIR [--json OUT.json]

The numbers are the scene's own (``SpillwayScene._mach`` on the folder's
outputs, as ``sphreaer report`` makes them since stop 43); a folder that
was parked keeps only some of the run's outputs, which the output's
``files`` lists.
"""
import argparse
import json
import os

import numpy as np
from pysph.solver.utils import load

from sphreaer_pysph.examples.chanson_chute import ChansonScene
from sphreaer_pysph.examples.cheng_spillway import ChengScene

SCENES = {'cheng_spillway': ChengScene, 'chanson_chute': ChansonScene}


def run_mach(run_dir):
    """results.json's ``mach`` for the run in ``run_dir``, with the output
    files it was taken over and the window they span."""
    names = [n for n in SCENES if any(
        f.startswith(n + '_') and f.endswith('.hdf5')
        for f in os.listdir(run_dir))]
    if len(names) != 1:
        raise SystemExit('%s: not the output folder of one spillway scene'
                         % run_dir)
    app = SCENES[names[0]]()
    app.read_info(run_dir)
    data = [load(f) for f in app.output_files]
    times = np.array([d['solver_data']['t'] for d in data])
    mach = app._mach([d['arrays'] for d in data], times)
    return dict(run_dir=run_dir, scene=names[0],
                files=[os.path.basename(f) for f in app.output_files],
                t_from=float(times.min()), t_to=float(times.max()),
                mach=mach)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('run_dir')
    parser.add_argument('--json', help='write the result to this file')
    args = parser.parse_args(argv)
    out = run_mach(args.run_dir)
    m = out['mach']
    print('%s: %d outputs over %.3f-%.3f s; ' % (
        args.run_dir, len(out['files']), out['t_from'], out['t_to']) +
        ('no water' if m is None else
         'u_max %.3f m/s at t = %.3f s, Mach %.3f at c0 = %g m/s; eq. (11) '
         'gives c0 = %.1f m/s' % (m['u_max'], m['t'], m['mach'],
                                  m['c0_water'], m['c0_eq11'])))
    if args.json:
        with open(args.json, 'w') as f:
            json.dump(out, f, indent=1)
    return out


if __name__ == '__main__':
    main()
