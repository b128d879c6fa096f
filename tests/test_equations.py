r"""Every Equation class of the model, evaluated by PySPH (Cython backend,
``SPHEvaluator``, Wendland quintic kernel) on a small irregular two-phase
scene, against an independent NumPy evaluation of the formula of the class
docstring / of Wan et al. (2017), eqs. (4)-(24).

The scene: a jittered lattice (dp = 0.01) of 'water' (rho ~ 1000) under
'air' (rho ~ 1.09), next to an L-shaped strip of fixed 'wall' particles,
with per-particle h (1.225 dp, +-3 %), masses (+-2 %), densities (+-1 %),
random seeded velocities, pressures and sound speeds set by hand and DO
values C in [1, 9].

The NumPy references below are written from the formulas (all pairs at
once, O(N^2)); they do not use PySPH except to compare with it. Conventions
(PySPH's and the paper's): x_ij = x_i - x_j, u_ij = u_i - u_j,
h_ij = (h_i + h_j)/2, W_ij = W(r_ij, h_ij), grad_i W_ij = W'(r_ij) x_ij/r_ij,
eta^2 = 0.01 h_ij^2, rho_ij = (rho_i + rho_j)/2.
"""
import numpy as np
import pytest

from pysph.base.kernels import WendlandQuintic
from pysph.base.utils import get_particle_array
from pysph.sph.equation import Group
from pysph.tools.sph_evaluator import SPHEvaluator

from sphreaer_pysph.boundaries import (
    WallDensityRelaxation, WallPressureFromFluid, WallTaitEOS,
)
from sphreaer_pysph.eos import TaitEOSBackground, reference_sound_speed
from sphreaer_pysph.momentum import (
    BodyForce, Cohesion, CohesionSymmetric, ContinuityEquation,
    DensityDiffusion,
    FickianShifting, MonaghanArtificialViscosity, PressureGradientSinglePhase,
    PressureGradientTwoPhase, ShiftedContinuity, XSPHCorrection,
)
from sphreaer_pysph.oxygen import (
    DOAdvection, DODiffusion, DOTracers, FluidNeighbourCount,
    InterfacialSource,
)
from sphreaer_pysph.scheme import (
    DO_PROPS, FLUID_WALL_PROPS, HYDRO_PROPS, SHIFT_PROPS, WALL_PROPS,
    ReaerationScheme,
)
from sphreaer_pysph.timestep import TimeStepCriteria

RTOL = 1e-10
DP = 0.01
HDX = 1.225
RHO_W, RHO_A = 1000.0, 1.09
GAMMA_W, GAMMA_A = 7.0, 1.4
C0_W = 35.0
B = RHO_W*C0_W**2/GAMMA_W          # the paper's B_a = B_w
P_B = 0.02*B                       # the scheme's default background pressure
ALL = ('water', 'air', 'wall')
FLUIDS = ('water', 'air')

# the lattice positions of two special water particles of the top row
# (next to the air): a tiny speed (Re bracket of eq. 20 < 0 -> K = 0) and
# a particle at rest (Re = 0)
NX_FLUID, NY_WATER, NY_AIR = 8, 5, 4
SLOW_WATER = (NY_WATER - 1)*NX_FLUID + 3   # index in the water array
REST_WATER = (NY_WATER - 1)*NX_FLUID + 5


# ---------------------------------------------------------------------------
# the scene
# ---------------------------------------------------------------------------
def _lattice(nx, ny, x0, y0):
    i, k = np.meshgrid(np.arange(nx), np.arange(ny), indexing='xy')
    return (x0 + (i.ravel() + 0.5)*DP, y0 + (k.ravel() + 0.5)*DP)


def make_state(seed=12345):
    """Plain NumPy data of the three arrays: {name: {prop: array}}."""
    rng = np.random.RandomState(seed)
    state = {}

    # water: 8 x 5 under air: 8 x 4, both in 0 <= x <= 0.08
    xw, yw = _lattice(NX_FLUID, NY_WATER, 0.0, 0.0)
    xa, ya = _lattice(NX_FLUID, NY_AIR, 0.0, NY_WATER*DP)
    # wall: 3 columns on the left (x < 0) over the whole height and
    # 2 rows under everything
    xl, yl = _lattice(3, NY_WATER + NY_AIR, -3*DP, 0.0)
    xb, yb = _lattice(NX_FLUID + 3, 2, -3*DP, -2*DP)
    xs, ys = np.concatenate([xl, xb]), np.concatenate([yl, yb])

    for name, x, y, jit in (('water', xw, yw, 0.2), ('air', xa, ya, 0.2),
                            ('wall', xs, ys, 0.1)):
        n = len(x)
        d = dict(
            x=x + jit*DP*rng.uniform(-1, 1, n),
            y=y + jit*DP*rng.uniform(-1, 1, n),
            z=np.zeros(n),
            h=HDX*DP*(1.0 + 0.03*rng.uniform(-1, 1, n)),
        )
        state[name] = d

    w, a, s = state['water'], state['air'], state['wall']
    nw, na, ns = len(w['x']), len(a['x']), len(s['x'])

    w['m'] = RHO_W*DP*DP*(1.0 + 0.02*rng.uniform(-1, 1, nw))
    w['rho'] = RHO_W*(1.0 + 0.01*rng.standard_normal(nw))
    w['u'] = 0.5*rng.standard_normal(nw)
    w['v'] = 0.5*rng.standard_normal(nw)
    w['u'][SLOW_WATER], w['v'][SLOW_WATER] = 1.0e-3, 0.0
    w['u'][REST_WATER], w['v'][REST_WATER] = 0.0, 0.0
    w['p'] = P_B + RHO_W*9.8*(NY_WATER*DP - w['y']) + \
        50.0*rng.standard_normal(nw)
    w['cs'] = C0_W*(1.0 + 0.01*rng.standard_normal(nw))
    w['C'] = rng.uniform(1.0, 9.0, nw)

    c_air = (GAMMA_A*B/RHO_A)**0.5
    a['m'] = RHO_A*DP*DP*(1.0 + 0.02*rng.uniform(-1, 1, na))
    a['rho'] = RHO_A*(1.0 + 0.01*rng.standard_normal(na))
    a['u'] = 1.0*rng.standard_normal(na)
    a['v'] = 1.0*rng.standard_normal(na)
    a['p'] = P_B + 20.0*rng.standard_normal(na)
    a['cs'] = c_air*(1.0 + 0.01*rng.standard_normal(na))

    s['m'] = RHO_W*DP*DP*np.ones(ns)
    # some below rho0 (clamped by WallTaitEOS), some above
    s['rho'] = RHO_W*(1.0 + 0.01*rng.uniform(-1, 1, ns))
    s['u'] = np.zeros(ns)
    s['v'] = np.zeros(ns)
    s['p'] = P_B + 100.0*rng.uniform(0, 1, ns)
    s['cs'] = C0_W*np.ones(ns)

    for d in state.values():
        d['w'] = np.zeros_like(d['x'])
    return state


def make_arrays(state):
    """PySPH particle arrays (with every property the model uses) from the
    state; the state itself is copied, never shared."""
    props = {'water': HYDRO_PROPS + DO_PROPS, 'air': HYDRO_PROPS + SHIFT_PROPS,
             'wall': WALL_PROPS}
    arrays = {}
    for name in ALL:
        d = state[name]
        pa = get_particle_array(name=name, **{k: v.copy() for k, v in
                                              d.items()})
        for prop in props[name]:
            if prop not in pa.properties:
                pa.add_property(prop)
        arrays[name] = pa
    return arrays


def evaluate(arrays, equations, times=1):
    """Evaluate a list of groups (or equations) with SPHEvaluator."""
    if not isinstance(equations[0], Group):
        equations = [Group(equations=equations)]
    ev = SPHEvaluator(list(arrays.values()), equations, dim=2,
                      kernel=WendlandQuintic(dim=2), backend='cython')
    for _ in range(times):
        ev.evaluate(t=0.0, dt=1e-5)
    return ev


def get(pa, prop):
    return np.array(getattr(pa, prop), dtype=float)


def assert_close(actual, expected, what, rtol=RTOL):
    """Relative comparison; entries near zero (sums with cancellation) are
    compared to rtol times the largest magnitude of the reference."""
    expected = np.asarray(expected, dtype=float)
    scale = np.max(np.abs(expected)) if expected.size else 0.0
    np.testing.assert_allclose(actual, expected, rtol=rtol,
                               atol=rtol*scale + 1e-300, err_msg=what)


