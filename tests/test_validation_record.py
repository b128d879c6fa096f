"""The committed run records in docs/validation/: each is a results.json
that a run of this repository wrote. Checked here without re-running it:
its derived numbers follow from its probe values (Table 4 errors, r'', E),
its budgets close, and its command is one the current scene accepts and
that reproduces the recorded parameters."""
import glob
import json
import os
import shlex

import numpy as np
import pytest

from sphreaer_pysph import probes
from sphreaer_pysph.spillway import changed_parameters

HERE = os.path.dirname(os.path.abspath(__file__))
RECORDS = sorted(glob.glob(os.path.join(HERE, '..', 'docs', 'validation',
                                        '*.json')))


def test_there_is_a_record():
    assert RECORDS, 'no run record in docs/validation/'


@pytest.mark.parametrize('path', RECORDS, ids=os.path.basename)
def test_record_is_consistent(path):
    with open(path) as f:
        rec = json.load(f)
    assert rec['case'] == 'cheng'
    assert rec['commit'] and rec['command'].startswith('sphreaer run ')
    do = [p['do'] for p in rec['points']]
    assert [p['number'] for p in rec['points']] == list(range(1, 8))
    Cs, Cu = rec['parameters']['Cs'], rec['parameters']['Cu']
    if all(v is not None for v in do[1:]):
        err = probes.table4_errors(do[1:])
        assert err['mean_abs'] == pytest.approx(rec['table4']['mean_abs'],
                                                rel=1e-12)
        assert np.allclose(err['relative'], rec['table4']['relative'])
    if do[-1] is not None:
        assert probes.deficit_ratio(Cs, Cu, do[-1]) == pytest.approx(
            rec['r_double_prime'], rel=1e-12)
        assert probes.transfer_efficiency(Cs, Cu, do[-1]) == pytest.approx(
            rec['E'], rel=1e-12)
        assert probes.efficiency_at_20C(
            rec['E'], rec['water_temperature']) == pytest.approx(
                rec['E20'], rel=1e-12)
    for phase in ('water', 'air'):
        assert abs(rec['budgets'][phase]['closure']) < 1e-9
    assert rec['steps'] > 0 and rec['wall_time'] > 0


#: every committed record, of both scenes (not the budgets of the parked
#: runs under docs/validation/resume/: resume points, not records; nor the
#: DO depth profiles under docs/validation/depth/ and the Mach numbers
#: under docs/validation/mach/, analyses of records' run folders by
#: scripts/do_depth_profile.py and scripts/eq11_mach.py)
ALL_RECORDS = sorted(
    p for p in glob.glob(os.path.join(HERE, '..', 'docs', 'validation',
                                      '**', '*.json'), recursive=True)
    if not any(os.sep + folder + os.sep in p
               for folder in ('resume', 'depth', 'mach')))


@pytest.mark.parametrize('path', ALL_RECORDS, ids=os.path.basename)
def test_record_budgets_add_up(path):
    """Each budget's closure is the sum of its recorded terms (in - out -
    back - stored change; for the DO in + source + exchange - out - stored
    change, docs/results.md), so no term was edited apart from it; and
    where the DO exchange is metered (since stop 14) the DO budget closes
    to round-off, 1e-9 of its largest term. Older records' DO closure
    holds the unmetered exchange, and the oldest (cheng_dp006_warm*) have
    no DO closure: only their mass budgets are checked. Every record of
    both scenes; a water-only run has no air budget, a hydrodynamics-only
    one no DO budget."""
    with open(path) as f:
        budgets = json.load(f)['budgets']
    for phase in ('water', 'air'):
        if phase not in budgets:
            continue
        b = budgets[phase]
        total = (b['mass_in'] - b['mass_out'] - b['mass_back'] -
                 b['stored_change'])
        scale = max(b['mass_in'], b['mass_out'], abs(b['stored_change']))
        assert abs(total - b['closure']) <= 1e-12*scale
    do = budgets.get('do') or {}
    if do.get('closure') is None:
        return
    exchange = do.get('exchange') or 0.0
    total = (do['do_in'] + do['source'] + exchange - do['do_out'] -
             do['stored_change'])
    scale = max(do['do_in'], do['do_out'], abs(do['source']),
                abs(do['stored_change']))
    assert abs(total - do['closure']) <= 1e-12*scale
    if do.get('exchange') is not None:
        assert abs(do['closure']) <= 1e-9*scale


