"""The term-by-term momentum balance of an output (term_balance)."""
import numpy as np
import pytest
from pysph.base.utils import get_particle_array

from sphreaer_pysph.particles import lattice
from sphreaer_pysph.term_balance import accelerations, balance

PARAMS = dict(alpha=0.1, beta=0.0, c0_water=35.0, c_air=474.1)


def _scene(u_water):
    """Water moving at u_water along x over a wall, under still air, with
    a random pressure field (a disordered state, as in an output)."""
    dp = 0.01
    rng = np.random.default_rng(3)
    arrays = {}
    for name, y0, y1, rho0, u in (('wall', -0.03, 0.0, 1000.0, 0.0),
                                  ('water', 0.0, 0.03, 1000.0, u_water),
                                  ('air', 0.03, 0.06, 1.09, 0.0)):
        x, y = lattice(0.0, 0.2, y0, y1, dp)
        x = x + 0.1*dp*rng.standard_normal(x.size)
        rho = rho0*(1 + 1e-3*rng.standard_normal(x.size))
        arrays[name] = get_particle_array(
            name=name, x=x, y=y, u=np.full(x.size, u), m=rho0*dp*dp,
            rho=rho, h=1.225*dp, p=3500 + 500*rng.standard_normal(x.size))
    return arrays


def test_groups_add_up_to_all_sources():
    """The per-group pressure and viscosity accelerations add up to the
    same equations evaluated with every array as a source."""
    from pysph.base.kernels import WendlandQuintic
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from sphreaer_pysph.momentum import (MonaghanArtificialViscosity,
                                         PressureGradientTwoPhase)
    arrays = _scene(1.0)
    parts = accelerations(arrays, PARAMS)
    pas = list(arrays.values())
    names = list(arrays)
    w = arrays['water']
    for term, eq in (('pressure', PressureGradientTwoPhase('water', names)),
                     ('viscosity', MonaghanArtificialViscosity(
                         'water', names, alpha=0.1, beta=0.0))):
        w.au[:] = 0.0
        w.av[:] = 0.0
        SPHEvaluator(pas, [Group(equations=[eq])], dim=2,
                     kernel=WendlandQuintic(dim=2)).evaluate(0.0, 1e-6)
        sx = sum(parts[(term, g)][0] for g in ('air', 'walls', 'water'))
        sy = sum(parts[(term, g)][1] for g in ('air', 'walls', 'water'))
        assert np.allclose(sx, w.au, rtol=1e-10, atol=1e-10*abs(w.au).max())
        assert np.allclose(sy, w.av, rtol=1e-10, atol=1e-10*abs(w.av).max())


@pytest.mark.parametrize('dest', ['water', 'air'])
def test_viscosity_groups_are_the_schemes_with_alpha_air(dest):
    """With the air's own alpha (results.json's ``alpha_air``) the groups'
    viscosities add up to the scheme's own eq. (7) terms for ``dest``
    (ReaerationScheme._artificial_viscosity: the mean alpha across the
    interface); until stop 41 every group took ``alpha``."""
    from pysph.base.kernels import WendlandQuintic
    from pysph.sph.equation import Group
    from pysph.tools.sph_evaluator import SPHEvaluator
    from sphreaer_pysph import ReaerationScheme
    arrays = _scene(1.0)
    # a side wall beside the water and the air, so that the air too has
    # wall neighbours (stop 47: without it the air's walls' term was
    # 0 = 5 x 0)
    x, y = lattice(0.2, 0.23, -0.03, 0.06, 0.01)
    arrays['wall'].add_particles(x=x, y=y, m=np.full(x.size, 0.1),
                                 rho=np.full(x.size, 1000.0),
                                 h=np.full(x.size, 0.01225),
                                 p=np.full(x.size, 3500.0))
    for pa in arrays.values():
        pa.v[:] = np.random.default_rng(5).standard_normal(pa.v.size)
    params = dict(PARAMS, alpha_air=0.5)
    parts = accelerations(arrays, params, dest=dest)
    scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                              dim=2, dp=0.01, alpha=0.1, alpha_air=0.5)
    d = arrays[dest]
    d.au[:] = 0.0
    d.av[:] = 0.0
    SPHEvaluator(list(arrays.values()), [Group(
        equations=scheme._artificial_viscosity(dest, list(arrays)))],
        dim=2, kernel=WendlandQuintic(dim=2)).evaluate(0.0, 1e-6)
    for k, a in enumerate((d.au, d.av)):
        total = sum(parts[('viscosity', g)][k]
                    for g in ('air', 'walls', 'water'))
        assert np.allclose(total, a, rtol=1e-10, atol=1e-10*abs(a).max())
    # across the interface: (0.1 + 0.5)/2 = 3 times what alpha gives
    # (eq. 7 is linear in alpha with beta = 0), within each phase and
    # against the walls the phase's own alpha
    plain = accelerations(arrays, PARAMS, dest=dest)
    other = 'water' if dest == 'air' else 'air'
    own = 5.0 if dest == 'air' else 1.0
    for g, factor in ((other, 3.0), ('walls', own), (dest, own)):
        for k in (0, 1):
            a, b = parts[('viscosity', g)][k], plain[('viscosity', g)][k]
            assert np.abs(b).max() > 0, g
            assert np.allclose(a, factor*b, rtol=1e-10,
                               atol=1e-10*abs(a).max()), g


