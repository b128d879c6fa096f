"""Inflow and outflow of a steady open-channel flow, for one or many ranks.

PySPH's inlet managers target EDAC, fail under MPI (``max()`` of an empty
array on a rank without inlet particles) and do not run on OpenCL
(shared/notes/pysph_api.md, section 5). This is the simple design that the
spillway scenes need, written so that every operation is local to a rank:

* the **inflow** is a buffer array of water particles (a scheme ``inlet``)
  moving at the inflow velocity with :class:`InletStep`; they are sources of
  every water equation, so the water beside them has full support. A buffer
  particle that crosses the inflow section ``x_in`` is copied into the water
  array and the buffer particle is moved back by the buffer length, so the
  buffer never empties and feeds exactly ``rho u h`` per unit width;
* the **outflow** removes the particles of the listed arrays (water and air)
  that pass ``x_out``.

Both act after each step (:class:`FlowBoundaries`, a PySPH ``Tool``), on the
particles each rank owns; PySPH's parallel manager then redistributes. The
tool keeps the mass and DO that came in and went out, for the budgets. Under
MPI these counters are each rank's own: :meth:`FlowBoundaries.totals` and
:meth:`FlowBoundaries.discharge` sum them over the ranks (collective calls:
every rank must make them).
"""
import numpy as np
from pysph.solver.tools import Tool
from pysph.sph.integrator_step import IntegratorStep


class InletStep(IntegratorStep):
    """Inflow buffer: particles move at their own, fixed velocity (their
    ``verlet_step`` stays 0)."""

    def stage1(self, d_idx, d_x, d_y, d_z, d_u, d_v, d_w, dt):
        d_x[d_idx] += dt*d_u[d_idx]
        d_y[d_idx] += dt*d_v[d_idx]
        d_z[d_idx] += dt*d_w[d_idx]

    def stage2(self, d_idx):
        pass


class FlowBoundaries(Tool):
    def __init__(self, particles, inlet, water, x_in, buffer_length,
                 x_out=None, outflow_arrays=()):
        """
        Parameters
        ----------
        particles : list of ParticleArray
        inlet, water : str
            names of the inflow buffer and of the water array
        x_in : float
            the inflow section: buffer particles beyond it become water
        buffer_length : float
            length of the buffer along x (a multiple of dp)
        x_out : float or None
            the outflow section
        outflow_arrays : sequence of str
            arrays whose particles are removed past ``x_out``
        """
        arrays = dict((pa.name, pa) for pa in particles)
        self.inlet = arrays[inlet]
        self.water = arrays[water]
        self.x_in = x_in
        self.buffer_length = buffer_length
        self.x_out = x_out
        self.outflow = [arrays[n] for n in outflow_arrays]
        self.mass_in = 0.0
        self.mass_out = dict((n, 0.0) for n in outflow_arrays)
        self.do_in = 0.0
        self.do_out = 0.0
        self.count_in = 0
        #: (t, mass in, mass out of all outflow arrays) after each step, of
        #: this rank's particles.
        self.history = []
        #: The solver's MPI communicator (None in a serial run).
        self.comm = None

    def post_step(self, solver):
        self.comm = solver.comm
        self._feed()
        if self.x_out is not None:
            self._drain()
        self.history.append((solver.t + solver.dt, self.mass_in,
                             sum(self.mass_out.values())))

    def discharge(self, t_start, t_end=None, rho=1000.0):
        """Mean inflow and outflow discharges (m^2/s) between two times: the
        slopes of least-squares lines through the recorded mass crossings
        (particles cross one at a time, so a difference of two samples
        would be off by up to a column of particles). Under MPI, the
        crossings of all ranks (collective)."""
        h = np.array(self.history)
        if self._ranks() > 1 and len(h):
            # Every rank records one row per step: the rows line up.
            h[:, 1:] = self.comm.allreduce(h[:, 1:])
        if t_end is None:
            t_end = h[-1, 0]
        window = (h[:, 0] >= t_start) & (h[:, 0] <= t_end)
        t = h[window, 0]
        return (np.polyfit(t, h[window, 1], 1)[0]/rho,
                np.polyfit(t, h[window, 2], 1)[0]/rho)

    def totals(self):
        """{'mass_in', 'mass_out' (per outflow array), 'do_in', 'do_out',
        'count_in'} summed over all ranks (collective under MPI; in a serial
        run the counters themselves)."""
        local = dict(mass_in=self.mass_in, mass_out=dict(self.mass_out),
                     do_in=self.do_in, do_out=self.do_out,
                     count_in=self.count_in)
        if self._ranks() <= 1:
            return local
        total = {}
        for key, value in local.items():
            if isinstance(value, dict):
                total[key] = dict((n, self.comm.allreduce(v))
                                  for n, v in sorted(value.items()))
            else:
                total[key] = self.comm.allreduce(value)
        return total

    def _ranks(self):
        return 1 if self.comm is None else self.comm.Get_size()

    def _feed(self):
        inlet = self.inlet
        n = inlet.get_number_of_particles(real=True)
        if n == 0:
            return
        x = inlet.x[:n]
        idx = np.where(x >= self.x_in)[0]
        if len(idx) == 0:
            return
        self.mass_in += float(np.sum(inlet.m[idx]))
        if 'C' in inlet.properties:
            self.do_in += float(np.sum(inlet.m[idx]*inlet.C[idx] /
                                       inlet.rho[idx]))
        self.count_in += len(idx)
        # The copies carry the buffer's verlet_step, which InletStep never
        # advances from 0: their first step in the water is an Euler step.
        inlet.extract_particles(idx, dest_array=self.water)
        inlet.x[idx] -= self.buffer_length

    def _drain(self):
        for pa in self.outflow:
            n = pa.get_number_of_particles(real=True)
            if n == 0:
                continue
            idx = np.where(pa.x[:n] > self.x_out)[0]
            if len(idx) == 0:
                continue
            self.mass_out[pa.name] += float(np.sum(pa.m[idx]))
            if pa is self.water and 'C' in pa.properties:
                self.do_out += float(np.sum(pa.m[idx]*pa.C[idx] /
                                            pa.rho[idx]))
            pa.remove_particles(idx)
