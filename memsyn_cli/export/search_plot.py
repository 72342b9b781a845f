"""search.png: the design search's candidates, die area against target error and against input torque.

Every candidate linkage the search drew (design.json `candidates[]` with a die) is a point: passed ones filled,
failed ones hollow, the chosen one ringed; the Pareto front of the passing ones (no other passing candidate is
both smaller and more accurate, or smaller and lighter to drive) is drawn through them. The spec's budget and
the die ceiling, when set, are lines. A candidate the search never validated has no error or torque: it is
listed in the caption's count only.
"""

from __future__ import annotations

import numpy as np

from memsyn_cli.export.figure import COLOURS, figure, save


def pareto(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point dominates (smaller or equal in both, smaller in one), by x."""
    out = []
    for i, (x, y) in enumerate(points):
        if not any((a <= x and b <= y) and (a < x or b < y) for k, (a, b) in enumerate(points) if k != i):
            out.append(i)
    return sorted(out, key=lambda i: points[i])


def _panel(ax, cands, chosen: int, key: str, label: str, budget: float | None, ceiling: float | None):
    rows = [(c.die_um[0] * c.die_um[1] * 1e-6, c.figures[key], c) for c in cands
            if c.die_um is not None and key in c.figures]
    shown = []
    for passed, style in ((True, {}), (False, {"facecolors": "none"})):
        pts = [(a, v, c) for a, v, c in rows if c.passed == passed]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=36, edgecolors=COLOURS["curve"],
                       color=COLOURS["curve"], label="passes every check" if passed else "fails a check", **style)
            shown += pts
    ok = [(a, v) for a, v, c in rows if c.passed]
    if len(ok) > 1:
        front = [ok[i] for i in pareto(ok)]
        ax.plot([p[0] for p in front], [p[1] for p in front], "-", color="0.4", lw=1, label="Pareto front (passing)")
    win = [(a, v) for a, v, c in rows if c.rank == chosen]
    if win:
        ax.scatter([win[0][0]], [win[0][1]], s=160, facecolors="none", edgecolors=COLOURS["chosen"], lw=2,
                   label=f"chosen (#{chosen})")
    for a, v, c in rows:
        ax.annotate(f"#{c.rank}", (a, v), textcoords="offset points", xytext=(4, 4), fontsize=7)
    if budget is not None:
        ax.axhline(budget, color=COLOURS["fail"], ls="--", lw=1, label=f"budget {budget:g}")
    if ceiling is not None:
        ax.axvline(ceiling, color=COLOURS["fail"], ls=":", lw=1, label=f"die ceiling {ceiling:.3g} mm²")
    ax.set_xlabel("die area, drawn silicon bounding box (mm²)")
    ax.set_ylabel(label)
    if shown:
        xs = np.array([p[0] for p in shown] + ([ceiling] if ceiling else []))
        ys = np.array([p[1] for p in shown] + ([budget] if budget else []))
        pad_x, pad_y = 0.12 * max(np.ptp(xs), 0.05 * xs.max()), 0.12 * max(np.ptp(ys), 0.05 * abs(ys).max())
        ax.set_xlim(max(0.0, xs.min() - pad_x), xs.max() + pad_x)
        ax.set_ylim(min(0.0, ys.min() - pad_y), ys.max() + 2 * pad_y)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)


def draw(design, path=None):
    cands = design.candidates
    choice = design.design
    chosen = choice.chosen if choice is not None else 0
    fig = figure(figsize=(12, 5), dpi=110)
    a1, a2 = fig.subplots(1, 2)
    budget = (design.validation.budget or {}).get("target_error_deg_max") if design.validation is not None else None
    dspec = design.spec.get("design") or {}
    ceiling = dspec.get("max_die_um")
    area_cap = ceiling[0] * ceiling[1] * 1e-6 if ceiling else None
    err = "target_error_deg_max" if any("target_error_deg_max" in c.figures for c in cands) else "target_error_um_max"
    unit = "°" if err.endswith("deg_max") else "µm"
    _panel(a1, cands, chosen, err, f"validated target error ({unit})", budget, area_cap)
    torque = "input_torque_uNum_max" if any("input_torque_uNum_max" in c.figures for c in cands) else "input_force_uN_max"
    _panel(a2, cands, chosen, torque, "validated input torque (µN·µm)" if "torque" in torque else
           "validated input force (µN)", dspec.get("max_input_torque_uNum") if "torque" in torque else
           dspec.get("max_input_force_uN"), area_cap)
    drawn = sum(c.die_um is not None for c in cands)
    fig.suptitle(f"{design.name}: design search, {len(cands)} candidate linkages judged, {drawn} drawn "
                 f"(objective {choice.objective if choice else '?'})", fontsize=10)
    fig.tight_layout()
    return save(fig, path)
