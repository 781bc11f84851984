"""The ``moorfsi`` command: run, check and validate cases.

    moorfsi run [CASE.toml] [--out DIR] [--resume] [--checkpoint-every WALL_SECONDS]
                                          run a case (the built-in default without CASE)
    moorfsi check CASE.toml               validate a case file only
    moorfsi validate NAME [--quick]       run a thesis validation case (``--list`` names them)
    moorfsi waves CASE.toml [--out DIR]   plot the [waves] of a case: gauges, spectrum, profiles
    moorfsi rao CASE.toml [--periods A:B:N]  RAOs and natural periods of a potential-flow body
"""

from __future__ import annotations

import argparse
import json
import sys
from importlib import resources
from pathlib import Path

DEFAULT_CASE = "mooring_statics_oc4.toml"


def default_case_path() -> Path:
    """The built-in default case (a three-line mooring statics case)."""
    return Path(str(resources.files("moorfsi") / "cases" / DEFAULT_CASE))


def _is_moordyn(path) -> bool:
    """A MoorDyn input file: named ``*.dat``, or laid out like one (is_moordyn_file)."""
    from moorfsi.mooring.moordyn_input import is_moordyn_file

    return Path(path).suffix.lower() == ".dat" or is_moordyn_file(path)


def _console():
    from rich.console import Console

    return Console(highlight=False)


def _load(path: str | None):
    from moorfsi.case import load_case

    case_path = Path(path) if path else default_case_path()
    return case_path, load_case(case_path)


#: what a failed computation raises (CableDivergenceError is a RuntimeError; numpy's
#: LinAlgError and ArithmeticError from singular or overflowing inputs)
def _failures():
    import numpy as np

    return (ValueError, RuntimeError, ArithmeticError, np.linalg.LinAlgError)


