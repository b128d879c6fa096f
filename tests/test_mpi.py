"""Distributed runs: PySPH's Zoltan engine on 2 MPI ranks against 1 rank.

Needs mpirun, mpi4py, pyzoltan and a PySPH built with Zoltan
(``pysph.parallel.parallel_manager``): ``make parallel`` installs them.
Without them these tests are skipped, and the skip says what is missing;
with ``SPHREAER_REQUIRE_MPI=1`` (set by CI) that is an error instead.

The scenes run as subprocesses (``tests/mpi_apps.py``), once with
``mpirun -np 2 --oversubscribe`` and once as a plain serial run, and are
compared from their final output files (with 2 ranks PySPH's "collected"
output: rank 0 writes every rank's particles to ``<fname>_0_<count>.hdf5``).

Tolerances. Both runs do the same floating-point operations except for the
order in which neighbour contributions are summed (a rank's remote particles
sit at the end of its arrays), so they differ by round-off grown by the
dynamics: measured after 1,000 steps of the dam break, 1e-15 relative in the
water's positions and C, 1e-10 in the air's velocities, 3e-16 in the DO
content. A decomposition error (a missing halo neighbour, a property not
migrated, a rank left out of the time step) changes the result by at least a
kernel contribution, 1e-4 relative or more: before the fix in
``VerletIntegrator.compute_h_minimum`` the 2-rank channel's wall density was
off by 1.5% and its time by 3% after 1,000 steps. The probe tolerance, 1e-6
relative (1e-6 dp for lengths), sits 6 orders above the round-off and 2
below the smallest error of that kind; totals are held to 1e-8 relative.
"""
import functools
import json
import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

pytestmark = pytest.mark.mpi

REQUIRE_MPI = os.environ.get('SPHREAER_REQUIRE_MPI', '') not in ('', '0')
HERE = os.path.dirname(os.path.abspath(__file__))
RUNNER = os.path.join(HERE, 'mpi_apps.py')
GUARD_APP = os.path.join(HERE, 'guard_apps.py')
SCRIPT = os.path.join(os.path.dirname(sys.executable), 'sphreaer')
RANKS = 2
#: A run's limit (s). Each takes 30-110 s on an idle 2-core machine; ci23
#: (stop 14) hit 300 s in five of them with two long simulations beside
#: the tests. The limit only stops a hung run (a deadlocked rank), so it
#: has room for a loaded machine.
TIMEOUT = 900

#: The dam break with DO and the interfacial source on (so the DO content
#: changes, through air-water pairs that straddle the ranks).
DAM_BREAK = ['--dp', '0.0125', '--oxygen', '--max-steps', '1000',
             '--pfreq', '250']
#: The channel; RCB cuts it across x, so the inflow buffer lies on one rank
#: and the other rank never owns an inflow particle.
CHANNEL = ['--max-steps', '1000', '--pfreq', '500']
CHANNEL_MPI = ['--zoltan-lb-method', 'RCB']

REL = 1e-8      # totals: water mass, DO content
PROBE = 1e-6    # probes, relative (lengths: in units of dp)


@functools.lru_cache(maxsize=None)
def mpi_unavailable():
    """None when 2-rank runs are possible, else why not (a string)."""
    for name in ('mpirun', 'mpiexec'):
        if shutil.which(name):
            break
    else:
        return 'no mpirun or mpiexec on PATH (apt-get install openmpi-bin)'
    # In a subprocess: importing the parallel manager initialises MPI.
    probe = subprocess.run(
        [sys.executable, '-c',
         'import mpi4py, pyzoltan, pysph, pysph.parallel.parallel_manager\n'
         'assert pysph.in_parallel(), "pysph.in_parallel() is false"'],
        capture_output=True, text=True, timeout=120)
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ['?'])[-1]
        return ('PySPH has no MPI engine in %s (%s); install it with '
                '`make parallel`' % (sys.prefix, last))
    return None


def mpirun():
    return shutil.which('mpirun') or shutil.which('mpiexec')


@pytest.fixture(scope='module', autouse=True)
def need_mpi():
    reason = mpi_unavailable()
    if reason is None:
        return
    if REQUIRE_MPI:
        pytest.fail('SPHREAER_REQUIRE_MPI=1 but ' + reason, pytrace=False)
    pytest.skip('MPI unavailable: ' + reason)


