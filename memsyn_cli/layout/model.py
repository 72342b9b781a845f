"""Layers are data: a name, a GDS (layer, datatype), and polygons with holes.

A polygon's vertices live in one read-only float64 (N, 2) NumPy array per ring (µm, on the 1 nm
grid once the layout stage has snapped them), not in Python lists of tuples: a 100k-polygon mask
of 200-vertex outlines is 20 M vertices, which as pydantic lists cost about 5 µs and 130 bytes
each. Checks are vectorised per ring (shape, at least a triangle, every coordinate finite), never
per float. design.json holds the rings as lists of [x, y] pairs, as before; reading it back
gives arrays with the same float64 values, so the file round-trips exactly.
"""

from __future__ import annotations

from typing import Any, Iterable

import numpy as np
from pydantic import Field
from pydantic_core import core_schema

from memsyn_cli.spec.base import Strict


def ring(value: Any, what: str = "ring") -> np.ndarray:
    """A read-only float64 (N, 2) array with N >= 3 and every coordinate finite, or ValueError."""
    if isinstance(value, np.ndarray) and value.dtype == np.float64:
        a = value
    else:
        if isinstance(value, (str, bytes, dict)) or not isinstance(value, (list, tuple, np.ndarray)):
            raise ValueError(f"{what}: must be a list of [x, y] points")
        try:
            a = np.asarray(value)
        except (TypeError, ValueError):
            raise ValueError(f"{what}: must be a list of [x, y] points") from None
        if a.dtype.kind not in "fiu":  # strings, booleans, ragged lists: not coordinates
            raise ValueError(f"{what}: must be a list of [x, y] points (numbers)")
        a = a.astype(np.float64, copy=False)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"{what}: must be a list of [x, y] points, got shape {a.shape}")
    if a.shape[0] < 3:
        raise ValueError(f"{what}: needs at least 3 points, got {a.shape[0]}")
    if not np.isfinite(a).all():
        raise ValueError(f"{what}: every coordinate must be a finite number (not NaN or infinity)")
    if a.flags.writeable or not a.flags.c_contiguous:
        a = np.ascontiguousarray(a).view()  # a view: the caller's own array stays writeable
        a.flags.writeable = False
    return a


class PolygonData:
    """One polygon: an exterior ring, its holes, and a tag ("link:<name>", "beam:<joint>", ...).

    Immutable; rings are read-only float64 (N, 2) arrays without the closing vertex repeated."""

    __slots__ = ("exterior", "holes", "tag")

    def __init__(self, exterior: Any, holes: Iterable[Any] = (), tag: str = ""):
        if not isinstance(tag, str):
            raise ValueError("tag: must be a string")
        if isinstance(holes, (str, bytes, dict)) or not isinstance(holes, (list, tuple)):
            raise ValueError("holes: must be a list of rings")
        object.__setattr__(self, "exterior", ring(exterior, "exterior"))
        object.__setattr__(self, "holes", tuple(ring(h, f"holes.{k}") for k, h in enumerate(holes)))
        object.__setattr__(self, "tag", tag)

    def __setattr__(self, name, value):
        raise AttributeError("PolygonData is immutable")

    def __eq__(self, other) -> bool:
        if not isinstance(other, PolygonData):
            return NotImplemented
        return (self.tag == other.tag and len(self.holes) == len(other.holes)
                and np.array_equal(self.exterior, other.exterior)
                and all(np.array_equal(a, b) for a, b in zip(self.holes, other.holes)))

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self):  # pickle through the constructor (the slots are read-only)
        return (PolygonData, (self.exterior, self.holes, self.tag))

    def __repr__(self) -> str:
        return f"PolygonData({len(self.exterior)} vertices, {len(self.holes)} holes, tag={self.tag!r})"

    @property
    def rings(self) -> tuple[np.ndarray, ...]:
        return (self.exterior, *self.holes)

    @property
    def n_vertices(self) -> int:
        return sum(len(r) for r in self.rings)

    def to_dict(self) -> dict:
        return {"exterior": self.exterior.tolist(), "holes": [h.tolist() for h in self.holes], "tag": self.tag}

    @classmethod
    def _validate(cls, value: Any) -> "PolygonData":
        if isinstance(value, PolygonData):
            return value
        if not isinstance(value, dict):
            raise ValueError("a polygon must be an object with exterior, holes and tag")
        extra = set(value) - {"exterior", "holes", "tag"}
        if extra:
            raise ValueError(f"unknown polygon keys {sorted(extra)}")
        if "exterior" not in value:
            raise ValueError("exterior: missing")
        return cls(value["exterior"], value.get("holes", []), value.get("tag", ""))

    @classmethod
    def __get_pydantic_core_schema__(cls, source, handler):
        return core_schema.no_info_plain_validator_function(
            cls._validate, serialization=core_schema.plain_serializer_function_ser_schema(cls.to_dict))

    @classmethod
    def __get_pydantic_json_schema__(cls, schema, handler):
        pt = {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2}
        rng = {"type": "array", "items": pt, "minItems": 3}
        return {"type": "object", "additionalProperties": False, "required": ["exterior"],
                "properties": {"exterior": rng, "holes": {"type": "array", "items": rng}, "tag": {"type": "string"}}}


class LayerData(Strict):
    layer: int = Field(ge=0, le=65535)
    datatype: int = Field(0, ge=0, le=65535)
    polygons: list[PolygonData] = Field(default_factory=list)

    @property
    def n_vertices(self) -> int:
        return sum(p.n_vertices for p in self.polygons)

    def bounds(self) -> tuple[float, float, float, float] | None:
        """(xmin, ymin, xmax, ymax) of the exteriors, or None when the layer is empty (vectorised per ring)."""
        if not self.polygons:
            return None
        lo = np.min([p.exterior.min(0) for p in self.polygons], axis=0)
        hi = np.max([p.exterior.max(0) for p in self.polygons], axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))


class Layout(Strict):
    layers: dict[str, LayerData]
    bbox_um: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def extent(self) -> tuple[float, float, float, float] | None:
        """Bounding box of every polygon on every layer, or None for an empty layout."""
        boxes = [b for layer in self.layers.values() if (b := layer.bounds()) is not None]
        if not boxes:
            return None
        b = np.array(boxes)
        return (float(b[:, 0].min()), float(b[:, 1].min()), float(b[:, 2].max()), float(b[:, 3].max()))

    @property
    def n_polygons(self) -> int:
        return sum(len(layer.polygons) for layer in self.layers.values())
