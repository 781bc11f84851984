"""``[[fluid.bodies]]`` and ``[fluid.coupling]`` keys: clear errors for keys that do not
apply, and what the builder makes of the surge spring."""

from pathlib import Path

import numpy as np
import pytest

from moorfsi.case.loader import load_case_text

CASES = Path(__file__).parents[1] / "cases"


def _box_case(**replacements):
    text = (CASES / "fluid_box_in_waves.toml").read_text()
    for old, new in replacements.items():
        assert old in text
        text = text.replace(old, new)
    return text


def test_a_surge_spring_needs_surge_free():
    text = _box_case(**{'free_dofs = ["surge", "heave", "pitch"]': 'free_dofs = ["heave", "pitch"]'})
    with pytest.raises(Exception, match=r"surge_stiffness = 80.0: surge is not in free_dofs"):
        load_case_text(text, source="box")


def test_added_mass_coupling_names_the_allowed_values():
    text = _box_case(**{'mesh_motion = "total"': 'mesh_motion = "total"\nadded_mass_coupling = "global"'})
    with pytest.raises(Exception, match="added_mass_coupling"):
        load_case_text(text, source="box")


def test_the_surge_spring_pulls_the_body_back_horizontally():
    """The builder's spring: -k dx along x (1e-5 relative: the line stretches by dz^2 / 2 km
    more), no vertical force to 1e-5 of it for a 1 cm heave (the anchor is 1 km up-tank)."""
    from moorfsi.bodies.rigid_body import LinearSpring
    from moorfsi.build.fluid import build_coupling

    case = load_case_text(_box_case(), source="box")
    coupling = build_coupling(case.fluid, case.waves, case.environment, CASES)
    springs = [e for e in coupling.multibody.elements if isinstance(e, LinearSpring)]
    assert len(springs) == 1
    body = coupling.multibody.body("box")
    body.position = body.position + np.array([0.02, 0.0, 0.01])
    force_on_anchor = springs[0].point_forces(0.0)[0]
    force_on_body = -force_on_anchor
    assert force_on_body[0] == pytest.approx(-80.0 * 0.02, rel=1e-5)
    assert abs(force_on_body[2]) < 1e-5 * abs(force_on_body[0])
