"""Stimulus designs without rendering: factors crossed into cells, FACS strings, rows, errors."""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

from facerender.errors import InputError
from facerender.files.rig import load_rig
from facerender.muscles import parse_facs
from facerender.render.views import turn, turned_scene
from facerender.stimuli.catalog import cell_files, cell_row, columns, is_complete, write_sidecar
from facerender.stimuli.design import check_design, read_design


@pytest.fixture(scope="module")
def rig():
    return load_rig()


def design(tmp_path, body, name="d.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(body))
    return p


class TestCrossing:
    def test_every_cell_once_in_factor_order(self, tmp_path, rig):
        d = read_design(design(tmp_path, """
            res = 32
            [factors]
            aus = [1, 2, 4]
            intensities = ["C", "E"]
            sides = ["L", "R"]
            views = ["front", "left"]
            """))
        assert len(d.cells) == 3 * 2 * 2 * 2
        assert len({c.name for c in d.cells}) == 24
        first = d.cells[0]
        assert (first.name, first.facs) == ("au1_C_L_front_facs_default", "L1C")
        assert [c.view.label for c in d.cells[:2]] == ["front", "left"]       # views vary fastest here
        assert {c.facs for c in d.cells if c.expression == "au4" and c.intensity == "E"} == {"L4E", "R4E"}
        poses = check_design(d, rig)
        pose = poses["au2_C_R_left_facs_default"]
        assert pose[("AU2", 1)] == pytest.approx(0.55 * rig.zipmax(("AU2", 1)))
        assert pose[("AU2", 0)] == 0.0 and sum(v > 0 for v in pose.values()) == 1

    def test_expressions_keep_their_own_letters_and_sides(self, tmp_path):
        d = read_design(design(tmp_path, """
            [factors]
            facs = ["1+2B", "R12", "neutral"]
            emotions = ["surprise"]
            intensities = ["C", "D"]
            sides = ["both", "L"]
            """))
        facs = {(c.expression, c.intensity, c.side): c.facs for c in d.cells}
        assert facs[("1+2B", "C", "both")] == "1C+2B"
        assert facs[("1+2B", "D", "L")] == "L1D+L2B"
        assert facs[("R12", "C", "R")] == "R12C"                 # its own side wins, kept once
        assert not any(k[0] == "R12" and k[2] != "R" for k in facs)
        assert facs[("surprise", "D", "both")] == "1D+2D+5B+26D"
        neutral = [c for c in d.cells if c.facs == "neutral"]
        assert len(neutral) == 1 and neutral[0].name == "neutral_front_facs_default"

    def test_identities_views_scenes_kinds(self, tmp_path):
        d = read_design(design(tmp_path, """
            [factors]
            aus = [12]
            views = [-20, "right"]
            scenes = ["facs", "studio"]
            identities = ["default", "long"]
            kinds = ["still", "clip"]
            [identity.long]
            nose_length = 1.2
            [clip]
            fps = 12
            onset = 0.25
            """))
        assert len(d.cells) == 2 * 2 * 2 * 2
        long = next(c for c in d.cells if c.identity.name == "long")
        assert long.identity.factors() == {"nose_length": 1.2}
        assert {c.view.label: c.view.yaw for c in d.cells} == {"yaw-20": -20.0, "right": -30.0}
        clip = next(c for c in d.cells if c.kind == "clip")
        assert clip.name.endswith("_clip") and cell_files(clip).shown == f"{clip.name}.mp4"
        assert d.clip.fps == 12 and d.clip.phases.onset == 0.25 and d.clip.phases.apex == 1.0


class TestBadDesigns:
    @pytest.mark.parametrize("body, line, what", [
        ("[factors]\naus = [1]\nintensities = ['F']\n", 3, "intensities: expected letters A-E"),
        ("[factors]\naus = [1]\nsides = ['left']\n", 3, "sides: expected L, R or both"),
        ("[factors]\nemotions = ['glee']\n", 2, "unknown emotion 'glee'"),
        ("[factors]\naus = [1]\nviews = [120]\n", 3, "yaw must be in [-90, 90]"),
        ("[factors]\naus = [1]\nidentities = ['x']\n", 3, "no [identity.x] table"),
        ("[factors]\naus = [1]\n[identity.x]\nnose_length = 3\n", 4, "nose_length: expected a number in [0.8, 1.25]"),
        ("spp = 0\n[factors]\naus = [1]\n", 1, "spp: expected an integer in [1, 65536]"),
        ("[factors]\nfacs = ['1++2']\n", 2, "expected [L|R]<AU number>[A-E]"),
        ("[factors]\nintensities = ['A']\n", 1, "expected aus, facs and/or emotions"),
    ])
    def test_one_line_with_the_place(self, tmp_path, body, line, what):
        p = tmp_path / "bad.toml"
        p.write_text(body)
        with pytest.raises(InputError) as err:
            read_design(p)
        assert err.value.path == p and err.value.line == line, err.value
        assert what in err.value.message

    def test_an_au_the_rig_lacks_names_the_factor_line(self, tmp_path, rig):
        from facerender.muscles import Rig

        p = design(tmp_path, "[factors]\naus = [1]\nemotions = ['sadness']\n")
        without_15 = Rig(rig.mask, [au for au in rig.action_units if au.name != "AU15"])
        with pytest.raises(InputError) as err:
            check_design(read_design(p), without_15)
        assert err.value.line == 3 and "unknown AU 15" in err.value.message and "AU12" in err.value.message


class TestCatalog:
    def test_row_has_every_column_and_the_au_letters(self, tmp_path, rig):
        d = read_design(design(tmp_path, "[factors]\nfacs = ['1C+L12']\n"))
        cell = d.cells[0]
        pose = parse_facs(cell.facs, rig)
        row = cell_row(cell, pose, rig, seed=3, settings_hash="abc")
        assert list(row) == columns(rig)
        assert (row["AU1"], row["AU2"], row["AU4"], row["AU12"]) == ("C", "", "", "E")
        assert row["facs"] == "1C+L12" and row["file"] == f"{cell.name}.png" and row["seed"] == 3

    def test_complete_means_sidecar_hash_and_files(self, tmp_path, rig):
        d = read_design(design(tmp_path, "[factors]\naus = [2]\n"))
        cell, out = d.cells[0], tmp_path / "out"
        out.mkdir()
        row = cell_row(cell, parse_facs(cell.facs, rig), rig, 0, "h1")
        assert not is_complete(out, cell, "h1")
        for p in cell_files(cell).paths(out):
            p.write_bytes(b"x")
        write_sidecar(out, cell, row, {"spp": 4})
        assert is_complete(out, cell, "h1") and not is_complete(out, cell, "h2")
        assert json.loads((out / cell_files(cell).sidecar).read_text())["spp"] == 4
        (out / cell_files(cell).shown).unlink()
        assert not is_complete(out, cell, "h1")


class TestViews:
    def test_a_view_turns_camera_lights_and_backdrop_together(self):
        from facerender.render.scene import fit_camera, load_scene

        spec = load_scene("facs")
        bounds = np.array([[-0.5, -0.3, -1.0], [0.5, 0.3, 0.3]])
        front = fit_camera(turned_scene(spec, 0.0), bounds)
        left = fit_camera(turned_scene(spec, 30.0), bounds)
        assert turned_scene(spec, 0.0) is spec
        assert front.origin[0] == pytest.approx(0.0, abs=1e-12) and left.origin[0] > 0.1   # the face's left
        d0 = np.subtract(front.target, front.origin)
        d1 = np.subtract(left.target, left.origin)
        cos = d0 @ d1 / np.linalg.norm(d0) / np.linalg.norm(d1)
        assert np.degrees(np.arccos(cos)) == pytest.approx(30.0, abs=1e-9)
        for a, b in zip(spec.data["light"], turned_scene(spec, 30.0).data["light"]):  # same angle to the camera
            np.testing.assert_allclose(turn(a["position"], 30.0), b["position"], atol=1e-12)
        assert spec.data["camera"]["direction"] == [0.0, 1.0, 0.0]                   # the original is untouched
        for yaw in (30.0, 90.0):  # the backdrop faces the turned camera as it faced the front one
            b = turned_scene(spec, yaw).data["backdrop"]
            np.testing.assert_allclose(b["normal"], turn([0.0, -1.0, 0.0], yaw), atol=1e-12)
            np.testing.assert_allclose(b["position"], turn(spec.data["backdrop"]["position"], yaw), atol=1e-12)
        assert "normal" not in spec.data["backdrop"]
        np.testing.assert_allclose(turn(turn([0.3, 1.0, 0.2], 30), -30), [0.3, 1.0, 0.2], atol=1e-15)
