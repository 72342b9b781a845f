"""The layout stage: rigid link bodies, hinge beams and profiles as shapely polygons on named layers.

Each physical PRB link becomes one rigid body: the profiles and pads of its hinges (from
memsyn_cli.hinges.geometry), joined by straight bars, extended to the points it carries
(seed Fig. 7's Burmester point B on the coupler). Bars keep the trench from every flexible
beam. The ground link is the anchor. Fit is judged on the drawn polygons:
every body in one piece, every gap at least the process's minimum trench, and no two bodies
overlapping at any configuration of the motion (each body moved rigidly with its PRB link). The
anchor layer is the ground body less its beams and their root fillets, a stated clearance round
them (`anchor_of`): the fab holds the pads, never a beam.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import LineString, Polygon

from memsyn_cli.checks import Check, check
from memsyn_cli.limits import GDS_LIMIT_UM  # GDSII coordinates: 32-bit integers of the 1 nm unit
from memsyn_cli.hinges import geometry
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.layout.model import LayerData, Layout, PolygonData
from memsyn_cli.prb import PrbLinkage

MARKER_RADIUS_UM = 2.0


@dataclass(frozen=True)
class Drawn:
    bodies: dict[str, Polygon]  # link name -> rigid body
    beams: dict[str, Polygon]  # beam name (its joint; a multi-beam hinge's others "<joint>.2", ...) -> beam as drawn
    checks: list[Check]
    holes: list[Polygon] = dataclasses.field(default_factory=list)  # SOI release holes (in the bodies already)
    anchors: dict[str, Polygon] = dataclasses.field(default_factory=dict)  # ground link -> its anchor (anchor_of)

    @property
    def fits(self) -> bool:
        return all(c.passed for c in self.checks)


def _bars(points: list[np.ndarray], width: float, tol: float):
    if len(points) < 2:
        return []
    if len(points) == 2:
        segs = [(points[0], points[1])]
    else:
        c = np.mean(points, axis=0)
        segs = [(points[i], points[(i + 1) % len(points)]) for i in range(len(points))] + [(c, p) for p in points]
    quad = max(4, geometry.arc_segments(width / 2, math.pi / 2, tol))
    return [LineString([a, b]).buffer(width / 2, quad_segs=quad) for a, b in segs]


SQRT2 = math.sqrt(2.0)

LINK_COMPLIANCE = 0.05  # validation.max_link_compliance's default: the links' bending against their hinges'
LINK_MARGIN = 0.8  # sized for this much of it: the drawn bar is cut by trenches and rounded, its path may bend


def link_sizing(spec) -> float | None:
    """The fraction `link_width` sizes a spec's links for: validation.max_link_compliance, or None (the pads' width,
    as given) when the spec names layout.link_width_um."""
    return None if spec.layout.link_width_um is not None else spec.validation.max_link_compliance


def link_width(name: str, link, parts, by_joint, base: float, max_link_compliance: float | None) -> float:
    """The width of the bars between a moving link's hinges: wide enough that the bar's bending compliance
    under end moments, 12 L / (E t b³) (memsyn_cli.validation.links: `link-compliance`), is at most
    LINK_MARGIN × max_link_compliance of its stiffest hinge's 1 / k, so b = (12 L κ / f)^(1/3) with k = E t κ
    (`links.stiffness_per_Et`: E and t cancel); L the longest path between two of its hinges (joint, bar's end,
    bar's end, joint) less both hinges' reach (what the check leaves out). Never narrower than `base` (the pads);
    `base` itself when max_link_compliance is None or the link has fewer than two hinges."""
    from memsyn_cli.validation import links

    hs = [by_joint[j] for j in link.joints if j in parts]
    if max_link_compliance is None or len(hs) < 2:
        return base
    kappa = max(links.stiffness_per_Et(h) for h in hs)
    L = max(links.path_span(h, g, parts[h.joint].attach[name], parts[g.joint].attach[name])
            for i, h in enumerate(hs) for g in hs[i + 1:])
    return max(base, links.bar_width(L, kappa, LINK_MARGIN * max_link_compliance))


def radii(trench: float, min_line: float, tol: float) -> tuple[float, float, float]:
    """(closing, opening, root fillet) radii of the clean-up. A fab's edge-pair DRC (KLayout's
    Euclidian metric) checks every two edges that make less than 90° with each other, and measures
    between their nearest points: across a rounded corner whose arc turns by more than 90°, drawn
    with chords of step δ, that is 2 r sin(45° - δ/2). So re-entrant roundings need at least
    trench / (2 sin(45° - δ/2)), convex ones min line / (2 sin(45° - δ/2)): 0.726 × at δ = 3° (a hair
    more, and the arc tolerance). The
    beam roots turn by 90° only: their fillets take the smallest radius the process names,
    half the minimum line (issue 11)."""
    k = (1 + 1e-3) / (2 * math.sin(math.radians(45 - geometry.ROUND_STEP_DEG / 2)))
    r_close = trench * k + 2 * tol
    return r_close, min_line * k + 2 * tol, max(min_line / 2, r_close)


def clean(body, trench: float, min_line: float, tol: float):
    """A rigid body clean by construction: closing fills every slot between its own parts narrower
    than √2 × the trench and rounds its re-entrant corners; opening then removes every sliver and
    knife edge narrower than √2 × the minimum line and rounds its convex corners. Neither moves the
    boundary toward anything at least a trench away (geometry.closing), so clearances stay."""
    r_close, r_open, _ = radii(trench, min_line, tol)
    return geometry.opening(geometry.closing(body, r_close, tol), r_open, tol)


def filleted(body, roots):
    """The body with its beams' root stubs (the beam's own vertices: the body overlaps each beam, so
    the two merge into one) and the fillets where each beam leaves its pad face."""
    return shapely.make_valid(shapely.union_all([body, *(r.stub for r in roots), *(r.fillets for r in roots)]))


def _body(prb, name, link, parts, by_joint, guard, trench, min_line, tol, max_link_compliance=LINK_COMPLIANCE):
    """One link's rigid body: its hinges' profiles and pads, bars between them (`link_width`) and to its points,
    every other beam's trench kept, cleaned (convex corners rounded for `min_line`), its beam roots stubbed
    and filleted."""
    keep_off = shapely.union_all(list(guard.values()))
    # a hinge's own parts already keep the trench from its own beam; here from every other beam
    others = {j: shapely.union_all([b for k, b in guard.items() if k != j]) for j in link.joints if j in parts}
    own = [(parts[j].pin_side if by_joint[j].pin_link == name else parts[j].socket_side).difference(others[j])
           for j in link.joints if j in parts]
    attach = [np.asarray(parts[j].attach[name]) for j in link.joints if j in parts]
    wp = max((by_joint[j].pad_width_um for j in link.joints if j in by_joint), default=1.0)
    pts = [np.asarray(prb.points_um[p]) for p in link.points]
    bar = wp if link.ground else link_width(name, link, parts, by_joint, wp, max_link_compliance)
    extra = _bars(attach, bar, tol)
    if pts and attach:
        hub = np.mean(attach, axis=0)
        extra += [LineString([hub, *link.routes_um.get(n, []), p]).buffer(wp / 2, quad_segs=8)
                  for n, p in zip(link.points, pts)]  # a route: the arm bent around a swept area
    raw = shapely.union_all(own + extra)
    body = shapely.make_valid(raw.difference(keep_off).union(shapely.union_all(own)) if extra else raw)
    body = clean(body, trench, min_line, tol)
    roots = [r for j in link.joints if j in parts for r in parts[j].roots if r.link == name]
    return filleted(body, roots)


def rigid_bodies(prb: PrbLinkage, hinges: list[Hinge], tol: float, trench: float, min_line: float, process=None,
                 max_link_compliance: float | None = LINK_COMPLIANCE):
    """Each hinge's parts and each link's rigid body as `draw` draws it, before the SOI release holes: (parts,
    hinges by joint, bodies, {link: pieces} of the links the trenches cut, each kept as its largest piece). The
    validation's gaps (memsyn_cli.validation.gaps) move these very polygons."""
    rounding = max(min_line, process.line_um) if process is not None else min_line
    fillet = radii(trench, min_line, tol)[2]
    parts = {h.joint: geometry.build(h, math.radians(h.required_range_deg), tol, fillet) for h in hinges}
    by_joint = {h.joint: h for h in hinges}
    guards = [{j: p.keep_offs[min(k, len(p.keep_offs) - 1)] for j, p in parts.items()}
              for k in range(max((len(p.keep_offs) for p in parts.values()), default=1))]
    bodies, cut = {}, {}
    for name, link in prb.links.items():
        if link.virtual:
            continue
        for guard in guards:  # with the widest root reliefs that do not cut the link
            body = _body(prb, name, link, parts, by_joint, guard, trench, rounding, tol, max_link_compliance)
            if geometry.pieces(body) == 1 and geometry.pieces(shapely.make_valid(
                    body.buffer(-(min_line / 2 - 2 * tol - 1e-3), quad_segs=4))) == 1:  # no neck under the min line
                break
        if geometry.pieces(body) != 1:
            cut[name] = geometry.pieces(body)
            body = geometry.largest_piece(body)
        bodies[name] = body
    return parts, by_joint, bodies, cut