# ---------------------------------------------------------------------------
# NumPy reference: kernel and pairs
# ---------------------------------------------------------------------------
def wq_kernel(r, h):
    """2-D Wendland quintic, W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1), q < 2."""
    q = r/h
    w = 7.0/(4.0*np.pi*h*h)*(1.0 - 0.5*q)**4*(2.0*q + 1.0)
    return np.where(q < 2.0, w, 0.0)


def wq_dwdr(r, h):
    """dW/dr = (1/h) dW/dq, dW/dq = 7/(4 pi h^2) (-5 q (1 - q/2)^3)."""
    q = r/h
    d = 7.0/(4.0*np.pi*h*h)*(-5.0*q*(1.0 - 0.5*q)**3)/h
    return np.where((q < 2.0) & (r > 1e-12), d, 0.0)


def pairs(state, dest, sources):
    """All (i, j) pair quantities of dest against the concatenated sources,
    as (N_dest, N_src) matrices."""
    d = state[dest]
    s = {k: np.concatenate([state[n][k] for n in sources])
         for k in ('x', 'y', 'u', 'v', 'm', 'h', 'rho', 'p', 'cs')}
    P = dict(s=s)
    P['xij'] = d['x'][:, None] - s['x'][None, :]
    P['yij'] = d['y'][:, None] - s['y'][None, :]
    P['uij'] = d['u'][:, None] - s['u'][None, :]
    P['vij'] = d['v'][:, None] - s['v'][None, :]
    P['r2'] = P['xij']**2 + P['yij']**2
    r = np.sqrt(P['r2'])
    P['r'] = r
    P['hij'] = 0.5*(d['h'][:, None] + s['h'][None, :])
    P['eta2'] = 0.01*P['hij']**2
    P['W'] = wq_kernel(r, P['hij'])
    dwdr = wq_dwdr(r, P['hij'])
    rsafe = np.where(r > 1e-12, r, 1.0)
    P['gx'] = dwdr*P['xij']/rsafe     # grad_i W_ij
    P['gy'] = dwdr*P['yij']/rsafe
    P['support'] = r < 2.0*P['hij']   # W_ij > 0 (the particle itself too)
    # PySPH's neighbours: r < 2 max(h_i, h_j)
    P['nbr'] = (r < 2.0*d['h'][:, None]) | (r < 2.0*s['h'][None, :])
    return P


def ref_tait(rho, rho0, gamma, clamp=False):
    """eq. (10) without the cohesion part: p and c."""
    rho = np.maximum(rho, rho0) if clamp else rho
    p = B*((rho/rho0)**gamma - 1.0) + P_B
    c = np.sqrt(gamma*B/rho0)*(rho/rho0)**((gamma - 1.0)/2.0)
    return rho, p, c


def ref_wall_from_fluid(state, gx, gy):
    """Adami et al. (2012) eqs. (27)-(28) for fixed walls over both fluids:
    p_w = sum_f (p_f + rho_f g . x_wf) W_wf / sum_f W_wf, then the water's
    eq. (10) inverted for rho_w, and c_w from rho_w."""
    P = pairs(state, 'wall', FLUIDS)
    s = P['s']
    gdotx = gx*P['xij'] + gy*P['yij']
    wsum = np.sum(P['W'], axis=1)
    p = np.sum((s['p'][None, :] + s['rho'][None, :]*gdotx)*P['W'],
               axis=1)/np.where(wsum > 0, wsum, 1.0)
    p = np.where(wsum > 0, p, P_B)     # out of every fluid's reach
    rho = RHO_W*((p - P_B)/B + 1.0)**(1.0/GAMMA_W)
    c = np.sqrt(GAMMA_W*B/RHO_W)*(rho/RHO_W)**((GAMMA_W - 1.0)/2.0)
    return rho, p, c, wsum


def ref_continuity(state, dest, sources):
    """eq. (4): drho_i/dt = rho_i sum_j m_j/rho_j u_ij . grad_i W_ij."""
    P = pairs(state, dest, sources)
    s = P['s']
    udotg = P['uij']*P['gx'] + P['vij']*P['gy']
    return state[dest]['rho']*np.sum(s['m']/s['rho']*udotg, axis=1)


def ref_pressure_two_phase(state, dest, sources):
    """-sum_j m_j (p_i + p_j)/(rho_i rho_j) grad_i W_ij."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    f = -s['m']*(d['p'][:, None] + s['p'])/(d['rho'][:, None]*s['rho'])
    return np.sum(f*P['gx'], axis=1), np.sum(f*P['gy'], axis=1)


def ref_pressure_single_phase(state, dest, sources):
    """eq. (5): -sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    f = -s['m']*(d['p'][:, None]/d['rho'][:, None]**2 + s['p']/s['rho']**2)
    return np.sum(f*P['gx'], axis=1), np.sum(f*P['gy'], axis=1)


def ref_mu(P):
    """eq. (8): mu_ij = h_ij u_ij . r_ij/(r_ij^2 + eta^2)."""
    udotr = P['uij']*P['xij'] + P['vij']*P['yij']
    return udotr, P['hij']*udotr/(P['r2'] + P['eta2'])


def ref_viscosity(state, dest, sources, alpha, beta):
    """eqs. (7)-(8) (Monaghan): -sum_j m_j Pi_ij grad_i W_ij with
    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2)/rho_ij for u_ij.r_ij < 0."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    udotr, mu = ref_mu(P)
    cij = 0.5*(d['cs'][:, None] + s['cs'])
    rhoij = 0.5*(d['rho'][:, None] + s['rho'])
    pi = np.where(udotr < 0.0, (-alpha*cij*mu + beta*mu*mu)/rhoij, 0.0)
    f = -s['m']*pi
    return np.sum(f*P['gx'], axis=1), np.sum(f*P['gy'], axis=1)


def ref_cohesion(state, dest, sources, alpha_c):
    """2 alpha_c rho_i sum_j m_j/rho_j grad_i W_ij."""
    P = pairs(state, dest, sources)
    s = P['s']
    f = 2.0*alpha_c*state[dest]['rho'][:, None]*s['m']/s['rho']
    return np.sum(f*P['gx'], axis=1), np.sum(f*P['gy'], axis=1)


def ref_cohesion_symmetric(state, dest, sources, alpha_c):
    """2 alpha_c sum_j m_j grad_i W_ij (Nugent & Posch)."""
    P = pairs(state, dest, sources)
    f = 2.0*alpha_c*P['s']['m']
    return np.sum(f*P['gx'], axis=1), np.sum(f*P['gy'], axis=1)


def ref_xsph(state, dest, sources, eps):
    """eq. (9), the correction only: -eps sum_j m_j/rho_ij u_ij W_ij."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    rhoij = 0.5*(d['rho'][:, None] + s['rho'])
    f = -eps*s['m']/rhoij*P['W']
    return np.sum(f*P['uij'], axis=1), np.sum(f*P['vij'], axis=1)


def ref_dt_cfl(state, dest, sources):
    """eq. (22) velocity: max(c_i, max_j (c_i + |mu_ij|)) over PySPH's
    neighbours j (r_ij < 2 max(h_i, h_j): the loop does not test W_ij; on
    this scene the max is the same over r_ij < 2 h_ij)."""
    P = pairs(state, dest, sources)
    _, mu = ref_mu(P)
    amu = np.where(P['nbr'], np.abs(mu), 0.0)
    return state[dest]['cs'] + np.max(amu, axis=1)


def ref_density_diffusion(state, name, delta, c0, rho0, gx, gy):
    """delta-SPH of Molteni & Colagrossi with Fourtakas et al.'s hydrostatic
    part: delta h_ij c0 sum_j 2 (rho_j - rho_i - rho0 g . x_ji/c0^2)
    x_ji . grad_i W_ij/(r_ij^2 + eta^2) m_j/rho_j, x_ji = x_j - x_i."""
    P = pairs(state, name, [name])
    d, s = state[name], P['s']
    xji, yji = -P['xij'], -P['yij']
    drho = s['rho'][None, :] - d['rho'][:, None] - \
        rho0*(gx*xji + gy*yji)/c0**2
    psi_dw = 2.0*drho*(xji*P['gx'] + yji*P['gy'])/(P['r2'] + P['eta2'])
    return np.sum(delta*P['hij']*c0*psi_dw*s['m']/s['rho'], axis=1)


