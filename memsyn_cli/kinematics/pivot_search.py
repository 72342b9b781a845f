"""Where the free fixed pivots of a position task are searched, and how its four-bars are ranked.

Three poses leave each dyad's fixed pivot (centre point) free in the plane: for a centre w the circle
point follows exactly from a 2x2 linear solve (memsyn_cli.kinematics.dyads.circle_from_center, the
displacement-matrix method of "Functional Synthesis of a New Class of Micro Electro-Mechanical
Systems", §2.2). No equation singles out a best centre, so the plane is sampled, and every sample is
an exact dyad:

- the region: a disc about the poses' centroid, radius 2 × their extent (the largest distance between
  two pose origins), or the spec's `pivot_region`;
- the samples: the points of a round-number lattice (step h = the 1-2-5 number at or below
  radius / LATTICE_STEPS, coordinates exact multiples of h, so a pivot a designer put on a round
  coordinate is sampled exactly), inside the disc;
- each dyad is measured cheaply (its length against the region, the larger rotation of its two
  joints over the poses); the DYADS_KEPT best are kept, no two closer than KEEP_SPACING × the radius
  (spread over the region, not clustered around one optimum), and every pair of them, each way round, is
  a four-bar, analysed (memsyn_cli.kinematics.analysis) and ranked by `measures` / `score`.
A sampled pivot is exact, but whether a given four-bar's pivots are *kept* depends on this ranking.
Four poses put the centre on a cubic: there the samples are the curve's own points (traced exactly,
line by line), not a lattice.
"""

from __future__ import annotations

import math

import numpy as np

from memsyn_cli.kinematics.displacement import apply, displacements

LATTICE_STEPS = 10  # lattice steps across the region's radius (about 300 samples in the disc)
DYADS_KEPT = 16  # dyads kept for pairing (120 pairs, each both ways: ~0.3 s of four-bar analyses)
KEEP_SPACING = 0.25  # kept fixed pivots are at least this fraction of the region's radius apart
ROT_REF_DEG = 20.0  # a joint rotation this large weighs as much as a link e times off the region's radius


def region(points: np.ndarray, spec_region, prefer=()) -> tuple[np.ndarray, float]:
    """(centre, radius) of the pivot search: the spec's, or about the points' centroid at 2 × their extent
    (grown to hold any pivots the spec gives as preferences or fixed choices)."""
    pts = np.asarray(points, float)[:, :2]
    c = pts.mean(0) if spec_region.center_um is None else np.asarray(spec_region.center_um, float)
    ext = max(float(np.max(np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1)))), 1e-9)
    r = 2.0 * ext if spec_region.radius_um is None else float(spec_region.radius_um)
    for p in prefer:
        r = max(r, 1.25 * float(np.hypot(*(np.asarray(p, float) - c))))
    return c, r


def nice_step(x: float) -> float:
    """The largest 1-2-5 × 10^k number not above x."""
    k = math.floor(math.log10(x))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0 ** k <= x * (1 + 1e-12):
            return m * 10.0 ** k
    return 10.0 ** k


def lattice(c: np.ndarray, r: float) -> tuple[np.ndarray, float]:
    """Lattice points (exact multiples of the step) inside the disc (c, r), and the step."""
    h = nice_step(r / LATTICE_STEPS)
    i = np.arange(math.floor((c[0] - r) / h), math.ceil((c[0] + r) / h) + 1)
    j = np.arange(math.floor((c[1] - r) / h), math.ceil((c[1] + r) / h) + 1)
    P = np.stack(np.meshgrid(i * h, j * h, indexing="ij"), -1).reshape(-1, 2)
    return P[np.hypot(*(P - c).T) <= r], h


def dyad_rotation_deg(poses: np.ndarray, w, u) -> float:
    """The larger rotation (from the first pose, over the poses) of a dyad's two joints: its link about
    the fixed pivot, and the body relative to the link at the moving pivot."""
    R, d = displacements(poses)
    U = apply(R, d, u) - np.asarray(w, float)
    a = np.unwrap(np.arctan2(U[:, 1], U[:, 0]))
    link = a - a[0]
    body = poses[:, 2] - poses[0, 2]
    return float(np.degrees(max(np.max(np.abs(link)), np.max(np.abs(body - link)))))


def keep_dyads(scored: list[tuple[float, object]], spacing: float, n: int | None = None) -> list:
    """The n (DYADS_KEPT) best-scored dyads, no two fixed pivots closer than `spacing` (greedy, best first)."""
    n = DYADS_KEPT if n is None else n
    out = []
    for _, dy in sorted(scored, key=lambda t: t[0]):
        if all(np.hypot(*(dy.center - o.center)) >= spacing for o in out):
            out.append(dy)
            if len(out) == n:
                break
    return out


def dyad_score(poses: np.ndarray, dy, r: float) -> float:
    """Cheap per-dyad measure (lower is better): how far its length is from the region's radius (a factor
    e away weighs 1: shorter links leave no room for their hinges and turn them further, longer ones
    make the die larger), plus its larger joint rotation over ROT_REF_DEG."""
    return abs(math.log(dy.length / r)) + dyad_rotation_deg(poses, dy.center, dy.circle) / ROT_REF_DEG


def measures(res, D, M) -> dict:
    """The four-bar's cheap linkage measures, from its tracked motion (memsyn_cli.kinematics.analysis):
    transmission angle, largest joint rotation, link ratio, the bounding box of its joints and guided
    point over the motion (compactness), and the input's distance from its dead points (the smallest
    angle between crank and coupler at L, from collinear)."""
    out = {"transmission_min_deg": res.transmission_min_deg}
    if res.joint_rotation_deg:
        out["joint_rotation_max_deg"] = max(max(abs(v[0]), abs(v[1])) for v in res.joint_rotation_deg.values())
    L = list(res.lengths.values())
    out["link_ratio"] = max(L) / min(L)
    out["link_min_um"] = min(L)
    if res.samples:
        s = res.samples
        pts = np.concatenate([s["L"], s["E"], [D, M]] + ([s["P"]] if "P" in s else []))
        out["extent_um"] = float(np.hypot(*(pts.max(0) - pts.min(0))))
        a, b = np.asarray(D, float) - s["L"], s["E"] - s["L"]
        c = np.abs(np.einsum("ij,ij->i", a, b)) / (np.hypot(*a.T) * np.hypot(*b.T))
        out["input_dead_point_deg"] = float(np.degrees(np.arccos(np.clip(c.max(), -1.0, 1.0))))
    return out


def score(m: dict, r: float) -> float:
    """One number from the measures (lower is better): compactness, joint rotation, the transmission
    angle's (and the input's dead-point distance's) shortfall below 60°, the link ratio, and a link
    shorter than half the region's radius (no room for two hinges)."""
    mu = min(m.get("transmission_min_deg") or 0.0, m.get("input_dead_point_deg", 90.0))
    return (m.get("extent_um", 0.0) / r + m.get("joint_rotation_max_deg", 0.0) / ROT_REF_DEG
            + max(0.0, 60.0 - mu) / 30.0 + 0.1 * (m["link_ratio"] - 1.0)
            + 4.0 * max(0.0, 1.0 - 2.0 * m["link_min_um"] / r))
