"""The two-phase reaeration model of Wan et al. (2017) as a PySPH Scheme."""
from pysph.sph.equation import Group
from pysph.sph.scheme import Scheme, add_bool_argument

from .boundaries import (WallDensityRelaxation, WallPressureFromFluid,
                         WallStep, WallTaitEOS)
from .errors import InputError
from .eos import TaitEOSBackground
from .inflow import BufferStep
from .integrator import FluidDOStep, FluidStep, FrozenDOStep, VerletIntegrator
from .momentum import (BodyForce, Cohesion, CohesionSymmetric,
                       ContinuityEquation,
                       DensityDiffusion, FickianShifting,
                       MonaghanArtificialViscosity,
                       PressureGradientSinglePhase,
                       PressureGradientTwoPhase, ShiftedContinuity,
                       XSPHCorrection)
from .oxygen import (DOAdvection, DODiffusion, DOTracers,
                     FluidNeighbourCount, InterfacialSource)
from .timestep import TimeStepCriteria

WATER_CONTINUITY = ('all', 'water-walls')
WALL_PRESSURES = ('dynamic', 'fluid')
PRESSURE_FORMS = {'two-phase': PressureGradientTwoPhase,
                  'single-phase': PressureGradientSinglePhase}
#: the cohesion of eq. (12): the paper's m_j/rho_j form, or the symmetric
#: one that keeps the air's momentum (docs/theory.md, reading 2)
COHESION_FORMS = {'paper': Cohesion, 'symmetric': CohesionSymmetric}

HYDRO_PROPS = ['x', 'y', 'z', 'u', 'v', 'w', 'm', 'h', 'rho', 'p', 'cs',
               'au', 'av', 'aw', 'arho', 'ax', 'ay', 'az', 'u0', 'v0', 'w0',
               'rho0', 'verlet_step', 'dt_cfl', 'dt_force', 'gid', 'pid',
               'tag']
WALL_PROPS = ['x', 'y', 'z', 'u', 'v', 'w', 'm', 'h', 'rho', 'rho0', 'p',
              'cs', 'arho', 'verlet_step', 'gid', 'pid', 'tag']
# Walls extrapolated from the fluid: no density history, the kernel sum.
FLUID_WALL_PROPS = ['x', 'y', 'z', 'u', 'v', 'w', 'm', 'h', 'rho', 'p',
                    'cs', 'wij', 'gid', 'pid', 'tag']
DO_PROPS = ['C', 'aC', 'S_C', 'n_fluid', 'n_air', 'dt_visc']
# The DO at the tracers' thetas and its rates (oxygen.DOTracers), strided:
# one column per theta, with tracer_thetas only.
TRACER_PROPS = ['C_t', 'aC_t']
#: at most this many tracers (each costs about what C's rates cost)
MAX_TRACERS = 8
# The air's shift velocity and the density rate of its own part
# (momentum.FickianShifting), on the air's arrays with air_shifting only.
SHIFT_PROPS = ['ushift', 'vshift', 'wshift', 'arho_shift']
OUTPUT_PROPS = ['x', 'y', 'u', 'v', 'rho', 'p', 'm', 'h', 'pid', 'gid', 'tag']
# The Verlet history and the rates of the last evaluation, which the next
# step uses: with them any output file restarts the run exactly
# (``--restart-file``). Rates re-evaluated on restart would see the tools'
# changes made after that evaluation (an outlet's density reset and buffer
# velocity) and drift from the straight run (tests/test_scenes.py).
RESTART_PROPS = ['u0', 'v0', 'rho0', 'verlet_step', 'au', 'av', 'ax', 'ay',
                 'arho', 'aC', 'S_C', 'dt_cfl', 'dt_force']


#: The scheme's parameters that the command line sets, each by its name
#: with dashes (``xsph_eps``: ``--xsph-eps``; ``cfl`` is PySPH's own
#: ``--cfl``).
OPTION_NAMES = ('alpha', 'alpha_air', 'beta', 'xsph_eps', 'c0_water',
                'c0_air', 'p_b', 'alpha_c', 'cohesion_form',
                'pressure_form', 'water_continuity', 'wall_pressure',
                'wall_relaxation', 'density_diffusion', 'air_shifting',
                'air_phase', 'oxygen', 'hydrodynamics',
                'turbulent_diffusion', 'D_mol', 'Cs', 'theta', 'sigma_K',
                'tracer_thetas')


def option_name(name):
    """The parameter ``name`` as an error names it: with its flag where
    the command line sets it (the scheme is built from Python and from the
    command line, and each reader knows one of the two names)."""
    if name in OPTION_NAMES or name == 'cfl':
        return '%s (--%s)' % (name, name.replace('_', '-'))
    return name


#: The scheme's float options for terms that the paper does not have, each
#: off (None) by default: (name, what it sets).
NOT_IN_THE_PAPER = (
    ('wall_relaxation', "Relax the dynamic walls' density towards the one "
     "extrapolated from the fluid over this time (s), bounding their "
     "ratchet"),
    ('density_diffusion', 'The delta of a delta-SPH density diffusion '
     'within each phase (Molteni & Colagrossi 2009, hydrostatic part taken '
     'out)'),
    ('air_shifting', 'The A of a particle shifting of the air (Lind et al. '
     '2012, coefficient A h |u| of Skillen et al. 2013)'),
)


