"""Contact as geometry (issue 20 item 2): the clearance between the drawn rigid bodies as the device model
moves them, at every validated step.

Each link's body is the polygon the layout draws (memsyn_cli.layout.build.draw: its hinges' pins and concave
profiles, pads, bars and arms). The validation's state gives every body's rigid motion (u, θ about its
reference point X: x = X + u + R(θ)(P − X), memsyn_cli.validation.frame.Bodies.world), so the deformed
device's rigid parts are those polygons moved rigidly, and the gap between two of them is the Euclidean
distance between the moved polygons (shapely/GEOS, exact for the polygons as drawn). Every pair of bodies is
judged (a negative gap: two bodies overlap, by the depth `_signed` estimates): a pair joined by a hinge meets
first at its pin and concave profile (the gap the seed's conjugate
profiles leave, "Functional Synthesis of a New Class of Micro Electro-Mechanical Systems", §4.1, Fig. 5),
two bodies that are not joined wherever they come nearest. The beams are not among the polygons (they
deform; their own trench is kept by the layout's keep-off regions).

With bearing pins (`hinges.contact: bearing`) the pin and its socket's concave profile bear on each other by
design (memsyn_cli.validation.contact models that contact and judges it); the gap of the two bodies such a pin
joins is then measured with the bearing's own region taken out of both (`bearing_region`: the disc just
covering the pin and the profile's face), so that the rest of those two bodies (the pin arm against the ends
of the socket's window, pads, arms, bars) is judged as any two bodies are.

Cost: one affine map per body and step and one distance per pair and step, vectorised over the steps
(shapely.distance on arrays, on simplified bodies, the smallest again as drawn; see `measure`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
import shapely.affinity
from shapely.geometry import Polygon

from memsyn_cli.hinges import geometry
from memsyn_cli.validation import frame as fr


SCREEN = 10  # the screening pass simplifies the bodies by this many arc tolerances


@dataclass(frozen=True)
class Pair:
    a: str
    b: str
    joint: str | None  # the hinge that joins them (its pin and socket), None for bodies not joined


@dataclass(frozen=True)
class Gaps:
    """Every pair's clearance (µm) at every step (steps, pairs), and where the smallest is."""

    pairs: list[Pair]
    gap_um: np.ndarray  # (steps, pairs)
    where_um: tuple[float, float] | None  # midpoint of the shortest line at the smallest gap (drawn frame, moved)

    def smallest(self) -> tuple[int, int]:
        """(step, pair) of the smallest gap."""
        i, k = np.unravel_index(int(np.argmin(self.gap_um)), self.gap_um.shape)
        return int(i), int(k)


def pairs_of(bodies: dict[str, Polygon], hinges) -> list[Pair]:
    """Every two bodies, each named by the joint whose hinge joins them (if one does)."""
    joined = {frozenset(h.beam_link): h.joint for h in hinges}
    names = list(bodies)
    return [Pair(a, b, joined.get(frozenset((a, b)))) for i, a in enumerate(names) for b in names[i + 1:]]


def bearing_region(h, tol: float) -> Polygon:
    """Where hinge `h`'s pin bears on its socket, in the drawn frame: the disc about its joint J of radius
    r_s + 2 tol, r_s = r_p + g the concave profile's radius (µm; `tol` the polygons' chord tolerance).

    memsyn_cli.hinges.geometry.build draws the pin a disc of radius r_p (its vertices on the circle) and the
    profile circumscribed about r_s (its vertices within tol outside it), so the disc takes out the whole pin
    and a skin 2 tol deep of the profile's face, nothing of the pin arm beyond r_s + 2 tol nor of the socket's
    window ends, arm and pad: those stay judged. Taken out of each body in its own frame, it moves with that
    body's J, so it holds the contact region however far the pin is from its socket's centre while the bearing
    check keeps that offset within the clearance g (memsyn_cli.validation.contact.bearing_check); circumscribed,
    so that every point within the radius is taken out."""
    r = h.pin_radius_um + h.gap_um + 2 * tol
    return Polygon(geometry.arc_points(h.joint_xy_um, r, 0.0, 2 * math.pi, tol, outside=True)[:-1])


def drawn_bodies(prb_drawn, hinges, spec, process) -> dict[str, Polygon]:
    """The rigid bodies as the layout draws them (memsyn_cli.layout.build.rigid_bodies: the very polygons `draw`
    writes), without the SOI release (the holes lie inside the bodies; the widened anchor keeps its trench)."""
    from memsyn_cli.layout import build

    return build.rigid_bodies(prb_drawn, hinges, spec.layout.arc_tolerance_um, process.trench_um, process.min_line_um,
                              process, build.link_sizing(spec))[2]


def _moved(poly: Polygon, q_steps: np.ndarray, body: int, ref: np.ndarray) -> np.ndarray:
    """The polygon rigidly moved to each step's state (an array of geometries, one per step)."""
    if body == fr.GROUND:
        return np.full(len(q_steps), poly, dtype=object)
    out = np.empty(len(q_steps), dtype=object)
    for i, q in enumerate(q_steps):
        ux, uy, t = q[3 * body:3 * body + 3]
        c, s = math.cos(t), math.sin(t)
        # x = X + u + R(θ)(P − X)  ⇔  x = R P + (X + u − R X)
        out[i] = shapely.affinity.affine_transform(
            poly, (c, -s, s, c, ref[0] + ux - (c * ref[0] - s * ref[1]), ref[1] + uy - (s * ref[0] + c * ref[1])))
    return out


