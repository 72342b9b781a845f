"""design.json: the serialised chain of stage results plus checks[]. Other tools read it."""

from __future__ import annotations

import re
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from memsyn_cli import __version__
from memsyn_cli.actuator.model import Actuator
from memsyn_cli.checks import Check
from memsyn_cli.design_loop import CandidateRecord, DesignChoice, LoopRound
from memsyn_cli.kinematics.compensate import Compensation
from memsyn_cli.hinges.model import Hinge
from memsyn_cli.layout.model import Layout
from memsyn_cli.prb import PrbLinkage
from memsyn_cli.topology.graph import Topology
from memsyn_cli.validation.modal import DeviceModes
from memsyn_cli.validation.model import Validation


class DrawnLinkage(PrbLinkage):
    """design.json `prb_drawn`: the linkage the device is drawn from, when it is not the synthesis (`prb`), with
    what changed it and why. Same links, joints and points as `prb`, unscaled (the device is `scale` times it)."""

    changed_by: str  # what changed it: "compensation" (the run's record: design.json `compensation`)
    why: str  # in words: what the device drawn from the synthesis missed, and what the change did

    @classmethod
    def of(cls, prb: PrbLinkage, comp: Compensation | None) -> "DrawnLinkage":
        """The drawn linkage `prb` of a compliance-compensated synthesis, with its run's record `comp`."""
        return cls(**dict(prb), changed_by="compensation", why=_why(comp))


def _why(c: Compensation | None) -> str:
    """Why the drawn linkage is not the synthesis, from the compensation record (memsyn_cli.kinematics.compensate)."""
    head = ("compliance-compensated synthesis: the hinges' compliance moves the drawn device off its PRB linkage, so "
            "the synthesis is re-run through shifted targets until the device, not the linkage, meets them")
    if c is None:
        return head
    if c.correction_um:  # guidance, timed paths (memsyn_cli.kinematics.compensate_positions)
        moved = max((x * x + y * y) ** 0.5 for x, y in c.correction_um)
        shift = f"targets moved by up to {moved:.3g} µm"
    else:
        shift = "output targets shifted by [" + ", ".join(f"{v:+.3g}" for v in c.correction_deg) + "]°"
    unit = " angle-equivalent °" if c.correction_um else "°"
    return (f"{head}; at scale {c.scale:g}, {shift}; the device's error at the targets {c.residual_deg[0]:.3g} → "
            f"{min(c.residual_deg):.3g}{unit} in {c.iterations} iteration{'s' if c.iterations != 1 else ''} "
            f"({c.stop}); the run: design.json `compensation`")


