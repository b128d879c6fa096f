"""A water channel with an inflow buffer and a free overfall, for the flow
boundary tests."""
import numpy as np
from pysph.solver.application import Application

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.guard import BlowUpGuard
from sphreaer_pysph.inflow import FlowBoundaries
from sphreaer_pysph.particles import (hydrostatic_water_density, lattice,
                                      make_phase)


class Channel(Application):
    """Water of depth H enters at U over a floor 0.4 m long and falls off
    its end, where it is removed."""
    dp = 0.01
    H = 0.05
    U = 0.5
    length = 0.4
    buffer_columns = 4

    def create_scheme(self):
        return ReaerationScheme(water='water', air=None, solids=['wall'],
                                water_buffers=['inlet'], dim=2, dp=self.dp,
                                c0_water=10.0, oxygen=True)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=1.5, pfreq=400)

    def create_particles(self):
        dp, s = self.dp, self.scheme
        buf = self.buffer_columns*dp
        xw, yw = lattice(0.0, self.length, 0.0, self.H, dp)
        rho = hydrostatic_water_density(s, self.H - yw, -s.gy)
        water = make_phase('water', xw, yw, rho=rho, dp=dp, hdx=s.hdx,
                           rho0=s.rho0_water, u=self.U)
        xi, yi = lattice(-buf, 0.0, 0.0, self.H, dp)
        inlet = make_phase('inlet', xi, yi, dp=dp, hdx=s.hdx,
                           rho=hydrostatic_water_density(s, self.H - yi,
                                                         -s.gy),
                           rho0=s.rho0_water, u=self.U)
        t = 3*dp
        xs, ys = lattice(-buf - t, self.length, -t, 0.0, dp)
        wall = make_phase('wall', xs, ys, dp=dp, hdx=s.hdx,
                          rho=hydrostatic_water_density(s, self.H - ys,
                                                        -s.gy),
                          rho0=s.rho0_water)
        particles = [water, inlet, wall]
        s.setup_properties(particles)
        water.C[:] = 2.0
        inlet.C[:] = 1.0
        return particles

    def create_tools(self):
        buf = self.buffer_columns*self.dp
        self.flow = FlowBoundaries(self.particles, inflow={'inlet': 'water'},
                                   x_in=0.0,
                                   buffer_length=buf,
                                   x_out=self.length + 0.05,
                                   outflow={'water': None})
        guard = BlowUpGuard(self.solver,
                            bounds=(-buf, self.length + 0.1, -0.3, 0.2),
                            dt_reference=self.scheme.get_timestep())
        return [guard, self.flow]


class AirDuct(Application):
    """Air blown at U through a duct between two walls, out through an air
    outlet buffer: the toe outlet of the spillway scenes without the water.
    The air starts at rest, and the air beyond x_out moves into the outlet
    buffer at the first step with its velocity, 0 (as in the scenes).
    ``outlet`` is 'pressure' or 'zero-gradient'
    (:class:`sphreaer_pysph.inflow.FlowBoundaries`); ``air_shifting`` the
    scheme's option. No gravity."""
    dp = 0.005
    H = 0.04
    U = 1.0
    length = 0.3
    buffer_columns = 4
    outlet_columns = 5

    def __init__(self, outlet, air_shifting=None, **kw):
        self.outlet = outlet
        self.air_shifting = air_shifting
        super(AirDuct, self).__init__(**kw)

    def create_scheme(self):
        return ReaerationScheme(water='water', air='air', solids=['wall'],
                                air_buffers=['air_inlet', 'air_outlet'],
                                dim=2, dp=self.dp, gy=0.0, oxygen=False,
                                air_shifting=self.air_shifting)

    def configure_scheme(self):
        self.scheme.configure_solver(tf=0.02, pfreq=10**9,
                                     output_at_times=[0.01, 0.02])

    def create_particles(self):
        dp, s = self.dp, self.scheme
        buf = self.buffer_columns*dp
        L, out = self.length, self.outlet_columns*dp

        def air(name, x0, x1, u):
            x, y = lattice(x0, x1, 0.0, self.H, dp)
            return make_phase(name, x, y, rho=s.rho0_air, dp=dp, hdx=s.hdx,
                              rho0=s.rho0_air, u=u)
        water = make_phase('water', [], [], rho=s.rho0_water, dp=dp,
                           hdx=s.hdx, rho0=s.rho0_water)
        t = 3*dp
        xs, ys = lattice(-buf - t, L + out + t, -t, self.H + t, dp)
        solid = (ys < 0) | (ys > self.H)
        wall = make_phase('wall', xs[solid], ys[solid], dp=dp, hdx=s.hdx,
                          rho=s.rho0_water, rho0=s.rho0_water)
        particles = [water, air('air', 0.0, L + out, 0.0),
                     air('air_inlet', -buf, 0.0, self.U),
                     make_phase('air_outlet', [], [], rho=s.rho0_air, dp=dp,
                                hdx=s.hdx, rho0=s.rho0_air), wall]
        s.setup_properties(particles)
        return particles

    def create_tools(self):
        buf = self.buffer_columns*self.dp
        out = self.outlet_columns*self.dp
        self.flow = FlowBoundaries(
            self.particles, inflow={'air_inlet': 'air'}, x_in=0.0,
            buffer_length=buf, x_out=self.length,
            outflow={'air': 'air_outlet'}, outlet_length=out,
            pressure_outlets=({'air': dict(
                rho0=self.scheme.rho0_air, c=self.scheme.c_air,
                p_b=self.scheme.background_pressure)}
                if self.outlet == 'pressure' else None))
        guard = BlowUpGuard(self.solver,
                            bounds=(-buf - 0.1, self.length + 0.2, -0.1,
                                    self.H + 0.1),
                            dt_reference=self.scheme.get_timestep())
        return [guard, self.flow]
