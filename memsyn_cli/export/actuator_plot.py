"""actuator.png: the actuator against the validated load over the motion (memsyn_cli.actuator), two panels:

- load vs input: margin × the validated load (what it must deliver) and what it delivers at its drive
  (combs: the comb that pulls that way; chevron: at its temperature rise), and, for combs, what it
  could deliver at max_voltage_V;
- combs: the voltage each step needs, against max_voltage_V, the side-instability and pull-in voltages.
"""

from __future__ import annotations

import numpy as np

from memsyn_cli.export.figure import figure, save


def _record(design_or_record):
    return getattr(design_or_record, "actuator", None) or design_or_record


def draw(design, path=None):
    """The figure of `design.actuator` (or of an Actuator record given directly); with a path, the PNG."""
    a = _record(design)
    x = np.asarray(a.input_deg)
    req, dlv = np.asarray(a.required), np.asarray(a.delivered)
    combs = a.voltage_V is not None
    fig = figure(figsize=(12, 4.8) if combs else (6.5, 4.8), dpi=110)
    axs = fig.subplots(1, 2 if combs else 1, squeeze=False)[0]
    ax = axs[0]
    ax.plot(x, req, "k-", lw=2, label=f"required: {a.margin:g} × validated load")
    label = f"delivered at {a.voltage_V:.1f} V" if combs else "delivered"
    ax.plot(x, dlv, "o-", color="tab:blue", ms=3, lw=1.2, label=label)
    if combs and a.voltage_V > 0:
        cap = dlv * (a.max_voltage_V / a.voltage_V) ** 2
        ax.plot(x, cap, "--", color="tab:green", lw=1.2, label=f"at max_voltage_V {a.max_voltage_V:g} V")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("input rotation from the drawn configuration (°)")
    ax.set_ylabel(f"load ({a.unit})")
    verdict = "fits" if a.fits else f"does not fit ({a.limit or 'see checks'})"
    ax.set_title(f"{a.kind}: {verdict}", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    if combs:
        ax = axs[1]
        ax.plot(x, np.asarray(a.voltage_needed_V), "o-", color="tab:blue", ms=3, label="voltage needed")
        lines = [(a.max_voltage_V, "k", "max_voltage_V"), (a.side_instability_V, "tab:red", "side instability"),
                 (a.pull_in_V, "tab:purple", "tip pull-in")]
        top = max(a.voltage_needed_V or [0.0])
        for v, colour, name in lines:
            if v is not None:
                ax.axhline(v, color=colour, ls="--", lw=1.2, label=f"{name} {v:.1f} V")
                top = max(top, v)
        ax.set_ylim(0.0, 1.1 * top if top > 0 else 1.0)
        ax.set_xlabel("input rotation from the drawn configuration (°)")
        ax.set_ylabel("V")
        ax.set_title("drive voltage over the motion", fontsize=10)
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return save(fig, path)
