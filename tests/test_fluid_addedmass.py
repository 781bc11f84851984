"""The added-mass PDE and the wall loads against analytic solutions (moorfsi.fluid.addedmass,
moorfsi.fluid.forces).  References:
- a circle of radius a in a concentric circular tank of radius b (exact potential flow):
  A = rho pi a^2 (b^2 + a^2) / (b^2 - a^2), per unit span;
- a square of side D in unbounded fluid: Newman (1977), A = 4.754 rho (D/2)^2 (sway,
  heave), 0.725 rho (D/2)^4 (roll), the thesis's V.3.2 reference;
- a half-immersed circle at infinite frequency (p = 0 on the free surface): heave
  A33 = rho pi a^2 / 2 (the full circle's heave potential is odd in z);
- hydrostatics: the buoyancy of a submerged square, rho g V, exact for a linear pressure.
"""

import math

import numpy as np
import ngsolve
import pytest
from netgen import occ

from moorfsi.fluid import interface
from moorfsi.fluid.addedmass import AddedMassBody, AddedMassSolver, symmetry_defect, to_body_frame
from moorfsi.fluid.body_mesh import BodyWall, Circle, Rectangle, box_domain_with_bodies
from moorfsi.fluid.forces import wall_load

RHO = 1000.0


def _annulus(a: float, b: float, h_wall: float) -> ngsolve.Mesh:
    outer = occ.WorkPlane().Circle(0, 0, b).Face()
    outer.edges.name = "wall"
    inner = occ.WorkPlane().Circle(0, 0, a).Face()
    inner.edges.name = "body"
    inner.edges.maxh = h_wall
    geometry = occ.OCCGeometry(outer - inner, dim=2)
    mesh = ngsolve.Mesh(geometry.GenerateMesh(maxh=b / 4, grading=0.2))
    mesh.Curve(3)
    return mesh


def test_circle_in_circular_tank_matches_the_exact_added_mass():
    a, b = 0.5, 2.0
    added = AddedMassSolver(_annulus(a, b, a / 16), [AddedMassBody("body", (0.0, 0.0))]).matrix(RHO)
    exact = RHO * math.pi * a ** 2 * (b ** 2 + a ** 2) / (b ** 2 - a ** 2)
    assert added[0, 0] == pytest.approx(exact, rel=2e-4)
    assert added[2, 2] == pytest.approx(exact, rel=2e-4)
    # a circle about its centre: no rotational added mass, no coupling
    assert abs(added[4, 4]) < 1e-3 * exact * a ** 2
    assert abs(added[0, 2]) < 1e-4 * exact
    assert symmetry_defect(added) < 1e-4      # identity check: the operator is symmetric


def test_reference_point_offset_transforms_like_a_rigid_body():
    """About a point r offset by (c, 0) from the centre, a circle's pitch column is
    A33 x (-(x_c - r_x)) (heave-pitch) and A55 = A33 c^2 (exact shift of a rigid field)."""
    a, b, c = 0.5, 2.0, 0.3
    mesh = _annulus(a, b, a / 8)
    centred = AddedMassSolver(mesh, [AddedMassBody("body", (0.0, 0.0))]).matrix(RHO)
    shifted = AddedMassSolver(mesh, [AddedMassBody("body", (c, 0.0))]).matrix(RHO)
    heave = centred[2, 2]
    assert shifted[2, 4] == pytest.approx(heave * c, rel=1e-6)
    assert shifted[4, 4] == pytest.approx(heave * c ** 2, rel=1e-3)


