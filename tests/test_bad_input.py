"""Issue 16's reproductions, each from a copy of data/: well-formed input with bad values
gives exit 2 and one ``FILE:LINE: message`` line (or exit 0 with a correct result); no
NaN face, no hang, no traceback.

The scene-file reproductions (a string or 0 for fov, a string for max_depth, a NaN or
zero camera direction, NaN or inf radiance) are in ``test_render_scene.py``; the kill -9
series in ``test_resume_kill.py``; the fuzz test in ``test_fuzz.py``.
"""

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from facerender.cli import main as cli_main
from facerender.files.rig import load_rig
from facerender.paths import data_dir


@pytest.fixture
def data(tmp_path):
    d = tmp_path / "data"
    shutil.copytree(data_dir(), d)
    return d


def edit(path, old, new, count=1):
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, count))


def run(capsys, *argv):
    """(exit code, the one line on stderr) of ``facerender ARGV``; asserts it is one line."""
    rc = cli_main([str(a) for a in argv])
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith(f"facerender {argv[0]}:")]
    if rc:
        assert len(lines) == 1 and "Traceback" not in err, err
        return rc, lines[0]
    return rc, err


def set_point_x(spl, value):
    """Control point (1, 0)'s x in the .spl to ``value`` (text); returns its line."""
    text, n = re.subn(r"^(  1 0 )\S+", rf"\g<1>{value}", spl.read_text(), count=1, flags=re.M)
    assert n == 1
    spl.write_text(text)
    return line_no(spl, f"  1 0 {value} ")


def line_no(path, text):
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if text in line)


def rig(d):
    return ["--rig", d / "rig" / "face.file"]


def obj_vertices(path):
    return np.array([line.split()[1:] for line in path.read_text().splitlines() if line.startswith("v ")], float)


class TestTrims:
    """A hole's trim polygon collapsed to one point passed validate and segfaulted at
    --density 2000 (KeyError at the default); crossing curves and a hole touching the
    border gave tracebacks."""

    def hole(self, d, fn):
        spl = d / "masks" / "default.spl"
        lines = spl.read_text().splitlines()
        i = next(i for i, line in enumerate(lines) if line.strip().startswith("hole eye_l"))
        n = int(lines[i].split()[3])
        pts = [tuple(map(float, lines[j].split())) for j in range(i + 1, i + 1 + n)]
        for j, (u, v) in enumerate(fn(pts)):
            lines[i + 1 + j] = f"    {u!r} {v!r}"
        spl.write_text("\n".join(lines) + "\n")
        return spl, i + 1

    @pytest.mark.parametrize("fn, message", [
        (lambda p: [p[0]] * len(p), "hole eye_l: the curve spans only"),
        (lambda p: p[:3] + [p[5], p[4], p[3]] + p[6:], "hole eye_l: the curve crosses itself"),
        (lambda p: [(u - 0.62, v) for u, v in p], "hole eye_l: the curve reaches"),
    ], ids=["collapsed", "crossing", "border"])
    def test_validate_and_pose_refuse_at_the_hole(self, data, capsys, tmp_path, fn, message):
        spl, line = self.hole(data, fn)
        rc, said = run(capsys, "validate", spl)
        assert rc == 2 and f"{spl}:{line}: {message}" in said
        rc, said = run(capsys, "pose", "neutral", "--density", 2000, "--out", tmp_path / "a.obj", *rig(data))
        assert rc == 2 and f":{line}: {message}" in said
        assert not (tmp_path / "a.obj").exists()


class TestControlPoints:
    """1e39 (finite in float64, not float32) gave 43,933 NaN vertices and exit 0; 1e30
    coordinates of 3e29; 1e308 and all points identical tracebacks."""

    @pytest.mark.parametrize("value", ["1e39", "1e30", "1e308"])
    def test_out_of_range_coordinate(self, data, capsys, tmp_path, value):
        spl = data / "masks" / "default.spl"
        line = set_point_x(spl, value)
        for argv in (["validate", spl], ["pose", "neutral", "--out", tmp_path / "a.obj", *rig(data)]):
            rc, said = run(capsys, *argv)
            assert rc == 2 and said.endswith(f"default.spl:{line}: expected control point (1, 0) (x) in "
                                             f"[-100, 100], got {value}")

    def test_all_points_identical(self, data, capsys, tmp_path):
        spl = data / "masks" / "default.spl"
        spl.write_text(re.sub(r"^(  \d+ \d+) \S+ \S+ \S+$", r"\1 0.1 0.2 0.3", spl.read_text(), flags=re.M))
        rc, said = run(capsys, "pose", "neutral", "--out", tmp_path / "a.obj", *rig(data))
        assert rc == 2 and f"default.spl:{line_no(spl, 'points')}: the control points span 0 x 0 mask units" in said

    def test_in_range_spike_is_a_correct_face(self, data, capsys, tmp_path):
        # 99 is in range: the face is made, finite, with the spike where the file puts it.
        spl = data / "masks" / "default.spl"
        set_point_x(spl, "99")
        rc, _ = run(capsys, "pose", "neutral", "--density", 2000, "--out", tmp_path / "a.obj", *rig(data))
        v = obj_vertices(tmp_path / "a.obj")
        assert rc == 0 and np.isfinite(v).all() and 1.0 < v[:, 0].max() <= 99.0


