"""A hash of memsyn's own code (its version and every module's source), for what must not outlive a
change to memsyn: the batch's skip hashes and the start-up caches of `schema` and `--help`. Kept
apart from memsyn_cli.batch so that the start-up path imports only hashlib and pathlib."""

from __future__ import annotations

import hashlib
from functools import cache
from pathlib import Path

from memsyn_cli import __version__


@cache
def source_fingerprint() -> str:
    h = hashlib.sha256(__version__.encode())
    root = Path(__file__).resolve().parent
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()
