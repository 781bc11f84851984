"""numba kernels are cached across processes and the first compile says so (issue 13
item 9)."""

import importlib
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
KERNEL_MODULES = ["moorfsi.mooring._catenary_kernels", "moorfsi.mooring._cable_kernels",
                  "moorfsi.waves._kernels", "moorfsi.bodies._kernels"]


@pytest.mark.parametrize("name", KERNEL_MODULES)
def test_every_kernel_is_cached_on_disk(name):
    from numba.core.dispatcher import Dispatcher

    module = importlib.import_module(name)
    kernels = {k: v for k, v in vars(module).items() if isinstance(v, Dispatcher)}
    assert kernels
    uncached = [k for k, v in kernels.items() if type(v._cache).__name__ == "NullCache"]
    assert not uncached, f"{name}: no cache=True on {uncached}"


def _run(cache: Path, out: Path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "moorfsi.cli", "run", "--out", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    return time.perf_counter() - start, done.stderr


def test_the_second_process_loads_the_kernels_without_compiling(tmp_path):
    first, first_err = _run(tmp_path / "numba", tmp_path / "out1")
    second, second_err = _run(tmp_path / "numba", tmp_path / "out2")
    assert "compiling the numerical kernels with numba" in first_err
    assert "numba compiled" in first_err
    assert "compiling" not in second_err and "numba compiled" not in second_err
    assert second < first
    print(f"default case: first process {first:.1f} s, second {second:.1f} s")
