"""facerender export and import-au end to end, on the bundled rig (small densities).

The issue's "Must show": the USD passes usdchecker's validators and names its UsdSkel
blendshapes after the zippers; the glTF passes the Khronos validator and keeps
targetNames; points read back match the OBJ of the same pose to 1e-5; the animation has
one sample per frame; an OpenFace CSV becomes a script that raises the lip corners."""

import re
import subprocess
import sys

import numpy as np
import pytest

from exchange_readers import Gltf, usd_points, usd_stage
from facerender.cli import main
from facerender.exchange.validate import GltfValidatorMissing, check_gltf, check_usd
from tolerances import APPEARANCE_MIN, EXPORT_ROUNDTRIP_ATOL

DENSITY = 1500
DEMO = "data/scripts/demo.scr"


def read_obj(path, lines=None) -> dict:
    """{object name: (N, 3) positions} of an OBJ (one unnamed object: "skin"); the names
    of the objects made of line elements (strands) are added to ``lines``, a set."""
    objects, name = {}, "skin"
    for line in open(path):
        if line.startswith("o "):
            name = line.split()[1]
        elif line.startswith("v "):
            objects.setdefault(name, []).append([float(x) for x in line.split()[1:4]])
        elif line.startswith("l ") and lines is not None:
            lines.add(name)
    return {k: np.array(v) for k, v in objects.items()}


def run(*argv) -> int:
    return main([str(a) for a in argv])


@pytest.fixture(scope="module")
def rig():
    from facerender.files.rig import load_rig

    return load_rig()


@pytest.fixture(scope="module")
def demo_usd(tmp_path_factory):
    out = tmp_path_factory.mktemp("export") / "demo.usdc"
    assert run("export", "--out", out, "--script", DEMO, "--density", DENSITY, "--quiet") == 0
    return out


@pytest.fixture(scope="module")
def demo_glb_run(tmp_path_factory):
    """The demo exported to glTF once: (the file, what the command printed)."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("export") / "demo.glb"
    said = io.StringIO()
    with contextlib.redirect_stdout(said):
        assert run("export", "--out", out, "--script", DEMO, "--density", DENSITY, "--quiet", "--arkit") == 0
    return out, said.getvalue()


@pytest.fixture(scope="module")
def demo_glb(demo_glb_run):
    return demo_glb_run[0]


def demo_frames(rig) -> int:
    from facerender.files.scr import read_script
    from facerender.motion import Timeline

    return len(Timeline(read_script(DEMO, rig), rig))


class TestExportUsd:
    def test_passes_usdchecker(self, demo_usd):
        assert [f for f in check_usd(demo_usd) if f.severity == "error"] == []

    def test_blendshapes_carry_the_zipper_names(self, demo_usd, rig):
        from pxr import UsdSkel

        labels = skin_labels(rig)
        stage = usd_stage(demo_usd)  # the stage must outlive its prims
        mesh = stage.GetPrimAtPath("/Face/skin")
        assert list(UsdSkel.BindingAPI(mesh).GetBlendShapesAttr().Get()) == labels

    def test_every_part_is_a_mesh(self, demo_usd, rig):
        from facerender.face import Face

        stage = usd_stage(demo_usd)
        for part in Face(rig, DENSITY).parts:
            assert stage.GetPrimAtPath(f"/Face/{part.name}").GetTypeName() == "Mesh"

    def test_one_sample_per_frame(self, demo_usd, rig):
        from pxr import UsdGeom

        stage = usd_stage(demo_usd)
        points = UsdGeom.Mesh(stage.GetPrimAtPath("/Face/skin")).GetPointsAttr()
        assert points.GetTimeSamples() == list(range(demo_frames(rig)))

    @pytest.mark.parametrize("expr", ["1+2+12", "L12C+4B"])
    def test_points_match_the_obj_of_the_same_pose(self, tmp_path, expr):
        assert run("pose", expr, "--out", tmp_path / "p.obj", "--density", DENSITY) == 0
        assert run("export", "--expr", expr, "--out", tmp_path / "p.usda", "--density", DENSITY, "--quiet") == 0
        strands = set()
        obj = read_obj(tmp_path / "p.obj", strands)
        stage = usd_stage(tmp_path / "p.usda", "exact")
        assert {"brow_l", "lashes_upper_r"} <= strands
        for name, positions in obj.items():
            points = usd_points(stage, name)
            if name in strands:  # USD has triangles: a tube round each polyline, a ring a point
                points = points.reshape(len(positions), -1, 3).mean(axis=1)
            assert np.abs(points - positions).max() < EXPORT_ROUNDTRIP_ATOL


def skin_labels(rig) -> list:
    """The labels of the zippers that move the skin (some muscle with a mobility; the gaze
    AUs 61 and 62 turn the globes and move no skin), in the rig's order."""
    def moves(z):
        return any(getattr(m, "mobility", 1.0) != 0 for a in z.affectors if a.lmax > a.lmin for m in a.muscles)

    return [rig.zipper(k).label for k in rig.zipper_keys() if moves(rig.zipper(k))]


