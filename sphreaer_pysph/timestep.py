"""Time-step criteria, eqs. (21)-(23) of Wan et al. (2017).

PySPH's adaptive time step (``Integrator.compute_time_step``) takes

    dt = cfl * min(hmin / max(dt_cfl), sqrt(hmin / sqrt(max(dt_force))),
                   hmin / max(dt_visc))

over all particles, so eqs. (21)-(23) are obtained by storing, per particle,
``dt_cfl = c_i + max_j |mu_ij|`` (the velocity of eq. 22) and
``dt_force = |f_i|^2`` (eq. 21), with ``cfl`` = C_CFL = 0.2 (eq. 23).
PySPH takes the smallest h and the largest criterion separately, which is
eq. (21)'s min_i sqrt(h_i/|f_i|) (and eq. 22's min over i) only while h is
the same for every particle: it is here (h = hdx dp, not evolved); a
variable h would make this step smaller than the paper's, never larger.
"""
from pysph.sph.equation import Equation


class TimeStepCriteria(Equation):
    r"""**Force and viscous time-step criteria**, eqs. (21) and (22)

    .. math::

        \Delta t_f = \min_i \sqrt{h/|\mathbf{f}_i|}, \qquad
        \Delta t_v = \min_i \frac{h}{c_i + \max_j |\mu_{ij}|}, \qquad
        \mu_{ij} = \frac{h\,\mathbf{u}_{ij}\cdot\mathbf{r}_{ij}}
                        {r_{ij}^2 + \eta^2}

    Put it last in its group: ``post_loop`` reads the finished acceleration.
    """

    def initialize(self, d_idx, d_cs, d_dt_cfl):
        d_dt_cfl[d_idx] = d_cs[d_idx]

    def loop(self, d_idx, d_cs, d_dt_cfl, VIJ, XIJ, HIJ, R2IJ, EPS):
        vijdotxij = VIJ[0]*XIJ[0] + VIJ[1]*XIJ[1] + VIJ[2]*XIJ[2]
        muij = fabs(HIJ*vijdotxij/(R2IJ + EPS))
        d_dt_cfl[d_idx] = max(d_dt_cfl[d_idx], d_cs[d_idx] + muij)

    def post_loop(self, d_idx, d_au, d_av, d_aw, d_dt_force):
        d_dt_force[d_idx] = (d_au[d_idx]*d_au[d_idx] +
                             d_av[d_idx]*d_av[d_idx] +
                             d_aw[d_idx]*d_aw[d_idx])
