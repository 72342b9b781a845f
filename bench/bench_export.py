"""Mask export: memsyn's layout model and writers against raw gdstk / ezdxf on the same polygons.

Cases (for `make bench`, bench/run.py): N random 200-vertex polygons on the 1 nm grid,
N = 1000 / 10k (and 100k with MEMSYN_BENCH_BIG=1: minutes, GBs of files):
- layout model + GDS write  vs  gdstk.Polygon + write_gds       (target: within 3x at 100k, < 1 GB)
- layout model + OASIS      vs  gdstk write_oas
- layout model + DXF        vs  ezdxf add_lwpolyline + saveas  (target: within 1.2x; memsyn streams)
- export of the platform design with N polygons more: GDS + preview.png (target: within 10x raw GDS, < 1 GB)
- the large mask of issue 11: a 10 x 10 array of the platform die (device, anchor, etch, text, die)
  and the 1 x 1 mm released SOI plate with its holes (bench/large_mask.py) to GDS, OASIS, DXF, against
  raw gdstk / ezdxf writing the same final rings (already keyholed and split: the ratio is memsyn's
  overhead; target GDS within 1.5x). The GDS peer twice: rings as (N, 2) arrays, and as complex
  arrays as memsyn hands them to gdstk (gdstk reads those ~4x faster).

`python bench/bench_export.py [N ...] [array]` runs each step once in a fresh process (so each peak
RSS is its own) and prints a table of CPU times, peak RSS and ratios; MEMSYN_BENCH_DESIGN=FILE keeps
the platform's design.json between runs.
"""

from __future__ import annotations

import functools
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

import large_mask  # noqa: E402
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


def platform():
    return large_mask.platform()[1]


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


@functools.cache
def array_layout():
    """The large mask of issue 11: the platform's die (device, anchor, etch, text, die...) stepped
    10 x 10, and left of it the 1 mm released plate (device strips with their holes, the holes on
    release, the holes and the plate's trench band on etch)."""
    from memsyn_cli.layout.model import LayerData, Layout, PolygonData

    spec, d = large_mask.platform()
    x0, y0, x1, y1 = d.layout.extent()
    pitch = np.array([x1 - x0, y1 - y0])
    plate = large_mask.plate(spec.process.trench_um, (round(x0) - 1100.0, round(y0)), spec.process.trench_um)
    layers = {}
    for name, layer in d.layout.layers.items():
        polys = [PolygonData(p.exterior + off, [h + off for h in p.holes], p.tag)
                 for i in range(10) for j in range(10) for off in [pitch * (i, j)] for p in layer.polygons]
        polys += [PolygonData(e, h, t) for e, h, t in plate.get(name, [])]
        layers[name] = LayerData(layer=layer.layer, datatype=layer.datatype, polygons=polys)
    return Layout(layers=layers)


@functools.cache
def array_rings() -> list[tuple[int, int, np.ndarray]]:
    """The array's polygons as the files hold them (keyholed, split at 4000 vertices): the peers' input."""
    from memsyn_cli.export.rings import outlines

    return [(layer.layer, layer.datatype, pts) for layer in array_layout().layers.values()
            for p in layer.polygons for pts in outlines(p)]


def memsyn_array(fmt: str):
    from memsyn_cli.export import dxf, gds

    writer = {"gds": gds.write, "oas": gds.write_oas}.get(fmt)
    if writer:
        writer(array_layout(), "array", TMP / f"array.{fmt}")
    else:
        dxf.write(array_layout(), TMP / "array.dxf")
    return array_layout()


def raw_array(fmt: str):
    """The array's final rings written by gdstk / ezdxf directly, with memsyn's options; "gds-complex":
    the rings handed to gdstk as complex arrays, as memsyn's writer does (gdstk reads those ~4x faster)."""
    if fmt == "dxf":
        import ezdxf

        doc = ezdxf.new("R2010", units=13)
        msp = doc.modelspace()
        for layer, datatype, pts in array_rings():
            lname = f"L{layer}D{datatype}"
            if lname not in doc.layers:
                doc.layers.add(lname)
            msp.add_lwpolyline(pts.tolist(), close=True, dxfattribs={"layer": lname})
        doc.saveas(str(TMP / "array-raw.dxf"))
        return
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    cell = lib.new_cell("array")
    if fmt == "gds-complex":
        cell.add(*[gdstk.Polygon(pts.view(np.complex128)[:, 0], layer=layer, datatype=datatype)
                   for layer, datatype, pts in array_rings()])
    else:
        cell.add(*[gdstk.Polygon(pts, layer=layer, datatype=datatype) for layer, datatype, pts in array_rings()])
    if fmt.startswith("gds"):
        lib.write_gds(str(TMP / "array-raw.gds"), max_points=4000)
    else:
        lib.write_oas(str(TMP / "array-raw.oas"), compression_level=6, detect_rectangles=True, detect_trapezoids=True,
                      validation="crc32")


