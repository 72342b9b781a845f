"""The conjugate surfaces as a bearing (memsyn_cli.validation.contact, issue 19): a pin in its socket under
a radial load against the closed form of a rigid body on one curved-beam hinge (the hinge's linear stiffness
matrix, memsyn_cli.mechanics.linear, and the contact's statics: the secular equation without friction, the
friction angle atan μ and the friction circle r_p sin(atan μ) with the pin turning), the energy balance
(drivers' and load's work = strain energy + friction dissipation), the window where no socket is drawn;
the gap of a bearing joint's two bodies judged away from its pin and socket (polygons placed by hand, and
specs/function_log10.yaml at 8x, whose input link and coupler overlap far from their pin L); and a drawn
device whose pins bear inside its motion (tests/data/fourbar_bearing.yaml) with `hinges.contact: bearing`
against `forbidden`."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.optimize import brentq

from memsyn_cli.mechanics import beam as B
from memsyn_cli.mechanics import corotational as cr
from memsyn_cli.mechanics import linear, materials
from memsyn_cli.spec.material import MaterialSpec
from memsyn_cli.validation import contact as ct
from memsyn_cli.validation import frame as fr
from memsyn_cli.validation import gaps as gp
from tests.conftest import ROOT, design

MAT = materials.resolve(MaterialSpec(E_GPa=169.0, G_GPa=79.6))
R, W, DEPTH = 300.0, 4.0, 50.0  # a semicircle: soft along its axis of symmetry (x), stiff across it
GAP, RP = 1.0, 30.0  # clearance small against R: the linear stiffness matrix holds at the pin's travel
FULL = ((0.0, 2 * math.pi),)


def hinge():
    beam = B.arc((0.0, 0.0), R, -90.0, 180.0, W, DEPTH, MAT)
    J = B.elastic_center(beam)
    K = np.linalg.inv(linear.compliance(beam, J, shear=False))  # the co-rotational beams have no shear term
    return beam, J, K


def device(mu: float, arcs=FULL):
    """One rigid body (reference point J, where the load acts) on the arc to the ground; the pin on the
    body, the socket on the ground; its rotation driven (the driver's multiplier is the torque)."""
    beam, J, K = hinge()
    ps = ct.PinSocket("J", 0, fr.GROUND, tuple(J), RP, RP + GAP, arcs, mu, float(K[1, 1]))
    bodies = fr.Bodies(np.array([J]))
    dev = fr.Device(bodies, [fr.BeamLink("J", cr.mesh(beam, 32), fr.GROUND, 0)],
                    [fr.joint_rotation("J", fr.GROUND, 0)], ct.Pairs(bodies, [ps]))
    return dev, J, K


def march(dev, F, thetas, ramp: int = 10):
    """The load ramped up at θ = 0, then the body turned through `thetas` under it: [(state, load, θ)]."""
    st, q, lam, out = None, np.zeros(dev.nq), np.zeros(1), []
    steps = [(F * k / ramp, 0.0) for k in range(1, ramp + 1)] + [(F, th) for th in thetas]
    for f, th in steps:
        load = np.r_[f, 0.0]
        st = dev.solve([th], q, lam, prev=st, load=load)
        assert st is not None
        q, lam = st.q, st.lam
        out.append((st, load, th))
    return out


def test_frictionless_pin_bears_along_a_principal_load():
    """Load F along the soft axis (a principal axis of the hinge's translational stiffness): the pin seats
    along the load, N = |F| − k_xx g (the hinge carries k_xx g of it), the centre exactly at the clearance."""
    dev, J, K = device(0.0)
    F = np.array([3.0 * K[0, 0] * GAP, 0.0])
    st = march(dev, F, [])[-1][0]
    c = st.contact
    assert c.mode[0] == ct.SLIP and c.tau[0] == 0.0
    # along the load, to the beams' nonlinearity (the linear K is exactly decoupled on this axis)
    assert abs((c.angle[0] + math.pi) % (2 * math.pi) - math.pi) <= GAP / R
    assert c.N[0] == pytest.approx(F[0] - K[0, 0] * GAP, rel=3e-3)  # the beams' nonlinearity at g/R = 1/300
    assert abs(c.gap[0]) <= 1e-9  # residual penetration: Newton's tolerance, no penalty


def test_frictionless_pin_under_an_oblique_load_follows_the_secular_equation():
    """Off a principal axis the contact point is not along the load: with the pin seated, c = g n and
    (g K_t + N I) n = F, |n| = 1, a secular equation in N (one root in (0, |F|))."""
    dev, J, K = device(0.0)
    beta = math.radians(35.0)
    F = 4.0 * K[0, 0] * GAP * np.array([math.cos(beta), math.sin(beta)])
    Kt = K[:2, :2]
    N = brentq(lambda N: np.linalg.norm(np.linalg.solve(GAP * Kt + N * np.eye(2), F)) - 1.0, 1e-9, np.linalg.norm(F))
    n = np.linalg.solve(GAP * Kt + N * np.eye(2), F)
    st = march(dev, F, [])[-1][0]
    assert st.contact.N[0] == pytest.approx(N, rel=3e-3)
    assert st.contact.angle[0] == pytest.approx(math.atan2(n[1], n[0]) % (2 * math.pi), abs=2e-3)
    assert abs(math.atan2(n[1], n[0]) - beta) > 0.1  # the hinge's anisotropy turns it well off the load


@pytest.fixture(scope="module")
def turning():
    """μ = 0.3, the load on the soft axis, then the pin turned to 0.3° in 6 steps: it rolls in its socket
    (sticks) until the tangential force reaches μN, near 0.2°, then slips."""
    dev, J, K = device(0.3)
    F = np.array([3.0 * K[0, 0] * GAP, 0.0])
    return dev, J, K, F, march(dev, F, np.radians(np.linspace(0.05, 0.3, 6)))


def test_a_sticking_pin_rolls_in_its_socket(turning):
    """Stick: no sliding, so the contact point moves on both circles alike, r_s Δφ = r_p (Δφ − Δθ):
    Δφ = −r_p Δθ / g (pure rolling), with |τ| ≤ μN."""
    dev, J, K, F, states = turning
    stick = [(st, th) for st, _, th in states[10:] if st.contact.mode[0] == ct.STICK]
    assert len(stick) >= 2
    base = states[9][0].contact.angle[0]
    for st, th in stick:
        c = st.contact
        assert abs(c.slip[0]) <= 1e-12 and abs(c.tau[0]) <= 0.3 * c.N[0]
        assert c.angle[0] - base == pytest.approx(-RP * th / GAP, rel=1e-9)


def test_friction_tilts_the_resultant_by_the_friction_angle(turning):
    """Slip: τ = −μN (against the pin's surface, which moves along +t), so the resultant leans atan μ off
    the normal and its line passes r_p sin(atan μ) from the pin's centre (the journal bearing's friction
    circle). The contact point follows from the body's statics with the hinge's linear stiffness:
    N = F·n − g nᵀK n, F·t − g tᵀK n = μN (a scalar equation in φ); the driver's torque is the hinge's
    k_θ θ plus the friction's moment μ N r_p. (The linear K ignores the body's turn: the contact angle
    drifts from the closed form by about 0.5 θ, 3e-3 rad at 0.3°, against the 0.08 rad friction shifts it.)"""
    dev, J, K, F, states = turning
    mu, Kt = 0.3, K[:2, :2]
    slipping = [(st, th) for st, _, th in states[10:] if st.contact.mode[0] == ct.SLIP]
    assert len(slipping) >= 2

    def tangential(phi):
        n_, t_ = np.array([math.cos(phi), math.sin(phi)]), np.array([-math.sin(phi), math.cos(phi)])
        return F @ t_ - GAP * t_ @ Kt @ n_ - mu * (F @ n_ - GAP * n_ @ Kt @ n_)
    phi = brentq(tangential, -0.5, 0.5)
    n0 = np.array([math.cos(phi), math.sin(phi)])
    assert phi < -0.07  # friction moved the contact point 4.6° off the load line
    for st, th in slipping:
        c = st.contact
        assert c.slip[0] < 0
        n = np.array([math.cos(c.angle[0]), math.sin(c.angle[0])])
        t = np.array([-n[1], n[0]])
        force = -c.N[0] * n + c.tau[0] * t  # on the pin
        tilt = math.acos(float(-force @ n) / np.linalg.norm(force))
        assert tilt == pytest.approx(math.atan(mu), abs=1e-12)
        arm = abs(RP * c.tau[0]) / np.linalg.norm(force)  # moment about the pin's centre / resultant
        assert arm == pytest.approx(RP * math.sin(math.atan(mu)), rel=1e-12)
        assert abs((c.angle[0] - phi + math.pi) % (2 * math.pi) - math.pi) <= 1.2 * th
        assert c.N[0] == pytest.approx(F @ n0 - GAP * n0 @ Kt @ n0, rel=3e-3)
        assert st.lam[0] == pytest.approx(K[2, 2] * th + mu * c.N[0] * RP, rel=5e-3)
        assert abs(c.gap[0]) <= 1e-9  # the joint's centre stays on its clearance


def work_balance(dev, states):
    """(work of the driver and the load, strain energy, friction dissipation), trapezoidal in the steps."""
    W = D = 0.0
    prev = (np.zeros(dev.nq), np.zeros(1), np.zeros(3), 0.0, 0.0)  # q, λ, load, θ, τ
    for st, load, th in states:
        q0, l0, f0, th0, tau0 = prev
        W += 0.5 * (st.lam[0] + l0[0]) * (th - th0) + 0.5 * (load + f0) @ (st.q[:3] - q0[:3])
        D += 0.5 * (st.contact.tau[0] + tau0) * st.contact.slip[0]
        prev = (st.q, st.lam, load, th, st.contact.tau[0])
    return W, dev.energy(states[-1][0]), D


def test_work_of_the_drivers_is_strain_energy_plus_friction_dissipation(turning):
    """W = U + D: the trapezoidal rule's error falls as h² (halving the steps cuts it about 4x: 0.85 % ->
    0.21 %), and its Richardson extrapolation balances to 1e-4 of W."""
    dev, J, K, F, states = turning
    errs = []
    for run in (states, march(dev, F, np.radians(np.linspace(0.025, 0.3, 12)), ramp=20)):
        W, U, D = work_balance(dev, run)
        assert D > 0.03 * W  # friction matters in this balance (4 %)
        errs.append((W - U - D) / W)
    assert errs[1] <= 2.5e-3 and errs[0] / errs[1] >= 3.5
    assert abs(4 * errs[1] - errs[0]) / 3 <= 1e-4


def test_a_pin_passes_through_a_window_wider_than_itself():
    """Where the socket is not drawn (the window the pin arm turns in) the pin passes: no force, its centre
    goes past the clearance as far as the hinge alone lets it (F/k_xx), and the bearing check fails there;
    the same pin in a whole socket passes it."""
    dev, J, K = device(0.3, arcs=((math.radians(90.0), math.radians(180.0)),))
    F = np.array([3.0 * K[0, 0] * GAP, 0.0])
    states = march(dev, F, [])
    c = states[-1][0].contact
    assert len(c.N) == 3 and np.all(c.N == 0.0) and np.all(c.mode == ct.INACTIVE)  # the arc and its two ends
    assert c.offset[0] == pytest.approx(F[0] / K[0, 0], rel=3e-3)
    t = np.arange(len(states), dtype=float)
    chk = ct.bearing_check(ct.report([s for s, _, _ in states], dev.contacts, t), np.ones(len(states), bool))
    assert not chk.passed and chk.location == "J"
    seated = device(0.3)[0]
    b = ct.report([s for s, _, _ in march(seated, F, [])], seated.contacts, t)
    assert ct.bearing_check(b, np.ones(len(states), bool)).passed


def test_a_pin_wedged_in_a_narrow_window_bears_on_both_ends():
    """A window narrower than the pin: the pin passes the clearance until it meets the two ends of the arc
    (sharp corners E at ±a on r_s): its centre at x = r_s cos a − sqrt(r_p² − r_s² sin² a), each end
    pushing along E→centre with N = (F − k_xx x) r_p / (2 (r_s cos a − x)) (μ = 0)."""
    a = math.radians(10.0)
    dev, J, K = device(0.0, arcs=((a, 2 * math.pi - 2 * a),))
    F = np.array([3.0 * K[0, 0] * GAP, 0.0])
    x = (RP + GAP) * math.cos(a) - math.sqrt(RP ** 2 - ((RP + GAP) * math.sin(a)) ** 2)
    assert GAP < x < F[0] / K[0, 0]
    c = march(dev, F, [])[-1][0].contact
    assert c.N[0] == 0.0 and c.N[1] > 0 and c.N[2] > 0
    assert c.offset[0] == pytest.approx(x, rel=1e-3)
    N = (F[0] - K[0, 0] * x) * RP / (2 * ((RP + GAP) * math.cos(a) - x))
    assert c.N[1] + c.N[2] == pytest.approx(2 * N, rel=3e-3)
    assert c.N[1:] == pytest.approx([N, N], rel=3e-2)  # the split: a narrow wedge amplifies the beams' slight asymmetry
    assert np.abs(c.force.sum(0) - [-(F[0] - K[0, 0] * x), 0.0]).max() <= 5e-3 * F[0]


def test_an_open_contact_changes_nothing():
    """A pin that never reaches its socket: the contact path converges to the contact-free state."""
    dev, J, K = device(0.3)
    free = fr.Device(dev.bodies, dev.beams, dev.drivers)
    load = np.r_[0.5 * K[0, 0] * GAP, 0.0, 0.0]
    a = dev.solve([0.01], np.zeros(dev.nq), np.zeros(1), load=load)
    b = free.solve([0.01], np.zeros(dev.nq), np.zeros(1), load=load)
    assert a.contact.N[0] == 0.0 and a.contact.offset[0] < 0.6 * GAP
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-12 * R) and a.lam[0] == pytest.approx(b.lam[0], rel=1e-12)


