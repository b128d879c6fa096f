"""The accuracy-cost study's tabulation (studies/accuracy_cost.py), on a
committed run record: the numbers in its rows are the record's."""
import json
import os
import shutil
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
RECORD = os.path.join(HERE, '..', 'docs', 'validation',
                      'cheng_dp006_warm_sigmaK500.json')

pytest.importorskip('automan')
sys.path.insert(0, os.path.join(HERE, '..', 'studies'))
import accuracy_cost  # noqa: E402
from sphreaer_pysph import probes  # noqa: E402
from sphreaer_pysph.guard import BLOW_UP_FILE  # noqa: E402


class _Case:
    def __init__(self, folder, name, params):
        self.folder, self.name, self.params = folder, name, params

    def input_path(self, *parts):
        return os.path.join(self.folder, *parts)


def _cases(tmp_path):
    done = tmp_path/'dp0.006'
    done.mkdir()
    shutil.copy(RECORD, str(done/'results.json'))
    missing = tmp_path/'alpha0.01'
    missing.mkdir()
    blown = tmp_path/'soft_air'
    blown.mkdir()
    # what the guard writes (tests/test_guard.py checks that it does)
    (blown/BLOW_UP_FILE).write_text(json.dumps(dict(
        t=0.0085, step=2750, cause="non-finite au in array 'water'")))
    return [_Case(str(done), 'dp0.006', dict(dp=0.006)),
            _Case(str(missing), 'alpha0.01', dict(alpha=0.01)),
            _Case(str(blown), 'soft_air', dict(c0_air=40.0))]


def test_rows_carry_the_record_numbers(tmp_path):
    with open(RECORD) as f:
        rec = json.load(f)
    done, missing, blown = [accuracy_cost.row(c) for c in _cases(tmp_path)]
    assert missing['failed'] and not done['failed'] and blown['failed']
    assert missing['blow_up'] is None and done['blow_up'] is None
    assert blown['blow_up']['step'] == 2750
    assert done['mean_error'] == rec['table4']['mean_abs']
    assert done['worst_error'] == rec['table4']['worst_abs']
    assert done['r_error'] == rec['r_double_prime_error']
    assert done['wall_time'] == rec['wall_time']
    assert done['particles'] == sum(rec['particles_final'].values())
    # processor time: only a count from t = 0 prices the run
    assert done['cpu_time'] is None and rec.get('cpu_time') is None
    # the points at the rule's depths, where the record has them
    with open(os.path.join(tmp_path, 'dp0.006', 'results.json'), 'w') as f:
        json.dump(dict(rec, points_dc_scaled=dict(
            table4=dict(mean_abs=0.07), r_double_prime_error=-0.02),
            bulk=dict(table4=dict(mean_abs=0.1, worst_abs=0.14),
                      r_double_prime_error=0.15),
            section=dict(table4=dict(mean_abs=0.05, worst_abs=0.08),
                         r_double_prime_error=0.04)), f)
    scaled = accuracy_cost.row(_Case(str(tmp_path/'dp0.006'), 'dp0.006', {}))
    assert (scaled['mean_error_dc'], scaled['r_error_dc']) == (0.07, -0.02)
    assert (scaled['mean_error_bulk'], scaled['worst_error_bulk'],
            scaled['r_error_bulk']) == (0.1, 0.14, 0.15)
    assert (scaled['mean_error_section'], scaled['worst_error_section'],
            scaled['r_error_section']) == (0.05, 0.08, 0.04)
    assert done['mean_error_dc'] is None
    for from_step, expected in ((0, 123.0), (700, None)):
        with open(os.path.join(tmp_path, 'dp0.006', 'results.json'),
                  'w') as f:
            json.dump(dict(rec, cpu_time=123.0, cpu_from_step=from_step), f)
        assert accuracy_cost.row(_Case(str(tmp_path/'dp0.006'), 'dp0.006',
                                       {}))['cpu_time'] == expected


def test_tables_are_written(tmp_path):
    rows = [accuracy_cost.row(c) for c in _cases(tmp_path)]
    problem = accuracy_cost.ChengLeverCost.__new__(
        accuracy_cost.ChengLeverCost)
    accuracy_cost.write_table(rows, str(tmp_path/'a.md'), problem)
    accuracy_cost.write_cost_table(rows, str(tmp_path/'b.md'), problem)
    a = (tmp_path/'a.md').read_text().splitlines()
    b = (tmp_path/'b.md').read_text().splitlines()
    with open(RECORD) as f:
        rec = json.load(f)
    assert '%.1f %%' % (100*rec['table4']['worst_abs']) in a[4]
    # a record from before points_dc_scaled: '-' in that column (and in
    # bulk's and section's)
    assert a[4].endswith('| - / - | - / - / - | - / - / - |')
    assert 'no results.json' in a[5] and 'no results.json' in b[5]
    unstarted = accuracy_cost.row(_Case(str(tmp_path/'nowhere'), 'x', {}))
    accuracy_cost.write_table([unstarted], str(tmp_path/'c.md'), problem)
    assert '| x |  | not started |' in (tmp_path/'c.md').read_text()
    # a case under way says how far it got (its last budget record)
    running = tmp_path/'running'
    running.mkdir()
    (running/'flow_budget.json').write_text(json.dumps(dict(history=[
        dict(t=0.0, step=0), dict(t=0.52, step=130000)])))
    under_way = accuracy_cost.row(_Case(str(running), 'y', {}))
    accuracy_cost.write_table([under_way], str(tmp_path/'d.md'), problem)
    assert 't = 0.520 s reached (step 130000' in \
        (tmp_path/'d.md').read_text()
    for table in (a, b):
        assert "blew up at t = 0.0085 s (step 2750): non-finite au in " \
            "array 'water'" in table[6]
    # the baseline against itself, and its wall time per second of flow
    assert '| 1.00 |' in b[4]
    assert '%.2f' % (rec['wall_time']/rec['t_end']/3600) in b[4]
    # another case against it: per second of flow, not per run (stop 47)
    slower = dict(rows[0], name='slower', wall_time=3*rec['wall_time'],
                  t_end=1.5*rec['t_end'])
    accuracy_cost.write_cost_table(rows + [slower], str(tmp_path/'e.md'),
                                   problem)
    assert '| 2.00 |' in (tmp_path/'e.md').read_text().splitlines()[-1]


