"""The same small case on every backend gives the same answer.

The case is the two-phase hydrostatic tank of ``examples/hydrostatic_tank.py``
at ``--dp 0.01`` (200 water, 200 air, 276 wall particles) with dissolved
oxygen switched on, so that every equation of the scheme runs; 30 steps of a
fixed ``dt = 1e-5`` s (no adaptive step, so the step sequence is the same
everywhere). Each backend runs in its own process (PySPH's backend is chosen
at start-up); the last output is compared particle by particle, matched by
``gid`` (the OpenCL neighbour search reorders the arrays).

The water's DO starts at ``do_apps.wavy_do``, a field with curvature, so
that advection and diffusion act on it, not only the interfacial source
(until stop 41 it started at 0 everywhere; in 30 steps C moves by a
median 8.5e-4 mg/L 4 dp under the surface; the water's C differs from
serial by 9.5e-7 in single precision and 1.7e-16 in double).

The error of a field is measured against its largest magnitude in the serial
run: ``max|a - b| / max|a|``. Measured (PoCL 3.1 on the CPU, numpy 2.3.5):

* serial vs OpenMP (2 threads): 0 in every field (bitwise identical: each
  particle sums its neighbours in the same order); bound 1e-12.
* serial vs OpenCL, double precision (``--use-double``): <= 3e-14; bound
  1e-11.
* serial vs OpenCL, single precision (the default): <= 7.4e-5 (water u),
  x/y <= 4e-7; bound 1e-3.
* with ``--density-diffusion 0.1 --air-shifting 2`` (two equations the
  default case does not build; the air's position rate ``ax, ay``
  compared too): serial vs OpenMP 0, serial vs OpenCL double <= 8.8e-15
  (air ay; air rho 4e-16); same bounds.

(The OpenCL build needs every stage method written in its step class's own
body and no ``self`` attribute in a stage: see
``sphreaer_pysph.integrator.VerletStep``.)

Run ``python tests/test_backends.py <options of hydrostatic_tank.py>`` to
get the case by hand (that is what the tests run).
"""
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STEPS = 30
CASE = ['--dp', '0.01', '--oxygen', '--max-steps', str(STEPS),
        '--pfreq', str(STEPS), '--no-adaptive-timestep', '--timestep', '1e-5']
FIELDS = ['x', 'y', 'u', 'v', 'rho', 'p']
DO_FIELDS = ['C']

class BackendMismatch(AssertionError):
    """A backend ran but its answer is off (a run that crashes raises
    RunFailed instead)."""


class RunFailed(RuntimeError):
    pass


class BuildFailed(RunFailed):
    """The OpenCL compiler rejected the generated program."""


def run_case(outdir, *backend_args, timeout=900):
    """Run the case in a fresh interpreter; return the last output's data."""
    from pysph.solver.utils import get_files, load
    cmd = [sys.executable, os.path.abspath(__file__)] + CASE + [
        '-d', str(outdir)] + list(backend_args)
    env = dict(os.environ)
    env.setdefault('OMP_NUM_THREADS', '2')  # really threaded, even on 1 core
    env.setdefault('OMP_WAIT_POLICY', 'passive')  # see README
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=timeout)
    if proc.returncode != 0:
        cls = (BuildFailed if 'BUILD_PROGRAM_FAILURE' in proc.stderr
               else RunFailed)
        raise cls('%s failed (rc %d):\n%s\n%s' % (
            ' '.join(cmd), proc.returncode, proc.stdout[-4000:],
            proc.stderr[-8000:]))
    files = get_files(str(outdir))
    assert files, 'no output in %s' % outdir
    data = load(files[-1])
    assert int(data['solver_data']['count']) == STEPS, data['solver_data']
    return data


def relative_errors(ref, other, extra_fields=()):
    """{(array, field): max|a - b| / max|a|}, particles matched by gid;
    ``extra_fields``: (array, field) pairs compared besides FIELDS."""
    errors = {}
    assert sorted(ref['arrays']) == sorted(other['arrays'])
    for name, pa in ref['arrays'].items():
        pb = other['arrays'][name]
        ga, gb = pa.get('gid'), pb.get('gid')
        assert len(ga) == len(gb), name
        ia, ib = np.argsort(ga, kind='stable'), np.argsort(gb, kind='stable')
        assert np.array_equal(ga[ia], np.arange(len(ga))), name
        assert np.array_equal(gb[ib], np.arange(len(gb))), name
        fields = FIELDS + [f for f in DO_FIELDS if f in pa.properties] + \
            [f for a, f in extra_fields if a == name]
        for f in fields:
            a = pa.get(f)[ia].astype(np.float64)
            b = pb.get(f)[ib].astype(np.float64)
            assert np.all(np.isfinite(b)), (name, f)
            scale = np.max(np.abs(a))
            diff = np.max(np.abs(a - b))
            errors[(name, f)] = diff/scale if scale > 0 else diff
    return errors


