"""Tanks that are broken on purpose, for the blow-up guard's tests."""
import numpy as np

from sphreaer_pysph.examples.hydrostatic_tank import HydrostaticTank


class BrokenTank(HydrostaticTank):
    """The hydrostatic tank with one water particle spoiled at the start:
    ``--spoil nan`` (a NaN velocity), ``far`` (placed far outside the tank),
    or ``fast`` (1e7 m/s, which collapses the time step)."""

    def add_user_options(self, group):
        super().add_user_options(group)
        group.add_argument('--spoil', choices=['nan', 'far', 'fast'],
                           default='nan')

    def create_particles(self):
        particles = super().create_particles()
        water = particles[0]
        i = water.get_number_of_particles()//2
        if self.options.spoil == 'nan':
            water.u[i] = np.nan
        elif self.options.spoil == 'far':
            water.x[i] = 10.0
        else:
            water.v[i] = 1.0e7
        return particles


class LandingTank(HydrostaticTank):
    """The hydrostatic tank, sound, with one output time ``--output-at``:
    a time just past a step's end makes PySPH take a step of a few
    picoseconds to land on it, which is not a collapse of the time step."""

    def add_user_options(self, group):
        super().add_user_options(group)
        group.add_argument('--output-at', dest='output_at', type=float,
                           default=None)

    def configure_scheme(self):
        self.scheme.configure(dp=self.dp)
        kw = {}
        if self.options.output_at is not None:
            kw['output_at_times'] = [self.options.output_at]
        self.scheme.configure_solver(tf=self.options.tf_tank, pfreq=10**6,
                                     **kw)


if __name__ == '__main__':
    BrokenTank().run()
