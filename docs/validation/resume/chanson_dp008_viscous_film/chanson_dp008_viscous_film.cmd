# pre-registered in stop 14 (tests/test_validation_record.py, CHANSON_VISCOUS); started in stop 23
cd /work/main && OMP_NUM_THREADS=2 OMP_WAIT_POLICY=passive .venv/bin/sphreaer run chanson_chute --dp 0.008 --tf 2.4 --output-interval 0.02 --average-from 2.0 --warm-start-film viscous --openmp --continue -d /work/runs/chanson_dp008_viscous_film >> /work/runs/chanson_dp008_viscous_film.log 2>&1
