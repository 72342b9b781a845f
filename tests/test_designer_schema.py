"""Schema and docs (issue 13): every spec field described with its unit, standard bounds only, "did you mean"
for a misspelt key, the seed paper cited by its title (never by a path a clone does not have)."""

import json
import re

import pytest

from tests.conftest import ROOT


def walk(node, path=""):
    if isinstance(node, dict):
        yield path, node
        for k, v in node.items():
            yield from walk(v, f"{path}/{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from walk(v, f"{path}/{i}")


@pytest.mark.parametrize("kind", ["design", "hinge"])
def test_every_field_described_with_standard_bounds(kind):
    from memsyn_cli.commands.schema import schema_for

    s = schema_for(kind)
    props = [(p, f, v) for p, node in walk(s) for f, v in node.get("properties", {}).items()]
    assert len(props) > 40
    missing = [f"{p}/{f}" for p, f, v in props if not v.get("description")]
    assert not missing, missing
    for p, f, v in props:
        if f.endswith("_um"):
            assert "µm" in v["description"], (p, f)
        if f.endswith("_deg"):
            assert "deg" in v["description"], (p, f)
    text = json.dumps(s)
    assert not re.search(r'"(gt|ge|lt|le)":', text)  # not JSON Schema keywords: editors ignore them


def test_bound_inside_anyof_is_standard():
    """`aspect_ratio: 0` must be invalid by the schema as it is by memsyn: the bound sits on the number branch."""
    from memsyn_cli.commands.schema import schema_for

    ar = schema_for("design")["$defs"]["ProcessSpec"]["properties"]["aspect_ratio"]
    num = next(b for b in ar["anyOf"] if b.get("type") == "number")
    assert num.get("minimum", -1) > 0 or "exclusiveMinimum" in num


def test_did_you_mean(cli, tmp_path):
    from tests.common import fourbar_spec

    spec = tmp_path / "t.yaml"
    spec.write_text(fourbar_spec("t").replace("ground_um: 1000", "grund_um: 1000"))
    code, out, err = cli("synth", spec, "-o", tmp_path / "o")
    assert code == 2 and "did you mean 'ground_um'?" in err and len(err.strip().splitlines()) == 1


def test_docs_cite_the_seed_by_title():
    files = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    for f in files:
        text = f.read_text(encoding="utf-8")
        assert "../shared" not in text and "DESIGN.md" not in text and "seed/000_" not in text, f.name
    assert "Functional Synthesis of a New Class of Micro Electro-Mechanical Systems" in (ROOT / "README.md").read_text()


def test_license_is_spdx():
    import tomllib

    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert meta["project"]["license"] == "MIT"
