"""mask.lyp: KLayout layer properties, so KLayout shows each layer's name, purpose and colour.

KLayout loads `<layout>.lyp` beside a layout (File > Load Layer Properties, or `klayout -l`).
The format is KLayout's XML layer-properties list: one <properties> element per layer with its
colours, dither pattern and `<source>layer/datatype@1</source>`.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape

from memsyn_cli.layout.layers import DEFAULT_LAYERS, LayerInfo
from memsyn_cli.layout.model import Layout

PALETTE = ("#17becf", "#bcbd22", "#e377c2", "#7f7f7f", "#8c564b", "#aec7e8")  # layers outside the default map


def style(name: str, k: int) -> LayerInfo:
    """The look of a layer: its default entry, or a palette colour for a layer the spec added."""
    return DEFAULT_LAYERS.get(name) or LayerInfo(0, 0, "user layer", PALETTE[k % len(PALETTE)], "I5")


def text(layout: Layout) -> str:
    out = ['<?xml version="1.0" encoding="utf-8"?>', "<layer-properties>"]
    for k, (name, layer) in enumerate(layout.layers.items()):
        s = style(name, k)
        out += [" <properties>",
                f"  <frame-color>{s.colour}</frame-color>",
                f"  <fill-color>{s.colour}</fill-color>",
                "  <frame-brightness>0</frame-brightness>",
                "  <fill-brightness>0</fill-brightness>",
                f"  <dither-pattern>{s.pattern}</dither-pattern>",
                "  <valid>true</valid>",
                "  <visible>true</visible>",
                "  <transparent>false</transparent>",
                "  <width>1</width>",
                "  <marked>false</marked>",
                "  <animation>0</animation>",
                f"  <name>{escape(f'{name} {layer.layer}/{layer.datatype}: {s.purpose}')}</name>",
                f"  <source>{layer.layer}/{layer.datatype}@1</source>",
                " </properties>"]
    out += [" <name/>", "</layer-properties>", ""]
    return "\n".join(out)


def write(layout: Layout, path: Path) -> None:
    path.write_text(text(layout), encoding="utf-8")
