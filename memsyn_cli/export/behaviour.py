"""`model.json`: the device as a system designer puts it in a control loop (`memsyn export --model`).

What it holds, each from the design's own validated figures (nothing is re-computed here):
- `motion`: the input (degrees, or µm for a linear actuator) over the validated range and, at each step,
  the load the drawn device asks of its actuator (the validation's Lagrange multiplier: torque in µN·µm or
  force in µN) and the output (the output link's rotation, or the guided point's position);
- `stiffness` and `inertia`: the effective stiffness Σ kⱼ (dθⱼ/dφ)² (µN·µm/rad) and inertia Σ m v_G² + I_G ω²
  (kg·µm²) per unit input rate, and the modes (memsyn_cli.validation.modal);
- `actuator`: its gain (torque or force per V²) and the voltage needed over the motion, when one is sized.
Units are µm, µN, kg, s (consistent: 1 µN = 1 kg·µm/s²), angles in degrees.
"""

from __future__ import annotations

import json

MODEL_VERSION = 1


def model(design) -> dict:
    """The behavioural model of a validated design (ValueError when it has no validation)."""
    v = design.validation
    if v is None:
        raise ValueError("the design has no validation: its behaviour is what the validation measured")
    c = v.curves
    load = c.get("load") or {}
    out: dict = {"model_version": MODEL_VERSION, "memsyn_version": design.memsyn_version, "name": design.name,
                 "units": {"length": "µm", "force": "µN", "torque": "µN·µm", "mass": "kg", "time": "s",
                           "angle": "deg"},
                 "inputs": c.get("inputs", []), "actuation": v.actuation,
                 "motion": {"input_deg": c.get("input_deg", []), "in_motion": c.get("in_motion", []),
                            "load": load.get("device", []), "load_prb": load.get("prb", []),
                            "load_unit": load.get("unit"),
                            "output_rotation_deg": (c.get("output_rotation_deg") or {}).get("device"),
                            "output_point_um": (c.get("point") or {}).get("device")}}
    m = design.modal
    if m is not None:
        out["stiffness_uNum_per_rad"] = m.effective_stiffness
        out["inertia_kg_um2"] = m.effective_inertia
        out["modes"] = {"frequencies_Hz": m.frequencies_Hz, "kinds": m.kinds, "mechanism_mode_Hz": m.mechanism_mode_Hz,
                        "parasitic_ratio": m.parasitic_ratio}
    a = design.actuator
    if a is not None:
        g = a.geometry
        gain = getattr(g, "torque_per_V2_uNum", None) or getattr(g, "force_per_V2_uN", None)
        out["actuator"] = {"kind": a.kind, "gain_per_V2": gain, "unit": a.unit, "input_deg": a.input_deg,
                           "voltage_needed_V": a.voltage_needed_V, "max_voltage_V": a.max_voltage_V,
                           "pull_in_V": a.pull_in_V, "side_instability_V": a.side_instability_V}
    return out


def write(design, path) -> None:
    path.write_text(json.dumps(model(design), indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