def test_a_report_of_an_interrupted_run_is_not_a_row(tmp_path):
    """``sphreaer report`` writes results.json for an interrupted run too:
    against the study's end time it is a case under way, whose numbers
    (of another window) are in no row, the spread line's included."""
    with open(RECORD) as f:
        rec = json.load(f)
    assert rec['t_end'] < 1.0      # the record is of a 0.4 s run
    case = _cases(tmp_path)[0]
    assert not accuracy_cost.row(case, tf=rec['t_end'])['failed']
    partial = accuracy_cost.row(case, tf=3.0)
    assert partial['failed'] and partial['partial']
    assert partial['reached'] == (rec['t_end'], rec['steps'])
    assert 'mean_error' not in partial
    problem = accuracy_cost.ChengCost.__new__(accuracy_cost.ChengCost)
    accuracy_cost.write_table([partial], str(tmp_path/'p.md'), problem)
    assert 'not finished: its results.json is of t = %.3f s (step %d)' % (
        rec['t_end'], rec['steps']) in (tmp_path/'p.md').read_text()
    base = dict(name='dp0.008', params={}, failed=False, do=_baseline_do())
    assert accuracy_cost.spread_line(
        [base, dict(partial, name='dp0.00799')]) is None


BASELINE_RECORD = os.path.join(
    HERE, '..', 'docs', 'validation',
    'cheng_dp008_q0168_viscous_film_dynamic_walls_3s.json')


def _baseline_do():
    with open(BASELINE_RECORD) as f:
        return [p['do'] for p in json.load(f)['points']]


@pytest.mark.parametrize('upper, toe, reading', [
    (0.14, 0.51, 'spread'), (-0.14, -0.6, 'spread'),
    (0.16, 0.8, None),          # the toe moves, but so does the chute
    (0.3, 0.19, 'not spread'), (0.0, -0.19, 'not spread'),
    (0.0, 0.3, None), (0.0, 0.49, None),
    (0.0, 0.4996, 'spread'), (0.1504, 0.6, 'spread'),   # 0.50, 0.15
    (0.0, 0.2004, 'not spread')])                        # 0.20
def test_spread_reading_is_the_preregistered_rule(upper, toe, reading):
    """stop 35's reading of dp0.00799 against the baseline (point 7 by 0.5
    mg/L or more with points 2-6 within 0.15: spread; point 7 within 0.2:
    not spread; else none), on the baseline record's DO."""
    base = _baseline_do()
    do = list(base)
    do[3] += upper              # point 4
    do[6] += toe                # point 7
    do[0] += 1.0                # point 1 (the inlet) is not read
    diff, got = accuracy_cost.spread_reading(do, base)
    assert got == reading
    assert len(diff) == 6 and diff[2] == pytest.approx(upper, abs=0.005)
    assert diff[5] == pytest.approx(toe, abs=0.005)


def test_spread_line_in_the_table_once_both_cases_finished(tmp_path):
    base = dict(name='dp0.008', params={}, failed=False, do=_baseline_do())
    perturbed = dict(base, name='dp0.00799',
                     do=base['do'][:6] + [base['do'][6] + 0.7])
    assert accuracy_cost.spread_line([base]) is None
    assert accuracy_cost.spread_line(
        [base, dict(perturbed, failed=True)]) is None
    line = accuracy_cost.spread_line([base, perturbed])
    assert line.endswith('+0.00 +0.00 +0.00 +0.00 +0.00 +0.70 mg/L; '
                         'reading: spread.')
    # a dry point 2-7 (point 1 is not read) gives no reading, and says so
    wet_inlet = dict(perturbed, do=[None] + perturbed['do'][1:])
    assert accuracy_cost.spread_line([base, wet_inlet]) == line
    dry = dict(perturbed, do=perturbed['do'][:4] + [None] +
               perturbed['do'][5:])
    assert accuracy_cost.spread_line([base, dry]).endswith(
        'no reading, points 5 without water in one of the two.')
    # and write_table puts it under the table
    rows = [accuracy_cost.row(c) for c in _cases(tmp_path)]
    problem = accuracy_cost.ChengCost.__new__(accuracy_cost.ChengCost)
    for r in (base, perturbed):
        r.update(t_end=3.0, mean_error=0.1, worst_error=0.2, r_error=0.0,
                 crest_error=0.0, wall_time=1.0, cpu_time=None,
                 particle_steps=1.0, steps=1, blow_up=None)
    accuracy_cost.write_table(rows + [base, perturbed],
                              str(tmp_path/'t.md'), problem)
    lines = (tmp_path/'t.md').read_text().splitlines()
    # the spread line, then the resolution line (the rows hold a dp0.006)
    assert lines[-3] == line
    assert lines[-1] == accuracy_cost.resolution_line(rows + [base, perturbed])
    # the record's own rows carry the DO at the seven points
    assert accuracy_cost.row(_Case(str(tmp_path/'dp0.006'), 'dp0.006',
                                   {}))['do'] == [
        p['do'] for p in json.load(open(RECORD))['points']]


