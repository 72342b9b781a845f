"""Start-up of the CLI against a bare interpreter (issue 12: `memsyn --help`, `--version` and
`schema` within 3x a bare `python -c pass`), measured side by side: the two alternate, so load on
the machine hits both alike. Each case's time is the median of REPEAT runs of the command; the
note gives the ratio to the bare interpreter's median measured in the same loop."""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

from run import Case

ROOT = Path(__file__).resolve().parents[1]
REPEAT = 15
TARGET_RATIO = 3.0


def _time(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t0


def side_by_side(args: list[str], repeat: int = REPEAT) -> tuple[float, float]:
    """(median time of `python -m memsyn_cli ARGS`, median of `python -c pass`), interleaved."""
    bare, ours = [], []
    for _ in range(repeat):
        bare.append(_time([sys.executable, "-c", "pass"]))
        ours.append(_time([sys.executable, "-m", "memsyn_cli", *args]))
    return statistics.median(ours), statistics.median(bare)


def _case(label: str, args: list[str]) -> Case:
    state = {}

    def run():
        state["t"], state["bare"] = side_by_side(args)
        return state

    return Case(f"startup: memsyn {label}", run, repeat=1, once=True,
                note=lambda s: f"{s['t'] * 1e3:.0f} ms vs bare python {s['bare'] * 1e3:.0f} ms: "
                               f"{s['t'] / s['bare']:.1f}x (target < {TARGET_RATIO:g}x)")


CASES = [_case("--help", ["--help"]), _case("--version", ["--version"]), _case("schema", ["schema"])]

if __name__ == "__main__":
    for label, args in (("--help", ["--help"]), ("--version", ["--version"]), ("schema", ["schema"])):
        t, bare = side_by_side(args)
        print(f"memsyn {label:10s} {t * 1e3:7.1f} ms   bare python {bare * 1e3:6.1f} ms   {t / bare:4.1f}x "
              f"(target < {TARGET_RATIO:g}x)")
