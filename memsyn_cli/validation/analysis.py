"""The whole drawn device through its motion: the model built from the stage results, the marching,
and what is measured at every step (see memsyn_cli.validation for the API)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from memsyn_cli.checks import check
from memsyn_cli.errors import InputError
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.mechanics import beam as beammod
from memsyn_cli.mechanics import corotational as cr
from memsyn_cli.mechanics.poles import finite_poles
from memsyn_cli.prb import PrbLinkage
from memsyn_cli.validation import contact as ct
from memsyn_cli.validation import frame as fr
from memsyn_cli.validation import gaps as gp
from memsyn_cli.validation.model import Contact, HingeValidation, Validation

MAX_CUTS = 6  # a step whose Newton iteration fails (or jumps) is halved up to this many times
POSITION_METHODS = ("burmester-finite", "path-timed", "burmester-infinitesimal")  # budgets in µm (and °)
JUMP_RAD = 0.1  # a step may turn a body by at most this much more (or less) than it turns its PRB link


@dataclass(frozen=True)
class Roles:
    """What drives the mechanism and what it should do, by its PRB names."""

    kind: str  # "fourbar" | "platform"
    primary: str  # the joint whose rotation parameterises the motion
    inputs: tuple[str, ...]  # joints driven by torques (relative rotations)
    path: tuple  # PRB drivers that define the synthesis's motion: ("rot", joint) | ("fix", link, point)
    output_link: str  # function generators: the output; path/guidance: the guided link
    output_point: str | None  # guided point (path, guidance, platform tip)


def roles(prb: PrbLinkage, method: str) -> Roles:
    """Function generators follow their output link; path and guidance four-bars their coupler and its point."""
    if "platform" in prb.links and {"A0", "K", "A0_r"} <= set(prb.joints):
        # Seed §4.1: the synthesis turns leg a about A0 with the tip M held still; the device is
        # driven at three joints of the PRB (A0, K, A0_r), their rotations taken from that motion.
        return Roles("platform", "A0", ("A0", "K", "A0_r"), (("rot", "A0"), ("fix", "platform", "M")),
                     "platform", "M")
    if {"ground", "input", "coupler", "output"} <= set(prb.links) and "D" in prb.joints:
        if method == "freudenstein":
            return Roles("fourbar", "D", ("D",), (("rot", "D"),), "output", None)
        pts = prb.links["coupler"].points
        return Roles("fourbar", "D", ("D",), (("rot", "D"),), "coupler", pts[0] if pts else None)
    raise InputError("kinetostatic validation knows four-bars and the 3-DOF platform; turn it off for this "
                     "mechanism with validation: {enabled: false}", "validation.enabled")


@dataclass
class Model:
    """The device and its PRB linkage, in the drawn frame (µm, rad)."""

    prb: PrbLinkage  # scaled: as drawn
    hinges: list[Hinge]
    names: list[str]  # body names (non-ground, non-virtual links)
    index: dict[str, int]
    bodies: fr.Bodies
    kin: fr.Kinematics
    device: fr.Device
    drivers: list[fr.Constraint]  # the device's drivers
    torque_drivers: list[fr.Constraint]  # the drivers whose multipliers are the reported loads
    path_drivers: list[fr.Constraint]  # the PRB motion's drivers
    polygons: dict = field(default_factory=dict)  # link -> its drawn rigid body (shapely), for the gaps (issue 20)
    arc_tolerance_um: float = 0.0  # the polygons' chord tolerance (the gaps are measured to 2× it)


def _node_xy(prb: PrbLinkage, name: str):
    return prb.joints[name].xy_um if name in prb.joints else prb.points_um[name]


def build(prb: PrbLinkage, hinges: list[Hinge], material, depth_um: float, vspec, r: Roles,
          meshes: dict[str, cr.Mesh] | None = None, spec=None, process=None) -> Model:
    """Bodies at each link's first joint, PRB pins at every joint, one beam chain per hinge
    (`meshes` may replace a hinge's arc, e.g. for the closed-form checks in the tests); with `spec`'s
    `hinges.contact: bearing`, every pin bears on its socket (memsyn_cli.validation.contact)."""
    names = [n for n, l in prb.links.items() if not l.ground and not l.virtual]
    index = {n: i for i, n in enumerate(names)}
    idx = lambda link: index.get(link, fr.GROUND)  # noqa: E731  the ground and only the ground is -1
    refs = np.array([_node_xy(prb, prb.links[n].joints[0]) for n in names], float)
    bodies = fr.Bodies(refs)
    pins = [fr.pin(j, idx(a), idx(b), pj.xy_um, ax) for j, pj in prb.joints.items()
            for a, b in [pj.links] for ax in (0, 1)]
    kin = fr.Kinematics(bodies, pins)
    beams = []
    for h in hinges:
        if meshes and h.joint in meshes:
            ms = [meshes[h.joint]]
        else:
            ms = [cr.mesh(beammod.arc(b.center_um, b.radius_um, b.start_deg, b.sweep_deg, b.width_um, depth_um,
                                      material), vspec.elements_per_beam) for b in h.beams]
        beams += [fr.BeamLink(h.joint, m, idx(h.beam_link[0]), idx(h.beam_link[1])) for m in ms]
    rotd = [fr.joint_rotation(j, idx(prb.joints[j].links[0]), idx(prb.joints[j].links[1])) for j in r.inputs]
    if vspec.actuation == "force":
        f = vspec.force
        if len(r.inputs) != 1:
            raise InputError("a single linear actuator drives a one-input mechanism only; this one has "
                             f"{len(r.inputs)} inputs", "validation.actuation")
        if f.link not in index:
            raise InputError(f"{f.link!r} is not a moving link (links: {', '.join(names)})", "validation.force.link")
        if f.point not in prb.nodes(f.link):
            raise InputError(f"{f.point!r} is not on link {f.link} ({', '.join(prb.nodes(f.link))})",
                             "validation.force.point")
        load = [fr.point_along("force", index[f.link], _node_xy(prb, f.point), math.radians(f.direction_deg))]
        drivers = torque = load
    elif vspec.actuation == "rotation":
        pivots = [fr.pin(j, idx(prb.joints[j].links[0]), idx(prb.joints[j].links[1]), prb.joints[j].xy_um, ax)
                  for j in r.inputs for ax in (0, 1)]
        drivers, torque = rotd + pivots, rotd
    else:
        drivers, torque = rotd, rotd
    path = []
    for d in r.path:
        if d[0] == "rot":
            pj = prb.joints[d[1]]
            path.append(fr.joint_rotation(d[1], idx(pj.links[0]), idx(pj.links[1])))
        else:
            xy = _node_xy(prb, d[2])
            path += [fr.point_along(f"{d[2]}.x", index[d[1]], xy, 0.0),
                     fr.point_along(f"{d[2]}.y", index[d[1]], xy, math.pi / 2)]
    contacts = ct.contacts_of(index, hinges, spec, process) if spec is not None else []
    device = fr.Device(bodies, beams, drivers, ct.Pairs(bodies, contacts) if contacts else None)
    # the drawn bodies, for the gaps between them as they move (without the spec and process: the
    # concentric-circle estimate of each pin's gap, for models built by hand)
    polygons = gp.drawn_bodies(prb, hinges, spec, process) if spec is not None and process is not None else {}
    return Model(prb, hinges, names, index, bodies, kin, device, drivers, torque, path, polygons,
                 spec.layout.arc_tolerance_um if polygons else 0.0)


# ------------------------------------------------------------------------------------------ marching

@dataclass
class Sample:
    t: float  # primary input rotation, rad
    q_prb: np.ndarray
    u: np.ndarray  # device driver values
    state: fr.State


def _grid(prb: PrbLinkage, r: Roles, margin: float, steps: int) -> tuple[np.ndarray, float, float]:
    lo, hi = (math.radians(v) for v in prb.joints[r.primary].range_deg)
    confs = [math.radians(v) for v in prb.joints[r.primary].rotation_deg]
    g = np.r_[np.linspace(margin * lo, margin * hi, steps + 1), confs, lo, hi, 0.0]
    g = np.unique(np.round(g, 14))
    return g, lo, hi


def _prb_at(m: Model, t: float, q0):
    u = np.zeros(len(m.path_drivers))
    u[0] = t
    return m.kin.solve(m.path_drivers, u, q0)


def _device_u(m: Model, q_prb) -> np.ndarray:
    return np.array([m.bodies.constraint(q_prb, c, len(q_prb))[0] for c in m.drivers])


def march(m: Model, grid: np.ndarray) -> tuple[list[Sample], bool]:
    """Equilibrium states from the drawn configuration out to both ends of the grid."""
    nb = 3 * m.bodies.n
    s0 = m.device.solve(np.zeros(len(m.drivers)), np.zeros(m.device.nq), np.zeros(len(m.drivers)))
    if s0 is None:
        return [], False
    base = Sample(0.0, np.zeros(nb), np.zeros(len(m.drivers)), s0)
    ok = True
    out = {0.0: base}
    for direction in (1, -1):
        ts = [t for t in grid if t * direction > 0][::direction]
        hist = [base]
        for t in ts:
            res = _advance(m, hist, t)
            if res is None:
                ok = ok and _prb_at(m, t, hist[-1].q_prb) is None  # the PRB's own end is no failure of the device
                break
            hist = (hist + [res])[-4:]
            out[t] = res
    return [out[k] for k in sorted(out)], ok


def _extrapolate(hist: list[Sample], t: float):
    """Lagrange extrapolation of (q, λ) through the last (up to four) states: a cubic predictor whose
    error is O(h⁴), so the beams' axial stiffness hardly sees its chord error (three Newton iterations
    a step instead of four with a quadratic one)."""
    ts = [h.t for h in hist]
    q = np.zeros_like(hist[-1].state.q)
    lam = np.zeros_like(hist[-1].state.lam)
    for i, h in enumerate(hist):
        w = 1.0
        for j, tj in enumerate(ts):
            if j != i:
                w *= (t - tj) / (ts[i] - tj)
        q += w * h.state.q
        lam += w * h.state.lam
    return q, lam


def _advance(m: Model, hist: list[Sample], t: float, cuts: int = 0) -> Sample | None:
    last = hist[-1]
    q_prb = _prb_at(m, t, last.q_prb)
    if q_prb is None:
        return None
    u = _device_u(m, q_prb)
    guesses = [(last.state.q, last.state.lam)]
    if len(hist) > 1 and len({h.t for h in hist}) == len(hist):
        guesses.insert(0, _extrapolate(hist, t))
    for q0, l0 in guesses:
        st = m.device.solve(u, q0, l0, prev=last.state)  # friction slides from the last state of the march
        if st is not None and _continuous(m, last, q_prb, st):
            return Sample(t, q_prb, u, st)
    if cuts >= MAX_CUTS:
        return None
    mid = _advance(m, hist, 0.5 * (last.t + t), cuts + 1)
    return None if mid is None else _advance(m, (hist + [mid])[-4:], t, cuts + 1)


def _continuous(m: Model, last: Sample, q_prb, st: fr.State) -> bool:
    """Whether a converged state continues the path marched so far: Newton from a far guess may
    land on another equilibrium (a link spun round, a beam snapped through), which is then no
    point of this motion. Over one step each body turns as its PRB link does, give or take what
    the compliance adds; a departure of JUMP_RAD (5.7°, against steps of about 1.6°) in one step
    is a jump, and the step is cut instead. A jump that survives every cut ends the march
    (validation-converged fails): the device snaps there."""
    b = m.bodies
    for k in range(b.n):
        dev = b.angle(st.q, k) - b.angle(last.state.q, k)
        prb = b.angle(q_prb, k) - b.angle(last.q_prb, k)
        if not abs(dev - prb) <= JUMP_RAD:
            return False
    return True


# ------------------------------------------------------------------------------------------ measures

def _strain(m: Model, st: fr.State) -> np.ndarray:
    me = m.device.mesh
    return np.abs(st.N) / me.EA + me.width / 2 * np.maximum(np.abs(st.M1), np.abs(st.M2)) / me.EI


def _relative(m: Model, q, a: int, b: int, J) -> tuple[np.ndarray, float]:
    """Displacement of J carried by body b, seen from body a's frame, and the rotation θ_b − θ_a."""
    xa, xb = m.bodies.world(q, a, J), m.bodies.world(q, b, J)
    ta, tb = m.bodies.angle(q, a), m.bodies.angle(q, b)
    return fr.rot(-ta) @ (xb - xa), tb - ta


