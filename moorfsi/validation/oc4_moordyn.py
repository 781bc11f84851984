"""OC4-DeepCwind line side by side with MoorDyn (issue 4, thesis Table V.10 prototype).

Line 1 (prototype scale): L = 835.5 m, 116.6 kg/m, d = 0.13376 m (volume-equivalent),
EA = 753.6e6 N, C_dn = 1.08, C_dt = 0.213, C_an = 0.865, C_at = 0.269 (MoorDyn's convention
for the axial drag, on pi d, is also ours), depth 200 m, anchor at radius 837.6 m on the
seabed, fairlead at radius 40.868 m and 14 m depth.  Seabed 3e6 Pa/m, 3e5 Pa s/m, no
friction.  Internal damping BA = 2.48e6 N s (zeta = 0.8 of MoorDyn's segment mode at 80
segments), the same physical value for every discretisation of both codes.  The same MoorDyn v2 input file feeds both:
MoorDyn through its Python package, moorfsi through ``moorfsi.mooring.moordyn_input``.

The fairlead moves in surge x(t) = x0 + A r(t) sin(2 pi t / T), A = 8 m, with r(t) =
(1 - cos(pi t / T)) / 2 over the first period and 1 after; the tension over the last two
of five periods is compared.
"""

from __future__ import annotations

import contextlib
import os
import time
from pathlib import Path

import numpy as np

from moorfsi.analysis import correlation, first_harmonic
from moorfsi.mooring.cable import PrescribedMotion
from moorfsi.mooring.dynamics import CableSimulation
from moorfsi.mooring.moordyn_input import build_cables, read_moordyn, static_lines
from moorfsi.validation.registry import Metric, ValidationContext, validation_case

ANCHOR_RADIUS = 837.6
FAIRLEAD_RADIUS = 40.868
FAIRLEAD_DEPTH = 14.0
DEPTH = 200.0
AMPLITUDE = 8.0
HARMONIC_SAMPLES = 4000   # resampling of the tension records for their first harmonic
# internal damping BA (N s): zeta = 0.8 of MoorDyn's segment mode at 80 segments; a fixed
# physical value so that every discretisation of either code models the same line
INTERNAL_DAMPING = 0.8 * (835.5 / 80) * float(np.sqrt(753.6e6 * 116.6))

TEMPLATE = """--------------------- MoorDyn Input File ------------------------------------
{title}
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA     BA/-zeta    EI    Cd     Ca    CdAx   CaAx
(name)     (m)     (kg/m)     (N)    (N-s/-)    (N-m^2) (-)   (-)   (-)    (-)
{line_type}
---------------------- POINTS --------------------------------
ID     Attachment  X        Y         Z       M      V      CdA   CA
(-)    (-)         (m)      (m)       (m)     (kg)   (m^3)  (m^2) (-)
{points}
---------------------- LINES --------------------------------------
ID   LineType AttachA  AttachB  UnstrLen  NumSegs   Outputs
(-)  (-)       (-)       (-)      (m)        (-)      (-)
{lines}
---------------------- OPTIONS -----------------------------------------
{dtm}    dtM        - time step to use in mooring integration (s)
3.0e6    kbot       - bottom stiffness (Pa/m)
{cbot}    cbot       - bottom damping (Pa-s/m)
{rho}     rho
9.81     g
{depth}      WtrDpth
1.0      dtIC       - time interval for analyzing convergence during IC gen (s)
{tmax_ic}    TmaxIC     - max time for ic gen (s)
4.0      CdScaleIC  - factor by which to scale drag coefficients during dynamic relaxation (-)
0.0001   threshIC   - threshold for IC convergence (-)
------------------------- need this line -------------------------------------
"""
#: the prototype's line type row and options (thesis Table V.10; {ba}: internal damping, N s)
PROTOTYPE = dict(title="OC4-DeepCwind mooring (prototype, thesis Table V.10), written by moorfsi",
                 line_type="chain     0.13376  116.6    753.6E6   {ba:.6g}       0     1.08   0.865  0.213  0.269",
                 cbot="3.0e5", rho="1025", depth="200", tmax_ic="200.0")


def moordyn_text(points, lines, dtm, ba, **settings) -> str:
    """A MoorDyn v2 input file: ``TEMPLATE`` with the POINTS and LINES rows, dtM (s), the
    internal damping ``ba`` (N s) and the settings of ``PROTOTYPE`` (or others with its keys)."""
    values = dict(PROTOTYPE, **settings)
    values["line_type"] = values["line_type"].format(ba=ba)
    return TEMPLATE.format(points="\n".join(points), lines="\n".join(lines), dtm=dtm, **values)


