"""memsyn's own design-rule check, on the polygons as written, merged per layer as a fab's DRC does.

Rules (values from the process: `rules_for`):
- device rules on the mask as the etch leaves it (docs/etch.md): `device-width` (the line at the high
  corner, bias + tolerance), `device-trench` (the trench at the low corner, bias − tolerance);
- polygon rules on every written polygon: `validity` (closed, simple, no repeated vertex),
  `vertices` (at most 4000 per GDS boundary: of a GDS, each boundary as read; of a layout, each
  boundary the writers make of it, `check(..., written=True)`), `grid` (every vertex on the 1 nm
  database grid);
- on the merged silicon (device ∪ anchor): `width` (min line), `space` (min trench between two
  bodies), `notch` (min trench between two parts of one body), `acute-angle` (a corner under 90°,
  on the silicon or on the trench side), `min-area`, `min-hole`, `aspect-ratio` (every opening the
  etch must clear, trenches and release holes alike, at most the process's achievable depth/width)
  and `connectivity` (one silicon body; with the design's tags, every link reaches the anchor only
  through hinges).

Width, space and notch follow the edge-pair definition of KLayout's Euclidian metric (so that
`memsyn verify` can compare like with like): two edges are checked when they make less than 90°
with each other (antiparallel trench walls make 0°) and each lies, at least in part, in front of
the other (inside the silicon for width, outside for space); their distance is the distance of the
nearest points. A check passes at limit - grace, the grace being the arc chord tolerance + 1 nm.
Adjacent edges (a corner) are the `acute-angle` rule; KLayout reports them as width or space at
distance 0. Candidate pairs come from a uniform grid of cells in numpy (no geometry per edge), the
exact tests are vectorised over them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from operator import itemgetter

import numpy as np
import shapely
from shapely.geometry import Polygon

from memsyn_cli.errors import InputError
from memsyn_cli.limits import size_error

MAX_VERTICES = 4000  # per GDS boundary: readers that take the record length as signed break above 4095
GRID_UM = 1e-3
SILICON = ("device", "anchor")  # the layers whose union is the silicon that stays


@dataclass(frozen=True)
class Rules:
    min_line_um: float
    min_trench_um: float
    grace_um: float  # arc chord tolerance + 1 nm
    depth_um: float  # what the etch must clear (the device layer on SOI)
    max_aspect: float  # the etch's achievable depth / opening
    min_area_um2: float
    min_hole_um2: float
    max_vertices: int = MAX_VERTICES
    grid_um: float = GRID_UM
    # the etch (docs/etch.md): the device rules judge the mask etched at its corners; all 0: no device rules
    bias_um: float = 0.0  # lateral loss per edge, nominal
    bias_gap_um: float = 0.0  # in gaps narrower than gap_below_um on the mask
    gap_below_um: float = 0.0
    bias_tol_um: float = 0.0  # the corners: bias ± this
    anchor_clear_um: float = 0.0  # the anchor layer's clearance from every beam, on the mask (anchor-clear-of-beams)
    device_trench_um: float = 0.0  # the etched trench's minimum (depth / aspect ratio); 0: min_trench_um
    aspect_relief_um: float = 0.0  # what the etch adds to an opening at the low corner: 2 (bias − tol)

    @property
    def opening_um(self) -> float:
        """The narrowest mask opening the etch clears: the aspect ratio's trench less what the etch adds to it."""
        return self.depth_um / self.max_aspect - self.aspect_relief_um

    @property
    def etched(self) -> bool:
        return bool(self.bias_um or self.bias_gap_um or self.bias_tol_um)


ETCH_ASPECT = {"rie": 5.0, "drie": 10.0, "soi": 10.0}  # as ProcessSpec.trench_um assumes


def rules_for(process, arc_tolerance_um: float) -> Rules:
    """The rules of a process (spec.material.ProcessSpec) and a layout's arc tolerance."""
    depth = getattr(process, "device_um", None) or process.depth_um
    aspect = process.aspect_ratio or ETCH_ASPECT[process.etch]
    g, w = process.mask_trench_um, process.min_line_um  # the mask's rules (the etched device's: device_rules)
    b = process.edge_bias_um  # one bias for every edge of the mask (ProcessSpec.edge_bias_um)
    return Rules(min_line_um=w, min_trench_um=g, grace_um=arc_tolerance_um + 1e-3, depth_um=depth, max_aspect=aspect,
                 min_area_um2=(w - arc_tolerance_um - 1e-3) ** 2, min_hole_um2=(g - arc_tolerance_um - 1e-3) ** 2,
                 bias_um=b, bias_gap_um=b, gap_below_um=process.bias_gap_below_um,
                 bias_tol_um=process.bias_tol_um, anchor_clear_um=g, device_trench_um=process.aspect_trench_um,
                 aspect_relief_um=max(2 * (b - process.bias_tol_um), 0.0))


# The device rules: the mask etched at a corner (bias + delta on every edge), judged by the mask's limits. The
# line is thinnest at the high corner, the trench narrowest at the low one; each rule at its own corner.
DEVICE_RULES = (("device-width", +1, True), ("device-trench", -1, False))


def etched_bodies(bodies: list[Polygon], rules: Rules, delta: float) -> list[Polygon]:
    """The merged silicon as the etch leaves it at corner `delta` (µm more from each edge than nominal)."""
    from memsyn_cli.layout import etch

    si = shapely.union_all(np.asarray(bodies, dtype=object)) if len(bodies) else Polygon()
    # with a minimum trench at least the narrow-gap width no gap of a mask that passes the trench rule is narrow
    below = rules.gap_below_um if rules.min_trench_um < rules.gap_below_um else 0.0
    out = etch.etched(si, rules.bias_um + delta, rules.bias_gap_um + delta, below, rules.grace_um)
    # on the grid, without the nanometre edges a buffer leaves (pointing anywhere, they would pair with every
    # edge near them), as the mask's own polygons are written (memsyn_cli.layout.build.written)
    out = shapely.simplify(shapely.set_precision(shapely.simplify(out, GRID_UM / 2), GRID_UM), 1.5 * GRID_UM)
    return [g for g in shapely.get_parts(out) if isinstance(g, Polygon) and not g.is_empty]


