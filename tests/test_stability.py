"""Stability suite: hard cases stay finite and physical (issue 6).

Each case states its criteria in numbers; the measured values are in
docs/stability.md."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, iter_output

from stability_apps import JetAtChengToe, JetOnStep

G = 9.8


def mechanical_energy(arrays):
    """Kinetic + potential energy (J per m of width) of the fluids."""
    e = 0.0
    for name in ('water', 'air'):
        pa = arrays[name]
        e += np.sum(pa.m*(0.5*(pa.u**2 + pa.v**2) + G*pa.y))
    return e


def run_jet(tmp_path, *args, dp=0.01, app_class=JetOnStep):
    app = app_class(dp=dp, fname='jet')
    app.run(['-d', str(tmp_path), '-q', '--openmp'] + list(args))
    files = get_files(str(tmp_path))
    E, umax, uair = [], [], []
    for sd, arrays in iter_output(files):
        E.append(mechanical_energy(arrays))
        w, a = arrays['water'], arrays['air']
        umax.append(np.hypot(w.u, w.v).max())
        uair.append(np.hypot(a.u, a.v).max())
    return np.array(E), np.array(umax), np.array(uair), app


def check_jet(tmp_path, label, app_class, *args, dp):
    """Run a jet case, print its MARGIN line and hold the bounds every jet
    case shares: the energy never above its start by more than 1 % of the
    jet's kinetic energy, the water never faster than 2 x the jet. Returns
    the energies and that kinetic energy."""
    E, umax, uair, app = run_jet(tmp_path, *args, dp=dp,
                                 app_class=app_class)
    speed = app_class.speed
    ke0 = 0.5*np.sum(app.particles[0].m)*speed**2
    print('MARGIN %s %s dp=%g: energy rise %.2e of KE0, end %+.1f %%, '
          'max water speed %.2f x jet' % (
              label, ' '.join(args), dp, np.max(E - E[0])/ke0,
              100*(E[-1] - E[0])/ke0, umax.max()/speed))
    assert np.max(E - E[0]) <= 0.01*ke0
    assert umax.max() <= 2.0*speed
    return E, ke0


def test_jet_on_a_step_corner(tmp_path):
    """A 5 m/s jet hits a step edge in air. Over 0.05 s (impact at ~0.012 s,
    the splash along both treads), dp = 0.01 (the jet 4 particles thick):
    no blow-up; the water never faster than 2 x the jet (falling 0.2 m adds
    0.7 m/s; the sheet thrown off the corner is faster than the jet: 1.45 x
    measured); the mechanical energy never above its initial value by more
    than 1 % of the jet's kinetic energy (measured: it only falls, by 60 %
    at the end)."""
    E, ke0 = check_jet(tmp_path, 'jet', JetOnStep, dp=0.01)
    assert len(E) == 11
    # the impact must really dissipate: the jet hit the corner
    assert E[-1] < E[0] - 0.05*ke0


def test_jet_at_the_cheng_toe(tmp_path):
    """A 5 m/s sheet, 3 particles thick (dp = 0.005), skims the last step
    edges of Cheng's chute and plunges into the corner at the toe, over
    0.04 s: the criteria of the step-corner jet (no blow-up; water <= 2 x
    the sheet's speed; energy never above its start by more than 1 % of
    the sheet's kinetic energy; the impact dissipates)."""
    E, ke0 = check_jet(tmp_path, 'toe', JetAtChengToe, dp=0.005)
    assert len(E) == 11
    assert E[-1] < E[0] - 0.05*ke0


@pytest.mark.slow
@pytest.mark.parametrize('cfl, dp', [(0.3, 0.01), (0.2, 0.0075),
                                     (0.2, 0.005)])
def test_jet_margins(tmp_path, cfl, dp):
    """The same jet at a larger CFL number and a coarser and a finer dp."""
    check_jet(tmp_path, 'jet', JetOnStep, '--cfl', str(cfl), dp=dp)


@pytest.mark.slow
@pytest.mark.parametrize('cfl, dp', [(0.3, 0.005), (0.2, 0.0075),
                                     (0.2, 0.0025)])
def test_toe_margins(tmp_path, cfl, dp):
    """The sheet at the Cheng toe at a larger CFL number, and a coarser
    (2 particles across the sheet) and a finer (6) dp: the criteria of the
    default case."""
    E, ke0 = check_jet(tmp_path, 'toe', JetAtChengToe, '--cfl', str(cfl),
                       dp=dp)
    assert E[-1] < E[0] - 0.05*ke0
