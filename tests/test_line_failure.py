"""Line failure (beyond the thesis, whose stated limits include line breaking): a mooring
line's fairlead or anchor joint lets go at a time or when its tension exceeds a breaking
load (moorfsi.bodies.multibody.PointJoint, case keys ``breaking_load``, ``failure_time``,
``failure_end`` of ``[[mooring.lines]]``)."""

import io
from pathlib import Path

import numpy as np
import pytest
from rich.console import Console

from moorfsi.bodies import BodyPoint, CableComponent, GroundPoint, MultibodySystem, PointJoint, RigidBody
from moorfsi.bodies.hydrostatics import LinearHydrostatics
from moorfsi.case.loader import load_case
from moorfsi.mooring import cable as cable_module

G, RHO = 9.81, 1000.0
DEPTH, LENGTH, EA, WEIGHT = 50.0, 49.9, 1e7, 50.0       # m, m, N, N/m
K33, NET_UP, MASS = 5e4, 2e4, 2000.0                    # N/m, buoyancy - weight (N), kg


def _static_balance():
    """Tension at the anchor T0 (N) and buoy heave dz (m) of the taut line at rest."""
    A = np.array([[LENGTH / EA, -1.0], [1.0, K33]])
    return np.linalg.solve(A, [DEPTH - LENGTH - WEIGHT * LENGTH ** 2 / (2 * EA), NET_UP - WEIGHT * LENGTH])


def _buoy_on_a_taut_line(top, **failure):
    """A heave-only buoy (linear hydrostatics) held down by a vertical ANCF line from an
    anchor 50 m down; the buoy at heave ``top`` (m), the line stretched uniformly to it."""
    line_type = cable_module.LineType(diameter=0.05, mass_per_length=10.0, EA=EA, submerged_weight=WEIGHT)
    cable = cable_module.Cable([cable_module.CableSegment(line_type, LENGTH, 10)], fluid_density=0.0)
    line = CableComponent("line", cable, cable.straight_state((0, 0, -DEPTH), (0, 0, top)))
    body = RigidBody("buoy", MASS, [1e3] * 3, position=(0, 0, top), free_dofs=["heave"],
                     forces=[LinearHydrostatics(np.diag([0, 0, K33, 0, 0, 0]), (0, 0, 0),
                                                displaced_volume=(MASS * G + NET_UP) / (RHO * G))])
    anchor = PointJoint(line.point(0), GroundPoint((0, 0, -DEPTH)))
    fairlead = PointJoint(line.point(-1), BodyPoint(body, (0, 0, 0)), name="fairlead", **failure)
    system = MultibodySystem([body], components=[line], joints=[anchor, fairlead], scheme="midpoint")
    return system, body, fairlead


def test_after_a_timed_release_the_buoy_oscillates_on_its_hydrostatics_alone():
    """Released at t_f from near its static balance on the line, the buoy feels only its
    hydrostatics: z(t) = z_free + (z_r - z_free) cos(w tau) + (v_r / w) sin(w tau),
    tau = t - t_r, z_free = F_net / K33, w = sqrt(K33 / m), from its heave z_r and velocity
    v_r at the release (analytic).  The mid-point rule's frequency error at w dt = 0.025 is
    (w dt)^2 / 12 = 5e-5, 7e-4 of the 0.4 m amplitude over two periods (13 rad): asked
    within 1e-3 of it."""
    _, dz = _static_balance()
    dt, release = 0.005, 0.5025
    system, body, fairlead = _buoy_on_a_taut_line(dz, release_time=release)
    for _ in range(80):                         # 0.4 s on the line (the uniform stretch
        system.step(dt)                         # is not quite its balance: 0.2 mm swing)
    assert not fairlead.broken and np.linalg.norm(fairlead.reaction) > 1e4
    assert body.position[2] == pytest.approx(dz, abs=1e-3)
    times, heave, released = [], [], None
    while system.time < release + 2.6:
        system.step(dt)
        times.append(system.time)
        heave.append(body.position[2])
        if fairlead.broken and released is None:
            released = (body.position[2], body.velocity[2])
    # released at the end of the first sub-step at or after 0.5025 s
    assert fairlead.broken_time == pytest.approx(0.505, abs=1e-12)
    assert fairlead.failure()["cause"] == "failure_time"
    assert fairlead.failure()["tension_N"] > 1e4            # it was holding the buoy down
    np.testing.assert_array_equal(fairlead.reaction, 0.0)
    omega, free = np.sqrt(K33 / MASS), NET_UP / K33
    times, heave = np.array(times), np.array(heave)
    after = times > fairlead.broken_time + 1e-9
    tau = times[after] - fairlead.broken_time
    expected = free + (released[0] - free) * np.cos(omega * tau) + released[1] / omega * np.sin(omega * tau)
    assert np.max(np.abs(heave[after] - expected)) < 1e-3 * abs(dz - free)
    assert abs(dz - free) > 0.3                                # a real motion, not a few mm
    assert system.failures() == [fairlead.failure()]


