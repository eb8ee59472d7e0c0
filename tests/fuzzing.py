"""A fuzzer for facerender's inputs: mutate one well-formed file, run the commands that
read it, and judge what they did (issue 16).

Every input format is a seed: the bundled data (``data/``: .spl, .au, .mus, .file, .scr,
timelines), the scene files (``scenes/``), ``tests/data/fuzz/`` (a stimulus design,
OpenFace and py-feat AU tracks) and the regression manifest (``tests/regress.toml``). A case copies ``data/`` (and the seed) into a fresh
folder, applies one mutation (:func:`mutate`: extreme numbers, bad tokens, deleted,
doubled or swapped tokens and lines, truncation, bytes that are not UTF-8, a FIFO or a
device in the file's place), then runs ``validate`` on it and the command that uses it
(``pose`` for the rig's files and scenes, ``render --format obj --frames 0:0`` for
scripts, timelines and tracks).

Half the mutations of a file with a part that is easy to miss land in that part
(:data:`FOCUS`: a .au's ``sphincter`` blocks, a scene's film camera, skin material and
environment); TOML files also get a key set or added (:func:`set_key`: the film camera's
lens keys, ``[skin] material``, ``[environment]`` and its patches, ...). And the command
lines are seeds of their own (:data:`OPTION_SEEDS`): ``render`` and ``pose`` with one or two
of their numeric options (``--shutter``, ``--fstop``, ``--spp``, ``--density``, ``--frames``,
``--preset``, ``--res``, ``--seed``, ``--fps``, ...) set to an extreme, a malformed or an
edge value (:data:`OPTION_VALUES`).

A command may only

- exit 0, and then its output is finite and within the geometry bound (a mesh's vertices
  and normals, an EXR's pixels), or
- exit 2 with one line, ``facerender CMD: FILE:LINE: message`` (or an option's message);

never exit 1 (a bug: the CLI prints it as "internal error"), print a traceback or a
RuntimeWarning, or run past the time limit (a hang). ``validate`` saying ok and the
command then refusing the file is a failure too: "ok" must mean every command accepts it.

The runner calls :func:`facerender.cli.main` in this process (fast: no interpreter per
command), with ``SIGALRM`` for the time limit; :func:`run_cli_subprocess` runs a
command as its own process instead (what a user sees, segfaults included).
"""

from __future__ import annotations

import contextlib
import io
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data"
EXTRA = Path(__file__).resolve().parent / "data" / "fuzz"

#: Values a number token is replaced by: out of float32, overflowing, tiny, huge counts,
#: not finite, negative, Unicode digits, a 20 kB number.
EXTREMES = ["1e39", "1e30", "1e308", "-1e308", "1e-200", "0", "-0", "-1", "nan", "inf", "-inf", "2147483648",
            "99999999999999999999", "1e999", "0.2000001", "²", "١٢", "1_0", "0x10", "9" * 20000, "1e4", "-1e4",
            "3", "1000000", "1.5", "100", "101", "64", "65", "0.5", "0.01", "0.99", "1", "0.02", "0.3",
            "2", "11", "12", "15", "16", "63", "90", "3600", "3601", "600", "1e-6", "1e-7"]
#: Tokens that replace any token.
JUNK = ["x", "", "²", "AU²", "-", "#", "[", "]", "=", '"', "\x00", "\u2028", "data/../../etc/passwd",
        "/dev/zero", "a" * 20000, "AU7", "neutral", "1e", ".", "true", "sphincter", "data/AU26_0.hinge",
        "data/AU12L_0.mus", "jaw"]