# --------------------------------------------------------------- a bearing joint's bodies away from its bearing

def _pin_and_socket(window_deg: float = 60.0):
    """Two bodies joined at J = 0 by a pin, placed by hand (µm): the pin body (r_p 10 about J, an arm 6 wide
    out along +x through the socket's window, a tab [100, 110] × [20, 30]) and the socket body (the concave
    profile r_s = 12 to 18 about J but for the window ±`window_deg` about +x, a block [100, 110] × [31.5, 40]):
    the tab clears the block by 1.5 µm as drawn, the arm clears the window's ends by 5 µm and more."""
    from shapely.geometry import box

    from memsyn_cli.hinges import geometry

    h = SimpleNamespace(joint_xy_um=(0.0, 0.0), pin_radius_um=10.0, gap_um=2.0)
    a = math.radians(window_deg)
    pin = geometry.disc((0.0, 0.0), 10.0, 1e-3).union(box(0.0, -3.0, 40.0, 3.0)).union(box(100.0, 20.0, 110.0, 30.0))
    sock = geometry.annular_sector((0.0, 0.0), 12.0, 18.0, a, 2 * math.pi - a, 1e-3, inner_outside=True)
    return h, {"pin": pin, "socket": sock.union(box(100.0, 31.5, 110.0, 40.0))}


