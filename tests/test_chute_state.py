"""scripts/chute_state.py: the chute's state per output file (the numbers
docs/validation.md quotes for items 8-13), checked on hand-made output
files, with the expected values worked out here by hand (not copied from
the script's output)."""
import importlib.util
import json
import os

import numpy as np
import pytest
from pysph.base.utils import get_particle_array
from pysph.solver.utils import dump, load

SCRIPT = os.path.join(os.path.dirname(__file__), '..', 'scripts',
                      'chute_state.py')
Q, DP = 0.01, 0.01


@pytest.fixture(scope='module')
def chute_state():
    spec = importlib.util.spec_from_file_location('chute_state', SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _arrays(u_crest):
    """Two water particles on the crest (x = 0) moving at u_crest, two on
    the chute (x = 0.5, 0.7), one past it (x = 2); walls on and off the
    chute; air on the chute."""
    water = get_particle_array(
        name='water', x=[0.0, 0.005, 0.5, 0.7, 2.0], y=[0.0]*5,
        u=[u_crest, u_crest, 3.0, 0.0, 9.0], v=[0.0, 0.0, 4.0, 1.0, 0.0],
        m=[0.1, 0.1, 0.2, 0.3, 5.0], rho=[1000.0]*5,
        p=[0.0, 0.0, 10.0, 30.0, 99.0])
    wall = get_particle_array(
        name='wall', x=[0.5, 0.6, 0.7, 0.8, 1.0, 3.0],
        rho=[1000.0, 1005.0, 1020.0, 1030.0, 1000.0, 5000.0])
    air = get_particle_array(name='air', x=[0.6, 2.0], p=[7.0, 500.0])
    for pa in (water, air):
        pa.add_output_arrays(['p'])
    return [water, wall, air]


@pytest.fixture(scope='module')
def run_dir(tmp_path_factory):
    run = tmp_path_factory.mktemp('cheng_run')
    for i, (t, u) in enumerate([(0.0, 1.0), (0.1, 2.0), (0.2, 4.0)]):
        dump(str(run / ('cheng_spillway_%d.hdf5' % (100*i))), _arrays(u),
             dict(t=t, dt=1e-4, count=100*i))
    history = [dict(t=0.0, mass_out=dict(water=0.0)),
               dict(t=0.1, mass_out=dict(water=0.5)),
               dict(t=0.2, mass_out=dict(water=1.5))]
    (run / 'flow_budget.json').write_text(json.dumps(dict(history=history)))
    return run


def test_chute_state_of_one_file(chute_state, run_dir):
    s = chute_state.chute_state(load(str(run_dir / 'cheng_spillway_0.hdf5')),
                                0.45, 1.38)
    # Walls on [0.45, 1.38): 1000, 1005, 1020, 1030, 1000.
    assert s['wall_median'] == pytest.approx(1005.0)
    assert s['wall_max'] == pytest.approx(1030.0)
    assert s['wall_p99'] == pytest.approx(
        np.percentile([1000, 1005, 1020, 1030, 1000], 99))
    assert s['wall_above_1010'] == 2
    # Water on the chute: x = 0.5 (m 0.2, speed 5) and 0.7 (m 0.3, speed 1).
    assert s['water_mass'] == pytest.approx(0.5)
    assert s['water_speed'] == pytest.approx(3.0)
    assert s['water_p'] == pytest.approx(20.0)
    assert s['air_p'] == pytest.approx(7.0)


def test_water_bins(chute_state):
    water = _arrays(1.0)[0]
    rows = chute_state.water_bins(water, 1.0)
    assert [r[:2] for r in rows] == [(0.0, 1.0), (1.0, 2.0), (2.0, 3.0)]
    assert rows[0][2] == pytest.approx(0.7)
    assert rows[0][3] == pytest.approx((1 + 1 + 5 + 1)/4.0)
    assert rows[1][2:] == (0.0, 0.0)
    assert rows[2][2:] == pytest.approx((5.0, 9.0))


def test_outflow_between(chute_state):
    history = [dict(t=0.1, mass_out=dict(water=0.5)),
               dict(t=0.3, mass_out=dict(water=2.5))]
    # 2 kg/m in 0.2 s against 1000 q: 10 kg/m/s.
    assert chute_state.outflow_between(history, Q, 0.1, 0.3) == \
        pytest.approx(1.0)
    assert chute_state.outflow_between(history, Q, 0.1, 0.2) is None
    assert chute_state.outflow_between(history, Q, 0.3, 0.1) is None
    assert chute_state.outflow_between([], Q, 0.1, 0.3) is None


def test_main_prints_windows(chute_state, run_dir, capsys):
    chute_state.main([str(run_dir), '--times', '0.0', '0.2', '--q', str(Q),
                      '--dp', str(DP)])
    lines = capsys.readouterr().out.strip().split('\n')
    assert lines[0].startswith('t_s wall_rho_median')
    assert len(lines) == 3
    first, last = lines[1].split(), lines[2].split()
    assert first[0] == '0.000' and first[-2:] == ['-', '-']
    assert last[0] == '0.200'
    # The outflow over [0, 0.2]: 1.5 kg/m in 0.2 s against 1000 q.
    assert float(last[-2]) == pytest.approx(0.75)
    # The crest over the window's files (0.1 and 0.2 s): two particles of
    # volume 1e-4 m^2 within 2 dp of x = 0, at 2 and 4 m/s, over 4 dp.
    crest = np.mean([2*1e-4*u/(4*DP) for u in (2.0, 4.0)])/Q
    assert float(last[-1]) == pytest.approx(crest, abs=0.005)
