"""The conjugate surfaces as a bearing: a unilateral pin–socket contact with Coulomb friction between two
rigid bodies of the whole-device model (memsyn_cli.validation.frame.Device).

The seed's hinge ("Functional Synthesis of a New Class of Micro Electro-Mechanical Systems", §4.1, Fig. 5)
pairs the curved beam with two conjugate profiles about the joint J: a disc of radius r_p on the pin link and
a concave arc of radius r_s = r_p + g on the socket link; in the conjugate-surfaces flexure hinge the beam is
the spring and the pair carries load when it closes, a contact "whose contact depends on load conditions"
(Verotti, Crescenzi, Balucani, Belfiore, J. Mech. Des. 137(1) 012301, 2015).

Geometry (`Pairs`). The pin, a circle of radius r_p about J on the pin link, meets the socket's profile on
the socket link: the concave arc of radius r_s about J, only where the pin's direction from the socket's
centre lies on the arc as drawn (`PinSocket.arcs`, read off the drawn concave profile by `socket_arcs`: the
window the pin arm turns in has no arc), and, at each end of a drawn arc, the convex rounding the link
clean-up gives its corner (radius ρ; 0: a sharp corner). Each is a contact point of its own, with d = the
pin's centre − that circle's centre: concave h = |d| − g, convex h = r_p + ρ − |d| (the contact asks h ≤ 0),
so a pin at an arc's end bears on the end, a pin narrower than the window leaves through it, and a wider one
is caught by both ends.

Sliding. The arc-length coordinate of the contact point on the pin, r_p (ψ − θ_pin), less the one on the
socket's circle, with ψ = atan2(d): concave s = −g ψ − r_p θ_pin + r_s θ_socket, convex
s = (r_p + ρ) ψ − r_p θ_pin − ρ θ_socket, exact functions of the state (rolling without sliding keeps s).
Their gradient at contact is the virtual work of a tangential force at the contact point, so one multiplier
τ per point is its friction force.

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
    socket's arcs as (start, sweep) in rad in the socket link's drawn frame, μ, c_n in µN/µm, and the radius
    of the convex rounding at each end of an arc (0: a sharp corner)."""

    joint: str
    pin: int
    socket: int
    centre_um: tuple[float, float]
    r_pin_um: float
    r_socket_um: float
    arcs: tuple[tuple[float, float], ...]
    friction: float
    scale: float
    rounding_um: float = 0.0

    @property
    def gap_um(self) -> float:
        return self.r_socket_um - self.r_pin_um

    def on_socket(self, angle: float) -> bool:
        """Whether a contact direction (socket frame, rad) meets the drawn concave arc."""
        return any((angle - a0) % TWO_PI <= sw for a0, sw in self.arcs)

    def ends(self) -> np.ndarray:
        """(angle, x, y) of the centre of every arc end's rounding (socket frame, drawn configuration): the
        circle of radius `rounding_um` tangent to the concave arc at its end, in the silicon beyond it."""
        a = np.array([e for a0, sw in self.arcs if sw < TWO_PI - 1e-12 for e in (a0, a0 + sw)], float)
        r = self.r_socket_um + self.rounding_um
        return np.c_[a, self.centre_um[0] + r * np.cos(a), self.centre_um[1] + r * np.sin(a)].reshape(-1, 3)


@dataclass(frozen=True)
class ContactState:
    """At a converged state, per contact point (a joint's concave arc and the rounding at each of its arc
    ends are separate unilateral contacts: a pin may bear on the arc and a corner, or on two corners)."""

    owner: np.ndarray  # the PinSocket (index into the device's contacts) each point belongs to
    N: np.ndarray  # normal force on the pin, µN (≥ 0)
    tau: np.ndarray  # friction force on the pin, tangential, µN (|τ| ≤ μN)
    force: np.ndarray  # (points, 2) the point's force on the pin, world frame, µN
    gap: np.ndarray  # clearance to that circle, µm (an arc's < 0 only off its drawn extent, where it does not bear)
    angle: np.ndarray  # where it bears on the socket, socket frame, rad: the contact direction, or the arc end
    slip: np.ndarray  # Δs since the previous state, µm (sliding of the pin's surface on the socket's)
    mode: np.ndarray  # INACTIVE | STICK | SLIP
    offset: np.ndarray  # per PinSocket: |pin centre − socket centre|, µm