#: Parts of a file where a mutation is easy to miss at random, by format: half the
#: mutations of a file that has one land there.
FOCUS = {
    "au": re.compile(r"(?m)^\s*sphincter\b[^\n]*\n(?:[^\n]*\S[^\n]*\n?)*"),  # to the next blank line
    "scene": re.compile(r"(?m)^(?:focal_length|sensor_width|mask_unit_mm|fstop|focus_distance|material)\b[^\n]*"
                        r"|^\[environment[^\n]*\n(?:[^\[\n][^\n]*\n?)*"),
}
#: TOML keys :func:`set_key` sets (table, key), by format; a value from :data:`TOML_VALUES`.
TOML_KEYS = {
    "scene": [("camera", k) for k in ("fov", "focal_length", "sensor_width", "mask_unit_mm", "fstop", "focus_distance",
                                      "margin", "direction", "up", "framing", "origin", "target")]
    + [("skin", k) for k in ("material", "preset", "kd", "ks", "exponent")]
    + [("environment", k) for k in ("type", "scale", "patch")]
    + [("environment.patch.key", k) for k in ("direction", "size", "aspect", "radiance", "colour")]
    + [("environment.patch.glow", k) for k in ("direction", "radiance")]
    + [("render", k) for k in ("width", "height", "spp", "max_depth", "filter")]
    + [("eyes", "iris"), ("ambient", "radiance"), ("backdrop", "normal"), ("backdrop", "size")],
    "timeline": [("", k) for k in ("fps", "duration")] + [("event", k) for k in
                                                         ("au", "intensity", "start", "onset", "apex", "offset", "side")],
    "design": [("", k) for k in ("res", "spp", "seed", "density")],
}
TOML_VALUES = ["0", "-1", "1e308", "-1e308", "nan", "inf", "-inf", "1e-300", "0.5", "3", "128", "129", "2000", "2001",
               "1e4", "10001", "99999999999999999999", '"x"', '""', '"film"', '"facephong"', '"studio"', '"fixed"',
               "true", "[]", "{}", "[1, 2]", "[0, 0, 0]", "[nan, 0, 0]", "[1e39, 0, 0]", "[0.0, 0.0, 1.0]",
               "[1.0, 0.0, 0.0]", '["a", "b", "c"]', "[-5.0, 1.0, 1.0]", "[0.5, 0.5]", "{ direction = [0, 0, 0] }",
               '"' + "a" * 20000 + '"', "90", "91", "1e-7", "24", "1000", "1001"]

_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
_TOKEN = re.compile(r"[^\s=\[\],]+")


def set_key(text: str, table: str, key: str, value: str) -> str:
    """``text`` (TOML) with ``key = value`` in ``[table]`` (``""``: the top level;
    ``[[table]]``: its first): the key's line replaced, else added below the header, else
    the table added at the end."""
    lines = text.split("\n")
    header = re.compile(rf"^\s*\[\[?\s*{re.escape(table)}\s*\]\]?\s*(#.*)?$")
    start = 0 if not table else next((i + 1 for i, line in enumerate(lines) if header.match(line)), None)
    if start is None:
        return text.rstrip("\n") + f"\n\n[{table}]\n{key} = {value}\n"
    end = next((i for i in range(start, len(lines)) if lines[i].lstrip().startswith("[")), len(lines))
    mine = re.compile(rf"^\s*{re.escape(key)}\s*=")
    at = next((i for i in range(start, end) if mine.match(lines[i])), None)
    if at is None:
        lines.insert(start, f"{key} = {value}")
    else:
        lines[at] = f"{key} = {value}"
    return "\n".join(lines)


def _spans(pattern: re.Pattern, text: str, focus: tuple | None) -> list:
    spans = [m.span() for m in pattern.finditer(text)]
    if focus:
        inside = [(a, b) for a, b in spans if any(fa <= a and b <= fb for fa, fb in focus)]
        spans = inside or spans
    return spans


