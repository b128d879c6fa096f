"""What accuracy costs in time: Cheng's spillway over dp and the cost levers
of shared/notes/model.md (issue 4), as an automan study.

    python studies/accuracy_cost.py ChengCost       # 3 s per case
    python studies/accuracy_cost.py ChengLeverCost  # 10 ms: the costs only
    python studies/accuracy_cost.py Smoke           # 5 ms: checks the study
    python studies/accuracy_cost.py table           # ChengCost's table and
                                                    # plot now, running nothing

automan runs each case once (`-d` its folder under outputs/accuracy_cost/)
and skips the finished ones; every command carries ``--continue``, so a
case interrupted with its session resumes from its last output when the
study is run again (its budgets go on, docs/results.md). When all cases of
a problem are done, ``run`` writes the table (Table 4 mean and worst error,
r'' error, wall time, particle-steps, steps) to
``docs/accuracy_cost_table.md`` and the plot of error against wall time to
``docs/figures/accuracy_cost.png``, which docs/accuracy_cost.md discusses.

``ChengCost`` runs each case the way the steady two-phase record of
docs/validation.md item 12 was made: Table 2's q read as 0.168 m^2/s (the
scene's default reading, with its 0.3 m reservoir and 0.15 m air band),
the viscous warm start, the paper's walls, alpha = 0.1, 3 s of flow
averaged over 2.6-3.0 s (the flow is steady from about 2 s), with dp =
0.008 as the baseline (about 2 hours per second of flow on one thread).
Its baseline case is the command of the pre-registered record
``docs/validation/cheng_dp008_q0168_viscous_film_dynamic_walls_3s.json``
(theta included, below). Until stop 22 the
study was defined on the printed q (5 s, averaged over 4.2-5.0 s), whose
film stalls; it was never run. The levers, each against that baseline:

* resolution: dp = 0.008, 0.006, 0.004 (the paper's; that one is run
  once, by issue 4's full-size test with the study's options and theta,
  whose record is the study's row: ``ChengCost.borrowed``);
* the air's sound speed: the paper's B_air = B_water against c_air = 40 m/s
  (which needs ``--water-continuity water-walls``, docs/theory.md 19);
* the air: the 0.15 m duct over the flow against one twice as deep
  (towards the paper's box of air);
* the start: the viscous film against the skimming layer and a dry chute;
* the time step: CFL 0.2 (eq. 23) against 0.3 (the stability margins of
  docs/stability.md);
* the density: the paper's continuity (4) against delta-SPH's diffusion,
  delta = 0.1 (not in the paper, docs/theory.md reading 20: it quiets the
  air of the tank at rest; the case asked whether it keeps the Cheng air
  ordered past 0.6 s, where the paper's air disorders and its time step
  falls, and blew up at 79 ms, stop 27);
* the air's order: the paper's air against a particle shifting of it,
  A = 2 (not in the paper, docs/theory.md reading 21), alone and with CFL
  0.3: from the 1.44 s state of the cfl0.3 case, which blew up at 1.47 s
  with its air disordered, the first form of the shifting ran on past 1.5
  s with the air's time step about twice that case's (stop 28), but it
  drained the air from the duct; the second form, whose density moves
  with the particle (stop 29), keeps the air and did not survive that
  restart: the cases ask what it does from the start;
* the artificial viscosity: alpha = 0.1 against 0.01, the two ends of the
  paper's range (docs/validation.md);
* and no lever, the spread: the baseline with dp = 0.00799, a start
  perturbed within its discretization (a repeat of the same command
  would replay the same arithmetic). The integrator itself is not a
  lever: the one-evaluation kick-drift-kick went unstable (docs/theory.md
  14), so only the two-level Verlet remains.

The sigma of eq. (20) is Banerjee's Schmidt number (``--sigma-K 500``) in
every case, and theta 0.6691, fitted in stop 17 on r'' of item 9's 2 s
run at theta = 0.2 (docs/validation.md item 11) and not refitted per
case: the study prices the levers at the model's best DO, it does not
fit. (Until stop 25 theta was the paper's 0.2, at which every case's DO
is about half the experiment's, item 9, so the rows would not tell the
levers apart.) With that theta the baseline case is the run of the
pre-registered record of item 12, the same command: its row is that
record's (``recorded``), and the study does not run it again.
"""
import json
import os
import re
import sys

from automan.api import Automator, Problem, PySPHTask, Simulation

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from sphreaer_pysph.guard import read_blow_up  # noqa: E402

#: the resume points of the cases parked between sessions
RESUME = os.path.join(ROOT, 'docs', 'validation', 'resume')
#: issue 4's full-size run (tests/test_validation.py): its record and
#: the folder it runs in (by default)
VALIDATION_RECORD = os.path.join(ROOT, 'docs', 'validation',
                                 'cheng_dp004_validation.json')
