"""DO transport and transfer: erf diffusion, conservation, boundedness,
and the source's locality."""
import math
import os

import numpy as np
import pytest
from pysph.solver.utils import get_files, load

from do_apps import DamBreakDO, DiffusionBlock
from test_equations import ref_reaeration_K  # eq. (20) in NumPy

erf = np.vectorize(math.erf)


def run_app(app, tmpdir, *args):
    app.run(['-d', str(tmpdir), '-q'] + list(args))
    return get_files(str(tmpdir))


def do_content(water):
    """DO per unit width (g/m): sum of m C / rho (C in g/m^3)."""
    return np.sum(water.m*water.C/water.rho)


def diffusion_error(dp, tmpdir):
    """RMS error of C against the erf solution with diffusivity D, and the
    RMS difference between the solutions with D and with 2D (what the
    printed eq. 15 would give), both relative to the half-jump."""
    app = DiffusionBlock(dp=dp, tf=0.5, fname='diffusion')
    files = run_app(app, tmpdir)
    data = load(files[-1])
    t = data['solver_data']['t']
    w = data['arrays']['water']
    mid = 0.5*(app.C_left + app.C_right)
    half = 0.5*(app.C_right - app.C_left)

    def exact(D):
        return mid + half*erf(w.x/(2.0*np.sqrt(D*t)))

    def rms(a):
        return np.sqrt(np.mean(a**2))/half

    return rms(w.C - exact(app.D)), rms(exact(2*app.D) - exact(app.D)), t


def test_diffusion_erf(tmp_path):
    """A step in C on a frozen strip spreads as the erf solution with the
    diffusivity D, and the error falls as dp shrinks (h/dp fixed)."""
    errors = []
    for dp in (0.02, 0.01, 0.005):
        err, err_2D, t = diffusion_error(dp, tmp_path/str(dp))
        assert t == pytest.approx(0.5, rel=1e-6)
        errors.append(err)
    # Measured: 1.6e-2, 7.4e-3, 5.5e-3 (at fixed h/dp the SPH Laplacian
    # keeps an O(1%) error in the diffusivity, so the error levels off).
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 0.01
    # The printed eq. (15) (diffusivity 2D) would be far off.
    assert errors[2] < 0.2*err_2D


def test_do_conserved_without_source(tmp_path):
    """Convection + diffusion on a moving two-phase flow conserve the DO
    content sum(m C/rho) to round-off (theta = 0 switches the source off)."""
    app = DamBreakDO(fname='db')
    files = run_app(app, tmp_path, '--dp', '0.01', '--oxygen', '--theta', '0',
                    '--max-steps', '300', '--pfreq', '50', '--openmp')
    contents = [do_content(load(f)['arrays']['water']) for f in files]
    assert len(contents) >= 6
    first = load(files[0])['arrays']['water']
    last = load(files[-1])['arrays']['water']
    # The flow did move: this is not a frozen test.
    assert np.abs(last.v).max() > 0.05
    rel = np.abs(np.array(contents) - contents[0])/contents[0]
    assert rel.max() < 1e-12, rel
    # ... while C itself changed (diffusion and compression act).
    assert np.abs(last.C - first.C).max() > 1e-3


def _content_per_mass_spread(files):
    """The most that C/rho (the DO per unit mass of water, which the
    convection carries: FluidDOStep keeps m C/rho) fell below and rose
    above its initial range over the outputs, in mg/L at rho = 1000, and
    that range."""
    first = load(files[0])['arrays']['water']
    c0 = 1000.0*first.C/first.rho
    under = over = 0.0
    for f in files[1:]:
        w = load(f)['arrays']['water']
        c = 1000.0*w.C/w.rho
        assert np.all(np.isfinite(c))
        under = max(under, c0.min() - c.min())
        over = max(over, c.max() - c0.max())
    return under, over, c0.max() - c0.min()


def test_do_content_per_mass_bounded_on_a_moving_flow(tmp_path):
    """Without the source, on the moving dam break from a random C in
    [1, 9] mg/L (2,000 steps): with the model's diffusion (reading 10's
    turbulent diffusivity) the DO per unit mass stays within its initial
    range (it only mixes: measured, the range 1.06-8.93 shrank to
    3.30-6.94 mg/L). Eq. (16)'s exchange part alone
    (``--no-turbulent-diffusion --D-mol 0``) is not bounded
    (docs/theory.md reading 8: on a straining flow it is a diffusion of
    negative sign): it leaves the range, by 1.0 % of it here (measured in
    stop 47; the bound of 2 % was set after measuring, to catch a change
    in kind, not of a few per cent)."""
    args = ('--dp', '0.01', '--oxygen', '--theta', '0', '--max-steps',
            '2000', '--pfreq', '200', '--openmp')
    files = run_app(DamBreakDO(fname='db'), tmp_path/'model', *args)
    assert len(files) == 11
    under, over, spread = _content_per_mass_spread(files)
    assert spread > 7.5
    assert under <= 1e-12*spread and over <= 1e-12*spread, (under, over)
    files = run_app(DamBreakDO(fname='db'), tmp_path/'exchange', *args,
                    '--no-turbulent-diffusion', '--D-mol', '0')
    assert np.abs(load(files[-1])['arrays']['water'].v).max() > 0.2
    under, over, spread = _content_per_mass_spread(files)
    assert max(under, over) > 1e-3*spread     # it does leave the range
    assert max(under, over) < 0.02*spread, (under, over, spread)