def mutate(text: str, rng: random.Random, fmt: str | None = None) -> tuple[str | bytes, str]:
    """One random mutation of ``text`` (a file of format ``fmt``, :func:`fmt`): (new text
    or bytes, what was done)."""
    kinds = ["number", "number", "number", "token", "delete", "double", "swap", "line-delete",
             "line-double", "line-swap", "truncate", "bytes", "empty"]
    if fmt in TOML_KEYS:
        kinds += ["key"] * 4
    kind = rng.choice(kinds)
    if kind == "key":
        table, key = rng.choice(TOML_KEYS[fmt])
        value = rng.choice(TOML_VALUES)
        return set_key(text, table, key, value), f"key [{table}] {key} = {value[:12]}"
    focus = None
    if fmt in FOCUS and rng.random() < 0.5:
        focus = tuple(m.span() for m in FOCUS[fmt].finditer(text)) or None
    lines = text.split("\n")
    if kind == "number":
        spans = _spans(_NUMBER, text, focus)
        if spans:
            a, b = rng.choice(spans)
            new = rng.choice(EXTREMES)
            return text[:a] + new + text[b:], f"number {text[a:b]!r} -> {new[:12]!r}" + (" (focus)" if focus else "")
        kind = "token"
    spans = _spans(_TOKEN, text, focus)
    if kind in ("token", "delete", "double", "swap") and spans:
        i = rng.randrange(len(spans))
        a, b = spans[i]
        if kind == "token":
            new = rng.choice(JUNK)
            return text[:a] + new + text[b:], f"token {text[a:b][:12]!r} -> {new[:12]!r}"
        if kind == "delete":
            return text[:a] + text[b:], f"delete token {text[a:b][:12]!r}"
        if kind == "double":
            return text[:b] + " " + text[a:b] + text[b:], f"double token {text[a:b][:12]!r}"
        j = min(i + 1, len(spans) - 1)
        c, d = spans[j]
        return text[:a] + text[c:d] + text[b:c] + text[a:b] + text[d:], f"swap tokens {i} {j}"
    if kind.startswith("line") and len(lines) > 1:
        i = rng.randrange(len(lines))
        if kind == "line-delete":
            return "\n".join(lines[:i] + lines[i + 1:]), f"delete line {i + 1}"
        if kind == "line-double":
            return "\n".join(lines[:i + 1] + lines[i:]), f"double line {i + 1}"
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines), f"swap lines {i + 1} {j + 1}"
    if kind == "bytes":
        raw = text.encode()
        k = rng.randrange(len(raw) + 1)
        return raw[:k] + rng.choice([b"\xff", b"\xc3", b"\x80\x80", b"\xed\xa0\x80"]) + raw[k:], f"bad bytes at {k}"
    if kind == "empty":
        return "", "empty file"
    k = rng.randrange(len(text) + 1)
    return text[:k], f"truncate at {k}"


@dataclass(frozen=True)
class Seed:
    """An input file to mutate and the commands that read it (``{F}`` the file, ``{D}``
    the copied data folder, ``{O}`` the case's output folder); or, with ``options``, a
    command line whose options are mutated instead (the last command's)."""

    rel: str  # the file inside the copied data folder (options/NAME for a command line)
    commands: tuple  # argv lists (strings with {F} {D} {O})
    source: Path | None = None  # copied into the data folder first (scenes, tests/data/fuzz)
    options: tuple = ()  # (option, values) pairs to draw from; "EXPR" is pose's expression


