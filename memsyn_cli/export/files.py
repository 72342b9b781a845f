"""Writing outputs so that nothing can corrupt them.

The promises (README, *CI and batch runs*):

- memsyn replaces only folders it made: every design folder carries a marker file (``.memsyn``);
  anything else at ``OUT/<name>`` is refused (exit 2), never deleted.
- a folder appears whole or not at all: its files are written into a temporary sibling
  ``OUT/.<name>.new.XXXX/`` (marker first) and renamed into place. A replace renames the old folder
  aside (``OUT/.<name>.old.XXXX/``), renames the new one into place, then removes the old; the
  two renames run with SIGINT/SIGTERM deferred. A kill between them (SIGKILL) leaves the old
  design aside, and the next run that writes OUT/<name> restores it before anything else;
  stray temporary folders that carry memsyn's marker are removed then too.
- a single file (a summary, a JUnit report, an exported mask) goes to a temporary name in its
  destination folder and is renamed into place.
- folders and files get the user's umask (``tempfile`` would make them 0700 / 0600).
- any OSError while writing is an :class:`OutputError` (one ``error:`` line, exit 2).
- one run at a time per output folder: a run holds an advisory lock (``flock`` on the folder
  itself) while it writes there; a second run is refused (exit 2, naming the holder's PID) instead
  of racing it (each would take the other's staging folders for an interrupted run's leftovers).
  The kernel drops the lock when its holder dies: no stale lock survives a kill.
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import json
import os
import re
import shutil
import signal
import tempfile
import threading
from pathlib import Path
from typing import Callable, Union

from memsyn_cli.errors import InputError, OutputError
from memsyn_cli.export.pictures import method_figures as _figures  # noqa: F401  (export/report.py's name for it)
from memsyn_cli.limits import GDS_LIMIT_UM  # (layout/build.py has taken it from here: kept importable)

FORMATS = ("json", "dxf", "gds", "oas", "svg", "png", "html", "gif", "model")  # png: the pictures, and with them motion.gif and report.html; model: model.json
MARKER = ".memsyn"  # in every folder memsyn makes; its JSON says who made it and from what input
Writer = Union[bytes, Callable[[Path], None]]  # the file's bytes, or a function that writes it at a path
Writers = dict[str, Writer]
# files memsyn has always written: a folder holding only these (and a design.json or hinge.json) is
# one an earlier memsyn made before it wrote markers
_LEGACY = re.compile(r"(design\.json|hinge\.json|mask\.(dxf|gds|oas|svg|lyp)|manifest\.json|report\.html|motion\.gif|[A-Za-z0-9_-]+\.png)")


@functools.lru_cache(maxsize=1)
def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def dir_mode() -> int:
    return 0o777 & ~_umask()


def file_mode() -> int:
    return 0o666 & ~_umask()


def _test_signal(point: str) -> None:
    """For the tests of interrupted runs only: MEMSYN_TEST_SIGNAL=<point>:<SIGNAL> makes this
    process send itself SIGNAL at `point` (start, render, staged, between-renames)."""
    at = os.environ.get("MEMSYN_TEST_SIGNAL", "")
    if at.partition(":")[0] == point:
        os.kill(os.getpid(), getattr(signal, "SIG" + at.partition(":")[2]))


@contextlib.contextmanager
def _oserror(what: Path):
    """Any OSError while writing `what` becomes one `error:` line (exit 2)."""
    try:
        yield
    except OutputError:
        raise
    except OSError as exc:
        raise OutputError(f"cannot write: {exc.strerror or exc}", file=str(exc.filename or what)) from None


@contextlib.contextmanager
def _signals_deferred():
    """Ctrl-C and SIGTERM wait until the block is done (the renames of a replace). Python runs signal
    handlers in the main thread whichever thread the signal reached, so holding them there is enough
    (a signal mask would not be: NumPy's BLAS threads would take the signal)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []
    sigs = (signal.SIGINT, signal.SIGTERM)
    old = {s: signal.signal(s, lambda signum, frame: held.append(signum)) for s in sigs}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        if held:
            h = old[held[0]]
            if callable(h):
                h(held[0], None)
            elif h == signal.SIG_DFL:
                os.kill(os.getpid(), held[0])


def folder_error(out: Path, label: str = "") -> str | None:
    """Why `out` cannot be an output folder, or None."""
    p = Path(out)
    for q in [p, *p.parents]:  # `-o a/b/c` below a file `a/b`
        if q.exists() or q.is_symlink():
            if not q.is_dir():
                return f"{label or f'-o {out}'}: {'exists and is' if q == p else f'{q} is'} not a folder"
            break
    return None


# --------------------------------------------------------------------------- one run per output folder


def _holder(folder: Path) -> str:
    """Who holds the lock on `folder`, from the kernel's lock table (Linux), in words."""
    try:
        st = os.stat(folder)
        key = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
        with open("/proc/locks", encoding="ascii", errors="replace") as fh:
            for line in fh:
                f = line.split()
                if len(f) > 5 and f[1] == "FLOCK" and f[5] == key and f[4] != str(os.getpid()):
                    return f"pid {f[4]}" + ("" if _alive(int(f[4])) else ", which has exited: a process it forked "
                                            "still holds the lock")
    except (OSError, ValueError):
        pass
    return "a live process"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # another user's process: alive
        pass
    return True


@contextlib.contextmanager
def locked(folder: Path):
    """Hold the advisory lock (flock) of output folder `folder` (made if need be) for the block;
    refuse (OutputError, exit 2) while another live process holds it. The lock is on the folder
    itself, not on a file in it: nothing to leave behind, and the kernel drops it when its holder
    dies, so a killed run never leaves a stale lock. Yields the lock's file descriptor: a process
    forked in the block shares the lock until it closes its copy (batch's workers do, at once)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX: no lock
        yield None
        return
    folder = Path(folder)
    _mkdir(folder)
    with _oserror(folder):
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise OutputError(f"{folder} is being written by another memsyn run ({_holder(folder)}); wait for it to "
                              "end or choose another -o") from None
        except OSError:  # a file system without flock: go on unlocked, as before locks
            pass
        yield fd
    finally:
        os.close(fd)  # drops the lock


def probe(folder: Path, size: int = 1 << 16) -> None:
    """Write and remove a small file in `folder`, so that a read-only or full output folder is an
    OutputError (exit 2) before minutes of work whose results could not be written."""
    with _oserror(folder):
        fd, tmp = tempfile.mkstemp(prefix=".memsyn-probe-", dir=folder)
        try:
            os.write(fd, b"\0" * size)
        finally:
            os.close(fd)
            os.unlink(tmp)


# --------------------------------------------------------------------------- the marker


def marker_of(folder: Path) -> dict | None:
    """The marker's content if `folder` is a folder memsyn made, else None."""
    m = folder / MARKER
    try:
        if folder.is_symlink() or not folder.is_dir() or m.is_symlink() or not m.is_file() or m.stat().st_size > 1_000_000:
            return None
        data = json.loads(m.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("made_by") == "memsyn" else None


def _legacy(folder: Path) -> bool:
    """A folder an earlier memsyn wrote (before markers): only its own regular files."""
    try:
        entries = list(folder.iterdir())
    except OSError:
        return False
    names = {e.name for e in entries}
    return (bool(names & {"design.json", "hinge.json"})
            and all(e.is_file() and not e.is_symlink() and _LEGACY.fullmatch(e.name) for e in entries))


def ours(folder: Path) -> bool:
    return marker_of(folder) is not None or (folder.is_dir() and not folder.is_symlink() and _legacy(folder))


def foreign_error(out: Path, name: str) -> OutputError | None:
    """OUT/<name> exists and memsyn did not make it: refuse, never replace it."""
    final = out / name
    if not (final.exists() or final.is_symlink()) or ours(final):
        return None
    what = "a file" if final.is_file() else "a symbolic link" if final.is_symlink() else "a folder memsyn did not make"
    return OutputError(f"{final} is {what} (no {MARKER} marker): memsyn replaces only folders it made; "
                       "move it away or choose another -o", "name")


def _marker_bytes(marker: dict | None) -> bytes:
    from memsyn_cli import __version__

    data = {"made_by": "memsyn", "memsyn_version": __version__, **(marker or {})}
    return (json.dumps(data, indent=1, sort_keys=True) + "\n").encode()


# --------------------------------------------------------------------------- recovery


def _strays(out: Path, name: str) -> list[tuple[str, Path]]:
    rx = re.compile(re.escape(f".{name}.") + r"(new|old)\.[A-Za-z0-9_]+")
    found = []
    try:
        entries = list(out.iterdir())
    except OSError:
        return []
    for e in entries:
        m = rx.fullmatch(e.name)
        if m and e.is_dir() and not e.is_symlink():
            found.append((m.group(1), e))
    return found


def recover(out: Path, name: str) -> None:
    """Undo what an interrupted run left: restore OUT/<name> from its aside copy if it is missing,
    then remove memsyn's temporary folders for it (only those with memsyn's marker, or empty)."""
    final = out / name
    strays = _strays(out, name)
    with _oserror(out):
        if not (final.exists() or final.is_symlink()):
            olds = sorted((p for kind, p in strays if kind == "old" and marker_of(p) is not None),
                          key=lambda p: p.stat().st_mtime)
            if olds:
                os.replace(olds[-1], final)
                strays = [(k, p) for k, p in strays if p != olds[-1]]
        for _, p in strays:
            if marker_of(p) is not None:
                shutil.rmtree(p, ignore_errors=True)
            else:
                with contextlib.suppress(OSError):
                    p.rmdir()  # empty (killed right after making it); anything else is left alone


def _mkdir(path: Path) -> None:
    with _oserror(path):
        path.mkdir(parents=True, exist_ok=True)


def _mkdtemp(prefix: str, parent: Path) -> Path:
    with _oserror(parent):
        tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=parent))
        os.chmod(tmp, dir_mode())
    return tmp


