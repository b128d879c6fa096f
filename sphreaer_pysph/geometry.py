"""Geometry of the two validation scenes of Wan et al. (Water 2017, 9, 565).

Pure NumPy (no PySPH import), so that it can be used and tested anywhere.
It gives, for each scene,

* the solid profile: a polyline with the solid on its right-hand side
  (:class:`SolidProfile`), single-valued as an elevation ``surface(x)``;
* the wall particles: ``layers`` body-fitted rows at depths
  (k + 1/2) dp, k = 0 .. layers-1, below the solid surface, spaced <= dp
  along it (a cell-centred lattice in the frame of the surface: the walls
  are exactly ``layers*dp`` thick and the surface sits on a cell face);
* the fluid region on a global cell-centred lattice of spacing dp, at least
  dp/2 from the solid, split into the initial water (the upstream pool) and
  air;
* the key points the probes need (step edges, crest, tangent point, toe,
  the DO monitoring points of Cheng's chute as data).

Scenes: :class:`ChansonChute` (paper Section 4.1, Chanson & Toombes 2002)
and :class:`ChengSpillway` (paper Section 5.1 and Table 2, Cheng 2004/2006).
Every number carries its source; where the paper leaves a number open the
choice is stated here and argued in ``docs/geometry.md``.

Coordinates: x downstream (m), y up (m); gravity along -y.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass

import numpy as np

#: Gravity (m/s^2): Tables 1 and 3 of the paper use g = 9.8.
G = 9.8

_DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data')
#: The DO monitoring points of Cheng's chute (data, not code).
CHENG_POINTS_FILE = os.path.join(_DATA_DIR, 'cheng_points.json')


# ---------------------------------------------------------------------------
# Open-channel numbers
# ---------------------------------------------------------------------------
def critical_depth(q, g=G):
    """Critical depth of a rectangular channel, dc = (q^2/g)^(1/3) (m), for
    the discharge per unit width ``q`` (m^2/s); paper Section 4.1."""
    return (q*q/g)**(1.0/3.0)


def critical_velocity(q, g=G):
    """Critical velocity Uc = (g q)^(1/3) = sqrt(g dc) (m/s); paper
    Section 4.1. (The paper's Uc = 0.668 m/s in Section 4.3 is not this
    number for q = 0.058 m^2/s, which gives 0.828 m/s.)"""
    return (g*q)**(1.0/3.0)


def _floor_above_toe(reservoir_floor, pool_level):
    """Refuse a reservoir whose floor lies below the downstream floor
    (y = 0, the fluid box's bottom: :meth:`SpillwayGeometry.bounds`)."""
    if not reservoir_floor >= 0.0:
        raise ValueError(
            'the reservoir floor (y = %.3f m) would lie below the downstream '
            'floor (y = 0): the tank is at most %.3f m deep'
            % (reservoir_floor, pool_level))


def cell_lattice(xmin, xmax, ymin, ymax, dp, origin=(0.0, 0.0)):
    """Cell-centred points of spacing ``dp`` inside [xmin, xmax] x
    [ymin, ymax]: x = ox + (i + 1/2) dp, y = oy + (j + 1/2) dp, where
    ``origin`` = (ox, oy) is a cell corner. Returns flat (x, y) arrays.
    With ``origin`` = (xmin, ymin) it is ``particles.lattice``."""
    ox, oy = origin
    eps = 1e-9
    i0 = math.ceil((xmin - ox)/dp - 0.5 - eps)
    i1 = math.floor((xmax - ox)/dp - 0.5 + eps)
    j0 = math.ceil((ymin - oy)/dp - 0.5 - eps)
    j1 = math.floor((ymax - oy)/dp - 0.5 + eps)
    xs = ox + (np.arange(i0, i1 + 1) + 0.5)*dp
    ys = oy + (np.arange(j0, j1 + 1) + 0.5)*dp
    x, y = np.meshgrid(xs, ys, indexing='ij')
    return x.ravel(), y.ravel()


def _arc(cx, cy, r, a0, a1, max_len, max_angle=math.radians(2.0)):
    """Points of the circle (cx, cy, r) from angle a0 to a1 (radians, either
    direction), both ends included, chords <= max_len and <= max_angle."""
    span = abs(a1 - a0)
    n = max(1, int(math.ceil(max(span*r/max_len, span/max_angle))))
    a = np.linspace(a0, a1, n + 1)
    return np.column_stack([cx + r*np.cos(a), cy + r*np.sin(a)])


# ---------------------------------------------------------------------------
# The solid profile
# ---------------------------------------------------------------------------
class SolidProfile:
    """A polyline with the solid on its right-hand side.

    ``vertices`` (N, 2) run with x non-decreasing (vertical segments are
    allowed: risers, weir faces, the reservoir's back wall), so the solid is
    {y <= surface(x)}: the profile is single-valued as an elevation, with
    the upper value at a vertical segment (the tread above a riser belongs
    to the solid up to and including its edge).

    Parameters
    ----------
    vertices : array (N, 2)
    knot_angle : float
        Right turns (convex corners of the solid) sharper than this
        (degrees) are *knots*: every wall layer puts a particle on the
        corner of its offset, so that step edges keep a square corner of
        particles (the cell-centred lattice of the corner). 20 degrees keeps
        the finely discretised curves (turns of <= 2 degrees) smooth and
        makes the step edges (90) and the WES-slope junction at T (36.9)
        knots.
    """

    def __init__(self, vertices, knot_angle=20.0):
        P = np.asarray(vertices, dtype=float)
        keep = np.ones(len(P), dtype=bool)
        keep[1:] = np.hypot(*(P[1:] - P[:-1]).T) > 1e-12
        P = P[keep]
        if np.any(np.diff(P[:, 0]) < -1e-12):
            raise ValueError('profile vertices must have non-decreasing x')
        self.vertices = P
        self.knot_angle = float(knot_angle)
        self._A = P[:-1]
        self._B = P[1:]
        d = self._B - self._A
        self._len = np.hypot(d[:, 0], d[:, 1])
        self._t = d/self._len[:, None]
        # right-hand normal (into the solid): t rotated by -90 degrees
        self._n = np.column_stack([self._t[:, 1], -self._t[:, 0]])
        nv = (self._B[:, 0] - self._A[:, 0]) > 1e-12
        self._xa = self._A[nv, 0]
        self._xb = self._B[nv, 0]
        self._ya = self._A[nv, 1]
        self._yb = self._B[nv, 1]

    # -- elevation and inside/outside -------------------------------------
    @property
    def length(self):
        """Total length of the polyline (m)."""
        return float(self._len.sum())

    def surface(self, x):
        """Elevation of the solid surface at x (the upper value at a
        vertical segment; the end elevations continue beyond the ends)."""
        x = np.asarray(x, dtype=float)
        xf = np.atleast_1d(x).ravel()
        xa, xb, ya, yb = self._xa, self._xb, self._ya, self._yb
        k = np.clip(np.searchsorted(xa, xf, side='right') - 1, 0, len(xa) - 1)
        u = np.clip((xf - xa[k])/(xb[k] - xa[k]), 0.0, 1.0)
        y = ya[k] + u*(yb[k] - ya[k])
        # at the foot of a riser (x == xa[k]) take the tread above
        at_start = (np.abs(xf - xa[k]) <= 1e-12) & (k > 0)
        km = np.maximum(k - 1, 0)
        y = np.where(at_start, np.maximum(y, yb[km]), y)
        P = self.vertices
        # the vertical runs at the two ends of the profile
        x0, x1 = P[0, 0], P[-1, 0]
        first = P[np.abs(P[:, 0] - x0) <= 1e-12, 1].max()
        last = P[np.abs(P[:, 0] - x1) <= 1e-12, 1].max()
        y = np.where(xf <= x0 + 1e-12, np.where(xf < x0 - 1e-12, P[0, 1],
                                                max(first, P[0, 1])), y)
        y = np.where(xf >= x1 - 1e-12, np.where(xf > x1 + 1e-12, P[-1, 1],
                                                max(last, P[-1, 1])), y)
        return y.reshape(x.shape) if x.ndim else float(y[0])

    def inside(self, x, y):
        """True where (x, y) is in the solid (y <= surface(x))."""
        return np.asarray(y) <= self.surface(x)

    # -- distances ---------------------------------------------------------
    def distance(self, x, y, chunk=2_000_000):
        """Euclidean distance from the points to the polyline."""
        x = np.asarray(x, dtype=float)
        shape = x.shape
        px = np.atleast_1d(x).ravel()
        py = np.atleast_1d(np.asarray(y, dtype=float)).ravel()
        A, t, L = self._A, self._t, self._len
        out = np.empty(px.size)
        step = max(1, chunk//len(L))
        for s in range(0, px.size, step):
            dx = px[s:s + step, None] - A[None, :, 0]
            dy = py[s:s + step, None] - A[None, :, 1]
            u = np.clip(dx*t[None, :, 0] + dy*t[None, :, 1], 0.0, L[None, :])
            ex = dx - u*t[None, :, 0]
            ey = dy - u*t[None, :, 1]
            out[s:s + step] = np.sqrt((ex*ex + ey*ey).min(axis=1))
        return out.reshape(shape) if shape else float(out[0])

    def signed_distance(self, x, y):
        """Distance to the surface, positive in the fluid, negative (or
        zero) in the solid."""
        d = self.distance(x, y)
        return np.where(self.inside(x, y), -d, d)

    def near_mask(self, x, y, radius):
        """True for the points within ``radius`` of the polyline (a superset:
        some points up to about 3 radius away are flagged too). Cheap:
        a hash of the polyline samples on cells of size 2 radius."""
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
        c = 2.0*radius
        sx, sy = self.sample(0.5*radius)
        x0 = min(x.min(), sx.min()) - 2*c
        y0 = min(y.min(), sy.min()) - 2*c
        K = 1 << 31

        def key(ix, iy):
            return ix.astype(np.int64)*K + iy.astype(np.int64)

        six = np.floor((sx - x0)/c).astype(np.int64)
        siy = np.floor((sy - y0)/c).astype(np.int64)
        keys = np.unique(np.concatenate(
            [key(six + a, siy + b) for a in (-1, 0, 1) for b in (-1, 0, 1)]))
        pk = key(np.floor((x - x0)/c), np.floor((y - y0)/c))
        return np.isin(pk, keys)

    def sample(self, spacing):
        """Points along the polyline, every vertex included, at most
        ``spacing`` apart."""
        pts = [self._A[:1]]
        for A, B, L in zip(self._A, self._B, self._len):
            m = max(1, int(math.ceil(L/spacing)))
            s = np.arange(1, m + 1)/m
            pts.append(A + s[:, None]*(B - A))
        P = np.concatenate(pts)
        return P[:, 0].copy(), P[:, 1].copy()

    # -- wall layers ---------------------------------------------------------
    def _knot_point(self, i, d):
        """The corner of the offset at depth d of the convex vertex between
        segments i and i+1 (None if it is trimmed away)."""
        V = self._B[i]
        n1, n2 = self._n[i], self._n[i + 1]
        miter = V + d*(n1 + n2)/(1.0 + n1 @ n2)
        if self.distance(miter[0], miter[1]) >= d*(1 - 1e-9):
            return miter
        # the leg before is curved (e.g. the WES curve at T): walk down the
        # offset of the longer straight leg until the rest is d away
        if self._len[i + 1] >= self._len[i]:
            base, t, L = V + d*n2, self._t[i + 1], self._len[i + 1]
        else:
            base, t, L = V + d*n1, -self._t[i], self._len[i]
        u = np.linspace(0.0, min(L, 4*d), 401)
        Q = base[None, :] + u[:, None]*t[None, :]
        ok = self.distance(Q[:, 0], Q[:, 1]) >= d*(1 - 1e-9)
        if not ok.any():
            return None
        j = int(np.argmax(ok))
        if j == 0:
            return Q[0]
        lo, hi = u[j - 1], u[j]
        for _ in range(40):
            mid = 0.5*(lo + hi)
            p = base + mid*t
            if self.distance(p[0], p[1]) >= d*(1 - 1e-9):
                hi = mid
            else:
                lo = mid
        return base + hi*t

    def offset_curve(self, d, ds):
        """The set of points at distance ``d`` inside the solid, as an
        ordered dense polyline Q (spacing about ``ds``), a knot flag per
        point (the corners of the offset at the sharp convex corners), the
        arc-length position along the profile of each point's foot (its
        nearest surface point) and the segment it was offset from (-1 on
        the arcs of concave corners and on knots)."""
        pts, knot, foot, src = [], [], [], []
        nseg = len(self._len)
        s0 = np.concatenate([[0.0], np.cumsum(self._len)])
        max_turn = math.radians(self.knot_angle)
        for i in range(nseg):
            A, B, L, n = self._A[i], self._B[i], self._len[i], self._n[i]
            # >= 2 intervals: on a finely discretised convex curve only the
            # middle of each short segment's offset survives the trimming
            m = max(2, int(math.ceil(L/ds)))
            s = np.linspace(0.0, 1.0, m + 1)
            pts.append(A + s[:, None]*(B - A) + d*n)
            knot.append(np.zeros(m + 1, dtype=bool))
            foot.append(s0[i] + s*L)
            src.append(np.full(m + 1, i))
            if i == nseg - 1:
                break
            t1, t2 = self._t[i], self._t[i + 1]
            turn = math.atan2(t1[0]*t2[1] - t1[1]*t2[0], t1 @ t2)
            if turn > 1e-12:            # left turn: concave solid, an arc
                a0 = math.atan2(n[1], n[0])
                arc = _arc(B[0], B[1], d, a0, a0 + turn, ds)[1:-1]
                if len(arc):
                    pts.append(arc)
                    knot.append(np.zeros(len(arc), dtype=bool))
                    foot.append(np.full(len(arc), s0[i + 1]))
                    src.append(np.full(len(arc), -1))
            elif turn < -max_turn:      # sharp convex corner: a knot
                K = self._knot_point(i, d)
                if K is not None:
                    pts.append(K[None, :])
                    knot.append(np.ones(1, dtype=bool))
                    foot.append(np.full(1, s0[i + 1]))
                    src.append(np.full(1, -1))
        Q = np.concatenate(pts)
        kn = np.concatenate(knot)
        ft = np.concatenate(foot)
        sr = np.concatenate(src)
        dist = self.distance(Q[:, 0], Q[:, 1])
        ok = (dist >= d*(1 - 1e-7)) & self.inside(Q[:, 0], Q[:, 1])
        Q, kn, ft, sr = Q[ok], kn[ok], ft[ok], sr[ok]
        # merge coincident points (a segment end on a knot)
        gap = np.hypot(*np.diff(Q, axis=0).T)
        dup = np.concatenate([[False], gap < 1e-9*max(d, 1e-12)])
        for j in np.nonzero(dup)[0]:
            kn[j - 1] |= kn[j]
        keep = ~dup
        return Q[keep], kn[keep], ft[keep], sr[keep]

    @staticmethod
    def _resample(Q, knots, spacing, foot=None, src=None):
        """Points along the polyline Q at spacing <= ``spacing``: on every
        knot, uniform between knots, cell-centred (half a spacing) at the
        two free ends. With ``foot`` and ``src`` the spacing is measured as
        the larger of the length along Q and the length along the surface
        of the feet (outside knots), so that the feet of the particles are
        <= ``spacing`` apart on convex curves too (where the offset is
        shorter than the surface)."""
        ds = np.hypot(*np.diff(Q, axis=0).T)
        if foot is not None:
            df = np.abs(np.diff(foot))
            smooth = ~(knots[1:] | knots[:-1]) & (src[1:] >= 0) & \
                (src[:-1] >= 0)
            ds = np.where(smooth, np.maximum(ds, df), ds)
        s = np.concatenate([[0.0], np.cumsum(ds)])
        cuts = [0] + [int(j) for j in np.nonzero(knots)[0]
                      if 0 < j < len(Q) - 1] + [len(Q) - 1]
        out = []
        for a, b in zip(cuts[:-1], cuts[1:]):
            L = s[b] - s[a]
            ka, kb = (a != 0), (b != len(Q) - 1)
            if ka and kb:
                n = max(1, int(math.ceil(L/spacing - 1e-9)))
                sv = s[a] + L*np.arange(n)/n
            elif ka:
                n = max(0, int(math.ceil(L/spacing - 0.5 - 1e-9)))
                sv = s[a] + L/(n + 0.5)*np.arange(n + 1)
            elif kb:
                n = max(0, int(math.ceil(L/spacing - 0.5 - 1e-9)))
                sv = s[a] + L/(n + 0.5)*(np.arange(n) + 0.5)
            else:
                n = max(1, int(math.ceil(L/spacing - 1e-9)))
                sv = s[a] + L*(np.arange(n) + 0.5)/n
            out.append(sv)
        sv = np.concatenate(out)
        return np.interp(sv, s, Q[:, 0]), np.interp(sv, s, Q[:, 1])

    def wall_points(self, dp, layers=3):
        """Wall particles: ``layers`` rows at depths (k + 1/2) dp below the
        surface, each at spacing <= dp along its offset curve (the first
        row also with its feet on the surface <= dp apart). Any two rows
        are >= dp apart (the distance to the surface is 1-Lipschitz).
        Returns (x, y, layer)."""
        if layers < 1:
            raise ValueError('layers must be >= 1')
        xs, ys, ls = [], [], []
        for k in range(int(layers)):
            d = (k + 0.5)*dp
            Q, kn, ft, sr = self.offset_curve(d, dp/8.0)
            if k == 0:      # the row the fluid sees: feet <= dp apart
                x, y = self._resample(Q, kn, dp, ft, sr)
            else:
                x, y = self._resample(Q, kn, dp)
            xs.append(x)
            ys.append(y)
            ls.append(np.full(x.size, k, dtype=int))
        return np.concatenate(xs), np.concatenate(ys), np.concatenate(ls)


# ---------------------------------------------------------------------------
# Scenes
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Step:
    """One step of a stepped chute: the riser of height ``height`` dropping
    from the edge of the step above (or from the chute's start) to
    ``inner_corner``, and the tread of length ``length`` ending at ``edge``.
    The last step's ``edge`` is the toe, on the downstream floor."""
    number: int
    edge: tuple
    inner_corner: tuple
    height: float
    length: float


@dataclass(frozen=True)
class MonitoringPoint:
    """A probe position (m) with the reasoning behind it."""
    number: int
    x: float
    y: float
    anchor: str
    step: int | None
    normal_offset: float
    reason: str


@dataclass(frozen=True)
class Station:
    """The line across the flow through a monitoring point, where the
    flow's DO and discharge are read (``bulk`` and ``section`` of
    results.json): from ``origin`` (the crest, or the point's step edge)
    along the unit ``normal`` into the flow; ``tangent`` is the unit
    direction of the flow across it (downstream)."""
    point: MonitoringPoint
    origin: tuple
    normal: tuple
    tangent: tuple

    def line(self, distances):
        """(x, y) of the points at ``distances`` (m) from the origin along
        the normal."""
        s = np.asarray(distances, dtype=float)
        return (self.origin[0] + s*self.normal[0],
                self.origin[1] + s*self.normal[1])

    def section_start(self, dp):
        """Where the strip of ``section`` (results.json, a box a few dp
        wide across the line) starts along the normal: at the crest's
        floor, and 3 dp behind a step edge, in the step, so that the
        lines of the strip beside the edge start in the wall too and the
        cavity's water there counts (stop 44)."""
        return 0.0 if self.point.anchor == 'crest' else -3.0*dp

    def along_flow(self, x, y):
        """Signed distance (m) of the points (x, y) downstream of the
        line (along ``tangent``)."""
        return ((np.asarray(x) - self.origin[0])*self.tangent[0] +
                (np.asarray(y) - self.origin[1])*self.tangent[1])


class SpillwayGeometry:
    """Common part of the two scenes. Subclasses set, in ``__init__``,
    ``dp``, ``profile`` (a :class:`SolidProfile`), ``chute_start`` (the
    outer corner the steps start from), ``n_steps``, ``step_height``,
    ``step_length``, ``pool_level``, ``water_x_end``, ``x_start``,
    ``x_end``, ``y_top``.

    The chute convention (both scenes): step k (k = 1 .. n_steps, numbered
    from the top) is a riser of height h followed by a tread of length l;
    its edge is the outer corner at the downstream end of its tread,
    E_k = chute_start + k (l, -h). The downstream floor continues the last
    tread, so the last "edge" E_N is the toe: the point where the line of
    the step edges (the pseudo-bottom) meets the floor.
    """

    layers = 3  # default number of wall layers (>= 2h / dp = 2.45)

    # -- the solid ----------------------------------------------------------
    def _set_flow(self, dp, q, g, reservoir_length, downstream_length,
                  air_height, upstream_head, back_wall):
        """The parameters both scenes share; the upstream head defaults to
        1.5 dc (critical flow over the crest)."""
        self.dp = float(dp)
        self.q = float(q)
        self.g = float(g)
        self.reservoir_length = float(reservoir_length)
        self.downstream_length = float(downstream_length)
        self.air_height = float(air_height)
        self.back_wall = bool(back_wall)
        self.dc = critical_depth(self.q, self.g)
        self.Uc = critical_velocity(self.q, self.g)
        self.upstream_head = 1.5*self.dc if upstream_head is None \
            else float(upstream_head)

    def surface(self, x):
        """Elevation (m) of the solid surface at x."""
        return self.profile.surface(x)

    def inside_solid(self, x, y):
        """Boolean mask: True where (x, y) lies in the solid."""
        return self.profile.inside(x, y)

    def signed_distance(self, x, y):
        """Distance to the solid surface, > 0 in the fluid."""
        return self.profile.signed_distance(x, y)

    def wall_points(self, layers=None):
        """(x, y) of the wall particles, ``layers`` rows (default 3) at
        depths (k + 1/2) dp below the surface (walls layers*dp thick)."""
        x, y, _ = self.wall_points_with_layer(layers)
        return x, y

    def wall_points_with_layer(self, layers=None):
        """(x, y, layer index 0 = next to the fluid) of the wall particles."""
        layers = self.layers if layers is None else int(layers)
        cache = self.__dict__.setdefault('_wall_cache', {})
        if layers not in cache:
            cache[layers] = self.profile.wall_points(self.dp, layers)
        x, y, k = cache[layers]
        return x.copy(), y.copy(), k.copy()

    # -- the fluid ------------------------------------------------------------
    def bounds(self, layers=None):
        """(xmin, xmax, ymin, ymax) of the fluid box: from the reservoir's
        upstream end to the end of the downstream floor, from the lowest
        solid surface (the downstream floor, y = 0) to ``y_top``. With
        ``layers`` the box is widened to hold those wall layers too."""
        b = [self.x_start, self.x_end, 0.0, self.y_top]
        if layers:
            x, y = self.wall_points(layers)
            b = [min(b[0], x.min()), max(b[1], x.max()),
                 min(b[2], y.min()), max(b[3], y.max())]
        return tuple(float(v) for v in b)

    def fluid_points(self, origin=None, clearance=None):
        """Cell-centred lattice points (spacing dp) of the fluid box lying at
        least ``clearance`` (default dp/2) from the solid: a fluid particle
        is then >= dp from every wall particle. ``origin`` (a cell corner)
        defaults to (x_start, 0): the floors at y = 0 and the reservoir
        floor get their first row at dp/2 when on the lattice."""
        dp = self.dp
        clearance = 0.5*dp if clearance is None else clearance
        xmin, xmax, ymin, ymax = self.bounds()
        origin = (xmin, ymin) if origin is None else origin
        x, y = cell_lattice(xmin, xmax, ymin, ymax, dp, origin)
        keep = ~self.inside_solid(x, y)
        x, y = x[keep], y[keep]
        near = self.profile.near_mask(x, y, clearance)
        ok = np.ones(x.size, dtype=bool)
        if near.any():
            d = self.profile.distance(x[near], y[near])
            ok[near] = d >= clearance*(1 - 1e-9)
        return x[ok], y[ok]

    def water_mask(self, x, y):
        """True in the initial water: the upstream pool, x <= water_x_end
        and y <= pool_level (the caller applies it to fluid points)."""
        return (np.asarray(x) <= self.water_x_end + 1e-12) & \
            (np.asarray(y) <= self.pool_level + 1e-12)

    def water_points(self, origin=None):
        """(x, y) of the initial water (the still upstream pool)."""
        x, y = self.fluid_points(origin)
        m = self.water_mask(x, y)
        return x[m], y[m]

    def air_points(self, band=None, origin=None):
        """(x, y) of the initial air: the rest of the fluid box. With
        ``band`` (m) only the air within ``band`` vertically above the top
        of the solid or of the pool (a blanket instead of the full box)."""
        x, y = self.fluid_points(origin)
        m = ~self.water_mask(x, y)
        if band is not None:
            top = np.where(np.asarray(x) <= self.water_x_end,
                           np.maximum(self.pool_level, self.surface(x)),
                           self.surface(x))
            m &= y <= top + band
        return x[m], y[m]

    # -- steps and probes -----------------------------------------------------
    def steps(self):
        """The steps, numbered from the top (:class:`Step`)."""
        x0, y0 = self.chute_start
        h, l = self.step_height, self.step_length
        out = []
        for k in range(1, self.n_steps + 1):
            out.append(Step(k, (x0 + k*l, y0 - k*h),
                            (x0 + (k - 1)*l, y0 - k*h), h, l))
        return out

    def step_edges(self):
        """[(x, y)] of the step edges (outer corners at the downstream end
        of each tread), numbered from the top; the last is the toe."""
        return [s.edge for s in self.steps()]

    @property
    def toe(self):
        """The toe: the last step's edge, on the downstream floor."""
        return self.step_edges()[-1]

    @property
    def chute_slope(self):
        """Slope of the pseudo-bottom (the line of the step edges): h/l."""
        return self.step_height/self.step_length

    @property
    def chute_angle(self):
        """Angle of the pseudo-bottom to the horizontal (degrees)."""
        return math.degrees(math.atan(self.chute_slope))

    def pseudo_bottom(self, x):
        """Elevation of the pseudo-bottom (line through the step edges)."""
        x0, y0 = self.chute_start
        return y0 - self.chute_slope*(np.asarray(x, dtype=float) - x0)

    @property
    def chute_normal(self):
        """Unit normal of the pseudo-bottom pointing into the flow."""
        a = math.atan(self.chute_slope)
        return (math.sin(a), math.cos(a))

    def normal_line(self, step, distances):
        """(x, y) of the points at ``distances`` (m) from the edge of
        ``step`` along the pseudo-bottom normal: the velocity profiles of
        Chanson's Figure 6 (y measured normal to the pseudo-bottom)."""
        ex, ey = self.step_edges()[step - 1]
        nx, ny = self.chute_normal
        s = np.asarray(distances, dtype=float)
        return ex + s*nx, ey + s*ny


class ChansonChute(SpillwayGeometry):
    """Chanson & Toombes (2002) stepped chute, paper Section 4.1.

    Fixed by the paper (Section 4.1, Table 1): a broad-crested weir
    ``weir_length`` = 0.6 m long with a rounded upstream corner of radius
    ``corner_radius`` = 0.057 m, nine steps (``n_steps``) ``step_height``
    = 0.1 m high and ``step_length`` = 0.25 m long (21.8 degrees),
    q = 0.058 m^2/s, dp = 0.008 m, g = 9.8 m/s^2.

    Chosen here (docs/geometry.md):

    * elevations: the downstream floor (canal) at y = 0, continuing the
      ninth tread, so the crest is at 9 x 0.1 = 0.9 m and step k's edge is
      E_k = (0.6 + 0.25 k, 0.9 - 0.1 k); E_9 = (2.85, 0) is the toe;
    * x = 0 at the weir's vertical upstream face; the quarter circle of
      radius 0.057 m joins the face to the crest, so the flat crest runs
      from x = 0.057 to the brink at x = 0.6;
    * the reservoir: ``weir_height`` = 0.3 m deep below the crest and
      ``reservoir_length`` = 0.5 m long, closed upstream by a vertical
      ``back_wall`` (set False for an inlet); pool level = crest +
      ``upstream_head``, default 1.5 dc = 0.105 m (critical flow over a
      broad-crested weir, discharge coefficient 1);
    * ``downstream_length`` = 0.5 m of floor past the toe for the outflow;
    * ``air_height`` = 0.1 m of air above the pool level (the box top).
    """

    #: Section 4.3 of the paper prints Uc = 0.668 m/s and hc = 0.07 m.
    paper_Uc = 0.668
    paper_hc = 0.07

    def __init__(self, dp=0.008, q=0.058, weir_length=0.6,
                 corner_radius=0.057, n_steps=9, step_height=0.1,
                 step_length=0.25, weir_height=0.3, reservoir_length=0.5,
                 downstream_length=0.5, air_height=0.1, upstream_head=None,
                 back_wall=True, g=G):
        self._set_flow(dp, q, g, reservoir_length, downstream_length,
                       air_height, upstream_head, back_wall)
        self.weir_length = float(weir_length)
        self.corner_radius = float(corner_radius)
        self.n_steps = int(n_steps)
        self.step_height = float(step_height)
        self.step_length = float(step_length)
        self.weir_height = float(weir_height)

        h, l, r = self.step_height, self.step_length, self.corner_radius
        self.crest_elevation = self.n_steps*h
        zc = self.crest_elevation
        self.reservoir_floor = zc - self.weir_height
        self.pool_level = zc + self.upstream_head
        _floor_above_toe(self.reservoir_floor, self.pool_level)
        self.y_top = self.pool_level + self.air_height
        self.x_start = -self.reservoir_length
        self.chute_start = (self.weir_length, zc)   # the weir's brink
        self.weir_brink = self.chute_start
        self.corner_centre = (r, zc - r)
        self.x_end = self.weir_length + self.n_steps*l + self.downstream_length
        # the pool fills the reservoir and the space over the rounded
        # corner up to the flat crest: no air below the pool level
        self.water_x_end = self.corner_radius
        if self.weir_height <= r:
            raise ValueError('the weir (%.4f m high) must be higher than its '
                             'rounded corner (radius %.4f m): a tank deeper '
                             'than %.3f m'
                             % (self.weir_height, r, r + self.upstream_head))

        ds = self.dp/4.0
        P = []
        if self.back_wall:
            P.append((self.x_start, self.y_top))
        P += [(self.x_start, self.reservoir_floor),
              (0.0, self.reservoir_floor)]
        P += [tuple(p) for p in _arc(r, zc - r, r, math.pi, 0.5*math.pi, ds)]
        x0 = self.weir_length
        P.append((x0, zc))
        for k in range(1, self.n_steps + 1):
            P.append((x0 + (k - 1)*l, zc - k*h))
            if k < self.n_steps:
                P.append((x0 + k*l, zc - k*h))
        P.append((self.x_end, 0.0))
        self.profile = SolidProfile(P)


class ChengSpillway(SpillwayGeometry):
    """Cheng's (2004, 2006) WES-crested stepped spillway, paper Section 5.1,
    Table 2.

    Fixed by the paper (Table 2, Table 3): the WES crest y = 0.0304 x^1.85
    (x, y in centimetres, y measured down from the crest: only then does it
    pass through T and have the slope 1:0.75 there), design slope 1:0.75
    (dy/dx = 4/3), tangent point T = (0.4145, 0.2987) m from the crest,
    40 steps 0.033 m x 0.025 m, Hs = 0.8 m ("water elevation in the
    tank"), q = 0.0168 m^2/s, Cu = 1.29 mg/L, Cs = 10.48 mg/L,
    dp = 0.004 m, g = 9.8 m/s^2. H0 = 1.06 m is kept (``table_H0``) but
    fits no consistent elevation and is not used.

    Chosen here (docs/geometry.md):

    * x = 0 at the crest (the origin of the WES curve), y = 0 at the
      downstream floor (the toe). The steps carry 40 x 0.033 = 1.32 m, so
      T is at y = 1.32 m and the crest at 1.32 + 0.29874 = 1.61874 m (the
      WES drop to x = 0.4145 m, Table 2's 0.2987);
    * step edges on the 1:0.75 pseudo-bottom through T: risers of the
      printed ``step_height`` = 0.033 m, treads of 0.75 x 0.033 =
      0.02475 m (``step_length=None``; the printed 0.025 m is its rounding,
      1 % longer; pass ``step_length=0.025`` to keep it, the edges then lie
      on a 1:0.7576 line through T);
    * the upstream face: the standard WES upstream quadrant for a vertical
      face (three arcs of radii 0.5, 0.2 and 0.04 Hd ending 0.175, 0.276
      and 0.2818 Hd upstream of the crest; US Army Corps of Engineers
      Hydraulic Design Chart 111-2/1), with the design head
      Hd = (1/(2 x 0.0304))^(1/0.85) cm = 0.2696 m that the curve's
      coefficient implies (WES: y = x^1.85/(2 Hd^0.85)); then a vertical
      face down to the reservoir floor;
    * the reservoir: Hs = 0.8 m read as the depth of water in the tank
      above its floor; the pool level is the crest + ``upstream_head``
      (default 1.5 dc = 0.046 m), so the tank floor is at
      1.61874 + 0.046 - 0.8 = 0.865 m; ``reservoir_length`` = 0.3 m,
      closed by a vertical ``back_wall`` (set False for an inlet);
    * ``downstream_length`` = 0.2 m of floor past the toe for the outflow,
      ``air_height`` = 0.1 m of air above the pool level.
    """

    wes_coefficient = 0.0304     # Table 2, x and y in cm
    wes_exponent = 1.85          # Table 2
    # Table 2: 1:0.75 (0.75 horizontal : 1 vertical)
    design_slope = 4.0/3.0
    table_T = (0.4145, 0.2987)   # Table 2 (m), from the crest, y downward
    table_step = (0.033, 0.025)  # Table 2 (m): h_s x l_s
    table_H0 = 1.06              # Table 2 (m), not used (docs/geometry.md)
    Cu = 1.29                    # Table 2 (mg/L), DO at the crest
    Cs = 10.48                   # Table 2 (mg/L), saturation
    paper_hc = 0.14              # Section 5.3, "approximately 0.14 m"
    #: USACE HDC 111-2/1 upstream quadrant: radii and horizontal extents / Hd
    upstream_arcs = ((0.5, 0.175), (0.2, 0.276), (0.04, 0.2818))

    def __init__(self, dp=0.004, q=0.0168, n_steps=40, step_height=0.033,
                 step_length=None, tank_depth=0.8, reservoir_length=0.3,
                 downstream_length=0.2, air_height=0.1, upstream_head=None,
                 back_wall=True, g=G):
        self._set_flow(dp, q, g, reservoir_length, downstream_length,
                       air_height, upstream_head, back_wall)
        self.n_steps = int(n_steps)
        self.step_height = float(step_height)
        self.step_length = self.step_height/self.design_slope \
            if step_length is None else float(step_length)
        self.tank_depth = float(tank_depth)
        self.design_head = self.wes_design_head_cm()/100.0
        Hd = self.design_head

        xT = self.table_T[0]
        self.wes_drop = self.wes_y(xT)               # 0.29874 m
        zT = self.n_steps*self.step_height           # 1.32 m
        self.crest_elevation = zT + self.wes_drop
        zc = self.crest_elevation
        self.tangent_point = (xT, zT)
        self.chute_start = self.tangent_point
        self.pool_level = zc + self.upstream_head
        self.reservoir_floor = self.pool_level - self.tank_depth
        _floor_above_toe(self.reservoir_floor, self.pool_level)
        self.y_top = self.pool_level + self.air_height

        ds = self.dp/4.0
        # upstream quadrant, built from the crest upstream, then reversed
        arcs = []
        cx, cy, theta = 0.0, zc - self.upstream_arcs[0][0]*Hd, 0.0
        R_prev = None
        for R, X in self.upstream_arcs:
            R *= Hd
            if R_prev is not None:
                ux, uy = -math.sin(theta), math.cos(theta)
                px, py = cx + R_prev*ux, cy + R_prev*uy
                cx, cy = px - R*ux, py - R*uy
            s = min(1.0, (X*Hd + cx)/R)
            th1 = math.asin(s)
            a = np.linspace(theta, th1, max(2, int(math.ceil(
                max((th1 - theta)*R/ds, (th1 - theta)/math.radians(2))))
                + 1))
            arcs.append(np.column_stack([cx - R*np.sin(a), cy + R*np.cos(a)]))
            theta, R_prev = th1, R
        quad = np.concatenate(arcs)[::-1]
        self.face_x = float(quad[0, 0])
        self.face_top = float(quad[0, 1])
        self.x_start = self.face_x - self.reservoir_length
        # the pool fills the reservoir and the space over the upstream
        # quadrant up to the crest: no air below the pool level
        self.water_x_end = 0.0
        if self.reservoir_floor >= self.face_top:
            raise ValueError(
                'the tank is too shallow for the upstream quadrant: its '
                'floor (y = %.3f m) must lie below the quadrant\'s top '
                '(y = %.3f m): a tank deeper than %.3f m'
                % (self.reservoir_floor, self.face_top,
                   self.pool_level - self.face_top))

        # WES curve from the crest to T, arc-length steps <= dp/4
        xf = np.linspace(0.0, xT, 20001)
        sf = np.concatenate([[0.0], np.cumsum(np.hypot(
            np.diff(xf), np.diff(self.wes_y(xf))))])
        m = max(2, int(math.ceil(sf[-1]/ds)))
        xw = np.interp(np.linspace(0.0, sf[-1], m + 1), sf, xf)
        xw[-1] = xT
        wes = np.column_stack([xw, zc - self.wes_y(xw)])

        P = []
        if self.back_wall:
            P.append((self.x_start, self.y_top))
        P += [(self.x_start, self.reservoir_floor),
              (self.face_x, self.reservoir_floor)]
        P += [tuple(p) for p in quad]
        P += [tuple(p) for p in wes[1:]]
        h, l = self.step_height, self.step_length
        for k in range(1, self.n_steps + 1):
            P.append((xT + (k - 1)*l, zT - k*h))
            if k < self.n_steps:
                P.append((xT + k*l, zT - k*h))
        self.x_end = xT + self.n_steps*l + self.downstream_length
        P.append((self.x_end, zT - self.n_steps*h))
        self.profile = SolidProfile(P)

    # -- the WES curve --------------------------------------------------------
    @classmethod
    def wes_y_cm(cls, x_cm):
        """Table 2's WES curve, y = 0.0304 x^1.85, x and y in centimetres
        (y measured down from the crest)."""
        return cls.wes_coefficient*np.power(np.asarray(x_cm, dtype=float),
                                            cls.wes_exponent)

    @classmethod
    def wes_slope_cm(cls, x_cm):
        """dy/dx of the WES curve (dimensionless)."""
        return cls.wes_coefficient*cls.wes_exponent*np.power(
            np.asarray(x_cm, dtype=float), cls.wes_exponent - 1.0)

    @classmethod
    def wes_y(cls, x):
        """The WES curve with x and y in metres: y = 0.01 wes_y_cm(100 x)."""
        return 0.01*cls.wes_y_cm(100.0*np.asarray(x, dtype=float))

    @classmethod
    def wes_design_head_cm(cls):
        """Design head Hd (cm) implied by the coefficient: the standard WES
        crest is y = x^1.85/(2 Hd^0.85), so Hd = (1/(2 a))^(1/0.85)."""
        return (1.0/(2.0*cls.wes_coefficient))**(1.0/(cls.wes_exponent - 1.0))

    @property
    def crest(self):
        """The crest (x = 0, top of the WES curve)."""
        return (0.0, self.crest_elevation)

    def monitoring_points(self, path=None, offset_scale=1.0):
        """The seven DO monitoring points placed on this geometry by the
        rules stored in ``cheng_points.json`` (see
        :func:`load_cheng_points`): anchor "crest" = (0, crest + offset);
        anchor "step_edge" = the edge of ``step`` + offset along the
        pseudo-bottom normal. ``offset_scale`` multiplies every offset
        (:meth:`dc_offset_scale`: the rule's depths at another q)."""
        out = []
        for p in load_cheng_points(path):
            offset = offset_scale*p.normal_offset
            if p.anchor == 'crest':
                x, y = 0.0, self.crest_elevation + offset
            elif p.anchor == 'step_edge':
                ex, ey = self.step_edges()[p.step - 1]
                nx, ny = self.chute_normal
                x, y = ex + offset*nx, ey + offset*ny
            else:
                raise ValueError('unknown anchor %r' % p.anchor)
            out.append(MonitoringPoint(p.number, x, y, p.anchor, p.step,
                                       offset, p.reason))
        return out

    def stations(self, path=None):
        """The :class:`Station` of each monitoring point: point 1's is the
        vertical over the crest, the flow across it horizontal; the
        chute's are the pseudo-bottom normals from their step edges, the
        flow down the slope."""
        nx, ny = self.chute_normal
        edges = self.step_edges()
        out = []
        for p in self.monitoring_points(path):
            if p.anchor == 'crest':
                out.append(Station(p, self.crest, (0.0, 1.0), (1.0, 0.0)))
            else:
                out.append(Station(p, edges[p.step - 1], (nx, ny),
                                   (ny, -nx)))
        return out

    def dc_offset_scale(self, path=None):
        """dc(q)/dc(q_rule): the factor that puts the points at the depths
        their rule names (fractions of the critical depth dc = (q^2/g)^1/3)
        for this geometry's q, where ``cheng_points.json`` sets them for
        its ``rule_q`` (Table 2's printed q)."""
        with open(path or CHENG_POINTS_FILE) as f:
            rule_q = float(json.load(f)['rule_q'])
        return (self.q/rule_q)**(2.0/3.0)


def load_cheng_points(path=None):
    """The DO monitoring points of Cheng's chute from
    ``sphreaer_pysph/data/cheng_points.json``: a list of
    :class:`MonitoringPoint` (x, y in m for the default
    :class:`ChengSpillway`), numbered 1 (crest) to 7 (toe)."""
    with open(path or CHENG_POINTS_FILE) as f:
        data = json.load(f)
    pts = [MonitoringPoint(int(p['number']), float(p['x']), float(p['y']),
                           p['anchor'], p.get('step'),
                           float(p['normal_offset']), p['reason'])
           for p in data['points']]
    return sorted(pts, key=lambda p: p.number)


# ---------------------------------------------------------------------------
# The lid of the air duct
# ---------------------------------------------------------------------------
class Lid:
    """A wall with the fluid *below* it: a :class:`SolidProfile` mirrored in
    y, so that the same wall-layer construction and distance queries serve
    (vertices with x non-decreasing, as for the solid)."""

    def __init__(self, vertices):
        V = np.asarray(vertices, dtype=float)
        self.vertices = V
        self._mirror = SolidProfile(np.column_stack([V[:, 0], -V[:, 1]]))

    def elevation(self, x):
        """Elevation (m) of the lid's lower face at x."""
        return -self._mirror.surface(x)

    def signed_distance(self, x, y):
        """Distance to the lid, > 0 below it (in the fluid)."""
        return self._mirror.signed_distance(x, -np.asarray(y, dtype=float))

    def wall_points(self, dp, layers=3):
        """(x, y, layer) of ``layers`` rows of wall particles above the lid,
        as :meth:`SolidProfile.wall_points`."""
        x, y, k = self._mirror.wall_points(dp, layers)
        return x, -y, k


def duct_lid(geometry, band, x_from, top=None, floor_band=None):
    """The lid over a spillway that closes the air into a duct: horizontal
    at ``top`` (default the geometry's ``y_top``) over the reservoir and the
    crest, then parallel to the pseudo-bottom at the normal distance
    ``band`` (m) above it, then horizontal at ``floor_band`` (default
    ``band``) above the downstream floor, to the geometry's ``x_end``; it
    starts at ``x_from`` (upstream of the inflow buffers). Where the solid
    lies below the pseudo-bottom (the WES curve upstream of T, the steps'
    inner corners) the duct is deeper than ``band``. Returns a :class:`Lid`."""
    top = geometry.y_top if top is None else float(top)
    floor_band = band if floor_band is None else float(floor_band)
    x0, y0 = geometry.chute_start
    slope = geometry.chute_slope
    offset = band/math.cos(math.atan(slope))
    x1 = x0 + (y0 + offset - top)/slope
    x2 = x0 + (y0 + offset - floor_band)/slope
    if not x2 < geometry.x_end:
        # the sloped lid reaches the floor band's height past the floor
        raise ValueError('the duct lid does not fit: band %g m over the '
                         'chute meets the floor band at x = %.4f m, past '
                         'the floor\'s end x = %.4f m (a thinner band or a '
                         'longer --downstream-length)'
                         % (band, x2, geometry.x_end))
    if not x_from < x1 < x2:
        raise ValueError('the duct lid does not fit: band %g m, top %g m'
                         % (band, top))
    return Lid([(x_from, top), (x1, top), (x2, floor_band),
                (geometry.x_end, floor_band)])