def pair_alpha(alpha, alpha_air, dest_phase, source_phase):
    """The alpha of eq. (7) on a particle of ``dest_phase`` ('water' or
    'air') from one of ``source_phase`` ('water', 'air' or 'walls'), with
    the air's own alpha ``alpha_air`` (None: ``alpha``). Within a phase and
    against the walls each phase has its own; a water-air pair is damped
    with the mean of the two from both sides, so that its two forces stay
    equal and opposite (momentum conserved between the phases)."""
    if alpha_air is None or alpha_air == alpha:
        return alpha
    if source_phase in ('water', 'air') and source_phase != dest_phase:
        return 0.5*(alpha + alpha_air)
    return alpha_air if dest_phase == 'air' else alpha


class ReaerationScheme(Scheme):
    r"""Weakly compressible two-phase SPH with dissolved oxygen.

    Builds the equations of Wan et al. (2017) for the arrays of each role:
    ``water``, ``air`` (``None`` for water alone) and ``solids`` (dynamic
    wall particles), and only those that the switches call for:

    * ``hydrodynamics``: EOS (10), continuity (4), momentum (5)/(12) with
      artificial viscosity (7)-(8), cohesion (12), XSPH (9), gravity, and
      the time-step criteria (21)-(22). Off, the flow is frozen: no particle
      moves and only the DO evolves.
    * ``air_phase``: the air array and its equations.
    * ``oxygen``: DO convection (16), diffusion (15) and the interfacial
      source (17)-(20); the water gets the property ``C`` (mg/L).

    All pairwise terms of a step are in one group, so PySPH visits each
    (destination, source) neighbour list once per step; the EOS group before
    it has no neighbour loop.
    """

    def __init__(self, water, air, solids, dim, dp, water_buffers=(),
                 air_buffers=(), hdx=1.225,
                 rho0_water=1000.0, rho0_air=1.09, c0_water=35.0,
                 c0_air=None, gamma_water=7.0, gamma_air=1.4, p_b=None,
                 alpha_c=None, cohesion_form='paper', alpha=0.1,
                 alpha_air=None, beta=0.0, xsph_eps=0.3,
                 gx=0.0, gy=-9.8, gz=0.0, pressure_form='two-phase',
                 water_continuity='all', wall_pressure='dynamic',
                 wall_relaxation=None, density_diffusion=None,
                 air_shifting=None,
                 air_phase=True, oxygen=True, hydrodynamics=True,
                 D_mol=2.0e-9, Cs=10.48, theta=0.2, sigma_t=1.0,
                 sigma_K=None, tracer_thetas=(),
                 nu_water=1.0e-6, turbulent_diffusion=True, cfl=0.2):
        r"""
        Parameters
        ----------
        water, air : str
            names of the water and air particle arrays (``air=None``: none)
        solids : list of str
            names of the wall particle arrays
        water_buffers, air_buffers : list of str
            names of the open-boundary buffers of each phase (inflow and
            outflow, ``inflow.FlowBoundaries``): particles moving at a
            prescribed velocity (``inflow.BufferStep``) with a frozen
            density, sources of the equations like the phase they belong to,
            so that the fluid beside an open boundary has full support
        dim : int
            dimension (the paper's model is 2-D)
        dp : float
            initial particle spacing (m)
        hdx : float
            h/dp (1.225 in the paper's Tables 1 and 3)
        rho0_water, rho0_air : float
            reference densities (kg/m^3)
        c0_water : float
            water's reference sound speed (m/s), eq. (11)
        c0_air : float or None
            air's sound speed; None is the paper's B_air = B_water
        gamma_water, gamma_air : float
            exponents of eq. (10)
        p_b : float or None
            background pressure (Pa); None: 0.02 B_air with air (0.02 B
            for the paper's B_air = B_water), 0 without
        alpha_c : float or None
            cohesion coefficient of eq. (10)/(12); None: alpha_c rho0_air^2
            = p_b / 2
        cohesion_form : str
            'paper' (eq. 12's m_j/rho_j form, :class:`momentum.Cohesion`)
            or 'symmetric' (:class:`momentum.CohesionSymmetric`, which
            keeps the air's momentum; not the paper's)
        alpha, beta : float
            artificial viscosity of eq. (7)
        alpha_air : float or None
            the alpha of eq. (7) for the air as the destination; None: alpha.
            (The paper gives one alpha, in 0.01..0.1; the paper's stiff air
            needs more damping than the water: docs/theory.md, reading 5.)
        xsph_eps : float
            epsilon of eq. (9)
        gx, gy, gz : float
            gravity (m/s^2)
        pressure_form : str
            'two-phase' (Colagrossi & Landrini) or 'single-phase' (as printed)
        water_continuity : str
            sources of the water's continuity equation (4): 'all' (every
            neighbour, as printed and in Colagrossi & Landrini) or
            'water-walls' (the water's own phase and the walls). With
            'all' the water's density follows the air's velocity, which
            couples the phases at the speed c_w sqrt(rho_w/rho_a) (= 30
            c_w): a softer air than the paper's (c_air = 13.5 c_w) is then
            unstable at its own CFL step (docs/theory.md, reading 19).
            'water-walls' removes that coupling so that the air's sound
            speed can be lowered.
        wall_pressure : str
            the walls' pressure: 'dynamic' (the paper's dynamic boundary
            particles: continuity density, water's EOS, kept at or above
            rho0) or 'fluid' (extrapolated from the fluids at each
            evaluation, Adami et al. 2012; no density history, so no
            ratchet: docs/scenes.md, Walls)
        wall_relaxation : float or None
            relaxation time (s) of the dynamic walls' density towards the
            one extrapolated from the fluid (WallDensityRelaxation; not in
            the paper); None: none, the paper's walls
        density_diffusion : float or None
            the delta of a delta-SPH density diffusion within each phase
            (momentum.DensityDiffusion, Molteni & Colagrossi 2009 with
            Fourtakas et al.'s hydrostatic part; not in the paper);
            None or 0: none, the paper's continuity
        air_shifting : float or None
            the A of a particle shifting of the air
            (momentum.FickianShifting, Lind et al. 2012 with Skillen et
            al.'s 2013 coefficient A h |u|; not in the paper); None or 0:
            none, the paper's air
        air_phase, oxygen, hydrodynamics : bool
            physics switches
        D_mol : float
            molecular diffusivity of O2 in water (m^2/s), eq. (14)
        Cs : float
            saturation DO (mg/L)
        theta, sigma_t : float
            coefficients of eqs. (20) and (14)
        sigma_K : float or None
            the sigma_t of eq. (20) if it is not that of eq. (14) (None): the
            paper calls it "a constant value"; in Banerjee's relation it is
            the molecular Schmidt number (docs/theory.md, reading 12)
        tracer_thetas : sequence of float
            thetas of eq. (20) at which the DO is also carried, as passive
            tracers on the same flow (``oxygen.DOTracers``; not in the
            paper): the DO of runs at these thetas from one run; () none
        nu_water : float
            kinematic viscosity of water (m^2/s), in Re of eq. (20)
        turbulent_diffusion : bool
            add nu_t = alpha h c / 8 to D (eq. 14)
        cfl : float
            C_CFL of eq. (23)
        """
        self.water = water
        self.air = air
        self.water_buffers = list(water_buffers)
        self.air_buffers = list(air_buffers)
        self.dp = dp
        self.hdx = hdx
        self.rho0_water = rho0_water
        self.rho0_air = rho0_air
        self.c0_water = c0_water
        self.c0_air = c0_air
        self.gamma_water = gamma_water
        self.gamma_air = gamma_air
        self.p_b = p_b
        self.alpha_c = alpha_c
        self.cohesion_form = cohesion_form
        self.alpha = alpha
        self.alpha_air = alpha_air
        self.beta = beta
        self.xsph_eps = xsph_eps
        self.gx = gx
        self.gy = gy
        self.gz = gz
        self.pressure_form = pressure_form
        self.water_continuity = water_continuity
        self.wall_pressure = wall_pressure
        self.wall_relaxation = wall_relaxation
        self.density_diffusion = density_diffusion
        self.air_shifting = air_shifting
        self.air_phase = air_phase
        self.oxygen = oxygen
        self.hydrodynamics = hydrodynamics
        self.D_mol = D_mol
        self.Cs = Cs
        self.theta = theta
        self.sigma_t = sigma_t
        self.sigma_K = sigma_K
        self.tracer_thetas = tracer_thetas
        self.nu_water = nu_water
        self.turbulent_diffusion = turbulent_diffusion
        self.cfl = cfl
        self.dim = dim
        # Scheme.__init__ sets fluids, solids and dim, then calls
        # attributes_changed(), which validates and derives the constants.
        super(ReaerationScheme, self).__init__(
            fluids=[water] + ([air] if self.air_phase else []),
            solids=list(solids), dim=dim
        )

    # -- derived constants -------------------------------------------------
    def attributes_changed(self):
        self.validate()
        self.air_phase = bool(self.air_phase and self.air)
        self.fluids = [self.water] + ([self.air] if self.air_phase else [])
        # The arrays that carry each phase: the phase and its buffers.
        self.waters = [self.water] + self.water_buffers
        self.airs = [self.air] + self.air_buffers if self.air_phase else []
        self.buffers = self.water_buffers + (
            self.air_buffers if self.air_phase else [])
        self.h0 = self.hdx*self.dp
        self.B = self.rho0_water*self.c0_water**2/self.gamma_water
        if self.c0_air is None:
            self.B_air = self.B
        else:
            self.B_air = self.rho0_air*self.c0_air**2/self.gamma_air
        self.c_air = (self.gamma_air*self.B_air/self.rho0_air)**0.5
        # A background pressure needs the air to hold it: on a free surface
        # without air it would push the surface particles out. It scales
        # with the air's B (= B_water in the paper): p_b/rho_air above
        # c_air^2 makes the air unstable (docs/theory.md).
        default_p_b = 0.02*self.B_air if self.air_phase else 0.0
        self.background_pressure = (
            default_p_b if self.p_b is None else self.p_b
        )
        p_air_max = self.rho0_air*self.c_air**2
        if self.air_phase and self.background_pressure > p_air_max:
            raise InputError(
                '%s = %g Pa is above rho0_air c_air^2 = %g Pa, which the '
                'air cannot hold (docs/theory.md, reading 3: it blew up in '
                'a few steps); lower p_b or raise c0_air'
                % (option_name('p_b'), self.background_pressure,
                   p_air_max))
        self.schmidt_K = self.sigma_t if self.sigma_K is None \
            else self.sigma_K
        # Needs the time step: checked here, after the constants. The
        # Verlet step's leapfrog of the relaxation's decay term is unstable
        # above dt/tau of about 0.1-0.15 even with its Euler step every 40
        # steps (a NumPy model of the recurrence: it decays at 0.1, grows
        # at 0.15); a margin of 2.
        if self.wall_relaxation is not None and self.hydrodynamics and \
                self.wall_relaxation < 20.0*self.get_timestep():
            raise InputError(
                '%s = %g s is under 20 time steps (dt = %.3g s at rest): '
                'the relaxation would be unstable'
                % (option_name('wall_relaxation'), self.wall_relaxation,
                   self.get_timestep()))
        self.cohesion = (
            0.5*self.background_pressure/self.rho0_air**2
            if self.alpha_c is None else self.alpha_c
        )

    def validate(self):
        """Raise InputError (a ValueError), naming the parameter and its
        flag, for a value that cannot give a meaningful run (before
        anything is compiled)."""
        inf = float('inf')
        positive = ['dp', 'hdx', 'rho0_water', 'rho0_air', 'c0_water',
                    'gamma_water', 'gamma_air', 'cfl', 'sigma_t']
        non_negative = ['alpha', 'beta', 'xsph_eps', 'D_mol', 'Cs', 'theta',
                        'nu_water']
        # the comparisons refuse NaN too; inf passes "> 0" but is no value
        for name in positive + ['c0_air', 'sigma_K']:
            value = getattr(self, name)
            if (value is not None or name in positive) and \
                    not 0 < value < inf:
                raise InputError('%s must be > 0 and finite, got %r'
                                 % (option_name(name), value))
        for name in non_negative + ['p_b', 'alpha_c', 'alpha_air',
                                    'density_diffusion', 'air_shifting']:
            value = getattr(self, name)
            if (value is not None or name in non_negative) and \
                    not 0 <= value < inf:
                raise InputError('%s must be >= 0 and finite, got %r'
                                 % (option_name(name), value))
        if self.cfl > 1:
            raise InputError('%s must be <= 1 (eqs. 21-23: a step no '
                             'longer than the time a signal takes across '
                             'h; the paper uses 0.2), got %r'
                             % (option_name('cfl'), self.cfl))
        if self.xsph_eps > 1:
            raise InputError('%s must be <= 1 (eq. 9: a particle moves '
                             'with its velocity corrected by at most its '
                             "neighbours' mean difference), got %r"
                             % (option_name('xsph_eps'), self.xsph_eps))
        if self.water_continuity not in WATER_CONTINUITY:
            raise InputError('%s must be one of %s, got %r' % (
                option_name('water_continuity'), WATER_CONTINUITY,
                self.water_continuity))
        if self.wall_pressure not in WALL_PRESSURES:
            raise InputError('%s must be one of %s, got %r' % (
                option_name('wall_pressure'), WALL_PRESSURES,
                self.wall_pressure))
        if self.wall_relaxation is not None:
            if not 0 < self.wall_relaxation < inf:
                raise InputError('%s must be > 0 and finite (s), got %r'
                                 % (option_name('wall_relaxation'),
                                    self.wall_relaxation))
            if self.wall_pressure != 'dynamic':
                raise InputError('%s relaxes the continuity density of '
                                 "%s 'dynamic'; walls extrapolated from the "
                                 'fluid have none'
                                 % (option_name('wall_relaxation'),
                                    option_name('wall_pressure')))
        if self.cohesion_form not in COHESION_FORMS:
            raise InputError('%s must be one of %s, got %r' % (
                option_name('cohesion_form'), sorted(COHESION_FORMS),
                self.cohesion_form))
        if self.pressure_form not in PRESSURE_FORMS:
            raise InputError('%s must be one of %s, got %r' % (
                option_name('pressure_form'), sorted(PRESSURE_FORMS),
                self.pressure_form))
        if self.dim != 2:
            raise InputError('the model is 2-D (dim=2), got dim=%r' % self.dim)
        if not (self.hydrodynamics or self.oxygen):
            raise InputError('nothing to simulate: hydrodynamics and oxygen '
                             'are both off')
        self._validate_tracers()

    def _validate_tracers(self):
        thetas = self.tracer_thetas
        name = option_name('tracer_thetas')
        if thetas is None:
            thetas = ()
        try:
            thetas = tuple(float(t) for t in thetas)
        except (TypeError, ValueError):
            raise InputError('%s must be numbers, got %r'
                             % (name, self.tracer_thetas))
        self.tracer_thetas = thetas
        if not thetas:
            return
        if not all(t >= 0 and t < float('inf') for t in thetas):
            raise InputError('%s must be finite and >= 0, got %r'
                             % (name, thetas))
        if len(thetas) > MAX_TRACERS:
            raise InputError('at most %d %s, got %d'
                             % (MAX_TRACERS, name, len(thetas)))
        if len(set(thetas)) < len(thetas):
            raise InputError('%s must differ from each other (a repeat is '
                             'the same DO twice), got %r' % (name, thetas))
        if not (self.oxygen and self.hydrodynamics and self.air_phase
                and self.air):
            raise InputError(
                '%s carry the DO at other thetas beside C: they need the '
                'oxygen, the moving flow (hydrodynamics) and the air phase, '
                'whose interface is the only place theta acts' % name)

    # -- options ----------------------------------------------------------
    def add_user_options(self, group):
        group.add_argument('--alpha', type=float, default=None,
                           help='Artificial viscosity alpha, eq. (7).')
        group.add_argument('--alpha-air', dest='alpha_air', type=float,
                           default=None,
                           help='The alpha of eq. (7) for the air (default: '
                           'alpha).')
        group.add_argument('--beta', type=float, default=None,
                           help='Artificial viscosity beta, eq. (7).')
        group.add_argument('--xsph-eps', dest='xsph_eps', type=float,
                           default=None, help='XSPH epsilon, eq. (9).')
        group.add_argument('--c0-water', dest='c0_water', type=float,
                           default=None,
                           help="Water's sound speed (m/s), eq. (11).")
        group.add_argument('--c0-air', dest='c0_air', type=float,
                           default=None,
                           help="Air's sound speed (m/s); default: the "
                           "paper's B_air = B_water.")
        group.add_argument('--p-b', dest='p_b', type=float, default=None,
                           help='Background pressure (Pa); default 0.02 '
                           'B_air.')
        group.add_argument('--alpha-c', dest='alpha_c', type=float,
                           default=None,
                           help='Cohesion coefficient of the air, eq. (12).')
        group.add_argument('--cohesion-form', dest='cohesion_form',
                           choices=sorted(COHESION_FORMS), default=None,
                           help="The air's cohesion: 'paper' (eq. 12's "
                           "m_j/rho_j form) or 'symmetric' (Nugent & Posch's "
                           "2 alpha_c sum m_j grad W, which keeps the air's "
                           "momentum; not in the paper). Default: paper.")
        group.add_argument('--pressure-form', dest='pressure_form',
                           choices=sorted(PRESSURE_FORMS), default=None,
                           help='Pressure gradient across the interface.')
        group.add_argument('--water-continuity', dest='water_continuity',
                           choices=WATER_CONTINUITY, default=None,
                           help="Sources of the water's continuity equation.")
        group.add_argument('--wall-pressure', dest='wall_pressure',
                           choices=WALL_PRESSURES, default=None,
                           help="The walls' pressure: 'dynamic' from their "
                           "continuity density (the paper's), 'fluid' "
                           "extrapolated from the fluids (Adami et al. "
                           "2012).")
        for name, what in NOT_IN_THE_PAPER:
            group.add_argument('--' + name.replace('_', '-'), dest=name,
                               type=float, default=None,
                               help=what + '; not in the paper, default: '
                               'none.')
        add_bool_argument(group, 'air-phase', dest='air_phase', default=None,
                          help='Simulate the air phase.')
        add_bool_argument(group, 'oxygen', dest='oxygen', default=None,
                          help='Simulate dissolved oxygen.')
        add_bool_argument(group, 'hydrodynamics', dest='hydrodynamics',
                          default=None,
                          help='Move the particles (off: frozen flow).')
        add_bool_argument(group, 'turbulent-diffusion',
                          dest='turbulent_diffusion', default=None,
                          help='Add nu_t = alpha h c/8 to the DO diffusivity.')
        group.add_argument('--D-mol', dest='D_mol', type=float, default=None,
                           help='Molecular diffusivity of O2 (m^2/s).')
        group.add_argument('--Cs', dest='Cs', type=float, default=None,
                           help='Saturation DO concentration (mg/L).')
        group.add_argument('--theta', type=float, default=None,
                           help='Coefficient theta of eq. (20).')
        group.add_argument('--tracer-thetas', dest='tracer_thetas',
                           type=_theta_list, default=None,
                           help='Also carry the DO at these thetas of eq. '
                           '(20), comma-separated (e.g. 0.2,0.5431), as '
                           'passive tracers on the same flow: the DO of '
                           'runs at these thetas from one run (results.json '
                           '"tracers"); not in the paper, default: none.')
        group.add_argument('--sigma-K', dest='sigma_K', type=float,
                           default=None,
                           help='The sigma_t of eq. (20) (default: the '
                           'sigma_t of eq. 14, 1.0 as printed; the '
                           "molecular Schmidt number of O2, nu/D = 500, is "
                           "Banerjee's).")
        group.set_defaults(cfl=self.cfl)

    def consume_user_options(self, options):
        data = dict((name, self._smart_getattr(options, name))
                    for name in OPTION_NAMES)
        if getattr(options, 'cfl', None) is not None:
            data['cfl'] = options.cfl
        self.configure(**data)
        if self.tracer_thetas:
            _tracers_here(options)

    # -- solver -------------------------------------------------------------
    def get_timestep(self):
        """Initial time step from eq. (22) at rest; adaptive afterwards."""
        if self.hydrodynamics:
            c = max(self.c0_water, self.c_air if self.air_phase else 0.0)
            return self.cfl*self.h0/c
        # Frozen flow: the diffusion limit; the source's limit, K A_t, is
        # only known once the rates are computed (dt_visc, adaptive).
        D = self.diffusivity_scale()
        return self.cfl*min(self.h0**2/(8.0*D) if D > 0 else 1.0, 1.0e-2)

    def diffusivity_scale(self):
        """Largest DO diffusivity expected in the water (m^2/s)."""
        nu_t = (self.alpha*self.h0*self.c0_water*1.1/8.0/self.sigma_t
                if self.turbulent_diffusion else 0.0)
        return self.D_mol + nu_t

    @staticmethod
    def default_kernel(dim):
        """The kernel the scheme uses unless told otherwise (the paper's
        Wendland quintic, named in Section 2 beside eq. 1; it has no
        number of its own)."""
        from pysph.base.kernels import WendlandQuintic
        return WendlandQuintic(dim=dim)

    def configure_solver(self, kernel=None, integrator_cls=None,
                         extra_steppers=None, **kw):
        from pysph.solver.solver import Solver
        if kernel is None:
            kernel = self.default_kernel(self.dim)
        steppers = {}
        if self.hydrodynamics:
            for name in self.fluids:
                with_do = self.oxygen and name == self.water
                steppers[name] = FluidDOStep() if with_do else FluidStep()
            if self.wall_pressure == 'dynamic':
                # Walls extrapolated from the fluid have nothing to step.
                for name in self.solids:
                    steppers[name] = WallStep()
            for name in self.buffers:
                steppers[name] = BufferStep()
        else:
            steppers[self.water] = FrozenDOStep()
        if extra_steppers is not None:
            steppers.update(extra_steppers)
        cls = integrator_cls if integrator_cls is not None \
            else VerletIntegrator
        if self.tracer_thetas and not (
                issubclass(cls, VerletIntegrator) and
                isinstance(steppers.get(self.water), FluidDOStep)):
            # only VerletIntegrator.step_tracers steps them, on the water
            # that FluidDOStep steps: anything else would leave them at Cu
            raise InputError(
                '--tracer-thetas needs the VerletIntegrator and the water '
                'stepped by FluidDOStep, got %s and %s' % (
                    cls.__name__, type(steppers.get(self.water)).__name__))
        integrator = cls(**steppers)
        kw.setdefault('dt', self.get_timestep())
        kw.setdefault('adaptive_timestep', True)
        kw.setdefault('cfl', self.cfl)
        self.solver = Solver(dim=self.dim, integrator=integrator,
                             kernel=kernel, **kw)

    # -- equations ------------------------------------------------------
    def get_equations(self):
        water, solids = self.water, self.solids
        fluids = self.fluids
        # The buffers are fluid as far as their neighbours can tell.
        fluid_sources = self.waters + self.airs
        everything = fluid_sources + solids
        groups = []

        eos = [TaitEOSBackground(water, None, rho0=self.rho0_water, B=self.B,
                                 gamma=self.gamma_water,
                                 p_b=self.background_pressure)]
        if self.hydrodynamics:
            for name in self.water_buffers:
                eos.append(TaitEOSBackground(
                    name, None, rho0=self.rho0_water, B=self.B,
                    gamma=self.gamma_water, p_b=self.background_pressure))
            for name in self.airs:
                eos.append(TaitEOSBackground(
                    name, None, rho0=self.rho0_air, B=self.B_air,
                    gamma=self.gamma_air, p_b=self.background_pressure))
            if self.wall_pressure == 'dynamic':
                for name in solids:
                    eos.append(WallTaitEOS(
                        name, None, rho0=self.rho0_water, B=self.B,
                        gamma=self.gamma_water, p_b=self.background_pressure))
        groups.append(Group(equations=eos, real=False))
        if self.hydrodynamics and solids and self.wall_pressure == 'fluid':
            # After the fluids' pressures, before any force uses the walls'.
            groups.append(Group(equations=[
                WallPressureFromFluid(
                    name, fluid_sources, rho0=self.rho0_water, B=self.B,
                    gamma=self.gamma_water, p_b=self.background_pressure,
                    gx=self.gx, gy=self.gy, gz=self.gz)
                for name in solids], real=False))

        pairwise = []
        if self.hydrodynamics:
            if self.wall_pressure == 'dynamic':
                for name in solids:
                    pairwise.append(ContinuityEquation(
                        dest=name, sources=fluid_sources))
                    if self.wall_relaxation is not None:
                        pairwise.append(WallDensityRelaxation(
                            dest=name, sources=fluid_sources,
                            rho0=self.rho0_water, B=self.B,
                            gamma=self.gamma_water,
                            p_b=self.background_pressure,
                            tau=self.wall_relaxation, gx=self.gx,
                            gy=self.gy, gz=self.gz))
            pressure_gradient = PRESSURE_FORMS[self.pressure_form]
            for name in fluids:
                pairwise.extend([
                    BodyForce(dest=name, sources=None, fx=self.gx,
                              fy=self.gy, fz=self.gz),
                    ContinuityEquation(dest=name, sources=(
                        self.waters + solids
                        if name == water and
                        self.water_continuity == 'water-walls'
                        else everything)),
                    pressure_gradient(dest=name, sources=everything),
                ])
                pairwise.extend(self._artificial_viscosity(name, everything))
                same_phase = self.waters if name == water else self.airs
                if self.density_diffusion:
                    c0, rho0 = ((self.c0_water, self.rho0_water)
                                if name == water else
                                (self.c_air, self.rho0_air))
                    pairwise.append(DensityDiffusion(
                        dest=name, sources=same_phase,
                        delta=self.density_diffusion, c0=c0, rho0=rho0,
                        gx=self.gx, gy=self.gy, gz=self.gz))
                if name == self.air and self.cohesion > 0:
                    pairwise.append(COHESION_FORMS[self.cohesion_form](
                        dest=name, sources=same_phase,
                        alpha_c=self.cohesion))
                pairwise.append(XSPHCorrection(dest=name, sources=same_phase,
                                               eps=self.xsph_eps))
                if name == self.air and self.air_shifting:
                    # after XSPH, which zeroes ax; the shifts come from
                    # the group before
                    pairwise.append(ShiftedContinuity(
                        dest=name, sources=[name]))
                if name == water and self.oxygen:
                    pairwise.extend(self._oxygen_equations(moving=True))
                pairwise.append(TimeStepCriteria(dest=name,
                                                 sources=everything))
        else:
            pairwise.extend(self._oxygen_equations(moving=False))
        if self.hydrodynamics and self.air_phase and self.air_shifting:
            # every shift before the step's pass, which needs the
            # neighbours' (real=False: those of remote particles too)
            groups.append(Group(equations=[FickianShifting(
                dest=self.air, sources=everything, A=self.air_shifting)],
                real=False))
        groups.append(Group(equations=pairwise))
        return groups

    def _artificial_viscosity(self, name, sources):
        """Eqs. (7)-(8) on the fluid ``name`` from ``sources``, with the
        alphas of :func:`pair_alpha`."""
        alpha = self.alpha_of(name)
        if self.alpha_air is None or self.alpha_air == self.alpha:
            return [MonaghanArtificialViscosity(
                dest=name, sources=sources, alpha=alpha, beta=self.beta)]
        phase = self.phase_of(name)
        other = self.airs if phase == 'water' else self.waters
        own = [s for s in sources if s not in other]
        cross = [s for s in sources if s in other]
        eqs = [MonaghanArtificialViscosity(dest=name, sources=own,
                                           alpha=alpha, beta=self.beta)]
        if cross:      # none without the air phase
            eqs.append(MonaghanArtificialViscosity(
                dest=name, sources=cross,
                alpha=pair_alpha(self.alpha, self.alpha_air, phase,
                                 'air' if phase == 'water' else 'water'),
                beta=self.beta))
        return eqs

    def phase_of(self, name):
        """'air' or 'water': the phase of the fluid array ``name``."""
        return 'air' if name in self.airs else 'water'

    def alpha_of(self, name):
        """The alpha of eq. (7) for the fluid array ``name`` (within its
        phase and against the walls)."""
        phase = self.phase_of(name)
        return pair_alpha(self.alpha, self.alpha_air, phase, phase)

    def _oxygen_equations(self, moving):
        water, waters = self.water, self.waters
        eqs = []
        if moving:
            eqs.append(DOAdvection(dest=water, sources=waters))
        nu_t_coeff = (self.alpha/(8.0*self.sigma_t)
                      if self.turbulent_diffusion else 0.0)
        eqs.append(DODiffusion(dest=water, sources=waters, D_mol=self.D_mol,
                               nu_t_coeff=nu_t_coeff))
        if self.air_phase:
            eqs.extend([
                FluidNeighbourCount(dest=water,
                                    sources=self.waters + self.airs),
                InterfacialSource(dest=water, sources=self.airs, dp=self.dp,
                                  Cs=self.Cs, theta=self.theta,
                                  sigma_t=self.schmidt_K, alpha=self.alpha,
                                  nu_w=self.nu_water),
            ])
            if self.tracer_thetas:
                # after the counts of the two above, which it reads
                eqs.append(DOTracers(
                    dest=water, sources=waters,
                    n_tracers=len(self.tracer_thetas), dp=self.dp,
                    Cs=self.Cs, sigma_t=self.schmidt_K, alpha=self.alpha,
                    nu_w=self.nu_water, D_mol=self.D_mol,
                    nu_t_coeff=nu_t_coeff))
        return eqs

    # -- properties ---------------------------------------------------------
    def required_properties(self, name):
        """The properties the built equations and steps need on an array."""
        if name in self.solids:
            if not self.hydrodynamics:
                return []
            if self.wall_pressure == 'fluid':
                return list(FLUID_WALL_PROPS)
            if self.wall_relaxation is not None:
                return list(WALL_PROPS) + ['p_fluid', 'wij']
            return list(WALL_PROPS)
        props = list(HYDRO_PROPS)
        if name in self.waters and self.oxygen:
            props += DO_PROPS
            # every array of the water: particles move between them
            props += [dict(name=p, stride=len(self.tracer_thetas))
                      for p in TRACER_PROPS if self.tracer_thetas]
        if name in self.airs and self.air_shifting and self.hydrodynamics:
            # the buffers too: particles move between them and the air
            props += SHIFT_PROPS
        return props

    def check_tracers(self, pa):
        """An array of the water loaded from a restart file must carry the
        DO tracers the run is given, with the same thetas: a tracer starts
        with its run (at t = 0), and ``_ensure_properties`` keeps a loaded
        property's layout, so other thetas would be read against the
        file's columns (or past their end). InputError otherwise."""
        thetas = list(self.tracer_thetas)
        has = 'C_t' in pa.properties
        if not thetas and not has:
            return
        if not has:
            raise InputError(
                '--tracer-thetas %s: the restart file has no DO tracers; '
                'tracers start with their run, at t = 0'
                % ','.join('%g' % t for t in thetas))
        saved = [float(t) for t in getattr(pa, 'theta_t', [])] \
            if 'theta_t' in pa.constants else None
        if int(pa.stride.get('C_t', 1)) != len(thetas) or (
                saved is not None and saved != thetas):
            raise InputError(
                'the restart file carries DO tracers at thetas %s: continue '
                'it with --tracer-thetas %s (got %s)' % (
                    saved, ','.join('%r' % t for t in saved or []),
                    ','.join('%g' % t for t in thetas) or 'none'))

    def stores_rates(self, particles):
        """Whether arrays loaded from an output file hold the rates of
        its step (RESTART_PROPS; outputs written before they were added do
        not), so that a restart can step on without re-evaluating them."""
        fluids = [pa for pa in particles if pa.name in self.fluids]
        return bool(fluids) and all(
            p in pa.output_property_arrays for pa in fluids
            for p in RESTART_PROPS if p in pa.properties)

    def setup_properties(self, particles, clean=True):
        """Give each array the properties its equations need, and nothing
        else when ``clean``: a scene without DO carries no DO property.
        Arrays of a switched-off air phase are left alone."""
        for pa in particles:
            props = self.required_properties(pa.name)
            if not self.air_phase and pa.name in [self.air] + \
                    self.air_buffers:
                continue
            if not props:
                continue
            if not clean and pa.name in self.waters and self.oxygen:
                self.check_tracers(pa)
            self._ensure_properties(pa, props, clean)
            out = OUTPUT_PROPS + RESTART_PROPS
            if pa.name in self.waters and self.oxygen:
                out = out + ['C'] + TRACER_PROPS
            if pa.name == self.water and self.tracer_thetas:
                # the thetas of the tracers' columns (an output file's
                # constants are saved with it: its tracers say their theta)
                pa.constants.pop('theta_t', None)
                pa.add_constant('theta_t', list(self.tracer_thetas))
            pa.set_output_arrays([p for p in out if p in pa.properties])
            if pa.name in self.solids and 'lb_weight' not in pa.constants:
                pa.add_constant('lb_weight', 0.1)


