"""Issue 4's full-size check: the Cheng case at the paper's resolution
(dp = 0.004) against Table 4 and Table 5.

Opt-in (``pytest -m validation``): at the scene's default reading of
Table 2's q (0.168 m^2/s, docs/scenes.md), 35,901 particles at dp =
0.004, 4.7 hours of this project's idle 2-core machine per second of
flow (measured in stop 43 over its first 5,000 steps, 34 ms per step on
two threads, 493,000 steps per second of flow; 50 ms beside another run
in stop 38: docs/performance.md), so about 14 hours for the 3 s it runs.
The run goes to ``$SPHREAER_VALIDATION_DIR`` (default
``validation_runs/`` in the checkout) with ``--continue``, so an
interrupted run resumes where its last output left it. Whatever it
gives, its ``results.json`` is written to
``docs/validation/cheng_dp004_validation.json`` *before* the asserts (a
blow-up's too: the report of the state it stopped in, ``run_and_record``), and
``tests/test_validation_record.py`` then checks in CI that the record is
consistent and that its command reproduces its parameters.

The bounds are issue 4's goal: better than the paper against the
experiment (mean |relative error| of Table 4 at most 8.8 %, every point
within 15 %, r'' within 6 % of Table 5's 1.78), on the DO at theta =
0.6691, fitted at dp = 0.008 (below); the record gives the unfitted
theta = 0.2 beside it (results.json ``tracers``).
"""
import json
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
RECORD = os.path.join(ROOT, 'docs', 'validation',
                      'cheng_dp004_validation.json')

#: The options of the validation run: the paper's resolution and model,
#: with the readings docs/validation.md gives for each choice; from the
#: viscous warm start at the hc reading, the options of the first steady
#: two-phase flow (item 12 there, dp = 0.008: steady from about 2 s), 3 s
#: long and averaged over 2.6-3.0 s as that record. (Until stop 22: the
#: printed q, 5 s, averaged over 4.2-5.0 s; never run.)
#: Since stop 38 (before the run was started), with theta = 0.6691, fitted
#: at dp = 0.008 on the baseline's r'' at the data file's points
#: (docs/validation.md item 11; the accuracy-cost study's theta, so this
#: run is also the study's dp0.004 case, studies/accuracy_cost.py
#: ``borrowed``: the paper's resolution is run once), and the DO at two
#: more thetas as tracers on the same flow: the paper's 0.2, the unfitted
#: reading issue 4 asks for, and 0.5431, fitted at dp = 0.008 on the dry
#: start's flux-weighted r'' (docs/accuracy_cost.md, theta_bulk). At dp =
#: 0.004 every reading of each is a prediction. (Until stop 37: theta =
#: 0.2, whose DO is about half the experiment's at dp = 0.008.)
VALIDATION_ARGS = [
    'cheng_spillway', '--dp', '0.004', '--tf', '3.0',
    '--output-interval', '0.02', '--average-from', '2.6',
    '--sigma-K', '500', '--theta', '0.6691', '--warm-start-film', 'viscous',
    '--tracer-thetas', '0.2,0.5431', '--openmp', '--continue']


def run_and_record(out, record, run=subprocess.run):
    """Run the validation case into ``out`` and copy its results.json to
    ``record``; the run's exit status. A run that blew up writes no
    results.json (the guard stops it, keeping the blown-up state as its
    last output), so its report is made from that folder and recorded
    too: the record is what the code gave, whatever it says. After any
    other failure (an older blow-up's record left in ``out`` included) the
    record is left as it was (a results.json in ``out`` would be an older
    report's)."""
    from sphreaer_pysph.guard import read_blow_up
    env = dict(os.environ, OMP_WAIT_POLICY='passive')
    cli = [sys.executable, '-m', 'sphreaer_pysph.cli']
    before = read_blow_up(out)
    status = run(cli + ['run'] + VALIDATION_ARGS + ['-d', out],
                 env=env).returncode
    if status != 0:
        blown = read_blow_up(out)
        if blown is None or blown == before:
            return status
        run(cli + ['report', out], env=env, check=True)
    shutil.copy(os.path.join(out, 'results.json'), record)
    return status


@pytest.mark.validation
def test_paper_resolution_against_tables_4_and_5():
    out = os.environ.get('SPHREAER_VALIDATION_DIR',
                         os.path.join(ROOT, 'validation_runs', 'cheng_dp004'))
    status = run_and_record(out, RECORD)
    assert status == 0, (
        'the run failed (exit status %d); where it blew up, its record, '
        'from the report of its last state, is in %s' % (status, RECORD))
    with open(RECORD) as f:
        rec = json.load(f)
    assert abs(rec['discharge']['crest_error']) <= 0.05
    assert rec['table4']['mean_abs'] <= 0.088
    assert rec['table4']['worst_abs'] <= 0.15
    assert abs(rec['r_double_prime_error']) <= 0.06


class _FakeRun:
    """Stands in for ``subprocess.run`` in :func:`run_and_record`: the
    ``run`` exits with ``status`` after writing what a run of that kind
    leaves (results.json when it finished, the guard's blow_up.json when
    it blew up); ``report`` writes results.json from the folder."""

    def __init__(self, status, blew_up=False, step=9):
        self.status, self.blew_up, self.calls = status, blew_up, []
        self.step = step

    def __call__(self, cmd, env=None, check=False):
        verb, out = cmd[3], cmd[-1]
        self.calls.append(verb)
        if verb == 'run' and self.status == 0:
            with open(os.path.join(out, 'results.json'), 'w') as f:
                json.dump(dict(made_by='run'), f)
        elif verb == 'run' and self.blew_up:
            with open(os.path.join(out, 'blow_up.json'), 'w') as f:
                json.dump(dict(t=1.5, step=self.step, cause='non-finite p'),
                          f)
        elif verb == 'report':
            with open(os.path.join(out, 'results.json'), 'w') as f:
                json.dump(dict(made_by='report'), f)
        return subprocess.CompletedProcess(cmd, self.status if verb == 'run'
                                           else 0)


@pytest.mark.parametrize('status, blew_up, older, recorded, calls', [
    (0, False, False, 'run', ['run']),
    # a blow-up is recorded from the report of the state it left
    (1, True, False, 'report', ['run', 'report']),
    (1, True, True, 'report', ['run', 'report']),
    # any other failure: the record is left alone, even where an older
    # report's results.json, or an older blow-up's record, is in the folder
    (1, False, False, None, ['run']),
    (1, False, True, None, ['run']),
])
def test_validation_run_is_recorded_whatever_it_gives(tmp_path, status,
                                                      blew_up, older,
                                                      recorded, calls):
    out, record = tmp_path/'run', tmp_path/'record.json'
    out.mkdir()
    (out/'results.json').write_text(json.dumps(dict(made_by='older')))
    if older:
        (out/'blow_up.json').write_text(json.dumps(dict(
            t=0.5, step=3, cause='an earlier run')))
    fake = _FakeRun(status, blew_up)
    assert run_and_record(str(out), str(record), run=fake) == status
    assert fake.calls == calls
    if recorded is None:
        assert not record.exists()
    else:
        assert json.loads(record.read_text()) == dict(made_by=recorded)