def test_records_page_is_the_records(tmp_path, monkeypatch):
    """docs/validation/records.md is what scripts/records_index.py writes
    from the committed records (one row each), and its check notices a
    record added without its row."""
    import shutil
    import sys
    sys.path.insert(0, os.path.join(HERE, '..', 'scripts'))
    import records_index
    assert records_index.main(['--check']) == 0
    assert [os.path.realpath(p) for p in records_index.record_paths()] \
        == [os.path.realpath(p) for p in ALL_RECORDS]
    text = open(records_index.PAGE).read()
    for path in ALL_RECORDS:
        assert '[%s](' % os.path.basename(path) in text
    # a copy of the folder with one more record: the page is stale there
    copy = tmp_path/'validation'
    shutil.copytree(records_index.VALIDATION, copy)
    shutil.copy(ALL_RECORDS[0], copy/'extra_record.json')
    monkeypatch.setattr(records_index, 'VALIDATION', str(copy))
    monkeypatch.setattr(records_index, 'PAGE', str(copy/'records.md'))
    assert records_index.main(['--check']) == 1
    assert records_index.main([]) == 0
    assert records_index.main(['--check']) == 0
    assert '[extra_record.json](extra_record.json)' in \
        (copy/'records.md').read_text()


@pytest.mark.parametrize('path', ALL_RECORDS, ids=os.path.basename)
def test_record_command_reproduces_its_parameters(path):
    """The recorded command, parsed by the current scene, gives the
    recorded model parameters (the record is re-runnable)."""
    from sphreaer_pysph.examples.chanson_chute import ChansonScene
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    with open(path) as f:
        rec = json.load(f)
    scene = dict(cheng=ChengScene, chanson=ChansonScene)[rec['case']]
    args = shlex.split(rec['command'])[3:]
    # the output folder of the original run is not needed
    if '-d' in args:
        i = args.index('-d')
        del args[i:i + 2]
    # A record without the outlets' kinds ran before their options
    # existed, with zero-gradient outlets only (docs/scenes.md, Outflow);
    # the scene's defaults have changed since.
    # An option given here is not checked below: it would read back what
    # was given.
    outlets = dict((k, rec['parameters'].get(k, 'zero-gradient'))
                   for k in ('air_outlet', 'water_outlet'))
    given = set()
    for key, kind in outlets.items():
        option = '--' + key.replace('_', '-')
        if option not in args:
            args += [option, kind]
            given.add(key)
    # Likewise the warm start's film: the skimming layer was Cheng's
    # default until stop 14
    if '--warm-start-film' not in args:
        args += ['--warm-start-film',
                 rec['parameters'].get('warm_start_film', 'skimming')]
        given.add('warm_start_film')
    # and Table 2's q: as printed, until stop 22 made the hc reading
    # Cheng's default (the records of that reading give all three options)
    if rec['case'] == 'cheng' and '--reading' not in args:
        args += ['--reading', rec['parameters'].get('reading', 'printed')]
    app = scene()
    app.args = args
    app._parse_command_line(force=True)
    app.scheme.consume_user_options(app.options)
    app.consume_user_options()
    app.configure_scheme()
    now = app.parameters()
    for key, kind in outlets.items():
        if key not in given:
            assert now[key] == kind, key
    # every record so far predates --wall-pressure: the paper's walls
    assert now['wall_pressure'] == rec['parameters'].get('wall_pressure',
                                                         'dynamic')
    # and --warm-start-film: the skimming layer
    if 'warm_start_film' not in given:
        assert now['warm_start_film'] == rec['parameters'][
            'warm_start_film']
    # and --wall-relaxation (stop 15): none, the paper's walls
    assert now['wall_relaxation'] == rec['parameters'].get('wall_relaxation')
    for key in ('dp', 'c0_water', 'c_air', 'background_pressure', 'alpha',
                'theta', 'water_continuity', 'pressure_form', 'q',
                'tank_depth', 'air_band', 'warm_start', 'Cs', 'Cu',
                'schmidt_K'):
        assert now[key] == pytest.approx(rec['parameters'][key]) \
            if isinstance(now[key], float) else \
            now[key] == rec['parameters'][key], key
    # ... and every other parameter both have (cfl, air_shifting,
    # alpha_air, downstream_length, tracer_thetas, ...: stop 47, from a
    # review), but those given above and `openmp`, which results.json
    # read as False for every run until stop 40 (the commands say which
    # ran with --openmp: SpillwayScene._uses_openmp)
    stored = dict((k, v) for k, v in rec['parameters'].items()
                  if k not in given | {'openmp'})
    assert changed_parameters(stored, json.loads(json.dumps(now))) == []
    # a parameter the scene no longer reports could not be re-run
    assert set(rec['parameters']) <= set(now)


