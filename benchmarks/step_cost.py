"""Cost of one step of the full model against PySPH's stock WCSPH.

    python benchmarks/step_cost.py [--quick]

Builds one two-phase block (water under air in a walled tank, about 50,000
particles; 5,000 with --quick) and times, each in its own process and with
the compiled code cached:

* ``model``: ReaerationScheme with both phases and DO, its Verlet integrator
  (one force evaluation per step);
* ``stock``: PySPH's WCSPHScheme on the same particles (water and air as one
  fluid array), its default PECIntegrator (also one evaluation per step:
  predict, evaluate, correct).

Both with PySPH's linked-list neighbour search (``--pysph-search``), as
issue 5's P1 and P2 were defined; the same two cases with this package's
2-D search (sphreaer_pysph/nnps.py, for both: the same neighbours, fewer
cells visited) are timed too, serial, for the line ``P1 serial-2d-search``
(not with --quick, which stays under a minute so).

The evaluations per step are counted in each run (calls of
``Integrator.compute_accelerations``), not assumed.

The cases are timed round robin (each repetition runs every case once), and
each ratio is the median over the repetitions of the ratio within one, so
that the drifts of a shared machine's speed cancel. It prints the medians of
the wall time of the solve loop (PySPH's ``cpu_time`` in the .info file) per
step, and one line per figure with the ratio last:

    P1 serial <model/stock per step>
    P1 serial-per-evaluation <ratio per force evaluation>
    P1 openmp <...>
    P1 openmp-per-evaluation <...>
    P2 <openmp 2 threads speed-up over 1 thread, model>
    P1 serial-2d-search <model/stock per step, both with the 2-D search>

With ``--against REV`` it times instead the model's step of this checkout
against that of the commit REV (a git worktree of it, made and removed
here; the children run with ``PYTHONPATH`` at each), round robin as
above, serial and on 2 threads, and prints

    against <REV> serial <this checkout / REV per step>
    against <REV> openmp <...>

(has a change made the step dearer? REV's copy of this script must take
``--pysph-search`` and write evaluations.json, as every commit since
stop 33's 9f3c313 does).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import shutil
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def block(n_target, dp=0.005):
    """Water (lower half) and air (upper half) of a square block with
    about ``n_target`` fluid particles, and 3 layers of walls around it."""
    from sphreaer_pysph.particles import lattice
    side = dp*np.sqrt(n_target)
    xf, yf = lattice(0, side, 0, side, dp)
    t = 3*dp
    xo, yo = lattice(-t, side + t, -t, side + t, dp)
    inside = (xo > 0) & (xo < side) & (yo > 0) & (yo < side)
    return side, (xf, yf), (xo[~inside], yo[~inside])


def make_app(kind, n_target):
    """``kind``: 'model' or 'stock', with '-2d' for this package's 2-D
    search (without, the child gets --pysph-search)."""
    from pysph.solver.application import Application
    from pysph.sph.scheme import WCSPHScheme
    from sphreaer_pysph import ReaerationScheme
    from sphreaer_pysph.nnps import Search2D
    from sphreaer_pysph.particles import make_phase
    name, kind = kind, kind.replace('-2d', '')

    dp = 0.005
    side, (xf, yf), (xs, ys) = block(n_target, dp)
    water = yf < side/2

    class Bench(Search2D, Application):
        def add_user_options(self, group):
            self.add_search_option(group)

        def create_scheme(self):
            if kind == 'model':
                return ReaerationScheme(water='water', air='air',
                                        solids=['wall'], dim=2, dp=dp,
                                        c0_water=10.0)
            return WCSPHScheme(['fluid'], ['wall'], dim=2, rho0=1000.0,
                               c0=10.0, h0=1.225*dp, hdx=1.225, gy=-9.8)

        def configure_scheme(self):
            if kind == 'model':
                self.scheme.configure_solver(tf=1.0, pfreq=10**9)
            else:
                from pysph.base.kernels import WendlandQuintic
                self.scheme.configure_solver(
                    kernel=WendlandQuintic(dim=2), tf=1.0, pfreq=10**9,
                    dt=1e-5, adaptive_timestep=True)

        def create_particles(self):
            hdx = 1.225
            wall = make_phase('wall', xs, ys, rho=1000.0, dp=dp, hdx=hdx)
            if kind == 'model':
                pas = [make_phase('water', xf[water], yf[water], rho=1000.0,
                                  dp=dp, hdx=hdx),
                       make_phase('air', xf[~water], yf[~water], rho=1.09,
                                  dp=dp, hdx=hdx), wall]
            else:
                pas = [make_phase('fluid', xf, yf, rho=1000.0, dp=dp,
                                  hdx=hdx), wall]
            self.scheme.setup_properties(pas)
            return pas

    return Bench(fname=name)


def run_once(kind, n_target, steps, openmp, threads, code=ROOT):
    """Seconds per step of the solve loop, from a fresh process, with the
    package and this script of the checkout at ``code``."""
    out = tempfile.mkdtemp()
    env = dict(os.environ, OMP_NUM_THREADS=str(threads),
               OMP_WAIT_POLICY='passive',
               PYTHONPATH=os.pathsep.join(
                   [code] + [p for p in os.environ.get('PYTHONPATH', '')
                             .split(os.pathsep) if p]))
    cmd = [sys.executable, os.path.join(code, 'benchmarks', 'step_cost.py'),
           '--child', kind, str(n_target), '-d',
           out, '--max-steps', str(steps), '--disable-output', '-q']
    if openmp:
        cmd.append('--openmp')
    if not kind.endswith('-2d'):
        cmd.append('--pysph-search')
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, cwd=code)
    with open(os.path.join(out, kind + '.info')) as f:
        seconds = json.load(f)['cpu_time']/steps
    with open(os.path.join(out, 'evaluations.json')) as f:
        evaluations = json.load(f)['evaluations']/steps
    shutil.rmtree(out)
    return seconds, evaluations


def run_child(kind, n, args):
    """Run one case in this process, counting its force evaluations."""
    from pysph.sph.integrator import Integrator
    calls = [0]
    evaluate = Integrator.compute_accelerations

    def counted(self, *a, **kw):
        calls[0] += 1
        return evaluate(self, *a, **kw)

    Integrator.compute_accelerations = counted
    app = make_app(kind, n)
    app.run(args)
    with open(os.path.join(app.output_dir, 'evaluations.json'), 'w') as f:
        json.dump({'evaluations': calls[0]}, f)


def round_robin(cases, n, steps, reps):
    """Each case's seconds per step and evaluations per step, timed in
    turn: every repetition runs all the cases once, so that a drift of the
    machine's speed (these are shared machines) falls on all of them alike.
    A case is (kind, openmp, threads) or (kind, openmp, threads, code),
    ``code`` the checkout whose package runs it (default this one).
    Returns {case: [(seconds, evaluations), ...]}."""
    for case in cases:    # compile (cached afterwards)
        run_once(case[0], n, 2, *case[1:])
    runs = dict((case, []) for case in cases)
    for _ in range(reps):
        for case in cases:
            runs[case].append(run_once(case[0], n, steps, *case[1:]))
    return runs


def median_ratio(runs, a, b):
    """Median over the repetitions of the ratio of case a's seconds per
    step to case b's within each."""
    return statistics.median(x[0]/y[0] for x, y in zip(runs[a], runs[b]))