def test_plot_shows_the_finished_cases(tmp_path):
    rows = [accuracy_cost.row(c) for c in _cases(tmp_path)]
    accuracy_cost.plot(rows, str(tmp_path/'fig'/'a.png'))
    # the finished case's point and label are drawn: not the empty plot
    accuracy_cost.plot([], str(tmp_path/'fig'/'empty.png'))
    assert (tmp_path/'fig'/'a.png').read_bytes() != \
        (tmp_path/'fig'/'empty.png').read_bytes()


def test_cost_study_baseline_is_the_preregistered_3s_run():
    """ChengCost's baseline is the run of the pre-registered steady 3 s
    record (the same options, end and window, at the scene's default
    reading, which is that record's q), so that the record prices it."""
    sys.path.insert(0, HERE)
    from test_validation_record import PREREGISTERED
    from sphreaer_pysph.examples.cheng_spillway import ChengScene
    options, t_end, t_from = PREREGISTERED[
        'cheng_dp008_q0168_viscous_film_dynamic_walls_3s.json']
    study = accuracy_cost.ChengCost
    assert study.levers[study.reference] == {}
    assert study.baseline['dp'] == 0.008
    for key in ('wall_pressure', 'warm_start_film'):
        assert study.baseline[key] == options[key]
    assert 'q' not in study.baseline and 'reading' not in study.baseline
    reading = ChengScene.readings[ChengScene.default_reading]
    assert reading['q'] == options['q']
    with open(os.path.join(HERE, '..', 'docs', 'validation',
                           'cheng_dp008_q0168_viscous_film_dynamic_walls_'
                           '3s.json')) as f:
        record = json.load(f)
    rec = record['parameters']
    assert (reading['tank_depth'], reading['air_band']) == \
        (rec['tank_depth'], rec['air_band'])
    assert (study.tf, study.average_from) == (t_end, t_from)
    # alpha = 0.1 and no separate air alpha, the pre-registered options:
    # the scene's defaults, which neither the record's command nor the
    # study's set
    assert (rec['alpha'], rec['alpha_air']) == \
        (options['alpha'], options['alpha_air']) == (0.1, None)
    assert '--alpha' not in record['command']
    assert 'alpha' not in study.baseline and '--alpha' not in study.fixed
    assert '--sigma-K 500' in study.fixed
    # the lever doubles the duct
    assert study.levers['deep_air']['air_band'] == 2*reading['air_band']


def _options(command):
    """{option: value} of a ``sphreaer run`` command line (flags -> None),
    without its folder and threads."""
    words = command.replace('=', ' ').split()
    words = words[words.index('cheng_spillway') + 1:]
    out, i = {}, 0
    while i < len(words):
        key = words[i]
        value = None
        if i + 1 < len(words) and not words[i + 1].startswith('-'):
            value = words[i + 1]
            try:        # 3 and 3.0 are the same end time
                value = float(value)
            except ValueError:
                pass
            i += 1
        out[key] = value
        i += 1
    for key in ('-d', '--openmp'):
        out.pop(key, None)
    return out


def _theta_bulk_unrecorded():
    """ChengCost as before theta_bulk's record was committed (stop 40):
    the case is run, and its row read from its folder."""
    class Unrecorded(accuracy_cost.ChengCost):
        recorded = dict((k, v) for k, v in
                        accuracy_cost.ChengCost.recorded.items()
                        if k != 'theta_bulk')
    return Unrecorded


def test_theta_bulk_case_has_one_theta(tmp_path):
    """The theta_bulk case runs the baseline's options with its own theta
    (fitted on dry_start's flux-weighted r'' by probes.fit_theta), and no
    other case's command changes."""
    study = _theta_bulk_unrecorded()
    problem = study(str(tmp_path/'sim'), str(tmp_path/'out'))
    cases = dict((c.name, c) for c in problem.cases)
    command = cases['theta_bulk'].command
    assert command.count('--theta') == 1
    ours = _options(command)
    assert ours['--theta'] == 0.5431
    with open(os.path.join(HERE, '..', 'docs', 'validation',
                           'cheng_dp008_dry_start_3s.json')) as f:
        bulk = json.load(f)['bulk']
    assert probes.fit_theta(0.6691, bulk['r_double_prime']) == \
        pytest.approx(0.5431, abs=5e-5)
    baseline = _options(cases['alpha0.01'].command)
    baseline.pop('--alpha')
    ours.pop('--theta')
    # the baseline's theta and the paper's, as tracers on the same flow
    assert ours.pop('--tracer-thetas') == '0.6691,0.2'
    assert baseline.pop('--theta') == 0.6691
    assert ours == baseline
    for name, case in cases.items():
        if name != 'theta_bulk':
            assert '--theta 0.6691' in case.command, name