VALIDATION_RUN = os.path.join(ROOT, 'validation_runs', 'cheng_dp004')
#: the DO readings of a results.json that a DO tracer carries at its own
#: theta (results.json ``tracers``, docs/results.md)
DO_READINGS = ('points', 'r_double_prime', 'r_double_prime_error', 'E',
               'E20', 'water_temperature', 'table4', 'points_dc_scaled',
               'bulk', 'section')


def sphreaer():
    """The sphreaer command of the interpreter that runs the study."""
    here = os.path.join(os.path.dirname(sys.executable), 'sphreaer')
    return here if os.path.exists(here) else 'sphreaer'


class ChengCost(Problem):
    """The Cheng case over the levers, 3 s of flow from the viscous warm
    start at the hc reading, averaged over 2.6-3.0 s."""
    # adds `-d <case folder>`; a case is done when its .info says completed
    task_cls = PySPHTask
    tf = 3.0
    average_from = 2.6
    output_interval = 0.02
    #: cores automan reserves per case (each case runs on one thread)
    n_core = 1
    #: the options of every case
    fixed = '--sigma-K 500 --theta 0.6691'
    #: case name -> the committed record of a run of that case's command,
    #: which is its row (tests/test_study.py checks the command)
    recorded = {
        'dp0.008': os.path.join(
            ROOT, 'docs', 'validation',
            'cheng_dp008_q0168_viscous_film_dynamic_walls_3s.json'),
        # run by the study's command in stop 26; blew up at 41 ms
        'soft_air': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_soft_air_blow_up.json'),
        # run by the study's command in stop 27; blew up at 79 ms
        'delta0.1': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_delta01_blow_up.json'),
        # run by the study's command in stops 26-28; blew up at 1.47 s
        'cfl0.3': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_cfl03_blow_up.json'),
        # run by the study's command in stops 29-34 (parked between them)
        'cfl0.3_shift2': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_cfl03_shift2_3s.json'),
        # run by the study's command in stops 26-34 (parked between them)
        'dry_start': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_dry_start_3s.json'),
        # run by the study's command in stops 35-40 (parked between them)
        'dp0.00799': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp00799_3s.json'),
        # run by the study's command in stops 37-40 (parked between them)
        'theta_bulk': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp008_theta_bulk_3s.json'),
        # run by the study's command in stops 35-43 (parked between them)
        'dp0.006': os.path.join(
            ROOT, 'docs', 'validation', 'cheng_dp006_3s.json')}
    #: the baseline's own options (the levers change them)
    baseline = dict(dp=0.008, warm_start_film='viscous',
                    wall_pressure='dynamic')
    #: name -> the options that differ from the baseline
    levers = {
        'dp0.008': {},
        'dp0.006': dict(dp=0.006),
        'dp0.004': dict(dp=0.004),
        'soft_air': dict(c0_air=40.0, water_continuity='water-walls'),
        'deep_air': dict(air_band=0.3),
        'skimming_start': dict(warm_start_film='skimming'),
        'dry_start': dict(no_warm_start=None),
        'cfl0.3': dict(cfl=0.3),
        'alpha0.01': dict(alpha=0.01),
        'delta0.1': dict(density_diffusion=0.1),
        'shift2': dict(air_shifting=2.0),
        'cfl0.3_shift2': dict(cfl=0.3, air_shifting=2.0),
        # eq. (11)'s c0 for the developed flow's fastest water (4.36 m/s in
        # dp0.006's outputs, Mach 0.125 at Table 3's 35 m/s; docs/theory.md
        # reading 22): the air's sound speed and so the steps 25 % up, B
        # 55 % (added in stop 43)
        'c0_eq11': dict(c0_water=43.6),
        # not a lever: the baseline from a start perturbed within its own
        # discretization (dp 0.125 % smaller: other particles, the same
        # flow); its distance from the baseline is the run-to-run spread
        # that every row is read against (docs/accuracy_cost.md, stop 35)
        'dp0.00799': dict(dp=0.00799),
        # not a lever either: theta fitted on the flux-weighted r'' of the
        # dry_start case (probes.fit_theta(0.6691, 2.0347) = 0.5431), run
        # on the baseline's flow; its flux-weighted DO at points 2-6 are
        # the predictions (pre-registered in stop 36, docs/accuracy_cost.md);
        # with the DO at the baseline's theta (a check: the baseline's
        # record again) and at the paper's 0.2 (the unfitted reading) as
        # tracers on the same flow, from t = 0 (added in stop 37)
        'theta_bulk': dict(theta=0.5431, tracer_thetas='0.6691,0.2'),
    }
    #: the case that the cost table divides by
    reference = 'dp0.008'
    #: case -> (its record, the folder its run writes): a case run
    #: elsewhere with the case's options and more. The paper's resolution
    #: is run once, by issue 4's full-size test (tests/test_validation.py:
    #: the study's options and theta, with DO tracers at 0.2 and 0.5431,
    #: which leave the flow unchanged to the bit, tests/test_tracers.py,
    #: on two OpenMP threads): its DO and flow are the case's, its cost
    #: is not one thread's (compare its particle-steps)
    borrowed = {'dp0.004': (VALIDATION_RECORD, VALIDATION_RUN)}
    #: row name -> (case, theta): the DO of a case's run at one of its
    #: tracers' thetas (the flow, the cost and the budgets are that run's)
    tracer_rows = {'theta_bulk@0.6691': ('theta_bulk', 0.6691),
                   'theta_bulk@0.2': ('theta_bulk', 0.2)}

    def get_name(self):
        return 'accuracy_cost'

    def setup(self):
        base = ('%s run cheng_spillway --continue %s --tf %g '
                '--output-interval %g --average-from %g' % (
                    sphreaer(), self.fixed, self.tf, self.output_interval,
                    self.average_from))
        self.cases = []
        for name, options in self.levers.items():
            if name in self.recorded or name in self.borrowed:
                continue
            params = dict(self.baseline)
            params.update(options)
            # a case with a theta of its own has no fixed one beside it
            command = (base if 'theta' not in options else
                       re.sub(r' --theta \S+', '', base))
            self.cases.append(Simulation(
                root=self.input_path(name), base_command=command,
                job_info=dict(n_core=self.n_core, n_thread=1), **params))

    def rows(self):
        """The table's rows: the recorded cases' from their records, then
        the cases the study runs."""
        rows = []
        for name, path in self.recorded.items():
            rows.append(row(Recorded(name, self.params(name), path),
                            tf=self.tf))
        rows += [row(case, tf=self.tf) for case in self.cases]
        for name, (record, folder) in self.borrowed.items():
            params = dict(self.params(name), run_by='pytest -m validation')
            # the record once it is written; until then the run's folder
            # (its progress, a blow-up, or its results.json)
            path = record if os.path.exists(record) else os.path.join(
                folder, 'results.json')
            rows.append(row(Recorded(name, params, path), tf=self.tf))
        cases = dict((c.name, c) for c in self.cases)
        for name, (of, theta) in self.tracer_rows.items():
            if of in cases:
                case = cases[of]
            elif of in self.recorded:
                case = Recorded(of, None, self.recorded[of])
            else:
                raise ValueError('tracer row %r rides case %r, which %s '
                                 'neither records nor runs' % (
                                     name, of, type(self).__name__))
            params = dict(self.params(of), theta=theta, tracer_of=of)
            params.pop('tracer_thetas', None)
            rows.append(dict(row(case, theta, self.tf), name=name,
                             params=params))
        return rows

    def params(self, name):
        """The options of case ``name``: the baseline's and its own."""
        params = dict(self.baseline)
        params.update(self.levers[name])
        return params

    def run(self):
        self.make_output_dir()
        rows = self.rows()
        write_table(rows, os.path.join(ROOT, 'docs',
                                       '%s_table.md' % self.get_name()),
                    self)
        plot(rows, os.path.join(ROOT, 'docs', 'figures',
                                '%s.png' % self.get_name()))


