"""Validation of the wave theories (issue 3; thesis III.2, V.4.4, V.6).

- ``fenton-raschii``: our Fenton solver against raschii (test dependency) for seven
  waves from deep to shallow water and H/H_break = 0.1 to 0.9.
- ``jonswap-hs``: a discretisation check, Hs = 4 sqrt(m0) of the discretised JONSWAP
  spectrum against the input Hs (which the default normalisation makes exact over
  (0, inf)), and the spectral peak against Tp; and the spectral shape against the
  independent JONSWAP formula of DNV-RP-C205 (2010, 3.5.5), with the literal Goda
  normalisation (``normalisation="goda"``) reported beside it.
- ``focused-wave-V44``: the V.4.4 focused wave.  The elevation at (x_f, t_f) is an
  identity check (the amplitudes are normalised to sum to a_f and the phases vanish at
  the focus); the comparisons are the thesis's V.16 focus shift and focus time against
  the linear group-velocity estimate, and the thesis's nonlinear crest (the Hs scale it
  needed for a 0.06 m crest) against the second-order (Dean & Sharma) crest.
"""

from __future__ import annotations

import csv
import math
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.constants import GRAVITY  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402
from moorfsi.waves.dispersion import wavenumber  # noqa: E402
from moorfsi.waves.second_order import sum_frequency_elevation  # noqa: E402
from moorfsi.waves import (  # noqa: E402
    JONSWAP,
    Fenton,
    Focused,
    Irregular,
    PiersonMoskowitz,
    fenton_breaking_height,
)

#: (period s, depth m, H / H_break): deep to shallow water, 0.1 to 0.9 of the limit
FENTON_WAVES = [(8.0, math.inf, 0.9), (6.0, 200.0, 0.5), (8.0, 30.0, 0.7),
                (10.0, 10.0, 0.9), (12.0, 5.0, 0.3), (3.0, 2.0, 0.1), (20.0, 5.0, 0.6)]


@validation_case("fenton-raschii", "Fenton stream-function waves against raschii, deep to "
                 "shallow, H/H_break 0.1-0.9: wavelength, crest, velocities at crest and trough")