def ref_shifting(state, dest, sources, A):
    """Lind et al.'s shift with Skillen et al.'s coefficient, as a velocity:
    -A h_i |u_i| sum_j m_j/rho_j grad_i W_ij."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    speed = np.sqrt(d['u']**2 + d['v']**2)
    vol = s['m']/s['rho']
    gcx = np.sum(vol*P['gx'], axis=1)
    gcy = np.sum(vol*P['gy'], axis=1)
    return -A*d['h']*speed*gcx, -A*d['h']*speed*gcy


def ref_shifted_continuity(state, dest, sources, A):
    """eq. (4) with the shift in the velocity of the paths: rho_i sum_j
    m_j/rho_j (du_i - du_j) . grad_i W_ij over every source, du = the shift
    of ref_shifting for dest (the only array shifted), 0 for the others."""
    P = pairs(state, dest, sources)
    d, s = state[dest], P['s']
    dux, duy = ref_shifting(state, dest, sources, A)
    sux, suy = [np.concatenate([du if n == dest else 0*state[n]['x']
                                for n in sources]) for du in (dux, duy)]
    vol = s['m']/s['rho']
    return d['rho']*np.sum(vol*((dux[:, None] - sux[None, :])*P['gx'] +
                                (duy[:, None] - suy[None, :])*P['gy']),
                           axis=1)


def ref_do_advection(state):
    """Second part of eq. (16): sum_{j in water} m_j/rho_j (C_j - C_i)
    u_ij . grad_i W_ij."""
    P = pairs(state, 'water', ['water'])
    w = state['water']
    udotg = P['uij']*P['gx'] + P['vij']*P['gy']
    dC = w['C'][None, :] - w['C'][:, None]
    return np.sum(w['m']/w['rho']*dC*udotg, axis=1)


def ref_diffusivity(d, D_mol, nu_t_coeff):
    """eq. (14): D = nu + nu_t/sigma_t, nu_t/sigma_t = nu_t_coeff h c."""
    return D_mol + nu_t_coeff*d['h']*d['cs']


def ref_do_diffusion(state, D_mol, nu_t_coeff):
    """eq. (15) with m_j/rho_j: sum_j m_j/rho_j 4 D_i D_j/(D_i + D_j)
    r_ij . grad_i W_ij/(r_ij^2 + eta^2) (C_i - C_j); dt_visc = 8 D_i/h_i."""
    P = pairs(state, 'water', ['water'])
    w = state['water']
    D = ref_diffusivity(w, D_mol, nu_t_coeff)
    Dij = 4.0*D[:, None]*D[None, :]/(D[:, None] + D[None, :])
    rdotg = P['xij']*P['gx'] + P['yij']*P['gy']
    dC = w['C'][:, None] - w['C'][None, :]
    aC = np.sum(w['m']/w['rho']*Dij*rdotg/(P['r2'] + P['eta2'])*dC, axis=1)
    return aC, 8.0*D/w['h']


def ref_counts(state):
    """N_a (air) and N_all (water + air, self included) within the support."""
    n_air = np.sum(pairs(state, 'water', ['air'])['support'], axis=1)
    n_fluid = np.sum(pairs(state, 'water', ['water', 'air'])['support'],
                     axis=1)
    return n_air.astype(float), n_fluid.astype(float)


def ref_reaeration_K(state, theta, sigma_t, alpha, nu_w):
    """eq. (20), Banerjee: K sigma_t^1/2 = theta |u| [0.3 (2.83 Re^3/4 -
    2.14 Re^2/3)]^1/4 Re^-1/2, Re = |u| 2h/(nu_w + alpha h c/8); K = 0 where
    the bracket is not positive. Also returns Re and the bracket."""
    w = state['water']
    speed = np.hypot(w['u'], w['v'])
    Re = speed*2.0*w['h']/(nu_w + alpha*w['h']*w['cs']/8.0)
    with np.errstate(divide='ignore', invalid='ignore'):
        bracket = 0.3*(2.83*Re**0.75 - 2.14*Re**(2.0/3.0))
        K = theta*speed/np.sqrt(sigma_t)*np.abs(bracket)**0.25/np.sqrt(Re)
    K = np.where((Re > 0.0) & (bracket > 0.0), K, 0.0)
    return K, Re, bracket


def ref_source(state, dp, Cs, theta, sigma_t, alpha, nu_w):
    """eqs. (17)-(19), (24): S = K A_t (Cs - C), A_t = 4 N_a/(N_all dp),
    zero without an air neighbour; and h K A_t (for dt_visc)."""
    n_air, n_fluid = ref_counts(state)
    K, _, _ = ref_reaeration_K(state, theta, sigma_t, alpha, nu_w)
    At = 4.0*n_air/(n_fluid*dp)
    S = np.where(n_air > 0, K*At*(Cs - state['water']['C']), 0.0)
    return S, state['water']['h']*K*At, n_air, n_fluid


# ---------------------------------------------------------------------------
# the tests
# ---------------------------------------------------------------------------
@pytest.fixture(scope='module')
def state():
    return make_state()


def test_reference_kernel_matches_pysph_normalisation():
    """The NumPy kernel is PySPH's WendlandQuintic(dim=2) (7/(4 pi h^2)) and
    integrates to 1 over the plane."""
    k = WendlandQuintic(dim=2)
    h = 0.0123
    for r in np.linspace(0.0, 2.1*h, 23):
        xij = [r*0.6, r*0.8, 0.0]
        assert wq_kernel(r, h) == pytest.approx(k.kernel(xij, r, h),
                                                rel=1e-13, abs=0.0)
        grad = [0.0, 0.0, 0.0]
        k.gradient(xij, r, h, grad)
        g = wq_dwdr(r, h)
        assert g*0.6 == pytest.approx(grad[0], rel=1e-13, abs=1e-300)
        assert g*0.8 == pytest.approx(grad[1], rel=1e-13, abs=1e-300)
    r = np.linspace(0.0, 2.0*h, 200001)
    f = 2.0*np.pi*r*wq_kernel(r, h)
    integral = np.sum(0.5*(f[1:] + f[:-1])*np.diff(r))
    assert integral == pytest.approx(1.0, rel=1e-8)


def test_scene(state):
    """The scene is what the tests rely on: irregular, every particle of the
    fluids has neighbours, and the special water particles are there."""
    n_air, n_fluid = ref_counts(state)
    assert len(state['water']['x']) == 40 and len(state['air']['x']) == 32
    assert np.all(n_fluid >= 5)
    assert np.any(n_air == 0) and np.any(n_air > 0)
    assert n_air[SLOW_WATER] > 0 and n_air[REST_WATER] > 0
    # no two particles closer than 0.4 dp
    xy = np.concatenate([np.c_[state[n]['x'], state[n]['y']] for n in ALL])
    dist = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    assert np.min(dist + 10*np.eye(len(xy))) > 0.4*DP


def test_tait_eos_and_wall_eos(state):
    """TaitEOSBackground (eq. 10: p, c) for water and air, WallTaitEOS
    (water's eq. 10 with rho clamped to >= rho0) for the wall."""
    arrays = make_arrays(state)
    for pa in arrays.values():   # garbage that the EOS must overwrite
        pa.p[:] = -1.0
        pa.cs[:] = -1.0
    evaluate(arrays, [Group(equations=[
        TaitEOSBackground('water', None, rho0=RHO_W, B=B, gamma=GAMMA_W,
                          p_b=P_B),
        TaitEOSBackground('air', None, rho0=RHO_A, B=B, gamma=GAMMA_A,
                          p_b=P_B),
        WallTaitEOS('wall', None, rho0=RHO_W, B=B, gamma=GAMMA_W, p_b=P_B),
    ], real=False)])
    for name, rho0, gamma, clamp in (('water', RHO_W, GAMMA_W, False),
                                     ('air', RHO_A, GAMMA_A, False),
                                     ('wall', RHO_W, GAMMA_W, True)):
        rho, p, c = ref_tait(state[name]['rho'], rho0, gamma, clamp)
        assert_close(get(arrays[name], 'rho'), rho, name + ' rho')
        assert_close(get(arrays[name], 'p'), p, name + ' p')
        assert_close(get(arrays[name], 'cs'), c, name + ' cs')
    # the clamp did something, and the fluids' densities were left alone
    assert np.any(state['wall']['rho'] < RHO_W)
    assert np.any(state['wall']['rho'] > RHO_W)
    assert np.all(get(arrays['wall'], 'rho') >= RHO_W)
    assert np.any(state['water']['rho'] < RHO_W)


def _density_after_a_dip_and_back(state, eos):
    """The walls' density after the continuity equation moved it down and
    back up by the same amount (fluid leaving and coming back), with the
    equation of state ``eos`` evaluated after each of the 20 moves."""
    arrays = make_arrays(state)
    wall = arrays['wall']
    wall.rho[:] = RHO_W
    ev = evaluate(arrays, [Group(equations=[eos], real=False)])
    for step in range(20):
        wall.rho[:] += -0.5 if step < 10 else 0.5     # dt * arho
        ev.evaluate(t=0.0, dt=1e-5)
    return get(wall, 'rho')


def test_reference_sound_speed_eq_11():
    """Eq. (11), c0 = 10 max(U_max, sqrt(g L)): the speed wins in a fast
    shallow flow, the depth's wave speed in a slow deep one; a negative
    or infinite input is refused."""
    assert reference_sound_speed(3.5, 0.3) == pytest.approx(35.0)
    assert reference_sound_speed(0.5, 0.9, g=10.0) == pytest.approx(30.0)
    assert reference_sound_speed(0.0, 0.0) == 0.0
    for bad in (dict(u_max=-1.0, depth=0.3), dict(u_max=1.0, depth=np.inf),
                dict(u_max=np.nan, depth=0.3)):
        with pytest.raises(ValueError):
            reference_sound_speed(**bad)


def test_pysph_wall_eos_ratchets_the_density(state):
    """The control of the test below: PySPH's TaitEOSHGCorrection, which
    resets rho to rho0 below it, keeps the rise and forgets the dip, and
    the test tells that apart from a density that comes back."""
    from pysph.sph.wc.basic import TaitEOSHGCorrection
    rho = _density_after_a_dip_and_back(state, TaitEOSHGCorrection(
        'wall', None, rho0=RHO_W, c0=C0_W, gamma=GAMMA_W))
    assert np.allclose(rho, RHO_W + 5.0)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason='WallTaitEOS '
                   'resets rho to rho0 below it, as PySPH\'s '
                   'TaitEOSHGCorrection does: a ratchet (docs/scenes.md, '
                   'Walls). Clamping only the pressure was tried and '
                   'rejected: the walls\' continuity density then drifts '
                   'down without bound where the flow accelerates '
                   '(measured: -410 kg/m^3 in 1.5 s before a channel\'s '
                   'brink)')
