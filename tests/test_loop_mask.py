"""The design loop judges each candidate's final mask (issue 18): the layout that would be written (framed as
memsyn_cli.layout.mask writes it) goes through memsyn's DRC inside the loop, and a mask the DRC refuses is not
the candidate's pass, so the loop goes on to its next hinge variant.

Independent values: the violation is one the test puts on the drawing (a 1 µm sliver on the silicon's right-most
point, against the process's 3 µm minimum line: where it is and why it fails are known without the loop); the
chosen mask is built again here from its drawing (build.to_layout, frame.complete) and judged by
drc.check_layout directly.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import shapely
import yaml
from shapely.geometry import LineString, Point, Polygon
from shapely.geometry.polygon import orient

from memsyn_cli import kinematics, pipeline
from memsyn_cli.layout import build, drc, frame
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph

ROOT = Path(__file__).parents[1]


def _spec() -> DesignSpec:
    """fourbar_function held at 1.5x, where both arc sweeps fit; without the validation, so every device that
    is drawn goes to its final drawing and mask (this test is the mask's, not the motion's)."""
    raw = yaml.safe_load((ROOT / "specs" / "fourbar_function.yaml").read_text())
    raw["layout"] = {"scale": 1.5}
    raw["validation"] = {"enabled": False}
    return DesignSpec.model_validate(raw)


def _sliver(drawn: build.Drawn) -> tuple[build.Drawn, Polygon]:
    """The drawing with a 1 µm × 22 µm sliver grown from a link's edge along its outward normal (at the point of
    the links' outlines, sampled every 10 µm, where the sliver comes furthest from every other body and beam),
    and the sliver."""
    best = (-1.0, "", Polygon())
    for name, body in drawn.bodies.items():
        ring = orient(body, 1.0).exterior  # counter-clockwise: the outward normal of a step (dx, dy) is (dy, -dx)
        rest = shapely.union_all([g for n, g in drawn.bodies.items() if n != name] + list(drawn.beams.values()))
        for t in np.arange(0.0, ring.length, 10.0):
            p, q = (np.asarray(ring.interpolate(v).coords[0]) for v in (t, t + 0.5))
            (dx, dy) = (q - p) / np.linalg.norm(q - p)
            u = np.array([dy, -dx])
            sliver = LineString([p - 2 * u, p + 20 * u]).buffer(0.5, cap_style="flat")
            if rest.distance(sliver) > best[0] and not body.contains(Point(p + 20 * u)):
                best = (rest.distance(sliver), name, sliver)
    clear, name, sliver = best
    assert clear > 20  # the sliver is narrow, and near nothing but its own body
    bodies = {**drawn.bodies, name: shapely.union(drawn.bodies[name], sliver)}
    return dataclasses.replace(drawn, bodies=bodies), sliver


def test_a_mask_the_drc_refuses_is_no_pass_and_the_next_variant_is_chosen(monkeypatch):
    """The first mask the loop builds (the 220° arcs) gets a sliver narrower than the minimum line: its round
    fails on drc-width at the sliver, and the design is the next variant's (180°), whose mask is clean."""
    spec = _spec()
    material = resolve(spec.material)
    topology = graph.build(spec.mechanism)
    kin = kinematics.candidates(topology, spec.mechanism, spec.synthesis,
                                range_margin=spec.validation.range_margin or spec.hinges.range_margin)[0]
    real, spoiled = build.to_layout, []

    def first_spoiled(prb, drawn, lspec):  # the first mask the loop builds: its drawing with the sliver
        if not spoiled:
            drawn, where = _sliver(drawn)
            spoiled.append((real(prb, drawn, lspec), where))
            return spoiled[0][0]
        return real(prb, drawn, lspec)

    monkeypatch.setattr(build, "to_layout", first_spoiled)
    out = pipeline.loop(spec, kin, material)
    monkeypatch.undo()

    # the spoiled mask, judged here: it fails the width rule, inside the sliver
    (lay, sliver), = spoiled
    tol = spec.layout.arc_tolerance_um
    bad = drc.check_layout(frame.complete(lay, spec, spec.name), spec.process, tol)
    assert any(v.rule == "width" and sliver.buffer(1.0).contains(Point(v.x, v.y)) for v in bad.violations), bad.violations

    # the loop: that round failed on the DRC, named with where; the design is another variant's
    first, last = out.rounds[0], out.rounds[-1]
    assert first.reached == "drawn" and not first.passed and "mask" in first.stop, first
    places = [tuple(map(float, m.groups())) for f in first.failed if f.startswith("drc-width[")
              for m in [re.search(r"\(([-\d.]+), ([-\d.]+)\) µm", f)]]
    # (a place to 0.1 µm, on the mask: the drawing grown by the etch bias)
    assert places and all(sliver.buffer(1.0).contains(Point(xy)) for xy in places), first.failed
    assert out.passed and last.passed and last.hinge != first.hinge and last.scale == first.scale == 1.5
    assert "sweep_deg 220" in first.hinge and "sweep_deg 180" in last.hinge

    # the chosen design's mask, built again from its drawing and judged here: clean, and the one the loop keeps
    again = frame.complete(real(kin.prb.scaled(out.scale), out.drawn, spec.layout), spec, spec.name)
    assert again.model_dump() == out.mask.layout.model_dump()
    clean = drc.check_layout(again, spec.process, tol)
    assert clean.passed, clean.violations
    assert all(c.passed for c in out.mask.checks)

