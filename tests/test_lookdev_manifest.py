"""The regression manifest: reading, defaults, golden paths, and clear errors."""

from pathlib import Path

import pytest

from facerender.errors import InputError
from facerender.lookdev.manifest import DEFAULTS, golden_path, read_manifest


def write(tmp_path, text, name="m.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


class TestReadManifest:
    def test_defaults_and_overrides(self, tmp_path):
        (tmp_path / "a.scr").write_text("x")
        p = write(tmp_path, """
[defaults]
spp = 4
res = 32

[[case]]
name = "neutral"
expr = "neutral"

[[case]]
name = "f3"
script = "a.scr"
frame = 3
res = [40, 20]
flip_max = 0.5
""")
        m = read_manifest(p)
        a, b = m.cases
        assert (a.name, a.expr, a.spp, a.res, a.seed, a.scene) == ("neutral", "neutral", 4, (32, 32), DEFAULTS["seed"], "facs")
        assert (b.script, b.frame, b.res, b.flip_max, b.delta_e_max) == ((tmp_path / "a.scr").resolve(), 3, (40, 20), 0.5, DEFAULTS["delta_e_max"])
        assert m.golden(a, "scalar_rgb") == tmp_path / "goldens" / "scalar_rgb" / "neutral.exr"
        assert a.line == 6 and b.line == 10
        assert a.what == "expr neutral" and b.what == "a.scr frame 3"

    def test_goldens_folder(self, tmp_path):
        p = write(tmp_path, 'goldens = "refs"\n[[case]]\nname = "a"\nexpr = "1"\n')
        assert read_manifest(p).goldens == tmp_path / "refs"
        assert read_manifest(p, goldens=tmp_path / "x").goldens == tmp_path / "x"
        assert golden_path(Path("g"), "v", "c") == Path("g/v/c.exr")

    def test_a_case_views_the_face_through_its_scene(self, tmp_path):
        p = write(tmp_path, '[[case]]\nname = "a"\nexpr = "1"\nscene = "profile"\n'
                            '[[case]]\nname = "b"\nexpr = "1"\nscene = "three_quarter"\n')
        assert [c.scene for c in read_manifest(p).cases] == ["profile", "three_quarter"]

    def test_scene_file_is_resolved(self, tmp_path):
        (tmp_path / "my.toml").write_text("")
        p = write(tmp_path, '[[case]]\nname = "a"\nexpr = "1"\nscene = "my.toml"\n')
        assert read_manifest(p).cases[0].scene == str((tmp_path / "my.toml").resolve())


class TestErrors:
    @pytest.mark.parametrize("body, line, words", [
        ('[[case]]\nname = "a"\n', 1, "exactly one of expr"),
        ('[[case]]\nname = "a"\nexpr = "1"\n\n[[case]]\nname = "a"\nexpr = "2"\n', 5, "already defined on line 1"),
        ('[[case]]\nname = "a b"\nexpr = "1"\n', 1, "file-safe name"),
        ('[[case]]\nname = "a"\nexpr = "1"\nspp = 0\n', 1, "spp: expected an integer >= 1"),
        ('[[case]]\nname = "a"\nexpr = "1"\nres = [1, 2, 3]\n', 1, "res: expected a size"),
        ('[[case]]\nname = "a"\nexpr = "1"\ncolour = 3\n', 1, "unknown key"),
        ('[[case]]\nname = "a"\nscript = "nope.scr"\nframe = 1\n', 1, "not found"),
        ('[[case]]\nname = "a"\nexpr = "1"\nframe = 1\n', 1, "frame goes with script"),
        ('[[case]]\nname = "a"\nexpr = "1"\nflip_max = -1\n', 1, "flip_max"),
        ('[[case]\nname = "a"\n', 1, "not valid TOML"),
        ('[[case]]\nname = "a"\nexpr = "1"\nscene = "three-quarter"\n', 1,
         "no scene 'three-quarter'; expected a bundled scene (facs, profile, studio, thesis, three_quarter)"),
        ('[defaults]\nscene = "side"\n\n[[case]]\nname = "a"\nexpr = "1"\n', 1, "no scene 'side'"),
        ('[[case]]\nname = "a"\nexpr = "1"\n\n[[case]]\nname = "b"\nexpr = "1"\nscene = "nope.toml"\n', 5,
         "no scene file 'nope.toml'"),
        ('[[case]]\nname = "a"\nexpr = "1"\nscene = 3\n', 1, "scene: expected a scene name or file"),
    ])
    def test_bad_case(self, tmp_path, body, line, words):
        p = write(tmp_path, body)
        with pytest.raises(InputError) as e:
            read_manifest(p)
        assert e.value.path == p and e.value.line == line and words in e.value.message

    def test_missing_and_empty(self, tmp_path):
        with pytest.raises(InputError, match="no such manifest"):
            read_manifest(tmp_path / "none.toml")
        with pytest.raises(InputError, match="no cases"):
            read_manifest(write(tmp_path, "[defaults]\nspp = 1\n"))
        with pytest.raises(InputError, match=r"\[defaults\]: unknown"):
            read_manifest(write(tmp_path, "[defaults]\nfoo = 1\n[[case]]\nname='a'\nexpr='1'\n"))
