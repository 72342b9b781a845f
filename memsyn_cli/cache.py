"""The start-up cache of `memsyn schema` and the top-level `--help`: their text is a pure function of
memsyn's own code (and, for the help, of the program name and the terminal width), so it is kept
under ``$MEMSYN_CACHE_DIR`` (default ``$XDG_CACHE_HOME/memsyn`` or ``~/.cache/memsyn``), keyed by
the hash of memsyn's source. Below both entry.py and cli.py, which use it."""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path:
    if os.environ.get("MEMSYN_CACHE_DIR"):
        return Path(os.environ["MEMSYN_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "memsyn"


def schema_text(kind: str) -> str:
    """`memsyn schema KIND`'s output, from the cache when memsyn's code is unchanged."""

    def make() -> str:
        import json

        from memsyn_cli.commands.schema import schema_for

        return json.dumps(schema_for(kind), indent=2) + "\n"

    return cached(f"schema-{kind}", make, ".json")


def cached(name: str, make, suffix: str = ".txt") -> str:
    from memsyn_cli.fingerprint import source_fingerprint

    path = cache_dir() / f"{name}-{source_fingerprint()[:20]}{suffix}"
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        pass
    text = make()
    try:
        from memsyn_cli.export.files import write_file

        write_file(path, text)
    except Exception:  # noqa: BLE001 - a cache that cannot be written is only slower
        pass
    return text
