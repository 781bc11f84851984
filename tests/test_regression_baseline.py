"""Issue 12 item 1: every example case in ``cases/`` and every ``moorfsi validate`` case
gives the same numbers as before the restructuring.

The numbers were recorded from commit ba7ccf6 by ``tests/regression/record_baseline.py``
into ``tests/regression/baseline.json`` (see that script for what is recorded and what is
left out: wall-clock timings and version strings).  Each entry is re-run here through the
public command line, in-process (``moorfsi.cli.main([...])``), into ``tmp_path``, with the
same shortened case files as the recording, and every recorded number is compared:

* tolerance ``|new - recorded| <= max(1e-10 |recorded|, 1e-12 * M, q)`` where ``M`` is the
  largest magnitude in the recorded value's column (CSV column, JSON array, npz array, the
  numbers of a VTK file; a JSON scalar is its own column), and ``q`` is one unit in the last
  digit the file prints the value with (0 for JSON and npz, which hold full doubles; e.g.
  ``1e-9 |recorded|`` at most for the ``%.10g`` CSV columns): the file itself carries no
  more digits, and a change in the 17th digit may flip the 10th when it is printed;
* summaries of long columns (sum and sum of magnitudes) additionally allow ``n * 1e-12 * M``
  and ten such last-digit flips;
* row counts, array shapes, booleans, nulls and text columns exactly;
* the return code of the command exactly.

Files, JSON keys and CSV columns that a new run writes in addition to the recorded ones
are ignored; a recorded one that is missing fails the test, naming the entry, file and key.

Fluid runs: the shortened ``run`` of cases/fluid_sloshing.toml and cases/fluid_wave_tank.toml
(``fluid.threads = 1``) were each run twice on ba7ccf6 and agreed bit for bit (largest
spread 0), so they use the same 1e-10 (``FLUID_RTOL`` in the recording script).  The fluid
validations (still-water, sloshing, wave-tank) take many minutes even with ``--quick``; those
recorded are ``slow`` entries (``validate wave-tank`` runs NGSolve on all cores itself, its
run-to-run spread was not measured).

``MOORFSI_REGRESSION_BASELINE=FILE`` compares against another recording than
``tests/regression/baseline.json``.

Run from the repository root with ``python -m pytest`` (``python -m`` puts this checkout
first on ``sys.path``); the slow entries (full-length runs, fluid runs) with ``-m slow``.
"""

from __future__ import annotations

import importlib.util
import json
import os
import sys
from pathlib import Path

import pytest

_SCRIPT = Path(__file__).parent / "regression" / "record_baseline.py"
_spec = importlib.util.spec_from_file_location("record_baseline", _SCRIPT)
rb = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("record_baseline", rb)
_spec.loader.exec_module(rb)

# MOORFSI_REGRESSION_BASELINE: compare against another recording (e.g. a perturbed copy)
BASELINE = json.loads(Path(os.environ.get("MOORFSI_REGRESSION_BASELINE", rb.BASELINE)).read_text())
RECORDED = BASELINE["entries"]


def _entry(name: str) -> "rb.Entry":
    rec = RECORDED[name]
    return rb.Entry(name, rec["command"], rec["target"], extra=rec["extra"],
                    modify=rec["modify"], slow=name in rb.SLOW, rtol=rb.rtol_for(name))


def _params():
    return [pytest.param(name, marks=[pytest.mark.slow] if name in rb.SLOW else [], id=name)
            for name in RECORDED]


@pytest.mark.parametrize("name", _params())
def test_regression_baseline(name, tmp_path):
    from moorfsi.cli import main

    entry = _entry(name)
    rec = RECORDED[name]
    argv, out = entry.argv(tmp_path)
    rc = main(argv)
    assert rc == rec["returncode"], (
        f"{name}: `moorfsi {' '.join(argv)}` returned {rc}, recorded {rec['returncode']}")
    new = rb.extract(out) if out.exists() else {}
    problems = rb.compare_files(rec["files"], new, entry.rtol, name)
    shown = "\n".join(problems[:40])
    more = f"\n... and {len(problems) - 40} more" if len(problems) > 40 else ""
    assert not problems, (f"{name}: {len(problems)} recorded value(s) missing or different "
                          f"from the baseline of {BASELINE['recorded_from']['commit'][:7]} "
                          f"(rtol {entry.rtol:g}):\n{shown}{more}")


def test_every_recorded_validation_is_still_listed(capsys, monkeypatch):
    """``moorfsi validate --list`` still names every validation case that was recorded."""
    from moorfsi.cli import main

    monkeypatch.setenv("COLUMNS", "1000")
    assert main(["validate", "--list"]) == 0
    listed = {line.split()[0] for line in capsys.readouterr().out.splitlines() if line.strip()}
    missing = sorted(set(BASELINE["validation_names"]) - listed)
    assert not missing, f"validation case(s) recorded but no longer listed: {missing}"


def test_every_example_case_is_recorded():
    """Every case file in cases/ has at least one recorded entry."""
    targets = {rec["target"] for rec in RECORDED.values()}
    cases = sorted(p.relative_to(rb.REPO).as_posix() for p in (rb.REPO / "cases").iterdir()
                   if p.suffix in (".toml", ".dat"))
    missing = [c for c in cases if c not in targets]
    assert not missing, (f"case file(s) without a recorded baseline: {missing} "
                         "(python tests/regression/record_baseline.py --only NAME)")
