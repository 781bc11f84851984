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


# --- 3D bodies (issue 16) ----------------------------------------------------------------

def _case_text(filename, replacements):
    """cases/FILENAME with each ``old`` string replaced by ``new`` (each must be there)."""
    text = (CASES / filename).read_text()
    for old, new in replacements.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


def _box_3d(**replacements):
    return _case_text("fluid_box_heave_3d.toml", replacements)


@pytest.mark.parametrize("replacements, message", [
    ({"width = 0.5\n": ""}, r"shape = 'box': a 3D shape in a 2D tank"),
    ({'shape = "box"': 'shape = "circle"', "size = [0.2, 0.2, 0.1]": "radius = 0.1"},
     r"a circle is a 2D shape and needs \(x, z\) coordinates \(2D tanks take rectangle, circle, polygon; "
     r"3D tanks box, cylinder, columns\)"),
    ({"centre = [0.5, 0.25, 0.0]": "centre = [0.5, 0.0]"}, r"centre = \[0.5, 0.0\]: a box is a 3D shape and needs \(x, y, z\)"),
    ({"centre = [0.5, 0.25, 0.0]": "centre = [0.5, 0.6, 0.0]"}, r"outside the tank \(x in \(0, 1.0\), y in \(0, 0.5\)"),
    ({"inertia = [0.0083, 0.0083, 0.0133]": "pitch_inertia = 0.0083"}, r"needs inertia \[I_xx, I_yy, I_zz\]"),
    ({'free_dofs = ["heave"]': 'free_dofs = ["heave", "spin"]'}, r"free_dofs"),
    ({"size = [0.2, 0.2, 0.1]": "size = [0.2, 0.2, 0.1]\nwidth = 0.3"}, r"width does not apply to shape 'box'"),
    # moored bodies (cases/fluid_moored_box_3d.toml)
    ({"depth = 0.3\nwater_density": "depth = 0.4\nwater_density"},
     r"environment.depth = 0.4 m but fluid.tank.depth = 0.3 m"),
    ({'name = "upstream"': 'name = "upstream"\nbody = "hull"'}, r"mooring.lines.0.body = 'hull': not one of"),
    ({'name = "upstream"': 'name = "upstream"\nanchor_body = "box"'}, r"lines between fluid bodies are not"),
])
def test_3d_and_moored_body_keys_give_clear_errors(replacements, message):
    moored = "name = \"upstream\"" in next(iter(replacements)) or "water_density" in next(iter(replacements))
    text = _moored(**replacements) if moored else _box_3d(**replacements)
    with pytest.raises(Exception, match=message):
        load_case_text(text, source="case")


def test_2d_bodies_keep_to_the_plane_dofs():
    text = _box_case(**{'free_dofs = ["surge", "heave", "pitch"]': 'free_dofs = ["surge", "heave", "pitch", "sway"]'})
    with pytest.raises(Exception, match=r"\['sway'\] not a DOF of a 2D body"):
        load_case_text(text, source="box")


def test_a_3d_cylinder_needs_its_axis_and_length():
    text = _box_3d(**{'shape = "box"': 'shape = "cylinder"', "size = [0.2, 0.2, 0.1]": "radius = 0.1\nlength = 0.2"})
    with pytest.raises(Exception, match="shape 'cylinder' needs axis"):
        load_case_text(text, source="box3d")


