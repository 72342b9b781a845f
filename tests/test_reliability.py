"""Issue 21's defects, each reproduced (red before its fix) and then mended: stale outputs served as
good, malformed markers, workers that outlive a killed batch, crafted GDS files, hand-edited
design.json files, unbounded work. In-process (`cli` fixture) unless the test is about a process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.common import fourbar_spec


@pytest.fixture(scope="module")
def spec(tmp_path_factory) -> Path:
    p = tmp_path_factory.mktemp("specs") / "t-rel.yaml"
    p.write_text(fourbar_spec("t-rel"))
    return p


def synth(cli, spec: Path, out: Path, *more):
    code, stdout, stderr = cli("synth", spec, "-o", out, "--formats", "json", "--jobs", "1", *more)
    return code, stdout + stderr


def skipped(text: str) -> bool:
    return "1 skipped (unchanged" in text


# ---------------------------------------------------------------- 1. the skip checks what it serves

@pytest.mark.parametrize("damage", ["delete", "truncate", "edit"])
def test_a_damaged_output_is_rerun_not_served(cli, spec, tmp_path, damage):
    out = tmp_path / "out"
    assert synth(cli, spec, out)[0] == 0
    code, text = synth(cli, spec, out)
    assert code == 0 and skipped(text), text  # intact: skipped, as before
    design = out / "t-rel" / "design.json"
    good = design.read_bytes()
    if damage == "delete":
        design.unlink()
    elif damage == "truncate":
        design.write_bytes(good[: len(good) // 2])
    else:  # same size, one byte changed
        design.write_bytes(good[:-2] + (b"x" if good[-2:-1] != b"x" else b"y") + good[-1:])
    code, text = synth(cli, spec, out)
    assert code == 0 and not skipped(text) and "0 skipped" in text, text
    assert design.read_bytes() == good  # written again, whole


def test_the_marker_lists_every_file_with_its_size_and_digest(cli, spec, tmp_path):
    import hashlib

    out = tmp_path / "out"
    assert synth(cli, spec, out)[0] == 0
    marker = json.loads((out / "t-rel" / ".memsyn").read_text())
    on_disk = {p.name: p.read_bytes() for p in (out / "t-rel").iterdir() if p.name != ".memsyn"}
    assert marker["files"] == {n: {"bytes": len(b), "sha256": hashlib.sha256(b).hexdigest()} for n, b in on_disk.items()}


# ---------------------------------------------------------------- 4. a malformed marker is no record

@pytest.mark.parametrize("edit", [{"result.failed_checks": 5}, {"result.figures": [1]}, {"text": 7},
                                  {"result": "passed"}, {"files": {"design.json": {"bytes": "12", "sha256": 1}}},
                                  {"files": {"../../etc/passwd": {"bytes": 1, "sha256": "0"}}}])
def test_a_malformed_marker_field_reruns_the_spec(cli, spec, tmp_path, edit):
    out = tmp_path / "out"
    assert synth(cli, spec, out)[0] == 0
    m = out / "t-rel" / ".memsyn"
    data = json.loads(m.read_text())
    for path, value in edit.items():
        node, *keys = path.split(".")
        if keys:
            data[node][keys[0]] = value
        else:
            data[node] = value
    m.write_text(json.dumps(data))
    code, text = synth(cli, spec, out)
    assert code == 0 and "0 skipped" in text and "internal error" not in text, text
    assert json.loads(m.read_text())["result"]["failed_checks"] == []  # the rerun wrote a good marker
