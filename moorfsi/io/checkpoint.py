"""Checkpoint files: a nested dict of arrays and numbers as one ``.npz``, written atomically.

Keys of nested dicts are joined with ``/`` (``{"lines": {"1": {"q": ...}}}`` is stored as
``lines/1/q``); scalars come back as Python floats, ints, bools or strings.  A file is
written to a temporary name in the same folder, flushed to disk and renamed, so a kill at
any moment leaves either the old checkpoint or the new one, never half of one.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

SEPARATOR = "/"


def flatten(state: dict, prefix: str = "") -> dict[str, np.ndarray]:
    """``{"a": {"b": x}}`` -> ``{"a/b": np.asarray(x)}``."""
    flat = {}
    for key, value in state.items():
        key = str(key)
        if SEPARATOR in key:
            raise ValueError(f"checkpoint key {key!r} contains {SEPARATOR!r}")
        name = prefix + key
        if isinstance(value, dict):
            if not value:
                flat[name + SEPARATOR] = np.zeros(0)   # keep empty dicts
            flat.update(flatten(value, name + SEPARATOR))
        else:
            flat[name] = np.asarray(value)
    return flat


def unflatten(flat) -> dict:
    """The inverse of :func:`flatten` (0-d arrays become Python scalars)."""
    state: dict = {}
    for name in flat:
        parts = name.split(SEPARATOR)
        node = state
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        if parts[-1] == "":
            continue
        value = np.asarray(flat[name])
        node[parts[-1]] = value.item() if value.ndim == 0 else value
    return state


def write_checkpoint(path: str | Path, state: dict) -> Path:
    """Write ``state`` to ``path`` (``.npz``) atomically; returns the path."""
    path = Path(path)
    temporary = path.with_name(path.name + ".tmp")
    with temporary.open("wb") as handle:
        np.savez(handle, **flatten(state))
        handle.flush()
        os.fsync(handle.fileno())
    os.replace(temporary, path)
    return path


def read_checkpoint(path: str | Path) -> dict:
    """The state written by :func:`write_checkpoint`."""
    with np.load(Path(path), allow_pickle=False) as data:
        return unflatten({name: data[name] for name in data.files})
