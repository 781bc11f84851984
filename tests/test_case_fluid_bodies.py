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
     r"3D tanks box, cylinder, columns, file\)"),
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


@pytest.mark.parametrize("line_kinematics", ["waves", "still"])
def test_the_moored_box_lines_see_the_cfd_unless_told_still_water(line_kinematics):
    """[mooring] line_kinematics: "waves" (default) gives each line the CFD's kinematics
    (moorfsi.coupling.CfdKinematics, told of every fluid step); "still" water at rest."""
    from moorfsi.build.fluid import build_coupling
    from moorfsi.coupling.mooring_kinematics import CfdKinematics
    from moorfsi.mooring.morison import still_water

    # a coarse tank (about 4k tetrahedra instead of 24k): only the wiring is checked
    text = _moored(**{"cfl_max = 0.3": "cfl_max = 0.3\nthreads = 1", "h_far = 0.08": "h_far = 0.15",
                      "h_surface = 0.03": "h_surface = 0.06", "h_wall = 0.025": "h_wall = 0.05"})
    if line_kinematics == "still":
        text = text.replace("[mooring]\n", '[mooring]\nline_kinematics = "still"\n')
    case = load_case_text(text, source="moored")
    assert case.mooring.line_kinematics == line_kinematics
    coupled = build_coupling(case.fluid, case.waves, case.environment, CASES, case=case)
    cables = [component.cable for component in coupled.multibody.components]
    assert len(cables) == 2
    if line_kinematics == "waves":
        assert all(isinstance(cable.kinematics, CfdKinematics) for cable in cables)
        assert coupled.cable_kinematics == [cable.kinematics for cable in cables]
    else:
        assert all(cable.kinematics is still_water for cable in cables)
        assert coupled.cable_kinematics == []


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
    """The OC4 hull's four stepped columns (four separate solids: nothing joins them without
    the braces) cut out of a box of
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


# --- a body from a file (shape = "file": STL or CAD) --------------------------------------

def _box_triangles(a, b, c):
    """The 12 outward triangles of the box [0, a] x [0, b] x [0, c] (m)."""
    vertices = np.array([[x, y, z] for x in (0, a) for y in (0, b) for z in (0, c)], float)
    triangles = []
    for q in ((0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)):
        triangles += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
    return vertices, np.array(triangles)


def _write_stl(path, vertices, triangles, binary):
    import struct

    with open(path, "wb") as stl:
        if binary:
            stl.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
            for triangle in triangles:
                stl.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *vertices[i]) for i in triangle)
                          + b"\0\0")
        else:
            lines = ["solid box"]
            for triangle in triangles:
                lines += ["facet normal 0 0 0", "outer loop"]
                lines += ["vertex %.17g %.17g %.17g" % tuple(vertices[i]) for i in triangle]
                lines += ["endloop", "endfacet"]
            stl.write(("\n".join(lines + ["endsolid box"]) + "\n").encode())


@pytest.mark.parametrize("binary, inward", [(True, False), (False, False), (False, True)])
def test_an_stl_box_is_cut_out_with_its_exact_volume(tmp_path, binary, inward):
    """A 0.2 x 0.2 x 0.1 m box as STL (binary float32 / ASCII, outward or inward facets),
    moved by centre and cut out of a 1 m box of water: the hole's volume and the wall's
    area are the box's to roundoff (the facets are the box's faces: nothing to approximate)."""
    import ngsolve

    from moorfsi.fluid.body_mesh import BodyWall, SolidFile, box_domain_with_bodies, planar_loops, read_stl

    vertices, triangles = _box_triangles(0.2, 0.2, 0.1)
    path = tmp_path / "box.stl"
    _write_stl(path, vertices, triangles[:, ::-1] if inward else triangles, binary)
    read_vertices, read_triangles = read_stl(path)
    assert read_vertices.shape == (8, 3) and read_triangles.shape == (12, 3)   # corners merged
    # coplanar neighbours merge: the box's 12 triangles are its 6 rectangles
    assert sorted(len(loop) for loop in planar_loops(read_vertices, read_triangles)) == [4] * 6
    hull = SolidFile(str(path), centre=(-0.1, -0.1, -0.05))
    assert hull.shape().mass == pytest.approx(0.004, rel=1e-6)
    mesh = box_domain_with_bodies((-0.5, -0.5, -0.5), (0.5, 0.5, 0.5), [BodyWall(hull, name="hull", h_wall=0.05)],
                                  h_far=0.25)
    assert 1.0 - ngsolve.Integrate(ngsolve.CF(1.0), mesh) == pytest.approx(0.004, rel=1e-6)
    area = ngsolve.Integrate(ngsolve.CF(1.0), mesh, definedon=mesh.Boundaries("hull"))
    assert area == pytest.approx(2 * (0.04 + 0.02 + 0.02), rel=1e-6)


def test_the_buoy_stl_merges_into_its_flat_faces():
    """cases/bodies/buoy.stl: 96 triangles (lid fan, side quads split in two, cone fan)
    become 49 faces: the 24-gon lid, 24 side rectangles, 24 cone triangles."""
    from moorfsi.fluid.body_mesh import planar_loops, read_stl

    loops = planar_loops(*read_stl(CASES / "bodies" / "buoy.stl"))
    assert sorted(len(loop) for loop in loops) == [3] * 24 + [4] * 24 + [24]


def test_a_body_file_must_be_a_closed_surface_that_exists(tmp_path):
    from moorfsi.build.fluid import body_shape
    from moorfsi.fluid.body_mesh import SolidFile

    vertices, triangles = _box_triangles(0.2, 0.2, 0.1)
    _write_stl(tmp_path / "open.stl", vertices, triangles[:-1], binary=False)
    with pytest.raises(ValueError, match=r"not closed \(3 edges belong to one triangle only"):
        SolidFile(str(tmp_path / "open.stl")).shape()
    (tmp_path / "hull.obj").write_text("v 0 0 0\n")
    with pytest.raises(ValueError, match=r"a body file is .stl, .step/.stp, .iges/.igs or .brep, got '.obj'"):
        SolidFile(str(tmp_path / "hull.obj")).shape()
    text = _case_text("fluid_stl_buoy_3d.toml", {'file = "bodies/buoy.stl"': 'file = "bodies/missing.stl"'})
    case = load_case_text(text, source="buoy")
    with pytest.raises(ValueError, match=r"fluid.bodies\['buoy'\].file = 'bodies/missing.stl': no such file"):
        body_shape(case.fluid.bodies[0], CASES)
    with pytest.raises(Exception, match=r"scale does not apply to shape 'box'"):
        load_case_text(_box_3d(**{"size = [0.2, 0.2, 0.1]": "size = [0.2, 0.2, 0.1]\nscale = 2.0"}), source="box3d")


def test_the_stl_buoy_first_load_is_the_buoyancy_of_its_facets(tmp_path):
    """cases/fluid_stl_buoy_3d.toml (the STL of cases/bodies/buoy.stl, found from the case
    file's folder) run by run_case: with the buoy at rest 1 cm below its rest position and
    the water still, the first row's heave load is rho g V of the volume the facets enclose
    below z = 0.01 (a 24-sided prism on a cone: V = A (0.06 + 0.1 / 3), A the polygon's
    area), 28.386 N.  Measured 2026-12-24: 28.419 N (+0.12 %); tolerance 0.5 % (the 3D
    box's check: +0.08 %)."""
    import math

    from moorfsi.runs import run_case

    text = _case_text("fluid_stl_buoy_3d.toml", {"duration = 1.0\n": "duration = 0.007\n",
                                                  "cfl_max = 0.3": "cfl_max = 0.3\nthreads = 1"})
    path = CASES / "fluid_stl_buoy_3d.toml"     # so that bodies/buoy.stl is found beside it
    case = load_case_text(text, source=str(path))
    assert run_case(case, path, tmp_path / "out") == 0
    lines = (tmp_path / "out" / "motions.csv").read_text().splitlines()
    header, first = lines[0].split(","), np.array(lines[1].split(","), dtype=float)
    polygon = 12 * 0.1**2 * math.sin(2 * math.pi / 24)
    buoyancy = 998.2 * 9.81 * polygon * (0.06 + 0.1 / 3)
    assert first[header.index("buoy_force_z_N")] == pytest.approx(buoyancy, rel=5e-3)
    # the README quotes +0.12 %: it must not move by more than 0.05 percentage points unnoticed
    assert 100 * (first[header.index("buoy_force_z_N")] / buoyancy - 1) == pytest.approx(0.12, abs=0.05)


@pytest.mark.parametrize("suffix", [".step", ".brep"])
def test_a_cad_solid_is_scaled_then_moved(tmp_path, suffix):
    """A 0.4 x 0.4 x 0.2 box written as STEP / BREP, read with scale 0.5 and centre (1, 2, 3):
    0.004 m^3 with its centre of volume at (1.1, 2.1, 3.05) (scaled about the file's origin,
    then moved)."""
    from netgen import occ

    from moorfsi.fluid.body_mesh import SolidFile

    box = occ.Box(occ.Pnt(0, 0, 0), occ.Pnt(0.4, 0.4, 0.2))
    path = tmp_path / f"box{suffix}"
    (box.WriteStep if suffix == ".step" else box.WriteBrep)(str(path))
    solid = SolidFile(str(path), centre=(1.0, 2.0, 3.0), scale=0.5).shape()
    assert solid.mass == pytest.approx(0.004, rel=1e-9)
    assert tuple(solid.center) == pytest.approx((1.1, 2.1, 3.05), abs=1e-12)


def test_a_moored_fluid_body_loses_a_line_at_its_failure_time(tmp_path):
    """Line failure in a CFD run (tests/test_line_failure.py has the physics): the upstream
    line of the moored box (coarse tank, about 4k tetrahedra) lets go at the end of the
    first step (failure_time 1 ms), so its fairlead tension is zero in every row, the
    downstream line's is not, and fluid.json lists the failure."""
    import json

    from moorfsi.runs import run_case

    text = _moored(**{"duration = 2.8\n": "duration = 0.007\n", "cfl_max = 0.3": "cfl_max = 0.3\nthreads = 1",
                      "h_far = 0.08": "h_far = 0.15", "h_surface = 0.03": "h_surface = 0.06",
                      "h_wall = 0.025": "h_wall = 0.05",
                      'name = "upstream"\n': 'name = "upstream"\nfailure_time = 0.001\n'})
    path = tmp_path / "moored.toml"
    path.write_text(text)
    assert run_case(load_case_text(text, source="moored"), path, tmp_path / "out") == 0
    lines = (tmp_path / "out" / "motions.csv").read_text().splitlines()
    header, rows = lines[0].split(","), np.array([line.split(",") for line in lines[1:]], dtype=float)
    column = {name: k for k, name in enumerate(header)}
    np.testing.assert_array_equal(rows[:, column["line_upstream_fairlead_tension_N"]], 0.0)
    assert np.all(rows[:, column["line_downstream_fairlead_tension_N"]] > 0.04)
    (failure,) = json.loads((tmp_path / "out" / "fluid.json").read_text())["line_failures"]
    assert failure["line"] == "upstream" and failure["cause"] == "failure_time"
    assert failure["time_s"] == pytest.approx(rows[0, column["t_s"]], abs=1e-12) and failure["tension_N"] > 0.04