def draw(prb: PrbLinkage, hinges: list[Hinge], tol: float, trench: float, min_line: float, process=None,
         max_link_compliance: float | None = LINK_COMPLIANCE) -> Drawn:
    """The rigid bodies and beams of the device, and the checks that judge them as drawn. The bars between a
    moving link's hinges are sized for `max_link_compliance` (`link_width`; None: the pads' width, as a spec's
    explicit layout.link_width_um asks). On SOI
    (`process.etch == "soi"`) the anchor is widened to survive the HF undercut and the released
    bodies get release holes where they would not come free (memsyn_cli.layout.release)."""
    # convex corners rounded for the line at the high etch corner (docs/etch.md): across a rounding the etch
    # takes its tolerance too
    rounding = max(min_line, process.line_um) if process is not None else min_line
    parts, by_joint, bodies, cut = rigid_bodies(prb, hinges, tol, trench, min_line, process, max_link_compliance)
    checks: list[Check] = []
    for j, p in parts.items():
        checks.append(check("hinge-fit", not p.defects, "; ".join(p.defects) or
                            f"beams, pads and trenches of joint {j} fit ({by_joint[j].type}, {by_joint[j].size_um:.1f} µm)", j))
    for name, n in cut.items():
        checks.append(check("link-body", False, f"link {name} is cut in {n} pieces by the trenches around the "
                            "hinges: the link is too short for its hinges", name))
    holes: list[Polygon] = []
    if process is not None and process.etch == "soi":
        bodies, holes = _release(prb, bodies, parts, by_joint, process, trench, rounding, tol)  # webs: the line at the high corner
    checks += _clearance(bodies, parts, by_joint, trench, tol)
    checks.append(_min_line(bodies, parts, min_line, tol))
    checks += _motion(prb, bodies)
    flex = shapely.union_all([q for p in parts.values() for q in (p.beam, *(r.fillets for r in p.roots))])
    clear = anchor_clearance(process, trench)
    anchors = {n: anchor_of(b, flex, clear, tol) for n, b in bodies.items() if prb.links[n].ground}
    return Drawn(bodies, {name: b for j, p in parts.items() for name, b in beam_names(j, p.drawn_beams)}, checks, holes,
                 anchors)