def test_cost_study_recorded_baseline_is_that_command(tmp_path,
                                                      no_parked_cases):
    """ChengCost does not run its baseline again: the committed 3 s record
    is a run of the baseline's command (the theta of the study's cases
    included; the record spells out the reading's q, tank and duct, the
    scene's defaults), and the baseline's row carries its numbers."""
    study = accuracy_cost.ChengCost
    path = study.recorded[study.reference]
    with open(path) as f:
        rec = json.load(f)
    problem = study(str(tmp_path/'sim'), str(tmp_path/'out'))
    assert study.reference not in [c.name for c in problem.cases]
    lever = [c for c in problem.cases if c.name == 'alpha0.01'][0]
    ours = _options(lever.command)
    assert ours.pop('--alpha') == 0.01
    theirs = _options(rec['command'])
    for key, value in (('--q', 0.168), ('--tank-depth', 0.3),
                       ('--air-band', 0.15)):
        assert theirs.pop(key) == value
    assert ours == theirs
    assert theirs['--theta'] == rec['parameters']['theta']
    base = problem.rows()[0]
    assert base['name'] == study.reference and not base['failed']
    assert base['mean_error'] == rec['table4']['mean_abs']
    assert base['wall_time'] == rec['wall_time']


def test_cost_study_recorded_cases_are_those_commands(tmp_path,
                                                      no_parked_cases):
    """A recorded case besides the baseline is a run of exactly that case's
    command, every segment at a clean commit, and its row is its record:
    its blow-up where it blew up, else its Table 4 numbers over the
    study's own averaging window at the study's end time."""
    study = accuracy_cost.ChengCost

    class Everything(study):
        recorded = {}
    commands = dict((c.name, c.command) for c in Everything(
        str(tmp_path/'a'), str(tmp_path/'b')).cases)
    rows = dict((r['name'], r) for r in study(
        str(tmp_path/'c'), str(tmp_path/'d')).rows())
    others = [name for name in study.recorded if name != study.reference]
    assert others
    for name in others:
        with open(study.recorded[name]) as f:
            rec = json.load(f)
        assert _options(rec['command']) == _options(commands[name]), name
        assert not any(c.endswith('-dirty')
                       for c in rec['commit'].split(' + ')), name
        if rec.get('blow_up') is not None:
            assert rows[name]['failed'] and rows[name]['blow_up'] == \
                rec['blow_up']
            assert rec['t_end'] == rec['blow_up']['t']
        else:
            assert not rows[name]['failed'], name
            assert rec['t_end'] == pytest.approx(study.tf, abs=1e-9)
            assert rec['averaging']['t_from'] == study.average_from
            assert rows[name]['mean_error'] == rec['table4']['mean_abs']
            assert rows[name]['worst_error'] == rec['table4']['worst_abs']
            assert rows[name]['r_error'] == rec['r_double_prime_error']
            assert rows[name]['crest_error'] == \
                rec['discharge']['crest_error']
            assert rows[name]['steps'] == rec['steps']


def _with_tracers(tmp_path):
    """A case folder whose results.json is RECORD with two DO tracers (and
    a flux-weighted reading of the run's own DO, which one tracer
    lacks)."""
    with open(RECORD) as f:
        rec = json.load(f)
    # a finished study case's (the record is of a 0.4 s run)
    rec['t_end'] = accuracy_cost.ChengCost.tf
    rec['bulk'] = dict(table4=dict(mean_abs=0.05, worst_abs=0.07),
                       r_double_prime_error=0.01)
    rec['points_dc_scaled'] = dict(table4=dict(mean_abs=0.09),
                                   r_double_prime_error=0.03)
    rec['tracers'] = [
        dict(theta=0.6691, table4=dict(mean_abs=0.12, worst_abs=0.25),
             r_double_prime_error=-0.06, points=[dict(do=1.3)]*7,
             bulk=dict(table4=dict(mean_abs=0.2, worst_abs=0.3),
                       r_double_prime_error=0.1)),
        dict(theta=0.2, table4=dict(mean_abs=0.48, worst_abs=0.6),
             r_double_prime_error=-0.34, points=[dict(do=1.29)]*7)]
    folder = tmp_path/'theta_bulk'
    folder.mkdir()
    (folder/'results.json').write_text(json.dumps(rec))
    return rec, _Case(str(folder), 'theta_bulk', {})


def test_row_at_a_tracer_reads_its_do_and_the_runs_cost(tmp_path):
    rec, case = _with_tracers(tmp_path)
    own = accuracy_cost.row(case)
    assert own['mean_error'] == rec['table4']['mean_abs']
    assert own['mean_error_bulk'] == 0.05
    assert (own['mean_error_dc'], own['r_error_dc']) == (0.09, 0.03)
    at = accuracy_cost.row(case, 0.2)
    assert (at['mean_error'], at['worst_error'], at['r_error']) == \
        (0.48, 0.6, -0.34)
    assert at['do'] == [1.29]*7
    # a reading the tracer does not carry is not taken from the run's DO
    assert at['mean_error_bulk'] is None and at['r_error_dc'] is None
    assert at['mean_error_dc'] is None
    assert accuracy_cost.row(case, 0.6691)['worst_error_bulk'] == 0.3
    for key in ('wall_time', 'steps', 'particle_steps', 'crest_error',
                't_end', 'particles'):
        assert at[key] == own[key], key
    with pytest.raises(ValueError, match=r'theta_bulk.*no DO tracer at '
                       r'theta = 0.5 \(its tracers: \[0.6691, 0.2\]\)'):
        accuracy_cost.row(case, 0.5)
    del rec['tracers']
    (tmp_path/'theta_bulk'/'results.json').write_text(json.dumps(rec))
    with pytest.raises(ValueError, match='its tracers: none'):
        accuracy_cost.row(case, 0.2)


