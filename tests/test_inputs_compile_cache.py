"""Compiled forms are cached across runs (issue 13 item 8), and whether to compile is
decided from the expected run length."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from moorfsi.fluid import compile_cache
from moorfsi.fluid.compile_cache import compiling_pays

WRAPPER = Path(compile_cache.__file__).with_name("_ngscxx_cache.py")


def _fake_compiler(folder: Path) -> Path:
    """A 'compiler' that writes its input upside down to -o and counts its calls."""
    tool = folder / "fake-cxx"
    tool.write_text("#!/bin/sh\n"
                    f'echo run >> "{folder / "calls"}"\n'
                    'while [ $# -gt 0 ]; do case "$1" in -o) out="$2"; shift;; *.cpp) src="$1";; esac; '
                    'shift; done\nrev "$src" > "$out"\n')
    tool.chmod(0o755)
    return tool


def _compile(folder: Path, work: Path, source: str, tag="ngsolve 1"):
    work.mkdir(parents=True, exist_ok=True)
    (work / "code_0.cpp").write_text(source)
    env = dict(os.environ, MOORFSI_REAL_NGSCXX=str(_fake_compiler(folder)),
               MOORFSI_FORM_CACHE_DIR=str(folder / "forms"), MOORFSI_FORM_CACHE_TAG=tag,
               MOORFSI_FORM_CACHE_LOG=str(folder / "log"))
    subprocess.run([sys.executable, str(WRAPPER), "ngscxx", "-c", "code_0.cpp", "-o", "code_0.o"],
                   cwd=work, env=env, check=True)
    return (work / "code_0.o").read_text()


def _calls(folder):
    path = folder / "calls"
    return len(path.read_text().splitlines()) if path.exists() else 0


def test_the_second_compile_of_the_same_form_is_a_copy(tmp_path):
    # each run compiles in its own temporary folder, as NGSolve does
    first = _compile(tmp_path, tmp_path / "ngsolve_tmp_1", "int f() { return 1; }\n")
    assert _calls(tmp_path) == 1
    second = _compile(tmp_path, tmp_path / "ngsolve_tmp_2", "int f() { return 1; }\n")
    assert second == first and _calls(tmp_path) == 1          # from the cache
    assert (tmp_path / "log").read_text().split()[::3] == ["miss", "hit"]


def test_another_form_or_ngsolve_version_compiles_again(tmp_path):
    _compile(tmp_path, tmp_path / "a", "int f() { return 1; }\n")
    _compile(tmp_path, tmp_path / "b", "int f() { return 2; }\n")
    _compile(tmp_path, tmp_path / "c", "int f() { return 1; }\n", tag="ngsolve 2")
    assert _calls(tmp_path) == 3


def test_install_puts_the_wrappers_first_on_path(tmp_path, monkeypatch):
    fake_bin = tmp_path / "bin"
    fake_bin.mkdir()
    for tool in ("ngscxx", "ngsld"):
        (fake_bin / tool).write_text("#!/bin/sh\nexit 0\n")
        (fake_bin / tool).chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake_bin}{os.pathsep}{os.environ['PATH']}")
    monkeypatch.setenv("MOORFSI_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(compile_cache, "_installed", {})
    for key in ("MOORFSI_REAL_NGSCXX", "MOORFSI_REAL_NGSLD", "MOORFSI_FORM_CACHE_DIR",
                "MOORFSI_FORM_CACHE_TAG", "MOORFSI_FORM_CACHE_LOG"):
        monkeypatch.delenv(key, raising=False)
    forms = compile_cache.install()
    assert forms == tmp_path / "cache" / "forms"
    import shutil

    assert Path(shutil.which("ngscxx")).parent.name.startswith("bin-")
    assert os.environ["MOORFSI_REAL_NGSCXX"] == str(fake_bin / "ngscxx")
    assert "ngsolve" in os.environ["MOORFSI_FORM_CACHE_TAG"]
    # installing again (as a child process would, with the wrappers on PATH) keeps the real tools
    monkeypatch.setattr(compile_cache, "_installed", {})
    compile_cache.install()
    assert os.environ["MOORFSI_REAL_NGSCXX"] == str(fake_bin / "ngscxx")


def test_compiling_is_decided_from_the_run_length():
    # a test-length run (4 steps) of the sloshing mesh does not compile; the full case does
    assert not compiling_pays(5756, 4)
    assert compiling_pays(5756, 1870)
    assert compiling_pays(4160, 4800)          # the wave tank, 12 periods


@pytest.mark.slow
def test_ngsolve_forms_come_from_the_cache_the_second_time(tmp_path):
    """A real form through NGSolve: the second process loads it from the cache."""
    code = ("import time, ngsolve\nfrom moorfsi.fluid import compile_cache, interface\n"
            "t = time.perf_counter()\n"
            "cf = interface.compile_cf(ngsolve.sin(ngsolve.x) * ngsolve.y + 1, real=True)\n"
            "print(time.perf_counter() - t, compile_cache.statistics()['hit'])\n")
    env = dict(os.environ, MOORFSI_CACHE_DIR=str(tmp_path))
    runs = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                           check=True).stdout.split() for _ in range(2)]
    (first, first_hits), (second, second_hits) = runs
    # the form's code comes from the cache; the small file of this process's addresses
    # (NGSolve writes the CF pointers into a second unit) is compiled again, in ~0.1 s
    assert first_hits == "0" and int(second_hits) >= 1
    assert float(second) < 0.25 * float(first)