def _gap(bodies, h, u, cut: bool) -> float:
    """The pair's gap with the pin body shifted by u (the socket on the ground), its bearing cut out or not."""
    q = np.array([[u[0], u[1], 0.0]])
    g = gp.measure(bodies, {"pin": 0}, np.zeros((1, 2)), q, [gp.Pair("pin", "socket", "J")], 1e-3,
                   cut={"J": gp.bearing_region(h, 1e-3)} if cut else None)
    return float(g.gap_um[0, 0])


def test_a_pin_bearing_on_its_socket_is_no_gap_failure():
    """The pin pushed its clearance g = 2 µm down onto the profile (at 270°, where the profile is drawn): as
    drawn the two bodies touch there (a gap of 0, to the chords), which bearing mode leaves to the contact
    model; with the bearing region cut out the gap is the tab's to the block, 1.5 + 2 = 3.5 µm exactly."""
    from shapely.geometry import Point

    h, bodies = _pin_and_socket()
    assert abs(_gap(bodies, h, (0.0, -2.0), cut=False)) <= 2e-3  # touching at the pin
    assert _gap(bodies, h, (0.0, -2.0), cut=True) == pytest.approx(3.5, abs=1e-9)
    region = gp.bearing_region(h, 1e-3)
    assert region.contains(Point(12.0 + 1.9e-3, 0.0).buffer(1e-6)) and not region.contains(Point(12.0 + 2.1e-3, 0.0))


