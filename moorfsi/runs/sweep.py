"""``moorfsi sweep CASE.toml --over KEY=V1,V2,... [--over KEY2=...]``: a grid (or, with
``--zip``, a list) of variants of one case, each an independent job run by
:func:`moorfsi.runs.run_case` into its own folder ``OUT/jobs/job-NNNN`` (a normal run
folder: checkpoints, resume), on a Dask cluster (``dask.distributed``: a
``LocalCluster`` of ``--workers`` processes by default, ``--scheduler ADDRESS`` for a
running one) or one after another (``--serial``).

- The variants are the case file's text with ``key = value`` lines replaced (or added)
  in their tables, so comments and everything else stay; each variant is validated
  before anything runs, and a refused one is a failed job, not a failed sweep.
- Rerunning the sweep skips the jobs whose ``run.json`` says complete, resumes those with
  a checkpoint, and restarts the others: a killed sweep finishes only what is missing.
- A job that fails (an exception, a diverged run, a worker lost) is reported with its
  message in ``sweep.csv`` and does not stop the others.
- The results are gathered into ``sweep.csv`` (one row per job: the parameters, status,
  wall time, and per motion/tension column the mean, and the first-harmonic amplitude at
  the wave period over the last ``--periods`` periods, with ``*_rao`` = amplitude / (H/2))
  and ``sweep.nc`` (the same as an xarray Dataset, with the parameters as dimensions for
  a grid), and ``sweep.png``.
- With ``hydrodynamics = "potential"`` the BEM coefficients are solved once, before the
  jobs start, into the shared cache (every job reads them back).
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import re
import shutil
import time
import traceback
from pathlib import Path

import numpy as np


class SweepError(ValueError):
    """A sweep that cannot start (bad --over, a key that is not in the case)."""


# ------------------------------------------------------------------ the variants
def parse_over(items: list[str]) -> list[tuple[str, list[str]]]:
    """``["waves.height=0.1,0.2", "waves.period=1,2"]`` or the single
    ``["waves.height=0.1,0.2,waves.period=1,2"]`` -> [(key, [values as TOML text])]."""
    parameters = []
    for item in items:
        for token in item.split(","):
            token = token.strip()
            if not token:
                continue
            if "=" in token:
                key, value = token.split("=", 1)
                key = key.strip()
                if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*", key):
                    raise SweepError(f"--over {item!r}: {key!r} is not a dotted case key "
                                     "(e.g. waves.height)")
                if any(k == key for k, _ in parameters):
                    raise SweepError(f"--over: {key} given twice")
                parameters.append((key, []))
                token = value.strip()
                if not token:
                    continue
            if not parameters:
                raise SweepError(f"--over {item!r}: start with KEY=VALUE")
            parameters[-1][1].append(token)
    for key, values in parameters:
        if not values:
            raise SweepError(f"--over {key}=: no values")
    if not parameters:
        raise SweepError("--over: give at least one KEY=V1,V2,...")
    return parameters


def combinations(parameters, zipped: bool = False) -> list[dict[str, str]]:
    keys = [k for k, _ in parameters]
    if zipped:
        lengths = {len(v) for _, v in parameters}
        if len(lengths) != 1:
            raise SweepError("--zip: every --over needs the same number of values, got "
                             + ", ".join(f"{k}: {len(v)}" for k, v in parameters))
        rows = zip(*(v for _, v in parameters))
    else:
        rows = itertools.product(*(v for _, v in parameters))
    return [dict(zip(keys, row)) for row in rows]


_HEADER = re.compile(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$")


def set_key(text: str, key: str, value: str) -> str:
    """The case text with ``key`` (dotted: table path + name) set to ``value`` (TOML)."""
    *tables, name = key.split(".")
    table = ".".join(tables)
    lines = text.splitlines()
    current, start, end = "", 0 if not table else None, None
    for i, line in enumerate(lines):
        if line.lstrip().startswith("[["):
            header = line.strip().strip("[]").strip()
            if start is not None and end is None:
                end = i
            current = header
            if header == table:
                raise SweepError(f"--over {key}: [[{table}]] is a list of tables; sweep "
                                 "a key of a plain table")
            continue
        match = _HEADER.match(line)
        if match:
            if start is not None and end is None:
                end = i
            current = match.group(1).strip()
            if current == table:
                start, end = i + 1, None
            continue
    if start is None:
        raise SweepError(f"--over {key}: the case has no [{table}] table")
    end = len(lines) if end is None else end
    pattern = re.compile(rf"^(\s*){re.escape(name)}\s*=")
    for i in range(start, end):
        if pattern.match(lines[i]):
            lines[i] = f"{name} = {value}"
            break
    else:
        lines.insert(start, f"{name} = {value}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ one job
def job_name(index: int) -> str:
    return f"job-{index:04d}"


def _summary(out: Path, case, periods: int) -> dict:
    """Means and first-harmonic amplitudes of the run's motions and tensions."""
    from moorfsi.analysis import first_harmonic
    from moorfsi.io.series import read_series

    path = out / "body_motion.csv"
    if not path.exists():
        return {}
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = read_series(path, max_rows=10 ** 7)
    t = data[:, 0]
    result = {}
    period = getattr(case.waves, "period", None) if case.waves is not None else None
    height = getattr(case.waves, "height", None) if case.waves is not None else None
    for k, name in enumerate(header[1:], 1):
        y = data[:, k]
        good = np.isfinite(y)          # (the tensions have no value at t = 0)
        if period and good.any() and t[-1] - periods * period >= t[good][0]:
            h = first_harmonic(t[good], y[good], period, t[-1] - periods * period, periods)
            result[f"{name}_mean"] = h.mean
            result[f"{name}_amplitude"] = h.amplitude
            if height:
                result[f"{name}_rao"] = h.amplitude / (height / 2)
        else:
            half = t >= t[-1] / 2
            result[f"{name}_mean"] = float(np.nanmean(y[half]))
        result[f"{name}_max"] = float(np.nanmax(y))
    return result


