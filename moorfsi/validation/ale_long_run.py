"""Beyond the thesis: no mesh tangling in long multi-DOF runs (issue 15 item 11).

``cases/fluid_box_in_waves.toml``: a box free in surge, heave and pitch (a soft surge
spring against the drift) in regular waves, run for 100 wave periods twice, side by side:
with total ALE (the mesh deformed from the initial mesh every step, ours) and with
updated ALE (deformed from the previous step's mesh, the thesis's IV.40-44).  Each step
tracks the worst element against the initial mesh (``MeshMotion.quality``): the smallest
volume ratio det J / det J_0, the largest inverse mean ratio q_IMR (thesis IV.62-68; 1 for
an element of its initial shape, growing as it distorts), and the inverted elements.

Metrics: ``min_quality_total_ale`` (the smallest 1 / q_IMR over the run: 1 undistorted, 0
degenerate), ``inverted_elements_total_ale`` (the most at any step; goal 0), the same for
updated ALE, the volume ratios, and how far the body moved.  The comparison is between the
two mesh motions on one case; there is no external reference for mesh quality.  The
fluid mesh is coarse (h = lambda / 25 at the surface): the question is the mesh motion's,
not the wave's accuracy.
"""

from __future__ import annotations

import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from moorfsi.validation._plots import finish_figure  # noqa: E402
from moorfsi.validation._side_by_side import replace_keys, run_side_by_side  # noqa: E402
from moorfsi.validation.registry import Metric, ValidationContext, validation_case  # noqa: E402

PERIOD = 0.8        # s, the case's wave
MODES = ("total", "updated")


@validation_case("ale-long-run", "Beyond the thesis: a box free in surge, heave and pitch in regular "
                 "waves for 100 periods with total and updated ALE; the worst element against time")
def ale_long_run(ctx: ValidationContext) -> dict[str, Metric]:
    periods = 10 if ctx.quick else 100
    text = ctx.case_path("fluid_box_in_waves.toml").read_text()
    texts = {mode: replace_keys(text, {"duration": f"{periods * PERIOD:g}", "mesh_motion": f'"{mode}"'})
             for mode in MODES}
    start = time.perf_counter()
    status = run_side_by_side(texts, Path(ctx.out_dir))
    wall = time.perf_counter() - start
    ctx.processes = len(MODES)
    if status["total"] != 0:
        raise RuntimeError(f"the total-ALE run stopped with status {status['total']}; see "
                           f"{ctx.out_dir}/total/run.log")
    data = {mode: np.genfromtxt(Path(ctx.out_dir) / mode / "run" / "motions.csv", delimiter=",", names=True)
            for mode in MODES}

    figure, (top, middle, bottom) = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for mode in MODES:
        d = data[mode]
        top.plot(d["t_s"] / PERIOD, 1 / d["max_inverse_mean_ratio"], label=f"{mode} ALE")
        middle.plot(d["t_s"] / PERIOD, d["min_volume_ratio"], label=f"{mode} ALE")
        bottom.plot(d["t_s"] / PERIOD, d["inverted_elements"], label=f"{mode} ALE")
    top.set_ylabel("worst 1 / q_IMR")
    middle.set_ylabel("worst det J / det J0")
    bottom.set_ylabel("inverted elements")
    bottom.set_xlabel("t / T")
    top.set_title("Box in regular waves (surge, heave, pitch free): the worst element")
    finish_figure(figure, [top, middle, bottom], ctx.out_dir / "ale_long_run.png")

    def summary(mode):
        d = data[mode]
        return {"time": float(d["t_s"][-1]), "quality": float(np.min(1 / d["max_inverse_mean_ratio"])),
                "volume": float(np.min(d["min_volume_ratio"])), "inverted": int(np.max(d["inverted_elements"])),
                "surge": float(np.ptp(d["box_surge_m"])), "heave": float(np.ptp(d["box_heave_m"])),
                "pitch": float(np.ptp(d["box_pitch_deg"]))}
    total, updated = summary("total"), summary("updated")
    lines = ["| ALE | simulated (s) | worst 1/q_IMR | worst det J/det J0 | most inverted | surge range (m) | "
             "heave range (m) | pitch range (deg) | exit status |", "|---|---|---|---|---|---|---|---|---|"]
    for mode, s in (("total", total), ("updated", updated)):
        lines.append(f"| {mode} | {s['time']:.2f} | {s['quality']:.4f} | {s['volume']:.4f} | {s['inverted']} | "
                     f"{s['surge']:.4f} | {s['heave']:.4f} | {s['pitch']:.2f} | {status[mode]} |")
    ctx.note("\n".join(lines))
    ctx.note(f"Both runs {wall:.0f} s wall side by side on two cores, {periods} periods of T = {PERIOD} s "
             "each (the updated-ALE run may stop early; its exit status is in the table).")
    finished = total["time"] >= periods * PERIOD - 1e-6
    return {
        "min_quality_total_ale": Metric(total["quality"], reference=updated["quality"],
                                        source="the updated-ALE run of the same case (beside it)",
                                        goal="reported (1: undistorted, 0: degenerate)"),
        "inverted_elements_total_ale": Metric(total["inverted"], reference=0, goal="0 at every step",
                                              met=total["inverted"] == 0 and finished),
        "min_quality_updated_ale": Metric(updated["quality"], goal="reported"),
        "inverted_elements_updated_ale": Metric(updated["inverted"], goal="reported"),
        "min_volume_ratio_total_ale": Metric(total["volume"], reference=updated["volume"],
                                             source="the updated-ALE run", goal="reported"),
        "n_periods": Metric(total["time"] / PERIOD, reference=periods, goal=f"{periods} periods run",
                            met=finished),
        "pitch_range_deg": Metric(total["pitch"], goal="reported (how much the body moved)", unit="deg"),
    }