class TestMuscles:
    def test_mobility_1e308_au12(self, data, capsys, tmp_path):
        """Was: NaN vertices from ``pose 12``, and ``render demo.scr --frames 60:60`` exit 0
        with the face missing."""
        mus = data / "rig" / "au12" / "AU12L_2.mus"
        edit(mus, "\n0.7\n", "\n1e308\n")
        want = f"{mus}:2: expected mobility in [-100, 100], got 1e308"
        rc, said = run(capsys, "pose", "12", "--out", tmp_path / "a.obj", *rig(data))
        assert rc == 2 and said.endswith(want)
        rc, said = run(capsys, "render", data / "scripts" / "demo.scr", "--frames", "60:60", "--res", "8x8",
                       "--spp", 1, "--out", tmp_path / "r", "--quiet", *rig(data))
        assert rc == 2 and said.endswith(want)
        assert not list((tmp_path / "r").glob("*.exr"))

    def test_mobility_1e308_au1(self, data, capsys, tmp_path):
        """Was: ``pose 1+2+4+12`` moved nothing, with RuntimeWarnings only."""
        mus = data / "rig" / "au1" / "AU1L_0.mus"
        lines = mus.read_text().splitlines()
        lines[1] = "1e308"
        mus.write_text("\n".join(lines) + "\n")
        rc, said = run(capsys, "pose", "1+2+4+12", "--out", tmp_path / "a.obj", *rig(data))
        assert rc == 2 and said.endswith(f"{mus}:2: expected mobility in [-100, 100], got 1e308")

    def test_direction_1e_200(self, data, capsys, tmp_path):
        """Was: the .mus validated, then the rig failed with "zero vector"."""
        mus = data / "rig" / "au12" / "AU12L_2.mus"
        lines = mus.read_text().splitlines()
        lines[0] = "1e-200 0 0"
        mus.write_text("\n".join(lines) + "\n")
        for argv in (["validate", mus], ["pose", "12", "--out", tmp_path / "a.obj", *rig(data)]):
            rc, said = run(capsys, *argv)
            assert rc == 2 and f"{mus}:1: expected a non-zero muscle direction (at least 1e-06 long)" in said

    def test_hinge_validated_with_its_au(self, data, capsys, tmp_path):
        """Was: a hinge's rate of 3000 degrees validated alone (no zipmax to bound its turn),
        then every command refused it: validate reads it again in the .au that names it."""
        hinge = data / "rig" / "au26" / "AU26_0.hinge"
        lines = hinge.read_text().splitlines()
        lines[3] = "3000"
        hinge.write_text("\n".join(lines) + "\n")
        want = f"{hinge}:4: expected |rate| * zipmax <= 90.0 degrees, got 450"
        for argv in (["validate", hinge], ["pose", "26", "--out", tmp_path / "a.obj", *rig(data)]):
            rc, said = run(capsys, *argv)
            assert rc == 2 and said.endswith(want), said

    def test_hinges_of_one_joint_validated_in_the_rig(self, data, capsys, tmp_path):
        """Was (bench_fuzz): AU27's jaw hinge moved off AU26's axis validated (alone and in
        its .au), then every command refused the rig, in a message naming no file."""
        hinge = data / "rig" / "au27" / "AU27_0.hinge"
        lines = hinge.read_text().splitlines()
        assert lines[1] == "-0.8 1.2 -0.4"
        lines[1] = "-0.8 1.2 65"
        hinge.write_text("\n".join(lines) + "\n")
        names = data / "rig" / "face.file"
        want = (f"{names}:{line_no(names, 'au27/au27.au')}: AU27: hinges of joint 'jaw' must share one axis (as "
                "AU26's, through [-0.8, 1.2, -0.4] along [1.0, 0.0, 0.0]); its hinge's runs from [-0.8, 1.2, 65.0] "
                "to [0.8, 1.2, -0.4]")
        for argv in (["validate", hinge, *rig(data)], ["validate", hinge.with_name("au27.au"), *rig(data)],
                     ["pose", "27", "--out", tmp_path / "a.obj", *rig(data)]):
            rc, said = run(capsys, *argv)
            assert rc == 2 and said.endswith(want), said

    def test_reach_bounded(self, data, capsys):
        # Each value in range, too far together: zipmax 2, lmax 2, mobility 100 moves a
        # point 200 mask units.
        au = data / "rig" / "au12" / "au12.au"
        lines = au.read_text().splitlines()
        assert (lines[2], lines[10]) == ("0.2", "0.0  0.2")
        lines[2], lines[10] = "2", "0.0  2"
        au.write_text("\n".join(lines) + "\n")
        mus = data / "rig" / "au12" / "AU12L_0.mus"
        edit(mus, "\n1.0\n", "\n100\n")
        rc, said = run(capsys, "validate", au)
        assert rc == 2 and said.endswith(f"{au}:11: the left zipper can move control point (10, 11) by 200 mask "
                                         "units; at most 100 (lmax - lmin times the mobility of 'data/AU12L_0.mus')")


