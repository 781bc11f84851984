"""Coupled runs of a validation side by side: each ``moorfsi run`` in its own process (one
NGSolve thread each), so two runs on a two-core machine take the wall time of one."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path


def run_side_by_side(case_texts: dict[str, str], out_dir: Path) -> dict[str, int]:
    """Write each case text to ``out_dir/<label>/case.toml``, run them all at once (output in
    ``out_dir/<label>/run``, log in ``run.log``) and return each run's exit status."""
    processes = {}
    for label, text in case_texts.items():
        folder = Path(out_dir) / label
        folder.mkdir(parents=True, exist_ok=True)
        # one NGSolve thread per run: the case's own threads key set, or one added
        has_threads = any(line.split("=")[0].strip() == "threads" for line in text.splitlines())
        text = replace_keys(text, {"threads": "1"}) if has_threads else \
            text.replace("[fluid]\n", "[fluid]\nthreads = 1\n", 1)
        (folder / "case.toml").write_text(text)
        log = open(folder / "run.log", "w")
        command = [sys.executable, "-c", "import sys; from moorfsi.cli import main; sys.exit(main())",
                   "run", str(folder / "case.toml"), "--out", str(folder / "run")]
        processes[label] = (subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT), log)
    status = {}
    try:
        for label, (process, log) in processes.items():
            status[label] = process.wait()
            log.close()
    finally:        # stopped (Ctrl-C, a kill): the runs stop too, not left running alone
        for process, log in processes.values():
            if process.poll() is None:
                process.terminate()
                process.wait()
            log.close()
    return status


def replace_keys(text: str, changes: dict[str, str]) -> str:
    """The case text with each ``key = value`` line of a key in ``changes`` set to its new
    value (every table's; the keys used are unique in the cases this serves)."""
    lines = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        lines.append(f"{key} = {changes[key]}" if "=" in line and key in changes else line)
    return "\n".join(lines) + "\n"
