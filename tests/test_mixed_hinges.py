"""Per-joint hinge types in the design search (issue 19 item 3, issue 18 item 3): the mixed variant puts a
multi-beam hinge where a joint turns little and arcs elsewhere (design_loop.variants, design_loop.mixed); it is
drawn and validated like every other variant, and the type drawn at each joint is recorded (hinges[].type,
candidates[].joint_types)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from memsyn_cli import api, design_loop, kinematics
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.topology import graph

SPECS = Path(__file__).parents[1] / "specs"


@pytest.fixture(scope="module")
def log10():
    spec = api.load_spec(SPECS / "function_log10.yaml")
    kin = kinematics.candidates(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)[0]
    return spec, kin, resolve(spec.material)


def _turns(prb) -> dict[str, float]:
    """Each joint's largest relative rotation over the whole motion (prb.motion: the spec's x range, issue 20) from
    the drawn configuration, from the joints' positions alone (each link's direction by atan2), independent of
    the PRB's own range bookkeeping."""
    def angle(link, conf):
        a, b = prb.links[link].joints[:2]
        return math.atan2(conf[b][1] - conf[a][1], conf[b][0] - conf[a][0])

    ref = prb.configurations[prb.reference]
    out = {}
    for j, pj in prb.joints.items():
        la, lb = pj.links
        rel = [angle(lb, c) - angle(la, c) - (angle(lb, ref) - angle(la, ref)) for c in prb.motion]
        out[j] = max(abs(math.degrees((r + math.pi) % (2 * math.pi) - math.pi)) for r in rel)
    return out


def test_the_mixed_variant_puts_leaves_where_the_joint_turns_little(log10):
    """function_log10: its ground joints turn as the spec's φ and ψ over the whole x range [1, 10] (closed form:
    D by Δφ·(x − 5.5)/9, M by Δψ·(log10 x − log10 5.5), about the middle precision point x = 5.5, Δφ and Δψ the
    spec's spans); the mixed variant is multi-beam at the joints that turn ≤ 20° and an arc at those that turn
    more (a joint within 1e-6° of 20° may be either: D turns exactly Δφ/2 = 20°), and it comes last (it only adds
    to the search)."""
    spec, kin, _ = log10
    f = spec.synthesis.function
    d_turn = f.phi_span_deg * 4.5 / 9
    m_turn = f.psi_span_deg * max(1 - math.log10(5.5), math.log10(5.5))
    turns = _turns(kin.prb)
    assert turns["D"] == pytest.approx(d_turn, abs=1e-6)  # the input follows the x range exactly
    # the output follows log10 to the linkage's structural error (its largest at the range's ends, x = 1 here)
    assert abs(turns["M"] - m_turn) < 1.5 * kin.report["structural_error_deg_max"]
    for j, t in turns.items():  # and the PRB's range bookkeeping is the motion's
        assert max(map(abs, kin.prb.joints[j].range_deg)) == pytest.approx(t, abs=1e-6)
    T = design_loop.MIXED_MAX_ROTATION_DEG
    got = dict(design_loop.mixed(spec.hinges, kin.prb))
    for j, t in turns.items():
        if abs(t - T) > 1e-6:
            assert got.get(j, "arc") == ("multi-beam" if t < T else "arc"), (j, t, got)
    want = tuple(sorted(got.items()))
    assert 0 < sum(t == "multi-beam" for _, t in want) < len(turns), turns  # a real mix on this linkage
    vs = design_loop.variants(spec.hinges, kin.prb)
    kinds = ["mixed" if "joint_types" in dict(v) else dict(v).get("type") for v in vs]
    assert kinds == ["arc", "arc", "multi-beam", "mixed"]
    assert design_loop.variants(spec.hinges) == [v for v in vs if "joint_types" not in dict(v)]  # no linkage: no mix
    # the spec's own choices stand: a joint it names keeps its type, and a fixed type leaves nothing to mix
    named = spec.hinges.model_copy(update={"joint_types": {"D": "arc"}})
    assert dict(design_loop.mixed(named, kin.prb))["D"] == "arc"
    fixed = spec.hinges.model_copy(update={"type": "arc"})
    assert all("joint_types" not in dict(v) for v in design_loop.variants(fixed, kin.prb))


def test_the_mixed_device_is_drawn_validated_and_recorded_per_joint(log10):
    """The mixed variant of the example's design (linkage #6, the first its screen keeps) drawn at 5×, the scale it
    passes at: each joint's hinge of its type (leaves where the joint turns at most 20°: a second beam each; an
    arc elsewhere), every elastic centre on its joint, one body per link; validated, its joints keep their centre
    better than the all-arc device's at the same scale (the leaves are stiff along their lines: smaller target
    error); the candidate's record names the type at each joint and survives design.json's round trip."""
    spec, _, material = log10
    kin = next(k for k in kinematics.candidates(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)
               if k.report["candidate"]["rank"] == 6)
    cands = design_loop._Candidates(kin.prb, spec, material)
    variant = next(v for v in design_loop.variants(spec.hinges, kin.prb) if dict(v).get("sweep_deg") == 180.0
                   and "joint_types" in dict(v))
    types = dict(dict(variant)["joint_types"])
    assert 0 < len(types) < len(kin.prb.joints)
    j = cands.drawn(5.0, variant, design_loop._Learnt())
    assert j.passed, j.failed()
    assert {h.joint: h.type for h in j.hinges} == {n: types.get(n, "arc") for n in kin.prb.joints}
    assert {n for n in j.drawn.beams if n.endswith(".2")} == {f"{n}.2" for n in types}
    assert all(h.offset_um <= 0.1 for h in j.hinges)

    from memsyn_cli.pipeline import candidate

    cand = candidate(spec, kin, material)
    mixed = design_loop._validated(j, cand.validate(5.0, j.hinges), spec.design)
    arcs = cands.drawn(5.0, (("sweep_deg", 180.0), ("type", "arc")), design_loop._Learnt())
    arcs = design_loop._validated(arcs, cand.validate(5.0, arcs.hinges), spec.design)
    assert mixed.validation.target_error_deg_max < arcs.validation.target_error_deg_max

    run = design_loop._Run(cand, cands, [variant], [], passed=mixed)
    rec = design_loop._record(run, True, "test", spec.design)
    assert rec.joint_types == {n: types.get(n, "arc") for n in kin.prb.joints}
    assert rec.hinge == "multi-beam at " + ", ".join(sorted(types)) + ", arc elsewhere, sweep_deg 180, type arc"
    back = design_loop.CandidateRecord.model_validate_json(rec.model_dump_json())
    assert back.joint_types == rec.joint_types

    # a compensation record is the design's own only if it ran with the same variant, not merely the same sweep
    from memsyn_cli.design_records import _own
    from memsyn_cli.kinematics.compensation import Compensation

    def tried(hinge):
        return Compensation(scale=5.0, sweep_deg=180.0, hinge=hinge, iterations=1, residual_deg=[1.0],
                            target_error_deg=[1.0], correction_deg=[0.0], pairs_deg=[], lengths_um={}, K=[],
                            jacobian=[], applied=False, stop="test")

    assert _own(dataclasses.replace(mixed, compensation=tried(design_loop._label(variant)))) is not None
    assert _own(dataclasses.replace(mixed, compensation=tried("sweep_deg 180, type arc"))) is None
