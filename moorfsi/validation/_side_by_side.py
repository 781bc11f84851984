"""Coupled runs of a validation side by side: each ``moorfsi run`` in its own process (one
NGSolve thread each), so two runs on a two-core machine take the wall time of one."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

from moorfsi.validation.registry import progress


def run_side_by_side(case_texts: dict[str, str], out_dir: Path, max_parallel: int | None = None,
                     resume: bool = False, skipped: list | None = None,
                     resumed: list | None = None) -> dict[str, int]:
    """Write each case text to ``out_dir/<label>/case.toml``, run them (output in
    ``out_dir/<label>/run``, log in ``run.log``) and return each run's exit status.

    ``max_parallel``: at most this many runs at once (the next starts when one ends; None:
    all at once).  ``resume``: a run whose folder already holds a finished run of the same
    case text is not run again (status 0 if it completed, 1 if it diverged: a serial run
    of the same case diverges again), so a validation stopped half-way and restarted only
    runs what is missing; the labels not run again are appended to ``skipped``.  A run of
    the same case text that was stopped (a kill, the end of a session) with a checkpoint is
    continued from it (``moorfsi run --resume``: the same series as an uninterrupted run),
    not started again; its label goes to ``resumed`` if given."""
    pending, status, continue_from_checkpoint = [], {}, set()
    for label, text in case_texts.items():
        folder = Path(out_dir) / label
        folder.mkdir(parents=True, exist_ok=True)
        # one NGSolve thread per run: the case's own threads key set, or one added
        has_threads = any(line.split("=")[0].strip() == "threads" for line in text.splitlines())
        text = replace_keys(text, {"threads": "1"}) if has_threads else \
            text.replace("[fluid]\n", "[fluid]\nthreads = 1\n", 1)
        case_file = folder / "case.toml"
        finished = finished_status(folder / "run") if resume else None
        if finished is not None and case_file.exists() and case_file.read_text() == text:
            status[label] = finished
            if skipped is not None:
                skipped.append(label)
            continue
        if (resume and case_file.exists() and case_file.read_text() == text
                and _has_checkpoint(folder / "run")):
            continue_from_checkpoint.add(label)
            if resumed is not None:
                resumed.append(label)
        else:
            case_file.write_text(text)
        pending.append(label)
    limit = len(pending) if max_parallel is None else max(1, int(max_parallel))
    running = {}
    with progress(f"{len(pending)} runs ({limit} at a time; each one's progress in its "
                  "run.log)", len(pending)) as advance:
        _run_pending(pending, running, status, limit, out_dir, continue_from_checkpoint, advance)
    return {label: status[label] for label in case_texts}


def _run_pending(pending, running, status, limit, out_dir, continue_from_checkpoint, advance) -> None:
    """Start the ``pending`` runs, at most ``limit`` at a time, until all have ended."""
    try:
        while pending or running:
            while pending and len(running) < limit:
                label = pending.pop(0)
                folder = Path(out_dir) / label
                log = open(folder / "run.log", "a" if label in continue_from_checkpoint else "w")
                command = [sys.executable, "-c", "import sys; from moorfsi.cli import main; sys.exit(main())",
                           "run", str(folder / "case.toml"), "--out", str(folder / "run")]
                if label in continue_from_checkpoint:
                    command.append("--resume")
                running[label] = (subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT), log)
            for label, (process, log) in list(running.items()):
                if process.poll() is not None:
                    status[label] = process.returncode
                    log.close()
                    del running[label]
                    advance()
            if running:
                time.sleep(0.5)
    finally:        # stopped (Ctrl-C, a kill): the runs stop too, not left running alone
        for process, log in running.values():
            if process.poll() is None:
                process.terminate()
                process.wait()
            log.close()


def _has_checkpoint(run_folder: Path) -> bool:
    """Whether ``run_folder`` holds a checkpoint of a run to continue."""
    from moorfsi.runs.driver import latest_checkpoint

    return run_folder.is_dir() and latest_checkpoint(run_folder) is not None


def finished_status(run_folder: Path) -> int | None:
    """The exit status of the run in ``run_folder`` if it finished (0: its run.json says
    complete, 1: diverged), None if it did not (or there is none)."""
    try:
        record = json.loads((run_folder / "run.json").read_text())
    except (OSError, ValueError):
        return None
    if record.get("complete"):
        return 0
    return 1 if record.get("diverged") else None


_TABLE_HEADER = re.compile(r"^\s*\[\[?\s*[A-Za-z0-9_.\-]+\s*\]\]?\s*(#.*)?$")


def replace_in_table(text: str, header: str, changes: dict[str, str], occurrence: int = 0) -> str:
    """The case text with each ``key = value`` line of ``changes`` set to its new value in
    the ``occurrence``-th table headed ``header`` (``"[waves]"``, ``"[[fluid.zones]]"``: 0 the
    first).  Raises KeyError naming the header or the key when it is not there."""
    lines = text.splitlines()
    starts = [i for i, line in enumerate(lines) if line.split("#")[0].strip() == header]
    if occurrence >= len(starts):
        raise KeyError(f"the case has {len(starts)} table(s) {header}, not {occurrence + 1}")
    start = starts[occurrence]
    # the next table header ends it (not a continuation line of an array, "[3.9, 0.27], ...")
    end = next((i for i in range(start + 1, len(lines)) if _TABLE_HEADER.match(lines[i])), len(lines))
    missing = set(changes)
    for i in range(start + 1, end):
        key = lines[i].split("=")[0].strip()
        if "=" in lines[i] and key in changes:
            lines[i] = f"{key} = {changes[key]}"
            missing.discard(key)
    if missing:
        raise KeyError(f"{header} (table {occurrence + 1}) has no key(s) {sorted(missing)}")
    return "\n".join(lines) + "\n"


def replace_keys(text: str, changes: dict[str, str]) -> str:
    """The case text with each ``key = value`` line of a key in ``changes`` set to its new
    value: a plain key in every table, a dotted one (``"fluid.tank.h_surface"``) in that
    table only (``[fluid.tank]``, or each ``[[...]]`` entry of that name)."""
    lines, table = [], ""
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("["):
            table = stripped.strip("[]").strip()
        key = line.split("=")[0].strip()
        qualified = f"{table}.{key}" if table else key
        for name in (qualified, key):
            if "=" in line and not stripped.startswith("#") and name in changes:
                line = f"{key} = {changes[name]}"
                break
        lines.append(line)
    return "\n".join(lines) + "\n"


def wall_text(wall: float | None, skipped: list, resumed: list = ()) -> str:
    """How long a validation's runs took (s), or which of them an earlier invocation had
    finished or begun (``wall`` None: this invocation did not time them whole)."""
    if wall is not None:
        return f"{wall:.0f} s wall"
    parts = []
    if skipped:
        parts.append(f"runs {skipped} finished by an earlier invocation (not rerun)")
    if resumed:
        parts.append(f"runs {list(resumed)} continued from an earlier invocation's checkpoints")
    return "; ".join(parts) + ", so no wall time here"
