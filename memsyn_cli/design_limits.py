"""What limits a design the loop could not make pass, and what the user could change: the words of the failed
`design-loop` check (memsyn_cli.design_loop). Pure functions of the linkage, the judged candidate (its checks,
hinges and validation) and the spec."""

from __future__ import annotations

import math

import numpy as np

from memsyn_cli.prb import PrbLinkage


DEAD_POINT_DEG = 20.0  # links at a moving joint this close to collinear: the device stretches its hinges there


def collinearity_deg(prb: PrbLinkage) -> tuple[float, str]:
    """How close the links at a joint come to lying in line over the motion (0: a dead point), and where."""
    worst, where = 90.0, ""
    for j, joint in prb.joints.items():
        la, lb = joint.links
        if prb.links[la].ground or prb.links[lb].ground:
            continue
        for conf in prb.configurations + prb.motion:
            J = np.asarray(conf[j])
            vs = []
            for link in (la, lb):
                other = next((n for n in prb.nodes(link) if n != j and n in conf), None)
                if other is not None:
                    vs.append(np.asarray(conf[other]) - J)
            if len(vs) == 2 and all(np.hypot(*v) > 0 for v in vs):
                c = abs(float(vs[0] @ vs[1])) / (np.hypot(*vs[0]) * np.hypot(*vs[1]))
                a = math.degrees(math.acos(min(1.0, c)))
                if a < worst:
                    worst, where = a, j
    return worst, where


def limit(prb: PrbLinkage, j, material) -> str:
    """What limits a validated candidate that misses its budget, in words: strain, a closing gap
    (translational compliance), a dead point, or the hinges' compliance at large; with the joint that the
    joint forces pull apart most (how far, its hinge's radius) and the linkage's worst transmission; a mask the
    DRC refuses (memsyn_cli.layout.mask), with its first violation."""
    v, failed = j.validation, {c.name for c in j.checks if not c.passed}
    a, where = collinearity_deg(prb)
    out = []
    refused = j.mask.failed if j.mask is not None else []
    if refused:
        out.append(f"the mask written for it fails {refused[0].name}: {refused[0].detail.split('; ')[0]}")
    if "validation-converged" in failed:
        out.append("the device stops following its linkage inside the range (a snap or a locked joint)")
    if "validation-strain" in failed:
        hv = max(v.hinges, key=lambda h: h.peak_strain)
        out.append(f"strain: {hv.peak_strain:.3%} at joint {hv.joint} under the joint forces (limit "
                   f"{material.strain_limit:.2%}), after re-sizing the beams")
    if "validation-contact" in failed:
        c = v.contact
        out.append("translational compliance: the hinges translate under the joint forces until "
                   + ("a pin meets its socket" + (f" (joint {c.joint})" if c else "") if c is None or "–" not in c.joint
                      else f"bodies {c.joint} meet"))
    if "validation-target" in failed:
        if a < DEAD_POINT_DEG:
            out.append(f"a dead point: the links at joint {where} come within {a:.1f}° of collinear in the motion, "
                       "where the device stretches its hinges instead of following the linkage")
        else:
            out.append("translational compliance: the device departs from its linkage by "
                       f"{getattr(v, 'function_error_deg_max', None) or 0:.3g}° as its hinges translate under the "
                       "joint forces")
    if v.hinges:
        hv = max(v.hinges, key=lambda h: h.joint_separation_um_max)
        h = next((h for h in j.hinges if h.joint == hv.joint), None)
        radius = ("" if h is None else f" (its multi-beam hinge's leaves {h.size_um:.0f} µm)" if h.type == "multi-beam"
                  else f" (its hinge arc R {h.beam.radius_um:.0f} µm, gap {h.gap_um:.1f} µm)")
        out.append(f"joint {hv.joint} drifts most: its pin moves {hv.joint_separation_um_max:.2f} µm off its socket's "
                   f"centre{radius}; the links at joint {where} come within {a:.1f}° of collinear "
                   f"(the transmission angle there falls to {a:.1f}°)")
    return "; ".join(out) or ", ".join(j.failed())


def advice(spec, j) -> str:
    """What the user could change, for a validated design that misses its budget (each names its spec key)."""
    out = []
    fs = getattr(spec.synthesis, "function", None)
    if fs is not None and not fs.searched:
        out.append("leave the start angles free (synthesis.function.phi_span_deg/psi_span_deg without the "
                   "start), so that the search may choose a linkage further from its dead points")
    if spec.process.min_trench_um is None and spec.process.trench_um > spec.process.min_line_um:
        out.append(f"a shallower etch or DRIE (process: the trench {spec.process.trench_um:g} µm sets the pins, "
                   "clearances and so the hinge radius; a smaller arc keeps its centre better)")
    if spec.design.max_die_um is not None:
        out.append("a larger design.max_die_um (a larger device has smaller joint forces)")
    elif spec.layout.scale != "auto":
        out.append("layout.scale: auto (a larger device has smaller joint forces)")
    budget = getattr(j.validation, "budget", {}) or {}
    if budget:
        out.append("a looser budget (" + ", ".join(f"{k} {v:g}" for k, v in budget.items()) + ")")
    hs = spec.hinges
    if hs.type == "arc":
        out.append("hinges that keep their centre (hinges.type: auto or multi-beam, or per joint hinges.joint_types)")
    failed = {c.name for c in j.checks if not c.passed}
    if "validation-contact" in failed and hs.contact == "forbidden":
        out.append("let the pins bear on their sockets (hinges.contact: bearing), as the seed's conjugate profiles do")
    return "; ".join(out)
