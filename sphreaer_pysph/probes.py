"""Probes of the spillway scenes, computed from PySPH output files.

Analysis apart from simulation: everything here reads saved particle data
(``pysph.solver.utils.load``), so ``sphreaer report`` recomputes it for a
finished or interrupted run.

Point values are SPH (Shepard) interpolations with the model's kernel,
WendlandQuintic in 2-D with support 2h, written in NumPy: the probes are a
few hundred points, and a direct sum over the particles is exact and needs
no compiled code (PySPH's ``Interpolator`` would compile an equation set).

At a point x the water fraction, the DO and the velocity are

.. math::

    \\phi_w = \\frac{\\sum_{water} V_j W_j}{\\sum_{water, air} V_j W_j},\\qquad
    C = \\frac{\\sum_{water} V_j C_j W_j}{\\sum_{water} V_j W_j},\\qquad
    \\mathbf{u} = \\frac{\\sum_{water} V_j \\mathbf{u}_j W_j}
                      {\\sum_{water} V_j W_j}

with :math:`V_j = m_j/\\rho_j`; a sample counts as in the water when
:math:`\\phi_w \\ge 1/2`.
"""
import math

import numpy as np

#: Table 4 of the paper: DO (mg/L) at points 2..7.
TABLE4_EXPERIMENT = (2.94, 3.40, 4.01, 4.32, 4.91, 5.31)
TABLE4_PAPER_SPH = (2.12, 3.21, 3.74, 4.62, 4.92, 5.02)
#: Table 5: r'' = (Cs - Cu)/(Cs - Cd).
TABLE5_EXPERIMENT = 1.78
TABLE5_PAPER_SPH = 1.68

WATER_ARRAYS = ('water',)
AIR_ARRAYS = ('air',)


def wendland_quintic(r, h):
    """PySPH's 2-D WendlandQuintic: 7/(4 pi h^2) (1 - q/2)^4 (2q + 1),
    q = r/h < 2."""
    q = r/h
    w = np.where(q < 2.0, (1.0 - 0.5*q)**4*(2.0*q + 1.0), 0.0)
    return 7.0/(4.0*math.pi*h*h)*w


def kernel_sums(px, py, x, y, h, weights, chunk=256):
    """For each probe point (px, py): the sums sum_j weights[k][j] W(p - x_j)
    for every row k of ``weights`` (shape (K, N)); direct, in chunks of
    probe points. Returns an array (K, P)."""
    px, py = np.atleast_1d(px), np.atleast_1d(py)
    weights = np.atleast_2d(weights)
    out = np.zeros((weights.shape[0], px.size))
    if x.size == 0:
        return out
    # only particles within the bounding box of the probes (+2h) matter
    pad = 2.0*np.max(h)
    box = ((x > px.min() - pad) & (x < px.max() + pad) &
           (y > py.min() - pad) & (y < py.max() + pad))
    x, y, h, weights = x[box], y[box], h[box], weights[:, box]
    for a in range(0, px.size, chunk):
        dx = px[a:a + chunk, None] - x[None, :]
        dy = py[a:a + chunk, None] - y[None, :]
        W = wendland_quintic(np.hypot(dx, dy), h[None, :])
        out[:, a:a + chunk] = weights @ W.T
    return out