def _emit(path: Path, w: Writer) -> None:
    with _oserror(path):
        if isinstance(w, (bytes, bytearray)):
            path.write_bytes(w)
        else:
            w(path)


def _staged(parent: Path, prefix: str, writers: Writers, marker: dict | None) -> Path:
    """Every file written into a new temporary folder inside `parent` (marker first); on any
    failure or interruption, none is."""
    _mkdir(parent)
    tmp = _mkdtemp(prefix, parent)
    try:
        _emit(tmp / MARKER, _marker_bytes(marker))
        for name, write in writers.items():
            _emit(tmp / name, write)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return tmp


# --------------------------------------------------------------------------- the writers


def write_folder(out: Path, name: str, writers: Writers, marker: dict | None = None, lock: bool = True) -> Path:
    """OUT/<name>/ with exactly these files (and the marker), replacing an earlier one memsyn made,
    whole or not at all. `lock=False`: the caller holds OUT's lock (a batch run, for its length)."""
    out = Path(out)
    if not lock:
        return _write_folder(out, name, writers, marker)
    with locked(out):
        return _write_folder(out, name, writers, marker)


def _write_folder(out: Path, name: str, writers: Writers, marker: dict | None) -> Path:
    final = out / name
    recover(out, name)
    if (err := foreign_error(out, name)):
        raise err
    tmp = _staged(out, f".{name}.new.", writers, marker)
    aside = None
    try:
        _test_signal("staged")
        with _signals_deferred(), _oserror(final):
            if final.exists():
                aside = _mkdtemp(f".{name}.old.", out)
                os.replace(final, aside)  # onto the empty folder: one rename
                _test_signal("between-renames")
            os.replace(tmp, final)
    except BaseException:
        if aside is not None and not final.exists():
            with contextlib.suppress(OSError):
                os.replace(aside, final)
                aside = None
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    finally:
        if aside is not None and final.exists():
            shutil.rmtree(aside, ignore_errors=True)
    return final


