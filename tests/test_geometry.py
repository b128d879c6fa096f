"""Geometry of the two validation scenes (sphreaer_pysph.geometry).

Expected numbers are computed by hand from the paper (Sections 4.1 and 5.1,
Table 2) and written out here, not taken from the module.
"""
import math

import numpy as np
import pytest

from sphreaer_pysph.geometry import (ChansonChute, ChengSpillway,
                                     CHENG_POINTS_FILE, cell_lattice,
                                     critical_depth, critical_velocity,
                                     load_cheng_points)


@pytest.fixture(scope='module')
def chanson():
    return ChansonChute()


@pytest.fixture(scope='module')
def cheng():
    return ChengSpillway()


def nearest(px, py, qx, qy, chunk=1000):
    """Distance from each p to the nearest q (chunked brute force)."""
    out = np.empty(len(px))
    for s in range(0, len(px), chunk):
        dx = px[s:s + chunk, None] - qx[None, :]
        dy = py[s:s + chunk, None] - qy[None, :]
        out[s:s + chunk] = np.sqrt((dx*dx + dy*dy).min(axis=1))
    return out


def min_pair(x, y, chunk=1000):
    """Smallest distance between two distinct points."""
    best = np.inf
    for s in range(0, len(x), chunk):
        dx = x[s:s + chunk, None] - x[None, :]
        dy = y[s:s + chunk, None] - y[None, :]
        d = np.sqrt(dx*dx + dy*dy)
        d[np.arange(d.shape[0]), s + np.arange(d.shape[0])] = np.inf
        best = min(best, d.min())
    return best


# ---------------------------------------------------------------------------
# Critical flow
# ---------------------------------------------------------------------------
def test_critical_depth_and_velocity():
    # (0.058^2/9.8)^(1/3) = (3.4328e-4)^(1/3) = 0.070018 m,
    # (9.8 x 0.058)^(1/3) = 0.5684^(1/3) = 0.82836 m/s
    assert critical_depth(0.058) == pytest.approx(0.070018, rel=1e-4)
    assert critical_velocity(0.058) == pytest.approx(0.82836, rel=1e-4)
    # (0.0168^2/9.8)^(1/3) = (2.88e-5)^(1/3) = 0.030652 m,
    # (9.8 x 0.0168)^(1/3) = 0.16464^(1/3) = 0.54808 m/s
    assert critical_depth(0.0168) == pytest.approx(0.030652, rel=1e-4)
    assert critical_velocity(0.0168) == pytest.approx(0.54808, rel=1e-4)


def test_scene_critical_numbers(chanson, cheng):
    assert chanson.dc == pytest.approx(0.070018, rel=1e-4)
    assert chanson.Uc == pytest.approx(0.82836, rel=1e-4)
    assert chanson.dc == pytest.approx(chanson.paper_hc, abs=1e-3)
    # the paper's Uc = 0.668 m/s is not (g q)^(1/3)
    assert abs(chanson.Uc - chanson.paper_Uc) > 0.15
    assert cheng.dc == pytest.approx(0.030652, rel=1e-4)
    assert cheng.Uc == pytest.approx(0.54808, rel=1e-4)
    # nor is Cheng's "hc about 0.14 m" the critical depth of q = 0.0168
    assert cheng.paper_hc/cheng.dc > 4
    # upstream heads: 1.5 dc
    assert chanson.upstream_head == pytest.approx(0.105027, rel=1e-4)
    assert cheng.upstream_head == pytest.approx(0.045979, rel=1e-4)


