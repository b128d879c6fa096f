"""Mass and momentum of the two phases: eqs. (4)-(9) and (12) of Wan et al.

PySPH already has the terms that the paper uses unchanged, and they are
re-exported here under the paper's names:

* eq. (4), continuity in the :math:`m_j/\\rho_j` form,
  :math:`d\\rho_i/dt = \\rho_i \\sum_j (m_j/\\rho_j)\\,
  \\mathbf{u}_{ij}\\cdot\\nabla_i W_{ij}`:
  ``pysph.sph.wc.transport_velocity.ContinuityEquation``;
* eqs. (7)-(8), Monaghan's artificial viscosity,
  :math:`d\\mathbf{u}_i/dt = -\\sum_j m_j \\Pi_{ij} \\nabla_i W_{ij}`
  with :math:`\\Pi_{ij} = (-\\alpha \\bar c_{ij} \\mu_{ij} + \\beta
  \\mu_{ij}^2)/\\bar\\rho_{ij}` where :math:`\\mathbf{u}_{ij}\\cdot
  \\mathbf{r}_{ij} < 0` (0 otherwise), :math:`\\mu_{ij} = h
  \\mathbf{u}_{ij}\\cdot\\mathbf{r}_{ij}/(r_{ij}^2 + \\eta^2)`,
  :math:`\\eta^2 = 0.01 h^2` (the printed :math:`\\beta \\mu_{ij}` read
  as :math:`\\beta\\mu_{ij}^2`, docs/theory.md):
  ``pysph.sph.basic_equations.MonaghanArtificialViscosity``;
* eq. (9), XSPH, :math:`\\hat{\\mathbf{u}}_i = \\mathbf{u}_i -
  \\epsilon \\sum_j (m_j/\\bar\\rho_{ij})\\,\\mathbf{u}_{ij} W_{ij}`
  (the correction only, in ``ax``; the steps add it to ``u`` when they
  move the particles): ``pysph.sph.basic_equations.XSPHCorrectionForLeapFrog``;
* gravity, :math:`\\mathbf{g}` in eqs. (5)-(6):
  ``pysph.sph.basic_equations.BodyForce``.

Their tests are NumPy evaluations of these formulas
(``tests/test_equations.py::test_continuity_viscosity_xsph_timestep``;
gravity's in ``test_pressure_gradient_two_phase_and_body_force``).

The pressure gradient across a 1000:1.09 interface and the cohesion of the
air are written here, and two options that the paper does not have: a
density diffusion (delta-SPH in the one-pass form with the hydrostatic part
taken out, which PySPH lacks: its delta-SPH needs a second neighbour pass)
and a particle shifting of the air that moves the density with the
particle.
"""
from math import sqrt

from pysph.sph.equation import Equation
from pysph.sph.basic_equations import (  # noqa: F401
    BodyForce, MonaghanArtificialViscosity,
    XSPHCorrectionForLeapFrog as XSPHCorrection,
)
from pysph.sph.wc.transport_velocity import (  # noqa: F401
    ContinuityEquation,
)


class PressureGradientTwoPhase(Equation):
    r"""**Pressure gradient in the multiphase form** of Colagrossi &
    Landrini (2003), the paper's ref. [16] for eqs. (5) and (12)

    .. math::

        \left.\frac{d\mathbf{u}_i}{dt}\right|_p = -\sum_j m_j
        \frac{p_i + p_j}{\rho_i \rho_j} \nabla_i W_{ij}

    Unlike the printed single-phase form it stays consistent across a
    density jump: for an air particle next to water the water's mass is
    divided by the water's density, not by the air's.
    """

    def loop(self, d_idx, s_idx, d_rho, d_p, d_au, d_av, d_aw,
             s_m, s_rho, s_p, DWIJ):
        tmp = -s_m[s_idx]*(d_p[d_idx] + s_p[s_idx]) / (
            d_rho[d_idx]*s_rho[s_idx])
        d_au[d_idx] += tmp*DWIJ[0]
        d_av[d_idx] += tmp*DWIJ[1]
        d_aw[d_idx] += tmp*DWIJ[2]


