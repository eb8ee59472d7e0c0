"""Every value the editor's page sends is bounded (issue 16): each message type the
editor routes gets each field it reads set to NaN, infinities, 1e308, a huge integer, a
long string, or a value of the wrong type (None, a bool, a list, a dict), the other
fields valid; and raw socket text with JSON's NaN and 1e999. Each is refused as bad input
(a note), never a bug (``app.errors`` stays empty), and the editor's state stays finite:
the view it sends, the control points, every zipper within [0, zipmax].

The fields are read from the handlers' own source (``msg.number("fps", ...)``), so a new
message type or field is covered without editing this file."""

import inspect
import json
import math
import re

import numpy as np
import pytest

from facerender.cli.edit import build

BAD = [math.nan, math.inf, -math.inf, 1e308, -1e308, 10**30, "x" * 100_000, "1e999", None, True, [],
       {"a": 1}, [math.nan, 0.0, 0.0], [1e308, 1e308, 1e308]]
#: Bad values each field gets (in turn from BAD, so the fields together get every one).
PER_FIELD = 3
_FIELD = re.compile(r"""\b(?:msg|m)\.(?:number|int|text|raw|choice|vector|bool|camera|pixel|has|_get)\(\s*["'](\w+)["']"""
                    r"""|self\.key\(\s*msg(?:,\s*["'](\w+)["'])?""")
#: Message types left out: "render" would start a still render in the background for a
#: message whose bad field it does not read (its own fields are checked in test_editor_app).
SKIP = {"render"}


def fields_of(fn) -> set:
    """The message fields a handler reads (its source and its tab's helpers it calls)."""
    try:
        src = inspect.getsource(fn)
    except (OSError, TypeError):
        return set()
    owner = getattr(fn, "__self__", None)
    if owner is not None:  # the helpers of its tab it calls: self.key(msg), self._frame(msg), ...
        for name in re.findall(r"self\.(\w+)\(\s*msg", src):
            helper = getattr(owner, name, None)
            if callable(helper):
                try:
                    src += inspect.getsource(helper)
                except (OSError, TypeError):
                    pass
    return {a or (b or "key") for a, b in _FIELD.findall(src)}


@pytest.fixture(scope="module")
def app(tmp_path_factory):
    work = tmp_path_factory.mktemp("work")
    a = build(workdirs=[work], density=800, serve=False)
    yield a
    a.stop()


def valid(app) -> dict:
    c = app.view_tab.home
    cam = {"pos": c.position().tolist(), "target": list(c.target), "up": [0, 0, 1], "fov": c.fov, "w": 800, "h": 600}
    return {"key": "AU1L", "value": 0.05, "frame": 3, "k": 3, "frames": 24, "name": "p1", "path": "x.scr", "w": 64,
            "h": 48, "spp": 1, "px": [400, 300], "cam": cam, "on": False, "index": 0, "fps": 24, "loop": False,
            "seq": 1, "au": "AU1", "number": 70, "rho": 5.0, "theta": 0.0, "phi": 0.0, "to": 5, "do": "add",
            "symmetry": "OFF", "move": [0.0, 0.0, 0.0], "a": "p1", "b": "p1"}


def check_state(app):
    view = app.view()
    json.dumps(view, allow_nan=False)  # ValueError on a NaN or infinity anywhere in what the page gets
    assert np.isfinite(app.state.control_points()).all()
    for (au, side), length in app.state.zippers.lengths.items():
        assert 0.0 <= length <= app.state.rig.zipmax((au, side)) + 1e-12, (au, side, length)


def test_every_field_of_every_message_is_bounded(app):
    routes = {t: fn for t, fn in app.routes.items() if t not in SKIP}
    read = {t: fields_of(fn) for t, fn in routes.items()}
    assert sum(map(len, read.values())) > 30  # the fields were found
    good = valid(app)
    bugs, turn = [], 0
    for t, fields in sorted(read.items()):
        for field in sorted(fields):
            for i in range(PER_FIELD):  # the bad values in turn: each field gets PER_FIELD, all get each
                bad = BAD[(turn + i) % len(BAD)]
                app.handle({"t": t, **good, field: bad, "field": field})
                if app.errors:
                    bugs.append((t, field, repr(bad)[:20], app.errors[-1][:200]))
                    app.errors.clear()
            turn += PER_FIELD
        app.handle({"t": "stop"})  # a "play" that was accepted
    assert not bugs, bugs[:10]
    check_state(app)


def test_socket_text_with_nan_and_overflow(app):
    before = len(app.sent)
    for text in ['{"t": "set", "key": "AU1L", "value": NaN}', '{"t": "set", "key": "AU1L", "value": 1e999}',
                 '{"t": "frame", "k": -Infinity}', '{"t": "view", "cam": {"pos": [NaN, 0, 0]}}',
                 '{"t": "play", "fps": 1e308, "loop": false}', '{"t": "set", "key": "' + "x" * 60_000 + '"}',
                 '{"t": "set", "key": "AU1L", "value": 0.1' + "0" * 70_000 + "}", "[1, 2]", '{"t": 12}', "nul"]:
        app.on_message(None, text)
        assert not app.errors, (text[:60], app.errors)
    said = [json.loads(d) for s, d in app.sent[before:] if isinstance(d, str) and json.loads(d)["t"] == "note"]
    assert len(said) >= 10 and all(n["level"] == "error" for n in said)
    check_state(app)