def test_do_bounded_with_source(tmp_path):
    """With the interfacial source on (25 times the paper's theta) over a
    whole dam-break run, C stays finite and above its initial minimum, and
    the water gains DO. Below Cs too, but 300 steps of a few microseconds
    from at most 9 mg/L do not come near it: the overshoot check is
    test_do_bounded_near_saturation_with_a_stiff_source. The minimum is
    not a bound the scheme guarantees (FluidDOStep scales C by the density
    ratio, so an expanding particle loses C); here diffusion and the
    source outweigh it."""
    app = DamBreakDO(fname='db')
    files = run_app(app, tmp_path, '--dp', '0.01', '--oxygen', '--theta', '5',
                    '--max-steps', '300', '--pfreq', '50', '--openmp')
    Cs = app.scheme.Cs
    c_min0 = load(files[0])['arrays']['water'].C.min()
    gained = 0.0
    for f in files:
        w = load(f)['arrays']['water']
        assert np.all(np.isfinite(w.C))
        assert w.C.min() >= c_min0 - 1e-12
        assert w.C.max() <= Cs + 1e-12
    contents = [do_content(load(f)['arrays']['water']) for f in files]
    gained = contents[-1] - contents[0]
    assert gained > 0.0


def test_flat_interface_flux_is_2_1_K(tmp_path):
    """What K means in this model: through a flat, frozen interface the
    water takes up DO at 2.1 K (Cs - C) per unit area, not K (Cs - C).

    Counted by hand on the square lattice (hdx = 1.225, the support 2h =
    2.45 dp holds the 21 nodes of a 5 x 5 block less its corners): the water
    row next to the air sees 8 air particles of 21, the next row 3 of 21,
    the third none. A_t = 4 N_a/(N_all dp) (reading 11) and a particle's
    volume dp^2 per dp of interface make the interface's transfer velocity
    sum(V K A_t)/length = (4 (8 + 3)/21) K = 2.095 K. theta, fitted on r''
    (docs/validation.md), absorbs this factor with the others of the
    reading; docs/theory.md reading 11 states it. Read from the source
    S_C = K A_t (Cs - C) of the last evaluation, over the water columns
    away from the ends of the strip; K from eq. (20) in NumPy with the
    water's sound speed c0 (the frozen water stays at rho0, where the
    EOS gives c0)."""
    from do_apps import FrozenInterface
    app = FrozenInterface(fname='frozen')
    files = run_app(app, tmp_path, '--max-steps', '1', '--pfreq', '1')
    w = load(files[-1])['arrays']['water']
    sch = app.scheme
    assert sch.hdx == 1.225  # the count above
    dp = app.dp
    mid = (w.x > 0.05) & (w.x < 0.15)
    length = mid.sum()/round(0.1/dp)*dp  # columns x dp
    assert np.all(w.C[mid] < sch.Cs)
    velocity = np.sum((w.m/w.rho*w.S_C/(sch.Cs - w.C))[mid])/length
    one = dict(u=np.array([1.0]), v=np.array([0.0]), h=w.h[:1],
               cs=np.array([sch.c0_water]))
    K = ref_reaeration_K(dict(water=one), sch.theta, sch.schmidt_K,
                         sch.alpha, sch.nu_water)[0][0]
    assert K > 0.0
    assert velocity/K == pytest.approx(4.0*11.0/21.0, rel=1e-9)