# ---------------------------------------------------------------------------
# Cheng: the WES crest
# ---------------------------------------------------------------------------
def test_wes_curve_in_centimetres_passes_through_T():
    # 0.0304 x 41.45^1.85 = 0.0304 x 982.70 = 29.874 cm
    assert ChengSpillway.wes_y_cm(41.45) == pytest.approx(29.87, rel=1e-3)
    # dy/dx = 1.85 x 0.0304 x 41.45^0.85 = 0.05624 x 23.709 = 1.33334
    assert ChengSpillway.wes_slope_cm(41.45) == pytest.approx(4/3, rel=1e-3)
    # read in metres the same curve misses T by a factor 50
    assert 0.0304*0.4145**1.85 == pytest.approx(0.00596, rel=1e-2)
    assert ChengSpillway.wes_y(0.4145) == pytest.approx(0.2987, rel=1e-3)


def test_wes_design_head_and_tangent_point():
    # y = x^1.85/(2 Hd^0.85): Hd = (1/0.0608)^(1/0.85) = 26.959 cm
    assert ChengSpillway.wes_design_head_cm() == pytest.approx(26.959,
                                                               rel=1e-4)
    # slope 4/3 where (x/Hd)^0.85 = 8/(3 x 1.85): x = 1.5375 Hd = 41.450 cm
    Hd = ChengSpillway.wes_design_head_cm()
    assert Hd*(8/(3*1.85))**(1/0.85) == pytest.approx(41.45, rel=1e-3)


def test_cheng_profile_at_T(cheng):
    xT, yT = cheng.tangent_point
    assert (xT, yT) == pytest.approx((0.4145, 1.32), abs=1e-12)
    # crest at 40 x 0.033 + 0.29874 = 1.61874 m above the toe
    assert cheng.crest_elevation == pytest.approx(1.61874, abs=1e-5)
    assert cheng.surface(0.0) == pytest.approx(1.61874, abs=1e-5)
    # the profile reaches T with the slope 4/3 (value and slope, 1e-3)
    assert cheng.surface(xT) == pytest.approx(cheng.crest_elevation - 0.2987,
                                              rel=1e-3)
    dx = 2e-3
    slope = (cheng.surface(xT - dx) - cheng.surface(xT))/dx
    # chord slope over the last 2 mm of the curve: 4/3 - y''dx/2 = 1.3311
    assert slope == pytest.approx(1.3311, rel=2e-3)
    # the surface drops by one step right after T (the first riser)
    assert cheng.surface(xT + 1e-6) == pytest.approx(1.32 - 0.033, abs=1e-9)


def test_cheng_upstream_quadrant(cheng):
    Hd = 0.26959
    assert cheng.design_head == pytest.approx(Hd, rel=1e-4)
    # three arcs end at 0.2818 Hd upstream, 0.136 Hd below the crest
    assert cheng.face_x == pytest.approx(-0.2818*Hd, rel=1e-3)
    assert cheng.crest_elevation - cheng.face_top == pytest.approx(
        0.136*Hd, rel=2e-3)
    # first arc R = 0.5 Hd centred below the crest: at x = -0.1 Hd,
    # y = crest - 0.5 Hd + sqrt(0.25 - 0.01) Hd = crest - 0.010102 Hd
    assert cheng.surface(-0.1*Hd) == pytest.approx(
        cheng.crest_elevation - 0.010102*Hd, abs=2e-5)
    # vertical face below it, down to the tank floor 0.8 m under the pool
    assert cheng.surface(cheng.face_x - 1e-6) == pytest.approx(
        cheng.pool_level - 0.8, abs=1e-12)
    assert cheng.reservoir_floor == pytest.approx(1.61874 + 0.045979 - 0.8,
                                                  abs=1e-5)


# ---------------------------------------------------------------------------
# Steps
# ---------------------------------------------------------------------------
def check_steps(geom, n, h, l):
    E = np.array(geom.step_edges())
    assert E.shape == (n, 2)
    dE = np.diff(np.vstack([geom.chute_start, E]), axis=0)
    assert np.allclose(dE[:, 0], l, atol=1e-12)
    assert np.allclose(dE[:, 1], -h, atol=1e-12)
    for k, (x, y) in enumerate(E[:-1]):
        # an outer corner: the tread ends at the edge, the riser drops h
        assert geom.surface(x) == pytest.approx(y, abs=1e-12)
        assert geom.surface(x - 0.5*l) == pytest.approx(y, abs=1e-12)
        assert geom.surface(x + 1e-7) == pytest.approx(y - h, abs=1e-12)
    # the last edge is the toe, on the floor at y = 0
    assert tuple(E[-1]) == pytest.approx(geom.toe)
    assert E[-1, 1] == pytest.approx(0.0, abs=1e-12)
    assert geom.surface(E[-1, 0] + 0.01) == pytest.approx(0.0, abs=1e-12)
    return E


