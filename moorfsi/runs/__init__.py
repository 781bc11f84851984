"""Runs: one path from a case file to a results folder.

    case file --(moorfsi.case)--> validated Case --(moorfsi.build)--> physics objects
      --(a simulation of this package: steps() generator)--> moorfsi.runs.driver.drive
      --> CSV series appended as it goes, checkpoints, progress, plots and JSON at the end

:func:`run_case` is what ``moorfsi run`` calls.  Statics (a ``[mooring]`` case) run at
once; the time-stepped kinds ("mooring-dynamics", "moored-body", "fluid") go through
:func:`moorfsi.runs.driver.drive`, which checkpoints, resumes and stops cleanly.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
from pathlib import Path

from moorfsi.runs.driver import (EXIT_COMPLETE, EXIT_REFUSED, EXIT_SIGNAL, ResumeRefused,  # noqa: F401
                                 StopRequest, drive, read_run_json, write_run_json)


def check_output_folder(out_dir: Path) -> str | None:
    """Why ``out_dir`` cannot hold a run (None when it can): checked before any work.

    Covers an ``out_dir`` that is a file, one under a file, and one whose nearest existing
    folder cannot be written (tried by making and removing a temporary folder there, which
    also catches read-only file systems and root on them); nothing is left behind."""
    import tempfile

    out = Path(out_dir)
    for parent in [out, *out.parents]:
        if parent.exists() or parent.is_symlink():
            if not parent.is_dir():
                return (f"--out {out}: {parent} is a file, not a folder" if parent == out
                        else f"--out {out}: {parent} is a file, so no folder can be made under it")
            if not os.access(parent, os.W_OK | os.X_OK):
                return f"--out {out}: {parent} is not writable"
            try:
                os.rmdir(tempfile.mkdtemp(prefix=".moorfsi-probe-", dir=parent))
            except OSError as exc:
                return f"--out {out}: {parent} cannot be written ({exc.strerror or exc})"
            return None
    return None


@contextlib.contextmanager
def interrupt_stops_at_once():
    """SIGINT ends the process at once while inside (Netgen meshes in C++ without
    returning to Python, so a Python handler would only run when the mesh is done); there
    is nothing to checkpoint before the first step.  The driver installs its own handler
    for the stepping."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def case_differences(old, new, prefix: str = "") -> list[str]:
    """The keys whose values differ between two case dicts (``model_dump()``)."""
    changed = []
    if isinstance(old, dict) and isinstance(new, dict):
        for key in sorted(set(old) | set(new), key=str):
            where = f"{prefix}.{key}" if prefix else str(key)
            if key not in old or key not in new:
                changed.append(where)
            else:
                changed += case_differences(old[key], new[key], where)
    elif isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for k, (a, b) in enumerate(zip(old, new)):
            changed += case_differences(a, b, f"{prefix}.{k}")
    elif old != new:
        changed.append(prefix or "(the whole case)")
    return changed


#: the duration key of each time-stepped kind: a resume may lengthen it (extend the run)
DURATION_KEYS = {"fluid": "fluid.duration", "mooring-dynamics": "dynamics.duration",
                 "moored-body": "dynamics.duration"}


def _value_at(dumped: dict, key: str):
    for part in key.split("."):
        dumped = dumped[part]
    return dumped


def check_resume(case, out_dir: Path) -> bool:
    """Refuse (``ResumeRefused``) a resume of a folder that holds another case.  The one
    change allowed is a longer duration (``DURATION_KEYS``): the run is then extended from
    its last checkpoint (a complete run from its end), and True is returned."""
    from moorfsi.case import CaseError, load_case

    stored = Path(out_dir) / "case.toml"
    if not stored.exists():
        raise ResumeRefused(f"--resume: {out_dir} holds no case.toml of an earlier run")
    try:
        before = load_case(stored)
    except CaseError as error:
        raise ResumeRefused(f"--resume: the case stored in {stored} no longer loads: {error}") from None
    old_dump, new_dump = before.model_dump(), case.model_dump()
    changed = case_differences(old_dump, new_dump)
    # the checkpoint interval may change between a run and its resume
    changed = [key for key in changed if not key.startswith("output.")]
    duration_key = DURATION_KEYS.get(case.run_kind())
    extends = duration_key in changed
    if extends:
        old, new = _value_at(old_dump, duration_key), _value_at(new_dump, duration_key)
        if new < old:
            raise ResumeRefused(f"--resume refused: {duration_key} = {new:g} s is shorter than the "
                                f"{old:g} s of the run in {out_dir}; a resume can only lengthen a "
                                "run (to stop earlier, run it in a new folder)")
        changed.remove(duration_key)
    if changed:
        raise ResumeRefused(f"--resume refused: the case differs from the one run in {out_dir} "
                            f"at {', '.join(changed)}; run it in a new folder, or restore those "
                            "values" + (f" (a longer {duration_key} alone extends the run)"
                                        if duration_key else ""))
    return extends