def sample(arrays, px, py):
    """Water fraction, DO and water velocity at the points (px, py) from
    one output's ``arrays`` (a dict name -> ParticleArray). Returns a dict
    of arrays: ``phi`` (water fraction), ``C`` (NaN without DO), ``u``,
    ``v``, ``in_water`` (phi >= 1/2), and the kernel sums of the volumes
    behind them: ``water_volume`` (sum over the water of V W) and
    ``fluid_volume`` (over both phases: 1 in an ordered fluid whose
    kernel no wall cuts)."""
    px, py = np.atleast_1d(px).astype(float), np.atleast_1d(py).astype(float)

    def gather(names, props):
        cols = dict((p, []) for p in props)
        for name in names:
            pa = arrays.get(name)
            if pa is None or pa.get_number_of_particles() == 0:
                continue
            for p in props:
                if p in pa.properties:
                    cols[p].append(pa.get(p))
                else:
                    cols[p].append(np.full(pa.get_number_of_particles(),
                                           np.nan))
        return dict((p, np.concatenate(v) if v else np.zeros(0))
                    for p, v in cols.items())

    w = gather(WATER_ARRAYS, ['x', 'y', 'h', 'm', 'rho', 'u', 'v', 'C'])
    a = gather(AIR_ARRAYS, ['x', 'y', 'h', 'm', 'rho'])
    Vw = w['m']/w['rho'] if w['x'].size else w['x']
    Va = a['m']/a['rho'] if a['x'].size else a['x']
    # a water particle without a finite C (no DO in the run, or a blown-up
    # state's) makes the DO NaN at the probes within its reach only
    bad_C = ~np.isfinite(w['C'])
    C = np.where(bad_C, 0.0, w['C'])
    sw = kernel_sums(px, py, w['x'], w['y'], w['h'],
                     np.vstack([Vw, Vw*C, Vw*w['u'], Vw*w['v'],
                                Vw*bad_C]))
    sa = kernel_sums(px, py, a['x'], a['y'], a['h'], Va[None, :])[0]
    total = sw[0] + sa
    with np.errstate(invalid='ignore', divide='ignore'):
        phi = np.where(total > 0, sw[0]/total, 0.0)
        Cp = np.where((sw[0] > 0) & (sw[4] == 0), sw[1]/sw[0], np.nan)
        u = np.where(sw[0] > 0, sw[2]/sw[0], np.nan)
        v = np.where(sw[0] > 0, sw[3]/sw[0], np.nan)
    return dict(phi=phi, C=Cp, u=u, v=v, in_water=phi >= 0.5,
                water_volume=sw[0], fluid_volume=total)


def _holding_particles(arrays, names):
    """The arrays named ``names`` that are there and hold particles."""
    return [arrays[n] for n in names
            if n in arrays and arrays[n].get_number_of_particles() > 0]


def bulk_do(outputs, px, py, tx, ty):
    """The flux-weighted ("mixing-cup") DO of the water crossing the line
    of points (px, py), over the outputs ``outputs`` (a list of ``arrays``
    dicts): sum over outputs and points of phi u_t C over the sum of phi
    u_t, u_t = (u, v) . (tx, ty) the velocity along the flow (the line's
    tangent normal to it), phi the water fraction (:func:`sample`). It is
    the DO of a sample of the whole flow passing the section, with no
    depth to choose; points without water (phi = 0) weigh nothing. Returns
    (C_bulk, water flux per unit width averaged over the outputs, in units
    of the line's spacing: multiply by it for m^2/s); C_bulk is NaN where
    no water crossed, or where the water carries no DO (as
    :func:`sample`'s C)."""
    num = den = 0.0
    has_do = True
    for arrays in outputs:
        s = sample(arrays, px, py)
        ut = np.nan_to_num(s['u'])*tx + np.nan_to_num(s['v'])*ty
        flux = s['phi']*ut
        # C is finite wherever water is, unless the water has no DO
        has_do = has_do and bool(np.all(np.isfinite(s['C'][flux != 0])))
        num += float(np.sum(flux*np.nan_to_num(s['C'])))
        den += float(np.sum(flux))
    C = num/den if den > 0 and has_do else float('nan')
    return C, den/max(len(outputs), 1)


def section_do(outputs, origin, normal, tangent, width, length,
               start=0.0, names=WATER_ARRAYS):
    """The flux-weighted ("mixing-cup") DO of the water crossing a section,
    from the particles themselves: over the outputs ``outputs`` (a list of
    ``arrays`` dicts), the water particles within ``width``/2 of the line
    from ``origin`` along the unit ``normal`` (at distances ``start`` to
    ``length`` along it: a negative ``start`` reaches behind the origin,
    so that each line of the strip parallel to the section starts in the
    wall, as the section does), sum of V u_t C over the sum of V u_t, u_t
    the velocity along the unit ``tangent`` (the flow's direction, normal
    to the line) and V = m/rho. Returns (C, the water's discharge across the
    section per unit width averaged over the outputs, m^2/s; the box
    filter of :func:`section_discharge`, exact for a uniform flow). C is
    NaN where no water crossed, or where the water carries no DO.

    :func:`bulk_do` samples phi u_t C on points of the line with the
    kernel, and phi u_t is the water's smoothed flux divided by the
    kernel sum of the fluid's volumes, which is not 1 in the chute's
    disordered flow (nor where the wall cuts the kernel): its flux is
    biased, +9 % at dp = 0.006's crest and +5 % to -17 % of q along its
    chute, where these particle sums carry q within 4 %
    (docs/accuracy_cost.md, stop 44). Here there is no kernel and no water
    fraction: each particle is counted once with its own volume."""
    ox, oy = origin
    nx, ny = normal
    tx, ty = tangent
    num = den = 0.0
    has_do = True
    for arrays in outputs:
        for pa in _holding_particles(arrays, names):
            x, y = pa.get('x') - ox, pa.get('y') - oy
            along = x*nx + y*ny
            near = (np.abs(x*tx + y*ty) < 0.5*width) & \
                (along >= start) & (along <= length)
            if not np.any(near):
                continue
            flux = (pa.get('m')[near]/pa.get('rho')[near] *
                    (pa.get('u')[near]*tx + pa.get('v')[near]*ty))
            C = pa.get('C')[near] if 'C' in pa.properties else \
                np.full(flux.size, np.nan)
            has_do = has_do and bool(np.all(np.isfinite(C)))
            num += float(np.sum(flux*np.nan_to_num(C)))
            den += float(np.sum(flux))
    C = num/den if den > 0 and has_do else float('nan')
    return C, den/width/max(len(outputs), 1)