def against(rev, n, steps, reps):
    """The model's step of this checkout against commit ``rev``'s."""
    # a REV git cannot check out is refused before any folder is made
    if subprocess.run(['git', '-C', ROOT, 'rev-parse', '--verify', '-q',
                       rev + '^{commit}'], capture_output=True).returncode:
        sys.exit('step_cost: --against %s: no such commit here' % rev)
    tree = tempfile.mkdtemp()
    try:
        subprocess.run(['git', '-C', ROOT, 'worktree', 'add', '--detach',
                        '-q', tree, rev], check=True)
    except subprocess.CalledProcessError:
        shutil.rmtree(tree, ignore_errors=True)
        raise
    try:
        cases = [('model', openmp, threads, code)
                 for openmp, threads in ((False, 1), (True, 2))
                 for code in (tree, ROOT)]
        runs = round_robin(cases, n, steps, reps)
    finally:
        subprocess.run(['git', '-C', ROOT, 'worktree', 'remove', '--force',
                        tree], check=True)
    for case, r in runs.items():
        print('# model %s %s: %.3e s/step (median of %d)' % (
            'openmp' if case[1] else 'serial',
            rev if case[3] == tree else 'this checkout',
            statistics.median(x[0] for x in r), reps), flush=True)
    for openmp, threads, label in ((False, 1, 'serial'), (True, 2, 'openmp')):
        print('against %s %s %.3f' % (rev, label, median_ratio(
            runs, ('model', openmp, threads, ROOT),
            ('model', openmp, threads, tree))))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--quick', action='store_true',
                        help='5,000 particles, 3 repetitions (< 1 min)')
    parser.add_argument('--against', metavar='REV', default=None,
                        help="time the model's step against that of the "
                        'commit REV instead')
    args = parser.parse_args()
    n, steps, reps = (5000, 100, 3) if args.quick else (50000, 100, 5)
    if args.against:
        return against(args.against, n, steps, reps)
    labels = {(False, 1): 'serial', (True, 2): 'openmp', (True, 1): 'openmp1'}
    cases = [('model', False, 1), ('stock', False, 1), ('model', True, 2),
             ('stock', True, 2), ('model', True, 1)]
    if not args.quick:
        cases += [('model-2d', False, 1), ('stock-2d', False, 1)]
    runs = round_robin(cases, n, steps, reps)
    for (kind, openmp, threads), r in runs.items():
        print('# %s %s: %.3e s/step, %g evaluations/step (median of %d)'
              % (kind, labels[openmp, threads],
                 statistics.median(x[0] for x in r),
                 statistics.median(x[1] for x in r), reps), flush=True)

    def ratios(a, b):
        return median_ratio(runs, a, b)

    for openmp, threads in ((False, 1), (True, 2)):
        model, stock = ('model', openmp, threads), ('stock', openmp, threads)
        ratio = ratios(model, stock)
        evals = (statistics.median(x[1] for x in runs[stock]) /
                 statistics.median(x[1] for x in runs[model]))
        label = labels[openmp, threads]
        print('P1 %s %.3f' % (label, ratio))
        print('P1 %s-per-evaluation %.3f' % (label, ratio*evals))
    print('P2 %.3f' % ratios(('model', True, 1), ('model', True, 2)))
    if not args.quick:
        print('P1 serial-2d-search %.3f' % ratios(('model-2d', False, 1),
                                                  ('stock-2d', False, 1)))


if __name__ == '__main__':
    if len(sys.argv) > 1 and sys.argv[1] == '--child':
        run_child(sys.argv[2], int(sys.argv[3]), sys.argv[4:])
    else:
        main()
