"""The drawn device's in-plane modes about its rest state (issue "A device you can drive and sign off").

The model is the validation's (memsyn_cli.validation.frame): every hinge beam as straight elements, every
link a rigid body carrying its beams' end nodes, the anchor clamped, no driver (the actuator's own
stiffness is not part of the device). About the undeformed rest state the co-rotational tangent is the
linear frame element's stiffness, so the modes solve the generalised eigenproblem

    K φ = ω² M φ,    K = Σ Gₑᵀ kₑ Gₑ,    M = Σ Gₑᵀ mₑ Gₑ + Σ_bodies M_b,

with kₑ, mₑ the planar Euler–Bernoulli (Timoshenko where the mesh has a shear rigidity) frame element's
stiffness and consistent mass (Przemieniecki, Theory of Matrix Structural Analysis, 1968, §11: axial
ρAL/6·[2 1; 1 2], bending ρAL/420·[156 22L 54 −13L; …]) and Gₑ the map from the device's dofs to the
element's end displacements (a node on a body moves as u_b + θ_b × (X − X_b)). Each rigid body's mass
and inertia come from its drawn polygons and the etch depth (shapely areas and second moments of
area, exact for polygons).

Units: µm, µN, kg, s — consistent (1 µN = 1 kg·µm/s²), so ω² = K/M is in s⁻² with masses in kg
(ρ [kg/m³] × 1e−18 per µm³) and inertias in kg·µm².

Independent checks (tests/test_validation_modal.py): a cantilever against Euler–Bernoulli's
f₁ = 1.8751²/(2π)·√(EI/(ρAL⁴)); a rigid body on one curved-beam hinge, its centroid on the hinge's
elastic centre, against √(k/I)/(2π) from the hinge's own rotational stiffness; a four-bar's mechanism
mode against the one-degree-of-freedom Rayleigh figure √(K_eff/I_eff)/(2π) from the PRB linkage's
velocity ratios (K_eff = Σ kⱼ (dθⱼ/dφ)², I_eff = Σ m v_G² + I_G ω² per unit input rate, DESIGN.md §6b).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from memsyn_cli.spec.base import Strict
from memsyn_cli.validation import frame as fr

SILICON_DENSITY_KG_M3 = 2329.0  # single-crystal silicon at room temperature (Hull, Properties of Crystalline Silicon, 1999)
UM3 = 1e-18  # m³ per µm³


@dataclass(frozen=True)
class Rigid:
    """A rigid body's mass (kg), centroid (µm) and inertia about its centroid (kg·µm²)."""

    mass: float
    centroid: np.ndarray
    inertia: float


def polygon_inertia(polys, depth_um: float, density: float = SILICON_DENSITY_KG_M3) -> Rigid:
    """Mass, centroid and centroidal polar inertia of a prism of shapely polygons (polygons.moments)."""
    from memsyn_cli.validation.polygons import moments

    A, Sx, Sy, Ixx, Iyy, _ = moments(polys)
    if A <= 0:
        raise ValueError("a rigid body without area")
    cx, cy = Sx / A, Sy / A
    rho = density * UM3 * depth_um  # kg per µm² of drawn area
    Jc = (Ixx + Iyy) - A * (cx * cx + cy * cy)
    return Rigid(rho * A, np.array([cx, cy]), rho * Jc)


