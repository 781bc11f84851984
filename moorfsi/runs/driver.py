"""One driver for every time-stepped run: build, step generator, consumers.

A *simulation* (``moorfsi.runs.mooring_dynamics``, ``.moored_body``, ``.fluid``) offers

- ``series``: ``{relative CSV path: header}``, the time series it writes;
- ``duration`` (s) and ``time`` (s, now);
- ``steps()``: a generator that advances the physics and yields, after each step, a dict
  ``{CSV path: [rows]}`` of the rows to append (often empty);
- ``snapshot()`` / ``restore(state)``: its whole state as a nested dict of arrays and
  numbers (the integrators' snapshots plus its own counters);
- ``finish(out_dir, console)``: plots and the JSON summary, made from the CSV files (so a
  resumed run gets them whole);
- optionally ``float_format`` (default ``".10g"``): how the series print floats.

:func:`drive` consumes the generator: it appends and flushes the rows, shows a progress
bar, writes checkpoints (every ``checkpoint_every`` wall seconds, or simulated seconds),
keeps the last two (the last of a complete run is its final state, so that a resume with
a longer duration extends it), and stops cleanly on SIGINT and SIGTERM at the end of the
current step with a checkpoint and the command that resumes.  A step that diverges
(:class:`~moorfsi.errors.DivergenceError`) stops the run with its diagnosis; the rows
written so far stay and the last good state is written to ``checkpoints/diverged.npz``.

Folder layout (``DIR`` = ``--out``)::

    DIR/case.toml             the case as run (a resume compares the new case with it)
    DIR/run.json              {"complete": bool, "series": [...], "kind", "checkpoint", ...}
    DIR/checkpoints/checkpoint-NNNNNN.npz   the last two; the series' byte lengths inside
    DIR/*.csv, plots, JSON    the simulation's outputs

Exit statuses: 0 complete, 1 diverged, 130 after SIGINT, 143 after SIGTERM.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import time as wall_clock
from pathlib import Path

from moorfsi.errors import DivergenceError
from moorfsi.io.checkpoint import read_checkpoint, write_checkpoint
from moorfsi.io.series import SeriesWriter

EXIT_COMPLETE, EXIT_DIVERGED, EXIT_REFUSED = 0, 1, 2
EXIT_SIGNAL = {signal.SIGINT: 130, signal.SIGTERM: 143}
#: checkpoints kept (the newest ones)
KEEP_CHECKPOINTS = 2
#: default checkpoint interval: every 5 wall-clock minutes
DEFAULT_CHECKPOINT_EVERY_S = 300.0


class ResumeRefused(ValueError):
    """``--resume`` cannot continue this folder; the message says why."""


def write_run_json(out_dir: Path, **fields) -> None:
    """Update ``run.json`` atomically (fields merged into what is there)."""
    path = Path(out_dir) / "run.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    data.update(fields)
    temporary = path.with_name("run.json.tmp")
    temporary.write_text(json.dumps(data, indent=2) + "\n")
    os.replace(temporary, path)


def read_run_json(out_dir: Path) -> dict:
    path = Path(out_dir) / "run.json"
    return json.loads(path.read_text()) if path.exists() else {}


def checkpoint_paths(out_dir: Path, rank_suffix: str = "") -> list[Path]:
    """The checkpoints of a run folder (of one MPI rank: ``rank_suffix``), oldest first."""
    return sorted((Path(out_dir) / "checkpoints").glob(f"checkpoint-[0-9]*{rank_suffix}.npz"))


def latest_checkpoint(out_dir: Path, rank_suffix: str = "") -> Path | None:
    paths = checkpoint_paths(out_dir, rank_suffix)
    return paths[-1] if paths else None


class StopRequest:
    """SIGINT/SIGTERM handlers that only note the signal (the loop stops after the step);
    a second signal falls back to the default behaviour (stop at once)."""

    def __init__(self):
        self.signal = None
        self._previous = {}

    def __enter__(self):
        for sig in EXIT_SIGNAL:
            with contextlib.suppress(ValueError):   # not the main thread: no handlers
                self._previous[sig] = signal.signal(sig, self._note)
        return self

    def _note(self, signum, frame):
        self.signal = signum
        for sig, handler in self._previous.items():   # a second one stops at once
            signal.signal(sig, handler)

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        return False


def _progress(console, description: str, total: float, disable: bool):
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(TextColumn(description), BarColumn(),
                    TextColumn("t = {task.completed:.4g} / {task.total:.4g} s"),
                    TimeRemainingColumn(), console=console, disable=disable, transient=False)


def drive(simulation, out_dir: Path, *, resume: bool = False,
          checkpoint_every: float = DEFAULT_CHECKPOINT_EVERY_S, checkpoint_clock: str = "wall",
          console=None, description: str = "run", resume_command: str = "",
          agree=None, is_root: bool = True, rank_suffix: str = "") -> int:
    """Run ``simulation`` to its duration in ``out_dir``; returns the exit status.

    ``checkpoint_clock``: "wall" (``checkpoint_every`` in wall-clock seconds) or
    "simulated" (in simulated seconds).  ``agree(flags) -> flags``: under MPI, makes every
    process take the same decisions (checkpoint now, stop now; a logical or over ranks);
    ``is_root``: this process writes the series and run.json; ``rank_suffix``: added to
    checkpoint file names (each rank saves its own part).
    """
    out = Path(out_dir)
    checkpoints = out / "checkpoints"
    checkpoints.mkdir(parents=True, exist_ok=True)
    float_format = getattr(simulation, "float_format", ".10g")
    writers = {name: SeriesWriter(out / name, header, float_format)
               for name, header in simulation.series.items()}
    number = 0
    if resume:
        path = latest_checkpoint(out, rank_suffix)
        if path is None:
            raise ResumeRefused(f"{out}: no checkpoint under {checkpoints} to resume from; "
                                "run again without --resume")
        saved = read_checkpoint(path)
        simulation.restore(saved["simulation"])
        for name, writer in writers.items():
            if is_root:
                writer.open(resume_bytes=int(saved["series_bytes"][_key(name)]))
        number = int(saved["number"])
    elif is_root:
        for writer in writers.values():
            writer.open()
    if is_root:
        write_run_json(out, complete=False, series=sorted(writers))
    agree = agree or (lambda flags: flags)

    def checkpoint(target: Path | None = None) -> Path:
        nonlocal number
        sizes = {_key(name): writer.sync() if is_root else 0 for name, writer in writers.items()}
        if target is None:
            number += 1
            target = checkpoints / f"checkpoint-{number:06d}{rank_suffix}.npz"
        write_checkpoint(target, {"simulation": simulation.snapshot(), "series_bytes": sizes,
                                  "number": number, "time": float(simulation.time)})
        if target.name.startswith("checkpoint-"):
            for old in checkpoint_paths(out, rank_suffix)[:-KEEP_CHECKPOINTS]:
                old.unlink(missing_ok=True)
            if is_root:
                write_run_json(out, checkpoint=str(target.relative_to(out)))
        return target

    status = EXIT_COMPLETE
    last_wall, last_simulated = wall_clock.monotonic(), simulation.time
    with StopRequest() as stop, _progress(console, description, simulation.duration,
                                           disable=not is_root or console is None) as progress:
        task = progress.add_task("run", total=simulation.duration, completed=simulation.time)
        try:
            for rows in simulation.steps():
                for name, new_rows in rows.items():
                    if is_root:
                        for row in new_rows:
                            writers[name].append(row)
                        writers[name].flush()
                progress.update(task, completed=simulation.time)
                if checkpoint_clock == "wall":
                    due = wall_clock.monotonic() - last_wall >= checkpoint_every
                else:
                    due = simulation.time - last_simulated >= checkpoint_every - 1e-12
                due, stopping = agree([due, stop.signal is not None])
                if stopping:
                    path = checkpoint()
                    status = EXIT_SIGNAL.get(stop.signal, 130)
                    if is_root and console is not None:
                        name = "SIGINT" if status == 130 else "SIGTERM"
                        console.print(f"[yellow]stopped[/yellow] by {name} at t = "
                                      f"{simulation.time:.6g} s; checkpoint {path}")
                        if resume_command:
                            console.print(f"resume with: {resume_command}")
                    break
                if due:
                    checkpoint()
                    last_wall, last_simulated = wall_clock.monotonic(), simulation.time
            if status == EXIT_COMPLETE:
                # the final state, from which a resume with a longer duration extends the run
                checkpoint()
        except DivergenceError as error:
            status = EXIT_DIVERGED
            if error.state is not None:
                # the simulation itself is at its last good state (the integrator restored it)
                path = checkpoint(checkpoints / f"diverged{rank_suffix}.npz")
            else:
                path = None
            if is_root:
                write_run_json(out, diverged=str(error), diagnosis=error.diagnosis,
                               diverged_state=None if path is None else str(path.relative_to(out)))
                if console is not None:
                    console.print(f"[red]diverged[/red]: {error}")
                    if error.diagnosis and error.diagnosis != str(error):
                        console.print(f"  {error.diagnosis}")
                    if path is not None:
                        console.print(f"  the last good state is in {path}; the rows written so "
                                      "far are kept")
        finally:
            for writer in writers.values():
                writer.close()
    if status == EXIT_COMPLETE:
        if is_root:
            simulation.finish(out, console)
            write_run_json(out, complete=True)
    return status


def _key(name: str) -> str:
    """A series path as a checkpoint key (no '/')."""
    return name.replace("/", "|")