def environment():
    env = dict(os.environ)
    env.setdefault('OMP_WAIT_POLICY', 'passive')
    env.setdefault('OMP_NUM_THREADS', '1')
    # Open MPI: yield instead of spinning while waiting, so 2 ranks on a
    # 2-core machine that is also running something else still progress
    # (other MPIs ignore the variable).
    env.setdefault('OMPI_MCA_mpi_yield_when_idle', '1')
    if os.geteuid() == 0:
        # Open MPI refuses to start as root without these (CI runs as root).
        env.setdefault('OMPI_ALLOW_RUN_AS_ROOT', '1')
        env.setdefault('OMPI_ALLOW_RUN_AS_ROOT_CONFIRM', '1')
    return env


def launch(args, ranks, cwd=None, timeout=TIMEOUT):
    """Run ``args`` (a command line) on ``ranks`` ranks (1: no mpirun);
    (CompletedProcess, wall seconds)."""
    if ranks > 1:
        args = [mpirun(), '-np', str(ranks), '--oversubscribe'] + args
    start = time.perf_counter()
    proc = subprocess.run([str(a) for a in args], cwd=cwd, env=environment(),
                          capture_output=True, text=True, timeout=timeout)
    return proc, time.perf_counter() - start


def check(proc):
    assert proc.returncode == 0, 'exit %d\n--- stdout\n%s\n--- stderr\n%s' % (
        proc.returncode, proc.stdout[-3000:], proc.stderr[-3000:])
    return proc


def run_scene(name, out, ranks, extra=()):
    """Run scene ``name`` of mpi_apps.py into ``out``; its budget.json, with
    the wall time added."""
    proc, wall = launch([sys.executable, RUNNER, name, '-d', out, '-q'] +
                        list(extra), ranks)
    check(proc)
    with open(os.path.join(out, 'budget.json')) as f:
        result = json.load(f)
    result['wall'] = wall
    result['files'] = [os.path.join(out, f) for f in result['files']]
    return result


def load(path):
    from pysph.solver.utils import load as pysph_load
    return pysph_load(path)


def do_content(water):
    return float(np.sum(water.m*water.C/water.rho))


def relative(a, b):
    return abs(a - b)/abs(b)


def check_files(run, name, ranks):
    """The run had ``ranks`` ranks and wrote the output files PySPH names
    for that: ``<fname>_<count>`` serial, ``<fname>_0_<count>`` collected
    by rank 0 under MPI (N serial copies would write the former)."""
    assert run['size'] == ranks, run
    prefix = name + ('_0_' if ranks > 1 else '_')
    names = [os.path.basename(f) for f in run['files']]
    assert len(names) >= 2, names
    for f in names:
        assert f.startswith(prefix) and f[len(prefix):-5].isdigit(), names


def final_state(run):
    data = load(run['files'][-1])
    return data['solver_data'], data['arrays']


# ---------------------------------------------------------------------------
# Two-phase dam break with DO.

@pytest.fixture(scope='module')
def dam_break(tmp_path_factory):
    serial = run_scene('dam_break_do', tmp_path_factory.mktemp('db1'), 1,
                       DAM_BREAK)
    parallel = run_scene('dam_break_do', tmp_path_factory.mktemp('db2'),
                         RANKS, DAM_BREAK)
    print('\ndam break, 1000 steps: 1 rank %.1f s, %d ranks %.1f s (wall, '
          'with start-up)' % (serial['wall'], RANKS, parallel['wall']))
    return serial, parallel


def test_dam_break_do_runs_distributed(dam_break):
    serial, parallel = dam_break
    check_files(serial, 'dam_break_do', 1)
    check_files(parallel, 'dam_break_do', RANKS)
    _, arrays = final_state(parallel)
    # Every rank owned particles of every array at the end: the comparison
    # below is between a decomposed run and a serial one.
    for name, pa in arrays.items():
        owners = np.bincount(pa.pid, minlength=RANKS)
        assert len(owners) == RANKS and (owners > 0).all(), (name, owners)


def test_dam_break_do_totals_match(dam_break):
    serial, parallel = dam_break
    sd1, a1 = final_state(serial)
    sd2, a2 = final_state(parallel)
    assert int(sd1['count']) == int(sd2['count']) == 1000
    assert relative(float(sd2['t']), float(sd1['t'])) < REL
    assert sorted(a1) == sorted(a2)
    for name in a1:
        assert a1[name].get_number_of_particles() == \
            a2[name].get_number_of_particles(), name
    w1, w2 = a1['water'], a2['water']
    assert relative(np.sum(w2.m), np.sum(w1.m)) < REL
    do1, do2 = do_content(w1), do_content(w2)
    assert relative(do2, do1) < REL, (do1, do2)
    # The interfacial source did act: the comparison is not of a constant.
    do0 = do_content(load(serial['files'][0])['arrays']['water'])
    assert relative(do1, do0) > 1e-3, (do0, do1)


