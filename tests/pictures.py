"""The picture check of issue 13, from the matplotlib objects: every panel has axis labels and a legend,
and every artist its legend lists has data on screen, all of it within the panel's limits."""

from __future__ import annotations

import numpy as np


def artist_points(artist) -> np.ndarray:
    """An artist's data points (n, 2) in data coordinates, NaN rows dropped."""
    from matplotlib.collections import Collection, LineCollection, PathCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    if isinstance(artist, Line2D):
        pts = np.asarray(artist.get_xydata(), float)
    elif isinstance(artist, PathCollection):  # scatter: the offsets are the data
        pts = np.asarray(artist.get_offsets(), float)
    elif isinstance(artist, LineCollection):
        pts = np.vstack([np.asarray(s, float).reshape(-1, 2) for s in artist.get_segments()] or [np.zeros((0, 2))])
    elif isinstance(artist, Collection):  # polygons in data coordinates
        pts = np.vstack([p.vertices for p in artist.get_paths()] or [np.zeros((0, 2))])
    elif isinstance(artist, Patch):
        pts = artist.get_patch_transform().transform(artist.get_path().vertices)
    else:
        raise TypeError(f"no data for {artist!r}")
    pts = pts.reshape(-1, 2)
    return pts[np.all(np.isfinite(pts), axis=1)]


def check_figure(fig, name: str = "") -> list[str]:
    """Problems found (empty: the picture shows what it says)."""
    bad = []
    for k, ax in enumerate(fig.axes):
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        where = f"{name} panel {k} ({ax.get_title()[:40]!r})"
        if not ax.get_xlabel() or not ax.get_ylabel():
            bad.append(f"{where}: missing axis label")
        handles, labels = ax.get_legend_handles_labels()
        if ax.get_legend() is None or not handles:
            bad.append(f"{where}: no legend")
        x0, x1 = sorted(ax.get_xlim())
        y0, y1 = sorted(ax.get_ylim())
        log_x, log_y = ax.get_xscale() == "log", ax.get_yscale() == "log"
        ex, ey = 1e-9 * (x1 - x0), 1e-9 * (y1 - y0)
        for h, lab in zip(handles, labels):
            pts = artist_points(h)
            if len(pts) == 0:
                bad.append(f"{where}: legend entry {lab!r} has nothing on screen")
                continue
            xs, ys = pts[:, 0], pts[:, 1]
            if log_x:
                xs = xs[xs > 0]
            if log_y:
                ys = ys[ys > 0]
            if np.any(xs < x0 - ex) or np.any(xs > x1 + ex) or np.any(ys < y0 - ey) or np.any(ys > y1 + ey):
                bad.append(f"{where}: legend entry {lab!r} runs outside the limits x [{x0:.4g}, {x1:.4g}] "
                           f"y [{y0:.4g}, {y1:.4g}] (data x [{xs.min():.4g}, {xs.max():.4g}] "
                           f"y [{ys.min():.4g}, {ys.max():.4g}])")
    return bad