def fenton_raschii(ctx: ValidationContext) -> dict[str, Metric]:
    try:  # a test dependency (the peer), not a runtime one
        import raschii
        from raschii.wave_fenton import fenton_coefficients
    except ImportError:
        raise RuntimeError("the fenton-raschii case needs raschii: pip install "
                           "'moorfsi[test]'") from None

    model, _ = raschii.get_wave_model("Fenton")
    n = 20 if ctx.quick else 30
    rows = []
    for period, depth, ratio in FENTON_WAVES:
        height = ratio * fenton_breaking_height(period, depth)
        start = time.perf_counter()
        ours = Fenton(height, period, depth, n_fourier=n)
        ours_time = time.perf_counter() - start
        # raschii measures z from the bed; its deep-water mode (depth -1 = 25 wavelengths)
        # overflows in velocity(), so the velocities use the finite depth 3 wavelengths
        raschii_depth = depth if math.isfinite(depth) else -1.0
        start = time.perf_counter()
        by_period = model(height=height, depth=raschii_depth, period=period, N=n)
        raschii_time = time.perf_counter() - start
        offset = depth if math.isfinite(depth) else 3.0 * ours.wavelength
        same = model(height=height, depth=offset, length=ours.wavelength, N=n)
        crest = float(same.surface_elevation(0.0, 0.0)) - offset
        trough = float(same.surface_elevation(same.length / 2, 0.0)) - offset
        xs = np.array([0.0, ours.wavelength / 2])
        zs = np.array([ours.crest_elevation, ours.trough_elevation])
        theirs_v = same.velocity(xs, zs + offset, 0.0, all_points_wet=True)
        ours_v = ours.velocity(xs, 0.0, zs, 0.0)[:, [0, 2]]
        scale = float(np.max(np.abs(theirs_v)))
        # raschii's Newton tolerance is 1e-8 on residuals scaled by the depth; its
        # module function takes a tighter one (same equations, same solver)
        tight = fenton_coefficients(height, offset, ours.wavelength, n, GRAVITY,
                                    tolerance=1e-12, relax=0.5)
        tight_crest = float(tight["eta"][0]) - offset
        rows.append({
            "period_s": period, "depth_m": depth, "H_over_Hbreak": ratio, "height_m": height,
            "wavelength_m": ours.wavelength, "raschii_wavelength_m": by_period.length,
            "wavelength_rel": abs(by_period.length / ours.wavelength - 1),
            "period_rel": abs(same.period / period - 1),
            "crest_m": ours.crest_elevation, "raschii_crest_m": crest,
            "crest_rel": abs(ours.crest_elevation / crest - 1),
            "trough_rel": abs(ours.trough_elevation / trough - 1),
            "crest_rel_raschii_tol_1e-12": abs(ours.crest_elevation / tight_crest - 1),
            "u_crest": ours_v[0, 0], "raschii_u_crest": theirs_v[0, 0],
            "u_crest_rel": abs(ours_v[0, 0] / theirs_v[0, 0] - 1),
            "u_trough": ours_v[1, 0], "raschii_u_trough": theirs_v[1, 0],
            "u_trough_rel": abs(ours_v[1, 0] / theirs_v[1, 0] - 1),
            "w_rel_to_max_speed": float(np.max(np.abs(ours_v[:, 1] - theirs_v[:, 1]))) / scale,
            "ours_solve_s": ours_time, "raschii_period_solve_s": raschii_time,
        })
    keys = ["wavelength_rel", "period_rel", "crest_rel", "trough_rel", "u_crest_rel",
            "u_trough_rel", "w_rel_to_max_speed"]
    worst = max(max(row[k] for k in keys) for row in rows)
    with open(ctx.out_dir / "fenton_raschii.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    _plot_fenton(ctx, rows, n, model)

    v6 = Fenton(0.20608, 1.71, 4.0, n_fourier=n)
    v6_stokes = Fenton(0.20608, 1.71, 4.0, n_fourier=n, criterion="stokes")
    ctx.note(
        f"N = {n} Fourier terms for both codes.  raschii gets our wavelength for the "
        "crest and velocity comparison (the same wave) and the period for the wavelength "
        "comparison (its secant search on the length stops at 1e-4 m).  raschii's "
        "deep-water mode (depth = -1 -> 25 wavelengths) returns nan velocities "
        "(cosh(157 j) overflows for j >= 5), so for the deep wave its velocities use a "
        "finite depth of 3 wavelengths (e^{-2kd} = 4e-17).  H_break is Fenton's (1990) "
        "highest-wave fit with the linear wavelength.  Worst relative difference per "
        "quantity: " + ", ".join(f"{k} {max(r[k] for r in rows):.2e}" for k in keys) + ".  "
        "These ~1e-7 differences are raschii's stopping tolerance (1e-8 on residuals "
        "scaled by the depth, i.e. 1e-8 d / H relative): with raschii's own "
        "fenton_coefficients at tolerance 1e-12 the crest elevations agree to "
        f"{max(r['crest_rel_raschii_tol_1e-12'] for r in rows):.1e}.  "
        f"V.6 wave (H = 0.20608 m, T = 1.71 s, d = 4 m): lambda = {v6.wavelength:.4f} m "
        f"(Eulerian current 0), {v6_stokes.wavelength:.4f} m (no mass transport); the "
        "thesis prints 4.66 m.")
    return {
        "max_rel_diff": Metric(value=worst, reference=0.0,
                               source="raschii 2.0 FentonWave (Rienecker & Fenton 1981)",
                               goal="< 1e-4", met=bool(worst < 1e-4)),
        "crest_rel_diff_raschii_tol_1e-12": Metric(
            value=max(r["crest_rel_raschii_tol_1e-12"] for r in rows), reference=0.0,
            source="raschii.wave_fenton.fenton_coefficients(tolerance=1e-12)",
            goal="< 1e-8", met=bool(max(r["crest_rel_raschii_tol_1e-12"] for r in rows) < 1e-8)),
        "n_waves": Metric(value=len(rows), goal=">= 6", met=len(rows) >= 6),
        "wavelength_V6_m": Metric(value=v6.wavelength, reference=4.66,
                                  source="thesis V.6 (CASES.md V.6), printed to 3 digits",
                                  goal="", met=None, unit="m"),
    }


def _plot_fenton(ctx, rows, n, model):
    fig, ax = plt.subplots(figsize=(7, 4))
    for row in rows:
        depth = row["depth_m"]
        wave = Fenton(row["height_m"], row["period_s"], depth, n_fourier=n)
        x = np.linspace(-0.5, 0.5, 201) * wave.wavelength
        label = f"T={row['period_s']:g} s, d={depth:g} m, H/Hb={row['H_over_Hbreak']:g}"
        ax.plot(x / wave.wavelength, wave.elevation(x, 0.0, 0.0) / wave.height, label=label)
        offset = depth if math.isfinite(depth) else 3.0 * wave.wavelength
        other = model(height=row["height_m"], depth=offset, length=wave.wavelength, N=n)
        ax.plot(x[::10] / wave.wavelength, (other.surface_elevation(x[::10], 0.0) - offset)
                / wave.height, "k.", ms=3)
    ax.set_xlabel("x / wavelength")
    ax.set_ylabel("elevation / H")
    ax.set_title("Fenton waves: moorfsi (lines), raschii (dots)")
    ax.legend(fontsize=6)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "fenton_profiles.png", dpi=110)
    plt.close(fig)


