"""Out of plane (issue 20 item 8; issue 24's out-of-plane modes): the drawn device as a grillage.

The in-plane model (memsyn_cli.validation.frame) sees each hinge beam bend in the wafer's plane. Out of
the plane the same beams, of width w (in plane) and depth t (the etch depth), bend with I = w t³/12 and
twist with the torsion constant of a w × t rectangle, J = b c³ (1/3 − 0.21 (c/b)(1 − c⁴/(12 b⁴))) with
b ≥ c its sides (Roark's Formulas for Stress and Strain, 7th ed., Table 10.7 case 4; maximum shear stress
τ = T (3 + 1.8 c/b)/(b c²) at the middle of the long side, ibid.). Every link is a rigid body carrying its
beams' end nodes (u_z = w_b + θ_x (y − y_b) − θ_y (x − x_b)); the anchor is clamped. The degrees of freedom
of a node are (u_z, θ_x, θ_y); a straight element between two nodes has the Euler–Bernoulli grillage
stiffness (bending about its in-plane normal, torsion about its axis: Przemieniecki, Theory of Matrix
Structural Analysis, 1968, §5) and consistent mass (ρAL/420 [156 22L 54 −13L; …] in bending, ρ I_p L/6
[2 1; 1 2] in torsion, I_p = A (w² + t²)/12). Each body's out-of-plane mass matrix is exact for its
polygons (Green's theorem): ρ t ∫ [1, y′, −x′]ᵀ[1, y′, −x′] dA, plus m t²/12 on both tilts.

`analyse` gives each released body's stiffness (z at its centroid, and its two principal tilts, the other
bodies free), the sag under 1 g and under `validation.shock_g` (linear: the shock is shock_g × the 1 g
state), the beams' strain, and on SOI the check `out-of-plane-gap` (the largest z-deflection under the
shock less than process.box_um, the gap to the handle wafer). `modes` gives the first out-of-plane modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from memsyn_cli.validation import frame as fr

G_UM_S2 = 9.80665e6  # standard gravity, µm/s² (µN = kg·µm/s²)
UM3 = 1e-18  # m³ per µm³


def torsion_constant(w: np.ndarray, t: float) -> np.ndarray:
    """J of a w × t rectangle (Roark Table 10.7 case 4, b the longer side, c the shorter)."""
    b, c = np.maximum(w, t), np.minimum(w, t)
    return b * c ** 3 * (1 / 3 - 0.21 * (c / b) * (1 - c ** 4 / (12 * b ** 4)))


def torsion_stress_per_torque(w: np.ndarray, t: float) -> np.ndarray:
    """τ_max / T of a w × t rectangle (Roark Table 10.7 case 4)."""
    b, c = np.maximum(w, t), np.minimum(w, t)
    return (3 + 1.8 * c / b) / (b * c * c)


@dataclass(frozen=True)
class Grillage:
    """Out-of-plane stiffness and mass of a device (dofs: each body's (w, θx, θy), then each free node's)."""

    K: np.ndarray
    M: np.ndarray
    G: np.ndarray  # (3·nodes, nq): each node's (w, θx, θy) from the dofs
    T: np.ndarray  # (E, 6, 6): element local (w, ψ, φ) at both ends from global (w, θx, θy)
    k: np.ndarray  # (E, 6, 6) local stiffness
    EI: np.ndarray  # out-of-plane bending rigidity per element
    GJ: np.ndarray
    depth: float
    width: np.ndarray


def _elements(Xa, Xb, EI, GJ, rhoA, rhoIp):
    """Local stiffness and mass (E, 6, 6) on (w1, ψ1, φ1, w2, ψ2, φ2), ψ = dw/ds, φ the twist, and the map
    from the global (w, θx, θy) of both ends."""
    d = Xb - Xa
    L = np.hypot(d[:, 0], d[:, 1])
    ex, ey = d[:, 0] / L, d[:, 1] / L
    n = len(L)
    bi, ti = np.array([0, 1, 3, 4]), np.array([2, 5])
    blk = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], float)
    Ls = np.stack([np.ones(n), L, np.ones(n), L], 1)
    k = np.zeros((n, 6, 6))
    k[:, bi[:, None], bi[None, :]] = (EI / L ** 3)[:, None, None] * blk * Ls[:, :, None] * Ls[:, None, :]
    k[:, ti[:, None], ti[None, :]] = (GJ / L)[:, None, None] * np.array([[1, -1], [-1, 1]])
    mb = np.array([[156, 22, 54, -13], [22, 4, 13, -3], [54, 13, 156, -22], [-13, -3, -22, 4]], float)
    m = np.zeros((n, 6, 6))
    m[:, bi[:, None], bi[None, :]] = (rhoA * L / 420)[:, None, None] * mb * Ls[:, :, None] * Ls[:, None, :]
    m[:, ti[:, None], ti[None, :]] = (rhoIp * L / 6)[:, None, None] * np.array([[2, 1], [1, 2]])
    T = np.zeros((n, 6, 6))
    for o in (0, 3):  # dw/ds = θx e_y − θy e_x ; φ = θx e_x + θy e_y  (u_z = θx y − θy x)
        T[:, o, o] = 1.0
        T[:, o + 1, o + 1], T[:, o + 1, o + 2] = ey, -ex
        T[:, o + 2, o + 1], T[:, o + 2, o + 2] = ex, ey
    return k, m, T


def node_map(device: fr.Device) -> np.ndarray:
    """G: each node's (w, θx, θy) from the device's out-of-plane dofs (a body's 3, then each free node's 3)."""
    return fr.node_map(device, lambda r: [[1, r[1], -r[0]], [0, 1, 0], [0, 0, 1]])


def grillage(device: fr.Device, E, G_mod: float, density: float) -> Grillage:
    """The device's out-of-plane stiffness and consistent mass of its beams (the bodies' mass: body_mass);
    E: one modulus or each element's (MPa), G_mod the shear modulus of the torsion (material.G_MPa: for
    (100) silicon the in-plane G along the flat, an approximation out of the plane)."""
    mesh, t = device.mesh, device.mesh.depth_um
    w = mesh.width
    EI = E * w * t ** 3 / 12
    GJ = G_mod * torsion_constant(w, t)
    rho = density * UM3
    k, m, T = _elements(device.X[device.ea], device.X[device.eb], EI, GJ, rho * w * t, rho * w * t * (w * w + t * t) / 12)
    Gm = node_map(device)
    nodes = np.c_[device.ea, device.eb]
    Ge = Gm[(3 * nodes[:, :, None] + np.arange(3)).reshape(len(nodes), 6)]  # (E, 6, nq)
    TG = np.einsum("eab,ebj->eaj", T, Ge, optimize=True)
    K = np.einsum("eai,eab,ebj->ij", TG, k, TG, optimize=True)  # by pairs (tensordot): 10x the one-pass sum
    M = np.einsum("eai,eab,ebj->ij", TG, m, TG, optimize=True)
    return Grillage(K, M, Gm, T, k, EI, GJ, t, w)


def body_mass(polys, ref, depth: float, density: float) -> np.ndarray:
    """A rigid prism's 3×3 out-of-plane mass matrix in (w, θx, θy) about ref (module docstring)."""
    from memsyn_cli.validation.polygons import moments

    A, Sx, Sy, Ixx, Iyy, Ixy = moments(polys)
    x0, y0 = ref
    # moments about ref: ∫1, ∫y′, ∫−x′, ∫y′², ∫x′², ∫x′y′
    a, sy, sx = A, Sy - y0 * A, Sx - x0 * A
    yy = Ixx - 2 * y0 * Sy + y0 * y0 * A
    xx = Iyy - 2 * x0 * Sx + x0 * x0 * A
    xy = Ixy - x0 * Sy - y0 * Sx + x0 * y0 * A
    rho = density * UM3 * depth
    m = rho * A
    return rho * np.array([[a, sy, -sx], [sy, yy, -xy], [-sx, -xy, xx]]) + np.diag([0.0, 1.0, 1.0]) * m * depth ** 2 / 12


