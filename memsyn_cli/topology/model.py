"""The topology's data: links, revolute joints and Grübler mobility (the stage's result), and the
two fixed mechanisms of the seed paper. Below graph.py (the stage: a mechanism kind -> its
topology) and named.py (named chains and atlas ids), which both build these.

Grübler–Kutzbach for planar chains: F = 3 (n - 1) - 2 j1 - j2, with n links (ground
included), j1 lower pairs (revolute or prismatic) and j2 higher pairs.
"""

from __future__ import annotations

from typing import Literal

from memsyn_cli.spec.base import Strict


class JointDef(Strict):
    name: str
    links: tuple[str, str]
    kind: Literal["R", "P"] = "R"


class Topology(Strict):
    kind: str
    links: list[str]
    ground: str
    joints: list[JointDef]
    mobility: int
    expected_mobility: int


def gruebler(n_links: int, n_lower_pairs: int, n_higher_pairs: int = 0) -> int:
    return 3 * (n_links - 1) - 2 * n_lower_pairs - n_higher_pairs


def _topology(kind: str, ground: str, joints: list[tuple[str, str, str]], expected: int) -> Topology:
    links: list[str] = []
    for _, a, b in joints:
        links += [x for x in (a, b) if x not in links]
    defs = [JointDef(name=n, links=(a, b)) for n, a, b in joints]
    return Topology(kind=kind, links=links, ground=ground, joints=defs,
                    mobility=gruebler(len(links), len(defs)), expected_mobility=expected)


def fourbar() -> Topology:
    return _topology("fourbar", "ground", [
        ("D", "ground", "input"), ("L", "input", "coupler"),
        ("E", "coupler", "output"), ("M", "output", "ground")], 1)


def platform_3dof() -> Topology:
    """Seed Fig. 3: frame, legs a-b on each side, platform; 6 links, 6 joints, F = 3."""
    return _topology("parallel-platform-3dof", "frame", [
        ("A0", "frame", "a"), ("K", "a", "b"), ("P", "b", "platform"),
        ("P_r", "platform", "b_r"), ("K_r", "b_r", "a_r"), ("A0_r", "a_r", "frame")], 3)