class TestScripts:
    def test_two_billion_frames_refused(self, data, capsys):
        """Was: validated, then ``render --format obj --frames 0:1`` computed every pose."""
        scr = data / "scripts" / "big.scr"
        scr.write_text("1\n2147483648 0\n")
        rc, said = run(capsys, "validate", scr)
        assert rc == 2 and said.endswith(f"{scr}:2: expected the number of frames of scene 1 in 1..9999999, "
                                         "got 2147483648")

    def test_work_is_what_is_asked(self, data, capsys, tmp_path):
        # The longest script there may be, 10^7 frames: --frames 0:1 makes two.
        scr = data / "scripts" / "long.scr"
        scr.write_text("2\n4999999 1\n0 AU12 0 0.2\n5000000 0\n")
        t = time.perf_counter()
        rc, _ = run(capsys, "render", scr, "--format", "obj", "--frames", "9999998:9999999", "--density", 400,
                    "--out", tmp_path / "m", "--quiet", *rig(data))
        assert rc == 0 and sorted(p.name for p in (tmp_path / "m").iterdir()) == [
            "frame_9999998.obj", "frame_9999999.obj"]
        assert time.perf_counter() - t < 30  # a bound on a hang, not a timing: 10^7 poses take minutes

    def test_previews_of_two_frames_of_ten_million(self, tmp_path):
        """Was (the last note of round one): the previews' streaming check built
        range(count): two frames of a 10^7-frame script held 400 MB of ints."""
        import tracemalloc

        from facerender.render.preview import PreviewSink

        tracemalloc.start()
        sink = PreviewSink(tmp_path, [9_999_998, 9_999_999], 10_000_000)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert not sink.stream and peak < 1_000_000  # bytes; a list of 10^7 ints is ~400 MB
        whole = PreviewSink(tmp_path, range(3), 3)
        assert whole.stream

    @pytest.mark.parametrize("token", ["²", "١٢"])
    def test_unicode_digit_as_au(self, data, capsys, token):
        scr = data / "scripts" / "sup.scr"
        scr.write_text(f"1\n2 1\n0 {token} 0 0.1\n")
        rc, said = run(capsys, "validate", scr)
        names = ", ".join(load_rig().au_names())
        assert rc == 2 and said.endswith(f"{scr}:3: unknown AU '{token}' in script; the rig has {names}")

    def test_unicode_digit_in_au_head(self, data, capsys):
        au = data / "rig" / "au12" / "au12.au"
        body = au.read_text().splitlines()
        au.write_text("\n".join(["²", body[1], "0", *body[2:]]) + "\n")
        rc, said = run(capsys, "validate", au)
        assert rc == 2 and said.endswith(f"{au}:1: expected the AU number (an integer such as 12) or an AU name "
                                         "(ASCII letters, digits and _, at most 32), got '²'")


    def test_unicode_digit_as_placeholder(self, data, capsys, tmp_path):
        # The thesis' four-line head: its "1" placeholder was any word, "²" included.
        au = data / "rig" / "au12" / "au12.au"
        au.write_text(au.read_text().replace("1\n", "²\n", 1))
        for argv in (["validate", au], ["pose", "12", "--out", tmp_path / "a.obj", *rig(data)]):
            rc, said = run(capsys, *argv)
            assert rc == 2 and said.endswith(f"{au}:1: expected the AU number placeholder (an integer such as 12) "
                                             "or an AU name (ASCII letters, digits and _, at most 32), got '²'")