@pytest.fixture
def no_parked_cases(tmp_path, monkeypatch):
    """The study's tables as on a machine with nothing parked and no
    validation record (the repository's own do not leak into a test)."""
    monkeypatch.setattr(accuracy_cost, 'RESUME', str(tmp_path/'resume'))
    study = accuracy_cost.ChengCost
    assert study.borrowed == {'dp0.004': (accuracy_cost.VALIDATION_RECORD,
                                          accuracy_cost.VALIDATION_RUN)}
    monkeypatch.setattr(study, 'borrowed', dict(
        (name, (str(tmp_path/'none.json'), str(tmp_path/'no_run')))
        for name in study.borrowed))


def test_resolution_line(tmp_path):
    """The resolution line: the finer case's differences from the
    baseline at points 2-7 and the points beyond the spread's largest
    difference; none before the three cases have finished with water
    there."""
    base = dict(name='dp0.008', params={}, failed=False, do=_baseline_do())
    perturbed = dict(base, name='dp0.00799',
                     do=[d + 0.05 for d in base['do']])
    fine = dict(base, name='dp0.006',
                do=base['do'][:3] + [base['do'][3] - 0.3, base['do'][4]] +
                [base['do'][5] + 0.06, base['do'][6] + 0.051])
    assert accuracy_cost.resolution_line([base, fine]) is None
    assert accuracy_cost.resolution_line(
        [base, dict(fine, failed=True), perturbed]) is None
    dry = dict(fine, do=fine['do'][:2] + [None] + fine['do'][3:])
    assert accuracy_cost.resolution_line([base, dry, perturbed]) is None
    line = accuracy_cost.resolution_line([base, fine, perturbed])
    assert line.endswith('+0.00 +0.00 -0.30 +0.00 +0.06 +0.05 mg/L; beyond '
                         'the spread (0.05 mg/L at most) at points 4 6.'), \
        line


def test_resolution_of_the_committed_records(tmp_path, no_parked_cases):
    """dp0.006 against the baseline (read in stop 43, docs/
    accuracy_cost.md): lower DO at every point 2-7, beyond the spread at
    each, by 0.15-0.37 mg/L; priced, not a lever (more particle-steps
    than the baseline's, so stop 34's rule does not apply)."""
    study = accuracy_cost.ChengCost
    assert 'dp0.006' in study.recorded
    rows = dict((r['name'], r) for r in
                study(str(tmp_path/'a'), str(tmp_path/'b')).rows())
    fine, base = rows['dp0.006'], rows['dp0.008']
    diff = [a - b for a, b in zip(fine['do'][1:], base['do'][1:])]
    assert all(-0.4 < d < -0.1 for d in diff), diff
    assert fine['particle_steps'] > 2*base['particle_steps']
    line = accuracy_cost.resolution_line(list(rows.values()))
    assert line.endswith('at points 2 3 4 5 6 7.'), line


def test_spread_of_the_committed_pair(tmp_path, no_parked_cases):
    """The spread line of the study's table from the committed records of
    SPREAD_CASES (docs/accuracy_cost.md, read in stop 40): point 7 within
    0.2 mg/L of the baseline's, so 'not spread', and every point 2-7
    within 0.07 mg/L, as docs/validation.md and README say."""
    study = accuracy_cost.ChengCost
    assert set(accuracy_cost.SPREAD_CASES) <= set(study.recorded)
    rows = study(str(tmp_path/'a'), str(tmp_path/'b')).rows()
    line = accuracy_cost.spread_line(rows)
    assert line is not None and line.endswith('reading: not spread.')
    by_name = dict((r['name'], r) for r in rows)
    perturbed, base = [by_name[n]['do'] for n in accuracy_cost.SPREAD_CASES]
    diff, reading = accuracy_cost.spread_reading(perturbed, base)
    assert reading == 'not spread'
    assert max(abs(d) for d in diff) <= 0.07


def test_cost_study_tracer_rows(tmp_path, no_parked_cases):
    """theta_bulk's tracers are rows of their own (the DO at their theta,
    the run's cost), labelled with their theta and the case they ride."""
    study = _theta_bulk_unrecorded()
    sim = tmp_path/'sim'
    problem = study(str(sim), str(tmp_path/'out'))
    folder = os.path.dirname(dict((c.name, c) for c in problem.cases)[
        'theta_bulk'].input_path('results.json'))
    os.makedirs(folder)
    _, case = _with_tracers(tmp_path)
    shutil.copy(case.input_path('results.json'), folder)
    rows = dict((r['name'], r) for r in problem.rows())
    low = rows['theta_bulk@0.2']
    assert low['mean_error'] == 0.48 and not low['failed']
    assert low['params']['theta'] == 0.2
    assert low['params']['tracer_of'] == 'theta_bulk'
    assert 'tracer_thetas' not in low['params']
    assert rows['theta_bulk@0.6691']['r_error'] == -0.06
    assert rows['theta_bulk']['wall_time'] == low['wall_time']
    for name, (of, theta) in study.tracer_rows.items():
        assert theta in [float(t) for t in
                         study.levers[of]['tracer_thetas'].split(',')], name

    class Without(study):
        levers = dict((k, v) for k, v in study.levers.items()
                      if k != 'theta_bulk')
    with pytest.raises(ValueError, match="'theta_bulk@0.6691' rides case "
                       "'theta_bulk', which Without neither records"):
        Without(str(tmp_path/'w'), str(tmp_path/'x')).rows()
    # and the committed record's tracers are its rows
    rows = dict((r['name'], r) for r in accuracy_cost.ChengCost(
        str(tmp_path/'r'), str(tmp_path/'s')).rows())
    rec = _recorded('theta_bulk')
    for name, (of, theta) in study.tracer_rows.items():
        tracer = accuracy_cost.at_tracer(rec, theta, of)
        assert rows[name]['mean_error'] == tracer['table4']['mean_abs']
        assert rows[name]['steps'] == rec['steps']


