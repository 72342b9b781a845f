"""Named chains and atlas ids -> the pipeline's Topology (mechanism kind `chain`).

    mechanism: {kind: chain, chain: stephenson, ground: 2}
    mechanism: {kind: chain, chain: 8L1F-12}

Names are defined by their structure (edge lists below) and found in the atlas by
isomorphism, so they never depend on the atlas numbering:

- fourbar: 4 binary links in one loop (4L1F-1)
- watt: 6-link 1-DOF chain whose two ternary links are joined directly
- stephenson: 6-link 1-DOF chain whose two ternary links are not adjacent
- parallel-platform-3dof: the seed's Fig. 3 platform, a single 6-link loop (6L3F-1):
  frame - a - b - platform - b_r - a_r - frame
"""

from __future__ import annotations

from memsyn_cli.errors import InputError
from memsyn_cli.topology import chains as ch
from memsyn_cli.topology import model

NAMED_EDGES: dict[str, tuple[int, int, list[tuple[int, int]]]] = {  # name -> (links, dof, edges)
    "fourbar": (4, 1, [(0, 1), (1, 2), (2, 3), (3, 0)]),
    # ternaries 0 and 1 adjacent; two 4-loops 0-2-3-1 and 0-4-5-1
    "watt": (6, 1, [(0, 1), (0, 2), (2, 3), (3, 1), (0, 4), (4, 5), (5, 1)]),
    # ternaries 0 and 1 apart: strings of 1, 1 and 2 binary links between them
    "stephenson": (6, 1, [(0, 2), (2, 1), (0, 3), (3, 1), (0, 4), (4, 5), (5, 1)]),
    "parallel-platform-3dof": (6, 3, [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0)]),
}
NAMES = tuple(NAMED_EDGES)


def _code(n: int, edges) -> tuple:
    return ch.canonical(n, {(min(a, b), max(a, b)): 1 for a, b in edges})[0]


def identify(links: int, dof: int, edges) -> ch.Chain | None:
    """The atlas chain isomorphic to the graph (links, edges), or None if it is not a chain."""
    if links < 4 or dof < 1 or ch.number.joint_count(dof, links) != len(edges) or links > ch.MAX_LINKS:
        return None
    deg = sorted(_degrees(links, edges))
    target = _code(links, edges)
    for c in ch.enumerate_chains(dof, links, include_fractionated=True).chains:
        if sorted(c.degrees()) == deg and _code(c.links, c.edges) == target:
            return c
    return None


def _degrees(n: int, edges) -> list[int]:
    d = [0] * n
    for a, b in edges:
        d[a] += 1
        d[b] += 1
    return d


def resolve(name_or_id: str, field: str = "mechanism.chain") -> tuple[str, ch.Chain]:
    """(display name, atlas chain) for a chain name or an atlas id like '8L1F-3'."""
    key = name_or_id.strip()
    if key.lower() in NAMED_EDGES:
        n, f, edges = NAMED_EDGES[key.lower()]
        found = identify(n, f, edges)
        assert found is not None, key  # the table above lists valid chains
        return key.lower(), found
    if ch.parse_id(key) is None:
        raise InputError(f"unknown chain {key!r}: give one of {', '.join(NAMES)} or an atlas id "
                         f"like '6L1F-2' (see `memsyn types --dof F --links N`)", field)
    return key, ch.lookup(key, field)


def topology(name_or_id: str, ground: int | None = None, field: str = "mechanism") -> model.Topology:
    """The PRB graph of a named or atlas chain with one link fixed."""
    name, chain = resolve(name_or_id, f"{field}.chain")
    if ground is None:
        ground = 0  # representative of the first ground orbit (a link with the most joints)
    if not 0 <= ground < chain.links:
        raise InputError(f"ground link {ground} is not a link of {chain.id} (0..{chain.links - 1})", f"{field}.ground")
    for loop, build in (("fourbar", model.fourbar), ("parallel-platform-3dof", model.platform_3dof)):
        if chain.id == resolve(loop)[1].id:  # by name or by id: a single loop, every ground the same
            return build()  # the named topology, so that its kinematic methods apply
    links = [f"L{k}" for k in range(chain.links)]
    joints = [model.JointDef(name=f"J{a}_{b}", links=(links[a], links[b])) for a, b in chain.edges]
    return model.Topology(kind=f"{name}" if name == chain.id else f"{name} ({chain.id})", links=links,
                          ground=links[ground], joints=joints,
                          mobility=model.gruebler(chain.links, len(joints)), expected_mobility=chain.dof)


def build_chain(mechanism) -> model.Topology:
    """Topology builder for `mechanism: {kind: chain, chain: NAME|ID, ground: INT}`."""
    return topology(mechanism.chain, mechanism.ground)


def chain_of(top: model.Topology) -> ch.Chain | None:
    """The atlas chain of any Topology (fourbar, platform, chain), or None."""
    idx = {name: k for k, name in enumerate(top.links)}
    edges = [(idx[j.links[0]], idx[j.links[1]]) for j in top.joints]
    if top.mobility < 1 or len(set(map(lambda e: tuple(sorted(e)), edges))) != len(edges):
        return None
    return identify(len(top.links), top.mobility, edges)