def _prb_loads(m: Model, h_k: dict[str, float], q_prb) -> np.ndarray:
    """Σ_j k_j θ_j ∂θ_j/∂u_i for each reported driver i (virtual work of the PRB springs)."""
    try:
        D = m.kin.jacobian(q_prb, m.torque_drivers)  # dq/du, exact
    except np.linalg.LinAlgError:
        raise InputError("the actuator does not drive the linkage here (its direction is normal to the motion "
                         "of its point, or a dead point): choose another point or direction",
                         "validation.force" if len(m.torque_drivers) == 1 and m.torque_drivers[0].name == "force"
                         else "validation.actuation") from None
    out = np.zeros(len(m.torque_drivers))
    for j, pj in m.prb.joints.items():
        a, b = m.index.get(pj.links[0], fr.GROUND), m.index.get(pj.links[1], fr.GROUND)
        th = m.bodies.angle(q_prb, b) - m.bodies.angle(q_prb, a)
        dth = (D[3 * b + 2] if b >= 0 else 0.0) - (D[3 * a + 2] if a >= 0 else 0.0)
        out += h_k.get(j, 0.0) * th * dth
    return out


def _wrap_deg(x):
    return np.degrees(np.remainder(np.asarray(x, float) + np.pi, 2 * np.pi) - np.pi)


