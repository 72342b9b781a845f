"""A batch of specs at --jobs 1 and --jobs 2 (issue 12: at least 1.7x faster on 2 cores; peak
memory per worker under 300 MB). The batch is N variants (default 100, MEMSYN_BENCH_SPECS) of the
shipped specs/*.yaml, renamed, in a temporary folder; every output is written (json, dxf, gds,
png). Each run is one `memsyn synth DIR -o OUT --force -q --summary S` process, so its time
includes the start-up and the imports that a pool started after them pays once.
The peak RSS per worker is each spec's `peak_rss_mb` in the summary (ru_maxrss of the process that
ran it: a forked worker's counts the pages it shares with the parent, so it is an upper bound)."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from run import Case

ROOT = Path(__file__).resolve().parents[1]
N = int(os.environ.get("MEMSYN_BENCH_SPECS", "100"))


def make_batch(folder: Path, n: int = N) -> Path:
    specs = sorted((ROOT / "specs").glob("*.yaml"))
    folder.mkdir(parents=True, exist_ok=True)
    for k in range(n):
        src = specs[k % len(specs)]
        text = src.read_text()
        text = re.sub(r"^name:\s*(\S+)", lambda m: f"name: {m.group(1)}-v{k:03d}", text, count=1, flags=re.M)
        (folder / f"{k:03d}-{src.name}").write_text(text)
    return folder


def run_batch(specs: Path, out: Path, jobs: int) -> dict:
    summary = out.parent / f"summary-{jobs}.json"
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "memsyn_cli", "synth", str(specs), "-o", str(out), "-j", str(jobs),
                        "--force", "-q", "--summary", str(summary)], cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    s = json.loads(summary.read_text())
    assert r.returncode == 0, r.stderr[-2000:]
    return {"wall_s": wall, "passed": s["passed"], "total": s["total"],
            "peak_worker_mb": max(x.get("peak_rss_mb") or 0 for x in s["specs"])}


def compare(n: int = N) -> dict:
    with tempfile.TemporaryDirectory(prefix="memsyn-bench-batch-") as d:
        specs = make_batch(Path(d) / "specs", n)
        one = run_batch(specs, Path(d) / "out1", 1)
        two = run_batch(specs, Path(d) / "out2", 2)
        same = all((Path(d) / "out1" / p.relative_to(Path(d) / "out2")).read_bytes() == p.read_bytes()
                   for p in (Path(d) / "out2").rglob("*") if p.is_file())
    return {"n": n, "jobs1": one, "jobs2": two, "speedup": one["wall_s"] / two["wall_s"], "identical": same}


def _note(r: dict) -> str:
    return (f"{r['n']} specs: --jobs 1 {r['jobs1']['wall_s']:.1f} s, --jobs 2 {r['jobs2']['wall_s']:.1f} s = "
            f"{r['speedup']:.2f}x (target >= 1.7x); peak per worker {r['jobs2']['peak_worker_mb']:.0f} MB "
            f"(target < 300); outputs identical: {r['identical']}")


CASES = [Case(f"batch: {N} specs, --jobs 1 vs 2", compare, repeat=1, note=_note, once=True)]

if __name__ == "__main__":
    print(_note(compare(int(sys.argv[1]) if len(sys.argv) > 1 else N)))
