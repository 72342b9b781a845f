"""`memsyn verify` (issue 11): memsyn's DRC and KLayout's, every rule, on the same mask.gds: the
platform example, and the 10 × 10 platform array + 1 mm SOI plate of bench_drc written as one GDS.
The peer is KLayout's side alone (`verify.klayout_rules`): the ratio is KLayout's share of the
time. Needs the `verify` extra; without it the cases are reported as errors."""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

from bench_drc import _array, _platform
from run import Case

from memsyn_cli.commands import verify


@functools.cache
def _folder() -> Path:
    from memsyn_cli.export.files import write_design_folder

    d, _ = _platform()
    return write_design_folder(d, Path(tempfile.mkdtemp(prefix="bench-verify-")), ["json", "gds"])


@functools.cache
def _array_folder() -> Path:
    """The array as mask.gds beside the platform's design.json (its process and layer map; the
    memsyn-only hinge rule then judges the one platform of the design.json)."""
    import shutil

    from memsyn_cli.export import gds
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    layers, _, _ = _array()
    out = Path(tempfile.mkdtemp(prefix="bench-verify-array-"))
    shutil.copy(_folder() / "design.json", out / "design.json")
    lay = Layout(layers={"device": LayerData(layer=1, polygons=[PolygonData(e, list(h), t) for e, h, t in layers["device"]])})
    gds.write(lay, "array", out / "mask.gds")
    return out


def _kl(folder: Path):
    from memsyn_cli.commands.drc import inputs

    _, rules, _, lmap, *_ = inputs(folder / "mask.gds")
    return verify.klayout_rules(folder / "mask.gds", lmap, rules)


def _note(result) -> str:
    rows, _ = result
    bad = [r.rule for r in rows if not r.agree]
    return f"{sum(not r.clean for r in rows)} rules violated, " + (f"DISAGREE on {bad}" if bad else "engines agree")


CASES = [
    Case("verify: platform-3dof mask, every rule, both engines", lambda: verify.compare(_folder()), repeat=3,
         setup=_folder, peer=lambda: _kl(_folder()), peer_name="KLayout's rules alone", note=_note),
    Case("verify: 10x10 platform array + 1 mm SOI plate mask", lambda: verify.compare(_array_folder()), repeat=1,
         setup=_array_folder, peer=lambda: _kl(_array_folder()), peer_name="KLayout's rules alone", note=_note, once=True),
]