#: Pre-registered records that will not be committed: file name -> why
#: (docs/validation.md). Their checks stay here, as written, and report
#: the reason as they skip; committing one of them is an error until it
#: is taken out of this table.
ABANDONED = {
    'cheng_dp006_steady_sigmaK500.json': 'the run was stopped at t = '
    '0.44 s, when the water on the chute had stalled (the crest 26 % below '
    'q at 0.42 s): recorded as cheng_dp006_sigmaK500_stopped044.json '
    '(docs/validation.md, "A longer run")',
    'cheng_dp008_viscous_film_dynamic_walls_5s.json': "item 8's run was "
    'lost with its machine at t = 4.70 s (its outflow 0.40-0.52 q over '
    '4.0-4.6 s, failing the check), started again from t = 0 for item '
    "10's reading of its walls and not carried to 5 s; item 10's own "
    'runs took its place (docs/validation.md, items 8 and 10)',
    'cheng_dp008_viscous_film_dynamic_walls_5s_theta_fit.json': 'theta '
    "was to be fitted on item 8's 5 s record, which was abandoned (above); "
    'the fit was made on the q = 0.168 reading instead (item 11)',
}


def _committed(path):
    """The record at ``path``, loaded; a test of an abandoned one skips
    with the reason (ABANDONED), and one that is neither committed nor
    abandoned fails."""
    name = os.path.basename(path)
    if name in ABANDONED:
        assert not os.path.exists(path), (
            '%s is committed: take it out of ABANDONED' % name)
        pytest.skip('abandoned: %s' % ABANDONED[name])
    assert os.path.exists(path), (
        'the pre-registered record %s is neither committed nor in '
        'ABANDONED' % name)
    with open(path) as f:
        return json.load(f)


STEADY = os.path.join(HERE, '..', 'docs', 'validation',
                      'cheng_dp006_steady_sigmaK500.json')


def test_steady_record_discharge_over_the_crest():
    """Issue 3's discharge check, on the committed 1 s run: averaged over
    t = 0.8-1.0 s the discharge over the crest is within 5 % of q (the
    tolerance fixed before the run finished: the reservoir's level adjusts
    with a time constant of about 0.3 s, docs/validation.md)."""
    rec = _committed(STEADY)
    assert rec['averaging']['t_from'] >= 0.8 - 1e-9
    assert rec['t_end'] == pytest.approx(1.0)
    assert abs(rec['discharge']['crest_error']) <= 0.05


#: Pre-registered two-phase Cheng runs: record -> (the options that define
#: it, t_end, start of the window). The checks below were written before
#: the runs were far:
#:
#: * ``*_fluid_walls_1s``: the walls' pressure from the fluid and alpha =
#:   0.01 (air 0.1), the first whose film kept moving (0.94 m/s over 0.1-0.2
#:   s at dp = 0.006, docs/validation.md); written on 2026-12-13 while the
#:   dp = 0.006 run was at 0.2 s and the dp = 0.008 one had just started
#:   (commit "pre-register ...");
#: * ``*_viscous_film_*``: alpha = 0.1 from the warm start's viscous film
#:   (the laminar film the artificial viscosity carries q in), with either
#:   wall pressure; written on 2026-12-13 (stop 13) before both runs were
#:   started; ``*_5s``: the paper's-walls run continued to 5 s for a
#:   settled DO profile (its film's transit is 2.7 s), written before the
#:   continuation started;
#: * ``*_q0168_*``: the reading of Table 2's q as 0.168 m^2/s (the
#:   critical depth 0.142 m that section 5.3 reports, "hc approximately
#:   0.14 m, in agreement with the experimental data"; q = 0.0168 gives
#:   0.031 m), from the viscous film at the paper's walls, with the deeper
#:   tank and air duct that flow needs; written on 2026-12-13 (stop 15)
#:   before the run started (the command: docs/validation.md, item 9);
#:   ``*_3s``: that run continued to 3.0 s (item 12), written on
#:   2026-12-17 (stop 18) before the continuation started; amended in
#:   stop 19 to branch from item 11's run (the same flow, theta fitted);
#: * ``*_relaxed_walls_5s``: item 10's run, the paper's walls with their
#:   density relaxed to the fluid's (``--wall-relaxation 0.005``) from t =
#:   0; item 10's own hypothesis is about the outflow from 2.4 s on
#:   (docs/validation.md), these generic checks were added on 2026-12-18
#:   (stop 19) with the run at 3.6 s, before its window (4.2-5.0 s).
#:
#: The bounds are those of the crest check above, the outflow's of the
#: Chanson checks, and the order of Table 4's experiment.
#: the options of the viscous-film runs (alpha = 0.1 for both phases)
_VISCOUS = dict(alpha=0.1, alpha_air=None, warm_start_film='viscous')
PREREGISTERED = {
    'cheng_dp006_fluid_walls_1s.json': (
        dict(wall_pressure='fluid', alpha=0.01, alpha_air=0.1), 1.0, 0.8),
    'cheng_dp008_fluid_walls_1s.json': (
        dict(wall_pressure='fluid', alpha=0.01, alpha_air=0.1), 1.0, 0.8),
    'cheng_dp008_viscous_film_fluid_walls_2s.json': (
        dict(_VISCOUS, wall_pressure='fluid'), 2.0, 1.6),
    'cheng_dp008_viscous_film_dynamic_walls_2s.json': (
        dict(_VISCOUS, wall_pressure='dynamic'), 2.0, 1.6),
    'cheng_dp008_viscous_film_dynamic_walls_5s.json': (
        dict(_VISCOUS, wall_pressure='dynamic'), 5.0, 4.2),
    'cheng_dp008_viscous_film_dynamic_walls_5s_theta_fit.json': (
        dict(_VISCOUS, wall_pressure='dynamic'), 5.0, 4.2),
    'cheng_dp008_q0168_viscous_film_dynamic_walls_2s.json': (
        dict(_VISCOUS, wall_pressure='dynamic', q=0.168), 2.0, 1.6),
    'cheng_dp008_q0168_viscous_film_dynamic_walls_3s.json': (
        dict(_VISCOUS, wall_pressure='dynamic', q=0.168), 3.0, 2.6),
    'cheng_dp008_viscous_film_relaxed_walls_5s.json': (
        dict(_VISCOUS, wall_pressure='dynamic', wall_relaxation=0.005),
        5.0, 4.2),
    # item 13: item 10's run with 0.06 m of floor past the toe
    'cheng_dp008_viscous_film_relaxed_walls_short_floor_4s.json': (
        dict(_VISCOUS, wall_pressure='dynamic', wall_relaxation=0.005,
             downstream_length=0.06), 4.0, 3.2),
}


