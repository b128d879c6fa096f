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