class Recorded:
    """A case whose results.json is a committed record (``row`` reads it
    as a case's folder)."""
    def __init__(self, name, params, record):
        self.name, self.params, self.record = name, params, record

    def input_path(self, *parts):
        assert parts == ('results.json',), parts
        return self.record


class Smoke(ChengCost):
    """The same study, 5 ms per case at dp = 0.008: checks that every case
    starts, runs and is tabulated (its errors mean nothing)."""
    tf = 0.005
    average_from = 0.0
    output_interval = 0.0025
    levers = {'dp0.008': {},
              'dry_start': dict(no_warm_start=None)}
    recorded, borrowed, tracer_rows = {}, {}, {}

    def get_name(self):
        return 'accuracy_cost_smoke'

    def run(self):
        self.make_output_dir()
        write_table(self.rows(), os.path.join(self.out_dir, 'table.md'),
                    self)


class ChengLeverCost(ChengCost):
    """The price of each lever alone: the same cases, 10 ms of flow each
    from the start, tabulated as wall time and steps per second of flow
    and particle-steps per second (docs/accuracy_cost.md). Their errors
    mean nothing (10 ms); the costs are those of the flow's first
    moments, before the fast water compresses the air and the air's time
    step falls (docs/performance.md). Kept as it was run (commit f313908,
    docs/accuracy_cost_levers_table.md): dp = 0.006 and the skimming
    warm start as the baseline, before the viscous film existed, and
    Table 2's q as printed (the scene's default reading then)."""
    tf = 0.01
    average_from = 0.0
    output_interval = 0.005
    fixed = '--sigma-K 500'
    recorded, borrowed, tracer_rows = {}, {}, {}
    #: one case at a time, so that the cases are timed alike
    n_core = 2
    baseline = dict(dp=0.006, reading='printed')
    levers = {
        'dp0.006': {},
        'dp0.008': dict(dp=0.008),
        'dp0.004': dict(dp=0.004),
        'soft_air': dict(c0_air=40.0, water_continuity='water-walls'),
        'deep_air': dict(air_band=0.098),
        'dry_start': dict(no_warm_start=None),
        'cfl0.3': dict(cfl=0.3),
        'alpha0.01': dict(alpha=0.01),
    }
    reference = 'dp0.006'

    def get_name(self):
        return 'accuracy_cost_levers'

    def run(self):
        self.make_output_dir()
        rows = self.rows()
        write_cost_table(rows, os.path.join(ROOT, 'docs',
                                            '%s_table.md' % self.get_name()),
                         self)


