"""export.rings, the keyhole and split of polygons as GDS/DXF hold them, against independent
constructions: shapely's own predicates and polygons with holes, gdstk's booleans, the DRC's
keyhole reader (make_valid), the one-hole-at-a-time shapely keyhole."""

from __future__ import annotations

import gdstk
import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon

from memsyn_cli.export import rings
from memsyn_cli.layout import drc
from memsyn_cli.layout.model import PolygonData


def _xor_area(ring, exterior, holes) -> float:
    """The area between a keyhole ring (its region as GEOS makes it valid) and the polygon with holes.
    (Not gdstk's boolean: its own keyholes cut at new points, 0.1 nm off, a few 1e-4 µm² per hole.)"""
    return shapely.make_valid(Polygon(ring)).symmetric_difference(Polygon(exterior, holes)).area


def _gdstk_xor_area(ring, other) -> float:
    return sum(p.area() for p in gdstk.boolean(gdstk.Polygon(ring), gdstk.Polygon(other), "xor", precision=1e-4))


def _square(cx, cy, s):
    return np.array([(cx - s, cy - s), (cx + s, cy - s), (cx + s, cy + s), (cx - s, cy + s)])


def _perforated(rng, n_side=9, jitter=True):
    """A wobbly outline with a grid of square, triangular and rotated holes (some in one row, at one
    height: rays through vertices), on the 1 nm grid."""
    t = np.linspace(0, 2 * np.pi, 180, endpoint=False)
    r = 100 + (8 * rng.random(180) if jitter else 0)
    ext = np.round(np.c_[110 + r * np.cos(t), 110 + r * np.sin(t)], 3)
    holes = []
    for i in range(n_side):
        for j in range(n_side):
            c = np.array([50 + 15 * i, 50 + 15 * j], float)
            if np.hypot(*(c - 110)) > 70:
                continue
            kind = (i + j) % 3
            if kind == 0:
                h = _square(*c, 4)
            elif kind == 1:
                h = c + np.array([(-4, -3), (4, -3), (0, 4)])
            else:
                a = rng.random() * np.pi
                h = c + 4 * np.c_[np.cos(a + np.arange(5) * 2 * np.pi / 5), np.sin(a + np.arange(5) * 2 * np.pi / 5)]
            holes.append(np.round(h, 3))
    return ext, holes


@pytest.mark.parametrize("seed", range(4))
def test_keyhole_is_the_polygon_with_its_holes(seed):
    """All holes bridged at once: only the polygon's own vertices (each bridge end twice), the same
    region as the polygon with holes (gdstk XOR), read back by the DRC's keyhole reader as the same
    exterior and holes, and as the shapely one-hole-at-a-time keyhole."""
    rng = np.random.default_rng(seed)
    ext, holes = _perforated(rng)
    assert len(holes) > 30
    V = np.concatenate([ext, *holes])
    assert rings._keyhole_index(V, rings._grid(V, V[0]), [len(r) for r in [ext, *holes]]) is not None  # all at once
    ring = rings.keyhole(ext, holes)
    assert len(ring) == len(ext) + sum(len(h) + 2 for h in holes)
    own = {tuple(v) for r in [ext, *holes] for v in r}
    assert {tuple(v) for v in ring} == own
    assert _xor_area(ring, ext, holes) < 1e-6
    e, hs = drc.unkeyhole(ring)
    assert len(hs) == len(holes)
    back = Polygon(e, hs)
    assert back.symmetric_difference(Polygon(ext, holes)).area < 1e-9
    seq = rings.keyhole_sequential(ext, [h[::-1] if rings._signed_area(h) > 0 else h for h in holes])
    assert _gdstk_xor_area(ring, seq) < 1e-9  # gdstk reads the two keyhole rings as one region


def test_keyhole_falls_back_to_one_hole_at_a_time(monkeypatch):
    """Where the all-at-once bridges decline, the shapely keyhole gives the same region."""
    ext, holes = _perforated(np.random.default_rng(7), n_side=5)
    monkeypatch.setattr(rings, "_bridged", lambda *a: None)
    ring = rings.keyhole(ext, holes)
    assert _xor_area(ring, ext, holes) < 1e-6
    assert len(drc.unkeyhole(ring)[1]) == len(holes)