def test_a_tension_above_the_breaking_load_breaks_the_line_at_that_step():
    """Released 2 cm above its balance, the buoy heaves on the line, whose fairlead tension
    swings by about EA/L x 2 cm = 4 kN about its static value.  With a breaking load 1 kN
    above the static tension the line breaks at the end of the first step whose tension
    exceeds it: the step found in an identical run without a breaking load (an identity
    check of the release logic), and nothing before."""
    T0, dz = _static_balance()
    static = T0 + WEIGHT * LENGTH
    dt = 0.002
    intact, _, intact_fairlead = _buoy_on_a_taut_line(dz - 0.02)
    tensions = []
    for _ in range(200):
        intact.step(dt)
        tensions.append(np.linalg.norm(intact_fairlead.reaction))
    tensions = np.array(tensions)
    assert tensions.max() > static + 3e3                       # the swing is there
    breaking = static + 1e3
    first = int(np.argmax(tensions > breaking))
    system, _, fairlead = _buoy_on_a_taut_line(dz - 0.02, breaking_load=breaking)
    for step in range(200):
        system.step(dt)
        assert fairlead.broken == (step >= first)
    failure = fairlead.failure()
    assert failure["cause"] == "breaking_load" and failure["breaking_load_N"] == breaking
    assert failure["time_s"] == pytest.approx((first + 1) * dt, abs=1e-12)
    assert failure["tension_N"] == pytest.approx(tensions[first], rel=1e-9)
    assert tensions[first - 1] <= breaking < failure["tension_N"]


def test_a_broken_line_survives_snapshot_and_restore():
    """A run stopped after the failure and restored into a freshly built system continues
    with the joint released, bit for bit as the uninterrupted run (the checkpoints)."""
    _, dz = _static_balance()
    system, body, fairlead = _buoy_on_a_taut_line(dz, release_time=0.05)
    for _ in range(10):
        system.step(0.01)
    assert fairlead.broken
    saved = system.snapshot()
    for _ in range(10):
        system.step(0.01)
    again, again_body, again_fairlead = _buoy_on_a_taut_line(dz, release_time=0.05)
    again.restore(saved)
    assert again_fairlead.failure() == fairlead.failure()
    for _ in range(10):
        again.step(0.01)
    np.testing.assert_array_equal(again_body.position, body.position)
    np.testing.assert_array_equal(again.components[0].positions, system.components[0].positions)


def test_point_joint_rejects_bad_failure_settings():
    with pytest.raises(ValueError, match="breaking_load"):
        PointJoint(None, None, breaking_load=0.0)
    with pytest.raises(ValueError, match="release_time"):
        PointJoint(None, None, release_time=-1.0)


CASES = Path(__file__).resolve().parents[1] / "cases"
OC4_DECAY = "moored_decay_oc4.toml"


def _oc4_case(tmp_path, line_keys: str, duration: float = 1.0):
    text = (CASES / OC4_DECAY).read_text()
    text = text.replace('name = "1"\n', f'name = "1"\n{line_keys}\n', 1)
    text = text.replace("duration = 30.0", f"duration = {duration}")
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def test_the_oc4_platform_loses_line_1_at_its_failure_time(tmp_path):
    """``moorfsi run`` of the moored OC4 decay case with line 1 failing at 0.5 s (1 s run):
    its fairlead tension is zero from the step after, lines 2 and 3 keep theirs, and
    moored_body.json lists the failure."""
    import json

    from moorfsi.runs import run_case

    path = _oc4_case(tmp_path, "failure_time = 0.5")
    out = tmp_path / "out"
    console = Console(file=io.StringIO(), width=200)
    assert run_case(load_case(path), path, out, console=console) == 0
    assert "line 1: its fairlead let go at t = 0.5 s" in console.file.getvalue()
    data = np.genfromtxt(out / "body_motion.csv", delimiter=",", names=True)
    t, line_1 = data["t_s"], data["fairlead_tension_1_N"]
    assert np.all(line_1[(t > 0) & (t < 0.5 - 1e-9)] > 5.0)
    np.testing.assert_array_equal(line_1[t >= 0.5 - 1e-9], 0.0)
    assert np.all(data["fairlead_tension_2_N"][t > 0] > 5.0)
    summary = json.loads((out / "moored_body.json").read_text())
    (failure,) = summary["line_failures"]
    assert failure["line"] == "1" and failure["end"] == "fairlead" and failure["cause"] == "failure_time"
    assert failure["time_s"] == pytest.approx(0.5, abs=1e-9) and failure["tension_N"] > 5.0