def write_cost_table(rows, path, problem):
    base = dict((r['name'], r) for r in rows).get(problem.reference)

    def cells(r):
        per_s = r['wall_time']/r['t_end']
        ratio = ('%.2f' % (per_s/(base['wall_time']/base['t_end']))
                 if base and not base['failed'] else '-')
        return ['%d' % r['particles'], '%.3g' % (r['steps']/r['t_end']),
                '%.2f' % (per_s/3600.0), ratio,
                '%.3g' % (r['particle_steps']/r['wall_time'])]
    _write_markdown_table(
        rows, path, problem, ['particles', 'steps per s of flow',
                              'wall time per s of flow (h)',
                              'against %s' % problem.reference,
                              'particle-steps/s'], cells)


def _write_markdown_table(rows, path, problem, columns, cells):
    """One row per case: its name, its options, then ``cells(row)`` under
    ``columns``; a case without results.json says so."""
    lines = ['<!-- written by studies/accuracy_cost.py (%s); do not edit -->'
             % problem.__class__.__name__, '',
             '| case | options | %s |' % ' | '.join(columns),
             '|---|---|%s' % ('---|'*len(columns))]
    for r in rows:
        opts = ' '.join('%s=%s' % kv for kv in r['params'].items())
        if r['blow_up'] is not None:
            b = r['blow_up']
            body = ['blew up at t = %.4g s (step %d): %s' % (
                b['t'], b['step'], b['cause'])] + ['']*(len(columns) - 1)
        elif r['failed'] and not r.get('started', True):
            body = ['not started'] + ['']*(len(columns) - 1)
        elif r['failed'] and r.get('partial'):
            t, step = r['reached']
            body = ['not finished: its results.json is of t = %.3f s '
                    '(step %d), a report of an interrupted run' % (
                        t, step)] + ['']*(len(columns) - 1)
        elif r['failed'] and r.get('reached') is not None:
            t, step = r['reached']
            body = ['no results.json yet: t = %.3f s reached (step %d; '
                    'running, or parked in docs/validation/resume/)' % (
                        t, step)] + ['']*(len(columns) - 1)
        elif r['failed']:
            body = ['no results.json (still running or stopped: see its '
                    'log)'] + ['']*(len(columns) - 1)
        else:
            body = cells(r)
        lines.append('| %s | %s | %s |' % (r['name'], opts,
                                           ' | '.join(body)))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')


