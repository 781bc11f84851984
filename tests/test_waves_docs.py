"""The tour in docs/waves.md runs as printed."""

import re
from pathlib import Path

DOC = Path(__file__).resolve().parents[1] / "docs" / "waves.md"


def test_docs_tour_runs(capsys):
    code = re.findall(r"```python\n(.*?)```", DOC.read_text(), re.S)
    assert code
    for block in code:
        exec(compile(block, str(DOC), "exec"), {})