def targets(spec, kinematics: dict, m: Model, r: Roles, scale: float, samples: list[Sample]):
    """The spec's targets at the steps: (angle error deg per step or None, point error µm per step or None)."""
    syn = spec.synthesis
    ref = m.prb.configurations[m.prb.reference]
    t = np.array([s.t for s in samples])
    ang = np.array([m.bodies.angle(s.state.q, m.index[r.output_link]) for s in samples])
    nan = np.full(len(samples), np.nan)
    conf_t = np.radians(m.prb.joints[r.primary].rotation_deg)
    at_conf = [int(np.argmin(np.abs(t - c))) for c in conf_t]
    if syn.method == "freudenstein" and r.kind == "fourbar":
        D, L, E, M = (np.asarray(ref[k]) for k in "DLEM")
        # link angles = the function's angles + offsets (π for a link the synthesis turned by 180°)
        off = kinematics.get("link_angle_offset_deg") or {}
        o_in, o_out = math.radians(off.get("input", 0.0)), math.radians(off.get("output", 0.0))
        phi0, psi0 = math.atan2(*(L - D)[::-1]) - o_in, math.atan2(*(E - M)[::-1]) - o_out
        psi = psi0 + ang
        if syn.function is not None:
            from memsyn_cli.kinematics.freudenstein import FunctionMap

            fr_ = kinematics.get("function") or {}
            starts = [math.radians(fr_[k][0]) if k in fr_ else None for k in ("phi_range_deg", "psi_range_deg")]
            fmap = FunctionMap(syn.function, *starts)
            mid = 0.5 * (fmap.phis + fmap.phif)
            phi = phi0 + t
            phi = phi + 2 * np.pi * np.round((mid - phi) / (2 * np.pi))
            # the spec's function only inside its own x range: the range margin beyond it judges strain and
            # contact, not the target (a function need not be defined there: x**1.5 below x = 0)
            lo, hi = sorted((fmap.phis, fmap.phif))
            inside = (phi >= lo - 1e-9) & (phi <= hi + 1e-9)
            err = np.full(len(phi), np.nan)
            # the range's own ends are steps now (issue 20): rounding must not carry them past x's range
            err[inside] = _wrap_deg(psi[inside] - fmap.psi_of_phi(np.clip(phi[inside], lo, hi)))
            return err, None
        pairs = np.radians(np.asarray(syn.precision_pairs_deg, float))
        err = nan.copy()
        for k, i in enumerate(at_conf):
            err[i] = _wrap_deg(psi[i] - pairs[k, 1])
        return err, None
    if syn.method == "freudenstein" and r.kind == "platform":
        # the seed measures ψ clockwise in the layout (memsyn_cli.kinematics.freudenstein._platform):
        # the platform's layout rotation that the pair asks is −(ψ_k − ψ_ref)
        pairs = np.radians(np.asarray(syn.precision_pairs_deg, float))
        err = nan.copy()
        for k, i in enumerate(at_conf):
            err[i] = _wrap_deg(ang[i] + (pairs[k, 1] - pairs[m.prb.reference, 1]))
        return err, None
    pt = r.output_point
    if pt is None:
        return None, None
    P0 = np.asarray(m.prb.points_um[pt])
    P = np.array([m.bodies.world(s.state.q, m.index[r.output_link], P0) for s in samples])
    if syn.method == "burmester-finite":
        aerr, perr = nan.copy(), nan.copy()
        a_ref = syn.poses[m.prb.reference].angle_deg
        for k, i in enumerate(at_conf):
            p = syn.poses[k]
            perr[i] = float(np.hypot(*(P[i] - scale * np.array([p.x_um, p.y_um]))))
            aerr[i] = float(_wrap_deg(ang[i] - math.radians(p.angle_deg - a_ref)))
        return aerr, perr
    if syn.method == "path-timed":
        perr = nan.copy()
        for k, i in enumerate(at_conf):
            p = syn.points[k]
            perr[i] = float(np.hypot(*(P[i] - scale * np.array([p.x_um, p.y_um]))))
        return None, perr
    sel = kinematics.get("selected_point") or {}
    if sel.get("center_um") is not None and sel.get("radius_um") is not None:  # an arc generator
        c = scale * np.asarray(sel["center_um"], float)
        return None, np.abs(np.hypot(*(P - c).T) - scale * float(sel["radius_um"]))
    if sel.get("line_direction_deg") is not None:  # the Ball point: a straight-line generator
        a = math.radians(sel["line_direction_deg"])
        d = P - scale * np.asarray(sel["xy_um"], float)
        return None, np.abs(d[:, 1] * math.cos(a) - d[:, 0] * math.sin(a))
    return None, None


