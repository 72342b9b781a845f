"""Polygons as GDS/DXF can hold them: no holes (keyhole outlines), at most MAX_POINTS vertices.

Keyholes are exact: each hole is joined to the outline by a zero-width bridge between two
existing vertices (the hole's rightmost and one of another ring's that it sees without crossing
any edge), so no vertex leaves the 1 nm grid and the area is unchanged. (gdstk.boolean's keyholes
cut to new, off-grid points on the outline, which the GDS grid then moves by up to 0.5 nm.)
An outline of more than max_points vertices is split the same way, along chords between two of
its own vertices; only where no such chord exists does gdstk.fracture cut it (at new points,
snapped to the grid, shared by the pieces on either side).

Vectorised: all holes of a polygon are bridged at once (the ray and triangle of ear-clipping hole
elimination, in numpy), every bridge and chord is tested exactly on the integer nanometre grid
against the edges near it (a dense test when small, else boxes listed in rows), and the rings are
walked into one outline by ranking a linked list (pointer jumping), with no Python loop per hole
or vertex. A 10 x 10 array of the platform die and a 1 mm plate with 3600 release holes: 0.8 s,
from 54 s (a loaded 2-core machine) for the one-hole-at-a-time shapely search
(`keyhole_sequential`, kept as the fallback for a polygon where a bridge check fails).
"""

from __future__ import annotations

import gdstk
import numpy as np

from memsyn_cli.layout.model import PolygonData

MAX_POINTS = 4000  # readers that take the GDS record length as signed break above 4095; 8190 is the hard limit
PRECISION_UM = 1e-4  # fracturing at 0.1 nm, then snapped to the 1 nm grid
GRID_DIGITS = 3


def _signed_area(r: np.ndarray) -> float:
    x, y = r[:, 0] - r[0, 0], r[:, 1] - r[0, 1]  # about the first vertex: no cancellation far from the origin
    return 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))


SPAN_NM = 2**31  # a polygon spanning less (2.1 m): products of two grid differences, and sums of two, fit int64


def _grid(r: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """Vertices as int64 nanometres from `origin`: the predicates below are exact integer arithmetic
    for a polygon spanning less than SPAN_NM (the callers take their fallbacks beyond)."""
    return np.round((r - origin) * 10**GRID_DIGITS).astype(np.int64)


def _cross(o, a, b):
    return (a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1]) - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0])


def _inside_open(a, b, x):
    """x lies on the open segment a-b."""
    return ((_cross(a, b, x) == 0) & (((x - a) * (b - a)).sum(-1) > 0) & (((x - b) * (a - b)).sum(-1) > 0))


def _blocked(a, b, p, q) -> np.ndarray:
    """Segment a-b meets edge p-q other than at a or b (element-wise; exact on integers): a proper
    crossing, an end of the edge inside the segment, a collinear overlap, or the edge itself (a chord
    along a keyhole's bridge)."""
    d1, d2 = _cross(a, b, p), _cross(a, b, q)
    d3, d4 = _cross(p, q, a), _cross(p, q, b)
    proper = (np.sign(d1) * np.sign(d2) < 0) & (np.sign(d3) * np.sign(d4) < 0)
    collinear = (d3 == 0) & (d4 == 0)
    same = (((a == p).all(-1) & (b == q).all(-1)) | ((a == q).all(-1) & (b == p).all(-1)))  # the edge itself
    return (proper | same | _inside_open(a, b, p) | _inside_open(a, b, q)
            | (collinear & (_inside_open(p, q, a) | _inside_open(p, q, b))))


def _boxes_meet(lo1, hi1, lo2, hi2) -> np.ndarray:
    return ((lo1[..., 0] <= hi2[..., 0]) & (lo2[..., 0] <= hi1[..., 0])
            & (lo1[..., 1] <= hi2[..., 1]) & (lo2[..., 1] <= hi1[..., 1]))


