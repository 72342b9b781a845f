"""The topology stage: links and revolute joints of the declared mechanism, Grübler mobility.

Grübler–Kutzbach for planar chains: F = 3 (n - 1) - 2 j1 - j2, with n links (ground
included), j1 lower pairs (revolute or prismatic) and j2 higher pairs.
"""

from __future__ import annotations

from memsyn_cli.checks import Check, check
from memsyn_cli.errors import InputError
from memsyn_cli.topology.model import JointDef, Topology, fourbar, gruebler, platform_3dof  # noqa: F401  (the stage's names)
from memsyn_cli.topology.named import build_chain


BUILDERS = {"fourbar": lambda m: fourbar(), "parallel-platform-3dof": lambda m: platform_3dof(), "chain": build_chain}


def build(mechanism) -> Topology:
    """The topology stage: declared mechanism -> graph, by mechanism kind."""
    try:
        builder = BUILDERS[mechanism.kind]
    except KeyError:
        raise InputError(f"no topology builder for mechanism kind {mechanism.kind!r}", "mechanism.kind") from None
    return builder(mechanism)


def checks(top: Topology) -> list[Check]:
    return [check("mobility", top.mobility == top.expected_mobility,
                  f"Grübler F = 3({len(top.links)}-1) - 2·{len(top.joints)} = {top.mobility}, "
                  f"expected {top.expected_mobility} for {top.kind}")]
