"""The compiler wrapper behind :mod:`moorfsi.fluid.compile_cache` (standard library only).

NGSolve's ``Compile(realcompile=True)`` writes the C++ of a form to a fresh temporary
folder and runs ``ngscxx -c code_N.cpp -o code_N.o`` and ``ngsld -shared code_N.o -o
library.so ...`` through the shell.  Run as ``python _ngscxx_cache.py ngscxx|ngsld ARGS``
in their place, this looks the output up by a hash of the inputs' contents, the arguments
(file names left out) and the tag (NGSolve version, compiler, wrapper script): a hit
copies the stored file, a miss runs the real tool and stores its output.  Nothing here
changes the code compiled, so a cached library is the one the compiler would make.

Environment: MOORFSI_REAL_NGSCXX / MOORFSI_REAL_NGSLD (the real tools),
MOORFSI_FORM_CACHE_DIR (where outputs are kept), MOORFSI_FORM_CACHE_TAG, and
MOORFSI_FORM_CACHE_LOG (a file a line "hit|miss TOOL seconds" is appended to).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import time


def _split(args: list[str]) -> tuple[str | None, list[str], list[str]]:
    """(output, inputs, the arguments with file names replaced by placeholders)."""
    output, inputs, shape = None, [], []
    skip = False
    for k, arg in enumerate(args):
        if skip:
            skip = False
            continue
        if arg == "-o" and k + 1 < len(args):
            output = args[k + 1]
            shape += ["-o", "<out" + os.path.splitext(output)[1] + ">"]
            skip = True
        elif arg.endswith((".cpp", ".cc", ".cxx", ".o")) and not arg.startswith("-"):
            inputs.append(arg)
            shape.append("<in" + os.path.splitext(arg)[1] + ">")
        else:
            shape.append(arg)
    return output, inputs, shape


def _call(real: str, args: list[str]) -> int:
    """Run the real tool, with moorfsi's python3 shim first on PATH where there is one."""
    env = None
    shim = os.environ.get("MOORFSI_FORM_CACHE_SHIM")
    if shim:
        env = dict(os.environ, PATH=shim + os.pathsep + os.environ.get("PATH", ""))
    return subprocess.call([real, *args], env=env)


def main(argv: list[str]) -> int:
    tool, args = argv[1], argv[2:]
    real = os.environ.get(f"MOORFSI_REAL_{tool.upper()}")
    cache = os.environ.get("MOORFSI_FORM_CACHE_DIR")
    if not real:
        print(f"moorfsi form cache: MOORFSI_REAL_{tool.upper()} is not set", file=sys.stderr)
        return 127
    output, inputs, shape = _split(args)
    if not cache or output is None or not inputs:
        return _call(real, args)
    start = time.perf_counter()
    digest = hashlib.sha256()
    digest.update(os.environ.get("MOORFSI_FORM_CACHE_TAG", "").encode())
    digest.update(b"\0" + tool.encode() + b"\0" + "\0".join(shape).encode())
    try:
        for name in inputs:
            with open(name, "rb") as handle:
                digest.update(b"\0" + handle.read())
    except OSError:
        return _call(real, args)
    stored = os.path.join(cache, digest.hexdigest() + os.path.splitext(output)[1])
    if os.path.exists(stored):
        shutil.copyfile(stored, output)
        _log("hit", tool, time.perf_counter() - start)
        return 0
    status = _call(real, args)
    if os.environ.get("MOORFSI_FORM_CACHE_KEEP_SOURCES"):      # debugging: why a miss
        for name in inputs:
            if name.endswith(".cpp"):
                shutil.copyfile(name, os.path.join(cache, digest.hexdigest() + ".cpp.txt"))
    if status == 0 and os.path.exists(output):
        try:
            os.makedirs(cache, exist_ok=True)
            partial = f"{stored}.{os.getpid()}.partial"
            shutil.copyfile(output, partial)
            os.replace(partial, stored)         # atomic: a reader sees all of it or none
        except OSError:
            pass                                # a cache that cannot be written: no cache
    _log("miss", tool, time.perf_counter() - start)
    return status


def _log(kind: str, tool: str, seconds: float) -> None:
    path = os.environ.get("MOORFSI_FORM_CACHE_LOG")
    if path:
        try:
            with open(path, "a", encoding="ascii") as handle:
                handle.write(f"{kind} {tool} {seconds:.3f}\n")
        except OSError:
            pass


if __name__ == "__main__":
    sys.exit(main(sys.argv))