def _preregistered_params(failed, names=PREREGISTERED):
    """The records ``names``, with a strict xfail on those that failed the
    check (``failed``: file name -> the measured numbers)."""
    return [pytest.param(name, id=name, marks=(
        [pytest.mark.xfail(strict=True, reason=failed[name])]
        if name in failed else [])) for name in names]


def _preregistered_record(name):
    rec = _committed(os.path.join(HERE, '..', 'docs', 'validation', name))
    options, t_end, t_from = PREREGISTERED[name]
    p = rec['parameters']
    assert p['air_phase'] is True
    assert dict((k, p.get(k)) for k in options) == options
    assert rec['t_end'] == pytest.approx(t_end)
    assert rec['averaging']['t_from'] >= t_from - 1e-9
    return rec


@pytest.mark.parametrize('name', _preregistered_params({
    'cheng_dp006_fluid_walls_1s.json': 'measured over 0.8-1.0 s: crest '
    '+12 %, outflow -49 % of q; the water in the domain grew by 9.4 of '
    'the 16.7 kg/m fed: not steady (docs/validation.md, item 6)',
    'cheng_dp008_fluid_walls_1s.json': 'measured over 0.8-1.0 s: crest '
    '+34 %, outflow -53 % of q; the water in the domain grew by 12.2 of '
    'the 16.9 kg/m fed: not steady (docs/validation.md, item 6)',
    'cheng_dp008_viscous_film_fluid_walls_2s.json': 'measured over '
    '1.6-2.0 s: crest -5.4 %, outflow -42 % of q: the water past the toe '
    'fills the duct and drains in surges (1.91 q over 0.8-1.2 s, 0.56 q '
    'over 1.6-2.0 s; docs/validation.md, item 7)',
    'cheng_dp008_q0168_viscous_film_dynamic_walls_2s.json': 'measured '
    'over 1.6-2.0 s: crest +0.6 %, outflow -8.9 % of q; the domain stored '
    '6.2 kg/m more water (the chute 3.6 of it) as its film slowed from '
    '2.00 m/s (1.2 s) to 1.86 m/s (2.0 s), after an outflow of 0.98-1.03 q '
    'over 0.8-1.2 s '
    '(docs/validation.md, item 9)',
    'cheng_dp008_viscous_film_relaxed_walls_5s.json': 'measured over '
    '4.2-5.0 s: crest -1.1 %, outflow -42.8 % of q; with the walls held at '
    "the fluid's density the film stalls as item 8's did: 0.44-0.55 q "
    'over each 0.4 s window of 2.4-4.0 s, the lower chute storing the rest '
    '(docs/validation.md, item 10)',
    'cheng_dp008_viscous_film_relaxed_walls_short_floor_4s.json': 'measured '
    'over 3.2-4.0 s: crest +0.55 %, outflow -44.6 % of q; with 0.06 m of '
    "floor past the toe the film stalls as item 10's did: 0.56, 0.42, 0.54, "
    '0.59 q over each 0.4 s window of 2.4-4.0 s, the chute storing +10.5 '
    'kg/m (docs/validation.md, item 13)'}))