def write_into(folder: Path, writers: Writers) -> list[Path]:
    """Write files into an existing or new folder, all or none: each is staged in a temporary
    folder inside `folder` and renamed into place once all exist."""
    folder = Path(folder)
    with locked(folder):
        return _write_into(folder, writers)


def _write_into(folder: Path, writers: Writers) -> list[Path]:
    for e in folder.glob(".memsyn-*"):  # an interrupted earlier run's staging folder
        if marker_of(e) is not None:
            shutil.rmtree(e, ignore_errors=True)
    tmp = _staged(folder, ".memsyn-", writers, {"staging": True})
    try:
        with _signals_deferred(), _oserror(folder):
            for name in writers:
                os.replace(tmp / name, folder / name)
        return [folder / name for name in writers]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_file(path: Path, data: bytes | str) -> Path:
    """One file, via a temporary name in its folder renamed into place."""
    path = Path(path)
    if isinstance(data, str):
        data = data.encode("utf-8")
    if (why := folder_error(path.parent, str(path))):
        raise OutputError(why)
    if path.is_dir():
        raise OutputError("is a folder", file=str(path))
    _mkdir(path.parent)
    with _oserror(path):
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with _oserror(path):
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.chmod(tmp, file_mode())
            os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    return path


# --------------------------------------------------------------------------- a design's files