def test_bodies_a_pin_joins_overlapping_away_from_it_are_judged_as_overlap():
    """The pin pushed its clearance up onto the profile (at 90°) and the tab 0.5 µm into the block: with the
    bearing cut out the pair's gap is the overlap's depth, −2 A / P of the 10 × 0.5 µm strip (gaps._signed), and
    its place lies in the strip; a window narrow enough for the arm to reach its ends is judged there too."""
    h, bodies = _pin_and_socket()
    strip = 2 * (10.0 * 0.5) / (2 * (10.0 + 0.5))
    assert _gap(bodies, h, (0.0, 2.0), cut=True) == pytest.approx(-strip, abs=1e-9)
    x, y = gp.place(bodies, {"pin": 0}, np.zeros((1, 2)), np.array([0.0, 2.0, 0.0]), gp.Pair("pin", "socket", "J"),
                    cut={"J": gp.bearing_region(h, 1e-3)})
    assert 100.0 <= x <= 110.0 and 31.5 <= y <= 32.0
    # a window of ±10°: its ends at (11.82, ±2.08) µm on r_s reach into the 6 µm arm the pin carries through it
    h, narrow = _pin_and_socket(window_deg=10.0)
    assert _gap(narrow, h, (0.0, 0.0), cut=True) < 0


