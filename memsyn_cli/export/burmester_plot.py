"""burmester.png: the picture of seed Fig. 6 from a design's `kinematics` report.

Left: the four-bar at the crank angle with its coupler extension to B, the velocity pole, the
inflection circle, the cubic of stationary curvature (Eq. 8), the Ball point, the Burmester
points, B's exact coupler curve over the crank range and its approximating circle. Right: B's
radial deviation from that circle along the exact path, against the crank rotation (log-log),
with a generic nearby point's for comparison: the slopes are the orders of contact.
"""

from __future__ import annotations

import math

import numpy as np


def _cubic_polylines(k: dict, n: int = 4000, r_max: float = 1e5) -> list[np.ndarray]:
    """Eq. (8) in polar form r(ψ) (canonical), mapped to the fixed frame; split at the asymptote."""
    cf, cu = k["canonical_frame"], k["cubic"]
    b2, a3, b3 = cu["b2_um"], cu["a3_um"], cu["b3_um"]
    psi = np.linspace(0.0, math.pi, n, endpoint=False)
    from memsyn_cli.kinematics.invariants import cubic_polar

    r = cubic_polar(b2, a3, b3, psi)
    den = (a3 + 3 * b2) * np.cos(psi) + b3 * np.sin(psi)  # its sign change is the asymptote
    xi = r * np.exp(1j * psi)
    z = complex(*cf["origin_um"]) + np.exp(1j * math.radians(cf["xi_axis_deg"])) * xi
    # the curve closes through ψ = π ≡ 0 (r(ψ+π) = -r(ψ) is the same point); break where r jumps through ∞
    z = np.append(z, z[0])
    den = np.append(den, -den[0])
    cut = np.nonzero((np.sign(den[1:]) != np.sign(den[:-1])) | (np.abs(np.append(r, r[0])[1:]) > r_max))[0]
    return [seg for seg in np.split(z, cut + 1) if len(seg) > 1]


