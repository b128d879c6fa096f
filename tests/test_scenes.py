"""The spillway scenes end to end: bad input refused before compiling, a
short run of each scene writes results.json and plots, ``sphreaer report``
rebuilds them, the open boundaries keep the budgets."""
import copy
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest
from pysph.solver.utils import get_files, load

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def sphreaer(*args, timeout=900):
    env = dict(os.environ, OMP_WAIT_POLICY='passive')
    return subprocess.run([sys.executable, '-m', 'sphreaer_pysph.cli'] +
                          [str(a) for a in args], capture_output=True,
                          text=True, timeout=timeout, env=env)


@pytest.mark.parametrize('name, args, word', [
    ('cheng_spillway', ['--q', '0'], '--q'),
    ('cheng_spillway', ['--q', '-0.01'], '--q'),
    ('cheng_spillway', ['--dp', '0.05'], 'too coarse'),
    ('cheng_spillway', ['--reading', 'printed', '--dp', '0.01'],
     'too coarse'),
    ('cheng_spillway', ['--dp', '-1'], '--dp'),
    ('cheng_spillway', ['--air-band', '0.01'], '--air-band'),
    # the head over the crest is q's: both are named
    ('cheng_spillway', ['--tank-depth', '0.05'],
     '--tank-depth 0.05 m at --q 0.168 m^2/s: the tank is too shallow'),
    ('cheng_spillway', ['--output-interval', '0'], '--output-interval'),
    ('cheng_spillway', ['--output-interval', 'inf'], '--output-interval'),
    ('cheng_spillway', ['--tf', '0'], '--tf'),
    ('chanson_chute', ['--tf', '-1'], '--tf'),
    ('cheng_spillway', ['--tf', 'nan'], '--tf'),
    # PySPH divides by it at every step
    ('chanson_chute', ['--pfreq', '0'], '--pfreq'),
    # E20 needs the temperature at which Cs is the saturation: refused
    # before the run, not when its results are written
    ('cheng_spillway', ['--Cs', '20'], '--Cs'),
    ('cheng_spillway', ['--Cs', '0'], '--Cs'),
    ('chanson_chute', ['--dp', '0.03'], 'too coarse'),
    ('chanson_chute', ['--tank-depth', '0.1'],
     '--tank-depth 0.1 m at --q 0.058 m^2/s: the weir (-0.0050 m high)'),
    ('cheng_spillway', ['--c0-air', '-3'], '--c0-air'),
    ('cheng_spillway', ['--air-band', '0.6'], '--air-band'),
    ('cheng_spillway', ['--air-inflow-speed', '-1'], '--air-inflow-speed'),
    ('cheng_spillway', ['--average-from', '5'], '--average-from'),
    # the outflow 5 dp before the floor's end and >= 2 dp past the toe
    ('cheng_spillway', ['--dp', '0.008', '--downstream-length', '0.05'],
     '--downstream-length'),
    # the hc reading's air band meets the floor 0.075 m past the toe
    ('cheng_spillway', ['--dp', '0.008', '--downstream-length', '0.07'],
     'longer --downstream-length'),
    ('chanson_chute', ['--downstream-length', '-1'], '--downstream-length'),
    ('cheng_spillway', ['--wall-pressure', 'fluid', '--reset-wall-density'],
     '--reset-wall-density'),
    # PySPH's space-filling-curve searches segfault on these scenes
    ('cheng_spillway', ['--nnps', 'sfc'], '--nnps'),
    ('chanson_chute', ['--nnps', 'strat_sfc'], '--nnps'),
    # a GPU search on the CPU: PySPH's own setup fails (UnboundLocalError)
    ('cheng_spillway', ['--nnps', 'gpu_octree'], 'gpu_octree'),
    # the walls, buffers and probes are sized for the paper's kernel
    ('cheng_spillway', ['--kernel', 'QuinticSpline'], 'WendlandQuintic'),
    ('chanson_chute', ['--kernel', 'CubicSpline'], 'WendlandQuintic'),
    # the open boundaries work on the host arrays only
    ('cheng_spillway', ['--opencl'], 'CPU only'),
    ('chanson_chute', ['--cuda'], 'CPU only'),
    # inf passes a bare "> 0" but is no length or speed (stop 46)
    ('cheng_spillway', ['--q', 'inf'], '--q'),
    ('cheng_spillway', ['--tank-depth', 'inf'], '--tank-depth'),
    ('cheng_spillway', ['--downstream-length', 'inf'], '--downstream-length'),
    ('cheng_spillway', ['--air-inflow-speed', 'inf'], '--air-inflow-speed'),
    ('cheng_spillway', ['--wall-relaxation', 'inf'], '--wall-relaxation'),
    # a reservoir deeper than its pool's height above the toe's floor
    ('cheng_spillway', ['--tank-depth', '5'], 'below the downstream floor'),
    ('chanson_chute', ['--tank-depth', '2'], 'below the downstream floor'),
    # the viscous warm start's film is the artificial viscosity's
    ('cheng_spillway', ['--alpha', '0'], '--warm-start-film viscous'),
    ('cheng_spillway', ['--xsph-eps', '1.5'], '--xsph-eps'),
    # more background pressure than the air can hold
    ('cheng_spillway', ['--p-b', '1e6'], '--p-b'),
    # every output time is listed before the run
    ('cheng_spillway', ['--output-interval', '1e-9'], '--output-interval'),
])
def test_bad_input_one_line_before_compiling(tmp_path, name, args, word):
    out = tmp_path/'out'
    proc = sphreaer('run', name, '-d', out, *args, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and word in lines[0], proc.stderr
    assert not list(out.glob('*.hdf5'))


def test_unknown_choice_is_argparse_error(tmp_path):
    """An unknown choice of a scheme option: argparse's usage line and one
    error line naming the option and the choices, status 2."""
    proc = sphreaer('run', 'cheng_spillway', '-d', tmp_path/'out',
                    '--wall-pressure', 'ghost', timeout=120)
    assert proc.returncode == 2, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert '--wall-pressure' in last and "'fluid'" in last
    assert 'Traceback' not in proc.stderr


def test_unwritable_output_folder(tmp_path):
    blocker = tmp_path/'file'
    blocker.write_text('not a folder')
    proc = sphreaer('run', 'cheng_spillway', '-d', blocker/'out',
                    timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert 'output folder' in proc.stderr.strip().splitlines()[-1]


def test_alpha_zero_with_another_warm_start_is_accepted():
    """Only the viscous film needs the artificial viscosity."""
    for args in (['--warm-start-film', 'skimming'], ['--no-warm-start']):
        assert _cheng(['--alpha', '0'] + args).scheme.alpha == 0.0


def _cheng(args):
    """The Cheng scene configured from the command line ``args``, as
    PySPH's Application does before it builds particles and equations."""
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    app = ChengScene()
    app.args = args
    app._parse_command_line(force=True)
    app.scheme.consume_user_options(app.options)
    app.consume_user_options()
    app.configure_scheme()
    return app


@pytest.mark.parametrize('args, q, tank, band', [
    ([], 0.168, 0.3, 0.15),
    (['--reading', 'hc'], 0.168, 0.3, 0.15),
    (['--reading', 'printed'], 0.0168, 0.1, None),
    # the options given override the reading's
    (['--reading', 'printed', '--q', '0.02'], 0.02, 0.1, None),
    (['--tank-depth', '0.35', '--air-band', '0.18'], 0.168, 0.35, 0.18),
])
def test_reading_of_table2_q_sets_the_defaults(args, q, tank, band):
    """--reading picks Table 2's q as the paper's hc gives it (0.168
    m^2/s, the default) or as printed (0.0168), with the reservoir and air
    band of each (None: the scene's 1.6 dc, at least dc/2 + 6 dp); the
    critical depth follows q, and results.json's parameters carry all."""
    app = _cheng(['--dp', '0.008'] + args)
    g = app.geometry
    assert app.q == q and g.q == q
    assert g.dc == pytest.approx((q*q/9.81)**(1/3), rel=5e-3)
    if band is None:
        band = max(1.6*g.dc, 0.5*g.dc + 6*0.008)
    assert app.air_band == pytest.approx(band, rel=1e-12)
    p = app.parameters()
    assert (p['q'], p['tank_depth']) == (q, tank)
    assert p['reading'] == ('printed' if 'printed' in args else 'hc')


@pytest.mark.parametrize('args, openmp', [
    ([], False), (['--openmp'], True), (['--openmp', '--no-openmp'], False),
    (['--no-openmp'], False)])
def test_parameters_say_whether_the_run_uses_openmp(args, openmp):
    """results.json's ``openmp`` follows --openmp (compyle's option) and
    PySPH's --no-openmp over it (until stop 40 it was always False)."""
    assert _cheng(['--dp', '0.008'] + args).parameters()['openmp'] is openmp


def test_parameters_carry_the_air_inflow_speed():
    """results.json's ``air_inflow_speed`` is the air buffer's speed: the
    water's q/depth by default, --air-inflow-speed when given (until stop
    41 it was not recorded)."""
    for args, built in (([], None), (['--air-inflow-speed', '0.3'], 0.3)):
        app = _cheng(['--dp', '0.008'] + args)
        air_inlet = [pa for pa in app.create_particles()
                     if pa.name == 'air_inlet'][0]
        speed = app.parameters()['air_inflow_speed']
        assert np.all(air_inlet.u == speed)
        assert speed == (app.inflow_velocity if built is None else built)


@pytest.mark.parametrize('reading, q', [('hc', 0.168),
                                        ('printed', 0.0168)])
@pytest.mark.parametrize('dp', [0.004, 0.006, 0.008])
def test_inflow_buffer_feeds_q(dp, reading, q):
    """The water buffer moves at U = q/(rows dp), so that its particles
    (rho0 dp^2 each) feed exactly rho0 q, at either reading of Table 2's
    q; its rows are those the scene builds."""
    app = _cheng(['--dp', str(dp), '--reading', reading])
    inlet = [pa for pa in app.create_particles() if pa.name == 'inlet'][0]
    rows = len(np.unique(np.round(inlet.y/dp, 6)))
    assert rows == app.inflow_rows
    U = inlet.u[0]
    assert np.all(inlet.u == U)
    fed = U*np.sum(inlet.m)/app.buffer_length/1000.0  # m^2/s
    assert fed == pytest.approx(q, rel=1e-12)


@pytest.mark.parametrize('length, reading', [(None, 'hc'),
                                             (0.06, 'printed')])
def test_downstream_length_moves_the_floor_end_and_the_outflow(length,
                                                               reading):
    """--downstream-length sets the floor past the toe: the geometry ends
    that far past the toe, the outflow stays 5 dp before the end, the walls
    run to the end, the warm start's water stops before the outflow and
    results.json's parameters carry the length. (0.06 m is item 13's
    floor, at the printed q: the hc reading's 0.15 m air band meets the
    floor 0.075 m past the toe.)"""
    dp = 0.008
    app = _cheng(['--dp', str(dp), '--reading', reading] + (
        [] if length is None else ['--downstream-length', str(length)]))
    g = app.geometry
    expected = 0.2 if length is None else length     # ChengSpillway's default
    assert g.x_end - g.toe[0] == pytest.approx(expected, abs=1e-12)
    assert g.x_end - app.x_out == pytest.approx(5*dp, abs=1e-12)
    assert app.parameters()['downstream_length'] == pytest.approx(expected)
    arrays = {pa.name: pa for pa in app.create_particles()}
    wall = arrays['wall']
    floor = np.abs(wall.y - g.toe[1]) < 3*dp
    assert wall.x[floor].max() >= g.x_end - dp
    # the warm start's water ends at the outflow; the air fills the duct
    # to the floor's end (what is past the outflow moves to its buffer on
    # the first step)
    assert arrays['water'].x.max() < app.x_out
    assert app.x_out < arrays['air'].x.max() < g.x_end
    # the outlet buffers fill from the outflow as the fluid crosses it
    assert arrays['outlet'].get_number_of_particles() == 0


def _check_budgets(results, tol=1e-9):
    for phase in ('water', 'air'):
        b = results['budgets'][phase]
        # the warm-started water reaches the outflow at once
        assert b['mass_in'] + b['mass_out'] > 0
        assert abs(b['closure']) <= tol


@pytest.fixture(scope='module')
def cheng_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('cheng')
    # the scene's defaults (the hc reading of Table 2's q), coarse; an
    # output every 1 ms puts 3 in the averaging window (4-6 ms), which
    # crest_from_storage needs
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '--tf',
                    '0.006', '--output-interval', '0.001', '-q', '-d', out)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out


def test_cheng_short_run_writes_results(cheng_run):
    res = json.loads((cheng_run/'results.json').read_text())
    assert res['case'] == 'cheng'
    assert res['parameters']['dp'] == 0.008
    assert res['parameters']['reading'] == 'hc'
    assert (res['parameters']['tank_depth'],
            res['parameters']['air_band']) == (0.3, 0.15)
    assert res['parameters']['water_continuity'] == 'all'
    assert res['parameters']['warm_start'] is True
    assert res['parameters']['air_outlet'] == 'pressure'
    assert res['parameters']['water_outlet'] == 'overfall'
    assert res['steps'] > 100 and res['particle_steps'] > 1e5
    assert res['wall_time'] > 0
    # the processor time of the run's one process, counted from t = 0
    assert 0 < res['cpu_time'] < 2*res['wall_time']
    assert res['cpu_from_step'] == 0
    assert [p['number'] for p in res['points']] == list(range(1, 8))
    for p in res['points']:
        assert set(p) >= {'x', 'y', 'do', 'wet_fraction'}
    # the second reading of the points: the rule's depths at this q
    scaled = res['points_dc_scaled']
    assert scaled['offset_scale'] == pytest.approx(10**(2/3))
    assert [p['number'] for p in scaled['points']] == list(range(1, 8))
    for a, b in zip(res['points'][1:], scaled['points'][1:]):
        assert b['y'] - a['y'] == pytest.approx(
            0.6*0.0054*(10**(2/3) - 1), abs=1e-9)
    # the third: the flux-weighted DO across the stations
    bulk = res['bulk']
    assert [p['number'] for p in bulk['points']] == list(range(1, 8))
    # its lines span the chute's flow: the warm start's film carries q
    # across stations 2-6 (measured 0.162-0.170 m^2/s at 4-6 ms)
    for p in bulk['points'][1:6]:
        assert p['discharge'] == pytest.approx(0.168, rel=0.06), p
        assert 1.29 <= p['do'] <= 10.48
    # the fourth: the same from the particles crossing the stations, whose
    # flux is q there too
    section = res['section']
    assert [p['number'] for p in section['points']] == list(range(1, 8))
    assert section['width'] == pytest.approx(4*0.008)
    for p in section['points'][1:6]:
        assert p['discharge'] == pytest.approx(0.168, rel=0.06), p
        assert 1.29 <= p['do'] <= 10.48
    _check_budgets(res)
    # DO: in + source + exchange - out = stored change, to round-off
    # (measured 3.6e-14 mg/m; the exchange with the buffers, which the
    # closure held before stop 14, is -7.8e-3 of 33.5 mg/m at 6 ms)
    do = res['budgets']['do']
    assert do['source'] > 0 and do['exchange'] is not None
    assert abs(do['closure']) <= 1e-9*do['source']
    assert res['discharge']['q'] == 0.168
    for png in ('snapshot.png', 'do_profile.png'):
        assert (cheng_run/png).stat().st_size > 1000


def test_cheng_summary_prints_the_four_readings(cheng_run):
    """The end-of-run summary gives the DO at the file's points beside
    Table 4, then one line for each other reading of results.json (the
    points at the rule's depths, the flux-weighted DO), with their own
    numbers."""
    from sphreaer_pysph.examples.cheng_spillway import summary
    res = json.loads((cheng_run/'results.json').read_text())
    lines = summary(res).splitlines()
    for p in res['points'][1:]:
        assert any(line.split()[:2] == [str(p['number']), '%.2f' % p['do']]
                   for line in lines)
    for key, label in (('points_dc_scaled', "at the points' depths"),
                       ('bulk', 'flux-weighted across'),
                       ('section', 'flux-weighted, the particles')):
        line, = [x for x in lines if x.startswith(label)]
        reading = res[key]
        assert ' '.join('%.2f' % p['do'] for p in reading['points'][1:]) \
            in line
        assert "r'' = %.2f" % reading['r_double_prime'] in line
        assert 'mean |error| %.1f %%' % (
            100*reading['table4']['mean_abs']) in line


def test_do_depth_profile_script_is_the_reports_reading(cheng_run):
    """scripts/do_depth_profile.py averages the DO at the points as the
    report does: at scale 1 results.json's points, at the rule's scale its
    points_dc_scaled."""
    sys.path.insert(0, os.path.join(ROOT, 'scripts'))
    from do_depth_profile import depth_profile
    res = json.loads((cheng_run/'results.json').read_text())
    scale = res['points_dc_scaled']['offset_scale']
    prof = depth_profile(str(cheng_run), [1.0, scale, 2.0])
    for reading, key in ((prof[1.0], None), (prof[scale],
                                             'points_dc_scaled')):
        ref = res if key is None else res[key]
        assert [p['do'] for p in reading['points']] == pytest.approx(
            [p['do'] for p in ref['points']], rel=1e-12)
        assert [(p['x'], p['y']) for p in reading['points']] == \
            [(p['x'], p['y']) for p in ref['points']]
    assert prof[2.0]['offset'] == pytest.approx(2*0.0054)
    assert prof['dc_offset_scale'] == scale


def test_buffer_time_step_script(cheng_run, capsys):
    """scripts/buffer_time_step.py: the step from every array against the
    step from the water and the air alone, PySPH's criteria (min of
    hmin/max dt_cfl and sqrt(hmin/sqrt(max dt_force))) by hand."""
    sys.path.insert(0, os.path.join(ROOT, 'scripts'))
    from buffer_time_step import main, step_ratio
    limits = dict(water=(40.0, 1e6, 0.01), air=(480.0, 1e8, 0.012),
                  air_outlet=(500.0, 1e9, 0.01), inlet=(0.0, 0.0, 0.01))
    ratio, culprits = step_ratio(limits)
    assert ratio == pytest.approx(480.0/500.0) and culprits == ['air_outlet']
    # the force criterion binds when it is the smaller step
    limits['air_outlet'] = (100.0, 1e16, 0.01)
    ratio, culprits = step_ratio(limits)
    assert ratio == pytest.approx(np.sqrt(0.01/1e8)/(0.01/480.0))
    assert culprits == ['air_outlet']
    del limits['air_outlet']
    assert step_ratio(limits) == (1.0, [])
    main([str(cheng_run)])
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert last.startswith('%s: %d outputs' % (
        cheng_run, len(get_files(str(cheng_run))) - 1))


def test_interface_pressures_script(cheng_run, capsys):
    """scripts/interface_pressures.py: the water particles within 2h of
    the air, and the pressures' percentiles over the averaging window."""
    from pysph.base.utils import get_particle_array
    sys.path.insert(0, os.path.join(ROOT, 'scripts'))
    from interface_pressures import main, near_air
    water = get_particle_array(name='water', x=[0.0, 0.1, 0.2],
                               y=[0.0, 0.0, 0.0], h=[0.01, 0.01, 0.05])
    air = get_particle_array(name='air', x=[0.119, 0.29], y=[0.0, 0.0])
    # 0.019 < 2h = 0.02; the third sees the second air particle at 0.09
    assert near_air(water, air, chunk=2).tolist() == [False, True, True]
    main([str(cheng_run), '--every', '1'])
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith('%s: 3 outputs' % cheng_run)  # 4-6 ms
    density = [float(v) for v in out[3].split()[2:]]
    assert len(density) == 7 and density == sorted(density)
    assert 0.9 < density[0] and density[-1] < 1.1


def test_crest_discharge_from_storage(cheng_run):
    """results.json's crest_from_storage is the slope over the averaging
    window of the water fed (flow_budget.json) minus the water upstream of
    the crest section (the output files), over rho0: recomputed here with
    numpy from the files. (6 ms is too short for it to resolve the
    crest's flux: whole particles cross the section.)"""
    res = json.loads((cheng_run/'results.json').read_text())
    h = json.loads((cheng_run/'flow_budget.json').read_text())['history']
    ht = np.array([r['t'] for r in h])
    fed = np.array([r['mass_in']['water'] - r['mass_back']['water']
                    for r in h])
    t, up = [], []
    for f in get_files(str(cheng_run)):
        d = load(f)
        if d['solver_data']['t'] >= res['averaging']['t_from'] - 1e-12:
            w = d['arrays']['water']
            x, m = w.get('x').copy(), w.get('m').copy()
            t.append(d['solver_data']['t'])
            up.append(m[x < res['discharge']['x_crest']].sum())
    assert len(t) == res['averaging']['samples'] >= 3
    slope = np.polyfit(t, np.interp(t, ht, fed) - np.array(up), 1)[0]
    d = res['discharge']
    assert d['crest_from_storage'] == pytest.approx(slope/1000.0, abs=1e-12)
    assert d['crest_from_storage_error'] == pytest.approx(
        d['crest_from_storage']/0.168 - 1.0, abs=1e-12)


def test_cheng_do_bounded_and_phases_kept(cheng_run):
    """DO is carried as a content (m C/rho moves with the particles; the
    integrator rescales C with the density ratio), mixed by diffusion and
    by eq. (16)'s exchange, and raised towards Cs by the source. The
    exchange alone is not bounded (docs/theory.md reading 8;
    test_oxygen.py::test_do_content_per_mass_bounded_on_a_moving_flow),
    but with the model's diffusion C stays within [Cu, Cs] up to the
    density ratios of the weakly compressible water:
    Cu rho_min(t)/rho_max(0) <= C <= Cs rho_max(t)/rho_min(0)."""
    files = get_files(str(cheng_run))
    # ParticleArray.get returns a view that does not own its data, and a
    # chained load(...)[...][...].get(...) frees the array before .copy()
    # reads it (CI of 649f935 read a zero there): keep the arrays alive
    first_arrays = load(files[0])['arrays']
    first = first_arrays['water'].get('rho').copy()
    assert first.min() > 0.0
    last = load(files[-1])['arrays']
    w = last['water']
    C, rho = w.get('C'), w.get('rho')
    assert np.all(C >= 1.29*rho.min()/first.max()*(1 - 1e-12))
    assert np.all(C <= 10.48*rho.max()/first.min()*(1 + 1e-12))
    # a real bound: the density changes are small (measured 0.967 at the
    # hc reading, whose warm start is 4.2 m/s at c0 = 35 m/s; this bound
    # was 0.98 on the slower printed reading's run until stop 22)
    assert rho.min()/first.max() > 0.95
    # the air carries no DO property: only the water and its buffers do
    assert 'C' not in last['air'].properties
    assert 'C' in last['inlet'].properties


def test_walls_hold_the_fluid(cheng_run):
    """No water or air particle gets into the solid over the run (the
    geometry's signed distance stays positive at every output; over the
    first 0.4 s of the dp = 0.006 run of docs/validation.md the water came
    no closer than 0.30 dp to the wall surface)."""
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    par = json.loads((cheng_run/'results.json').read_text())['parameters']
    g = ChengScene().make_geometry(par['dp'], par['q'], par['tank_depth'])
    for f in get_files(str(cheng_run)):
        arrays = load(f)['arrays']
        for name in ('water', 'air'):
            pa = arrays[name]
            assert g.signed_distance(pa.get('x'), pa.get('y')).min() > 0.0


def test_report_rebuilds_results(cheng_run):
    before = json.loads((cheng_run/'results.json').read_text())
    (cheng_run/'results.json').unlink()
    proc = sphreaer('report', cheng_run, timeout=300)
    assert proc.returncode == 0, proc.stderr
    after = json.loads((cheng_run/'results.json').read_text())
    for key in ('points', 'budgets', 'discharge', 'steps'):
        assert after[key] == before[key]
    assert 'blow_up' not in after


def test_report_outflow_uses_the_window_only(cheng_run, tmp_path):
    """An interrupted run's budget records go on past its last output
    (every 200 steps): the outflow's slope is fitted over the averaging
    window's records only, so a record after the window changes nothing
    (here one with a thousand kg/m more water out)."""
    before = json.loads((cheng_run/'results.json').read_text())
    out = tmp_path/'interrupted'
    shutil.copytree(str(cheng_run), str(out))
    budget = json.loads((out/'flow_budget.json').read_text())
    late = copy.deepcopy(budget['history'][-1])
    late['t'] += 0.0005
    late['step'] += 100
    late['mass_out']['water'] += 1000.0
    budget['history'].append(late)
    (out/'flow_budget.json').write_text(json.dumps(budget))
    proc = sphreaer('report', out, timeout=300)
    assert proc.returncode == 0, proc.stderr
    after = json.loads((out/'results.json').read_text())
    assert before['discharge'].get('outflow') is not None
    assert after['discharge'] == before['discharge']


def test_report_of_a_blown_up_run_says_so(cheng_run, tmp_path):
    """The guard's blow_up.json (tests/test_guard.py) goes into the
    report's results.json, so that the studies tell a blow-up's results
    from a finished run's."""
    out = tmp_path/'blown'
    shutil.copytree(str(cheng_run), str(out))
    record = dict(t=0.006, step=1234, cause="non-finite au in array 'water'")
    (out/'blow_up.json').write_text(json.dumps(record))
    proc = sphreaer('report', out, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert json.loads((out/'results.json').read_text())['blow_up'] == record
    assert "blew up at t = 0.006 s, step 1234 (non-finite au in array " \
        "'water')" in proc.stdout


def _restart_cheng(restart_file, out, tf):
    """The Cheng scene at cheng_run's options, restarted from
    ``restart_file`` into the folder ``out`` and run to ``tf``: its
    results.json."""
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '--tf', tf,
                    '--output-interval', '0.001', '-q', '-d', out,
                    '--restart-file', restart_file)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads((out/'results.json').read_text())


def test_restart_continues_the_budgets(cheng_run, tmp_path):
    """A run restarted from one of its output files (here into another
    folder) reports what the uninterrupted run reports: the same state and
    the same budgets, whose counters go on from the flow_budget.json beside
    the restart file."""
    straight = json.loads((cheng_run/'results.json').read_text())
    at = [f for f in get_files(str(cheng_run)) if
          abs(load(f)['solver_data']['t'] - 0.004) < 1e-9][0]
    out = tmp_path/'resumed'
    resumed = _restart_cheng(at, out, 0.006)
    for key in ('steps', 'budgets', 'points', 'discharge',
                'particles_final', 't_end'):
        assert resumed[key] == straight[key], key
    assert resumed['particle_steps'] == straight['particle_steps']
    seg = resumed['segments']
    assert [s['from_step'] for s in seg] == [0, load(at)['solver_data'][
        'count']]
    assert '--restart-file' in seg[1]['command']
    a = load(get_files(str(cheng_run))[-1])['arrays']['water']
    b = load(get_files(str(out))[-1])['arrays']['water']
    for prop in ('x', 'y', 'u', 'v', 'rho', 'C'):
        assert np.array_equal(a.get(prop), b.get(prop)), prop


def test_continue_an_interrupted_run(cheng_run, tmp_path):
    """``--continue`` restarts from the last output in the folder: a run
    stopped after 700 steps and continued reaches the uninterrupted run's
    state and budgets."""
    straight = json.loads((cheng_run/'results.json').read_text())
    out = tmp_path/'broken'
    args = ['run', 'cheng_spillway', '--dp', '0.008', '--tf', '0.006',
            '--output-interval', '0.001', '-q', '-d', out]
    proc = sphreaer(*(args + ['--max-steps', '700']))
    assert proc.returncode == 0, proc.stderr[-3000:]
    proc = sphreaer(*(args + ['--continue']))
    assert proc.returncode == 0, proc.stderr[-3000:]
    resumed = json.loads((out/'results.json').read_text())
    assert [s['from_step'] for s in resumed['segments']] == [0, 700]
    for key in ('steps', 'budgets', 'points', 'discharge', 't_end'):
        assert resumed[key] == straight[key], key
    # the processor time goes on from the first segment's
    history = json.loads((out/'flow_budget.json').read_text())['history']
    at_700 = [r for r in history if r['step'] == 700][0]
    assert resumed['cpu_from_step'] == 0
    assert resumed['cpu_time'] > at_700['cpu_time'] > 0


def test_processor_time_of_a_record_without_it_counts_from_the_resume():
    """A run resumed from a flow_budget.json written before the processor
    time was recorded counts it from its own first step, and says so."""
    from sphreaer_pysph.spillway import RunRecord

    class Flow:
        def resume(self, record):
            pass

    class App:
        rank = 0

        def _command(self):
            return 'sphreaer run cheng_spillway --continue'

        def physics(self):
            return {}

    def resumed(record):
        rec = RunRecord.__new__(RunRecord)
        rec.app, rec.flow = App(), Flow()
        rec.cpu_start, rec.cpu_before, rec.cpu_from_step = 0.0, 0.0, 0
        rec.source = type('Source', (), {})()
        rec._resume(dict(record=record, history=[record], segments=[]))
        return rec
    old = dict(step=700, wall_time=10.0, particle_steps=5)
    assert (resumed(old).cpu_from_step, resumed(old).cpu_before) == (700, 0)
    new = dict(old, cpu_time=8.0, cpu_from_step=0)
    assert (resumed(new).cpu_from_step, resumed(new).cpu_before) == (0, 8.0)


def test_budget_file_text_is_json_dumps_of_the_whole_record():
    """RunRecord encodes each history record once (the file is rewritten
    every 200 steps and its history grows): the text must stay what
    json.dumps of the whole record gives as records and segments are
    added."""
    from sphreaer_pysph.spillway import RunRecord
    rec = RunRecord.__new__(RunRecord)
    rec.segments = [dict(from_step=0, commit='abc', command='sphreaer run x')]
    rec.initial = dict(stored=dict(water=1.5), do_stored=None)
    rec.history, rec._history_text = [], []

    def whole():
        return json.dumps(dict(commit='abc', segments=rec.segments,
                               initial=rec.initial, history=rec.history))
    assert rec._encoded() == whole()
    rec.history.append(dict(t=0.1, step=200, mass_in=dict(water=0.25)))
    assert rec._encoded() == whole()
    rec.history.extend([dict(t=0.2, step=400, x=float('nan')),
                        dict(t=0.3, step=600, x=[1, 2])])
    rec.segments.append(dict(from_step=600, commit='def', command=None))
    assert rec._encoded() == whole()
    assert json.loads(rec._encoded())['history'][2]['x'] == [1, 2]


def test_output_files_hold_the_rates_a_restart_needs(cheng_run, tmp_path):
    """The output files hold the rates of their step, so a restart steps
    on with them (the outlets change the state after each evaluation, and
    re-evaluated rates made the restart drift: 1,963 against 1,965 steps to
    0.006 s with the pressure outlet); a file without them, as written
    before, is still accepted and the rates are re-evaluated."""
    import h5py
    from pysph.solver.utils import load as load_file
    src = get_files(str(cheng_run))[1]
    app = _cheng(['--dp', '0.008'])
    arrays = list(load_file(src)['arrays'].values())
    assert app.scheme.stores_rates(arrays)
    old = tmp_path/'old.hdf5'
    old.write_bytes(open(src, 'rb').read())
    with h5py.File(str(old), 'a') as f:
        for name in ('water', 'air'):
            group = f['particles'][name]['arrays']
            attrs = dict(group['au'].attrs)
            del group['au']
            group.create_dataset('au', data=np.zeros(0, dtype='f4'))
            group['au'].attrs.update(attrs)
            group['au'].attrs['stored'] = False      # as written before
    assert not app.scheme.stores_rates(
        list(load_file(str(old))['arrays'].values()))
    # ... and a run restarts from it, on the branch that does not step on
    # stored rates (stop 47, from a review: it had no run), to its end
    # with the budgets closed (that it re-evaluates them is PySPH's start
    # of a run, not asserted here)
    (tmp_path/'flow_budget.json').write_bytes(
        (cheng_run/'flow_budget.json').read_bytes())
    res = _restart_cheng(old, tmp_path/'from_old', 0.003)
    assert res['t_end'] == pytest.approx(0.003)
    for phase in ('water', 'air'):
        assert abs(res['budgets'][phase]['closure']) < 1e-9, phase


def test_continue_finds_a_copied_output(cheng_run, tmp_path):
    """--continue in a folder that holds only a copied output file and its
    flow_budget.json (no .info file, a folder name unlike the run's) finds
    that file: the files are looked up by the example's name."""
    from sphreaer_pysph.spillway import last_restart_file
    elsewhere = tmp_path/'copy_of_a_run'
    elsewhere.mkdir()
    src = get_files(str(cheng_run))[1]
    for f in (src, os.path.join(str(cheng_run), 'flow_budget.json')):
        (elsewhere/os.path.basename(f)).write_bytes(open(f, 'rb').read())
    found = last_restart_file(str(elsewhere), 'cheng_spillway')
    assert found == str(elsewhere/os.path.basename(src))
    assert last_restart_file(str(elsewhere), 'chanson_chute') is None


def test_continue_reads_its_restart_file_once(cheng_run, tmp_path,
                                             monkeypatch):
    """--continue's search reads each candidate; the one it takes is not
    read again for the budgets and the particles' dp (a dp = 0.004 output
    is 6.5 MB; PySPH reads it once more to restart)."""
    from sphreaer_pysph import spillway
    folder = tmp_path/'run'
    folder.mkdir()
    files = get_files(str(cheng_run))
    for f in files[1:3] + [os.path.join(str(cheng_run), 'flow_budget.json')]:
        (folder/os.path.basename(f)).write_bytes(open(f, 'rb').read())
    reads = []
    real = spillway.read_restart_file
    monkeypatch.setattr(spillway, 'read_restart_file',
                        lambda path: reads.append(path) or real(path))
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    app = ChengScene(fname='cheng_spillway')     # as the command names it
    app.args = ['--dp', '0.008', '-d', str(folder), '--continue']
    app._parse_command_line(force=True)
    app._process_command_line()          # the output folder, then consume
    assert app.options.restart_file == str(folder/os.path.basename(files[2]))
    assert reads == [app.options.restart_file]
    assert app.resume['record']['step'] == \
        int(load(files[2])['solver_data']['count'])
    app._check_restart_run()


def test_later_outputs_skip_a_file_cut_short(cheng_run, tmp_path):
    """The outputs after a step, as the restart check counts them: a file
    cut short by a kill (which --continue skips) is not one of them."""
    from sphreaer_pysph.spillway import later_outputs
    files = get_files(str(cheng_run))
    folder = tmp_path/'killed'
    folder.mkdir()
    for f in files[1:3]:
        shutil.copy(f, str(folder))
    (folder/'cheng_spillway_99999.hdf5').write_bytes(b'\x89HDF cut short')
    step = int(load(files[1])['solver_data']['count'])
    assert later_outputs(str(folder), 'cheng_spillway', step) == [
        str(folder/os.path.basename(files[2]))]
    assert later_outputs(str(folder), 'cheng_spillway', 10**6) == []
    assert later_outputs(str(tmp_path/'none'), 'cheng_spillway', 0) == []


def test_restart_among_later_outputs_is_refused(cheng_run, tmp_path):
    """A restart from an earlier output into its own folder would leave
    the old later outputs among the new ones (they would enter the
    averages): one line, exit status 2, before compiling."""
    folder = tmp_path/'again'
    shutil.copytree(str(cheng_run), str(folder))
    at = [f for f in get_files(str(folder)) if
          abs(load(f)['solver_data']['t'] - 0.004) < 1e-9][0]
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '--tf',
                    '0.006', '--output-interval', '0.001', '-q', '-d',
                    folder, '--restart-file', at, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and 'after its step' in lines[0], proc.stderr


def test_continue_of_a_blown_up_run_is_refused(cheng_run, tmp_path):
    """The guard's last dump has no budget record (it falls between the
    records), so --continue would start from the output before it and
    leave the dump among the new outputs: refused in one line, naming the
    blow-up."""
    folder = tmp_path/'blown'
    shutil.copytree(str(cheng_run), str(folder))
    last = get_files(str(folder))[-1]
    step = int(load(last)['solver_data']['count'])
    budget = json.loads((folder/'flow_budget.json').read_text())
    budget['history'] = [r for r in budget['history'] if r['step'] != step]
    (folder/'flow_budget.json').write_text(json.dumps(budget))
    (folder/'blow_up.json').write_text(json.dumps(dict(
        t=0.006, step=step, cause="non-finite au in array 'water'")))
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '--tf',
                    '0.008', '--output-interval', '0.001', '-q', '-d',
                    folder, '--continue', timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and 'blow-up dump of step %d' % step in \
        lines[0], proc.stderr


def test_mach_number_of_eq_11(cheng_run):
    """results.json's ``mach``: the water's largest speed over the run's
    outputs, recomputed here from the files, against Table 3's c0 = 35
    m/s. Eq. (11)'s bound (Mach <= 0.1) holds for the warm-started flow
    of these 6 ms (measured 3.25 m/s at 3 ms, Mach 0.093), not for the
    developed one (4.36 m/s at dp = 0.006, docs/theory.md), which this
    test does not reach."""
    res = json.loads((cheng_run/'results.json').read_text())
    mach = res['mach']
    files = get_files(str(cheng_run))
    top = [(np.hypot(w.get('u'), w.get('v')).max(), d['solver_data']['t'])
           for d in map(load, files) for w in [d['arrays']['water']]]
    u_max, t = max(top)
    assert mach['u_max'] == pytest.approx(u_max, rel=1e-12)
    assert mach['t'] == pytest.approx(t)
    assert mach['c0_water'] == 35.0
    assert mach['mach'] == pytest.approx(u_max/35.0, rel=1e-12)
    assert 1.0 < u_max and mach['mach'] <= 0.1
    # the pool over the reservoir floor: Table 3's tank at the hc reading
    assert mach['depth'] == pytest.approx(0.3, abs=0.02)
    assert mach['c0_eq11'] == pytest.approx(
        10*max(u_max, np.sqrt(9.8*mach['depth'])), rel=1e-12)


def test_air_inflow_feeds_whole_columns(tmp_path):
    """The air buffer's first column enters the duct at 7 ms (its
    particles start dp/2 behind the inlet and move at q/(rows dp), 0.568
    m/s at dp = 0.008; the next enters 14 ms later): by 9 ms the budget's
    air mass_in is that one column, counted here from the t = 0 file's
    air buffer, and the air array holds its particles."""
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '--tf',
                    '0.009', '--output-interval', '0.009', '-q', '-d',
                    tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    res = json.loads((tmp_path/'results.json').read_text())
    first, last = [load(f)['arrays'] for f in get_files(str(tmp_path))]
    inlet = first['air_inlet']
    column = np.isclose(inlet.get('x'), inlet.get('x').max())
    rows = int(np.count_nonzero(column))
    assert rows > 10 and len(inlet.get('x')) == 4*rows
    air = res['budgets']['air']
    assert air['mass_in'] == pytest.approx(rows*1.09*0.008**2, rel=1e-9)
    assert air['closure'] == pytest.approx(0.0, abs=1e-9)
    entered = (last['air'].get_number_of_particles() -
               first['air'].get_number_of_particles())
    out = air['mass_out']/(1.09*0.008**2)
    assert entered == pytest.approx(rows - out, abs=1e-6)


def test_restart_at_another_dp_is_refused(cheng_run, tmp_path):
    """A restart file's particles carry their spacing (h = hdx dp): a
    restart with another --dp would set the buffers, the walls' reach and
    the probes for particles that are not there. One line naming both,
    exit status 2, before compiling."""
    at = get_files(str(cheng_run))[-1]
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.007', '-q', '-d',
                    tmp_path/'out', '--restart-file', at, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and 'dp = 0.008' in lines[0] and \
        '--dp 0.007' in lines[0], proc.stderr


def test_continue_with_other_physics_is_refused(cheng_run, tmp_path):
    """--continue with options that change what the run computes (here
    theta and the air's viscosity) would make one record of two models:
    refused in one line naming each change, before compiling; the
    outputs' interval is no physics and may change."""
    folder = tmp_path/'run'
    shutil.copytree(str(cheng_run), str(folder))
    args = ['run', 'cheng_spillway', '--dp', '0.008', '--tf', '0.008', '-q',
            '-d', folder, '--continue']
    proc = sphreaer(*(args + ['--output-interval', '0.002', '--theta', '0.3',
                              '--alpha-air', '0.05']), timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and 'theta 0.2 (now 0.3)' in lines[0] and \
        'alpha_air None (now 0.05)' in lines[0], proc.stderr
    assert 'output_interval' not in lines[0]
    saved = json.loads((folder/'flow_budget.json').read_text())
    assert saved['segments'][-1]['parameters']['theta'] == 0.2
    assert 'output_interval' not in saved['segments'][-1]['parameters']


def test_changed_parameters():
    """What --continue compares: values of the parameters both sets have,
    floats to 1e-9 (a derived x_in may differ in its last bits on another
    machine), lists item by item; a parameter one set lacks (added by a
    later commit) is not a change."""
    from sphreaer_pysph.spillway import changed_parameters
    before = dict(theta=0.2, x_in=-0.22597009337855337, alpha_air=None,
                  tracer_thetas=[0.6691, 0.2], oxygen=True, old=1.0)
    same = dict(before, x_in=-0.22597009337855337*(1 + 1e-14), new=3.0)
    del same['old']
    assert changed_parameters(before, same) == []
    now = dict(before, theta=0.3, alpha_air=0.05, tracer_thetas=[0.6691],
               oxygen=1.0)
    assert changed_parameters(before, now) == [
        'alpha_air None (now 0.05)', 'oxygen True (now 1.0)',
        'theta 0.2 (now 0.3)', 'tracer_thetas [0.6691, 0.2] (now [0.6691])']


def test_eq11_mach_script_is_the_report(cheng_run):
    """scripts/eq11_mach.py, for runs recorded before results.json carried
    ``mach``, gives the report's own numbers."""
    sys.path.insert(0, os.path.join(ROOT, 'scripts'))
    import eq11_mach
    out = eq11_mach.run_mach(str(cheng_run))
    res = json.loads((cheng_run/'results.json').read_text())
    assert out['scene'] == 'cheng_spillway'
    assert out['mach'] == res['mach']
    assert len(out['files']) == len(get_files(str(cheng_run)))


def test_mach_of_a_blown_up_state_and_of_no_water():
    """results.json's mach from the largest finite water speed (a blown-up
    run's last output holds non-finite ones), None without water."""
    from pysph.base.utils import get_particle_array
    app = _cheng(['--dp', '0.008'])
    water = get_particle_array(name='water', x=[0.0, 1.0, 2.0],
                               u=[1.0, np.nan, 2.0], v=[0.0, 0.0, np.inf])
    calm = get_particle_array(name='water', x=[0.0], u=[1.5], v=[0.0])
    mach = app._mach([dict(water=calm), dict(water=water)], [0.1, 0.2])
    assert (mach['u_max'], mach['t']) == (1.5, 0.1)
    assert mach['mach'] == pytest.approx(1.5/35.0)
    assert app._mach([dict(air=calm)], [0.1]) is None


def test_restart_without_budget_record_is_refused(cheng_run, tmp_path):
    """A restart file without its run's flow_budget.json beside it could not
    continue the budgets: one line, exit status 2, before compiling."""
    lone = tmp_path/'lone'
    lone.mkdir()
    src = get_files(str(cheng_run))[1]
    (lone/os.path.basename(src)).write_bytes(open(src, 'rb').read())
    proc = sphreaer('run', 'cheng_spillway', '--dp', '0.008', '-q', '-d',
                    tmp_path/'out', '--restart-file',
                    lone/os.path.basename(src), timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = [l for l in proc.stderr.strip().splitlines() if l]
    assert len(lines) == 1 and 'flow_budget.json' in lines[0], proc.stderr


def test_chanson_short_run_hydrodynamics_only(tmp_path):
    proc = sphreaer('run', 'chanson_chute', '--tf', '0.004',
                    '--output-interval', '0.002', '-q', '-d', tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    res = json.loads((tmp_path/'results.json').read_text())
    assert res['case'] == 'chanson'
    assert res['parameters']['oxygen'] is False
    assert set(res['velocity_profiles']) == {'3', '4', '5', '6', '7', '8'}
    _check_budgets(res)
    last = load(get_files(str(tmp_path))[-1])['arrays']
    assert 'C' not in last['water'].properties
    assert (tmp_path/'velocity_profiles.png').exists()


@pytest.mark.parametrize('film, alpha', [('skimming', 0.1),
                                         ('viscous', 0.1),
                                         ('viscous', 0.03)])
@pytest.mark.parametrize('reading', ['hc', 'printed'])
def test_warm_start_layer_carries_q(film, alpha, reading):
    """The warm start's layer on the chute: its depth normal to the
    pseudo-bottom is the skimming flow's (f = 0.2) or the laminar film's
    with nu = alpha h c0/8, and it carries q (the water's mass flux through
    the middle of the chute, to the lattice's rounding of the depth)."""
    dp = 0.006
    app = _cheng(['--dp', str(dp), '--warm-start-film', film,
                  '--alpha', str(alpha), '--reading', reading])
    water = [pa for pa in app.create_particles() if pa.name == 'water'][0]
    g, q = app.geometry, app.q
    a = np.radians(g.chute_angle)
    if film == 'skimming':
        depth = (0.2*q*q/(8*9.8*np.sin(a)))**(1/3)   # the scheme's g
    else:
        nu = alpha*1.225*dp*35.0/8.0
        depth = (3*nu*q/(9.8*np.sin(a)))**(1/3)
    assert app.warm_start_depth() == pytest.approx(depth, rel=1e-12)
    # the lower chute, where the water has fallen far enough to reach the
    # uniform flow's speed (at the hc reading from about 0.85 m below
    # the crest; higher up the warm start's speed is the frictionless one)
    x1, x2 = g.toe[0] - 0.35, g.toe[0] - 0.05
    on = (water.x >= x1) & (water.x < x2)
    normal = (water.y[on] - g.pseudo_bottom(water.x[on]))*np.cos(a)
    moving = normal >= 0
    assert normal[moving].max() == pytest.approx(depth, abs=dp)
    speed = np.hypot(water.u[on], water.v[on])
    assert np.all(speed[~moving] == 0)      # the cavities at rest
    assert np.allclose(speed[moving], q/depth)
    # flux per unit width through the slab: sum m u/(rho0 (x2 - x1))
    flux = np.sum(water.m[on]*water.u[on])/(1000.0*(x2 - x1))
    # 10 %: the lattice rounds the depth, by up to dp/2 (measured in stop
    # 47: skimming, viscous at 0.1 and at 0.03 -1.5, -1.0, -0.7 % at the
    # hc reading, -3.8, -0.6, -3.6 % at the printed one, whose skimming
    # layer is 1.6 dp deep: dp/2 of it would be 31 %)
    assert flux == pytest.approx(q, rel=0.1)


def test_viscous_warm_start_film_must_fit_the_air_band(tmp_path):
    proc = sphreaer('run', 'cheng_spillway', '-d', tmp_path/'out',
                    '--warm-start-film', 'viscous', '--alpha', '1.0',
                    '--air-band', '0.12', timeout=120)
    assert proc.returncode == 2, proc.stderr
    last = proc.stderr.strip().splitlines()[-1]
    assert '--air-band' in last and 'viscous' in last


def test_report_leaves_out_an_output_cut_short(cheng_run, tmp_path):
    """A run killed while it wrote an output: the report leaves the cut
    file out, names it in results.json's skipped_outputs and on stderr,
    and reads the rest (the window ends at the output before it)."""
    out = tmp_path/'killed'
    shutil.copytree(str(cheng_run), str(out))
    last = get_files(str(out))[-1]
    with open(last, 'r+b') as f:
        f.truncate(os.path.getsize(last)//3)
    (out/'results.json').unlink()
    proc = sphreaer('report', out, timeout=300)
    assert proc.returncode == 0, proc.stderr
    after = json.loads((out/'results.json').read_text())
    assert after['skipped_outputs'] == [os.path.basename(last)]
    assert 'unreadable output left out' in proc.stderr
    before = json.loads((cheng_run/'results.json').read_text())
    assert after['t_end'] < before['t_end']
    assert 'skipped_outputs' not in before
