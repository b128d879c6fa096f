"""Solid walls: fixed boundary particles (Section 3 of Wan et al. 2017).

Two ways to give the wall particles a pressure (``--wall-pressure``):

* ``dynamic`` (the paper's, the default): the wall's density evolves by the
  continuity equation (4) from the fluids around it (PySPH's
  ``ContinuityEquation`` with the wall as destination) and its pressure
  follows the water's equation of state (:class:`WallTaitEOS`);
* ``fluid``: the wall's pressure is extrapolated from the fluids around it
  at each evaluation, with the hydrostatic term (Adami, Hu & Adams 2012,
  :class:`WallPressureFromFluid`). It has no memory, so it cannot ratchet
  (docs/scenes.md, Walls).

``--wall-relaxation TAU`` adds to the dynamic walls a relaxation of their
density towards the one extrapolated from the fluid
(:class:`WallDensityRelaxation`), which bounds their ratchet.

The fluids see the walls through the ordinary pressure gradient and
artificial viscosity.
"""
from pysph.sph.equation import Equation

from .eos import TaitEOSBackground
from .integrator import VerletStep


class WallTaitEOS(TaitEOSBackground):
    r"""**Equation of state of the dynamic wall particles**

    The water's eq. (10), with the density kept at or above :math:`\rho_0`
    as in PySPH's ``TaitEOSHGCorrection`` (Hughes & Graham 2010): a wall
    never sucks fluid onto itself.
    """

    def loop(self, d_idx, d_rho, d_p, d_cs):
        if d_rho[d_idx] < self.rho0:
            d_rho[d_idx] = self.rho0
        ratio = d_rho[d_idx]/self.rho0
        d_p[d_idx] = self.B*(pow(ratio, self.gamma) - 1.0) + self.p_b
        d_cs[d_idx] = self.c0*pow(ratio, 0.5*(self.gamma - 1.0))


class WallStep(VerletStep):
    """Fixed wall particles: only the density is integrated, with the
    Verlet/Euler update of the water's density."""

    def stage1(self, d_idx, d_rho, d_rho0, d_arho, d_verlet_step, dt):
        if d_verlet_step[d_idx] < 0.5:
            rho_new = d_rho[d_idx] + dt*d_arho[d_idx]
        else:
            rho_new = d_rho0[d_idx] + 2.0*dt*d_arho[d_idx]
        d_rho0[d_idx] = d_rho[d_idx]
        d_rho[d_idx] = rho_new
        d_verlet_step[d_idx] += 1.0
        if d_verlet_step[d_idx] > 39.5:
            d_verlet_step[d_idx] = 0.0

    def stage2(self, d_idx):
        pass


class WallPressureFromFluid(Equation):
    r"""**Wall pressure extrapolated from the fluids** (Adami, Hu & Adams,
    J. Comput. Phys. 231 (2012) 7057, eqs. 27-28), for fixed walls

    .. math::

        p_w = \frac{\sum_f p_f W_{wf} + \mathbf{g}\cdot
              \sum_f \rho_f \mathbf{r}_{wf} W_{wf}}{\sum_f W_{wf}},
        \qquad
        \rho_w = \rho_0\left(\frac{p_w - p_b}{B} + 1\right)^{1/\gamma}

    over the fluid neighbours f of both phases (the pressure is continuous
    across the interface, the hydrostatic term takes each fluid's own
    density), with the water's eq. (10) inverted for the density, so that
    the wall's volume :math:`m_w/\rho_w` and sound speed follow its
    pressure. It is PySPH's ``SolidWallPressureBC`` (written for moving
    walls, without a background pressure) for fixed walls under the
    background pressure of eq. (10). A wall particle with no fluid
    neighbour is set to rest at :math:`p_b`.
    """

    def __init__(self, dest, sources, rho0, B, gamma, p_b=0.0, gx=0.0,
                 gy=0.0, gz=0.0):
        r"""
        Parameters
        ----------
        rho0, B, gamma, p_b : float
            the water's eq. (10): rest density (kg/m^3), reference and
            background pressures (Pa), exponent
        gx, gy, gz : float
            gravity (m/s^2)
        """
        self.rho0 = rho0
        self.B = B
        self.gamma = gamma
        self.p_b = p_b
        self.c0 = (gamma*B/rho0)**0.5
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super(WallPressureFromFluid, self).__init__(dest, sources)

    def initialize(self, d_idx, d_p, d_wij):
        d_p[d_idx] = 0.0
        d_wij[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_p, d_wij, s_p, s_rho, WIJ, XIJ):
        gdotxij = self.gx*XIJ[0] + self.gy*XIJ[1] + self.gz*XIJ[2]
        d_p[d_idx] += (s_p[s_idx] + s_rho[s_idx]*gdotxij)*WIJ
        d_wij[d_idx] += WIJ

    def post_loop(self, d_idx, d_p, d_wij, d_rho, d_cs):
        if d_wij[d_idx] > 1e-12:
            d_p[d_idx] = d_p[d_idx]/d_wij[d_idx]
        else:
            d_p[d_idx] = self.p_b
        # The inverse of eq. (10) needs a positive base; a tension of B
        # (175 kPa in the paper's water) is far beyond any flow here.
        ratio = max((d_p[d_idx] - self.p_b)/self.B + 1.0, 0.1)
        d_rho[d_idx] = self.rho0*pow(ratio, 1.0/self.gamma)
        d_cs[d_idx] = self.c0*pow(ratio, 0.5*(self.gamma - 1.0)/self.gamma)


