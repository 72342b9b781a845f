"""manifest.json: what a mask shop needs to know about the files beside it, and their SHA-256.

Units, the layer map with each layer's purpose, the printing layer and its polarity, the
process, the die, memsyn's version and, for every file written with it, its size and SHA-256
(computed from the bytes on disk, after the other files are written). No dates: the same design
gives the same manifest.
"""

from __future__ import annotations

import json
from pathlib import Path

from memsyn_cli import __version__
from memsyn_cli.digest import sha256
from memsyn_cli.export.lyp import style
from memsyn_cli.layout.layers import POLARITY, PRINTING_LAYER

NAME = "manifest.json"


def content(design, files: dict[str, Path], dxf_version: str) -> dict:
    layout = design.layout
    die = layout.layers.get("die")
    process = dict(design.spec.get("process", {}))
    try:
        from memsyn_cli.spec.material import ProcessSpec

        process["trench_um"] = ProcessSpec.model_validate(design.spec.get("process", {})).trench_um
    except ValueError:  # a hand-edited design.json: report the process as given
        pass
    return {
        "memsyn_version": __version__,
        "design": design.name,
        "units": {"user_unit_m": 1e-6, "database_unit_m": 1e-9, "coordinates": "µm, on the 1 nm grid",
                  "dxf": f"µm ({dxf_version}; $INSUNITS = 13 where the version carries it)"},
        "printing_layer": PRINTING_LAYER if PRINTING_LAYER in layout.layers else None,
        "polarity": POLARITY,
        "layers": {name: {"layer": l.layer, "datatype": l.datatype, "dxf_layer": f"L{l.layer}D{l.datatype}",
                          "purpose": style(name, k).purpose, "polygons": len(l.polygons)}
                   for k, (name, l) in enumerate(layout.layers.items())},
        "process": process,
        "arc_tolerance_um": design.spec.get("layout", {}).get("arc_tolerance_um"),  # the DRC's grace (memsyn drc MASK.gds)
        "die_um": list(die.bounds()) if die is not None and die.polygons else None,
        "extent_um": list(layout.extent() or ()),
        "files": {name: {"bytes": p.stat().st_size, "sha256": sha256(p)} for name, p in sorted(files.items())},
    }


def write(design, path: Path, names, dxf_version: str = "R2010") -> None:
    """The manifest of the files `names`, already written beside `path`."""
    files = {n: path.parent / n for n in names if n != NAME}
    path.write_text(json.dumps(content(design, files, dxf_version), indent=2, sort_keys=True,
                               ensure_ascii=False) + "\n", encoding="utf-8")