def test_failure_keys_are_checked(tmp_path):
    with pytest.raises(Exception, match="failure_end"):
        load_case(_oc4_case(tmp_path, 'failure_end = "anchor"'))
    text = (CASES / "mooring_dynamics_oc4.toml").read_text()
    text = text.replace('name = "1"\n', 'name = "1"\nbreaking_load = 20.0\n', 1)
    path = tmp_path / "prescribed.toml"
    path.write_text(text)
    from moorfsi.runs.mooring_dynamics import MooringDynamicsRun

    with pytest.raises(ValueError, match="prescribed fairlead"):
        MooringDynamicsRun(load_case(path), tmp_path)


def test_the_damaged_oc4_equilibrium_quoted_in_the_readme(tmp_path):
    """README: without line 1 the two other lines hold the OC4 1:50 platform 7.97 m
    downstream (our quasi-static elastic-catenary statics, moorfsi.mooring.system; the
    equilibrium the run of cases/oc4_line_failure.toml drifts towards)."""
    from moorfsi.build.mooring import system_from_case

    text = (CASES / "oc4_line_failure.toml").read_text()
    start, end = text.index('[[mooring.lines]]\nname = "1"'), text.index('[[mooring.lines]]\nname = "2"')
    path = tmp_path / "damaged_oc4.toml"
    path.write_text(text[:start] + text[end:])
    case = load_case(path)
    quasi_static, hydrostatics = system_from_case(case)
    pose = quasi_static.equilibrium(hydrostatics, external_force=case.body.external_force,
                                    initial_pose=case.body.pose)
    assert pose[0] == pytest.approx(7.97, abs=0.005)
    assert abs(pose[1]) < 1e-9


def test_statics_report_the_safety_factor_of_a_line_with_a_breaking_load(tmp_path):
    """The statics of a case give breaking_load / the line's largest tension at the pose
    (at rest the top of a chain, its fairlead) for the lines that have one."""
    import json

    from moorfsi.runs.statics import run_mooring_statics

    text = (CASES / "mooring_statics_oc4.toml").read_text().replace('name = "1"\n', 'name = "1"\nbreaking_load = 20.0\n', 1)
    path = tmp_path / "case.toml"
    path.write_text(text)
    console = Console(file=io.StringIO(), width=200)
    summary = run_mooring_statics(load_case(path), path, tmp_path / "out", console)
    line = summary["lines"]["1"]
    assert line["safety_factor"] == pytest.approx(20.0 / line["fairlead_tension_N"], rel=1e-12)
    assert line["fairlead_tension_N"] >= line["anchor_tension_N"]
    assert "safety_factor" not in summary["lines"]["2"]
    assert "line 1: safety factor" in console.file.getvalue()
    assert json.loads((tmp_path / "out" / "statics.json").read_text())["lines"]["1"]["safety_factor"] > 2


def test_a_breaking_load_below_the_starting_tension_is_refused(tmp_path):
    """Line 1 of the OC4 decay case starts at about 9.2 N (released 5 cm downstream): a
    breaking load of 5 N would break it at the first step, which is refused with the
    numbers; 20 N is accepted."""
    from moorfsi.build import build_moored_body

    with pytest.raises(ValueError, match=r"'1': its fairlead tension at the start, 9\.\d+ N, is above its breaking_load 5 N"):
        build_moored_body(load_case(_oc4_case(tmp_path, "breaking_load = 5.0")))
    model = build_moored_body(load_case(_oc4_case(tmp_path, "breaking_load = 20.0")))
    assert dict(model.line_joints)["1"].breaking_load == 20.0


def test_an_anchor_that_lets_go_leaves_the_line_hanging_from_the_fairlead(tmp_path):
    """failure_end = "anchor" (a dragged-out anchor): line 1 of the OC4 case lets its
    anchor go at 0.5 s; its fairlead still carries the line (its submerged weight, at most
    0.0466 kg/m x 16.7 m in air, 7.6 N) but no longer the anchor's pull, so its tension
    falls below the intact value and stays above zero; the summary names the anchor."""
    import json

    from moorfsi.runs import run_case

    path = _oc4_case(tmp_path, 'failure_time = 0.5\nfailure_end = "anchor"', duration=1.5)
    out = tmp_path / "out"
    assert run_case(load_case(path), path, out, console=Console(file=io.StringIO())) == 0
    data = np.genfromtxt(out / "body_motion.csv", delimiter=",", names=True)
    t, line_1 = data["t_s"], data["fairlead_tension_1_N"]
    intact = line_1[(t > 0) & (t < 0.5 - 1e-9)]
    after = line_1[t > 1.0]
    assert np.all(after > 0.5) and after.max() < intact.min()
    assert after.max() < 0.0466 * 16.71 * 9.81
    (failure,) = json.loads((out / "moored_body.json").read_text())["line_failures"]
    assert failure["end"] == "anchor" and failure["line"] == "1"