def section_discharge(arrays, x_section, width, names=WATER_ARRAYS):
    """Discharge per unit width (m^2/s) through the vertical section at
    ``x_section``: (1/width) sum of V_j u_j over the water particles within
    width/2 of it (a box-filtered flux, exact for a uniform flow).
    :func:`section_do`'s discharge across the whole vertical, written out
    so that it reads x and u only: a blown-up output's non-finite y or v
    (scripts/chute_state.py reads every output) does not enter it."""
    q = 0.0
    for pa in _holding_particles(arrays, names):
        near = np.abs(pa.get('x') - x_section) < 0.5*width
        q += float(np.sum(pa.get('m')[near]/pa.get('rho')[near] *
                          pa.get('u')[near]))
    return q/width


def water_upstream(arrays, x_section, names=WATER_ARRAYS):
    """Mass per unit width (kg/m) of the water upstream of (x <) the
    vertical section at ``x_section``."""
    return sum(float(np.sum(pa.get('m')[pa.get('x') < x_section]))
               for pa in _holding_particles(arrays, names))


def discharge_from_storage(t, mass_in, mass_upstream, rho0):
    """Discharge per unit width (m^2/s) through a section by conservation
    of the water upstream of it: the least-squares slope over ``t`` of the
    mass fed (kg/m, cumulative) minus the mass stored upstream, over rho0.

    The inflow feeds whole columns of particles, so the stored mass alone
    jumps by a column (about 1 kg/m in the scenes) at each feed; the
    difference does not, and its slope is the flux through the section
    whether or not the reservoir is steady. Where it agrees with the
    section's flux (``section_discharge``) the latter is unbiased; where
    both fall short of the inflow the water upstream is still rising."""
    t = np.asarray(t, dtype=float)
    passed = np.asarray(mass_in, dtype=float) - \
        np.asarray(mass_upstream, dtype=float)
    return float(np.polyfit(t, passed, 1)[0])/rho0


def averaging_window(times, average_from=None, fraction=0.4, t_start=None):
    """Indices of the output times used for the time averages: those at or
    after ``average_from``, or the last ``fraction`` of the run from
    ``t_start`` (default the first output; a restarted run's folder may
    start later than its run)."""
    times = np.asarray(times)
    if len(times) == 0:
        return np.zeros(0, dtype=int)
    if t_start is None:
        t_start = times[0]
    if average_from is None:
        average_from = times[-1] - fraction*(times[-1] - t_start)
    return np.nonzero(times >= average_from - 1e-12)[0]


def masked_mean(values, mask, axis=0):
    """Mean of ``values`` where ``mask`` along ``axis`` (NaN where none),
    and the fraction of samples used."""
    values = np.where(mask, values, 0.0)
    n = mask.sum(axis=axis)
    with np.errstate(invalid='ignore', divide='ignore'):
        mean = np.where(n > 0, values.sum(axis=axis)/np.maximum(n, 1),
                        np.nan)
    return mean, n/float(mask.shape[axis])


# -- DO numbers of Table 5 and their 20 C equivalents ----------------------
def deficit_ratio(Cs, Cu, Cd):
    """r'' = (Cs - Cu)/(Cs - Cd) of Table 5 (Cd: DO at the toe)."""
    return (Cs - Cu)/(Cs - Cd)


def transfer_efficiency(Cs, Cu, Cd):
    """E = (Cd - Cu)/(Cs - Cu) = 1 - 1/r'': the fraction of the deficit the
    spillway removes (Gulliver, Thene & Rindels 1990)."""
    return (Cd - Cu)/(Cs - Cu)