def test_square_in_a_large_box_approaches_newman():
    """Quick mesh (h_wall = D/40); the corner singularity limits the convergence to order
    ~1.4, so the tolerance is 0.5 % here (the validation runs the ladder)."""
    mesh = box_domain_with_bodies((-40.0, -40.0), (40.0, 40.0),
                                  [BodyWall(Rectangle((0.0, 0.0), 1.0, 1.0), h_wall=0.025)], h_far=8.0)
    added = AddedMassSolver(mesh, [AddedMassBody("body", (0.0, 0.0))]).matrix(RHO)
    assert added[0, 0] == pytest.approx(4.754 * RHO * 0.25, rel=5e-3)
    assert added[2, 2] == pytest.approx(4.754 * RHO * 0.25, rel=5e-3)
    assert added[4, 4] == pytest.approx(0.725 * RHO * 0.0625, rel=1.5e-2)
    # rows and columns of the out-of-plane DOFs are zero in 2D
    assert np.all(added[[1, 3, 5], :] == 0) and np.all(added[:, [1, 3, 5]] == 0)


def test_two_phase_density_gives_the_free_surface_limit():
    """A half-immersed circle with a smoothed air/water density (the two-phase solver's rho)
    in a closed box: the light air makes the free surface a p~ = const boundary, so heave
    tends to the infinite-frequency value rho pi a^2 / 2; single-phase with p~ = 0 on the
    still-water line is the same problem by another route."""
    a = 0.5
    mesh = box_domain_with_bodies((-10.0, -10.0), (10.0, 10.0),
                                  [BodyWall(Circle((0.0, 0.0), a), h_wall=a / 16)], h_far=2.0)
    mesh.Curve(3)
    eps = 0.02
    density = RHO + (1.2 - RHO) * interface.heaviside(ngsolve.y, eps)
    added = AddedMassSolver(mesh, [AddedMassBody("body", (0.0, 0.0))]).matrix(density)
    exact = RHO * math.pi * a ** 2 / 2
    # confinement of the 20 m box (~0.1 %) and the smoothing band eps = a/25 (~1 %)
    assert added[2, 2] == pytest.approx(exact, rel=1.5e-2)


def test_coupled_pair_is_symmetric_and_decouples_with_distance():
    """Two circles: the coupled 12 x 12 matrix is symmetric (identity check), the mutual
    in-line term is negative and the transverse one positive (potential-flow interaction of
    two cylinders), and both fall off as the gap grows."""
    def pair(gap):
        x0 = 0.5 + gap / 2
        mesh = box_domain_with_bodies(
            (-15.0, -15.0), (15.0, 15.0),
            [BodyWall(Circle((-x0, 0.0), 0.5), "left_body", 0.04),
             BodyWall(Circle((x0, 0.0), 0.5), "right_body", 0.04)], h_far=3.0)
        mesh.Curve(3)
        return AddedMassSolver(mesh, [AddedMassBody("left_body", (-x0, 0.0)),
                                      AddedMassBody("right_body", (x0, 0.0))]).matrix(RHO)
    near, far = pair(0.25), pair(4.0)
    assert symmetry_defect(near) < 1e-3
    assert near[0, 6] < 0 < near[2, 8]
    assert abs(far[0, 6]) < 0.2 * abs(near[0, 6])
    single = RHO * math.pi * 0.25
    assert far[0, 0] == pytest.approx(single, rel=1e-2)
    assert near[0, 0] > far[0, 0]             # each body's own added mass grows when close


def test_body_frame_rotation_of_a_diagonal_matrix():
    added = np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    rotation = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])   # 90 deg yaw
    local = to_body_frame(added, rotation)
    assert np.allclose(np.diag(local), [2.0, 1.0, 3.0, 5.0, 4.0, 6.0])


def test_buoyancy_and_moment_of_a_submerged_square():
    gravity = 9.81
    mesh = box_domain_with_bodies((-3.0, -3.0), (3.0, 3.0),
                                  [BodyWall(Rectangle((0.0, -1.0), 1.0, 0.5), h_wall=0.1)], h_far=1.0)
    pressure = -RHO * gravity * ngsolve.y
    load = wall_load(mesh, "body", (0.0, -1.0), pressure)
    assert load[2] == pytest.approx(RHO * gravity * 0.5, rel=1e-10)
    assert abs(load[0]) < 1e-8 and abs(load[4]) < 1e-8
    offset = wall_load(mesh, "body", (0.3, -1.0), pressure)
    # M_y = d_z F_x - d_x F_z with d the centre's offset from the reference point (-0.3, 0)
    assert offset[4] == pytest.approx(0.3 * RHO * gravity * 0.5, rel=1e-10)


