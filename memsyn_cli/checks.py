"""A design check is data, never a print; failed checks decide the exit code (1)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Check(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    passed: bool
    detail: str = ""
    location: str | None = None  # a joint, link or layer name, or a place on the mask "(x, y) µm", if about one


def check(name: str, passed: bool, detail: str = "", location: str | None = None) -> Check:
    return Check(name=name, passed=bool(passed), detail=detail, location=location)
