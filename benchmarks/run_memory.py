"""Peak memory of a moored-body run against its simulated length (issue 12, item 4).

The series stream to disk, so the peak resident memory of ``moorfsi run`` must not grow
with the duration.  This runs ``cases/moored_decay_oc4.toml`` (a copy with the durations
and, optionally, a coarser step and lines) in a fresh process per duration and reads the
child's peak RSS (``ru_maxrss``).

    python benchmarks/run_memory.py --durations 600 3600 [--time-step 0.05]
        [--element-length 0.8] [--json memory.json]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def case_text(duration: float, time_step: float | None, element_length: float | None) -> str:
    text = (ROOT / "cases" / "moored_decay_oc4.toml").read_text()
    replacements = {"duration": duration, "time_step": time_step, "element_length": element_length}
    for key, value in replacements.items():
        if value is not None:
            text = re.sub(rf"(?m)^{key}\s*=.*$", f"{key} = {value}", text)
    return text


def measure(duration, time_step, element_length) -> dict:
    with tempfile.TemporaryDirectory() as folder:
        case = Path(folder) / "case.toml"
        case.write_text(case_text(duration, time_step, element_length))
        start = time.perf_counter()
        process = subprocess.Popen([sys.executable, "-m", "moorfsi.cli", "run", str(case), "--out",
                                    str(Path(folder) / "out")], cwd=ROOT,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(process.pid, 0)     # this child's own peak RSS
        wall = time.perf_counter() - start
        if status != 0:
            raise RuntimeError(process.stderr.read().decode())
        rows = len((Path(folder) / "out" / "body_motion.csv").read_text().splitlines()) - 1
    return {"duration_s": duration, "rows": rows, "wall_s": wall,
            "peak_rss_MiB": usage.ru_maxrss / 1024}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--durations", type=float, nargs="+", default=[600.0, 3600.0])
    parser.add_argument("--time-step", type=float)
    parser.add_argument("--element-length", type=float)
    parser.add_argument("--json")
    args = parser.parse_args()
    results = []
    for duration in sorted(args.durations):
        row = measure(duration, args.time_step, args.element_length)
        results.append(row)
        print(f"duration {row['duration_s']:8.1f} s  rows {row['rows']:7d}  wall {row['wall_s']:8.1f} s  "
              f"peak RSS {row['peak_rss_MiB']:8.1f} MiB", flush=True)
    if len(results) > 1:
        print(f"peak RSS ratio longest / shortest: "
              f"{results[-1]['peak_rss_MiB'] / results[0]['peak_rss_MiB']:.3f}")
    if args.json:
        Path(args.json).write_text(json.dumps({"time_step_s": args.time_step,
                                               "element_length_m": args.element_length,
                                               "runs": results}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
