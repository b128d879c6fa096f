"""Two-phase hydrostatic tank: water under air in a closed box, at rest.

A still water layer under a layer of air (density ratio 1000:1.09) in a
closed tank of dynamic wall particles. The exact solution is rest, with a
hydrostatic pressure in the water; the spurious velocities that the scheme
produces measure how well it holds a 1000:1 interface (the test that decides
the pressure form of eqs. 5 and 12, see docs/theory.md).
"""
import numpy as np
from pysph.solver.application import Application

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.errors import (InputError, check_solver_options,
                                   require_positive)
from sphreaer_pysph.guard import BlowUpGuard
from sphreaer_pysph.nnps import Search2D
from sphreaer_pysph.particles import (hydrostatic_water_density, lattice,
                                      make_phase)


class HydrostaticTank(Search2D, Application):
    def initialize(self):
        self.width = 0.2
        self.water_depth = 0.1
        self.height = 0.2
        self.layers = 3

    def add_user_options(self, group):
        group.add_argument('--dp', type=float, default=0.005,
                           help='Particle spacing (m).')
        group.add_argument('--tf-tank', dest='tf_tank', type=float,
                           default=0.5, help='Final time (s).')
        self.add_search_option(group)

    def consume_user_options(self):
        self.dp = self.options.dp
        if not self.dp > 0 or self.dp > self.water_depth/4:
            raise InputError('--dp must be in (0, %g], got %r' % (
                self.water_depth/4, self.dp))
        require_positive('--tf-tank', self.options.tf_tank, 's')
        check_solver_options(self.options)

    def create_scheme(self):
        return ReaerationScheme(water='water', air='air', solids=['wall'],
                                dim=2, dp=0.005, c0_water=10.0,
                                oxygen=False)

    def configure_scheme(self):
        self.scheme.configure(dp=self.dp)
        self.scheme.configure_solver(tf=self.options.tf_tank, pfreq=500)

    def create_particles(self):
        dp, s = self.dp, self.scheme
        hdx = s.hdx
        xw, yw = lattice(0, self.width, 0, self.water_depth, dp)
        water = make_phase('water', xw, yw, dp=dp, hdx=hdx,
                           rho=hydrostatic_water_density(
                               s, self.water_depth - yw, -s.gy),
                           rho0=s.rho0_water)
        particles = [water]
        if s.air_phase:
            xa, ya = lattice(0, self.width, self.water_depth, self.height, dp)
            particles.append(make_phase('air', xa, ya, rho=s.rho0_air, dp=dp,
                                        hdx=hdx))
        t = self.layers*dp
        xo, yo = lattice(-t, self.width + t, -t, self.height + t, dp)
        inside = (xo > 0) & (xo < self.width) & (yo > 0) & (yo < self.height)
        xs, ys = xo[~inside], yo[~inside]
        # Walls start at the hydrostatic density of the water beside them,
        # so that they push back from the first step.
        wall = make_phase('wall', xs, ys, dp=dp, hdx=hdx,
                          rho=hydrostatic_water_density(
                              s, np.maximum(self.water_depth - ys, 0), -s.gy),
                          rho0=s.rho0_water)
        particles.append(wall)
        s.setup_properties(particles)
        return particles


    def create_tools(self):
        return [BlowUpGuard(self.solver, bounds=(0.0, self.width, 0.0,
                                                  self.height),
                            dt_reference=self.scheme.get_timestep())]

if __name__ == '__main__':
    app = HydrostaticTank()
    app.run()