#: Values of the numeric and other options, each with its edges (in range, just out),
#: malformed forms and extremes. Valid values are cheap ones: a huge --res, --density or
#: a --workers cluster would be a long job, not a fuzz case.
_NUM = ["nan", "inf", "-inf", "1e308", "-1", "0", "-0", "x", "", "²", "1e-300", "0x10"]
OPTION_VALUES = {
    "--shutter": ["0", "1", "0.5", "1.0000001", "-0.1", *_NUM],
    "--fstop": ["0.5", "128", "0.49", "128.1", "2.8", "-2.8", *_NUM],
    "--spp": ["1", "3", "65536", "65537", "2147483648", "1e3", *_NUM],
    "--density": ["64", "63", "100", "2000", "4000001", "1e3", *_NUM],
    "--res": ["8x8", "0x8", "8x0", "-8x8", "8X8", "1e1x8", "16385x8", "9x1", "1x9", "8x8x8", "²x8", " 8x8", "2x1", "x"],
    "--seed": ["0", "4294967295", "4294967296", "-1", "1e3", "x"],
    "--preset": ["preview", "final", "film", "4k", "x", ""],
    "--view": ["aces", "aces1", "srgb", "x", ""],
    "--aov": ["depth", "depth,normal", "position,albedo", "cryptomatte", "depth,depth", ",", "x", ""],
    "--combine": ["dominant", "thesis", "x"],
    "--filter": ["box", "gaussian", "x"],
    "--workers": ["0", "-1", "257", "x", "1e3"],
    "--scheduler": ["x", "tcp://", "tcp://host", "udp://a:1"],
    "--scene": ["studio", "facs", "thesis", "profile", "three_quarter", "x", "{D}/masks/default.spl", ""],
    "--fps": ["24", "1", "1000", "1001", "0.5", *_NUM],
    "--min-confidence": ["0", "1", "0.5", "1.1", "-0.1", *_NUM],
    "--source-fps": ["24", "30", "1000", "1001", *_NUM],
    "EXPR": ["12", "neutral", "1+2", "L12", "R12E", "12A", "12F", "²", "1+1", "happiness", "contempt", "x", "",
             "12+", "+", "AU12", "999", "26+27", "18+22+28", "61+64", "43", "L", "1" * 5000],
    # flags: present or not
    "--denoise": [None], "--mattes": [None], "--resume": [None], "--no-preview": [None],
}
#: --frames: of demo.scr (97 frames); the rendering seed draws only short spans.
FRAMES_ANY = ["0:1", "1:0", "-1:2", "0:96", "96", "97", "0:97", ":", "5:", ":3", "0:1:2", "x", "1e2", "",
              "99999999999999999999", "²", "0", " 3:4 "]
FRAMES_FEW = ["95:96", "96", "97", "0", "1:0", "-1:2", "96:", ":0", "x", "", "99999999999999999999", "²"]
_STILL = ("pose", "12", "--res", "8x8", "--spp", "1", "--density", "400", "--out", "{O}/still.exr")
_EXR = ("render", "{D}/scripts/demo.scr", "--frames", "95:96", "--res", "8x8", "--spp", "1", "--density", "400",
        "--out", "{O}/r", "--quiet")
_OBJ = ("render", "{D}/scripts/demo.scr", "--format", "obj", "--frames", "0:1", "--density", "400", "--out",
        "{O}/m", "--quiet")


def _opts(*names, frames=None):
    return tuple((n, OPTION_VALUES[n]) for n in names) + ((("--frames", frames),) if frames else ())


#: Command lines as seeds: the still, an EXR render, a mesh render, an AU track's render.
OPTION_SEEDS = [
    Seed("options/pose", (_STILL,), options=_opts(
        "EXPR", "--res", "--spp", "--density", "--seed", "--fstop", "--view", "--aov", "--combine", "--scene",
        "--denoise", "--mattes")),
    Seed("options/render", (_EXR,), options=_opts(
        "--shutter", "--fstop", "--spp", "--preset", "--res", "--seed", "--view", "--aov", "--filter", "--scene",
        "--denoise", "--mattes", "--resume", "--no-preview", "--workers", "--scheduler", frames=FRAMES_FEW)),
    Seed("options/meshes", (_OBJ,), options=_opts("--density", "--combine", "--workers", "--resume",
                                                  frames=FRAMES_ANY)),
    Seed("options/pyfeat.csv", (("render", "{F}", "--format", "obj", "--frames", "0:1", "--density",
                            "400", "--out", "{O}/m", "--quiet", "--source-fps", "24"),), EXTRA / "pyfeat.csv",
         options=_opts("--fps", "--min-confidence", "--source-fps", frames=FRAMES_FEW)),
]