def test_dam_break_do_probes_match(dam_break):
    serial, parallel = dam_break
    _, a1 = final_state(serial)
    _, a2 = final_state(parallel)
    w1, w2 = a1['water'], a2['water']
    dp = float(DAM_BREAK[DAM_BREAK.index('--dp') + 1])
    # The flow moved (the probes are not the initial state).
    assert np.abs(w1.u).max() > 0.1
    assert relative(w2.C.mean(), w1.C.mean()) < PROBE
    assert abs(w2.y.max() - w1.y.max()) < PROBE*dp
    assert abs(w2.x.max() - w1.x.max()) < PROBE*dp
    # Particle by particle: the serial run keeps the creation order, the
    # parallel one numbers the particles by it (gid).
    order = np.argsort(w2.gid)
    assert (w2.gid[order] == np.arange(len(order))).all()
    assert np.abs(w2.x[order] - w1.x).max() < PROBE*dp
    assert np.abs(w2.y[order] - w1.y).max() < PROBE*dp
    assert np.abs(w2.C[order] - w1.C).max() < PROBE*np.abs(w1.C).max()


# ---------------------------------------------------------------------------
# Channel with inflow buffer and outflow (sphreaer_pysph.inflow).

@pytest.fixture(scope='module')
def channel(tmp_path_factory):
    serial = run_scene('channel', tmp_path_factory.mktemp('ch1'), 1, CHANNEL)
    parallel = run_scene('channel', tmp_path_factory.mktemp('ch2'), RANKS,
                         CHANNEL + CHANNEL_MPI)
    return serial, parallel


def water_budget(run):
    """(stored change, in - out) of the water, summed over the ranks."""
    first = load(run['files'][0])['arrays']['water']
    last = load(run['files'][-1])['arrays']['water']
    stored = float(np.sum(last.m) - np.sum(first.m))
    return stored, run['mass_in']['water'] - sum(run['mass_out'].values())


def test_channel_runs_with_a_rank_without_inflow(channel):
    _, parallel = channel
    check_files(parallel, 'channel', RANKS)
    # One rank never owned an inflow particle (after the first load
    # balance), the other fed all the inflow.
    most = parallel['local_inlet_most']
    assert min(most) == 0, ('every rank owned inflow particles %s: the '
                            'empty-rank case was not exercised' % most)
    assert sum(c > 0 for c in parallel['local_count_in']) >= 1
    assert parallel['count_in'] == sum(parallel['local_count_in'])


def test_channel_water_budget_closes_on_ranks(channel):
    serial, parallel = channel
    for run in (serial, parallel):
        stored, net = water_budget(run)
        assert run['count_in'] > 0 and sum(run['mass_out'].values()) > 0
        # Particle masses are 0.1 kg/m: the sums are exact to round-off.
        assert stored == pytest.approx(net, abs=1e-9), run
    # ... and the ranks together fed and drained what the serial run did.
    assert parallel['count_in'] == serial['count_in']
    assert relative(parallel['mass_in']['water'],
                    serial['mass_in']['water']) < REL
    for name, out in serial['mass_out'].items():
        assert relative(parallel['mass_out'][name], out) < REL
    # The discharges, from every rank's crossings (FlowBoundaries.discharge).
    q_in, q_out = serial['discharge']
    assert q_in > 0 and q_out > 0
    assert relative(parallel['discharge'][0], q_in) < REL
    assert relative(parallel['discharge'][1], q_out) < REL
    sd1, a1 = final_state(serial)
    sd2, a2 = final_state(parallel)
    assert relative(float(sd2['t']), float(sd1['t'])) < REL
    for name in a1:
        assert a1[name].get_number_of_particles() == \
            a2[name].get_number_of_particles(), name


# ---------------------------------------------------------------------------
# The sphreaer command and the blow-up guard under mpirun.

