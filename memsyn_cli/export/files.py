"""Writing outputs: nothing is ever half-written.

Every set of files is written into a temporary folder first; only when all of them exist are
they renamed into place. A design's folder OUT/<name>/ appears whole or not at all.
"""

from __future__ import annotations

import importlib
import os
import shutil
import tempfile
from pathlib import Path
from typing import Callable

FORMATS = ("json", "dxf", "gds", "oas", "svg", "png", "html", "gif")  # png: the pictures, and with them motion.gif and report.html
Writers = dict[str, Callable[[Path], None]]


def folder_error(out: Path) -> str | None:
    """Why `out` cannot be an output folder, or None."""
    if out.exists() and not out.is_dir():
        return f"-o {out}: exists and is not a folder"
    return None


def _staged(parent: Path, prefix: str, writers: Writers) -> Path:
    """Every file written into a new temporary folder inside `parent`; on any failure, none is."""
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
    try:
        for name, write in writers.items():
            write(tmp / name)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


def write_into(folder: Path, writers: Writers) -> list[Path]:
    """Write files into an existing or new folder, all or none."""
    tmp = _staged(folder, ".memsyn-", writers)
    try:
        for name in writers:
            os.replace(tmp / name, folder / name)
        return [folder / name for name in writers]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_folder(out: Path, name: str, writers: Writers) -> Path:
    """OUT/<name>/ with exactly these files, replacing any earlier one, whole or not at all."""
    final = out / name
    tmp = _staged(out, f".{name}.", writers)
    try:
        if final.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{name}.old.", dir=out))
            os.replace(final, old / "d")
            os.replace(tmp, final)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


def design_writers(design, formats, dxf_version: str = "R2010") -> Writers:
    """The files of a design: design.json, the masks (when it has a layout), the pictures."""
    w: Writers = {}
    if "json" in formats:
        w["design.json"] = lambda p: p.write_text(design.to_json() + "\n", encoding="utf-8")
    if design.layout is not None:
        from memsyn_cli.export import mask

        w.update(mask.writers(design, formats, dxf_version))  # mask.gds/.oas/.dxf/.svg/.lyp
    if "png" in formats:
        if design.prb is not None:
            from memsyn_cli.export import preview

            w["preview.png"] = lambda p: preview.draw(design, p)
        if getattr(design, "validation", None) is not None:
            from memsyn_cli.export import validation_plot

            w["validation.png"] = lambda p: validation_plot.draw(design, p)
        for fname, target in _figures(design).items():
            mod, fn = target.split(":")
            w[fname] = lambda p, f=getattr(importlib.import_module(mod), fn): f(design, p)
    if design.prb is not None and ("gif" in formats or "png" in formats):
        from memsyn_cli.export import motion

        w["motion.gif"] = lambda p: motion.write(design, p)
    if "html" in formats or "png" in formats:  # last: it embeds the pictures written before it
        from memsyn_cli.export import report

        w["report.html"] = lambda p: report.write(design, p)
    if design.layout is not None:  # last: the SHA-256 of every file above, as written
        w.update(mask.manifest_writer(design, w, formats, dxf_version))
    return w


def write_files(design, folder: Path, formats, dxf_version: str = "R2010") -> list[Path]:
    return write_into(folder, design_writers(design, formats, dxf_version))


def write_design_folder(design, out: Path, formats) -> Path:
    return write_folder(out, design.name, design_writers(design, formats))


def _figures(design) -> dict[str, str]:
    from memsyn_cli.kinematics import METHODS, method_module

    method = design.kinematics.get("method")
    return getattr(method_module(method), "FIGURES", {}) if method in METHODS else {}