def anchor_clearance(process, trench: float) -> float:
    """How far the anchor layer stays from every flexible beam and its root fillets, as designed: a minimum trench
    of the mask once the mask has grown the beams by the etch bias (the stated clearance: docs/etch.md)."""
    if process is None:
        return trench
    return process.mask_trench_um + process.edge_bias_um


def anchor_of(ground, flexible, clearance: float, tol: float):
    """The anchor of a ground link (issue 20 item 4): its body less the flexible beams and their root fillets grown
    by `clearance`, so that what the fab holds stops at the pads and no beam is clamped before its root."""
    return shapely.make_valid(ground.difference(geometry.grow(flexible, clearance, tol))) if not flexible.is_empty else ground


def beam_names(joint: str, beams) -> list[tuple[str, Polygon]]:
    """A hinge's beams by name: its joint's name for the first (old layouts read the same), then
    "<joint>.2", "<joint>.3", ... (the layout tags them "beam:<name>")."""
    return [(joint if k == 0 else f"{joint}.{k + 1}", b) for k, b in enumerate(beams)]


def _release(prb, bodies, parts, by_joint, process, trench, min_line, tol):
    """SOI: the ground links widened into anchors, the others perforated where they would not come
    free, holes kept out of the hinges' profiles, beams and pad roots."""
    from memsyn_cli.layout import release

    fillet = radii(trench, min_line, tol)[2]
    out, holes = dict(bodies), []
    beams = shapely.union_all([p.drawn_beam for p in parts.values()])
    keep_out = shapely.union_all(
        [geometry.disc(h.joint_xy_um, h.pin_radius_um + 2 * h.gap_um + h.socket_thickness_um + min_line, tol) for h in by_joint.values()]
        + [geometry.disc(r.face_xy, h.beam.width_um / 2 + 2 * fillet + min_line, tol) for j, h in by_joint.items() for r in parts[j].roots]
        + [geometry.grow(beams, trench + min_line, tol)])
    for name, body in bodies.items():
        if prb.links[name].ground:
            others = shapely.union_all([b for n, b in bodies.items() if n != name] + [beams.difference(body)])
            out[name] = release.anchor_block(body, others, process, trench, tol)
        else:
            out[name], hs = release.perforate(body, keep_out, process, min_line)
            holes += hs
    return out, holes


