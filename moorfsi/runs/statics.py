"""``moorfsi run`` for a mooring statics case: tensions at the pose, an optional surge
sweep and the equilibrium under hydrostatics and a constant external force."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from moorfsi.io.results import prepare_folder, pyplot, write_csv, write_json
from moorfsi.build import system_from_case
from moorfsi.mooring.system import DOF_NAMES


def run_mooring_statics(case, case_path: Path, out_dir: Path, console) -> dict:
    """Solve the case, print a table of fairlead tensions, write JSON, CSV and a plot."""
    from rich.table import Table

    system, hydrostatics = system_from_case(case)
    pose = np.array(case.body.pose, dtype=float)
    loads = system.loads(pose)
    summary = {"case": case.name, "pose": pose, "lines": {},
               "mooring_force_N": loads.force, "mooring_moment_Nm": loads.moment}
    table = Table(title=f"{case.name}: line tensions at pose {np.round(pose, 6).tolist()}")
    for column in ("line", "fairlead tension (N)", "H (N)", "V (N)", "anchor tension (N)",
                   "grounded length (m)", "configuration"):
        table.add_column(column, justify="right")
    for state in loads.lines:
        sol = state.solution
        summary["lines"][state.name] = {
            "fairlead_tension_N": sol.fairlead_tension_magnitude,
            "fairlead_horizontal_N": sol.fairlead_tension[0],
            "fairlead_vertical_N": sol.fairlead_tension[1],
            "anchor_tension_N": sol.anchor_tension_magnitude,
            "grounded_length_m": sol.grounded_length,
            "configuration": sol.configuration,
        }
        table.add_row(state.name, f"{sol.fairlead_tension_magnitude:.6g}",
                      f"{sol.fairlead_tension[0]:.6g}", f"{sol.fairlead_tension[1]:.6g}",
                      f"{sol.anchor_tension_magnitude:.6g}", f"{sol.grounded_length:.6g}",
                      sol.configuration)
    console.print(table)
    breaking = {line.name: line.breaking_load for line in case.mooring.lines if line.breaking_load is not None}
    for name, load in breaking.items():
        # the line's largest tension at rest is at its fairlead or its anchor
        line = summary["lines"][name]
        line["safety_factor"] = load / max(line["fairlead_tension_N"], line["anchor_tension_N"])
        console.print(f"line {name}: safety factor {line['safety_factor']:.4g} at this pose "
                      f"(breaking_load {load:.6g} N over the line's largest tension)")
    stiffness = system.stiffness(pose)
    summary["stiffness_6x6"] = stiffness
    console.print("mooring stiffness diagonal (N/m, N m/rad): "
                  + ", ".join(f"{n} {k:.4g}" for n, k in zip(DOF_NAMES, np.diag(stiffness))))

    out = prepare_folder(out_dir)
    sweep_rows = []
    if case.statics.surge_sweep is not None:
        sw = case.statics.surge_sweep
        count = int(round(abs(sw.stop - sw.start) / sw.step)) + 1
        offsets = np.linspace(sw.start, sw.start + np.sign(sw.stop - sw.start) * sw.step
                              * (count - 1), count)
        for offset in offsets:
            p = pose.copy()
            p[0] += offset
            states = system.loads(p).lines
            sweep_rows.append([float(offset)] + [s.fairlead_tension for s in states]
                              + [s.solution.grounded_length for s in states])
        names = [line.name for line in system.lines]
        write_csv(out / "surge_sweep.csv", ["surge_m"] + [f"fairlead_tension_{n}_N" for n in names]
                  + [f"grounded_length_{n}_m" for n in names], sweep_rows)

    if case.statics.solve_equilibrium:
        if hydrostatics is None:
            raise ValueError("statics.solve_equilibrium needs body.hydrostatics and body.mass")
        equilibrium = system.equilibrium(hydrostatics, external_force=case.body.external_force,
                                         initial_pose=pose)
        summary["equilibrium_pose"] = equilibrium
        eq_loads = system.loads(equilibrium)
        summary["equilibrium_fairlead_tension_N"] = {s.name: s.fairlead_tension
                                                     for s in eq_loads.lines}
        console.print("equilibrium pose: " + ", ".join(
            f"{n} {v:.5g}" for n, v in zip(DOF_NAMES, equilibrium)))

    write_json(out / "statics.json", summary)
    shutil.copyfile(case_path, out / "case.toml")
    _plot(system, loads, pose, sweep_rows, out / "mooring_statics.png", case)
    console.print(f"wrote {out / 'statics.json'}, {out / 'mooring_statics.png'}"
                  + (f", {out / 'surge_sweep.csv'}" if sweep_rows else ""))
    return summary


def _plot(system, loads, pose, sweep_rows, path: Path, case) -> None:
    plt = pyplot()
    columns = 2 if sweep_rows else 1
    fig, axes = plt.subplots(1, columns, figsize=(6 * columns, 4.5), squeeze=False)
    ax = axes[0, 0]
    for line, state in zip(system.lines, loads.lines):
        prof = state.solution.profile(case.statics.profile_points)
        horizontal = state.fairlead_position[:2] - line.anchor[:2]
        distance = np.hypot(*horizontal)
        ax.plot(-distance + prof.x, line.anchor[2] + prof.z, label=f"line {line.name}")
    ax.axhline(-case.environment.depth, color="saddlebrown", lw=1)
    ax.axhline(0.0, color="tab:blue", lw=0.8, ls="--")
    ax.set_xlabel("horizontal distance from fairlead (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("line profiles")
    ax.legend()
    if sweep_rows:
        rows = np.array(sweep_rows)
        ax = axes[0, 1]
        for k, line in enumerate(system.lines):
            ax.plot(rows[:, 0], rows[:, 1 + k], label=f"line {line.name}")
        ax.set_xlabel("surge offset (m)")
        ax.set_ylabel("fairlead tension (N)")
        ax.set_title("quasi-static surge sweep")
        ax.legend()
    fig.suptitle(case.name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