def test_wall_eos_does_not_ratchet_the_density(state):
    """A wall particle whose density the continuity equation moves down
    and back up by the same amount ends at the density it started with
    (the control above shows that the test can tell the two apart)."""
    rho = _density_after_a_dip_and_back(state, WallTaitEOS(
        'wall', None, rho0=RHO_W, B=B, gamma=GAMMA_W, p_b=P_B))
    assert np.allclose(rho, RHO_W, rtol=0, atol=1e-9)


def test_wall_pressure_from_fluid(state):
    """WallPressureFromFluid: the fluids' pressure and hydrostatic term
    extrapolated to the wall (Adami et al. 2012), density and sound speed
    from the inverted eq. (10); a wall particle out of every fluid's reach
    rests at p_b."""
    gx, gy = 0.3, -9.8
    arrays = make_arrays(state)
    wall = arrays['wall']
    wall.add_property('wij')
    wall.p[:] = -1.0      # garbage that must be overwritten
    wall.rho[:] = -1.0
    far = np.argmax(wall.x)    # one moved far away from everything
    wall.x[far] = wall.x[far] + 1.0
    st = {n: dict(d) for n, d in state.items()}
    st['wall']['x'] = get(wall, 'x')
    evaluate(arrays, [Group(equations=[WallPressureFromFluid(
        'wall', list(FLUIDS), rho0=RHO_W, B=B, gamma=GAMMA_W, p_b=P_B,
        gx=gx, gy=gy)], real=False)])
    rho, p, c, wsum = ref_wall_from_fluid(st, gx, gy)
    near = wsum > 0
    assert not near[far] and np.sum(near) > len(near)//2
    assert_close(get(wall, 'p'), p, 'wall p')
    assert_close(get(wall, 'rho'), rho, 'wall rho')
    assert_close(get(wall, 'cs'), c, 'wall cs')
    # out of reach exactly at rest, in the equation's own output
    assert np.all(get(wall, 'p')[~near] == P_B)
    assert np.all(get(wall, 'rho')[~near] == RHO_W)
    # the hydrostatic term matters: under the water the wall is at a
    # higher pressure than the mean of its fluid neighbours
    below = near & (st['wall']['y'] < 0.0) & (st['wall']['x'] > 0.0)
    mean_p = ref_wall_from_fluid(st, 0.0, 0.0)[1]
    assert below.any()      # so that the next line cannot pass vacuously
    assert np.all(p[below] > mean_p[below])


def test_wall_from_fluid_clamps_extreme_tension(state):
    """Under a tension beyond B (p < p_b - B: far beyond any flow here, but
    reachable in a blow-up) the inverted eq. (10) has a negative base:
    WallPressureFromFluid and WallDensityRelaxation clamp its ratio at 0.1
    (a finite density and sound speed, never a NaN) and keep the
    extrapolated pressure itself; walls whose neighbours are not under
    such a tension are untouched by the clamp."""
    gx, gy, tau = 0.3, -9.8, 2e-3
    st = {n: {k: v.copy() for k, v in d.items()} for n, d in state.items()}
    torn = st['water']['x'] < 0.03       # the water next to the left wall
    st['water']['p'][torn] = P_B - 3.0*B
    arrays = make_arrays(st)
    wall = arrays['wall']
    for prop in ('wij', 'p_fluid'):
        wall.add_property(prop)
    rho_w = get(wall, 'rho').copy()
    wall.arho[:] = 0.0
    # two groups, as the scheme never builds both (they share wij)
    evaluate(arrays, [Group(equations=[
        WallDensityRelaxation('wall', list(FLUIDS), rho0=RHO_W, B=B,
                              gamma=GAMMA_W, p_b=P_B, tau=tau, gx=gx, gy=gy)],
        real=False), Group(equations=[
        WallPressureFromFluid('wall', list(FLUIDS), rho0=RHO_W, B=B,
                              gamma=GAMMA_W, p_b=P_B, gx=gx, gy=gy)],
        real=False)])
    _, p, _, wsum = ref_wall_from_fluid(st, gx, gy)
    ratio = np.maximum((p - P_B)/B + 1.0, 0.1)
    clamped = ratio == 0.1
    assert clamped.any() and (~clamped & (wsum > 0)).any()
    rho = RHO_W*ratio**(1.0/GAMMA_W)
    c = np.sqrt(GAMMA_W*B/RHO_W)*ratio**(0.5*(GAMMA_W - 1.0)/GAMMA_W)
    for prop in ('p', 'rho', 'cs', 'arho'):
        assert np.all(np.isfinite(get(wall, prop))), prop
    assert_close(get(wall, 'p'), p, 'wall p (not clamped)')
    assert_close(get(wall, 'rho'), rho, 'wall rho')
    assert_close(get(wall, 'cs'), c, 'wall cs')
    # the relaxation read the walls' density before WallPressureFromFluid
    # replaced it
    assert_close(get(wall, 'arho'), np.where(wsum > 0, (rho - rho_w)/tau,
                                             0.0), 'wall arho')


def test_wall_density_relaxation(state):
    """WallDensityRelaxation: arho += (rho_f - rho_w)/tau, with rho_f the
    density of eq. (10) at the pressure extrapolated from the fluids (the
    reference of WallPressureFromFluid); a wall particle out of every
    fluid's reach keeps its rate."""
    gx, gy, tau = 0.3, -9.8, 2e-3
    arrays = make_arrays(state)
    wall = arrays['wall']
    for prop in ('p_fluid', 'wij'):
        wall.add_property(prop)
    far = np.argmax(wall.x)
    wall.x[far] = wall.x[far] + 1.0
    # a ratcheted wall: densities above the fluids' by up to 5 %
    rng = np.random.RandomState(7)
    wall.rho[:] = RHO_W*(1.0 + 0.05*rng.rand(len(wall.x)))
    wall.arho[:] = 0.25      # the continuity rate it is added to
    st = {n: dict(d) for n, d in state.items()}
    st['wall']['x'] = get(wall, 'x')
    rho_w = get(wall, 'rho').copy()
    evaluate(arrays, [Group(equations=[WallDensityRelaxation(
        'wall', list(FLUIDS), rho0=RHO_W, B=B, gamma=GAMMA_W, p_b=P_B,
        tau=tau, gx=gx, gy=gy)], real=False)])
    rho_f, p_f, _, wsum = ref_wall_from_fluid(st, gx, gy)
    near = wsum > 0
    assert not near[far] and np.sum(near) > len(near)//2
    expected = np.where(near, 0.25 + (rho_f - rho_w)/tau, 0.25)
    assert_close(get(wall, 'arho'), expected, 'wall arho')
    # it pulls every ratcheted wall particle down towards the fluid
    assert np.all(get(wall, 'arho')[near] < 0.25)
    # and leaves the wall's own density and pressure to the EOS
    assert_close(get(wall, 'rho'), rho_w, 'wall rho')