def oc4_input(path, n_segments: int, dtm: float, n_lines: int = 1) -> Path:
    """Write a MoorDyn v2 input file of the OC4 mooring: line i (1-based) points from the
    platform at angle 180 + 120 (i - 1) degrees (line 1 upstream, along -x)."""
    points, lines = [], []
    for i in range(n_lines):
        angle = np.radians(180.0 + 120.0 * i)
        c, s = np.cos(angle), np.sin(angle)
        points.append(f"{2 * i + 1}  Fixed  {ANCHOR_RADIUS * c:.6f}  {ANCHOR_RADIUS * s:.6f}  {-DEPTH}  0 0 0 0")
        points.append(f"{2 * i + 2}  Coupled  {FAIRLEAD_RADIUS * c:.6f}  {FAIRLEAD_RADIUS * s:.6f}  "
                      f"{-FAIRLEAD_DEPTH}  0 0 0 0")
        lines.append(f"{i + 1}  chain  {2 * i + 1}  {2 * i + 2}  835.5  {n_segments}  -")
    path = Path(path)
    path.write_text(moordyn_text(points, lines, dtm, INTERNAL_DAMPING))
    return path


def surge(t: float, period: float) -> float:
    ramp = 0.5 * (1 - np.cos(np.pi * t / period)) if t < period else 1.0
    return AMPLITUDE * ramp * np.sin(2 * np.pi * t / period)


@contextlib.contextmanager
def quiet_stdout():
    """MoorDyn's C library prints ``t = ...`` on the C stdout: silence file descriptor 1."""
    import sys

    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(devnull)
        os.close(saved)


def run_moordyn(path, period, duration, dt, n_lines=1):
    """MoorDyn run with every coupled fairlead moved in surge; returns times, fairlead
    tensions (n, n_lines), static tensions (n_lines,) and the wall time of the time loop.
    A run whose tension turns non-finite stops there (its record ends early)."""
    import moordyn

    model = read_moordyn(path)
    fair0 = np.concatenate([model.points[str(2 * i + 2)].position for i in range(n_lines)])
    with quiet_stdout():
        system = moordyn.Create(str(path))
        moordyn.Init(system, fair0.tolist(), [0.0] * fair0.size)
        static = np.linalg.norm(np.array(_coupled_forces(system, n_lines)), axis=1)
        times, tensions = [], []
        t = 0.0
        start = time.perf_counter()
        n_steps = int(round(duration / dt))
        for k in range(n_steps):
            t = k * dt
            x = fair0.copy()
            v = np.zeros_like(x)
            x[0::3] += surge(t, period)
            v[0::3] += (surge(t + 1e-5, period) - surge(t - 1e-5, period)) / 2e-5
            forces = np.asarray(moordyn.Step(system, x.tolist(), v.tolist(), t, dt)).reshape(n_lines, 3)
            times.append(t + dt)
            tensions.append(np.linalg.norm(forces, axis=1))
            if not np.all(np.isfinite(tensions[-1])):
                break  # diverged: the caller sees a record shorter than the duration
        wall = time.perf_counter() - start
        moordyn.Close(system)
    return np.array(times), np.array(tensions), static, wall


def _coupled_forces(system, n_lines):
    import moordyn

    return [moordyn.GetPointForce(moordyn.GetPoint(system, 2 * i + 2)) for i in range(n_lines)]


def run_moorfsi(path, period, duration, step, elements=None, n_lines=1, rho_inf=0.8):
    """Our run of the same file; returns times, tensions (n, n_lines), static tensions,
    wall time of the time loops (all lines).  ``rho_inf``: the generalised-alpha
    spectral radius at infinite frequency."""
    model = read_moordyn(path)
    cables = build_cables(model, elements)
    statics = static_lines(model, cables)
    static = np.array([np.linalg.norm(statics[str(i + 1)][1]) for i in range(n_lines)])
    series, wall = [], 0.0
    for i in range(n_lines):
        lid = str(i + 1)
        cable = cables[lid]
        p0 = model.points[str(2 * i + 2)].position.copy()
        cable.prescribe_node(-1, PrescribedMotion.from_function(
            lambda t, p0=p0: p0 + np.array([surge(t, period), 0.0, 0.0]), step=1e-5))
        sim = CableSimulation(cable, statics[lid][0], step=step, rho_inf=rho_inf)
        start = time.perf_counter()
        sim.advance(duration)
        wall += time.perf_counter() - start
        # resample on the nominal step grid (halved steps add samples)
        times = np.linspace(0.0, duration, int(round(duration / step)) + 1)
        series.append(np.interp(times, np.asarray(sim.history.time), sim.history.fairlead_tension))
    return times, np.array(series).T, static, wall


