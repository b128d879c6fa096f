"""The Verlet step (sphreaer_pysph.integrator.FluidStep) against an
independent NumPy transcription of DualSPHysics' two-level Verlet (Crespo
et al. 2015, the paper's ref. [32]): Euler on the first step and every 40th,
Verlet in between, one evaluation per step, on particles whose rates are a
known function of their state (no neighbours), so that the odd/even
coupling, the Euler resync and the XSPH term of the position all show."""
import numpy as np
import pytest
from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.solver.solver import Solver
from pysph.sph.equation import Equation, Group

from do_apps import DamBreakDO
from sphreaer_pysph.integrator import (FluidDOStep, FluidStep,
                                       VerletIntegrator)

OMEGA2 = 4.0e4    # au = -OMEGA2 x: a period of 31 ms
KAPPA = 300.0     # arho = -KAPPA (rho - 1000)
DRIFT = 0.05      # ax = DRIFT u: an XSPH-like velocity correction
DT = 2.0e-4
STEPS = 100       # Euler at steps 0, 40 and 80
LAMBDA = 50.0     # aC = -LAMBDA (C - C_STAR)
C_STAR = 9.0


def rates(x, u, rho):
    return -OMEGA2*x, -KAPPA*(rho - 1000.0), DRIFT*u


class KnownRates(Equation):
    """The rates of ``rates`` (above), with no neighbours."""

    def __init__(self, dest, sources, omega2, kappa, drift):
        self.omega2 = omega2
        self.kappa = kappa
        self.drift = drift
        super(KnownRates, self).__init__(dest, sources)

    def initialize(self, d_idx, d_x, d_u, d_rho, d_au, d_av, d_aw, d_arho,
                   d_ax, d_ay, d_az):
        d_au[d_idx] = -self.omega2*d_x[d_idx]
        d_av[d_idx] = 0.0
        d_aw[d_idx] = 0.0
        d_arho[d_idx] = -self.kappa*(d_rho[d_idx] - 1000.0)
        d_ax[d_idx] = self.drift*d_u[d_idx]
        d_ay[d_idx] = 0.0
        d_az[d_idx] = 0.0


class KnownDORate(Equation):
    """aC = -lam (C - c_star), with no neighbours."""

    def __init__(self, dest, sources, lam, c_star):
        self.lam = lam
        self.c_star = c_star
        super(KnownDORate, self).__init__(dest, sources)

    def initialize(self, d_idx, d_C, d_aC):
        d_aC[d_idx] = -self.lam*(d_C[d_idx] - self.c_star)


X0 = np.array([0.01, -0.02, 0.0])
U0 = np.array([0.0, 1.0, -0.5])
RHO0 = np.array([1010.0, 995.0, 1000.0])
C0 = np.array([1.0, 5.0, 9.5])


class Oscillators(Application):
    def create_particles(self):
        fluid = get_particle_array(name='fluid', x=X0.copy(),
                                   y=np.zeros(3), u=U0.copy(),
                                   rho=RHO0.copy(), m=1.0, h=0.01)
        for prop in ('u0', 'v0', 'w0', 'rho0', 'arho', 'ax', 'ay', 'az',
                     'verlet_step'):
            fluid.add_property(prop)
        # what the scheme's setup gives a particle at rest before a step
        fluid.u0[:] = fluid.u
        fluid.rho0[:] = fluid.rho
        fluid.add_output_arrays(['u0', 'rho0', 'verlet_step'])
        return [fluid]

    def create_equations(self):
        return [Group(equations=[KnownRates(
            dest='fluid', sources=None, omega2=OMEGA2, kappa=KAPPA,
            drift=DRIFT)])]

    def create_solver(self):
        return Solver(dim=2, kernel=WendlandQuintic(dim=2),
                      integrator=VerletIntegrator(fluid=FluidStep()),
                      dt=DT, tf=1.0, adaptive_timestep=False)


