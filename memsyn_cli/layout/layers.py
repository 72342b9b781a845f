"""The default layer map: names, GDS numbers, purposes, KLayout colours, and the mask polarity.

Pure data (no NumPy), so the spec models can use it without slowing `memsyn --help`.

Polarity: the printing layer is ``etch``, drawn **dark field** — what is drawn is clear on the
mask and is etched through the device layer (positive resist); everything not drawn stays
silicon. The ``device`` and ``anchor`` layers are the complement inside the die, given for
review, DRC and KLayout's own checks; a mask shop prints ``etch`` only.
"""

from __future__ import annotations

from typing import NamedTuple


class LayerInfo(NamedTuple):
    layer: int
    datatype: int
    purpose: str
    colour: str  # KLayout frame/fill colour
    pattern: str = "I1"  # KLayout dither pattern: I0 none (outline), I1 solid, I5 hatched ...


DEFAULT_LAYERS: dict[str, LayerInfo] = {
    "device": LayerInfo(1, 0, "silicon that stays: rigid links, hinge beams and the anchored frame", "#8a94a6", "I1"),
    "anchor": LayerInfo(2, 0, "silicon fixed to the substrate (the ground link); a subset of device", "#4e5969", "I5"),
    "etch": LayerInfo(3, 0, "PRINTING LAYER, dark field: what the etch removes — the trench band around every "
                      "device/anchor polygon and the release holes", "#d62728", "I9"),
    "release": LayerInfo(4, 0, "release holes through released bodies (also on etch)", "#ff7f0e", "I1"),
    "marker": LayerInfo(10, 0, "markers of the path points (documentation, not printed)", "#2ca02c", "I0"),
    "drc": LayerInfo(11, 0, "DRC violation markers (documentation, not printed)", "#ff00ff", "I0"),
    "die": LayerInfo(20, 0, "die outline (documentation and dicing, not printed)", "#1f77b4", "I0"),
    "actuator": LayerInfo(30, 0, "the actuator's silicon (rotor and stators, also on device; stators on anchor): "
                          "for review, not printed separately", "#17becf", "I5"),
    "pad": LayerInfo(31, 0, "bond pads, one per net (rotor, each stator): the metal mask, printed on its own",
                     "#bcbd22", "I1"),
    "text": LayerInfo(21, 0, "design name and memsyn version as polygon text (also on etch, so it prints)",
                      "#9467bd", "I1"),
}

REQUIRED_LAYERS = ("device", "anchor", "marker")
PRINTING_LAYER = "etch"
POLARITY = ("dark field: polygons on the etch layer are clear on the mask and are etched through the device "
            "layer (positive resist); everything else is silicon that stays")


def info(name: str) -> LayerInfo | None:
    return DEFAULT_LAYERS.get(name)