def test_preregistered_record_reaches_q(name):
    """Averaged over the record's window (the last 20 % of the run): the
    discharge over the crest and the outflow within 5 % of q, both phases'
    budgets closed."""
    rec = _preregistered_record(name)
    for phase in ('water', 'air'):
        assert abs(rec['budgets'][phase]['closure']) < 1e-9
    assert abs(rec['discharge']['crest_error']) <= 0.05
    assert abs(rec['discharge']['outflow_error']) <= 0.05


@pytest.mark.parametrize('name', _preregistered_params({
    'cheng_dp006_fluid_walls_1s.json': 'measured over 0.8-1.0 s: DO at '
    'points 2-7 4.50 4.54 5.06 4.09 4.12 3.84 mg/L, not rising',
    'cheng_dp008_fluid_walls_1s.json': 'measured over 0.8-1.0 s: DO at '
    'points 2-7 3.71 4.15 3.94 4.19 3.92 3.81 mg/L, not rising',
    'cheng_dp008_viscous_film_dynamic_walls_2s.json': 'measured over '
    '1.6-2.0 s: DO at points 2-7 4.69 4.85 4.01 3.26 3.31 3.24 mg/L, '
    'falling; the film takes 2.7 s from the crest to the toe, more than '
    'the run (docs/validation.md, item 7)',
    'cheng_dp008_viscous_film_fluid_walls_2s.json': 'measured over '
    '1.6-2.0 s: DO at points 2-7 3.97 4.55 4.35 3.96 3.75 3.59 mg/L, '
    'falling from point 3 (docs/validation.md, item 7)',
    'cheng_dp008_viscous_film_relaxed_walls_5s.json': 'measured over '
    '4.2-5.0 s: DO at points 2-7 4.22 4.72 5.13 5.57 5.59 4.81 mg/L, '
    'falling at point 7 (docs/validation.md, item 10)',
    'cheng_dp008_viscous_film_relaxed_walls_short_floor_4s.json': 'measured '
    'over 3.2-4.0 s: DO at points 2-7 4.25 4.69 5.15 5.31 4.76 4.29 mg/L, '
    'falling after point 5 (docs/validation.md, item 13)'}))
def test_preregistered_record_do_rises_down_the_chute(name):
    """Over the same window the time-averaged DO does not fall from point
    2 to point 7 (as in Table 4's experiment)."""
    rec = _preregistered_record(name)
    do = [pt['do'] for pt in sorted(rec['points'],
                                    key=lambda q: q['number'])
          if pt['number'] >= 2]
    assert len(do) == 6
    assert all(b >= a for a, b in zip(do, do[1:])), do


WATER_ONLY = os.path.join(HERE, '..', 'docs', 'validation', 'boundaries',
                          'cheng_dp006_water_only.json')


def test_water_only_record_reaches_q():
    """The open boundaries and the discharge probes on the committed
    single-phase Cheng run (--no-air-phase, 2 s, averaged over 1.6-2.0 s):
    the crest discharge within the 5 % fixed for the steady check above,
    the outflow too, and the water budget closed. (The two-phase scene
    reaches one only at the q = 0.168 reading so far: docs/validation.md,
    item 12.)"""
    with open(WATER_ONLY) as f:
        rec = json.load(f)
    assert rec['parameters']['air_phase'] is False
    assert rec['t_end'] == pytest.approx(2.0)
    assert rec['averaging']['t_from'] >= 1.6 - 1e-9
    assert abs(rec['discharge']['crest_error']) <= 0.05
    assert abs(rec['discharge']['outflow_error']) <= 0.05
    assert abs(rec['budgets']['water']['closure']) < 1e-9
    assert 'air' not in rec['budgets']


CHANSON_STEADY = os.path.join(HERE, '..', 'docs', 'validation', 'chanson',
                              'chanson_dp008_two_phase_1p6s.json')


@pytest.mark.skipif(not os.path.exists(CHANSON_STEADY),
                    reason='the two-phase Chanson record is not committed')
def test_chanson_two_phase_record_reaches_q():
    """Issue 3's discharge check on a two-phase scene: the committed
    Chanson run (dp = 0.008, both outlets at the background pressure,
    1.6 s, averaged over 1.2-1.6 s). The bounds were written before the
    run reached 1.2 s: the discharge over the weir and the outflow within
    5 % of q (as for the Cheng checks above), both budgets closed, and air
    leaving through the toe (the plugged outlet of the earlier records let
    none out after t = 0). The outflow's bound is in the strict xfail
    below: it failed (measured -23 %)."""
    with open(CHANSON_STEADY) as f:
        rec = json.load(f)
    assert rec['case'] == 'chanson'
    assert rec['parameters']['air_phase'] is True
    assert rec['parameters']['air_outlet'] == 'pressure'
    assert rec['t_end'] == pytest.approx(1.6)
    assert rec['averaging']['t_from'] >= 1.2 - 1e-9
    for phase in ('water', 'air'):
        assert abs(rec['budgets'][phase]['closure']) < 1e-9
    assert rec['budgets']['air']['mass_out'] > 0.01
    assert abs(rec['discharge']['crest_error']) <= 0.05