def run_job(job: dict) -> dict:
    """Run (or resume, or skip when complete) one job; never raises: a failure is returned
    as ``{"status": "failed", "message": ...}``.  Runs in a Dask worker or in-process."""
    from rich.console import Console

    from moorfsi.case.loader import CaseError, load_case
    from moorfsi.runs import read_run_json, run_case
    from moorfsi.runs.driver import checkpoint_paths

    out, case_path = Path(job["out"]), Path(job["case"])
    start = time.perf_counter()
    record = {"job": job["name"], "parameters": job["parameters"]}
    try:
        case = load_case(case_path)
        if read_run_json(out).get("complete"):
            record.update(status="complete (earlier)", wall_s=float(read_run_json(out).get("wall_s", math.nan)))
        else:
            resume = out.exists() and bool(checkpoint_paths(out)) and (out / "case.toml").exists()
            if out.exists() and not resume:
                shutil.rmtree(out)              # failed before its first checkpoint
            log_path = out.parent / f"{job['name']}.log"
            with open(log_path, "a") as log:
                status = run_case(case, case_path, out, resume=resume,
                                  console=Console(file=log, width=100, force_terminal=False),
                                  checkpoint_every=job.get("checkpoint_every"))
            if status != 0:
                raise RuntimeError(f"the run ended with exit status {status} (see {log_path})")
            wall = time.perf_counter() - start
            from moorfsi.runs.driver import write_run_json
            write_run_json(out, wall_s=wall)
            record.update(status="resumed" if resume else "ran", wall_s=wall)
        try:
            record["results"] = _summary(out, case, job["periods"])
        except (ValueError, OSError) as error:     # the run is complete: keep it so
            record["message"] = f"summary: {error}"
    except (CaseError, Exception) as error:       # noqa: BLE001 - reported per job
        record.update(status="failed", wall_s=time.perf_counter() - start,
                      message=f"{type(error).__name__}: {error}".strip(),
                      traceback=traceback.format_exc(limit=5))
    return record