def draw(design, path=None):
    from memsyn_cli.export.figure import box_of, clip_to, figure, save, set_box
    from memsyn_cli.kinematics.burmester_infinitesimal import (
        coupler_path,
        crank_interval_closes,
    )
    from memsyn_cli.kinematics.fourbar import Fourbar

    k = design.kinematics
    dims = k["fourbar_um"]
    fb = Fourbar(ground=dims["frame"], input=dims["crank"], coupler=dims["coupler"], output=dims["rocker"])
    branch, phi0 = k["branch"], math.radians(k["crank_angle_deg"])
    rng = math.radians(k["crank_range_deg"])
    pins = {p["name"]: complex(*p["xy_um"]) for p in k["pins"]}
    D, M, L, E = 0j, complex(fb.ground, 0), pins["L"], pins["E"]
    sel = k["selected_point"]
    B = complex(*sel["xy_um"])
    line = sel.get("center_um") is None  # the Ball point: its osculating circle is a straight line
    if line:
        t_hat = np.exp(1j * math.radians(sel["line_direction_deg"]))
        dev_of = lambda z: np.abs(((z - B) * np.conj(t_hat)).imag)  # noqa: E731
        what = "its tangent line"
    else:
        Bc, R = complex(*sel["center_um"]), sel["radius_um"]
        dev_of = lambda z: np.abs(np.abs(z - Bc) - R)  # noqa: E731
        what = "its circle"
    B_uv = complex(*sel["coupler_uv_um"])
    C = complex(*k["velocity_pole_um"])
    ic = k["inflection_circle"]
    Ic, Id = complex(*ic["center_um"]), ic["diameter_um"]

    fig = figure(figsize=(13.5, 7.8))
    (ax, ax2) = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.45, 1]})

    # view box: linkage, inflection circle, B and its path
    wide = 3 * rng if crank_interval_closes(fb, phi0, 3 * rng) else rng
    phis = phi0 + np.linspace(-wide, wide, 241)
    Bpath = coupler_path(fb, phis, branch, B_uv)
    # view: the linkage, B, its path and the pole; the inflection circle only where it passes through
    # that view (a long coupler's circle is far larger than the linkage), likewise the cubic and B's circle
    size = max(fb.ground, fb.input, fb.coupler, fb.output)
    near = [z for z in (C, Ic + 0.5j * Id, *(complex(*bp["xy_um"]) for bp in k["ball_points"])) if abs(z - L) < 4 * size]
    box = box_of(np.array([D, M, L, E, B, *near, *Bpath]), pad=0.15)
    inside = lambda z: box[0] <= z.real <= box[1] and box[2] <= z.imag <= box[3]  # noqa: E731
    cut = lambda z: clip_to(np.c_[np.real(z), np.imag(z)], box)  # noqa: E731

    # cubic of stationary curvature, inflection circle (cut to the view)
    shown = False
    for seg in _cubic_polylines(k):
        c = cut(seg)
        vis = bool(np.isfinite(c).any())
        ax.plot(c[:, 0], c[:, 1], color="tab:purple", lw=1.2,
                label="cubic of stationary curvature $\\mathcal{C}$ (Eq. 8)" if vis and not shown else None)
        shown |= vis
    th = np.linspace(0, 2 * np.pi, 2000)
    circ = cut(Ic + 0.5 * Id * np.exp(1j * th))
    vis = bool(np.isfinite(circ).any())
    ax.plot(circ[:, 0], circ[:, 1], color="tab:green", lw=1.2,
            label=f"inflection circle $\\mathcal{{F}}$ (⌀ {Id:.0f} µm)" if vis else None)

    # linkage: ground, crank, coupler (with its rigid extension to B), rocker
    ax.plot([D.real, M.real], [D.imag, M.imag], color="0.4", lw=2, ls=(0, (6, 3)))
    for a, b in ((D, L), (E, M)):
        ax.plot([a.real, b.real], [a.imag, b.imag], color="k", lw=3, solid_capstyle="round")
    tri = np.array([L, E, B, L])
    ax.fill(tri.real, tri.imag, color="tab:orange", alpha=0.18, lw=0)
    ax.plot(tri.real, tri.imag, color="tab:orange", lw=2.2, label="coupler + rigid extension to B")
    for z, name, off in ((D, "D", (-14, -14)), (M, "M", (6, -14)), (L, "L", (-14, 6)), (E, "E", (6, 6))):  # as preview
        ax.plot(z.real, z.imag, "o", ms=7, mfc="white", mec="k", mew=1.5, zorder=5)
        ax.annotate(name, (z.real, z.imag), xytext=off, textcoords="offset points", fontsize=11, weight="bold")
    for z in (D, M):
        ax.plot(z.real, z.imag, marker=(3, 0, 0), ms=14, color="0.3", zorder=4)

    # pole, Ball and Burmester points
    if inside(C):
        ax.plot(C.real, C.imag, "P", ms=10, color="tab:red", label="velocity pole C", zorder=6)
    for bp in k["ball_points"]:
        z = complex(*bp["xy_um"])
        if inside(z):
            ax.plot(z.real, z.imag, "D", ms=8, color="tab:green", mec="k", label="Ball point", zorder=6)
    off_view, labelled = [], False
    for bp in k["burmester_points"]:
        z = complex(*bp["xy_um"])
        if inside(z):
            ax.plot(z.real, z.imag, "*", ms=16, color="gold", mec="k", zorder=7,
                    label=None if labelled else "Burmester points")
            labelled = True
        else:
            off_view.append(f"({bp['xy_um'][0]:.0f}, {bp['xy_um'][1]:.0f}) µm, R = {bp['radius_um']:.0f} µm")
    ax.annotate(f"B ({B.real:.1f}, {B.imag:.1f}) µm", (B.real, B.imag), xytext=(10, 10), textcoords="offset points",
                fontsize=10, weight="bold")

    # B's coupler curve and its approximating circle (an arc of it: the centre is usually far away)
    ax.plot(Bpath.real, Bpath.imag, color="tab:blue", lw=2.5, label=f"path of B, crank {k['crank_angle_deg']:g}° ± {math.degrees(wide):.0f}°")
    if line:
        half = 1.2 * float(np.max(np.abs(Bpath - B)))
        seg = cut(B + t_hat * np.linspace(-half, half, 50))
        ax.plot(seg[:, 0], seg[:, 1], color="tab:blue", lw=1, ls="--",
                label=f"tangent line at the Ball point B ({sel['line_direction_deg']:.1f}°)")
    else:
        a0 = np.angle(B - Bc)
        span = 1.5 * np.max(np.abs(np.angle((Bpath - Bc) / (B - Bc)))) + 0.02
        arc = cut(Bc + R * np.exp(1j * (a0 + np.linspace(-span, span, 200))))
        ax.plot(arc[:, 0], arc[:, 1], color="tab:blue", lw=1, ls="--",
                label=f"circle: centre ({Bc.real:.0f}, {Bc.imag:.0f}) µm, R = {R:.0f} µm")
    if line:
        pass
    elif inside(Bc):
        ax.plot(Bc.real, Bc.imag, "x", color="tab:blue", ms=9)
    else:
        u = (Bc - B) / abs(Bc - B)
        tip = B + u * 0.22 * (box[1] - box[0])
        ax.annotate("", xy=(tip.real, tip.imag), xytext=(B.real, B.imag),
                    arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1.2))
        ax.annotate("to centre", (tip.real, tip.imag), fontsize=8, color="tab:blue")
    if not vis:
        off_view.append(f"inflection circle: centre ({Ic.real:.0f}, {Ic.imag:.0f}) µm, ⌀ {Id:.0f} µm")
    if off_view:
        ax.text(0.01, 0.01, "off view:\n" + "\n".join(off_view), transform=ax.transAxes,
                fontsize=8, va="bottom", color="0.25")
    for t in ax.texts:
        t.set_clip_on(True)
    set_box(ax, box)
    ax.grid(alpha=0.25)
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    ax.set_title(f"{design.name}: inflection circle, cubic of stationary curvature, "
                 f"{'Ball' if line else 'Burmester'} point B\n"
                 f"four-bar {dims['crank']:g}/{dims['coupler']:g}/{dims['rocker']:g}/{dims['frame']:g} µm, "
                 f"{branch} assembly", fontsize=10)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8, framealpha=0.9)

    # right: radial deviation from the circle along the exact path, log-log, both crank directions
    t = np.geomspace(1e-3, rng, 60)
    for sgn, ls in ((1, "-"), (-1, "--")):
        dev = dev_of(coupler_path(fb, phi0 + sgn * t, branch, B_uv))
        ax2.loglog(np.degrees(t), np.maximum(dev, 1e-13), color="tab:blue", ls=ls,
                   label=f"B vs {what}, crank {'+' if sgn > 0 else '−'}")
    # a generic neighbour (B moved 5 % of the inflection-circle diameter) vs its own osculating circle
    from memsyn_cli.kinematics import invariants as I

    inv = I.invariants(fb, phi0, branch)
    G = B + 0.05 * Id * np.exp(0.7j)
    qG = complex(inv.to_fixed(I.curvature_centre(inv, inv.to_canonical(G))))
    uvG = (G - L) * np.conj((E - L) / abs(E - L))
    devG = np.abs(np.abs(coupler_path(fb, phi0 + t, branch, uvG) - qG) - abs(G - qG))
    ax2.loglog(np.degrees(t), np.maximum(devG, 1e-13), color="0.5", label="generic nearby point vs its osculating circle")
    ref = t / rng
    ax2.loglog(np.degrees(t), np.maximum(devG[-1] * ref**3, 1e-13), color="k", lw=0.9, ls=":", label="∝ t³")
    dB = dev_of(coupler_path(fb, np.array([phi0 + rng]), branch, B_uv))[0]
    ax2.loglog(np.degrees(t), np.maximum(dB * ref**5, 1e-13), color="tab:cyan", lw=1.2, ls=":", label="∝ t⁵")
    ax2.axhline(1e-3, color="tab:red", lw=0.6)
    ax2.text(np.degrees(t[0]), 1.3e-3, "1 nm", color="tab:red", fontsize=8)
    ax2.set_ylim(1e-13, None)
    ax2.set_xlabel("crank rotation t (deg)")
    ax2.set_ylabel(f"deviation from {what} (µm)")
    ax2.set_title(("the Ball point: an inflection point of stationary curvature" if line else "fourth-order contact")
                  + f": B stays within {sel['arc_deviation_max_um'] * 1e3:.2g} nm of {what}\n"
                  f"over ±{k['crank_range_deg']:g}° of crank (floor ≈ double-precision round-off)", fontsize=10)
    ax2.grid(alpha=0.25, which="both")
    ax2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=2, fontsize=8)
    fig.subplots_adjust(left=0.06, right=0.98, bottom=0.24, top=0.9, wspace=0.22)
    return save(fig, path, dpi=110)