def test_sphreaer_run_under_mpirun(tmp_path):
    if not os.path.exists(SCRIPT):
        pytest.skip('console script %s not installed (pip install -e .)'
                    % SCRIPT)
    out = tmp_path / 'tank'
    proc, _ = launch([SCRIPT, 'run', 'hydrostatic_tank', '--max-steps', '20',
                      '--dp', '0.01', '-d', out], RANKS, cwd=tmp_path)
    check(proc)
    text = proc.stdout + proc.stderr
    for rank in range(RANKS):
        assert 'Rank %d:' % rank in text, text[-2000:]
    with open(out / 'hydrostatic_tank.info') as f:
        info = json.load(f)
    assert info['completed'] is True
    assert info['args'] == ['--max-steps', '20', '--dp', '0.01', '-d',
                            str(out)]
    # One collected file per dump, written by rank 0, holding every rank's
    # particles; no per-rank or serial-named files.
    files = sorted(p.name for p in out.glob('hydrostatic_tank_*.hdf5'))
    assert files == ['hydrostatic_tank_0_00000.hdf5',
                     'hydrostatic_tank_0_00020.hdf5'], files
    first = load(str(out / files[0]))['arrays']
    last = load(str(out / files[-1]))['arrays']
    owners = set()
    for name, pa in last.items():
        assert pa.get_number_of_particles() == \
            first[name].get_number_of_particles() > 0
        owners.update(int(p) for p in pa.pid)
    assert sorted(owners) == list(range(RANKS))


def test_tracers_are_refused_on_two_ranks(tmp_path):
    """The DO tracers run on one rank only: refused before compiling, on
    MPI's own count of ranks (the launcher's variables removed)."""
    out = tmp_path / 'cheng'
    proc, _ = launch(['env', '-u', 'OMPI_COMM_WORLD_SIZE', '-u', 'PMI_SIZE',
                      sys.executable, '-m', 'sphreaer_pysph.cli', 'run',
                      'cheng_spillway', '--tracer-thetas', '0.2', '-d', out],
                     RANKS, cwd=tmp_path)
    assert proc.returncode != 0
    assert ('--tracer-thetas runs on one MPI rank only (%d ranks here)'
            % RANKS) in proc.stderr, proc.stderr[-2000:]
    assert 'Traceback' not in proc.stderr
    assert not list(out.glob('*.hdf5'))


@pytest.mark.parametrize('flag', [['--continue'],
                                  ['--restart-file', 'nowhere.hdf5']])
def test_restarts_are_refused_on_two_ranks(tmp_path, flag):
    """PySPH 1.0b2 restores a restart's time and step on rank 0 only, so
    a restart on several ranks is refused before compiling (and before the
    file is read), on MPI's own count of ranks."""
    out = tmp_path / 'cheng'
    proc, _ = launch(['env', '-u', 'OMPI_COMM_WORLD_SIZE', '-u', 'PMI_SIZE',
                      sys.executable, '-m', 'sphreaer_pysph.cli', 'run',
                      'cheng_spillway', '-d', out] + flag, RANKS,
                     cwd=tmp_path)
    assert proc.returncode != 0
    assert ('--restart-file and --continue run on one MPI rank only (%d '
            'ranks here)' % RANKS) in proc.stderr, proc.stderr[-2000:]
    assert 'Traceback' not in proc.stderr
    assert not list(out.glob('*.hdf5'))


def test_blow_up_on_one_rank_stops_every_rank(tmp_path):
    """A particle far outside the tank, seen by one rank's guard: every
    rank stops with the message (before the collective fix, the other rank
    waited for ever)."""
    proc, wall = launch([sys.executable, GUARD_APP, '--spoil', 'far', '--dp',
                         '0.01', '--max-steps', '50', '-d', tmp_path, '-q'],
                        RANKS, timeout=120)
    assert proc.returncode != 0
    text = proc.stdout + proc.stderr
    assert 'NumericalBlowUp' in text and 'far outside the domain' in text
    assert 'on rank' in text
    # written once, by rank 0, with the rank that saw it
    from sphreaer_pysph.guard import read_blow_up
    cause = read_blow_up(str(tmp_path))['cause']
    assert cause.startswith('on rank') and 'far outside the domain' in cause


# ---------------------------------------------------------------------------
# A spillway scene on 2 ranks: both phases' inflow and outlet buffers.

@pytest.mark.parametrize('walls, extra', [
    ('dynamic', []), ('fluid', ['--air-shifting', '2'])],
    ids=['dynamic', 'fluid-shifting'])