# ------------------------------------------------------------------ the sweep
def prepare(case_path: Path, out: Path, parameters, zipped: bool, periods: int,
            checkpoint_every: float | None = None) -> list[dict]:
    """Write every variant's case file (``OUT/cases/job-NNNN.toml``) and the manifest
    ``OUT/sweep.json``; an existing manifest must describe the same sweep."""
    text = Path(case_path).read_text()
    rows = combinations(parameters, zipped)
    manifest = {"case": str(Path(case_path).resolve()), "parameters": parameters,
                "zip": zipped, "jobs": rows}
    out.mkdir(parents=True, exist_ok=True)
    saved = out / "sweep.json"
    if saved.exists():
        before = json.loads(saved.read_text())
        if before.get("jobs") != rows or before.get("case") != manifest["case"]:
            raise SweepError(f"{out} holds another sweep ({saved}); use a new --out folder")
    saved.write_text(json.dumps(manifest, indent=2) + "\n")
    (out / "cases").mkdir(exist_ok=True)
    (out / "jobs").mkdir(exist_ok=True)
    jobs = []
    for index, row in enumerate(rows):
        variant = text
        for key, value in row.items():
            variant = set_key(variant, key, value)
        path = out / "cases" / f"{job_name(index)}.toml"
        # relative paths of the case (wave records, WAMIT files, caches) stay valid
        variant = _absolute_paths(variant, Path(case_path).resolve().parent)
        if not path.exists() or path.read_text() != variant:
            path.write_text(variant)
        jobs.append({"name": job_name(index), "index": index, "parameters": row,
                     "case": str(path), "out": str(out / "jobs" / job_name(index)),
                     "periods": periods, "checkpoint_every": checkpoint_every})
    return jobs


def _absolute_paths(text: str, base: Path) -> str:
    def fix(match):
        key, value = match.group(1), match.group(2)
        if Path(value).is_absolute():
            return match.group(0)
        return f'{key} = "{(base / value).as_posix()}"'
    return re.sub(r'(?m)^(file|wamit|cache)\s*=\s*"([^"]+)"', fix, text)


def warm_cache(jobs, console=None) -> None:
    """Solve the BEM of a potential-flow sweep once, before the jobs (same mesh for all)."""
    from moorfsi.case.loader import CaseError, load_case

    seen = set()
    for job in jobs:
        try:
            case = load_case(job["case"])
        except CaseError:
            continue
        if case.hydrodynamics != "potential":
            return
        key = json.dumps(case.potential.model_dump(), sort_keys=True) + str(case.body.pose)
        if key in seen:
            continue
        seen.add(key)
        from moorfsi.build.hydro import build_coefficients

        build_coefficients(case, Path(job["case"]).parent,
                           log=None if console is None else console.print)


def execute(jobs, *, scheduler: str | None = None, workers: int = 2, serial: bool = False,
            console=None) -> list[dict]:
    """Run the jobs; return their records in job order."""
    def report(record):
        if console is not None:
            extra = f": {record.get('message', '')}" if record["status"] == "failed" else ""
            console.print(f"{record['job']} {record['parameters']} {record['status']} "
                          f"({record.get('wall_s', 0):.1f} s){extra}", markup=False)

    records = {}
    if serial:
        for job in jobs:
            records[job["name"]] = run_job(job)
            report(records[job["name"]])
        return [records[j["name"]] for j in jobs]
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:
        from moorfsi.hydro.coefficients import missing_extra
        raise missing_extra("dask.distributed") from None
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        futures = {client.submit(run_job, job, key=f"moorfsi-{Path(job['out']).resolve()}-"
                                 f"{time.time_ns()}", pure=False): job for job in jobs}
        for future in as_completed(futures):
            job = futures[future]
            try:
                record = future.result()
            except Exception as error:              # noqa: BLE001 - a lost worker
                record = {"job": job["name"], "parameters": job["parameters"],
                          "status": "failed", "message": f"{type(error).__name__}: {error}"}
            records[job["name"]] = record
            report(record)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return [records[j["name"]] for j in jobs]


