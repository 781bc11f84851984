"""A cache of NGSolve's compiled forms across runs (issue 13 item 8).

``Compile(realcompile=True)`` (``moorfsi.fluid.interface.compile_cf``) compiles each form
into a per-process temporary folder, 0.5-3 minutes per mesh, paid again by every run.
NGSolve has no cache option of its own (``Compile(realcompile, maxderiv, wait,
keep_files)``); it calls the compiler wrappers ``ngscxx`` and ``ngsld`` through the shell
(which use ccache when /usr/bin/ccache exists).  :func:`install` puts moorfsi's wrappers
(:mod:`moorfsi.fluid._ngscxx_cache`) first on PATH: they keep every object and library
under ``~/.cache/moorfsi/forms`` (``$MOORFSI_CACHE_DIR/forms``; ``$XDG_CACHE_HOME``),
keyed by the generated C++ (the form), the NGSolve version and the compiler, so a second
run of the same forms copies them instead of compiling.  ``MOORFSI_FORM_CACHE=0``
switches it off.  The compiled code is the compiler's own: numbers do not change.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

_installed: dict = {}

#: compiler time of the forms of one mesh without the cache (s): 67-102 s measured on an
#: idle machine, 162 s on a loaded one (cases/fluid_sloshing.toml)
COMPILE_SECONDS = 120.0
#: what compiled forms save per element and step (s): sloshing, 5,756 triangles, one
#: thread: 0.80 s per step interpreted, 0.30 s compiled (taken at half, 4e-5 s)
SAVING_PER_ELEMENT_STEP = 4e-5


def compiling_pays(elements: int, steps: float) -> bool:
    """Whether compiling the forms to C++ pays over a run of ``steps`` steps on
    ``elements`` elements (the saving against COMPILE_SECONDS)."""
    return steps * elements * SAVING_PER_ELEMENT_STEP > COMPILE_SECONDS


def cache_root() -> Path:
    root = os.environ.get("MOORFSI_CACHE_DIR")
    if root:
        return Path(root)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "moorfsi"


def enabled() -> bool:
    return os.environ.get("MOORFSI_FORM_CACHE", "1").lower() not in ("0", "off", "no", "false")


def _tag(real_cxx: str) -> str:
    import ngsolve

    parts = [f"ngsolve {ngsolve.__version__}", sys.platform]
    try:
        parts.append(hashlib.sha256(Path(real_cxx).read_bytes()).hexdigest())
    except OSError:
        parts.append(real_cxx)
    try:
        version = subprocess.run(["c++", "-dumpfullversion", "-dumpversion"], capture_output=True,
                                 text=True, timeout=10).stdout.strip()
        parts.append(f"c++ {version}")
    except (OSError, subprocess.SubprocessError):
        pass
    return " | ".join(parts)


def install() -> Path | None:
    """Put the caching wrappers first on PATH (once per process); the cache folder, or
    None where the cache is off, the real wrappers are missing or nothing can be written."""
    if "dir" in _installed:
        return _installed["dir"]
    _installed["dir"] = None
    if not enabled():
        return None
    root = cache_root()
    script = Path(__file__).with_name("_ngscxx_cache.py")
    flavour = hashlib.sha256(f"{sys.executable}\0{script}".encode()).hexdigest()[:12]
    bin_dir, forms = root / f"bin-{flavour}", root / "forms"
    # the real tools: PATH without our wrappers (a child process inherits them on PATH)
    search = os.pathsep.join(p for p in os.environ.get("PATH", "").split(os.pathsep)
                             if Path(p) != bin_dir)
    real = {tool: shutil.which(tool, path=search) for tool in ("ngscxx", "ngsld")}
    if not all(real.values()):
        return None
    try:
        bin_dir.mkdir(parents=True, exist_ok=True)
        forms.mkdir(parents=True, exist_ok=True)
        for tool in real:
            text = f'#!/bin/sh\nexec "{sys.executable}" -S "{script}" {tool} "$@"\n'
            _write_executable(bin_dir / tool, text)
    except OSError:
        return None
    shim = _python_shim(bin_dir, search)
    if shim is not None:
        os.environ["MOORFSI_FORM_CACHE_SHIM"] = str(shim)
    os.environ["MOORFSI_REAL_NGSCXX"] = real["ngscxx"]
    os.environ["MOORFSI_REAL_NGSLD"] = real["ngsld"]
    os.environ["MOORFSI_FORM_CACHE_DIR"] = str(forms)
    os.environ["MOORFSI_FORM_CACHE_TAG"] = _tag(real["ngscxx"])
    import atexit
    import tempfile

    handle, log = tempfile.mkstemp(prefix="moorfsi-forms-", suffix=".log")
    os.close(handle)
    atexit.register(lambda: os.path.exists(log) and os.remove(log))
    os.environ["MOORFSI_FORM_CACHE_LOG"] = log
    os.environ["PATH"] = str(bin_dir) + os.pathsep + search
    _installed["dir"] = forms
    return forms


#: the queries NGSolve's ngscxx / ngsld scripts make of python3 on every call (0.3-0.8 s each)
_QUERIES = ["-cimport sysconfig;print(sysconfig.get_path('include'))",
            "-c import ngsolve.config as c; print(c.get_compile_include_args())",
            "-c import ngsolve.config as c; print(c.get_link_lib_args())"]


def _python_shim(bin_dir: Path, search: str) -> Path | None:
    """A folder with a ``python3`` that answers the compiler scripts' fixed queries with
    the answers the real python3 gave once (and runs the real one for anything else):
    the real tools, run on a cache miss, then start in a fraction of the time."""
    python = shutil.which("python3", path=search)
    if python is None:
        return None
    answers = []
    for query in _QUERIES:
        argv = [python, query] if query.startswith("-cimport") else [python, "-c", query[3:]]
        try:
            done = subprocess.run(argv, capture_output=True, text=True, timeout=60)
        except (OSError, subprocess.SubprocessError):
            return None
        if done.returncode != 0 or "'" in done.stdout:
            return None
        answers.append(done.stdout.strip())
    folder = bin_dir / "shim"
    cases = "\n".join(f"  {_sh(query)}) echo '{answer}' ;;" for query, answer in zip(_QUERIES, answers))
    text = f'#!/bin/sh\ncase "$*" in\n{cases}\n  *) exec "{python}" "$@" ;;\nesac\n'
    try:
        folder.mkdir(exist_ok=True)
        _write_executable(folder / "python3", text)
    except OSError:
        return None
    return folder


def _sh(text: str) -> str:
    """``text`` as a quoted shell case pattern."""
    return "'" + text.replace("'", "'\\''") + "'"


def statistics() -> dict:
    """{"hit": n, "miss": n, "seconds": s} of this process's compiles so far."""
    counts = {"hit": 0, "miss": 0, "seconds": 0.0}
    path = os.environ.get("MOORFSI_FORM_CACHE_LOG")
    if not path:
        return counts
    try:
        lines = Path(path).read_text().splitlines()
    except OSError:
        return counts
    for line in lines:
        kind, tool, seconds = line.split()
        if tool == "ngscxx":
            counts[kind] += 1
        counts["seconds"] += float(seconds)
    return counts


def clear_log() -> None:
    path = os.environ.get("MOORFSI_FORM_CACHE_LOG")
    if path:
        try:
            os.remove(path)
        except OSError:
            pass


def _write_executable(path: Path, text: str) -> None:
    """Write a script (mode 755) atomically, unless it already holds ``text``."""
    if not path.exists() or path.read_text() != text:
        partial = path.with_name(f".{path.name}.{os.getpid()}")
        partial.write_text(text)
        partial.chmod(0o755)
        os.replace(partial, path)
