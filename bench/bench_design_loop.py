"""The design loop (issue 10): synthesis -> hinges -> drawing -> validation -> correction, whole; and the
design search (issue 18): every example spec through pipeline.run, with the candidates it judged, drew and
validated (target: 30 s CPU a spec).

Targets from the issue: a four-bar function generator under 5 s, the platform under 10 s, each with
the number of validation runs it took. Also the platform's scale search without validation, where the
loop judges the cheap hinge checks first and draws only candidates that pass them (before the loop,
14 trial scales were drawn in full, 12 of them failing hinge-drift, which needs no polygons).
"""

from pathlib import Path

from run import Case

ROOT = Path(__file__).resolve().parents[1]


def _loop(name: str, validation: bool, **override):
    """The design loop as the pipeline runs it (compensation included), counting validation runs.
    `override`: dotted spec keys set on top of the example (e.g. a fixed scale and a tighter budget)."""
    def go():
        import yaml

        from memsyn_cli import kinematics, pipeline
        from memsyn_cli.mechanics.materials import resolve
        from memsyn_cli.spec.design import DesignSpec
        from memsyn_cli.topology import graph
        from memsyn_cli.validation import validate

        d = yaml.safe_load((ROOT / "specs" / f"{name}.yaml").read_text())
        d["validation"] = {**(d.get("validation") or {}), "enabled": validation}
        for key, value in override.items():
            *path, last = key.split(".")
            node = d
            for k in path:
                node = node.setdefault(k, {})
            node[last] = value
        spec = DesignSpec.model_validate(d)
        kin = kinematics.synthesize(graph.build(spec.mechanism), spec.mechanism, spec.synthesis)
        runs = []

        def counted(*args):
            runs.append(args[-1])
            return validate(*args)

        out = pipeline.loop(spec, kin, resolve(spec.material), counted)
        return out, len(runs)
    return go


def _note(result) -> str:
    out, runs = result
    drawn = sum(r.reached != "hinges" for r in out.rounds)
    v = out.validation
    err = f", target error {v.target_error_deg_max:.3g}°" if v is not None and v.target_error_deg_max is not None else ""
    c = out.compensation
    comp = (f", compensation {c.iterations} it. {c.residual_deg[0]:.3g}° → {min(c.residual_deg):.3g}°"
            + ("" if c.applied else " (not kept)")) if c is not None else ""
    return (f"{'passes' if out.passed else 'FAILS'} at scale {out.scale:g}; {len(out.rounds)} rounds, {drawn} drawn, "
            f"{runs} validation runs{err}{comp}")


def _search(name: str):
    """pipeline.run of an example spec (the design search over its ranked linkages), counting validation runs."""
    def go():
        import time

        from memsyn_cli import pipeline
        from memsyn_cli.spec.design import DesignSpec
        from memsyn_cli.spec.loader import load
        from memsyn_cli.validation import validate

        spec, _ = load(ROOT / "specs" / f"{name}.yaml", DesignSpec)
        runs = []

        def counted(*args):
            runs.append(args[-1])
            return validate(*args)

        t0 = time.process_time()
        design = pipeline.run(spec, device=counted)
        cpu = time.process_time() - t0
        return design, len(runs), cpu
    return go


def _search_note(result) -> str:
    d, runs, cpu = result
    drawn = {r.candidate for r in d.design_loop if r.reached != "hinges"}
    validated = {r.candidate for r in d.design_loop if r.reached == "validated"}
    ch = d.design
    die = f"{ch.die_um[0]:.0f} × {ch.die_um[1]:.0f} µm" if ch and ch.die_um else "no die"
    err = d.validation.target_error_deg_max if d.validation is not None else None
    return (f"{'passes' if d.passed else 'FAILS'}: #{ch.chosen} at scale {d.scale:g}, die {die}"
            + (f", error {err:.3g}°" if err is not None else "")
            + f"; {len(d.candidates)} judged, {len(drawn)} drawn, {len(validated)} validated; {len(d.design_loop)} "
              f"rounds ({len(d.design_loop) / cpu:.1f}/s), {runs} validations ({runs / cpu:.1f}/s); {cpu:.1f} s CPU")


CASES = [
    Case("design loop: four-bar function generator (function_log10)", _loop("function_log10", True),
         target_s=5.0, repeat=1, note=_note),
    Case("design loop: four-bar function generator (fourbar_function)", _loop("fourbar_function", True),
         target_s=5.0, repeat=1, note=_note),
    Case("design loop: four-bar, compensated (fourbar_function at 1.25x, budget 0.25 deg)",
         _loop("fourbar_function", True, **{"layout.scale": 1.25, "synthesis.max_structural_error_deg": 0.25}),
         target_s=5.0, repeat=1, note=_note),
    Case("design loop: platform, validation inside", _loop("platform_3dof", True), target_s=10.0, repeat=1,
         note=_note),
    Case("design loop: platform scale search, no validation", _loop("platform_3dof", False), repeat=2, note=_note),
    *[Case(f"design search: {name}", _search(name), target_s=30.0, repeat=1, note=_search_note,
           once=True)
      for name in ("function_log10", "fourbar_function", "function_search", "platform_3dof")],
]
