from __future__ import annotations

from typing import Literal

from pydantic import Field, StrictBool, StrictInt

from memsyn_cli.spec.base import Strict


class TypeSynthesisSpec(Strict):
    """Number and type synthesis (seed §3, step 1): every planar chain of a mobility and size.

    The spec's `mechanism` is carried along; any kind is accepted (docs/type-synthesis.md).
    """

    method: Literal["type-synthesis"]  # number and type synthesis: the atlas of planar chains
    dof: StrictInt = Field(ge=1, le=6)  # mobility F of the chains (Grübler-Kutzbach)
    links: StrictInt = Field(ge=4, le=12)  # links n, ground included; 3(n-1) - F must be even (14 takes minutes)
    include_fractionated: StrictBool = False  # also list chains that fall apart at one link (F >= 2 only)
