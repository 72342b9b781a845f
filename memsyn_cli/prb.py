"""The pseudo-rigid-body (PRB) linkage: the typed hand-over from kinematic synthesis to hinges and layout.

Seed §2.2: every flexible beam is one revolute joint at its centre of elastic weights, so the
PRB linkage is an ordinary linkage of rigid links and revolute joints. A link may carry named
points (the platform tip M, a Burmester point B) that the layout marks on the mask.
"""

from __future__ import annotations

import math

from pydantic import Field

from memsyn_cli.spec.base import Point, Strict


class PrbLink(Strict):
    length_um: float  # distance between its joints (the largest, for a link with three or more)
    joints: list[str]
    ground: bool = False
    virtual: bool = False  # a link of an embedded synthesis model, not a body of its own (seed Fig. 4a's d)
    points: list[str] = Field(default_factory=list)  # named points it carries
    # the rigid arm to a point when it must not run straight (it would cross a link's swept area): waypoints
    # from the link's joints to the point, fixed frame at the reference configuration
    routes_um: dict[str, list[Point]] = Field(default_factory=dict)


class PrbJoint(Strict):
    xy_um: Point  # at the reference (drawn) configuration
    links: tuple[str, str]
    rotation_deg: list[float] = Field(default_factory=list)  # relative rotation at each configuration, from the reference
    range_deg: tuple[float, float] = (0.0, 0.0)  # least and greatest rotation over the configurations and the motion


class PrbLinkage(Strict):
    links: dict[str, PrbLink]
    joints: dict[str, PrbJoint]
    points_um: dict[str, Point] = Field(default_factory=dict)  # named points at the reference configuration
    configurations: list[dict[str, Point]] = Field(default_factory=list)  # every joint and point, per configuration
    reference: int = 0  # which configuration is drawn
    motion: list[dict[str, Point]] = Field(default_factory=list)  # samples of the continuous motion through them

    def nodes(self, link: str) -> list[str]:
        return self.links[link].joints + self.links[link].points

    def scaled(self, s: float) -> "PrbLinkage":
        sc = lambda p: (p[0] * s, p[1] * s)  # noqa: E731
        return PrbLinkage(
            links={k: v.model_copy(update={"length_um": v.length_um * s,
                                           "routes_um": {p: [sc(w) for w in ws] for p, ws in v.routes_um.items()}})
                   for k, v in self.links.items()},
            joints={k: v.model_copy(update={"xy_um": sc(v.xy_um)}) for k, v in self.joints.items()},
            points_um={k: sc(v) for k, v in self.points_um.items()},
            configurations=[{k: sc(v) for k, v in c.items()} for c in self.configurations],
            reference=self.reference,
            motion=[{k: sc(v) for k, v in c.items()} for c in self.motion],
        )


def _link_angle(nodes: list[str], conf: dict[str, Point]) -> float:
    if len(nodes) < 2:
        return 0.0
    (x0, y0), (x1, y1) = conf[nodes[0]], conf[nodes[1]]
    return math.atan2(y1 - y0, x1 - x0)


def build(links: dict[str, PrbLink], joint_links: dict[str, tuple[str, str]],
          configurations: list[dict[str, Point]], reference: int, point_names: list[str] = (),
          motion: list[dict[str, Point]] = ()) -> PrbLinkage:
    """Assemble a PRB linkage from joint positions at each configuration.

    Each joint's rotation is the change, from the reference configuration, of the angle of
    its second link relative to its first (wrapped to (-180, 180]); its range also covers the
    samples of the continuous motion, where the method gives them.
    """
    ref = configurations[reference]
    node_lists = {name: link.joints + link.points for name, link in links.items()}

    def rotations(la, lb, confs):
        rel0 = _link_angle(node_lists[lb], ref) - _link_angle(node_lists[la], ref)
        return [math.degrees(math.remainder(_link_angle(node_lists[lb], c) - _link_angle(node_lists[la], c) - rel0,
                                            2 * math.pi)) for c in confs]

    joints = {}
    for j, (la, lb) in joint_links.items():
        rot = rotations(la, lb, configurations)
        every = rot + rotations(la, lb, motion)
        joints[j] = PrbJoint(xy_um=ref[j], links=(la, lb), rotation_deg=rot, range_deg=(min(every), max(every)))
    as_vec = lambda c: {k: (float(v[0]), float(v[1])) for k, v in c.items()}  # noqa: E731
    return PrbLinkage(links=links, joints=joints, points_um={p: ref[p] for p in point_names},
                      configurations=configurations, reference=reference, motion=[as_vec(c) for c in motion])