def test_an_etch_corner_where_two_bodies_meet_fails_validation_gap():
    """With bearing pins a gap closes at an etch corner (the low corner's features are wider, its gaps narrower):
    the nominal validation-gap is failed there, naming the corner (memsyn_cli.validation.corners.merged)."""
    from memsyn_cli.checks import check
    from memsyn_cli.validation import corners

    def v(gap_ok: bool):
        return SimpleNamespace(checks=[check("validation-contact", True, "bearing pins: ..."),
                                       check("validation-gap", gap_ok, "smallest gap ...", None if gap_ok else "L")])
    merged = {c.name: c for c in corners.merged(v(True), [(-0.1, v(False)), (0.1, v(True))],
                                                  SimpleNamespace(edge_bias_um=0.4))}
    assert merged["validation-contact"].passed
    assert not merged["validation-gap"].passed and "low etch corner" in merged["validation-gap"].detail


# --------------------------------------------------------------------------- function_log10 at 8x

@pytest.fixture(scope="module")
def log10():
    """specs/function_log10.yaml drawn at 8x, validation off while drawing (conftest.design: built once a session)."""
    from memsyn_cli import api

    spec = api.load_spec(ROOT / "specs" / "function_log10.yaml")
    spec = spec.model_copy(update={"layout": spec.layout.model_copy(update={"scale": 8.0}),
                                   "validation": spec.validation.model_copy(update={"enabled": False}),
                                   # the device these tests were derived on: the example's search before its die
                                   # ceiling (2.6 mm: 5x) and its two-candidate limit
                                   "design": spec.design.model_copy(update={"max_die_um": None, "candidates": 4})})
    return spec, design(spec)


def validated(spec, design, contact: str):
    from memsyn_cli.validation import validate

    on = spec.model_copy(update={"validation": spec.validation.model_copy(update={"enabled": True}),
                                 "hinges": spec.hinges.model_copy(update={"contact": contact})})
    return validate(design.drawn_prb, design.hinges, materials.resolve(spec.material), spec.process, design.kinematics,
                    on, design.scale)


def test_socket_arcs_are_read_off_the_drawn_profile(log10):
    """Points at mid-thickness of the socket inside the returned arcs are silicon of the drawn concave
    profile; points in the window are not."""
    from shapely.geometry import Point

    from memsyn_cli.hinges import geometry

    spec, design = log10
    for h in design.hinges:
        arcs = ct.socket_arcs(h, spec.layout.arc_tolerance_um)
        sock = geometry.build(h, math.radians(h.required_range_deg), spec.layout.arc_tolerance_um).socket_side
        J, r = np.asarray(h.joint_xy_um), h.pin_radius_um + h.gap_um + h.socket_thickness_um / 4
        covered = sum(sw for _, sw in arcs)
        assert math.radians(90.0) < covered < 2 * math.pi
        for a in np.linspace(0.0, 2 * math.pi, 181)[:-1]:
            inside = sock.contains(Point(*(J + r * np.array([math.cos(a), math.sin(a)]))))
            on = any((a - a0) % (2 * math.pi) <= sw for a0, sw in arcs)
            near = any(min(abs((a - e + math.pi) % (2 * math.pi) - math.pi) for e in (a0, a0 + sw)) < 0.02
                       for a0, sw in arcs)
            assert near or inside == on


