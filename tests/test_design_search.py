"""The design search (issue 18): the ranked candidate linkages drawn and validated, the best chosen by the
objective, scale the last lever (memsyn_cli.design_loop.search, pipeline.run).

Independent values: the links' crossing from shapely's own segment intersection; the die from shapely over the
written layout's polygons; the search's winner against every candidate run through the loop on its own (the
single-candidate loop, pipeline.loop), ranked here by the objective."""

from __future__ import annotations

import copy

import pytest
import shapely
from shapely.geometry import LineString, Polygon

from memsyn_cli import kinematics, pipeline
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.design import DesignSpec
from memsyn_cli.topology import graph

# y = x² on 60° swings with free start angles (the example of docs/api.md): its compactest linkages have an
# input and an output link that cross each other, so the first-ranked candidates cross
SQUARE = {"name": "square", "mechanism": {"kind": "fourbar", "ground_um": 1000},
          "synthesis": {"method": "freudenstein",
                        "function": {"expr": "x**2", "x_range": [0, 1], "phi_span_deg": 60, "psi_span_deg": 60},
                        "search": {"grid": 24, "keep": 3}},
          "process": {"etch": "drie", "depth_um": 50}, "layout": {"scale": "auto"}, "validation": {"enabled": False}}


def _spec(base=SQUARE, **over) -> DesignSpec:
    d = copy.deepcopy(base)
    for key, value in over.items():
        *path, last = key.split(".")
        node = d
        for k in path:
            node = node.setdefault(k, {})
        node[last] = value
    return DesignSpec.model_validate(d)


def _kins(spec):
    return kinematics.candidates(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)


def _crosses(prb) -> bool:
    """Whether two links sharing no joint cross, by shapely, at any configuration or sample of the motion."""
    bars = {n: l.joints for n, l in prb.links.items() if not l.virtual and len(l.joints) == 2}
    for conf in prb.configurations + prb.motion:
        seg = {n: LineString([conf[a], conf[b]]) for n, (a, b) in bars.items()}
        for a in bars:
            for b in bars:
                if a < b and not set(bars[a]) & set(bars[b]):
                    x = seg[a].intersection(seg[b])
                    if not x.is_empty and not any(x.distance(shapely.Point(conf[j])) < 1e-9 for j in bars[a]):
                        return True
    return False


def _layout_die(design) -> tuple[float, float]:
    """The etched silicon's bounding box: the written mask's, less the bias the mask is drawn out by on each edge
    (docs/etch.md; the die is the device as designed and etched)."""
    from memsyn_cli.spec.material import ProcessSpec

    polys = [Polygon(p.exterior, p.holes) for name in ("device", "anchor") for p in design.layout.layers[name].polygons]
    x0, y0, x1, y1 = shapely.union_all(polys).bounds
    b = 2 * ProcessSpec.model_validate(design.spec["process"]).edge_bias_um
    return x1 - x0 - b, y1 - y0 - b


@pytest.fixture(scope="module")
def square():
    return pipeline.run(_spec())


def test_a_crossing_first_candidate_is_dropped_without_a_round(square):
    """The first-ranked linkage crosses (shapely): no round of design_loop[] judges it, at any scale; a later one
    passes, and candidates[] says why the first lost."""
    kins = _kins(_spec())
    assert _crosses(kins[0].prb) and not _crosses(square.prb)
    assert square.passed
    first = square.candidates[0]
    assert first.rank == 1 and not first.passed and first.reached == "linkage" and "link-crossing" in first.verdict
    assert not [r for r in square.design_loop if r.candidate == 1]
    chosen = [c for c in square.candidates if c.verdict.startswith("chosen")]
    assert len(chosen) == 1 and chosen[0].rank == square.design.chosen > 1 and chosen[0].passed
    for c in square.candidates:  # every crossing candidate is dropped before it is drawn, and only those
        assert (c.reached == "linkage" and "link-crossing" in c.verdict) == _crosses(kins[c.rank - 1].prb)


def test_die_is_the_written_layouts_bounding_box(square):
    x, y = _layout_die(square)
    assert square.design.die_um == pytest.approx((x, y), abs=1e-6)
    assert square.design.objective == "area" and square.design.objective_value == pytest.approx(x * y * 1e-6, rel=1e-9)
    chosen = [c for c in square.candidates if c.rank == square.design.chosen][0]
    assert chosen.die_um == pytest.approx((x, y), abs=0.01)  # the loop's drawing is the one written (1 nm grid)


