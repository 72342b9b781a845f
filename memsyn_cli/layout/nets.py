"""The net check on the written polygons: which silicon is electrically one piece.

A net is a connected piece of silicon. On the device layer every merged body is one net and is
named by the tags of the polygons in it: `actuator:rotor` (with the linkage it moves with: the
links, the beams, the anchored ground link, joined through the hinges), `actuator:stator:<n>`, and
the ground: the field silicon the dark-field etch leaves beyond its trench bands (die − etch,
the part that reaches the die's edge). The check:

- no net holds the tags of two (a short: the polygons of both in one body), located at the
  narrowest place between their polygons;
- no two nets come within the trench (less twice the arc tolerance: both sides are polygonised);
- with the etch and die layers written, every device net lies in its own piece of the die's silicon
  (die − etch), and none in the field's: the etch isolates it. That catches a short the etch band
  bridges, as the fab would print it.

Electrical isolation under the silicon is the process's (memsyn_cli.actuator.isolation: the SOI
buried oxide); this check is the device layer's.
"""

from __future__ import annotations

import shapely
from shapely.geometry import Polygon, box

from memsyn_cli.checks import Check, check
from memsyn_cli.layout.etch import polygons as pieces


def net_of(tag: str) -> str | None:
    """The net a tag names: stators their own, the rotor and the linkage one (None: not silicon of a net)."""
    if tag.startswith("actuator:stator:"):
        return tag.removeprefix("actuator:")
    if tag == "actuator:rotor" or tag.startswith(("link:", "beam:")):
        return "rotor"
    return None


def _where(a, b) -> str:
    line = shapely.shortest_line(a, b)
    x, y = line.interpolate(0.5, normalized=True).coords[0]
    return f"({x:.3f}, {y:.3f}) µm"


def nets(layout) -> list[tuple[Polygon, dict[str, Polygon]]]:
    """The device layer's merged bodies, each with {net: union of that net's polygons in it}."""
    tagged: dict[str, list[Polygon]] = {}
    for p in layout.layers["device"].polygons:
        n = net_of(p.tag)
        if n is not None:
            tagged.setdefault(n, []).append(Polygon(p.exterior, p.holes))
    by_net = {n: shapely.union_all(ps) for n, ps in tagged.items()}
    bodies = pieces(shapely.union_all(list(by_net.values()))) if by_net else []
    out = []
    for body in bodies:
        inside = {n: g.intersection(body) for n, g in by_net.items() if g.intersects(body)}
        out.append((body, {n: g for n, g in inside.items() if g.area > 1e-6}))
    return out


def check_nets(layout, trench: float, tol: float) -> list[Check]:
    """net-short, net-clearance and net-isolation (see the module's docstring)."""
    found = nets(layout)
    shorts = []
    for body, inside in found:
        names = sorted(inside)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                shorts.append(f"{a}–{b} at {_where(inside[a].boundary, inside[b].boundary)}")
    named = [(body, sorted(inside)) for body, inside in found if inside]
    close = []
    for i, (a, na) in enumerate(named):
        for b, nb in named[i + 1:]:
            if set(na) != set(nb) and a.distance(b) < trench - 2 * tol:
                close.append(f"{'/'.join(na)}–{'/'.join(nb)} {a.distance(b):.3f} µm apart at {_where(a, b)}")
    all_nets = sorted({n for _, ns in named for n in ns})
    out = [check("net-short", not shorts, "; ".join(shorts[:5]) if shorts else
                 f"{len(all_nets)} nets ({', '.join(all_nets)}), each its own body of silicon"),
           check("net-clearance", not close, "; ".join(close[:5]) if close else
                 f"every two nets at least the {trench:g} µm trench apart")]
    out.append(_isolation(layout, found))
    return out


def _isolation(layout, found) -> Check:
    if "etch" not in layout.layers or "die" not in layout.layers or not layout.layers["die"].polygons:
        return check("net-isolation", True, "no etch and die layers written: the device layer's nets only")
    die = shapely.union_all([Polygon(p.exterior, p.holes) for p in layout.layers["die"].polygons])
    etch = shapely.union_all([Polygon(p.exterior, p.holes) for p in layout.layers["etch"].polygons])
    silicon = pieces(shapely.make_valid(die.difference(etch)))
    edge = die.boundary
    bad = []
    for piece in silicon:
        inside = sorted({n for body, ns in found for n in ns if body.representative_point().within(piece)
                         or body.intersection(piece).area > 1e-3})
        field = piece.buffer(1e-3).intersects(edge)
        if field and inside:
            bad.append(f"{', '.join(inside)} joined to the field (ground) silicon near "
                       f"{_where(piece.boundary, box(*die.bounds).boundary)}")
        elif len(inside) > 1:
            bad.append(f"{' and '.join(inside)} in one piece of silicon the etch leaves, near "
                       f"{piece.representative_point().coords[0]}")
    return check("net-isolation", not bad, "; ".join(bad[:5]) if bad else
                 f"the etch cuts the die's silicon into {len(silicon)} pieces: the field (ground) and the nets, "
                 "each on its own")