class PressureGradientSinglePhase(Equation):
    r"""**Pressure gradient as printed in eqs. (5) and (12)**

    .. math::

        \left.\frac{d\mathbf{u}_i}{dt}\right|_p = -\sum_j m_j
        \left(\frac{p_i}{\rho_i^2} + \frac{p_j}{\rho_j^2}\right)
        \nabla_i W_{ij}

    Kept for comparison (``--pressure-form single-phase``): at a 1000:1
    interface an air particle feels :math:`p_i/\rho_a^2` times the water's
    mass, which blows the interface apart (docs/theory.md).
    """

    def loop(self, d_idx, s_idx, d_rho, d_p, d_au, d_av, d_aw,
             s_m, s_rho, s_p, DWIJ):
        tmp = -s_m[s_idx]*(d_p[d_idx]/(d_rho[d_idx]*d_rho[d_idx]) +
                           s_p[s_idx]/(s_rho[s_idx]*s_rho[s_idx]))
        d_au[d_idx] += tmp*DWIJ[0]
        d_av[d_idx] += tmp*DWIJ[1]
        d_aw[d_idx] += tmp*DWIJ[2]


class Cohesion(Equation):
    r"""**Cohesive force on the air**, the last term of eq. (12)
    (Nugent & Posch 2000)

    .. math::

        \mathbf{f}_{c,i} = 2\alpha_c\,\rho_i \sum_{j \in \mathrm{air}}
        \frac{m_j}{\rho_j} \nabla_i W_{ij}

    This is :math:`-\nabla p_c/\rho` for the cohesive pressure
    :math:`p_c = -\alpha_c\rho^2` of eq. (10). The printed eq. (12),
    :math:`-2\alpha_c\rho_a^2\sum_j (m_j/\rho_j)\nabla_i W_{ij}`, lacks the
    :math:`1/\rho_i` that makes it an acceleration, and its sign depends on
    the convention for :math:`\nabla_i W_{ij}`; the sign here makes the force
    attract an air particle towards its air neighbours, which is its stated
    purpose. Use it with the air as the only source: it is the cohesion of
    "the same type of particles".
    """

    def __init__(self, dest, sources, alpha_c=0.0):
        r"""
        Parameters
        ----------
        alpha_c : float
            cohesion coefficient (Pa m^6/kg^2)
        """
        self.alpha_c = alpha_c
        super(Cohesion, self).__init__(dest, sources)

    def loop(self, d_idx, s_idx, d_rho, d_au, d_av, d_aw, s_m, s_rho,
             DWIJ):
        tmp = 2.0*self.alpha_c*d_rho[d_idx]*s_m[s_idx]/s_rho[s_idx]
        d_au[d_idx] += tmp*DWIJ[0]
        d_av[d_idx] += tmp*DWIJ[1]
        d_aw[d_idx] += tmp*DWIJ[2]


class CohesionSymmetric(Cohesion):
    r"""**Cohesive force on the air in the symmetric form** (Nugent &
    Posch 2000); not the paper's (an option, ``cohesion_form
    'symmetric'``)

    .. math::

        \mathbf{f}_{c,i} = 2\alpha_c \sum_{j \in \mathrm{air}} m_j
        \nabla_i W_{ij}

    the symmetric SPH gradient :math:`-\sum_j m_j (p_{c,i}/\rho_i^2 +
    p_{c,j}/\rho_j^2)\nabla_i W_{ij}` of the cohesive pressure
    :math:`p_c = -\alpha_c\rho^2`. A pair's forces are then equal and
    opposite, so the air's momentum is kept; :class:`Cohesion`'s
    :math:`\rho_i/\rho_j` differs from 1 by the air's density spread and
    its pair forces by twice that (docs/theory.md, reading 2). Equal to
    :class:`Cohesion` where the neighbours' densities are equal. Use it
    with the air as the only source; its parameter is
    :class:`Cohesion`'s. It holds a still two-phase tank less well than
    :class:`Cohesion` (its air at twice the speed, docs/theory.md reading
    2).
    """

    def loop(self, d_idx, s_idx, d_au, d_av, d_aw, s_m, DWIJ):
        tmp = 2.0*self.alpha_c*s_m[s_idx]
        d_au[d_idx] += tmp*DWIJ[0]
        d_av[d_idx] += tmp*DWIJ[1]
        d_aw[d_idx] += tmp*DWIJ[2]