def gather(records, parameters, zipped: bool, out: Path, wall_s: float) -> dict:
    """Write ``sweep.csv``, ``sweep.nc`` and ``sweep.png``; return counts."""
    result_keys = sorted({k for r in records for k in r.get("results", {})})
    keys = [k for k, _ in parameters]
    with open(out / "sweep.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["job"] + keys + ["status", "wall_s", "message"] + result_keys)
        for r in records:
            writer.writerow([r["job"]] + [r["parameters"][k] for k in keys]
                            + [r["status"], f"{r.get('wall_s', math.nan):.3f}",
                               r.get("message", "")]
                            + [r.get("results", {}).get(k, "") for k in result_keys])
    failed = [r for r in records if r["status"] == "failed"]
    summary = {"jobs": len(records), "failed": len(failed), "wall_s": wall_s,
               "ran": sum(r["status"] in ("ran", "resumed") for r in records),
               "skipped": sum(r["status"] == "complete (earlier)" for r in records)}
    (out / "sweep_summary.json").write_text(json.dumps(
        {**summary, "failures": {r["job"]: r.get("message", "") for r in failed}}, indent=2) + "\n")
    _netcdf(records, keys, zipped, result_keys, out)
    _plot(records, keys, result_keys, out)
    return summary


def _number(text):
    try:
        return float(text)
    except ValueError:
        return text


def _netcdf(records, keys, zipped, result_keys, out):
    try:
        import xarray as xr
    except ImportError:
        return
    coords = {k: ("job", [_number(r["parameters"][k]) for r in records]) for k in keys}
    data = {name: ("job", [float(r.get("results", {}).get(name, math.nan)) for r in records])
            for name in result_keys}
    data["failed"] = ("job", [int(r["status"] == "failed") for r in records])
    data["wall_s"] = ("job", [float(r.get("wall_s", math.nan)) for r in records])
    ds = xr.Dataset(data, coords={"job": [r["job"] for r in records], **coords})
    if not zipped and len(keys) >= 1:
        try:
            ds = ds.set_index(job=keys).unstack("job")
        except Exception:       # noqa: BLE001 - non-numeric parameters: keep the job list
            pass
    ds.attrs["description"] = "moorfsi sweep: one value per job (see sweep.csv)"
    ds.to_netcdf(out / "sweep.nc", engine="scipy")


def _plot(records, keys, result_keys, out):
    from moorfsi.io.results import pyplot

    wanted = [k for k in result_keys if k.endswith("_rao")] or [k for k in result_keys
                                                                if k.endswith("_mean")]
    wanted = [k for k in wanted if any(dof in k for dof in ("surge", "heave", "pitch", "roll",
                                                            "tension"))][:6]
    if not wanted or not keys:
        return
    x_key = "waves.period" if "waves.period" in keys else keys[0]
    plt = pyplot()
    fig, axes = plt.subplots(len(wanted), 1, figsize=(7, 2.2 * len(wanted)), sharex=True,
                             squeeze=False)
    for ax, name in zip(axes[:, 0], wanted):
        xs = [_number(r["parameters"][x_key]) for r in records if name in r.get("results", {})]
        ys = [r["results"][name] for r in records if name in r.get("results", {})]
        ax.plot(xs, ys, "o")
        ax.set_ylabel(name, fontsize=7)
    axes[-1, 0].set_xlabel(x_key)
    fig.tight_layout()
    fig.savefig(out / "sweep.png", dpi=100)
    plt.close(fig)


def run_sweep(case_path, out, over, *, zipped=False, scheduler=None, workers=2, serial=False,
              periods=10, checkpoint_every=None, console=None) -> dict:
    start = time.perf_counter()
    parameters = parse_over(over)
    jobs = prepare(Path(case_path), Path(out), parameters, zipped, periods, checkpoint_every)
    warm_cache(jobs, console)
    records = execute(jobs, scheduler=scheduler, workers=workers, serial=serial, console=console)
    return gather(records, parameters, zipped, Path(out), time.perf_counter() - start)