class OscillatorsDO(Oscillators):
    """The oscillators carrying DO, stepped by FluidDOStep."""

    def create_particles(self):
        [fluid] = super(OscillatorsDO, self).create_particles()
        fluid.add_property('C')
        fluid.add_property('aC')
        fluid.C[:] = C0
        fluid.add_output_arrays(['C'])
        return [fluid]

    def create_equations(self):
        return [Group(equations=[
            KnownRates(dest='fluid', sources=None, omega2=OMEGA2,
                       kappa=KAPPA, drift=DRIFT),
            KnownDORate(dest='fluid', sources=None, lam=LAMBDA,
                        c_star=C_STAR)])]

    def create_solver(self):
        return Solver(dim=2, kernel=WendlandQuintic(dim=2),
                      integrator=VerletIntegrator(fluid=FluidDOStep()),
                      dt=DT, tf=1.0, adaptive_timestep=False)


def two_level_verlet(steps, euler=lambda n: n % 40 == 0):
    """x, u, rho after ``steps`` steps of the two-level Verlet, with the
    Euler step where ``euler(n)``: at n = 0, 40, 80, ... as DualSPHysics;
    and C as FluidDOStep carries it (Euler, then the new density over the
    old: eq. (16)'s compression)."""
    x, u, rho, C = X0.copy(), U0.copy(), RHO0.copy(), C0.copy()
    u_old, rho_old = u.copy(), rho.copy()
    a, arho, ax = rates(x, u, rho)
    aC = -LAMBDA*(C - C_STAR)
    for n in range(steps):
        x = x + DT*(u + ax) + 0.5*DT*DT*a
        if euler(n):
            u_new, rho_new = u + DT*a, rho + DT*arho
        else:
            u_new, rho_new = u_old + 2*DT*a, rho_old + 2*DT*arho
        C = (C + DT*aC)*rho_new/rho
        u_old, rho_old, u, rho = u, rho, u_new, rho_new
        a, arho, ax = rates(x, u, rho)
        aC = -LAMBDA*(C - C_STAR)
    return x, u, rho, C