class DensityDiffusion(Equation):
    r"""**Density diffusion** (delta-SPH) of Molteni & Colagrossi (2009),
    with the hydrostatic correction of Fourtakas et al. (2019); not in
    the paper (an option, ``density_diffusion``, off by default)

    .. math::

        \left.\frac{d\rho_i}{dt}\right|_D = \delta h c_0 \sum_j
        \psi_{ij} \cdot \nabla_i W_{ij} \frac{m_j}{\rho_j}, \quad
        \psi_{ij} = 2 \left(\rho_j - \rho_i - \rho^H_{ji}\right)
        \frac{\mathbf{x}_j - \mathbf{x}_i}{|\mathbf{x}_j -
        \mathbf{x}_i|^2}, \quad
        \rho^H_{ji} = \frac{\rho_0\, \mathbf{g} \cdot (\mathbf{x}_j -
        \mathbf{x}_i)}{c_0^2}

    with :math:`|\mathbf{x}_j - \mathbf{x}_i|^2 + 0.01 h^2` in the
    denominator (PySPH's ``EPS``), as in eq. (15). It damps the density
    (so pressure) noise of weakly compressible SPH; the hydrostatic part
    of the density difference is taken out, so that a fluid at rest stays
    at rest. Sources: the destination's own phase.
    """

    def __init__(self, dest, sources, delta, c0, rho0, gx=0.0, gy=0.0,
                 gz=0.0):
        self.delta = delta
        self.c0 = c0
        self.rho0 = rho0
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super(DensityDiffusion, self).__init__(dest, sources)

    def loop(self, d_idx, s_idx, d_rho, s_rho, s_m, d_arho, XIJ, R2IJ, HIJ,
             EPS, DWIJ):
        # XIJ = x_i - x_j, so x_j - x_i = -XIJ
        rho_h = -self.rho0*(self.gx*XIJ[0] + self.gy*XIJ[1] +
                            self.gz*XIJ[2])/(self.c0*self.c0)
        fac = -2.0*(s_rho[s_idx] - d_rho[d_idx] - rho_h)/(R2IJ + EPS)
        psi_dw = fac*(XIJ[0]*DWIJ[0] + XIJ[1]*DWIJ[1] + XIJ[2]*DWIJ[2])
        d_arho[d_idx] += self.delta*HIJ*self.c0*psi_dw*s_m[s_idx]/s_rho[s_idx]


