"""Mechanism kinds: the declared topology of the PRB linkage."""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field, StrictInt

from memsyn_cli.spec.base import Positive, Strict


class FourbarMechanism(Strict):
    kind: Literal["fourbar"]  # a four-bar: crank pivot D at the origin, rocker pivot M at (ground_um, 0)
    ground_um: Positive | None = None  # frame length; some methods give it elsewhere


class PlatformMechanism(Strict):
    """Seed Fig. 3: frame link 2p, two symmetric legs a-b, platform 2c, tip M at height h."""

    kind: Literal["parallel-platform-3dof"]  # the seed's 3-DOF micro-platform (Fig. 3)
    p_um: Positive  # half the frame length: frame pivots at (-p, 0) and (p, 0)
    h_um: Positive  # height of the platform tip M above the frame


class ChainMechanism(Strict):
    """A chain from the type-synthesis atlas, by name (watt, stephenson, ...) or by id."""

    kind: Literal["chain"]  # a chain of the type-synthesis atlas
    chain: str  # its name (watt, stephenson, ...) or atlas id (e.g. 8L1F-3)
    ground: StrictInt | None = None  # link index of the chain to fix; default: the first distinct choice
    ground_um: Positive | None = None  # frame length, for methods that need it when the chain is the four-bar


Mechanism = Annotated[Union[FourbarMechanism, PlatformMechanism, ChainMechanism], Field(discriminator="kind")]