def test_verlet_step_is_dualsphysics_two_level_verlet(tmp_path):
    from pysph.solver.utils import get_files, load
    app = Oscillators(fname='osc')
    app.run(['-d', str(tmp_path), '-q', '--max-steps', str(STEPS),
             '--pfreq', str(STEPS)])
    data = load(get_files(str(tmp_path))[-1])
    assert data['solver_data']['count'] == STEPS
    fluid = data['arrays']['fluid']
    x, u, rho, _ = two_level_verlet(STEPS)
    np.testing.assert_allclose(fluid.x, x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(fluid.u, u, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(fluid.rho, rho, rtol=1e-12)
    # 100 = 2 x 40 + 20: the count restarted twice
    assert np.all(fluid.verlet_step == STEPS % 40)
    # the resync matters: Verlet from the start (no Euler step) or Euler
    # throughout would end elsewhere
    for wrong in (lambda n: False, lambda n: True):
        _, uw, _, _ = two_level_verlet(STEPS, wrong)
        assert np.max(np.abs(uw - u)) > 1e-6
    # and it integrates the oscillator: x'' = (1 + DRIFT) u' exactly
    w = np.sqrt(OMEGA2*(1.0 + DRIFT))
    t = STEPS*DT
    exact = X0*np.cos(w*t) + (1.0 + DRIFT)*U0/w*np.sin(w*t)
    assert np.max(np.abs(fluid.x - exact)) < 0.05*np.max(np.abs(exact))


class KnownDensityRate(Equation):
    """arho = -kappa (rho - 1000), with no neighbours."""

    def __init__(self, dest, sources, kappa):
        self.kappa = kappa
        super(KnownDensityRate, self).__init__(dest, sources)

    def initialize(self, d_idx, d_rho, d_arho):
        d_arho[d_idx] = -self.kappa*(d_rho[d_idx] - 1000.0)


BUFFER_U = np.array([0.4, -0.2, 0.0])
BUFFER_V = np.array([0.0, 0.1, 0.3])


class WallsAndBuffers(Oscillators):
    """The oscillators beside wall particles (WallStep) whose density has
    the oscillators' rate, and buffer particles (BufferStep) moving at
    their own velocity, with a density rate that must not act."""

    def create_particles(self):
        [fluid] = super(WallsAndBuffers, self).create_particles()
        wall = get_particle_array(name='wall', x=X0 + 1.0, y=np.zeros(3),
                                  rho=RHO0.copy(), m=1.0, h=0.01)
        buf = get_particle_array(name='buffer', x=X0 - 1.0, y=np.zeros(3),
                                 u=BUFFER_U.copy(), v=BUFFER_V.copy(),
                                 rho=RHO0.copy(), m=1.0, h=0.01)
        for pa in (wall, buf):
            for prop in ('rho0', 'arho', 'verlet_step'):
                pa.add_property(prop)
            pa.rho0[:] = pa.rho
            pa.add_output_arrays(['rho0', 'verlet_step'])
        return [fluid, wall, buf]

    def create_equations(self):
        return [Group(equations=[
            KnownRates(dest='fluid', sources=None, omega2=OMEGA2,
                       kappa=KAPPA, drift=DRIFT),
            KnownDensityRate(dest='wall', sources=None, kappa=KAPPA),
            KnownDensityRate(dest='buffer', sources=None, kappa=KAPPA)])]

    def create_solver(self):
        from sphreaer_pysph.boundaries import WallStep
        from sphreaer_pysph.inflow import BufferStep
        return Solver(dim=2, kernel=WendlandQuintic(dim=2),
                      integrator=VerletIntegrator(
                          fluid=FluidStep(), wall=WallStep(),
                          buffer=BufferStep()),
                      dt=DT, tf=1.0, adaptive_timestep=False)


def test_wall_and_buffer_steps(tmp_path):
    """WallStep integrates only the density, by the fluid's two-level
    Verlet (the same Euler resync every 40 steps): the NumPy reference's
    rho, at fixed positions. BufferStep moves its particles at their own
    velocity, x + n dt u, and leaves density, velocity and verlet_step
    alone (a buffer particle fed into the fluid starts with an Euler
    step)."""
    from pysph.solver.utils import get_files, load
    app = WallsAndBuffers(fname='wb')
    app.run(['-d', str(tmp_path), '-q', '--max-steps', str(STEPS),
             '--pfreq', str(STEPS)])
    arrays = load(get_files(str(tmp_path))[-1])['arrays']
    wall, buf = arrays['wall'], arrays['buffer']
    _, _, rho, _ = two_level_verlet(STEPS)
    np.testing.assert_allclose(wall.rho, rho, rtol=1e-12)
    assert np.all(wall.x == X0 + 1.0) and np.all(wall.y == 0.0)
    assert np.all(wall.verlet_step == STEPS % 40)
    # the resync matters for the walls too
    _, _, rho_verlet, _ = two_level_verlet(STEPS, lambda n: n == 0)
    assert np.max(np.abs(rho_verlet - rho)) > 1e-6
    np.testing.assert_allclose(buf.x, X0 - 1.0 + STEPS*DT*BUFFER_U,
                               rtol=0, atol=1e-13)
    np.testing.assert_allclose(buf.y, STEPS*DT*BUFFER_V, rtol=0,
                               atol=1e-13)
    assert np.all(buf.u == BUFFER_U) and np.all(buf.v == BUFFER_V)
    assert np.all(buf.rho == RHO0) and np.all(buf.verlet_step == 0.0)


def test_fluid_do_step_is_fluid_step_and_carries_c(tmp_path):
    """FluidDOStep (the water's step when it carries DO): its stage1 is a
    copy of FluidStep's (PySPH's GPU code generator reads no inherited
    stage), so x, u and rho are the same two-level Verlet; its stage2
    advances C by Euler and the step's density ratio."""
    from pysph.solver.utils import get_files, load
    app = OscillatorsDO(fname='osc_do')
    app.run(['-d', str(tmp_path), '-q', '--max-steps', str(STEPS),
             '--pfreq', str(STEPS)])
    fluid = load(get_files(str(tmp_path))[-1])['arrays']['fluid']
    x, u, rho, C = two_level_verlet(STEPS)
    np.testing.assert_allclose(fluid.x, x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(fluid.u, u, rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(fluid.rho, rho, rtol=1e-12)
    np.testing.assert_allclose(fluid.C, C, rtol=1e-12)
    # the density ratio matters: without it C would end elsewhere
    plain = C0.copy()
    for n in range(STEPS):
        plain = plain + DT*(-LAMBDA*(plain - C_STAR))
    assert np.max(np.abs(plain - C)) > 1e-6


class FallingBlock(Application):
    """A water block at rest density falling freely under a strong gravity
    (no walls, no air): eq. (21)'s force criterion sqrt(h/|g|), 1.1e-3 s,
    is below eq. (22)'s h/c0, 1.2e-3 s, and sets the step."""
    dp = 0.01

    def create_scheme(self):
        from sphreaer_pysph import ReaerationScheme
        return ReaerationScheme(water='water', air=None, solids=[], dim=2,
                                dp=self.dp, c0_water=10.0, gy=-1.0e4,
                                oxygen=False)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=1.0, pfreq=1000)

    def create_particles(self):
        from sphreaer_pysph.particles import lattice, make_phase
        x, y = lattice(0.0, 0.1, 0.0, 0.05, self.dp)
        water = make_phase('water', x, y, rho=1000.0, dp=self.dp,
                           hdx=self.scheme.hdx)
        self.scheme.setup_properties([water])
        return [water]


def _watched(app_class):
    """``app_class`` recording, before each step, the solver's dt, the
    smallest h and the largest of each stored time-step criterion."""
    class Watched(app_class):
        seen = []

        def pre_step(self, solver):
            arrays = solver.particles
            h = min(pa.h.min() for pa in arrays
                    if pa.get_number_of_particles() > 0)
            big = {}
            for k in ('dt_cfl', 'dt_force', 'dt_visc'):
                have = [float(getattr(pa, k).max()) for pa in arrays
                        if k in pa.properties and
                        pa.get_number_of_particles() > 0]
                if have:     # PySPH skips a criterion no array stores
                    big[k] = max(have)
            self.seen.append((solver.count, solver.dt, h, big))
    return Watched


@pytest.mark.parametrize('app_class, options, limit', [
    (DamBreakDO, ['--dp', '0.01', '--oxygen'], 'cfl'),
    # a diffusivity 2.5e9 times the molecular one: eq. (22)'s diffusive
    # velocity 8 D/h then sets the step, so that the branch is seen too
    (DamBreakDO, ['--dp', '0.01', '--oxygen', '--D-mol', '5.0'], 'visc'),
    (FallingBlock, [], 'force')],
    ids=['air_sound_speed', 'diffusion', 'gravity'])
def test_adaptive_time_step_is_eq_21_to_23(tmp_path, app_class, options,
                                           limit):
    """The step the solver takes is eqs. (21)-(23) with C_CFL = 0.2 applied
    to the criteria the equations store (tests/test_equations.py checks
    those against NumPy): dt = 0.2 min(h_min/max(c_i + max_j |mu_ij|),
    sqrt(h_min/max|f_i|), h_min/max(dt_visc)), from the state after the
    last evaluation, over every fluid array, for 30 steps: on the DO dam
    break (two phases, walls, DO: all three criteria present), where the
    air's sound speed sets the step, or a diffusion made fast enough to
    set it, and on a block falling under a strong gravity, where the force
    sets it."""
    Watched = _watched(app_class)
    app = Watched(fname='db')
    app.run(['-d', str(tmp_path), '-q', '--max-steps', '30',
             '--pfreq', '1000'] + options)
    assert app.scheme.cfl == 0.2
    kinds = set()
    # the first step takes the scheme's starting dt (eq. 22 at rest)
    for count, dt, h, big in Watched.seen[1:]:
        candidates = dict(cfl=h/big['dt_cfl'],
                          force=np.sqrt(h/np.sqrt(big['dt_force'])))
        if 'dt_visc' in big:
            candidates['visc'] = h/big['dt_visc']
        kinds.add(min(candidates, key=candidates.get))
        assert dt == pytest.approx(0.2*min(candidates.values()),
                                   rel=1e-12), count
    assert len(Watched.seen) == 30
    assert kinds == {limit}, kinds
