"""Scene files: every value typed, finite and in range, each error at its line (issue 16:
a string or 0 for fov, a string for max_depth, a NaN or zero camera direction, NaN or
inf radiance were tracebacks or exit 0)."""

import re

import pytest

from facerender.cli import main as cli_main
from facerender.errors import InputError
from facerender.paths import scenes_dir
from facerender.render.scene import load_scene

# Round one's studio, kept as scenes/thesis.toml (the lines edited below are its own).
STUDIO = (scenes_dir() / "thesis.toml").read_text()


def edited(tmp_path, old, new):
    assert old in STUDIO
    p = tmp_path / "s.toml"
    p.write_text(STUDIO.replace(old, new, 1))
    return p


def line_of(text, path):
    return path.read_text().splitlines().index(text) + 1


@pytest.mark.parametrize("old, new, message", [
    ("fov = 28.0", 'fov = "wide"', "fov: expected a finite number, got 'wide'"),
    ("fov = 28.0", "fov = 0", "fov: expected a number in (0, 179], got 0"),
    ("max_depth = 6", 'max_depth = "6"', "max_depth: expected an integer in [1, 1000], got '6'"),
    ("direction = [0.18, 1.0, -0.05]", "direction = [nan, 1.0, -0.05]",
     "direction: expected a list of 3 finite numbers, got [nan, 1.0, -0.05]"),
    ("direction = [0.18, 1.0, -0.05]", "direction = [0, 0, 0]",
     "direction: expected a direction (at least 1e-06 long), got [0, 0, 0]"),
    ("direction = [0.18, 1.0, -0.05]", "direction = [0, 0, 1]",
     "camera: the view direction and up are parallel; give an up that is not"),
    ("radiance = [9.0, 8.2, 7.2]", "radiance = [inf, 8.2, 7.2]",
     "radiance: expected a list of 3 finite numbers, got [inf, 8.2, 7.2]"),
    ("radiance = [9.0, 8.2, 7.2]", "radiance = [-1, 8.2, 7.2]",
     "radiance: expected 3 numbers in [0, 10000], got [-1, 8.2, 7.2]"),
    ("spp = 64", "spp = 100000000", "spp: expected an integer in [1, 65536], got 100000000"),
    ("position = [0.0, 3.5, -0.3]", "position = [0.0, 1e39, -0.3]",
     "position: expected 3 numbers in [-100, 100], got [0.0, 1e39, -0.3]"),
])
def test_bad_value_one_line_at_its_line(tmp_path, capsys, old, new, message):
    p = edited(tmp_path, old, new)
    with pytest.raises(InputError) as caught:
        load_scene(p)
    key = new.split(" =")[0]
    expected_line = line_of(new, p) if key != "direction" or "parallel" not in message else line_of("up = [0.0, 0.0, 1.0]", p)
    assert (caught.value.line, caught.value.message) == (expected_line, message)
    # the command says it in one line, exit 2, before any rendering
    assert cli_main(["pose", "neutral", "--scene", str(p), "--out", str(tmp_path / "a.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{p}:{expected_line}: {message}" in err


def test_not_toml_has_a_line(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('name = "x"\n[camera\n')
    with pytest.raises(InputError) as caught:
        load_scene(p)
    assert caught.value.line == 2


def test_bundled_scenes_pass():
    assert load_scene("studio").name == "studio" and load_scene("facs").name == "facs"


# The film look (scenes/studio.toml): the lens, the skin's material, the HDR environment.
FILM = (scenes_dir() / "studio.toml").read_text()
ENV = '[environment]\ntype = "studio"\nscale = 0.6\n'
PATCH = "[environment.patch.key]\ndirection = [-0.6, -0.6, 0.5]\nradiance = [5.0, 4.6, 4.1]\n"


@pytest.mark.parametrize("old, new, message", [
    ("focal_length = 85.0", "focal_length = 0", "focal_length: expected a number in [1, 2000], got 0"),
    ("sensor_width = 24.89", 'sensor_width = "s35"', "sensor_width: expected a finite number, got 's35'"),
    ("mask_unit_mm = 94.0", "mask_unit_mm = nan", "mask_unit_mm: expected a finite number, got nan"),
    ('material = "film"', 'material = "wax"', "material: expected one of 'facephong', 'film', 'sss', got 'wax'"),
    ("scale = 0.6", "scale = 1e308", "scale: expected a number in [0, 10000], got 1e308"),
    (ENV, ENV + "patch = 3\n", "environment.patch: expected tables [environment.patch.NAME], got 3"),
    (ENV, ENV + PATCH.replace("[-0.6, -0.6, 0.5]", "[0, 0, 0]"),
     "direction: expected a direction (at least 1e-06 long), got [0, 0, 0]"),
    (ENV, ENV + PATCH.replace("[-0.6, -0.6, 0.5]", '["a", "b", "c"]'),
     "direction: expected a list of 3 finite numbers, got ['a', 'b', 'c']"),
    (ENV, ENV + PATCH.replace("[5.0, 4.6, 4.1]", "[nan, 4.6, 4.1]"),
     "radiance: expected a list of 3 finite numbers, got [nan, 4.6, 4.1]"),
    (ENV, ENV + PATCH.replace("[5.0, 4.6, 4.1]", "[-5.0, 4.6, 4.1]"),
     "radiance: expected 3 numbers in [0, 10000], got [-5.0, 4.6, 4.1]"),
    (ENV, ENV + PATCH + "aspect = 0\n", "aspect: expected a number in (0, 100], got 0"),
    (ENV, ENV + PATCH + "size = nan\n", "size: expected a finite number, got nan"),
    (ENV, ENV + PATCH + "colour = 2\n",
     "environment.patch.key: unknown key(s) ['colour']; expected some of ['aspect', 'direction', 'radiance', 'size']"),
], ids=["focal0", "sensor-str", "unit-nan", "material", "env-scale", "patch-int", "patch-zero-dir", "patch-str-dir",
        "patch-nan-radiance", "patch-negative-radiance", "patch-aspect0", "patch-size-nan", "patch-unknown-key"])
def test_film_keys_at_their_line(tmp_path, old, new, message):
    """Was (the environment's patches): an int for ``patch`` a traceback, strings for a
    direction validated and then a traceback, a zero direction, NaN, negative radiance or
    a zero aspect exit 0 with a black or negative image; the lines were not named."""
    assert old in FILM
    p = tmp_path / "s.toml"
    p.write_text(FILM.replace(old, new, 1))
    with pytest.raises(InputError) as caught:
        load_scene(p)
    # The edited line: of the key the message names (an unknown key's own), or the header.
    key = re.search(r"unknown key\(s\) \['(\w+)'", message)
    key = key.group(1) if key else message.split(":")[0]
    bad = next(line for line in new.splitlines() if line.startswith(f"{key.rpartition('.')[2]} =") or line == f"[{key}]")
    assert (caught.value.line, caught.value.message) == (line_of(bad, p), message)