def row(case, theta=None, tf=None):
    """The study's numbers of one finished case, from its results.json;
    a case that blew up (its folder's blow_up.json, written by the guard)
    is a row too, with the time, step and cause; a case with neither is
    still running or was stopped. With ``theta``, the DO readings are
    those of the run's tracer at that theta (:func:`at_tracer`). With
    ``tf`` (the study's end time), a results.json that ends before it is
    not finished: ``sphreaer report`` of an interrupted run writes one,
    whose numbers are of another window."""
    path = case.input_path('results.json')
    out = dict(name=case.name, params=case.params, blow_up=None)
    if not os.path.exists(path):
        folder = os.path.dirname(path)
        # a case parked between sessions (docs/validation/resume/, named
        # <problem>_<case>) may have no folder on this machine
        parked = os.path.join(RESUME, '%s_%s' % (
            os.path.basename(os.path.dirname(folder)),
            os.path.basename(folder)))
        is_parked = not os.path.isdir(folder) and os.path.isdir(parked)
        if is_parked:
            folder = parked
        out['failed'] = True
        out['started'] = os.path.isdir(folder)
        out['blow_up'] = read_blow_up(folder)
        out['reached'] = _reached(folder, is_parked)
        return out
    with open(path) as f:
        res = json.load(f)
    if res.get('blow_up') is not None:  # `sphreaer report` of a blow-up
        out.update(failed=True, blow_up=res['blow_up'])
        return out
    if tf is not None and res['t_end'] < tf - 1e-9:
        out.update(failed=True, started=True, partial=True,
                   reached=(res['t_end'], res['steps']))
        return out
    if theta is not None:
        res = at_tracer(res, theta, path)
    t4 = res.get('table4') or {}
    # the points at the rule's depths for the run's q, and the
    # flux-weighted DO (results.json since stop 35; docs/geometry.md)
    dc = res.get('points_dc_scaled') or {}
    bulk = res.get('bulk') or {}
    t4_dc, t4_bulk = dc.get('table4') or {}, bulk.get('table4') or {}
    # the particles' flux-weighted DO (results.json since stop 44)
    section = res.get('section') or {}
    t4_section = section.get('table4') or {}
    out.update(
        failed=False, t_end=res['t_end'], wall_time=res['wall_time'],
        particle_steps=res['particle_steps'], steps=res['steps'],
        mean_error=t4.get('mean_abs'), worst_error=t4.get('worst_abs'),
        mean_error_dc=t4_dc.get('mean_abs'),
        r_error_dc=dc.get('r_double_prime_error'),
        mean_error_bulk=t4_bulk.get('mean_abs'),
        worst_error_bulk=t4_bulk.get('worst_abs'),
        r_error_bulk=bulk.get('r_double_prime_error'),
        mean_error_section=t4_section.get('mean_abs'),
        worst_error_section=t4_section.get('worst_abs'),
        r_error_section=section.get('r_double_prime_error'),
        r_error=res.get('r_double_prime_error'),
        # the DO at points 1-7 (mg/L, None where dry), for spread_reading
        do=[pt['do'] for pt in res.get('points', [])],
        # and the flux-weighted readings', for section_line
        do_bulk=[pt['do'] for pt in bulk.get('points', [])],
        do_section=[pt['do'] for pt in section.get('points', [])],
        # only a count from t = 0 prices the whole run
        cpu_time=res.get('cpu_time') if res.get('cpu_from_step') == 0
        else None,
        crest_error=res['discharge'].get('crest_error'),
        particles=sum(res['particles_final'].values())
        if isinstance(res.get('particles_final'), dict)
        else res.get('particles_final'))
    return out


def at_tracer(res, theta, path):
    """A run's results.json ``res`` with its DO readings (Table 4, r'',
    the points, E) taken from its DO tracer at ``theta`` (results.json
    ``tracers``, docs/results.md); its flow, cost and budgets unchanged.
    An error names the record when the run carries no such tracer."""
    for tracer in res.get('tracers') or []:
        if abs(tracer['theta'] - theta) <= 1e-12*abs(theta):
            # none of the run's own DO readings stays, where the tracer
            # lacks one
            out = dict((key, value) for key, value in res.items()
                       if key not in DO_READINGS)
            out.update((key, value) for key, value in tracer.items()
                       if key != 'theta')
            return out
    raise ValueError('%s has no DO tracer at theta = %g (its tracers: %s)' % (
        path, theta, [t['theta'] for t in res.get('tracers') or []]
        or 'none'))


def _reached(folder, parked=False):
    """(t, step) of the last budget record of an unfinished case's
    flow_budget.json (written at every output), or None; of a parked
    case, the record of its last output file, where it resumes (its
    history may run past it)."""
    try:
        with open(os.path.join(folder, 'flow_budget.json')) as f:
            history = json.load(f)['history']
        last = history[-1]
        if parked:
            step = max(int(m.group(1)) for m in (
                re.match(r'.*_(\d+)\.hdf5$', name)
                for name in os.listdir(folder)) if m)
            last = [r for r in history if r['step'] == step][-1]
    except (OSError, ValueError, KeyError, IndexError):
        return None
    return last['t'], last['step']


#: the pair of cases whose difference is the run-to-run spread (stop 35)
SPREAD_CASES = ('dp0.00799', 'dp0.008')


def spread_reading(do, baseline_do):
    """The reading pre-registered in stop 35 (docs/accuracy_cost.md) of the
    DO at points 1-7 of the perturbed start (``do``) against the
    baseline's: returns (the differences at points 2-7 in mg/L, the
    reading). 'spread' when point 7 differs by 0.5 mg/L or more while
    points 2-6 differ by at most 0.15 (the toe's value and r'' carry a
    spread of about that size); 'not spread' when point 7 is within 0.2
    of the baseline's (the two finished levers' higher toe came with
    their options or starts); None between these (reported as measured,
    without a reading). The differences are rounded to 0.01 mg/L, as
    they are printed, before the bounds are applied."""
    diff = [round(a - b, 2) for a, b in zip(do[1:], baseline_do[1:])]
    toe, upper = abs(diff[-1]), max(abs(d) for d in diff[:-1])
    if toe >= 0.5 and upper <= 0.15:
        return diff, 'spread'
    if toe <= 0.2:
        return diff, 'not spread'
    return diff, None