def test_the_3d_box_first_load_is_the_buoyancy_of_its_displaced_volume(tmp_path):
    """The coupled run in a 3D tank (issue 16): after the first step, with the box still at
    rest 1 cm below its rest position and the water still, the fluid's vertical load is the
    hydrostatic buoyancy rho g V of the submerged 0.2 x 0.2 x 0.06 m (an analytic value
    the run could miss: a wrong wall normal, density or pressure datum).  Measured
    2026-12-18: 23.520 N against 23.502 N (+0.08 %); tolerance 0.5 %.  The moved mesh and
    the 3D columns are checked on the way."""
    from moorfsi.runs import run_case

    path = tmp_path / "box.toml"
    path.write_text(_box_3d(**{"duration = 2.8\n": "duration = 0.007\n", "cfl_max = 0.3": "cfl_max = 0.3\nthreads = 1"}))
    assert run_case(load_case_text(path.read_text(), source="box3d"), path, tmp_path / "out") == 0
    lines = (tmp_path / "out" / "motions.csv").read_text().splitlines()
    header, rows = lines[0].split(","), np.array([line.split(",") for line in lines[1:]], dtype=float)
    column = {name: k for k, name in enumerate(header)}
    assert len(rows) >= 2   # two steps of 3.4 ms and the last piece to 7 ms
    for key in ("box_sway_m", "box_roll_deg", "box_force_y_N", "box_added_mass_sway_kg"):
        assert key in column, key
    buoyancy = 998.2 * 9.81 * 0.2 * 0.2 * (0.05 + 0.01)
    assert rows[0, column["box_force_z_N"]] == pytest.approx(buoyancy, rel=5e-3)
    # the box moved the mesh to its offset at the start: the elements near it changed size
    assert rows[0, column["min_volume_ratio"]] < 0.99 and rows[0, column["inverted_elements"]] == 0
    # locked DOFs stay put; the added mass in use is the PDE's (positive, heave largest)
    assert abs(rows[-1, column["box_sway_m"]]) < 1e-12 and abs(rows[-1, column["box_surge_m"]]) < 1e-12
    added = [rows[0, column[f"box_added_mass_{dof}_kg"]] for dof in ("surge", "sway", "heave")]
    assert min(added) > 0 and added[2] == max(added)


# --- moored bodies in the fluid (issue 16) ------------------------------------------------

def _moored(**replacements):
    return _case_text("fluid_moored_box_3d.toml", replacements)


def test_a_moored_fluid_body_needs_a_3d_tank():
    text = (CASES / "fluid_heave_decay.toml").read_text().replace(
        'name = "heave-decay-cylinder-V41"', 'name = "moored-2d"\nkind = "fluid"')
    mooring = _moored()[_moored().index("[environment]"):].replace("depth = 0.3", "depth = 1.22")
    with pytest.raises(Exception, match=r"moored bodies need a 3D tank"):
        load_case_text(text + "\n" + mooring.replace("[0.4, 0.25, -0.04]", "[2.9, 0.0, -0.04]"), source="moored2d")


def test_the_moored_box_lines_start_at_their_catenary_tension(tmp_path):
    """cases/fluid_moored_box_3d.toml, two steps: the ANCF lines start on their elastic
    catenary between the anchor and the (released) fairlead, so after the first coupled
    step, with the box and the water still nearly at rest, each fairlead tension is the
    catenary's (a consistency check of the builder: the line, its joint to the body and the
    reaction written to motions.csv; measured 2026-12-18: 0.05755 N for both against the
    catenary's 0.05533 N, +4.0 %: the joint's reaction also carries the end node's share of
    the last element's weight, 0.004 N on these 10 elements of 5 cm; tolerance 5 %); the
    fore and aft lines mirror each other, so the tensions agree (to 1e-3) and the box does
    not surge (below 1e-6 m)."""
    from moorfsi.build.mooring import build_cable
    from moorfsi.mooring.cable import catenary_state
    from moorfsi.runs import run_case

    path = tmp_path / "moored.toml"
    path.write_text(_moored(**{"duration = 2.8\n": "duration = 0.007\n", "cfl_max = 0.3": "cfl_max = 0.3\nthreads = 1"}))
    case = load_case_text(path.read_text(), source="moored")
    assert run_case(case, path, tmp_path / "out") == 0
    lines = (tmp_path / "out" / "motions.csv").read_text().splitlines()
    header, rows = lines[0].split(","), np.array([line.split(",") for line in lines[1:]], dtype=float)
    column = {name: k for k, name in enumerate(header)}
    up, down = rows[:, column["line_upstream_fairlead_tension_N"]], rows[:, column["line_downstream_fairlead_tension_N"]]
    spec = case.mooring.lines[0]
    cable = build_cable(case, spec)
    fairlead = np.array(spec.fairlead) + np.array([0.0, 0.0, -0.01])      # released 1 cm down
    q0, _ = catenary_state(cable, np.array(spec.anchor, float), fairlead)
    static = float(cable.tension(q0)[-1])
    assert up[0] == pytest.approx(static, rel=0.05) and down[0] == pytest.approx(static, rel=0.05)
    np.testing.assert_allclose(up, down, rtol=1e-3)
    assert np.abs(rows[:, column["box_surge_m"]]).max() < 1e-6


