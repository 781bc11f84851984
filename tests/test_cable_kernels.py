"""ANCF cable kernels: shape functions, exact tangents, band storage."""

import numpy as np
import pytest

from moorfsi.mooring import _cable_kernels as kern
from moorfsi.mooring.cable import Cable, CableSegment, LineType, band_to_sparse
from moorfsi.mooring.seabed import Seabed


def test_hermite_shapes_reproduce_cubics():
    length = 2.5
    s, ds, dds = np.zeros(4), np.zeros(4), np.zeros(4)
    # r(x) = x^3 - 2 x on [0, l]: nodal values and slopes interpolate it exactly
    f = lambda x: x**3 - 2 * x
    df = lambda x: 3 * x**2 - 2
    for xi in np.linspace(0, 1, 7):
        kern.hermite(xi, length, s, ds, dds)
        x = xi * length
        nodal = np.array([f(0), df(0), f(length), df(length)])
        assert s @ nodal == pytest.approx(f(x), abs=1e-12)
        assert ds @ nodal == pytest.approx(df(x), abs=1e-12)
        assert dds @ nodal == pytest.approx(6 * x, abs=1e-10)
        assert s[0] + s[2] == pytest.approx(1.0)


def _cable(fluid_density=0.0, friction=0.0, ei=3.0):
    lt = LineType(diameter=0.05, mass_per_length=2.19, EA=1e5, EI=ei, damping=50.0, cd_normal=1.2,
                  cd_tangential=0.3, ca_normal=1.0, ca_tangential=0.5)
    seabed = Seabed(depth=5.0, stiffness=1e5, damping=100.0, friction_axial=friction,
                    friction_transverse=friction, friction_velocity=0.5, slope_x=0.05)
    kin = lambda p, t: (np.tile([0.3, 0.1, 0.0], (len(p), 1)), np.tile([0.1, 0.0, 0.05], (len(p), 1)))
    cable = Cable([CableSegment(lt, 10.0, 3), CableSegment(lt, 5.0, 2)], seabed=seabed,
                  fluid_density=fluid_density, kinematics=kin)
    rng = np.random.default_rng(0)
    s = np.linspace(0, 15, cable.n_nodes)
    pts = np.stack([s * 0.9, 0.3 * np.sin(s), -5.0 - 0.02 + 0.1 * np.cos(s) + 0.05 * s], 1)
    q = cable.state_from_points(pts) + 0.01 * rng.standard_normal(cable.n_dofs)
    v = 0.2 * rng.standard_normal(cable.n_dofs)
    a = rng.standard_normal(cable.n_dofs)
    return cable, q, v, a


def _fd_error(cable, q, v, a, which, coefficients):
    _, ab = cable.assemble(q, v, a, 0.0, *coefficients)
    jac = band_to_sparse(ab).toarray()
    fd = np.zeros_like(jac)
    eps = 1e-6
    for i in range(cable.n_dofs):
        xp = [q.copy(), v.copy(), a.copy()]
        xm = [q.copy(), v.copy(), a.copy()]
        xp[which][i] += eps
        xm[which][i] -= eps
        fd[:, i] = (cable.assemble(*xp, 0.0, jacobian=False)[0] - cable.assemble(*xm, 0.0, jacobian=False)[0]) / (2 * eps)
    return np.abs(fd - jac).max() / np.abs(fd).max()


@pytest.mark.parametrize("friction", [0.0, 0.3])
def test_structural_and_seabed_tangents_are_exact(friction):
    # (with different axial and transverse friction coefficients the dependence of the
    # friction directions on the slope is left out of the tangent; equal ones are exact)
    cable, q, v, a = _cable(fluid_density=0.0, friction=friction)
    assert _fd_error(cable, q, v, a, 0, (0, 0, 1)) < 1e-6
    assert _fd_error(cable, q, v, a, 1, (0, 1, 0)) < 1e-6
    assert _fd_error(cable, q, v, a, 2, (1, 0, 0)) < 1e-6


def test_morison_tangents_are_exact():
    cable, q, v, a = _cable(fluid_density=1025.0, friction=0.0)
    assert _fd_error(cable, q, v, a, 0, (0, 0, 1)) < 1e-6
    assert _fd_error(cable, q, v, a, 1, (0, 1, 0)) < 1e-6
    assert _fd_error(cable, q, v, a, 2, (1, 0, 0)) < 1e-6


def test_band_to_sparse_matches_dense_product():
    cable, q, v, a = _cable()
    _, ab = cable.assemble(q, v, a, 0.0, 1.0, 0.5, 0.25)
    dense = band_to_sparse(ab).toarray()
    x = np.random.default_rng(1).standard_normal(cable.n_dofs)
    # band storage product
    n = cable.n_dofs
    y = np.zeros(n)
    for j in range(n):
        for i in range(max(0, j - kern.BAND), min(n, j + kern.BAND + 1)):
            y[i] += ab[kern.BAND + i - j, j] * x[j]
    assert np.allclose(dense @ x, y)


def test_consistent_mass_integrates_total_mass():
    lt = LineType(diameter=0.01, mass_per_length=3.0, EA=1e6)
    cable = Cable([CableSegment(lt, 12.0, 5)], fluid_density=0.0)
    q = cable.straight_state([0, 0, 0], [12, 0, 0])
    zero = np.zeros_like(q)
    acc = np.zeros_like(q)
    acc[0::6] = 1.0  # uniform x-acceleration of every point: position dofs 1, slopes 0
    r, _ = cable.assemble(q, zero, acc, 0.0, jacobian=False)
    # residual = M a - f_ext; subtract the (zero-acceleration) part
    r0, _ = cable.assemble(q, zero, zero, 0.0, jacobian=False)
    assert np.sum((r - r0)[0::6]) == pytest.approx(3.0 * 12.0, rel=1e-12)


