"""Two-phase dam break: a water column collapsing in air, against Martin &
Moyce (1952).

Martin, J. C. & Moyce, W. J. "An experimental study of the collapse of
liquid columns on a rigid horizontal plane", Phil. Trans. R. Soc. Lond. A 244
(1952) 312-324, the n^2 = 2 column (height twice its width a). The surge
front Z = z/a against T = t sqrt(2g/a) is compared with their Figure 3 as
digitised in PySPH (``pysph.examples.db_exp_data``).

The column (a = 0.1 m by 0.2 m) stands in the corner of a closed tank of
dynamic wall particles filled with air (1000:1.09).
"""
import json
import os

import numpy as np
from pysph.solver.application import Application

from sphreaer_pysph import ReaerationScheme
from sphreaer_pysph.errors import (InputError, check_solver_options,
                                   require_positive)
from sphreaer_pysph.guard import BlowUpGuard
from sphreaer_pysph.nnps import Search2D
from sphreaer_pysph.particles import (hydrostatic_water_density, lattice,
                                      make_phase)


def front_position(water, a, rho0, min_neighbours=3):
    """The surge front: the largest x of the water particles that are not
    lone droplets (at least ``min_neighbours`` water particles within
    1.5 dp, with dp from the mass rho0 dp^2), in units of a."""
    x, y = water.x, water.y
    dp = np.sqrt(water.m[0]/rho0)
    order = np.argsort(-x)
    for i in order[:200]:
        close = np.hypot(x - x[i], y - y[i]) < 1.5*dp
        if close.sum() - 1 >= min_neighbours:
            return x[i]/a
    return x.max()/a


def martin_moyce():
    """Martin & Moyce's n^2 = 2 data: both column sizes, (T, Z)."""
    from pysph.examples import db_exp_data as dbd
    t1, z1 = dbd.get_martin_moyce_1()
    t2, z2 = dbd.get_martin_moyce_2()
    t, z = np.concatenate([t1, t2]), np.concatenate([z1, z2])
    order = np.argsort(t)
    return t[order], z[order]


class DamBreak(Search2D, Application):
    def initialize(self):
        self.a = 0.1
        self.column_height = 0.2
        self.tank_length = 0.8
        self.tank_height = 0.3
        self.layers = 3

    def add_user_options(self, group):
        group.add_argument('--dp', type=float, default=0.005,
                           help='Particle spacing (m).')
        group.add_argument('--T-final', dest='T_final', type=float,
                           default=2.5,
                           help='Final time in units of sqrt(a/2g).')
        self.add_search_option(group)

    def consume_user_options(self):
        self.dp = self.options.dp
        if not self.dp > 0 or self.dp > self.a/8:
            raise InputError('--dp must be in (0, %g], got %r' % (
                self.a/8, self.dp))
        require_positive('--T-final', self.options.T_final)
        check_solver_options(self.options)
        self.time_scale = np.sqrt(self.a/(2*9.8))

    def create_scheme(self):
        # c0_water = 10 sqrt(2 g H) (eq. 11); the air's from B_air = B_water.
        return ReaerationScheme(water='water', air='air', solids=['wall'],
                                dim=2, dp=0.005, c0_water=20.0,
                                oxygen=False)

    def configure_scheme(self):
        self.scheme.configure(dp=self.dp)
        tf = self.options.T_final*self.time_scale
        self.scheme.configure_solver(tf=tf, output_at_times=list(
            np.arange(0.25, self.options.T_final + 1e-9, 0.25) *
            self.time_scale), pfreq=100000)

    def create_particles(self):
        dp, s = self.dp, self.scheme
        xw, yw = lattice(0, self.a, 0, self.column_height, dp)
        water = make_phase('water', xw, yw, dp=dp, hdx=s.hdx,
                           rho=hydrostatic_water_density(
                               s, self.column_height - yw, -s.gy),
                           rho0=s.rho0_water)
        particles = [water]
        if s.air_phase:
            xa, ya = lattice(0, self.tank_length, 0, self.tank_height, dp)
            keep = ~((xa < self.a) & (ya < self.column_height))
            particles.append(make_phase('air', xa[keep], ya[keep],
                                        rho=s.rho0_air, dp=dp, hdx=s.hdx))
        t = self.layers*dp
        xo, yo = lattice(-t, self.tank_length + t, -t, self.tank_height + t,
                         dp)
        inside = ((xo > 0) & (xo < self.tank_length) & (yo > 0) &
                  (yo < self.tank_height))
        xs, ys = xo[~inside], yo[~inside]
        depth = np.where(xs < self.a, self.column_height - ys, 0.0)
        wall = make_phase('wall', xs, ys, dp=dp, hdx=s.hdx,
                          rho=hydrostatic_water_density(
                              s, np.maximum(depth, 0.0), -s.gy),
                          rho0=s.rho0_water)
        particles.append(wall)
        s.setup_properties(particles)
        return particles

    def create_tools(self):
        return [BlowUpGuard(self.solver, bounds=(0.0, self.tank_length, 0.0,
                                                  self.tank_height),
                            dt_reference=self.scheme.get_timestep())]

    def post_process(self, info_fname):
        self.read_info(info_fname)
        if len(self.output_files) == 0:
            return
        from pysph.solver.utils import iter_output
        T, Z = [], []
        for sd, water in iter_output(self.output_files, 'water'):
            T.append(sd['t']/self.time_scale)
            Z.append(front_position(water, self.a, self.scheme.rho0_water))
        T, Z = np.array(T), np.array(Z)
        te, ze = martin_moyce()
        inside = (te >= T.min()) & (te <= T.max())
        z_model = np.interp(te[inside], T, Z)
        results = dict(T=T.tolist(), Z=Z.tolist(),
                       T_exp=te[inside].tolist(), Z_exp=ze[inside].tolist(),
                       Z_model_at_exp=z_model.tolist())
        with open(os.path.join(self.output_dir, 'results.json'), 'w') as f:
            json.dump(results, f, indent=1)
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot as plt
        plt.plot(T, Z, '-', label='sphreaer_pysph')
        plt.plot(te, ze, 'o', label='Martin & Moyce (1952)')
        plt.xlabel(r'$T = t\sqrt{2g/a}$')
        plt.ylabel('$Z = z/a$')
        plt.xlim(0, T.max())
        plt.legend()
        plt.savefig(os.path.join(self.output_dir, 'front.png'), dpi=120)
        plt.close()


if __name__ == '__main__':
    app = DamBreak()
    app.run()
    app.post_process(app.info_filename)
