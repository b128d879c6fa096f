"""Particle arrays for the scenes: one array per phase, in PySPH's layout."""
import numpy as np
from pysph.base.utils import get_particle_array


def lattice(xmin, xmax, ymin, ymax, dp):
    """Cell-centred points of spacing dp filling [xmin, xmax] x [ymin, ymax]
    (adjacent blocks built this way never share a row, unlike
    ``pysph.tools.geometry.get_2d_block``)."""
    x, y = np.mgrid[xmin + 0.5*dp:xmax:dp, ymin + 0.5*dp:ymax:dp]
    return x.ravel(), y.ravel()


def make_phase(name, x, y, rho, dp, hdx, rho0=None, **props):
    """A particle array of one phase: mass rho0 dp^2 (per unit width),
    h = hdx dp and density ``rho`` (a scalar or one value per particle)."""
    rho0 = np.max(rho) if rho0 is None else rho0
    x = np.asarray(x, dtype=float)
    rho = np.broadcast_to(np.asarray(rho, dtype=float), x.shape).copy()
    # arrays, not scalars: an empty phase (an outlet buffer) has no particle
    return get_particle_array(name=name, x=x, y=np.asarray(y, dtype=float),
                              m=np.full(x.shape, rho0*dp*dp),
                              h=np.full(x.shape, hdx*dp), rho=rho, **props)


def tait_density(scheme, pressure, rho0, B, gamma):
    """Density at which eq. (10) gives ``pressure`` (the cohesion aside)."""
    ratio = (np.asarray(pressure) - scheme.background_pressure)/B + 1.0
    return rho0*np.power(np.maximum(ratio, 1e-12), 1.0/gamma)


def hydrostatic_water_density(scheme, depth, g=9.8):
    """Water density of a hydrostatic column at ``depth`` below a free
    surface at the background pressure."""
    p = scheme.background_pressure + scheme.rho0_water*g*np.asarray(depth)
    return tait_density(scheme, p, scheme.rho0_water, scheme.B,
                        scheme.gamma_water)
