"""Cost of a spillway step with this package's 2-D neighbour search against
PySPH's own linked list.

    python benchmarks/search_cost.py [--quick]

Runs the Cheng scene at dp = 0.008 with the accuracy study's baseline
options (10,457 particles in seven arrays) for a number of steps, once with
the scene's default search (sphreaer_pysph/nnps.py) and once with
``--pysph-search``, round robin (each repetition runs both), one thread,
each in its own process with the compiled code cached. The time per step
is taken between two of the run's budget records (``flow_budget.json``,
every 200 steps), so the setup and the compile are not in it. Both runs
find the same neighbours (tests/test_nnps.py), and the last output of the
two is compared here too. Prints the medians and, ratio last,

    search-2d cheng <PySPH's search / the 2-D search, per step>
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import numpy as np

CASE = ['cheng_spillway', '--dp', '0.008', '--sigma-K', '500', '--theta',
        '0.6691', '--warm-start-film', 'viscous', '--wall-pressure',
        'dynamic', '--tf', '1', '--output-interval', '1', '-q']
FIRST = 200     # the first budget record after the start


def run_once(search, steps):
    """Seconds per step from step FIRST to ``steps``, and the output dir."""
    out = tempfile.mkdtemp()
    cmd = [sys.executable, '-m', 'sphreaer_pysph.cli', 'run'] + CASE + [
        '--max-steps', str(steps), '-d', out]
    if search == 'pysph':
        cmd.append('--pysph-search')
    env = dict(os.environ, OMP_NUM_THREADS='1', OMP_WAIT_POLICY='passive')
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    with open(os.path.join(out, 'flow_budget.json')) as f:
        wall = dict((r['step'], r['wall_time'])
                    for r in json.load(f)['history'])
    last = max(wall)
    return (wall[last] - wall[FIRST])/(last - FIRST), out


def same_last_output(a, b):
    from pysph.solver.utils import get_files, load
    da, db = (load(get_files(d)[-1])['arrays'] for d in (a, b))
    return da.keys() == db.keys() and all(
        np.array_equal(pa.get(p), db[name].get(p))
        for name, pa in da.items() for p in pa.properties)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--quick', action='store_true',
                        help='600 steps, 1 repetition (about 3 minutes)')
    args = parser.parse_args()
    steps, reps = (600, 1) if args.quick else (1600, 3)
    runs = {'2d': [], 'pysph': []}
    same = True
    for _ in range(reps):
        for search in runs:
            runs[search].append(run_once(search, steps))
        same &= same_last_output(runs['2d'][-1][1], runs['pysph'][-1][1])
    for search, r in runs.items():
        print('# cheng %s search: %.2f ms/step (median of %d, steps %d-%d)'
              % (search, 1e3*statistics.median(x[0] for x in r), reps,
                 FIRST, steps), flush=True)
    print('# last outputs of the two searches identical: %s' % same)
    ratio = statistics.median(p[0]/q[0] for p, q in zip(runs['pysph'],
                                                         runs['2d']))
    print('search-2d cheng %.3f' % ratio)


if __name__ == '__main__':
    main()
