"""The documented bounds on what memsyn reads and draws (README, *Limits*; docs/files.md).

Kept here, below every module that checks them, so that the layout, the exporters, the DRC and the
readers take them from one place without importing one another. Each bound is far above what a
real MEMS design needs and low enough that what it admits is judged in seconds, not minutes: past
it the input is refused with one `error:` line (exit 2) before the work starts.
"""

from __future__ import annotations

# GDSII coordinates are signed 32-bit integers of the database unit (1 nm here): ±2147483647 nm
GDS_DB_UNIT_UM = 1e-3
GDS_LIMIT_UM = (2**31 - 1) * GDS_DB_UNIT_UM

# a layout (design.json) or a mask (GDS, once its references and arrays are expanded): memsyn's own
# designs have tens to a few thousand polygons and under 100,000 vertices
MAX_POLYGONS = 50_000
MAX_TOTAL_VERTICES = 1_000_000
MAX_POLYGON_VERTICES = 100_000  # one ring as read; the mask writer splits it into 4000-vertex boundaries

# a spec's YAML values (keys, scalars and aliases; a sweep's lists included), counted by libyaml's event
# parser before PyYAML composes it (about 0.2 ms a value): a spec is a few hundred; spec.sweep.MAX_VARIANTS
# (1000) bounds a sweep's variants
MAX_SPEC_VALUES = 20_000


def size_error(polygons: int, vertices: int, biggest: int, verdict: str = "not checked") -> str | None:
    """Why a layout this large is refused (README *Limits*; `verdict`: what is not done with it), or None."""
    for what, n, cap in (("polygons", polygons, MAX_POLYGONS), ("vertices", vertices, MAX_TOTAL_VERTICES),
                         ("vertices in one polygon", biggest, MAX_POLYGON_VERTICES)):
        if n > cap:
            return f"{n} {what}, more than memsyn judges ({cap}; README, Limits): {verdict}"
    return None