def _clearance(bodies, parts, by_joint, g, tol) -> list[Check]:
    """Narrowest gap between separate parts; polygonised arcs may each lose tol."""
    names = list(bodies)
    worst, where = math.inf, ""
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            d = bodies[a].distance(bodies[b])
            if d < worst:
                worst, where = d, f"{a}–{b}"
    for j, p in parts.items():
        own = set(by_joint[j].beam_link)
        for name, body in bodies.items():
            # its own links meet it at its ends only (their root stubs are the beam's own vertices)
            d = p.core.distance(body.difference(p.drawn_beam)) if name in own else p.beam.distance(body)
            if d < worst:
                worst, where = d, f"beam {j}–{name}"
        for k, q in parts.items():
            if k > j:
                d = p.beam.distance(q.beam)
                if d < worst:
                    worst, where = d, f"beam {j}–beam {k}"
        cores = [shapely.intersection(p.core, b) for b in p.beams]  # each beam's core: its own ends meet the same pads
        for a in range(len(cores)):
            for b in range(a + 1, len(cores)):
                d = cores[a].distance(cores[b])
                if d < worst:
                    worst, where = d, f"beams {a + 1} and {b + 1} of joint {j}"
    ok = worst >= g - 2 * tol
    return [check("trench-clearance", ok, f"narrowest gap between separate parts {worst:.2f} µm ({where}); "
                  f"process minimum trench {g:.2f} µm")]


def _min_line(bodies, parts, min_line: float, tol: float) -> Check:
    """Every body and beam survives erosion by half the minimum line in one piece (less the chord
    tolerance of the polygonised arcs on either side); a beam that erodes away entirely is thin too."""
    r = min_line / 2 - 2 * tol - 1e-3
    eroded = lambda g: shapely.make_valid(g.buffer(-r, quad_segs=4))  # noqa: E731
    thin = [name for name, geom in [*bodies.items(), *((f"beam {n}", b) for j, p in parts.items()
                                                        for n, b in beam_names(j, p.beams))]
            if (e := eroded(geom)).is_empty or geometry.pieces(e) != 1]
    return check("min-line", not thin, f"narrower than the {min_line:g} µm minimum line somewhere: " + ", ".join(thin)
                 if thin else f"every body and beam is at least {min_line:g} µm wide")


def rigid_motion(prb: PrbLinkage, link: str, conf: dict):
    """Rotation (rad) and the transform that carries a link from the reference configuration to conf."""
    nodes = prb.nodes(link)
    ref = prb.configurations[prb.reference]
    if prb.links[link].ground or len(nodes) < 2:
        return 0.0, (0.0, 0.0), (0.0, 0.0)
    p0, p1 = np.asarray(ref[nodes[0]]), np.asarray(ref[nodes[1]])
    q0, q1 = np.asarray(conf[nodes[0]]), np.asarray(conf[nodes[1]])
    rot = math.atan2(*(q1 - q0)[::-1]) - math.atan2(*(p1 - p0)[::-1])
    return rot, tuple(p0), tuple(q0 - p0)


MOTION_SAMPLES = 24  # configurations of the continuous motion checked for collisions, besides the precision ones