def test_chanson_steps(chanson):
    E = check_steps(chanson, 9, 0.1, 0.25)
    # atan(0.1/0.25) = atan(0.4) = 21.801 degrees
    assert chanson.chute_angle == pytest.approx(21.801, abs=1e-3)
    assert math.degrees(math.atan2(E[0, 1] - E[-1, 1], E[-1, 0] - E[0, 0])) \
        == pytest.approx(21.801, abs=1e-3)
    # E_1 = (0.85, 0.8), E_9 = toe = (2.85, 0)
    assert tuple(E[0]) == pytest.approx((0.85, 0.8), abs=1e-12)
    assert tuple(E[-1]) == pytest.approx((2.85, 0.0), abs=1e-12)


def test_chanson_weir(chanson):
    r = 0.057
    zc = 0.9
    assert chanson.crest_elevation == pytest.approx(zc)
    # vertical upstream face at x = 0: reservoir floor 0.3 m below the crest
    assert chanson.surface(-1e-6) == pytest.approx(0.6, abs=1e-12)
    assert chanson.surface(0.0) == pytest.approx(zc - r, abs=1e-12)
    # quarter circle r = 0.057: at x = r/2 the height is
    # zc - r + sqrt(r^2 - (r/2)^2) = 0.9 - 0.057 + 0.049363 = 0.892363
    assert chanson.surface(0.0285) == pytest.approx(0.892363, abs=2e-5)
    assert chanson.surface(0.01) == pytest.approx(
        zc - r + math.sqrt(r*r - 0.047**2), abs=2e-5)
    # flat crest from x = r to the brink at x = 0.6 (weir 0.6 m long)
    xs = np.linspace(r, 0.6, 50)
    assert np.allclose(chanson.surface(xs), zc, atol=1e-12)
    assert chanson.surface(0.6 + 1e-7) == pytest.approx(zc - 0.1, abs=1e-12)
    assert chanson.weir_brink == pytest.approx((0.6, 0.9))
    # the weir length is the brink minus the upstream face, both corners
    # of the wall's own profile: the face rises from the reservoir's floor
    # to the rounded corner at x = 0, the brink is a vertex at x = 0.6
    faces = sorted(y for x, y in chanson.profile.vertices if abs(x) < 1e-12)
    assert faces[0] == pytest.approx(0.6, abs=1e-12)
    assert faces[-1] == pytest.approx(zc - r, abs=1e-12)
    assert any(abs(x - 0.6) < 1e-12 and abs(y - zc) < 1e-12
               for x, y in chanson.profile.vertices)


def test_cheng_steps_on_the_design_slope(cheng):
    E = check_steps(cheng, 40, 0.033, 0.02475)
    # the edges lie on the 1:0.75 line through T: slope 4/3, 53.130 deg
    assert cheng.chute_slope == pytest.approx(4/3, rel=1e-12)
    assert cheng.chute_angle == pytest.approx(53.130, abs=1e-3)
    xT, yT = 0.4145, 1.32
    assert np.allclose(E[:, 1], yT - (E[:, 0] - xT)*4/3, atol=1e-12)
    # 40 x 0.033 = 1.32 m of steps, toe at x = 0.4145 + 40 x 0.02475
    assert tuple(E[-1]) == pytest.approx((1.4045, 0.0), abs=1e-12)
    # the printed tread 0.025 m is 1 % longer than 0.75 x 0.033
    assert cheng.table_step[1]/cheng.step_length - 1 == pytest.approx(
        0.0101, abs=1e-4)