def test_cost_study_takes_dp0004_from_the_validation_run(
        tmp_path, no_parked_cases):
    """The paper's resolution is run once, by tests/test_validation.py,
    with the study's options and theta (and DO tracers, which leave the
    flow unchanged to the bit, tests/test_tracers.py): its record is the
    study's dp0.004 row; until it exists, the run's folder says how far
    the run got."""
    sys.path.insert(0, HERE)
    import test_validation
    from sphreaer_pysph import ReaerationScheme
    study = accuracy_cost.ChengCost
    # the fixture's stand-ins for the repository's real places
    record, folder = study.borrowed['dp0.004']
    assert accuracy_cost.VALIDATION_RECORD == test_validation.RECORD
    assert accuracy_cost.VALIDATION_RUN == os.path.join(
        test_validation.ROOT, 'validation_runs', 'cheng_dp004')
    problem = study(str(tmp_path/'a'), str(tmp_path/'b'))
    assert 'dp0.004' not in [c.name for c in problem.cases]

    class Everything(study):
        borrowed = {}
    ours = _options(dict((c.name, c.command) for c in Everything(
        str(tmp_path/'c'), str(tmp_path/'d')).cases)['dp0.004'])
    theirs = _options('sphreaer run ' + ' '.join(
        test_validation.VALIDATION_ARGS))
    assert [float(t) for t in theirs.pop('--tracer-thetas').split(',')] \
        == [0.2, 0.5431]
    # the study spells out the scene's default walls
    assert ours.pop('--wall-pressure') == 'dynamic' == \
        ReaerationScheme([], [], [], dim=2, dp=0.01).wall_pressure
    assert ours == theirs
    # not run yet: the run's folder, not another case's numbers
    rows = dict((r['name'], r) for r in problem.rows())
    assert rows['dp0.004']['failed'] and not rows['dp0.004']['started']
    assert rows['dp0.004']['params']['run_by'] == 'pytest -m validation'
    os.makedirs(folder)
    with open(os.path.join(folder, 'flow_budget.json'), 'w') as f:
        json.dump(dict(history=[dict(t=0.0, step=0),
                                dict(t=0.1, step=51000)]), f)
    under_way = dict((r['name'], r) for r in problem.rows())['dp0.004']
    assert under_way['started'] and under_way['reached'] == (0.1, 51000)
    # its record once written: its own DO (theta 0.6691), not a tracer's
    _, case = _with_tracers(tmp_path)
    shutil.copy(case.input_path('results.json'), record)
    done = dict((r['name'], r) for r in problem.rows())['dp0.004']
    with open(record) as f:
        rec = json.load(f)
    assert not done['failed']
    assert done['mean_error'] == rec['table4']['mean_abs'] != 0.12
    # the study's other problems run their own cases
    for other in (accuracy_cost.Smoke, accuracy_cost.ChengLeverCost):
        assert other.borrowed == {} and other.tracer_rows == {}
        assert other.borrowed is not other.tracer_rows
    assert 'dp0.004' in [c.name for c in accuracy_cost.ChengLeverCost(
        str(tmp_path/'e'), str(tmp_path/'f')).cases]


def test_parked_case_row_says_where_it_resumes(tmp_path, monkeypatch):
    """A case parked in docs/validation/resume/ (<problem>_<case>) with no
    folder on this machine reads its progress from the parked files: the
    step of its last output, where it resumes (its budget history may run
    past it). Another problem's case of the same name is not it."""
    parked = tmp_path/'resume'/'accuracy_cost_dp0.006'
    parked.mkdir(parents=True)
    (parked/'flow_budget.json').write_text(json.dumps(dict(history=[
        dict(t=0.0, step=0), dict(t=0.6, step=196904),
        dict(t=0.601, step=197000)])))
    for name in ('cheng_spillway_00000.hdf5', 'cheng_spillway_196904.hdf5'):
        (parked/name).write_text('')
    monkeypatch.setattr(accuracy_cost, 'RESUME', str(tmp_path/'resume'))
    sim = tmp_path/'sim'
    r = accuracy_cost.row(_Case(str(sim/'accuracy_cost'/'dp0.006'),
                                'dp0.006', {}))
    assert r['failed'] and r['started'] and r['reached'] == (0.6, 196904)
    for folder in (sim/'accuracy_cost_levers'/'dp0.006',
                   sim/'accuracy_cost'/'alpha0.01'):
        assert not accuracy_cost.row(_Case(str(folder), 'x', {}))['started']


#: The study's theta_bulk case (pre-registered in stop 36, amended in
#: stops 37 and 40 before any reading; docs/accuracy_cost.md): theta
#: fitted on dry_start's flux-weighted r'' and run on the baseline's flow,
#: with the DO at the baseline's theta and at the paper's 0.2 as tracers.
def _recorded(name):
    with open(accuracy_cost.ChengCost.recorded[name]) as f:
        return json.load(f)