def _shapely_blocked(a, b, p, q) -> bool:
    """The reference: the open segment a-b meets edge p-q other than at a or b (shapely)."""
    seg = LineString([a, b])
    inter = seg.intersection(LineString([p, q]))
    if inter.is_empty:
        return False
    if inter.geom_type not in ("Point", "MultiPoint"):
        return True
    return not {tuple(c) for c in shapely.get_coordinates(inter)} <= {tuple(a), tuple(b)}


def test_segment_predicate_matches_shapely():
    """The exact integer test of a bridge or chord against an edge, on a 5 x 5 grid where touching,
    collinear and shared-end cases are common, agrees with shapely's intersection in every case;
    and a check forced to pass would let crossings through (the reference finds many)."""
    rng = np.random.default_rng(3)
    pts = rng.integers(0, 5, size=(4000, 4, 2))
    pts = pts[(pts[:, 0] != pts[:, 1]).any(1) & (pts[:, 2] != pts[:, 3]).any(1)]
    got = rings._blocked(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    want = np.array([_shapely_blocked(*map(tuple, map(lambda v: v.astype(float), p))) for p in pts])
    assert want.sum() > 500 and (~want).sum() > 500
    assert (got == want).all()


def test_clear_pairs_through_rows_matches_dense(monkeypatch):
    """Segments against many edges: the listing in rows finds the same blocked segments as the dense test."""
    rng = np.random.default_rng(5)
    p = rng.integers(0, 2000, size=(3000, 2))
    q = p + rng.integers(-40, 40, size=(3000, 2))
    a = rng.integers(0, 2000, size=(400, 2))
    b = a + rng.integers(-200, 200, size=(400, 2))
    dense = rings._clear_pairs(a, b, p, q)
    monkeypatch.setattr(rings, "DENSE", 1)
    rows = rings._clear_pairs(a, b, p, q)
    assert (dense == rows).all() and 0 < dense.sum() < len(a)
    tree = shapely.STRtree([LineString([u, v]) for u, v in zip(p.astype(float), q.astype(float))])
    ref = np.array([not any(_shapely_blocked(tuple(x), tuple(y), tuple(p[e].astype(float)), tuple(q[e].astype(float)))
                            for e in tree.query(LineString([x, y])))
                    for x, y in zip(a.astype(float), b.astype(float))])
    assert (dense == ref).all()


def test_locally_inside_matches_shapely():
    """A direction at a vertex points into the polygon exactly when a point a little along it is inside
    (shapely), at convex and reflex corners, for both orientations' 'material on the left'."""
    rng = np.random.default_rng(11)
    t = np.sort(rng.random(40)) * 2 * np.pi
    r = 1000 + rng.integers(0, 800, 40)
    ring = np.round(np.c_[r * np.cos(t), r * np.sin(t)]).astype(np.int64)
    poly = Polygon(ring)
    assert poly.is_valid and rings._signed_area(ring.astype(float)) > 0
    v = np.repeat(ring, 36, axis=0)
    ang = np.tile(np.arange(36) * 10 + 5, len(ring)) * np.pi / 180
    d = np.round(np.c_[np.cos(ang), np.sin(ang)] * 1000).astype(np.int64)
    prv, nxt = np.repeat(np.roll(ring, 1, 0), 36, 0), np.repeat(np.roll(ring, -1, 0), 36, 0)
    got = rings._locally_inside(v, prv, nxt, d)
    want = np.array([poly.contains(Point(x + 1e-3 * dx, y + 1e-3 * dy)) for (x, y), (dx, dy) in zip(v, d)])
    assert (got == want).all() and want.any() and not want.all()


def test_split_tiles_the_polygon_with_its_own_vertices():
    """A 9000-vertex outline split at 4000: every piece within the limit, only its own vertices, the
    pieces' areas add up to the polygon's (no overlap) and their union is the polygon (no gap)."""
    t = np.linspace(0, 2 * np.pi, 9000, endpoint=False)
    r = 500 + 60 * np.sin(37 * t) + 20 * np.cos(11 * t)
    ring = np.round(np.c_[r * np.cos(t), r * np.sin(t)], 3)
    pieces = rings.split(ring, 4000)
    assert len(pieces) >= 3 and max(map(len, pieces)) <= 4000
    own = {tuple(v) for v in ring}
    assert all(tuple(v) in own for p in pieces for v in p)
    poly = Polygon(ring)
    assert abs(sum(abs(rings._signed_area(p)) for p in pieces) - poly.area) < 1e-6
    assert shapely.union_all([Polygon(p) for p in pieces]).symmetric_difference(poly).area < 1e-6


def test_memo_gives_each_copy_its_own_vertices():
    """A polygon with holes stepped over a mask: outlines through one memo are exactly each copy's own
    keyholed rings, the same as without the memo, and the shape is keyholed once."""
    ext, holes = _perforated(np.random.default_rng(2), n_side=6)
    memo: dict = {}
    for off in [(0.0, 0.0), (1234.567, -89.001), (5e5, 3e5)]:
        p = PolygonData(np.round(ext + off, 3), [np.round(h + off, 3) for h in holes])
        with_memo = rings.outlines(p, memo=memo)
        without = rings.outlines(p)
        assert len(with_memo) == len(without)
        assert all(np.array_equal(a, b) for a, b in zip(with_memo, without))
    assert len(memo) == 1


def test_keyhole_of_holes_touching_at_a_vertex():
    """Two holes that touch at one vertex (a valid polygon): the ray from the left hole's rightmost
    vertex runs into the other hole; the all-at-once bridges decline it and the one-hole-at-a-time
    fallback gives the polygon with its holes."""
    ext = np.array([(0, 0), (20, 0), (20, 20), (0, 20)], float)
    a = np.array([(6, 8), (10, 10), (6, 12)], float)
    b = np.array([(10, 10), (12, 8), (14, 10), (12, 12)], float)
    assert Polygon(ext, [a, b]).is_valid
    ring = rings.keyhole(ext, [a, b])
    assert abs(abs(rings._signed_area(ring)) - Polygon(ext, [a, b]).area) < 1e-9
    assert _xor_area(ring, ext, [a, b]) < 1e-9


def test_polygon_data_pickles():
    """PolygonData through pickle (worker processes): the same rings, read-only again."""
    import pickle

    p = PolygonData(np.array([(0, 0), (2, 0), (2, 2.5)]), [np.array([(1, 0.5), (1.5, 0.5), (1.5, 1)])], "link:a")
    q = pickle.loads(pickle.dumps(p))
    assert q == p and not q.exterior.flags.writeable


def test_a_polygon_spanning_over_2_1_m_takes_the_exact_fallbacks():
    """Beyond SPAN_NM the grid's cross products would overflow int64: the vectorised keyhole and the
    chord search decline (shapely's keyhole, gdstk's fracture), and the result is still the polygon."""
    L = 2.2e6  # µm: 2^31 nm is 2.147e6 µm
    ext = np.array([(0, 0), (L, 0), (L, L), (0, L)], float)
    hole = np.array([(1000, 1000), (1000, 2000), (2000, 2000), (2000, 1000)], float)
    V = np.concatenate([ext, hole])
    assert rings._keyhole_index(V, rings._grid(V, V[0]), [4, 4]) is None
    ring = rings.keyhole(ext, [hole])
    assert abs(abs(rings._signed_area(ring)) - Polygon(ext, [hole]).area) < 1e-3
    assert len(drc.unkeyhole(ring)[1]) == 1


@pytest.mark.parametrize("offset", [0.0, 5e4, 3e5, 2e6])
def test_a_keyhole_far_from_the_origin_reads_back_as_its_holes(offset):
    """A perforated plate keyholed for GDS and placed anywhere on a wafer (up to 2 m out) is read back
    by the DRC's reader as its exterior and every hole (the area check about the first vertex: raw
    coordinates lost 16 µm² at 1e6 µm, and the holes with it)."""
    ext, holes = _perforated(np.random.default_rng(3))
    ext, holes = ext + offset, [h + offset for h in holes]
    e, hs = drc.unkeyhole(rings.keyhole(ext, holes))
    assert len(hs) == len(holes)
    assert Polygon(e, hs).symmetric_difference(Polygon(ext, holes)).area < 1e-6