def _motion(prb: PrbLinkage, bodies: dict[str, Polygon]) -> list[Check]:
    step = max(1, math.ceil(len(prb.motion) / MOTION_SAMPLES))
    confs = [(f"configuration {k + 1}", c) for k, c in enumerate(prb.configurations) if k != prb.reference]
    confs += [(f"motion sample {k + 1}", c) for k, c in enumerate(prb.motion[::step])]
    if not confs:
        return []
    names = list(bodies)
    moved = {}  # each body at every configuration judged
    for name, body in bodies.items():
        out = []
        for _, conf in confs:
            rot, origin, shift = rigid_motion(prb, name, conf)
            out.append(shapely.affinity.translate(shapely.affinity.rotate(body, rot, origin=origin, use_radians=True),
                                                  *shift))
        moved[name] = np.array(out, dtype=object)
    found = []  # (configuration, pair, what): an overlay only where the two bodies touch (the predicate is cheap)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]
    for n, (a, b) in enumerate(pairs):
        try:
            touch = shapely.intersects(moved[a], moved[b])
        except shapely.errors.GEOSException:  # (as below) judge every configuration by its overlay
            touch = np.ones(len(confs), bool)
        for k in np.flatnonzero(touch):
            try:
                area = moved[a][k].intersection(moved[b][k]).area
            except shapely.errors.GEOSException:  # rotating a body whose ring nearly touches itself can make
                # it self-intersect (e.g. process.depth_um: 10000); the overlay needs valid polygons
                area = shapely.make_valid(moved[a][k]).intersection(shapely.make_valid(moved[b][k])).area
            if area > 1e-6:
                found.append((k, n, f"{a}–{b} overlap {area:.1f} µm² at {confs[k][0]}"))
    clashes = [what for _, _, what in sorted(found)]
    more = f"; and {len(clashes) - 3} more" if len(clashes) > 3 else ""
    return [check("motion-interference", not clashes, "; ".join(clashes[:3]) + more if clashes else
                  f"no rigid bodies overlap at the {len(prb.configurations)} configurations and "
                  f"{len(prb.motion[::step])} samples of the motion between them")]


def to_layout(prb: PrbLinkage, drawn: Drawn, lspec) -> Layout:
    ground = [n for n, link in prb.links.items() if link.ground and n in drawn.bodies]
    device = [(f"link:{n}", b) for n, b in drawn.bodies.items()] + [(f"beam:{j}", b) for j, b in drawn.beams.items()]
    anchor = [(f"link:{n}", drawn.anchors.get(n, drawn.bodies[n])) for n in ground]
    marker = [(f"point:{n}", geometry.disc(p, MARKER_RADIUS_UM, lspec.arc_tolerance_um)) for n, p in prb.points_um.items()]
    polys = {"device": device, "anchor": anchor, "marker": marker,
             "release": [(f"hole:{k}", h) for k, h in enumerate(drawn.holes)]}
    layers = {name: LayerData(layer=spec.layer, datatype=spec.datatype,
                              polygons=[q for tag, p in polys.get(name, []) for q in written(p, tag)])
              for name, spec in lspec.layers.items()}
    allg = shapely.union_all([p for _, p in device])
    return Layout(layers=layers,
                  bbox_um=tuple(float(v) for v in allg.bounds) if not allg.is_empty else (0.0, 0.0, 0.0, 0.0))


GRID_UM = 1e-3  # the GDS database unit: snap once, here, so every output holds the same numbers


def _snap(coords) -> list[tuple[float, float]]:
    """Vertices on the grid; shapely repeats the first vertex at the end, the outputs do not."""
    digits = round(-math.log10(GRID_UM))
    return [(round(x, digits), round(y, digits)) for x, y in np.asarray(coords)[:-1]]


TIDY_UM = 1.5e-3  # snapped vertices nearer than this to the line through their neighbours are dropped


def tidy(p):
    """A geometry on the 1 nm grid, kept valid and free of micro-jogs: vertices a fraction of a
    nanometre off a straight run are dropped (the buffers of the clean-up leave clusters of them),
    GEOS's precision reducer snaps the rest and removes what collapses, and a Douglas–Peucker pass
    of 1.5 nm drops the 1-2 nm edges that rounding leaves (a fab's edge-pair DRC takes such an edge,
    pointing anywhere, for a corner); what remains are original vertices, on the grid."""
    return shapely.simplify(shapely.set_precision(shapely.simplify(p, GRID_UM / 2), GRID_UM), TIDY_UM)


def _records(geom, tag: str) -> list[PolygonData]:
    """Each polygon of geom as the layout holds it, whole however many vertices it has: the GDS and DXF writers
    alone split a boundary of more than 4000 (memsyn_cli.export.rings.outlines, along chords between its own
    vertices), and the DRC's `vertices` rule judges the boundaries they write."""
    pieces = [g for g in getattr(geom, "geoms", [geom]) if isinstance(g, Polygon) and not g.is_empty]
    return [PolygonData(exterior=_snap(q.exterior.coords), holes=[_snap(r.coords) for r in q.interiors], tag=tag)
            for q in (shapely.geometry.polygon.orient(g) for g in pieces)]


