"""Kinetostatic validation of the drawn device (seed §3 step 4, §2.2): how it really moves, what it
takes to drive it, and whether it survives.

API (a pure function of stage results; no Design needed, no files):

    from memsyn_cli.validation import validate
    v = validate(prb, hinges, material, process, kinematics, spec, scale)
    v.checks            # list[memsyn_cli.checks.Check]: validation-converged, -target, -strain, -contact
                        # (with hinges.contact: bearing, -contact judges the bearing pins and -gap every other contact)
    v.target_error_deg_max, v.peak_strain_max, v.min_gap_um, v.torque_ratio_to_prb, v.hinges[...]

    prb         memsyn_cli.prb.PrbLinkage as the synthesis made it (KinematicsResult.prb, unscaled)
    hinges      list[memsyn_cli.hinges.model.Hinge] as placed on prb.scaled(scale) (scale.Fit.hinges)
    material    memsyn_cli.mechanics.materials.Material (materials.resolve(spec.material))
    process     memsyn_cli.spec.material.ProcessSpec (spec.process: the etch depth is the beams' depth)
    kinematics  the `kinematics` report dict ({"method": ..., **KinematicsResult.report})
    spec        memsyn_cli.spec.design.DesignSpec (synthesis targets and budget, hinges.range_margin,
                the `validation:` section: actuation, steps, range_margin, elements_per_beam)
    scale       drawn device / PRB linkage (scale.Fit.scale)
    returns     memsyn_cli.validation.model.Validation (design.json `validation`; `.checks` excluded there)

Raises memsyn_cli.errors.InputError for a mechanism it does not know (four-bars and the 3-DOF platform
are known) or a `validation:` section that does not fit the mechanism. Cost: a four-bar at 40 steps
is about 0.1–0.3 s, the platform under 1 s (bench/bench_validation.py).

The model (memsyn_cli.validation.frame): every hinge beam as co-rotational beam elements, every link a
rigid body carrying its beams' end nodes, the ground clamped, the drivers as constraints whose
Lagrange multipliers are the actuator loads; the PRB linkage as the same bodies joined by pins.
The independent check is memsyn_cli.validation.continuum (plane-stress FE of the drawn polygons).
"""

from __future__ import annotations

from memsyn_cli.validation.model import Validation


def validate(prb, hinges, material, process, kinematics: dict, spec, scale: float = 1.0) -> Validation:
    """The drawn device's validation at the nominal etch and, when it passes there, at the low and high etch
    corners of its process (memsyn_cli.validation.corners: `Validation.corners`, every check judged at all three)."""
    from memsyn_cli.mechanics.corotational import single_thread
    from memsyn_cli.validation import analysis as an
    from memsyn_cli.validation import corners, roots

    drawn = prb.scaled(scale)
    r = an.roles(drawn, spec.synthesis.method)
    vs = spec.validation
    margin = vs.range_margin or spec.hinges.range_margin
    grid, lo, hi = an._grid(drawn, r, margin, vs.steps)

    def model(hs):
        return an.build(drawn, hs, material, process.depth_um, vs, r, spec=spec, process=process)

    # the strain concentration at each drawn beam root (memsyn_cli.validation.roots, continuum, cached per geometry)
    fillets = roots.fillets(hinges, material, process) if vs.root_fillets else None  # as layout.build draws them
    factors = roots.root_factors(hinges, material, process, fillet=fillets)

    def at(delta: float, guess=None):  # the device etched `delta` µm more from each edge than nominal
        m = model([h.etched(delta) for h in hinges] if delta else hinges)
        samples, ok = corners.march_from(m, guess) if guess else an.march(m, grid)
        return roots.apply(an.measure(m, samples, ok, spec, kinematics, r, scale, (lo, hi), material), factors), samples

    with single_thread():
        nominal, samples = at(0.0)
        return corners.judge(nominal, samples, lambda d, g: at(d, g)[0], process)


__all__ = ["Validation", "validate"]
