"""The oxygen the water gains, integrated in time, for the DO budget.

The DO budget of a run, in + source + exchange - out = stored change, can
only be checked if its terms are counted on their own.
:class:`InterfacialSource` stores its rate S_C (mg/L/s) per water particle,
and :class:`SourceIntegral` (a PySPH ``Tool``) adds, before every step,
with the rates, volumes and dt that the step is about to apply:

* ``total``: the source, sum_i (m_i/rho_i) S_C,i dt;
* ``exchange``: everything else in the rate, sum_i (m_i/rho_i)
  (aC_i - S_C,i) dt. Between water particles the transport terms are
  pairwise antisymmetric, so this sums to round-off; what is left is the
  transport from the water's other sources, the inflow and outlet buffers.
  Their C is imposed (they do not take the opposite amount), so they act as
  a Dirichlet boundary for the DO: this is the DO that crosses the open
  boundaries by advection and diffusion, not by particles crossing.

The content m C/rho is advanced by forward Euler with exactly these rates
(``FluidDOStep`` and ``FrozenDOStep`` use the ``aC`` of the evaluation
before the step and the density before it), so the budget closes to
round-off (tests/test_oxygen.py, tests/test_scenes.py).
"""
import numpy as np
from pysph.solver.tools import Tool


class SourceIntegral(Tool):
    def __init__(self, water='water'):
        self.water = water
        #: mg of O2 per m of width that the source added on this rank
        self.total = 0.0
        #: mg per m of width that the transport from the buffers added
        self.exchange = 0.0

    def pre_step(self, solver):
        for pa in solver.particles:
            if pa.name != self.water or 'S_C' not in pa.properties:
                continue
            if pa.gpu is not None:
                pa.gpu.pull('S_C', 'aC', 'm', 'rho')
            n = pa.get_number_of_particles(real=True)
            # C in mg/L = g/m^3, volumes in m^2 (per m of width): x 1e3 = mg
            vol = pa.m[:n]/pa.rho[:n]
            source = float(np.sum(vol*pa.S_C[:n]))
            rate = float(np.sum(vol*pa.aC[:n]))
            self.total += 1e3*solver.dt*source
            self.exchange += 1e3*solver.dt*(rate - source)