def test_frozen_interface_relaxes_as_eq_17_integrated(tmp_path):
    """Eq. (17) in time, analytically: on the frozen interface (no
    diffusion, no motion) K and A_t are constant, so forward Euler gives
    each particle's deficit Cs - C times (1 - dt K A_t) per step. With K
    from eq. (20) in NumPy and A_t from the lattice count by hand (8 and 3
    air neighbours of 21 in the first two water rows, none below), the
    deficit after 20 steps of the solver's own dt's matches to 1e-9; the
    first row's dt K A_t is near C_CFL = 0.2, the source's step limit."""
    from do_apps import FrozenInterface
    app = FrozenInterface(fname='frozen')
    files = run_app(app, tmp_path, '--max-steps', '20', '--pfreq', '1',
                    '--tf', '100')
    assert len(files) == 21
    sch, dp = app.scheme, app.dp
    one = dict(u=np.array([1.0]), v=np.array([0.0]),
               h=np.array([sch.h0]), cs=np.array([sch.c0_water]))
    K = ref_reaeration_K(dict(water=one), sch.theta, sch.schmidt_K,
                         sch.alpha, sch.nu_water)[0][0]
    t = np.array([load(f)['solver_data']['t'] for f in files])
    first = load(files[0])['arrays']['water']
    last = load(files[-1])['arrays']['water']
    C0, C = first.C.copy(), last.C.copy()
    x, y = last.x.copy(), last.y.copy()
    mid = (x > 0.05) & (x < 0.15)
    top = y.max()
    for rows_below, n_air in ((0, 8), (1, 3), (2, 0)):
        row = mid & (np.abs(y - (top - rows_below*dp)) < 0.25*dp)
        assert row.sum() == round(0.1/dp)
        KA = K*4.0*n_air/(21*dp)
        factor = np.prod(1.0 - np.diff(t)*KA)
        expected = sch.Cs - (sch.Cs - C0[row])*factor
        assert C[row] == pytest.approx(expected, rel=1e-9, abs=1e-12)
        if n_air == 8:
            # the limit is the largest A_t's, at the strip's ends (fewer
            # fluid neighbours): measured 0.196 here
            assert 0.19 < np.diff(t)[-1]*KA <= 0.2
            assert factor < 0.5      # the source did act
        if n_air == 0:
            assert np.array_equal(C[row], C0[row])


def test_do_bounded_near_saturation_with_a_stiff_source(tmp_path):
    """Water 0.01 mg/L under saturation with a source 100 times the
    paper's (theta = 20): the source's step limit dt <= C_CFL/(K A_t)
    (docs/theory.md reading 13) keeps forward Euler from stepping past Cs,
    so C rises monotonically towards Cs and never above it. Without that
    limit this frozen flow (no diffusion, no motion) keeps its first step,
    2 ms, and K A_t dt reaches about 3: C overshoots Cs (a mutant without
    it fails here; at theta = 5 it would not)."""
    from do_apps import FrozenInterface

    class NearSaturation(FrozenInterface):
        def create_particles(self):
            arrays = super().create_particles()
            arrays[0].C[:] = self.scheme.Cs - 0.01
            return arrays

    app = NearSaturation(fname='near')
    files = run_app(app, tmp_path, '--theta', '20', '--max-steps', '40',
                    '--pfreq', '1')
    Cs = app.scheme.Cs
    previous = None
    for f in files:
        w = load(f)['arrays']['water']
        C = w.C.copy()  # a view of w.C dies with w
        assert np.all(np.isfinite(C)) and np.all(C <= Cs)
        if previous is not None:
            assert np.all(C >= previous)
        previous = C
    # it did approach Cs where the air is near
    assert previous.max() > Cs - 0.005


def test_source_only_near_air(tmp_path):
    """On a frozen interface without diffusion, C changes exactly in the
    water particles that have an air particle within the kernel support
    (2h), rises towards Cs there, and nowhere else."""
    from do_apps import FrozenInterface
    app = FrozenInterface(fname='frozen')
    files = run_app(app, tmp_path)
    first = load(files[0])['arrays']
    last = load(files[-1])['arrays']
    w0, w, air = first['water'], last['water'], last['air']
    # Nothing moved.
    assert np.array_equal(w.x, w0.x) and np.array_equal(w.y, w0.y)
    support = 2.0*app.scheme.h0
    dist = np.min(np.hypot(w.x[:, None] - air.x[None, :],
                           w.y[:, None] - air.y[None, :]), axis=1)
    changed = w.C != w0.C
    near = dist < support
    assert near.sum() > 0 and (~near).sum() > 0
    assert np.array_equal(changed, near)
    assert np.all(w.C[near] > 2.0) and np.all(w.C[near] < app.scheme.Cs)


def test_do_budget_closes_with_the_source(tmp_path):
    """In a closed tank (the DO dam break, source on) the DO content
    changes by exactly what the interfacial source added: the integral of
    sum (m/rho) S_C dt (budget.SourceIntegral) against the content change,
    both in mg per m of width, to 1e-9 relative: C's update is forward Euler
    in the content and the other terms are pairwise antisymmetric."""
    from do_apps import DamBreakDOBudget
    app = DamBreakDOBudget(fname='db')
    files = run_app(app, tmp_path, '--dp', '0.01', '--oxygen', '--theta', '5',
                    '--max-steps', '300', '--pfreq', '300', '--openmp')
    first = load(files[0])['arrays']['water']
    last = load(files[-1])['arrays']['water']
    change = 1e3*(do_content(last) - do_content(first))
    assert app.source.total > 0
    assert change == pytest.approx(app.source.total, rel=1e-9)
    # no buffers: the transport between water particles adds nothing
    assert abs(app.source.exchange) <= 1e-9*app.source.total