def set_option(argv: list, name: str, value: str | None) -> list:
    """``argv`` with option ``name`` set to ``value`` (replaced where it is, else added;
    ``None``: a flag, added; ``EXPR``: the positional expression of ``pose``)."""
    argv = list(argv)
    if name == "EXPR":
        argv[1] = value
    elif value is None:
        argv += [] if name in argv else [name]
    elif name in argv:
        argv[argv.index(name) + 1] = value
    else:
        argv += [name, value]
    return argv


def _pose(expr):
    return ("pose", expr, "--rig", "{D}/rig/face.file", "--density", "400", "--out", "{O}/pose.obj")


def _track(*extra):
    # frame 0 only: every script that validates has it (a one-frame track has no frame 1)
    return ("render", "{F}", "--format", "obj", "--frames", "0:0", "--rig", "{D}/rig/face.file", "--density", "400",
            "--out", "{O}/meshes", "--quiet", *extra)


def seeds(scenes: bool = True) -> list[Seed]:
    """Every input file there is, each with its commands."""
    out = []
    for p in sorted(DATA.rglob("*")):
        if not p.is_file():
            continue
        rel = p.relative_to(DATA).as_posix()
        validate = ("validate", "{F}", "--rig", "{D}/rig/face.file")
        if p.suffix in (".spl", ".file"):
            out.append(Seed(rel, (validate, _pose("1+2+4+12"))))
        elif p.suffix in (".au", ".mus", ".hinge"):
            m = re.search(r"au(\d+)", rel)
            out.append(Seed(rel, (validate, _pose(m.group(1) if m else "1+2+4+12"))))
        elif p.suffix in (".scr", ".toml"):
            out.append(Seed(rel, (validate, _track())))
    for name in ("openface.csv", "pyfeat.csv"):
        fps = ("--source-fps", "24") if name == "pyfeat.csv" else ()
        out.append(Seed(f"tracks/{name}", (("validate", "{F}", "--rig", "{D}/rig/face.file", *fps), _track(*fps)),
                        EXTRA / name))
    out.append(Seed("designs/design.toml", (("validate", "{F}", "--rig", "{D}/rig/face.file"),), EXTRA / "design.toml"))
    out.append(Seed("manifests/regress.toml", (("validate", "{F}"),), ROOT / "tests" / "regress.toml"))
    if scenes:
        for p in sorted((ROOT / "scenes").glob("*.toml")):
            out.append(Seed(f"scenes/{p.name}", (
                ("validate", "{F}"),
                ("pose", "12", "--scene", "{F}", "--res", "8x8", "--spp", "1", "--density", "400",
                 "--out", "{O}/still.exr")), p))
        out += OPTION_SEEDS
    else:
        out += [s for s in OPTION_SEEDS if s.rel == "options/meshes"]
    return out


def fmt(seed: Seed) -> str:
    """The format of a seed's file: its suffix, a TOML file by what it is."""
    if seed.options:
        return "options"
    ext = seed.rel.rsplit(".", 1)[-1]
    if ext != "toml":
        return ext
    return {"scenes": "scene", "designs": "design", "manifests": "manifest"}.get(seed.rel.split("/")[0], "timeline")


@dataclass
class Outcome:
    """What one command did."""

    argv: list
    rc: int | None  # None: it ran past the time limit
    stderr: str
    verdict: str = "ok"  # ok, traceback, hang, exit1, bad-message, no-line, warning, nonfinite, wrong-frames,
    # validate-lied

    @property
    def bad(self) -> bool:
        return self.verdict != "ok"


@dataclass
class Case:
    seed: Seed
    what: str
    outcomes: list = field(default_factory=list)


class Hang(BaseException):
    pass


def _alarm(signum, frame):
    raise Hang()