def test_theta_bulk_runs_the_theta_fitted_on_dry_start():
    """Its theta is probes.fit_theta on dry_start's flux-weighted r''
    (4 significant digits), its tracers the baseline's theta and 0.2."""
    rec, dry = _recorded('theta_bulk'), _recorded('dry_start')
    fit = probes.fit_theta(dry['parameters']['theta'],
                           dry['bulk']['r_double_prime'])
    assert rec['parameters']['theta'] == float('%.4g' % fit)
    assert [t['theta'] for t in rec['tracers']] == [0.6691, 0.2]


def test_theta_bulk_flow_is_the_baselines():
    """The pre-registered check of the DO's passivity over a whole run: at
    another theta the flow is the baseline's to the bit, so the run ends at
    the baseline's step with its discharges and water budget; and the
    tracer at the baseline's theta is the baseline's DO again."""
    rec, base = _recorded('theta_bulk'), _recorded('dp0.008')
    for key in ('steps', 'particle_steps', 'particles_final'):
        assert rec[key] == base[key], key
    for key in base['discharge']:
        assert rec['discharge'][key] == base['discharge'][key], key
    for phase in ('water', 'air'):
        assert rec['budgets'][phase] == base['budgets'][phase], phase
    same = accuracy_cost.at_tracer(
        rec, base['parameters']['theta'], 'theta_bulk')
    assert len(same['points']) == len(base['points']) == 7
    assert [p['do'] for p in same['points']] == \
        [p['do'] for p in base['points']]
    for key in ('r_double_prime', 'E', 'E20', 'table4'):
        assert same[key] == base[key], key


def test_theta_bulk_meets_issue4_bounds_flux_weighted():
    """The pre-registered reading: issue 4's bounds on the flux-weighted DO
    of theta_bulk's own theta (points 2-6 and r'' predictions, theta
    fitted on another flow's r''; at dp = 0.008, not the paper's 0.004):
    mean |error| at most 8.8 %, every point within 15 %, r'' within 6 %."""
    bulk = _recorded('theta_bulk')['bulk']
    assert bulk['table4']['mean_abs'] <= 0.088
    assert bulk['table4']['worst_abs'] <= 0.15
    assert abs(bulk['r_double_prime_error']) <= 0.06


def test_convergence_line():
    """The convergence line (pre-registered in stop 44): point by point,
    the finest case's difference from the middle one against the spread,
    then the order, the extrapolated DO and the GCI where the differences
    shrink with one sign; none before the five cases have finished with
    water at points 2-7."""
    from sphreaer_pysph.convergence import grid_convergence
    dps = {'dp0.008': 0.008, 'dp0.006': 0.006, 'dp0.004': 0.004,
           'dp0.00799': 0.00799}
    base_do = _baseline_do()

    def case(name, do):
        return dict(name=name, params=dict(dp=dps[name]), failed=False,
                    do=do)
    # DO = f0 - a dp^2 at points 2-4 (second order: in the band, the
    # extrapolation exactly f0), a sign change at point 5, a difference
    # of just the spread at point 6 (within it), first order at the toe
    f0 = [None, 3.0, 3.5, 4.0]
    law = [[f0[k] - 4e3*d**2 for k in range(1, 4)] for d in
           (0.004, 0.006, 0.008)]
    fine, mid, coarse = ([base_do[0]] + law[i] for i in range(3))
    for do, (d5, d6, d7) in zip((fine, mid, coarse),
                               ((4.3, 4.63, 5.0), (4.5, 4.6, 4.9),
                                (4.4, 4.4, 4.8))):
        do += [d5, d6, d7]
    rows = [case('dp0.004', fine), case('dp0.006', mid),
            case('dp0.008', coarse),
            case('dp0.00799', [d + 0.03 for d in coarse])]
    assert accuracy_cost.convergence_line(rows[1:]) is None
    assert accuracy_cost.convergence_line(
        [dict(rows[0], failed=True)] + rows[1:]) is None
    dry = dict(rows[0], do=fine[:4] + [None] + fine[5:])
    assert accuracy_cost.convergence_line([dry] + rows[1:]) is None
    line = accuracy_cost.convergence_line(rows)
    reading = accuracy_cost.convergence_reading(
        [fine, mid, coarse], (0.004, 0.006, 0.008), 0.03)
    assert [e['kind'] for e in reading] == [
        'monotone', 'monotone', 'monotone', 'oscillatory',
        'within the spread', 'monotone']
    for e in reading[:3]:
        assert e['p'] == pytest.approx(2.0, rel=1e-9)
        assert e['extrapolated'] == pytest.approx(f0[e['point'] - 1],
                                                  rel=1e-9)
        assert e['in_band']
    toe = grid_convergence([5.0, 4.9, 4.8], (0.004, 0.006, 0.008))
    assert reading[5]['p'] == pytest.approx(toe['p']) and \
        toe['p'] == pytest.approx(1.0, rel=1e-6)
    assert [e['in_band'] for e in reading[3:]] == [False, False, True]
    assert 'against the spread (0.03 mg/L)' in line, line
    assert 'point 2 +0.08, monotone (p = 2.00, extrapolated 3.00 mg/L' \
        in line, line
    assert 'point 5 -0.20, oscillatory; point 6 +0.03, within the spread' \
        in line, line
    assert line.endswith('in the band that orders 1 to 2 predict at '
                         'points 2 3 4 7.'), line