def gds_range_error(layout) -> InputError | None:
    """GDSII stores coordinates as 32-bit integers of the 1 nm database unit: a layout beyond
    ±2147.48 mm would wrap around. Checked before any file is written (every ring of a layer in
    one array)."""
    import numpy as np

    extent = 0.0
    for layer in layout.layers.values():
        rs = [r for p in layer.polygons for r in (p.exterior, *p.holes) if len(r)]
        if rs:
            extent = max(extent, float(np.abs(np.concatenate(rs)).max()))
    if extent > GDS_LIMIT_UM:
        return InputError(f"the drawn layout reaches {extent:.6g} µm from the origin, beyond GDSII's 32-bit coordinate "
                          f"range (±{GDS_LIMIT_UM:.7g} µm at the 1 nm grid); nothing written", "layout.scale")
    return None


def design_writers(design, formats, dxf_version: str = "R2010") -> Writers:
    """The files of a design: design.json, the masks (when it has a layout), the pictures."""
    w: Writers = {}
    if "json" in formats:
        w["design.json"] = lambda p: p.write_text(design.to_json() + "\n", encoding="utf-8")
    if design.layout is not None:
        from memsyn_cli.export import mask

        if "gds" in formats and (err := gds_range_error(design.layout)):  # before any file is written
            raise err
        w.update(mask.writers(design, formats, dxf_version))  # mask.gds/.oas/.dxf/.svg/.lyp
    if "model" in formats and design.validation is not None:
        from memsyn_cli.export import behaviour

        w["model.json"] = lambda p: behaviour.write(design, p)
    if "png" in formats:
        if design.prb is not None:
            from memsyn_cli.export import preview

            w["preview.png"] = lambda p: preview.draw(design, p)
        if getattr(design, "validation", None) is not None:
            from memsyn_cli.export import validation_plot

            w["validation.png"] = lambda p: validation_plot.draw(design, p)
        from memsyn_cli.export import modes_plot, search_plot

        if modes_plot.drawable(design):
            w["modes.png"] = lambda p: modes_plot.draw(design, p)

        if search_plot.drawable(design):
            w["search.png"] = lambda p: search_plot.draw(design, p)
        if getattr(design, "actuator", None) is not None:
            from memsyn_cli.export import actuator_plot

            w["actuator.png"] = lambda p: actuator_plot.draw(design, p)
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


def render(writers: Writers) -> dict[str, bytes]:
    """Run the writers into a private temporary folder and return the files' bytes: a worker (a
    pool process, a Dask worker) renders, the client writes."""
    files = {}
    with tempfile.TemporaryDirectory(prefix="memsyn-render-") as d:
        _test_signal("render")
        for name, w in writers.items():
            p = Path(d) / name
            _emit(p, w)
            files[name] = p.read_bytes()
    return files


def write_files(design, folder: Path, formats, dxf_version: str = "R2010") -> list[Path]:
    return write_into(folder, design_writers(design, formats, dxf_version))


def write_design_folder(design, out: Path, formats, marker: dict | None = None) -> Path:
    return write_folder(out, design.name, design_writers(design, formats), marker)
