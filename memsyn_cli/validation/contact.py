"""The conjugate surfaces as a bearing: a unilateral pin–socket contact with Coulomb friction between two
rigid bodies of the whole-device model (memsyn_cli.validation.frame.Device).

The seed's hinge ("Functional Synthesis of a New Class of Micro Electro-Mechanical Systems", §4.1, Fig. 5)
pairs the curved beam with two conjugate profiles about the joint J: a disc of radius r_p on the pin link and
a concave arc of radius r_s = r_p + g on the socket link; in the conjugate-surfaces flexure hinge the beam is
the spring and the pair carries load when it closes, a contact "whose contact depends on load conditions"
(Verotti, Crescenzi, Balucani, Belfiore, J. Mech. Des. 137(1) 012301, 2015).

Geometry. c = x_pin(J) − x_socket(J), the pin's centre seen from the socket's (both material points at J);
ρ = |c|, n = c/ρ, t = ẑ × n. The penetration h = ρ − g (the contact asks h ≤ 0), the contact point on both
circles along n. The socket exists only over its drawn arc (`PinSocket.arcs`, read off the drawn concave
profile, see `socket_arcs`): where n, seen in the socket link's frame, falls in the window the pin arm passes
through, there is nothing to bear on (the pin leaves through the window and the contact is open).

Sliding. The arc-length coordinate of the contact point on the pin, r_p (φ − θ_pin), less the one on the
socket, r_s (φ − θ_socket), with φ = atan2(c): s = −g φ − r_p θ_pin + r_s θ_socket, an exact function of the
state (pure rolling of the pin in its socket is s = const). Its gradient at ρ = g is the virtual work of a
tangential force at the contact point, so one multiplier τ along t is the friction force on the pin.

Laws, exact (no penalty): the normal force N ≥ 0, h ≤ 0, N h = 0; the friction |τ| ≤ μ N, stick (Δs = 0 since
the previous converged state) or slip (τ = μ N sign Δs), solved by the primal–dual active set (semi-smooth
Newton on the complementarity functions N − max(0, N + c_n h) and τ − proj_[−μN, μN](τ + c_n Δs), Alart &
Curnier 1991, Hüeber & Wohlmuth 2005). c_n (`PinSocket.scale`, a stiffness) only steers which set is tried;
the converged state satisfies the laws exactly, the penetration to Newton's tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from memsyn_cli.validation import frame as fr

INACTIVE, STICK, SLIP = 0, 1, 2
TWO_PI = 2 * math.pi


@dataclass(frozen=True)
class PinSocket:
    """One joint's pin and socket: the bodies (index or fr.GROUND), J in the drawn frame, both radii, the
    socket's arcs as (start, sweep) in rad in the socket link's drawn frame, μ, and c_n in µN/µm."""

    joint: str
    pin: int
    socket: int
    centre_um: tuple[float, float]
    r_pin_um: float
    r_socket_um: float
    arcs: tuple[tuple[float, float], ...]
    friction: float
    scale: float

    @property
    def gap_um(self) -> float:
        return self.r_socket_um - self.r_pin_um

    def on_socket(self, angle: float) -> bool:
        """Whether a contact direction (socket frame, rad) meets the drawn concave arc."""
        return any((angle - a0) % TWO_PI <= sw for a0, sw in self.arcs)


@dataclass(frozen=True)
class ContactState:
    """Per contact at a converged state (arrays over the device's contacts)."""

    N: np.ndarray  # normal force on the pin, µN (≥ 0)
    tau: np.ndarray  # friction force on the pin along t = ẑ × n, µN (|τ| ≤ μN)
    gap: np.ndarray  # g − |c|, µm: the clearance left (< 0 only where no socket is drawn: the window)
    angle: np.ndarray  # contact direction n in the socket link's frame, rad
    slip: np.ndarray  # Δs since the previous state, µm (sliding of the pin's surface on the socket's)
    mode: np.ndarray  # INACTIVE | STICK | SLIP


class Pairs:
    """A device's contacts compiled: their geometry at a state, the active set, and the Newton blocks."""

    def __init__(self, bodies: fr.Bodies, contacts: list[PinSocket]):
        self.contacts = list(contacts)
        self.g = np.array([k.gap_um for k in self.contacts])
        self.rp = np.array([k.r_pin_um for k in self.contacts])
        self.rs = np.array([k.r_socket_um for k in self.contacts])
        self.mu = np.array([k.friction for k in self.contacts])
        self.cn = np.array([k.scale for k in self.contacts])
        self.n = len(self.contacts)
        nB = 3 * bodies.n  # θ dof of each contact's bodies; the ground's points at the 0 appended to q[:nB]
        self._tp = np.array([nB if k.pin == fr.GROUND else 3 * k.pin + 2 for k in self.contacts], int)
        self._ts = np.array([nB if k.socket == fr.GROUND else 3 * k.socket + 2 for k in self.contacts], int)
        self._sides = []  # (sign, θ dof, u_x dof, r₀x, r₀y) of the pin's side (+) and the socket's (−)
        for sign, bodies_of, th in ((1.0, [k.pin for k in self.contacts], self._tp),
                                    (-1.0, [k.socket for k in self.contacts], self._ts)):
            r0 = np.array([np.subtract(k.centre_um, bodies.refs[b]) if b != fr.GROUND else (0.0, 0.0)
                           for k, b in zip(self.contacts, bodies_of)], float).reshape(-1, 2)
            ux = np.where(th == nB, nB + 1, th - 2)  # the ground's u_x, u_y: the dump columns nB + 1, nB + 2
            self._sides.append((sign, th, ux, r0[:, 0], r0[:, 1]))

    def geometry(self, q: np.ndarray, nB: int):
        """c (k, 2), θ_pin and θ_socket of each contact: the rigid map of J on each body,
        x = X + u + R(θ)(J − X) (a ground side has r₀ = 0 and its dofs in the dump columns nB .. nB + 2,
        which read 0)."""
        qq = np.zeros(nB + 3)
        qq[:nB] = q[:nB]
        c = np.zeros((self.n, 2))
        for sign, th_i, ux_i, r0x, r0y in self._sides:
            th = qq[th_i]
            cs, sn = np.cos(th), np.sin(th)
            c[:, 0] += sign * (qq[ux_i] + cs * r0x - sn * r0y - r0x)
            c[:, 1] += sign * (qq[ux_i + 1] + sn * r0x + cs * r0y - r0y)
        return c, qq[self._tp], qq[self._ts]

    def jacobian(self, q: np.ndarray, nB: int, k: int) -> tuple[np.ndarray, np.ndarray]:
        """∇c (2, nB) and the θ-Hessians of c (2, nB) of contact k: R′(θ) r₀ and R″(θ) r₀ = −R(θ) r₀ on
        each side's θ, ±I on its u."""
        G = np.zeros((2, nB + 3))
        H = np.zeros((2, nB + 3))
        for sign, th_i, ux_i, r0x, r0y in self._sides:
            j, u = th_i[k], ux_i[k]
            th = q[j] if j < nB else 0.0
            cs, sn = math.cos(th), math.sin(th)
            Rx, Ry = cs * r0x[k] - sn * r0y[k], sn * r0x[k] + cs * r0y[k]
            G[0, u] += sign
            G[1, u + 1] += sign
            G[:, j] += sign * np.array([-Ry, Rx])
            H[:, j] -= sign * np.array([Rx, Ry])
        return G[:, :nB], H[:, :nB]

    def reference(self, prev_q: np.ndarray | None, nB: int) -> np.ndarray:
        """(φ, θ_pin, θ_socket, known-φ) of the previous state, the origin of this step's sliding. From the
        drawn configuration when there is none; a centred pin (c = 0) has no φ: its first touch is radial."""
        q = np.zeros(nB) if prev_q is None else prev_q
        c, tp, ts = self.geometry(q, nB)
        rho = np.hypot(c[:, 0], c[:, 1])
        known = rho > 1e-9 * np.maximum(self.g, 1e-300)
        return np.c_[np.arctan2(c[:, 1], c[:, 0]), tp, ts, known]

    def evaluate(self, q: np.ndarray, nB: int, ref: np.ndarray) -> "Geo":
        """Every contact's penetration h, sliding Δs since `ref` and socket angle at q (derivatives on demand)."""
        c, tp, ts = self.geometry(q, nB)
        rho = np.maximum(np.hypot(c[:, 0], c[:, 1]), 1e-12 * self.g)  # a centred pin: no direction, no contact
        phi = np.arctan2(c[:, 1], c[:, 0])
        dphi = np.where(ref[:, 3] > 0, (phi - ref[:, 0] + math.pi) % TWO_PI - math.pi, 0.0)
        ds = -self.g * dphi - self.rp * (tp - ref[:, 1]) + self.rs * (ts - ref[:, 2])
        return Geo(self, q[:nB].copy(), nB, c, rho, rho - self.g, ds, (phi - ts) % TWO_PI)

    def modes(self, geo: "Geo", z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The active set at an iterate (q, z = [(N, τ)]): INACTIVE / STICK / SLIP and the slip's sign."""
        mode = np.zeros(self.n, int)
        sign = np.zeros(self.n)
        Nhat = z[:, 0] + self.cn * geo.h
        trial = z[:, 1] + self.cn * geo.ds
        for k in np.nonzero(Nhat > 0)[0]:
            if not self.contacts[k].on_socket(geo.angle[k]):
                continue
            if self.mu[k] > 0 and abs(trial[k]) <= self.mu[k] * Nhat[k]:
                mode[k] = STICK
            else:
                mode[k], sign[k] = SLIP, math.copysign(1.0, trial[k])
        return mode, sign

    def blocks(self, geo: "Geo", z, mode, sign, nB: int):
        """The contact terms of one Newton system on (dq_B, dλ, dz_active): stiffness K (nB, nB) and force r
        (nB,) added to the bodies' rows, the columns (nB, m) of the new unknowns and their rows (m, nB) with
        right-hand side (m,). Unknowns: dN per active contact, then dτ per sticking one (a slipping one has
        τ = μσN)."""
        K, r = np.zeros((nB, nB)), np.zeros(nB)
        cols, rows, rhs, stick = [], [], [], []
        for k in np.nonzero(mode != INACTIVE)[0]:
            dh, d2h, dsg, d2s = geo.derivatives(k)
            N = z[k, 0]
            tau = z[k, 1] if mode[k] == STICK else self.mu[k] * sign[k] * N
            K += N * d2h + tau * d2s
            r += N * dh + tau * dsg
            cols.append(dh + (self.mu[k] * sign[k] * dsg if mode[k] == SLIP else 0.0))
            rows.append(dh)
            rhs.append(-geo.h[k])
            if mode[k] == STICK:
                stick.append((dsg, -geo.ds[k]))
        for dsg, rh in stick:
            cols.append(dsg)
            rows.append(dsg)
            rhs.append(rh)
        m = len(rows)
        return K, r, np.array(cols).T.reshape(nB, m), np.array(rows).reshape(m, nB), np.array(rhs)

    def update(self, z, dz, mode, sign) -> np.ndarray:
        """(N, τ) after the Newton correction dz (the unknowns in `blocks`' order)."""
        z = z.copy()
        act = np.nonzero(mode != INACTIVE)[0]
        stick = np.nonzero(mode == STICK)[0]
        z[mode == INACTIVE] = 0.0
        z[act, 0] += dz[:len(act)]
        z[stick, 1] += dz[len(act):]
        slip = mode == SLIP
        z[slip, 1] = self.mu[slip] * sign[slip] * z[slip, 0]
        return z

    def state(self, geo: "Geo", z, mode) -> ContactState:
        return ContactState(N=z[:, 0].copy(), tau=z[:, 1].copy(), gap=-geo.h, angle=geo.angle.copy(),
                            slip=geo.ds.copy(), mode=mode.copy())


@dataclass(frozen=True)
class Geo:
    """The contacts at one state: h = |c| − g, Δs, the socket angle, and the derivatives on demand."""

    pairs: Pairs
    q: np.ndarray
    nB: int
    c: np.ndarray
    rho: np.ndarray
    h: np.ndarray
    ds: np.ndarray
    angle: np.ndarray

    def derivatives(self, k: int):
        """∇h, ∇²h, ∇s, ∇²s of contact k (dense in the bodies' dofs): h = ρ − g, s = −g φ − r_p θ_pin +
        r_s θ_socket, from ∇c and the θ-Hessians of c (`Pairs.jacobian`)."""
        pr, rho = self.pairs, self.rho[k]
        G, Hd = pr.jacobian(self.q, self.nB, k)
        n = self.c[k] / rho
        t = np.array([-n[1], n[0]])
        dh = n @ G
        d2h = G.T @ ((np.eye(2) - np.outer(n, n)) / rho) @ G + np.diag(n @ Hd)
        x, y = self.c[k]
        Hphi = np.array([[2 * x * y, y * y - x * x], [y * y - x * x, -2 * x * y]]) / rho ** 4
        dphi = t @ G / rho
        d2phi = G.T @ Hphi @ G + np.diag(t @ Hd / rho)
        dsg = -pr.g[k] * dphi
        e = np.zeros(self.nB + 1)  # the θ dofs (the ground's at the dump nB)
        np.add.at(e, [pr._tp[k], pr._ts[k]], [-pr.rp[k], pr.rs[k]])
        return dh, d2h, dsg + e[:-1], -pr.g[k] * d2phi


# ------------------------------------------------------------------------------------------ from the drawn hinge

def socket_arcs(h, tol: float, rounding_um: float = 0.0) -> tuple[tuple[float, float], ...]:
    """Where the drawn concave profile faces the pin: (start, sweep) rad about J at the drawn configuration.

    Read off the socket polygon memsyn_cli.hinges.geometry.build draws (the annular sector less the window
    the pin arm turns in and whatever the beam's trenches cut off): the arcs where a circle just outside
    r_s = r_p + g (by 2 tol: the profile is circumscribed, geometry.annular_sector) runs inside its silicon.
    `rounding_um`: the link clean-up rounds the profile's two corners at each end of an arc with this radius
    (memsyn_cli.layout.build.clean), so the circular face ends that much earlier."""
    from shapely.geometry import LineString

    from memsyn_cli.hinges import geometry

    parts = geometry.build(h, math.radians(h.required_range_deg), tol)
    J = np.asarray(h.joint_xy_um, float)
    r = h.pin_radius_um + h.gap_um + min(2 * tol, h.socket_thickness_um / 2)
    ring = LineString(geometry.arc_points(J, r, 0.0, TWO_PI, tol))
    cut = ring.intersection(parts.socket_side)
    pieces = [g for g in getattr(cut, "geoms", [cut]) if isinstance(g, LineString) and not g.is_empty]
    raw = []
    for g in pieces:
        xy = np.asarray(g.coords) - J
        a = np.unwrap(np.arctan2(xy[:, 1], xy[:, 0]))
        a0, sw = (a[0], a[-1] - a[0]) if a[-1] >= a[0] else (a[-1], a[0] - a[-1])
        raw.append([a0 % TWO_PI, sw])
    arcs = _merge(raw)
    trim = rounding_um / r
    return tuple((a0 + trim, sw - 2 * trim) for a0, sw in arcs if sw > 2 * trim)


def _merge(arcs: list[list[float]]) -> list[list[float]]:
    """Angular intervals joined where one ends where another starts (the circle's seam at 0 splits them)."""
    arcs = sorted(arcs)
    out: list[list[float]] = []
    for a0, sw in arcs:
        if out and abs((a0 - (out[-1][0] + out[-1][1]) + math.pi) % TWO_PI - math.pi) < 1e-9:
            out[-1][1] += sw
        else:
            out.append([a0, sw])
    if len(out) > 1 and abs((out[0][0] - (out[-1][0] + out[-1][1]) + math.pi) % TWO_PI - math.pi) < 1e-9:
        out[0] = [out[-1][0], out[-1][1] + out[0][1]]
        out.pop()
    return out


def contacts_of(index: dict[str, int], hinges, spec, process=None) -> list[PinSocket]:
    """The bearing contacts of a device (none unless `hinges.contact: bearing`): one per hinge, its pin on
    `pin_link`, its socket on `socket_link`, μ = `hinges.friction`, the socket's arcs as drawn (the clean-up's
    convex rounding from the process's minimum line when `process` is given), c_n the hinge's stiffer
    translational stiffness (the scale of its joint forces per µm)."""
    if spec.hinges.contact != "bearing":
        return []
    tol = spec.layout.arc_tolerance_um
    rounding = 0.0
    if process is not None:
        from memsyn_cli.layout.build import radii

        rounding = radii(process.trench_um, process.min_line_um, tol)[1]
    out = []
    for h in hinges:
        kt = h.translational_stiffness_uN_per_um
        scale = float(kt[1]) if kt else h.rotational_stiffness_uNum_per_rad / h.beam.radius_um ** 2
        out.append(PinSocket(h.joint, index.get(h.pin_link, fr.GROUND), index.get(h.socket_link, fr.GROUND),
                             tuple(h.joint_xy_um), h.pin_radius_um, h.pin_radius_um + h.gap_um,
                             socket_arcs(h, tol, rounding), spec.hinges.friction, scale))
    return out


# ------------------------------------------------------------------------------------------ what it reports

@dataclass(frozen=True)
class Bearing:
    """One joint's contact over the march (per step, in the steps' order)."""

    joint: str
    normal_uN: list[float]
    friction_uN: list[float]
    angle_deg: list[float | None]  # contact direction in the socket link's frame where it bears
    offset_um: list[float]  # |pin centre − socket centre|: within the clearance g while the socket holds
    sliding_um: list[float]  # accumulated |Δs| from the drawn configuration outward
    clearance_um: float

    @property
    def force_uN(self) -> np.ndarray:
        return np.hypot(self.normal_uN, self.friction_uN)

    def bears(self) -> np.ndarray:
        return np.asarray(self.normal_uN) > 0


def report(states: list, contacts: list[PinSocket], t: np.ndarray) -> list[Bearing]:
    """Per contact, over the marched states (sorted by input t; each state's sliding is since its
    neighbour toward the drawn configuration t = 0, as the march went)."""
    out = []
    i0 = int(np.argmin(np.abs(t)))
    for k, ps in enumerate(contacts):
        cs = [s.contact for s in states]
        N = np.array([c.N[k] for c in cs])
        slip = np.where([c.mode[k] != INACTIVE for c in cs], np.abs([c.slip[k] for c in cs]), 0.0)
        slip[i0] = 0.0
        acc = np.zeros(len(t))
        acc[i0:] = np.cumsum(slip[i0:])
        acc[:i0 + 1] = np.cumsum(slip[:i0 + 1][::-1])[::-1]
        out.append(Bearing(ps.joint, N.tolist(), [float(c.tau[k]) for c in cs],
                           [math.degrees(c.angle[k]) if n > 0 else None for c, n in zip(cs, N)],
                           [ps.gap_um - float(c.gap[k]) for c in cs], acc.tolist(), ps.gap_um))
    return out


def bearing_check(bearings: list[Bearing], inside: np.ndarray, rtol: float = 1e-6):
    """validation-contact with bearing pins: every joint's centre stays within its clearance (its pin does
    not leave through the socket's window) and every contact force is finite, over the motion; what happens
    in the margin beyond it is said in the detail."""
    from memsyn_cli.checks import check

    def out_of(b, sel):  # the centre outside its clearance, or a force that is not finite
        return not (np.all(np.isfinite(b.force_uN[sel])) and np.all(np.asarray(b.offset_um)[sel] <= b.clearance_um * (1 + rtol)))

    everywhere = np.ones(len(inside), bool)
    bad = [b.joint for b in bearings if out_of(b, inside)]
    beyond = [b.joint for b in bearings if b.joint not in bad and out_of(b, everywhere)]
    fmax = lambda b, sel: float(np.max(b.force_uN[sel], initial=0.0))  # noqa: E731
    worst = max(bearings, key=lambda b: fmax(b, inside))
    worst_all = max(bearings, key=lambda b: fmax(b, everywhere))
    bears = [b.joint for b in bearings if np.any(b.bears()[inside])]
    detail = (f"bearing pins: {', '.join(bears) or 'none'} bear inside the motion, largest contact force "
              f"{fmax(worst, inside):.3g} µN (joint {worst.joint}); {fmax(worst_all, everywhere):.3g} µN (joint "
              f"{worst_all.joint}) over the motion × margin; ")
    detail += (f"the centre of joint {', '.join(bad)} leaves its clearance inside the motion (the pin passes "
               f"through the socket's window, where no concave profile is drawn)" if bad else
               "every joint's centre stays within its clearance over the motion")
    if beyond:
        detail += f" (joint {', '.join(beyond)} leaves it in the margin beyond the motion)"
    return check("validation-contact", not bad, detail, bad[0] if bad else None)
