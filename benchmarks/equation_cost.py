"""Where a force evaluation of the full model spends its time, equation by
equation.

    python benchmarks/equation_cost.py [--quick]

On the two-phase block of ``step_cost.py`` (about 50,000 fluid particles;
5,000 with --quick), with some random velocity, it times PySPH's
``SPHEvaluator`` (Cython, serial, neighbours cached once) on the scheme's
equations, then on the same equations with one term taken out at a time,
and the rebuild of the neighbour cache (``SPHEvaluator.update`` then an
evaluation, less an evaluation: what a moving step pays on top). All
variants are compiled first and timed round robin, 7 rounds of 5
evaluations each. Each line: the variant, its median seconds per
evaluation and last its share of the full evaluation, ``1 - variant/full``
(for the cache, ``rebuild/full``), measured in the same run.
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

#: (label, the Equation classes taken out)
VARIANTS = (
    ('full', ()),
    ('pressure gradient', ('PressureGradientTwoPhase',)),
    ('artificial viscosity', ('MonaghanArtificialViscosity',)),
    ('continuity', ('ContinuityEquation',)),
    ('DO (advection, diffusion, counts, source)',
     ('DOAdvection', 'DODiffusion', 'FluidNeighbourCount',
      'InterfacialSource')),
    ('cohesion', ('Cohesion',)),
    ('XSPH', ('XSPHCorrectionForLeapFrog',)),
    ('time-step criteria', ('TimeStepCriteria',)),
)


def arrays(scheme, n, dp=0.005):
    from step_cost import block
    from sphreaer_pysph.particles import make_phase
    side, (xf, yf), (xs, ys) = block(n, dp)
    water = yf < side/2
    pas = [make_phase('water', xf[water], yf[water], rho=1000.0, dp=dp,
                      hdx=1.225),
           make_phase('air', xf[~water], yf[~water], rho=1.09, dp=dp,
                      hdx=1.225),
           make_phase('wall', xs, ys, rho=1000.0, dp=dp, hdx=1.225)]
    scheme.setup_properties(pas)
    rng = np.random.default_rng(0)
    for pa in pas[:2]:
        n_pa = pa.get_number_of_particles()
        pa.u[:] = 0.1*rng.standard_normal(n_pa)
        pa.v[:] = 0.1*rng.standard_normal(n_pa)
    return pas


def without(groups, names):
    from pysph.sph.equation import Group
    return [Group(equations=[e for e in g.equations
                             if type(e).__name__ not in names], real=g.real)
            for g in groups]


def median_seconds(fn, reps=7, inner=5):
    fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        for _ in range(inner):
            fn()
        times.append((time.perf_counter() - t0)/inner)
    return statistics.median(times)


def main():
    from pysph.tools.sph_evaluator import SPHEvaluator
    from sphreaer_pysph import ReaerationScheme
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--quick', action='store_true',
                   help='5,000 particles')
    n = 5000 if p.parse_args().quick else 50000
    evals = {}
    for label, names in VARIANTS:     # compile everything first
        s = ReaerationScheme(water='water', air='air', solids=['wall'],
                             dim=2, dp=0.005, c0_water=10.0)
        evals[label] = SPHEvaluator(
            arrays(s, n), without(s.get_equations(), names), dim=2,
            kernel=s.default_kernel(2), backend='cython')
        evals[label].evaluate(0.0, 1e-5)
    full = evals['full']

    def moved():
        full.update()       # the cache is rebuilt at the next evaluation
        full.evaluate(0.0, 1e-5)

    # Round robin, so that a change in the machine's load hits all alike.
    times = dict((label, []) for label in list(evals) + ['rebuild'])
    for _ in range(7):
        for label, ev in evals.items():
            times[label].append(median_seconds(
                lambda: ev.evaluate(0.0, 1e-5), reps=1))
        times['rebuild'].append(median_seconds(moved, reps=1))
    med = dict((k, statistics.median(v)) for k, v in times.items())
    t = med['full']
    print('full evaluation %.4e s' % t)
    print('neighbour cache rebuild %.4e s %.3f' % (med['rebuild'] - t,
                                                    med['rebuild']/t - 1.0))
    for label, _ in VARIANTS[1:]:
        print('%s %.4e s %.3f' % (label, med[label], 1.0 - med[label]/t))


if __name__ == '__main__':
    main()
