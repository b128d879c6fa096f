"""Time-step criteria, eqs. (21)-(23) of Wan et al. (2017).

PySPH's adaptive time step (``Integrator.compute_time_step``) takes

    dt = cfl * min(hmin / max(dt_cfl), sqrt(hmin / sqrt(max(dt_force))),
                   hmin / max(dt_visc))

over all particles, so eqs. (21)-(23) are obtained by storing, per particle,
``dt_cfl = c_i + max_j |mu_ij|`` (the velocity of eq. 22, in
``momentum.ArtificialViscosity``) and ``dt_force = |f_i|^2`` (eq. 21, here),
with ``cfl`` = C_CFL = 0.2 (eq. 23).
"""
from pysph.sph.equation import Equation


class TimeStepCriteria(Equation):
    r"""**Force time-step criterion**, eq. (21)

    .. math::

        \Delta t_f = \min_i \sqrt{h/|\mathbf{f}_i|}

    stored as ``dt_force`` :math:`= |\mathbf{f}_i|^2`. The viscous criterion,
    eq. (22), :math:`\Delta t_v = \min_i h/(c_i + \max_j |\mu_{ij}|)`, is
    recorded as ``dt_cfl`` by ``momentum.ArtificialViscosity`` in its pass
    over the pairs. Put this last in its group: ``post_loop`` reads the
    finished acceleration.
    """

    def post_loop(self, d_idx, d_au, d_av, d_aw, d_dt_force):
        d_dt_force[d_idx] = (d_au[d_idx]*d_au[d_idx] +
                             d_av[d_idx]*d_av[d_idx] +
                             d_aw[d_idx]*d_aw[d_idx])
