"""The validation contract (docs/architecture.md, "The validation contract").

A case is a function ``case(ctx: ValidationContext) -> dict[str, Metric]`` registered
with ``@validation_case("name", "one-line description")``.  It writes its plots and CSV
files into ``ctx.out_dir`` and returns its metrics; the runner adds ``report.md`` and
``metrics.json`` (``{"case", "moorfsi_version", "wall_time_s", "processes", "metrics"}``).
"""

from __future__ import annotations

import contextlib
import importlib
import json
import math
import pkgutil
import time
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Callable

import moorfsi


#: the console of ``moorfsi validate`` (set by the command): a validation's long loops show
#: a progress bar on it (``progress``); None (tests, ``run_validation`` from Python): none
PROGRESS_CONSOLE = None


@contextlib.contextmanager
def progress(description: str, total: float):
    """A progress bar of ``total`` units (steps) on ``PROGRESS_CONSOLE``; yields
    ``advance(n=1)``.  Without a console, ``advance`` does nothing."""
    if PROGRESS_CONSOLE is None:
        yield lambda n=1: None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(TextColumn(f"  {description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                  console=PROGRESS_CONSOLE, transient=True) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n=1: bar.advance(task, n)


@dataclass
class Metric:
    """One measured number, its reference, where the reference comes from, and the goal.

    ``met`` is ``None`` where the issue sets no pass/fail goal for the number.
    """

    value: Any
    reference: Any = None
    source: str = ""
    goal: str = ""
    met: bool | None = None
    unit: str = ""

    def as_json(self) -> dict:
        def clean(x):
            if isinstance(x, float) and not math.isfinite(x):
                return None
            if hasattr(x, "tolist"):
                return x.tolist()
            if isinstance(x, (list, tuple)):
                return [clean(v) for v in x]
            return x

        out = {"value": clean(self.value), "reference": clean(self.reference),
               "source": self.source, "goal": self.goal, "met": self.met}
        if self.unit:
            out["unit"] = self.unit
        return out


@dataclass
class ValidationContext:
    """What a case gets: where to write, and whether to run the quick (coarse) version."""

    name: str
    out_dir: Path
    quick: bool = False
    notes: list[str] = field(default_factory=list)
    #: processes the case ran on (a case that runs its parts side by side sets it)
    processes: int = 1

    def note(self, text: str) -> None:
        """Add a paragraph to the case's report.md."""
        self.notes.append(text)

    @staticmethod
    def reference_path(filename: str) -> Path:
        """Path of a reference file shipped in ``moorfsi/validation/data``."""
        return Path(str(resources.files("moorfsi.validation") / "data" / filename))

    @staticmethod
    def case_path(filename: str) -> Path:
        """Path of a validation case file shipped in ``moorfsi/validation/cases``."""
        return Path(str(resources.files("moorfsi.validation") / "cases" / filename))


@dataclass
class _Case:
    name: str
    description: str
    function: Callable[[ValidationContext], dict[str, Metric]]


_CASES: dict[str, _Case] = {}


def validation_case(name: str, description: str):
    """Register a validation case under ``name`` (the name used by ``moorfsi validate``)."""

    def decorate(function):
        if name in _CASES and _CASES[name].function is not function:
            raise ValueError(f"validation case {name!r} registered twice")
        _CASES[name] = _Case(name, description, function)
        return function

    return decorate


def _discover() -> None:
    package = importlib.import_module("moorfsi.validation")
    for module in pkgutil.iter_modules(package.__path__):
        if module.name.startswith("_") or module.name == "registry":
            continue
        importlib.import_module(f"moorfsi.validation.{module.name}")


def available_cases() -> dict[str, str]:
    """Names and one-line descriptions of every registered case, sorted by name."""
    _discover()
    return {name: _CASES[name].description for name in sorted(_CASES)}


def run_validation(name: str, out_dir: str | Path = "validation", quick: bool = False) -> dict:
    """Run one case, write ``out_dir/name/{report.md,metrics.json}`` and return the metrics dict."""
    _discover()
    if name not in _CASES:
        known = ", ".join(sorted(_CASES))
        raise KeyError(f"unknown validation case {name!r}; known cases: {known}")
    case = _CASES[name]
    case_dir = Path(out_dir) / name
    case_dir.mkdir(parents=True, exist_ok=True)
    ctx = ValidationContext(name=name, out_dir=case_dir, quick=quick)
    start = time.perf_counter()
    metrics = case.function(ctx)
    wall = time.perf_counter() - start
    result = {
        "case": name,
        "moorfsi_version": moorfsi.__version__,
        "wall_time_s": round(wall, 3),
        "processes": ctx.processes,
        "quick": quick,
        "metrics": {key: metric.as_json() for key, metric in metrics.items()},
    }
    (case_dir / "metrics.json").write_text(json.dumps(result, indent=2) + "\n")
    (case_dir / "report.md").write_text(_report(case, result, ctx))
    return result


def _report(case: _Case, result: dict, ctx: ValidationContext) -> str:
    lines = [f"# {case.name}", "", case.description, "",
             f"moorfsi {result['moorfsi_version']}, wall time {result['wall_time_s']:.2f} s"
             + (", quick run" if ctx.quick else ""), "",
             "| metric | value | reference | source | goal | met |",
             "|---|---|---|---|---|---|"]
    for key, m in result["metrics"].items():
        value = m["value"]
        if isinstance(value, float):
            value = f"{value:.6g}"
        reference = m["reference"]
        if isinstance(reference, float):
            reference = f"{reference:.6g}"
        met = {True: "yes", False: "NO", None: "-"}[m["met"]]
        lines.append(f"| {key} | {value} | {reference} | {m['source']} | {m['goal']} | {met} |")
    lines.append("")
    for note in ctx.notes:
        lines += [note, ""]
    figures = sorted(p.name for p in ctx.out_dir.glob("*.png"))
    for fig in figures:
        lines += [f"![{fig}]({fig})", ""]
    return "\n".join(lines)