def _exhaustive(spec, objective):
    """Every candidate the search judged, run through the loop alone to its own first pass; the best by the
    objective (area: the drawn bodies' bounding box by shapely; torque: the validated input torque)."""
    material = resolve(spec.material)
    found = pipeline.search(spec, _kins(spec), material)
    judged = {c.rank for c in found.records if c.reached != "linkage"}
    kins = _kins(spec)
    best = None
    for rank in sorted(judged):
        out = pipeline.loop(spec, kins[rank - 1], material)
        if not out.passed:
            continue
        if objective == "area":
            x0, y0, x1, y1 = shapely.union_all([*out.drawn.bodies.values(), *out.drawn.beams.values()]).bounds
            value = (x1 - x0) * (y1 - y0)
        else:
            value = out.validation.input_torque_uNum_max
        if best is None or value < best[1]:
            best = (rank, value)
    return found, best


@pytest.mark.parametrize("base, over", [
    (SQUARE, {}),  # drawing only: every candidate that fits at its smallest scale
    (SQUARE, {"synthesis.function.expr": "x**1.5", "synthesis.function.psi_span_deg": 50}),
])
def test_the_search_chooses_what_an_exhaustive_run_chooses(base, over):
    spec = _spec(base, **over, **{"design.candidates": 3})
    found, best = _exhaustive(spec, "area")
    assert best is not None
    assert found.choice.chosen == best[0]
    assert found.choice.objective_value == pytest.approx(best[1] * 1e-6, rel=1e-3)


def test_a_die_ceiling_too_small_fails_naming_it():
    d = pipeline.run(_spec(**{"design.max_die_um": [500, 300]}))
    assert not d.passed and d.layout is None
    failed = " ".join(c.detail for c in d.checks if not c.passed)
    assert "design.max_die_um" in failed
    judged = [c for c in d.candidates if "dropped, never drawn" not in c.verdict]
    assert judged and all("design.max_die_um" in c.verdict for c in judged)  # never drawn beyond it


@pytest.fixture(scope="module")
def by_torque():
    # one drawn scale (5: two of the three pass there), so that each candidate is validated once or twice; x from 1
    # (at x = 0 y = x² has dy/dx = 0, a dead point the whole-range validation fails on every candidate: issue 20)
    return pipeline.run(_spec(**{"design.objective": "torque", "validation.enabled": True, "design.candidates": 3,
                                 "layout.scale": 5, "synthesis.function.x_range": [1, 2]}))


def test_objective_torque_picks_the_smallest_validated_torque(by_torque):
    d = by_torque
    ok = [c for c in d.candidates if c.passed]
    assert ok, [c.verdict for c in d.candidates]
    chosen = [c for c in d.candidates if c.rank == d.design.chosen][0]
    assert chosen.figures["input_torque_uNum_max"] == min(c.figures["input_torque_uNum_max"] for c in ok)
    assert d.validation.input_torque_uNum_max == pytest.approx(chosen.figures["input_torque_uNum_max"], rel=1e-9)
    assert d.design.objective_value == pytest.approx(d.validation.input_torque_uNum_max, rel=1e-9)


def test_the_compensation_recorded_is_the_drawn_candidates(monkeypatch):
    """issue 21: when no candidate passes (a 1e-4° budget), the compensation in design.json is the drawn design's
    own run, its scale, sweep and linkage, though several candidates ran compensation after it."""
    from memsyn_cli.kinematics import compensate

    monkeypatch.setattr(compensate, "MAX_ITERATIONS", 1)  # one compensated validation per run
    d = pipeline.run(_spec(**{"validation.enabled": True, "design.candidates": 2, "layout.scale": 5,
                              "synthesis.function.x_range": [1, 2], "synthesis.max_structural_error_deg": 1e-4}))
    assert not d.passed
    ran = {r.candidate for r in d.design_loop if r.changed.startswith("compensation") or "compensation" in r.changed}
    assert len(ran) == 2  # both candidates compensated: a record taken from the last run could be the other's
    c = d.compensation
    arcs = {abs(h.beam.sweep_deg) for h in d.hinges if h.type == "arc"}  # a mixed variant has leaves too
    assert c is not None and c.scale == d.scale and arcs <= {c.sweep_deg}  # (multi-beam only: no arc to compare)
    drawn = {n: l.length_um for n, l in d.drawn_prb.links.items()}
    if c.applied:
        assert c.lengths_um == drawn
    else:
        assert drawn == {n: l.length_um for n, l in _kins(d.design_spec())[d.design.chosen - 1].prb.links.items()}
    chosen = [k for k in _kins(d.design_spec()) if k.report["candidate"]["rank"] == d.design.chosen][0]
    assert d.kinematics["candidate"] == chosen.report["candidate"]  # the kinematics block is the drawn linkage's


def test_design_json_round_trips_the_search(square):
    from memsyn_cli.design import Design

    back = Design.from_json(square.to_json())
    assert back.candidates == square.candidates and back.design == square.design


