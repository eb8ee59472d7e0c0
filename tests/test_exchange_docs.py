"""docs/interop.md stays true: its ARKit table is the code's."""

import re
from pathlib import Path

from facerender.exchange.arkit import ARKIT_TABLE

DOC = Path(__file__).resolve().parents[1] / "docs" / "interop.md"


def test_arkit_table_matches_the_code():
    rows = {}
    for line in DOC.read_text().splitlines():
        m = re.match(r"\| (\d+) [^|]+\| ([^|]+)\|", line)
        if m:
            rows[int(m[1])] = [n.strip().split(" ")[0] for n in m[2].split(",")]
    code = {}
    for number, name, _ in ARKIT_TABLE:
        code.setdefault(number, []).append(name)
    assert rows == code