def test_cheng_scene_on_two_ranks(tmp_path, walls, extra):
    """The Cheng scene (dp = 0.008, 3 ms: warm-started water reaches the
    outlet, air leaves there) on 2 ranks against 1: the same particles per
    array (the outlets' too: a particle that crossed into an outlet on
    the other rank is found there), the same water and air mass and the
    water's DO content, and the mass budgets of both phases closed. Both
    wall pressures: 'fluid' extrapolates on the
    ghost walls too (docs/scenes.md). The 'fluid' run has the air's
    shifting on too (one pair of runs for both, to save one of the default
    test run's longest tests), whose group of its own runs on the remote
    particles (real=False), so that the step's group finds the shifts of
    every neighbour."""
    if not os.path.exists(SCRIPT):
        pytest.skip('console script %s not installed' % SCRIPT)
    from pysph.solver.utils import get_files, load
    # The skimming warm start: its water (1.74 m/s at the toe) reaches the
    # outlet within these 3 ms; the default viscous film's (0.56 m/s) did
    # not with the 'fluid' walls (CI of stop 14), and the test needs
    # particles crossing into both outlets. Table 2's q as printed: the
    # flow these tolerances were measured on, and fewer particles.
    args = ['run', 'cheng_spillway', '--dp', '0.008', '--tf', '0.003',
            '--output-interval', '0.001', '-q', '--wall-pressure', walls,
            '--warm-start-film', 'skimming', '--reading', 'printed'] + extra
    out = {}
    for ranks in (1, RANKS):
        d = tmp_path/('r%d' % ranks)
        proc, _ = launch([SCRIPT] + args + ['-d', d], ranks, cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr[-3000:]
        res = json.loads((d/'results.json').read_text())
        last = load(get_files(str(d))[-1])['arrays']
        out[ranks] = (res, dict((n, (pa.get_number_of_particles(),
                                     float(np.sum(pa.m)),
                                     pa.p[np.argsort(pa.gid)]
                                     if n == 'wall' else None,
                                     float(np.sum(pa.m*pa.C/pa.rho))
                                     if 'C' in pa.properties else 0.0))
                                for n, pa in last.items()))
    (r1, a1), (r2, a2) = out[1], out[RANKS]
    for name in a1:
        assert a1[name][0] == a2[name][0], name
    # Per phase (the phase's array and its buffers). The mass is exact. The
    # DO content is not held to REL: the round-off difference of the two
    # runs grows in this violent flow (air at 10 m/s at the outlet) until a
    # particle crosses the outflow section one step apart, and its C,
    # frozen in the outlet, then differs by one step's change. Measured
    # 8e-8 relative on the 2-particle outlet in one run and 2.4e-7 on the
    # water phase in another; a decomposition error (a lost particle, a
    # missing halo) is at least 1e-4 (module docstring).
    phases = {'water': ('water', 'inlet', 'outlet'),
              'air': ('air', 'air_inlet', 'air_outlet')}
    # (The air's arrays carry no C: their DO content is asserted to be 0
    # in both runs, the water's compared.
    # The outlet's v = 0 was asserted here until stop 47, but the outlets
    # set it themselves, inflow.FlowBoundaries._follow: it could not fail.)
    for phase, names in phases.items():
        for k, rel in ((1, REL), (3, 1e-5)):
            if phase == 'air' and k == 3:
                assert all(a1[n][3] == a2[n][3] == 0.0 for n in names)
                continue
            v1 = sum(a1[n][k] for n in names)
            v2 = sum(a2[n][k] for n in names)
            assert v1 > 0.0, (phase, k)
            assert v2 == pytest.approx(v1, rel=rel, abs=1e-12), (phase, k)
    assert a1['outlet'][0] > 0 and a1['air_outlet'][0] > 0
    # With 'fluid' the walls' pressure of both runs, wall particle by wall
    # particle: measured 0.12 Pa apart at most, 0.14 Pa with the air's
    # shifting on (range -1.1e4..2.2e4 Pa, the round-off of two runs in
    # this flow); a ghost wall missing fluid neighbours would be off by
    # the pressure itself. (The dynamic walls
    # integrate their density, and c0^2 turns its round-off into up to
    # 18.5 Pa, measured; nothing extrapolates there.)
    if walls == 'fluid':
        assert np.abs(a2['wall'][2] - a1['wall'][2]).max() < 10.0
    for r in (r1, r2):
        for phase in ('water', 'air'):
            assert abs(r['budgets'][phase]['closure']) < 1e-9
        # the DO budget too: source and buffer exchange summed over ranks
        do = r['budgets']['do']
        assert do['source'] > 0
        assert abs(do['closure']) <= 1e-9*do['source']
    # the processor time, a collective sum, is there on both
    assert r1['cpu_from_step'] == r2['cpu_from_step'] == 0
    assert r1['cpu_time'] > 0 and r2['cpu_time'] > 0