def test_an_overlap_away_from_a_bearing_pin_fails_validation_gap(log10):
    """function_log10 at 8x: the input link and the coupler, which joint L joins, overlap by 8.45 µm past the
    motion (from +21.25° on), next to D, 0.9 mm from L, while L's pin stays 1.57 µm off its socket's centre
    (clearance 10.2 µm): its pin never bears. forbidden (unchanged): validation-contact fails at L. bearing:
    validation-gap fails naming L, the place (in the overlap, far from L's pin) and the input angle; the
    bearing check passes (no pin leaves its clearance)."""
    spec, design = log10
    forbidden, bearing = validated(spec, design, "forbidden"), validated(spec, design, "bearing")
    fc = next(c for c in forbidden.checks if c.name == "validation-contact")
    assert not fc.passed and fc.location == "L" and forbidden.contact.joint == "L"
    L = next(h for h in design.hinges if h.joint == "L")
    gap = next(c for c in bearing.checks if c.name == "validation-gap")
    assert not gap.passed and gap.location == "L"
    c = bearing.contact
    assert c.joint == "L" and c.input_deg == pytest.approx(forbidden.contact.input_deg, abs=1e-9)
    assert f"joint L's two bodies away from its pin and socket meet at ({c.xy_um[0]:.1f}, {c.xy_um[1]:.1f}) µm at " \
           f"input {c.input_deg:+.2f}°" in gap.detail
    assert math.dist(c.xy_um, L.joint_xy_um) > 500.0  # the overlap is near D, nowhere near L's pin and socket
    for v in (forbidden, bearing):  # the very overlap both modes see: away from the pin, nothing was cut from it
        assert next(h for h in v.hinges if h.joint == "L").min_gap_um == pytest.approx(-8.45, abs=0.01)
    assert next(c for c in bearing.checks if c.name == "validation-contact").passed
    assert max(bearing.curves["bearing"]["L"]["offset_um"]) < 0.2 * L.gap_um
    assert max(bearing.curves["bearing"]["L"]["normal_uN"]) == 0.0


# --------------------------------------------------------------------------- a drawn device that bears

@pytest.fixture(scope="module")
def bears():
    """tests/data/fourbar_bearing.yaml drawn (validation off while drawing: conftest.design), and validated with
    its pins forbidden to touch and bearing (once for the module's tests)."""
    from memsyn_cli import api

    spec = api.load_spec(ROOT / "tests" / "data" / "fourbar_bearing.yaml")
    d = design(spec.model_copy(update={"validation": spec.validation.model_copy(update={"enabled": False})}))
    return spec, d, validated(spec, d, "forbidden"), validated(spec, d, "bearing")


def test_the_drawn_device_bears_instead_of_failing_at_first_touch(bears):
    """forbidden: validation-contact fails where L's pin first meets its socket, inside the motion (about
    −4.2°); left alone, the pins of L and M would go 6.8 µm off their sockets' centres, against a clearance of
    2.7 µm. bearing: L and M bear on their concave profiles inside the motion (about 15 and 11 µN), their centres
    on the clearance, L's bearing point sliding along its profile; validation-contact and validation-gap pass
    (no two bodies meet, a joint's own two bodies away from its pin included). L's pin reaches the end of its
    profile only in the range margin beyond the motion, which the bearing check judged over the whole range
    catches."""
    spec, design, forbidden, bearing = bears
    fc = next(c for c in forbidden.checks if c.name == "validation-contact")
    assert not fc.passed and forbidden.contact.joint == "L" and "inside the motion" in fc.detail
    clearance = {h.joint: h.gap_um for h in design.hinges}
    for j in "LM":
        assert next(h for h in forbidden.hinges if h.joint == j).joint_separation_um_max > 2 * clearance[j]
    assert bearing.converged
    assert all(c.passed for c in bearing.checks if c.name in ("validation-contact", "validation-gap"))
    inside = np.array(bearing.curves["in_motion"])
    for j in "LM":
        curve = bearing.curves["bearing"][j]
        bears_in = (np.array(curve["normal_uN"]) > 0) & inside
        assert bears_in.sum() >= 5 and max(np.array(curve["force_uN"])[bears_in]) > 5.0
        assert max(np.array(curve["offset_um"])[bears_in]) == pytest.approx(clearance[j], rel=1e-9)
        assert not any(np.array(curve["on_end"])[bears_in])  # on the profile, not its end, inside the motion
    for j in "DE":
        assert max(bearing.curves["bearing"][j]["normal_uN"]) == 0.0
    # validation-gap measured L's and M's bodies away from their bearings: the pin arm against its socket's window
    # ends, 1 µm and more; the bearing's own touch (0.0006-0.02 µm as drawn, the chords' play) is not its business
    for j in "LM":
        assert next(h for h in bearing.hinges if h.joint == j).min_gap_um > 0.5
    L = next(h for h in bearing.hinges if h.joint == "L")
    angles = [a for a, b in zip(bearing.curves["bearing"]["L"]["angle_deg"], inside) if a is not None and b]
    assert L.sliding_um > 1.0 and max(angles) - min(angles) > 20.0  # its bearing point travels along the profile
    bearings = [ct.Bearing(j, c["force_uN"], c["normal_uN"], c["friction_uN"], c["angle_deg"], c["on_end"],
                           c["offset_um"], c["sliding_um"], clearance[j]) for j, c in bearing.curves["bearing"].items()]
    whole = ct.bearing_check(bearings, np.ones(len(inside), bool))
    assert not whole.passed and whole.location == "L"


