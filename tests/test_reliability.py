"""Issue 21's defects, each reproduced (red before its fix) and then mended: stale outputs served as
good, malformed markers, workers that outlive a killed batch, crafted GDS files, hand-edited
design.json files, unbounded work. In-process (`cli` fixture) unless the test is about a process."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import time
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


@pytest.fixture(scope="module")
def first_out(tmp_path_factory, spec) -> Path:
    """OUT with t-rel synthesised once for the module (in-process); tests work on copies."""
    from typer.testing import CliRunner

    from memsyn_cli.cli import app

    out = tmp_path_factory.mktemp("first") / "out"
    r = CliRunner().invoke(app, ["synth", str(spec), "-o", str(out), "--formats", "json", "--jobs", "1"])
    assert r.exit_code == 0, r.output
    return out


@pytest.fixture
def out(tmp_path, first_out) -> Path:
    import shutil

    shutil.copytree(first_out, tmp_path / "out", symlinks=True)
    return tmp_path / "out"


def skipped(text: str) -> bool:
    return "1 skipped (unchanged" in text


# ---------------------------------------------------------------- 1. the skip checks what it serves

def test_an_intact_output_is_skipped(cli, spec, out):
    code, text = synth(cli, spec, out)
    assert code == 0 and skipped(text), text


@pytest.mark.parametrize("damage", ["delete", "truncate", "edit"])
def test_a_damaged_output_is_rerun_not_served(cli, spec, out, damage):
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


def test_the_marker_lists_every_file_with_its_size_and_digest(first_out):
    import hashlib

    marker = json.loads((first_out / "t-rel" / ".memsyn").read_text())
    on_disk = {p.name: p.read_bytes() for p in (first_out / "t-rel").iterdir() if p.name != ".memsyn"}
    assert marker["files"] == {n: {"bytes": len(b), "sha256": hashlib.sha256(b).hexdigest()} for n, b in on_disk.items()}


# ---------------------------------------------------------------- 4. a malformed marker is no record

@pytest.mark.parametrize("edit", [{"result.failed_checks": 5}, {"result.figures": [1]}, {"text": 7},
                                  {"result": "passed"}, {"files": {"design.json": {"bytes": "12", "sha256": 1}}},
                                  {"files": {"../../etc/passwd": {"bytes": 1, "sha256": "0"}}}])
def test_a_malformed_marker_field_reruns_the_spec(cli, spec, out, edit):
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


# ---------------------------------------------------------------- 2. workers die with their batch

@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc; PR_SET_PDEATHSIG is Linux's")
def test_workers_die_with_a_killed_batch_and_leave_no_lock(tmp_path, spec):
    """kill -9 of a `--jobs 2` batch while both workers are busy (each stops itself at render:
    busy for ever, as far as the batch knows): the workers end within seconds, they never held
    OUT's lock, and the lock is free for the next run."""
    import psutil

    b = tmp_path / "b.yaml"
    b.write_text(fourbar_spec("t-rel-b"))
    out = tmp_path / "out"
    env = {**os.environ, "MEMSYN_TEST_SIGNAL": "render:STOP"}
    batch = subprocess.Popen([sys.executable, "-m", "memsyn_cli", "synth", spec, b, "-o", out, "--formats", "json",
                              "--jobs", "2"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers: list = []
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and batch.poll() is None:
            workers = [w for w in psutil.Process(batch.pid).children() if _status(w) == psutil.STATUS_STOPPED]
            if len(workers) == 2:
                break
            time.sleep(0.2)
        assert len(workers) == 2, "the workers never got busy"
        real_out = os.path.realpath(out)
        held = [w.pid for w in workers if any(os.path.realpath(f"/proc/{w.pid}/fd/{fd}") == real_out
                                              for fd in os.listdir(f"/proc/{w.pid}/fd"))]
        assert not held, f"workers {held} hold a descriptor of OUT (its lock)"
        batch.kill()
        batch.wait(10)
        gone, alive = psutil.wait_procs(workers, timeout=10)
        assert not alive, f"workers {[w.pid for w in alive]} outlived the killed batch"
    finally:  # whatever happened: no process of this test left behind (orphans are no longer children)
        for w in [*workers, *psutil.Process().children(recursive=True)]:
            with contextlib.suppress(psutil.Error):
                w.kill()
    from memsyn_cli.export import files

    with files.locked(out):  # not refused: nothing of the killed run holds OUT's lock (this is another process)
        pass


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc; PR_SET_PDEATHSIG is Linux's")
def test_dask_workers_die_with_a_killed_batch(tmp_path, spec):
    """kill -9 of a `--scheduler local` batch while its Dask worker is busy (it stops itself at render: there
    Dask's own guard, a thread watching a pipe from the parent, cannot run): the worker, and every other
    process the run started (multiprocessing's resource tracker), end within seconds, and OUT's lock is free.
    One worker (`--jobs 1`): each worker of the cluster starts with the same guard (batch.dask_setup), and two
    would double the ~10 s of cold imports the test waits for on two cores."""
    pytest.importorskip("distributed")
    import psutil

    out = tmp_path / "out"
    env = {**os.environ, "MEMSYN_TEST_SIGNAL": "render:STOP"}
    batch = subprocess.Popen([sys.executable, "-m", "memsyn_cli", "synth", spec, "-o", out, "--formats", "json",
                              "--jobs", "1", "--scheduler", "local"], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    procs: list = []
    stopped = lambda: [p for p in procs if _status(p) == psutil.STATUS_STOPPED]  # noqa: E731
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and batch.poll() is None and not stopped():
            time.sleep(0.2)
            with contextlib.suppress(psutil.Error):
                procs = psutil.Process(batch.pid).children(recursive=True)
        assert len(stopped()) == 1, "the Dask worker never got busy"
        batch.kill()
        batch.wait(10)
        gone, alive = psutil.wait_procs(procs, timeout=10)
        assert not alive, f"{[(p.pid, _status(p)) for p in alive]} outlived the killed batch"
    finally:  # whatever happened: no process of this test left behind
        for p in [*procs, *psutil.Process().children(recursive=True)]:
            with contextlib.suppress(psutil.Error):
                p.kill()
    from memsyn_cli.export import files

    with files.locked(out):
        pass


def _status(p) -> str:
    import psutil

    try:
        return p.status()
    except psutil.Error:
        return ""


# ---------------------------------------------------------------- 3. a crafted GDS is bounded before flattening

def _gds(path: Path, build) -> Path:
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    build(lib, gdstk)
    lib.write_gds(str(path))
    return path


def _nested_arrays(lib, gdstk):
    """Arrays of arrays of one square: 10^12 squares in a few hundred bytes (the 358-byte case:
    gdstk's flattening segfaulted, exit 139)."""
    cell = lib.new_cell("SQ")
    cell.add(gdstk.rectangle((0, 0), (1, 1)))
    for k in range(4):
        outer = lib.new_cell(f"A{k}")
        outer.add(gdstk.Reference(cell, columns=1000, rows=1000, spacing=(2 * 2000 ** k, 2 * 2000 ** k)))
        cell = outer


def _nine_million(lib, gdstk):
    """One 3000 x 3000 array of a square: 9 M rectangles (the 266-byte case: past 120 s)."""
    sq = lib.new_cell("SQ")
    sq.add(gdstk.rectangle((0, 0), (1, 1)))
    lib.new_cell("TOP").add(gdstk.Reference(sq, columns=3000, rows=3000, spacing=(2, 2)))


@pytest.mark.parametrize("build", [_nested_arrays, _nine_million])
def test_a_gds_that_expands_past_the_limit_is_refused_before_flattening(tmp_path, build):
    """In a subprocess: the crash it reproduces would take the test runner with it."""
    gds = _gds(tmp_path / "crafted.gds", build)
    assert gds.stat().st_size < 1000
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "memsyn_cli", "drc", gds], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, (r.returncode, r.stderr[-500:])
    assert r.stderr.startswith(f"error: {gds}: expands to ") and "polygons, more than memsyn judges" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and time.monotonic() - t0 < 30


def test_the_expansion_count_is_exact(tmp_path):
    """The count on the hierarchy equals what flattening makes, on a small nested file (arrays,
    plain references, polygons at every level)."""
    import gdstk

    from memsyn_cli.layout import drc

    def build(lib, gd):
        sq = lib.new_cell("SQ")
        sq.add(gd.rectangle((0, 0), (1, 1)), gd.regular_polygon((5, 5), 1, 7))
        mid = lib.new_cell("MID")
        mid.add(gd.Reference(sq, columns=3, rows=2, spacing=(20, 20)), gd.Reference(sq, (100, 0)),
                gd.rectangle((0, 50), (4, 54)))
        lib.new_cell("TOP").add(gd.Reference(mid, columns=2, rows=1, spacing=(500, 0)), gd.Reference(sq, (0, -50)))

    lib = gdstk.read_gds(str(_gds(tmp_path / "n.gds", build)))
    flat = [p for c in lib.top_level() for p in c.get_polygons(apply_repetitions=True, include_paths=True)]
    # by hand: SQ is placed 2 x (3 x 2 + 1) + 1 = 15 times (2 polygons, 4 + 7 vertices), MID's rectangle twice
    assert drc.gds_expansion(lib) == (len(flat), sum(len(p.points) for p in flat), 7) == (32, 15 * 11 + 2 * 4, 7)


@pytest.mark.parametrize("what", ["empty", "unmapped"])
def test_a_gds_with_nothing_on_the_silicon_layers_is_not_judged_clean(cli, tmp_path, what):
    def build(lib, gd):
        cell = lib.new_cell("TOP")
        if what == "unmapped":
            cell.add(gd.rectangle((0, 0), (100, 100), layer=63))

    gds = _gds(tmp_path / "m.gds", build)
    code, out, err = cli("drc", gds)
    assert code == 2 and "nothing to judge: no polygon on the silicon layers (device 1/0, anchor 2/0" in err, (code, out, err)


# ---------------------------------------------------------------- 5, 6. a hand-edited design.json

@pytest.fixture(scope="module")
def design_json(first_out) -> Path:
    return first_out / "t-rel" / "design.json"


def _edited(design_json: Path, folder: Path, edit) -> Path:
    data = json.loads(design_json.read_text())
    edit(data["layout"]["layers"])
    folder.mkdir(exist_ok=True)
    (folder / "design.json").write_text(json.dumps(data))
    return folder / "design.json"


def _bow_tie(layers) -> str:
    """Move one vertex of a link across its outline: a self-intersection (a hand edit)."""
    poly = next(p for p in layers["device"]["polygons"] if p["tag"].startswith("link:"))
    ext = poly["exterior"]
    k = max(range(len(ext)), key=lambda i: ext[i][0])  # the rightmost vertex, pulled far left
    ext[k] = [min(x for x, _ in ext) - 50.0, ext[k][1]]
    return poly["tag"]


def test_drc_of_a_hand_moved_vertex_is_a_validity_violation(cli, design_json, tmp_path):
    """Judged, not a GEOS exception (exit 3): a DRC's work is to report a bad polygon where it is,
    with the rest of the layout judged too; refusing the file would hide both."""
    tag = {}
    path = _edited(design_json, tmp_path / "d", lambda layers: tag.setdefault("t", _bow_tie(layers)))
    code, out, err = cli("drc", path)
    assert code == 1, (code, out, err)
    assert f"validity at " in out and f"device/{tag['t']}: self-intersection" in out, out


def test_export_refuses_a_self_intersecting_polygon(cli, design_json, tmp_path):
    path = _edited(design_json, tmp_path / "e", _bow_tie)
    code, out, err = cli("export", path, "--gds", "--dxf")
    assert code == 1 and "layout-valid: invalid polygons" in err and "no mask written" in err, (code, out, err)
    assert not (path.parent / "mask.gds").exists() and not (path.parent / "mask.dxf").exists()
    code, out, err = cli("export", design_json, "--gds", "-o", tmp_path / "good")  # the untouched design exports
    assert code == 0 and (tmp_path / "good" / "mask.gds").is_file(), err


# ---------------------------------------------------------------- 7. unbounded work has a limit

def _many_rectangles(layers):
    layers["etch"]["polygons"] = [{"exterior": [[20.0 * i, 0], [20.0 * i + 10, 0], [20.0 * i + 10, 10], [20.0 * i, 10]],
                                   "holes": [], "tag": ""} for i in range(60_000)]


def _huge_polygon(layers):
    import numpy as np

    th = np.linspace(0, 2 * np.pi, 150_000, endpoint=False)
    layers["etch"]["polygons"] = [{"exterior": np.round(np.c_[1e4 * np.cos(th), 1e4 * np.sin(th)], 3).tolist(),
                                   "holes": [], "tag": ""}]


def _many_vertices(layers):
    """12 rings of 90,000 vertices (each under the one-ring limit, 1.08 M in all)."""
    import numpy as np

    th = np.linspace(0, 2 * np.pi, 90_000, endpoint=False)
    layers["etch"]["polygons"] = [{"exterior": np.round(np.c_[(1e4 + 10 * k) * np.cos(th), (1e4 + 10 * k) * np.sin(th)],
                                                        3).tolist(), "holes": [], "tag": ""} for k in range(12)]


PAST_THE_LIMITS = [(_many_rectangles, " polygons, more than"), (_huge_polygon, " 150000 vertices in one polygon, more than"),
                   (_many_vertices, " vertices, more than")]


@pytest.mark.parametrize("command", ["drc", "export"])
@pytest.mark.parametrize("edit, what", PAST_THE_LIMITS[:2])
def test_a_layout_past_the_limits_is_refused(cli, design_json, tmp_path, command, edit, what):
    from memsyn_cli import limits

    assert limits.MAX_POLYGONS < 60_000 and limits.MAX_POLYGON_VERTICES < 150_000  # the cases are past the limits
    path = _edited(design_json, tmp_path / "big", edit)
    t0 = time.monotonic()
    code, out, err = cli(command, path, *(["--gds"] if command == "export" else []))
    assert code == 2 and what in err and "more than memsyn judges" in err and err.count("\n") == 1, (code, out, err[-500:])
    assert err.startswith(f"error: {path}: layout: "), err
    assert time.monotonic() - t0 < 20 and not (path.parent / "mask.gds").exists()


@pytest.mark.parametrize("edit, what", PAST_THE_LIMITS)
def test_a_design_json_past_the_limits_is_refused_before_its_validation(design_json, tmp_path, monkeypatch, edit, what):
    """Refusing a huge design.json cost its model validation (4–6 s for these files): now the layout is
    counted on the JSON text's brackets first (memsyn_cli.json_shape) and refused in well under a second
    of this process's own time, the model never validated."""
    from memsyn_cli import design as design_module
    from memsyn_cli.errors import InputError
    from memsyn_cli.limits import MAX_TOTAL_VERTICES

    assert 12 * 90_000 > MAX_TOTAL_VERTICES
    path = _edited(design_json, tmp_path / "big", edit)

    def validated(*args, **kwargs):
        raise AssertionError("the model was validated")

    monkeypatch.setattr(design_module.Design, "model_validate_json", validated)
    t0 = time.process_time()  # this process's own time: not start-up, not the load of other processes
    with pytest.raises(InputError) as refused:
        design_module.load(path)
    assert time.process_time() - t0 < 1.0
    assert what.strip() in refused.value.message and refused.value.field == "layout" and refused.value.file == str(path)


def test_the_bracket_count_is_the_layouts_size(design_json, tmp_path):
    """The counts on the text (memsyn_cli.json_shape) equal the loaded layout's (drc.layers_size), on a
    design.json made awkward: brackets, escaped quotes and the word layout in strings, a `layout` key in
    the spec below the top level, keys in another order; an escaped top-level key is counted by parsing."""
    from memsyn_cli import json_shape
    from memsyn_cli.design import load
    from memsyn_cli.layout import drc

    data = json.loads(design_json.read_text())
    polys = data["layout"]["layers"]["device"]["polygons"]
    polys[0]["tag"] = 'link:[{"layout": [[1, 2]]}\\'
    polys[1]["tag"] = "layout"
    polys[2] = {"tag": polys[2]["tag"], "holes": polys[2]["holes"], "exterior": polys[2]["exterior"]}
    data["name"] = 'a "quoted" [name]'
    data = {"layout": data.pop("layout"), **data}  # the layout first, the spec's own `layout` after it
    path = tmp_path / "design.json"
    path.write_text(json.dumps(data, indent=2))
    expected = drc.layers_size(drc.layers_of_layout(load(path).layout))
    raw = path.read_bytes()
    assert json_shape.layout_size(raw) == expected == json_shape._parsed(raw)
    escaped = raw.replace(b'\n  "layout": {', b'\n  "\\u006cayout": {', 1)
    assert escaped != raw and json_shape.layout_size(escaped) == expected
    assert json_shape.layout_size(raw.replace(b'"layout": {', b'"layout": null, "x": {', 1)) is None


# ---------------------------------------------------------------- 7, the small ones

def test_sigterm_at_start_up_prints_the_interrupted_line(spec, tmp_path):
    """A SIGTERM before the CLI is loaded (it killed the process silently: no line, exit -15)."""
    env = {**os.environ, "MEMSYN_TEST_SIGNAL": "start:TERM"}
    r = subprocess.run([sys.executable, "-m", "memsyn_cli", "synth", spec, "-o", tmp_path / "out"], env=env,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 143 and r.stderr.strip().startswith("error: interrupted"), (r.returncode, r.stderr)
    assert not (tmp_path / "out").exists()


def test_a_huge_sweep_list_is_refused_fast(cli, tmp_path):
    from memsyn_cli.limits import MAX_SPEC_VALUES

    values = ", ".join(str(3 + k % 1000 * 1e-3) for k in range(120_000))  # 850 kB: under the 1 MB cap
    p = tmp_path / "zip.yaml"
    p.write_text(fourbar_spec("t-zip") + f"sweep:\n  zip:\n    hinges.width_um: [{values}]\n")
    t0 = time.monotonic()
    code, out, err = cli("synth", p, "-o", tmp_path / "out", "--formats", "json")
    assert code == 2 and f"error: {p}:12: more than {MAX_SPEC_VALUES} values" in err, err
    assert time.monotonic() - t0 < 10


def test_a_zip_past_the_variants_says_zip(cli, tmp_path):
    from memsyn_cli.spec.sweep import MAX_VARIANTS

    p = tmp_path / "zip.yaml"
    p.write_text(fourbar_spec("t-zip") + "sweep:\n  zip:\n    hinges.width_um: [" + ", ".join(["4"] * (MAX_VARIANTS + 1)) + "]\n")
    code, out, err = cli("synth", p, "-o", tmp_path / "out", "--formats", "json")
    assert code == 2 and f"sweep.zip: {MAX_VARIANTS + 1} variants; at most {MAX_VARIANTS}" in err, err


def test_no_placeholder_where_the_file_belongs(cli, tmp_path):
    (tmp_path / "empty").mkdir()
    code, out, err = cli("synth", tmp_path / "empty", "-o", tmp_path / "out")
    assert code == 2 and err.strip() == f"error: no spec files (*.yaml, *.yml) in {tmp_path / 'empty'}", err
    from memsyn_cli.errors import InputError

    assert str(InputError("m", "a.b")) == "a.b: m" and str(InputError("m", "", "f.yaml", 3)) == "f.yaml:3: m"


def test_a_binary_name_is_refused(cli, tmp_path):
    p = tmp_path / "bin.yaml"
    p.write_text(fourbar_spec("t-bin").replace("name: t-bin", "name: !!binary dC1iaW4="))
    code, out, err = cli("synth", p, "-o", tmp_path / "out", "--formats", "json")
    assert code == 2 and f"error: {p}:1: binary values are not spec values" in err, err


def test_a_spec_link_to_a_device_or_to_nothing_is_named(cli, tmp_path, spec):
    d = tmp_path / "specs"
    d.mkdir()
    (d / "dangling.yaml").symlink_to(tmp_path / "nowhere.yaml")
    if Path("/dev/zero").exists():
        (d / "zero.yaml").symlink_to("/dev/zero")
    (d / "good.yaml").symlink_to(spec)
    code, out, err = cli("synth", d, "-o", tmp_path / "out", "--formats", "json", "--jobs", "1")
    assert code == 2 and f"error: {d / 'dangling.yaml'}: cannot read the spec: a symbolic link to nothing" in err, err
    assert not Path("/dev/zero").exists() or f"error: {d / 'zero.yaml'}: cannot read the spec: not a regular file" in err
    assert "1 passed" in out


def test_an_unwritable_out_is_refused_before_the_synthesis(cli, spec, tmp_path, monkeypatch):
    """A full disk (ENOSPC on the probe) is noticed before any design is synthesised."""
    import errno
    import tempfile

    from memsyn_cli import pipeline

    def full(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp_path / "out"))

    def never(*a, **k):
        raise AssertionError("synthesised before the output folder was checked")

    monkeypatch.setattr(tempfile, "mkstemp", full)
    monkeypatch.setattr(pipeline, "run", never)
    code, out, err = cli("synth", spec, "-o", tmp_path / "out", "--formats", "json", "--jobs", "1")
    assert code == 2 and "cannot write: No space left on device" in err, (code, out, err)