def test_cheng_printed_steps_mismatch():
    g = ChengSpillway(dp=0.008, step_length=0.025)
    E = check_steps(g, 40, 0.033, 0.025)
    # 0.033/0.025 = 1.32, not 4/3: the edges fall on a 52.85 deg line and
    # the 39th edge is 39 x (0.025 x 4/3 - 0.033) = 0.0130 m above the
    # 1:0.75 line through T
    assert g.chute_angle == pytest.approx(52.853, abs=1e-3)
    above = E[38, 1] - (1.32 - (E[38, 0] - 0.4145)*4/3)
    assert above == pytest.approx(0.0130, abs=1e-4)


# ---------------------------------------------------------------------------
# Walls
# ---------------------------------------------------------------------------
def profile_is_single_valued(geom):
    P = geom.profile.vertices
    assert np.all(np.diff(P[:, 0]) >= -1e-12)
    x = np.linspace(*geom.bounds()[:2], 2001)
    y = geom.surface(x)
    assert np.all(np.isfinite(y))
    assert np.all(geom.inside_solid(x, y - 1e-9))
    assert not np.any(geom.inside_solid(x, y + 1e-9))


def check_walls(geom, layers=3):
    dp = geom.dp
    x, y, k = geom.wall_points_with_layer(layers)
    assert set(np.unique(k)) == set(range(layers))
    # no wall particle in the fluid; rows at depths (k + 1/2) dp, so the
    # walls are layers*dp thick (to 2 % of dp: a particle put on the chord
    # across the corner an offset gets where the WES upstream arc of radius
    # 0.04 Hd = 1.35 dp at dp = 0.008 is tighter than the depth 1.5 dp)
    assert np.all(geom.inside_solid(x, y))
    sd = geom.signed_distance(x, y)
    assert np.all(sd <= -0.49*dp)
    assert np.all(np.abs(-sd - (k + 0.5)*dp) < 0.02*dp)
    # closed: every point of the surface (sampled every dp/4) has a wall
    # particle within 0.75 dp; the bound of a lattice row at dp/2 depth
    # spaced <= dp is sqrt(0.5^2 + 0.5^2) = 0.7071 dp (also at the
    # square corners of the step edges)
    sx, sy = geom.profile.sample(dp/4)
    gap = nearest(sx, sy, x, y)
    assert gap.max() <= 0.75*dp
    # particles are not packed: >= 0.7 dp apart (inner corners, curves)
    assert min_pair(x, y) >= 0.7*dp
    return x, y, k, gap


def test_chanson_walls(chanson):
    profile_is_single_valued(chanson)
    x, y, k, gap = check_walls(chanson)
    assert gap.max() == pytest.approx(math.sqrt(0.5)*chanson.dp, rel=1e-3)
    # the walls follow the whole profile: about 3 x length/dp particles
    n = 3*chanson.profile.length/chanson.dp
    assert 0.95*n < x.size < 1.05*n


def test_cheng_walls(cheng):
    profile_is_single_valued(cheng)
    x, y, k, gap = check_walls(cheng)
    n = 3*cheng.profile.length/cheng.dp
    assert 0.95*n < x.size < 1.05*n


@pytest.mark.parametrize('geom', [ChansonChute(dp=0.016),
                                  ChengSpillway(dp=0.008)],
                         ids=['chanson-dp0.016', 'cheng-dp0.008'])
def test_walls_at_coarser_dp(geom):
    check_walls(geom)


def test_wall_layers_option():
    g = ChansonChute(dp=0.02)
    x, y, k = g.wall_points_with_layer(4)
    assert k.max() == 3
    sd = g.signed_distance(x, y)
    assert sd.min() == pytest.approx(-3.5*g.dp, rel=1e-2)
    x3, y3 = g.wall_points(3)
    assert x3.size == np.count_nonzero(k < 3)