def run_cli(argv: list, timeout: float) -> tuple[int | None, str]:
    """``facerender ARGV`` in this process: (exit code or None on a hang, stderr + stdout)."""
    from facerender.cli import main

    err = io.StringIO()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, timeout)
    shown = os.environ.get("FACERENDER_TRACEBACK")
    os.environ["FACERENDER_TRACEBACK"] = "1"  # a bug's whole traceback (its causes too) for the report
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()), \
                warnings.catch_warnings():
            warnings.simplefilter("always")
            warnings.showwarning = lambda m, c, f, l, file=None, line=None: err.write(  # noqa: E741
                f"{c.__name__}: {m}\n")
            try:
                rc = main(argv)
            except SystemExit as exc:  # argparse
                rc = exc.code if isinstance(exc.code, int) else 2
            except Exception:  # what the CLI prints as "internal error" (exit 1)
                err.write(traceback.format_exc())
                rc = 1
    except Hang:
        rc = None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
        if shown is None:
            os.environ.pop("FACERENDER_TRACEBACK", None)
        else:
            os.environ["FACERENDER_TRACEBACK"] = shown
    return rc, err.getvalue()


def run_cli_subprocess(argv: list, timeout: float) -> tuple[int | None, str]:
    """``facerender ARGV`` as its own process (segfaults and hangs as a user meets them)."""
    try:
        p = subprocess.run([sys.executable, "-m", "facerender", *argv], capture_output=True, text=True,
                           timeout=timeout, env={**os.environ, "PYTHONWARNINGS": "always"})
    except subprocess.TimeoutExpired:
        return None, ""
    return p.returncode, p.stderr


def _finite_output(out: Path) -> str | None:
    """None if every file the command wrote is finite and bounded, else what is not."""
    from facerender.limits import MAX_GEOMETRY

    for p in sorted(out.rglob("*")):
        if p.suffix == ".obj":
            v = [line.split()[1:] for line in p.read_text().splitlines() if line.startswith(("v ", "vn "))]
            a = np.array(v, np.float64)
            if not np.all(np.isfinite(a)) or np.abs(a).max() > MAX_GEOMETRY:
                return f"{p.name}: vertices or normals not finite / out of bounds"
        elif p.suffix == ".exr":
            from facerender.render.exr import read_exr

            rgba, _, _ = read_exr(p)
            if not np.all(np.isfinite(rgba)):
                return f"{p.name}: pixels not finite"
    return None


def _frames_written(argv: list, out: Path) -> str:
    """``ok`` if a render that exited 0 wrote exactly the frames its ``--frames`` asked
    for (of a script whose frame count the output tells: the frames are numbered), else
    ``wrong-frames``."""
    from facerender.cli.options import parse_frames

    folder = Path(argv[argv.index("--out") + 1])
    made = sorted(int(p.stem.split("_")[1]) for p in folder.glob("frame_*.*") if p.suffix in (".exr", ".obj", ".ply"))
    if "--frames" not in argv or not made:
        return "ok" if made else "wrong-frames"
    try:
        want = list(parse_frames(argv[argv.index("--frames") + 1], made[-1] + 1))  # A: ends at the last made
    except Exception:  # asked for more than was made
        return "wrong-frames"
    return "ok" if made == want else "wrong-frames"


# Messages about a whole file, which name no line: it is missing, not a regular file, too big.
_WHOLE_FILE = re.compile(r"not found|to be a regular file|bytes; the limit|cannot read")


def judge(argv, rc, text, out: Path, target: Path | None = None) -> str:
    """The verdict on one command: ``ok``, or what went wrong (a message about the
    mutated file ``target`` must name its line, unless it is about the whole file)."""
    if rc is None:
        return "hang"
    if "Traceback" in text:
        return "traceback"
    if "RuntimeWarning" in text:
        return "warning"
    if rc not in (0, 2):
        return f"exit{rc}"
    if rc == 2:
        said = [line for line in text.splitlines() if line.startswith(f"facerender {argv[0]}:")]
        if len(said) != 1 or len(said[0]) > 600:
            return "bad-message"
        if target is not None and f" {target}:" in said[0] and not _WHOLE_FILE.search(said[0]) \
                and not re.search(rf" {re.escape(str(target))}:\d+: ", said[0]):
            return "no-line"
    if rc == 0:
        bad = _finite_output(out)
        if bad:
            return "nonfinite"
    return "ok"