def test_wall_relaxation_options():
    """--wall-relaxation builds WallDensityRelaxation for each dynamic wall
    and gives the walls its two properties; bad values are refused."""
    from sphreaer_pysph.errors import InputError
    scheme = ReaerationScheme('water', 'air', ['wall'], dim=2, dp=DP,
                              wall_relaxation=0.01)
    names = [type(eq).__name__ for g in scheme.get_equations()
             for eq in g.equations if eq.dest == 'wall']
    assert 'WallDensityRelaxation' in names
    assert {'p_fluid', 'wij'} <= set(scheme.required_properties('wall'))
    plain = ReaerationScheme('water', 'air', ['wall'], dim=2, dp=DP)
    assert 'p_fluid' not in plain.required_properties('wall')
    assert 'WallDensityRelaxation' not in [
        type(eq).__name__ for g in plain.get_equations()
        for eq in g.equations]
    for bad in (dict(wall_relaxation=0.0), dict(wall_relaxation=-1.0),
                dict(wall_relaxation=1e-5),  # a few steps: unstable
                dict(wall_relaxation=0.01, wall_pressure='fluid')):
        with pytest.raises(InputError, match='wall_relaxation'):
            ReaerationScheme('water', 'air', ['wall'], dim=2, dp=DP, **bad)


def test_continuity_viscosity_xsph_timestep(state):
    """ContinuityEquation (eq. 4, fluids and wall), MonaghanArtificialViscosity
    (eqs. 7-8), XSPHCorrection (eq. 9, correction only, in ax, ay) and
    TimeStepCriteria (dt_cfl = max(c_i, max_j c_i + |mu_ij|),
    dt_force = |a|^2), with the scheme's pairings."""
    alpha, beta, eps = 0.24, 0.7, 0.3
    arrays = make_arrays(state)
    for pa in arrays.values():   # garbage that must be overwritten
        pa.arho[:] = 7.0
        if pa.name != 'wall':
            pa.au[:] = 7.0
            pa.ax[:] = 7.0
            pa.ay[:] = 7.0
            pa.dt_cfl[:] = 1e9
            pa.dt_force[:] = -7.0
    eqs = [ContinuityEquation(dest='wall', sources=list(FLUIDS))]
    for name in FLUIDS:
        eqs += [
            MonaghanArtificialViscosity(dest=name, sources=list(ALL),
                                        alpha=alpha, beta=beta),
            ContinuityEquation(dest=name, sources=list(ALL)),
            XSPHCorrection(dest=name, sources=[name], eps=eps),
            TimeStepCriteria(dest=name, sources=list(ALL)),
        ]
    evaluate(arrays, eqs)

    assert_close(get(arrays['wall'], 'arho'),
                 ref_continuity(state, 'wall', FLUIDS), 'wall arho')
    for name in FLUIDS:
        pa = arrays[name]
        arho = ref_continuity(state, name, ALL)
        assert_close(get(pa, 'arho'), arho, name + ' arho')
        au, av = ref_viscosity(state, name, ALL, alpha, beta)
        assert np.max(np.abs(au)) > 0.0
        assert_close(get(pa, 'au'), au, name + ' au (viscosity)')
        assert_close(get(pa, 'av'), av, name + ' av (viscosity)')
        assert np.all(get(pa, 'aw') == 0.0)
        ax, ay = ref_xsph(state, name, [name], eps)
        assert_close(get(pa, 'ax'), ax, name + ' ax (XSPH)')
        assert_close(get(pa, 'ay'), ay, name + ' ay (XSPH)')
        assert np.all(get(pa, 'az') == 0.0)
        assert_close(get(pa, 'dt_cfl'), ref_dt_cfl(state, name, ALL),
                     name + ' dt_cfl')
        assert_close(get(pa, 'dt_force'), au**2 + av**2,
                     name + ' dt_force')
        # the velocities were not changed (XSPH stores only the correction)
        assert np.all(get(pa, 'u') == state[name]['u'])


def test_pressure_gradient_two_phase_and_body_force(state):
    """BodyForce (zeroes au and adds f) + PressureGradientTwoPhase."""
    fx, fy = 0.3, -9.8
    arrays = make_arrays(state)
    for name in FLUIDS:
        arrays[name].au[:] = 7.0
        arrays[name].av[:] = 7.0
    eqs = []
    for name in FLUIDS:
        eqs += [BodyForce(dest=name, sources=None, fx=fx, fy=fy),
                PressureGradientTwoPhase(dest=name, sources=list(ALL))]
    evaluate(arrays, eqs)
    for name in FLUIDS:
        au, av = ref_pressure_two_phase(state, name, ALL)
        assert_close(get(arrays[name], 'au'), fx + au, name + ' au')
        assert_close(get(arrays[name], 'av'), fy + av, name + ' av')
        assert np.all(get(arrays[name], 'aw') == 0.0)


def test_pressure_gradient_single_phase(state):
    """PressureGradientSinglePhase, eq. (5) as printed (au zeroed here)."""
    arrays = make_arrays(state)
    eqs = [PressureGradientSinglePhase(dest=name, sources=list(ALL))
           for name in FLUIDS]
    for name in FLUIDS:
        arrays[name].au[:] = 0.0
        arrays[name].av[:] = 0.0
    evaluate(arrays, eqs)
    for name in FLUIDS:
        au, av = ref_pressure_single_phase(state, name, ALL)
        assert_close(get(arrays[name], 'au'), au, name + ' au')
        assert_close(get(arrays[name], 'av'), av, name + ' av')
    # the two forms differ where air sees water
    au2, _ = ref_pressure_two_phase(state, 'air', ALL)
    assert not np.allclose(au, au2, rtol=1e-3)


def test_cohesion(state):
    """Cohesion of the air (dest air, sources [air]); au pre-set, it adds."""
    alpha_c = 0.5*P_B/RHO_A**2
    arrays = make_arrays(state)
    au0 = np.linspace(-1.0, 1.0, len(state['air']['x']))
    arrays['air'].au[:] = au0
    arrays['air'].av[:] = -au0
    evaluate(arrays, [Cohesion(dest='air', sources=['air'],
                               alpha_c=alpha_c)])
    fx, fy = ref_cohesion(state, 'air', ['air'], alpha_c)
    assert_close(get(arrays['air'], 'au') - au0, fx, 'air au (cohesion)')
    assert_close(get(arrays['air'], 'av') + au0, fy, 'air av (cohesion)')
    # it pulls the top and bottom rows of the air towards the air
    y = state['air']['y']
    assert np.all(fy[y < NY_WATER*DP + DP] > 0.0)
    assert np.all(fy[y > (NY_WATER + NY_AIR - 1)*DP] < 0.0)


def test_cohesion_symmetric(state):
    """The symmetric form (``cohesion_form='symmetric'``, not the
    paper's) against NumPy; it differs from the paper's form by the
    density ratios rho_i/rho_j (the state's air densities spread)."""
    alpha_c = 0.5*P_B/RHO_A**2
    arrays = make_arrays(state)
    evaluate(arrays, [CohesionSymmetric(dest='air', sources=['air'],
                                        alpha_c=alpha_c)])
    fx, fy = ref_cohesion_symmetric(state, 'air', ['air'], alpha_c)
    assert_close(get(arrays['air'], 'au'), fx, 'air au (symmetric)')
    assert_close(get(arrays['air'], 'av'), fy, 'air av (symmetric)')
    px, py = ref_cohesion(state, 'air', ['air'], alpha_c)
    assert np.abs(py - fy).max() > 1e-6*np.abs(fy).max()
    assert np.abs(py - fy).max() < 0.2*np.abs(fy).max()


