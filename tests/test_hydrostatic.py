"""The two-phase hydrostatic tank (1000:1.09) stays at rest; this is the
test that decides the pressure form of eqs. (5) and (12)."""
import numpy as np
import pytest
from pysph.solver.utils import get_files, iter_output

from sphreaer_pysph.examples.hydrostatic_tank import HydrostaticTank
from sphreaer_pysph.guard import NumericalBlowUp


def run_tank(tmp_path, *args, dp=0.01):
    app = HydrostaticTank(fname='tank')
    app.run(['-d', str(tmp_path), '-q', '--dp', str(dp), '--openmp',
             '--pfreq', '200'] + list(args))
    return app, get_files(str(tmp_path))


def tank_history(app, files):
    """Per output: max water speed, max air speed, the mean height of the
    top water row, and the lowest air particle."""
    out = []
    for sd, water, air in iter_output(files, 'water', 'air'):
        top = water.y > water.y.max() - 1.5*app.dp
        out.append(dict(
            t=sd['t'],
            water=np.hypot(water.u, water.v).max(),
            air=np.hypot(air.u, air.v).max(),
            surface=water.y[top].mean(),
            lowest_air=air.y.min(),
        ))
    return out


def assert_at_rest(app, files, water_max):
    """The tank's bounds over 0.5 s: water below ``water_max``; air below
    2 m/s (the walls' start-up) and below 0.5 m/s over the second half; the
    surface within dp/2 of its start; no air below it."""
    history = tank_history(app, files)
    assert history[-1]['t'] == pytest.approx(0.5)
    assert max(h['water'] for h in history) < water_max
    assert max(h['air'] for h in history) < 2.0
    assert max(h['air'] for h in history if h['t'] > 0.25) < 0.5
    surface0 = history[0]['surface']
    for h in history:
        assert abs(h['surface'] - surface0) < 0.5*app.dp
        assert h['lowest_air'] > surface0


def test_two_phase_tank_at_rest(tmp_path):
    """0.5 s of a still tank (dp = 0.01 m, 10 particles across the water).
    Bounds, with sqrt(g H) = 1 m/s as the velocity scale: water below
    0.06 m/s; air below 2 m/s during the start-up transient of the walls
    and below 0.5 m/s over the second half; the surface within dp/2 of its
    start; no air below it. Measured: 0.047, 1.64, 0.35 m/s, 0.14 dp."""
    app, files = run_tank(tmp_path, '--tf-tank', '0.5')
    assert_at_rest(app, files, water_max=0.06)


def test_tank_with_walls_from_the_fluid(tmp_path):
    """--wall-pressure fluid (Adami et al. 2012) holds the same tank, less
    well: measured 0.092 m/s of water at most (a creep up the wall at the
    contact line from t = 0.4 s), 1.62 and 0.43 m/s of air, the surface
    within 0.06 dp. Bounds set after that measurement, at about 1.5 times
    it (docs/scenes.md): water below 0.15 m/s, air as in the test above,
    the surface within dp/2 and no air below it."""
    app, files = run_tank(tmp_path, '--tf-tank', '0.5',
                          '--wall-pressure', 'fluid')
    assert_at_rest(app, files, water_max=0.15)


def test_tank_with_density_diffusion(tmp_path):
    """The delta-SPH option (delta = 0.1, docs/theory.md reading 20) holds
    the tank within the bounds of the paper's tank above, unchanged: its
    hydrostatic part keeps the water at rest at the surface and walls.
    Measured (bounds set before): water 0.047 m/s at most, air 1.12 m/s
    (start-up) and 0.02 m/s over the second half (the paper's: 1.64 and
    0.35), the surface within 0.06 dp."""
    app, files = run_tank(tmp_path, '--tf-tank', '0.5',
                          '--density-diffusion', '0.1')
    assert_at_rest(app, files, water_max=0.06)


@pytest.mark.xfail(strict=True, reason='measured in stop 47: water 0.047 '
                   'm/s, air 1.59 m/s (start-up) but 0.72 m/s over the '
                   'second half (bound 0.5; the paper\'s form 0.35), the '
                   'surface within 0.15 dp')
