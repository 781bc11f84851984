"""Case files with several bodies (issue 12, item 6): the ``[[bodies]]``, ``[[joints]]``,
``[[springs]]``, ``[[dampers]]`` keys and lines between bodies; the example
``cases/two_bodies_hinged.toml`` (two boxes hinged about y, three ANCF mooring chains and a
chain between the boxes) runs from the command line and its physics holds up: the hinge
points coincide and the relative rotation stays about the hinge axis, the raft's energy
does not grow without forcing."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from moorfsi.bodies import rotations
from moorfsi.case import CaseError, load_case, load_case_text

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "cases" / "two_bodies_hinged.toml"
TEXT = EXAMPLE.read_text()


def changed(*replacements: tuple[str, str]) -> str:
    text = TEXT
    for old, new in replacements:
        assert text.count(old) >= 1, old
        text = text.replace(old, new, 1)
    return text


def error_of(text: str) -> str:
    with pytest.raises(CaseError) as info:
        load_case_text(text)
    return str(info.value)


# ---------------------------------------------------------------------- schema
def test_the_example_loads_as_a_moored_body_case():
    case = load_case(EXAMPLE)
    assert case.run_kind() == "moored-body"
    assert [b.name for b in case.bodies] == ["a", "b"]
    assert case.joints[0].type == "hinge" and case.joints[0].body_b == "b"
    assert case.mooring.lines[3].anchor_body == "a"


@pytest.mark.parametrize("old, new, key, value", [
    ('body_b = "b"', 'body_b = "c"', "joints.0.body_b", "'c'"),
    ('body_a = "a"', 'body_a = "x"', "joints.0.body_a", "'x'"),
    ('name = "1"\nbody = "a"', 'name = "1"\nbody = "bb"', "mooring.lines.0.body", "'bb'"),
    ('anchor_body = "a"', 'anchor_body = "nope"', "mooring.lines.3.anchor_body", "'nope'"),
])
def test_an_unknown_body_name_is_named_with_the_allowed_ones(old, new, key, value):
    message = error_of(changed((old, new)))
    assert f"{key} = {value}" in message and "unknown body" in message
    assert "allowed: 'a', 'b'" in message


def test_a_joint_of_a_body_to_itself_is_refused():
    message = error_of(changed(('body_b = "b"', 'body_b = "a"')))
    assert "joints.0.body_b = 'a'" in message and "itself" in message
    assert "'a', 'b'" in message


def test_a_line_from_a_body_to_itself_is_refused():
    message = error_of(changed(('anchor_body = "a"', 'anchor_body = "b"')))
    assert "mooring.lines.3.anchor_body = 'b'" in message and "itself" in message


def test_duplicate_body_names_are_refused():
    message = error_of(changed(('name = "b"\nmass', 'name = "a"\nmass')))
    assert "bodies.name = 'a'" in message and "duplicate" in message


def test_a_line_without_its_body_is_refused_with_several_bodies():
    message = error_of(changed(('name = "2"\nbody = "b"\n', 'name = "2"\n')))
    assert "mooring.lines.1.body: required" in message and "allowed: 'a', 'b'" in message


def test_body_and_bodies_together_are_refused():
    message = error_of(TEXT + "\n[body]\nmass = 1.0\n")
    assert "body: give either the single [body] table or the [[bodies]] list" in message


def test_springs_dampers_and_joints_check_their_bodies():
    text = TEXT + """
[[springs]]
body_a = "a"
point_a = [-0.85, 0.0, 0.15]
body_b = "q"
point_b = [-0.85, 0.0, 1.0]
stiffness = 10.0