def assemble_mass(device: fr.Device, g: Grillage, bodies: dict[int, object], density: float) -> np.ndarray:
    M = g.M.copy()
    for b, polys in bodies.items():
        M[3 * b:3 * b + 3, 3 * b:3 * b + 3] += body_mass(polys, device.bodies.refs[b], g.depth, density)
    return M


def _model(model, bodies: dict, material, density: float):
    """The grillage of a validation model (memsyn_cli.validation.analysis.build) and its full mass matrix;
    bodies: link name -> its drawn rigid body (shapely)."""
    dev = model.device
    m = dev.mesh
    E = m.EI / (m.depth_um * m.width ** 3 / 12)  # each element's E along its axis (si100: by direction)
    g = grillage(dev, E, material.G_MPa, density)
    polys = {i: bodies[n] for n, i in model.index.items() if n in bodies}
    return g, assemble_mass(dev, g, polys, density)


def frequencies(K: np.ndarray, M: np.ndarray, count: int = 4) -> np.ndarray:
    """The first `count` natural frequencies (Hz) of K φ = ω² M φ (µN/µm and kg: s⁻²)."""
    import scipy.linalg

    count = min(count, len(M))
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(np.maximum(w2, 0.0)) / (2 * math.pi)


def modes(model, bodies: dict, material, density: float, count: int = 4) -> np.ndarray:
    """The first `count` out-of-plane natural frequencies (Hz) of the device about its rest state."""
    g, M = _model(model, bodies, material, density)
    return frequencies(g.K, M, count)