def test_viscous_traction_of_a_quadratic_shear_flow():
    """u = (z^2, 0): the shear stress mu du/dz = 2 mu z pulls the top face (z = 0.5) and the
    bottom face (z = -0.5) both along +x: F_x = 2 mu per unit width of face, exact."""
    mesh = box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                  [BodyWall(Rectangle((0.0, 0.0), 1.0, 1.0), h_wall=0.1)], h_far=0.5)
    velocity = ngsolve.GridFunction(ngsolve.VectorH1(mesh, order=2))
    velocity.Set(ngsolve.CF((ngsolve.y ** 2, 0)))
    viscosity = 1.0e-3
    load = wall_load(mesh, "body", (0.0, 0.0), 0.0 * ngsolve.x, velocity, viscosity)
    assert load[0] == pytest.approx(2 * viscosity * 1.0, rel=1e-8)
    assert abs(load[2]) < 1e-10


def test_unknown_wall_and_wrong_reference_point_are_named():
    mesh = box_domain_with_bodies((-2.0, -2.0), (2.0, 2.0),
                                  [BodyWall(Rectangle((0.0, 0.0), 1.0, 1.0), h_wall=0.2)], h_far=1.0)
    with pytest.raises(ValueError, match="'hull' is not a boundary"):
        AddedMassSolver(mesh, [AddedMassBody("hull", (0.0, 0.0))])
    with pytest.raises(ValueError, match="reference_point needs 2"):
        AddedMassSolver(mesh, [AddedMassBody("body", (0.0, 0.0, 0.0))])
    with pytest.raises(ValueError, match="'hull' is not a boundary"):
        wall_load(mesh, "hull", (0.0, 0.0), 0.0 * ngsolve.x)


