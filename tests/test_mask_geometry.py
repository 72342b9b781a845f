"""The drawn beams, judged on the written polygons: one body, fillets at the roots, and the filleted
beam's bending compliance and centre of elastic weights still those of the nominal arc."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from memsyn_cli.hinges import geometry
from memsyn_cli.spec.design import DesignSpec


@pytest.fixture(scope="module")
def design():
    from tests.conftest import design

    return design("specs/fourbar_function.yaml")


def _silicon(d):
    return shapely.union_all([Polygon(p.exterior, p.holes) for name in ("device", "anchor")
                              for p in d.layout.layers[name].polygons])


def test_one_body(design):
    assert isinstance(_silicon(design), Polygon)


def _elastic(silicon, h, fillet, samples=3000, cap=20.0):
    """∫ ds / h(s)³ and the centroid of ds / h³ along the nominal arc plus the pad set-backs, h the
    radial chord of the merged silicon through the centreline (capped at cap × w: the pads)."""
    O, R, w = np.asarray(h.beam.center_um), h.beam.radius_um, h.beam.width_um
    a0, sw = math.radians(h.beam.start_deg), math.radians(h.beam.sweep_deg)
    extra = (geometry.fillet_shortening(fillet, w) + 1e-9) / R  # to the pad faces
    t = np.linspace(a0 - math.copysign(extra, sw), a0 + sw + math.copysign(extra, sw), samples)
    inv, pts = [], []
    for th in t:
        e = np.array([math.cos(th), math.sin(th)])
        c = O + R * e
        seg = silicon.intersection(LineString([O + (R - cap * w) * e, O + (R + cap * w) * e]))
        part = next(g for g in getattr(seg, "geoms", [seg]) if g.distance(shapely.Point(c)) < 1e-9)
        inv.append(1 / part.length ** 3)
        pts.append(c)
    inv, pts = np.asarray(inv), np.asarray(pts)
    ds = R * abs(t[1] - t[0])
    wts = np.full(samples, ds)
    wts[0] = wts[-1] = ds / 2
    comp = np.sum(wts * inv)
    return comp, (pts * (wts * inv)[:, None]).sum(0) / comp


def test_filleted_beam_keeps_the_arc_compliance_and_centre(design):
    """Independent of the set-back formula: the compliance ∫ds/h³ measured on the polygons (fillets
    and the pad set-back included) is the nominal arc's L/w³, and the centroid of ds/h³ is on the joint."""
    from memsyn_cli.layout.build import radii

    from memsyn_cli.layout import etch

    spec = DesignSpec.model_validate(design.spec)
    silicon = etch.etched(_silicon(design), spec.process.edge_bias_um)  # the mask as etched: the designed device
    fillet = radii(spec.process.trench_um, spec.process.min_line_um, spec.layout.arc_tolerance_um)[2]
    for h in design.hinges:
        comp, centre = _elastic(silicon, h, fillet)
        nominal = h.beam.radius_um * math.radians(abs(h.beam.sweep_deg)) / h.beam.width_um ** 3
        assert comp == pytest.approx(nominal, rel=5e-3), h.joint
        assert math.dist(centre, h.joint_xy_um) < 0.1, h.joint


def test_fillet_shortening_closed_form_limits():
    # no fillet, nothing lost; a fillet never takes more than its radius
    assert geometry.fillet_shortening(0.0, 3.0) == 0.0
    for r in (0.5, 1.5, 3.0, 7.0):
        assert 0 < geometry.fillet_shortening(r, 3.0) < r


def _fine_ring(n: int, r_out: float, r_in: float) -> np.ndarray:
    """A fine circle whose vertices alternate between two radii, so that no vertex can go (the layout's
    1.5 nm tidy keeps every one: the vertex count is the one drawn)."""
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    r = np.where(np.arange(n) % 2, r_in, r_out)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def test_a_large_polygon_is_kept_whole_and_only_the_writers_split_it(tmp_path):
    """One splitter (issue 21): a 9000-vertex body with a hole (8000 outside, 1000 round the hole: 9002 as
    one keyhole) stays one polygon in the layout model (design.json), the DRC judges the boundaries the
    writers make of it, and mask.gds written and read back is the same silicon, every boundary at most
    4000 vertices."""
    import gdstk

    from memsyn_cli.export import gds
    from memsyn_cli.layout import drc
    from memsyn_cli.layout.build import written
    from memsyn_cli.layout.model import LayerData, Layout

    body = Polygon(_fine_ring(8000, 500.0, 490.0), [_fine_ring(1000, 100.0, 95.0)])
    pieces = written(body, "link:x")
    assert len(pieces) == 1 and (len(pieces[0].exterior), [len(h) for h in pieces[0].holes]) == (8000, [1000])
    drawn = Polygon(pieces[0].exterior, pieces[0].holes)
    assert drawn.symmetric_difference(body).area < 0.5e-3 * body.length  # the 1 nm snapping only
    layout = Layout(layers={"device": LayerData(layer=1, polygons=pieces)})
    rules = drc.Rules(min_line_um=2.0, min_trench_um=4.0, grace_um=1e-3, depth_um=20.0, max_aspect=10.0,
                      min_area_um2=1.0, min_hole_um2=1.0)
    judged = lambda layers, **kw: [v for v in drc.check(layers, rules, None, **kw).violations if v.rule == "vertices"]  # noqa: E731
    assert not judged(drc.layers_of_layout(layout), written=True)  # as the writers write it
    (whole,) = judged(drc.layers_of_layout(layout))  # as one boundary it would be too long
    assert whole.value == 9002
    gds.write(layout, "big", tmp_path / "big.gds")
    (cell,) = gdstk.read_gds(str(tmp_path / "big.gds")).top_level()
    assert len(cell.polygons) >= 3 and max(len(p.points) for p in cell.polygons) <= 4000
    back = drc.layers_of_gds(tmp_path / "big.gds", {"device": (1, 0)})
    assert not judged(back)  # the file's own boundaries
    silicon = shapely.union_all([Polygon(e, h) for e, h, _ in back["device"]])
    assert isinstance(silicon, Polygon) and len(silicon.interiors) == 1
    assert silicon.symmetric_difference(drawn).area < 1e-9 and silicon.area == pytest.approx(drawn.area, rel=1e-12)
