"""Small scenes for the DO tests (run in-process with Application.run)."""
import numpy as np
from pysph.base.nnps import DomainManager
from pysph.solver.application import Application

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.particles import lattice, make_phase
from sphreaer_pysph.examples.dam_break import DamBreak
from sphreaer_pysph.examples.hydrostatic_tank import HydrostaticTank


def wavy_do(x, y, width=0.2, depth=0.1):
    """A DO field (mg/L) with curvature in x and y, so that eq. (15)'s
    diffusion acts everywhere in the water, not only beside the air."""
    return 5.0 + 3.0*np.sin(2*np.pi*x/width)*np.cos(np.pi*y/depth)


class TankWithDO(HydrostaticTank):
    """The hydrostatic tank whose water, with --oxygen, starts at
    ``wavy_do`` instead of C = 0 (where only the source would act)."""

    def create_particles(self):
        particles = super().create_particles()
        water = particles[0]
        if 'C' in water.properties:
            water.C[:] = wavy_do(water.x, water.y, self.width,
                                 self.water_depth)
            if water.gpu is not None:  # the arrays live on the device
                water.gpu.push('C')
        return particles


class DiffusionBlock(Application):
    """A frozen water strip, periodic in y, with a step in C at x = 0."""
    half_length = 0.2
    height = 0.06
    D = 1.0e-3
    C_left, C_right = 1.0, 9.0

    def __init__(self, dp, tf, **kw):
        self.dp = dp
        self.tf = tf
        super().__init__(**kw)

    def create_scheme(self):
        return ReaerationScheme(water='water', air=None, solids=[], dim=2,
                                dp=self.dp, hydrodynamics=False,
                                turbulent_diffusion=False, D_mol=self.D)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=self.tf, pfreq=100000)

    def create_domain(self):
        return DomainManager(ymin=0.0, ymax=self.height, periodic_in_y=True)

    def create_particles(self):
        x, y = lattice(-self.half_length, self.half_length, 0.0, self.height,
                       self.dp)
        water = make_phase('water', x, y, rho=1000.0, dp=self.dp,
                           hdx=self.scheme.hdx)
        self.scheme.setup_properties([water])
        water.C[:] = np.where(x < 0, self.C_left, self.C_right)
        return [water]


class DamBreakDO(DamBreak):
    """The two-phase dam break carrying DO: C random in [C_min, C_max]."""
    C_min, C_max = 1.0, 9.0

    def create_particles(self):
        particles = super().create_particles()
        water = particles[0]
        rng = np.random.default_rng(42)
        water.C[:] = rng.uniform(self.C_min, self.C_max,
                                 water.get_number_of_particles())
        return particles


class FrozenInterface(Application):
    """Frozen water under frozen air, both moving at 1 m/s (so that K > 0),
    with no diffusion: only the interfacial source changes C."""
    dp = 0.01

    def create_scheme(self):
        return ReaerationScheme(water='water', air='air', solids=[], dim=2,
                                dp=self.dp, hydrodynamics=False,
                                turbulent_diffusion=False, D_mol=0.0)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=0.05, pfreq=100000)

    def create_particles(self):
        dp, hdx = self.dp, self.scheme.hdx
        xw, yw = lattice(0, 0.2, 0, 0.1, dp)
        xa, ya = lattice(0, 0.2, 0.1, 0.15, dp)
        water = make_phase('water', xw, yw, rho=1000.0, dp=dp, hdx=hdx,
                           u=1.0)
        air = make_phase('air', xa, ya, rho=1.09, dp=dp, hdx=hdx, u=1.0)
        self.scheme.setup_properties([water, air])
        water.C[:] = 2.0
        return [water, air]


class DamBreakDOBudget(DamBreakDO):
    """The DO dam break counting the source's oxygen
    (budget.SourceIntegral)."""

    def create_tools(self):
        from sphreaer_pysph.budget import SourceIntegral
        self.source = SourceIntegral('water')
        return super().create_tools() + [self.source]