def device_rules(bodies: list[Polygon], rules: Rules) -> list[Violation]:
    """`device-width` (the etched line at the high corner at least the minimum line) and `device-trench` (the
    etched trench at the low corner at least the minimum trench), on the edge-pair metric of the mask rules."""
    out: list[Violation] = []
    if not rules.etched:
        return out
    for rule, sign, across_si in DEVICE_RULES:
        delta = sign * rules.bias_tol_um
        limit = rules.min_line_um if across_si else (rules.device_trench_um or rules.min_trench_um)
        i, j, dist, inside, xy = edge_pairs(edges_of(etched_bodies(bodies, rules, delta)), limit - rules.grace_um)
        m = inside if across_si else ~inside
        out += _cluster(rule, dist[m], limit, xy[m], f"etched at bias {rules.bias_um + delta:.3g} µm per edge "
                        f"({'high' if sign > 0 else 'low'} corner)", limit)
    return out


@dataclass(frozen=True)
class Violation:
    rule: str
    value: float
    limit: float
    x: float
    y: float
    detail: str = ""

    def line(self) -> str:
        unit = "µm²" if self.rule in ("min-area", "min-hole") else "°" if self.rule == "acute-angle" else \
            "" if self.rule in ("vertices", "connectivity", "validity", "aspect-ratio") else "µm"
        what = f"{self.value:.4g}{unit} (limit {self.limit:.4g}{unit})" if self.rule not in ("validity",) else ""
        return f"{self.rule} at ({self.x:.3f}, {self.y:.3f}) µm: {what}{'; ' if what and self.detail else ''}{self.detail}"


@dataclass(frozen=True)
class Report:
    violations: list[Violation]
    bodies: int  # merged silicon bodies
    polygons: int
    vertices: int
    rules: Rules
    checked: list[str] = field(default_factory=list)  # rules that ran
    # the merged silicon (device ∪ anchor) the rules judged: the SOI release judges the same bodies
    # (memsyn_cli.layout.release.written_checks) instead of merging the layers again
    silicon: tuple[Polygon, ...] = field(default=(), repr=False, compare=False)

    @property
    def passed(self) -> bool:
        return not self.violations


# ---------------------------------------------------------------- polygon rules (as written)

def outline_vertices(exterior: np.ndarray, holes: list[np.ndarray]) -> int:
    """Vertices of the GDS boundary a polygon becomes: each hole joins by a keyhole (2 more)."""
    return len(exterior) + sum(len(h) + 2 for h in holes)


# ---------------------------------------------------------------- merged silicon

