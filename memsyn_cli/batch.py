"""Batch runs over many specs: discovery, skipping, a worker pool or a Dask cluster, reports.

One run is: find the spec files (folders recursively, ``*.yaml``/``*.yml``, sorted), load and
validate each in this process (bad input is recorded, the rest go on), expand sweeps into
variants, refuse name clashes and folders memsyn did not make *before* anything is written, skip
specs whose input hash matches their last output, then run the rest — in process (``--jobs 1``),
on a pool of forked workers started after the heavy imports, or on Dask — and write each
result's folder here, in the client, as it arrives. Workers only compute and return bytes: a
killed worker cannot leave a partial file, and a Dask worker needs no shared file system.

The kind-specific work (what a design or a hinge computes, its figures and text) lives in the
command modules (``commands/synth.py``, ``commands/hinge.py``) as ``work(task) -> Outcome``.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import json
import os
import sys
import time
import traceback
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator

from memsyn_cli import __version__
from memsyn_cli.errors import INTERNAL, InputError, internal_message
from memsyn_cli.fingerprint import source_fingerprint

# infeasible: a sweep variant that failed its checks in a sweep whose objective found a best
# feasible variant; it is a result of the sweep, not a failure of the run (docs/ci.md, Sweeps)
STATUS_CODE = {"passed": 0, "infeasible": 0, "failed": 1, "invalid": 2, "crashed": INTERNAL}
KINDS = {"design": "memsyn_cli.commands.synth:work", "hinge": "memsyn_cli.commands.hinge:work"}


@dataclass(frozen=True)
class Task:
    """One unit of work: a validated spec (or a sweep variant) and what to write."""

    index: int
    kind: str  # a key of KINDS
    name: str  # the output folder OUT/<name>/
    file: str  # the spec file it came from
    group: str  # the spec's folder (JUnit classname)
    spec: Any  # the validated pydantic model
    lines: dict  # the spec's YAML line map, to name a field's line
    options: dict  # kind-specific: formats, ...
    input_hash: str
    sweep: str = ""  # the sweep this variant belongs to
    params: dict = field(default_factory=dict)  # sweep field path -> value
    fields: dict = field(default_factory=dict)  # spec dotted path -> its sweep field, for error messages


@dataclass(frozen=True)
class Outcome:
    """What a kind's work returns: an exit code, the files to write, figures and text."""

    code: int  # 0 passed, 1 failed checks
    files: dict[str, bytes]
    figures: dict[str, Any] = field(default_factory=dict)
    failed_checks: list[str] = field(default_factory=list)
    text: str = ""
    report: Any = None  # e.g. a hinge report for --json


@dataclass
class Result:
    index: int
    name: str
    file: str
    group: str
    status: str  # passed | failed | invalid | crashed
    code: int
    message: str = ""
    failed_checks: list[str] = field(default_factory=list)
    figures: dict[str, Any] = field(default_factory=dict)
    time_s: float = 0.0
    skipped: bool = False
    files: dict[str, bytes] | None = None
    text: str = ""
    report: Any = None
    traceback: str = ""
    worker_rss_mb: float = 0.0
    sweep: str = ""
    params: dict = field(default_factory=dict)
    folder: str = ""

    def record(self) -> dict:
        """The JSON summary's entry (and what a folder's marker keeps for a later skip)."""
        return {"name": self.name, "spec": self.file, "folder": self.folder, "status": self.status, "code": self.code,
                "skipped": self.skipped, "message": self.message, "failed_checks": self.failed_checks,
                "figures": self.figures, "time_s": round(self.time_s, 3), "sweep": self.sweep or None,
                "params": self.params or None, "peak_rss_mb": round(self.worker_rss_mb, 1)}


# --------------------------------------------------------------------------- discovery and hashing


def discover_named(paths: Iterable[Path]) -> list[tuple[Path, bool]]:
    """`discover`, with whether each file was named on the command line (not found in a folder)."""
    found, seen = [], set()
    for p in map(Path, paths):
        # every *.yaml that is not a folder: a symbolic link to nothing or to a device is named in an
        # error (loader.read), not skipped silently
        files = (sorted(f for f in p.rglob("*") if f.suffix in (".yaml", ".yml") and not f.is_dir()
                        and not any(part.startswith(".") for part in f.relative_to(p).parts))
                 if p.is_dir() else [p])
        for f in files:
            key = os.path.realpath(f)
            if key not in seen:
                seen.add(key)
                found.append((f, not p.is_dir()))
    return found