[[dampers]]
body = "z"
dof = "pitch"
coefficient = 1.0
"""
    message = error_of(text)
    assert "springs.0.body_b = 'q': unknown body; allowed: 'a', 'b' (or omit it for the ground)" in message
    assert "dampers.0.body = 'z': unknown body; allowed: 'a', 'b'" in message


def test_joint_and_body_keys_are_checked():
    assert "hinge needs a non-zero axis" in error_of(changed(("axis = [0.0, 1.0, 0.0]", "")))
    assert "joints.0.type" in error_of(changed(('type = "hinge"', 'type = "slider"')))
    assert "bodies.0.inertia" in error_of(changed(("inertia = [1.689, 3.626, 4.420]",
                                                   "inertia = [1.689, 3.626]")))
    assert "exactly one" in error_of(changed(("centre_of_gravity = [-0.45, 0.0, -0.05]",
                                              "centre_of_gravity = [-0.45, 0.0, -0.05]\n"
                                              "position = [-0.45, 0.0, -0.05]")))
    assert "bodies.0.colour: unknown key" in error_of(changed(('name = "a"', 'name = "a"\ncolour = 1')))
    message = error_of(changed(("hydrostatics = { box = { length = 0.8,",
                                "hydrostatics = { displaced_volume = 0.06, box = { length = 0.8,")))
    assert "not both" in message


def test_joint_keys_without_bodies_are_refused():
    text = (ROOT / "cases" / "moored_decay_oc4.toml").read_text() + """