def test_section_line():
    """The section reading of dp0.004 (pre-registered in stop 46): its
    DO at points 2-7 against dp0.006's section DO moved by what bulk's
    change from dp = 0.008 to 0.006 predicts at orders 1 to 2, with the
    errors against Tables 4 and 5 (computed here from the tables'
    numbers); none before the three cases have those readings."""
    dps = {'dp0.004': 0.004, 'dp0.006': 0.006, 'theta_bulk@0.6691': 0.008}

    def case(name, bulk=(), section=()):
        return dict(name=name, params=dict(dp=dps[name]), failed=False,
                    do_bulk=list(bulk), do_section=list(section))
    # bulk = f0 - a dp^p: second order at points 2-4, first at 5-7; the
    # section DO 0.1 mg/L below bulk at dp = 0.006
    f0 = [2.0, 3.0, 3.5, 4.0, 4.5, 5.0, 5.4]
    order = [2, 2, 2, 2, 1, 1, 1]
    a = [4e3 if p == 2 else 20.0 for p in order]

    def bulk(d):
        return [f - c*d**p for f, c, p in zip(f0, a, order)]
    section6 = [b - 0.1 for b in bulk(0.006)]
    # at the exact law's value at points 2-6 (an edge of the band: the
    # law's own order); 0.2 mg/L above it at the toe
    section4 = [b - 0.1 for b in bulk(0.004)]
    section4[6] += 0.2
    rows = [case('dp0.004', section=section4),
            case('dp0.006', bulk(0.006), section6),
            case('theta_bulk@0.6691', bulk(0.008))]
    line = accuracy_cost.section_line(rows)
    for k in range(1, 7):
        # the other order's prediction: bulk at 0.006 plus the coarser
        # difference times (0.006^q - 0.004^q)/(0.008^q - 0.006^q)
        q = 3 - order[k]
        other = bulk(0.006)[k] - 0.1 + (bulk(0.006)[k] - bulk(0.008)[k]) * \
            (0.006**q - 0.004**q)/(0.008**q - 0.006**q)
        lo, hi = accuracy_cost.section_band(
            section6, bulk(0.006), bulk(0.008), (0.004, 0.006, 0.008))[k - 1]
        exact = bulk(0.004)[k] - 0.1
        assert (lo, hi) == pytest.approx(tuple(sorted((exact, other))),
                                         abs=1e-12)
    assert 'in it at points 2 3 4 5 6.' in line, line
    experiment = [2.94, 3.40, 4.01, 4.32, 4.91, 5.31]
    do = section4[1:]
    mean = sum(abs(d/e - 1) for d, e in zip(do, experiment))/6
    worst = max(abs(d/e - 1) for d, e in zip(do, experiment))
    r = (10.48 - 1.29)/(10.48 - do[-1])/1.78 - 1
    assert "Against Table 4 and Table 5: mean %.1f %%, worst %.1f %%, " \
        "r'' %+.1f %% (the band's" % (100*mean, 100*worst, 100*r) in line, \
        line
    assert 'DO at points 2-7 %s mg/L (%s from dp0.006\'s)' % (
        ' '.join('%.2f' % d for d in do), ' '.join(
            '%+.2f' % round(a - b, 2) for a, b in zip(do, section6[1:]))) \
        in line, line
    # before all three have the readings: no line
    assert accuracy_cost.section_line(rows[1:]) is None
    assert accuracy_cost.section_line(
        [dict(rows[0], failed=True)] + rows[1:]) is None
    assert accuracy_cost.section_line(
        [rows[0], dict(rows[1], do_section=[]), rows[2]]) is None
    assert accuracy_cost.section_line(
        rows[:2] + [dict(rows[2], do_bulk=bulk(0.008)[:3] + [None] +
                         bulk(0.008)[4:])]) is None


def test_convergence_line_of_the_committed_records(tmp_path, monkeypatch):
    """From the committed records alone (not a run's folder on this
    machine): no convergence line while dp0.004 has no record (its run
    under way), one with all six points once it has."""
    study = accuracy_cost.ChengCost
    monkeypatch.setattr(study, 'borrowed', {'dp0.004': (
        accuracy_cost.VALIDATION_RECORD, str(tmp_path/'no_run'))})
    rows = study(str(tmp_path/'a'), str(tmp_path/'b')).rows()
    line = accuracy_cost.convergence_line(rows)
    if not os.path.exists(accuracy_cost.VALIDATION_RECORD):
        assert line is None
    else:
        assert line.startswith('Convergence (dp0.004, dp0.006, dp0.008')
        assert all('point %d ' % k in line for k in range(2, 8)), line
    # the branch the record will take, until then on a stand-in (stop 47,
    # from a review): dp0.006's record as dp0.004's, its DO moved down by
    # 0.1 mg/L, so that every point changes by more than the spread
    with open(study.recorded['dp0.006']) as f:
        rec = json.load(f)
    for p in rec['points']:
        if p.get('do') is not None:
            p['do'] -= 0.1
    stand_in = tmp_path/'stand_in.json'
    stand_in.write_text(json.dumps(rec))
    monkeypatch.setattr(study, 'borrowed', {'dp0.004': (
        str(stand_in), str(tmp_path/'no_run'))})
    rows = study(str(tmp_path/'c'), str(tmp_path/'d')).rows()
    fine = [r for r in rows if r['name'] == 'dp0.004']
    assert len(fine) == 1 and not fine[0]['failed']
    line = accuracy_cost.convergence_line(rows)
    assert line.startswith('Convergence (dp0.004, dp0.006, dp0.008'), line
    for k in range(2, 8):
        assert 'point %d -0.10' % k in line, line
