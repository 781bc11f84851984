"""Record the regression baseline of issue 12 item 1 (``tests/regression/baseline.json``).

Every example case in ``cases/`` and every ``moorfsi validate`` case is run through the
public command line only (``python -m moorfsi.cli run CASE --out DIR``,
``python -m moorfsi.cli waves CASE --out DIR``,
``python -m moorfsi.cli validate NAME --quick --out DIR``) and every number the run
writes is stored, keyed by entry and file:

* JSON files (``*.json``, ``*.series``): every numeric, boolean and null leaf, by its
  dotted path (``lines.1.fairlead_tension_N``, ``metrics.max_error.value``); numeric
  lists are stored as one array (flattened, with their shape).  Strings (descriptions,
  goals, paths) are not numbers and are not stored.
* CSV files: every column; numeric columns in full up to ``FULL_LIMIT`` rows, longer ones
  as a summary (row count, ``N_SAMPLE_ROWS`` rows evenly spaced from first to last, sum,
  sum of magnitudes, min, max); text columns in full up to ``FULL_LIMIT`` rows.
* ``*.npz`` arrays (the lines' last states), as numeric arrays.
* ASCII VTK (``*.vtk``): the numeric tokens of the file, summarised as one column, for
  ``N_SAMPLE_ROWS`` files of each series (``thin_vtk``; the others: present).
* Everything else (plots, ``report.md``, the copied ``case.toml``): recorded as present.

Not recorded, because they are not deterministic (wall-clock timings) or not results:
``wall_time_s`` and ``moorfsi_version`` of ``metrics.json``; the ``wall_s`` column of the
sloshing validation's ``sloshing_convergence.csv``; the ``solve_s`` column of
hanging-chain's ``convergence.csv``; ``ours_solve_s`` and ``raschii_period_solve_s`` of
``fenton_raschii.csv`` (see ``EXCLUDE``).  ``report.md`` quotes wall times too: it is only
checked for presence.

Cases that run long get a shortened variant (``MODIFY``): the case file is copied into a
temporary folder with a few values replaced (``fluid.duration``, ``fluid.threads = 1``,
``dynamics.duration``, MoorDyn ``TMax``) and run from there; ``tests/test_regression_baseline.py``
imports this module and applies the same modification.

Usage (from the repository root, so that ``python -m`` imports this checkout)::

    python tests/regression/record_baseline.py                 # record everything
    python tests/regression/record_baseline.py --only run/      # entries whose name contains run/
    python tests/regression/record_baseline.py --repeat validate/sloshing  # run twice, print spread
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
BASELINE = Path(__file__).resolve().parent / "baseline.json"

FULL_LIMIT = 200       # numeric columns / arrays up to this many values are stored in full
N_SAMPLE_ROWS = 11     # rows kept from a longer column: first, last, 9 evenly in between

RTOL = 1e-10           # relative tolerance of every recorded number ...
FLOOR = 1e-12          # ... with an absolute floor of FLOOR x (max magnitude of its column/array)

# Keys (JSON leaf names) and CSV column names that are wall-clock timings or versions.
EXCLUDE = re.compile(r"^(wall_time_s|moorfsi_version|wall_s|solve_s|ours_solve_s|"
                     r"raschii_period_solve_s)$")

# Files recorded only as present (no numbers, or numbers that are not results).
PRESENCE_ONLY = {".png", ".md", ".toml", ".svg", ".pdf"}


# --------------------------------------------------------------------------- entries

@dataclass
class Entry:
    """One recorded run: ``moorfsi <command> <target> [extra] --out DIR``."""

    name: str                       # key in baseline.json, e.g. "run/mooring_statics_oc4"
    command: str                    # "run", "waves" or "validate"
    target: str                     # case path (relative to the repository) or validation name
    extra: list[str] = field(default_factory=list)
    modify: dict | None = None      # values replaced in a copy of the case file
    slow: bool = False              # excluded from the default (CI) test run
    rtol: float = RTOL              # relative tolerance (fluid runs: see FLUID_RTOL)

    def argv(self, work: Path) -> tuple[list[str], Path]:
        """The CLI arguments and the output folder of a run inside ``work`` (a fresh folder)."""
        out = work / "out"
        if self.command == "validate":
            return ["validate", self.target, *self.extra, "--out", str(out)], out / self.target
        case = REPO / self.target
        if self.modify:
            case = write_modified_case(case, self.modify, work / "case")
        return [self.command, str(case), *self.extra, "--out", str(out)], out


# Fluid runs (serial, one NGSolve thread) are expected to be bit-for-bit reproducible; the
# run-to-run spread measured on ba7ccf6 is stated in tests/test_regression_baseline.py.
FLUID_RTOL = RTOL
FLUID = {"run/fluid_sloshing-short", "run/fluid_wave_tank-short", "validate/still-water",
         "validate/sloshing", "validate/wave-tank", "run/fluid_heave_decay-short",
         "validate/added-mass-effect", "validate/heave-decay", "run/fluid_roll_decay-short",
         "run/fluid_box_in_waves-short", "validate/added-mass-cluster", "run/fluid_roll_rao-short",
         "run/fluid_focused_wave-short", "run/fluid_heave_decay_iss-short", "run/fluid_sloshing_bdf2-short",
         "run/fluid_standing_wave-short", "run/fluid_box_heave_3d-short",
         "run/fluid_moored_box_3d-short", "run/fluid_oc4_3d-short", "run/fluid_stl_buoy_3d-short"}


def rtol_for(name: str) -> float:
    return FLUID_RTOL if name in FLUID else RTOL

# The shortened variants.  Keys are "table.key" of the case TOML, or the option name of a
# MoorDyn input file (its OPTIONS section).
MODIFY = {
    # 1.87 s (about 3,700 steps, 20+ minutes) -> 40 steps of 1 ms
    "fluid_sloshing": {"fluid.duration": 0.04, "fluid.threads": 1},
    # 9.6 s (4,800 steps, 10-15 minutes on 2 cores, hours on 1 shared core) -> 40 steps of 2 ms
    "fluid_wave_tank": {"fluid.duration": 0.08, "fluid.threads": 1},
    # 10 s of 2 ms steps -> 1 s
    "mooring_dynamics_oc4": {"dynamics.duration": 1.0},
    # 30 s of 50 ms steps -> 3 s
    "moored_decay_oc4": {"dynamics.duration": 3.0},
    # line 1 lets go at 2 s: 200 s of 50 ms steps -> 3 s, across the failure
    "oc4_line_failure": {"dynamics.duration": 3.0},
    # 41 s of 2 ms steps (about 1 minute) -> 1 s
    "mooring_uncoupled_oc4": {"dynamics.duration": 1.0},
    # TMax 30 s of 0.1 s steps -> 3 s
    "oc4_moordyn": {"TMax": 3.0},
    # the short fluid examples (issue 13): a few dozen steps as well
    "fluid_sloshing_short": {"fluid.duration": 0.04, "fluid.threads": 1},
    "fluid_wave_tank_short": {"fluid.duration": 0.08, "fluid.threads": 1},
    # the second-order time scheme (issue 14): 2 periods -> 16 steps of 2.4 ms, across
    # two redistancings (every 8 steps)
    "fluid_sloshing_bdf2": {"fluid.duration": 0.0384, "fluid.threads": 1},
    # 5 s of 20 ms steps -> 1 s
    "two_bodies_hinged": {"dynamics.duration": 1.0},
    # the standing wave at the heave period (issue 15 item 8): 5 periods -> 10 steps of 2 ms
    "fluid_standing_wave": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the coupled heave decay (issue 15): 4 s -> 10 steps of 2 ms
    "fluid_heave_decay": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the same stepped by ISS (issue 15): 10 body steps of 2 ms
    "fluid_heave_decay_iss": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the coupled roll decay (issue 15): 4.2 s -> 8 steps of about 2.5 ms
    "fluid_roll_decay": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the box in waves (issue 15): 16 s -> 10 steps of about 4 ms
    "fluid_box_in_waves": {"fluid.duration": 0.04, "fluid.threads": 1},
    # the caisson in a regular wave (issue 15, V.4.3): 18.6 s -> 8 steps of about 2.4 ms
    "fluid_roll_rao": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the hull under the focused wave (issue 15, V.4.4): 20 s -> 8 steps of 2.5 ms
    "fluid_focused_wave": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the 3D box (issue 16): 2 s -> 6 steps of about 3.4 ms
    "fluid_box_heave_3d": {"fluid.duration": 0.02, "fluid.threads": 1},
    # the same box moored by two chains (issue 16): 2 s -> 6 steps
    "fluid_moored_box_3d": {"fluid.duration": 0.02, "fluid.threads": 1},
    # a buoy from an STL file (issue 16: bodies from STL): 1 s -> 6 steps
    "fluid_stl_buoy_3d": {"fluid.duration": 0.02, "fluid.threads": 1},
    # OC4-DeepCwind in the CFD tank (issue 16 item 4): 17.1 s on 497k tetrahedra -> 2 steps
    # of 10 ms on a tank meshed 3-5 times coarser (the platform's wall as in the case)
    "fluid_oc4_3d": {"fluid.duration": 0.02, "fluid.threads": 1, "fluid.tank.h_surface": 0.3,
                     "fluid.tank.band_half_width": 0.35, "fluid.tank.h_transition": 0.6,
                     "fluid.tank.transition_half_width": 0.8, "fluid.tank.h_far": 1.5},
}
# cases/oc4_potential.toml (issue 17) is recorded by its waves/ entry only: its run starts
# with a Capytaine solve, whose threaded LAPACK gives run-to-run differences of ~1e-9
# (measured on the -short variant: heave 3e-12 m of 7e-3 m), above the 1e-10 of this
# baseline; tests/test_hydro.py checks the run (physics, resume bit for bit in a process)

# Validations whose quick run takes more than a few seconds, and full-length case runs.
SLOW = {
    "run/fluid_sloshing-short", "run/fluid_wave_tank-short",
    "run/fluid_sloshing_short-short", "run/fluid_wave_tank_short-short",
    "run/mooring_dynamics_oc4", "run/moored_decay_oc4", "run/oc4_moordyn", "run/two_bodies_hinged",
    "run/oc4_line_failure",
    "run/oc4_potential",
    "validate/still-water", "validate/sloshing", "validate/wave-tank",
    "validate/fenton-raschii", "validate/floating-box", "validate/oc4-moored-static-consistency",
    "validate/mooring-damping", "validate/stabilisation-1dof",
    "run/fluid_heave_decay-short", "validate/added-mass-effect", "validate/added-mass-pair",
    "validate/added-mass-square", "validate/heave-decay",
    "run/fluid_roll_decay-short", "run/fluid_box_in_waves-short", "validate/added-mass-cluster",
    "run/fluid_roll_rao-short", "run/fluid_focused_wave-short", "run/fluid_heave_decay_iss-short",
    "run/fluid_sloshing_bdf2-short", "run/fluid_standing_wave-short",
    "validate/oc4-uncoupled", "run/mooring_uncoupled_oc4", "run/fluid_box_heave_3d-short",
    "run/fluid_moored_box_3d-short", "run/fluid_oc4_3d-short", "run/fluid_stl_buoy_3d-short",
}


def case_entries() -> list[Entry]:
    entries = []
    for path in sorted((REPO / "cases").iterdir()):
        if path.suffix not in (".toml", ".dat"):
            continue
        rel = str(path.relative_to(REPO))
        stem = path.stem
        text = path.read_text()
        has_waves = path.suffix == ".toml" and re.search(r"^\[waves\]", text, re.M)
        runnable = path.suffix == ".dat" or re.search(r"^\[(mooring|fluid)\]", text, re.M)
        if runnable:
            if not stem.startswith("fluid_"):      # the fluid cases run only shortened
                entries.append(Entry(f"run/{stem}", "run", rel))
            if stem in MODIFY:
                entries.append(Entry(f"run/{stem}-short", "run", rel, modify=MODIFY[stem]))
        if has_waves:
            entries.append(Entry(f"waves/{stem}", "waves", rel))
    return entries


def validation_names() -> list[str]:
    """The names ``moorfsi validate --list`` prints (one per line, unwrapped)."""
    env = dict(os.environ, COLUMNS="1000", TERM="dumb", NO_COLOR="1")
    out = subprocess.run([sys.executable, "-m", "moorfsi.cli", "validate", "--list"],
                         cwd=REPO, env=env, capture_output=True, text=True, check=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def validation_entries(names: list[str]) -> list[Entry]:
    return [Entry(f"validate/{name}", "validate", name, extra=["--quick"]) for name in names]


def all_entries(names: list[str] | None = None) -> list[Entry]:
    entries = case_entries() + validation_entries(
        names if names is not None else validation_names())
    for entry in entries:
        entry.slow = entry.name in SLOW
        entry.rtol = rtol_for(entry.name)
    return entries


# --------------------------------------------------------------------- modification

def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    raise TypeError(f"unsupported TOML value {value!r}")


def modify_toml(text: str, changes: dict) -> str:
    """Replace (or add) ``key = value`` in ``[table]`` for each ``"table.key": value``."""
    lines = text.splitlines()
    for dotted, value in changes.items():
        table, key = dotted.rsplit(".", 1)
        start = next((i for i, line in enumerate(lines)
                      if line.split("#")[0].strip() == f"[{table}]"), None)
        if start is None:
            raise ValueError(f"no [{table}] table for {dotted}")
        end = next((i for i in range(start + 1, len(lines))
                    if lines[i].lstrip().startswith("[")), len(lines))
        new = f"{key} = {_toml_value(value)}   # regression baseline: shortened"
        for i in range(start + 1, end):
            if re.match(rf"\s*{re.escape(key)}\s*=", lines[i]):
                lines[i] = new
                break
        else:
            lines.insert(start + 1, new)
    return "\n".join(lines) + "\n"


def modify_moordyn(text: str, changes: dict) -> str:
    """Replace the value (first token) of the OPTIONS lines whose second token is a key."""
    lines = text.splitlines()
    for key, value in changes.items():
        for i, line in enumerate(lines):
            tokens = line.split()
            if len(tokens) >= 2 and tokens[1] == key:
                lines[i] = f"{value!r}    {key}    - regression baseline: shortened"
                break
        else:
            raise ValueError(f"no option {key} in the MoorDyn file")
    return "\n".join(lines) + "\n"


def write_modified_case(case: Path, changes: dict, folder: Path) -> Path:
    """A copy of ``case`` (same file name) in ``folder`` with ``changes`` applied; the
    case's sibling folders (``cases/bodies``: files a case names relative to itself) are
    linked beside it."""
    folder.mkdir(parents=True, exist_ok=True)
    text = case.read_text()
    new = modify_moordyn(text, changes) if case.suffix == ".dat" else modify_toml(text, changes)
    target = folder / case.name
    target.write_text(new)
    for sibling in case.resolve().parent.iterdir():
        if sibling.is_dir() and not (folder / sibling.name).exists():
            (folder / sibling.name).symlink_to(sibling, target_is_directory=True)
    return target


# ----------------------------------------------------------------------- extraction

def _digits(cells: list[str]) -> int | None:
    """Significant digits a text column is printed with (max over its cells); None when
    every cell is an integer literal (compared exactly) or none is a finite number."""
    best, integer = 0, True
    for cell in cells:
        s = cell.strip().lower().lstrip("+-")
        if not s or s in ("nan", "inf", "infinity"):
            continue
        mantissa = s.split("e")[0]
        if "." in mantissa or "e" in s:
            integer = False
        digits = mantissa.replace(".", "").lstrip("0")
        best = max(best, len(digits))
    return None if integer or best == 0 else best


def _number(cell: str):
    cell = cell.strip()
    if cell == "":
        return None
    return float(cell)


def numeric_column(values, shape=None, digits=None) -> dict:
    """Full values (small) or a summary (large) of a list of numbers (None allowed)."""
    values = [None if v is None else (int(v) if isinstance(v, (int, np.integer)) and
                                      not isinstance(v, bool) else float(v)) for v in values]
    col: dict = {"n": len(values)}
    if shape is not None and len(shape) != 1:
        col["shape"] = list(shape)
    if digits is not None:
        col["digits"] = digits
    finite = [v for v in values if v is not None and math.isfinite(v)]
    col["absmax"] = max((abs(v) for v in finite), default=0.0)
    if len(values) <= FULL_LIMIT:
        col["values"] = values
        return col
    n = len(values)
    idx = sorted({round(k * (n - 1) / (N_SAMPLE_ROWS - 1)) for k in range(N_SAMPLE_ROWS)})
    col["rows"] = {str(i): values[i] for i in idx}
    present = [v for v in values if v is not None]
    col["n_missing"] = n - len(present)
    arr = np.asarray(present, dtype=float)
    col["sum"] = float(np.sum(arr)) if len(arr) else 0.0
    col["abs_sum"] = float(np.sum(np.abs(arr))) if len(arr) else 0.0
    col["min"] = float(np.min(arr)) if len(arr) else None
    col["max"] = float(np.max(arr)) if len(arr) else None
    return col


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _numeric_array(x):
    """(flat values, shape) of a rectangular nested list of numbers/None, else None."""
    try:
        arr = np.array(x, dtype=object)
    except ValueError:
        return None
    if arr.size == 0 or arr.dtype != object and arr.dtype.kind not in "iuf":
        return None
    flat = arr.reshape(-1).tolist()
    if any(isinstance(v, (list, dict, str, bool)) for v in flat):
        return None
    if not all(v is None or _is_number(v) for v in flat):
        return None
    if all(v is None for v in flat):
        return None
    return flat, arr.shape


def flatten_json(obj, prefix: str = "") -> dict:
    """Dotted path -> number / bool / None / numeric column."""
    out: dict = {}
    if isinstance(obj, dict):
        for key, value in obj.items():
            if EXCLUDE.match(str(key)):
                continue
            out.update(flatten_json(value, f"{prefix}{key}."))
    elif isinstance(obj, list):
        array = _numeric_array(obj) if obj else None
        if array is not None:
            out[prefix[:-1]] = {"array": numeric_column(array[0], shape=array[1])}
        else:
            for i, value in enumerate(obj):
                out.update(flatten_json(value, f"{prefix}{i}."))
    elif obj is None or isinstance(obj, bool) or _is_number(obj):
        out[prefix[:-1]] = obj
    return out


def read_csv(path: Path) -> dict:
    with path.open(newline="") as handle:
        rows = [row for row in csv.reader(handle) if row]
    if not rows:
        return {}
    header = rows[0]
    try:
        [float(c) for c in header]
        header, body = [f"col{k}" for k in range(len(header))], rows
    except ValueError:
        body = rows[1:]
    width = max([len(header)] + [len(r) for r in body])
    header = header + [f"col{k}" for k in range(len(header), width)]
    columns = {}
    for k, name in enumerate(header):
        if EXCLUDE.match(name.strip()):
            continue
        cells = [row[k] if k < len(row) else "" for row in body]
        try:
            values = [_number(c) for c in cells]
        except ValueError:
            columns[name] = ({"n": len(cells), "text": cells} if len(cells) <= FULL_LIMIT
                             else {"n": len(cells)})
            continue
        columns[name] = numeric_column(values, digits=_digits(cells))
    return columns


_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def read_text_numbers(path: Path) -> dict:
    tokens = [t for t in _NUMBER.findall(path.read_text(errors="replace"))]
    return numeric_column([float(t) for t in tokens], digits=_digits(tokens))


def extract(out_dir: Path) -> dict:
    """Relative path -> recorded content of every file under ``out_dir``."""
    files = {}
    for path in sorted(p for p in out_dir.rglob("*") if p.is_file()):
        rel = path.relative_to(out_dir).as_posix()
        suffix = path.suffix.lower()
        if suffix in (".json", ".series"):
            files[rel] = {"kind": "json", "values": flatten_json(json.loads(path.read_text()))}
        elif suffix == ".csv":
            files[rel] = {"kind": "csv", "columns": read_csv(path)}
        elif suffix == ".npz":
            with np.load(path) as data:
                files[rel] = {"kind": "npz", "arrays": {
                    key: numeric_column(np.asarray(data[key]).reshape(-1).tolist(),
                                        shape=np.asarray(data[key]).shape)
                    for key in data.files}}
        elif suffix == ".vtk":
            files[rel] = {"kind": "text", "numbers": read_text_numbers(path)}
        else:
            files[rel] = {"kind": "present"}
    return thin_vtk(files)


def thin_vtk(files: dict) -> dict:
    """Keep the numbers of at most ``N_SAMPLE_ROWS`` files of each VTK series (first, last
    and evenly in between, by file name); the others are recorded as present only.  (The
    line shapes are written every few steps; their tensions are in the CSV files.)"""
    series: dict = {}
    for rel, f in files.items():
        if f["kind"] == "text" and rel.endswith(".vtk"):
            series.setdefault(re.sub(r"_?\d+\.vtk$", "", rel), []).append(rel)
    for names in series.values():
        names.sort()
        n = len(names)
        keep = {names[round(k * (n - 1) / (N_SAMPLE_ROWS - 1))] for k in range(N_SAMPLE_ROWS)}
        for rel in names:
            if rel not in keep:
                files[rel] = {"kind": "present"}
    return files


# ----------------------------------------------------------------------- comparison

def _quantum(ref: float, digits: int | None) -> float:
    """One unit in the last digit a text file prints ``ref`` with (0 for full precision)."""
    if not digits or ref == 0 or not math.isfinite(ref):
        return 0.0
    return 1.01 * 10.0 ** (math.floor(math.log10(abs(ref))) - digits + 1)


def _close(ref, new, rtol: float, scale: float, digits: int | None, extra: float = 0.0):
    """(ok, tolerance) for one recorded number."""
    if ref is None or new is None:
        ok = (ref is None and (new is None or (isinstance(new, float) and math.isnan(new)))) or \
             (new is None and isinstance(ref, float) and math.isnan(ref))
        return ok, 0.0
    if isinstance(ref, bool) or isinstance(new, bool):
        return ref is new or ref == new and type(ref) is type(new), 0.0
    if not _is_number(new):
        return False, 0.0
    if math.isnan(ref) or math.isnan(new):
        return math.isnan(ref) and math.isnan(new), 0.0
    if math.isinf(ref) or math.isinf(new):
        return ref == new, 0.0
    tol = max(rtol * abs(ref), FLOOR * scale, _quantum(ref, digits), extra)
    return abs(new - ref) <= tol, tol


def compare_column(ref: dict, new: dict | None, rtol: float, where: str) -> list[str]:
    if new is None:
        return [f"{where}: missing (recorded {_short(ref)})"]
    if "text" in ref:
        if new.get("text") != ref["text"]:
            return [f"{where}: text column differs: recorded {ref['text'][:5]}..., "
                    f"got {str(new.get('text'))[:200]}"]
        return []
    if "text" in new:
        return [f"{where}: recorded numbers, got text {new['text'][:5]}"]
    if ref["n"] != new["n"]:
        return [f"{where}: recorded {ref['n']} values, got {new['n']}"]
    if ref.get("shape") != new.get("shape"):
        return [f"{where}: recorded shape {ref.get('shape')}, got {new.get('shape')}"]
    digits = ref.get("digits")
    scale = ref.get("absmax", 0.0)
    problems = []

    def check(label, r, v, extra=0.0):
        ok, tol = _close(r, v, rtol, scale, digits, extra)
        if not ok:
            diff = abs(v - r) if _is_number(r) and _is_number(v) else float("nan")
            problems.append(f"{where}{label}: recorded {r!r}, got {v!r} "
                            f"(|diff| {diff:.3g} > tolerance {tol:.3g})")

    if "values" in ref:
        for i, (r, v) in enumerate(zip(ref["values"], new["values"])):
            check(f"[{i}]", r, v)
        return problems
    for i, r in ref["rows"].items():
        check(f"[row {i}]", r, new["rows"].get(i))
    if ref.get("n_missing", 0) != new.get("n_missing", 0):
        problems.append(f"{where}: recorded {ref.get('n_missing')} empty cells, "
                        f"got {new.get('n_missing')}")
    n = ref["n"]
    # sums of printed values: a last-digit rounding flip of up to 10 cells is tolerated
    sum_extra = n * FLOOR * scale + 10 * _quantum(scale, digits)
    for stat in ("sum", "abs_sum"):
        check(f"[{stat}]", ref[stat], new.get(stat), sum_extra)
    for stat in ("min", "max"):
        check(f"[{stat}]", ref[stat], new.get(stat))
    return problems


def _short(x) -> str:
    s = json.dumps(x)
    return s if len(s) < 120 else s[:117] + "..."


def compare_files(recorded: dict, new: dict, rtol: float, entry: str) -> list[str]:
    """Every difference between the recorded files and a new run's (extra files, keys and
    columns of the new run are ignored)."""
    problems = []
    for rel, ref in recorded.items():
        where = f"{entry}: {rel}"
        got = new.get(rel)
        if got is None:
            problems.append(f"{where}: file missing from the new run's output")
            continue
        kind = ref["kind"]
        if kind == "present":
            continue
        if got["kind"] != kind:
            problems.append(f"{where}: recorded a {kind} file, got {got['kind']}")
            continue
        if kind == "json":
            for key, r in ref["values"].items():
                w = f"{where}: {key}"
                if key not in got["values"]:
                    problems.append(f"{w}: key missing (recorded {_short(r)})")
                    continue
                v = got["values"][key]
                if isinstance(r, dict):
                    problems += compare_column(r["array"], v.get("array") if isinstance(v, dict)
                                               else None, rtol, w)
                else:
                    if isinstance(v, dict):
                        problems.append(f"{w}: recorded {r!r}, got an array {_short(v)}")
                        continue
                    ok, tol = _close(r, v, rtol, abs(r) if _is_number(r) else 0.0, None)
                    if not ok:
                        diff = abs(v - r) if _is_number(r) and _is_number(v) else float("nan")
                        problems.append(f"{w}: recorded {r!r}, got {v!r} "
                                        f"(|diff| {diff:.3g} > tolerance {tol:.3g})")
        elif kind == "csv":
            for name, r in ref["columns"].items():
                problems += compare_column(r, got["columns"].get(name), rtol,
                                           f"{where}: column {name}")
        elif kind == "npz":
            for name, r in ref["arrays"].items():
                problems += compare_column(r, got["arrays"].get(name), rtol,
                                           f"{where}: array {name}")
        elif kind == "text":
            problems += compare_column(ref["numbers"], got["numbers"], rtol,
                                       f"{where}: numbers")
    return problems


def count_numbers(files: dict) -> int:
    def col(c):
        if "text" in c or "values" not in c and "rows" not in c:
            return 0
        if "values" in c:
            return sum(v is not None for v in c["values"])
        return len(c["rows"]) + 4
    total = 0
    for f in files.values():
        if f["kind"] == "json":
            total += sum(col(v["array"]) if isinstance(v, dict) else 1
                         for v in f["values"].values())
        elif f["kind"] == "csv":
            total += sum(col(c) for c in f["columns"].values())
        elif f["kind"] == "npz":
            total += sum(col(c) for c in f["arrays"].values())
        elif f["kind"] == "text":
            total += col(f["numbers"])
    return total


# ------------------------------------------------------------------------- recording

def run_entry(entry: Entry, work: Path) -> tuple[int, dict, float]:
    """Run one entry through ``python -m moorfsi.cli`` in a subprocess."""
    argv, out = entry.argv(work)
    env = dict(os.environ, COLUMNS="120")
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "moorfsi.cli", *argv], cwd=REPO, env=env,
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode not in (0, 1):
        print(proc.stdout[-3000:], proc.stderr[-3000:], sep="\n", file=sys.stderr)
    return proc.returncode, extract(out) if out.exists() else {}, wall


def spread(a: dict, b: dict) -> float:
    """Largest relative difference (to the column's max magnitude) between two runs."""
    worst = 0.0

    def cols(files):
        for rel, f in files.items():
            if f["kind"] == "json":
                for k, v in f["values"].items():
                    yield (rel, k), (v["array"] if isinstance(v, dict) else v)
            elif f["kind"] == "csv":
                for k, v in f["columns"].items():
                    yield (rel, k), v
            elif f["kind"] == "npz":
                for k, v in f["arrays"].items():
                    yield (rel, k), v
            elif f["kind"] == "text":
                yield (rel, "numbers"), f["numbers"]

    other = dict(cols(b))
    for key, x in cols(a):
        y = other.get(key)
        if isinstance(x, dict) and isinstance(y, dict) and "text" not in x:
            xs = x.get("values") or list(x.get("rows", {}).values()) + \
                [x.get(s) for s in ("sum", "min", "max")]
            ys = y.get("values") or list(y.get("rows", {}).values()) + \
                [y.get(s) for s in ("sum", "min", "max")]
            scale = max(x.get("absmax") or 0.0, 1e-300)
            for p, q in zip(xs, ys):
                if _is_number(p) and _is_number(q) and math.isfinite(p) and math.isfinite(q):
                    d = abs(p - q) / scale
                    if d > worst:
                        worst = d
                        print(f"  {key}: {p!r} vs {q!r} (rel. to max {d:.3g})")
        elif _is_number(x) and _is_number(y) and math.isfinite(x) and x != y:
            d = abs(x - y) / max(abs(x), 1e-300)
            if d > worst:
                worst = d
                print(f"  {key}: {x!r} vs {y!r} (rel {d:.3g})")
    return worst


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", action="append", help="record entries whose name contains this "
                        "(repeatable); the others keep their recorded values")
    parser.add_argument("--repeat", action="append",
                        help="run these entries twice and print the run-to-run spread (records nothing)")
    parser.add_argument("--baseline", type=Path, default=BASELINE,
                        help="the file to update (default tests/regression/baseline.json)")
    parser.add_argument("--why", help="with --only: why these entries' numbers changed (kept in "
                        "the baseline)")
    args = parser.parse_args(argv)
    entries = all_entries()
    if args.repeat:
        for entry in entries:
            if not any(s in entry.name for s in args.repeat):
                continue
            with tempfile.TemporaryDirectory() as t1, tempfile.TemporaryDirectory() as t2:
                rc1, f1, w1 = run_entry(entry, Path(t1))
                rc2, f2, w2 = run_entry(entry, Path(t2))
            print(f"{entry.name}: rc {rc1}/{rc2}, {w1:.1f}/{w2:.1f} s, largest spread "
                  f"{spread(f1, f2):.3g}", flush=True)
        return 0
    import moorfsi

    baseline = (json.loads(args.baseline.read_text()) if args.baseline.exists()
                else {"entries": {}})
    baseline["about"] = ("moorfsi regression baseline (issue 12 item 1), recorded by "
                         "tests/regression/record_baseline.py; compared by "
                         "tests/test_regression_baseline.py")
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=REPO, capture_output=True,
                            text=True).stdout.strip()
    # the first full recording's commit; an entry recorded again (an intended change of
    # its numbers) carries its own "recorded_from_commit" and "why"
    baseline.setdefault("recorded_from", {"commit": commit, "moorfsi_version": moorfsi.__version__,
                                          "python": sys.version.split()[0], "numpy": np.__version__})
    baseline["validation_names"] = [e.target for e in entries if e.command == "validate"]
    for entry in entries:
        if args.only and not any(s in entry.name for s in args.only):
            continue
        with tempfile.TemporaryDirectory(prefix="moorfsi-baseline-") as tmp:
            rc, files, wall = run_entry(entry, Path(tmp))
        baseline["entries"][entry.name] = {
            "command": entry.command, "target": entry.target, "extra": entry.extra,
            "modify": entry.modify, "returncode": rc, "record_time_s": round(wall, 1),
            "numbers": count_numbers(files), "files": files,
            "recorded_from_commit": commit, **({"why": args.why} if args.why else {})}
        print(f"{entry.name}: rc {rc}, {len(files)} files, {count_numbers(files)} numbers, "
              f"{wall:.1f} s", flush=True)
        args.baseline.write_text(json.dumps(baseline, indent=None, separators=(",", ":")) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
