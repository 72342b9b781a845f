"""Positions are the user's (issue 10): a task of positions is drawn through the spec's µm as given.

Independent values: the positions are read from the spec files themselves (YAML), not from the
design; the drawn ones from the mask's marker polygons and the drawn PRB configurations.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from shapely.geometry import Polygon

ROOT = Path(__file__).parents[1]


def _given(name: str) -> np.ndarray:
    syn = yaml.safe_load((ROOT / "specs" / name).read_text())["synthesis"]
    rows = syn.get("poses") or syn.get("points")
    return np.array([[r["x_um"], r["y_um"]] for r in rows])


@pytest.mark.parametrize("name", ["guidance_5pose.yaml", "path_timed.yaml"])
def test_drawn_through_the_given_positions(cli, tmp_path, name):
    """Drawn coordinates equal the spec's to 0.01 µm (or the run fails with exit 1)."""
    code, out, _ = cli("synth", ROOT / "specs" / name, "-o", tmp_path, "--formats", "json")
    d = json.loads(next(tmp_path.glob("*/design.json")).read_text())
    if code == 1:  # allowed only as an honest failure at the given size, never a rescaled drawing
        assert d["scale"] == 1 and d["layout"] is None, out
        return
    assert code == 0, out
    given = _given(name)
    assert d["scale"] == 1 and not d["motion_scaled"] and d["scale_note"] is None
    prb = d.get("prb_drawn") or d["prb"]  # the linkage drawn
    (point,) = prb["points_um"]
    drawn = np.array([c[point] for c in prb["configurations"]]) * d["scale"]
    comp = d.get("compensation") or {}
    if comp.get("applied"):  # compensated (issue 18): the linkage through the shifted targets, the device through
        # the given positions within the spec's budget (its validated coupler point re-evaluated here)
        assert np.max(np.hypot(*(drawn - np.array(comp["targets"])[:, :2]).T)) <= 0.01
        c = d["validation"]["curves"]
        t, dev = np.asarray(c["input_deg"]), np.asarray(c["point"]["device"])
        idx = [int(np.argmin(np.abs(t - r))) for r in prb["joints"]["D"]["rotation_deg"]]
        budget = yaml.safe_load((ROOT / "specs" / name).read_text())["synthesis"].get("max_position_error_um", 2.0)
        assert np.max(np.hypot(*(dev[idx] - given).T)) <= budget
    else:
        assert np.max(np.hypot(*(drawn - given).T)) <= 0.01
    marker = [p for p in d["layout"]["layers"]["marker"]["polygons"] if p["tag"] == f"point:{point}"]
    c = Polygon(marker[0]["exterior"]).centroid
    ref = given[prb["reference"]]
    assert np.hypot(c.x - ref[0], c.y - ref[1]) <= 0.01


def _tiny(name: str, factor: float) -> str:
    """The spec with its positions shrunk by `factor` (hinges no longer fit at the given size)."""
    spec = yaml.safe_load((ROOT / "specs" / name).read_text())
    for r in spec["synthesis"].get("poses") or spec["synthesis"]["points"]:
        r["x_um"] *= factor
        r["y_um"] *= factor
    for key in ("crank_pivot_um", "rocker_pivot_um"):
        if key in spec["synthesis"]:
            spec["synthesis"][key] = [v * factor for v in spec["synthesis"][key]]
    spec["synthesis"].pop("center_points_um", None)
    spec.pop("process", None)  # the default RIE (guidance_5pose itself is drawn on DRIE since issue 18)
    return yaml.safe_dump(spec)


def test_auto_never_rescales_positions(cli, tmp_path):
    """Poses too small for the hinges: `scale: auto` keeps them (scale 1) and fails, saying what would fit."""
    spec = tmp_path / "small.yaml"
    spec.write_text(_tiny("guidance_5pose.yaml", 0.5))
    code, out, _ = cli("synth", spec, "-o", tmp_path / "out")
    assert code == 1, out
    d = json.loads((tmp_path / "out" / "guidance_5pose" / "design.json").read_text())
    assert d["scale"] == 1 and d["layout"] is None
    (sc,) = [c for c in d["checks"] if c["name"] == "scale"]
    assert not sc["passed"]
    assert "larger poses: the spec's positions × 2 pass" in sc["detail"], sc["detail"]
    assert "shallower etch" in sc["detail"] and "thinnest line" in sc["detail"]
    assert not (tmp_path / "out" / "guidance_5pose" / "mask.gds").exists()


def _scaled(tmp_path, process: dict | None) -> Path:
    """guidance_5pose with its poses halved, at layout.scale 2 (`process`: None keeps _tiny's default RIE)."""
    spec = tmp_path / "scaled.yaml"
    body = yaml.safe_load(_tiny("guidance_5pose.yaml", 0.5).replace("scale: auto", "scale: 2"))
    body["synthesis"].update(max_position_error_um=5.0, max_angle_error_deg=1.2)  # the note, not the budget, here
    body["validation"] = {"modal": False}  # the half-size poses' parasitic mode is 2.9x the mechanism's: not this test's
    if process is not None:
        body["process"] = process
    spec.write_text(yaml.safe_dump(body))
    return spec


def test_explicit_scale_on_positions_says_so(cli, tmp_path):
    """A number the spec gives is honoured on a task of positions, and the outputs say the motion is scaled. On
    guidance_5pose's own process (DRIE): on the default RIE no device of the half-size poses at scale 2 has a mask
    the DRC passes (the next test)."""
    process = yaml.safe_load((ROOT / "specs" / "guidance_5pose.yaml").read_text())["process"]
    code, out, _ = cli("synth", _scaled(tmp_path, process), "-o", tmp_path / "out", "--formats", "json")
    assert code == 0, out
    d = json.loads((tmp_path / "out" / "guidance_5pose" / "design.json").read_text())
    assert d["scale"] == 2 and d["motion_scaled"] and "×2" in d["scale_note"]
    assert "motion is scaled ×2" in out
    assert d["layout"] is not None and all(c["passed"] for c in d["checks"] if c["name"].startswith("drc"))


def test_explicit_scale_writes_no_mask_the_drc_refuses(cli, tmp_path):
    """The same poses and scale on RIE: the design loop judges each candidate's mask by the DRC, so the run either
    writes a mask the DRC passes or fails with no mask, the refused mask's rules named in design_loop[] (the 220°
    arc at L leaves a slot under the 9.4 µm notch limit against the input link; the 180° arc does not fit; before
    the loop ran the DRC, that mask was written and failed drc-notch)."""
    code, out, _ = cli("synth", _scaled(tmp_path, None), "-o", tmp_path / "out", "--formats", "json")
    d = json.loads((tmp_path / "out" / "guidance_5pose" / "design.json").read_text())
    assert d["scale"] == 2 and d["motion_scaled"] and "×2" in d["scale_note"]
    drc = [c for c in d["checks"] if c["name"].startswith("drc")]
    if code == 0:
        assert d["layout"] is not None and drc and all(c["passed"] for c in drc), out
        return
    assert code == 1 and d["layout"] is None, out
    refused = [f for r in d["design_loop"] for f in r["failed"] if f.startswith("drc-")]
    assert refused and all("µm]" in f for f in refused), d["design_loop"]  # each with where its mask fails
    assert not any(c["passed"] for c in drc)  # only the refused mask's failed rules: no mask was judged as written