def test_added_mass_square_validation_quick(tmp_path):
    """`moorfsi validate added-mass-square --quick` (h = D/20, D/40, D/80): the numbers the
    closing note and docs/fsi.md quote for the quick ladder, each within a stated band."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("added-mass-square", tmp_path, quick=True)["metrics"]
    # against Newman (unbounded fluid, 4 digits): measured 0.039 % / 0.039 % / 0.37 %
    assert metrics["A22_rel_error"]["value"] < 1e-3
    assert metrics["A33_rel_error"]["value"] < 1e-3
    assert metrics["A44_rel_error"]["value"] < 5e-3
    # observed order 1.19 (the corners' singularity; thesis 1.30 / 1.18)
    for name in ("A22", "A33", "A44"):
        assert 1.0 < metrics[f"{name}_order"]["value"] < 1.5
    # the thesis's 10 m tank: 1214.43 against its 1213.641 (walls raise A22 by 2.2 %)
    assert metrics["A22_thesis_tank"]["value"] == pytest.approx(1213.641, rel=2e-3)
    assert 0.018 < metrics["A22_tank_wall_effect"]["value"] < 0.026
    assert (tmp_path / "added-mass-square" / "added_mass_square.png").exists()
    # the digits README.md quotes
    assert round(100 * metrics["A22_rel_error"]["value"], 3) == 0.039
    assert round(100 * metrics["A44_rel_error"]["value"], 2) == 0.37
    assert round(100 * metrics["A22_tank_wall_effect"]["value"], 1) == 2.2


def test_multipole_reference_is_exact_for_one_circle_and_in_the_far_field():
    """The pair validation's reference: one circle gives rho pi a^2; two circles far apart
    give the leading mutual term -2 pi rho a^4 / d^2 (in-line, x) and +2 pi rho a^4 / d^2
    (transverse), d the centre distance."""
    from moorfsi.validation.added_mass import multipole_added_mass

    single = multipole_added_mass(0.5, [(0.0, 0.0)])
    assert np.allclose(np.diag(single), RHO * math.pi * 0.25, rtol=1e-12)
    d = 20.0
    far = multipole_added_mass(0.5, [(-d / 2, 0.0), (d / 2, 0.0)])
    leading = 2 * math.pi * RHO * 0.5 ** 4 / d ** 2
    assert far[0, 2] == pytest.approx(-leading, rel=1e-2)
    assert far[1, 3] == pytest.approx(leading, rel=1e-2)


def test_added_mass_pair_validation_quick(tmp_path):
    """`moorfsi validate added-mass-pair --quick`: the PDE's coupled matrix of two circles
    (gaps 0.25 D and D) against the multipole series: measured 0.025 % of rho pi a^2."""
    from moorfsi.validation.registry import run_validation

    metrics = run_validation("added-mass-pair", tmp_path, quick=True)["metrics"]
    assert metrics["coupled_rel_error_max"]["value"] < 1e-3
    closest = metrics["own_surge_excess_closest"]
    assert closest["value"] == pytest.approx(closest["reference"], abs=1e-3)   # 0.0774 vs 0.0773


def test_3d_bodies_are_cut_out_with_their_volume():
    """The 3D shapes of moorfsi.fluid.body_mesh: a box domain minus a box and a horizontal
    cylinder has the volume of the difference (to the curved wall's meshing)."""
    from moorfsi.fluid.body_mesh import Box, Cylinder

    mesh = box_domain_with_bodies((0.0, 0.0, 0.0), (2.0, 1.0, 1.0),
                                  [BodyWall(Box((0.5, 0.5, 0.5), (0.2, 0.2, 0.2)), "cube", 0.1),
                                   BodyWall(Cylinder((1.4, 0.5, 0.5), 0.1, 0.6, "y"), "drum", 0.04)],
                                  h_far=0.3)
    assert {"wall", "cube", "drum"} <= set(mesh.GetBoundaries())
    volume = ngsolve.Integrate(ngsolve.CF(1.0), mesh)
    exact = 2.0 - 0.008 - math.pi * 0.01 * 0.6
    assert volume == pytest.approx(exact, rel=2e-3)     # flat-faceted cylinder wall


def test_the_oc4_hull_added_mass_agrees_with_capytaine(tmp_path):
    """A peer check in 3D: the added-mass PDE on the OC4-DeepCwind 1:50 hull of
    cases/fluid_oc4_3d.toml (its four stepped columns, p~ = 0 on the still-water plane, the
    water 4 m deep, walls 6 m from the axis; 40k tetrahedra, wall h = 0.03 m) against
    Capytaine's infinite-frequency added mass of the same columns (cases/oc4_potential.toml,
    2,424 panels, deep water, unbounded), both about the CoG 0.198 m below the still water.
    Measured 2026-12-24, FEM / BEM (kg, kg m^2): surge 47.94 / 50.30 (-4.7 %), heave
    108.27 / 109.47 (-1.1 %), roll 18.61 / 18.86 (-1.3 %), yaw 14.82 / 15.45 (-4.1 %); on
    finer meshes (80k tetrahedra at h = 0.02 m, 4,328 panels) -3.0, -0.2, -0.4, -2.6 %, the
    two converging towards each other (BEM surge 52.13, 50.30, 49.81 kg; FEM 47.94, 48.32 kg).
    Tolerances: 6 % in surge, sway and yaw (the heave plates' sharp edges converge slowly in
    both), 2 % in heave, roll and pitch."""
    pytest.importorskip("capytaine", reason="the `potential` extra")
    from pathlib import Path

    from moorfsi.build.fluid import body_shape
    from moorfsi.build.hydro import potential_shapes, rest_cog
    from moorfsi.case.loader import load_case_text
    from moorfsi.fluid.body_mesh import Columns
    from moorfsi.hydro import geometry
    from moorfsi.hydro.coefficients import capytaine_coefficients

    cases = Path(__file__).parents[1] / "cases"
    fluid_case = load_case_text((cases / "fluid_oc4_3d.toml").read_text(), source="oc4-cfd")
    potential_case = load_case_text((cases / "oc4_potential.toml").read_text(), source="oc4-potential")
    # the same columns in both files (body frame: axis at the origin, z = 0 at the still water)
    columns = body_shape(fluid_case.fluid.bodies[0]).columns
    assert sorted((tuple(shape.centre), tuple(map(tuple, shape.sections))) for shape in potential_case.potential.shapes) \
        == sorted(columns)
    cog = tuple(rest_cog(potential_case))
    assert cog == pytest.approx((0.0, 0.0, fluid_case.fluid.bodies[0].centre_of_gravity[2]))

    mesh = box_domain_with_bodies((-6.0, -6.0, -4.0), (6.0, 6.0, 0.0),
                                  [BodyWall(Columns((0.0, 0.0, 0.0), columns), name="platform", h_wall=0.03)],
                                  h_far=1.0, grading=0.3, top="surface")
    fem = np.diag(AddedMassSolver(mesh, [AddedMassBody("platform", cog)],
                                  zero_pressure_boundaries="surface").matrix(998.2))
    vertices, faces = geometry.wetted_mesh(potential_shapes(potential_case), 0.04)
    bem = np.diag(capytaine_coefficients(vertices, faces, [3.67], reference=cog, mass=potential_case.body.mass,
                                         density=998.2, cache_dir=tmp_path, lid=False).added_mass_infinite)
    tolerance = np.array([0.06, 0.06, 0.02, 0.02, 0.02, 0.06])
    assert np.all(np.abs(fem / bem - 1) < tolerance), (fem, bem)
    # the README quotes -1.1 % (heave) and -4.7 % (surge): they must not move by more than
    # 0.2 percentage points unnoticed
    assert 100 * (fem[2] / bem[2] - 1) == pytest.approx(-1.1, abs=0.2)
    assert 100 * (fem[0] / bem[0] - 1) == pytest.approx(-4.7, abs=0.2)


def _vertical_cylinders_added_mass(centres_x, wall_size=0.01, panel_size=0.02, tmp_path=None):
    """(FEM, BEM) 6N x 6N infinite-frequency added mass (kg, kg m, kg m^2; about each
    cylinder's centre of buoyancy) of N vertical surface-piercing cylinders (radius 0.1 m,
    draft 0.2 m) at x = ``centres_x``, y = 0: the added-mass PDE in a 5 m x 5 m x 2 m box
    (p~ = 0 on the still-water plane) and Capytaine on the same cylinders, deep and unbounded."""
    from moorfsi.fluid.body_mesh import Cylinder
    from moorfsi.hydro import geometry
    from moorfsi.hydro.coefficients import capytaine_coefficients, capytaine_multibody_coefficients

    radius, draft, density = 0.1, 0.2, 1000.0
    names = [f"cylinder{k}" for k in range(len(centres_x))]
    walls = [BodyWall(Cylinder((x, 0.0, 0.0), radius, 2 * draft, axis="z"), name=name, h_wall=wall_size)
             for name, x in zip(names, centres_x)]
    mesh = box_domain_with_bodies((-2.5, -2.5, -2.0), (2.5, 2.5, 0.0), walls, h_far=0.4, grading=0.3,
                                  top="surface")
    centres = [(x, 0.0, -draft / 2) for x in centres_x]
    fem = AddedMassSolver(mesh, [AddedMassBody(name, centre) for name, centre in zip(names, centres)],
                          zero_pressure_boundaries="surface").matrix(density)
    mass = density * math.pi * radius**2 * draft
    parts = [(name, *geometry.wetted_mesh([geometry.Column(((radius, 0.1, -draft),), x, 0.0)], panel_size),
              centre, mass) for name, x, centre in zip(names, centres_x, centres)]
    if len(parts) == 1:
        _, vertices, faces, centre, _ = parts[0]
        bem = capytaine_coefficients(vertices, faces, [5.0], reference=centre, mass=mass, density=density,
                                     cache_dir=tmp_path, lid=False).added_mass_infinite
    else:
        bem = capytaine_multibody_coefficients(parts, [5.0], density=density, cache_dir=tmp_path,
                                               lid=False).added_mass_infinite
    return fem, bem


def test_the_coupled_added_mass_of_two_3d_cylinders_agrees_with_capytaine(tmp_path):
    """Issue 15 item 10 in 3D, against a BEM: two vertical cylinders (D = 0.2 m, draft 0.2 m)
    half a diameter apart, the coupled 12 x 12 added mass of the PDE (49k tetrahedra, wall
    h = D/20) against Capytaine's solution of the same pair (2 x 480 panels, both solved
    together).  Measured 2026-12-25, FEM / BEM: surge of one body 2.977 / 3.118 kg (-4.5 %),
    heave 1.915 / 1.941 (-1.3 %), the mutual surge-surge block -0.3738 / -0.3936 (-5.0 %),
    sway-sway 0.1152 / 0.1213 (-5.1 %), heave-heave 0.1661 / 0.1650 (+0.7 %); on finer
    meshes (86k tetrahedra at D/27, 2 x 1,920 panels) -2.3, -0.7, -2.9, -2.9, +0.6 %, the two
    converging towards each other (BEM surge 3.118 -> 3.050, FEM 2.977 -> 2.980).
    Tolerances 7 % on the surge and sway terms (the faceted wall and the waterline converge
    slowly in both), 2.5 % on the heave terms.  (Apart, the pair tends to one cylinder: the
    slow test below.)"""
    pytest.importorskip("capytaine", reason="the `potential` extra")
    fem, bem = _vertical_cylinders_added_mass((-0.15, 0.15), tmp_path=tmp_path)
    assert fem.shape == bem.shape == (12, 12)
    for (i, j), tolerance in {(0, 0): 0.07, (1, 1): 0.07, (2, 2): 0.025, (0, 6): 0.07, (1, 7): 0.07,
                              (2, 8): 0.025}.items():
        assert fem[i, j] == pytest.approx(bem[i, j], rel=tolerance), (i, j, fem[i, j], bem[i, j])
    # the mutual blocks have the physical signs: pushed apart in surge, dragged along in sway
    assert fem[0, 6] < 0 < fem[1, 7] and bem[0, 6] < 0 < bem[1, 7]
    # symmetric, and the two bodies mirror each other
    assert np.allclose(fem, fem.T, atol=1e-6 * np.abs(fem).max())
    np.testing.assert_allclose(np.diag(fem)[:3], np.diag(fem)[6:9], rtol=1e-3)


@pytest.mark.slow
def test_the_3d_cylinder_pair_tends_to_one_cylinder_as_the_gap_grows(tmp_path):
    """The pair of the test above half a diameter and six diameters apart: the mutual surge
    block falls from -0.374 kg to 1e-4 of the diagonal, and each diagonal is then the
    single cylinder's (measured 2026-12-25 within 0.01 %, tolerance 0.2 %)."""
    pytest.importorskip("capytaine", reason="the `potential` extra")
    close, _ = _vertical_cylinders_added_mass((-0.15, 0.15), tmp_path=tmp_path)
    apart, _ = _vertical_cylinders_added_mass((-0.7, 0.7), tmp_path=tmp_path)
    single, _ = _vertical_cylinders_added_mass((0.0,), tmp_path=tmp_path)
    assert abs(apart[0, 6]) < 1e-3 * apart[0, 0] < abs(close[0, 6])
    np.testing.assert_allclose(np.diag(apart)[:3], np.diag(single)[:3], rtol=2e-3)
