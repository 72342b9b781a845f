"""The design loop (issue 10): synthesis -> hinges -> drawing -> validation -> correction, whole.

Targets from the issue: a four-bar function generator under 5 s, the platform under 10 s, each with
the number of validation runs it took. Also the platform's scale search without validation, where the
loop judges the cheap hinge checks first and draws only candidates that pass them (before the loop,
14 trial scales were drawn in full, 12 of them failing hinge-drift, which needs no polygons).
"""

from pathlib import Path

from run import Case

ROOT = Path(__file__).resolve().parents[1]


def _loop(name: str, validation: bool):
    def go():
        from memsyn_cli import design_loop, kinematics, scale
        from memsyn_cli.mechanics.materials import resolve
        from memsyn_cli.spec.design import DesignSpec
        from memsyn_cli.spec.loader import load
        from memsyn_cli.topology import graph
        from memsyn_cli.validation import validate

        spec, _ = load(ROOT / "specs" / f"{name}.yaml", DesignSpec)
        kin = kinematics.synthesize(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)
        mat = resolve(spec.material)
        report = {"method": kin.method, **kin.report}
        runs = []

        def device(s, hinges):
            runs.append(s)
            return validate(kin.prb, hinges, mat, spec.process, report, spec, s)

        out = design_loop.design(kin.prb, spec, mat, angles=scale.angles_only(kin.method),
                                 validate=device if validation else None)
        return out, len(runs)
    return go


def _note(result) -> str:
    out, runs = result
    drawn = sum(r.reached != "hinges" for r in out.rounds)
    v = out.validation
    err = f", target error {v.target_error_deg_max:.3g}°" if v is not None and v.target_error_deg_max is not None else ""
    return (f"{'passes' if out.passed else 'FAILS'} at scale {out.scale:g}; {len(out.rounds)} rounds, {drawn} drawn, "
            f"{runs} validation runs{err}")


CASES = [
    Case("design loop: four-bar function generator (function_log10)", _loop("function_log10", True),
         target_s=5.0, repeat=1, note=_note),
    Case("design loop: four-bar function generator (fourbar_function)", _loop("fourbar_function", True),
         target_s=5.0, repeat=1, note=_note),
    Case("design loop: platform, validation inside", _loop("platform_3dof", True), target_s=10.0, repeat=1,
         note=_note),
    Case("design loop: platform scale search, no validation", _loop("platform_3dof", False), repeat=2, note=_note),
]
