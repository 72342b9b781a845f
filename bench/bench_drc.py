"""DRC of a large mask (issue 11): a 10 × 10 array of the platform device plus a 1 × 1 mm released
SOI plate with its holes; and 100k polygons (target: under 10 s). The peer is KLayout's
width/space check on the same merged polygons, where the `verify` extra is installed."""

from __future__ import annotations

import functools

import large_mask
import numpy as np
from run import Case

from memsyn_cli.layout import drc


@functools.cache
def _platform():
    spec, d = large_mask.platform()
    return d, drc.rules_for(spec.process, spec.layout.arc_tolerance_um)


@functools.cache
def _array():
    d, rules = _platform()
    x0, y0, x1, y1 = d.layout.bbox_um
    step = max(x1 - x0, y1 - y0) + 100.0
    items = []
    for name in drc.SILICON:
        for p in d.layout.layers[name].polygons:
            ext = np.asarray(p.exterior)
            items += [(np.round(ext + (i * step, j * step), 3), [], p.tag) for i in range(10) for j in range(10)]
    # the plate's holes at the platform's own rules (RIE 50 µm: 10 µm trench), left of the array, clear of it
    plate = large_mask.plate(rules.min_trench_um, (round(x0) - 1100.0, round(y0)))
    return {"device": items + plate["device"]}, rules, len(plate["release"])


def _drc_array():
    layers, rules, _ = _array()
    return drc.check(layers, rules, None)


@functools.cache
def _squares():
    n = 100_000
    k = int(np.ceil(np.sqrt(n)))
    i, j = np.divmod(np.arange(n), k)
    c = np.c_[i * 30.0, j * 30.0]
    sq = np.array([(0, 0), (20, 0), (20, 20), (0, 20)], float)
    return {"device": [(sq + c[m], [], "") for m in range(n)]}


def _drc_squares():
    _, rules = _platform()
    return drc.check(_squares(), rules, None)


def _klayout_array():
    import klayout.db as kdb

    layers, rules, _ = _array()
    reg = kdb.Region()
    for ext, holes, _ in layers["device"]:
        p = kdb.Polygon([kdb.Point(round(x * 1000), round(y * 1000)) for x, y in ext])
        for h in holes:
            p.insert_hole([kdb.Point(round(x * 1000), round(y * 1000)) for x, y in h])
        reg.insert(p)
    reg = reg.merged()
    reg.width_check(round((rules.min_line_um - rules.grace_um) * 1000)).count()
    reg.space_check(round((rules.min_trench_um - rules.grace_um) * 1000)).count()


def _has_klayout():
    try:
        import klayout.db  # noqa: F401
        return True
    except ImportError:
        return False


CASES = [
    Case("drc: 10x10 platform array + 1 mm SOI plate", _drc_array, repeat=1,
         peer=_klayout_array if _has_klayout() else None, peer_name="klayout width+space",
         note=lambda r: f"{r.polygons} polygons, {r.vertices} vertices, {len(r.violations)} violations, {r.bodies} bodies"),
    Case("drc: 100k squares", _drc_squares, target_s=10.0, repeat=1,
         note=lambda r: f"{r.polygons} polygons, {len(r.violations)} violations"),
]
