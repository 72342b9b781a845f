"""The etch corners (issue 20 item 7, docs/etch.md): the device validated as the etch leaves it at the low and
high corner of its process (the nominal bias ∓ the tolerance), besides the nominal one.

The mask is drawn wider by the nominal bias (memsyn_cli.layout.etch.compensate), so the nominal etched device is
the designed one and a corner δ (µm more taken from every edge) is the designed device with every edge moved in by
δ (`Hinge.etched`): beams and pads 2 δ thinner, clearances 2 δ wider, every arc on its own centreline. The
links are rigid in the model, so only the hinges change.

Cost: a corner's equilibrium path is solved from the nominal one, state by state (each nominal state is the
Newton guess of the corner's state at the same input), which takes one or two iterations where a march from
the previous state takes three or four; the corners are judged only when the nominal device passes every
validation check (a device that fails nominally is not made to pass by a corner). bench/bench_corners.py.
"""

from __future__ import annotations

from memsyn_cli.checks import check
from memsyn_cli.validation import analysis as an
from memsyn_cli.validation.model import Validation

# validation-gap: with bearing pins, the bodies' gaps (away from the pins: validation.gaps.bearing_region)
JUDGED = ("validation-converged", "validation-target", "validation-strain", "validation-contact", "validation-gap")


def march_from(m, nominal: list) -> tuple[list, bool]:
    """The corner model's equilibrium states at the nominal samples' inputs, each solved from the nominal state
    there (warm start), else marched from the corner's previous states as the nominal march is."""
    t0 = min(range(len(nominal)), key=lambda i: abs(nominal[i].t))
    out = {t0: _solve(m, nominal[t0], None)}
    if out[t0] is None:
        return [], False
    ok = True
    for direction in (1, -1):
        hist = [out[t0]]
        i = t0 + direction
        while 0 <= i < len(nominal):
            s = _solve(m, nominal[i], hist[-1]) or an._advance(m, hist, nominal[i].t)
            if s is None:
                ok = False
                break
            out[i] = s
            hist = (hist + [s])[-4:]
            i += direction
    return [out[k] for k in sorted(out)], ok


def _solve(m, ref, last):
    """One corner state from the nominal state `ref` at the same input, or None."""
    u = an._device_u(m, ref.q_prb)
    st = m.device.solve(u, ref.state.q, ref.state.lam, **({"prev": last.state} if last is not None else {}))
    if st is None or (last is not None and not an._continuous(m, last, ref.q_prb, st)):
        return None
    return an.Sample(ref.t, ref.q_prb, u, st)


def record(v: Validation, bias: float, delta: float) -> Validation.EtchCorner:
    failed = [c.name for c in v.checks if c.name in JUDGED and not c.passed]
    return Validation.EtchCorner(bias_um=bias, delta_um=delta, target_error_deg_max=v.target_error_deg_max,
                                 target_error_um_max=v.target_error_um_max, function_error_deg_max=v.function_error_deg_max,
                                 peak_strain_max=v.peak_strain_max, min_gap_um=v.min_gap_um,
                                 input_torque_uNum_max=v.input_torque_uNum_max, input_force_uN_max=v.input_force_uN_max,
                                 converged=v.converged, passed=not failed, failed=failed)


def merged(nominal: Validation, at: list[tuple[float, Validation]], process) -> list:
    """The nominal checks, each failed where a corner fails it, naming the corner and its figure."""
    out = []
    for c in nominal.checks:
        bad = [(d, v) for d, v in at for cc in v.checks if cc.name == c.name and not cc.passed]
        if c.name not in JUDGED or not bad:
            out.append(c)
            continue
        where = "; ".join(f"at the {'high' if d > 0 else 'low'} etch corner (bias {process.edge_bias_um + d:.3g} µm per edge): "
                          + next(cc.detail for cc in v.checks if cc.name == c.name) for d, v in bad)
        out.append(check(c.name, False, f"{where} (nominal: {'passes' if c.passed else 'fails'}, {c.detail})",
                         c.location))
    names = {c.name for c in out}
    for d, v in at:  # a check only a corner has (a contact that closes only there)
        for cc in v.checks:
            if cc.name in JUDGED and cc.name not in names and not cc.passed:
                out.append(check(cc.name, False, f"at the {'high' if d > 0 else 'low'} etch corner: {cc.detail}", cc.location))
                names.add(cc.name)
    return out


def judge(nominal: Validation, samples: list, run, process) -> Validation:
    """The nominal validation with its corners (`run(delta, guess)`: the validation of the device at corner delta,
    marched from the nominal samples `guess`); unchanged without a tolerance, or when the nominal device
    fails a validation check."""
    tol = process.bias_tol_um
    if tol <= 0 or not all(c.passed for c in nominal.checks if c.name in JUDGED):
        return nominal
    at = [(d, run(d, samples)) for d in (-tol, tol)]
    corners = [record(at[0][1], process.edge_bias_um - tol, -tol), record(nominal, process.edge_bias_um, 0.0),
               record(at[1][1], process.edge_bias_um + tol, tol)]
    return nominal.model_copy(update={"corners": corners, "checks": merged(nominal, at, process)})