def _wet_at_points_2_to_7(row, key='do'):
    """Whether the table's row ``row`` (None for a case not in it) is a
    finished run with water at points 2-7 in its reading ``key`` (``do``,
    ``do_bulk``, ``do_section``)."""
    return (row is not None and not row['failed'] and
            len(row.get(key) or []) == 7 and
            all(d is not None for d in row[key][1:]))


def _spread(perturbed, baseline):
    """The spread (mg/L): the largest difference between the DO at points
    2-7 of the two runs of SPREAD_CASES, rounded to 0.01 mg/L as
    printed."""
    return max(abs(round(a - b, 2)) for a, b in
               zip(perturbed['do'][1:], baseline['do'][1:]))


def spread_line(rows):
    """The table's line on the spread, once both of SPREAD_CASES have
    finished; None before. A point 2-7 without water in either says so
    (no reading: the rule needs all six)."""
    by_name = dict((r['name'], r) for r in rows)
    pair = [by_name.get(n) for n in SPREAD_CASES]
    if any(r is None or r['failed'] or len(r.get('do', [])) != 7
           for r in pair):
        return None
    dry = [k + 2 for k in range(6)
           if any(r['do'][k + 1] is None for r in pair)]
    if dry:
        return ('Spread (%s against %s, the reading pre-registered in stop '
                '35): no reading, points %s without water in one of the two'
                '.' % (SPREAD_CASES + (' '.join(str(k) for k in dry),)))
    diff, reading = spread_reading(pair[0]['do'], pair[1]['do'])
    return ('Spread (%s against %s, the reading pre-registered in stop 35, '
            'docs/accuracy_cost.md): DO differences at points 2-7 %s mg/L; '
            'reading: %s.' % (SPREAD_CASES + (' '.join(
                '%+.2f' % d for d in diff), reading or
                'between the two bounds, none')))


#: the resolution pair: the finer case against the baseline (the reading
#: pre-registered in stop 35: point by point, with the spread)
RESOLUTION_CASES = ('dp0.006', 'dp0.008')


def resolution_line(rows):
    """The table's line on resolution, once RESOLUTION_CASES and
    SPREAD_CASES have finished with water at points 2-7 (None before): the
    finer case's DO differences from the baseline's at points 2-7 (rounded
    to 0.01 mg/L, as printed) and the points where they exceed the
    spread's largest difference there."""
    by_name = dict((r['name'], r) for r in rows)
    pairs = [[by_name.get(n) for n in names]
             for names in (RESOLUTION_CASES, SPREAD_CASES)]
    if not all(_wet_at_points_2_to_7(r) for pair in pairs for r in pair):
        return None
    (fine, base), (perturbed, _) = pairs
    diff = [round(a - b, 2) for a, b in zip(fine['do'][1:], base['do'][1:])]
    spread = _spread(perturbed, base)
    beyond = [k + 2 for k, d in enumerate(diff) if abs(d) > spread]
    return ('Resolution (%s against %s, the reading pre-registered in stop '
            '35): DO differences at points 2-7 %s mg/L; beyond the spread '
            '(%.2f mg/L at most) at points %s.' % (
                RESOLUTION_CASES + (' '.join('%+.2f' % d for d in diff),
                                    spread,
                                    ' '.join(map(str, beyond)) or 'none')))


#: the three resolutions, finest first, of the convergence reading
#: pre-registered in stop 44 (docs/accuracy_cost.md), before dp0.004 had
#: a DO reading
CONVERGENCE_CASES = ('dp0.004', 'dp0.006', 'dp0.008')
#: the orders whose predictions from the two coarser cases bound the band
#: that the finest case is read against (SPH's first to second order)
PREDICTED_ORDERS = (1.0, 2.0)


def convergence_reading(do, dps, spread):
    """The reading pre-registered in stop 44 of the DO at points 2-7 of
    three resolutions (``do``: three lists of the DO at points 1-7,
    finest first, at spacings ``dps``), each point against the spread (the
    largest DO difference at points 2-7 of SPREAD_CASES, mg/L): a list of
    dicts, one per point, with ``point``, ``diff`` (finest minus middle,
    rounded to 0.01 mg/L as printed), ``in_band`` (whether the finest DO
    lies between the predictions of PREDICTED_ORDERS from the two coarser,
    rounded alike) and ``kind``: 'within the spread' where |diff| does not
    exceed the spread (no order can be read from it), else that of
    :func:`sphreaer_pysph.convergence.grid_convergence` ('monotone',
    'slow', 'oscillatory', 'diverging' or 'converged'), whose ``p``,
    ``extrapolated`` and ``gci`` the dict carries too."""
    from sphreaer_pysph.convergence import grid_convergence, predicted_value
    out = []
    for k in range(1, 7):
        f = [d[k] for d in do]
        diff = round(f[0] - f[1], 2)
        band = sorted(round(predicted_value(f[1], f[2], dps, p), 2)
                      for p in PREDICTED_ORDERS)
        entry = dict(point=k + 1, diff=diff,
                     in_band=band[0] <= round(f[0], 2) <= band[1],
                     p=None, extrapolated=None, gci=None)
        if abs(diff) <= spread:
            entry['kind'] = 'within the spread'
        else:
            entry.update(grid_convergence(f, dps))
        out.append(entry)
    return out