def measure(m: Model, samples: list[Sample], ok: bool, spec, kinematics: dict, r: Roles, scale: float,
            motion: tuple[float, float], material) -> Validation:
    vs = spec.validation
    t = np.array([s.t for s in samples])
    inside = (t >= motion[0] - 1e-12) & (t <= motion[1] + 1e-12)
    nb = 3 * m.bodies.n
    kmap = {h.joint: h.rotational_stiffness_uNum_per_rad for h in m.hinges}
    lam = np.array([s.state.lam[:len(m.torque_drivers)] for s in samples])
    prb_load = np.array([_prb_loads(m, kmap, s.q_prb) for s in samples])
    out_i = m.index[r.output_link]
    ang_dev = np.array([m.bodies.angle(s.state.q, out_i) for s in samples])
    ang_prb = np.array([m.bodies.angle(s.q_prb, out_i) for s in samples])
    curves = {"input_deg": np.degrees(t).tolist(), "in_motion": inside.tolist(),
              "inputs": list(r.inputs) if vs.actuation != "force" else ["force"],
              "driver_values": [s.u[:len(m.torque_drivers)].tolist() for s in samples],
              "output_link": r.output_link,
              "output_rotation_deg": {"device": np.degrees(ang_dev).tolist(), "prb": np.degrees(ang_prb).tolist()},
              "load": {"device": lam.tolist(), "prb": prb_load.tolist(),
                       "unit": "µN" if vs.actuation == "force" else "µN·µm"}}
    v = dict(method="corotational-frame", actuation=vs.actuation, steps=len(samples), converged=ok,
             inputs=curves["inputs"], strain_limit=material.strain_limit,
             input_range_deg=(float(np.degrees(t.min())), float(np.degrees(t.max()))),
             motion_range_deg=(math.degrees(motion[0]), math.degrees(motion[1])))
    dev_err = np.degrees(ang_dev - ang_prb)
    pe = None
    if r.output_point is not None:
        P0 = np.asarray(m.prb.points_um[r.output_point])
        Pd = np.array([m.bodies.world(s.state.q, out_i, P0) for s in samples])
        Pp = np.array([m.bodies.world(s.q_prb, out_i, P0) for s in samples])
        pe = np.hypot(*(Pd - Pp).T)
        curves["point"] = {"name": r.output_point, "device": Pd.tolist(), "prb": Pp.tolist(), "error_um": pe.tolist()}
    if r.kind == "platform" or spec.synthesis.method == "freudenstein":
        v["function_error_deg_max"] = float(np.max(np.abs(dev_err[inside])))
    if pe is not None:
        v["path_error_um_max"] = float(np.max(pe[inside]))
        v["pose_angle_error_deg_max"] = float(np.max(np.abs(dev_err[inside])))
    curves["output_error_deg"] = dev_err.tolist()
    aerr, perr = targets(spec, kinematics, m, r, scale, samples)
    budget = {}
    if aerr is not None:
        sel = aerr[inside]
        sel = sel[np.isfinite(sel)]
        v["target_error_deg_max"] = float(np.max(np.abs(sel))) if len(sel) else None
        curves["target_error_deg"] = [None if not np.isfinite(x) else float(x) for x in aerr]
    if perr is not None:
        sel = perr[inside]
        sel = sel[np.isfinite(sel)]
        v["target_error_um_max"] = float(np.max(sel)) if len(sel) else None
        curves["target_error_um"] = [None if not np.isfinite(x) else float(x) for x in perr]
    if spec.synthesis.method == "freudenstein":
        budget["target_error_deg_max"] = spec.synthesis.max_structural_error_deg
    elif spec.synthesis.method in POSITION_METHODS:  # issue 18: position tasks have budgets too
        if perr is not None:
            budget["target_error_um_max"] = spec.synthesis.max_position_error_um
        if aerr is not None:
            budget["target_error_deg_max"] = spec.synthesis.max_angle_error_deg
    key = "input_force_uN_max" if vs.actuation == "force" else "input_torque_uNum_max"
    v[key] = float(np.max(np.abs(lam)))
    big = np.abs(prb_load) >= 1e-3 * max(float(np.max(np.abs(prb_load))), 1e-300)
    if np.any(big):
        ratio = lam[big] / prb_load[big]
        v["torque_ratio_to_prb"] = (float(ratio.min()), float(ratio.max()))

    # hinges: rotation, strain, drift, gaps
    strains = np.array([_strain(m, s.state) for s in samples])  # (steps, E)
    hv, gaps_all = [], {}
    geo = _gaps(m, samples)
    by_pair = {} if geo is None else {p.joint or f"{p.a}–{p.b}": geo.gap_um[:, k] for k, p in enumerate(geo.pairs)}
    for h in m.hinges:
        ks = [k for k, bl in enumerate(m.device.beams) if bl.joint == h.joint]  # a multi-beam hinge has several
        a, b = m.index.get(h.beam_link[0], fr.GROUND), m.index.get(h.beam_link[1], fr.GROUND)
        J = np.asarray(h.joint_xy_um)
        rel = [_relative(m, s.state.q, a, b, J) for s in samples]
        th = np.array([x[1] for x in rel])
        th_prb = np.array([m.bodies.angle(s.q_prb, b) - m.bodies.angle(s.q_prb, a) for s in samples])
        disp = np.array([x[0] for x in rel])
        poles = finite_poles(J, disp, th)
        big_rot = np.abs(th) >= 0.5 * max(float(np.max(np.abs(th))), 1e-300)
        drift = np.hypot(*(poles - J).T)
        drift = drift[big_rot & np.isfinite(drift)]
        pa, pb = m.index.get(h.pin_link, fr.GROUND), m.index.get(h.socket_link, fr.GROUND)
        sep = np.array([np.hypot(*(m.bodies.world(s.state.q, pa, J) - m.bodies.world(s.state.q, pb, J)))
                        for s in samples])
        # the gap between the moved pin and socket bodies (gaps.py); without the drawn polygons (a model built
        # by hand) the concentric-circle estimate: socket radius − pin radius − |pin centre − socket centre|
        gap = by_pair.get(h.joint, h.gap_um - sep)
        if h.profiles or h.joint in by_pair:  # a multi-beam hinge has no pin; its bodies still have a gap
            gaps_all[h.joint] = gap
        peak = [float(strains[:, m.device.slices[k]].max()) for k in ks]
        k = ks[int(np.argmax(peak))]  # the beam that strains most: its strain along the beam is reported
        es = strains[:, m.device.slices[k]]
        i_pk = int(np.argmax(es.max(1)))
        mesh = m.device.beams[k].mesh
        seg = np.hypot(*np.diff(mesh.X, axis=0).T)
        s_mid = np.cumsum(seg) - seg / 2
        hv.append(HingeValidation(
            joint=h.joint, rotation_deg_range=(float(np.degrees(th.min())), float(np.degrees(th.max()))),
            prb_rotation_deg_range=(float(np.degrees(th_prb.min())), float(np.degrees(th_prb.max()))),
            peak_strain=float(es.max()), center_drift_um_max=float(drift.max()) if len(drift) else None,
            min_gap_um=float(gap.min()) if h.joint in gaps_all else h.gap_um, joint_separation_um_max=float(sep.max()),
            peak_step=i_pk, min_gap_step=int(np.argmin(gap)) if h.joint in gaps_all else None,
            strain_along_beam=es[i_pk].tolist(), beam_s_um=s_mid.tolist()))
    bearing = None
    if m.device.contacts:
        bearings = ct.report([s.state for s in samples], m.device.contacts, t)
        bearing = ct.bearing_check(bearings, inside)
        by = {b.joint: b for b in bearings}
        for i, h in enumerate(hv):
            b = by.get(h.joint)
            if b is None:  # a hinge without pin and socket (multi-beam) has no bearing
                continue
            f = np.asarray(b.force_uN)
            k = int(np.argmax(f))
            hv[i] = h.model_copy(update={"contact_force_uN_max": float(f[k]), "bearing_angle_deg": b.angle_deg[k],
                                         "sliding_um": float(max(b.sliding_um))})
        curves["bearing"] = {b.joint: {"force_uN": b.force_uN, "normal_uN": b.normal_uN,
                                       "friction_uN": b.friction_uN, "angle_deg": b.angle_deg, "on_end": b.on_end,
                                       "offset_um": b.offset_um, "sliding_um": b.sliding_um} for b in bearings}
    # bodies that are not joined have a gap too (keyed "a–b"); a bearing pin's joint has its gap away from its
    # pin and socket (_gaps): every gap is judged
    gaps_all |= {k: g for k, g in by_pair.items() if k not in gaps_all and "–" in k}
    curves["gap_um"] = {j: g.tolist() for j, g in gaps_all.items()}
    curves["peak_strain"] = strains.max(1).tolist()
    v["hinges"] = hv
    v["peak_strain_max"] = float(strains.max())
    v["min_gap_um"] = float(min((g.min() for g in gaps_all.values()), default=min(h.gap_um for h in m.hinges)))
    v["min_gap_at"] = _gap_at(gaps_all, t, geo)
    # first contact, marching out from the drawn configuration (index of the drawn one: t = 0)
    i0 = int(np.argmin(np.abs(t)))
    order = sorted(range(len(t)), key=lambda i: (abs(t[i]), i))
    contact = None
    for i in order:
        closed = [j for j, g in gaps_all.items() if g[i] <= 0]
        if closed:
            contact = Contact(step=i, joint=closed[0], input_deg=float(math.degrees(t[i])),
                              xy_um=_place(m, samples[i], geo, closed[0]) if m.device.contacts else None)
            break
    v["contact"] = contact
    contact_inside = any(g[i] <= 0 for g in gaps_all.values() for i in range(len(t)) if inside[i])
    v["ranges"] = _ranges(v, t, inside, spec, kinematics, r)
    v["shapes"] = _shapes(m, samples, [int(np.argmin(t)), i0, int(np.argmax(t))])
    v["curves"] = curves
    v["budget"] = budget
    val = Validation(**v)
    return val.model_copy(update={"checks": _checks(val, contact_inside, budget, material, bearing)})