def test_search_picture_shows_what_its_legend_lists(by_torque, square):
    from memsyn_cli.export import search_plot
    from tests.pictures import check_figure

    assert search_plot.drawable(by_torque) and not search_plot.drawable(square)  # square: validation off
    assert check_figure(search_plot.draw(by_torque), "search.png") == []
    passing = [(c.die_um[0] * c.die_um[1], c.figures["target_error_deg_max"]) for c in by_torque.candidates if c.passed]
    front = search_plot.pareto(passing)  # independent: no passing point is both smaller and more accurate
    assert all(not any(a <= passing[i][0] and b <= passing[i][1] and (a, b) != passing[i] for a, b in passing)
               for i in front)


def test_every_hinge_type_the_substitution_knows_is_a_variant(monkeypatch):
    """The hinge variants are spec updates: today the arc's sweeps; a type added to substitute.HINGE_TYPES (issue
    19) joins the search with no edit of the loop, and hinges.type limits it."""
    from memsyn_cli.design_loop import variants
    from memsyn_cli.hinges import substitute
    from memsyn_cli.spec.hinge_design import HingeDesignSpec

    monkeypatch.setattr(substitute, "HINGE_TYPES", ("arc",))
    assert variants(HingeDesignSpec()) == [(("sweep_deg", 220.0),), (("sweep_deg", 180.0),)]
    assert variants(HingeDesignSpec(sweep_deg=200)) == [(("sweep_deg", 200.0),)]
    monkeypatch.setattr(substitute, "HINGE_TYPES", ("arc", "multi-beam"))
    assert [dict(v).get("type") for v in variants(HingeDesignSpec())] == ["arc", "arc", "multi-beam"]
    assert variants(HingeDesignSpec(type="multi-beam")) == [(("type", "multi-beam"),)]
    assert [dict(v).get("type") for v in variants(HingeDesignSpec(type="arc"))] == [None, None]


def test_the_failure_advice_names_the_hinge_keys_that_apply():
    """A device whose pin meets its socket, drawn with arcs: the advice names hinges.type and hinges.contact;
    with both already chosen it names neither (design_limits.advice)."""
    from pathlib import Path
    from types import SimpleNamespace

    import yaml

    from memsyn_cli import api
    from memsyn_cli.checks import check
    from memsyn_cli.design_limits import advice

    data = yaml.safe_load((Path(__file__).parents[1] / "specs" / "fourbar_function.yaml").read_text())
    j = SimpleNamespace(checks=[check("validation-contact", False, "closes")], validation=SimpleNamespace(budget={}))
    arc = api.spec_from_dict({**data, "hinges": {"type": "arc"}})
    text = advice(arc, j)
    assert "hinges.type: auto or multi-beam" in text and "hinges.contact: bearing" in text
    chosen = api.spec_from_dict({**data, "hinges": {"type": "auto", "contact": "bearing"}})
    text = advice(chosen, j)
    assert "hinges.type" not in text and "hinges.contact" not in text


def test_a_jump_stopped_by_the_die_ceiling_judges_the_scales_it_skipped():
    """specs/function_log10.yaml (design.max_die_um 2.6 mm): a candidate whose validated miss makes it jump to a scale
    where its die exceeds the ceiling is judged at the standard scales it skipped, largest first, until one passes
    (read off the example's own record, design_loop[]: linkage #6 jumped from 2.5 to 6, over the ceiling there, and
    passes at 5, the design chosen, 2491 × 1414 µm)."""
    from memsyn_cli import scale as scales
    from tests.conftest import ROOT, design

    d = design(ROOT / "specs" / "function_log10.yaml")
    assert d.passed
    ceiling = d.spec["design"]["max_die_um"]
    assert d.design.die_um[0] <= ceiling[0] and d.design.die_um[1] <= ceiling[1]
    capped = 0
    for rank in {r.candidate for r in d.design_loop}:
        mine = [r for r in d.design_loop if r.candidate == rank]
        for k, r in enumerate(mine):
            if "design-max-die" not in r.failed:
                continue
            missed = [q.scale for q in mine[:k] if q.reached == "validated" and q.scale < r.scale]
            if not missed:
                continue
            skipped = [s for s in scales.SCALES if max(missed) < s < r.scale]
            judged = {q.scale for q in mine[k + 1:]}
            passed_at = [q.scale for q in mine[k + 1:] if q.passed]
            want = [s for s in skipped if not passed_at or s >= max(passed_at)]  # largest first, until one passes
            assert set(want) <= judged, (rank, r.scale, skipped, sorted(judged))
            capped += 1
    assert capped  # the case happens on this example
    chosen = [c for c in d.candidates if c.rank == d.design.chosen][0]
    assert chosen.scale < max(r.scale for r in d.design_loop if r.candidate == chosen.rank)
