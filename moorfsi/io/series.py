"""Time series as CSV files appended row by row and flushed, so a crash or a kill loses
nothing already written, and truncated back to a checkpoint's length on resume."""

from __future__ import annotations

import csv
import os
from pathlib import Path


def format_value(value, float_format: str = ".10g") -> str:
    """Floats with 10 significant digits (or ``float_format``), the rest as they print."""
    return format(value, float_format) if isinstance(value, float) else str(value)


class SeriesWriter:
    """One CSV time series.  ``open()`` starts it (header) or, with ``resume_bytes``,
    truncates it to that length and appends; ``append(row)`` writes a row; ``flush()``
    pushes it to the operating system and returns the file's length in bytes (what a
    checkpoint records)."""

    def __init__(self, path: str | Path, header: list[str], float_format: str = ".10g"):
        self.path = Path(path)
        self.header = list(header)
        self.float_format = float_format
        self._handle = None
        self._writer = None

    def open(self, resume_bytes: int | None = None) -> "SeriesWriter":
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if resume_bytes is None:
            self._handle = self.path.open("w", newline="")
            self._writer = csv.writer(self._handle)
            self._writer.writerow(self.header)
        else:
            if not self.path.exists() or self.path.stat().st_size < resume_bytes:
                raise FileNotFoundError(f"{self.path}: the time series is shorter than at the "
                                        f"checkpoint ({resume_bytes} bytes): cannot resume")
            with self.path.open("r+b") as handle:
                handle.truncate(resume_bytes)
            self._handle = self.path.open("a", newline="")
            self._writer = csv.writer(self._handle)
        return self

    def append(self, row) -> None:
        self._writer.writerow([format_value(v, self.float_format) for v in row])

    def flush(self) -> int:
        self._handle.flush()
        return self._handle.tell()

    def sync(self) -> int:
        """flush() and make it durable (before a checkpoint refers to the length)."""
        size = self.flush()
        os.fsync(self._handle.fileno())
        return size

    def close(self) -> None:
        if self._handle is not None:
            self._handle.close()
            self._handle = None


def read_series(path: str | Path, max_rows: int = 5000):
    """The numeric columns of a series CSV as an array of at most ``max_rows`` rows: every
    k-th row and the last one, read as a stream, so plotting a long run costs no more memory
    than a short one (the file itself keeps every row)."""
    import numpy as np

    path = Path(path)
    with path.open(newline="") as handle:
        count = sum(1 for _ in handle) - 1
    stride = max(1, -(-count // max_rows))
    rows, last = [], None
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        next(reader)
        for index, row in enumerate(reader):
            last = row
            if index % stride == 0:
                rows.append([float(v) for v in row])
    if last is not None and (count - 1) % stride:
        rows.append([float(v) for v in last])
    return np.array(rows, dtype=float).reshape(len(rows), -1) if rows else np.zeros((0, 0))
