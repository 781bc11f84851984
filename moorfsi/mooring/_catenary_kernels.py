"""Numba kernels of the elastic catenary (see ``catenary.py`` for the physics).

A line is a sequence of segments from the anchor (arc length 0) to the fairlead, each
with unstretched length ``L`` (m), submerged weight per length ``w`` (N/m, negative for
buoyant segments) and axial stiffness ``EA`` (N).  The state of the suspended line is
fixed by two numbers: the horizontal tension ``H`` (N, constant along the lifted part)
and the *anchor-end vertical tension* ``va`` (N).  With a seabed, a negative ``va``
means that a length of line whose weight is ``-va`` lies on the seabed before the
touchdown point; there the tension is ``max(H - mu * weight_between, 0)`` (Coulomb
friction coefficient ``mu`` times the grounded weight between the point and the
touchdown, as in MoorPy and MAP++).

All spans are relative to the anchor: x horizontal towards the fairlead, z up.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

CONFIG_PARTLY_GROUNDED = 0
CONFIG_FULLY_LIFTED = 1
CONFIG_VERTICAL = 2
CONFIG_TAUT = 3
CONFIG_NAMES = ("partly_grounded", "fully_lifted", "vertical", "taut")

STATUS_NEWTON = 0
STATUS_BISECTION = 1
STATUS_CLOSED_FORM = 2
STATUS_FAILED = -1


@njit(cache=True, inline="always")
def _asinhc(q):
    """asinh(q) / q, accurate for small q."""
    if abs(q) < 1e-4:
        q2 = q * q
        return 1.0 - q2 / 6.0 + 0.075 * q2 * q2
    return math.asinh(q) / q


@njit(cache=True)
def _lifted_span(H, v0, v1, w, length, EA):
    """Horizontal and vertical span (m) of a suspended piece of unstretched ``length``
    whose vertical tension goes from ``v0`` (lower end) to ``v1 = v0 + w*length``."""
    T0 = math.hypot(H, v0)
    T1 = math.hypot(H, v1)
    if T0 + T1 == 0.0:
        return 0.0, 0.0
    # (T1 - T0) / w written without the division, exact for any w (also w = 0)
    z = length * (v0 + v1) / (T0 + T1) + length * (v0 + v1) / (2.0 * EA)
    a = v0 / H
    b = v1 / H
    if a * b > 0.0:
        den = abs(b) * math.sqrt(1.0 + a * a) + abs(a) * math.sqrt(1.0 + b * b)
        ratio = (abs(a) + abs(b)) / den
        q = (w * length / H) * ratio
        x_cat = length * ratio * _asinhc(q)
    elif w == 0.0:
        x_cat = length * H / T0
    else:
        x_cat = H / w * (math.asinh(b) - math.asinh(a))
    return x_cat + H * length / EA, z


@njit(cache=True)
def _grounded_stretched(H, v, w, length, EA, mu):
    """Stretched horizontal length (m) of a grounded piece of unstretched ``length``.

    ``v < 0`` is the (virtual) vertical tension at its anchor-side end: minus the weight
    of grounded line between that end and the touchdown point.  The tension along it is
    ``H + mu*(v + w*s)`` clipped at zero."""
    if mu <= 0.0:
        return length + H * length / EA
    # tension is zero for s < s0
    s0 = (-H / mu - v) / w
    start = min(max(s0, 0.0), length)
    run = length - start
    integral = H * run + mu * (v * run + 0.5 * w * (length * length - start * start))
    if integral < 0.0:
        integral = 0.0
    return length + integral / EA


@njit(cache=True)
def span_to(H, va, seg_L, seg_w, seg_EA, n_seg, mu, seabed, s_stop):
    """(x, z, tension, grounded_length) at unstretched arc length ``s_stop`` from the anchor."""
    x = 0.0
    z = 0.0
    v = va
    s = 0.0
    grounded = 0.0
    tension = 0.0
    on_ground = seabed and va < 0.0
    for i in range(n_seg):
        L = seg_L[i]
        w = seg_w[i]
        EA = seg_EA[i]
        last = s + L >= s_stop
        if last:
            L = max(s_stop - s, 0.0)
        v_top = v + w * L
        if on_ground and w > 0.0:
            ground_here = min(L, -v / w)
            x += _grounded_stretched(H, v, w, ground_here, EA, mu)
            grounded += ground_here
            if ground_here < L:
                dx, dz = _lifted_span(H, 0.0, v_top, w, L - ground_here, EA)
                x += dx
                z += dz
                on_ground = False
                tension = math.hypot(H, v_top)
            else:
                tension = max(H + mu * v_top, 0.0) if mu > 0.0 else H
        else:
            on_ground = False
            dx, dz = _lifted_span(H, v, v_top, w, L, EA)
            x += dx
            z += dz
            tension = math.hypot(H, v_top)
        v = v_top
        s += L
        if last:
            break
    return x, z, tension, grounded


@njit(cache=True)
def _residual(log_H, va, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total):
    x, z, _, _ = span_to(math.exp(log_H), va, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    return (x - X) / L_total, (z - Z) / L_total


@njit(cache=True)
def _hanging_height(s_td, seg_L, seg_w, seg_EA, n_seg):
    """Stretched height (m) of the line above arc length ``s_td`` hanging vertically."""
    height = 0.0
    s = 0.0
    v = 0.0
    for i in range(n_seg):
        L = seg_L[i]
        if s + L > s_td:
            piece = s + L - max(s_td, s)
            v_top = v + seg_w[i] * piece
            height += piece + piece * (v + v_top) / (2.0 * seg_EA[i])
            v = v_top
        s += L
    return height


@njit(cache=True)
def _vertical_hang(Z, seg_L, seg_w, seg_EA, n_seg):
    """With H = 0: the unstretched arc length of the touchdown point such that the line
    hangs vertically from the fairlead to the seabed (height Z), or -1 if the whole line,
    hanging, is too short.  Needs positive weights (the height then falls with s_td)."""
    L_total = 0.0
    for i in range(n_seg):
        L_total += seg_L[i]
    if _hanging_height(0.0, seg_L, seg_w, seg_EA, n_seg) < Z:
        return -1.0
    lo = 0.0
    hi = L_total
    for _ in range(200):
        s_td = 0.5 * (lo + hi)
        if _hanging_height(s_td, seg_L, seg_w, seg_EA, n_seg) > Z:
            lo = s_td
        else:
            hi = s_td
        if hi - lo <= 1e-15 * L_total:
            break
    return 0.5 * (lo + hi)


@njit(cache=True)
def solve_one(X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, tol):
    """Solve one line.  Returns (H, va, config, status, iterations).

    H: horizontal tension (N); va: anchor-end vertical tension of the suspended part (N,
    negative = grounded weight); config: CONFIG_* code; status: STATUS_* code."""
    L_total = 0.0
    W_total = 0.0
    W_groundable = 0.0
    all_positive = True
    EA_min = np.inf
    prefix = True
    for i in range(n_seg):
        L_total += seg_L[i]
        W_total += seg_w[i] * seg_L[i]
        EA_min = min(EA_min, seg_EA[i])
        if seg_w[i] > 0.0 and prefix:
            W_groundable += seg_w[i] * seg_L[i]
        else:
            prefix = False
        if seg_w[i] <= 0.0:
            all_positive = False
    chord = math.hypot(X, Z)
    taut = L_total < chord

    # --- H = 0 closed forms: slack vertical hang, or a vertical line -----------------
    if seabed and all_positive and Z >= 0.0 and X < L_total and \
            _hanging_height(X, seg_L, seg_w, seg_EA, n_seg) >= Z:
        # with touchdown at arc length X the vertical hang still reaches the fairlead: slack
        s_td = _vertical_hang(Z, seg_L, seg_w, seg_EA, n_seg)
        if s_td >= 0.0 and s_td >= X:
            W_td = 0.0
            s = 0.0
            for i in range(n_seg):
                piece = min(max(s_td - s, 0.0), seg_L[i])
                W_td += seg_w[i] * piece
                s += seg_L[i]
            return 0.0, -W_td, CONFIG_VERTICAL, STATUS_CLOSED_FORM, 0
    if X <= 1e-14 * max(L_total, chord):
        # vertical line under tension along its whole length: Z = sum L_i (1 + mean T_i / EA_i)
        compliance = 0.0
        stretch_from_weight = 0.0
        W = 0.0
        for i in range(n_seg):
            compliance += seg_L[i] / seg_EA[i]
            stretch_from_weight += seg_L[i] * (W + 0.5 * seg_w[i] * seg_L[i]) / seg_EA[i]
            W += seg_w[i] * seg_L[i]
        va = (Z - L_total - stretch_from_weight) / compliance
        # tension must be non-negative everywhere
        ok = True
        W = 0.0
        for i in range(n_seg):
            if va + W < -1e-9 * (abs(va) + abs(W_total) + 1.0):
                ok = False
            W += seg_w[i] * seg_L[i]
            if va + W < -1e-9 * (abs(va) + abs(W_total) + 1.0):
                ok = False
        if not ok:
            return np.nan, np.nan, CONFIG_TAUT, STATUS_FAILED, 0
        return 0.0, va, CONFIG_TAUT, STATUS_CLOSED_FORM, 0
    if seabed and Z <= 1e-13 * L_total and all_positive:
        # the whole line lies on the seabed, pulled straight: 1D solve for H
        lo = 0.0
        hi = max(EA_min, 1.0)
        while True:
            x, _, _, _ = span_to(hi, -W_total, seg_L, seg_w, seg_EA, n_seg, mu, True, L_total)
            if x >= X or hi > 1e300:
                break
            hi *= 4.0
        for _ in range(300):
            mid = 0.5 * (lo + hi)
            x, _, _, _ = span_to(mid, -W_total, seg_L, seg_w, seg_EA, n_seg, mu, True, L_total)
            if x < X:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 1e-15 * hi:
                break
        return 0.5 * (lo + hi), -W_total, CONFIG_PARTLY_GROUNDED, STATUS_CLOSED_FORM, 0

    # --- initial guess (Jonkman / MAP++ style) ---------------------------------------
    w_mean = W_total / L_total
    if taut:
        strain = chord / L_total - 1.0
        T_guess = max(EA_min * strain, abs(W_total))
        H = T_guess * X / chord
        VF = T_guess * Z / chord + 0.5 * W_total
    else:
        lam = math.sqrt(3.0 * ((L_total * L_total - Z * Z) / (X * X) - 1.0)) if L_total > chord else 0.2
        lam = max(lam, 1e-3)
        H = max(abs(w_mean * X / (2.0 * lam)), 1e-9 * (abs(W_total) + 1e-12))
        VF = 0.5 * w_mean * (Z / math.tanh(lam) + L_total)
    va = VF - W_total
    va_floor = -np.inf
    if seabed:
        va_floor = -W_groundable * (1.0 - 1e-12)
        if va < va_floor:
            va = 0.5 * va_floor
    scale_v = abs(W_total) + H + 1e-300
    log_H = math.log(H)

    # --- damped Newton on (log H, va) with a finite-difference Jacobian ---------------
    r1, r2 = _residual(log_H, va, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    norm = math.hypot(r1, r2)
    converged = norm < tol
    iterations = 0
    for iterations in range(1, 41):
        if converged:
            break
        scale_v = abs(W_total) + abs(va) + math.exp(log_H)
        # central differences: a taut line's Jacobian is nearly singular (H and va both
        # mainly change the tension along the chord), so it must be accurate
        du = 1e-5
        dv = 1e-5 * scale_v
        a1, a2 = _residual(log_H + du, va, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
        c1, c2 = _residual(log_H - du, va, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
        b1, b2 = _residual(log_H, va + dv, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
        d1, d2 = _residual(log_H, va - dv, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
        j11 = (a1 - c1) / (2.0 * du)
        j21 = (a2 - c2) / (2.0 * du)
        j12 = (b1 - d1) / (2.0 * dv)
        j22 = (b2 - d2) / (2.0 * dv)
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            break
        step_u = -(j22 * r1 - j12 * r2) / det
        step_v = -(-j21 * r1 + j11 * r2) / det
        # Deuflhard's natural monotonicity test (affine invariant): accept a damped step
        # when the simplified Newton correction shrinks; a plain residual test crawls
        # along the narrow valleys of taut lines
        step_norm = math.hypot(step_u, step_v / scale_v)
        factor = 1.0
        if abs(step_u) > 1.0:
            factor = 1.0 / abs(step_u)  # at most a factor e in H per iteration
        accepted = False
        for _ in range(40):
            new_u = log_H + factor * step_u
            new_v = va + factor * step_v
            if new_v < va_floor:
                new_v = 0.5 * (va + va_floor)
            s1, s2 = _residual(new_u, new_v, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
            new_norm = math.hypot(s1, s2)
            simplified_u = -(j22 * s1 - j12 * s2) / det
            simplified_v = -(-j21 * s1 + j11 * s2) / det
            if (math.hypot(simplified_u, simplified_v / scale_v) < (1.0 - 0.25 * factor) * step_norm
                    or new_norm < tol):
                accepted = True
                break
            factor *= 0.5
        if not accepted:
            break
        small_step = abs(new_u - log_H) < 1e-15 and abs(new_v - va) < 1e-15 * scale_v
        log_H, va, r1, r2, norm = new_u, new_v, s1, s2, new_norm
        converged = norm < tol or (small_step and norm < 1e3 * tol)
    status = STATUS_NEWTON
    if not converged:
        log_H, va, norm, ok = _nested_bisection(X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed,
                                                L_total, W_total, va_floor, tol)
        status = STATUS_BISECTION if ok else STATUS_FAILED
    H = math.exp(log_H)
    if seabed and va < 0.0:
        config = CONFIG_PARTLY_GROUNDED
    elif taut:
        config = CONFIG_TAUT
    else:
        config = CONFIG_FULLY_LIFTED
    return H, va, config, status, iterations


@njit(cache=True)
def _height_misfit(H, va, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total):
    _, z, _, _ = span_to(H, va, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    return z - Z


@njit(cache=True)
def _va_for_height(H, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, W_total, va_floor):
    """For a given H, the va at which the fairlead height equals Z (z increases with va):
    bracket, then the Illinois variant of regula falsi."""
    width = abs(W_total) + H + 1.0
    lo = -width
    if math.isfinite(va_floor) and lo < va_floor:
        lo = va_floor
    hi = width
    f_lo = _height_misfit(H, lo, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    for _ in range(100):
        if f_lo <= 0.0 or (math.isfinite(va_floor) and lo <= va_floor):
            break
        lo = lo - 2.0 * (hi - lo)
        if math.isfinite(va_floor) and lo < va_floor:
            lo = va_floor
        f_lo = _height_misfit(H, lo, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    f_hi = _height_misfit(H, hi, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    for _ in range(100):
        if f_hi >= 0.0:
            break
        hi = hi + 2.0 * (hi - lo)
        f_hi = _height_misfit(H, hi, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    return _illinois_va(H, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, lo, hi,
                        f_lo, f_hi)


@njit(cache=True)
def _illinois_va(H, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, lo, hi, f_lo, f_hi):
    side = 0
    for _ in range(200):
        if f_hi == f_lo:
            break
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < mid < hi):
            mid = 0.5 * (lo + hi)
        f_mid = _height_misfit(H, mid, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
        if f_mid == 0.0:
            return mid
        if f_mid < 0.0:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
        if hi - lo <= 1e-15 * (abs(lo) + abs(hi)) + 1e-300 or abs(f_mid) < 1e-15 * L_total:
            break
    return lo if abs(f_lo) < abs(f_hi) else hi


@njit(cache=True)
def _span_misfit(log_H, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, W_total,
                 va_floor):
    H = math.exp(log_H)
    va = _va_for_height(H, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, W_total,
                        va_floor)
    x, _, _, _ = span_to(H, va, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    return x - X, va


@njit(cache=True)
def _nested_bisection(X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, W_total,
                      va_floor, tol):
    """Robust fallback: x(H, va(H)) - X = 0 in log H by Illinois, va(H) from the height."""
    lo = math.log(1e-12 * (abs(W_total) + 1e-6))
    hi = math.log(1e12 * (abs(W_total) + 1.0) + 1e6)
    f_lo, _ = _span_misfit(lo, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total,
                           W_total, va_floor)
    f_hi, _ = _span_misfit(hi, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total,
                           W_total, va_floor)
    side = 0
    for _ in range(300):
        if f_hi == f_lo:
            break
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        if not (lo < mid < hi) or side == 0:
            mid = 0.5 * (lo + hi)
        f_mid, _ = _span_misfit(mid, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total,
                                W_total, va_floor)
        if f_mid < 0.0:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
        if hi - lo < 1e-15 or abs(f_mid) < 1e-15 * L_total:
            break
    log_H = lo if abs(f_lo) < abs(f_hi) else hi
    H = math.exp(log_H)
    va = _va_for_height(H, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total, W_total, va_floor)
    r1, r2 = _residual(log_H, va, X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, L_total)
    norm = math.hypot(r1, r2)
    return log_H, va, norm, norm < 1e3 * tol


def _solve_batch(X, Z, seg_L, seg_w, seg_EA, n_seg, mu, seabed, tol):
    """Solve many lines at once (padded segment arrays of shape (n_lines, max_segments))."""
    n = X.shape[0]
    H = np.empty(n)
    va = np.empty(n)
    config = np.empty(n, dtype=np.int64)
    status = np.empty(n, dtype=np.int64)
    for k in prange(n):
        h, v, c, st, _ = solve_one(X[k], Z[k], seg_L[k], seg_w[k], seg_EA[k], n_seg[k], mu[k],
                                   seabed[k], tol)
        H[k] = h
        va[k] = v
        config[k] = c
        status[k] = st
    return H, va, config, status


#: threads over lines
solve_batch = njit(cache=True, parallel=True)(_solve_batch)
#: one thread (prange runs as range), for timing one core; compiled on first use
solve_batch_serial = njit(cache=True)(_solve_batch)


@njit(cache=True)
def profile_points(H, va, seg_L, seg_w, seg_EA, n_seg, mu, seabed, stations):
    """x, z, tension at the given unstretched arc lengths (m from the anchor)."""
    n = stations.shape[0]
    x = np.empty(n)
    z = np.empty(n)
    tension = np.empty(n)
    for k in range(n):
        x[k], z[k], tension[k], _ = span_to(H, va, seg_L, seg_w, seg_EA, n_seg, mu, seabed,
                                            stations[k])
    return x, z, tension