def _array_note(layout) -> str:
    holes = sum(len(p.holes) for layer in layout.layers.values() for p in layer.polygons)
    return f"{layout.n_polygons} polygons, {holes} holes, {sum(l.n_vertices for l in layout.layers.values())} vertices"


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
for _fmt, _name in (("gds", "GDS"), ("oas", "OASIS"), ("dxf", "DXF")):
    _peer = None if _fmt == "dxf" and not os.environ.get("MEMSYN_BENCH_EZDXF") else (lambda f=_fmt: raw_array(f))
    CASES.append(Case(f"export: 10 x 10 platform dies + 1 mm plate to {_name}", lambda f=_fmt: memsyn_array(f),
                      repeat=1, peer=_peer, peer_name=f"raw {'ezdxf' if _fmt == 'dxf' else 'gdstk'}",
                      setup=array_rings, note=_array_note))  # raw ezdxf: 100 s here, with MEMSYN_BENCH_EZDXF=1


# --- standalone: one fresh process per step, so each peak RSS is its own --------------------------

STEPS = {"memsyn GDS": "memsyn_gds", "raw gdstk GDS": "raw_gds", "memsyn OASIS": "memsyn_oas",
         "raw gdstk OASIS": "raw_oas", "memsyn DXF": "memsyn_dxf", "raw ezdxf DXF": "raw_dxf",
         "export GDS+PNG": "export_design"}
ARRAY_STEPS = {"memsyn GDS": "memsyn_array gds", "raw gdstk GDS": "raw_array gds",
               "raw gdstk GDS (complex input)": "raw_array gds-complex", "memsyn OASIS": "memsyn_array oas",
               "raw gdstk OASIS": "raw_array oas", "memsyn DXF": "memsyn_array dxf", "raw ezdxf DXF": "raw_array dxf"}
PEERS = {"memsyn GDS": "raw gdstk GDS", "memsyn OASIS": "raw gdstk OASIS", "memsyn DXF": "raw ezdxf DXF",
         "export GDS+PNG": "raw gdstk GDS"}


def _child(fn: str, arg: str) -> None:
    import ezdxf  # noqa: F401  (imports are not the step: load them first)
    import gdstk  # noqa: F401

    from memsyn_cli.export import dxf, gds, preview  # noqa: F401
    from memsyn_cli.export.figure import figure

    if arg.isdigit():
        arg = int(arg)
        arrays(arg)
    else:  # the large mask: its layout is the stage result memsyn writes; the peers get its final rings
        array_layout()
        if fn == "raw_array":
            array_rings()
    if fn == "export_design":
        platform()
        figure()  # matplotlib's first figure: font cache, backends
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.process_time()  # CPU time: the machine is shared, wall time is noise
    globals()[fn](arg)
    dt = time.process_time() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(f"{dt:.4f} {peak / 1024:.0f} {(peak - base) / 1024:.0f}")


def _measure(steps: dict[str, str], arg: str) -> dict[str, tuple[float, int, int]]:
    got = {}
    for label, call in steps.items():
        fn, *rest = call.split()
        out = subprocess.run([sys.executable, __file__, "--child", fn, *(rest or [arg])], capture_output=True, text=True)
        if out.returncode:
            print(out.stderr, file=sys.stderr)
            continue
        t, rss, grown = out.stdout.split()
        got[label] = (float(t), int(rss), int(grown))
    return got


def main(argv: list[str]) -> int:
    """`bench_export.py [N ...] [array]`: N random polygons, and/or the large mask ("array")."""
    sizes = [a for a in argv] or ["1000", "10000"]
    rows = []
    for n in sizes:
        if n == "array":
            # the platform is synthesised once, the children read its design.json
            os.environ.setdefault("MEMSYN_BENCH_DESIGN", str(TMP / "platform.json"))
            large_mask.platform()
            got = _measure(ARRAY_STEPS, n)
            label_n = f"array: {_array_note(array_layout())}"
        else:
            steps = {k: v for k, v in STEPS.items()
                     if not (v == "raw_dxf" and int(n) > 10_000 and not os.environ.get("MEMSYN_BENCH_EZDXF"))}
            got = _measure(steps, n)  # raw ezdxf takes about 30 µs a vertex here: ten minutes at 100k
            label_n = n
        for label, (t, rss, grown) in got.items():
            peer = PEERS.get(label)
            ratio = f"{t / got[peer][0]:.2f}x {peer}" if peer in got else ""
            if label == "memsyn GDS" and "raw gdstk GDS (complex input)" in got:
                ratio += f", {t / got['raw gdstk GDS (complex input)'][0]:.2f}x complex input"
            rows.append((label_n, label, f"{t:.3f} s", f"{rss} MiB", f"+{grown} MiB", ratio))
    head = ("polygons", "step", "CPU time", "peak RSS", "for the step", "ratio")
    w = [max(len(r[i]) for r in rows + [head]) for i in range(len(head))]
    for r in [head] + rows:
        print(" | ".join(c.ljust(k) for c, k in zip(r, w)))
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        _child(sys.argv[2], sys.argv[3])
    else:
        raise SystemExit(main(sys.argv[1:]))
