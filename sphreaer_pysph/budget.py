"""The oxygen the interfacial source puts into the water, integrated in time.

The DO budget of a run, in + source - out = stored change, can only be
checked if the source is counted on its own: :class:`InterfacialSource`
stores its rate S_C (mg/L/s) per water particle, and :class:`SourceIntegral`
(a PySPH ``Tool``) adds sum_i (m_i/rho_i) S_C,i dt before every step, with
the rates, volumes and dt that the step is about to apply. The content
m C/rho is advanced by forward Euler with exactly these (``FluidDOStep``)
and the transport terms are pairwise antisymmetric, so in a closed domain
the integral equals the change of the DO content to round-off
(tests/test_oxygen.py: 1e-9 relative).
"""
import numpy as np
from pysph.solver.tools import Tool


class SourceIntegral(Tool):
    def __init__(self, water='water'):
        self.water = water
        #: mg of O2 per m of width that the source added on this rank
        self.total = 0.0

    def pre_step(self, solver):
        for pa in solver.particles:
            if pa.name != self.water or 'S_C' not in pa.properties:
                continue
            if pa.gpu is not None:
                pa.gpu.pull('S_C', 'm', 'rho')
            n = pa.get_number_of_particles(real=True)
            # C in mg/L = g/m^3, volumes in m^2 (per m of width): x 1e3 = mg
            self.total += 1e3*solver.dt*float(np.sum(
                pa.m[:n]/pa.rho[:n]*pa.S_C[:n]))
