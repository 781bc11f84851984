"""The README's Python examples run as printed."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)


def test_readme_has_examples_for_each_part():
    text = README.read_text()
    assert len(BLOCKS) >= 5
    for section in ("### Mooring statics", "### Mooring dynamics", "### Rigid bodies",
                    "### Waves", "### Two-phase flow"):
        assert section in text


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_example_runs(index, monkeypatch):
    monkeypatch.chdir(README.parent)
    namespace = {}
    exec(compile(BLOCKS[index], f"README.md block {index}", "exec"), namespace)
    assert len(namespace) > 1  # the example defined the objects it talks about