def _gaps(m: Model, samples: list[Sample]):
    """Every two drawn bodies' gap at every step (memsyn_cli.validation.gaps), None without the polygons; the
    two bodies a bearing pin joins away from its pin and socket (gaps.bearing_region taken out of both: that
    contact is modelled and judged by memsyn_cli.validation.contact)."""
    if not m.polygons:
        return None
    q = np.array([s.state.q[:3 * m.bodies.n] for s in samples])
    return gp.measure(m.polygons, m.index, m.bodies.refs, q, gp.pairs_of(m.polygons, m.hinges), m.arc_tolerance_um,
                      cut=_bearing_cut(m))


def _place(m: Model, sample: Sample, geo, key: str) -> tuple[float, float] | None:
    """Where the pair `key` (a joint, or "a–b") meets at `sample`, as _gaps measures it (None without polygons)."""
    pair = None if geo is None else next((p for p in geo.pairs if (p.joint or f"{p.a}–{p.b}") == key), None)
    if pair is None:
        return None
    return gp.place(m.polygons, m.index, m.bodies.refs, sample.state.q[:3 * m.bodies.n], pair, cut=_bearing_cut(m))


def _bearing_cut(m: Model) -> dict:
    """joint -> its bearing pin's region (gaps.bearing_region), for every bearing pin of the model."""
    by_joint = {h.joint: h for h in m.hinges}
    return {c.joint: gp.bearing_region(by_joint[c.joint], m.arc_tolerance_um) for c in m.device.contacts}