def test_closure_criterion_detects_a_gap(chanson):
    """The closure test can fail: a particle missing from the first row
    leaves a surface point about 1.1 dp from the wall."""
    dp = chanson.dp
    x, y, k = chanson.wall_points_with_layer(3)
    # drop the first-row particle nearest the middle of the crest
    j = np.argmin(np.hypot(x - 0.3, y - 0.9) + 10*(k != 0))
    keep = np.arange(x.size) != j
    sx, sy = chanson.profile.sample(dp/4)
    gap = nearest(sx, sy, x[keep], y[keep])
    assert gap.max() > 0.75*dp


def test_fluid_is_clear_of_the_walls(chanson, cheng):
    for g in (chanson, cheng):
        dp = g.dp
        fx, fy = g.fluid_points()
        wx, wy = g.wall_points()
        assert not np.any(g.inside_solid(fx, fy))
        near = g.profile.near_mask(fx, fy, 2*dp)
        assert nearest(fx[near], fy[near], wx, wy).min() >= dp*(1 - 1e-6)
        xmin, xmax, ymin, ymax = g.bounds()
        assert fx.min() > xmin and fx.max() < xmax
        assert fy.min() > ymin and fy.max() < ymax
        bx0, bx1, by0, by1 = g.bounds(layers=3)
        assert wx.min() >= bx0 and wx.max() <= bx1
        assert wy.min() >= by0 and wy.max() <= by1


def test_water_and_air(chanson, cheng):
    # The pool fills everything below the pool level up to where the crest
    # begins: Chanson 0.5 m x 0.405 m = 0.2025 m^2 (3164 particles of
    # 0.008^2) plus the 0.0067 m^2 over the rounded corner; Cheng
    # 0.3 m x 0.8 m = 0.24 m^2 (15000 of 0.004^2) plus the space over the
    # upstream quadrant. Expected: the area under the pool level and over
    # the solid, by quadrature (less the dp/2 clearance rows: 2 %).
    for g in (chanson, cheng):
        xq = np.linspace(g.x_start, g.water_x_end, 200001)
        area = np.trapezoid(np.maximum(g.pool_level - g.surface(xq), 0.0), xq)
        n = area/g.dp**2
        wx, wy = g.water_points()
        assert wx.size == pytest.approx(n, rel=0.02)
        assert np.all(wy <= g.pool_level) and np.all(wx <= g.water_x_end)
        ax, ay = g.air_points()
        bx, by = g.air_points(band=0.05)
        assert 0 < bx.size < ax.size
        top = np.where(bx <= g.water_x_end,
                       np.maximum(g.pool_level, g.surface(bx)), g.surface(bx))
        assert np.all(by <= top + 0.05 + 1e-12)
        # the blanket covers the pool, not only the solid: over the deep
        # pool each column holds the band's 0.05/dp rows above its level
        pool = (bx < g.water_x_end) & (g.surface(bx) < g.pool_level - 0.1)
        columns, counts = np.unique(np.round(bx[pool]/g.dp), return_counts=True)
        assert columns.size > 0.2/g.dp
        assert np.all(by[pool] > g.pool_level)
        assert np.all(np.abs(counts - 0.05/g.dp) <= 1)


def test_cell_lattice():
    x, y = cell_lattice(0.0, 1.0, 0.0, 0.5, 0.1)
    assert x.size == 50
    assert x.min() == pytest.approx(0.05) and y.max() == pytest.approx(0.45)
    x, y = cell_lattice(0.0, 1.0, 0.0, 0.5, 0.1, origin=(0.03, 0.0))
    assert x.min() == pytest.approx(0.08)