def simulation_of(case, case_path: Path, threads: int = 1):
    """The time-stepped simulation of a case (None for statics)."""
    kind = case.run_kind()
    if kind == "mooring-dynamics":
        from moorfsi.runs.mooring_dynamics import MooringDynamicsRun

        return MooringDynamicsRun(case, Path(case_path).parent)
    if kind == "moored-body":
        from moorfsi.runs.moored_body import MooredBodyRun

        return MooredBodyRun(case, Path(case_path).parent)
    if kind == "fluid":
        from moorfsi.runs.fluid import FluidRun

        return FluidRun(case, Path(case_path).parent, threads)
    return None


def run_case(case, case_path: Path, out_dir: Path, *, console=None, resume: bool = False,
             checkpoint_every: float | None = None) -> int:
    """Run a validated case into ``out_dir``; returns the exit status (0 complete, 1
    diverged or failed, 2 refused, 130/143 stopped by SIGINT/SIGTERM with a checkpoint).
    ``checkpoint_every`` (wall seconds) overrides the case's ``[output]`` interval."""
    kind = case.run_kind()
    out = Path(out_dir)
    if kind == "fluid":
        return _run_fluid(case, case_path, out, console, resume, checkpoint_every)
    extends = False
    if resume:
        extends = check_resume(case, out)
        if read_run_json(out).get("complete") and not extends:
            if console is not None:
                console.print(f"{out}: the run is already complete")
            return EXIT_COMPLETE
    out.mkdir(parents=True, exist_ok=True)
    if not resume or extends:
        _store_case(case_path, out, extends, console)
    from moorfsi.runs.statics import run_mooring_statics

    if not case.bodies:     # the quasi-static system has one body: not for [[bodies]]
        run_mooring_statics(case, case_path, out, console=console)
    with StopRequest() as stop:
        simulation = simulation_of(case, case_path)
    if stop.signal is not None:
        return _stopped_while_building(stop.signal, out, console)
    if simulation is None:
        write_run_json(out, complete=True, series=[], kind=kind)
        return EXIT_COMPLETE
    return _drive(simulation, case, case_path, out, console, resume, checkpoint_every, kind)


def _store_case(case_path, out: Path, extends: bool, console) -> None:
    """The case as run, in ``out/case.toml`` (a later resume compares with it); when a
    resume lengthens the run, the new duration replaces the stored case."""
    shutil.copyfile(case_path, out / "case.toml")
    if extends and console is not None:
        console.print(f"{out}: extending the run to the new duration (from its last checkpoint)")


def _stopped_while_building(signum, out, console, write=True) -> int:
    """A SIGINT/SIGTERM that came while the case was being built: nothing has been stepped,
    so there is no checkpoint; say so and exit with the signal's status."""
    if write:
        write_run_json(out, complete=False, series=[])
    if console is not None:
        console.print(f"[yellow]stopped[/yellow] by {signal.Signals(signum).name} before the first "
                      "step (while building the case); nothing to resume: run it again")
    return EXIT_SIGNAL.get(signum, 130)


def _drive(simulation, case, case_path, out, console, resume, checkpoint_every, kind, **mpi):
    every = case.output.checkpoint_every if checkpoint_every is None else checkpoint_every
    clock = case.output.checkpoint_clock if checkpoint_every is None else "wall"
    if mpi.get("is_root", True):
        write_run_json(out, kind=kind)
    simulation.attach(out, console)
    command = f"moorfsi run {case_path} --out {out} --resume"
    return drive(simulation, out, resume=resume, checkpoint_every=every, checkpoint_clock=clock,
                 console=console, description=kind, resume_command=command, **mpi)


def _run_fluid(case, case_path, out, console, resume, checkpoint_every) -> int:
    """The fluid run on NGSolve's threads (``fluid.threads``; default the free cores, one per
    process under ``mpirun``), every rank stepping its part of the mesh."""
    import ngsolve

    from moorfsi.fluid import parallel

    root = parallel.is_root()
    extends = False
    if resume:
        extends = check_resume(case, out)
        if read_run_json(out).get("complete") and not extends:
            if console is not None and root:
                console.print(f"{out}: the run is already complete")
            return EXIT_COMPLETE
    from moorfsi.runs.threads import choose_threads

    threads, reason = choose_threads(case.fluid.threads, parallel.launched_size())
    if root and console is not None:
        console.print(f"NGSolve threads: {reason}", markup=False)
    ngsolve.SetNumThreads(threads)
    with parallel.abort_on_error(), ngsolve.TaskManager():
        status = (console.status("meshing and initialising the tank (Ctrl-C stops at once) ...")
                  if root and console else None)
        if status is not None:
            status.start()
        try:
            with interrupt_stops_at_once():
                simulation = simulation_of(case, case_path, threads)
            simulation.threads_reason = reason
        finally:
            if status is not None:
                status.stop()
        # the folder only once the tank is built: a case refused while building (a gauge
        # outside the tank, a wave that cannot be made) leaves nothing under --out
        if root:
            out.mkdir(parents=True, exist_ok=True)
            if not resume or extends:
                _store_case(case_path, out, extends, console)
        mpi = {}
        if parallel.is_distributed(simulation.solver.mesh):
            comm = simulation.solver.mesh.comm
            mpi = {"is_root": root, "rank_suffix": f".rank{comm.rank}",
                   "agree": lambda flags: parallel.any_rank(flags, simulation.solver.mesh)}
        return _drive(simulation, case, case_path, out, console if root else None, resume,
                      checkpoint_every, "fluid", **mpi)