def _theta_list(text):
    """``--tracer-thetas``: comma-separated numbers (a bad one is
    argparse's one-line error)."""
    import argparse
    entries = text.split(',')
    try:
        # an empty entry ("0.2,", ",", "") is a slip, not "no tracer": the
        # default is none
        if not all(t.strip() for t in entries):
            raise ValueError(text)
        return tuple(float(t) for t in entries)
    except ValueError:
        raise argparse.ArgumentTypeError(
            'comma-separated numbers expected, got %r' % text)


def _mpi_ranks():
    """The number of MPI ranks of this run: the size of MPI's world where
    MPI is running (PySPH's Application initialises it in a parallel
    build, before the options are read), else what the launchers put in
    the environment (Open MPI; PMI: MPICH, Intel MPI, Slurm's srun)."""
    import os
    import sys
    mpi = sys.modules.get('mpi4py.MPI')
    if mpi is not None and mpi.Is_initialized() and not mpi.Is_finalized():
        return mpi.COMM_WORLD.Get_size()
    return max(int(os.environ.get(v, '1') or 1) for v in
               ('OMPI_COMM_WORLD_SIZE', 'PMI_SIZE'))


def _tracers_here(options):
    """The tracers are stepped in NumPy on the host (VerletIntegrator.
    step_tracers) and have not been run across MPI ranks: say so before
    compiling rather than give wrong DO."""
    if getattr(options, 'with_opencl', False) or \
            getattr(options, 'with_cuda', False):
        raise InputError('--tracer-thetas runs on the Cython backend only '
                         '(serial or --openmp), not --opencl or --cuda')
    ranks = _mpi_ranks()
    if ranks > 1:
        raise InputError('--tracer-thetas runs on one MPI rank only (%d '
                         'ranks here)' % ranks)