@pytest.mark.skipif(not os.path.exists(CHANSON_STEADY),
                    reason='the two-phase Chanson record is not committed')
@pytest.mark.xfail(strict=True, reason='measured on the 1.6 s record: the '
                   'outflow is 23.3 % below q (the weir 4.6 %); the water '
                   'in the domain still grows: not steady yet')
def test_chanson_two_phase_record_outflow_reaches_q():
    """The outflow half of the pre-registered check above, kept apart
    because it fails: over 1.2-1.6 s the outflow within 5 % of q."""
    with open(CHANSON_STEADY) as f:
        rec = json.load(f)
    assert abs(rec['discharge']['outflow_error']) <= 0.05


CHANSON_OVERFALL = os.path.join(HERE, '..', 'docs', 'validation', 'chanson',
                                'chanson_dp008_two_phase_2p6s.json')


@pytest.mark.skipif(not os.path.exists(CHANSON_OVERFALL),
                    reason='the 2.6 s Chanson record is not committed')
def test_chanson_overfall_record_is_steady():
    """The Chanson run continued from 1.6 s with the overfall water outlet
    (the tailwater had risen behind the pressure outlet), and from 2.0 s
    with the outlet's removals out of the walls' reach and the walls'
    density reset (docs/validation.md). Written at t = 1.85 s of that run,
    before its averaging window: both budgets closed and air leaving at
    the toe; the discharges are in the strict xfail below (they failed)."""
    with open(CHANSON_OVERFALL) as f:
        rec = json.load(f)
    assert rec['case'] == 'chanson'
    assert rec['parameters']['air_phase'] is True
    assert rec['parameters']['water_outlet'] == 'overfall'
    assert rec['t_end'] == pytest.approx(2.6)
    assert rec['averaging']['t_from'] >= 2.2 - 1e-9
    for phase in ('water', 'air'):
        assert abs(rec['budgets'][phase]['closure']) < 1e-9
    assert rec['budgets']['air']['mass_out'] > 0.01


@pytest.mark.skipif(not os.path.exists(CHANSON_OVERFALL),
                    reason='the 2.6 s Chanson record is not committed')
@pytest.mark.xfail(strict=True, reason='measured on the 2.6 s record over '
                   '2.2-2.6 s: the weir 5.9 % and the outflow 7.0 % below q')
def test_chanson_overfall_record_reaches_q():
    """The discharge half of the pre-registered check above (written at
    t = 1.85 s): over 2.2-2.6 s the weir and the outflow within 5 % of q
    (the bound of the checks above), so that the water stored in the
    domain changes by less than 5 % of what is fed."""
    with open(CHANSON_OVERFALL) as f:
        rec = json.load(f)
    assert abs(rec['discharge']['crest_error']) <= 0.05
    assert abs(rec['discharge']['outflow_error']) <= 0.05


#: Issue 4's protocol for theta of eq. (20), written in stop 14 while the
#: 5 s run was at 2.3 s, before its r'' was known: theta is fitted on r''
#: alone (Table 5's experiment, 1.78) of the settled 5 s record, by
#: ``probes.fit_theta``; the check is a run from t = 0 with that theta
#: (``--theta``, 4 significant digits) and the 5 s record's command
#: otherwise. Its DO at points 2-6 are predictions; its r'' tests the
#: fit's log-linear law.
#:
#: The same protocol on the q = 0.168 reading (item 11 of
#: docs/validation.md), written in stop 17 after the 2 s record of item 9
#: was committed and before the check run was started: theta fitted on
#: that record's r'' (1.188 -> 0.6691), the check from t = 0 with the 2 s
#: record's command otherwise.
#: fitted-on record -> check record
THETA_PAIRS = {
    'cheng_dp008_viscous_film_dynamic_walls_5s.json':
        'cheng_dp008_viscous_film_dynamic_walls_5s_theta_fit.json',
    'cheng_dp008_q0168_viscous_film_dynamic_walls_2s.json':
        'cheng_dp008_q0168_viscous_film_dynamic_walls_2s_theta_fit.json',
}


def _theta_records(fitted_on):
    recs = []
    for name in (fitted_on, THETA_PAIRS[fitted_on]):
        recs.append(_committed(os.path.join(HERE, '..', 'docs',
                                            'validation', name)))
    return recs