def _gap_at(gaps_all: dict, t: np.ndarray, geo) -> dict | None:
    """Where and when the smallest gap is: the joint (pin and socket) or the two bodies, the step, the primary
    input's rotation there, and how it is measured."""
    if not gaps_all:
        return None
    key = min(gaps_all, key=lambda k: float(np.min(gaps_all[k])))
    i = int(np.argmin(gaps_all[key]))
    out = {"joint" if "–" not in key else "bodies": key, "gap_um": float(gaps_all[key][i]), "step": i,
           "input_deg": float(math.degrees(t[i])), "measure": "polygons" if geo is not None else "concentric circles"}
    if geo is not None and geo.where_um is not None and math.isclose(float(np.min(geo.gap_um)), float(gaps_all[key][i])):
        out["xy_um"] = list(geo.where_um)
    return out


def _ranges(v: dict, t: np.ndarray, inside: np.ndarray, spec, kinematics: dict, r: Roles) -> dict:
    """Which input range each reported figure covers (issue 20): {figure: {range_deg: [lo, hi] of the primary
    input's rotation from the drawn configuration, covers: what that range is}}."""
    motion = [float(np.degrees(t[inside].min())), float(np.degrees(t[inside].max()))] if inside.any() else [0.0, 0.0]
    solved = list(v["input_range_deg"])
    fn = kinematics.get("function") or {}
    if spec.synthesis.method == "freudenstein" and fn.get("x_range") and r.kind == "fourbar":
        what = (f"the spec's whole input range, x in [{fn['x_range'][0]:g}, {fn['x_range'][1]:g}] mapped to φ "
                f"{fn['phi_range_deg'][0]:g}..{fn['phi_range_deg'][1]:g}°")
    elif spec.synthesis.method == "freudenstein":
        what = "the motion from the first precision pair to the last (the targets at the pairs)"
    elif spec.synthesis.method in POSITION_METHODS:
        what = "the synthesis's whole motion through the poses or points, sampled between them (targets at them)"
    else:
        what = "the synthesis's motion"
    margin = f"the motion × the range margin, as far as the linkage assembles ({len(t)} steps)"
    out = {}
    for key in ("target_error_deg_max", "target_error_um_max", "function_error_deg_max", "path_error_um_max",
                "pose_angle_error_deg_max"):
        if v.get(key) is not None:
            out[key] = {"range_deg": motion, "covers": what}
    for key in ("peak_strain_max", "min_gap_um", "input_torque_uNum_max", "input_force_uN_max", "torque_ratio_to_prb"):
        if v.get(key) is not None:
            out[key] = {"range_deg": solved, "covers": margin}
    out["hinges.rotation_deg_range"] = {"range_deg": solved, "covers": margin}
    return out