[[joints]]
type = "spherical"
body_a = "body"
point = [0.0, 0.0, 0.0]
"""
    assert "joints: [[joints]] join bodies of [[bodies]]" in error_of(text)


def test_bodies_need_dynamics_and_the_moored_body_kind():
    assert "add a [dynamics] table" in error_of(TEXT.split("[dynamics]")[0])
    assert "runs as kind = 'moored-body'" in error_of('kind = "mooring-dynamics"\n' + TEXT)


def test_the_single_body_case_still_builds():
    from moorfsi.build import build_moored_body

    case = load_case(ROOT / "cases" / "moored_decay_oc4.toml")
    assert case.bodies is None and case.run_kind() == "moored-body"
    model = build_moored_body(case)
    assert list(model.bodies) == ["body"] and len(model.line_joints) == 3
    assert model.reference_pose("body")[0] == pytest.approx(0.05, abs=1e-3)


# ---------------------------------------------------------------------- builder
def test_the_release_keeps_the_hinge_and_offsets_about_the_pivot():
    from moorfsi.build import build_multibody

    model = build_multibody(load_case(EXAMPLE))
    a, b = model.bodies["a"], model.bodies["b"]
    assert model.joint_gap("hinge") < 1e-15 and model.hinge_misalignment("hinge") < 1e-15
    # each box turned 0.05 rad about the hinge at the origin (CoG 0.45 m off, 0.05 m below)
    assert a.euler_angles[1] == pytest.approx(0.05) and b.euler_angles[1] == pytest.approx(-0.05)
    assert a.position[2] == pytest.approx(0.45 * np.sin(0.05) - 0.05 * np.cos(0.05), abs=1e-12)
    assert np.linalg.norm(a.position) == pytest.approx(np.hypot(0.45, 0.05), abs=1e-12)
    # the lines start on their catenaries between the released end points
    names = [name for name, _ in model.line_joints]
    assert names == ["1", "2", "3", "ab"]
    assert len(model.system.components) == 4


def test_an_offset_that_breaks_the_hinge_is_refused():
    from moorfsi.build import build_multibody

    text = changed(("initial_offset = [0.0, 0.0, 0.0, 0.0, 0.05, 0.0]",
                    "initial_offset = [0.0, 0.0, 0.01, 0.0, 0.05, 0.0]"))
    with pytest.raises(ValueError, match="'hinge': its points on 'a' and 'b' are 0.01 m apart"):
        build_multibody(load_case_text(text))


def energy(bodies, gravity=9.81) -> float:
    """Kinetic + exact hydrostatic + gravitational potential energy of the boxes (J)."""
    return sum(b.kinetic_energy() + b.forces[0].potential_energy(b) + b.mass * gravity * b.position[2]
               for b in bodies)


def test_the_hinged_boxes_without_lines_keep_their_energy():
    """No damping, no lines: the backward-Euler energy error stays bounded (no growth)."""
    from moorfsi.bodies import MultibodySystem
    from moorfsi.build import build_multibody

    case = load_case(EXAMPLE)
    model = build_multibody(case)
    bodies = list(model.bodies.values())
    system = MultibodySystem(bodies, joints=[model.joints["hinge"]], gravity=(0, 0, -9.81))
    # the energy above the given poses (buoyancy 588.6 N vs weight 584.7 N: near equilibrium)
    released = [(b.position.copy(), b.orientation.copy()) for b in bodies]
    for body, spec in zip(bodies, case.bodies):
        body.position, body.orientation = np.array(spec.cog), rotations.IDENTITY.copy()
    rest = energy(bodies)
    for body, (position, orientation) in zip(bodies, released):
        body.position, body.orientation = position, orientation
    E = [energy(bodies) - rest]
    folds = []
    for _ in range(250):
        system.step(0.02)
        E.append(energy(bodies) - rest)
        folds.append(bodies[1].euler_angles[1] - bodies[0].euler_angles[1])
    E = np.array(E)
    assert 1.5 < E[0] < 2.5                       # J: the fold raised both CoGs 2.25 cm
    assert np.ptp(folds) > 0.15                   # the hinge folds and unfolds (rad)
    quarter = len(E) // 4
    assert abs(E[-quarter:].mean() - E[:quarter].mean()) < 0.02 * E[0]      # no drift
    assert E.max() < 1.15 * E[0]                  # bounded O(dt) error
    assert model.joint_gap("hinge") < 1e-12 and model.hinge_misalignment("hinge") < 1e-12


# ---------------------------------------------------------------------- the example run
@pytest.fixture(scope="module")
def example_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("two_bodies") / "run"
    result = subprocess.run([sys.executable, "-m", "moorfsi.cli", "run", str(EXAMPLE), "--out",
                             str(out)], cwd=ROOT, capture_output=True, text=True, timeout=600)
    return out, result


def test_the_example_runs_from_the_command_line(example_run):
    out, result = example_run
    assert result.returncode == 0, result.stdout + result.stderr
    run = json.loads((out / "run.json").read_text())
    assert run["complete"] is True and run["kind"] == "moored-body"
    assert run["series"] == ["body_motion.csv"]
    header = (out / "body_motion.csv").read_text().splitlines()[0].split(",")
    assert header[:8] == ["t_s", "a_surge", "a_sway", "a_heave", "a_roll", "a_pitch", "a_yaw",
                          "b_surge"]
    assert header[13:] == [f"fairlead_tension_{n}_N" for n in ("1", "2", "3", "ab")]
    data = np.loadtxt(out / "body_motion.csv", delimiter=",", skiprows=1)
    assert data.shape == (251, 17) and data[-1, 0] == pytest.approx(5.0)
    assert np.all(np.isfinite(data[1:]))
    assert (out / "moored_body.png").is_file() and not (out / "statics.json").exists()


def test_the_example_hinge_holds(example_run):
    """The hinge points coincide and the relative rotation is about y only, over the run
    (from the exact maxima in moored_body.json, and rebuilt from the CSV's 10 digits)."""
    out, result = example_run
    assert result.returncode == 0, result.stderr
    summary = json.loads((out / "moored_body.json").read_text())
    # the README's "together to 1e-13 m, ... to 2e-12 rad" (measured 4.7e-14 m, 1.3e-12 rad)
    assert summary["joint_gap_max_m"]["hinge"] < 1e-13
    assert summary["hinge_misalignment_max_rad"]["hinge"] < 2e-12
    data = np.loadtxt(out / "body_motion.csv", delimiter=",", skiprows=1)
    offsets = {"a": np.array([0.45, 0.0, 0.05]), "b": np.array([-0.45, 0.0, 0.05])}  # hinge - CoG
    gaps, off_axis, folds = [], [], []
    for row in data:
        R = {}
        hinge = {}
        for k, name in enumerate(("a", "b")):
            pose = row[1 + 6 * k:7 + 6 * k]
            R[name] = rotations.to_matrix(rotations.from_euler(*pose[3:]))
            hinge[name] = pose[:3] + R[name] @ offsets[name]
        gaps.append(np.linalg.norm(hinge["a"] - hinge["b"]))
        q = rotations.multiply(rotations.conjugate(rotations.from_euler(*row[4:7])),
                               rotations.from_euler(*row[10:13]))
        vector = rotations.to_rotation_vector(q)           # body-a axes, b relative to a
        off_axis.append(np.hypot(vector[0], vector[2]))
        folds.append(vector[1])
    assert max(gaps) < 1e-8                      # m (CSV rounding ~1e-10)
    assert max(off_axis) < 1e-8                  # rad
    assert np.ptp(folds) > 0.15                  # it does fold: -0.1 .. +0.1 rad
    # the raft moves in 3D (yaw and sway from the uneven lines), so the check is not trivial
    assert np.max(np.abs(data[:, 6])) > 0.01 and np.max(np.abs(data[:, 8])) > 0.01


def test_the_example_is_stable_and_rings_down(example_run):
    """The boxes' energy from the CSV (hydrostatic + gravity potential + translational
    kinetic) stays bounded, and its peak in the last second is below the first second's
    (line drag is the only damping)."""
    from moorfsi.bodies import RigidBody
    from moorfsi.bodies.hydrostatics import MeshHydrostatics

    out, result = example_run
    assert result.returncode == 0, result.stderr
    data = np.loadtxt(out / "body_motion.csv", delimiter=",", skiprows=1)
    boxes = {name: RigidBody(name, 59.6, [1.689, 3.626, 4.420],
                             forces=[MeshHydrostatics.box(0.8, 0.5, 0.3, (0, 0, 0.05),
                                                          density=1000.0, gravity=9.81)])
             for name in ("a", "b")}
    E = []
    dt = data[1, 0] - data[0, 0]
    for n, row in enumerate(data):
        total = 0.0
        for k, body in enumerate(boxes.values()):
            pose = row[1 + 6 * k:7 + 6 * k]
            body.position = pose[:3]
            body.orientation = rotations.from_euler(*pose[3:])
            total += body.forces[0].potential_energy(body) + body.mass * 9.81 * pose[2]
            if 0 < n < len(data) - 1:     # translational kinetic energy by central differences
                v = (data[n + 1, 1 + 6 * k:4 + 6 * k] - data[n - 1, 1 + 6 * k:4 + 6 * k]) / (2 * dt)
                total += 0.5 * body.mass * v @ v
        E.append(total)
    E = np.array(E[1:-1])
    first, last = E[:50], E[-50:]
    assert np.all(np.isfinite(E)) and np.ptp(E) < 5.0          # J
    assert last.max() - E.min() < first.max() - E.min()


def test_the_example_resumes_after_sigterm(example_run, tmp_path):
    """Stopped by SIGTERM after a checkpoint and resumed: the series equals the
    uninterrupted run's row for row, and so do the joint maxima of moored_body.json."""
    import signal

    from test_runs_resume import finished, interrupted, moorfsi, series

    reference, result = example_run
    assert result.returncode == 0, result.stderr
    out = tmp_path / "stopped"
    status, output = interrupted(EXAMPLE, out, signal.SIGTERM, checkpoint_every=1.0)
    assert status == 143, output
    status, output = finished(moorfsi("run", EXAMPLE, "--out", out, "--resume"))
    assert status == 0, output
    assert series(out) == series(reference)
    resumed = json.loads((out / "moored_body.json").read_text())
    expected = json.loads((reference / "moored_body.json").read_text())
    assert resumed["joint_gap_max_m"] == expected["joint_gap_max_m"]
    assert resumed["hinge_misalignment_max_rad"] == expected["hinge_misalignment_max_rad"]
