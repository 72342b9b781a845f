"""Issue 13: the designer's loop. Start-angle search of a three-point function generator (36 × 36 nodes, an
exact Freudenstein solve at each; target < 2 s), the crank-angle scan of an infinitesimal Burmester synthesis
(360 positions; target < 0.5 s), and report.html + motion.gif of the seed's platform (target < 3 s)."""

from __future__ import annotations

import math

import numpy as np
from run import Case

from memsyn_cli.kinematics.fourbar import Fourbar

SEED = Fourbar(ground=260, input=45, coupler=140, output=200)  # seed Table 3
SPEC = {"name": "square", "mechanism": {"kind": "fourbar", "ground_um": 1000},
        "synthesis": {"method": "freudenstein", "search": {"grid": 36},
                      "function": {"expr": "x**2", "x_range": [0, 1], "phi_span_deg": 60, "psi_span_deg": 60}}}
_state: dict = {}


def _spec():
    from memsyn_cli.spec.design import DesignSpec

    return DesignSpec.model_validate(SPEC)


def _search():
    """The method end to end: screen 1296 nodes, synthesise the best 15 in full, rank, keep 5."""
    from memsyn_cli import kinematics
    from memsyn_cli.topology import graph

    s = _state.setdefault("spec", _spec())
    return kinematics.synthesize(graph.build(s.mechanism), s.mechanism, s.synthesis)


def _screen_loop():
    """Peer: the same 1296 exact solves and judgements one node at a time (the method's own scalar path)."""
    from memsyn_cli.errors import InputError
    from memsyn_cli.kinematics import freudenstein as fr

    s = _state.setdefault("spec", _spec())
    fs = s.synthesis.function
    ok = 0
    for p0 in np.radians(np.arange(36) * 10.0):
        for q0 in np.radians(np.arange(36) * 10.0):
            fmap = fr.FunctionMap(fs, p0, q0)
            phi, psi = fmap.pairs()
            try:
                K, _ = fr.solve_K(phi, psi)
                a, b, c, flip = fr.lengths(K, 1000.0)
                fb = Fourbar(1000.0, a, b, c)
                off = (math.pi * flip[0], math.pi * flip[1])
                br = fr.common_branch(fb, phi + off[0], psi + off[1])
                fr.structural_error(fb, fmap, br, samples=181, offsets=off)
                ok += 1
            except InputError:
                pass
    return ok


def _scan():
    from memsyn_cli.kinematics.search import crank_scan

    return crank_scan(SEED, "open", np.arange(0.0, 360.0))


def _scan_scalar():
    """Peer: the exact single-position analysis at each of the 360 positions."""
    from memsyn_cli.kinematics.burmester_infinitesimal import analyse
    from memsyn_cli.kinematics.invariants import MotionError

    out = 0
    for d in range(360):
        try:
            out += len(analyse(SEED, math.radians(d), "open").burmester) > 0
        except MotionError:
            pass
    return out


def _platform():
    if "platform" not in _state:
        from pathlib import Path

        from memsyn_cli import api

        _state["platform"] = api.synthesize(Path(__file__).resolve().parents[1] / "specs" / "platform_3dof.yaml")
    return _state["platform"]


def _pictures_written():
    """synth's order: the pictures are written first, into the folder the report then reads."""
    import tempfile
    from pathlib import Path

    from memsyn_cli.export import finite_plot, preview

    d = _platform()
    if "folder" not in _state:
        _state["folder"] = Path(tempfile.mkdtemp(prefix="bench-designer-"))
        preview.draw(d, _state["folder"] / "preview.png")
        finite_plot.function_figure(d, _state["folder"] / "function.png")


def _report_gif_synth():
    from memsyn_cli.export import motion, report

    d, folder = _platform(), _state["folder"]
    motion.write(d, folder / "motion.gif")
    report.write(d, folder / "report.html")
    return (folder / "report.html").stat().st_size, (folder / "motion.gif").stat().st_size


def _report_gif_export():
    """`memsyn export --report` on a design.json alone: the pictures are drawn for the report."""
    from memsyn_cli.export import motion, report

    d = _platform()
    gif = motion.gif_bytes(d)
    return len(report.render(d, None, gif)), len(gif)


CASES = [
    Case("designer: start-angle search 36x36, 3 points (exact per node)", _search, target_s=2.0, repeat=3,
         peer=_screen_loop, peer_name="node-by-node loop",
         note=lambda r: f"{r.report['search']['linkages_valid']} linkages, best SE "
                        f"{r.report['structural_error_deg_max']:.3g}°"),
    Case("designer: crank-angle scan, 360 positions", _scan, target_s=0.5, repeat=3, peer=_scan_scalar,
         peer_name="exact per-position analysis", note=lambda r: f"{sum(bool(x['burmester_points']) for x in r)} "
                                                                  "positions with real points"),
    Case("designer: platform report.html + motion.gif (synth: pictures written)", _report_gif_synth, target_s=3.0,
         repeat=3, setup=_pictures_written, note=lambda r: f"html {r[0] / 1e3:.0f} kB, gif {r[1] / 1e3:.0f} kB"),
    Case("designer: platform report.html + motion.gif (export --report: pictures drawn)", _report_gif_export,
         target_s=3.0, repeat=2, setup=_platform, note=lambda r: f"html {r[0] / 1e3:.0f} kB, gif {r[1] / 1e3:.0f} kB"),
]
