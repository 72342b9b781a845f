"""Which drawn scales a design may take, and what a scale does to the motion the spec asks for.

Hinge features do not scale with the linkage (they are set by the process and the rotations),
link lengths do: a larger drawing makes room for the hinges. Angles survive a scale, positions
do not. So:
- a task of angles only (function generation: the method module says `TASK = "angles"`) may
  be drawn at any scale; `layout.scale: auto` takes the smallest standard scale that passes;
- a task of positions (rigid-body guidance, path generation, a linkage given in µm) is drawn
  at the spec's positions: `auto` means 1, and a number other than 1 is honoured only because
  the spec asked for it, and then the design says that the motion is scaled and by how much.
The search itself is the design loop's (memsyn_cli.design_loop); this module holds the rules.
"""

from __future__ import annotations

from memsyn_cli import kinematics
from memsyn_cli.checks import Check, check

SCALES = (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 40, 50, 60, 80, 100)
# failed checks that no scale can mend: hinge features do not scale, nor do angles
# (link-crossing: two links' centre lines cross in the motion; a drawing of any size has them collide)
SCALE_FREE = ("hinge-range", "hinge-fit", "hinge-elastic-centre", "joint-angle", "link-crossing")


def angles_only(method: str) -> bool:
    """Whether the method's task is angles only (a scale keeps it), from its module's TASK."""
    return getattr(kinematics.method_module(method), "TASK", "positions") == "angles"


def candidates(requested, angles: bool) -> tuple[float, ...]:
    """The scales the loop may draw, smallest first."""
    if requested == "auto":
        return SCALES if angles else (1.0,)
    return (float(requested),)


def motion_note(s: float, angles: bool) -> str | None:
    """What a scale other than 1 does to a position task, in words (None when it changes nothing asked for)."""
    if angles or s == 1:
        return None
    return (f"the motion is scaled ×{s:g}: the drawn device moves its points through {s:g} × the spec's positions "
            f"(layout.scale: {s:g} asks for it; set 1 to draw the positions as given)")


def _segments_cross(p, q, r, t) -> bool:
    """Whether segments pq and rt cross at a point inside both (touching ends do not count)."""
    def side(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])

    d1, d2, d3, d4 = side(r, t, p), side(r, t, q), side(p, q, r), side(p, q, t)
    return d1 * d2 < 0 and d3 * d4 < 0


def link_crossing(prb) -> Check:
    """The PRB linkage's own collision, which no drawn scale mends: two links sharing no joint whose centre lines
    (joint to joint, exact segment intersection) cross at a configuration or a sample of the motion."""
    bars = {n: list(l.joints) for n, l in prb.links.items() if not l.virtual}
    pairs = [(a, b) for i, a in enumerate(bars) for b in list(bars)[i + 1:] if not set(bars[a]) & set(bars[b])]
    for k, conf in enumerate(prb.configurations + prb.motion):
        for a, b in pairs:
            sa = [(conf[u], conf[v]) for i, u in enumerate(bars[a]) for v in bars[a][i + 1:]]
            sb = [(conf[u], conf[v]) for i, u in enumerate(bars[b]) for v in bars[b][i + 1:]]
            if any(_segments_cross(p, q, r, t) for p, q in sa for r, t in sb):
                where = (f"configuration {k + 1}" if k < len(prb.configurations)
                         else f"motion sample {k - len(prb.configurations) + 1}")
                return check("link-crossing", False, f"links {a} and {b} cross each other at {where} of the PRB "
                             "linkage: the drawn bodies would collide at any scale", f"{a}-{b}")
    return check("link-crossing", True, "no two links' centre lines cross over the motion")
