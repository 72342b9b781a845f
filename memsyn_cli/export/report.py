"""report.html: one self-contained page per design (pictures embedded as base64, no external file).

Sections: summary; every check with its value and limit (the check's detail) and location; the spec;
the PRB linkage (links, joints, rotation ranges); the kinematics (the method's figures, the search's
candidates and why each lost, a crank-angle scan); the hinge table; the validation (when the design
has one); every picture and the motion animation.

Pictures already written beside the report (synth writes them first, into the same folder) are read
rather than drawn again; missing ones are drawn here.
"""

from __future__ import annotations

import base64
import html
import importlib
import io
import json
from pathlib import Path

# picture modules whose draw(design, None) returns the Figure (memsyn_cli.export.figure's convention)
FAMILY = ("memsyn_cli.export.preview", "memsyn_cli.export.finite_plot", "memsyn_cli.export.burmester_plot",
          "memsyn_cli.export.search_plot")
CSS = """body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1200px;color:#222}
h1{font-size:1.5em}h2{font-size:1.15em;border-bottom:1px solid #ccc;margin-top:1.6em}
table{border-collapse:collapse;font-size:.85em;margin:.4em 0}td,th{border:1px solid #ddd;padding:3px 7px;
text-align:left;vertical-align:top}th{background:#f3f3f3}.pass{color:#176c1a}.fail{color:#b00;font-weight:bold}
pre{background:#f7f7f7;padding:.6em;font-size:.8em;overflow:auto}img{max-width:100%;border:1px solid #eee}
.badge{display:inline-block;padding:2px 8px;border-radius:4px;color:#fff}.ok{background:#2e7d32}.bad{background:#c62828}"""


def _e(v) -> str:
    return html.escape(str(v))


def _num(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (list, tuple)) and all(isinstance(x, (int, float)) for x in v):
        return "(" + ", ".join(_num(float(x)) for x in v) + ")"
    return _e(v)


