"""Hinge mechanics benchmarks (issue 3): linear analysis of one hinge (< 1 ms) and a 64-element
co-rotational solve of the semicircular hinge over 10 load steps (< 50 ms), on one core."""

from __future__ import annotations

from run import Case

from memsyn_cli.mechanics import beam as B
from memsyn_cli.mechanics import corotational, linear, materials
from memsyn_cli.mechanics.report import joint_mechanics
from memsyn_cli.spec.material import MaterialSpec

MAT = materials.resolve(MaterialSpec(E_GPa=169.0, G_GPa=79.6))
SI = materials.resolve("si100")


def linear_hinge(mat=MAT):
    """Build the semicircular hinge, its centre of elastic weights, stiffness and compliance at C."""
    b = B.arc((0.0, 0.0), 100.0, -90.0, 180.0, 5.0, 50.0, mat)
    C = B.elastic_center(b)
    return C, B.rotational_stiffness(b), linear.compliance(b, C)


SEMI = B.arc((0.0, 0.0), 100.0, -90.0, 180.0, 5.0, 50.0, MAT)
MESH = corotational.mesh(SEMI, 64)


def corot_semicircle():
    return corotational.solve(MESH, (0.0, 0.0, 1.0e5), steps=10)


def corot_semicircle_with_mesh():
    return corotational.solve(corotational.mesh(SEMI, 64), (20.0, -50.0, 1.0e5), steps=10)


CASES = [
    Case(name="mechanics.linear_hinge", run=linear_hinge, target_s=1e-3, repeat=50,
         note=lambda r: f"k={r[1]:.6g} µN·µm/rad"),
    Case(name="mechanics.linear_hinge_si100", run=lambda: linear_hinge(SI), target_s=1e-3, repeat=50),
    Case(name="mechanics.joint_mechanics", run=lambda: joint_mechanics(SEMI, 0.35), target_s=10e-3, repeat=20,
         note=lambda r: f"drift={r.drift_um:.3f} µm"),
    Case(name="mechanics.corotational_64el_10steps", run=corot_semicircle, target_s=50e-3, repeat=10,
         note=lambda r: f"newton={sum(s.iterations for s in r.steps)} tip_rot={r.steps[-1].tip[2]:.5f}"),
    Case(name="mechanics.corotational_wrench_with_mesh", run=corot_semicircle_with_mesh, target_s=50e-3, repeat=10,
         note=lambda r: f"newton={sum(s.iterations for s in r.steps)}"),
]


def multibeam_joint():
    """A multi-beam hinge's mechanics as the hinge placement computes it (hinges.substitute._place_multi):
    the leaf pair's combined centre, stiffness and strain, and its exact pole at ±17°."""
    from memsyn_cli.hinges.substitute import leaves
    from memsyn_cli.mechanics import parallel

    arcs = leaves((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), 22.0, 400.0, 3.0)
    beams = [B.arc(a.center_um, a.radius_um, a.start_deg, a.sweep_deg, a.width_um, 50.0, MAT) for a in arcs]
    pa = parallel.analyse(beams, (0.0, 0.0))
    return pa, parallel.pole_drift(beams, pa.centre, 0.3)[0]


CASES.append(Case(name="mechanics.multibeam_joint", run=multibeam_joint, target_s=0.2, repeat=5,
                  note=lambda r: f"k/kt={r[0].rotational_stiffness / r[0].translational_stiffness[0]:.2f} µm² "
                                 f"drift={r[1]:.2f} µm"))


# ---- issue 21 item 13: the co-rotational solve at the size the validation uses (16 elements per beam),
# side by side with OpenSeesPy (the bench extra) at 16 and 64 elements. The same problem solved the same
# way: the same nodes, EA and EI per element (no shear term), corotational elastic beams, node 0 clamped,
# the end wrench a dead load in 10 equal load steps of full Newton with the consistent tangent and a band
# solver, each timed from its mesh to the tip (building its model included). They differ in where a step
# starts and when it stops: memsyn extrapolates from the converged steps (in the chords' log) and stops at
# |R| <= 1e-10 |F| or a correction <= 1e-10 L; OpenSeesPy starts from the last step and stops at
# |du| <= 1e-12 (NormDispIncr). Both end at round-off: the note gives both Newton counts and the tips' gap.

