"""Mask export: memsyn's layout model and writers against raw gdstk / ezdxf on the same polygons.

Cases (for `make bench`, bench/run.py): N random 200-vertex polygons on the 1 nm grid,
N = 1000 / 10k (and 100k with MEMSYN_BENCH_BIG=1: minutes, GBs of files):
- layout model + GDS write  vs  gdstk.Polygon + write_gds       (target: within 3x at 100k, < 1 GB)
- layout model + OASIS      vs  gdstk write_oas
- layout model + DXF        vs  ezdxf add_lwpolyline + saveas  (target: within 1.2x; memsyn streams)
- export of the platform design with N polygons more: GDS + preview.png (target: within 10x raw GDS, < 1 GB)
- a 10 x 10 array of the platform device (device, anchor, etch, text) to GDS, OASIS, DXF.

`python bench/bench_export.py [N ...]` runs each step once in a fresh process (so each peak RSS is
its own) and prints a table of times, peak RSS and ratios.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from run import Case  # noqa: E402

TMP = Path(tempfile.mkdtemp(prefix="memsyn-bench-export-"))
_ARRAYS: dict[int, list[np.ndarray]] = {}


def arrays(n: int) -> list[np.ndarray]:
    """n random star-shaped 200-vertex polygons (valid, on the 1 nm grid), spread over 1 cm."""
    if n not in _ARRAYS:
        rng = np.random.default_rng(n)
        t = np.linspace(0, 2 * np.pi, 200, endpoint=False)
        side = int(np.ceil(np.sqrt(n)))
        out = []
        for k in range(n):
            r = 20 + 5 * rng.random(200)
            c = 100.0 * np.array([k % side, k // side])
            out.append(np.round(np.c_[c[0] + r * np.cos(t), c[1] + r * np.sin(t)], 3))
        _ARRAYS[n] = out
    return _ARRAYS[n]


def model(n: int):
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    return Layout(layers={"device": LayerData(layer=1, polygons=[PolygonData(a) for a in arrays(n)])})


def memsyn_file(n: int, fmt: str):
    """memsyn's writer (export.gds) for fmt "gds" or "oas"."""
    from memsyn_cli.export import gds

    (gds.write if fmt == "gds" else gds.write_oas)(model(n), "bench", TMP / f"m{n}.{fmt}")


def raw_file(n: int, fmt: str):
    """The same polygons written by gdstk directly, with the options memsyn uses (export.gds)."""
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    cell = lib.new_cell("bench")
    cell.add(*[gdstk.Polygon(a, layer=1) for a in arrays(n)])
    if fmt == "gds":
        lib.write_gds(str(TMP / f"r{n}.gds"), max_points=4000)
    else:
        lib.write_oas(str(TMP / f"r{n}.oas"), compression_level=6, detect_rectangles=True, detect_trapezoids=True,
                      validation="crc32")


def memsyn_gds(n: int):
    memsyn_file(n, "gds")


def raw_gds(n: int):
    raw_file(n, "gds")


def memsyn_oas(n: int):
    memsyn_file(n, "oas")


def raw_oas(n: int):
    raw_file(n, "oas")


def memsyn_dxf(n: int):
    from memsyn_cli.export import dxf

    dxf.write(model(n), TMP / f"m{n}.dxf")


def raw_dxf(n: int):
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.layers.add("L1D0")
    msp = doc.modelspace()
    for a in arrays(n):
        msp.add_lwpolyline(a.tolist(), close=True, dxfattribs={"layer": "L1D0"})
    doc.saveas(str(TMP / f"r{n}.dxf"))


_PLATFORM = {}


def platform():
    if not _PLATFORM:
        from memsyn_cli.pipeline import run
        from memsyn_cli.spec.design import DesignSpec
        from memsyn_cli.spec.loader import load

        spec, _ = load(HERE.parent / "specs" / "platform_3dof.yaml", DesignSpec)
        _PLATFORM["d"] = run(spec)
    return _PLATFORM["d"]


def export_design(n: int):
    """A design whose layout holds n random polygons more: mask.gds and preview.png (H13's picture)."""
    from memsyn_cli.export import gds, preview
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    d = platform()
    layers = dict(d.layout.layers)
    dev = layers["device"]
    layers["device"] = LayerData(layer=dev.layer, datatype=dev.datatype,
                                 polygons=list(dev.polygons) + [PolygonData(a) for a in arrays(n)])
    big = d.model_copy(update={"layout": Layout(layers=layers, bbox_um=d.layout.bbox_um)})
    gds.write(big.layout, big.name, TMP / f"export{n}.gds")
    preview.draw(big, TMP / f"export{n}.png")
    if os.environ.get("MEMSYN_BENCH_KEEP"):
        import shutil

        shutil.copy(TMP / f"export{n}.png", os.environ["MEMSYN_BENCH_KEEP"])