@pytest.mark.parametrize("kind", ["fifo", "dev-zero"])
def test_validate_fifo_or_device_returns_at_once(tmp_path, kind):
    """Was: ``validate`` on /dev/zero or a FIFO named .au or .spl never returned."""
    path = tmp_path / ("x.au" if kind == "fifo" else "x.spl")
    os.mkfifo(path) if kind == "fifo" else path.symlink_to("/dev/zero")
    p = subprocess.run([sys.executable, "-m", "facerender", "validate", str(path)], capture_output=True, text=True,
                       timeout=60)
    what = "a FIFO" if kind == "fifo" else "a device"
    assert p.returncode == 2 and p.stderr.strip().endswith(f"{path}: expected the "
                                                           f"{'AU file' if kind == 'fifo' else 'spline patch file'} "
                                                           f"to be a regular file; this is {what}")


@pytest.mark.parametrize("argv", [
    ["render", "{p}", "--format", "obj", "--out", "{o}"],
    ["pose", "neutral", "--rig", "{p}", "--out", "{o}/a.obj"],
    ["compare", "--photo", "{p}", "--expr", "1", "--out", "{o}/s.png"],
], ids=["script", "rig", "photo"])
def test_fifo_on_the_command_line(tmp_path, capsys, argv):
    fifo = tmp_path / "x.scr"
    os.mkfifo(fifo)
    rc, said = run(capsys, *[a.replace("{p}", str(fifo)).replace("{o}", str(tmp_path / "o")) for a in argv])
    assert rc == 2 and "to be a regular file; this is a FIFO" in said


class TestMessages:
    def test_huge_token_is_one_short_line(self, data, capsys):
        mus = data / "rig" / "au12" / "AU12L_2.mus"
        lines = mus.read_text().splitlines()
        lines[1] = "7" * 20_000_000
        mus.write_text("\n".join(lines) + "\n")
        rc, said = run(capsys, "validate", mus)
        assert rc == 2 and len(said) < 300 and said.endswith("(20000000 characters)")

    def test_huge_toml_string_is_one_short_line(self, tmp_path, capsys):
        """Was (bench_fuzz): a stimulus design's ``res = "aaa..."`` of 20 kB quoted whole."""
        design = tmp_path / "d.toml"
        text = (Path(__file__).parent / "data" / "fuzz" / "design.toml").read_text()
        design.write_text(re.sub(r"(?m)^res = .*$", 'res = "' + "a" * 20_000 + '"', text, count=1))
        rc, said = run(capsys, "validate", design)
        assert rc == 2 and len(said) < 300 and said.endswith("(20002 characters)"), said

    def test_not_utf8_has_a_line(self, data, capsys):
        scr = data / "scripts" / "demo.scr"
        raw = scr.read_bytes().replace(b"0 AU2 0.0 0.258", b"0 AU2 0.0 0.25\xff8", 1)
        scr.write_bytes(raw)
        line = raw[:raw.index(b"\xff")].count(b"\n") + 1
        rc, said = run(capsys, "validate", scr)
        assert rc == 2 and said.endswith(f"{scr}:{line}: not UTF-8 text: byte 0xff at column 15")

    def test_numbers_as_given(self, data, capsys):
        """Was: "0.2000001 = 0.2 outside [0, 0.2]"."""
        scr = data / "scripts" / "x.scr"
        scr.write_text("1\n10 1\n0 AU1 0.0 0.2000001\n")
        rc, said = run(capsys, "validate", scr)
        assert rc == 2 and said.endswith("move 1 of scene 1: xstart + displacement = 0 + 0.2000001 = 0.2000001 "
                                         "outside AU1's [0, 0.2]")