def dnv_jonswap(f, hs, tp, gamma):
    """JONSWAP of DNV-RP-C205 (2010), 3.5.5.1-5, written independently of
    ``moorfsi.waves.spectra``: S(omega) = A_gamma S_PM(omega) gamma^exp(-(omega - omega_p)^2
    / (2 sigma^2 omega_p^2)), S_PM = 5/16 Hs^2 omega_p^4 omega^-5 exp(-5/4 (omega/omega_p)^-4),
    A_gamma = 1 - 0.287 ln(gamma), sigma = 0.07 / 0.09 below / above omega_p; returned per Hz
    (S(f) = 2 pi S(omega))."""
    omega = 2 * np.pi * np.asarray(f, dtype=float)
    wp = 2 * np.pi / tp
    sigma = np.where(omega <= wp, 0.07, 0.09)
    pm = 5.0 / 16.0 * hs**2 * wp**4 * omega**-5.0 * np.exp(-1.25 * (omega / wp) ** -4)
    peak = gamma ** np.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)
    return 2 * np.pi * (1.0 - 0.287 * math.log(gamma)) * pm * peak


@validation_case("jonswap-hs", "JONSWAP (III.54-56) and Pierson-Moskowitz: a discretisation "
                 "check (Hs from m0 of the discretised spectrum within 1 % of Hs, peak at Tp) "
                 "and the spectral shape against DNV-RP-C205")
