# Issue 4's full-size run (tests/test_validation.py; the study's dp0.004 row), started in stop 43 at commit a88704f from t = 0, two threads.
# unpark: scripts/park_run.sh --unpark validation_runs_cheng_dp004 validation_runs/cheng_dp004
# then continue with the command below (the test runs the scene with --continue)
cd /work/main && OMP_NUM_THREADS=2 .venv/bin/python -m pytest -m validation tests/test_validation.py -q -s >> validation_runs/cheng_dp004.log 2>&1