class WallDensityRelaxation(Equation):
    r"""**Relaxation of the dynamic walls' density towards the fluids'**
    (``--wall-relaxation TAU``; not in the paper, which has no remedy)

    .. math::

        \left.\frac{d\rho_w}{dt}\right|_{\rm relax} =
            \frac{\rho_w^f - \rho_w}{\tau},
        \qquad
        \rho_w^f = \rho_0\left(\frac{p_w^f - p_b}{B} + 1\right)^{1/\gamma},

    added to the continuity rate of eq. (4) of each dynamic wall particle,
    with :math:`p_w^f` the pressure that :class:`WallPressureFromFluid`
    extrapolates from the fluid neighbours (hydrostatic term included). The
    continuity sum of a wall particle is one-sided, so where the flow turns
    (step edges) it does not vanish in a steady flow, and with the density
    kept at or above :math:`\rho_0` (:class:`WallTaitEOS`) the walls ratchet
    up without bound (docs/scenes.md, Walls). The relaxation bounds that
    drift at about rate x tau and leaves the wall's response to the fluid
    on times shorter than tau as it was: tau -> 0 gives the walls from the
    fluid, tau -> infinity the paper's. A wall particle with no fluid
    neighbour keeps its continuity rate.
    """

    def __init__(self, dest, sources, rho0, B, gamma, p_b, tau, gx=0.0,
                 gy=0.0, gz=0.0):
        r"""
        Parameters
        ----------
        rho0, B, gamma, p_b : float
            the water's eq. (10): rest density (kg/m^3), reference and
            background pressures (Pa), exponent
        tau : float
            relaxation time (s)
        gx, gy, gz : float
            gravity (m/s^2)
        """
        self.rho0 = rho0
        self.B = B
        self.gamma = gamma
        self.p_b = p_b
        self.tau = tau
        self.gx = gx
        self.gy = gy
        self.gz = gz
        super(WallDensityRelaxation, self).__init__(dest, sources)

    def initialize(self, d_idx, d_p_fluid, d_wij):
        d_p_fluid[d_idx] = 0.0
        d_wij[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_p_fluid, d_wij, s_p, s_rho, WIJ, XIJ):
        gdotxij = self.gx*XIJ[0] + self.gy*XIJ[1] + self.gz*XIJ[2]
        d_p_fluid[d_idx] += (s_p[s_idx] + s_rho[s_idx]*gdotxij)*WIJ
        d_wij[d_idx] += WIJ

    def post_loop(self, d_idx, d_p_fluid, d_wij, d_rho, d_arho):
        if d_wij[d_idx] > 1e-12:
            d_p_fluid[d_idx] = d_p_fluid[d_idx]/d_wij[d_idx]
            # as in WallPressureFromFluid: the inverse of eq. (10)
            ratio = max((d_p_fluid[d_idx] - self.p_b)/self.B + 1.0, 0.1)
            rho_f = self.rho0*pow(ratio, 1.0/self.gamma)
            d_arho[d_idx] += (rho_f - d_rho[d_idx])/self.tau