def _opensees_cantilever(mesh, wrench, steps=10, iterations=False):
    """The same mesh as corotational elasticBeamColumn elements in OpenSeesPy, node 1 clamped, the wrench
    on the last node in `steps` load steps of Newton (NormDispIncr 1e-12): the tip (Δx, Δy, Δθ), and with
    `iterations` the Newton iterations over the steps (counted step by step: not the timed way)."""
    import ctypes
    import importlib.util
    import os

    spec = importlib.util.find_spec("openseespylinux")
    if spec is None:
        raise ImportError("openseespy")
    lib = os.path.join(spec.submodule_search_locations[0], "lib")
    for name in ("libquadmath.so.0", "libgfortran.so.4", "libblas.so.3", "liblapack.so.3", "libgomp.so.1"):
        if os.path.exists(os.path.join(lib, name)):  # its wheel ships them but does not find them itself
            ctypes.CDLL(os.path.join(lib, name), mode=ctypes.RTLD_GLOBAL)
    import openseespylinux.opensees as ops

    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for i, (x, y) in enumerate(mesh.X):
        ops.node(i + 1, float(x), float(y))
    ops.fix(1, 1, 1, 1)
    ops.geomTransf("Corotational", 1)
    for e in range(mesh.elements):
        ops.element("elasticBeamColumn", e + 1, e + 1, e + 2, float(mesh.EA[e]), 1.0, float(mesh.EI[e]), 1)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(len(mesh.X), *map(float, wrench))
    ops.system("BandGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-12, 30, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0 / steps)
    ops.analysis("Static")
    if iterations:
        count = 0
        for _ in range(steps):
            ops.analyze(1)
            count += ops.testIter()
        return [ops.nodeDisp(len(mesh.X), k) for k in (1, 2, 3)], count
    ops.analyze(steps)
    return [ops.nodeDisp(len(mesh.X), k) for k in (1, 2, 3)]


MESH16 = corotational.mesh(SEMI, 16)
COUPLE, WRENCH = (0.0, 0.0, 1.0e5), (20.0, -50.0, 1.0e5)


def _tip_note(r, mesh, wrench):
    """Newton iterations, and the tip and iterations against OpenSeesPy's where it is installed."""
    note = f"newton={sum(s.iterations for s in r.steps)}"
    try:
        tip, count = _opensees_cantilever(mesh, wrench, iterations=True)
    except ImportError:
        return note
    gap = max(abs(a - b) for a, b in zip(r.steps[-1].tip, tip))
    return note + f" (OpenSeesPy {count}), 10 steps each, |tip - OpenSeesPy| {gap:.1e} µm"


CASES += [
    Case(name="mechanics.corotational_16el_couple", run=lambda: corotational.solve(MESH16, COUPLE, steps=10), repeat=50,
         peer=lambda: _opensees_cantilever(MESH16, COUPLE), peer_name="OpenSeesPy",
         note=lambda r: _tip_note(r, MESH16, COUPLE)),
    Case(name="mechanics.corotational_16el_wrench", run=lambda: corotational.solve(MESH16, WRENCH, steps=10), repeat=50,
         peer=lambda: _opensees_cantilever(MESH16, WRENCH), peer_name="OpenSeesPy",
         note=lambda r: _tip_note(r, MESH16, WRENCH)),
    Case(name="mechanics.corotational_64el_couple_peer", run=corot_semicircle, repeat=20,
         peer=lambda: _opensees_cantilever(MESH, COUPLE), peer_name="OpenSeesPy",
         note=lambda r: _tip_note(r, MESH, COUPLE)),
]