def written(p, tag: str) -> list[PolygonData]:
    """A polygon as the mask holds it: `tidy`, each of its polygons whole (`_records`)."""
    return _records(tidy(p), tag)


def written_parts(region, parts) -> list[PolygonData]:
    """The tagged parts of one silicon region written so that a fab's merge of them is the region as written
    (`tidy`) and makes no vertex of its own. `parts`: (geometry, tag), each reaching a hair (a few nm) beyond the
    region's outline where it makes that outline. The region is written once; each part is the region cut by its
    geometry, so along the outline every part holds the region's own vertices, and every vertex a part adds (where
    its cut leaves the outline, and inside) is put on the nearest grid point strictly inside the region
    (`_inside`). Parts written each on its own crossed a nanometre off the outline where one left it at a shallow
    angle (a beam's edge leaving the root fillet it is tangent to), and a fab's merge rounds such a crossing to its
    grid: a 1-2 nm edge pointing several degrees off the outline, which the edge-pair checks read as a notch across
    the fillet (function_log10's leaf roots: 9° off, 9.08 µm across a fillet 14.07 µm wide; drc.on_grid)."""
    whole = shapely.make_valid(tidy(region))
    if whole.is_empty:
        return []
    shapely.prepare(whole)
    own = {tuple(v) for v in np.round(shapely.get_coordinates(whole) / GRID_UM).astype(np.int64).tolist()}
    return [r for g, tag in parts for r in _records(_inside(shapely.make_valid(whole.intersection(g)), whole, own), tag)]


_NEAR = np.array([(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)], float)  # a vertex's grid neighbourhood


def _inside(part, whole, own: set):
    """`part` (cut from `whole`, which is on the grid) with every vertex on the grid: `whole`'s own vertices kept,
    every other one (where the cut crosses the outline, or inside) put on the nearest of the nine grid points about
    it that lies strictly inside `whole` (the nearest if none does), so that no part reaches past the outline by the
    fraction of a nanometre a rounding would take it. (GEOS's overlay may itself round a crossing to the grid of
    its inputs, to either side of the outline: on the grid is not enough.) `own`: `whole`'s vertices in grid units."""

    def ring(coords):
        c = np.asarray(coords, float)[:-1] / GRID_UM
        k = np.round(c)
        other = np.nonzero([tuple(v) not in own for v in k.astype(np.int64).tolist()])[0]
        if len(other):
            cand = k[other, None, :] + _NEAR[None]  # (vertex, 9, 2)
            order = np.argsort(np.hypot(*(cand - c[other, None, :]).transpose(2, 0, 1)), axis=1)
            cand = np.take_along_axis(cand, order[:, :, None], axis=1)
            ok = shapely.contains_properly(whole, shapely.points(cand.reshape(-1, 2) * GRID_UM)).reshape(len(other), 9)
            k[other] = cand[np.arange(len(other)), np.where(ok.any(axis=1), ok.argmax(axis=1), 0)]
        return np.round(k * GRID_UM, 3)

    out = []
    for g in getattr(part, "geoms", [part]):
        if not isinstance(g, Polygon) or g.is_empty:
            continue
        try:
            q = shapely.remove_repeated_points(Polygon(ring(g.exterior.coords), [ring(r.coords) for r in g.interiors]))
        except (ValueError, shapely.errors.GEOSException):  # a sliver the grid collapses: nothing to write
            continue
        out += [q] if q.is_valid else [h for h in shapely.get_parts(shapely.make_valid(q)) if isinstance(h, Polygon)]
    return shapely.MultiPolygon([q for q in out if not q.is_empty and q.area > 0]) if out else Polygon()


_polys = written  # the name other modules import (actuator drawing, tests)


def validity(layout: Layout) -> Check:
    """Every polygon valid after snapping to the grid (gdstk would write a self-intersecting one
    silently), and every coordinate within GDSII's 32-bit range."""
    bad = [f"{name}/{p.tag or i}" for name, layer in layout.layers.items() for i, p in enumerate(layer.polygons)
           if not Polygon(p.exterior, p.holes).is_valid]
    if max(map(abs, layout.bbox_um)) > GDS_LIMIT_UM:
        return check("layout-valid", False, f"the device spans {layout.bbox_um} µm, beyond GDSII's ±{GDS_LIMIT_UM:g} µm")
    return check("layout-valid", not bad, "invalid polygons after snapping to the 1 nm grid: " + ", ".join(bad) if bad
                 else f"{sum(len(l.polygons) for l in layout.layers.values())} polygons, all valid on the 1 nm grid")