def jonswap_hs(ctx: ValidationContext) -> dict[str, Metric]:
    hs, tp, depth = 3.0, 10.0, 100.0
    n = 100 if ctx.quick else 400
    f_min, f_max = 0.5 / tp, 4.0 / tp
    gammas = [1.0, 2.0, 3.3, 5.0, 7.0]
    rows = []
    fig, ax = plt.subplots(figsize=(7, 4))
    fine = np.linspace(0.2 / tp, 4.0 / tp, 400001)
    band = (fine >= f_min) & (fine <= f_max)
    for gamma in gammas:
        spectrum = JONSWAP(hs, tp, gamma)
        wave = Irregular(spectrum, depth, n, f_min, f_max, seed=1)
        literal = JONSWAP(hs, tp, gamma, normalisation="goda")
        ours, dnv = spectrum(fine), dnv_jonswap(fine, hs, tp, gamma)
        # shape: each spectrum over its own m0 on the same grid (trapezoidal rule), compared
        # over the band relative to the peak of the normalised DNV shape
        shape_ours = ours / np.trapezoid(ours, fine)
        shape_dnv = dnv / np.trapezoid(dnv, fine)
        shape_diff = float(np.max(np.abs(shape_ours - shape_dnv)[band]) / np.max(shape_dnv))
        rows.append({
            "gamma": gamma,
            "hs_m0_discrete": wave.significant_height(),
            "hs_rel_error": abs(wave.significant_height() / hs - 1),
            "peak_period_rel_error": abs(1.0 / fine[np.argmax(spectrum(fine))] / tp - 1),
            "goda_literal_hs_m0": literal.significant_height(),
            "dnv_shape_rel_diff": shape_diff,
            "dnv_hs_m0": 4.0 * math.sqrt(float(np.trapezoid(dnv, fine))),
            "ours_over_dnv_level": float(np.median(ours[band] / dnv[band])),
            "goda_over_dnv_level": float(np.median(literal(fine)[band] / dnv[band])),
        })
        ax.plot(fine[::200], spectrum(fine[::200]), label=f"gamma = {gamma:g}")
        ax.plot(wave.frequencies, wave.amplitudes**2 / (2 * wave.bandwidths), "k.", ms=2)
    ax.plot(fine[::4000], dnv_jonswap(fine[::4000], hs, tp, 3.3), "r+", ms=4, label="DNV-RP-C205, gamma 3.3")
    pm = Irregular(PiersonMoskowitz(hs, tp), depth, n, f_min, f_max, seed=1)
    pm_error = abs(pm.significant_height() / hs - 1)
    ax.set_xlabel("f (Hz)")
    ax.set_ylabel("S (m$^2$/Hz)")
    ax.set_title(f"JONSWAP, Hs = {hs} m, Tp = {tp} s; dots: {n} components")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "jonswap_spectra.png", dpi=110)
    plt.close(fig)
    with open(ctx.out_dir / "jonswap_hs.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    worst = max(max(r["hs_rel_error"] for r in rows), pm_error)
    peak = max(r["peak_period_rel_error"] for r in rows)
    literal_333 = next(r["goda_literal_hs_m0"] for r in rows if r["gamma"] == 3.3) / hs - 1
    shape = max(r["dnv_shape_rel_diff"] for r in rows)
    level = max((r["ours_over_dnv_level"] - 1 for r in rows), key=abs)
    ctx.note(
        f"{n} components at the centres of equal bins in [{f_min:g}, {f_max:g}] Hz "
        "(0.5 f_p to 4 f_p); Hs_m0 = 4 sqrt(sum a_i^2 / 2).  hs_rel_error is a "
        "discretisation check: the default normalisation makes 4 sqrt(m0) = Hs over (0, inf) "
        "by construction, and the error is the energy outside the band (about 0.2 % of Hs) "
        "plus the midpoint rule.  The default "
        "normalisation keeps Goda's shape and rescales beta so that 4 sqrt(m0) = Hs over "
        "(0, inf); Goda's beta_J of III.56 taken literally is fitted to H_1/3 and gives "
        f"4 sqrt(m0) = {1 + literal_333:.4f} Hs at gamma = 3.3 (see jonswap_hs.csv for "
        "each gamma); that literal spectrum is available as normalisation = 'goda'.")
    ctx.note(
        "Shape against DNV-RP-C205 (2010) 3.5.5 (a separate implementation, in omega, with "
        "DNV's normalising factor A_gamma = 1 - 0.287 ln gamma): each spectrum divided by its "
        "own m0, largest difference over 0.5-4 f_p relative to the peak, "
        f"{shape:.1e} (gamma 1-7).  Levels S / S_DNV (ours, m0 normalisation; Goda's literal "
        "beta_J, normalisation='goda'): "
        + "; ".join(f"gamma {r['gamma']:g}: {r['ours_over_dnv_level']:.4f}, "
                    f"{r['goda_over_dnv_level']:.4f}" for r in rows)
        + ".  4 sqrt(m0) over 0.2-4 f_p / Hs: DNV "
        + ", ".join(f"{r['dnv_hs_m0'] / hs:.4f}" for r in rows) + "; Goda literal (over (0, inf)) "
        + ", ".join(f"{r['goda_literal_hs_m0'] / hs:.4f}" for r in rows) + ".")
    return {
        "hs_rel_error": Metric(value=worst, reference=0.0,
                               source="discretisation check: the input Hs, exact for the "
                                      "continuous m0-normalised spectrum by construction",
                               goal="< 0.01", met=bool(worst < 0.01)),
        "peak_period_rel_error": Metric(value=peak, reference=0.0, source="input Tp",
                                        goal="< 1e-4", met=bool(peak < 1e-4)),
        "dnv_shape_rel_diff": Metric(value=shape, reference=0.0,
                                     source="DNV-RP-C205 (2010) 3.5.5 JONSWAP, gamma 1-7, "
                                            "each spectrum over its own m0",
                                     goal="< 1e-9 (the same shape; rounding only)",
                                     met=bool(shape < 1e-9)),
        "dnv_level_rel_diff": Metric(value=level, reference=0.0,
                                     source="DNV-RP-C205 (2010) 3.5.5 with its normalising factor "
                                            "A_gamma = 1 - 0.287 ln gamma: S_ours / S_DNV - 1, "
                                            "worst of gamma 1-7 (Goda literal: see the report)",
                                     goal="reported (A_gamma is DNV's approximation of the m0 "
                                          "normalisation)", met=None),
        "goda_literal_hs_rel_error": Metric(value=literal_333, reference=0.0,
                                            source="thesis III.56 beta_J, gamma 3.3 "
                                                   "(normalisation='goda')",
                                            goal="", met=None),
    }


#: thesis V.4.4: the numerical (nonlinear) wave with the V.16 shift focuses at x_f = 7 m at
#: t = 20.3 s (as the experiment), and needs the Hs scale 0.0320 m instead of the analytical
#: 0.0365 m for a 0.06 m crest
THESIS_FOCUS_TIME = 20.3
THESIS_FOCUS_SHIFT = 0.5
THESIS_HS_ANALYTICAL = 0.0365
THESIS_HS_NUMERICAL = 0.0320
#: goal on the second-order crest: the third-order terms are O((k_p a)^2) of the crest,
#: (4.29 x 0.053)^2 = 5 % here
SECOND_ORDER_TOLERANCE = 0.05


def group_velocity(omega, depth):
    """Linear group velocity (m/s): c_g = (omega / k) (1 + 2 k d / sinh 2 k d) / 2."""
    k = float(wavenumber(omega, depth, GRAVITY))
    return omega / k * 0.5 * (1.0 + 2.0 * k * depth / math.sinh(2.0 * k * depth)), k


def second_order_crest(wave, x, t):
    """Largest eta1 + eta2 (m) of ``wave`` at x (m) over the times t (s), and eta1 there."""
    total = wave.elevation(x, 0.0, t) + sum_frequency_elevation(wave, x, t)
    i = int(np.argmax(total))
    return float(total[i]), float(wave.elevation(x, 0.0, t[i]))


@validation_case("focused-wave-V44", "Thesis V.4.4 focused wave: 29 JONSWAP components "
                 "0.6-1.6 Hz, a_f = 0.06 m at x_f = 7 m, t_f = 20 s, depth 0.4 m")
def focused_wave_v44(ctx: ValidationContext) -> dict[str, Metric]:
    depth, x_f, t_f, a_f = 0.4, 7.0, 20.0, 0.06
    spectrum = JONSWAP(THESIS_HS_ANALYTICAL, 1.0, 3.3)  # gamma not stated in the thesis
    plain = Focused(spectrum, depth, 29, 0.6, 1.6, x_f, t_f, a_f)
    shifted = Focused(spectrum, depth, 29, 0.6, 1.6, x_f, t_f, a_f, focus_shift=THESIS_FOCUS_SHIFT)
    error = abs(float(plain.elevation(x_f, 0.0, t_f)) - a_f)
    t = np.linspace(0.0, 30.0, 30001)
    eta_plain = plain.elevation(x_f, 0.0, t)
    eta_shifted = shifted.elevation(x_f, 0.0, t)
    x = np.linspace(4.0, 10.0, 6001)
    profile = shifted.elevation(x, 0.0, t_f)
    focus_x_shifted = float(x[np.argmax(profile)])
    peak_time = float(t[np.argmax(eta_shifted)])

    # linear group-velocity estimate: a group focused at x_f - 0.5 m at t_f reaches x_f
    # 0.5 m / c_g(f_p) later; the thesis's wave reached it 0.3 s later
    c_g, k_p = group_velocity(2 * math.pi * spectrum.peak_frequency, depth)
    c_p = 2 * math.pi * spectrum.peak_frequency / k_p
    group_time = t_f + THESIS_FOCUS_SHIFT / c_g
    group_shift = c_g * (THESIS_FOCUS_TIME - t_f)

    # second-order crest of the linear wave the thesis fed its model (Hs scale 0.0320 m:
    # linear crest a_f 0.0320/0.0365), at its linear focus (x_f - 0.5 m, t_f)
    scale = THESIS_HS_NUMERICAL / THESIS_HS_ANALYTICAL
    fed = Focused(spectrum, depth, 29, 0.6, 1.6, x_f, t_f, a_f * scale, focus_shift=THESIS_FOCUS_SHIFT)
    near = np.linspace(t_f - 1.0, t_f + 1.0, 4001)
    crest2, crest1 = second_order_crest(fed, x_f - THESIS_FOCUS_SHIFT, near)
    # the Hs scale whose second-order crest is a_f: eta1 + c eta1^2 = a_f (eta2 ~ eta1^2)
    c2 = (crest2 - crest1) / crest1**2
    linear_needed = (math.sqrt(1.0 + 4.0 * c2 * a_f) - 1.0) / (2.0 * c2)
    hs_second_order = THESIS_HS_ANALYTICAL * linear_needed / a_f
    hs_diff = hs_second_order / THESIS_HS_NUMERICAL - 1.0
    crest_diff = crest2 / a_f - 1.0

    fig, axes = plt.subplots(2, 1, figsize=(8, 6))
    axes[0].plot(t, eta_plain, lw=0.9, label="III.61-63 (focus at 7 m)")
    axes[0].plot(t, eta_shifted, lw=0.9, label="V.16 shift 0.5 m (linear focus 6.5 m)")
    axes[0].axvline(THESIS_FOCUS_TIME, color="k", ls=":", lw=0.8, label="thesis focus time 20.3 s")
    axes[0].axvline(group_time, color="C3", ls="--", lw=0.8, label="t_f + 0.5 m / c_g(f_p)")
    axes[0].set_xlim(14, 26)
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("elevation at x = 7 m (m)")
    axes[0].legend(fontsize=8)
    axes[1].plot(x, plain.elevation(x, 0.0, t_f), lw=0.9, label="III.61-63")
    axes[1].plot(x, profile, lw=0.9, label="V.16")
    axes[1].plot(x, fed.elevation(x, 0.0, t_f) + sum_frequency_elevation(fed, x, t_f), lw=0.9,
                 label="V.16, Hs scale 0.0320 m, second order")
    axes[1].set_xlabel("x (m)")
    axes[1].set_ylabel(f"elevation at t = {t_f:g} s (m)")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(ctx.out_dir / "focused_wave_V44.png", dpi=110)
    plt.close(fig)
    hs_equivalent = plain.equivalent_significant_height()
    ctx.note(
        "Case file cases/focused_wave_V44.toml.  29 frequencies 0.6..1.6 Hz inclusive "
        "(the wavemaker's), JONSWAP gamma = 3.3 (not stated in the thesis), linear "
        "kinematics.  focus_elevation_error_m is an identity check: the amplitudes are "
        "normalised to sum to a_f and every phase vanishes at (x_f, t_f).  With the V.16 "
        "correction the linear wave at x = 7 m peaks at "
        f"t = {peak_time:.3f} s with {eta_shifted.max():.4f} m; the thesis's numerical "
        "(nonlinear) wave focuses at 7 m at 20.3 s.  The Hs of the same JONSWAP shape "
        f"whose sqrt(2 S df) sum to a_f is {hs_equivalent:.4f} m (thesis: about 0.0365 m; "
        "it depends on gamma and the frequency spacing).")
    ctx.note(
        f"Linear group velocity at f_p = 1 Hz, d = 0.4 m: k_p = {k_p:.4f} 1/m (k_p d = "
        f"{k_p * depth:.3f}), c_g = {c_g:.4f} m/s (phase speed {c_p:.4f} m/s).  A linear "
        "group focused 0.5 m upstream at t_f reaches x_f = 7 m at t_f + 0.5 / c_g = "
        f"{group_time:.3f} s (thesis: 20.3 s); the thesis's 0.3 s delay is a shift of "
        f"c_g x 0.3 s = {group_shift:.3f} m at the group velocity (thesis: 0.5 m).  The "
        f"thesis's focus moved 0.5 m in 0.3 s, {0.5 / 0.3:.2f} m/s, faster than the linear "
        "group: the linear estimate does not account for the thesis's V.16 shift and focus "
        "time (the thesis attributes them to nonlinear wave-wave interaction).")
    ctx.note(
        "Second-order crest (moorfsi.waves.second_order, Dean & Sharma 1981 sum-frequency "
        "terms, Forristall 2000; the difference-frequency set-down is not included) of the "
        f"linear wave with the thesis's Hs scale 0.0320 m (linear crest {crest1:.5f} m) at "
        f"its linear focus: {crest2:.5f} m against the thesis's nonlinear {a_f} m "
        f"({crest_diff:+.1%}); the Hs scale whose second-order crest is 0.06 m is "
        f"{hs_second_order:.4f} m against the thesis's 0.0320 m ({hs_diff:+.1%}).  Goal "
        f"{SECOND_ORDER_TOLERANCE:.0%}: the size of the third-order terms, (k_p a)^2.")
    return {
        "focus_elevation_error_m": Metric(value=error, reference=0.0,
                                          source="identity check (true by construction): "
                                                 "amplitudes sum to a_f, phases 0 at (x_f, t_f) "
                                                 "(thesis III.61-63)",
                                          goal="< 1e-10", met=bool(error < 1e-10), unit="m"),
        "shifted_focus_x_m": Metric(value=focus_x_shifted, reference=6.5,
                                    source="identity check: thesis V.16 puts the linear focus "
                                           "at x_f - 0.5",
                                    goal="within 1 mm", met=abs(focus_x_shifted - 6.5) < 1e-3,
                                    unit="m"),
        "shifted_peak_time_at_7m_s": Metric(value=peak_time, reference=THESIS_FOCUS_TIME,
                                            source="thesis V.4.4 numerical focus time",
                                            goal="", met=None, unit="s"),
        "focus_time_group_velocity_s": Metric(
            value=group_time, reference=THESIS_FOCUS_TIME,
            source="linear estimate t_f + 0.5 m / c_g(f_p) vs thesis V.4.4 (numerical and "
                   "experimental focus at 7 m: 20.3 s)",
            goal="reported (the thesis attributes its shift to nonlinear interaction)",
            met=None, unit="s"),
        "focus_shift_group_velocity_m": Metric(
            value=group_shift, reference=THESIS_FOCUS_SHIFT,
            source="linear estimate c_g(f_p) x (20.3 - 20) s vs thesis V.16 shift 0.5 m",
            goal="reported", met=None, unit="m"),
        "second_order_crest_m": Metric(
            value=crest2, reference=a_f,
            source="Dean & Sharma second-order crest of the Hs 0.0320 m linear wave vs the "
                   "thesis's nonlinear crest 0.06 m (V.4.4)",
            goal=f"within {SECOND_ORDER_TOLERANCE:.0%}",
            met=bool(abs(crest_diff) <= SECOND_ORDER_TOLERANCE), unit="m"),
        "second_order_hs_scale_m": Metric(
            value=hs_second_order, reference=THESIS_HS_NUMERICAL,
            source="Hs scale whose second-order crest is 0.06 m vs the thesis's 0.0320 m (V.4.4)",
            goal=f"within {SECOND_ORDER_TOLERANCE:.0%}",
            met=bool(abs(hs_diff) <= SECOND_ORDER_TOLERANCE), unit="m"),
        "equivalent_hs_m": Metric(value=hs_equivalent, reference=0.0365,
                                  source="thesis V.4.4 analytical Hs", goal="", met=None,
                                  unit="m"),
    }