def _moved_as(poly: Polygon, name: str, q_steps: np.ndarray, index: dict[str, int], refs: np.ndarray) -> np.ndarray:
    """Body `name`'s polygon moved to each step (`index`, `refs` as `measure` takes them)."""
    return _moved(poly, q_steps, index.get(name, fr.GROUND), refs[index[name]] if name in index else None)


def _signed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The distance between the polygons of two arrays, step by step; where they overlap, minus the overlap's
    depth, estimated as 2 area / perimeter of their intersection (exact for a thin strip: its width), so that a
    closed gap says how far it closed (the design loop widens a clearance by it)."""
    d = shapely.distance(a, b)
    hit = d <= 0
    if np.any(hit):
        x = shapely.intersection(a[hit], b[hit])
        per = shapely.length(x)
        d[hit] = -np.where(per > 0, 2 * shapely.area(x) / np.where(per > 0, per, 1.0), 0.0)
    return d


def _sides(bodies: dict[str, Polygon], pairs: list[Pair], cut: dict[str, Polygon] | None):
    """Each pair's two sides as (body, joint | None) keys, and the polygon of each key: the body, less the
    joint's region where the pair's joint is cut."""
    cut = cut or {}
    side = lambda p, n: (n, p.joint if p.joint in cut else None)  # noqa: E731
    keys = [(side(p, p.a), side(p, p.b)) for p in pairs]
    return keys, {k: bodies[k[0]] if k[1] is None else bodies[k[0]].difference(cut[k[1]]) for ks in keys for k in ks}


def place(bodies: dict[str, Polygon], index: dict[str, int], refs: np.ndarray, q: np.ndarray, pair: Pair,
          *, cut: dict[str, Polygon] | None = None) -> tuple[float, float] | None:
    """Where one pair is nearest at one state `q` (as `measure` takes them, drawn polygons): a point of their
    overlap where they overlap or touch, else the midpoint of the shortest line between them."""
    keys, shapes = _sides(bodies, [pair], cut)
    a, b = (_moved_as(shapes[k], k[0], q[None, :], index, refs)[0] for k in keys[0])
    x = a.intersection(b)
    pt = x.point_on_surface() if not x.is_empty else shapely.shortest_line(a, b).interpolate(0.5, normalized=True)
    return None if pt is None or pt.is_empty else (float(pt.x), float(pt.y))


def measure(bodies: dict[str, Polygon], index: dict[str, int], refs: np.ndarray, q_steps: np.ndarray,
            pairs: list[Pair], tol_um: float = 0.0, *, cut: dict[str, Polygon] | None = None) -> Gaps:
    """The gap of every pair at every step; `index`: body name -> the model's body index (the ground absent:
    fr.GROUND), `refs`: the model's reference points, `q_steps`: (steps, 3 nb) the body dofs per step;
    `cut`: joint -> a region (drawn frame) taken out of both bodies of the pair that joint joins before their
    gap is measured (`bearing_region`: the bearing pins' own contact, modelled elsewhere).

    With `tol_um` > 0 the distances are taken on the bodies simplified (Douglas–Peucker: every boundary within
    the tolerance of the drawn one, so a gap within twice it): first by SCREEN tol_um at every step, then by
    tol_um at the steps where a gap is within 2 SCREEN tol_um of closing (a gap is known to 2 tol_um there, the
    order of the arcs' own chord error, and to 2 SCREEN tol_um where it is certainly open); the smallest is
    measured again on the polygons as drawn. GEOS's polygon distance costs the product of the two vertex
    counts, and the drawn arcs have thousands."""
    if not pairs:
        return Gaps(pairs, np.zeros((len(q_steps), 0)), None)
    keys, shapes = _sides(bodies, pairs, cut)
    # a rigid motion commutes with the simplification: simplify once, move every step; screen every step on
    # bodies simplified by SCREEN × tol, then measure again to 2 tol wherever the screen is within 2 SCREEN
    # tol of closing (elsewhere the gap is known to 2 SCREEN tol and is certainly open)
    move = lambda k, polys, q: _moved_as(polys[k], k[0], q, index, refs)  # noqa: E731
    gap = None
    for level in ((SCREEN * tol_um, tol_um) if tol_um > 0 else (0.0,)):
        coarse = {k: shapely.simplify(p, level) if level > 0 else p for k, p in shapes.items()}
        sel = np.arange(len(q_steps)) if gap is None else np.flatnonzero(np.min(gap, axis=1) < 2 * SCREEN * tol_um)
        if gap is not None and not len(sel):
            break
        moved = {k: move(k, coarse, q_steps[sel]) for k in shapes}
        g = np.column_stack([_signed(moved[ka], moved[kb]) for ka, kb in keys])
        if gap is None:
            gap = g
        else:
            gap[sel] = np.where(gap[sel] < 2 * SCREEN * tol_um, g, gap[sel])
    i, k = np.unravel_index(int(np.argmin(gap)), gap.shape)
    a, b = (move(n, shapes, q_steps[i:i + 1])[0] for n in keys[k])  # the smallest, as drawn
    if gap[i, k] > 0:
        gap[i, k] = a.distance(b)
    line = shapely.shortest_line(a, b)
    where = None if line is None or line.is_empty else tuple(float(v) for v in np.asarray(line.coords).mean(0))
    return Gaps(pairs, gap, where)