# ---------------------------------------------------------------------------
# Probes
# ---------------------------------------------------------------------------
def test_cheng_points_file(cheng):
    pts = load_cheng_points()
    assert CHENG_POINTS_FILE.endswith('cheng_points.json')
    assert [p.number for p in pts] == list(range(1, 8))
    x = np.array([p.x for p in pts])
    y = np.array([p.y for p in pts])
    # in the flow region: above the solid, inside the box, below the pool
    assert not np.any(cheng.inside_solid(x, y))
    assert np.all(cheng.signed_distance(x, y) > 0)
    assert np.all(y < cheng.pool_level)
    xmin, xmax, _, _ = cheng.bounds()
    assert np.all((x > xmin) & (x < xmax))
    # within the thin flow: less than dc from the solid
    assert np.all(cheng.signed_distance(x, y) < cheng.dc)
    # increasing along the chute
    assert np.all(np.diff(x) > 0) and np.all(np.diff(y) < 0)
    # point 1 above the crest, point 7 at the toe, 2-6 on the chute
    assert pts[0].x == 0.0 and pts[0].anchor == 'crest'
    assert pts[-1].step == 40
    assert [p.step for p in pts[1:]] == [7, 13, 20, 27, 33, 40]
    assert np.all(x[1:6] > cheng.tangent_point[0])
    assert x[6] == pytest.approx(1.4045 + 0.0054*0.8, abs=1e-6)
    assert all(p.reason for p in pts)


def test_cheng_points_match_the_geometry(cheng):
    for a, b in zip(load_cheng_points(), cheng.monitoring_points()):
        assert (a.x, a.y) == pytest.approx((b.x, b.y), abs=1e-6)
    # on another geometry the rules move the points with the steps
    g = ChengSpillway(dp=0.008, step_length=0.025)
    p = g.monitoring_points()
    # normal of a 1.32 slope: sin(atan 1.32) = 1.32/sqrt(1 + 1.32^2) = 0.79709
    assert p[-1].x == pytest.approx(0.4145 + 1.0 + 0.0054*0.79709, abs=1e-7)
    assert not np.any(g.inside_solid([q.x for q in p], [q.y for q in p]))


def test_cheng_stations_pass_through_their_points(cheng):
    """Each point's station (the line where bulk and section read the
    flow) starts at the crest or the point's step edge, runs along the
    unit normal into the flow through the point, and the flow crosses it
    downstream along a unit tangent normal to it."""
    stations = cheng.stations()
    assert [st.point for st in stations] == cheng.monitoring_points()
    assert stations[0].origin == cheng.crest
    assert stations[0].normal == (0.0, 1.0)
    assert stations[0].tangent == (1.0, 0.0)
    edges = cheng.step_edges()
    for st in stations:
        p = st.point
        if p.anchor == 'step_edge':
            assert st.origin == edges[p.step - 1]
            assert st.normal == pytest.approx(cheng.chute_normal)
            # down the pseudo-bottom's 1:0.75 slope
            assert st.tangent == pytest.approx((0.6, -0.8), abs=1e-12)
            assert np.allclose(st.line([0.0, 0.01]),
                               cheng.normal_line(p.step, [0.0, 0.01]),
                               rtol=0, atol=1e-15)
        # section's strip: from the crest's floor, 3 dp into a step
        assert st.section_start(0.004) == (
            0.0 if p.anchor == 'crest' else -0.012)
        assert np.hypot(*st.normal) == pytest.approx(1.0)
        assert np.dot(st.normal, st.tangent) == pytest.approx(0.0)
        x, y = st.line(p.normal_offset)
        assert (x, y) == pytest.approx((p.x, p.y), abs=1e-12)
        assert st.along_flow(p.x, p.y) == pytest.approx(0.0, abs=1e-12)
        # downstream is ahead of the line, upstream behind it
        assert st.along_flow(p.x + 0.01, p.y) > 0 > st.along_flow(
            p.x - 0.01, p.y)