class Design(BaseModel):
    model_config = ConfigDict(extra="forbid")

    memsyn_version: str = __version__
    name: str
    spec: dict[str, Any]  # the validated spec, defaults filled in
    topology: Topology
    kinematics: dict[str, Any]  # {"method": ..., method-specific keys}
    prb: PrbLinkage | None = None  # the linkage exactly as synthesised (Table 2 of the seed for the platform)
    prb_drawn: DrawnLinkage | None = None  # the linkage drawn, when it is not `prb` (compensation); None: `prb` is drawn
    scale: float = Field(1.0, gt=0)  # drawn device / PRB linkage
    motion_scaled: bool = False  # a task of positions drawn at a scale other than 1: the motion is not the spec's
    scale_note: str | None = None  # what the scale does to the motion, in words, when it changes it
    hinges: list[Hinge] = Field(default_factory=list)
    layout: Layout | None = None
    design_loop: list[LoopRound] = Field(default_factory=list)  # every round of the design loop, in order
    validation: Validation | None = None  # kinetostatic validation of the drawn device (issue 9)
    compensation: Compensation | None = None  # compliance-compensated synthesis (function generators, issue 10)
    design: DesignChoice | None = None  # the design search: objective, its value, the die, which candidate and why
    candidates: list[CandidateRecord] = Field(default_factory=list)  # every candidate linkage the search judged
    modal: DeviceModes | None = None  # the drawn device's first in-plane modes (validation.modal)
    actuator: Actuator | None = None  # the actuator sized from the validated load, drawn when a rotary comb (issue 24)
    checks: list[Check] = Field(default_factory=list)

    @model_validator(mode="after")
    def _validation_checks(self):
        """design.json keeps the validation's checks once, in checks[] (Validation.checks is not written):
        read back, the validation gets them again, so that a design round-trips exactly."""
        if self.validation is not None and not self.validation.checks:
            self.validation = self.validation.model_copy(
                update={"checks": [c for c in self.checks if c.name.startswith("validation-")]})
        return self

    @model_validator(mode="after")
    def _consistent(self):
        """Cross-references a hand-edited design.json could break: every name a link, joint or
        configuration uses must exist; the kinematics block keeps its method's contract."""
        from memsyn_cli.kinematics import METHODS
        from memsyn_cli.kinematics.reports import check

        method = self.kinematics.get("method")
        if not isinstance(method, str) or method not in METHODS:  # null, a number, a typo: not a design memsyn wrote
            raise ValueError(f"kinematics.method: {method!r} is not a synthesis method memsyn knows; "
                             f"one of {', '.join(METHODS)}")
        try:
            check(self.kinematics)
        except ValueError as exc:  # a ValidationError: name its first field inside `kinematics`
            e = exc.errors(include_url=False)[0]
            raise ValueError(f"kinematics.{'.'.join(map(str, e['loc']))}: {e['msg']}") from None
        for key, prb in (("prb", self.prb), ("prb_drawn", self.prb_drawn)):
            if prb is not None:
                _linkage_consistent(prb, key)
        if self.prb_drawn is not None:
            same = self.prb is not None and (set(self.prb.links), set(self.prb.joints), set(self.prb.points_um)) == (
                set(self.prb_drawn.links), set(self.prb_drawn.joints), set(self.prb_drawn.points_um))
            if not same:
                raise ValueError("prb_drawn: must have the links, joints and points of prb (it is the same linkage, "
                                 "changed)")
        joints = set(self.prb.joints) if self.prb is not None else set()
        links = set(self.prb.links) if self.prb is not None else set()
        for k, h in enumerate(self.hinges):
            if h.joint not in joints:
                raise ValueError(f"hinges.{k}.joint: names a joint {h.joint!r} the PRB linkage does not have")
            unknown = sorted({*h.beam_link, h.pin_link, h.socket_link} - links)
            if unknown:
                raise ValueError(f"hinges.{k}.beam_link: names links {unknown} the PRB linkage does not have")
        if (where := _non_finite(self.model_dump(exclude={"layout"}), "")):  # the layout's vertices are checked by type
            raise ValueError(f"{where}: must be a finite number (not NaN or infinity)")
        if self.hinges and any(h.beam.radius_um <= 0 or h.beam.width_um <= 0 for h in self.hinges):
            k = next(k for k, h in enumerate(self.hinges) if h.beam.radius_um <= 0 or h.beam.width_um <= 0)
            raise ValueError(f"hinges.{k}.beam: radius and width must be positive")
        return self

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    @property
    def drawn_prb(self) -> PrbLinkage | None:
        """The linkage the device is drawn from (unscaled): `prb_drawn` when something changed it, else `prb`.
        Every reader of the drawn device (validation, preview, motion, the model export) uses this one."""
        return self.prb_drawn if self.prb_drawn is not None else self.prb

    def linkages(self) -> list[tuple[str, PrbLinkage]]:
        """The linkages to show, each with its label: the synthesis, and the drawn one when it differs."""
        if self.prb is None:
            return []
        if self.prb_drawn is not None:
            return [("as synthesised", self.prb), (f"as drawn, changed by {self.prb_drawn.changed_by}", self.prb_drawn)]
        if self.compensation is not None and self.compensation.applied:  # a design.json older than `prb_drawn`
            return [("as drawn, compensated (an older design.json: it did not keep the synthesis)", self.prb)]
        return [("as synthesised and drawn", self.prb)]

    def design_spec(self, source: str = ""):
        """The spec it was made from, validated again: a design.json an older memsyn wrote may hold one
        today's rules refuse (an InputError naming the field, not a traceback)."""
        from pydantic import ValidationError

        from memsyn_cli.errors import InputError
        from memsyn_cli.spec.design import DesignSpec

        try:
            return DesignSpec.model_validate(self.spec)
        except ValidationError as exc:
            e = exc.errors(include_url=False)[0]
            field, msg = ".".join(map(str, e["loc"])), e["msg"].removeprefix("Value error, ")
            if not field and ": " in msg:  # a check across fields names its own field
                field, msg = msg.split(": ", 1)
            raise InputError(f"its spec is not valid: {msg}", "spec." + field if field else "spec", source) from None

    def to_json(self) -> str:
        return self.model_dump_json(indent=2)

    @classmethod
    def from_json(cls, text: str) -> "Design":
        return cls.model_validate_json(text)


