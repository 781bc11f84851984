"""Cost per step of a moored body in the implicit multibody system vs the lines alone.

``--line ancf`` (issue 5 item 5; needs moorfsi.mooring.cable): the OC4-DeepCwind 1:50
platform with 3 ANCF lines x N elements (moorfsi.validation.bodies_oc4), against the same
lines with the fairleads held by a fixed (prescribed) platform.  ``--line lumped``: 3 taut
``LumpedMassLine`` components (same protocol) on a generic platform.  Prints the median
wall time per step and writes JSON with ``--json PATH``.

    python benchmarks/multibody.py [--line ancf|lumped] [--segments 100] [--steps 50]
                                   [--repeats 5] [--dt 1e-3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from moorfsi.bodies import BodyPoint, GroundPoint, MultibodySystem, PointJoint, RigidBody
from moorfsi.bodies.hydrostatics import LinearHydrostatics

# the lumped-mass line is a test double (tests/doubles.py): one copy, shared with the tests
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from doubles import LumpedMassLine  # noqa: E402


def build(segments: int, with_body: bool):
    depth, fairlead_radius, anchor_radius = 50.0, 20.0, 60.0
    angles = np.deg2rad([0.0, 120.0, 240.0])
    body = RigidBody("platform", 1.0e6, [1e8, 1e8, 1.5e8], free_dofs=("surge", "sway", "heave", "roll", "pitch", "yaw"),
                     forces=[LinearHydrostatics(np.diag([0, 0, 3e6, 5e8, 5e8, 0]), (0, 0, 0),
                                                displaced_volume=1.0e3)])
    lines, joints = [], []
    for k, angle in enumerate(angles):
        direction = np.array([np.cos(angle), np.sin(angle), 0.0])
        fairlead = fairlead_radius * direction
        anchor = anchor_radius * direction - np.array([0, 0, depth])
        nodes = np.linspace(anchor, fairlead, segments + 1)
        span = np.linalg.norm(fairlead - anchor)
        line = LumpedMassLine(f"line{k}", nodes, mass_per_length=100.0, axial_stiffness=5e8,
                              weight_per_length=800.0, damping_ratio=0.2,
                              rest_length_per_segment=0.995 * span / segments)
        lines.append(line)
        joints.append(PointJoint(line.point(0), GroundPoint(anchor)))
        end = BodyPoint(body, fairlead) if with_body else GroundPoint(fairlead)
        joints.append(PointJoint(line.point(-1), end))
    return MultibodySystem([body] if with_body else [], components=lines, joints=joints)


def build_ancf(segments: int, with_body: bool):
    from moorfsi.validation.bodies_oc4 import build_oc4
    system, body, joints, *_ = build_oc4(segments)
    if not with_body:          # hold the fairleads: the platform follows a fixed motion
        position, orientation = body.position.copy(), body.orientation.copy()
        body.prescribed_motion = lambda t: (position, orientation)
        system = MultibodySystem([body], components=system.components, joints=joints,
                                 gravity=system.gravity)
    return system


def time_steps(system, steps, dt):
    start = time.perf_counter()
    for _ in range(steps):
        system.step(dt)
    return (time.perf_counter() - start) / steps


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--line", choices=("ancf", "lumped"), default="ancf")
    parser.add_argument("--segments", type=int, default=100)
    parser.add_argument("--steps", type=int, default=50)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--dt", type=float, default=1e-3)
    parser.add_argument("--json", default=None)
    args = parser.parse_args(argv)
    rows = {}
    for label, with_body in (("lines alone (fairleads fixed)", False), ("body + lines", True)):
        samples = []
        for _ in range(args.repeats):
            system = (build_ancf if args.line == "ancf" else build)(args.segments, with_body)
            system.step(args.dt)                                  # warm-up
            samples.append(time_steps(system, args.steps, args.dt))
        rows[label] = {"median_s_per_step": statistics.median(samples), "samples": samples,
                       "unknowns": system.n_unknowns}
    base = rows["lines alone (fairleads fixed)"]["median_s_per_step"]
    print(f"{args.line} lines, 3 x {args.segments} elements, dt = {args.dt:g} s, median of {args.repeats}")
    print(f"{'case':32s} {'unknowns':>9s} {'ms/step':>9s} {'ratio':>7s}")
    for label, row in rows.items():
        print(f"{label:32s} {row['unknowns']:9d} {1e3 * row['median_s_per_step']:9.2f} "
              f"{row['median_s_per_step'] / base:7.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"segments_per_line": args.segments, "lines": 3, "dt": args.dt,
                       "steps": args.steps, "repeats": args.repeats, "results": rows,
                       "line_model": args.line}, f, indent=2)


if __name__ == "__main__":
    main()