def _shapes(m: Model, samples: list[Sample], idx: list[int]) -> dict:
    out = {"steps": idx, "bodies": {}, "beams": {}}
    for i in idx:
        st = samples[i].state
        out["bodies"][str(i)] = {n: st.q[3 * k:3 * k + 3].tolist() for n, k in m.index.items()}
        xy = m.device.X + st.nodes[:, :2]
        out["beams"][str(i)] = {}
        base = 0
        for bl in m.device.beams:
            n = len(bl.mesh.X)
            out["beams"][str(i)][bl.joint] = xy[base:base + n].round(6).tolist()
            base += n
    out["refs"] = {n: m.bodies.refs[k].tolist() for n, k in m.index.items()}
    return out


def _position_check(v: Validation, budget: dict):
    """validation-target of a position task: the guided point within max_position_error_um of every target
    (and, for guidance, the body's angle within max_angle_error_deg), the drawn device against the spec."""
    parts, ok = [], True
    if v.target_error_um_max is not None:
        lim = budget["target_error_um_max"]
        ok = ok and v.target_error_um_max <= lim
        parts.append(f"the drawn device's guided point misses the spec's targets by up to {v.target_error_um_max:.3g} µm "
                     f"(budget {lim:g} µm, synthesis.max_position_error_um)")
    if "target_error_deg_max" in budget and v.target_error_deg_max is not None:
        lim = budget["target_error_deg_max"]
        ok = ok and v.target_error_deg_max <= lim
        parts.append(f"its body angle by up to {v.target_error_deg_max:.3g}° (budget {lim:g}°, "
                     "synthesis.max_angle_error_deg)")
    return check("validation-target", ok, f"{'; '.join(parts)} ({v.actuation}-driven; the device departs from its "
                 f"PRB linkage by up to {v.path_error_um_max or 0:.3g} µm)")