def test_walls_brake_moving_water_only():
    """The walls' artificial viscosity brakes water that slides over them
    (downslope here is +x: angle 0) and does nothing to water at rest; the
    moving part is counted."""
    moving = balance(_scene(1.0), PARAMS, 0.0, 0.2, angle=0.0)
    still = balance(_scene(0.0), PARAMS, 0.0, 0.2, angle=0.0)
    assert moving['terms']['viscosity from walls'][0] < 0
    assert still['terms']['viscosity from walls'][0] == 0.0
    assert moving['n_moving'] == moving['n'] > 0
    assert still['n_moving'] == 0
    assert moving['gravity'] == pytest.approx(0.0)


def test_pressure_difference_and_support_deficit():
    """Under a uniform pressure every group's pressure difference is zero,
    while each group's share of the two-phase form is not (at p = 3,500 Pa
    next to the wall and the air, tens of m/s^2) and all of the total is
    support deficit. Under a linear pressure p = p0 - G x the water well
    inside (full, even support) feels G/rho from the differences, within
    the lattice's 5 % (dp = 0.01)."""
    arrays = _scene(0.0)
    for pa in arrays.values():
        pa.p[:] = 3500.0
        pa.x[:] = np.round(pa.x/0.01 - 0.5)*0.01 + 0.005   # the lattice back
    acc = accelerations(arrays, PARAMS)
    for g in ('air', 'walls', 'water'):
        for k in (0, 1):
            assert np.all(acc[('pressure difference', g)][k] == 0.0)
    # the walls' share pushes the water up, off the floor
    assert np.mean(acc[('pressure', 'walls')][1]) > 10.0
    t = balance(arrays, PARAMS, 0.0, 0.2, angle=90.0)['terms']   # along -y
    assert t['pressure support deficit'][0] == pytest.approx(
        t['pressure from all sources'][0], rel=1e-12)

    G = 2.0e4     # Pa/m along x
    for pa in arrays.values():
        pa.p[:] = 3500.0 - G*pa.x
        pa.rho[:] = 1000.0 if pa.name != 'air' else 1.09
    acc = accelerations(arrays, PARAMS)
    w = arrays['water']
    inner = (w.x > 0.05) & (w.x < 0.15) & (w.y > 0.012) & (w.y < 0.018)
    assert inner.sum() >= 5
    ax = sum(acc[('pressure difference', g)][0] for g in
             ('air', 'walls', 'water'))
    assert np.allclose(ax[inner], G/1000.0, rtol=0.05)


def test_sound_speeds_are_the_phases_eos_slopes():
    """The sound speed term_balance gives each array (and its reference
    tests above inherit) is sqrt(dp/drho) of its phase's eq. (10), by a
    centred difference of the EOS written here: the air's constants for
    the air and its buffers, the water's for the water, its buffers and
    the walls, at densities away from rest; the run's constants
    (results.json's parameters), not the scheme's defaults."""
    from sphreaer_pysph.term_balance import _set_sound_speeds
    params = dict(PARAMS, rho0_water=998.0, gamma_water=7.15,
                  rho0_air=1.2, gamma_air=1.3)
    rho = {'water': [990.0, 1000.0, 1030.0], 'inlet': [1010.0],
           'outlet': [995.0], 'wall': [1100.0],
           'air': [1.0, 1.09, 1.3], 'air_inlet': [1.2], 'air_outlet': [1.05]}
    arrays = dict((name, get_particle_array(name=name, rho=r))
                  for name, r in rho.items())
    _set_sound_speeds(arrays, params)
    for name, pa in arrays.items():
        air = name.startswith('air')
        rho0, gamma, c0 = ((1.2, 1.3, 474.1) if air else (998.0, 7.15, 35.0))
        B = rho0*c0**2/gamma

        def p(r):
            return B*((r/rho0)**gamma - 1.0) + 3500.0
        r = np.asarray(rho[name])
        step = 1e-6*r
        slope = (p(r + step) - p(r - step))/(2*step)
        assert pa.cs == pytest.approx(np.sqrt(slope), rel=1e-6), name