def array_10x10():
    """The platform device's die (device, anchor, etch, text...) stepped 10 x 10."""
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    d = platform()
    x0, y0, x1, y1 = d.layout.extent()
    pitch = np.array([x1 - x0, y1 - y0])
    layers = {}
    for name, layer in d.layout.layers.items():
        polys = [PolygonData(p.exterior + off, [h + off for h in p.holes], p.tag)
                 for i in range(10) for j in range(10) for off in [pitch * (i, j)] for p in layer.polygons]
        layers[name] = LayerData(layer=layer.layer, datatype=layer.datatype, polygons=polys)
    return Layout(layers=layers)


def array_files():
    from memsyn_cli.export import dxf, gds

    layout = array_10x10()
    gds.write(layout, "array", TMP / "array.gds")
    gds.write_oas(layout, "array", TMP / "array.oas")
    dxf.write(layout, TMP / "array.dxf")
    return layout


SIZES = [1000, 10_000] + ([100_000] if os.environ.get("MEMSYN_BENCH_BIG") else [])
CASES = []
for _n in SIZES:
    rep = 3 if _n <= 1000 else 1
    CASES += [
        Case(f"export: model + GDS, {_n} polygons", lambda n=_n: memsyn_gds(n), repeat=rep,
             peer=lambda n=_n: raw_gds(n), peer_name="raw gdstk", setup=lambda n=_n: arrays(n)),
        Case(f"export: model + OASIS, {_n} polygons", lambda n=_n: memsyn_oas(n), repeat=rep,
             peer=lambda n=_n: raw_oas(n), peer_name="raw gdstk", setup=lambda n=_n: arrays(n)),
        Case(f"export: model + DXF, {_n} polygons", lambda n=_n: memsyn_dxf(n), repeat=1,
             peer=(lambda n=_n: raw_dxf(n)) if _n <= 10_000 else None, peer_name="raw ezdxf",
             setup=lambda n=_n: arrays(n)),
        Case(f"export: design with {_n} polygons to GDS + preview.png", lambda n=_n: export_design(n), repeat=1,
             peer=lambda n=_n: raw_gds(n), peer_name="raw gdstk GDS", setup=lambda n=_n: (arrays(n), platform())),
    ]
CASES.append(Case("export: 10 x 10 platform dies to GDS + OASIS + DXF", array_files, repeat=1, setup=platform,
                  note=lambda layout: f"{layout.n_polygons} polygons, "
                                      f"{sum(l.n_vertices for l in layout.layers.values())} vertices"))


# --- standalone: one fresh process per step, so each peak RSS is its own --------------------------

STEPS = {"memsyn GDS": "memsyn_gds", "raw gdstk GDS": "raw_gds", "memsyn OASIS": "memsyn_oas",
         "raw gdstk OASIS": "raw_oas", "memsyn DXF": "memsyn_dxf", "raw ezdxf DXF": "raw_dxf",
         "export GDS+PNG": "export_design"}


def _child(fn: str, n: int) -> None:
    import ezdxf  # noqa: F401  (imports are not the step: load them first)
    import gdstk  # noqa: F401

    from memsyn_cli.export import dxf, gds, preview  # noqa: F401
    from memsyn_cli.export.figure import figure

    arrays(n)
    if fn == "export_design":
        platform()
        figure()  # matplotlib's first figure: font cache, backends
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.process_time()  # CPU time: the machine is shared, wall time is noise
    globals()[fn](n)
    dt = time.process_time() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(f"{dt:.4f} {peak / 1024:.0f} {(peak - base) / 1024:.0f}")


def main(argv: list[str]) -> int:
    sizes = [int(a) for a in argv] or [1000, 10_000]
    rows = []
    for n in sizes:
        got = {}
        for label, fn in STEPS.items():
            if fn == "raw_dxf" and n > 10_000 and not os.environ.get("MEMSYN_BENCH_EZDXF"):
                continue  # ezdxf takes about 30 µs a vertex here: ten minutes at 100k
            out = subprocess.run([sys.executable, __file__, "--child", fn, str(n)], capture_output=True, text=True)
            if out.returncode:
                print(out.stderr, file=sys.stderr)
                continue
            t, rss, grown = out.stdout.split()
            got[label] = (float(t), int(rss), int(grown))
        for label, (t, rss, grown) in got.items():
            peer = {"memsyn GDS": "raw gdstk GDS", "memsyn OASIS": "raw gdstk OASIS", "memsyn DXF": "raw ezdxf DXF",
                    "export GDS+PNG": "raw gdstk GDS"}.get(label)
            ratio = f"{t / got[peer][0]:.2f}x {peer}" if peer in got else ""
            rows.append((f"{n}", label, f"{t:.3f} s", f"{rss} MiB", f"+{grown} MiB", ratio))
    head = ("polygons", "step", "CPU time", "peak RSS", "for the step", "ratio")
    w = [max(len(r[i]) for r in rows + [head]) for i in range(len(head))]
    for r in [head] + rows:
        print(" | ".join(c.ljust(k) for c, k in zip(r, w)))
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        _child(sys.argv[2], int(sys.argv[3]))
    else:
        raise SystemExit(main(sys.argv[1:]))