def test_bad_line_type_names_the_field():
    with pytest.raises(ValueError, match="LineType.EA"):
        LineType(diameter=0.1, mass_per_length=1.0, EA=-5.0)
    with pytest.raises(ValueError, match="CableSegment.n_elements"):
        CableSegment(LineType(diameter=0.1, mass_per_length=1.0, EA=5.0), 10.0, 0)


def test_kernel_bundles_are_built_once_and_follow_parameter_changes():
    cable, q, v, a = _cable(fluid_density=1025.0, friction=0.3)
    bundles = cable.kernel_bundles()
    assert cable.kernel_bundles() is bundles  # cached: no rebuild per call
    assert bundles.properties.EA is cable.EA and bundles.seabed.active
    assert bundles.seabed.smoothing == cable.contact_smoothing
    r0, _ = cable.assemble(q, v, a, 0.0, jacobian=False)
    cable.mass_damping = 0.5  # reassigning a parameter rebuilds the bundles
    assert cable.kernel_bundles() is not bundles
    assert cable.kernel_bundles().properties.mass_damping == 0.5
    assert not np.array_equal(cable.assemble(q, v, a, 0.0, jacobian=False)[0], r0)
    bundles = cable.kernel_bundles()
    cable.seabed.stiffness *= 2.0  # so does a changed seabed scalar
    assert cable.kernel_bundles().seabed.stiffness == cable.seabed.stiffness
    cable.seabed = None
    assert not cable.kernel_bundles().seabed.active
    # integer Jacobian coefficients give the same matrix as floats, and compile no new
    # signature (other tests may have compiled theirs: count the ones added here)
    _, ab_float = cable.assemble(q, v, a, 0.0, 1.0, 0.0, 1.0)
    compiled = len(kern.assemble_cable.signatures)
    _, ab_int = cable.assemble(q, v, a, 0.0, 1, 0, 1)
    assert np.array_equal(ab_int, ab_float)
    assert len(kern.assemble_cable.signatures) == compiled


def _random_band(n, rng):
    """A diagonally dominant band matrix in both storages: LAPACK (2 BAND + 1, n) and
    row-major (n, 2 BAND + 1)."""
    band = kern.BAND
    ab = np.zeros((2 * band + 1, n))
    rows = np.zeros((n, 2 * band + 1))
    dense = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - band), min(n, i + band + 1)):
            value = rng.standard_normal() + (30.0 if i == j else 0.0)
            ab[band + i - j, j] = rows[i, band + j - i] = dense[i, j] = value
    return ab, rows, dense


def test_row_band_lu_gives_the_lapack_storage_lu_bit_for_bit():
    rng = np.random.default_rng(3)
    for n in (6, 30, 126):
        ab, rows, dense = _random_band(n, rng)
        rhs = rng.standard_normal(n)
        x_lapack, x_rows = rhs.copy(), rhs.copy()
        assert kern.band_lu_solve(ab, x_lapack) and kern.band_rows_lu_solve(rows, x_rows)
        assert np.array_equal(x_lapack, x_rows)
        assert np.allclose(dense @ x_rows, rhs, rtol=0, atol=1e-12)


def test_row_storage_elimination_matches_lapack_storage():
    rng = np.random.default_rng(4)
    ab, rows, _ = _random_band(40, rng)
    dofs = np.array([0, 1, 2, 37, 38, 39], dtype=np.int64)
    r1 = rng.standard_normal(40)
    r2 = r1.copy()
    kern.eliminate(ab, r1, dofs)
    kern.eliminate_rows(rows, r2, dofs)
    band = kern.BAND
    for i in range(40):
        for j in range(max(0, i - band), min(40, i + band + 1)):
            assert ab[band + i - j, j] == rows[i, band + j - i]
    assert np.array_equal(r1, r2)


def test_assemble_in_lapack_storage_equals_row_storage():
    cable, q, v, a = _cable(fluid_density=1025.0, friction=0.4)
    properties, seabed, gauss = cable.kernel_bundles()
    fluid = cable.fluid_at_nodes(q, 0.3)
    n = cable.n_dofs
    r1, r2 = np.zeros(n), np.zeros(n)
    ab = np.zeros((2 * kern.BAND + 1, n))
    rows = np.zeros((n, 2 * kern.BAND + 1))
    kern.assemble_cable(q, v, a, properties, seabed, gauss, fluid, 1.0, 0.3, 0.05, True, r1, ab)
    kern.assemble_cable_rows(q, v, a, properties, seabed, gauss, fluid, 1.0, 0.3, 0.05, True, r2, rows)
    assert np.array_equal(r1, r2)
    band = kern.BAND
    for i in range(n):
        for j in range(max(0, i - band), min(n, i + band + 1)):
            assert ab[band + i - j, j] == rows[i, band + j - i]


def test_slopes_flipped_kernel():
    q = np.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0], 4)
    turned = q.copy()
    turned[6 * 2 + 3:6 * 2 + 6] = [-0.1, 1.0, 0.0]  # node 2 turned by more than 90 degrees
    assert not kern.slopes_flipped(q, q)
    assert kern.slopes_flipped(q, turned)