def run_case(seed: Seed, rng: random.Random, work: Path, timeout: float = 20.0, runner=run_cli) -> Case:
    """Copy the data, mutate ``seed``'s file, run its commands and judge them."""
    if work.exists():
        shutil.rmtree(work)
    data = work / "data"
    shutil.copytree(DATA, data)
    target = data / seed.rel
    target.parent.mkdir(parents=True, exist_ok=True)
    if seed.source is not None:
        shutil.copy(seed.source, target)
    roll = rng.random()
    commands = seed.commands
    if seed.options:
        argv, whats = list(commands[-1]), []
        for name, values in rng.sample(seed.options, rng.choice((1, 1, 2))):
            value = rng.choice(values)
            argv = set_option(argv, name, value)
            whats.append(name if value is None else f"{name} {value[:12]!r}")
        commands = (*commands[:-1], tuple(argv))
        what = "; ".join(whats)
    elif roll < 0.03:
        target.unlink()
        os.mkfifo(target)
        what = "a FIFO in the file's place"
    elif roll < 0.05:
        target.unlink()
        target.symlink_to("/dev/zero")
        what = "/dev/zero in the file's place"
    else:
        new, whats = target.read_text(encoding="utf-8"), []
        for _ in range(rng.choice((1, 1, 1, 2, 3))):
            if isinstance(new, bytes):
                break
            new, w = mutate(new, rng, fmt(seed))
            whats.append(w)
        what = "; ".join(whats)
        target.write_bytes(new if isinstance(new, bytes) else new.encode("utf-8", "surrogatepass"))
    case = Case(seed, what)
    out = work / "out"
    validated = None
    for template in commands:
        out.mkdir(exist_ok=True)
        argv = [a.replace("{F}", str(target)).replace("{D}", str(data)).replace("{O}", str(out)) for a in template]
        rc, text = runner(argv, timeout)
        verdict = judge(argv, rc, text, out, None if seed.options else target)
        if verdict == "ok" and rc == 0 and argv[0] == "render":
            verdict = _frames_written(argv, out)
        if verdict == "ok" and argv[0] == "validate":
            validated = rc
        elif verdict == "ok" and validated == 0 and rc == 2 and not re.search(rf"^facerender {argv[0]}: --", text, re.M):
            verdict = "validate-lied"  # (a refusal of an option, --frames past a track's end, is not one)
        case.outcomes.append(Outcome(argv, rc, text, verdict))
        shutil.rmtree(out)
    return case


def fuzz(n: int, seed: int = 16, work: Path | None = None, scenes: bool = True, runner=run_cli,
         timeout: float = 20.0, progress=None, only: str | None = None) -> list[Case]:
    """``n`` cases, from a fixed random seed: round-robin over the formats
    (:func:`fmt`), and within a format over its files (those matching the regular
    expression ``only``)."""
    import tempfile

    rng = random.Random(seed)
    pool = [s for s in seeds(scenes) if only is None or re.search(only, s.rel)]
    groups: dict = {}  # one turn a format, then the next file of that format
    for s in pool:
        groups.setdefault(fmt(s), []).append(s)
    order = sorted(groups)
    base = Path(work or tempfile.mkdtemp(prefix="fuzz"))
    cases = []
    for i in range(n):
        group = groups[order[i % len(order)]]
        s = group[(i // len(order)) % len(group)]
        cases.append(run_case(s, rng, base / "case", timeout, runner))
        if progress:
            progress(i, cases[-1])
    return cases


def summary(cases: list[Case]) -> dict:
    """Counts: cases, commands, exit codes, and each kind of failure."""
    outcomes = [o for c in cases for o in c.outcomes]
    codes: dict = {}
    for o in outcomes:
        codes[o.rc] = codes.get(o.rc, 0) + 1
    verdicts: dict = {}
    for o in outcomes:
        verdicts[o.verdict] = verdicts.get(o.verdict, 0) + 1
    return {"cases": len(cases), "commands": len(outcomes), "exit codes": codes, "verdicts": verdicts}