def convergence_line(rows):
    """The table's line on convergence in dp, once CONVERGENCE_CASES and
    SPREAD_CASES have finished with water at points 2-7 (None before):
    :func:`convergence_reading` point by point."""
    by_name = dict((r['name'], r) for r in rows)
    cases = [by_name.get(n) for n in CONVERGENCE_CASES + SPREAD_CASES]
    if not all(_wet_at_points_2_to_7(r) for r in cases):
        return None
    runs, (perturbed, base) = cases[:3], cases[3:]
    spread = _spread(perturbed, base)
    reading = convergence_reading([r['do'] for r in runs],
                                  [r['params']['dp'] for r in runs], spread)

    def one(e):
        text = 'point %d %+.2f, %s' % (e['point'], e['diff'], e['kind'])
        if e['kind'] == 'monotone':
            text += ' (p = %.2f, extrapolated %.2f mg/L, GCI %s)' % (
                e['p'], e['extrapolated'], _pct(e['gci']))
        elif e['kind'] == 'slow':
            text += ' (p = %.2f)' % e['p']
        return text
    inside = [str(e['point']) for e in reading if e['in_band']]
    return ('Convergence (%s; the reading pre-registered in stop 44, '
            'docs/accuracy_cost.md): DO differences of the finest from the '
            'middle, against the spread (%.2f mg/L): %s; in the band that '
            'orders %s predict at points %s.' % (
                ', '.join(CONVERGENCE_CASES), spread,
                '; '.join(one(e) for e in reading),
                ' to '.join('%g' % p for p in PREDICTED_ORDERS),
                ' '.join(inside) or 'none'))


#: the particles' flux-weighted reading (``section``) of dp0.004 against
#: the band pre-registered in stop 46 (docs/accuracy_cost.md), at t = 0.7
#: s of its run, before it had a DO reading: dp0.006's section DO moved by
#: what the change of ``bulk`` from dp = 0.008 to 0.006 predicts at
#: PREDICTED_ORDERS (only dp0.006 kept the outputs a section reading
#: needs). The dp = 0.008 bulk at the study's theta is the baseline's
#: flow's: theta_bulk's tracer at 0.6691 (the baseline's own record
#: predates bulk; theta_bulk's flow is the baseline's to the bit).
SECTION_CASES = ('dp0.004', 'dp0.006', 'theta_bulk@0.6691')


def section_band(section_mid, bulk_mid, bulk_coarse, dps):
    """The band of the section DO at points 2-7 at the finest of ``dps``
    (finest first): per point the (lower, upper) of section_mid +
    predicted bulk - bulk_mid over PREDICTED_ORDERS (mg/L, unrounded);
    the arguments are the DO at points 1-7."""
    from sphreaer_pysph.convergence import predicted_value
    band = []
    for k in range(1, 7):
        ends = [section_mid[k] + predicted_value(bulk_mid[k], bulk_coarse[k],
                                                 dps, p) - bulk_mid[k]
                for p in PREDICTED_ORDERS]
        band.append((min(ends), max(ends)))
    return band


def _table4_and_r(do_2_to_7):
    """(mean |error|, worst |error|, r'' error) of the DO at points 2-7
    against Table 4's and Table 5's experiment."""
    from sphreaer_pysph import probes
    from sphreaer_pysph.geometry import ChengSpillway
    err = probes.table4_errors(list(do_2_to_7))
    r = probes.deficit_ratio(ChengSpillway.Cs, ChengSpillway.Cu,
                             do_2_to_7[-1])
    return err['mean_abs'], err['worst_abs'], r/probes.TABLE5_EXPERIMENT - 1


