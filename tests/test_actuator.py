"""The actuator (issue 24): sizing against closed forms measured on the drawn polygons, the comb drawn
DRC- and net-clean on an SOI device, deliberate faults that must fail, and every example four-bar
either driven within 150 V or failing with what limits it named."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
import shapely.affinity
import yaml
from shapely.geometry import Polygon, box

from memsyn_cli import actuator, api
from memsyn_cli.actuator import electrostatics as es
from memsyn_cli.actuator import rotary_comb
from memsyn_cli.errors import InputError
from memsyn_cli.layout import drc, frame, nets
from memsyn_cli.layout.model import Layout, PolygonData
from memsyn_cli.mechanics.materials import resolve
from memsyn_cli.spec.actuator import ActuatorSpec

ROTARY = ActuatorSpec(kind="rotary-comb")


def bare(layout: Layout) -> Layout:
    """The layout as the layout stage hands it to frame.complete: device, anchor, marker, release only."""
    keep = ("device", "anchor", "marker", "release")
    return Layout(layers={k: v if k in keep else v.model_copy(update={"polygons": []}) for k, v in layout.layers.items()},
                  bbox_um=layout.bbox_um)


def attach(design, aspec=ROTARY, layout=True):
    spec = design.design_spec()
    return actuator.attach(aspec, spec, resolve(spec.material), design.drawn_prb.scaled(design.scale), design.hinges,
                           design.validation, bare(design.layout) if layout else None)


@pytest.fixture(scope="module")
def soi():
    """The four-bar function generator on SOI (25 µm device layer, 30 µm links: the variant
    tests/test_mask_release.py releases), with its rotary comb drawn and the mask completed as the
    pipeline does."""
    raw = yaml.safe_load(open("specs/fourbar_function.yaml"))
    raw.update(name="ff-soi", process={"etch": "soi", "depth_um": 25})
    raw.setdefault("layout", {})["link_width_um"] = 30
    from tests.conftest import design

    d = design(raw)  # one build per session, shared with tests/test_mask_release.py
    assert d.passed, [c for c in d.checks if not c.passed]
    out = attach(d)
    full = frame.complete(out.layout, d.design_spec(), d.name)
    return d, out, full


def _tagged(layout, tag):
    return shapely.union_all([Polygon(p.exterior, p.holes) for p in layout.layers["device"].polygons if p.tag == tag])


# ------------------------------------------------------------------------------ closed forms

def test_arc_capacitance_is_the_parallel_plate_to_second_order():
    """ε0 t / ln(b/a) against ε0 t r / g: equal to O((g/r)²), as the series of ln says."""
    for r, g in ((100.0, 5.0), (1000.0, 5.0), (1000.0, 0.5)):
        exact = es.arc_face_dC(r - g / 2, r + g / 2, 50.0)
        plate = es.EPS0 * 50.0 * r / g
        assert abs(exact / plate - 1) == pytest.approx((g / r) ** 2 / 12, rel=1e-2)


def test_finger_stability_is_the_cantilever_on_a_negative_foundation():
    """At the stable length k L⁴/EI is the clamped-free eigenvalue 1.8751⁴, and width_for_length inverts it."""
    w, g, V, E = 3.0, 5.0, 150.0, 169e3
    L = es.stable_finger_length(w, g, V, E)
    k = 2 * es.EPS0 * 50.0 * V ** 2 / g ** 3
    EI = E * 50.0 * w ** 3 / 12
    assert k * L ** 4 / EI == pytest.approx(1.8750410 ** 4, rel=1e-12)
    assert es.width_for_length(L, g, V, E) == pytest.approx(w, rel=1e-12)


def _turned(geom, g, t):
    return shapely.affinity.rotate(geom, t, origin=tuple(g.center_um), use_radians=True)


def _mid_stroke(out):
    """Half the stroke each comb pulls over (rad, signed: the CW comb's negative)."""
    t = np.radians(out.record.input_deg)
    return (0.5 * t.min(), 0.5 * t.max())


def facing(rotor, stator, gap: float, within: float = 1.5):
    """(midpoints, lengths) of the rotor's edge within `within` × gap of the stator, in 0.1 µm pieces."""
    near = shapely.segmentize(rotor.boundary.intersection(stator.buffer(1.5 * gap)), 0.1)
    segs = [np.asarray(ls.coords) for ls in getattr(near, "geoms", [near]) if ls.length > 0]
    mids = np.concatenate([(s[1:] + s[:-1]) / 2 for s in segs])
    ds = np.concatenate([np.hypot(*np.diff(s, axis=0).T) for s in segs])
    on = shapely.distance(shapely.points(mids), stator.boundary) < within * gap
    return mids[on], ds[on]


def capacitance(rotor, stator, depth: float, gap: float, within: float = 1.2, shift=(0.0, 0.0), pieces=None) -> float:
    """C = ε0 t ∫ ds / gap(s) (pF) over the rotor's edge where it faces the stator within `within` × the
    nominal gap, each gap measured to the stator's boundary on the polygons; `pieces` (from `facing`) moved
    by `shift` keeps the same pieces of edge (a sideways shift: no piece comes or goes)."""
    mids, ds = pieces if pieces is not None else facing(rotor, stator, gap, within)
    d = shapely.distance(shapely.points(mids + np.asarray(shift)), stator.boundary)
    return es.EPS0 * depth * float(np.sum(ds / d))


def test_rotary_torque_on_the_drawn_comb_is_its_closed_form(soi):
    """dC/dθ measured on the written polygons (C = ε0 t ∫ ds/gap over the rotor's edge facing a stator, the
    rotor turned ±δ about the pivot) against the sizing's exact-arc gain ½ dC/dθ = Σ ε0 t/ln(b/a) / 2 and
    the closed form Σ ε0 t r / g per face: the energy method on the drawn overlap, both combs, each pulling
    its own way, at rest and half way through its stroke."""
    d, out, full = soi
    g = out.record.geometry
    rotor = _tagged(full, "actuator:rotor")
    depth = d.design_spec().process.depth_um
    plate = 2 * sum(es.EPS0 * depth * r / g.finger_gap_um for r in g.finger_radii_um)  # Σ ε0 t (r ± w/2)/g, both faces
    assert 0.5 * plate == pytest.approx(g.torque_per_V2_uNum, rel=1e-3)
    for n, sign, t in ((1, -1, _mid_stroke(out)[0]), (2, 1, _mid_stroke(out)[1]), (1, -1, 0.0), (2, 1, 0.0)):
        stator = _tagged(full, f"actuator:stator:{n}")
        delta = 0.01
        dC = (capacitance(_turned(rotor, g, t + delta), stator, depth, g.finger_gap_um)
              - capacitance(_turned(rotor, g, t - delta), stator, depth, g.finger_gap_um)) / (2 * delta)
        # the drawn gaps are at least nominal (chords polygonised away from them): up to 2 arc tolerances wider
        assert sign * dC == pytest.approx(2 * g.torque_per_V2_uNum, rel=1e-2), (n, t)


def test_side_stiffness_of_the_drawn_comb_is_its_closed_form(soi):
    """The rotor translated sideways on the drawn polygons: ½ V² d²C/dδ² with C = ε0 t Σ ds / gap over the
    rotor's edge facing the CCW stator (gaps measured there), against the closed form ε0 t V²/g³ ∫ e_r e_rᵀ r dα
    over the engaged faces: bracketed by the engaged arc without the round finger caps and with them."""
    d, out, full = soi
    g = out.record.geometry
    depth, V, gap, w = d.design_spec().process.depth_um, 100.0, g.finger_gap_um, g.finger_width_um
    t = _mid_stroke(out)[1]
    rotor = _turned(_tagged(full, "actuator:rotor"), g, t)
    stator = _tagged(full, "actuator:stator:2")
    near = rotor.boundary.intersection(stator.buffer(1.5 * gap))
    segs = [np.asarray(ls.coords) for ls in getattr(near, "geoms", [near]) if ls.length > 0]
    mids = np.concatenate([(s[1:] + s[:-1]) / 2 for s in segs])
    ds = np.concatenate([np.hypot(*np.diff(s, axis=0).T) for s in segs])
    spoke = math.radians(g.spoke_deg)
    u = np.array([math.cos(spoke + 1.0), math.sin(spoke + 1.0)])  # any direction: the matrix is checked along it

    def C(shift):
        return es.EPS0 * depth * float(np.sum(ds / shapely.distance(shapely.points(mids + shift * u), stator.boundary)))

    h = 0.05
    k_measured = 0.5 * V ** 2 * (C(h) - 2 * C(0.0) + C(-h)) / h ** 2
    h0 = g.spoke_width_um / 2 / g.inner_radius_um
    tip = spoke + h0 + math.radians(g.rotor_span_deg[1]) + t  # the rotor fingers' CCW tips, turned by t
    beta0 = math.radians(g.stator_spoke_deg[1]) - h0 - math.radians(g.rotor_span_deg[1])  # the stator tips
    bounds = []
    for caps in (1.0, 0.0):
        K = np.zeros((2, 2))
        for r in g.finger_radii_um:
            for face in (r - w / 2, r + w / 2):
                cap = caps * (w / 2) / r
                K += es.arc_side_matrix(np.array([face]), beta0 + cap, tip - cap)
        bounds.append(es.EPS0 * depth * V ** 2 / gap ** 3 * float(u @ K @ u))
    assert bounds[0] < k_measured < bounds[1] * 1.01, (bounds, k_measured)
    assert k_measured == pytest.approx(0.5 * sum(bounds), rel=0.05)


# ------------------------------------------------------------------------------ the drawn comb on the mask

def _drc(layout, spec, bodies):
    return drc.check(drc.layers_of_layout(layout), drc.rules_for(spec.process, spec.layout.arc_tolerance_um), bodies,
                     drc.tagged_of_layout(layout), written=True)


def test_the_comb_is_drawn_isolated_drc_and_net_clean_on_soi(soi):
    """Rotor, two stators and the field are four nets the etch keeps apart; memsyn's DRC (merged silicon:
    three bodies, the linkage with its rotor and the two stators), the SOI release on the written polygons
    (the rotor comes free, the stators' pads stay anchored) and the buried oxide's isolation all pass."""
    from memsyn_cli.layout import release

    d, out, full = soi
    spec = d.design_spec()
    assert {c.name: c.passed for c in out.checks}["actuator-fit"]
    assert {c.name: c.passed for c in out.checks}["actuator-isolation"]
    tags = {p.tag for p in full.layers["device"].polygons}
    assert {"actuator:rotor", "actuator:stator:1", "actuator:stator:2"} <= tags
    assert {p.tag for p in full.layers["anchor"].polygons} >= {"actuator:stator:1", "actuator:stator:2"}
    assert len(full.layers["pad"].polygons) == 3 and len(full.layers["actuator"].polygons) >= 3
    report = _drc(full, spec, 3)
    assert report.passed, [v.line() for v in report.violations[:5]]
    checks = nets.check_nets(full, spec.process.trench_um, spec.layout.arc_tolerance_um)
    assert all(c.passed for c in checks), checks
    assert all(c.passed for c in release.written_checks(drc.layers_of_layout(full), spec.process))
    # the comb is beside the linkage at rest and over the whole motion (the window was judged on the sweep)
    g = out.record.geometry
    assert g.outer_radius_um > g.inner_radius_um > g.rim_radius_um > 0


def test_klayout_agrees_the_written_mask_is_clean(soi, tmp_path):
    """KLayout (memsyn verify's rules) on the mask.gds written with the comb: no width, space, notch or
    acute-angle findings; three bodies of silicon."""
    pytest.importorskip("klayout.db")
    from memsyn_cli.commands import verify
    from memsyn_cli.export.files import write_design_folder

    d, out, full = soi
    spec = d.design_spec()
    folder = write_design_folder(d.model_copy(update={"layout": full}), tmp_path, ["json", "gds"])
    lmap = {k: (v.layer, v.datatype) for k, v in spec.layout.layers.items()}
    kl = verify.klayout_rules(folder / "mask.gds", lmap, drc.rules_for(spec.process, spec.layout.arc_tolerance_um),
                              drc.SILICON, warn=False)
    found = {rule: n for rule, n in kl.items() if rule not in ("bodies", "dbu") and n}
    assert not found, found
    assert kl["bodies"] == 3


def test_a_deliberate_short_fails_with_its_location(soi):
    """A bar of silicon from a rotor finger across its gap to the stator: on the device layer alone, and
    printed (the etch band drawn round the shorted silicon), net-short names both nets and where."""
    d, out, full = soi
    spec = d.design_spec()
    g = out.record.geometry
    r = g.finger_radii_um[0] + g.finger_width_um / 2  # the innermost rotor finger's outer face, gap beyond it
    h0 = g.spoke_width_um / 2 / g.inner_radius_um
    rotor_tip = math.radians(g.spoke_deg + g.rotor_span_deg[1]) + h0
    stator_tip = math.radians(g.stator_spoke_deg[1] - g.rotor_span_deg[1]) - h0
    a = 0.5 * (rotor_tip + stator_tip)  # the middle of the CCW comb's engaged arc at rest
    x, y = np.asarray(g.center_um) + r * np.array([math.cos(a), math.sin(a)])
    bridge = shapely.affinity.rotate(box(-1.0, -1.0, g.finger_gap_um + 1.0, 1.0), a, origin=(0, 0), use_radians=True)
    bridge = shapely.affinity.translate(bridge, x, y)
    dev = full.layers["device"]
    shorted = dev.model_copy(update={"polygons": dev.polygons + [PolygonData(np.asarray(bridge.exterior.coords)[:-1],
                                                                             tag="actuator:rotor")]})
    on_device = nets.check_nets(Layout(layers={**full.layers, "device": shorted}, bbox_um=full.bbox_um),
                                spec.process.trench_um, spec.layout.arc_tolerance_um)
    short = {c.name: c for c in on_device}["net-short"]
    assert not short.passed and "rotor–stator:2" in short.detail
    at = np.array([float(v) for v in short.detail.split("at (")[1].split(")")[0].split(",")])
    assert np.hypot(*(at - (x, y))) < 10.0, (short.detail, (x, y))
    # printed: the short drawn before the etch band, as the pipeline would
    raw = out.layout
    printed = frame.complete(Layout(layers={**raw.layers, "device": raw.layers["device"].model_copy(
        update={"polygons": raw.layers["device"].polygons + [shorted.polygons[-1]]})}, bbox_um=raw.bbox_um), spec, d.name)
    failed = {c.name for c in nets.check_nets(printed, spec.process.trench_um, spec.layout.arc_tolerance_um)
              if not c.passed}
    assert {"net-short", "net-isolation"} <= failed


def test_a_finger_gap_under_the_trench_is_refused_and_a_narrow_drawn_gap_fails(soi):
    """finger_gap_um below the process's trench is bad input naming the field; a comb drawn with gaps that
    narrow anyway fails memsyn's DRC (space) and the net check (clearance)."""
    import dataclasses

    d, out, full = soi
    spec = d.design_spec()
    trench = spec.process.trench_um
    with pytest.raises(InputError) as e:
        attach(d, ActuatorSpec(kind="rotary-comb", finger_gap_um=0.6 * trench), layout=False)
    assert e.value.field == "actuator.finger_gap_um"
    ctx = actuator.context(ROTARY, d.validation, d.hinges, d.drawn_prb.scaled(d.scale), spec.process, resolve(spec.material))
    ctx = dataclasses.replace(ctx, gap_um=0.6 * trench)
    fields, _ = rotary_comb.size(ctx, actuator.Load.of(d.validation))
    rec = out.record.model_copy(update={"geometry": fields["geometry"]})
    _, narrow, checks = actuator.draw(rec, bare(d.layout), d.drawn_prb.scaled(d.scale), d.hinges, spec)
    assert {c.name: c.passed for c in checks}["actuator-fit"]
    narrow = frame.complete(narrow, spec, d.name)
    report = _drc(narrow, spec, 3)
    assert "space" in {v.rule for v in report.violations}
    clear = {c.name: c for c in nets.check_nets(narrow, trench, spec.layout.arc_tolerance_um)}["net-clearance"]
    assert not clear.passed and "rotor" in clear.detail


def test_a_finger_narrower_than_the_etched_minimum_line_is_refused():
    """A finger is judged where the etch leaves it thinnest, as a beam is: on a 3 µm process with a ±0.1 µm etch
    tolerance a 3.1 µm finger is bad input naming actuator.finger_width_um (it would etch to 2.9 µm at the high
    corner), a 3.2 µm one is sized, and the default is that 3.2 µm (the example four-bar's validated load, DRIE)."""
    from tests.conftest import design

    d = design("specs/fourbar_function.yaml")
    p = d.design_spec().process
    assert (p.min_line_um, p.bias_tol_um) == (3.0, 0.1)
    with pytest.raises(InputError) as e:
        attach(d, ActuatorSpec(kind="rotary-comb", finger_width_um=3.1), layout=False)
    assert e.value.field == "actuator.finger_width_um" and "3.2 µm" in e.value.message
    ok = attach(d, ActuatorSpec(kind="rotary-comb", finger_width_um=3.2), layout=False)
    assert ok.record.geometry.finger_width_um >= 3.2
    ctx = actuator.context(ROTARY, d.validation, d.hinges, d.drawn_prb.scaled(d.scale), p, resolve(d.design_spec().material))
    assert ctx.width_um == pytest.approx(3.2, abs=1e-12)


# ------------------------------------------------------------------------------ linear comb and chevron

def test_linear_comb_force_and_side_pull_in_on_drawn_fingers_against_closed_forms():
    """A straight comb drawn as polygons: F/V² = ½ dC/dx measured there (∫ ds/gap, the rotor moved ±δ)
    against n ε0 t / g; its sideways stiffness ½ V² d²C/dy² against 2 n ε0 t L V²/g³; and on a parallel-beam
    suspension (two guided beams: k_x = 24 EI/L³ along the motion, k_y = 2 EA/L across) the side pull-in
    from the measured matrix against √(k_y g³ / (2 n ε0 t L))."""
    from memsyn_cli.actuator import linear_comb

    n, length, w, g, ov, t = 12, 60.0, 3.0, 2.0, 25.0, 25.0
    rotor, stator = linear_comb.draw_comb(n, length, w, g, ov)

    def C(dx, dy):
        return capacitance(shapely.affinity.translate(rotor, dx, dy), stator, t, g, within=1.05)

    d = 0.5
    force_per_V2 = 0.5 * (C(d, 0) - C(-d, 0)) / (2 * d)
    assert force_per_V2 == pytest.approx(n * es.finger_force(t, g, 1.0), rel=1e-3)
    V, h = 50.0, 0.02
    pieces = facing(rotor, stator, g, 1 + 1e-9)  # the edge that faces the stator at the nominal gap

    def Cs(dx, dy):
        return capacitance(rotor, stator, t, g, within=1.05, shift=(dx, dy), pieces=pieces)

    kyy = 0.5 * V ** 2 * (Cs(0, h) - 2 * Cs(0, 0) + Cs(0, -h)) / h ** 2
    kxx = 0.5 * V ** 2 * (C(h, 0) - 2 * C(0, 0) + C(-h, 0)) / h ** 2
    closed = n * es.side_stiffness_per_length(t, g, V) * ov
    assert kyy == pytest.approx(closed, rel=3e-3)  # the pieces at the fingers' corners add 0.16 %
    assert abs(kxx) < 1e-3 * kyy  # along the motion the force does not change while engaged
    E, wb, Lb = 169e3, 2.0, 300.0
    k_susp = np.diag([2 * 12 * E * t * wb ** 3 / 12 / Lb ** 3, 2 * E * t * wb / Lb])
    v_si = es.side_instability_V(V, k_susp, np.array([[kxx, 0.0], [0.0, kyy]]))
    assert v_si == pytest.approx(math.sqrt(k_susp[1, 1] * g ** 3 / (2 * n * es.EPS0 * t * ov)), rel=2e-2)


def test_chevron_sizing_is_the_bent_beam_closed_form():
    """The chevron's blocked force / stiffness is its free stroke αΔT L / sin θ; the chosen angle is the
    best one for the stroke (the force at the stroke is lower either side of it); power 12 κ A ΔT / L per beam."""
    import dataclasses

    from memsyn_cli.actuator import chevron
    from memsyn_cli.actuator.model import ChevronGeometry

    spec = ActuatorSpec(kind="chevron", chevron_beam_length_um=1000.0, max_temperature_rise_K=400.0, margin=1.0)
    ctx = actuator.Context(spec, 25.0, 2.0, 3.0, 6.0, 12.0, 169e3, (0.0, 0.0), None, 1.0, 2.0, 3.0, "SOI")
    x = np.linspace(-5.0, 5.0, 11)
    load = actuator.Load(x, 200.0 * np.sign(x), "µN", False, x)
    fields, checks = chevron.size(ctx, load)
    geo: ChevronGeometry = fields["geometry"]
    aT = chevron.ALPHA_SI * 400.0
    s = math.sin(math.radians(geo.angle_deg))
    assert geo.free_stroke_um == pytest.approx(aT * 1000.0 / s, rel=1e-12)
    A = 6.0 * 25.0

    def per_pair(sin_t):
        return 2 * 169e3 * A * (aT * sin_t - 5.0 * sin_t ** 2 / 1000.0)

    assert per_pair(s) >= per_pair(s * 1.05) and per_pair(s) >= per_pair(s * 0.95)
    assert geo.beam_pairs * per_pair(s) >= 200.0 > (geo.beam_pairs - 1) * per_pair(s)
    assert fields["power_mW"] == pytest.approx(2 * geo.beam_pairs * 12 * chevron.KAPPA_SI * A / 1000.0 * 400.0 * 1e-3,
                                               rel=1e-12)
    assert checks[0].passed
    far = dataclasses.replace(ctx)
    fields, checks = chevron.size(far, actuator.Load(x, 200.0 * np.sign(x), "µN", False, 100 * x))
    assert not checks[0].passed and fields["limit"] == "stroke"


# ------------------------------------------------------------------------------ the examples, the record, the picture

EXAMPLES = ["fourbar_function", "function_log10", "guidance_4pose", "guidance_5pose", "path_timed", "arc_generator"]
LIMITS = ("load", "area", "instability", "stroke")


@pytest.fixture(scope="module")
def examples():
    from tests.conftest import design

    return {name: design(f"specs/{name}.yaml") for name in EXAMPLES}  # built once per session


@pytest.mark.parametrize("kind", ["rotary-comb", "linear-comb", "chevron"])
def test_every_example_four_bar_gets_an_actuator_within_150_V_or_names_what_limits(examples, kind):
    """Each example (DRIE, as shipped: isolation is judged apart, below) sized for 1.5 × its validated load:
    it fits at ≤ 150 V, or its record and a failed check name the limit (the load, the area, the
    instability, the stroke) and say what to change."""
    for name, d in examples.items():
        out = attach(d, ActuatorSpec(kind=kind), layout=False)
        r = out.record
        assert r.max_voltage_V == 150.0 and r.margin == 1.5
        assert len(r.required) == len(r.delivered) == len(r.input_deg) == d.validation.steps
        assert np.allclose(r.required, 1.5 * np.array([x[0] for x in d.validation.curves["load"]["device"]]))
        sizing = [c for c in out.checks if c.name != "actuator-isolation"]
        if all(c.passed for c in sizing):
            assert r.voltage_V is None or r.voltage_V <= 150.0 + 1e-9
            assert all(abs(dl) >= abs(rq) * (1 - 1e-9) for dl, rq in zip(r.delivered, r.required))
        else:
            assert r.limit in LIMITS, (name, r.limit)
            failed = [c for c in sizing if not c.passed]
            assert any(word in c.detail for c in failed for word in LIMITS + ("pull-in", "pull in")), failed
            assert any(r.limit in c.detail for c in failed), (r.limit, failed)


def test_bulk_silicon_is_refused_naming_the_process(examples):
    """DRIE on bulk silicon: nothing isolates the stators from the rotor's anchor: a failed check naming
    process.etch and what to do; SOI passes it (the buried oxide; test above)."""
    out = attach(examples["fourbar_function"], layout=False)
    iso = {c.name: c for c in out.checks}["actuator-isolation"]
    assert not iso.passed and iso.location == "process.etch" and "soi" in iso.detail
    assert "none" in out.record.isolation and not out.record.fits


def test_rotary_sizing_is_the_fewest_fingers_that_deliver(examples):
    """Raise max_voltage_V until the arc generator's comb delivers: the comb then delivers 1.5 × the load
    everywhere at ≤ max_voltage_V, and one rotor finger fewer would not (the sizing is the smallest)."""
    d = examples["arc_generator"]
    out = attach(d, ActuatorSpec(kind="rotary-comb", max_voltage_V=400.0), layout=False)
    r, g = out.record, out.record.geometry
    assert {c.name: c.passed for c in out.checks}["actuator-load"]
    assert r.voltage_V <= 400.0 and max(r.voltage_needed_V) == pytest.approx(r.voltage_V)
    spec = d.design_spec()
    ctx = actuator.context(ActuatorSpec(kind="rotary-comb", max_voltage_V=400.0), d.validation, d.hinges,
                           d.drawn_prb.scaled(d.scale), spec.process, resolve(spec.material))
    fewer = rotary_comb.comb(ctx, actuator.Load.of(d.validation), g.inner_radius_um, g.rotor_fingers - 1)
    need = 1.5 * d.validation.input_torque_uNum_max
    assert 0.5 * fewer.dC_dtheta(ctx.depth_um, 1.0) * 400.0 ** 2 < need <= g.torque_per_V2_uNum * 400.0 ** 2


def test_the_record_round_trips_and_the_picture_shows_it(soi, tmp_path):
    """design.json's `actuator` block read back is the same record; actuator.png is written and every
    curve its legend lists lies inside its axes."""
    from memsyn_cli.actuator.model import Actuator
    from memsyn_cli.export import actuator_plot

    d, out, full = soi
    back = Actuator.model_validate_json(out.record.model_dump_json())
    assert back == out.record
    fig = actuator_plot.draw(out.record, tmp_path / "actuator.png")
    assert (tmp_path / "actuator.png").stat().st_size > 10_000
    for ax in fig.axes:
        y0, y1 = ax.get_ylim()
        for line in ax.get_lines():
            y = np.asarray(line.get_ydata(), float)
            assert np.all((y >= y0 - 1e-9) & (y <= y1 + 1e-9)), line.get_label()
        assert ax.get_legend() is not None


def test_fringe_factor_from_a_2d_electrostatic_fe_of_one_finger_pair():
    """scikit-fem, quadratic triangles on the cross-section of an engaged finger pair: converged under
    refinement; the fringe adds a capacitance independent of the depth (C' = ε0 (t/g + c) when t ≫ g),
    so the factor over the plates falls as g/t; at the SOI example's fingers (3 µm wide, 2.5 µm gaps,
    25 µm deep) it is 1.11: the plates alone (fringe_factor 1) understate the force by about 11 %."""
    from memsyn_cli.actuator import fringe

    coarse, fine = fringe.fringe_factor(3.0, 2.5, 25.0, h=1.0), fringe.fringe_factor(3.0, 2.5, 25.0, h=0.25)
    assert coarse == pytest.approx(fine, rel=1e-3)
    c = [fringe.side_capacitance(3.0, 2.5, t) / es.EPS0 - t / 2.5 for t in (25.0, 50.0)]
    assert c[0] == pytest.approx(c[1], rel=5e-3)
    assert fringe.fringe_factor(3.0, 2.5, 100.0) - 1 == pytest.approx((fine - 1) / 4, rel=2e-2)
    assert 1.05 < fine < 1.2