def _strains(model, g: Grillage, u: np.ndarray, G_mod: float):
    """Per element: out-of-plane bending strain (|M| t/2 / EI) and torsion shear strain (τ_max/G)."""
    dev = model.device
    nodes = np.c_[dev.ea, dev.eb]
    ul = np.einsum("eab,eb->ea", g.T, (g.G @ u).reshape(-1, 3)[nodes].reshape(len(nodes), 6))
    fl = np.einsum("eab,eb->ea", g.k, ul)
    M = np.maximum(np.abs(fl[:, 1]), np.abs(fl[:, 4]))
    T = np.abs(fl[:, 2])
    return M * g.depth / 2 / g.EI, T * torsion_stress_per_torque(g.width, g.depth) / G_mod


def _body_figures(model, K, u, bodies: dict):
    """Per moving link: its z stiffness at its centroid (tilts free), principal tilt stiffnesses and sag."""
    dev, out = model.device, []
    C = np.linalg.inv(K)
    from memsyn_cli.validation.polygons import moments

    for name, i in model.index.items():
        if name not in bodies:
            continue
        A, Sx, Sy = moments(bodies[name])[:3]
        dx, dy = np.array([Sx / A, Sy / A]) - dev.bodies.refs[i]
        Ainv = np.array([[1, dy, -dx], [0, 1, 0], [0, 0, 1]])  # centroid dofs from the reference's
        Cc = Ainv @ C[3 * i:3 * i + 3, 3 * i:3 * i + 3] @ Ainv.T
        tilt = 1.0 / np.linalg.eigvalsh(Cc[1:, 1:])
        xy = np.vstack([np.asarray(p.exterior.coords) for p in getattr(bodies[name], "geoms", [bodies[name]])])
        r = xy - dev.bodies.refs[i]
        wb, tx, ty = u[3 * i:3 * i + 3]
        sag = float(np.max(np.abs(wb + tx * r[:, 1] - ty * r[:, 0])))
        out.append((name, 1.0 / Cc[0, 0], (float(tilt.min()), float(tilt.max())), sag))
    return out


def analyse(model, bodies: dict, material, depth_um: float, shock_g: float, density: float, process=None):
    """design.json `validation.out_of_plane` (a dict for Validation.OutOfPlane) and its checks: each body's
    stiffness, the sag and strain under 1 g and under shock_g, and on SOI `out-of-plane-gap`."""
    from memsyn_cli.checks import check

    g, M = _model(model, bodies, material, density)
    ez = np.zeros(len(M))
    ez[0::3] = 1.0  # every body and free node translating in z, no tilt
    u = np.linalg.solve(g.K, M @ ez * G_UM_S2)  # the 1 g state (the inertial load of a uniform acceleration)
    eb, gs = _strains(model, g, u, material.G_MPa)
    beams = [bl.joint for bl in model.device.beams for _ in range(len(bl.mesh.X) - 1)]
    k = int(np.argmax(eb + gs / 2))
    figs = _body_figures(model, g.K, u, bodies)
    sag = max((f[3] for f in figs), default=0.0)
    rec = {"shock_g": shock_g, "bodies": [{"link": n, "z_stiffness_uN_per_um": float(kz), "tilt_stiffness_uNum_per_rad": t,
                                           "sag_um_1g": s, "sag_um_shock": s * shock_g} for n, kz, t, s in figs],
           "sag_um_1g": sag, "sag_um_shock": sag * shock_g,
           "bending_strain_1g": float(eb.max()), "shear_strain_1g": float(gs.max()),
           "strain_shock": float((eb + gs / 2)[k] * shock_g), "where": beams[k],
           "gap_to_handle_um": process.box_um if process is not None and process.etch == "soi" else None}
    checks = []
    if rec["gap_to_handle_um"] is not None:
        worst = max(figs, key=lambda f: f[3])[0] if figs else None
        checks.append(check("out-of-plane-gap", sag * shock_g < process.box_um,
                            f"largest sag under {shock_g:g} g {sag * shock_g:.3g} µm ({worst}), the gap to the handle "
                            f"wafer (process.box_um) {process.box_um:g} µm", worst))
    return rec, checks