class TestExportGltf:
    def test_passes_the_khronos_validator(self, demo_glb):
        try:
            report = check_gltf(demo_glb)
        except GltfValidatorMissing as exc:
            pytest.skip(str(exc))
        assert report["issues"]["numErrors"] == 0, report["issues"]["messages"][:5]

    def test_keeps_target_names(self, demo_glb, rig):
        names = Gltf(demo_glb).mesh("skin").extras["targetNames"]
        for label in skin_labels(rig):
            assert [label] + [f"{label}_{c}" for c in "ABCD"] == names[names.index(label):names.index(label) + 5]
        assert "mouthSmileLeft" in names and "browInnerUp" in names  # --arkit

    def test_one_sample_per_frame(self, demo_glb, rig):
        times, weights = Gltf(demo_glb).sampler("skin")
        assert len(times) == demo_frames(rig) == len(weights)

    def test_a_level_reads_back_as_the_obj(self, tmp_path):
        # a lone zipper at an A-E level is exact through the morph targets
        assert run("pose", "L12C", "--out", tmp_path / "p.obj", "--density", DENSITY) == 0
        assert run("export", "--expr", "L12C", "--out", tmp_path / "p.gltf", "--density", DENSITY, "--quiet") == 0
        g = Gltf(tmp_path / "p.gltf")
        skin = g.mesh("skin")
        assert np.abs(g.morphed("skin", skin.weights) - read_obj(tmp_path / "p.obj")["skin"]).max() \
            < EXPORT_ROUNDTRIP_ATOL


class TestExportCommand:
    def test_bad_suffix_and_format(self, tmp_path, capsys):
        assert run("export", "--out", tmp_path / "x.obj") == 2
        assert run("export", "--out", tmp_path / "x.glb", "--format", "usd") == 2
        assert "does not match" in capsys.readouterr().err

    def test_reports_the_blend_error(self, demo_glb_run):
        assert re.search(r"max vertex error [0-9.e-]+ mask units", demo_glb_run[1])


OPENFACE_AUS = (1, 2, 4, 5, 6, 7, 9, 10, 12, 14, 15, 17, 20, 23, 25, 26, 45)


def openface_csv(path, rig, fps=30):
    """AU12_r ramps 0 -> 5 over 2 s; 0.5-0.8 s tracked with low confidence; one AU the
    rig lacks."""
    have = set(rig.au_names())
    lacking = next((n for n in OPENFACE_AUS if f"AU{n}" not in have), 99)
    t = np.arange(0, 2 * fps + 1) / fps
    low = (t >= 0.5) & (t < 0.8)
    lines = [f"frame, face_id, timestamp, confidence, success, AU12_r, AU{lacking:02d}_r, AU12_c"]
    for i, ti in enumerate(t):
        lines.append(f"{i + 1}, 0, {ti:.4f}, {0.35 if low[i] else 0.97}, 1, {2.5 * ti:.4f}, 1.5, 1")
    path.write_text("\n".join(lines) + "\n")
    return lacking, int(low.sum())


class TestImportAu:
    def test_openface_track_raises_the_lip_corners(self, tmp_path, capsys, rig):
        from facerender.face import Face
        from facerender.files.scr import read_script
        from facerender.motion import Timeline

        lacking, skipped = openface_csv(tmp_path / "of.csv", rig)
        assert run("import-au", tmp_path / "of.csv", "--out", tmp_path / "of.scr", "--fps", 24) == 0
        err = capsys.readouterr().err
        assert f"skipped {skipped} of 61 rows" in err
        assert f"not in the rig, ignored: AU{lacking}" in err
        timeline = Timeline(read_script(tmp_path / "of.scr", rig), rig)
        assert len(timeline) == 49  # 2 s at 24 fps, frames 0..48
        face = Face(rig, DENSITY)
        rest = face.shape(None)["skin"].positions.astype(float)
        corners = [int(np.argmin(np.linalg.norm(rest - [sx * 0.22, -0.11, -0.87], axis=1))) for sx in (1, -1)]
        z = np.array([face.shape(timeline.pose(k))["skin"].positions[corners, 2] for k in range(len(timeline))])
        assert np.all(np.diff(z, axis=0) >= -1e-9)  # the corners rise and never fall back
        assert np.all(z[-1] - z[0] > APPEARANCE_MIN)

    def test_render_takes_the_csv(self, tmp_path, rig):
        openface_csv(tmp_path / "of.csv", rig)
        assert run("render", tmp_path / "of.csv", "--out", tmp_path / "meshes", "--format", "obj",
                   "--frames", "0:2") == 0
        assert len(list((tmp_path / "meshes").glob("*.obj"))) == 3

    def test_bad_track_is_one_line(self, tmp_path):
        bad = tmp_path / "bad.csv"
        bad.write_text("frame, timestamp, confidence, success, AU12_r\n1, 0.0, 0.9, 1, 9\n")
        done = subprocess.run([sys.executable, "-m", "facerender", "import-au", str(bad), "--out",
                               str(tmp_path / "x.scr")], capture_output=True, text=True)
        assert done.returncode == 2
        assert done.stderr.strip().count("\n") == 0 and f"{bad}:2: AU12 intensity" in done.stderr