#: parameters added to results.json after some records were made -> the
#: value the scene had before they were options (the floor past Cheng's
#: toe: geometry.ChengSpillway's default)
OPTIONS_SINCE = {'downstream_length': 0.2}


@pytest.mark.parametrize('fitted_on', sorted(THETA_PAIRS))
def test_theta_check_runs_the_fitted_theta(fitted_on):
    """The check record's theta is the one fitted on its pair's r'', and
    every other model parameter is that record's."""
    fitted, check = _theta_records(fitted_on)
    p0, p1 = fitted['parameters'], check['parameters']
    theta_fit = probes.fit_theta(p0['theta'], fitted['r_double_prime'])
    assert p1['theta'] == pytest.approx(theta_fit, rel=1e-3)
    for key in set(p0) - {'theta', 'openmp', 'output_interval'}:
        assert p1.get(key) == p0[key], key
    # a parameter the fitted record predates has the value the scene had
    # before it became an option
    for key in set(p1) - set(p0):
        assert key in OPTIONS_SINCE and p1[key] == OPTIONS_SINCE[key], key
    assert check['t_end'] == pytest.approx(fitted['t_end'])
    assert check['averaging']['t_from'] == pytest.approx(
        fitted['averaging']['t_from'])


#: check records that missed issue 4's bounds, with the measured numbers
THETA_CHECK_FAILED = {
    'cheng_dp008_q0168_viscous_film_dynamic_walls_2s.json': 'measured '
    'over 1.6-2.0 s with theta = 0.6691: DO 2.15 2.68 3.30 3.95 4.45 4.96 '
    'mg/L (-27 -21 -18 -9 -9 -7 %), mean 15.0 %, r\'\' = 1.66 (-6.5 %); '
    'ln r grew 0.88 times as much as theta at every point, where the '
    'fit\'s law is 1 (docs/validation.md, item 11)',
}


@pytest.mark.parametrize('fitted_on', _preregistered_params(
    THETA_CHECK_FAILED, sorted(THETA_PAIRS)))
def test_theta_check_meets_issue4_bounds(fitted_on):
    """Issue 4's goal on the check run (at dp = 0.008 here, not yet the
    paper's 0.004): Table 4 mean |error| at most 8.8 %, every point
    within 15 %, r'' within 6 % of Table 5's 1.78."""
    _, check = _theta_records(fitted_on)
    assert check['table4']['mean_abs'] <= 0.088
    assert check['table4']['worst_abs'] <= 0.15
    assert abs(check['r_double_prime_error']) <= 0.06


#: Pre-registered in stop 14, before the run was started: the Chanson
#: chute from the viscous warm start (54.7 mm, the film of the water's
#: artificial viscosity; the skimming layer's two-phase record above missed
#: q by 6-7 %), with the scene's outlets otherwise:
#:
#:   sphreaer run chanson_chute --dp 0.008 --tf 2.4 --output-interval 0.02
#:       --average-from 2.0 --warm-start-film viscous --openmp --continue
#:       -d <folder>
#:
#: The check is the one of the records above: over 2.0-2.4 s the
#: discharge over the weir and the outflow within 5 % of q, both budgets
#: closed, air leaving at the toe.
CHANSON_VISCOUS = os.path.join(HERE, '..', 'docs', 'validation', 'chanson',
                               'chanson_dp008_viscous_film_2p4s.json')


def _chanson_viscous_record(path, t_end, t_from):
    """The viscous-film Chanson record at ``path``, checked for its run
    (t_end, averaging from t_from), its closed budgets and the air leaving
    at the toe: the parts of the pre-registered check besides the
    discharges."""
    with open(path) as f:
        rec = json.load(f)
    p = rec['parameters']
    assert rec['case'] == 'chanson' and p['air_phase'] is True
    assert p['warm_start_film'] == 'viscous' and p['dp'] == 0.008
    assert rec['t_end'] == pytest.approx(t_end)
    assert rec['averaging']['t_from'] >= t_from - 1e-9
    for phase in ('water', 'air'):
        assert abs(rec['budgets'][phase]['closure']) < 1e-9
    assert rec['budgets']['air']['mass_out'] > 0.01
    return rec


@pytest.mark.skipif(not os.path.exists(CHANSON_VISCOUS),
                    reason='the viscous-film Chanson record is not committed')
def test_chanson_viscous_film_record_reaches_q():
    """The pre-registered check on the 2.4 s record, but the outflow's
    bound, which is in the strict xfail below (it failed)."""
    rec = _chanson_viscous_record(CHANSON_VISCOUS, 2.4, 2.0)
    assert abs(rec['discharge']['crest_error']) <= 0.05