def test_density_diffusion(state):
    """DensityDiffusion (not in the paper) adds to arho, within a phase."""
    g = (0.3, -9.8)
    arrays = make_arrays(state)
    arho0 = {}
    for name in FLUIDS:
        arho0[name] = np.linspace(-1.0, 1.0, len(state[name]['x']))
        arrays[name].arho[:] = arho0[name]
    c0 = {'water': C0_W, 'air': 474.0}
    rho0 = {'water': RHO_W, 'air': RHO_A}
    evaluate(arrays, [DensityDiffusion(dest=name, sources=[name],
                                       delta=0.1, c0=c0[name],
                                       rho0=rho0[name], gx=g[0], gy=g[1])
                      for name in FLUIDS])
    for name in FLUIDS:
        ref = ref_density_diffusion(state, name, 0.1, c0[name], rho0[name],
                                    *g)
        assert np.max(np.abs(ref)) > 0.0
        assert_close(get(arrays[name], 'arho') - arho0[name], ref,
                     name + ' arho (density diffusion)')


def test_density_diffusion_keeps_hydrostatic_water_at_rest():
    """A column of water at its hydrostatic density on a regular lattice:
    at its free surface (where the kernel is cut) the diffusion without
    the hydrostatic part drives the density down the column's gradient;
    with it the rate there is the interior's, the residue of the
    linearised rho^H (the curvature of eq. 10: -0.016 kg/m^3/s here)."""
    scheme = ReaerationScheme(water='water', air=None, solids=[], dim=2,
                              dp=DP, oxygen=False)
    depth = 0.2
    x, y = _lattice(10, int(round(depth/DP)), 0.0, 0.0)
    from sphreaer_pysph.particles import hydrostatic_water_density
    rho = hydrostatic_water_density(scheme, depth - y, -scheme.gy)
    column = dict(x=x, y=y, u=0*x, v=0*x, w=0*x, m=RHO_W*DP**2 + 0*x,
                  h=HDX*DP + 0*x, rho=rho, p=0*x, cs=0*x)
    middle = (x > 3*DP) & (x < 7*DP)
    top = middle & (y > depth - 3*DP)
    interior = middle & (y > 3*DP) & (y < depth - 3*DP)
    rates = {}
    for gy in (0.0, scheme.gy):     # without and with the hydrostatic part
        pa = get_particle_array(name='water', **{
            k: v.copy() for k, v in column.items()})
        for prop in HYDRO_PROPS:
            if prop not in pa.properties:
                pa.add_property(prop)
        evaluate({'water': pa}, [DensityDiffusion(
            dest='water', sources=['water'], delta=0.1,
            c0=scheme.c0_water, rho0=RHO_W, gy=gy)])
        rates[gy] = get(pa, 'arho')
        # the PySPH class is the formula (the reference's rho^H has g.x_ji)
        assert_close(rates[gy], ref_density_diffusion(
            {'water': column}, 'water', 0.1, scheme.c0_water, RHO_W, 0.0,
            gy), 'arho, gy = %g' % gy)
    plain, corrected = rates[0.0], rates[scheme.gy]
    plain_top = np.max(np.abs(plain[top]))
    assert plain_top > 10.0           # measured: 31 kg/m^3/s
    assert np.max(np.abs(corrected[top])) < 1e-3*plain_top
    assert np.max(np.abs(corrected[top])) < \
        1.5*np.max(np.abs(corrected[interior]))


def test_scheme_builds_density_diffusion_only_when_asked():
    def diffusions(**kw):
        scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                                  dim=2, dp=DP, water_buffers=['inlet'],
                                  air_buffers=['air_inlet'], **kw)
        return scheme, [eq for g in scheme.get_equations()
                        for eq in g.equations
                        if isinstance(eq, DensityDiffusion)]
    assert diffusions()[1] == []
    scheme, eqs = diffusions(density_diffusion=0.1)
    by_dest = dict((eq.dest, eq) for eq in eqs)
    assert sorted(by_dest) == ['air', 'water']
    assert by_dest['water'].sources == ['water', 'inlet']
    assert by_dest['air'].sources == ['air', 'air_inlet']
    assert (by_dest['water'].c0, by_dest['air'].c0) == \
        (scheme.c0_water, scheme.c_air)
    assert by_dest['air'].delta == 0.1 and by_dest['air'].gy == scheme.gy
    from sphreaer_pysph.errors import InputError
    with pytest.raises(InputError, match='density_diffusion'):
        diffusions(density_diffusion=-0.1)


def test_fickian_shifting(state):
    """FickianShifting (not in the paper): the air's shift velocity
    (ushift, vshift) over every neighbour, and the density rate of its own
    part, rho_i du_i . grad C_i (arho_shift)."""
    arrays = make_arrays(state)
    air = arrays['air']
    evaluate(arrays, [FickianShifting(dest='air', sources=list(ALL),
                                      A=2.0)])
    rx, ry = ref_shifting(state, 'air', list(ALL), 2.0)
    assert np.max(np.abs(rx)) > 0.0 and np.max(np.abs(ry)) > 0.0
    assert_close(get(air, 'ushift'), rx, 'air ushift')
    assert_close(get(air, 'vshift'), ry, 'air vshift')
    P = pairs(state, 'air', list(ALL))
    vol = P['s']['m']/P['s']['rho']
    own = state['air']['rho']*(rx*np.sum(vol*P['gx'], axis=1) +
                               ry*np.sum(vol*P['gy'], axis=1))
    assert_close(get(air, 'arho_shift'), own, 'air arho_shift')
    # a shift goes down the gradient, in the equation's own output
    assert np.all(get(air, 'arho_shift') <= 0.0)
    assert np.any(get(air, 'arho_shift') < 0.0)


def test_shifted_continuity(state):
    """ShiftedContinuity, after FickianShifting in a group of its own (as
    the scheme builds them): the shift added to the position rate and eq.
    (4) with the shift in the paths' velocity added to the density rate,
    against the full NumPy sum over every neighbour."""
    arrays = make_arrays(state)
    air = arrays['air']
    base = np.linspace(-1.0, 1.0, air.get_number_of_particles())
    air.ax[:] = base
    air.ay[:] = -base
    air.arho[:] = 2.0*base
    evaluate(arrays, [
        Group(equations=[FickianShifting(dest='air', sources=list(ALL),
                                         A=2.0)]),
        Group(equations=[ShiftedContinuity(dest='air', sources=['air'])]),
    ])
    rx, ry = ref_shifting(state, 'air', list(ALL), 2.0)
    assert_close(get(air, 'ax') - base, rx, 'air ax (shift)')
    assert_close(get(air, 'ay') + base, ry, 'air ay (shift)')
    ref = ref_shifted_continuity(state, 'air', list(ALL), 2.0)
    assert np.max(np.abs(ref)) > 0.0
    assert_close(get(air, 'arho') - 2.0*base, ref, 'air arho (shift)')