class FickianShifting(Equation):
    r"""**Particle shifting** of Lind et al. (2012) with the
    velocity-scaled diffusion coefficient of Skillen et al. (2013); not in
    the paper (an option, ``air_shifting``, off by default, for the air)

    .. math::

        \delta\mathbf{u}^s_i = -A\, h_i |\mathbf{u}_i| \nabla C_i, \quad
        \nabla C_i = \sum_j \frac{m_j}{\rho_j} \nabla_i W_{ij}

    a velocity of the particle's path, down the gradient of the particle
    concentration (from clusters into voids, at most about A times its
    advection per step), stored in ``ushift, vshift, wshift``, with the
    density rate of the particle's own part of it,
    ``arho_shift`` :math:`= \rho_i\, \delta\mathbf{u}^s_i \cdot \nabla C_i`,
    for :class:`ShiftedContinuity`, which moves the particle and its
    density with it. Sources: every neighbour, both phases and the walls,
    so that next to the water or a wall the kernel is full and the gradient
    is the disorder's, not the edge's.

    A group of its own before the step's: the continuity needs the shifts
    of the neighbours. PySPH's ``pysph.sph.wc.shift.FickianShift`` is this
    formula, but its ``ShiftPositions`` tool moves the positions after the
    step with an evaluator of its own: one array as its only source (the
    cut kernel at the water would push the air into it), a neighbour search
    outside the solver's domain manager (so not across MPI ranks), the
    solver's first time step instead of the adaptive one, positions moved
    inside the neighbour loop that other particles are still reading, and
    no density change for the move (the next class says why that matters).
    """

    def __init__(self, dest, sources, A=2.0):
        self.A = A
        super(FickianShifting, self).__init__(dest, sources)

    def initialize(self, d_idx, d_ushift, d_vshift, d_wshift):
        d_ushift[d_idx] = 0.0
        d_vshift[d_idx] = 0.0
        d_wshift[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_ushift, d_vshift, d_wshift, s_m, s_rho,
             DWIJ):
        # the concentration gradient first; post_loop scales it
        vol = s_m[s_idx]/s_rho[s_idx]
        d_ushift[d_idx] += vol*DWIJ[0]
        d_vshift[d_idx] += vol*DWIJ[1]
        d_wshift[d_idx] += vol*DWIJ[2]

    def post_loop(self, d_idx, d_h, d_u, d_v, d_w, d_rho, d_ushift,
                  d_vshift, d_wshift, d_arho_shift):
        gx = d_ushift[d_idx]
        gy = d_vshift[d_idx]
        gz = d_wshift[d_idx]
        fac = -self.A*d_h[d_idx]*sqrt(d_u[d_idx]*d_u[d_idx] +
                                      d_v[d_idx]*d_v[d_idx] +
                                      d_w[d_idx]*d_w[d_idx])
        d_ushift[d_idx] = fac*gx
        d_vshift[d_idx] = fac*gy
        d_wshift[d_idx] = fac*gz
        d_arho_shift[d_idx] = d_rho[d_idx]*fac*(gx*gx + gy*gy + gz*gz)


class ShiftedContinuity(Equation):
    r"""**The shift in the position and the density rates** (with
    :class:`FickianShifting`; not in the paper)

    .. math::

        \frac{d\mathbf{r}_i}{dt} \mathrel{+}= \delta\mathbf{u}^s_i, \quad
        \frac{d\rho_i}{dt} \mathrel{+}= \rho_i \sum_j \frac{m_j}{\rho_j}
        (\delta\mathbf{u}^s_i - \delta\mathbf{u}^s_j)\cdot\nabla_i W_{ij}

    eq. (4) with the velocity of the particles' paths, u + du (the
    transport velocity of Adami et al. 2013, whose density is a kernel sum
    over the particles where they are), so that the density follows a
    particle's move. The :math:`\delta\mathbf{u}^s_i` part, summed over
    every neighbour, is ``arho_shift``; the sum here is over the shifted
    particles only (the air; the shift of the others is 0).

    Without the density part the shift of the air filled the gap that the
    walls' and the water's pressure keep open, the pressure pushed the
    particles back with a real velocity, and that velocity's divergence
    compressed the air without end: in the air duct of tests/test_inflow.py
    (``test_air_duct_outlet_with_shifting``) the air ran to the outlet at
    15 m/s within 10 ms and the duct emptied. The position part comes after
    the XSPH correction, which zeroes ``ax``.
    """

    def loop(self, d_idx, s_idx, d_rho, d_arho, s_m, s_rho, s_ushift,
             s_vshift, s_wshift, DWIJ):
        d_arho[d_idx] -= d_rho[d_idx]*s_m[s_idx]/s_rho[s_idx]*(
            s_ushift[s_idx]*DWIJ[0] + s_vshift[s_idx]*DWIJ[1] +
            s_wshift[s_idx]*DWIJ[2])

    def post_loop(self, d_idx, d_arho, d_arho_shift, d_ax, d_ay, d_az,
                  d_ushift, d_vshift, d_wshift):
        d_arho[d_idx] += d_arho_shift[d_idx]
        d_ax[d_idx] += d_ushift[d_idx]
        d_ay[d_idx] += d_vshift[d_idx]
        d_az[d_idx] += d_wshift[d_idx]