def check(errors, bound, label):
    report = '\n'.join('  %-6s %-4s %.3e' % (k[0], k[1], v)
                       for k, v in sorted(errors.items()))
    print('%s: max |a-b|/max|a| per field\n%s' % (label, report))
    worst = max(errors, key=errors.get)
    if not errors[worst] <= bound:
        raise BackendMismatch(
            '%s: %s.%s differs by %.3e (bound %.1e)\n%s' % (
                label, worst[0], worst[1], errors[worst], bound, report))


@pytest.fixture(scope='module')
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp('serial')
    data = run_case(out)
    data['outdir'] = out
    return data


def test_the_case_moves_the_do(serial):
    """The compared C is not the source's alone: in the water below the
    air's reach (where only advection and diffusion act) C has moved from
    its start, by about D lap(C) t (1e-3 mg/L), far above round-off."""
    from pysph.solver.utils import get_files, load
    first = load(get_files(str(serial['outdir']))[0])['arrays']['water']
    last = serial['arrays']['water']
    ia = np.argsort(first.get('gid'))
    ib = np.argsort(last.get('gid'))
    deep = first.y[ia] < 0.1 - 0.04          # 4 dp under the surface
    moved = np.abs(last.C[ib] - first.C[ia])[deep]
    assert np.ptp(first.C) > 5.0
    print("median |C - C0| below the air's reach: %.3g mg/L"
          % np.median(moved))
    assert np.median(moved) > 1e-5, np.median(moved)


def test_openmp_matches_serial(serial, tmp_path):
    omp = run_case(tmp_path, '--openmp')
    check(relative_errors(serial, omp), 1e-12, 'serial vs OpenMP')


OPENCL_CASES = [
    pytest.param([], 1e-3, id='float32'),
    pytest.param(['--use-double'], 1e-11, id='float64'),
]


@pytest.mark.opencl
@pytest.mark.parametrize('extra, bound', OPENCL_CASES)
def test_opencl_matches_serial(serial, tmp_path, extra, bound):
    ocl = run_case(tmp_path, '--opencl', *extra)
    check(relative_errors(serial, ocl), bound, 'serial vs OpenCL %s' % extra)


#: The density diffusion (``--density-diffusion``) and the air's particle
#: shifting (``--air-shifting``), both off by default, are equations the
#: default case does not build: the same comparisons with them, and with
#: the air's position rate, which the shifting adds to.
OPTIONAL = ['--density-diffusion', '0.1', '--air-shifting', '2']
POSITION_RATE = [('air', 'ax'), ('air', 'ay')]


@pytest.fixture(scope='module')
def serial_optional(tmp_path_factory):
    return run_case(tmp_path_factory.mktemp('serial_optional'), *OPTIONAL)


def test_optional_terms_change_the_case(serial, serial_optional):
    """The comparisons below exercise the terms: with them the densities
    (the diffusion) and the air's position rate (the shifting) differ from
    the case without (measured after the 30 steps, relative to the
    largest: water rho 3.2e-4, air rho 4.8e-3, as with the diffusion alone;
    air ax and ay 1.2)."""
    errors = relative_errors(serial, serial_optional, POSITION_RATE)
    print(dict((k, '%.1e' % v) for k, v in errors.items()
               if k[1] in ('rho', 'ax', 'ay')))
    assert errors[('water', 'rho')] > 1e-9
    assert errors[('air', 'rho')] > 1e-9
    assert errors[('air', 'ax')] > 1e-6
    assert errors[('air', 'ay')] > 1e-6


def test_openmp_matches_serial_with_optional_terms(serial_optional,
                                                   tmp_path):
    omp = run_case(tmp_path, '--openmp', *OPTIONAL)
    check(relative_errors(serial_optional, omp, POSITION_RATE), 1e-12,
          'serial vs OpenMP, density diffusion and air shifting')


@pytest.mark.opencl
def test_opencl_matches_serial_with_optional_terms(serial_optional,
                                                   tmp_path):
    ocl = run_case(tmp_path, '--opencl', '--use-double', *OPTIONAL)
    check(relative_errors(serial_optional, ocl, POSITION_RATE), 1e-11,
          'serial vs OpenCL float64, density diffusion and air shifting')


def _main(argv):
    """The case's process: the hydrostatic tank, its water's DO starting
    at do_apps.wavy_do (so that every DO term acts), with gid = 0..n-1 on
    each array (to match particles after a reordering)."""
    sys.path.insert(0, os.path.join(ROOT, 'tests'))
    from do_apps import TankWithDO

    class NumberedTank(TankWithDO):
        def create_particles(self):
            particles = super().create_particles()
            for pa in particles:
                pa.gid[:] = np.arange(pa.get_number_of_particles())
                if pa.gpu is not None:  # arrays live on the device already
                    pa.gpu.push('gid')
            return particles

    NumberedTank().run(argv)


if __name__ == '__main__':
    _main(sys.argv[1:])
