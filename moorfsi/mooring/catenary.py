"""Elastic multi-segment catenary: the static shape and tensions of a mooring line.

Thesis III.4.1 (METHODS.md section 9), solved here in closed form per segment with a
robust root find instead of the thesis's nested bisections (which have typos, METHODS.md
9.3 and 25).  The line lies in the vertical plane through anchor and fairlead; it may rest
partly on a flat seabed through the anchor, with Coulomb friction ``seabed_friction``
times the grounded weight (MoorPy / MAP++ model).  Segments may be buoyant (negative
submerged weight) where they are suspended.

Configurations (thesis Fig. III.8):

``partly_grounded``  part of the line rests on the seabed, the rest is a catenary
``fully_lifted``     the line leaves the anchor upwards (no grounded length)
``vertical``         no horizontal tension: the line hangs vertically from the fairlead and
                     the rest lies slack on the seabed (the thesis's "no span" case)
``taut``             the unstretched line is shorter than the anchor-fairlead distance, so
                     it must stretch (solved with the full elastic catenary, sag included);
                     a stretched line heavy enough to sag onto the seabed is
                     ``partly_grounded``

Example::

    >>> from moorfsi.mooring.catenary import Segment, solve_line
    >>> sol = solve_line(6.143, 2.651, [Segment(length=6.98, weight=1.036, EA=560e3)])
    >>> round(sol.fairlead_tension_magnitude, 3), sol.configuration
    (8.06, 'partly_grounded')
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from moorfsi.mooring import _catenary_kernels as kernels

#: Newton tolerance on the end-point misfit, relative to the line length.
DEFAULT_TOLERANCE = 1e-12


@dataclass(frozen=True)
class Segment:
    """A uniform piece of line: unstretched ``length`` (m), submerged ``weight`` per unit
    length (N/m; negative for buoyant line) and axial stiffness ``EA`` (N)."""

    length: float
    weight: float
    EA: float

    def __post_init__(self):
        for key in ("length", "EA"):
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"Segment.{key} = {value!r}: must be a finite number > 0")
        if not (isinstance(self.weight, (int, float)) and math.isfinite(self.weight)):
            raise ValueError(f"Segment.weight = {self.weight!r}: must be a finite number (N/m)")


def as_segments(segments) -> list[Segment]:
    """Accept Segment objects or mappings with keys length, weight, EA."""
    if isinstance(segments, (Segment, Mapping)):
        segments = [segments]
    result = []
    for i, seg in enumerate(segments):
        if isinstance(seg, Segment):
            result.append(seg)
        elif isinstance(seg, Mapping):
            missing = {"length", "weight", "EA"} - set(seg)
            if missing:
                raise ValueError(f"segments[{i}]: missing key(s) {sorted(missing)}; "
                                 "need length (m), weight (N/m), EA (N)")
            result.append(Segment(float(seg["length"]), float(seg["weight"]), float(seg["EA"])))
        else:
            raise TypeError(f"segments[{i}] = {seg!r}: expected a Segment or a mapping")
    if not result:
        raise ValueError("segments: at least one segment is needed")
    return result


@dataclass(frozen=True)
class LineProfile:
    """Points along the stretched line: ``arc_length`` (unstretched, m from the anchor),
    ``x`` (m, horizontal from the anchor towards the fairlead), ``z`` (m, above the
    anchor) and effective ``tension`` (N)."""

    arc_length: np.ndarray
    x: np.ndarray
    z: np.ndarray
    tension: np.ndarray


@dataclass(frozen=True)
class LineSolution:
    """Static solution of one line.

    ``fairlead_tension`` = (H, V): horizontal tension (N, pulling the fairlead towards the
    anchor) and vertical tension (N, pulling the fairlead down).  ``anchor_tension`` =
    (H, V): the pull on the anchor, horizontally towards the fairlead and vertically up.
    ``grounded_length``: unstretched length on the seabed (m).
    """

    fairlead_tension: tuple[float, float]
    anchor_tension: tuple[float, float]
    grounded_length: float
    configuration: str
    span_x: float
    span_z: float
    segments: tuple[Segment, ...]
    seabed_friction: float
    seabed: bool
    solver: str
    _anchor_vertical_raw: float

    @property
    def fairlead_tension_magnitude(self) -> float:
        """Total tension at the fairlead (N)."""
        return math.hypot(*self.fairlead_tension)

    @property
    def anchor_tension_magnitude(self) -> float:
        """Total tension at the anchor (N)."""
        return math.hypot(*self.anchor_tension)

    @property
    def length(self) -> float:
        """Total unstretched length (m)."""
        return sum(seg.length for seg in self.segments)

    def profile(self, n: int = 50) -> LineProfile:
        """``n`` points equally spaced in unstretched arc length, anchor to fairlead."""
        if n < 2:
            raise ValueError(f"profile(n={n}): n must be at least 2")
        stations = np.linspace(0.0, self.length, n)
        L, w, EA = _segment_arrays(self.segments)
        H = self.fairlead_tension[0]
        if self.configuration == "vertical":
            # the grounded part lies slack along the seabed up to below the fairlead
            x = np.empty(n)
            z = np.empty(n)
            tension = np.empty(n)
            grounded = self.grounded_length
            weight_cum = np.concatenate([[0.0], np.cumsum(w * L)])
            seg_start = np.concatenate([[0.0], np.cumsum(L)])
            for k, s in enumerate(stations):
                if s <= grounded:
                    x[k] = self.span_x * (s / grounded if grounded > 0 else 1.0)
                    z[k] = 0.0
                    tension[k] = 0.0
                else:
                    # vertical hang: z is the stretched length from touchdown to s
                    zk = _vertical_height(L, w, EA, grounded, s)
                    x[k] = self.span_x
                    z[k] = zk
                    i = int(np.searchsorted(seg_start, s, side="right") - 1)
                    i = min(i, len(L) - 1)
                    tension[k] = (weight_cum[i] + w[i] * (s - seg_start[i])
                                  - _weight_up_to(L, w, grounded))
            return LineProfile(stations, x, z, tension)
        if H == 0.0:  # vertical line under tension
            x = np.zeros(n)
            z = np.array([_vertical_height(L, w, EA, 0.0, s, self._anchor_vertical_raw)
                          for s in stations])
            tension = self._anchor_vertical_raw + np.interp(
                stations, np.concatenate([[0.0], np.cumsum(L)]),
                np.concatenate([[0.0], np.cumsum(w * L)]))
            return LineProfile(stations, x, z, tension)
        x, z, tension = kernels.profile_points(H, self._anchor_vertical_raw, L, w, EA, len(L),
                                               self.seabed_friction, self.seabed, stations)
        return LineProfile(stations, x, z, tension)


def _weight_up_to(L, w, s_stop):
    total = 0.0
    s = 0.0
    for Li, wi in zip(L, w):
        piece = min(max(s_stop - s, 0.0), Li)
        total += wi * piece
        s += Li
    return total


def _vertical_height(L, w, EA, s_from, s_to, tension_at_start=0.0):
    """Stretched length (m) between arc lengths s_from < s_to of a vertical line whose
    tension at s_from is ``tension_at_start`` and grows with the weight above it."""
    height = 0.0
    s = 0.0
    tension = tension_at_start
    for Li, wi, EAi in zip(L, w, EA):
        lo = max(s, s_from)
        hi = min(s + Li, s_to)
        if hi > lo:
            piece = hi - lo
            height += piece + piece * (tension + 0.5 * wi * piece) / EAi
            tension += wi * piece
        s += Li
    return height


def _segment_arrays(segments):
    L = np.array([seg.length for seg in segments], dtype=float)
    w = np.array([seg.weight for seg in segments], dtype=float)
    EA = np.array([seg.EA for seg in segments], dtype=float)
    return L, w, EA


def _check_span(span_x, span_z, seabed):
    if not (math.isfinite(span_x) and span_x >= 0):
        raise ValueError(f"span_x = {span_x!r}: the horizontal anchor-fairlead distance must "
                         "be a finite number >= 0 (m)")
    if not math.isfinite(span_z):
        raise ValueError(f"span_z = {span_z!r}: must be a finite number (m)")
    if seabed and span_z < 0:
        raise ValueError(f"span_z = {span_z!r}: the fairlead is below the seabed through the "
                         "anchor; use seabed=False for a line without seabed contact")


def solve_line(span_x: float, span_z: float, segments: Sequence[Segment | Mapping] | Segment,
               seabed_friction: float = 0.0, seabed: bool = True,
               tolerance: float = DEFAULT_TOLERANCE) -> LineSolution:
    """Static equilibrium of one elastic line between anchor and fairlead.

    ``span_x`` >= 0: horizontal anchor -> fairlead distance (m); ``span_z``: fairlead height
    above the anchor (m); ``segments`` from anchor to fairlead; ``seabed_friction``: Coulomb
    coefficient on the grounded weight; ``seabed``: whether a seabed through the anchor
    supports the line (False: a line hanging freely between two points).
    """
    segments = as_segments(segments)
    span_x = float(span_x)
    span_z = float(span_z)
    _check_span(span_x, span_z, seabed)
    if not (math.isfinite(seabed_friction) and seabed_friction >= 0):
        raise ValueError(f"seabed_friction = {seabed_friction!r}: must be a number >= 0")
    L, w, EA = _segment_arrays(segments)
    H, va, config, status, _ = kernels.solve_one(span_x, span_z, L, w, EA, len(L),
                                                 float(seabed_friction), bool(seabed),
                                                 float(tolerance))
    if status == kernels.STATUS_FAILED or not math.isfinite(H):
        raise RuntimeError(f"catenary did not converge for span_x={span_x}, span_z={span_z}, "
                           f"segments={segments}, seabed={seabed}")
    return _solution(span_x, span_z, segments, seabed_friction, seabed, H, va, config, status)


def _solution(span_x, span_z, segments, mu, seabed, H, va, config, status):
    W_total = sum(seg.weight * seg.length for seg in segments)
    grounded = 0.0
    if seabed and va < 0:
        remaining = -va
        for seg in segments:
            if seg.weight <= 0:
                break
            piece = min(seg.length, remaining / seg.weight)
            grounded += piece
            remaining -= piece * seg.weight
            if remaining <= 0:
                break
    if config == kernels.CONFIG_VERTICAL:
        anchor = (0.0, 0.0)
    elif seabed and va < 0:
        anchor = (max(H - mu * (-va), 0.0), 0.0)
    else:
        anchor = (H, va)
    solver = {kernels.STATUS_NEWTON: "newton", kernels.STATUS_BISECTION: "bisection",
              kernels.STATUS_CLOSED_FORM: "closed-form"}[status]
    return LineSolution(
        fairlead_tension=(float(H), float(va + W_total)),
        anchor_tension=(float(anchor[0]), float(anchor[1])),
        grounded_length=float(grounded),
        configuration=kernels.CONFIG_NAMES[config],
        span_x=span_x, span_z=span_z, segments=tuple(segments),
        seabed_friction=float(mu), seabed=bool(seabed), solver=solver,
        _anchor_vertical_raw=float(va),
    )


@dataclass(frozen=True)
class BatchSolution:
    """Many single- or multi-segment lines solved at once; arrays of shape (n_lines,)."""

    fairlead_horizontal: np.ndarray
    fairlead_vertical: np.ndarray
    anchor_horizontal: np.ndarray
    anchor_vertical: np.ndarray
    grounded_length: np.ndarray
    configuration: np.ndarray  # codes; names in CONFIGURATIONS
    converged: np.ndarray

    @property
    def fairlead_tension_magnitude(self) -> np.ndarray:
        return np.hypot(self.fairlead_horizontal, self.fairlead_vertical)


CONFIGURATIONS = kernels.CONFIG_NAMES


def solve_lines(span_x, span_z, length, weight, EA, seabed_friction=0.0, seabed=True,
                tolerance: float = DEFAULT_TOLERANCE, parallel: bool = True) -> BatchSolution:
    """Vectorised :func:`solve_line` for many lines.

    Single-segment lines: all arguments broadcast to shape (n_lines,).  Multi-segment
    lines: ``length``, ``weight`` and ``EA`` of shape (n_lines, max_segments), padded with
    length 0 where a line has fewer segments.  Units as in :func:`solve_line`.
    """
    span_x = np.atleast_1d(np.asarray(span_x, dtype=float))
    span_z = np.atleast_1d(np.asarray(span_z, dtype=float))
    length = np.asarray(length, dtype=float)
    weight = np.asarray(weight, dtype=float)
    EA = np.asarray(EA, dtype=float)
    multi = length.ndim == 2
    n = np.broadcast_shapes(span_x.shape, span_z.shape,
                            length.shape[:1] if multi else length.shape,
                            np.shape(seabed_friction), np.shape(seabed))
    n_lines = int(np.prod(n)) if n else 1
    if multi:
        seg_L = np.ascontiguousarray(np.broadcast_to(length, (n_lines, length.shape[1])))
        seg_w = np.ascontiguousarray(np.broadcast_to(weight, seg_L.shape))
        seg_EA = np.ascontiguousarray(np.broadcast_to(EA, seg_L.shape))
        n_seg = (seg_L > 0).sum(axis=1).astype(np.int64)
        # padded segments must be at the end
        seg_EA = np.where(seg_L > 0, seg_EA, 1.0)
    else:
        seg_L = np.ascontiguousarray(np.broadcast_to(length, (n_lines,)).reshape(-1, 1))
        seg_w = np.ascontiguousarray(np.broadcast_to(weight, (n_lines,)).reshape(-1, 1))
        seg_EA = np.ascontiguousarray(np.broadcast_to(EA, (n_lines,)).reshape(-1, 1))
        n_seg = np.ones(n_lines, dtype=np.int64)
    X = np.ascontiguousarray(np.broadcast_to(span_x, (n_lines,)))
    Z = np.ascontiguousarray(np.broadcast_to(span_z, (n_lines,)))
    mu = np.ascontiguousarray(np.broadcast_to(np.asarray(seabed_friction, float), (n_lines,)))
    bed = np.ascontiguousarray(np.broadcast_to(np.asarray(seabed, bool), (n_lines,)))
    bad = ~(np.isfinite(X) & (X >= 0)) | ~np.isfinite(Z) | (bed & (Z < 0))
    if bad.any():
        k = int(np.argmax(bad))
        _check_span(float(X[k]), float(Z[k]), bool(bed[k]))
    if (seg_L < 0).any() or (seg_EA <= 0).any() or (n_seg == 0).any():
        raise ValueError("length must be >= 0 (0 only as padding), EA > 0, and every line "
                         "needs at least one segment")
    solver = kernels.solve_batch if parallel else kernels.solve_batch_serial
    H, va, config, status = solver(X, Z, seg_L, seg_w, seg_EA, n_seg, mu, bed, float(tolerance))
    W_total = (seg_L * seg_w).sum(axis=1)
    grounded = np.zeros(n_lines)
    on_ground = bed & (va < 0)
    if on_ground.any():
        for k in np.nonzero(on_ground)[0]:
            remaining = -va[k]
            total = 0.0
            for i in range(n_seg[k]):
                if seg_w[k, i] <= 0:
                    break
                piece = min(seg_L[k, i], remaining / seg_w[k, i])
                total += piece
                remaining -= piece * seg_w[k, i]
                if remaining <= 0:
                    break
            grounded[k] = total
    vertical = config == kernels.CONFIG_VERTICAL
    anchor_h = np.where(on_ground, np.maximum(H - mu * (-va), 0.0), H)
    anchor_h = np.where(vertical, 0.0, anchor_h)
    anchor_v = np.where(on_ground | vertical, 0.0, va)
    return BatchSolution(H, va + W_total, anchor_h, anchor_v, grounded, config,
                         status != kernels.STATUS_FAILED)
