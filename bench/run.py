"""`make bench`: run every bench/bench_*.py and print one table.

Each module defines CASES, a list of Case. A case's `run` is called `repeat` times; the table
shows the best time, the peak traced memory of one run (tracemalloc: Python and NumPy
allocations, not GEOS or gdstk's C++ heaps), the process's peak RSS so far (monotonic, an upper
bound for the case), the target from its issue, and the ratio to a peer where one is installed.
Benchmarks are measurements, never pass/fail tests.
"""

from __future__ import annotations

import importlib.util
import resource
import sys
import time
import tracemalloc
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))  # so bench modules can `from run import Case`


@dataclass
class Case:
    name: str
    run: Callable[[], object]
    target_s: float | None = None
    repeat: int = 5
    peer: Callable[[], object] | None = None  # the same work done by a peer library, if installed
    peer_name: str = ""
    note: Callable[[object], str] | None = None  # a short remark from the run's result
    setup: Callable[[], None] | None = None
    extra: dict = field(default_factory=dict)
    once: bool = False  # a long measurement of subprocesses: no warm-up run, no separate tracemalloc run


def _best(fn: Callable[[], object], repeat: int) -> tuple[float, object]:
    best, result = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def _peak(fn: Callable[[], object]) -> float:
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def _fmt_t(t: float) -> str:
    return f"{t * 1e3:9.3f} ms" if t < 1 else f"{t:9.3f} s "


def main(argv: list[str]) -> int:
    pattern = argv[1] if len(argv) > 1 else ""
    rows = []
    for path in sorted(HERE.glob("bench_*.py")):
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        for case in mod.CASES:
            if pattern and pattern not in case.name:
                continue
            try:
                if case.setup:
                    case.setup()
                if not case.once:
                    case.run()  # warm-up: imports, caches
                t, result = _best(case.run, case.repeat)
                mem = float("nan") if case.once else _peak(case.run)
            except Exception as exc:  # a broken case is reported, the others still run
                rows.append((case.name, "ERROR", "", "", "", "", f"{type(exc).__name__}: {exc}"[:80]))
                continue
            ratio = ""
            if case.peer is not None:
                try:
                    tp, _ = _best(case.peer, case.repeat)
                    ratio = f"{case.peer_name} takes {tp / t:.1f}x"
                except ImportError:
                    ratio = f"({case.peer_name} not installed)"
            target = "" if case.target_s is None else ("ok  " if t <= case.target_s else "SLOW") + f" < {_fmt_t(case.target_s).strip()}"
            note = case.note(result) if case.note else ""
            rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            rows.append((case.name, _fmt_t(t), f"{mem:8.1f} MiB", f"{rss:7.0f} MiB", target, ratio, note))
            print(f"  ran {case.name}", file=sys.stderr)
    head = ("benchmark", "best time", "traced peak", "process RSS", "target", "peer", "note")
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    line = lambda r: " | ".join(str(c).ljust(w) for c, w in zip(r, widths))  # noqa: E731
    print(line(head))
    print("-+-".join("-" * w for w in widths))
    for r in rows:
        print(line(r))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