def _run_moordyn(args) -> int:
    """``moorfsi run FILE.dat``: statics (static.json) and, with TMax, ANCF dynamics.
    A refused file or output folder exits 1 with nothing written."""
    from moorfsi.errors import DivergenceError
    from moorfsi.mooring.moordyn_input import read_moordyn
    from moorfsi.runs import ResumeRefused, check_output_folder
    from moorfsi.runs.moordyn import run_moordyn_file

    out_dir = Path(args.out) if args.out else Path("results") / Path(args.case).stem
    problem = check_output_folder(out_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 1
    try:
        read_moordyn(args.case)          # a bad file is reported before anything is written
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    console = _console()
    try:
        result = run_moordyn_file(args.case, out_dir, console=console, resume=args.resume,
                                  checkpoint_every=args.checkpoint_every or 300.0)
    except ResumeRefused as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except (*_failures(), DivergenceError) as exc:
        print(f"error: {args.case}: {exc}", file=sys.stderr)
        return 1
    for line_id, line in result["lines"].items():
        console.print(f"line {line_id}: fairlead tension {line['fairlead_tension_N']:.6g} N, "
                      f"anchor tension {line['anchor_tension_N']:.6g} N")
    console.print(f"wrote {out_dir / 'static.json'}")
    return result["exit_status"]


def _sizes_refused(case, case_path) -> bool:
    """Print the size estimates' errors and warnings (before any meshing); True to refuse."""
    from moorfsi.build.estimate import size_problems

    try:
        errors, warnings = size_problems(case, base_dir=Path(case_path).parent if case_path else None)
    except (ValueError, OSError) as error:      # a body's file missing or unreadable
        print(f"error: {case_path}: {error}", file=sys.stderr)
        return True
    for warning in warnings:
        print(f"warning: {case_path}: {warning}", file=sys.stderr)
    for error in errors:
        print(f"error: {case_path}: {error}", file=sys.stderr)
    return bool(errors)


def command_check(args) -> int:
    """Exit 0 for a case ``moorfsi run`` (or, waves only, ``moorfsi waves``) accepts; 2 for
    a refused case file, 1 for a refused MoorDyn file."""
    from moorfsi.case import CaseError
    if args.case and _is_moordyn(args.case):
        from moorfsi.mooring.moordyn_input import read_moordyn

        try:
            model = read_moordyn(args.case)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        _console().print(f"[green]ok[/green]: {args.case} is a valid MoorDyn file "
                         f"({len(model.lines)} lines)")
        return 0
    try:
        case_path, case = _load(args.case)
    except CaseError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if case.run_kind() is None and case.waves is None:
        print(f"error: {case_path}: nothing to run: the case has no [mooring], [fluid] or "
              "[waves] section", file=sys.stderr)
        return 2
    if _sizes_refused(case, case_path):
        return 2
    what = (f"a valid case file ({case.run_kind()})" if case.run_kind() is not None else
            "a valid case file for `moorfsi waves` (no [mooring] or [fluid]: `moorfsi run` "
            "has nothing to run)")
    _console().print(f"[green]ok[/green]: {case_path} ({case.name}) is {what}")
    return 0


def command_run(args) -> int:
    from moorfsi.case import CaseError
    from moorfsi.runs import ResumeRefused, check_output_folder, run_case

    if args.case and _is_moordyn(args.case):
        return _run_moordyn(args)
    try:
        case_path, case = _load(args.case)
    except CaseError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if case.run_kind() is not None and _sizes_refused(case, case_path):
        return 2
    out_dir = Path(args.out) if args.out else Path("results") / case.name
    problem = check_output_folder(out_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    from moorfsi.fluid.parallel import launched_size

    if launched_size() > 1 and case.run_kind() != "fluid":
        print(f"error: {case_path}: only [fluid] cases run under mpirun; run without mpirun",
              file=sys.stderr)
        return 2
    if case.run_kind() is None:
        print(f"error: {case_path}: nothing to run: the case has no [mooring] or [fluid] "
              "section", file=sys.stderr)
        return 2
    if args.checkpoint_every is not None and not args.checkpoint_every > 0:
        print(f"error: --checkpoint-every = {args.checkpoint_every}: give a positive number of "
              "wall-clock seconds", file=sys.stderr)
        return 2
    try:
        return run_case(case, case_path, out_dir, console=_console(), resume=args.resume,
                        checkpoint_every=args.checkpoint_every)
    except ResumeRefused as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except (ValueError, RuntimeError) as exc:
        print(f"error: {case_path}: {exc}", file=sys.stderr)
        return 1


def command_waves(args) -> int:
    from moorfsi.case import CaseError
    from moorfsi.build import WaveInputError
    from moorfsi.runs.waves_run import waves_command

    try:
        case_path, case = _load(args.case)
    except CaseError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if case.waves is None:
        print(f"error: {case_path}: the case has no [waves] table", file=sys.stderr)
        return 2
    out_dir = Path(args.out) if args.out else Path("results") / case.name
    from moorfsi.runs import check_output_folder

    problem = check_output_folder(out_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    try:
        paths = waves_command(case.waves, case.environment.depth, out_dir,
                              gravity=case.environment.gravity, base_dir=case_path.parent)
    except WaveInputError as exc:
        print(f"error: {case_path}: {exc}", file=sys.stderr)
        return 1
    console = _console()
    for path in paths:
        console.print(f"wrote {path}")
    return 0


def command_rao(args) -> int:
    from moorfsi.case import CaseError

    try:
        case_path, case = _load(args.case)
    except CaseError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if case.hydrodynamics != "potential" or case.body is None or case.bodies:
        print(f"error: {case_path}: rao needs hydrodynamics = \"potential\" and a single [body] "
              f"(the case has hydrodynamics = {case.hydrodynamics!r}"
              f"{', [[bodies]]' if case.bodies else ''}{'' if case.body is not None else ', no [body]'})",
              file=sys.stderr)
        return 2
    out_dir = Path(args.out) if args.out else Path("results") / f"{case.name}-rao"
    from moorfsi.runs import check_output_folder
    from moorfsi.runs.rao import parse_periods, rao_command

    problem = check_output_folder(out_dir)
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 2
    if args.periods:
        try:
            parse_periods(args.periods)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    console = _console()
    try:
        with console.status("potential-flow coefficients (Capytaine, cached) ..."):
            paths = rao_command(case, case_path, out_dir, args.periods,
                                log=lambda text: console.print(text, markup=False))
    except ValueError as exc:
        print(f"error: {case_path}: {exc}", file=sys.stderr)
        return 2
    summary = json.loads(paths[1].read_text())
    for mode in summary["natural_modes"]:
        console.print(f"natural period ({mode['dof']}): {mode['period_s']:.4g} s, damping ratio "
                      f"{mode['damping_ratio']:.3g}")
    for path in paths:
        console.print(f"wrote {path}")
    return 0


def command_validate(args) -> int:
    from moorfsi.validation.registry import available_cases, run_validation

    cases = available_cases()
    console = _console()
    if args.list or not args.names:
        for name, description in cases.items():
            console.print(f"[bold]{name}[/bold]  {description}")
        return 0
    names = list(cases) if args.names == ["all"] else args.names
    unknown = [n for n in names if n not in cases]
    if unknown:
        print(f"error: unknown validation case(s) {', '.join(unknown)}; "
              f"known: {', '.join(cases)}", file=sys.stderr)
        return 2
    from moorfsi.runs import check_output_folder

    problem = check_output_folder(Path(args.out))
    if problem:
        print(f"error: {problem}", file=sys.stderr)
        return 1
    from moorfsi.validation import registry

    registry.PROGRESS_CONSOLE = console        # long in-process loops show their progress
    failed = 0
    for name in names:
        console.print(f"[bold]{name}[/bold]: running{' (quick)' if args.quick else ''} ...")
        result = run_validation(name, args.out, quick=args.quick)
        for key, metric in result["metrics"].items():
            mark = {True: "[green]met[/green]", False: "[red]NOT met[/red]", None: ""}[
                metric["met"]]
            value = metric["value"]
            shown = f"{value:.6g}" if isinstance(value, float) else str(value)
            ref = metric["reference"]
            ref_shown = f"{ref:.6g}" if isinstance(ref, float) else str(ref)
            console.print(f"  {key} = {shown} (reference {ref_shown}; {metric['goal']}) {mark}")
            if metric["met"] is False:
                failed += 1
        console.print(f"  wrote {Path(args.out) / name / 'report.md'} "
                      f"({result['wall_time_s']:.1f} s)")
    return 1 if failed else 0


def command_sweep(args) -> int:
    """Exit 0 when every job completed, 1 when some failed (reported), 2 for a refused sweep."""
    from moorfsi.runs.sweep import SweepError, run_sweep

    out = Path(args.out) if args.out else Path("results") / (Path(args.case).stem + "-sweep")
    try:
        summary = run_sweep(args.case, out, args.over, zipped=args.zip, scheduler=args.scheduler,
                            workers=args.workers, serial=args.serial, periods=args.periods,
                            checkpoint_every=args.checkpoint_every, console=_console())
    except (SweepError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _console().print(f"{summary['jobs']} jobs: {summary['ran']} ran, {summary['skipped']} "
                     f"complete earlier, {summary['failed']} failed, {summary['wall_s']:.1f} s; "
                     f"wrote {out / 'sweep.csv'}, {out / 'sweep.nc'}", markup=False)
    return 1 if summary["failed"] else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="moorfsi",
        description="Moored floating structures in waves: mooring statics and dynamics, "
                    "waves, bodies, two-phase flow.")
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command")

    run = sub.add_parser("run", help="run a case file (default: the built-in mooring case)")
    run.add_argument("case", nargs="?", help="case file (TOML); omitted: the default case")
    run.add_argument("--out", help="output folder (default results/<case name>)")
    run.add_argument("--resume", action="store_true",
                     help="continue the run in --out from its latest checkpoint; with a "
                          "longer duration in the case file, extend a run (even a complete one)")
    run.add_argument("--checkpoint-every", type=float, metavar="WALL_SECONDS",
                     help="checkpoint interval in wall-clock seconds (overrides the case's "
                          "[output] checkpoint_every)")
    run.set_defaults(func=command_run)

    check = sub.add_parser("check", help="validate a case file without running it")
    check.add_argument("case", nargs="?", help="case file (TOML); omitted: the default case")
    check.set_defaults(func=command_check)

    waves = sub.add_parser("waves", help="plot the waves of a case file")
    waves.add_argument("case", help="case file (TOML) with a [waves] table")
    waves.add_argument("--out", help="output folder (default results/<case name>)")
    waves.set_defaults(func=command_waves)

    rao = sub.add_parser("rao", help="frequency-domain response (RAOs, natural periods) of a "
                                     "potential-flow case's body")
    rao.add_argument("case", help="case file (TOML) with hydrodynamics = \"potential\" and a [body]")
    rao.add_argument("--out", help="output folder (default results/<case name>-rao)")
    rao.add_argument("--periods", metavar="START:STOP:N",
                     help="wave periods (s): N evenly spaced in frequency (default: the BEM's frequencies)")
    rao.set_defaults(func=command_rao)

    validate = sub.add_parser("validate", help="run thesis validation cases")
    validate.add_argument("names", nargs="*", help="case names, or 'all'")
    validate.add_argument("--list", action="store_true", help="list the validation cases")
    validate.add_argument("--quick", action="store_true", help="coarse, fast version")
    validate.add_argument("--out", default="validation", help="output folder (default validation/)")
    validate.set_defaults(func=command_validate)

    sweep = sub.add_parser("sweep", help="run a grid of variants of a case as independent jobs "
                                         "on a Dask cluster")
    sweep.add_argument("case", help="case file (TOML)")
    sweep.add_argument("--over", action="append", required=True, metavar="KEY=V1,V2,...",
                       help="a case key and its values (repeat, or KEY=..,KEY2=.. in one); "
                            "the jobs are their grid")
    sweep.add_argument("--zip", action="store_true",
                       help="pair the --over lists (same length) instead of their grid")
    sweep.add_argument("--out", help="output folder (default results/<case>-sweep)")
    sweep.add_argument("--scheduler", metavar="ADDRESS",
                       help="a running dask.distributed scheduler (default: a local cluster)")
    sweep.add_argument("--workers", type=int, default=2,
                       help="worker processes of the local cluster (default 2)")
    sweep.add_argument("--serial", action="store_true",
                       help="run the jobs one after another in this process (no Dask)")
    sweep.add_argument("--periods", type=int, default=10,
                       help="wave periods at the end of each run for the first harmonics")
    sweep.add_argument("--checkpoint-every", type=float, metavar="WALL_SECONDS",
                       help="checkpoint interval of each job (wall seconds)")
    sweep.set_defaults(func=command_sweep)
    return parser


class _NumbaCompileNotice:
    """Say when numba compiles (a cache miss: the first use of the kernels on a machine,
    or after an upgrade) instead of sitting silent; the kernels are cached (cache=True)
    in __pycache__ (or $NUMBA_CACHE_DIR), so later processes load them in a second."""

    def __init__(self):
        self.depth = 0
        self.count = 0
        self.seconds = 0.0
        self.started = None

    def on_start(self, event):
        import time

        if self.depth == 0:
            if self.count == 0:
                print("compiling the numerical kernels with numba (first use only, about "
                      "25 s; cached for later runs) ...", file=sys.stderr, flush=True)
            self.started = time.perf_counter()
        self.depth += 1
        self.count += 1

    def on_end(self, event):
        import time

        self.depth -= 1
        if self.depth == 0 and self.started is not None:
            self.seconds += time.perf_counter() - self.started

    def summary(self):
        if self.count:
            print(f"numba compiled {self.count} kernels in {self.seconds:.1f} s (cached: the "
                  "next run loads them)", file=sys.stderr, flush=True)


def _with_numba_notice(func, args) -> int:
    try:
        from numba.core import event
    except ImportError:                    # pragma: no cover - numba is a dependency
        return func(args)

    notice = _NumbaCompileNotice()

    class Listener(event.Listener):
        def on_start(self, ev):
            notice.on_start(ev)

        def on_end(self, ev):
            notice.on_end(ev)

    listener = Listener()
    event.register("numba:compile", listener)
    try:
        return func(args)
    finally:
        event.unregister("numba:compile", listener)
        notice.summary()


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.version:
        import moorfsi

        print(moorfsi.__version__)
        return 0
    if args.command is None:
        parser.print_help()
        return 0
    return _with_numba_notice(args.func, args)


if __name__ == "__main__":
    sys.exit(main())