def section_line(rows):
    """The table's line on dp0.004's section reading, once SECTION_CASES
    have their readings at points 2-7 (None before): the DO (rounded to
    0.01 mg/L, as printed, before it is put against the band rounded
    alike), the points in the band, and the errors of the DO and of the
    band's two edges against Tables 4 and 5."""
    by_name = dict((r['name'], r) for r in rows)
    fine, mid, coarse = [by_name.get(n) for n in SECTION_CASES]
    wet = _wet_at_points_2_to_7
    if not (wet(fine, 'do_section') and wet(mid, 'do_section') and
            wet(mid, 'do_bulk') and wet(coarse, 'do_bulk')):
        return None
    dps = [by_name[n]['params']['dp'] for n in SECTION_CASES]
    band = section_band(mid['do_section'], mid['do_bulk'], coarse['do_bulk'],
                        dps)
    do = fine['do_section'][1:]
    diff = [round(a - b, 2) for a, b in zip(do, mid['do_section'][1:])]
    inside = [str(k + 2) for k, (d, (lo, hi)) in enumerate(zip(do, band))
              if round(lo, 2) <= round(d, 2) <= round(hi, 2)]
    edges = [_table4_and_r([b[i] for b in band]) for i in (0, 1)]

    def errors(e):
        return 'mean %s, worst %s, r\'\' %+.1f %%' % (
            _pct(e[0]), _pct(e[1]), 100*e[2])
    return ("Section reading (%s; the band pre-registered in stop 46, "
            "docs/accuracy_cost.md: %s's section DO moved by what bulk's "
            "change from dp = %g (%s, the baseline's flow) to %g predicts at "
            "orders %s): DO at points 2-7 %s mg/L (%s from %s's) against "
            "the band %s; in it at points %s. Against Table 4 and Table 5: "
            "%s (the band's lower edge: %s; upper: %s)." % (
                SECTION_CASES[0], SECTION_CASES[1], dps[2], SECTION_CASES[2],
                dps[1], ' to '.join('%g' % p for p in PREDICTED_ORDERS),
                ' '.join('%.2f' % d for d in do),
                ' '.join('%+.2f' % d for d in diff), SECTION_CASES[1],
                ' '.join('%.2f-%.2f' % b for b in band),
                ' '.join(inside) or 'none', errors(_table4_and_r(do)),
                errors(edges[0]), errors(edges[1])))


def _pct(x):
    return '-' if x is None else '%.1f %%' % (100*x)


def write_table(rows, path, problem):
    def cells(r):
        return ['%.3f' % r['t_end'], _pct(r['mean_error']),
                _pct(r['worst_error']), _pct(r['r_error']),
                _pct(r['crest_error']), '%.0f' % r['wall_time'],
                '-' if r['cpu_time'] is None else '%.0f' % r['cpu_time'],
                '%.3g' % r['particle_steps'], '%d' % r['steps'],
                '%s / %s' % (_pct(r.get('mean_error_dc')),
                             _pct(r.get('r_error_dc'))),
                '%s / %s / %s' % (_pct(r.get('mean_error_bulk')),
                                  _pct(r.get('worst_error_bulk')),
                                  _pct(r.get('r_error_bulk'))),
                '%s / %s / %s' % (_pct(r.get('mean_error_section')),
                                  _pct(r.get('worst_error_section')),
                                  _pct(r.get('r_error_section')))]
    _write_markdown_table(
        rows, path, problem, ['t (s)', 'Table 4 mean error', 'worst point',
                              "r'' error", 'crest discharge',
                              'wall time (s)', 'processor time (s)',
                              'particle-steps', 'steps',
                              "mean / r'' error at the points' rule depths "
                              "(points_dc_scaled)",
                              "mean / worst / r'' error, flux-weighted DO "
                              "(bulk)",
                              "mean / worst / r'' error, the particles' "
                              "flux-weighted DO (section; defined in stop 44 "
                              "after its DO was seen)"],
        cells)
    for line in (spread_line(rows), resolution_line(rows),
                 convergence_line(rows), section_line(rows)):
        if line is not None:
            with open(path, 'a') as f:
                f.write('\n' + line + '\n')


def plot(rows, path):
    """Table 4's mean error against the wall time and against the
    particle-steps (the cost that does not depend on the machine's load,
    the threads or the neighbour search of a run's segments)."""
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot as plt
    done = [r for r in rows if not r['failed'] and
            r['mean_error'] is not None]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, key, label in (
            (axes[0], 'wall_time', 'wall time (s), this 2-core machine'),
            (axes[1], 'particle_steps', 'particle-steps')):
        for r in done:
            ax.plot(r[key], 100*r['mean_error'], 'o')
            ax.annotate(r['name'], (r[key], 100*r['mean_error']),
                        fontsize=8)
        ax.axhline(8.8, color='grey', lw=0.5, label="Wan et al.'s 8.8 %")
        ax.set_xscale('log')
        ax.set_xlabel(label)
    axes[0].set_ylabel('Table 4 mean |relative error| (%)')
    axes[0].legend()
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == '__main__':
    simulation_dir = os.path.join(ROOT, 'outputs', 'accuracy_cost')
    output_dir = os.path.join(simulation_dir, 'figures')
    if sys.argv[1:] == ['table']:
        # automan would first run every case that has no results yet (days
        # of them); this tabulates what is recorded or finished now
        ChengCost(simulation_dir, output_dir).run()
    else:
        Automator(simulation_dir=simulation_dir, output_dir=output_dir,
                  all_problems=[ChengCost, ChengLeverCost, Smoke]).run()
