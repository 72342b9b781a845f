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

SCALES = (1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 40, 50, 60, 80, 100)
# failed checks that no scale can mend: hinge features do not scale, nor do angles
SCALE_FREE = ("hinge-range", "hinge-fit", "hinge-elastic-centre", "joint-angle")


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
