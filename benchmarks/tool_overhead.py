"""What the spillway scenes' per-step Python tools cost, against doing the
same the straightforward way (stop 37).

    python benchmarks/tool_overhead.py [OUTPUT_FILE] [--quick]

A `py-spy` profile of a running 3 s Cheng case at dp = 0.008 (stop 37,
docs/performance.md) put 3.4 % of its time in the blow-up guard's check,
done before every step, and 1.7 % in writing ``flow_budget.json``, done
every 200 steps with the whole history rewritten, so growing with the
run. On the arrays of a spillway output file, with the run's
flow_budget.json beside it (default: the last output of the first resume
point committed in docs/validation/resume/, whichever case is parked
there now), it times, round robin, medians of 7 rounds:

* ``guard``: ``BlowUpGuard.find_problem`` against testing every checked
  value with ``np.isfinite`` and comparing every position with the
  domain's bounds, on copies (what it did until stop 37; its time-step
  test, a few attribute reads, is left out);
* ``budget N``: ``RunRecord``'s file text with N history records of the
  file's kind, against ``json.dumps`` of the whole record (what it did),
  at N = 1,000 and 4,000 (about t = 0.8 s and 3 s of the case).

Each line: the name, the new and the old time per call (ms), and last the
ratio old/new, measured in the same run.
"""
import json
import os
import statistics
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: where the default output file is looked for: the parked cases' resume
#: points come and go (scripts/park_run.sh), so none is named
RESUME = os.path.join(ROOT, 'docs', 'validation', 'resume')


def _default_file():
    from pysph.solver.utils import get_files
    for name in sorted(os.listdir(RESUME)):
        files = get_files(os.path.join(RESUME, name), fname='cheng_spillway')
        if files:
            return files[-1]
    sys.exit('tool_overhead.py: no resume point with a cheng_spillway output '
             'in %s now; give OUTPUT_FILE, an output of a spillway run with '
             'its flow_budget.json beside it' % os.path.relpath(RESUME, ROOT))


def timed(fn, calls):
    start = time.perf_counter()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - start)/calls


def round_robin(pairs, rounds, calls):
    times = dict((name, ([], [])) for name in pairs)
    for _ in range(rounds):
        for name, (new, old) in pairs.items():
            times[name][0].append(timed(new, calls))
            times[name][1].append(timed(old, calls))
    return dict((name, (statistics.median(a), statistics.median(b)))
                for name, (a, b) in times.items())


def main(argv):
    from pysph.solver.utils import load
    from sphreaer_pysph.guard import CHECKED, BlowUpGuard
    from sphreaer_pysph.spillway import BUDGET_FILE, RunRecord
    quick = '--quick' in argv
    args = [a for a in argv if a != '--quick']
    path = args[0] if args else _default_file()
    particles = list(load(path)['arrays'].values())

    class Solver:
        pass
    solver = Solver()
    solver.particles, solver.t, solver.dt, solver.tf = particles, 0.0, 1e-6, 1e9
    guard = BlowUpGuard(solver, bounds=(-10.0, 10.0, -10.0, 10.0),
                        dt_reference=1e-6)

    def every_value():
        # the check before stop 37: each value tested and each position
        # compared, on a copy of each property
        xmin, xmax, ymin, ymax = guard.bounds
        m = guard.margin
        for pa in particles:
            if pa.get_number_of_particles(real=True) == 0:
                continue
            for prop in CHECKED:
                if prop in pa.properties:
                    values = pa.get(prop, only_real_particles=True)
                    if (~np.isfinite(values)).any():
                        return prop
            if 'au' in pa.properties:
                x = pa.get('x', only_real_particles=True)
                y = pa.get('y', only_real_particles=True)
                out = ((x < xmin - m) | (x > xmax + m) | (y < ymin - m) |
                       (y > ymax + m))
                if out.any():
                    return 'out'
        return None
    assert guard.find_problem(solver) is None and every_value() is None

    budget = os.path.join(os.path.dirname(path), BUDGET_FILE)
    with open(budget) as f:
        saved = json.load(f)
    pairs = dict(guard=(lambda: guard.find_problem(solver), every_value))
    for n in (1000, 4000):
        rec = RunRecord.__new__(RunRecord)
        rec.segments, rec.initial = saved['segments'], saved.get('initial')
        rec.history = [saved['history'][-1]]*n
        rec._history_text = []
        rec._encoded()      # the records so far are encoded once

        def new(rec=rec):
            # a new record, then the file's text, as RunRecord.write does
            rec.history.append(rec.history[-1])
            text = rec._encoded()
            rec.history.pop()
            rec._history_text.pop()
            return text

        def old(rec=rec):
            rec.history.append(rec.history[-1])
            text = json.dumps(dict(commit=rec.segments[0]['commit'],
                                   segments=rec.segments,
                                   initial=rec.initial, history=rec.history))
            rec.history.pop()
            return text
        assert new() == old()
        pairs['budget %d' % n] = (new, old)
    rounds, calls = (3, 20) if quick else (7, 100)
    print('# %s: %d particles in %d arrays; medians of %d rounds of %d calls'
          % (os.path.relpath(path, ROOT),
             sum(pa.get_number_of_particles() for pa in particles),
             len(particles), rounds, calls))
    for name, (new, old) in round_robin(pairs, rounds, calls).items():
        print('%s new %.3f ms old %.3f ms ratio %.2f'
              % (name, 1e3*new, 1e3*old, old/new))


if __name__ == '__main__':
    main(sys.argv[1:])