def test_fickian_shifting_moves_a_particle_back_into_its_lattice():
    """On a regular lattice moving at 1 m/s the shift vanishes away from
    the edges; a particle pushed off its site (towards its neighbour) is
    shifted back, against its displacement, and the gap it left pulls its
    neighbour there in the other way. A particle at rest is not shifted."""
    n = 15
    x, y = _lattice(n, n, 0.0, 0.0)
    centre = (n//2)*n + n//2
    ones = np.ones_like(x)
    d = dict(x=x.copy(), y=y.copy(), u=ones.copy(), v=0*x, w=0*x,
             m=RHO_A*DP**2*ones, h=HDX*DP*ones, rho=RHO_A*ones, p=0*x,
             cs=0*x)
    offset = np.array([0.25, 0.1])*DP
    d['x'][centre] += offset[0]
    d['y'][centre] += offset[1]
    d['u'][centre + 2] = 0.0         # at rest, two sites to the right
    pa = get_particle_array(name='air', **d)
    for prop in HYDRO_PROPS + SHIFT_PROPS:
        if prop not in pa.properties:
            pa.add_property(prop)
    evaluate({'air': pa}, [FickianShifting(dest='air', sources=['air'],
                                           A=2.0)])
    ax, ay = get(pa, 'ushift'), get(pa, 'vshift')
    assert_close(np.column_stack([ax, ay]), np.column_stack(
        ref_shifting({'air': d}, 'air', ['air'], 2.0)), 'shift, lattice')
    shift = np.array([ax[centre], ay[centre]])
    # back towards the site, mostly along the displacement
    assert np.dot(shift, offset) < -0.9*np.linalg.norm(shift)*np.linalg.norm(
        offset)
    assert ax[centre + 1] > 0.0      # the neighbour it crowded
    assert ax[centre + 2] == 0.0 and ay[centre + 2] == 0.0
    i, k = np.arange(n*n) % n, np.arange(n*n)//n
    far = (np.maximum(np.abs(i - n//2), np.abs(k - n//2)) > 3) & \
        (i > 2) & (i < n - 3) & (k > 2) & (k < n - 3)
    assert far.sum() > 0
    assert np.max(np.hypot(ax, ay)[far]) < 1e-12*np.hypot(*shift)


def test_scheme_builds_air_shifting_only_when_asked():
    """The shift in a group of its own before the step's (over every
    neighbour, remote particles included), its position and density rates
    in the step's group after the air's XSPH correction, which zeroes ax;
    the shift's properties on the air's arrays only, and only when asked."""
    def shifts(**kw):
        scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                                  dim=2, dp=DP, water_buffers=['inlet'],
                                  air_buffers=['air_inlet'], **kw)
        return scheme, scheme.get_equations()

    def found(groups, cls):
        return [(g, k, eq) for g, group in enumerate(groups)
                for k, eq in enumerate(group.equations)
                if isinstance(eq, cls)]
    scheme, groups = shifts()
    assert not found(groups, FickianShifting)
    assert not found(groups, ShiftedContinuity)
    assert not set(SHIFT_PROPS) & set(scheme.required_properties('air'))
    scheme, groups = shifts(air_shifting=2.0)
    (g, _, eq), = found(groups, FickianShifting)
    assert g == len(groups) - 2 and len(groups[g].equations) == 1
    assert groups[g].real is False
    assert eq.dest == 'air' and eq.A == 2.0
    assert sorted(eq.sources) == sorted(['water', 'inlet', 'air',
                                         'air_inlet', 'wall'])
    (g, k, eq), = found(groups, ShiftedContinuity)
    assert g == len(groups) - 1
    assert eq.dest == 'air' and eq.sources == ['air']
    xsph = [j for j, e in enumerate(groups[g].equations)
            if isinstance(e, XSPHCorrection) and e.dest == 'air']
    assert xsph and xsph[0] < k
    for name in ('air', 'air_inlet'):
        assert set(SHIFT_PROPS) <= set(scheme.required_properties(name))
    for name in ('water', 'inlet', 'wall'):
        assert not set(SHIFT_PROPS) & set(scheme.required_properties(name))
    from sphreaer_pysph.errors import InputError
    with pytest.raises(InputError, match='air_shifting'):
        shifts(air_shifting=-1.0)


def test_do_advection(state):
    """DOAdvection (dest water, sources [water]): zeroes aC, adds eq. (16)'s
    exchange part."""
    arrays = make_arrays(state)
    arrays['water'].aC[:] = 123.0
    evaluate(arrays, [DOAdvection(dest='water', sources=['water'])])
    ref = ref_do_advection(state)
    assert np.max(np.abs(ref)) > 0.0
    assert_close(get(arrays['water'], 'aC'), ref, 'aC (advection)')


def test_do_diffusion(state):
    """DODiffusion with nu_t_coeff > 0 (D varies with h c): aC (zeroed here)
    and dt_visc = 8 D/h."""
    D_mol, nu_t_coeff = 2.0e-9, 0.1/8.0
    arrays = make_arrays(state)
    arrays['water'].aC[:] = 0.0
    arrays['water'].dt_visc[:] = -1.0
    evaluate(arrays, [DODiffusion(dest='water', sources=['water'],
                                  D_mol=D_mol, nu_t_coeff=nu_t_coeff)])
    aC, dt_visc = ref_do_diffusion(state, D_mol, nu_t_coeff)
    D = ref_diffusivity(state['water'], D_mol, nu_t_coeff)
    assert np.ptp(D)/np.mean(D) > 0.01
    assert_close(get(arrays['water'], 'aC'), aC, 'aC (diffusion)')
    assert_close(get(arrays['water'], 'dt_visc'), dt_visc, 'dt_visc')
    # the pairs exchange equal and opposite DO content
    w = state['water']
    assert abs(np.sum(w['m']/w['rho']*aC)) < 1e-10*np.sum(
        w['m']/w['rho']*np.abs(aC))


def test_neighbour_count_and_interfacial_source(state):
    """FluidNeighbourCount (sources water, air) + InterfacialSource (sources
    air): n_fluid, n_air, aC += K A_t (Cs - C), dt_visc = max(dt_visc,
    h K A_t)."""
    dp, Cs, theta, sigma_t, alpha, nu_w = DP, 10.48, 0.2, 1.3, 0.1, 1.0e-6
    arrays = make_arrays(state)
    nw = len(state['water']['x'])
    rng = np.random.RandomState(7)
    aC0 = rng.uniform(-1.0, 1.0, nw)
    dt_visc0 = rng.uniform(0.0, 0.15, nw)
    w = arrays['water']
    w.aC[:] = aC0
    w.dt_visc[:] = dt_visc0
    w.n_air[:] = 99.0
    w.n_fluid[:] = 99.0
    evaluate(arrays, [
        FluidNeighbourCount(dest='water', sources=['water', 'air']),
        InterfacialSource(dest='water', sources=['air'], dp=dp, Cs=Cs,
                          theta=theta, sigma_t=sigma_t, alpha=alpha,
                          nu_w=nu_w),
    ])
    S, hKAt, n_air, n_fluid = ref_source(state, dp, Cs, theta, sigma_t,
                                         alpha, nu_w)
    assert np.all(get(w, 'n_air') == n_air)
    assert np.all(get(w, 'n_fluid') == n_fluid)
    assert_close(get(w, 'aC') - aC0, S, 'aC (source)')
    # the source's own rate, for the DO budget, is the same S (0 without air)
    assert_close(get(w, 'S_C'), S, 'S_C')
    assert_close(get(w, 'dt_visc'), np.where(n_air > 0,
                                              np.maximum(dt_visc0, hKAt),
                                              dt_visc0), 'dt_visc')
    # the cases the brief asks for are really there
    K, Re, bracket = ref_reaeration_K(state, theta, sigma_t, alpha, nu_w)
    no_air = n_air == 0
    assert np.any(no_air) and np.all(get(w, 'aC')[no_air] == aC0[no_air])
    assert 0.0 < Re[SLOW_WATER] < 0.035 and bracket[SLOW_WATER] < 0.0
    assert get(w, 'aC')[SLOW_WATER] == aC0[SLOW_WATER]
    assert Re[REST_WATER] == 0.0
    assert get(w, 'aC')[REST_WATER] == aC0[REST_WATER]
    active = (n_air > 0) & (K > 0)
    assert np.sum(active) >= 5
    assert np.all(S[active] > 0.0)
    # dt_visc: both branches of the max occur
    assert np.any(hKAt[active] > dt_visc0[active])
    assert np.any(hKAt[active] < dt_visc0[active])


def test_do_tracers(state):
    """DOTracers against NumPy: each tracer's column of aC_t is eq. (16)'s
    exchange part, eq. (15) and eqs. (17)-(20) at the tracer's theta, all
    on that column's own C (tests/test_tracers.py checks the class against
    the DO equations to the bit; here every column has a C and a theta of
    its own, and sigma_t != 1, so that a mixed column or a lost factor
    shows). It reads the counts of FluidNeighbourCount (N_all) and
    InterfacialSource (N_a), as in the scheme; the tracers leave C alone."""
    thetas = [0.6691, 0.2, 0.0]
    n = len(thetas)
    dp, Cs, sigma_t, alpha, nu_w = DP, 10.48, 1.3, 0.1, 1.0e-6
    D_mol, nu_t_coeff = 2.0e-9, 0.0125
    arrays = make_arrays(state)
    w = arrays['water']
    nw = len(state['water']['x'])
    rng = np.random.RandomState(11)
    C_t = rng.uniform(0.5, 9.5, (nw, n))
    w.add_property('C_t', stride=n)
    w.add_property('aC_t', stride=n)
    w.add_constant('theta_t', thetas)
    w.C_t[:] = C_t.ravel()
    w.aC_t[:] = 99.0         # garbage that initialize must clear
    evaluate(arrays, [
        FluidNeighbourCount(dest='water', sources=['water', 'air']),
        InterfacialSource(dest='water', sources=['air'], dp=dp, Cs=Cs,
                          theta=thetas[0], sigma_t=sigma_t, alpha=alpha,
                          nu_w=nu_w),
        DOTracers(dest='water', sources=['water'], n_tracers=n, dp=dp, Cs=Cs,
                  sigma_t=sigma_t, alpha=alpha, nu_w=nu_w, D_mol=D_mol,
                  nu_t_coeff=nu_t_coeff)])
    got = get(w, 'aC_t').reshape(nw, n)
    for k, theta in enumerate(thetas):
        st = dict(state)
        st['water'] = dict(state['water'], C=C_t[:, k])
        S = ref_source(st, dp, Cs, theta, sigma_t, alpha, nu_w)[0]
        diffusion = ref_do_diffusion(st, D_mol, nu_t_coeff)[0]
        expected = ref_do_advection(st) + diffusion + S
        assert_close(got[:, k], expected, 'aC_t, tracer %d' % k)
        # each term matters in this column (none vanishes by the scene)
        assert np.abs(diffusion).max() > 0
        assert (np.abs(S).max() > 0) == (theta > 0)
    assert np.all(get(w, 'C') == state['water']['C'])


def ref_fluid_acceleration(st, name, scheme):
    """(au, av) of a fluid from the scheme's terms: gravity, the two-phase
    pressure gradient and the viscosity from every array, the air's
    cohesion; with the pressure's and the viscosity's x parts apart."""
    pu, pv = ref_pressure_two_phase(st, name, ALL)
    vu, vv = ref_viscosity(st, name, ALL, scheme.alpha, scheme.beta)
    au, av = scheme.gx + pu + vu, scheme.gy + pv + vv
    if name == 'air':
        cu, cv = ref_cohesion(st, 'air', ['air'], scheme.cohesion)
        au, av = au + cu, av + cv
    return (au, av), pu, vu


def _scheme_arrays(state, scheme):
    arrays = make_arrays(state)
    scheme.setup_properties(list(arrays.values()))
    # setup_properties keeps the values already there
    assert np.all(arrays['water'].C == state['water']['C'])
    return arrays


def _eos_state(state):
    """The state after the scheme's EOS group (p, c from eq. 10; the wall's
    density clamped)."""
    st = {n: dict(d) for n, d in state.items()}
    for name, rho0, gamma, clamp in (('water', RHO_W, GAMMA_W, False),
                                     ('air', RHO_A, GAMMA_A, False),
                                     ('wall', RHO_W, GAMMA_W, True)):
        st[name]['rho'], st[name]['p'], st[name]['cs'] = ref_tait(
            state[name]['rho'], rho0, gamma, clamp)
    return st


def test_whole_scheme(state):
    """The scheme's full equation list compiles and runs; au of the water
    (and of the air) is the sum of the separately computed terms."""
    scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                              dim=2, dp=DP)
    assert scheme.B == pytest.approx(B) and \
        scheme.background_pressure == pytest.approx(P_B)
    arrays = _scheme_arrays(state, scheme)
    evaluate(arrays, scheme.get_equations())
    st = _eos_state(state)

    for name in FLUIDS:
        pa = arrays[name]
        (au, av), pu, vu = ref_fluid_acceleration(st, name, scheme)
        assert np.max(np.abs(vu)) > 1e-3*np.max(np.abs(pu))
        assert_close(get(pa, 'au'), au, name + ' au')
        assert_close(get(pa, 'av'), av, name + ' av')
        assert_close(get(pa, 'p'), st[name]['p'], name + ' p')
        assert_close(get(pa, 'arho'), ref_continuity(st, name, ALL),
                     name + ' arho')
        ax, ay = ref_xsph(st, name, [name], scheme.xsph_eps)
        assert_close(get(pa, 'ax'), ax, name + ' ax')
        assert_close(get(pa, 'ay'), ay, name + ' ay')
        assert_close(get(pa, 'dt_cfl'), ref_dt_cfl(st, name, ALL),
                     name + ' dt_cfl')
        assert_close(get(pa, 'dt_force'), au**2 + av**2, name + ' dt_force')
    assert_close(get(arrays['wall'], 'arho'),
                 ref_continuity(st, 'wall', FLUIDS), 'wall arho')
    assert_close(get(arrays['wall'], 'rho'), st['wall']['rho'], 'wall rho')

    # DO: advection + diffusion + source
    nu_t_coeff = scheme.alpha/(8.0*scheme.sigma_t)
    diff, dt_diff = ref_do_diffusion(st, scheme.D_mol, nu_t_coeff)
    S, hKAt, n_air, _ = ref_source(st, DP, scheme.Cs, scheme.theta,
                                   scheme.sigma_t, scheme.alpha,
                                   scheme.nu_water)
    assert_close(get(arrays['water'], 'aC'),
                 ref_do_advection(st) + diff + S, 'water aC')
    assert_close(get(arrays['water'], 'dt_visc'),
                 np.where(n_air > 0, np.maximum(dt_diff, hKAt), dt_diff),
                 'water dt_visc')


def test_whole_scheme_with_walls_from_the_fluid(state):
    """--wall-pressure fluid: the walls carry no continuity density (no
    arho, rho0, verlet_step), their p, rho and c are extrapolated after the
    fluids' EOS, and the fluids' forces use those values."""
    scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                              dim=2, dp=DP, wall_pressure='fluid')
    arrays = _scheme_arrays(state, scheme)
    wall = arrays['wall']
    assert set(FLUID_WALL_PROPS) <= set(wall.properties)
    for prop in ('arho', 'rho0', 'verlet_step'):
        assert prop not in wall.properties
    evaluate(arrays, scheme.get_equations())
    st = _eos_state(state)
    st['wall']['rho'], st['wall']['p'], st['wall']['cs'], _ = \
        ref_wall_from_fluid(st, scheme.gx, scheme.gy)
    assert_close(get(wall, 'p'), st['wall']['p'], 'wall p')
    for name in FLUIDS:
        (au, av), _, _ = ref_fluid_acceleration(st, name, scheme)
        assert_close(get(arrays[name], 'au'), au, name + ' au')
        assert_close(get(arrays[name], 'av'), av, name + ' av')
        assert_close(get(arrays[name], 'arho'), ref_continuity(st, name, ALL),
                     name + ' arho')
    scheme.configure_solver()
    assert 'wall' not in scheme.solver.integrator.steppers


@pytest.mark.parametrize('alpha_air, cohesion', [
    (None, None), (0.5, None), (None, 'symmetric'), (None, 'paper')])
def test_momentum_conserved_between_the_phases(state, alpha_air, cohesion):
    """Without walls and without the paper's cohesion (which pulls the air
    on the air only, and is exactly antisymmetric only between equal
    densities), or with the symmetric cohesion (stop 47), the internal
    forces of the water and the air sum to zero: sum m a = M g to
    round-off, with one alpha for both phases and with the air's own
    (`--alpha-air`: a water-air pair is then damped with the mean of the
    two alphas from both sides; with each side's own the sum is off by the
    difference)."""
    scheme = ReaerationScheme(water='water', air='air', solids=[], dim=2,
                              dp=DP, alpha_air=alpha_air,
                              **(dict(alpha_c=0.0) if cohesion is None else
                                 dict(cohesion_form=cohesion)))
    arrays = _scheme_arrays(state, scheme)
    evaluate(arrays, scheme.get_equations())
    force = np.zeros(2)
    scale = 0.0
    for name in FLUIDS:
        pa = arrays[name]
        m, au, av = get(pa, 'm'), get(pa, 'au'), get(pa, 'av') - scheme.gy
        force += [np.sum(m*au), np.sum(m*av)]
        scale += np.sum(m*np.hypot(au, av))
    assert scale > 0.0
    if cohesion == 'paper':
        # the paper's form does not keep it (the check can tell: measured
        # 3.5e-4 of sum m |a| on this state)
        assert np.abs(force).max() > 1e-9*scale, force/scale
    else:
        assert np.all(np.abs(force) <= 1e-12*scale), force/scale


def test_frozen_scheme_does_not_accumulate_aC(state):
    """With hydrodynamics off (DO on a frozen flow) the scheme's aC must be
    the rate of the current state, also at the second evaluation: nothing
    may accumulate from the previous step."""
    scheme = ReaerationScheme(water='water', air='air', solids=['wall'],
                              dim=2, dp=DP, hydrodynamics=False)
    arrays = _scheme_arrays(state, scheme)
    st = _eos_state(state)
    nu_t_coeff = scheme.alpha/(8.0*scheme.sigma_t)
    diff, _ = ref_do_diffusion(st, scheme.D_mol, nu_t_coeff)
    S, _, _, _ = ref_source(st, DP, scheme.Cs, scheme.theta, scheme.sigma_t,
                            scheme.alpha, scheme.nu_water)
    ev = evaluate(arrays, scheme.get_equations())
    assert_close(get(arrays['water'], 'aC'), diff + S, 'water aC (frozen)')
    ev.evaluate(t=0.0, dt=1e-5)   # the same state again
    assert_close(get(arrays['water'], 'aC'), diff + S,
                 'water aC (frozen), 2nd evaluation of the same state')
