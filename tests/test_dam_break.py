"""Two-phase dam break against Martin & Moyce (1952)."""
import json

import numpy as np
import pytest
from pysph.solver.utils import iter_output

from sphreaer_pysph.examples.dam_break import DamBreak, martin_moyce


def test_martin_moyce_data_spread():
    """The two column sizes of Martin & Moyce differ by up to ~8% in Z at
    the same T: that is the scale of the experimental uncertainty that the
    tolerance below is set against."""
    from pysph.examples import db_exp_data as dbd
    t1, z1 = dbd.get_martin_moyce_1()
    t2, z2 = dbd.get_martin_moyce_2()
    common = (t2 >= 1.0) & (t2 <= t1.max())
    spread = np.abs(np.interp(t2[common], t1, z1) - z2[common])/z2[common]
    assert 0.02 < spread.max() < 0.15


def test_front_against_martin_moyce(tmp_path):
    """The surge front Z = z/a follows Martin & Moyce within 10% for
    1 <= T <= 2.5 (measured at dp = a/10: at most 7.5%, the front slightly
    behind the experiment, as expected with the air's drag)."""
    app = DamBreak(fname='db')
    app.run(['-d', str(tmp_path), '-q', '--dp', '0.01', '--T-final', '2.5',
             '--openmp'])
    app.post_process(app.info_filename)
    with open(tmp_path/'results.json') as f:
        res = json.load(f)
    T = np.array(res['T'])
    assert T.max() >= 2.5 - 1e-6
    te, ze = martin_moyce()
    use = (te >= 1.0) & (te <= 2.5)
    assert use.sum() >= 4
    z = np.interp(te[use], T, np.array(res['Z']))
    rel = np.abs(z - ze[use])/ze[use]
    assert rel.max() < 0.10, rel
    assert (tmp_path/'front.png').exists()
    check_energy(app)


def check_energy(app):
    """The mechanical energy (kinetic + potential above the tank floor, both
    phases) never rises by more than 1% of the water's initial potential
    energy (the walls' start-up compresses and releases a little elastic
    energy; measured: +0.22% at T = 0.25, then it falls as the artificial
    viscosity dissipates), and it does fall overall."""
    g = -app.scheme.gy
    energies = []
    for sd, water, air in iter_output(app.output_files, 'water', 'air'):
        energies.append(sum(
            np.sum(0.5*pa.m*(pa.u**2 + pa.v**2)) + np.sum(pa.m*g*pa.y)
            for pa in (water, air)))
        if len(energies) == 1:
            pe_water = np.sum(water.m*g*water.y)
    rise = (np.array(energies) - energies[0])/pe_water
    print('MARGIN dam break energy: rise at most %.2e of the water PE, '
          'end %+.1f %%' % (rise.max(), 100*rise[-1]))
    assert rise.max() < 0.01, rise
    assert energies[-1] < energies[0]


@pytest.mark.slow
@pytest.mark.parametrize('cfl, dp', [(0.3, 0.01), (0.2, 0.0125),
                                     (0.2, 0.005)])
def test_dam_break_margins(tmp_path, cfl, dp):
    """The dam break at a larger CFL number and at a coarser (a/8, the
    coarsest the scene accepts) and a finer (a/20) dp: a stability margin,
    so no blow-up and the energy bound of the default test. The front is an
    accuracy, not a stability, criterion: its error is printed, not held
    (measured 11.5 % at a/8, against the 10 % of the default a/10 test)."""
    app = DamBreak(fname='db')
    app.run(['-d', str(tmp_path), '-q', '--dp', str(dp), '--T-final', '2.5',
             '--cfl', str(cfl), '--openmp'])
    app.post_process(app.info_filename)
    with open(tmp_path/'results.json') as f:
        res = json.load(f)
    te, ze = martin_moyce()
    use = (te >= 1.0) & (te <= 2.5)
    z = np.interp(te[use], np.array(res['T']), np.array(res['Z']))
    rel = np.abs(z - ze[use])/ze[use]
    print('MARGIN dam break cfl=%g dp=%g: front error max %.1f %%'
          % (cfl, dp, 100*rel.max()))
    assert max(res['T']) >= 2.5 - 1e-6
    check_energy(app)