def _checks(v: Validation, contact_inside: bool, budget: dict, material, bearing=None) -> list:
    """`bearing`: with bearing pins, their validation-contact (memsyn_cli.validation.contact.bearing_check);
    the gaps are then validation-gap's."""
    out = [check("validation-converged", v.converged,
                 f"the device reached equilibrium at all {v.steps} steps over input "
                 f"[{v.input_range_deg[0]:.2f}, {v.input_range_deg[1]:.2f}]°" if v.converged else
                 f"the device model stops converging after input [{v.input_range_deg[0]:.2f}, "
                 f"{v.input_range_deg[1]:.2f}]°: it cannot follow the linkage there (a snap or a locked joint)")]
    if "target_error_um_max" in budget and v.target_error_um_max is not None:
        out.append(_position_check(v, budget))
    elif "target_error_deg_max" in budget and v.target_error_deg_max is not None:
        lim = budget["target_error_deg_max"]
        out.append(check("validation-target", v.target_error_deg_max <= lim,
                         f"the drawn device misses the spec's target by up to {v.target_error_deg_max:.3g}° "
                         f"({v.actuation}-driven; its PRB linkage by {v.function_error_deg_max:.3g}°); "
                         f"budget {lim:g}° (synthesis.max_structural_error_deg)"))
    worst = max(v.hinges, key=lambda h: h.peak_strain)
    out.append(check("validation-strain", v.peak_strain_max <= material.strain_limit,
                     f"peak strain {v.peak_strain_max:.3%} (joint {worst.joint}, axial and bending under the "
                     f"joint forces) over the motion × margin; limit {material.strain_limit:.2%}", worst.joint))
    if bearing is not None:  # the bearing pins bear by design; the rest of every two bodies keeps a gap
        return out + [bearing, _contact_check(v, contact_inside, bearing=frozenset(v.curves.get("bearing", ())))]
    return out + [_contact_check(v, contact_inside)]


def _contact_check(v: Validation, contact_inside: bool, *, bearing: frozenset[str] | None = None):
    """No two rigid bodies touch anywhere over the motion × margin (issue 20: the margin is the hard stop the
    model does not contain): validation-contact; with bearing pins (`bearing`: their joints) validation-gap,
    the two bodies a pin joins judged away from its pin and socket (their contact is validation-contact's),
    the place of the smallest gap named."""
    c, at = v.contact, v.min_gap_at or {}
    away = lambda j: "two bodies away from its pin and socket" if j in bearing else "two bodies"  # noqa: E731
    if "joint" not in at:
        where = f"bodies {at.get('bodies', '?')}"
    else:
        where = f"joint {at['joint']} " + (f"(its {away(at['joint'])})" if bearing is not None else "(pin and socket)")
    if bearing is not None and at.get("xy_um") is not None:
        where += f" at ({at['xy_um'][0]:.1f}, {at['xy_um'][1]:.1f}) µm (drawn frame, moved)"
    what = "pin-socket gap" if at.get("measure") != "polygons" else "gap between the moved bodies' polygons"
    gap = at.get("gap_um", v.min_gap_um)
    detail = (f"smallest {what} {gap:.2f} µm, {where} at input {at.get('input_deg', 0.0):+.2f}° (step "
              f"{at.get('step', 0)}), over input [{v.input_range_deg[0]:.2f}, {v.input_range_deg[1]:.2f}]° (the motion "
              f"[{v.motion_range_deg[0]:.2f}, {v.motion_range_deg[1]:.2f}]° × the range margin)")
    if c:
        if "–" in c.joint:
            what = f"bodies {c.joint} meet"
        else:
            what = f"joint {c.joint}'s " + (f"{away(c.joint)} meet" if bearing is not None else "pin meets its socket")
        if bearing is not None and c.xy_um is not None:
            what += f" at ({c.xy_um[0]:.1f}, {c.xy_um[1]:.1f}) µm"
        detail += (f"; {what} at input {c.input_deg:+.2f}°"
                   + (" inside the motion" if contact_inside else " in the margin beyond the motion"))
    name = "validation-contact" if bearing is None else "validation-gap"
    return check(name, c is None, detail, c.joint if c else None)