def _linkage_consistent(prb: PrbLinkage, key: str) -> None:
    """Cross-references of one linkage a hand-edited design.json could break (ValueError naming the field)."""
    nodes = set(prb.joints) | set(prb.points_um)
    for name, link in prb.links.items():
        missing = set(link.joints + link.points) - nodes
        if missing:
            raise ValueError(f"{key}.links.{name}.joints: names unknown joints or points {sorted(missing)}")
    for name, joint in prb.joints.items():
        if not set(joint.links) <= set(prb.links):
            raise ValueError(f"{key}.joints.{name}.links: joins unknown links {list(joint.links)}")
    for field, confs in (("configurations", prb.configurations), ("motion", prb.motion)):
        for k, conf in enumerate(confs):
            if not nodes <= set(conf):
                raise ValueError(f"{key}.{field}.{k}: lacks {sorted(nodes - set(conf))}")
    if prb.configurations and not 0 <= prb.reference < len(prb.configurations):
        raise ValueError(f"{key}.reference: no configuration {prb.reference}")


def _non_finite(data, where: str) -> str | None:
    """The dotted path of the first NaN or infinity in plain data, or None (iterative: no recursion limit)."""
    import math

    stack = [(where, data)]
    while stack:
        at, v = stack.pop()
        if isinstance(v, float) and not math.isfinite(v):
            return at.lstrip(".")
        if isinstance(v, dict):
            stack.extend((f"{at}.{k}", x) for k, x in v.items())
        elif isinstance(v, (list, tuple)):
            stack.extend((f"{at}.{i}", x) for i, x in enumerate(v))
    return None


MAX_DESIGN_BYTES = 256 * 2**20  # a 100k-polygon layout is some tens of MB