class Pairs:
    """A device's contacts compiled: their geometry at a state, the active set, and the Newton blocks.

    Every PinSocket gives contact points between its pin (circle r_p about J on the pin link) and one circle
    of the socket's profile: the concave arc (radius r_s about J; bearing only where the pin's direction
    from the socket's centre lies on a drawn arc) and the rounding at each arc end (a convex circle of
    radius ρ beyond it). With d = pin centre − that circle's centre and ψ = atan2(d): concave
    h = |d| − g, convex h = r_p + ρ − |d| (the contact asks h ≤ 0; at an arc's end both are zero together);
    the sliding s = A ψ − r_p θ_pin + B θ_socket with (A, B) = (−g, r_s) concave and (r_p + ρ, −ρ) convex:
    the arc-length coordinates of the contact point on both circles."""

    def __init__(self, bodies: fr.Bodies, contacts: list[PinSocket]):
        self.contacts = list(contacts)
        owner, P, convex, rad = [], [], [], []
        for k, ps in enumerate(self.contacts):
            owner.append(k), P.append(ps.centre_um), convex.append(False), rad.append(ps.r_socket_um)
            for e in ps.ends():
                owner.append(k), P.append(e[1:]), convex.append(True), rad.append(ps.rounding_um)
        self.owner = np.array(owner, int)
        self.n = len(owner)
        self.P = np.array(P, float).reshape(-1, 2)
        self.convex = np.array(convex, bool)
        self.arc = np.nonzero(~self.convex)[0]  # one concave arc per PinSocket, in their order
        self.end_angle = np.array([math.atan2(*(p - self.contacts[k].centre_um)[::-1]) % TWO_PI
                                   for k, p in zip(owner, self.P)])
        pick = lambda f: np.array([f(self.contacts[k]) for k in owner], float)  # noqa: E731
        self.g, self.rp = pick(lambda c: c.gap_um), pick(lambda c: c.r_pin_um)
        self.mu, self.cn = pick(lambda c: c.friction), pick(lambda c: c.scale)
        rad = np.array(rad, float)
        self.sh = np.where(self.convex, -1.0, 1.0)
        self.L = np.where(self.convex, self.rp + rad, self.g)  # h = sh (|d| − L)
        self.A = np.where(self.convex, self.rp + rad, -self.g)
        self.B = np.where(self.convex, -rad, pick(lambda c: c.r_socket_um))
        self.J = np.array([self.contacts[k].centre_um for k in owner], float).reshape(-1, 2)
        nB = 3 * bodies.n  # θ dof of each point's bodies; the ground's at dump columns past q[:nB]
        theta = lambda b: nB if b == fr.GROUND else 3 * b + 2  # noqa: E731
        self._tp = np.array([theta(self.contacts[k].pin) for k in owner], int)
        self._ts = np.array([theta(self.contacts[k].socket) for k in owner], int)
        self._sides = []  # (sign, θ dof, u_x dof, r₀) of the pin's side (J, +) and the socket's (P, −)
        for sign, th, pts, body in ((1.0, self._tp, self.J, [self.contacts[k].pin for k in owner]),
                                    (-1.0, self._ts, self.P, [self.contacts[k].socket for k in owner])):
            r0 = np.array([p - bodies.refs[b] if b != fr.GROUND else (0.0, 0.0) for p, b in zip(pts, body)],
                          float).reshape(-1, 2)
            self._sides.append((sign, th, np.where(th == nB, nB + 1, th - 2), r0))

    def geometry(self, q: np.ndarray, nB: int):
        """d = x_pin(J) − x_socket(P) (points, 2), θ_pin and θ_socket: the rigid map x = X + u + R(θ)(P − X)
        on each side (a ground side has r₀ = 0 and its dofs in the dump columns nB .. nB + 2, which read 0)."""
        qq = np.zeros(nB + 3)
        qq[:nB] = q[:nB]
        d = self.J - self.P
        for sign, th_i, ux_i, r0 in self._sides:
            th = qq[th_i]
            cs, sn = np.cos(th), np.sin(th)
            d[:, 0] += sign * (qq[ux_i] + cs * r0[:, 0] - sn * r0[:, 1] - r0[:, 0])
            d[:, 1] += sign * (qq[ux_i + 1] + sn * r0[:, 0] + cs * r0[:, 1] - r0[:, 1])
        return d, qq[self._tp], qq[self._ts]

    def jacobian(self, q: np.ndarray, nB: int, k: int) -> tuple[np.ndarray, np.ndarray]:
        """∇d (2, nB) and the θ-Hessians of d (2, nB) of point k: R′(θ) r₀ and R″(θ) r₀ = −R(θ) r₀ on
        each side's θ, ±I on its u."""
        G = np.zeros((2, nB + 3))
        H = np.zeros((2, nB + 3))
        for sign, th_i, ux_i, r0 in self._sides:
            j, u = th_i[k], ux_i[k]
            th = q[j] if j < nB else 0.0
            cs, sn = math.cos(th), math.sin(th)
            Rx, Ry = cs * r0[k, 0] - sn * r0[k, 1], sn * r0[k, 0] + cs * r0[k, 1]
            G[0, u] += sign
            G[1, u + 1] += sign
            G[:, j] += sign * np.array([-Ry, Rx])
            H[:, j] -= sign * np.array([Rx, Ry])
        return G[:, :nB], H[:, :nB]

    def reference(self, prev_q: np.ndarray | None, nB: int):
        """The previous state's (ψ, known, θ_pin, θ_socket) per point, where a step's sliding starts (the
        drawn configuration if None). A centred pin (d = 0, as drawn) has no direction: its first touch
        is radial."""
        d0, tp0, ts0 = self.geometry(np.zeros(nB) if prev_q is None else prev_q, nB)
        return np.arctan2(d0[:, 1], d0[:, 0]), np.hypot(d0[:, 0], d0[:, 1]) > 1e-9 * self.g, tp0, ts0

    def evaluate(self, q: np.ndarray, nB: int, ref) -> "Geo":
        """Every point's penetration h, sliding Δs since `ref` (`reference`) and where it bears, at q
        (derivatives on demand)."""
        d, tp, ts = self.geometry(q, nB)
        psi0, known, tp0, ts0 = ref
        rho = np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-12 * self.g)
        psi = np.arctan2(d[:, 1], d[:, 0])
        where = np.where(self.convex, self.end_angle, (psi - ts) % TWO_PI)
        h = self.sh * (rho - self.L)
        offset = rho[self.arc]
        dpsi = np.where(known, (psi - psi0 + math.pi) % TWO_PI - math.pi, 0.0)
        ds = self.A * dpsi - self.rp * (tp - tp0) + self.B * (ts - ts0)
        return Geo(self, q[:nB].copy(), nB, d, rho, h, ds, where, offset)

    def modes(self, geo: "Geo", z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The active set at an iterate (q, z = [(N, τ)]): INACTIVE / STICK / SLIP and the slip's sign. An
        arc bears only where the pin's direction lies on its drawn extent."""
        mode = np.zeros(self.n, int)
        sign = np.zeros(self.n)
        Nhat = z[:, 0] + self.cn * geo.h
        trial = z[:, 1] + self.cn * geo.ds
        for k in np.nonzero(Nhat > 0)[0]:
            if not self.convex[k] and not self.contacts[self.owner[k]].on_socket(geo.where[k]):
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
        n = geo.d / geo.rho[:, None]
        t = np.c_[-n[:, 1], n[:, 0]]
        force = -(z[:, 0] * self.sh)[:, None] * n - (z[:, 1] * self.A / geo.rho)[:, None] * t
        return ContactState(owner=self.owner, N=z[:, 0].copy(), tau=z[:, 1].copy(), force=force,
                            gap=-geo.h, angle=geo.where.copy(), slip=geo.ds.copy(), mode=mode.copy(),
                            offset=geo.offset.copy())


@dataclass(frozen=True)
class Geo:
    """The contact points at one state: d, |d|, h, Δs, where they bear, and each joint's centre offset."""

    pairs: Pairs
    q: np.ndarray
    nB: int
    d: np.ndarray
    rho: np.ndarray
    h: np.ndarray
    ds: np.ndarray
    where: np.ndarray
    offset: np.ndarray

    def derivatives(self, k: int):
        """∇h, ∇²h, ∇s, ∇²s of point k (dense in the bodies' dofs), from ∇d and its θ-Hessians."""
        pr, rho = self.pairs, self.rho[k]
        G, Hd = pr.jacobian(self.q, self.nB, k)
        n = self.d[k] / rho
        t = np.array([-n[1], n[0]])
        dh = pr.sh[k] * (n @ G)
        d2h = pr.sh[k] * (G.T @ ((np.eye(2) - np.outer(n, n)) / rho) @ G + np.diag(n @ Hd))
        x, y = self.d[k]
        Hpsi = np.array([[2 * x * y, y * y - x * x], [y * y - x * x, -2 * x * y]]) / rho ** 4
        dpsi = t @ G / rho
        d2psi = G.T @ Hpsi @ G + np.diag(t @ Hd / rho)
        e = np.zeros(self.nB + 1)  # the θ dofs (the ground's at the dump nB)
        np.add.at(e, [pr._tp[k], pr._ts[k]], [-pr.rp[k], pr.B[k]])
        return dh, d2h, pr.A[k] * dpsi + e[:-1], pr.A[k] * d2psi


# ------------------------------------------------------------------------------------------ from the drawn hinge

def socket_arcs(h, tol: float, rounding_um: float = 0.0) -> tuple[tuple[float, float], ...]:
    """Where the drawn concave profile faces the pin: (start, sweep) rad about J at the drawn configuration.

    Read off the socket polygon memsyn_cli.hinges.geometry.build draws (the annular sector less the window
    the pin arm turns in and whatever the beam's trenches cut off): the arcs where a circle just outside
    r_s = r_p + g (by 2 tol: the profile is circumscribed, geometry.annular_sector) runs inside its silicon.
    `rounding_um`: the link clean-up rounds the profile's corner at each end of an arc with this radius
    (memsyn_cli.layout.build.clean), so the circular face ends where that rounding touches it (a radial end
    face: asin(ρ / (r_s + ρ)) earlier)."""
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
    r_s = h.pin_radius_um + h.gap_um
    trim = math.asin(min(1.0, rounding_um / (r_s + rounding_um)))  # the rounding's tangent point on the arc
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
        if not h.profiles:  # a multi-beam hinge has no pin and no socket
            continue
        kt = h.translational_stiffness_uN_per_um
        scale = float(kt[1]) if kt else h.rotational_stiffness_uNum_per_rad / h.beam.radius_um ** 2
        out.append(PinSocket(h.joint, index.get(h.pin_link, fr.GROUND), index.get(h.socket_link, fr.GROUND),
                             tuple(h.joint_xy_um), h.pin_radius_um, h.pin_radius_um + h.gap_um,
                             socket_arcs(h, tol, rounding), spec.hinges.friction, scale, rounding))
    return out


# ------------------------------------------------------------------------------------------ what it reports

@dataclass(frozen=True)
class Bearing:
    """One joint's contact over the march (per step, in the steps' order)."""

    joint: str
    force_uN: list[float]  # |resultant of the socket's forces on the pin|
    normal_uN: list[float]  # Σ N over its contact points (the arc and the arc ends' roundings)
    friction_uN: list[float]  # Σ |τ|
    angle_deg: list[float | None]  # where it bears hardest, socket frame (an arc end's angle on its end)
    on_end: list[bool]  # bearing hardest on the rounding at an arc's end
    offset_um: list[float]  # |pin centre − socket centre|: within the clearance g while the arc holds it
    sliding_um: list[float]  # accumulated |Δs| of its bearing points from the drawn configuration outward
    clearance_um: float

    def bears(self) -> np.ndarray:
        return np.asarray(self.normal_uN) > 0


def report(states: list, contacts: list[PinSocket], t: np.ndarray) -> list[Bearing]:
    """Per contact, over the marched states (sorted by input t; each state's sliding is since its
    neighbour toward the drawn configuration t = 0, as the march went)."""
    out = []
    i0 = int(np.argmin(np.abs(t)))
    for k, ps in enumerate(contacts):
        cs = [s.contact for s in states]
        pts = np.nonzero(cs[0].owner == k)[0]
        N = np.array([c.N[pts] for c in cs])  # (steps, points)
        slip = np.array([np.sum(np.abs(c.slip[pts]) * (c.mode[pts] != INACTIVE)) for c in cs])
        slip[i0] = 0.0
        acc = np.zeros(len(t))
        acc[i0:] = np.cumsum(slip[i0:])
        acc[:i0 + 1] = np.cumsum(slip[:i0 + 1][::-1])[::-1]
        top = [pts[int(np.argmax(n))] for n in N]
        out.append(Bearing(ps.joint, [float(np.hypot(*c.force[pts].sum(0))) for c in cs], N.sum(1).tolist(),
                           [float(np.sum(np.abs(c.tau[pts]))) for c in cs],
                           [math.degrees(c.angle[j]) if c.N[j] > 0 else None for c, j in zip(cs, top)],
                           [bool(c.N[j] > 0 and j != pts[0]) for c, j in zip(cs, top)],
                           [float(c.offset[k]) for c in cs], acc.tolist(), ps.gap_um))
    return out


def bearing_check(bearings: list[Bearing], inside: np.ndarray, rtol: float = 1e-6):
    """validation-contact with bearing pins: every joint's centre stays within its clearance (its pin does
    not leave through the socket's window) and every contact force is finite, over the motion; what happens
    in the margin beyond it is said in the detail."""
    from memsyn_cli.checks import check

    def out_of(b, sel):  # the centre outside its clearance, or a force that is not finite
        return not (np.all(np.isfinite(np.asarray(b.force_uN)[sel]))
                    and np.all(np.asarray(b.offset_um)[sel] <= b.clearance_um * (1 + rtol)))

    everywhere = np.ones(len(inside), bool)
    bad = [b.joint for b in bearings if out_of(b, inside)]
    beyond = [b.joint for b in bearings if b.joint not in bad and out_of(b, everywhere)]
    fmax = lambda b, sel: float(np.max(np.asarray(b.force_uN)[sel], initial=0.0))  # noqa: E731
    worst = max(bearings, key=lambda b: fmax(b, inside))
    worst_all = max(bearings, key=lambda b: fmax(b, everywhere))
    bears = [b.joint for b in bearings if np.any(b.bears()[inside])]
    detail = "bearing pins: "
    if bears:
        detail += (f"{', '.join(bears)} bear{'s' if len(bears) == 1 else ''} inside the motion, largest contact "
                   f"force {fmax(worst, inside):.3g} µN (joint {worst.joint}); ")
    else:
        detail += "none bears inside the motion; "
    detail += f"{fmax(worst_all, everywhere):.3g} µN (joint {worst_all.joint}) over the motion × margin; "
    detail += (f"the centre of joint {', '.join(bad)} leaves its clearance inside the motion (into the window "
               f"of its socket, where no concave profile is drawn: through it, or bearing on the profile's end)"
               if bad else "every joint's centre stays within its clearance over the motion")
    if beyond:
        many = len(beyond) > 1
        detail += (f" ({'joints' if many else 'joint'} {', '.join(beyond)} leave{'' if many else 's'} it in the "
                   f"margin beyond the motion)")
    return check("validation-contact", not bad, detail, bad[0] if bad else None)