def test_the_drawn_device_conserves_energy_while_its_pin_bears(bears):
    """Torque-driven from the drawn configuration to +10° (the range margin's end; L and M bear from about
    +4.3° on, up to ~29 µN, L's pin sliding along its profile): ∫ T dφ = strain energy + friction dissipation,
    the trapezoidal error falling as h² (4.2e-5 → 1.1e-5 of the work at 20 → 40 steps) and closing to 0.5 %
    of the friction's share (0.3 % of the work); a contact that did work would break it."""
    from memsyn_cli.validation import analysis as an

    spec, design, _, _ = bears
    drawn = design.drawn_prb.scaled(design.scale)
    m = an.build(drawn, design.hinges, materials.resolve(spec.material), spec.process.depth_um, spec.validation,
                 an.roles(drawn, "freudenstein"), spec=spec, process=spec.process)
    errs, Ds = [], []
    for n in (20, 40):
        s, ok = an.march(m, np.linspace(0.0, math.radians(10.0), n + 1))
        assert ok
        T, u = np.array([x.state.lam[0] for x in s]), np.array([x.u[0] for x in s])
        W = float(np.sum(0.5 * (T[1:] + T[:-1]) * np.diff(u)))
        D = sum(float(np.sum(0.5 * (b.state.contact.tau + a.state.contact.tau) * b.state.contact.slip
                             * (b.state.contact.mode != ct.INACTIVE))) for a, b in zip(s[:-1], s[1:]))
        assert max(x.state.contact.N.max() for x in s) > 20.0 and D > 1e-3 * W
        errs.append((W - m.device.energy(s[-1].state) - D) / W)
        Ds.append(D / W)
    assert abs(errs[1]) <= 2e-5 and errs[0] / errs[1] >= 3.5
    assert abs(errs[1]) <= 5e-3 * Ds[1]
    assert abs(4 * errs[1] - errs[0]) / 3 <= 5e-6


def test_validation_png_shows_where_and_how_hard_the_pins_bear(bears, tmp_path):
    """With bearing pins validation.png gains a row: the contact force and the contact angle of every pin that
    bears, each legend entry on screen (tests/pictures.check_figure); without bearing, no such row."""
    from memsyn_cli.export import validation_plot
    from tests.pictures import check_figure

    spec, design, forbidden, bearing = bears
    fig = validation_plot.draw(design.model_copy(update={"validation": bearing}), tmp_path / "validation.png")
    titles = [ax.get_title() for ax in fig.axes]
    assert "bearing pins: how hard they bear" in titles and "bearing pins: where they bear" in titles
    rows = SimpleNamespace(axes=[ax for ax in fig.axes if "bearing pins" in ax.get_title()])
    assert check_figure(rows, "validation.png") == []  # the bearing row (the panels above have their own tests)
    plain = validation_plot.draw(design.model_copy(update={"validation": forbidden}), tmp_path / "plain.png")
    assert not any("bearing" in ax.get_title() for ax in plain.axes)
