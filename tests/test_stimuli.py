"""Stimulus sets rendered: 3 AUs x 2 intensities x 2 sides x 2 views, the CSV, reruns, a clip."""

from __future__ import annotations

import csv
import json
import textwrap

import numpy as np
import pytest
from PIL import Image

from facerender.cli import main
from facerender.files.rig import load_rig
from facerender.render.exr import read_exr
from facerender.stimuli.run import render_design

pytestmark = pytest.mark.slow

DESIGN = """
    res = 32
    spp = 2
    density = 3000
    [factors]
    aus = [1, 2, 12]
    intensities = ["C", "E"]
    sides = ["L", "R"]
    views = ["front", "left"]
    """
#: The catalog's columns: one per AU of the rig, in its order (docs/stimuli.md).
AU_COLUMNS = load_rig().au_names()
COLUMNS = ["file", "exr", "sidecar", "kind", "expression", "facs", *AU_COLUMNS, "side", "intensity",
           "view", "yaw", "scene", "identity", "seed", "settings_hash", "frames"]


@pytest.fixture(scope="module")
def stimulus_set(tmp_path_factory):
    d = tmp_path_factory.mktemp("stimuli")
    design = d / "design.toml"
    design.write_text(textwrap.dedent(DESIGN))
    out = d / "out"
    assert main(["stimuli", str(design), "--out", str(out), "--quiet"]) == 0
    return design, out


def rows(out):
    with open(out / "stimuli.csv", newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, list(reader)


def test_every_cell_once_with_its_row(stimulus_set):
    design, out = stimulus_set
    cols, table = rows(out)
    assert cols == COLUMNS
    assert len(table) == 24 and len({r["file"] for r in table}) == 24
    assert len(list(out.glob("*.png"))) == 24 and len(list(out.glob("*.exr"))) == 24
    assert len(list(out.glob("*.json"))) == 24
    combos = {(r["expression"], r["intensity"], r["side"], r["view"]) for r in table}
    assert combos == {(f"au{n}", i, s, v) for n in (1, 2, 12) for i in "CE" for s in "LR" for v in ("front", "left")}
    for r in table:
        number = r["expression"][2:]
        assert r["facs"] == f"{r['side']}{number}{'' if r['intensity'] == 'E' else r['intensity']}"
        assert r[f"AU{number}"] == r["intensity"]
        assert all(r[a] == "" for a in AU_COLUMNS if a != f"AU{number}")
        assert r["yaw"] == ("0.0" if r["view"] == "front" else "30.0") and r["scene"] == "facs"
        assert (r["identity"], r["seed"], r["kind"], r["frames"]) == ("default", "0", "still", "1")
        assert Image.open(out / r["file"]).size == (32, 32)
        rgba, header, _ = read_exr(out / r["exr"])
        assert rgba.shape == (32, 32, 4) and np.isfinite(rgba).all()
        assert header["settingsHash"] == r["settings_hash"] and header["stimulus"] == r["file"][:-4]
        side = json.loads((out / r["sidecar"]).read_text())
        assert {k: str(v) for k, v in side.items() if k in COLUMNS} == r
        zipper = f"AU{number}.{0 if r['side'] == 'L' else 1}"
        assert side["pose"][zipper] > 0 and sum(v > 0 for v in side["pose"].values()) == 1
    # the views differ, the sides mirror: a left and a right smile are not the same image
    a = read_exr(out / "au12_E_L_front_facs_default.exr")[0]
    assert not np.array_equal(a, read_exr(out / "au12_E_R_front_facs_default.exr")[0])
    assert not np.array_equal(a, read_exr(out / "au12_E_L_left_facs_default.exr")[0])


def test_a_rerun_renders_exactly_what_is_missing(stimulus_set, dask_cluster):
    design, out = stimulus_set
    _, table = rows(out)
    before = {p.name: p.read_bytes() for p in out.glob("*.exr")}
    stamps = {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}
    gone = [table[0]["file"], table[3]["exr"], table[7]["sidecar"], table[12]["file"], table[20]["exr"]]
    for name in gone:
        (out / name).unlink()
    # on a Dask cluster this time (dask scheduler + two dask workers): the same bits as the
    # first, local run
    result = render_design(design, out, scheduler=dask_cluster.address, progress=False)
    assert len(result.rendered) == 5 and result.images == 5
    assert sorted(result.rendered) == sorted(name.rsplit(".", 1)[0] for name in gone)
    assert all((out / name).exists() for name in gone)
    assert {p.name: p.read_bytes() for p in out.glob("*.exr")} == before
    untouched = [n for n in stamps if n.rsplit(".", 1)[0] not in result.rendered and n != "stimuli.csv"]
    assert untouched and all((out / n).stat().st_mtime_ns == stamps[n] for n in untouched)
    again = render_design(design, out, progress=False)
    assert again.rendered == [] and len(again.skipped) == 24 and rows(out)[1] == table


def test_a_clip_cell(tmp_path):
    design = tmp_path / "clip.toml"
    design.write_text(textwrap.dedent("""
        res = 32
        spp = 1
        density = 3000
        [factors]
        facs = ["1+2"]
        kinds = ["clip"]
        [clip]
        fps = 8
        onset = 0.25
        apex = 0.25
        offset = 0.25
        lead = 0.125
        tail = 0.125
        """))
    out = tmp_path / "out"
    result = render_design(design, out, progress=False)
    (row,) = rows(out)[1]
    n = round(1.0 * 8) + 1  # 1 s at 8 fps, frame 0 included
    assert row["kind"] == "clip" and row["file"].endswith(".mp4") and int(row["frames"]) == n == result.images
    assert (out / row["file"]).stat().st_size > 0
    frames = sorted((out / row["exr"]).glob("frame_*.exr"))
    assert len(frames) == n
    lengths = [read_exr(p)[1]["zipper.AU1.0"] for p in frames]
    assert lengths[0] == 0.0 and lengths[-1] == 0.0 and max(lengths) == pytest.approx(0.2)   # rest, apex, rest
    assert lengths[3] == lengths[5] == max(lengths)  # onset 0.125..0.375 s: frames 1-3; apex to frame 5
