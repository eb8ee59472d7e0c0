"""`facerender pose ... --out FILE.obj|.ply` and `facerender mask`."""

import json

import numpy as np
import pytest

from facerender.cli import main
from facerender.files.spl import read_spl
from facerender.paths import default_mask


def _read_obj(path):
    """Counts of each element, the faces' vertex indices, and how many vertices the
    line elements (strands: brows, lashes) use."""
    counts = {"v": 0, "vt": 0, "vn": 0, "f": 0, "l": 0}
    faces, strand_vertices = [], 0
    for line in path.read_text().splitlines():
        tag = line.split(" ", 1)[0]
        if tag in counts:
            counts[tag] += 1
        if tag == "f":
            faces.append([int(c.split("/")[0]) for c in line.split()[1:]])
        if tag == "l":
            strand_vertices += len(line.split()) - 1
    return counts, np.array(faces), strand_vertices


def test_pose_neutral_obj_default_density(tmp_path, capsys):
    out = tmp_path / "neutral.obj"
    assert main(["pose", "neutral", "--out", str(out)]) == 0
    counts, faces, strands = _read_obj(out)
    # triangle parts carry uv and normals; the strands (brows, lashes) are bare polylines
    assert counts["v"] - strands == counts["vt"] == counts["vn"] >= 40_000
    assert counts["f"] > 80_000 and counts["l"] > 0
    assert faces.min() == 1 and faces.max() <= counts["v"]


def test_pose_obj_has_one_object_a_part(tmp_path):
    """Every part of the face as its own object, the skin's vertices exactly the shape's."""
    from facerender.face import Face
    from facerender.files.rig import load_rig

    out = tmp_path / "smile.obj"
    assert main(["pose", "12", "--out", str(out), "--density", "2000"]) == 0
    face = Face(load_rig(), density=2000)
    shape = face.shape("12")
    objects, current = {}, None
    for line in out.read_text().splitlines():
        tag, _, rest = line.partition(" ")
        if tag == "o":
            current = objects.setdefault(rest, {"v": [], "f": [], "usemtl": None})
        elif tag == "usemtl":
            current["usemtl"] = rest
        elif tag in ("v", "f", "l"):
            current.setdefault(tag, []).append(rest)
    assert list(objects) == [p.name for p in face.parts]
    assert {n: o["usemtl"] for n, o in objects.items()} == {p.name: p.material for p in face.parts}
    skin = np.array([[float(x) for x in v.split()] for v in objects["skin"]["v"]])
    np.testing.assert_allclose(skin, shape["skin"].positions, atol=1e-6)
    first = 1
    for name, o in objects.items():  # each object's faces (or lines) use its own vertices (1-based, running on)
        elements = o["f"] or o.get("l", [])
        idx = np.concatenate([[int(c.split("/")[0]) for c in f.split()] for f in elements])
        assert idx.min() == first and idx.max() == first + len(o["v"]) - 1, name
        first += len(o["v"])


def test_pose_ply_density_and_control_points(tmp_path):
    out, cp = tmp_path / "smile.ply", tmp_path / "cp.json"
    assert main(["pose", "12", "--out", str(out), "--density", "3000", "--control-points", str(cp)]) == 0
    head = out.read_bytes().split(b"end_header\n")[0].decode()
    n = int(head.split("element vertex ")[1].split()[0])
    assert 2000 < n < 4000 and "property float nx" in head and "property float u" in head
    doc = json.loads(cp.read_text())
    assert doc["rows"] == 12 and doc["cols"] == 16 and len(doc["points"]) == 192
    rest = read_spl(default_mask()).control_points.reshape(-1, 3)
    moved = np.linalg.norm(np.array(doc["points"]) - rest, axis=1)
    assert moved.max() > 0.05  # AU12 moved the lip corners


@pytest.mark.parametrize(
    "argv, message",
    [
        (["pose", "neutral", "--out", "x.stl"], "--out must end in .obj, .ply, .exr or .png"),
        (["pose", "neutral", "--out", "x.obj", "--density", "3"], "--density must be a whole number of vertices in [64, 4000000]"),
        (["mask", "--out", "x.spl", "--nose-length", "5"], "--nose-length must be in [0.8, 1.25]"),
        (["mask", "--out", "x.txt"], "--out must name a .spl file"),
    ],
)
def test_bad_options_exit_2(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_mask_writes_a_valid_facial_type(tmp_path, capsys):
    out = tmp_path / "type.spl"
    assert main(["mask", "--out", str(out), "--eye-separation", "1.15", "--face-width", "0.9", "--name", "narrow"]) == 0
    p = read_spl(out)
    assert p.name == "narrow"
    assert main(["validate", str(out)]) == 0