def merge(polygons) -> list[Polygon]:
    """The union of the polygons, as a list of bodies (ring orientation as GEOS leaves it: `edges_of`
    orients every ring)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    arr = polygons if isinstance(polygons, np.ndarray) else np.asarray(list(polygons), dtype=object)
    if not len(arr):
        return []
    arr = arr[~shapely.is_empty(arr)]
    if len(arr) and (shapely.get_type_id(arr) != 3).any():  # multipolygons, collections (make_valid)
        arr = shapely.get_parts(arr)
        arr = arr[(shapely.get_type_id(arr) == 3) & ~shapely.is_empty(arr)]
    if not len(arr):
        return []
    # only polygons that touch need a union: group them first (GEOS's union of many disjoint
    # polygons is slow), then union each group
    i, j = shapely.STRtree(arr).query(arr, predicate="intersects")
    n, label = connected_components(coo_matrix((np.ones(len(i)), (i, j)), shape=(len(arr), len(arr))), directed=False)
    size = np.bincount(label, minlength=n)
    alone = size[label] == 1
    parts = list(arr[alone])
    rest = np.nonzero(~alone)[0]
    order = rest[np.argsort(label[rest], kind="stable")]
    cuts = np.nonzero(np.diff(label[order]))[0] + 1
    for group in (np.split(order, cuts) if len(order) else []):
        u = shapely.union_all(arr[group])
        parts += [g for g in getattr(u, "geoms", [u]) if isinstance(g, Polygon) and not g.is_empty]
    return parts


def on_grid(bodies, grid_um: float = GRID_UM) -> list[Polygon]:
    """The merged bodies as a fab's DRC holds them: every vertex on the database grid. The polygons as written are
    on it already; the merge adds a vertex wherever two of them cross, which an engine in integer units (KLayout)
    rounds to the nearest grid point. Where the crossing is shallow (a beam's edge leaving a root fillet it is
    tangent to) it lies a nanometre from a written vertex, and the 1-2 nm edge between them points the way the
    rounding took it, not along the outline (function_log10's leaf roots: 2 × 1 nm, 9° off). The edge-pair checks
    take that edge at its word (with the fillet's arc 81° on: 9.08 µm across a fillet 14.07 µm wide, a notch), so
    memsyn must too.

    >>> b = on_grid([Polygon([(0, 0), (1.0004, 0), (1.0004, 2.0006), (0, 2)])])[0]
    >>> [tuple(round(v, 3) for v in xy) for xy in b.exterior.coords[:-1]]
    [(0.0, 0.0), (1.0, 0.0), (1.0, 2.001), (0.0, 2.0)]
    """
    arr = np.asarray(list(bodies), dtype=object)
    if not len(arr):
        return []
    c = shapely.get_coordinates(arr) / grid_um
    if np.abs(c - np.round(c)).max() <= 1e-6:  # no crossing made a vertex: nothing to round
        return list(arr)
    snapped = shapely.remove_repeated_points(shapely.set_precision(arr, grid_um, mode="pointwise"), 0.0)
    return [g for g in snapped if isinstance(g, Polygon) and not g.is_empty]


@dataclass(frozen=True)
class Edges:
    """Every edge of the merged bodies with the silicon on its left (exteriors counter-clockwise,
    holes clockwise): start a, end b, the body it bounds, the next edge of its ring."""

    a: np.ndarray
    b: np.ndarray
    owner: np.ndarray
    nxt: np.ndarray


def edges_of(bodies) -> Edges:
    """The bodies' edges, vectorised over shapely's coordinate arrays; each ring oriented by the sign
    of its shoelace area (no polygon rebuilt)."""
    if not len(bodies):
        z = np.zeros((0, 2))
        return Edges(z, z, np.zeros(0, int), np.zeros(0, int))
    arr = np.asarray(bodies, dtype=object)
    coords = shapely.get_coordinates(arr)  # every ring closed, exterior first, in order
    nh = shapely.get_num_interior_rings(arr)
    ring_len = shapely.get_num_coordinates(arr)  # a polygon without holes: its one ring
    if nh.any():
        ring_len = ring_len.astype(np.int64)
        per = np.ones(len(arr), np.int64)
        per[nh > 0] = nh[nh > 0] + 1
        lens_h = shapely.get_num_coordinates(shapely.get_rings(arr[nh > 0]))
        ring_len = np.repeat(ring_len, per)
        ring_len[np.repeat(nh > 0, per)] = lens_h
        geom_off = np.r_[0, np.cumsum(per)]
    else:
        geom_off = np.arange(len(arr) + 1)
    ring_off = np.r_[0, np.cumsum(ring_len)]
    n_ring = len(ring_off) - 1
    last = ring_off[1:] - 1  # the closing repeat of each ring
    x, y = coords[:, 0], coords[:, 1]
    cross = np.zeros(len(coords))
    cross[:-1] = x[:-1] * y[1:] - x[1:] * y[:-1]
    cross[last] = 0.0  # no term from one ring into the next
    area2 = np.add.reduceat(cross, ring_off[:-1])
    exterior = np.zeros(n_ring, bool)
    exterior[geom_off[:-1]] = True
    flip = np.where(exterior, area2 < 0, area2 > 0)
    keep = np.ones(len(coords), bool)
    keep[last] = False
    coords = coords[keep]
    lens = np.diff(ring_off) - 1
    starts = np.r_[0, np.cumsum(lens)]
    k = np.arange(len(coords))
    if flip.any():  # reverse those rings in place: vertex s + m -> s + n - 1 - m
        s, n = np.repeat(starts[:-1], lens), np.repeat(lens, lens)
        coords = coords[np.where(np.repeat(flip, lens), 2 * s + n - 1 - k, k)]
    nxt = k + 1
    nxt[starts[1:] - 1] = starts[:-1]
    body_of_ring = np.repeat(np.arange(len(geom_off) - 1), np.diff(geom_off))
    return Edges(coords, coords[nxt], np.repeat(body_of_ring, lens), nxt)


def _front(p0, d, q):
    """Signed distance of points q to the left of the edges p0 + t d (unit d): > 0 in front for the
    interior (the silicon lies to the left of every edge)."""
    return d[:, 0] * (q[:, 1] - p0[:, 1]) - d[:, 1] * (q[:, 0] - p0[:, 0])


def _point_segment(p, a, b):
    d = b - a
    L2 = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", p - a, d) / np.where(L2 > 0, L2, 1), 0, 1)
    q = a + t[:, None] * d
    return np.hypot(*(p - q).T), q


def _segment_distance(a1, b1, a2, b2):
    """Distance of segments (vectorised) and the midpoint of their nearest points."""
    cands = [(_point_segment(a1, a2, b2), a1), (_point_segment(b1, a2, b2), b1),
             (_point_segment(a2, a1, b1), a2), (_point_segment(b2, a1, b1), b2)]
    dist = np.stack([c[0][0] for c in cands])
    k = np.argmin(dist, axis=0)
    r = np.arange(len(a1))
    near_q = np.stack([c[0][1] for c in cands])[k, r]
    near_p = np.stack([c[1] for c in cands])[k, r]
    d = dist[k, r]
    cr = lambda o, p, q: (p[:, 0] - o[:, 0]) * (q[:, 1] - o[:, 1]) - (p[:, 1] - o[:, 1]) * (q[:, 0] - o[:, 0])  # noqa: E731
    cross = (np.sign(cr(a1, b1, a2)) * np.sign(cr(a1, b1, b2)) < 0) & (np.sign(cr(a2, b2, a1)) * np.sign(cr(a2, b2, b1)) < 0)
    d = np.where(cross, 0.0, d)
    return d, (near_p + near_q) / 2


CHUNK = 250_000  # candidate pairs tested at a time (temporaries that stay in cache)
CELL = 2.0  # grid cell, in units of the search distance (measured best on 100k squares)
BUCKETS = 8  # edge directions in 45° sectors: only sectors 90° or more apart can hold a checked pair


def _near_pairs(a, b, u, distance):
    """Candidate edge pairs (i, j) of direction sectors 90° or more apart (neighbours along one
    smooth outline never are) whose bounding boxes, each grown by `distance` / 2, overlap: a
    superset of the pairs nearer than `distance` that can face each other. From a uniform grid of
    cells 2 × `distance` wide (or the median edge's length, if longer), in numpy, no geometry per
    edge: each edge's box (piece by piece for an edge longer than a cell) is listed in every cell it
    touches, by cell and sector; a pair of pieces is yielded once, from the cell that holds the
    lower-left corner of their boxes' overlap (a point of both boxes, so both are listed there; its
    cell is the larger of the two boxes' lower-left cells, in integers). Two long edges can pair in
    several pieces: `edge_pairs` keeps each pair once."""
    sector = (np.floor((np.arctan2(u[:, 1], u[:, 0]) + math.pi) / (2 * math.pi / BUCKETS)).astype(np.int64)) % BUCKETS
    ln = np.hypot(*(b - a).T)
    cell = max(CELL * distance, float(np.median(ln)) if len(ln) else 0.0)  # a huge drawing: cells as its edges
    # an edge longer than a cell is listed piece by piece (each piece's box touches at most 3 x 3
    # cells), so a long diagonal edge is not listed in every cell of its bounding box
    n_piece = np.maximum(1, np.ceil(ln / cell)).astype(np.int64)
    of = np.repeat(np.arange(len(a)), n_piece)
    k = np.arange(len(of)) - np.repeat(np.cumsum(n_piece) - n_piece, n_piece)
    t0, t1 = (k / n_piece[of])[:, None], ((k + 1) / n_piece[of])[:, None]
    pa, pb = a[of] + t0 * (b - a)[of], a[of] + t1 * (b - a)[of]
    h = distance / 2
    lo, hi = np.minimum(pa, pb) - h, np.maximum(pa, pb) + h
    origin = lo.min(axis=0)
    c0 = np.floor((lo - origin) / cell).astype(np.int64)
    c1 = np.floor((hi - origin) / cell).astype(np.int64)
    nx, ny = c1[:, 0] - c0[:, 0] + 1, c1[:, 1] - c0[:, 1] + 1
    nc = nx * ny
    edge = np.repeat(np.arange(len(of)), nc)  # the piece of each listing (its edge: of[piece])
    m = np.arange(len(edge)) - np.repeat(np.cumsum(nc) - nc, nc)
    width = int(c1[:, 1].max()) + 1
    key = (c0[edge, 0] + m % nx[edge]) * width + c0[edge, 1] + m // nx[edge]
    skey = key * BUCKETS + sector[of[edge]]
    order = np.argsort(skey, kind="stable")
    key, skey, edge = key[order], skey[order], edge[order]
    box = np.c_[lo, -hi][edge]  # per listing, in (cell, sector) order: overlap is max(lo) <= min(hi)
    corner = c0[edge]
    s = sector[of[edge]]
    for dk in range(2, BUCKETS // 2 + 1):  # each unordered pair of sectors 2..4 apart once
        mine = np.nonzero(s < BUCKETS // 2)[0] if dk == BUCKETS // 2 else np.arange(len(edge))
        want = key[mine] * BUCKETS + (s[mine] + dk) % BUCKETS
        first = np.searchsorted(skey, want, side="left")
        cnt = np.searchsorted(skey, want, side="right") - first
        done = np.r_[0, np.cumsum(cnt)]
        cuts = np.unique(np.searchsorted(done, np.arange(0, done[-1], CHUNK), side="right") - 1)
        for s0, s1 in zip(cuts, np.r_[cuts[1:], len(mine)]):
            c = cnt[s0:s1]
            n = int(c.sum())
            if not n:
                continue
            at = np.repeat(np.arange(s0, s1), c)
            src = mine[at]
            dst = first[at] + (np.arange(n) - np.repeat(np.cumsum(c) - c, c))
            mx = np.maximum(box[src], box[dst])
            keep = (mx[:, 0] <= -mx[:, 2]) & (mx[:, 1] <= -mx[:, 3])
            src, dst = src[keep], dst[keep]
            here = np.maximum(corner[src], corner[dst])
            keep = here[:, 0] * width + here[:, 1] == key[src]
            yield of[edge[src[keep]]], of[edge[dst[keep]]]


def edge_pairs(e: Edges, distance: float):
    """Pairs of non-adjacent edges nearer than `distance` that make less than 90° with each other
    and face each other: (i, j, dist, inside, xy) with `inside` True for a pair facing across silicon
    (width), False across a trench (space/notch), xy the midpoint of their nearest points.
    Candidates come from a grid of cells (`_near_pairs`), then numpy filters them exactly."""
    a, b, nxt = e.a, e.b, e.nxt
    empty = (np.zeros(0, int), np.zeros(0, int), np.zeros(0), np.zeros(0, bool), np.zeros((0, 2)))
    if len(a) == 0:
        return empty
    d = b - a
    ln = np.hypot(d[:, 0], d[:, 1])
    u = d / np.where(ln > 0, ln, 1)[:, None]
    out = [[] for _ in range(5)]
    for qi, qj in _near_pairs(a, b, u, distance):
        _filter(qi, qj, a, b, u, nxt, distance, out)
    if not out[0]:
        return empty
    res = tuple(np.concatenate(x) for x in out)
    if len(res[0]):  # two edges listed piece by piece can meet in several cells: each pair once
        _, first = np.unique(res[0].astype(np.int64) * len(a) + res[1], return_index=True)
        if len(first) < len(res[0]):
            res = tuple(x[np.sort(first)] for x in res)
    return res


def _filter(i, j, a, b, u, nxt, distance, out) -> None:
    keep = (nxt[i] != j) & (nxt[j] != i) & (np.einsum("ij,ij->i", u[i], u[j]) < -1e-12)
    i, j = i[keep], j[keep]
    # each edge in front of the other, at least in part: one end of it strictly to one side
    fi = np.c_[_front(a[i], u[i], a[j]), _front(a[i], u[i], b[j])]
    fj = np.c_[_front(a[j], u[j], a[i]), _front(a[j], u[j], b[i])]
    eps = 1e-9
    inside = (fi.max(1) > eps) & (fj.max(1) > eps)
    outside = (fi.min(1) < -eps) & (fj.min(1) < -eps)
    keep = inside | outside
    i, j, inside = i[keep], j[keep], inside[keep] & ~outside[keep]
    dist, xy = _segment_distance(a[i], b[i], a[j], b[j])
    keep = dist < distance
    for lst, v in zip(out, (i[keep], j[keep], dist[keep], inside[keep], xy[keep])):
        lst.append(v)


def _cluster(rule: str, values, limit: float, xy, detail: str, cell: float) -> list[Violation]:
    """One violation per neighbourhood (cells of `cell` µm): its worst value and where it is."""
    if len(values) == 0:
        return []
    key = np.floor(xy / max(cell, 1e-6)).astype(np.int64)
    order = np.lexsort((values, key[:, 1], key[:, 0]))
    out, seen = [], set()
    for k in order:
        kk = (int(key[k, 0]), int(key[k, 1]))
        if kk in seen:
            continue
        seen.add(kk)
        out.append(Violation(rule, float(values[k]), limit, float(xy[k, 0]), float(xy[k, 1]), detail))
    return out


def _acute(e: Edges):
    """Corners under 90°: (angle_deg, x, y, on_silicon) for every such vertex."""
    a, b, nxt = e.a, e.b, e.nxt
    if len(a) == 0:
        return []
    prev = np.empty_like(nxt)
    prev[nxt] = np.arange(len(nxt))
    e_out = b - a
    e_in = e_out[prev]
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = np.einsum("ij,ij->i", e_in, e_out)
    turn = np.degrees(np.arctan2(cross, dot))  # > 0: a convex corner (the silicon on the left)
    angle = 180 - np.abs(turn)
    k = np.nonzero(angle < 90 - 1e-9)[0]
    return [(float(angle[i]), float(a[i, 0]), float(a[i, 1]), bool(turn[i] > 0)) for i in k]


def _pinches(e: Edges) -> list[tuple[float, float, bool]]:
    """Points the outlines pass through twice (on the 1 nm grid): one ring touching itself or a hole
    touching its shell, where a body narrows to zero width across a zero-width trench (True), or two
    bodies touching at a corner (False). (GEOS's union makes such a point a vertex of every ring
    through it.)"""
    if not len(e.a):
        return []
    key = np.round(e.a / GRID_UM).astype(np.int64)
    real = np.nonzero((key != np.round(e.b / GRID_UM).astype(np.int64)).any(axis=1))[0]  # a repeated vertex: validity's
    o = real[np.lexsort((key[real, 1], key[real, 0]))]
    twin = np.nonzero((key[o[1:]] == key[o[:-1]]).all(axis=1))[0]
    out = []
    for run in np.split(twin, np.nonzero(np.diff(twin) > 1)[0] + 1) if len(twin) else []:
        at = o[np.r_[run, run[-1] + 1]]  # the vertices at one point
        owners = e.owner[at]
        out.append((float(e.a[at[0], 0]), float(e.a[at[0], 1]), len(np.unique(owners)) < len(owners)))
    return out


def silicon_rules(bodies: list[Polygon], rules: Rules) -> list[Violation]:
    out: list[Violation] = []
    g = rules.min_trench_um - rules.grace_um
    w = rules.min_line_um - rules.grace_um
    open_min = rules.opening_um - rules.grace_um  # the narrowest opening the etch clears
    reach = max(g, w, open_min)
    e = edges_of(bodies)
    i, j, dist, inside, xy = edge_pairs(e, reach)
    same = e.owner[i] == e.owner[j]
    for rule, mask, limit in (("width", inside & (dist < w), rules.min_line_um),
                              ("notch", ~inside & same & (dist < g), rules.min_trench_um),
                              ("space", ~inside & ~same & (dist < g), rules.min_trench_um)):
        out += _cluster(rule, dist[mask], limit, xy[mask], "", limit)
    if rules.opening_um > rules.min_trench_um + 1e-12:  # the trench rule alone would let these by
        m = ~inside & (dist < open_min)
        ratio = rules.depth_um / np.maximum(dist[m] + rules.aspect_relief_um, 1e-9)  # of the opening as etched
        out += _cluster("aspect-ratio", ratio, rules.max_aspect, xy[m],
                        f"{rules.depth_um:g} µm deep: the etch clears {rules.max_aspect:g}:1", rules.min_trench_um)
    for x, y, one in _pinches(e):  # no edge pair faces across a point: KLayout's checks find it, so must these
        if one:
            out += [Violation("width", 0.0, rules.min_line_um, x, y, "pinch: the silicon narrows to a point"),
                    Violation("notch", 0.0, rules.min_trench_um, x, y, "pinch: the trench narrows to a point")]
        else:
            out.append(Violation("space", 0.0, rules.min_trench_um, x, y, "two bodies touch at a point"))
    for ang, x, y, convex in _acute(e):
        out.append(Violation("acute-angle", ang, 90.0, x, y, "silicon corner" if convex else "trench corner"))
    arr = np.asarray(bodies, dtype=object)
    if len(arr):
        area = shapely.area(arr)
        for k in np.nonzero(area < rules.min_area_um2)[0]:
            c = arr[k].representative_point()
            out.append(Violation("min-area", float(area[k]), rules.min_area_um2, c.x, c.y))
        nh = shapely.get_num_interior_rings(arr)
        if nh.sum():
            owner = np.repeat(np.arange(len(arr)), nh)
            idx = np.concatenate([np.arange(n) for n in nh])
            holes = shapely.polygons(shapely.get_interior_ring(arr[owner], idx))
            ha = shapely.area(holes)
            for k in np.nonzero(ha < rules.min_hole_um2)[0]:
                c = holes[k].representative_point()
                out.append(Violation("min-hole", float(ha[k]), rules.min_hole_um2, c.x, c.y))
    return out


def _written_vertices(item) -> int:
    """The largest boundary the GDS/DXF writers make of a layout's polygon: its holes keyholed, an
    outline of more than rings.MAX_POINTS vertices split (memsyn_cli.export.rings.outlines, the one
    splitter). A polygon the writers cannot take (fewer than 3 vertices, not finite) counts as its
    keyhole outline."""
    from memsyn_cli.export import rings
    from memsyn_cli.layout.model import PolygonData

    ext, holes, tag = item
    try:
        return max(len(o) for o in rings.outlines(PolygonData(ext, list(holes), tag), rings.MAX_POINTS))
    except ValueError:
        return outline_vertices(np.asarray(ext), [np.asarray(h) for h in holes])


def _as_ring(r) -> np.ndarray:
    r = np.asarray(r, float)
    return r if r.ndim == 2 and r.shape[1:] == (2,) else r.reshape(-1, 2)


def _layer_rules(items, rules: Rules, name: str, written: bool = False):
    """The per-polygon rules of one layer, vectorised over one concatenated vertex array:
    (violations, the polygons as a shapely array, vertex count). `written`: see `check`."""
    out: list[Violation] = []
    if not items:
        return out, np.empty(0, dtype=object), 0
    nh = np.array(list(map(len, map(itemgetter(1), items))), np.int64)
    rings = list(map(itemgetter(0), items))
    if nh.any():  # each polygon's rings in order: exterior, then its holes
        rings = [r for it in items for r in (it[0], *it[1])]
    lens = np.array(list(map(len, rings)), np.int64)
    ring_poly = np.repeat(np.arange(len(items)), nh + 1)
    try:
        coords = np.concatenate(rings).astype(float, copy=False)
        if coords.ndim != 2 or coords.shape[1] != 2:
            raise ValueError
    except ValueError:  # a ragged or empty ring: one at a time
        coords = np.concatenate([_as_ring(r) for r in rings])
    where = lambda k: f"{name}/{items[k][2] or k}"  # noqa: E731
    first = np.r_[0, np.cumsum(lens)[:-1]]
    ext_idx = np.r_[0, np.cumsum(nh + 1)[:-1]]  # each polygon's exterior ring
    # one boundary each, a hole joined by a keyhole (2 more); only a polygon over the limit so can be split
    nv = np.bincount(ring_poly, weights=lens, minlength=len(items)) + 2 * nh
    for k in np.nonzero(nv > rules.max_vertices)[0]:
        n_written = _written_vertices(items[k]) if written else int(nv[k])
        if n_written > rules.max_vertices:
            x, y = coords[first[ext_idx[k]]]
            out.append(Violation("vertices", n_written, rules.max_vertices, float(x), float(y), f"{where(k)}: split it"))
    q = coords / rules.grid_um
    dev = np.abs(q - np.round(q)).max(axis=1) if len(q) else np.zeros(0)
    vpoly = np.repeat(ring_poly, lens)
    off = np.nonzero(dev > 1e-6)[0]
    for k, i in zip(*np.unique(vpoly[off], return_index=True)):
        j = off[i]
        out.append(Violation("grid", float(dev[j] * rules.grid_um), 0.0, float(coords[j, 0]), float(coords[j, 1]),
                             f"{where(k)}: vertex off the {rules.grid_um * 1e3:g} nm grid"))
    bad = np.zeros(len(items), bool)
    for k in np.unique(ring_poly[lens < 3]):
        x, y = items[k][0][0] if len(items[k][0]) else (0.0, 0.0)
        out.append(Violation("validity", 0, 0, float(x), float(y), f"{where(k)}: a ring of fewer than 3 vertices is not closed"))
        bad[k] = True
    nxt = np.arange(len(coords)) + 1
    nxt[first + lens - 1] = first
    rep = np.nonzero(np.all(coords == coords[nxt], axis=1))[0]
    repeated = np.zeros(len(items), bool)
    for k, i in zip(*np.unique(vpoly[rep], return_index=True)):
        if not bad[k]:
            j = rep[i]
            out.append(Violation("validity", 0, 0, float(coords[j, 0]), float(coords[j, 1]), f"{where(k)}: repeated vertex"))
            repeated[k] = True
    bad |= repeated
    ok = np.nonzero(~bad)[0]
    polys = np.empty(len(ok), dtype=object)
    if len(ok):
        plain = nh[ok] == 0
        if plain.any():  # hole-free polygons in one vectorised call: rings closed by shapely
            sel = np.zeros(len(items), bool)
            sel[ok[plain]] = True
            vsel = np.repeat(sel[ring_poly], lens)  # a hole-free polygon has one ring
            ring_of = np.repeat(np.arange(plain.sum()), lens[ext_idx[ok[plain]]])
            polys[plain] = shapely.polygons(shapely.linearrings(coords[vsel], indices=ring_of))
        for m in np.nonzero(~plain)[0]:
            polys[m] = Polygon(items[ok[m]][0], items[ok[m]][1])
    valid = shapely.is_valid(polys) if len(polys) else np.zeros(0, bool)
    for k, p in zip(ok[~valid], polys[~valid]):
        reason = shapely.is_valid_reason(p)
        xy = [float(v) for v in reason[reason.find("[") + 1:reason.find("]")].split()] if "[" in reason else [0.0, 0.0]
        out.append(Violation("validity", 0, 0, xy[0], xy[-1], f"{where(k)}: {reason.split('[')[0].strip().lower()}"))
    if not valid.all():
        polys[~valid] = shapely.make_valid(polys[~valid])
    # a polygon with a repeated vertex is still silicon: judged with the others
    extra = [shapely.make_valid(Polygon(items[k][0], items[k][1])) for k in np.nonzero(repeated)[0]]
    if extra:
        polys = np.concatenate([polys, np.asarray(extra, dtype=object)])
    return out, polys, int(lens.sum())


def check(layers: dict[str, list[tuple[np.ndarray, list[np.ndarray], str]]], rules: Rules,
          bodies_expected: int | None = 1, links: dict | None = None, *, written: bool = False) -> Report:
    """DRC of layers {name: [(exterior, holes, tag)]}. `bodies_expected` merged silicon bodies (None:
    not checked); `links` (optional: {tag: polygon} of link bodies and beams) adds the hinge
    connectivity rule. `written`: the layers are a layout (design.json) that memsyn's GDS/DXF writers
    will write, so the `vertices` rule judges the boundaries they make of each polygon
    (`_written_vertices`); else (a GDS read back, polygons made by hand) each polygon is one boundary
    as it stands, a hole counted as its keyhole."""
    out: list[Violation] = []
    polys, nverts, count = [], 0, 0
    for name, items in layers.items():
        count += len(items)
        v, ps, nv = _layer_rules(items, rules, name, written)
        nverts += nv
        out += v
        if name in SILICON:
            polys.append(ps)
    bodies = merge(np.concatenate(polys) if polys else np.empty(0, dtype=object))
    out += silicon_rules(on_grid(bodies, rules.grid_um), rules)  # the merge's crossings on the grid, as a fab's DRC has them
    out += device_rules(bodies, rules)
    if bodies_expected is not None and len(bodies) != bodies_expected:
        for p in bodies[1:] if bodies_expected == 1 else bodies:
            c = p.representative_point()
            out.append(Violation("connectivity", len(bodies), bodies_expected, c.x, c.y,
                                 f"the silicon is {len(bodies)} bodies, not {bodies_expected}: a monolithic device is one"))
    if links:
        out += hinge_connectivity(links)
        out += anchor_clear(layers.get("anchor", []), links, rules)
    return Report(out, len(bodies), count, nverts, rules,
                  ["validity", "vertices", "grid", "width", "space", "notch", "acute-angle", "min-area", "min-hole",
                   "aspect-ratio", "connectivity", *(r for r, _, _ in DEVICE_RULES if rules.etched),
                   *(["anchor-clear-of-beams"] if links else [])], tuple(bodies))


def flank(beam: Polygon, silicon) -> Polygon:
    """The flexible part of a drawn beam: where the silicon about it is narrower than 1.5 × the beam (its
    width from the band's area and perimeter, A = L w, P = 2 (L + w)); its pads and links are wider."""
    half = beam.length / 4
    w = half - math.sqrt(max(half ** 2 - beam.area, 0.0))
    if w <= 0:
        return Polygon()
    r = 0.75 * w
    local = silicon.intersection(beam.buffer(4 * w, quad_segs=4))
    wide = local.buffer(-r, quad_segs=8).buffer(r, quad_segs=8)
    return shapely.make_valid(beam.difference(wide))


def anchor_clear(anchor_items, tagged: dict[str, Polygon], rules: Rules) -> list[Violation]:
    """`anchor-clear-of-beams` (issue 20 item 4) on the written polygons: the anchor layer keeps
    `rules.anchor_clear_um` from the flexible part of every beam (`flank`), so the fab clamps no beam."""
    anchors = shapely.union_all([shapely.make_valid(Polygon(e, h)) for e, h, _ in anchor_items if len(e) >= 3])
    if anchors.is_empty:
        return []
    si = shapely.union_all(list(tagged.values()))
    out = []
    for tag, beam in tagged.items():
        if not tag.startswith("beam:"):
            continue
        f = flank(beam, si)
        if f.is_empty:
            continue
        d = anchors.distance(f)
        if d < rules.anchor_clear_um - rules.grace_um:
            near = shapely.shortest_line(anchors, f).interpolate(0.5, normalized=True)
            out.append(Violation("anchor-clear-of-beams", d, rules.anchor_clear_um, near.x, near.y,
                                 f"the anchor layer comes {d:.2f} µm from beam {tag[5:]}: the fab would clamp it"))
    return out


def hinge_connectivity(tagged: dict[str, Polygon]) -> list[Violation]:
    """Every link reaches the others only through hinges: the silicon less the flexible part of every
    beam (the beam not covered by a link) falls into one piece per link, and the beams join those
    pieces into one tree-connected device. `tagged`: {"link:<name>": polygon, "beam:<joint>": polygon}."""
    links = {t: p for t, p in tagged.items() if t.startswith("link:")}
    beams = {t: p for t, p in tagged.items() if t.startswith("beam:")}
    if not links:
        return []
    rigid = shapely.union_all(list(links.values()))
    flex = {t: b.difference(rigid) for t, b in beams.items()}
    cut = shapely.union_all([f.buffer(1e-3) for f in flex.values()]) if flex else Polygon()
    pieces = merge([shapely.union_all([rigid, *beams.values()]).difference(cut)])
    pieces = [p for p in pieces if p.area > 1e-3]
    out = []
    owner = {}
    for p in pieces:
        inside = [t for t, q in links.items() if p.intersection(q).area > 1e-6]
        if len(inside) > 1:
            c = p.representative_point()
            out.append(Violation("connectivity", len(inside), 1, c.x, c.y,
                                 f"{' and '.join(sorted(t[5:] for t in inside))} are joined other than through a hinge"))
        for t in inside:
            owner[t] = p
    # the beams join the links: a graph over links, one component
    adj = {t: set() for t in links}
    for t, f in flex.items():
        ends = [l for l, q in links.items() if f.distance(q) < 1e-2]
        for x in ends:
            adj[x].update(e for e in ends if e != x)
    seen, stack = set(), [next(iter(links))]
    while stack:
        n = stack.pop()
        if n not in seen:
            seen.add(n)
            stack += list(adj[n] - seen)
    for t in set(links) - seen:
        c = links[t].representative_point()
        out.append(Violation("connectivity", 0, 1, c.x, c.y, f"{t[5:]} reaches no other link through a hinge"))
    return out


# ---------------------------------------------------------------- inputs and outputs

def layers_of_layout(layout) -> dict:
    return {name: [(np.asarray(p.exterior, float), [np.asarray(h, float) for h in p.holes], p.tag) for p in layer.polygons]
            for name, layer in layout.layers.items()}


def tagged_of_layout(layout) -> dict[str, Polygon]:
    """The tagged device polygons (links, beams) for the hinge connectivity rule. A polygon that is
    not valid (a hand-edited design.json) is the `validity` rule's violation; here it is the silicon
    it encloses (made valid, polygonal part only), so that the other rules still judge the rest."""
    if "device" not in layout.layers:
        return {}
    out = {}
    for p in layout.layers["device"].polygons:
        if p.tag:
            g = Polygon(p.exterior, p.holes)
            g = g if g.is_valid else shapely.make_valid(g).buffer(0)
            # a body drawn in several pieces (build.written: the polygons of a multipolygon) has several
            # polygons of one tag: the body is their union
            out[p.tag] = shapely.union(out[p.tag], g) if p.tag in out else g
    return out


def unkeyhole(points: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """A GDS boundary back as the polygon it was written from: a keyhole outline (holes joined to
    the outline by zero-width bridges, memsyn_cli.export.rings) becomes its exterior and holes.
    Taken as a keyhole only when it is one: the ring has edges that run back over themselves (the
    bridges), and the polygon they bound is one valid polygon with holes, of the ring's own area,
    with no vertex that the ring does not have. Anything else stays as read (the validity rule then
    judges it)."""
    pts = np.asarray(points, float)
    q = np.round(pts / GRID_UM).astype(np.int64)
    nxt = np.roll(q, -1, axis=0)
    row = lambda a: np.ascontiguousarray(a).view(np.dtype((np.void, a.dtype.itemsize * 4))).ravel()  # noqa: E731
    if not np.isin(row(np.c_[nxt, q]), row(np.c_[q, nxt])).any():  # no edge run back over: no bridge
        return pts, []
    x, y = pts[:, 0] - pts[0, 0], pts[:, 1] - pts[0, 1]  # about the first vertex: exact far from the origin
    area = abs(0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    g = shapely.make_valid(Polygon(pts), method="structure", keep_collapsed=False)
    if not isinstance(g, Polygon) or not g.interiors or not g.is_valid or abs(g.area - area) > 1e-9 * max(area, 1.0):
        return pts, []
    have = {tuple(v) for v in q}
    rings = [np.asarray(g.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in g.interiors]
    if any(tuple(v) not in have for r in rings for v in np.round(r / GRID_UM).astype(np.int64)):
        return pts, []
    return rings[0], rings[1:]


def _copies(element) -> int:
    """How many copies an element's repetition (a GDS array reference, an OASIS repetition) makes."""
    rep = getattr(element, "repetition", None)
    return max(1, int(rep.size)) if rep is not None else 1


def gds_expansion(lib) -> tuple[int, int, int]:
    """(polygons, vertices, largest polygon's vertices) that flattening the library's top cells would
    make, counted on the hierarchy without flattening it: each cell's own polygons and paths, plus
    each reference's cell times its array's copies, memoised per cell. A crafted file of a few
    hundred bytes (arrays of arrays) can stand for 10^12 polygons, which flattening would try to
    build (gdstk segfaults). A cell that contains itself is refused."""
    memo: dict[int, tuple[int, int, int]] = {}
    walking: set[int] = set()

    def size(cell) -> tuple[int, int, int]:
        key = id(cell)
        if key in memo:
            return memo[key]
        if key in walking:
            raise InputError(f"cell {cell.name!r} contains itself (a reference cycle): not a GDSII layout")
        walking.add(key)
        own = list(cell.polygons) + [q for path in cell.paths for q in path.to_polygons()]
        n = sum(_copies(q) for q in own)
        v = sum(_copies(q) * len(q.points) for q in own)
        biggest = max((len(q.points) for q in own), default=0)
        for ref in cell.references:
            if isinstance(ref.cell, str) or not hasattr(ref.cell, "references"):  # a missing or raw cell: no polygons
                continue
            k = _copies(ref)
            cn, cv, cb = size(ref.cell)
            n, v, biggest = n + k * cn, v + k * cv, max(biggest, cb)
        walking.discard(key)
        memo[key] = (n, v, biggest)
        return memo[key]

    totals = [size(c) for c in lib.top_level() if hasattr(c, "references")]
    return sum(t[0] for t in totals), sum(t[1] for t in totals), max((t[2] for t in totals), default=0)


def layers_size(layers: dict) -> tuple[int, int, int]:
    """(polygons, vertices, largest ring's vertices) of layers {name: [(exterior, holes, tag)]}."""
    rings = [len(r) for items in layers.values() for ext, holes, _ in items for r in (ext, *holes)]
    return sum(map(len, layers.values())), sum(rings), max(rings, default=0)


def layers_of_gds(path, layer_map: dict[str, tuple[int, int]]) -> dict:
    """A GDS file's polygons by layer name (flattened; boundaries only; unnamed layers ignored);
    keyhole outlines back as polygons with holes (`unkeyhole`). What flattening would make is
    counted first and refused past memsyn's limits (InputError), before anything is expanded."""
    import gdstk

    lib = gdstk.read_gds(str(path))
    if (why := size_error(*gds_expansion(lib))):
        raise InputError(f"expands to {why}")
    tops = lib.top_level()
    by_num = {v: k for k, v in layer_map.items()}
    out: dict[str, list] = {k: [] for k in layer_map}
    for cell in tops:
        for poly in cell.get_polygons(apply_repetitions=True, include_paths=True):
            name = by_num.get((poly.layer, poly.datatype))
            if name is not None:
                out[name].append((*unkeyhole(poly.points), ""))
    return out


def bodies_expected(tags) -> int:
    """One body of silicon (the monolithic device), and one more per actuator stator: each is its own
    anchored net (memsyn_cli.layout.nets)."""
    return 1 + len({t for t in tags if t.startswith("actuator:stator:")})


def check_layout(layout, process, arc_tolerance_um: float) -> Report:
    rules = rules_for(process, arc_tolerance_um)
    tagged = tagged_of_layout(layout)
    return check(layers_of_layout(layout), rules, bodies_expected(tagged), tagged, written=True)


def checks(report: Report) -> list:
    """The DRC as design checks: one per rule that ran, failed with each violation's rule, value
    and location (the first violation's place is the check's `location`, so that the design loop's
    record of a round names where its mask fails)."""
    from memsyn_cli.checks import check as mk

    by_rule: dict[str, list[Violation]] = {}
    for v in report.violations:
        by_rule.setdefault(v.rule, []).append(v)
    out = []
    for rule in report.checked:
        vs = by_rule.get(rule, [])
        if vs:
            more = f"; and {len(vs) - 5} more" if len(vs) > 5 else ""
            out.append(mk(_name(rule), False, "; ".join(v.line() for v in vs[:5]) + more,
                          f"({vs[0].x:.1f}, {vs[0].y:.1f}) µm"))
        else:
            out.append(mk(_name(rule), True, _passed_text(rule, report)))
    return out


def _name(rule: str) -> str:
    """A rule's design check: `drc-<rule>`, but the anchor's, which the issue names as it is."""
    return rule if rule == "anchor-clear-of-beams" else f"drc-{rule}"


def _passed_text(rule: str, r: Report) -> str:
    R = r.rules
    return {"width": f"no silicon narrower than {R.min_line_um:g} µm (grace {R.grace_um * 1e3:.0f} nm) on the merged layers",
            "space": f"no trench between two bodies narrower than {R.min_trench_um:g} µm",
            "notch": f"no trench inside one body narrower than {R.min_trench_um:g} µm",
            "acute-angle": "no corner under 90°",
            "min-area": f"no body under {R.min_area_um2:g} µm²",
            "min-hole": f"no hole under {R.min_hole_um2:g} µm²",
            "validity": f"{r.polygons} polygons closed, simple, without repeated vertices",
            "vertices": f"every polygon at most {R.max_vertices} vertices as written",
            "grid": f"every vertex on the {R.grid_um * 1e3:g} nm grid",
            "aspect-ratio": f"every opening at most {R.max_aspect:g}:1 against the {R.depth_um:g} µm etch",
            "connectivity": f"{r.bodies} silicon body; every link joined to the others through hinges only",
            "anchor-clear-of-beams": f"the anchor layer keeps {R.anchor_clear_um:g} µm from every beam's flexible part",
            "device-width": f"etched at the high corner (bias {R.bias_um + R.bias_tol_um:.3g} µm per edge) no silicon "
                            f"narrower than {R.min_line_um:g} µm",
            "device-trench": f"etched at the low corner (bias {R.bias_um - R.bias_tol_um:.3g} µm per edge) no trench "
                             f"narrower than {R.device_trench_um or R.min_trench_um:g} µm"}[rule]


def marker_polygons(report: Report) -> list[np.ndarray]:
    """One square marker per violation, centred on it, a minimum line wide (or its value, if larger)."""
    s = max(report.rules.min_line_um, 1.0)
    return [np.array([(v.x - s / 2, v.y - s / 2), (v.x + s / 2, v.y - s / 2), (v.x + s / 2, v.y + s / 2), (v.x - s / 2, v.y + s / 2)])
            for v in report.violations]


def _cat(rule: str) -> str:
    return rule.replace("-", "_")  # KLayout's category paths take word characters


def lyrdb(report: Report, top: str, source: str = "") -> str:
    """The violations as a KLayout marker database (.lyrdb, XML): one category per rule."""
    from xml.sax.saxutils import escape

    rules = sorted({v.rule for v in report.violations} | set(report.checked))
    lines = ['<?xml version="1.0" encoding="utf-8"?>', "<report-database>",
             f" <description>memsyn DRC: {len(report.violations)} violations</description>",
             f" <original-file>{escape(source)}</original-file>", " <generator>memsyn drc</generator>",
             f" <top-cell>{escape(top)}</top-cell>", " <tags>", " </tags>", " <categories>"]
    for r in rules:
        lines += ["  <category>", f"   <name>{_cat(r)}</name>", f"   <description>{escape(_passed_text(r, report))}</description>",
                  "   <categories>", "   </categories>", "  </category>"]
    lines += [" </categories>", " <cells>", "  <cell>", f"   <name>{escape(top)}</name>", "   <variant/>",
              "   <layout-name/>", "   <references>", "   </references>", "  </cell>", " </cells>", " <items>"]
    for v, m in zip(report.violations, marker_polygons(report)):
        pts = ";".join(f"{x:.3f},{y:.3f}" for x, y in m)
        lines += ["  <item>", "   <tags/>", f"   <category>{_cat(v.rule)}</category>", f"   <cell>{escape(top)}</cell>",
                  "   <visited>false</visited>", "   <multiplicity>1</multiplicity>", "   <comment/>", "   <image/>",
                  "   <values>", f"    <value>polygon: ({pts})</value>",
                  f"    <value>text: '{escape(v.line()).replace(chr(39), chr(34))}'</value>", "   </values>", "  </item>"]
    lines += [" </items>", "</report-database>", ""]
    return "\n".join(lines)


def write_marked_gds(layers: dict, report: Report, layer_map: dict[str, tuple[int, int]], drc_layer: tuple[int, int],
                     top: str, path) -> None:
    """A copy of the layout with the violations drawn on the DRC layer, written by the mask's own
    GDS writer (export.gds: holes as exact keyholes, at most 4000 vertices a boundary)."""
    from memsyn_cli.export import gds
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    out = {name: LayerData(layer=ld[0], datatype=ld[1],
                           polygons=[PolygonData(ext, list(holes), tag) for ext, holes, tag in items if len(ext) >= 3])
           for name, items in layers.items() if (ld := layer_map.get(name)) is not None}
    marks = [PolygonData(m, [], "drc") for m in marker_polygons(report)]
    out["drc" if "drc" not in out else "drc:markers"] = LayerData(layer=drc_layer[0], datatype=drc_layer[1], polygons=marks)
    gds.write(Layout(layers=out), top, path)
