"""A fuzzer for facerender's inputs: mutate one well-formed file, run the commands that
read it, and judge what they did (issue 16).

Every input format is a seed: the bundled data (``data/``: .spl, .au, .mus, .file, .scr,
timelines), the scene files (``scenes/``), ``tests/data/fuzz/`` (a stimulus design,
OpenFace and py-feat AU tracks) and the regression manifest (``tests/regress.toml``). A case copies ``data/`` (and the seed) into a fresh
folder, applies one mutation (:data:`MUTATIONS`: extreme numbers, bad tokens, deleted,
doubled or swapped tokens and lines, truncation, bytes that are not UTF-8, a FIFO or a
device in the file's place), then runs ``validate`` on it and the command that uses it
(``pose`` for the rig's files and scenes, ``render --format obj --frames 0:0`` for
scripts, timelines and tracks).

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
            "3", "1000000", "1.5", "100", "101", "64", "65", "0.5", "0.01", "0.99", "1", "0.02", "0.3"]
#: Tokens that replace any token.
JUNK = ["x", "", "²", "AU²", "-", "#", "[", "]", "=", '"', "\x00", "\u2028", "data/../../etc/passwd",
        "/dev/zero", "a" * 20000, "AU7", "neutral", "1e", ".", "true"]
_NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")
_TOKEN = re.compile(r"[^\s=\[\],]+")


def mutate(text: str, rng: random.Random) -> tuple[str | bytes, str]:
    """One random mutation of ``text``: (new text or bytes, what was done)."""
    kind = rng.choice(["number", "number", "number", "token", "delete", "double", "swap", "line-delete",
                       "line-double", "line-swap", "truncate", "bytes", "empty"])
    lines = text.split("\n")
    if kind == "number":
        spans = [m.span() for m in _NUMBER.finditer(text)]
        if spans:
            a, b = rng.choice(spans)
            new = rng.choice(EXTREMES)
            return text[:a] + new + text[b:], f"number {text[a:b]!r} -> {new[:12]!r}"
        kind = "token"
    spans = [m.span() for m in _TOKEN.finditer(text)]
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
    the copied data folder, ``{O}`` the case's output folder)."""

    rel: str  # the file inside the copied data folder
    commands: tuple  # argv lists (strings with {F} {D} {O})
    source: Path | None = None  # copied into the data folder first (scenes, tests/data/fuzz)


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
    return out


def fmt(seed: Seed) -> str:
    """The format of a seed's file: its suffix, a TOML file by what it is."""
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
    verdict: str = "ok"  # ok, traceback, hang, exit1, bad-message, no-line, warning, nonfinite, validate-lied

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
    except Hang:
        rc = None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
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
    if roll < 0.03:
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
            new, w = mutate(new, rng)
            whats.append(w)
        what = "; ".join(whats)
        target.write_bytes(new if isinstance(new, bytes) else new.encode("utf-8", "surrogatepass"))
    case = Case(seed, what)
    out = work / "out"
    validated = None
    for template in seed.commands:
        out.mkdir(exist_ok=True)
        argv = [a.replace("{F}", str(target)).replace("{D}", str(data)).replace("{O}", str(out)) for a in template]
        rc, text = runner(argv, timeout)
        verdict = judge(argv, rc, text, out, target)
        if verdict == "ok" and argv[0] == "validate":
            validated = rc
        elif verdict == "ok" and validated == 0 and rc == 2:
            verdict = "validate-lied"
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
