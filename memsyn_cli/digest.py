"""Size and SHA-256 of a file: what manifest.json records of each mask file and what a folder's
`.memsyn` marker records of every file in it, so that a later run can tell an intact output from
one that was deleted, truncated or edited since it was written."""

from __future__ import annotations

import hashlib
from pathlib import Path


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fp:
        for block in iter(lambda: fp.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def record(data: bytes) -> dict:
    """{"bytes": size, "sha256": hex digest} of a file's content (manifest.json's form)."""
    return {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def intact(folder: Path, files) -> bool:
    """Whether every file `files` ({name: {"bytes", "sha256"}}, as a marker holds it) is in `folder`
    as a regular file of that size and digest. Anything malformed (a hand-edited marker) is not."""
    if not isinstance(files, dict) or not files:
        return False
    for name, rec in files.items():
        p = folder / str(name)
        if (not isinstance(name, str) or "/" in name or name.startswith(".") or not isinstance(rec, dict)
                or type(rec.get("bytes")) is not int or not isinstance(rec.get("sha256"), str)):
            return False
        try:
            if p.is_symlink() or not p.is_file() or p.stat().st_size != rec["bytes"] or sha256(p) != rec["sha256"]:
                return False
        except OSError:
            return False
    return True
