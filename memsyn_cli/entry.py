"""The `memsyn` entry point: answers `--version` and `schema` without loading the CLI framework.

`--version` needs nothing; `schema` is a pure function of memsyn's own code, so its text is cached
under ``$MEMSYN_CACHE_DIR`` (default ``$XDG_CACHE_HOME/memsyn`` or ``~/.cache/memsyn``), keyed by
the hash of memsyn's source: any change to memsyn, a description included, makes a new entry.
Everything else goes to the typer app (memsyn_cli.cli), itself light (no rich formatter, heavy
modules imported inside commands).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path


def _cache_dir() -> Path:
    if os.environ.get("MEMSYN_CACHE_DIR"):
        return Path(os.environ["MEMSYN_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "memsyn"


def schema_text(kind: str) -> str:
    """`memsyn schema KIND`'s output, from the cache when memsyn's code is unchanged."""
    from memsyn_cli.batch import source_fingerprint

    cached = _cache_dir() / f"schema-{kind}-{source_fingerprint()[:20]}.json"
    try:
        return cached.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        pass
    import json

    from memsyn_cli.commands.schema import schema_for

    text = json.dumps(schema_for(kind), indent=2) + "\n"
    try:
        from memsyn_cli.export.files import write_file

        write_file(cached, text)
    except Exception:  # noqa: BLE001 - a cache that cannot be written is only slower
        pass
    return text


def main() -> None:
    args = sys.argv[1:]
    if args == ["--version"]:
        from memsyn_cli import __version__

        sys.stdout.write(f"memsyn {__version__}\n")
        sys.exit(0)
    if args[:1] == ["schema"] and len(args) <= 2 and all(not a.startswith("-") for a in args):
        kind = args[1] if len(args) == 2 else "design"
        if kind in ("design", "hinge"):
            sys.stdout.write(schema_text(kind))
            sys.exit(0)
    from memsyn_cli.cli import main as cli_main

    cli_main()
