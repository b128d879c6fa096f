"""benchmarks/step_cost.py's options (no timing here: the benchmark itself
prints the ratios, docs/performance.md)."""
import os
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1]/'benchmarks'/'step_cost.py'


def test_against_a_commit_that_is_not_there_is_refused(tmp_path):
    """A REV git cannot check out: one line naming it, a non-zero status,
    and no temporary worktree folder left behind (stop 47)."""
    scratch = tmp_path/'tmp'
    scratch.mkdir()
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), '--against', 'no-such-rev'],
        capture_output=True, text=True, timeout=120,
        env=dict(os.environ, TMPDIR=str(scratch)))
    assert proc.returncode != 0
    assert proc.stderr.strip() == (
        'step_cost: --against no-such-rev: no such commit here')
    assert not list(scratch.iterdir())