def _element_matrices(mesh, Xa: np.ndarray, Xb: np.ndarray, density: float):
    """Global (E, 6, 6) stiffness and consistent mass of planar frame elements (u, v, θ at each end)."""
    d = Xb - Xa
    L = np.hypot(d[:, 0], d[:, 1])
    c, s = d[:, 0] / L, d[:, 1] / L
    EI, EA = mesh.EI, mesh.EA
    phi = np.where(np.isfinite(mesh.GA), 12 * EI / (np.where(np.isfinite(mesh.GA), mesh.GA, 1.0) * L * L), 0.0)
    E = len(L)
    k = np.zeros((E, 6, 6))
    a = EA / L
    k[:, 0, 0] = k[:, 3, 3] = a
    k[:, 0, 3] = k[:, 3, 0] = -a
    b = EI / ((1 + phi) * L**3)
    blk = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], float)
    Ls = np.stack([np.ones(E), L, np.ones(E), L], 1)  # scale rows/cols carrying θ by L
    kb = b[:, None, None] * blk[None] * Ls[:, :, None] * Ls[:, None, :]
    kb[:, 1, 1] += (b * phi * L * L)
    kb[:, 3, 3] += (b * phi * L * L)
    kb[:, 1, 3] -= (b * phi * L * L)
    kb[:, 3, 1] -= (b * phi * L * L)
    idx = np.array([1, 2, 4, 5])
    k[:, idx[:, None], idx[None, :]] = kb
    rhoA = density * UM3 * mesh.depth_um * mesh.width  # kg/µm
    m = np.zeros((E, 6, 6))
    ma = rhoA * L / 6
    m[:, 0, 0] = m[:, 3, 3] = 2 * ma
    m[:, 0, 3] = m[:, 3, 0] = ma
    mblk = np.array([[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], float)
    m[:, idx[:, None], idx[None, :]] = (rhoA * L / 420)[:, None, None] * mblk[None] * Ls[:, :, None] * Ls[:, None, :]
    R = np.zeros((E, 6, 6))  # local = R · global
    for o in (0, 3):
        R[:, o, o], R[:, o, o + 1], R[:, o + 1, o], R[:, o + 1, o + 1] = c, s, -s, c
        R[:, o + 2, o + 2] = 1.0
    Rt = np.transpose(R, (0, 2, 1))
    return Rt @ k @ R, Rt @ m @ R


def node_map(device: fr.Device) -> np.ndarray:
    """G (3·nodes, nq): each node's (u_x, u_y, θ) from the device's dofs (bodies' and free nodes')."""
    return fr.node_map(device, lambda r: [[1, 0, -r[1]], [0, 1, r[0]], [0, 0, 1]])


def body_mass(rigid: Rigid, ref: np.ndarray) -> np.ndarray:
    """A rigid body's 3×3 mass matrix in its reference point's dofs (u_x, u_y, θ)."""
    cx, cy = rigid.centroid - ref
    m = rigid.mass
    return np.array([[m, 0, -m * cy], [0, m, m * cx], [-m * cy, m * cx, rigid.inertia + m * (cx * cx + cy * cy)]])


@dataclass(frozen=True)
class Modes:
    frequencies_Hz: np.ndarray  # ascending
    shapes: np.ndarray  # (nq, n) mass-normalised
    K: np.ndarray
    M: np.ndarray
    G: np.ndarray  # node_map of the device: each node's displacement from the dofs


def modes(device: fr.Device, rigid: dict[int, Rigid], density: float = SILICON_DENSITY_KG_M3,
          count: int = 6) -> Modes:
    """The first `count` in-plane modes of the device about its rest state (the module docstring).

    Parameters
    ----------
    device : the validation's frame.Device (bodies, beams; drivers are ignored)
    rigid : body index -> its mass and inertia (polygon_inertia of its drawn polygons)
    density : kg/m³ of the beams
    """
    ke, me = _element_matrices(device.mesh, device.X[device.ea], device.X[device.eb], density)
    G = node_map(device)
    nodes = np.c_[device.ea, device.eb]
    rows = (3 * nodes[:, :, None] + np.arange(3)).reshape(len(nodes), 6)
    Ge = G[rows]  # (E, 6, nq)
    K = np.einsum("eai,eab,ebj->ij", Ge, ke, Ge, optimize=True)  # by pairs (tensordot): 10x the one-pass sum
    M = np.einsum("eai,eab,ebj->ij", Ge, me, Ge, optimize=True)
    for b, r in rigid.items():
        M[3 * b:3 * b + 3, 3 * b:3 * b + 3] += body_mass(r, device.bodies.refs[b])
    import scipy.linalg  # here: design.json readers import this module for its record only

    count = min(count, device.nq)
    w2, V = scipy.linalg.eigh(K, M, subset_by_index=[0, count - 1])
    return Modes(np.sqrt(np.maximum(w2, 0.0)) / (2 * math.pi), V, K, M, G)


# ------------------------------------------------------------------------------------- the device

MECHANISM_SHARE = 0.5  # a mechanism mode's body motion lies at least this much in the PRB motion's span


def classify(share: list[float], dof: int) -> list[str]:
    """Each mode's kind from its share of the PRB motion: a device of `dof` degrees of freedom has `dof`
    mechanism modes, the ones whose body motion lies most in the PRB motion's span (each at least
    MECHANISM_SHARE); every other mode is parasitic, whatever part of its motion also lies in that span. (By
    the share alone, a stiff mode of the hinges' own translation that moves the bodies partly along the PRB
    motion was taken for a second mechanism mode of a one-degree-of-freedom device, and the highest "mechanism"
    mode then set the ratio: function_log10's linkage #6 at 5x with leaves at E, L, M, share 0.73 at 148 kHz
    beside the mechanism's 0.9993 at 1.49 kHz, ratio 0.07 instead of 7.1.)"""
    top = sorted(range(len(share)), key=lambda k: -share[k])[:dof]
    return ["mechanism" if k in top and share[k] >= MECHANISM_SHARE else "parasitic" for k in range(len(share))]


class DeviceModes(Strict):
    """design.json `modal`: the drawn device's first in-plane modes and what they are."""

    frequencies_Hz: list[float]
    kinds: list[str]  # "mechanism" (the PRB motion) or "parasitic"
    mechanism_share: list[float]  # each mode's body motion in the PRB motion's span (mass-weighted, 0..1)
    mechanism_mode_Hz: float  # the highest of its mechanism modes (one per degree of freedom: `classify`)
    parasitic_mode_Hz: float | None  # the first parasitic mode
    parasitic_ratio: float | None  # parasitic / mechanism
    effective_stiffness: float | None  # Σ kⱼ (dθⱼ/dφ)² of the PRB springs, µN·µm/rad (one input only)
    effective_inertia: float | None  # Σ m v_G² + I_G ω² per unit input rate, kg·µm² (one input only)
    rayleigh_Hz: float | None  # √(K_eff/I_eff)/2π: the PRB's own estimate of the mechanism mode
    # the first SHAPES mode shapes, for pictures: each link's (u_x, u_y, θ) about its reference point and every
    # beam node's (u_x, u_y), scaled so that the largest displacement of the device is 1 (θ in rad per that)
    shapes: list[dict] = []
    refs_um: dict[str, tuple[float, float]] = {}  # each link's reference point (drawn frame)
    nodes_um: list[tuple[float, float]] = []  # the beam nodes at rest, in the device's order
    beam_nodes: dict[str, list[int]] = {}  # joint -> its beams' node index ranges [start, stop) (flattened pairs)
    # the first out-of-plane modes (memsyn_cli.validation.out_of_plane: the beams' out-of-plane bending and
    # torsion, the links' mass and tilt inertia): all parasitic, the mechanism moves in the plane
    out_of_plane_Hz: list[float] = []
    out_of_plane_ratio: float | None = None  # the first out-of-plane mode / the mechanism mode


SHAPES = 3  # mode shapes kept for pictures


def rigid_bodies(names: list[str], polygons: dict, depth_um: float, density: float) -> dict[int, Rigid]:
    """Each moving link's mass and inertia from its drawn polygons (link name -> shapely geometry)."""
    return {i: polygon_inertia(polygons[n], depth_um, density) for i, n in enumerate(names) if n in polygons}


def device_modes(model, polygons: dict, depth_um: float, *, inputs: tuple[str, ...],
                 density: float = SILICON_DENSITY_KG_M3, count: int = 6, material=None) -> DeviceModes:
    """The modes of a validation model (memsyn_cli.validation.analysis.build) about its rest state,
    classified against the PRB linkage's own motion, and the PRB's Rayleigh estimate (one input).

    polygons: link name -> its drawn rigid body (shapely), as build.Drawn.bodies holds them."""
    rigid = rigid_bodies(model.names, polygons, depth_um, density)
    md = modes(model.device, rigid, density, count)
    nb = model.bodies.n
    q0 = np.zeros(3 * nb)
    prb = model.prb
    idx = lambda link: model.index.get(link, fr.GROUND)  # noqa: E731
    drivers = [fr.joint_rotation(j, idx(prb.joints[j].links[0]), idx(prb.joints[j].links[1])) for j in inputs]
    D = model.kin.jacobian(q0, drivers)  # (3nb, inputs): the PRB's body velocities per unit input rate
    Mb = md.M[:3 * nb, :3 * nb]
    import scipy.linalg

    S = scipy.linalg.sqrtm(Mb).real  # the mass metric's square root
    Q, _ = np.linalg.qr(S @ D)  # an orthonormal basis of the PRB motion in that metric
    share = []
    for k in range(md.shapes.shape[1]):
        v = S @ md.shapes[:3 * nb, k]
        n2 = float(v @ v)
        share.append(float(np.sum((Q.T @ v) ** 2) / n2) if n2 > 0 else 0.0)
    kinds = classify(share, len(inputs))
    f = [float(x) for x in md.frequencies_Hz]
    mech = [fk for fk, kd in zip(f, kinds) if kd == "mechanism"]
    para = [fk for fk, kd in zip(f, kinds) if kd == "parasitic"]
    fm = max(mech) if mech else f[0]
    fp = para[0] if para else None
    Keff = Ieff = fr_ = None
    if len(inputs) == 1:
        d = D[:, 0]
        Keff = 0.0
        for h in model.hinges:
            a, b = idx(h.beam_link[0]), idx(h.beam_link[1])
            dth = (d[3 * b + 2] if b >= 0 else 0.0) - (d[3 * a + 2] if a >= 0 else 0.0)
            Keff += h.rotational_stiffness_uNum_per_rad * dth * dth
        Ieff = float(d @ Mb @ d)
        fr_ = math.sqrt(Keff / Ieff) / (2 * math.pi) if Ieff > 0 else None
    oop = []
    if material is not None:  # the out-of-plane modes need the shear modulus (torsion)
        from memsyn_cli.validation import out_of_plane

        oop = [float(x) for x in out_of_plane.modes(model, polygons, material, density)]
    return DeviceModes(frequencies_Hz=f, kinds=kinds, mechanism_share=share, mechanism_mode_Hz=fm,
                       parasitic_mode_Hz=fp, parasitic_ratio=(fp / fm) if fp and fm > 0 else None,
                       out_of_plane_Hz=oop, out_of_plane_ratio=(oop[0] / fm) if oop and fm > 0 else None,
                       effective_stiffness=None if Keff is None else float(Keff), effective_inertia=Ieff,
                       rayleigh_Hz=fr_, **_shapes(model, md))


def _shapes(model, md: Modes) -> dict:
    """The first SHAPES mode shapes as DeviceModes stores them (the largest node or body-point motion 1)."""
    dev, G = model.device, md.G
    shapes = []
    for k in range(min(SHAPES, md.shapes.shape[1])):
        phi = md.shapes[:, k]
        U = (G @ phi).reshape(-1, 3)
        big = float(np.max(np.hypot(U[:, 0], U[:, 1]))) or 1.0
        bodies = {n: (phi[3 * i:3 * i + 3] / big).tolist() for n, i in model.index.items()}
        shapes.append({"bodies": bodies, "nodes": (U[:, :2] / big).round(9).tolist()})
    starts, n0 = {}, 0
    for bl in dev.beams:
        n = len(bl.mesh.X)
        starts.setdefault(bl.joint, []).extend([n0, n0 + n])
        n0 += n
    return {"shapes": shapes, "refs_um": {n: tuple(map(float, model.bodies.refs[i])) for n, i in model.index.items()},
            "nodes_um": [tuple(map(float, x)) for x in dev.X], "beam_nodes": starts}


def mode_check(dm: DeviceModes, min_ratio: float, out_of_plane: bool = False):
    """`modal-ratio`: the first parasitic mode at least min_ratio × the mechanism mode (validation.min_mode_ratio);
    with `out_of_plane` (validation.judge_out_of_plane_modes) the first out-of-plane mode too, else it is
    reported only."""
    from memsyn_cli.checks import check

    if not dm.mechanism_mode_Hz > 0:  # a body free at rest (a dead point, a loose link): no mode to compare with
        return check("modal-ratio", False, f"mechanism mode {dm.mechanism_mode_Hz:.4g} Hz: the device has a mode of no "
                     "stiffness at its rest state (a dead point, or a body that nothing holds)")
    ratios = [x for x in (dm.parasitic_ratio, dm.out_of_plane_ratio if out_of_plane else None) if x is not None]
    r = min(ratios) if ratios else None
    text = (f"mechanism mode {dm.mechanism_mode_Hz:.4g} Hz, first parasitic mode in plane "
            + (f"{dm.parasitic_mode_Hz:.4g} Hz (ratio {dm.parasitic_ratio:.3g})" if dm.parasitic_ratio is not None
               else "none among the first modes")
            + (f", out of plane {dm.out_of_plane_Hz[0]:.4g} Hz (ratio {dm.out_of_plane_ratio:.3g})"
               + ("" if out_of_plane else ", reported only: validation.judge_out_of_plane_modes")
               if dm.out_of_plane_ratio is not None else "")
            + f" (at least {min_ratio:g}, validation.min_mode_ratio)")
    return check("modal-ratio", r is None or r >= min_ratio, text)


def link_polygons(layout) -> dict:
    """Link name -> its drawn rigid body (shapely), from a written layout's device layer (tags link:NAME)."""
    import shapely
    from shapely.geometry import Polygon

    parts: dict[str, list] = {}
    for p in layout.layers["device"].polygons:
        if p.tag.startswith("link:"):
            parts.setdefault(p.tag[len("link:"):], []).append(Polygon(p.exterior, p.holes))
    return {n: shapely.union_all(ps) for n, ps in parts.items()}


def of_device(prb_drawn, hinges, bodies: dict, spec, material) -> DeviceModes:
    """The modes of the device drawn from linkage `prb_drawn` (drawn frame) with `hinges`, its links' rigid
    bodies as drawn (build.Drawn.bodies), on the spec's process and validation mesh."""
    from memsyn_cli.validation import analysis as an

    r = an.roles(prb_drawn, spec.synthesis.method)
    model = an.build(prb_drawn, hinges, material, spec.process.depth_um, spec.validation, r)
    return device_modes(model, bodies, spec.process.depth_um, inputs=r.inputs, material=material)
