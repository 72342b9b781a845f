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