@pytest.mark.skipif(not os.path.exists(CHANSON_VISCOUS),
                    reason='the viscous-film Chanson record is not committed')
@pytest.mark.xfail(strict=True, reason='measured on the 2.4 s record: the '
                   'outflow is 7.6 % above q over 2.0-2.4 s (1.065 and '
                   '1.098 q per 0.2 s; the weir -0.16 %): the chute still '
                   'drains the warm start\'s thick film')
def test_chanson_viscous_film_record_outflow_reaches_q():
    """The outflow half of the pre-registered check on the 2.4 s record:
    over 2.0-2.4 s the outflow within 5 % of q."""
    rec = _chanson_viscous_record(CHANSON_VISCOUS, 2.4, 2.0)
    assert abs(rec['discharge']['outflow_error']) <= 0.05


#: The same run continued, each continuation pre-registered in stop 24
#: after the record before it and before the continuation was started,
#: with the same check over its last 0.4 s:
#:
#: * to 2.8 s, after the 2.4 s record (outflow +7.6 %, falling from 1.9 q
#:   at 1 s to 1.07-1.10 q);
#: * to 3.6 s, after the 2.8 s record (weir -7.3 %, outflow +7.3 %);
#: * to 4.4 s (stop 25), after the 3.6 s record (weir -5.8 %, outflow
#:   -1.6 %; the water upstream of the crest section rising at 0.050 q
#:   over 3.2-3.6 s: the reservoir still fills);
#: * to 5.2 s (stop 25), after the 4.4 s record (weir -4.0 %, outflow
#:   -5.8 %; the chute and the reservoir each still storing about 0.03 q:
#:   read a pass or a fail together with those rates, results.json's
#:   crest_from_storage and the outflow against q);
#:
#:   sphreaer run chanson_chute --dp 0.008 --tf T --output-interval 0.02
#:       --average-from T_FROM --warm-start-film viscous --openmp
#:       --continue -d <folder>
#:
#: file name -> (T, T_FROM).
CHANSON_VISCOUS_CONTINUED = {
    'chanson_dp008_viscous_film_2p8s.json': (2.8, 2.4),
    'chanson_dp008_viscous_film_3p6s.json': (3.6, 3.2),
    'chanson_dp008_viscous_film_4p4s.json': (4.4, 4.0),
    'chanson_dp008_viscous_film_5p2s.json': (5.2, 4.8),
}

#: The continuations whose discharges failed the check: the measured
#: numbers.
CHANSON_VISCOUS_CONTINUED_FAILED = {
    'chanson_dp008_viscous_film_2p8s.json': 'measured over 2.4-2.8 s: the '
    'weir 7.3 % below q, the outflow 7.3 % above (1.096 and 1.065 q per '
    '0.2 s): the chute still drains while the reservoir fills',
    'chanson_dp008_viscous_film_3p6s.json': 'measured over 3.2-3.6 s: the '
    'weir 5.8 % below q, the outflow 1.6 % below (0.953 and 1.028 q per '
    '0.2 s): the outflow is within 5 %, the weir is not',
    'chanson_dp008_viscous_film_4p4s.json': 'measured over 4.0-4.4 s: the '
    'weir 4.0 % below q, the outflow 5.8 % below (0.931 and 0.962 q per '
    '0.2 s): the weir is within 5 %, the outflow is not; the chute and '
    'the reservoir still store water (0.03 q each)',
    'chanson_dp008_viscous_film_5p2s.json': 'measured over 4.8-5.2 s: the '
    'weir 5.3 % below q (5.6 % by conservation), the outflow 8.5 % below '
    '(0.912 and 0.932 q per 0.2 s): the chute and the reservoir store '
    'more water (303.0 kg/m at 5.2 s, 299.1 at 4.4 s)',
}


def _chanson_viscous_continued(name):
    path = os.path.join(HERE, '..', 'docs', 'validation', 'chanson', name)
    _committed(path)
    return _chanson_viscous_record(path, *CHANSON_VISCOUS_CONTINUED[name])


@pytest.mark.parametrize('name', sorted(CHANSON_VISCOUS_CONTINUED))
def test_chanson_viscous_film_continued_record(name):
    """The check on a continuation but its discharges, which are in the
    test below."""
    _chanson_viscous_continued(name)


@pytest.mark.parametrize('name', _preregistered_params(
    CHANSON_VISCOUS_CONTINUED_FAILED, sorted(CHANSON_VISCOUS_CONTINUED)))
def test_chanson_viscous_film_continued_record_reaches_q(name):
    rec = _chanson_viscous_continued(name)
    assert abs(rec['discharge']['crest_error']) <= 0.05
    assert abs(rec['discharge']['outflow_error']) <= 0.05