def compare(t_a, y_a, t_b, y_b, t_from, t_to):
    """Pearson correlation and amplitudes ((max-min)/2) of two series over [t_from, t_to]."""
    grid = np.linspace(t_from, t_to, 2001)
    a = np.interp(grid, t_a, y_a)
    b = np.interp(grid, t_b, y_b)
    corr = correlation(a, b)
    amp_a, amp_b = (a.max() - a.min()) / 2, (b.max() - b.min()) / 2
    return corr, amp_a, amp_b


@validation_case("oc4-line-moordyn", "OC4-DeepCwind line: moorfsi ANCF vs MoorDyn, statics and surge motion")
def oc4_line_moordyn(ctx: ValidationContext) -> dict[str, Metric]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    md_segments = 40 if ctx.quick else 80
    md_dtm = 2e-3 if ctx.quick else 5e-4
    our_elements = 20 if ctx.quick else 40
    path = oc4_input(ctx.out_dir / "oc4_line.dat", md_segments, md_dtm)
    ours_path = oc4_input(ctx.out_dir / "oc4_line_moorfsi.dat", our_elements, md_dtm)
    metrics = {}
    fig, axes = plt.subplots(2, 1, figsize=(9, 7))
    for ax, period in zip(axes, (20.0, 10.0)):
        duration = 5 * period
        tm, ym, static_m, wall_m = run_moordyn(path, period, duration, dt=0.05)
        to, yo, static_o, wall_o = run_moorfsi(ours_path, period, duration, step=period / 200)
        corr, amp_o, amp_m = compare(to, yo[:, 0], tm, ym[:, 0], 3 * period, 5 * period)
        tag = f"T{int(period)}"
        metrics[f"correlation_{tag}"] = Metric(value=corr, reference=1.0, source="MoorDyn (moordyn Python package)",
                                               goal="> 0.99", met=bool(corr > 0.99))
        rel = abs(amp_o - amp_m) / amp_m
        metrics[f"amplitude_rel_diff_{tag}"] = Metric(value=float(rel), reference=float(amp_m),
                                                      source="MoorDyn tension amplitude (N)", goal="< 0.05",
                                                      met=bool(rel < 0.05))
        metrics[f"amplitude_N_{tag}"] = Metric(value=float(amp_o), reference=float(amp_m), source="MoorDyn",
                                               unit="N")
        # first-harmonic amplitudes over t = 3T .. 5T, both records resampled on 4000 times
        h_o = first_harmonic(to, yo[:, 0], period, 3 * period, 2, resample=HARMONIC_SAMPLES).amplitude
        h_m = first_harmonic(tm, ym[:, 0], period, 3 * period, 2, resample=HARMONIC_SAMPLES).amplitude
        metrics[f"first_harmonic_rel_diff_{tag}"] = Metric(
            value=abs(h_o - h_m) / h_m, reference=h_m, source="MoorDyn first-harmonic tension amplitude (N)")
        ax.plot(tm, ym[:, 0] / 1e6, label=f"MoorDyn ({md_segments} segments, dtM {md_dtm} s)")
        ax.plot(to, yo[:, 0] / 1e6, "--", label=f"moorfsi ANCF ({our_elements} elements, dt {period / 200} s)")
        ax.set_title(f"surge 8 m, period {period} s: correlation {corr:.4f}, amplitude {amp_o / 1e3:.1f} vs "
                     f"{amp_m / 1e3:.1f} kN")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("fairlead tension (MN)")
        ax.legend(fontsize=8)
        np.savetxt(ctx.out_dir / f"tension_{tag}_moorfsi.csv", np.column_stack([to, yo[:, 0]]), delimiter=",",
                   header="t_s,fairlead_tension_N", comments="")
        np.savetxt(ctx.out_dir / f"tension_{tag}_moordyn.csv", np.column_stack([tm, ym[:, 0]]), delimiter=",",
                   header="t_s,fairlead_tension_N", comments="")
        ctx.note(f"T = {period} s: wall time of the time loop, moorfsi {wall_o:.2f} s, MoorDyn {wall_m:.2f} s.")
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "oc4_tension.png", dpi=110)
    plt.close(fig)
    rel_static = abs(static_o[0] - static_m[0]) / static_m[0]
    metrics["static_tension_rel_diff"] = Metric(value=float(rel_static), reference=float(static_m[0]),
                                                source="MoorDyn static fairlead force (N) after its IC relaxation",
                                                goal="< 0.005", met=bool(rel_static < 0.005))
    metrics["static_tension_N"] = Metric(value=float(static_o[0]), reference=float(static_m[0]), source="MoorDyn",
                                         unit="N")
    ctx.note(f"Static fairlead tension: moorfsi {static_o[0]:.1f} N, MoorDyn {static_m[0]:.1f} N.")
    return metrics
