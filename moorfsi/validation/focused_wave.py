"""Thesis V.4.4: the heave+roll body under the extreme focused wave (issue 15 item 6).

Ours: ``cases/fluid_focused_wave.toml`` (a hull with a superstructure, hinged on a heaving
rod, in the focused wave of V.4.4; the case file says how the thesis's numbers were read
and how our tank is shortened) run by the coupled CSS loop as ``moorfsi run`` runs it,
twice side by side: with the added-mass stabilisation (C_am = 1, A from the PDE every 10
steps) for the whole record, and without it (C_am = 0) for a short time, where the
thesis's run "fails after a few iterations" (A33 is three times the body's mass).

References (CASES.md V.4.4; Zhao & Hu's experiment through the thesis):
- heave response peak frequency 0.97 Hz (experiment, the thesis and the monolithic code
  alike); roll peak 1.00 Hz (experiment and monolithic code; the thesis's explicit scheme
  6.67 % lower, 0.933 Hz);
- the initial added mass from the thesis's PDE, in global axes: A22(0) = 2.478 kg (sway),
  A33(0) = 45.271 kg (heave), A44(0) = 0.268 kg m^2 (roll), for the 0.29 m wide body (we
  multiply our per-metre values by 0.29 m: the thesis does not say how it converted);
- the amplitudes are given only as errors against the experiment (heave -16.8 %, roll
  +5.6 %), whose values are in a figure only: ours are reported, not scored.

The peak frequency is that of the amplitude spectrum of the motion (mean removed, a Hann
window, zero-padded to 1/16 of the record's resolution) between 0.3 and 3 Hz, refined by a
parabola through the peak bin and its neighbours.  Metrics: ``heave_peak_hz``,
``roll_peak_hz``, ``stable_unstabilised`` (False is what the thesis found),
``steps_to_failure_unstabilised``, ``stable_with_stabilisation``, the added masses at t = 0,
the largest heave and roll, the largest crest at the gauges and its time.  A stabilised
run that diverges after ``MINIMUM_RECORD`` (3 s past the focus) is analysed over the record
it has and scored ``stable_with_stabilisation`` False.  The quick version runs a coarser
mesh (h = 2.5 cm at the surface, 1.25 cm on the hull) for the same record.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation._side_by_side import replace_in_table, replace_keys, run_side_by_side, wall_text  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

WIDTH = 0.29                        # m, the body's width across the tank
HEAVE_PEAK_HZ = 0.97                # experiment, thesis and monolithic code
ROLL_PEAK_HZ = 1.00                 # experiment and monolithic code
ROLL_PEAK_HZ_THESIS = 1.00 * (1 - 0.0667)
THESIS_ADDED_MASS = {"surge": 2.478, "heave": 45.271, "pitch": 0.268}   # kg, kg, kg m^2 (A22, A33, A44)
UNSTABILISED_DURATION = 0.5         # s: long enough for the lagged added mass to blow up
EXPERIMENT_TIME_SHIFT = 8.0         # s: our t = 0 is the experiment's t = 8 s (the case file)
#: s: a stabilised run that diverged is analysed if it got this far (3 s past the focus)
MINIMUM_RECORD = 15.0


def amplitude_spectrum(t, signal, pad: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """(frequency Hz, |FFT|) of ``signal`` at the times ``t`` (s; the steps may vary: the
    record is resampled uniformly first), mean removed, Hann window, zero-padded ``pad``
    times."""
    t = np.asarray(t, float)
    n = len(t)
    uniform = np.linspace(t[0], t[-1], n)
    y = np.interp(uniform, t, np.asarray(signal, float))
    y = (y - y.mean()) * np.hanning(n)
    return np.fft.rfftfreq(pad * n, d=uniform[1] - uniform[0]), np.abs(np.fft.rfft(y, n=pad * n))


def peak_frequency(t, signal, f_min: float = 0.3, f_max: float = 3.0, pad: int = 16) -> float:
    """Frequency (Hz) of the largest value of :func:`amplitude_spectrum` in [f_min, f_max],
    refined by the parabola through the peak and its two neighbours."""
    frequency, spectrum = amplitude_spectrum(t, signal, pad)
    band = np.flatnonzero((frequency >= f_min) & (frequency <= f_max))
    k = band[np.argmax(spectrum[band])]
    if 0 < k < len(spectrum) - 1:
        a, b, c = spectrum[k - 1], spectrum[k], spectrum[k + 1]
        shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c != 0 else 0.0
        return float(frequency[k] + shift * (frequency[1] - frequency[0]))
    return float(frequency[k])


def _texts(text: str, quick: bool) -> dict[str, str]:
    if quick:
        text = replace_keys(text, {"h_surface": "0.025", "h_wall": "0.0125", "h_far": "0.2", "dt_max": "4e-3"})
    unstabilised = replace_in_table(text, "[fluid.coupling]", {"added_mass_scale": "0.0"})
    unstabilised = replace_in_table(unstabilised, "[fluid]", {"duration": f"{UNSTABILISED_DURATION:g}"})
    return {"stabilised": text, "unstabilised": unstabilised}


@validation_case("focused-wave", "Thesis V.4.4: a heave+roll body with a superstructure under the extreme "
                 "focused wave, with and without the added-mass stabilisation: response peak frequencies, "
                 "the initial added mass")
def focused_wave(ctx: ValidationContext) -> dict[str, Metric]:
    text = ctx.case_path("fluid_focused_wave.toml").read_text()
    start = time.perf_counter()
    status = run_side_by_side(_texts(text, ctx.quick), Path(ctx.out_dir), max_parallel=2, resume=True,
                              skipped=(skipped := []), resumed=(resumed := []))
    # runs finished by an earlier invocation are not rerun: their time is not this one's
    wall = None if skipped or resumed else time.perf_counter() - start
    ctx.processes = 2
    out = Path(ctx.out_dir)
    runs = {label: np.genfromtxt(out / label / "run" / "motions.csv", delimiter=",", names=True, ndmin=1)
            for label in status}
    # a stabilised run that diverged after the focus is analysed over the record it has
    stabilised_json = json.loads((out / "stabilised" / "run" / "run.json").read_text())
    stable = status["stabilised"] == 0 and bool(stabilised_json.get("complete"))
    reached = float(runs["stabilised"]["t_s"][-1])
    if not stable and reached < MINIMUM_RECORD:
        raise RuntimeError(f"the stabilised run stopped at t = {reached:.3g} s, before {MINIMUM_RECORD} s "
                           f"(status {status['stabilised']}); see {out}/stabilised/run.log")
    unstabilised_json = json.loads((out / "unstabilised" / "run" / "run.json").read_text())
    stable_unstabilised = status["unstabilised"] == 0 and bool(unstabilised_json.get("complete"))
    steps_unstabilised = int(len(runs["unstabilised"]))

    d = runs["stabilised"]
    t, heave, roll = d["t_s"], d["hull_heave_m"], np.radians(d["hull_pitch_deg"])
    heave_peak, roll_peak = peak_frequency(t, heave), peak_frequency(t, roll)
    gauges = np.genfromtxt(out / "stabilised" / "run" / "gauges.csv", delimiter=",", names=True)
    gauge_names = [name for name in gauges.dtype.names if name.startswith("elevation_")]
    crests = {name: (float(np.max(gauges[name])), float(gauges["t_s"][np.argmax(gauges[name])]))
              for name in gauge_names}
    added = {dof: float(d[f"hull_added_mass_{dof}_{unit}"][0]) * WIDTH
             for dof, unit in (("surge", "kg"), ("heave", "kg"), ("pitch", "kgm2"))}

    _plot(ctx, runs, gauges, gauge_names, heave_peak, roll_peak)
    lines = ["| | moorfsi | thesis | experiment |", "|---|---|---|---|",
             f"| heave peak (Hz) | {heave_peak:.3f} | 0.97 | 0.97 |",
             f"| roll peak (Hz) | {roll_peak:.3f} | {ROLL_PEAK_HZ_THESIS:.3f} (-6.67 %) | 1.00 |",
             f"| A22(0) sway (kg, x {WIDTH} m) | {added['surge']:.3f} | {THESIS_ADDED_MASS['surge']} | |",
             f"| A33(0) heave (kg) | {added['heave']:.2f} | {THESIS_ADDED_MASS['heave']} | |",
             f"| A44(0) roll (kg m^2) | {added['pitch']:.4f} | {THESIS_ADDED_MASS['pitch']} | |",
             f"| largest heave excursion (m) | {np.max(np.abs(heave - heave[0])):.4f} | (-16.8 % vs exp.) | figure only |",
             f"| largest roll (deg) | {np.degrees(np.max(np.abs(roll))):.2f} | (+5.6 % vs exp.) | figure only |",
             f"| unstabilised run | {'stable' if stable_unstabilised else f'failed after {steps_unstabilised} steps'} "
             "| failed after a few iterations | |"]
    ctx.note("\n".join(lines))
    crest_text = ", ".join(f"{name}: {value:.4f} m at t = {when:.2f} s (experiment's {when + EXPERIMENT_TIME_SHIFT:.2f} s)"
                           for name, (value, when) in crests.items())
    ctx.note(f"Largest crests at the gauges: {crest_text}.  Both runs side by side: {wall_text(wall, skipped, resumed)}; the "
             f"unstabilised one ran {UNSTABILISED_DURATION} s at most ({unstabilised_json.get('diverged', 'no divergence')}).  "
             + ("The stabilised run completed." if stable else
                f"The stabilised run diverged at t = {reached:.4g} s (the experiment's {reached + EXPERIMENT_TIME_SHIFT:.4g} s): "
                f"{stabilised_json.get('diverged')}; its record up to there is analysed."))
    return {
        "heave_peak_hz": Metric(heave_peak, reference=HEAVE_PEAK_HZ, unit="Hz",
                                source="experiment (Zhao & Hu), thesis and monolithic code alike (thesis V.4.4)",
                                goal="reported beside 0.97 Hz"),
        "roll_peak_hz": Metric(roll_peak, reference=ROLL_PEAK_HZ, unit="Hz",
                               source="experiment and monolithic code (the thesis's explicit scheme: 0.933 Hz)",
                               goal="reported beside 1.00 Hz"),
        "stable_unstabilised": Metric(stable_unstabilised, reference=False,
                                      source="thesis V.4.4: without stabilisation the run fails after a few iterations",
                                      goal="False (the instability is unconditional at A33/m = 3)",
                                      met=not stable_unstabilised),
        "steps_to_failure_unstabilised": Metric(None if stable_unstabilised else steps_unstabilised,
                                                goal="reported (thesis: a few iterations)"),
        "stable_with_stabilisation": Metric(stable, reference=True, goal="the whole record",
                                            source="thesis V.4.4 (stable with AME + IV.17)", met=stable),
        "stabilised_record_s": Metric(reached, unit="s", goal="the case's duration (the analysed record)"),
        "added_mass_heave_0_kg": Metric(added["heave"], reference=THESIS_ADDED_MASS["heave"], unit="kg",
                                        source="thesis V.4.4, A33(0) from its PDE (per 0.29 m of width here)"),
        "added_mass_sway_0_kg": Metric(added["surge"], reference=THESIS_ADDED_MASS["surge"], unit="kg",
                                       source="thesis V.4.4, A22(0)"),
        "added_mass_roll_0_kgm2": Metric(added["pitch"], reference=THESIS_ADDED_MASS["pitch"], unit="kg m^2",
                                         source="thesis V.4.4, A44(0) (printed as kg)"),
        "heave_max_excursion_m": Metric(float(np.max(np.abs(heave - heave[0]))), unit="m",
                                        goal="reported (the experiment's value is in a figure only)"),
        "roll_max_deg": Metric(float(np.degrees(np.max(np.abs(roll)))), unit="deg", goal="reported"),
        "run_wall_time_s": Metric(wall, unit="s", source="both runs side by side on two cores "
                                  "(thesis: 196 cores x 57 h for 30 s)"),
    }


def _plot(ctx, runs, gauges, gauge_names, heave_peak, roll_peak) -> None:
    figure, axes = plt.subplots(2, 2, figsize=(12, 7))
    d = runs["stabilised"]
    axes[0, 0].plot(gauges["t_s"] + EXPERIMENT_TIME_SHIFT, gauges[gauge_names[-1]], label="gauge up-tank of the hull")
    axes[0, 0].set_ylabel("elevation (m)")
    axes[0, 0].set_title("Focused wave (thesis V.4.4), experiment's clock")
    axes[1, 0].plot(d["t_s"] + EXPERIMENT_TIME_SHIFT, d["hull_heave_m"], label="heave (m)")
    axes[1, 0].plot(d["t_s"] + EXPERIMENT_TIME_SHIFT, np.radians(d["hull_pitch_deg"]), label="roll (rad)")
    axes[1, 0].set_xlabel("t (s)")
    axes[1, 0].set_title("Motions, with the stabilisation")
    for key, label, peak, reference in (("hull_heave_m", "heave", heave_peak, HEAVE_PEAK_HZ),
                                        ("hull_pitch_deg", "roll", roll_peak, ROLL_PEAK_HZ)):
        frequency, spectrum = amplitude_spectrum(d["t_s"], d[key])
        axes[0, 1].plot(frequency, spectrum / spectrum.max(), label=f"{label}: peak {peak:.3f} Hz (ref. {reference})")
    axes[0, 1].set_xlim(0, 2.5)
    axes[0, 1].set_xlabel("f (Hz)")
    axes[0, 1].set_title("Amplitude spectra (normalised)")
    u = runs["unstabilised"]
    axes[1, 1].plot(np.arange(1, len(u) + 1), np.abs(u["hull_force_z_N"]), label="C_am = 0")
    axes[1, 1].plot(np.arange(1, min(len(d), 3 * len(u) + 10) + 1),
                    np.abs(d["hull_force_z_N"][:min(len(d), 3 * len(u) + 10)]), label="C_am = 1")
    axes[1, 1].set_yscale("log")
    axes[1, 1].set_xlabel("step")
    axes[1, 1].set_ylabel("|vertical fluid force| (N/m)")
    axes[1, 1].set_title("Without the stabilisation")
    finish_figure(figure, list(axes.ravel()), ctx.out_dir / "focused_wave.png", legend_size=7)
