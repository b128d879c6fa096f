"""Hard cases for the stability suite (tests/test_stability.py)."""
import numpy as np
from pysph.solver.application import Application

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.geometry import Lid, SolidProfile, cell_lattice
from sphreaer_pysph.guard import BlowUpGuard
from sphreaer_pysph.particles import make_phase


class JetOnStep(Application):
    """A water jet at 5 m/s, inclined like Cheng's chute (53.1 degrees),
    hitting the outer corner of a step, in a closed box of air (1000:1.09):
    the spillway's hardest spot (the impact and the splash at a sharp
    convex corner of dynamic wall particles).

    Box [-0.2, 0.3] x [0, 0.3]; the upper tread y = 0.1 for x < 0, its
    edge at (0, 0.1), the riser down to the lower tread y = 0. The jet,
    0.03 m thick and 0.08 m long, is centred on the line through the edge
    and starts 0.06 m from it."""
    speed = 5.0
    angle = np.radians(53.13)
    thickness = 0.03
    length = 0.08
    gap = 0.06
    #: the fluid box (xmin, xmax, ymin, ymax), closed by the solid and a lid
    box = (-0.2, 0.3, 0.0, 0.3)
    #: the corner the jet aims at, and the jet axis's normal offset from it
    edge = (0.0, 0.1)
    offset = 0.0

    def __init__(self, dp=0.01, tf=0.05, **kw):
        self.dp = dp
        self.tf = tf
        super().__init__(**kw)

    def create_scheme(self):
        # c0 = 10 x the jet speed (eq. 11); the paper's air
        return ReaerationScheme(water='water', air='air', solids=['wall'],
                                dim=2, dp=self.dp, c0_water=50.0,
                                oxygen=False)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=self.tf, pfreq=10**9,
                                     output_at_times=list(np.linspace(
                                         0.0, self.tf, 11)[1:]))

    def solid(self):
        return SolidProfile([(-0.2, 0.3), (-0.2, 0.1), (0.0, 0.1),
                             (0.0, 0.0), (0.3, 0.0), (0.3, 0.3)])

    def create_particles(self):
        dp, s = self.dp, self.scheme
        solid = self.solid()
        x0, x1, y0, y1 = self.box
        lid = Lid([(x0, y1), (x1, y1)])
        # the jet: a lattice block in its own frame, rotated and placed
        a, b = cell_lattice(0.0, self.length, -0.5*self.thickness,
                            0.5*self.thickness, dp)
        t = np.array([np.cos(self.angle), -np.sin(self.angle)])
        n = np.array([np.sin(self.angle), np.cos(self.angle)])
        start = np.array(self.edge) + self.offset*n - \
            (self.gap + self.length)*t
        xw = start[0] + a*t[0] + b*n[0]
        yw = start[1] + a*t[1] + b*n[1]
        water = make_phase('water', xw, yw, rho=s.rho0_water, dp=dp,
                           hdx=s.hdx, u=self.speed*t[0], v=self.speed*t[1])
        xf, yf = cell_lattice(x0, x1, y0, y1, dp, origin=(x0, y0))
        ok = ~solid.inside(xf, yf)
        ok &= solid.distance(xf, yf) >= 0.5*dp
        ok &= lid.signed_distance(xf, yf) >= 0.5*dp
        xf, yf = xf[ok], yf[ok]
        # air at least dp from the jet's particles
        d2 = np.min((xf[:, None] - xw[None, :])**2 +
                    (yf[:, None] - yw[None, :])**2, axis=1)
        keep = d2 >= (0.95*dp)**2
        air = make_phase('air', xf[keep], yf[keep], rho=s.rho0_air, dp=dp,
                         hdx=s.hdx)
        xs, ys, _ = solid.wall_points(dp, 3)
        xl, yl, _ = lid.wall_points(dp, 3)
        wall = make_phase('wall', np.concatenate([xs, xl]),
                          np.concatenate([ys, yl]), rho=s.rho0_water, dp=dp,
                          hdx=s.hdx)
        particles = [water, air, wall]
        s.setup_properties(particles)
        return particles

    def create_tools(self):
        return [BlowUpGuard(self.solver, bounds=self.box,
                            dt_reference=self.scheme.get_timestep())]


class JetAtChengToe(JetOnStep):
    """The toe of Cheng's chute: the last two steps (0.033 m high, 0.025 m
    long, the 1:0.75 slope) above the horizontal floor, and a 5 m/s sheet
    0.015 m thick (the clear-water depth on the chute is about 0.35 dc =
    0.011 m) skimming the step edges at the slope's angle: it plunges into
    the concave corner at the foot of the last riser and turns along the
    floor, in a closed box of air. Box [-0.15, 0.25] x [0, 0.2]."""
    angle = np.arctan2(0.033, 0.025)
    thickness = 0.015
    length = 0.06
    gap = 0.0
    box = (-0.15, 0.25, 0.0, 0.2)
    edge = (-0.025, 0.066)

    def __init__(self, dp=0.005, tf=0.04, **kw):
        super().__init__(dp=dp, tf=tf, **kw)
        # the sheet's lower face dp above the line of the step edges
        self.offset = 0.5*self.thickness + dp

    def solid(self):
        return SolidProfile([(-0.15, 0.2), (-0.15, 0.099), (-0.05, 0.099),
                             (-0.05, 0.066), (-0.025, 0.066),
                             (-0.025, 0.033), (0.0, 0.033), (0.0, 0.0),
                             (0.25, 0.0), (0.25, 0.2)])