class TestOutput:
    def test_read_only_folder(self, capsys):
        rc, said = run(capsys, "pose", "neutral", "--density", 400, "--out", "/sys/facerender/a.obj")
        assert rc == 2 and said.startswith("facerender pose: --out /sys/facerender/a.obj: the folder /sys/facerender:")

    def test_out_names_a_file(self, tmp_path, capsys, data):
        (tmp_path / "taken").write_text("x")
        rc, said = run(capsys, "render", data / "scripts" / "demo.scr", "--format", "obj", "--out", tmp_path / "taken")
        assert rc == 2 and said == f"facerender render: --out {tmp_path / 'taken'}: is a file, not a folder; " \
                                   "name a folder (it is created)"
        assert (tmp_path / "taken").read_text() == "x"

    def test_second_render_into_a_folder_is_refused(self, tmp_path, data):
        """Was: both used one temp name; one deleted the other's and died (traceback)."""
        out = tmp_path / "o"
        first = subprocess.Popen([sys.executable, "-m", "facerender", "render", str(data / "scripts" / "demo.scr"),
                                  "--format", "obj", "--density", "3000", "--out", str(out), "--quiet"],
                                 stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.time() + 60
            while not list(out.glob("frame_*.obj")) and time.time() < deadline:
                time.sleep(0.05)
            assert first.poll() is None, "the first render ended too soon for the test"
            second = subprocess.run([sys.executable, "-m", "facerender", "render",
                                     str(data / "scripts" / "demo.scr"), "--format", "obj", "--out", str(out)],
                                    capture_output=True, text=True, timeout=60)
        finally:
            first.kill()
            first.wait()
        assert second.returncode == 2
        assert second.stderr.strip().splitlines()[-1] == (
            f"facerender render: {out} is in use by another facerender process (PID {first.pid}); "
            "wait for it to finish, or write somewhere else")

    @pytest.fixture
    def small_disk(self, tmp_path):
        """A 12 MB tmpfs (root with CAP_SYS_ADMIN); skipped elsewhere. A few whole-face OBJ
        frames (skin, globes, teeth, lips, the mouth's inside: ~2.5 MB each at --density
        400) fit, then it is full."""
        mnt = tmp_path / "disk"
        mnt.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=12m", "tmpfs", str(mnt)],
                          capture_output=True).returncode:
            pytest.skip("cannot mount a small tmpfs here")
        yield mnt
        subprocess.run(["umount", str(mnt)], check=True)

    def check_full(self, p, out, some=True, suffix=".obj"):
        assert p.returncode == 1 and "Traceback" not in p.stderr
        said = [line for line in p.stderr.strip().splitlines() if not line.startswith("facerender: variant ")]
        assert len(said) == 1, p.stderr  # one line (besides the Mitsuba variant a render names)
        assert "(the files written before are complete)" in p.stderr
        files = sorted(out.glob(f"frame_*{suffix}"))
        assert bool(files) == some and not list(out.rglob(".*partial"))
        if suffix == ".obj":
            faces = {m.read_text().count("\nf ") for m in files}  # every file there is whole
            assert len(faces) == some and all(m.read_text().endswith("\n") for m in files)
        else:
            from facerender.render.exr import read_exr

            assert all(np.isfinite(read_exr(f)[0]).all() for f in files)  # every EXR there reads whole

    def test_disk_full(self, small_disk, data):
        """Was: exit 1 with two chained tracebacks."""
        p = subprocess.run([sys.executable, "-m", "facerender", "render", str(data / "scripts" / "demo.scr"),
                            "--format", "obj", "--density", "400", "--out", str(small_disk), "--quiet"],
                           capture_output=True, text=True, timeout=120)
        self.check_full(p, small_disk)
        assert "No space left on device" in p.stderr

    @pytest.mark.slow
    def test_disk_full_exr(self, small_disk, data):
        """Was: OpenEXR's RuntimeError for the full disk, exit 1 as an internal error."""
        p = subprocess.run([sys.executable, "-m", "facerender", "render", str(data / "scripts" / "demo.scr"),
                            "--res", "512x512", "--spp", "1", "--density", "400", "--no-preview",
                            "--out", str(small_disk), "--quiet"], capture_output=True, text=True, timeout=300)
        self.check_full(p, small_disk, suffix=".exr")
        assert re.search(r"cannot write \S+frame_\d{4}.exr: No space left on device", p.stderr), p.stderr

    def test_file_size_limit(self, tmp_path, data):
        # Without a small disk to fill: the same write error from RLIMIT_FSIZE (EFBIG); it
        # bounds each file, so the first frame fails, and nothing is left of it.
        import resource

        def limit():
            resource.setrlimit(resource.RLIMIT_FSIZE, (60_000, 60_000))

        p = subprocess.run([sys.executable, "-m", "facerender", "render", str(data / "scripts" / "demo.scr"),
                            "--format", "obj", "--density", "400", "--out", str(tmp_path / "o"), "--quiet"],
                           capture_output=True, text=True, timeout=120, preexec_fn=limit)
        self.check_full(p, tmp_path / "o", some=False)
        assert re.search(r"cannot write \S+frame_0000.obj: File too large", p.stderr), p.stderr