def test_tank_with_symmetric_cohesion(tmp_path):
    """``--cohesion-form symmetric`` (docs/theory.md reading 2) holds the
    tank within the bounds of the paper's tank above (set before it was
    run, stop 47). It does not: its air keeps moving at twice the paper's
    form's speed over the second half (the reason above)."""
    app, files = run_tank(tmp_path, '--tf-tank', '0.5',
                          '--cohesion-form', 'symmetric')
    assert_at_rest(app, files, water_max=0.06)


def test_single_phase_form_fails_the_tank(tmp_path):
    """The printed form p_i/rho_i^2 + p_j/rho_j^2 does not hold the
    interface: it blows up (caught by the guard) or moves the particles far
    more than the two-phase form does."""
    try:
        app, files = run_tank(tmp_path, '--tf-tank', '0.1',
                              '--pressure-form', 'single-phase')
    except NumericalBlowUp:
        return
    history = tank_history(app, files)
    assert max(h['air'] for h in history) > 5.0


@pytest.mark.slow
def test_two_phase_tank_held_two_seconds(tmp_path):
    """Issue 6's long tank: 2 s at rest (dp = 0.01 m), with the bounds of
    the 0.5 s test over the whole run after the start-up (water below
    0.06 m/s, air below 0.5 m/s after 0.25 s), the surface within dp/2 of
    its start and no air particle below the surface at any output
    (measured values: docs/stability.md)."""
    app, files = run_tank(tmp_path, '--tf-tank', '2.0', '--pfreq', '1000')
    history = tank_history(app, files)
    assert history[-1]['t'] == pytest.approx(2.0)
    assert max(h['water'] for h in history) < 0.06
    assert max(h['air'] for h in history if h['t'] > 0.25) < 0.5
    surface0 = history[0]['surface']
    for h in history:
        assert abs(h['surface'] - surface0) < 0.5*app.dp
        assert h['lowest_air'] > surface0
    print('max water %.4f, max air after 0.25 s %.4f, surface drift %.3f dp'
          % (max(h['water'] for h in history),
             max(h['air'] for h in history if h['t'] > 0.25),
             max(abs(h['surface'] - surface0) for h in history)/app.dp))


@pytest.mark.slow
@pytest.mark.parametrize('cfl, dp', [
    (0.3, 0.01), (0.2, 0.02),
    pytest.param(0.2, 0.005, marks=pytest.mark.xfail(strict=True, reason=(
        'measured: at dp = 0.005 the air start-up spike reaches 2.8 m/s '
        '(bound 2), decaying to 0.64 m/s after 0.25 s; the water stays '
        'below 0.07 m/s and the surface within 0.2 dp')))])
def test_tank_margins(tmp_path, cfl, dp):
    """The 0.5 s tank at a larger CFL number and a coarser and a finer dp:
    a stability margin. Held: no blow-up; the surface within dp/2 of its
    start; no air below it; air below 2 m/s; water below 0.1 m/s
    (0.1 sqrt(g H)). The default test's tighter bounds (water 0.06 m/s,
    air 0.5 m/s after 0.25 s), set from its own run, are exceeded at these
    margins (measured at CFL 0.3: water 0.062; at dp = 0.02: water 0.063,
    air 0.81 m/s throughout): printed, docs/stability.md. At dp = 0.005
    the air's start-up spike breaks even the 2 m/s bound: a known
    limitation, marked xfail (strict, so that a fix shows)."""
    app, files = run_tank(tmp_path, '--tf-tank', '0.5', '--cfl', str(cfl),
                          dp=dp)
    history = tank_history(app, files)
    surface0 = history[0]['surface']
    print('MARGIN tank cfl=%g dp=%g: max water %.4f m/s, max air %.3f, '
          'after 0.25 s %.3f m/s, surface drift %.3f dp' % (
              cfl, dp, max(h['water'] for h in history),
              max(h['air'] for h in history),
              max(h['air'] for h in history if h['t'] > 0.25),
              max(abs(h['surface'] - surface0) for h in history)/app.dp))
    assert history[-1]['t'] == pytest.approx(0.5)
    for h in history:
        assert abs(h['surface'] - surface0) < 0.5*app.dp
        assert h['lowest_air'] > surface0
    assert max(h['water'] for h in history) < 0.1
    # last: the bound the finest case exceeds (xfail above)
    assert max(h['air'] for h in history) < 2.0