def test_cheng_points_at_the_rules_depths_for_another_q(cheng):
    """The file's offsets are fractions of dc at its rule_q (Table 2's
    printed q); dc_offset_scale re-places them at the same fractions of dc
    for the geometry's q: 1 at the printed q, (10)^(2/3) = 4.64 at the hc
    reading's 0.168 m^2/s, which puts points 2-7 0.025 m from the
    pseudo-bottom (0.175 dc there) and point 1 at dc/2 over the crest."""
    assert cheng.q == 0.0168 and cheng.dc_offset_scale() == 1.0
    hc = ChengSpillway(dp=0.008, q=0.168)
    scale = hc.dc_offset_scale()
    assert scale == pytest.approx(hc.dc/cheng.dc, rel=1e-12)
    assert scale == pytest.approx(10**(2/3))
    base, moved = hc.monitoring_points(), hc.monitoring_points(
        offset_scale=scale)
    for a, b in zip(base, moved):
        assert b.normal_offset == pytest.approx(scale*a.normal_offset)
    assert moved[1].normal_offset == pytest.approx(0.175*hc.dc, rel=0.01)
    assert moved[0].normal_offset == pytest.approx(0.5*hc.dc, rel=0.03)
    assert not np.any(hc.inside_solid([q.x for q in moved],
                                      [q.y for q in moved]))


def test_chanson_velocity_probe_lines(chanson):
    for k in range(3, 9):
        x, y = chanson.normal_line(k, np.linspace(0.0, 0.1, 11))
        ex, ey = chanson.step_edges()[k - 1]
        assert (x[0], y[0]) == pytest.approx((ex, ey))
        assert not np.any(chanson.inside_solid(x[1:], y[1:]))
        # normal to the pseudo-bottom: (sin 21.8, cos 21.8)
        assert (x[-1] - ex)/0.1 == pytest.approx(0.37139, rel=1e-4)
        assert (y[-1] - ey)/0.1 == pytest.approx(0.92848, rel=1e-4)


@pytest.mark.parametrize('make', [ChengSpillway, ChansonChute])
def test_duct_lid(make):
    """The lid of the air duct: at the box top over the crest, the given
    normal distance above the pseudo-bottom on the chute, above the solid
    everywhere, its wall particles above it and >= dp apart from the
    fluid below."""
    from sphreaer_pysph.geometry import duct_lid
    g = make(back_wall=False)
    band = 2.0*g.dc
    lid = duct_lid(g, band, x_from=g.x_start - 0.05)
    x = np.linspace(g.x_start, g.x_end, 2001)
    top = lid.elevation(x)
    assert np.all(top <= g.y_top + 1e-12)
    assert np.all(top - g.surface(x) >= band - 1e-9)
    x0, y0 = g.chute_start
    xt = g.toe[0]
    mid = (x > x0 + 0.3*(xt - x0)) & (x < x0 + 0.7*(xt - x0))
    normal = (top[mid] - g.pseudo_bottom(x[mid]))*np.cos(
        np.radians(g.chute_angle))
    assert np.allclose(normal, band, rtol=1e-9)
    xl, yl, k = lid.wall_points(g.dp, 3)
    assert np.all(yl >= lid.elevation(xl) + 0.5*g.dp*(1 - 1e-6))
    d = lid.signed_distance(xl, yl)
    assert np.all(d < 0)
    assert set(np.unique(k)) == {0, 1, 2}


def test_reservoir_floor_not_below_the_downstream_floor():
    """A tank deeper than its pool's height above the toe's floor (y = 0,
    the fluid box's bottom) is refused; the paper's Hs = 0.8 m fits."""
    cheng = ChengSpillway(dp=0.008, q=0.168, tank_depth=0.8)
    assert cheng.reservoir_floor > 0
    with pytest.raises(ValueError, match='below the downstream floor'):
        ChengSpillway(dp=0.008, q=0.168,
                      tank_depth=cheng.pool_level + 0.01)
    chanson = ChansonChute(dp=0.008, q=0.058)
    with pytest.raises(ValueError, match='below the downstream floor'):
        ChansonChute(dp=0.008, q=0.058,
                     weir_height=chanson.crest_elevation + 0.01)
