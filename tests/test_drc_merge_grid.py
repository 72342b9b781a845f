"""The fab's merge on its grid. Where a beam's edge leaves the root fillet it is tangent to, two polygons written
each on its own (the link's body, the beam reaching into its pad) can cross a fraction of a nanometre off the
outline; a DRC engine in integer units (KLayout) rounds that crossing to its grid, and the 1-2 nm edge it makes
points 10-30° off the outline, so its notch check pairs it with the fillet's own arc across less than the minimum
trench: function_log10's leaf hinges read 9.08 µm across a fillet 14.07 µm wide, with no slot in the silicon.
memsyn's DRC must see what the fab's sees (`drc.on_grid`), and the mask writer must not make it
(`build.written_parts`). The slot the crops suggested, a real one beside a rounded relief, is a notch to both."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Point, Polygon, box

from memsyn_cli.layout import build, drc, etch

# function_log10's mask rules (RIE, 50 µm: 9.4 µm trench on the mask, 3 µm line)
MASK = drc.Rules(min_line_um=3.0, min_trench_um=9.4, grace_um=0.011, depth_um=50.0, max_aspect=5.0,
                 min_area_um2=8.934, min_hole_um2=88.15, aspect_relief_um=0.6)
FILLET_UM = 7.035  # its root fillets on the mask (7.437 µm drawn, less the 0.4 µm bias)
U = np.array([2.0, 1.0]) / math.sqrt(5.0)  # the beam's edge runs along (2, 1): grid points lie on it
N = np.array([U[1], -U[0]])  # the trench side of that edge
OUT, IN = (90, 42), (90, 43)  # nm: the beam polygon's vertex 0.1 µm past T, just outside / inside the fillet's chord


def layers(*polys):
    return {"device": [(np.asarray(p.exterior.coords)[:-1], [np.asarray(r.coords)[:-1] for r in p.interiors], "")
                       for p in map(shapely.geometry.polygon.orient, polys)]}


def memsyn_notches(polys, rules=MASK) -> list[float]:
    return [v.value for v in drc.check(layers(*polys), rules, None).violations if v.rule == "notch"]


def klayout_notches(polys, tmp_path, rules=MASK) -> list | None:
    """KLayout's notch findings, as `memsyn verify` asks for them (verify.klayout_rules on a GDS); None without
    KLayout (the optional `verify` extra)."""
    try:
        import klayout.db  # noqa: F401
    except ImportError:
        return None
    import gdstk

    from memsyn_cli.commands import verify

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    cell = lib.new_cell("TOP")
    for p in polys:
        cell.add(gdstk.Polygon(np.asarray(p.exterior.coords)[:-1], layer=1, datatype=0))
    gds = tmp_path / "t.gds"
    lib.write_gds(str(gds))
    return verify.klayout_rules(gds, {"device": (1, 0)}, rules, silicon=("device",), warn=False)["notch"]


def root(v_nm) -> tuple[Polygon, Polygon]:
    """A link's body with a beam's root fillet (FILLET_UM, chords of 3°, tangent to the beam's edge at T = (0, 0)
    and to the pad face 90° on), and the beam as a second polygon overlapping it: it shares the edge up to T, then
    runs to `v_nm` and on into the pad 2 nm off the edge's line, as a piece cut from the whole leaves the outline
    (etch.compensate_layout before build.written_parts). On the 1 nm grid."""
    r = FILLET_UM * 1e3
    th = np.radians(np.arange(0.0, 91.0, 3.0))
    arc = np.round(r * N - r * np.cos(th)[:, None] * N + r * np.sin(th)[:, None] * U)
    back, face = np.array([-12000.0, -6000.0]), arc[-1]  # 13.4 µm back along the edge; the fillet's end on the face
    body = [back, *arc, np.round(face + 1e3 * N), np.round(face + 1e3 * N + 15e3 * U), np.round((r + 15e3) * U - 15e3 * N),
            np.round(back - 15e3 * N)]
    pad = np.round(10e3 * U + 2 * N)
    beam = [back, (0.0, 0.0), v_nm, pad, np.round(pad - 4e3 * N), np.round(back - 4e3 * N)]
    return Polygon(np.asarray(body) / 1e3), Polygon(np.asarray(beam) / 1e3)


def chord_side_nm(v_nm) -> float:
    """How far `v_nm` lies on the silicon side of the fillet's first chord (nm; < 0: in the trench)."""
    q = np.asarray(root(v_nm)[0].exterior.coords)[2] * 1e3  # the first vertex past T
    d = q / np.hypot(*q)
    return float(d[0] * v_nm[1] - d[1] * v_nm[0])


def test_the_root_has_no_slot_only_a_fillet_wider_than_the_trench():
    """The premise, measured: the trench at the root is the fillet's, a disc of the minimum trench clears all of
    it (nothing but chord slivers of a nm left), and the beam polygon's vertex sits a hair outside the chord."""
    body, beam = root(OUT)
    si = shapely.union_all([body, beam])
    assert -0.1 < chord_side_nm(OUT) < 0 < chord_side_nm(IN)
    trench = box(-20, -30, 30, 20).difference(si)
    cleared = trench.buffer(-MASK.min_trench_um / 2, quad_segs=256).buffer(MASK.min_trench_um / 2, quad_segs=256)
    left = trench.difference(cleared).intersection(Point(2, -3).buffer(8))
    assert max((shapely.maximum_inscribed_circle(g, 1e-4).length for g in shapely.get_parts(left)), default=0) < 0.005