def other_kind(f: Path, kind: str) -> str | None:
    """Whether a YAML file found in a folder is plainly the other command's spec (its top-level
    keys say so): a folder of specs may hold both kinds, as specs/ and specs/hinges/ do."""
    import re

    if not f.is_file():  # a FIFO would block; loading it names the problem
        return None
    try:
        with open(f, encoding="utf-8", errors="replace") as fh:
            keys = set(re.findall(r"^([A-Za-z_]+)\s*:", fh.read(200_000), re.M))
    except OSError:
        return None
    if kind == "design" and "beam" in keys and "mechanism" not in keys:
        return "a hinge spec (for `memsyn hinge`)"
    if kind == "hinge" and "mechanism" in keys and "beam" not in keys:
        return "a design spec (for `memsyn synth`)"
    return None


def input_hash(kind: str, spec, options: dict) -> str:
    """The content a result depends on: the validated spec (defaults filled, so included values
    and defaults count), the options that change the files, memsyn's version and code."""
    blob = json.dumps({"kind": kind, "spec": spec.model_dump(mode="json"), "options": options,
                       "memsyn": source_fingerprint()}, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


# --------------------------------------------------------------------------- the work itself


def _work_fn(kind: str) -> Callable:
    mod, fn = KINDS[kind].split(":")
    return getattr(importlib.import_module(mod), fn)


def locate(err: InputError, task: Task) -> InputError:
    """Name the file and line of a stage's error; in a sweep variant, the sweep field that set the value."""
    from memsyn_cli.spec.loader import line_of

    if err.file:
        return err
    if task.fields:
        from memsyn_cli.sweep import Variant, blame

        return blame(err, Variant(task.name, None, task.params, task.fields), task.lines, task.file)
    return err.located(task.file, line_of(task.lines, err.field) if err.field else None)


def execute(task: Task) -> Result:
    """Run one task and never raise (but for an interruption): every failure is a Result."""
    from pydantic import ValidationError

    from memsyn_cli.errors import degenerate

    t0 = time.perf_counter()
    base = dict(index=task.index, name=task.name, file=task.file, group=task.group, sweep=task.sweep,
                params=task.params)
    try:
        try:
            with _one_blas_thread():  # the same sums in the same order wherever it runs: identical bytes
                out = _work_fn(task.kind)(task)
        except ValidationError as exc:
            raise degenerate(exc) from None
    except InputError as err:
        return Result(**base, status="invalid", code=2, message=str(locate(err, task)), time_s=time.perf_counter() - t0,
                      worker_rss_mb=_rss_mb())
    except Exception as exc:  # a bug: its own code, and the traceback for --debug
        return Result(**base, status="crashed", code=INTERNAL, message=f"{task.file}: {internal_message(exc)}",
                      traceback=traceback.format_exc(), time_s=time.perf_counter() - t0, worker_rss_mb=_rss_mb())
    status = "passed" if out.code == 0 else "failed"
    return Result(**base, status=status, code=out.code, failed_checks=out.failed_checks, figures=out.figures,
                  files=out.files, text=out.text, report=out.report, time_s=time.perf_counter() - t0,
                  worker_rss_mb=_rss_mb())


def _one_blas_thread():
    try:
        from threadpoolctl import threadpool_limits

        return threadpool_limits(limits=1)
    except ImportError:  # pragma: no cover
        import contextlib

        return contextlib.nullcontext()


def _rss_mb() -> float:
    try:
        import resource

        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    except (ImportError, OSError):
        return 0.0


def warm(kind: str) -> None:
    """Import everything a task will need, once, before the workers are forked."""
    _work_fn(kind)
    if kind == "design":
        from memsyn_cli import pipeline  # noqa: F401
        from memsyn_cli.export import dxf, gds, preview, validation_plot  # noqa: F401
        from memsyn_cli.kinematics import METHODS, method_module

        for m in METHODS:
            for target in getattr(method_module(m), "FIGURES", {}).values():
                importlib.import_module(target.split(":")[0])
    else:
        from memsyn_cli.mechanics import plot, report  # noqa: F401
    import matplotlib.font_manager  # noqa: F401  (the font cache)


# --------------------------------------------------------------------------- runners


def _worker(conn, parent: int, inherited: tuple[int, ...]) -> None:
    import signal

    _die_with(parent)
    for fd in inherited:  # the OUT lock: a worker that outlived its run must not keep the folder locked
        with contextlib.suppress(OSError):
            os.close(fd)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides; it terminates us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    while True:  # (one BLAS thread: execute() holds that limit for every task, wherever it runs)
        try:
            task = conn.recv()
        except EOFError:
            return
        if task is None:
            return
        conn.send(execute(task))


def _die_with(parent: int) -> None:
    """End this worker when the run that forked it dies, even by kill -9 (no cleanup of its own runs
    then): on Linux the kernel sends SIGKILL (prctl PR_SET_PDEATHSIG), elsewhere a thread sees the
    parent change (the orphan is adopted) within half a second. A parent already gone: exit now."""
    import threading

    if sys.platform.startswith("linux"):
        import ctypes
        import signal

        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1: PR_SET_PDEATHSIG
    if os.getppid() != parent:
        os._exit(1)

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _crash(task: Task, why: str) -> Result:
    return Result(index=task.index, name=task.name, file=task.file, group=task.group, status="crashed", code=INTERNAL,
                  message=f"{task.file}: the worker running it died ({why}); nothing of it was written",
                  sweep=task.sweep, params=task.params)


def run_pool(tasks: list[Task], jobs: int, inherited: tuple[int, ...] = ()) -> Iterator[Result]:
    """Forked workers (started after `warm`, so each starts with the imports done), one task at a
    time each; a worker that dies is reported as its task's crash and replaced. Workers die with
    this process (`_die_with`) and close the file descriptors `inherited` (the OUT lock)."""
    import multiprocessing as mp
    from multiprocessing.connection import wait

    ctx = mp.get_context("fork")
    queue = list(reversed(tasks))
    busy: dict = {}  # conn -> (process, task)
    idle: list = []
    procs = []

    def start():
        parent, child = ctx.Pipe()
        p = ctx.Process(target=_worker, args=(child, os.getpid(), inherited), daemon=True)
        p.start()
        child.close()
        procs.append(p)
        return parent, p

    try:
        for _ in range(min(jobs, len(tasks))):
            idle.append(start())
        while queue or busy:
            while idle and queue:
                conn, p = idle.pop()
                task = queue.pop()
                conn.send(task)
                busy[conn] = (p, task)
            for conn in wait(list(busy)):
                p, task = busy.pop(conn)
                try:
                    res = conn.recv()
                except (EOFError, OSError):
                    p.join(5)
                    code = p.exitcode
                    why = f"killed by signal {-code}" if code is not None and code < 0 else f"exit code {code}"
                    yield _crash(task, why)
                    conn.close()
                    if queue:
                        idle.append(start())
                    continue
                idle.append((conn, p))
                yield res
    finally:
        for conn, p in idle + [(c, pt[0]) for c, pt in busy.items()]:
            try:
                conn.send(None)
            except OSError:
                pass
        for p in procs:
            p.join(0.5)
            if p.is_alive():
                p.terminate()
                p.join(2)


def dask_setup(worker) -> None:
    """Dask's preload hook (distributed.preloading), run in each worker process of the LocalCluster that
    `run_dask` starts, before the worker takes a task: it ends with the run that spawned it, by kill -9
    too, as the pool's workers do (`_die_with`: the kernel's PR_SET_PDEATHSIG, and a thread that sees the
    parent change). Dask's own guard (a thread that exits when a pipe from the parent closes) cannot run
    in a worker that is stopped or holds the GIL in a long C call; the kernel's signal reaches it. The
    parent is the process that spawned this one (the run; with Dask's `forkserver` method, the fork
    server, which ends with the run)."""
    _die_with(os.getppid())


def run_dask(tasks: list[Task], scheduler: str, jobs: int) -> Iterator[Result]:
    """The same tasks on a Dask distributed cluster (`local` starts one here, its workers ending with this
    process: `dask_setup`). Workers return Results with the files' bytes; this process writes them."""
    try:
        import dask
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise InputError("--scheduler needs Dask: pip install 'memsyn[cluster]'") from None
    cluster = None
    try:
        if scheduler == "local":
            preload = [*dask.config.get("distributed.worker.preload", []), __name__]  # the user's, then ours
            cluster = LocalCluster(n_workers=max(1, jobs), threads_per_worker=1, processes=True,
                                   dashboard_address=None, preload=preload)
            client = Client(cluster)
        else:
            client = Client(scheduler)  # waits Dask's distributed.comm.timeouts.connect (30 s unless configured)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
    try:
        futures = {client.submit(execute, t, pure=False, key=f"memsyn-{t.index}-{t.input_hash[:12]}"): t for t in tasks}
        for fut in as_completed(futures):
            try:
                yield fut.result()
            except Exception as exc:  # the worker died or the task could not be shipped
                yield _crash(futures[fut], f"{type(exc).__name__}: {exc}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_here(tasks: list[Task]) -> Iterator[Result]:
    for t in tasks:
        yield execute(t)


# --------------------------------------------------------------------------- reports


def tally(results: list[Result], elapsed: float, what: str = "specs") -> str:
    n = {s: sum(r.status == s for r in results) for s in STATUS_CODE}
    skipped = sum(r.skipped for r in results)
    parts = [f"{n['passed']} passed", f"{n['failed']} failed", f"{n['invalid']} invalid"]
    parts += [f"{n[s]} {s}" for s in ("infeasible", "crashed") if n[s]]
    noun = what.removesuffix("s") if len(results) == 1 else what  # "1 spec", "2 specs"
    return (f"memsyn: {len(results)} {noun}: " + ", ".join(parts)
            + f"; {skipped} skipped (unchanged since their last output) in {elapsed:.1f} s")


def table(results: list[Result], columns: list[tuple[str, str]]) -> str:
    """A plain-text summary table: spec, status, the given figures, time."""
    head = ["spec", "status"] + [c for c, _ in columns] + ["time"]
    rows = []
    for r in sorted(results, key=lambda r: r.index):
        cells = [r.name, r.status + (" (skipped)" if r.skipped else "")]
        for _, key in columns:
            v = r.figures.get(key)
            cells.append("" if v is None else f"{v:.4g}" if isinstance(v, float) else str(v))
        cells.append("" if r.skipped else f"{r.time_s:.1f} s")
        rows.append(cells)
    widths = [max(len(row[i]) for row in rows + [head]) for i in range(len(head))]
    fmt = lambda row: "  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip()  # noqa: E731
    return "\n".join([fmt(head), fmt(["-" * w for w in widths])] + [fmt(r) for r in rows])


def junit_xml(results: list[Result], suite: str, elapsed: float) -> str:
    """JUnit XML: one testcase per spec, classname the spec's folder; failed checks are failures,
    bad input and crashes are errors. Its counts are the tally's: every spec skipped as unchanged is a
    `<skipped>`, and one whose stored result failed is a `<failure>` as well (the run still fails on it)."""
    from xml.sax.saxutils import quoteattr, escape

    rs = sorted(results, key=lambda r: r.index)
    fails = sum(r.status == "failed" for r in rs)
    errs = sum(r.status in ("invalid", "crashed") for r in rs)
    skips = sum(r.skipped or r.status == "infeasible" for r in rs)
    out = ['<?xml version="1.0" encoding="UTF-8"?>',
           f'<testsuites name="memsyn" tests="{len(rs)}" failures="{fails}" errors="{errs}" skipped="{skips}" '
           f'time="{elapsed:.3f}">',
           f'  <testsuite name={quoteattr(suite)} tests="{len(rs)}" failures="{fails}" errors="{errs}" '
           f'skipped="{skips}" time="{elapsed:.3f}">']
    for r in rs:
        head = (f'    <testcase classname={quoteattr(r.group)} name={quoteattr(r.name)} file={quoteattr(r.file)} '
                f'time="{r.time_s:.3f}"')
        if r.status == "passed" and not r.skipped:
            out.append(head + "/>")
            continue
        out.append(head + ">")
        if r.skipped and r.status != "infeasible":
            out.append('      <skipped message="unchanged since its last output (use --force to rerun)"/>')
        if r.status == "infeasible":
            out.append(f'      <skipped message={quoteattr(r.message)} type="infeasible">'
                       + escape("\n".join(r.failed_checks)) + "</skipped>")
        elif r.status == "failed":
            msg = (r.message or f"{len(r.failed_checks)} check(s) failed") + (" (unchanged since its last output)"
                                                                           if r.skipped else "")
            out.append(f'      <failure message={quoteattr(msg)} type="failed-checks">'
                       + escape("\n".join(r.failed_checks)) + "</failure>")
        else:
            kind = "invalid-input" if r.status == "invalid" else "internal-error"
            out.append(f'      <error message={quoteattr(r.message)} type="{kind}">'
                       + escape(r.traceback or r.message) + "</error>")
        out.append("    </testcase>")
    out += ["  </testsuite>", "</testsuites>", ""]
    return "\n".join(out)


def summary_json(results: list[Result], elapsed: float, code: int, sweeps: list[dict]) -> str:
    rs = sorted(results, key=lambda r: r.index)
    n = {s: sum(r.status == s for r in rs) for s in STATUS_CODE}
    data = {"memsyn_version": __version__, "exit_code": code, "total": len(rs), **n,
            "skipped": sum(r.skipped for r in rs), "time_s": round(elapsed, 3),
            "specs": [r.record() for r in rs], "sweeps": sweeps}
    return json.dumps(data, indent=2, default=str) + "\n"


def worst(results: list[Result]) -> int:
    return max((r.code for r in results), default=0)


def with_folder(r: Result, folder: Path | None) -> Result:
    return replace(r, folder=str(folder) if folder else "")


def is_tty() -> bool:
    return sys.stdout.isatty()


# --------------------------------------------------------------------------- the driver


@dataclass(frozen=True)
class Options:
    out: Path | None  # None: write nothing (hinge --json)
    jobs: int = 1
    quiet: bool = False
    junit: Path | None = None
    summary: Path | None = None
    force: bool = False
    scheduler: str | None = None
    debug: bool = False
    columns: tuple = ()  # (heading, figure key) shown in the table
    what: str = "specs"
    suite: str = "memsyn"


@dataclass
class Prepared:
    """What loading one spec file gives: its tasks (one, or a sweep's variants) or its error."""

    tasks: list[Task] = field(default_factory=list)
    error: Result | None = None
    sweep: Any = None  # the sweep's description (sweep.Sweep) when the spec has one


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover
        return max(1, os.cpu_count() or 1)


class _Echo:
    """Per-spec lines: a rich progress bar (current spec, ETA) on a terminal, plain lines otherwise."""

    def __init__(self, total: int, quiet: bool, tty: bool):
        self.total, self.quiet, self.done, self.bar = total, quiet, 0, None
        if tty and not quiet and total > 1:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

            self.bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("ETA"), TimeRemainingColumn(), console=Console(file=sys.stdout),
                                transient=True)
            self.bar.start()
            self.task = self.bar.add_task("starting", total=total)

    def out(self, text: str) -> None:
        if self.bar is not None:
            self.bar.console.print(text, markup=False, highlight=False, soft_wrap=True)
        else:
            print(text, flush=True)

    def err(self, text: str) -> None:
        if self.bar is not None:
            self.bar.console.print(text, markup=False, highlight=False, soft_wrap=True, stderr=True)
        else:
            print(text, file=sys.stderr, flush=True)

    def current(self, name: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=name)

    def step(self) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.advance(self.task)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _claims(t: Task) -> list[tuple[str, tuple]]:
    """The folders a task writes (its own, and its sweep's table) with who claims each."""
    return [(t.name, ("task", t.index))] + ([(t.sweep, ("sweep", t.file))] if t.sweep else [])


def _claimable(tasks: list[Task], out: Path | None, results: list, echo) -> list[Task]:
    """The tasks that may run: every folder name claimed once in this run, compared ignoring case (Mech and
    mech are one folder on a case-insensitive file system), and none in the way. Checked before anything
    is written: every spec of a clash is refused (none is written), each naming the others."""
    from memsyn_cli.export.files import foreign_error

    owners: dict[str, dict] = {}  # casefolded folder name -> {who claims it: its spec file}
    for t in tasks:
        for n, who in _claims(t):
            owners.setdefault(n.casefold(), {})[who] = t.file
    runnable = []
    for t in tasks:
        clash = next(((n, who) for n, who in _claims(t) if len(owners[n.casefold()]) > 1), None)
        if clash is not None:
            others = sorted({f for w, f in owners[clash[0].casefold()].items() if w != clash[1]})
            r = _refusal(t, f"{clash[0]!r} is also the name (ignoring case) of {', '.join(others)} in this run: "
                            f"both would write {(out or Path('.')) / clash[0]}/; neither is written")
        elif out is not None and (err := next(filter(None, (foreign_error(out, n) for n, _ in _claims(t))), None)):
            r = _refusal(t, err.message)
        else:
            runnable.append(t)
            continue
        results.append(r)
        echo.err(f"error: {r.message}")
    return runnable


def _refusal(task: Task, message: str) -> Result:
    from memsyn_cli.spec.loader import line_of

    err = InputError(message, "name", task.file, line_of(task.lines, "name"))
    return Result(index=task.index, name=task.name, file=task.file, group=task.group, status="invalid", code=2,
                  message=str(err), sweep=task.sweep, params=task.params)


def _stored(task: Task, folder: Path, marker: dict) -> Result | None:
    """The result a folder's marker records, if it is this task's (same input hash) and every file
    the marker lists is there unchanged (size and SHA-256); else None: the task is run again. A
    marker that is malformed (hand-edited, another tool's) is no record: run again, not a crash."""
    from memsyn_cli.digest import intact

    rec, text = marker.get("result"), marker.get("text", "")
    if marker.get("input_hash") != task.input_hash or not isinstance(rec, dict) or rec.get("status") not in ("passed", "failed"):
        return None
    checks, figures = rec.get("failed_checks") or [], rec.get("figures") or {}
    if not (isinstance(checks, list) and all(isinstance(c, str) for c in checks) and isinstance(figures, dict)
            and isinstance(text, str) and intact(folder, marker.get("files"))):
        return None
    return Result(index=task.index, name=task.name, file=task.file, group=task.group, status=rec["status"],
                  code=STATUS_CODE[rec["status"]], failed_checks=list(checks), figures=dict(figures), time_s=0.0,
                  skipped=True, sweep=task.sweep, params=task.params, text=text, folder=str(folder))


def run(kind: str, paths, opts: Options, prepare: Callable[[Path, str, int], Prepared]) -> tuple[int, list[Result]]:
    """Run every spec under `paths`; returns the exit code (the worst) and the results."""
    from memsyn_cli.export.files import locked, probe

    t0 = time.perf_counter()
    named = discover_named(paths)
    files = [f for f, explicit in named if explicit or not other_kind(f, kind)]
    for f in sorted(set(f for f, _ in named) - set(files)):
        if not opts.quiet:
            print(f"note: {f} is {other_kind(f, kind)}: not run here", flush=True)
    if not files:
        raise InputError(f"no spec files (*.yaml, *.yml) in {', '.join(map(str, paths))}")
    out = opts.out
    results: list[Result] = []
    tasks: list[Task] = []
    sweep_of: dict[str, Any] = {}
    echo = _Echo(0, opts.quiet, False)  # errors found while loading: plain lines
    index = 0
    for f in files:
        group = str(f.parent)
        prep = prepare(f, group, index)
        index += max(1, len(prep.tasks))
        if prep.error is not None:
            results.append(prep.error)
            echo.err(f"error: {prep.error.message}")
            continue
        if prep.sweep is not None:
            sweep_of[prep.sweep.name] = prep.sweep
        tasks.extend(prep.tasks)
    with contextlib.ExitStack() as held:
        lock = None
        if out is not None and tasks:  # one run at a time writes OUT: held from the checks to the summary
            lock = held.enter_context(locked(out))
            probe(out)  # a read-only or full OUT: refused now, not after the synthesis
        return _run_tasks(kind, tasks, results, sweep_of, opts, t0, () if lock is None else (lock,))


def _run_tasks(kind: str, tasks: list[Task], results: list[Result], sweep_of: dict, opts: Options,
               t0: float, lock: tuple[int, ...] = ()) -> tuple[int, list[Result]]:
    from memsyn_cli import sweep as sweeps
    from memsyn_cli.export.files import marker_of, write_file, write_folder

    out = opts.out
    echo = _Echo(0, opts.quiet, False)
    runnable = _claimable(tasks, out, results, echo)
    todo = []
    for t in runnable:
        stored = None if opts.force or out is None else (m := marker_of(out / t.name)) and _stored(t, out / t.name, m)
        if stored:
            results.append(stored)
            _report(echo, stored, opts)
        else:
            todo.append(t)
    echo = _Echo(len(todo), opts.quiet, is_tty())
    stream = None
    try:
        if opts.scheduler:
            stream = run_dask(todo, opts.scheduler, opts.jobs)
        elif opts.jobs > 1 and len(todo) > 1:
            warm(kind)
            stream = run_pool(todo, opts.jobs, lock)
        else:
            stream = run_here(todo)
        if todo:
            echo.current(todo[0].name)
        pending = [t.name for t in todo]
        for r in stream:
            r = _written(r, out, {t.index: t for t in todo}[r.index], functools.partial(write_folder, lock=False))
            results.append(r)
            pending.remove(r.name)
            echo.step()
            if pending:
                echo.current(pending[0])
            _report(echo, r, opts)
    finally:
        if stream is not None:
            stream.close()  # stops the workers now, also on Ctrl-C / SIGTERM
        echo.close()
    elapsed = time.perf_counter() - t0
    sweep_records = []
    for name, sw in sweep_of.items():
        mine = sorted((r for r in results if r.sweep == name), key=lambda r: r.index)
        rec, writers = sweeps.report(sw, mine)
        sweep_records.append(rec)
        relabel, failure = sweeps.verdict(sw, rec, mine)
        results = [relabel.get(r.index, r) if r.sweep == name else r for r in results]
        if failure:  # the sweep's own result, after its last variant
            results.append(Result(index=max((r.index for r in mine), default=0), name=name, file=sw.file,
                                  group=str(Path(sw.file).parent), status="failed", code=1, message=failure,
                                  failed_checks=[failure], sweep=name))
        if out is not None:
            try:
                write_folder(out, name, writers, {"sweep": True}, lock=False)
            except InputError as err:
                echo.err(f"error: {err}")
                results.append(Result(index=-1, name=name, file=sw.file, group=str(Path(sw.file).parent),
                                      status="invalid", code=2, message=str(err)))
        if not opts.quiet or rec.get("best") is None:
            print(sweeps.line(rec), flush=True)
    code = worst(results)
    if not opts.quiet and len(results) > 1:
        print(table(results, list(opts.columns)), flush=True)
    print(tally(results, elapsed, opts.what), flush=True)
    if opts.junit is not None:
        write_file(opts.junit, junit_xml(results, opts.suite, elapsed))
    if opts.summary is not None:
        write_file(opts.summary, summary_json(results, elapsed, code, sweep_records))
    return code, sorted(results, key=lambda r: r.index)


def _written(r: Result, out: Path | None, task: Task, write_folder) -> Result:
    """Write a finished task's folder here (the client), with the marker that makes it skippable."""
    if out is None or r.files is None:
        return r
    from memsyn_cli.digest import record

    rec = {k: v for k, v in r.record().items() if k not in ("folder", "time_s", "skipped", "peak_rss_mb")}  # same bytes every run
    files = {name: record(data) for name, data in sorted(r.files.items())}  # what a later skip checks is still there
    try:
        folder = write_folder(out, r.name, r.files, {"input_hash": task.input_hash, "result": rec, "text": r.text,
                                                     "files": files})
    except InputError as err:
        return replace(r, status="invalid", code=2, message=str(err), files=None)
    return replace(with_folder(r, folder), files=None)


def _report(echo: _Echo, r: Result, opts: Options) -> None:
    if r.status in ("invalid", "crashed"):
        echo.err(f"error: {r.message}")
        if r.traceback and opts.debug:
            echo.err(r.traceback.rstrip())
        return
    if opts.quiet and r.status == "passed":
        return
    lines = [r.text] if r.text else [f"{r.name}: {r.status}"]
    if r.skipped:  # its stored result, said as for a spec that ran (with -q too: the failed checks)
        lines.append(f"  unchanged since its last output in {r.folder}/ (--force reruns it)")
    elif r.folder:
        lines.append(f"  wrote {r.folder}/")
    echo.out("\n".join(lines))