def fit_theta(theta_run, r_run, r_target=None):
    """theta of eq. (20) that turns the run's r'' (made with
    ``theta_run``) into ``r_target`` (default Table 5's experiment).

    The interfacial source is K A_t (Cs - C) with K proportional to theta and
    independent of C, and the DO is passive; so for water that reaches the
    toe without mixing, ln r'' = theta int K/theta A_t dt is proportional to
    theta, and theta_fit = theta_run ln r_target/ln r_run. Diffusion between
    parcels with different exposures makes this approximate: a run at
    theta_fit is the check, and its other points are the predictions
    (issue 4's protocol: theta is fitted on r'' alone)."""
    if r_target is None:
        r_target = TABLE5_EXPERIMENT
    if not (r_run > 1 and r_target > 1):
        raise ValueError("r'' must be > 1 to fit theta (run %r, target %r)"
                         % (r_run, r_target))
    return theta_run*np.log(r_target)/np.log(r_run)


def saturation_do(T_celsius):
    """Saturation DO of fresh water at 1 atm (mg/L), APHA Standard Methods
    4500-O (Benson & Krause 1984):
    ln Cs = -139.34411 + 1.575701e5/T - 6.642308e7/T^2 + 1.243800e10/T^3
    - 8.621949e11/T^4, T in kelvin."""
    T = np.asarray(T_celsius, dtype=float) + 273.15
    return np.exp(-139.34411 + 1.575701e5/T - 6.642308e7/T**2 +
                  1.243800e10/T**3 - 8.621949e11/T**4)


def water_temperature(Cs, lo=0.0, hi=40.0):
    """The water temperature (C) at which :func:`saturation_do` is ``Cs``
    (bisection; Cs falls with T)."""
    if not saturation_do(hi) <= Cs <= saturation_do(lo):
        raise ValueError('Cs = %g mg/L is outside 0..40 C' % Cs)
    for _ in range(60):
        mid = 0.5*(lo + hi)
        if saturation_do(mid) > Cs:
            lo = mid
        else:
            hi = mid
    return 0.5*(lo + hi)


def efficiency_at_20C(E, T_celsius):
    """Gulliver et al. (1990): 1 - E20 = (1 - E)^(1/f),
    f = 1 + 2.1e-2 (T - 20) + 8.26e-5 (T - 20)^2."""
    d = T_celsius - 20.0
    f = 1.0 + 2.103e-2*d + 8.261e-5*d*d
    return 1.0 - (1.0 - E)**(1.0/f)


def table4_errors(do_points_2_to_7, reference=TABLE4_EXPERIMENT):
    """Relative errors against Table 4's experiment, their mean |.| and the
    worst |.|."""
    c = np.asarray(do_points_2_to_7, dtype=float)
    ref = np.asarray(reference, dtype=float)
    rel = (c - ref)/ref
    return dict(relative=rel.tolist(), mean_abs=float(np.mean(np.abs(rel))),
                worst_abs=float(np.max(np.abs(rel))))


# -- velocity profiles and the inception of aeration -----------------------
def clear_water_depth(y, air_fraction):
    """Y90 (the first y where the air fraction reaches 0.9) and the
    equivalent clear-water depth d = integral_0^Y90 (1 - C) dy (Chanson)."""
    y = np.asarray(y)
    c = np.asarray(air_fraction)
    above = np.nonzero(c >= 0.9)[0]
    if len(above) == 0:
        return float('nan'), float('nan')
    j = above[0]
    if j == 0:
        return 0.0, 0.0
    # linear interpolation of Y90 between samples j-1 and j
    y90 = y[j - 1] + (0.9 - c[j - 1])*(y[j] - y[j - 1])/(c[j] - c[j - 1])
    yy = np.concatenate([y[:j], [y90]])
    cc = np.concatenate([c[:j], [0.9]])
    return float(y90), float(np.trapezoid(1.0 - cc, yy))


def inception_step(steps, y, air_fraction, threshold=0.05, min_depth=0.0):
    """The step of the inception of free-surface aeration: the first step
    (in ``steps`` order) whose time-averaged air fraction at half its
    clear-water depth d/2 (:func:`clear_water_depth`) is >= ``threshold``:
    air has entered the body of the flow, not just the kernel-smoothed free
    surface (at d/2 the surface is >= 2h away once d >= 4h: pass
    ``min_depth`` = 4h to skip the steps where that does not hold). None if
    no step is aerated. ``air_fraction`` has one row per step."""
    for k, c in zip(steps, air_fraction):
        y90, d = clear_water_depth(y, c)
        if not np.isfinite(d) or d <= 0 or d < min_depth:
            continue
        if np.interp(0.5*d, y, c) >= threshold:
            return int(k)
    return None