# --- a hull of vertical columns (shape = "columns"; the OC4-DeepCwind CFD case) -----------

def _oc4_cfd(**replacements):
    return _case_text("fluid_oc4_3d.toml", replacements)


@pytest.mark.parametrize("replacements, message", [
    ({"sections = [[0.065, 0.2, -0.4]]": "sections = [[0.065, -0.4, 0.2]]"},
     r"sections.0: z_bottom 0.2 must be below z_top -0.4"),
    ({"sections = [[0.065, 0.2, -0.4]]": "sections = [[0.065, 0.2, -0.4], [0.1, -0.3, -0.5]]"},
     r"sections.1: z_top -0.3 must equal the z_bottom -0.4 of the section above"),
    ({'shape = "columns"': 'shape = "box"'}, r"shape 'box' needs size"),
])
def test_column_hull_keys_give_clear_errors(replacements, message):
    with pytest.raises(Exception, match=message):
        load_case_text(_oc4_cfd(**replacements), source="oc4")


def test_the_column_hull_is_cut_out_with_its_volume():
    """The OC4 hull's four stepped columns (two of them separate solids) cut out of a box of
    water: the hole's volume and the submerged volume from the wall's pressure integral
    (the divergence theorem: -int_wall z n_z over z < 0) against the analytic cylinders'.
    The wall is faceted (straight chords of the circles), so the mesh's volumes are short;
    measured 2026-12-24 at h_wall = 0.03 m: hole -0.67 %, submerged -0.58 %; tolerance
    1.5 %, and below the analytic value (a chordal mesh inside the circle)."""
    import ngsolve

    from moorfsi.build.fluid import body_shape
    from moorfsi.fluid.body_mesh import BodyWall, box_domain_with_bodies

    case = load_case_text(_oc4_cfd(), source="oc4")
    body = case.fluid.bodies[0]
    hull = body_shape(body)
    x, y, _ = body.centre
    mesh = box_domain_with_bodies((x - 1.0, y - 1.0, -0.6), (x + 1.0, y + 1.0, 0.4),
                                  [BodyWall(hull, name="platform", h_wall=0.03)], h_far=0.25, grading=0.5)
    assert set(mesh.GetBoundaries()) == {"wall", "platform"}
    hole = 2.0 * 2.0 * 1.0 - ngsolve.Integrate(ngsolve.CF(1.0), mesh)
    total = hull.volume_below(1.0)
    assert total == pytest.approx(np.pi * (0.065**2 * 0.6 + 3 * (0.12**2 * 0.52 + 0.24**2 * 0.12)), rel=1e-12)
    assert 0.985 * total < hole < total
    normal = ngsolve.specialcf.normal(3)
    submerged = -ngsolve.Integrate(ngsolve.IfPos(-ngsolve.z, ngsolve.z * normal[2], 0.0), mesh,
                                   definedon=mesh.Boundaries("platform"))
    below = hull.volume_below(0.0)
    assert 0.985 * below < submerged < below


def test_the_oc4_cfd_lines_are_the_potential_cases_moved_to_the_tank():
    """cases/fluid_oc4_3d.toml writes the lines in the tank's axes; they must be the lines of
    cases/oc4_potential.toml (the body frame, the thesis's Table V.10 layout and adjusted
    lengths) moved to the platform's axis at (9.32, 2.33, 0): a consistency check of the two
    files, to 1e-6 m."""
    cfd = load_case_text(_oc4_cfd(), source="oc4")
    potential = load_case_text((CASES / "oc4_potential.toml").read_text(), source="oc4p")
    offset = np.array(cfd.fluid.bodies[0].centre)
    assert len(cfd.mooring.lines) == len(potential.mooring.lines) == 3
    for line_cfd, line_potential in zip(cfd.mooring.lines, potential.mooring.lines):
        assert line_cfd.name == line_potential.name
        for key in ("anchor", "fairlead"):
            assert np.allclose(np.array(getattr(line_cfd, key)) - offset, getattr(line_potential, key), atol=1e-6), key
        assert [s.length for s in line_cfd.segments] == [s.length for s in line_potential.segments]
    assert cfd.mooring.line_types == potential.mooring.line_types
    assert cfd.mooring.seabed_friction == 0.3       # thesis V.6 (the statics case has none)