class _Rows:
    """Boxes (int64 lo, hi corners) listed in horizontal rows of one height, for the pairs of query
    boxes and listed boxes that overlap: numpy sorting and searching, no Python loop per box."""

    def __init__(self, lo: np.ndarray, hi: np.ndarray, cell: int | None = None):
        self.lo, self.hi = lo, hi
        h = hi[:, 1] - lo[:, 1]
        if cell is None:  # about the median box, and at most 5 listings a box on average
            cell = max(1, int(np.median(h)) if len(h) else 1, int(h.sum()) // (4 * max(1, len(h))) + 1)
        self.cell = cell
        self.y0 = int(lo[:, 1].min()) if len(lo) else 0
        r0, r1 = (lo[:, 1] - self.y0) // cell, (hi[:, 1] - self.y0) // cell
        self.r0 = r0
        item, row = _expand(r0, r1)
        o = np.argsort(row, kind="stable")
        self.row, self.item = row[o], item[o]
        self.top = int(r1.max()) if len(r1) else -1

    def pairs(self, qlo: np.ndarray, qhi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(query, item) index pairs whose boxes overlap, each pair once."""
        r0 = np.clip((qlo[:, 1] - self.y0) // self.cell, 0, None)
        r1 = np.clip((qhi[:, 1] - self.y0) // self.cell, None, self.top)
        qid, row = _expand(r0, r1)
        a = np.searchsorted(self.row, row, "left")
        b = np.searchsorted(self.row, row, "right")
        k, at = _expand(a, b - 1)
        q, it = qid[k], self.item[at]
        keep = (_boxes_meet(qlo[q], qhi[q], self.lo[it], self.hi[it])
                & (row[k] == np.maximum(r0[q], self.r0[it])))  # the pair from one row only
        return q[keep], it[keep]


def _expand(first: np.ndarray, last: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(i, v) for every integer v in first[i]..last[i] (empty where last < first)."""
    n = np.maximum(last - first + 1, 0)
    i = np.repeat(np.arange(len(first)), n)
    return i, first[i] + (np.arange(len(i)) - np.repeat(np.cumsum(n) - n, n))


DENSE = 1 << 20  # query x item pairs tested as one dense matrix; above, through _Rows


def _box_pairs(qlo, qhi, lo, hi, rows: "_Rows | None" = None) -> tuple[np.ndarray, np.ndarray]:
    """(query, item) index pairs whose boxes overlap: a dense test when small, else listed in rows."""
    if len(qlo) * len(lo) <= DENSE or rows is None and len(qlo) * len(lo) <= 16 * DENSE and len(qlo) < 4:
        return np.nonzero(_boxes_meet(qlo[:, None], qhi[:, None], lo[None], hi[None]))
    return (rows or _Rows(lo, hi)).pairs(qlo, qhi)


def _clear_pairs(a, b, p, q, rows: "_Rows | None" = None) -> np.ndarray:
    """For each segment k (a[k]-b[k]): it meets none of the edges p-q but at its ends."""
    ok = np.ones(len(a), bool)
    if not len(a) or not len(p):
        return ok
    k, e = _box_pairs(np.minimum(a, b), np.maximum(a, b), np.minimum(p, q), np.maximum(p, q), rows)
    ok[k[_blocked(a[k], b[k], p[e], q[e])]] = False
    return ok


def _angle(v, nxt, d) -> np.ndarray:
    """The direction d at vertex v, counter-clockwise from the outgoing edge v->nxt, in [0, 2pi)."""
    e = (nxt - v).astype(float)
    d = d.astype(float)
    return np.mod(np.arctan2(e[..., 0] * d[..., 1] - e[..., 1] * d[..., 0], (e * d).sum(-1)), 2 * np.pi)


def _locally_inside(v, prv, nxt, d) -> np.ndarray:
    """The direction d at vertex v points into the material (on the left of prv->v->nxt)."""
    e_out, e_in = nxt - v, prv - v
    turn = _cross(v, nxt, prv)  # e_out x e_in > 0: a convex corner
    c1 = e_out[..., 0] * d[..., 1] - e_out[..., 1] * d[..., 0]  # e_out x d
    c2 = d[..., 0] * e_in[..., 1] - d[..., 1] * e_in[..., 0]  # d x e_in
    c3 = e_in[..., 0] * d[..., 1] - e_in[..., 1] * d[..., 0]  # e_in x d
    return np.where(turn > 0, (c1 > 0) & (c2 > 0), ~((c3 >= 0) & (-c1 >= 0)))


def keyhole(exterior: np.ndarray, holes) -> np.ndarray:
    """One hole-free ring of the polygon: every hole bridged to the outline vertex to vertex.

    All holes at once, vectorised (as in ear-clipping hole elimination, mirrored): from each hole's
    rightmost vertex M a ray to +x meets the nearest edge of another ring (the outline or a hole
    further right); the bridge goes to that edge's right end P, or, if vertices of other rings lie
    in the triangle (M, hit, P), to the one of them at the least angle to the ray. Every bridge is
    then checked exactly on the integer grid against every edge and every other bridge; a polygon
    where any check fails (degenerate input) is keyholed one hole at a time (`keyhole_sequential`)."""
    rings = [np.asarray(exterior, float), *(np.asarray(h, float) for h in holes)]
    V = np.concatenate(rings)
    idx = _keyhole_index(V, _grid(V, V[0]), [len(r) for r in rings])
    return V[idx] if idx is not None else _sequential(exterior, holes)


def _sequential(exterior, holes) -> np.ndarray:
    outer = exterior if _signed_area(exterior) > 0 else exterior[::-1]
    return keyhole_sequential(outer, [h if _signed_area(h) < 0 else h[::-1] for h in holes])


def _keyhole_index(V: np.ndarray, q: np.ndarray, lens) -> np.ndarray | None:
    """The keyhole ring of [exterior, holes...], concatenated in V (ring k has lens[k] vertices; q:
    V on the grid), as indices into V (the exterior walked counter-clockwise, the holes clockwise),
    or None where `_bridged` declines."""
    if np.ptp(q) >= SPAN_NM:
        return None
    lens = np.asarray(lens)
    start = np.r_[0, np.cumsum(lens)[:-1]]
    rid = np.repeat(np.arange(len(lens)), lens)
    x, y = q[:, 0] - q[start[rid], 0], q[:, 1] - q[start[rid], 1]
    nxt = np.arange(len(V)) + 1
    nxt[start + lens - 1] = start
    area = np.add.reduceat(x * y[nxt] - x[nxt] * y, start)  # twice each ring's signed area
    flip = (area > 0) != (np.arange(len(lens)) == 0)  # the exterior counter-clockwise, holes clockwise
    local = np.arange(len(V)) - start[rid]
    order = np.where(flip[rid], start[rid] + lens[rid] - 1 - local, np.arange(len(V)))
    if len(lens) == 1:
        return order
    idx = _bridged(q[order], lens, start, rid, local)
    return None if idx is None else order[idx]


def _bridged(q, lens, start, rid, local) -> np.ndarray | None:
    """The keyhole ring of the rings concatenated in q (int64 grid; ring k: q[start[k]:start[k] +
    lens[k]], the outer counter-clockwise, the holes clockwise) as indices into q, or None where a
    check fails."""
    nxt = start[rid] + (local + 1) % lens[rid]
    nh = len(lens) - 1
    # each hole's rightmost vertex (the first of a tie)
    top = np.maximum.reduceat(q[:, 0], start)
    at = np.flatnonzero(q[:, 0] == top[rid])
    M = at[np.unique(rid[at], return_index=True)[1]][1:]
    mq = q[M]
    # the ray from M to +x: the nearest edge of another ring that it meets
    p, pn = q, q[nxt]
    elo, ehi = np.minimum(p, pn), np.maximum(p, pn)
    rows = _Rows(elo, ehi) if nh * len(q) > DENSE else None
    hit_edge = np.full(nh, -1)
    hit_x = np.full(nh, np.inf)
    h, e = _box_pairs(mq, np.c_[np.full(nh, q[:, 0].max()), mq[:, 1]], elo, ehi, rows)
    keep = (p[e, 1] != pn[e, 1]) & (rid[e] != h + 1)
    h, e = h[keep], e[keep]
    a, b = p[e].astype(float), pn[e].astype(float)
    xi = a[:, 0] + (mq[h, 1] - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    good = xi > mq[h, 0]
    h, e, xi = h[good], e[good], xi[good]
    o = np.lexsort((e, xi, h))
    h, e, xi = h[o], e[o], xi[o]
    firsts = np.r_[True, h[1:] != h[:-1]] if len(h) else np.zeros(0, bool)
    hit_edge[h[firsts]], hit_x[h[firsts]] = e[firsts], xi[firsts]
    if (hit_edge < 0).any():
        return None  # a hole no ray leaves: not inside the outline
    ea, eb = hit_edge, nxt[hit_edge]
    # the hit edge's right end (of a vertical edge, the end nearer the ray: a smaller triangle)
    P = np.where((q[ea, 0] > q[eb, 0]) | ((q[ea, 0] == q[eb, 0]) & (np.abs(q[ea, 1] - mq[:, 1]) <= np.abs(q[eb, 1] - mq[:, 1]))), ea, eb)
    exact = np.zeros(nh, bool)
    for end in (ea, eb):  # the ray meets a vertex: that vertex
        at = (q[end, 1] == mq[:, 1]) & (q[end, 0] == hit_x)
        P = np.where(at, end, P)
        exact |= at
    # vertices of other rings in the triangle (M, hit, P): the one at the least angle to the ray
    target = P.copy()
    Mf, If = mq.astype(float), np.c_[hit_x, mq[:, 1].astype(float)]
    Pf = q[P].astype(float)
    tlo = np.floor(np.minimum(np.minimum(Mf, If), Pf)).astype(np.int64)
    thi = np.ceil(np.maximum(np.maximum(Mf, If), Pf)).astype(np.int64)
    todo = np.nonzero(~exact)[0]
    h, v = _box_pairs(tlo[todo], thi[todo], q, q, _Rows(q, q, rows.cell) if rows is not None else None)
    h = todo[h]
    keep = (q[v, 0] > mq[h, 0]) & (rid[v] != h + 1)
    h, v = h[keep], v[keep]
    x = q[v].astype(float)
    c1, c2, c3 = _cross(Mf[h], If[h], x), _cross(If[h], Pf[h], x), _cross(Pf[h], Mf[h], x)
    inside = ((c1 >= 0) & (c2 >= 0) & (c3 >= 0)) | ((c1 <= 0) & (c2 <= 0) & (c3 <= 0))
    h, v = h[inside], v[inside]
    if len(h):
        tan = np.abs(x[inside, 1] - Mf[h, 1]) / (x[inside, 0] - Mf[h, 0])
        o = np.lexsort((q[v, 0], tan, h))
        h, v = h[o], v[o]
        firsts = np.r_[True, h[1:] != h[:-1]]
        target[h[firsts]] = v[firsts]
    # the checks, exact: every bridge meets no edge and no other bridge but at its ends
    a, b = q[M], q[target]
    if not _clear_pairs(a, b, p, pn, rows).all():
        return None
    if nh > 1:
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        k, j = _box_pairs(lo, hi, lo, hi)
        k, j = k[k < j], j[k < j]
        if (_blocked(a[k], b[k], a[j], b[j]) | _blocked(a[j], b[j], a[k], b[k])).any():
            return None
    prv = start[rid] + (local - 1) % lens[rid]
    if not _locally_inside(q[target], q[prv[target]], q[nxt[target]], a - b).all():
        return None
    # one walk round all rings: each hole spliced in at its bridge's vertex T (T, M, the hole, M
    # again, T again), several at one vertex in descending angle from the outgoing edge so that no
    # two bridges cross there; as a linked list of nodes (the vertices, then each hole's second M,
    # then each bridge's second T), ranked by pointer jumping (numpy, no loop per vertex)
    theta = _angle(q[target], q[nxt[target]], a - b)
    back = _angle(q[M], q[nxt[M]], b - a)  # each hole's own bridge, at its M
    N = len(q)
    hole = np.arange(nh)
    m_dup, t_dup = N + hole, N + nh + hole
    nextn = np.r_[nxt, t_dup, np.zeros(nh, np.int64)]
    nextn[prv[M]] = m_dup  # a hole's walk closes at its second M, which returns to T
    g = rid[target] - 1  # the hole a bridge ends on (-1: the outline)
    at_entry = (g >= 0) & (target == M[np.maximum(g, 0)])
    if (at_entry & (theta == back[np.maximum(g, 0)])).any():
        return None
    anchor = np.where(at_entry & (theta > back[np.maximum(g, 0)]), m_dup[np.maximum(g, 0)], target)
    o = np.lexsort((-theta, anchor))
    A, H = anchor[o], hole[o]
    if (np.diff(A) == 0).any() and (np.diff(theta[o])[np.diff(A) == 0] == 0).any():
        return None  # two bridges leave one vertex in one direction
    first = np.r_[True, A[1:] != A[:-1]]
    last = np.r_[A[1:] != A[:-1], True]
    old = nextn[A]
    prev_child = np.r_[0, H[:-1]]
    nextn[np.where(first, A, t_dup[prev_child])] = M[H]
    nextn[t_dup[H]] = np.where(last, old, M[np.r_[H[1:], 0]])
    total = len(nextn)
    pred0 = np.flatnonzero(nextn == 0)
    if len(pred0) != 1:
        return None
    nx = nextn.copy()
    nx[pred0] = -1
    d = (nx >= 0).astype(np.int64)
    for _ in range(int(np.ceil(np.log2(total))) + 1):
        has = nx >= 0
        if not has.any():
            break
        safe = np.where(has, nx, 0)
        d = d + np.where(has, d[safe], 0)
        nx = np.where(has, nx[safe], -1)
    if (nx >= 0).any():
        return None  # a hole the walk never reaches
    pos = total - 1 - d
    if (np.bincount(pos, minlength=total) != 1).any():
        return None
    walk = np.empty(total, np.int64)
    walk[pos] = np.arange(total)
    return np.r_[np.arange(N), M, target][walk]


def keyhole_sequential(outer: np.ndarray, holes) -> np.ndarray:
    """One hole at a time, the rightmost first, each to the nearest outline vertex whose bridge
    meets no edge (shapely; slow: the fallback of `keyhole` for degenerate polygons)."""
    import shapely
    from shapely.geometry import LineString, MultiLineString

    pending = list(holes)
    pending.sort(key=lambda h: -h[:, 0].max())  # rightmost first, as in ear-clipping hole elimination
    while pending:
        hole = pending.pop(0)
        rings = [outer, hole, *pending]
        walls = MultiLineString([np.vstack([r, r[:1]]) for r in rings])
        shapely.prepare(walls)
        m = int(np.argmax(hole[:, 0]))
        order = np.argsort(np.hypot(*(outer - hole[m]).T))
        for k in order:  # the nearest outline vertex whose bridge meets no edge on its way
            if _clear(LineString([outer[k], hole[m]]), walls):
                break
        else:  # no vertex sees it (cannot happen for a valid polygon): the nearest one
            k = int(order[0])
        h = np.roll(hole, -m, axis=0)
        outer = np.vstack([outer[: k + 1], h, h[:1], outer[k: k + 1], outer[k + 1:]])
    return outer


def _clear(seg, walls) -> bool:
    """The open segment meets no wall: it touches them only at its two end points."""
    import shapely

    inter = seg.intersection(walls)
    if inter.is_empty:
        return True
    if inter.geom_type not in ("Point", "MultiPoint"):
        return False
    ends = {tuple(c) for c in np.asarray(seg.coords)}
    return {tuple(c) for c in shapely.get_coordinates(inter)} <= ends


def split(ring: np.ndarray, max_points: int) -> list[np.ndarray]:
    """A ring of more than max_points vertices cut along chords between its own vertices (exact:
    no new vertex, the pieces tile the polygon), recursively; gdstk.fracture where no chord is found.
    Chords from 16 vertices spread along the ring to the 24 nearest vertices that leave each piece at
    least a quarter of the ring, the shortest first; a chord is taken when it meets no edge but at
    its ends and leaves both its vertices into the polygon (exact, vectorised)."""
    ring = np.asarray(ring, float)
    pieces = _split(ring, _grid(ring, ring[0]), np.arange(len(ring)), max_points)
    return [ring[p] if p.dtype.kind == "i" else p for p in pieces]


def _split(V: np.ndarray, q: np.ndarray, idx: np.ndarray, max_points: int) -> list[np.ndarray]:
    """`split` of the ring V[idx] (q: V on the grid): pieces as index arrays into V, or (where
    gdstk.fracture cuts at new points) as coordinate arrays."""
    if len(idx) <= max_points:
        return [idx]
    cut = _chord(V[idx], q[idx])
    if cut is None:
        pieces = gdstk.Polygon(V[idx]).fracture(max_points=max_points, precision=PRECISION_UM)
        return [np.round(p.points, GRID_DIGITS) for p in pieces]
    a, b = cut
    return _split(V, q, idx[a: b + 1], max_points) + _split(V, q, np.r_[idx[b:], idx[: a + 1]], max_points)


def _chord(ring: np.ndarray, q: np.ndarray) -> tuple[int, int] | None:
    """(a, b), a < b: the chord `split` cuts along (q: the ring on the grid), or None."""
    if np.ptp(q) >= SPAN_NM:
        return None  # (gdstk.fracture cuts it)
    n = len(ring)
    ahead, behind = np.roll(q, -1, axis=0), np.roll(q, 1, axis=0)
    prv, nxt = (behind, ahead) if _signed_area(ring) > 0 else (ahead, behind)  # the material on the left
    elo, ehi = np.minimum(q, ahead), np.maximum(q, ahead)
    starts = np.linspace(0, n, 16, endpoint=False).astype(int)
    window = (starts[:, None] + np.arange(n // 4, 3 * n // 4 + 1)[None]) % n  # both pieces keep a quarter
    d2 = ((q[window] - q[starts, None]) ** 2).sum(-1)
    d2[d2 == 0] = np.iinfo(np.int64).max  # a repeated vertex (a keyhole's bridge end) is no chord
    k = min(24, d2.shape[1])
    near = np.argpartition(d2, k - 1, axis=1)[:, :k]
    nd = np.take_along_axis(d2, near, 1)
    o = np.argsort(nd, axis=1, kind="stable")
    near, nd = np.take_along_axis(near, o, 1), np.take_along_axis(nd, o, 1)
    for r in np.argsort(nd[:, 0], kind="stable"):  # the start with the shortest chord first
        i = int(starts[r])
        js = window[r, near[r]][nd[r] < np.iinfo(np.int64).max]
        if not len(js):
            continue
        a = np.broadcast_to(q[i], (len(js), 2))
        lo, hi = np.minimum(q[i], q[js].min(0)), np.maximum(q[i], q[js].max(0))
        e = np.flatnonzero(_boxes_meet(lo, hi, elo, ehi))  # the edges near these chords
        ok = _clear_pairs(a, q[js], q[e], ahead[e])
        ok &= _locally_inside(a, prv[[i] * len(js)], nxt[[i] * len(js)], q[js] - q[i])
        ok &= _locally_inside(q[js], prv[js], nxt[js], q[i] - q[js])
        if ok.any():
            return tuple(sorted((i, int(js[np.argmax(ok)]))))
    return None


def outlines(p: PolygonData, max_points: int = MAX_POINTS, memo: dict | None = None) -> list[np.ndarray]:
    """Hole-free outlines of one polygon: holes become keyholes, and an outline of more than
    max_points vertices is split into pieces that union back to it.

    `memo` (a dict the caller keeps for one file) remembers the result of each shape as vertex
    indices, keyed by its vertices on the 1 nm grid relative to its first vertex: a mask that
    repeats a polygon (a die stepped over a wafer) keyholes and splits it once. The indices pick
    the polygon's own vertices, so a copy's outlines are exactly its own coordinates."""
    if not p.holes and len(p.exterior) <= max_points:
        return [p.exterior]  # the common case: the array itself, no copy
    rings = p.rings
    V = np.concatenate(rings) if p.holes else p.exterior
    q = _grid(V, V[0])  # the key, and the geometry every decision is made on
    key = None
    if memo is not None:
        key = (max_points, tuple(map(len, rings)), q.tobytes())
        got = memo.get(key)
        if got is not None:
            return [np.take(V, i, axis=0) for i in got]
    idx = _keyhole_index(V, q, list(map(len, rings))) if p.holes else np.arange(len(V))
    if idx is None:  # degenerate (or over 2.1 m): one hole at a time, no indices to remember
        return split(_sequential(p.exterior, p.holes), max_points)
    pieces = _split(V, q, idx, max_points)
    if memo is not None and all(i.dtype.kind == "i" for i in pieces):
        memo[key] = pieces
    return [np.take(V, i, axis=0) if i.dtype.kind == "i" else i for i in pieces]
