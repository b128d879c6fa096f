"""Equation of state: the modified Tait equation (10) of Wan et al. (2017).

Wan, H., Li, R., Gualtieri, C., Yang, H., Feng, J. "Numerical Simulation of
Hydrodynamics and Reaeration over a Stepped Spillway by the SPH Method",
Water 9 (2017) 565.
"""
from pysph.sph.equation import Equation


class TaitEOSBackground(Equation):
    r"""**Modified Tait equation of state with background pressure**, eq. (10)

    .. math::

        p_i = B\left[\left(\frac{\rho_i}{\rho_0}\right)^\gamma - 1\right]
              + p_b, \qquad
        c_i = \sqrt{\frac{\gamma B}{\rho_0}}
              \left(\frac{\rho_i}{\rho_0}\right)^{(\gamma - 1)/2}

    One instance per phase: water (:math:`\rho_0 = 1000`, :math:`\gamma=7`)
    and air (:math:`\rho_0 = 1.09`, :math:`\gamma = 1.4`), both with the
    water's :math:`B = \rho_{0w} c_{0w}^2/\gamma_w` in the paper's setting.

    The cohesion part :math:`-\alpha_c \rho^2` of eq. (10) is not added to
    ``p``: it acts through its own force, eq. (12)
    (:class:`sphreaer_pysph.momentum.Cohesion`); adding it here as well would
    count it twice.
    """

    def __init__(self, dest, sources, rho0, B, gamma, p_b=0.0):
        r"""
        Parameters
        ----------
        rho0 : float
            reference density of the phase (kg/m^3)
        B : float
            reference pressure (Pa)
        gamma : float
            isentropic exponent of the phase
        p_b : float
            background pressure (Pa)
        """
        self.rho0 = rho0
        self.B = B
        self.gamma = gamma
        self.p_b = p_b
        self.c0 = (gamma*B/rho0)**0.5
        super(TaitEOSBackground, self).__init__(dest, sources)

    def loop(self, d_idx, d_rho, d_p, d_cs):
        ratio = d_rho[d_idx]/self.rho0
        d_p[d_idx] = self.B*(pow(ratio, self.gamma) - 1.0) + self.p_b
        d_cs[d_idx] = self.c0*pow(ratio, 0.5*(self.gamma - 1.0))


def reference_sound_speed(u_max, depth, g=9.81):
    r"""**The water's reference sound speed**, eq. (11)

    .. math::

        c_{0w} = 10 \max\left(U_{w\max}, \sqrt{g L_w}\right)

    with :math:`U_{w\max}` the water's largest speed and :math:`L_w` the
    water depth of the flow field (m): the Mach number is then at most 0.1,
    so that the density varies by about :math:`(U/c_{0w})^2 < 1\,\%`.
    The scenes take ``c0_water`` from Tables 1 and 3 (28 and 35 m/s) and
    their results.json's ``mach`` measures :math:`U_{w\max}` of the run
    against it (docs/results.md).
    """
    values = dict(u_max=u_max, depth=depth, g=g)
    for name, value in values.items():
        if not 0 <= value < float('inf'):
            raise ValueError('%s must be >= 0 and finite, got %r'
                             % (name, value))
    return 10.0*max(u_max, (g*depth)**0.5)