def _table(head: list[str], rows: list[list], raw: bool = False) -> str:
    h = "".join(f"<th>{_e(c)}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{c if raw else _num(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def _img(data: bytes, mime: str, alt: str) -> str:
    return f'<figure><img alt="{_e(alt)}" src="data:{mime};base64,{base64.b64encode(data).decode()}">' \
           f"<figcaption>{_e(alt)}</figcaption></figure>"


def pictures(design, folder: Path | None) -> dict[str, bytes]:
    """Every picture of the design as PNG bytes: read from `folder` when already written there, else drawn."""
    from memsyn_cli.export.pictures import method_figures as _figures

    targets = {}
    if design.prb is not None:
        targets["preview.png"] = "memsyn_cli.export.preview:draw"
    if getattr(design, "validation", None) is not None:
        targets["validation.png"] = "memsyn_cli.export.validation_plot:draw"
    from memsyn_cli.export import search_plot

    if search_plot.drawable(design):
        targets["search.png"] = "memsyn_cli.export.search_plot:draw"
    targets.update(_figures(design))
    out = {}
    for name, target in targets.items():
        f = folder / name if folder is not None else None
        if f is not None and f.exists():
            out[name] = f.read_bytes()
            continue
        mod, fn = target.split(":")
        draw = getattr(importlib.import_module(mod), fn)
        buf = io.BytesIO()
        fig = draw(design, None) if mod in FAMILY else None
        if fig is None:  # a picture function outside this family writes its file only
            import tempfile

            with tempfile.TemporaryDirectory() as tmp:
                draw(design, Path(tmp) / name)
                out[name] = (Path(tmp) / name).read_bytes()
            continue
        fig.savefig(buf, format="png")
        out[name] = buf.getvalue()
    return out


def _checks(design) -> str:
    rows = [[f'<span class="{"pass" if c.passed else "fail"}">{"pass" if c.passed else "FAIL"}</span>',
             _e(c.name), _e(c.location or ""), _e(c.detail)] for c in design.checks]
    return _table(["", "check", "location", "value and limit"], rows, raw=True)


def _linkage(design) -> str:
    prb = design.prb
    if prb is None:
        return "<p>No PRB linkage (this method makes no device).</p>"
    s = design.scale
    links = [[n, l.length_um, l.length_um * s, ", ".join(l.joints), ", ".join(l.points),
              "ground" if l.ground else ("virtual" if l.virtual else "")] for n, l in prb.links.items()]
    joints = [[n, j.xy_um, " – ".join(j.links), j.range_deg] for n, j in prb.joints.items()]
    return (_table(["link", "PRB length (µm)", f"drawn length at scale {s:g} (µm)", "joints", "points", ""], links)
            + _table(["joint", "position (µm, PRB)", "links", "rotation range (deg)"], joints))


def _kinematics(design) -> str:
    k = design.kinematics
    scalars = [[key, v] for key, v in k.items() if isinstance(v, (int, float, str, bool)) or
               (isinstance(v, list) and len(v) <= 4 and all(isinstance(x, (int, float)) for x in v))]
    out = _table(["key", "value"], scalars)
    cands = k.get("candidates")
    if cands:
        rows = [[c.get("rank"), c.get("phi_start_deg"), c.get("psi_start_deg"),
                 ", ".join(f"{n} {v:.4g}" for n, v in c.get("lengths_um", {}).items()),
                 ", ".join(n for n, f in c.get("flipped", {}).items() if f) or "", c.get("branch"),
                 c.get("transmission_min_deg"), c.get("structural_error_deg_max"), c.get("reason")] for c in cands]
        out += "<h3>Start-angle search: the linkages as the synthesis ranks them</h3>" + _table(
            ["rank", "φ₀ (deg)", "ψ₀ (deg)", "links (µm)", "flipped", "branch", "min transmission (deg)",
             "structural error (deg)", "why"], rows)
        out += f"<pre>{_e(json.dumps(k.get('search', {}), indent=1))}</pre>"
    scan = k.get("crank_scan")
    if scan:
        out += (f"<h3>Crank-angle scan</h3><p>{scan['positions']} positions, step {scan['step_deg']:g}°; real "
                f"Burmester points at {_e(scan['real_intervals_deg'])} deg; chosen {scan.get('chosen_deg')}° "
                f"({_e(scan['why'])}).</p>")
        rows = [[p["crank_angle_deg"], p["transmission_deg"], p["range_closes"],
                 "; ".join(f"({q['xy_um'][0]:.1f}, {q['xy_um'][1]:.1f}) R {q['radius_um']}" for q in p["burmester_points"])]
                for p in scan["with_real_points"][:: max(1, len(scan["with_real_points"]) // 40)]]
        out += _table(["crank (deg)", "transmission (deg)", "range closes", "Burmester points (µm)"], rows)
    return out


def _search(design) -> str:
    """The design search: what it optimised, which candidate it drew and why, and every candidate it judged."""
    choice, cands = getattr(design, "design", None), getattr(design, "candidates", [])
    if choice is None:
        return "<p>No design search in this design.</p>"
    value = "—" if choice.objective_value is None else f"{choice.objective_value:.4g} {choice.objective_unit}"
    die = "—" if choice.die_um is None else f"{choice.die_um[0]:.0f} × {choice.die_um[1]:.0f} µm"
    out = (f"<p>objective <b>{_e(choice.objective)}</b>: {_e(value)}; die (device and anchor layers) {_e(die)}; "
           f"drawn: linkage #{choice.chosen}. {_e(choice.why)}</p>")

    def fig(c, key):
        v = c.figures.get(key)
        return "" if v is None else f"{v:.4g}"

    rows = [[c.rank, _e(", ".join(f"{k} {_num(v)}" for k, v in c.freedoms.items())), c.reached,
             "" if c.scale is None else f"{c.scale:g}", _e(c.hinge),
             "" if c.die_um is None else f"{c.die_um[0]:.0f} × {c.die_um[1]:.0f}",
             fig(c, "target_error_deg_max") or fig(c, "target_error_um_max"),
             fig(c, "input_torque_uNum_max") or fig(c, "input_force_uN_max"), fig(c, "peak_strain_max"),
             f'<span class="{"pass" if c.passed else "fail"}">{"pass" if c.passed else "fail"}</span>',
             ("<b>" + _e(c.verdict) + "</b>") if c.rank == choice.chosen else _e(c.verdict)] for c in cands]
    return out + _table(["rank", "freedoms", "reached", "scale", "hinge", "die (µm)", "target error",
                         "input torque", "peak strain", "", "why"], rows, raw=True)


def _hinges(design) -> str:
    if not design.hinges:
        return "<p>No hinges.</p>"
    rows = [[h.joint, h.type, h.size_um, h.beam.width_um, h.beam.sweep_deg, h.gap_um, h.required_range_deg,
             h.allowable_range_deg, h.peak_strain_at_required, h.peak_stress_MPa_at_required,
             h.rotational_stiffness_uNum_per_rad, h.offset_um, h.drift_um] for h in design.hinges]
    return _table(["joint", "type", "R or leaf (µm)", "w (µm)", "sweep (deg)", "gap (µm)", "needs ± (deg)", "allows ± (deg)",
                   "peak strain", "peak stress (MPa)", "stiffness (µN·µm/rad)", "elastic-centre offset (µm)",
                   "pole drift (µm)"], rows)


def _validation(design) -> str:
    """The validation block, when the design has one (memsyn_cli.validation); its figure is with the pictures."""
    val = getattr(design, "validation", None)
    if not val:
        return "<p>No validation in this design (run <code>memsyn validate DESIGN.json</code>).</p>"
    data = val if isinstance(val, dict) else val.model_dump(mode="json")
    rows = [[k, v] for k, v in data.items() if not isinstance(v, (dict, list))]
    rows += [[k, v] for k, v in data.items() if isinstance(v, list) and len(v) <= 4
             and all(isinstance(x, (int, float)) for x in v)]
    checks = [c for c in design.checks if c.name.startswith("validation")]
    return _table(["key", "value"], rows) + (f"<p>{len(checks)} validation checks, in the table of checks above.</p>"
                                             if checks else "")


def render(design, folder: Path | None = None, gif: bytes | None = None) -> str:
    import yaml

    failed = [c for c in design.checks if not c.passed]
    badge = ('<span class="badge ok">all checks pass</span>' if not failed else
             f'<span class="badge bad">{len(failed)} of {len(design.checks)} checks fail</span>')
    pics = pictures(design, folder)
    if gif is None and design.prb is not None:
        g = folder / "motion.gif" if folder is not None else None
        if g is not None and g.exists():
            gif = g.read_bytes()
        else:
            from memsyn_cli.export import motion

            gif = motion.gif_bytes(design)
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{_e(design.name)} — memsyn report</title>"
             f"<style>{CSS}</style></head><body>",
             f"<h1>{_e(design.name)} {badge}</h1>",
             f"<p>method <b>{_e(design.kinematics.get('method'))}</b> on {_e(design.topology.kind)} "
             f"(mobility {design.topology.mobility}); drawn at scale {design.scale:g}; memsyn {_e(design.memsyn_version)}."
             " The method is that of <i>Functional Synthesis of a New Class of Micro Electro-Mechanical Systems</i>.</p>",
             "<h2>Checks</h2>", _checks(design),
             "<h2>Pictures</h2>", "".join(_img(b, "image/png", n) for n, b in pics.items()),
             (_img(gif, "image/gif", "motion.gif: the device and its PRB linkage through the motion") if gif else ""),
             "<h2>PRB linkage</h2>", _linkage(design),
             "<h2>Kinematics</h2>", _kinematics(design),
             "<h2>Design search</h2>", _search(design),
             "<h2>Hinges</h2>", _hinges(design),
             "<h2>Validation</h2>", _validation(design),
             "<h2>Spec</h2>", f"<pre>{_e(yaml.safe_dump(design.spec, sort_keys=False))}</pre>",
             "</body></html>"]
    return "\n".join(parts)


def write(design, path: Path) -> None:
    path = Path(path)
    path.write_text(render(design, path.parent), encoding="utf-8")