def load(path) -> Design:
    """Read a design.json; anything that is not a valid one is an InputError with its JSON line
    (JSON is YAML, so the spec loader's line map serves). A layout past memsyn's limits
    (memsyn_cli.limits: polygons, vertices, one ring's vertices) is refused before the model is
    validated, counted on the text's brackets (memsyn_cli.json_shape: 0.3 s for a 55 MB file whose
    validation took 6 s)."""
    import json
    from pathlib import Path

    from pydantic import ValidationError

    from memsyn_cli.errors import InputError

    path = Path(path)
    try:
        if not path.is_file():  # a FIFO would block, /dev/zero would never end
            raise InputError("cannot read: not a regular file" if path.exists() else "cannot read: no such file",
                             "", str(path))
        if path.stat().st_size > MAX_DESIGN_BYTES:
            raise InputError(f"larger than {MAX_DESIGN_BYTES // 2**20} MB, so not a design.json memsyn wrote", "", str(path))
        raw = path.read_bytes()
        text = raw.decode("utf-8")
        if (why := _layout_too_large(raw)):
            raise InputError(why, "layout", str(path))
        if _CONSTANT.search(text):  # NaN/Infinity, which JSON has not: refused, naming the field (json.loads finds it)
            json.loads(text, parse_constant=_refuse_constant)
        return Design.model_validate_json(text, strict=True)  # the one parse; "1" and true are not layer numbers
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", "", str(path)) from None
    except UnicodeDecodeError:
        raise InputError("cannot read: not UTF-8 text, so not a design.json", "", str(path)) from None
    except RecursionError:
        raise InputError("invalid JSON: nested too deeply to be a design.json", "", str(path), 1) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg} (column {exc.colno})", "", str(path), exc.lineno) from None
    except _Constant as exc:  # name the field: read again with the constants allowed, find the first
        field = _non_finite(json.loads(text), "").removeprefix(".") if len(text) < 5_000_000 else ""
        raise InputError(f"{exc.args[0]} is not a finite number", field or "design", str(path),
                         _line_of_field(text, field) or _line_of_token(text, exc.args[0])) from None
    except ValidationError as exc:
        e = exc.errors(include_url=False)[0]
        if e["type"] == "json_invalid":  # pydantic's parser: "<what> at line L column C"
            raise _syntax(str(e.get("ctx", {}).get("error", e["msg"])), str(path)) from None
        field, msg = ".".join(map(str, e["loc"])), e["msg"].removeprefix("Value error, ")
        if not field and ": " in msg:  # a cross-reference check names its own field
            field, msg = msg.split(": ", 1)
        raise InputError(f"not a valid memsyn design.json: {msg}", field or "design", str(path),
                         _line_of_field(text, field) or 1) from None


def _layout_too_large(raw: bytes) -> str | None:
    """Why the layout of a design.json's bytes is past memsyn's limits, or None: only a text whose brackets
    could hold that many polygons or vertices is counted (memsyn_cli.json_shape)."""
    from memsyn_cli import json_shape
    from memsyn_cli.limits import MAX_POLYGON_VERTICES, MAX_POLYGONS, size_error

    if not json_shape.could_exceed(raw, MAX_POLYGONS, MAX_POLYGON_VERTICES):
        return None
    size = json_shape.layout_size(raw)
    return size_error(*size, "not read") if size is not None else None


def _syntax(error: str, path: str):
    """A JSON syntax error of pydantic's parser as the one line of a syntax error (with its line)."""
    from memsyn_cli.errors import InputError

    m = re.fullmatch(r"(.*) at line (\d+) column (\d+)", error)
    what, line, col = (m.group(1), int(m.group(2)), m.group(3)) if m else (error, 1, "1")
    if "recursion limit" in what:
        return InputError("invalid JSON: nested too deeply to be a design.json", "", path, 1)
    return InputError(f"invalid JSON: {what} (column {col})", "", path, line)


_CONSTANT = re.compile(r"(?<![\w\"])-?(NaN|Infinity)(?![\w\"])")


def _line_of_field(text: str, field: str) -> int | None:
    """The line of a dotted field in a JSON text (JSON is YAML: the spec loader's line map serves)."""
    import yaml

    from memsyn_cli.errors import InputError
    from memsyn_cli.spec.loader import line_map, line_of

    if not field or len(text) >= 5_000_000:  # the line map of a huge file is not worth its time
        return None
    if "\n" not in text.rstrip():  # compact JSON: every field is on line 1 (no need to compose megabytes)
        return 1
    try:  # libyaml's composer where PyYAML has it: the pure-Python one takes ~10 s a megabyte
        return line_of(line_map(yaml.compose(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))), field)
    except (yaml.YAMLError, RecursionError, InputError):  # InputError: a key given twice
        return None


class _Constant(ValueError):
    pass


def _refuse_constant(token: str):
    raise _Constant(token)


def _line_of_token(text: str, token: str) -> int:
    import re

    m = re.search(r"(?<![\w\"])" + re.escape(token) + r"(?![\w\"])", text)
    return text.count("\n", 0, m.start()) + 1 if m else 1
