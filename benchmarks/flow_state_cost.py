"""Cost of a spillway step at the start of a run and later in the same run.

    python benchmarks/flow_state_cost.py RUN_DIR [--steps N] [--reps R]

RUN_DIR is a run folder or a resume point (docs/validation/resume/) with
the run's first output (t = 0), a later one, and ``flow_budget.json``.
Each repetition continues the run from each of the two files for N steps
(``--continue``, the command of the run's last segment, so the particles,
the options and the code are the run's and only the state of the flow
differs), one thread, each in its own process with the compiled code
cached, round robin; the time per step is taken between two of the
continued run's budget records (every 200 steps), so the setup and the
compile are not in it. Prints the medians and, ratio last,

    flow-state cheng <later state / start, per step>

Why: a Cheng case's step cost more in the second half of its run than in
the first on the same machine (docs/performance.md), and a run's cost is
priced from such steps (issue 5's P3, the paper's resolution).
"""
import argparse
import json
import os
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile

EVERY = 200     # the budget records' interval (steps)


def command(run_dir):
    """The run's last segment's arguments after ``sphreaer run``, without
    its folder."""
    with open(os.path.join(run_dir, 'flow_budget.json')) as f:
        words = shlex.split(json.load(f)['segments'][-1]['command'])
    words = words[words.index('run') + 1:]
    i = words.index('-d')
    return words[:i] + words[i + 2:]


def continue_from(run_dir, name, steps):
    """Seconds per step over ``steps`` steps continued from output file
    ``name`` of ``run_dir``, and the state's (t, step)."""
    from pysph.solver.utils import load
    out = tempfile.mkdtemp()
    try:
        shutil.copy(os.path.join(run_dir, name), out)
        shutil.copy(os.path.join(run_dir, 'flow_budget.json'), out)
        solver = load(os.path.join(out, name))['solver_data']
        start = int(solver['count'])
        args = command(run_dir)
        if '--continue' not in args:
            args.append('--continue')
        cmd = [sys.executable, '-m', 'sphreaer_pysph.cli', 'run'] + args + [
            '--max-steps', str(start + steps), '-q', '-d', out]
        env = dict(os.environ, OMP_NUM_THREADS='1', OMP_WAIT_POLICY='passive')
        subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        with open(os.path.join(out, 'flow_budget.json')) as f:
            wall = dict((r['step'], r['wall_time'])
                        for r in json.load(f)['history']
                        if r['step'] > start)
    finally:
        shutil.rmtree(out)
    first = min(s for s in wall if s >= start + EVERY)
    last = max(wall)
    return (wall[last] - wall[first])/(last - first), (
        float(solver['t']), start)


def main():
    from pysph.solver.utils import get_files
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('run_dir')
    parser.add_argument('--steps', type=int, default=1800)
    parser.add_argument('--reps', type=int, default=3)
    args = parser.parse_args()
    if args.steps < 2*EVERY:
        parser.error('--steps must be at least %d (two budget records after '
                     'the start)' % (2*EVERY))
    files = [os.path.basename(f) for f in
             get_files(args.run_dir, fname='cheng_spillway')]
    states = {'start': files[0], 'later': files[-1]}
    runs = dict((k, []) for k in states)
    where = {}
    for _ in range(args.reps):
        for key, name in states.items():
            per_step, where[key] = continue_from(args.run_dir, name,
                                                 args.steps)
            runs[key].append(per_step)
    for key in states:
        print('# %s (t = %.3f s, step %d): %.2f ms/step (median of %d, %d '
              'steps; each: %s)' % ((key,) + where[key] + (
                  1e3*statistics.median(runs[key]), args.reps, args.steps,
                  ' '.join('%.2f' % (1e3*x) for x in runs[key]))),
              flush=True)
    ratio = statistics.median(b/a for a, b in zip(runs['start'],
                                                  runs['later']))
    print('flow-state cheng %.3f' % ratio)


if __name__ == '__main__':
    main()