def test_the_merge_crossing_rounded_to_the_grid_is_a_notch_to_both_engines(tmp_path):
    """The function_log10 case: memsyn's merge in floating point kept the crossing where it is (its 1.6 nm edge
    along the beam) and found nothing; on the grid, as KLayout has it, the edge points 27° and both find the notch
    (the same distances to the µm's thousandth)."""
    polys = root(OUT)
    ours = memsyn_notches(polys)
    assert ours and min(ours) == pytest.approx(8.187, abs=2e-3)  # clustered: the worst of the neighbourhood
    assert klayout_notches(polys, tmp_path) != []


def test_the_same_beam_leaving_inside_the_fillet_passes(tmp_path):
    polys = root(IN)
    assert memsyn_notches(polys) == []
    assert klayout_notches(polys, tmp_path) in ([], None)


def _made_by_merge(polys) -> tuple[int, int | None]:
    """Vertices of the merged polygons that no polygon has: (memsyn's union, KLayout's merge or None)."""
    written = {(round(x * 1e3), round(y * 1e3)) for p in polys for x, y in p.exterior.coords}
    ours = {(round(x * 1e3), round(y * 1e3)) for x, y in shapely.get_coordinates(shapely.union_all(polys))}
    try:
        import klayout.db as kdb
    except ImportError:
        return len(ours - written), None
    reg = kdb.Region()
    for p in polys:
        reg.insert(kdb.Polygon([kdb.Point(round(x * 1e3), round(y * 1e3)) for x, y in p.exterior.coords[:-1]]))
    theirs = {(q.x, q.y) for p in reg.merged(True, 0).each() for q in p.each_point_hull()}
    return len(ours - written), len(theirs - written)


def test_written_as_parts_of_one_whole_the_merge_makes_no_vertex(tmp_path):
    """build.written_parts (as etch.compensate_layout calls it): the two polygons cut from their union, grown by
    the bias, written once, so that their merge, memsyn's or KLayout's, is that union as written and nothing else:
    no vertex of its own (the root turned through 90° in 2.5° steps, with no bias and with 0.4 µm), no notch.
    With each piece's vertices rounded to the nearest grid point instead: 39 vertices of memsyn's union, and 57
    of the 74 unions not the whole as written."""
    made = []
    for angle in np.arange(0.0, 90.1, 2.5):
        for bias in (0.0, 0.4):
            body, beam = (shapely.set_precision(shapely.affinity.rotate(g, angle, origin=(0, 0)), drc.GRID_UM)
                          for g in root(OUT))
            region = etch._grown(shapely.union_all([body, beam]), bias)
            recs = build.written_parts(region, [(etch._grown(g, bias + etch.HAIR_UM), t)
                                                for g, t in ((body, "link:a"), (beam, "beam:A"))])
            polys = [Polygon(r.exterior, r.holes) for r in recs]
            assert [r.tag for r in recs] == ["link:a", "beam:A"] and all(p.is_valid for p in polys)
            assert shapely.union_all(polys).symmetric_difference(build.tidy(region)).area < 1e-9
            made += [(angle, bias, n) for n in _made_by_merge(polys) if n]
            if angle == 0 and bias == 0:
                assert memsyn_notches(polys) == [] and klayout_notches(polys, tmp_path) in ([], None)
    assert made == []


def slot_beside_relief(width: float, relief_um: float = 7.5) -> Polygon:
    """A leaf (4 µm wide) entering its link's body, a lip of the body below it `width` away, and the slot between
    them ending in a rounded relief cut in the body: a disc of `relief_um` through the slot's two corners at the
    body's face."""
    link = box(0, -40, 60, 40)
    leaf, lip = box(-60, 0, 1, 4), box(-20, -40, 1, -width)
    relief = Point(math.sqrt(relief_um ** 2 - width ** 2 / 4), -width / 2).buffer(relief_um, quad_segs=64)
    return shapely.set_precision(shapely.union_all([link, leaf, lip]).difference(relief), drc.GRID_UM)  # as written


@pytest.mark.parametrize("width, flagged", [(9.3, True), (9.5, False)])
def test_a_slot_beside_a_rounded_relief_is_a_notch_below_the_trench(width, flagged, tmp_path):
    """What the crops of the mask seemed to show: a true slot between a leaf's edge and the relief beside its root.
    memsyn's notch rule finds it under the 9.4 µm trench (its width, measured) and passes it just wider; so does
    KLayout."""
    p = slot_beside_relief(width)
    assert p.is_valid and isinstance(p, Polygon)
    ours = memsyn_notches([p])
    assert bool(ours) == flagged and (not flagged or min(ours) == pytest.approx(width, abs=2e-3))
    theirs = klayout_notches([p], tmp_path)
    assert theirs is None or bool(theirs) == flagged
