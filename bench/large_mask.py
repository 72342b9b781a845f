"""The large mask of issue 11's benchmark, shared by bench_drc and bench_export: the platform
device (specs/platform_3dof.yaml) and a 1 × 1 mm released SOI plate with its release holes."""

from __future__ import annotations

import functools
import os
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
PLATE_UM = 1000.0
PLATE_STRIPS = 10  # the perforated plate cut in strips, each well under 4000 vertices with its holes


@functools.cache
def platform():
    """(spec, design) of the platform example. With MEMSYN_BENCH_DESIGN=FILE the design is read
    from that design.json (written there on the first run), so fresh processes skip the synthesis."""
    from memsyn_cli.spec.design import DesignSpec
    from memsyn_cli.spec.loader import load

    spec, _ = load(ROOT / "specs" / "platform_3dof.yaml", DesignSpec)
    cache = os.environ.get("MEMSYN_BENCH_DESIGN")
    if cache and Path(cache).exists():
        from memsyn_cli.design import Design

        return spec, Design.from_json(Path(cache).read_text(encoding="utf-8"))
    from memsyn_cli.pipeline import run

    d = run(spec)
    if cache:
        Path(cache).write_text(d.to_json(), encoding="utf-8")
    return spec, d


def plate(hole_um: float, origin: tuple[float, float], trench_um: float | None = None) -> dict[str, list]:
    """The 1 mm plate at `origin` (its lower-left corner, on the 1 nm grid), released by an 8 µm HF
    undercut with square holes `hole_um` across (memsyn_cli.layout.release.plate), as
    {layer: [(exterior, holes, tag)]}: "device" the perforated plate in strips (polygons with holes),
    "release" the holes; with `trench_um`, "etch" the holes and the trench band around the plate
    (a ring: one polygon with one hole)."""
    import shapely
    from shapely.geometry import box
    from shapely.geometry.polygon import orient

    from memsyn_cli.layout import release
    from memsyn_cli.spec.material import ProcessSpec

    soi = ProcessSpec(etch="soi", depth_um=50, release_hole_um=hole_um, undercut_um=8.0)
    body, holes = release.plate(PLATE_UM, soi, soi.min_line_um)
    off = np.asarray(origin, float)

    def rings(g):
        g = orient(g)
        return (np.round(np.asarray(g.exterior.coords)[:-1] + off, 3),
                [np.round(np.asarray(r.coords)[:-1] + off, 3) for r in g.interiors])

    perforated = body.difference(shapely.union_all(holes))
    xs = np.linspace(0, PLATE_UM, PLATE_STRIPS + 1)
    strips = []
    for a, b in zip(xs, xs[1:]):
        s = shapely.clip_by_rect(perforated, a, 0, b, PLATE_UM)
        strips += [(*rings(g), "plate") for g in getattr(s, "geoms", [s])]
    squares = [(*rings(h), "hole:plate") for h in holes]
    out = {"device": strips, "release": squares}
    if trench_um is not None:
        d = round(trench_um, 3)
        ring = box(-d, -d, PLATE_UM + d, PLATE_UM + d).difference(body)
        out["etch"] = [(*rings(ring), "etch:plate")] + squares
    return out
