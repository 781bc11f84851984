"""Physics checks of the elastic catenary that need no peer."""

import math

import numpy as np
import pytest

from moorfsi.mooring.catenary import Segment, solve_line, solve_lines

CHAIN = Segment(length=6.98, weight=1.036, EA=560e3)  # thesis Table V.7


@pytest.mark.parametrize("span_x, friction", [(5.6, 0.0), (6.2, 0.0), (6.2, 0.8), (6.45, 0.0),
                                              (6.46, 0.0), (1.0, 0.0), (0.0, 0.0)])
def test_profile_closes_on_the_fairlead_and_tension_matches(span_x, friction):
    sol = solve_line(span_x, 2.651, [CHAIN], seabed_friction=friction)
    prof = sol.profile(200)
    assert prof.x[-1] == pytest.approx(span_x, abs=1e-9)
    assert prof.z[-1] == pytest.approx(2.651, abs=1e-9)
    assert prof.tension[-1] == pytest.approx(sol.fairlead_tension_magnitude, rel=1e-9)
    assert np.all(prof.z >= -1e-12)  # never below the seabed
    # vertical equilibrium of the suspended part
    suspended = CHAIN.length - sol.grounded_length
    if sol.configuration != "taut" and sol.configuration != "fully_lifted":
        assert sol.fairlead_tension[1] == pytest.approx(CHAIN.weight * suspended, rel=1e-9)


def test_configurations():
    assert solve_line(5.0, 2.651, [CHAIN]).configuration == "partly_grounded"
    assert solve_line(6.40, 2.651, [CHAIN]).configuration == "fully_lifted"
    assert solve_line(6.47, 2.651, [CHAIN]).configuration == "taut"
    vertical = solve_line(2.0, 2.651, [CHAIN])
    assert vertical.configuration == "vertical"
    assert vertical.fairlead_tension[0] == 0.0
    # hanging length stretched by its own weight equals the height
    hang = CHAIN.length - vertical.grounded_length
    assert hang + CHAIN.weight * hang**2 / (2 * CHAIN.EA) == pytest.approx(2.651, rel=1e-12)


def test_taut_line_tension_is_EA_times_strain():
    stiff = Segment(100.0, 1e-6, 1e7)  # nearly weightless
    chord = 100.5
    sol = solve_line(chord, 0.0, [stiff], seabed=False)
    assert sol.configuration == "taut"
    assert sol.fairlead_tension_magnitude == pytest.approx(1e7 * 0.005, rel=1e-6)


def test_splitting_a_segment_changes_nothing():
    whole = solve_line(6.2, 2.651, [CHAIN], seabed_friction=0.3)
    parts = [Segment(2.0, 1.036, 560e3), Segment(3.0, 1.036, 560e3), Segment(1.98, 1.036, 560e3)]
    split = solve_line(6.2, 2.651, parts, seabed_friction=0.3)
    assert split.fairlead_tension == pytest.approx(whole.fairlead_tension, rel=1e-9)
    assert split.anchor_tension == pytest.approx(whole.anchor_tension, rel=1e-9, abs=1e-12)
    assert split.grounded_length == pytest.approx(whole.grounded_length, rel=1e-9)


def test_friction_reduces_anchor_tension_by_the_grounded_weight():
    mu = 0.4
    sol = solve_line(6.0, 2.651, [CHAIN], seabed_friction=mu)
    expected = max(sol.fairlead_tension[0] - mu * CHAIN.weight * sol.grounded_length, 0.0)
    assert sol.anchor_tension[0] == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert sol.anchor_tension[0] < sol.fairlead_tension[0]


def test_buoyant_segment_lifts_the_line():
    chain = Segment(50.0, 500.0, 1e9)
    float_rope = Segment(30.0, -200.0, 1e8)  # buoyant
    top = Segment(20.0, 500.0, 1e9)
    sol = solve_line(80.0, 40.0, [chain, float_rope, top])
    prof = sol.profile(400)
    assert prof.x[-1] == pytest.approx(80.0, abs=1e-8)
    assert prof.z[-1] == pytest.approx(40.0, abs=1e-8)
    assert sol.fairlead_tension[1] == pytest.approx(
        500 * 70 - 200 * 30 - 500 * sol.grounded_length, rel=1e-9)
    # a buoyant section bends the line upwards: the profile's slope decreases along it
    z_along = prof.z[(prof.arc_length > 52) & (prof.arc_length < 78)]
    slopes = np.diff(z_along)
    assert np.all(np.diff(slopes) < 1e-12)


def test_free_hanging_line_without_seabed_is_symmetric():
    line = Segment(100.0, 21.48, 1.01e7)  # thesis V.5.2 hanging chain, EA in the kN reading
    sol = solve_line(50.0, 0.0, [line], seabed=False)
    assert sol.anchor_tension[1] == pytest.approx(-sol.fairlead_tension[1], rel=1e-9)
    # CASES.md V.5.2 derived reference: T_H = 246.7 N, T_top = 1102.1 N, sag 39.82 m
    assert sol.fairlead_tension[0] == pytest.approx(246.7, rel=5e-4)
    assert sol.fairlead_tension_magnitude == pytest.approx(1102.1, rel=5e-4)
    assert -sol.profile(201).z.min() == pytest.approx(39.82, rel=5e-4)


def test_batched_solve_equals_single_solves():
    rng = np.random.default_rng(3)
    n = 200
    L = rng.uniform(50, 500, n)
    Z = L * rng.uniform(0.1, 0.6, n)
    X = np.sqrt(L**2 - Z**2) * rng.uniform(0.5, 1.0, n)
    w = rng.uniform(10, 1000, n)
    EA = 10 ** rng.uniform(6, 9, n)
    batch = solve_lines(X, Z, L, w, EA, seabed_friction=0.2)
    assert batch.converged.all()
    for k in range(0, n, 17):
        single = solve_line(X[k], Z[k], [Segment(L[k], w[k], EA[k])], seabed_friction=0.2)
        assert batch.fairlead_horizontal[k] == pytest.approx(single.fairlead_tension[0], rel=1e-12)
        assert batch.fairlead_vertical[k] == pytest.approx(single.fairlead_tension[1], rel=1e-12)
        assert batch.anchor_horizontal[k] == pytest.approx(single.anchor_tension[0], rel=1e-12)
        assert batch.grounded_length[k] == pytest.approx(single.grounded_length, rel=1e-12,
                                                         abs=1e-12)


def test_batched_multi_segment_padding():
    seg_L = np.array([[3.0, 3.98, 0.0], [2.0, 3.0, 1.98]])
    seg_w = np.full((2, 3), 1.036)
    seg_EA = np.full((2, 3), 560e3)
    batch = solve_lines([6.2, 6.2], [2.651, 2.651], seg_L, seg_w, seg_EA)
    single = solve_line(6.2, 2.651, [CHAIN])
    assert batch.fairlead_horizontal == pytest.approx([single.fairlead_tension[0]] * 2, rel=1e-9)


def test_horizontal_stiffness_finite_difference_matches_the_closed_form():
    """dH/dX of the solver (central difference, h = 1e-5 m) against the derivative of the
    closed-form elastic catenary on a frictionless seabed, by implicit differentiation of
    X = L - Ls + (H/w) asinh(w Ls/H) + H L/EA and Z = (H/w)(sqrt(1 + (w Ls/H)^2) - 1)
    + w Ls^2/(2 EA) at fixed Z (Ls: suspended length).  Partly grounded at X = 6.2 m."""
    h, x, z = 1e-5, 6.2, 2.651
    plus = solve_line(x + h, z, [CHAIN]).fairlead_tension[0]
    minus = solve_line(x - h, z, [CHAIN]).fairlead_tension[0]
    fd = (plus - minus) / (2 * h)
    sol = solve_line(x, z, [CHAIN])
    assert sol.grounded_length > 0
    H, V = sol.fairlead_tension
    w, L, EA = CHAIN.weight, CHAIN.length, CHAIN.EA
    ls = V / w
    u = w * ls / H
    r = math.sqrt(1 + u * u)
    dx_dh = math.asinh(u) / w - ls / (H * r) + L / EA
    dx_dls = -1 + 1 / r
    dz_dh = (r - 1 - u * u / r) / w
    dz_dls = u / r + w * ls / EA
    closed_form = 1 / (dx_dh - dx_dls * dz_dh / dz_dls)
    assert closed_form > 0
    assert fd == pytest.approx(closed_form, rel=1e-6)


@pytest.mark.parametrize("bad, message", [
    (dict(span_x=-1.0), "span_x"),
    (dict(span_x=math.nan), "span_x"),
    (dict(span_z=-0.1), "below the seabed"),
])
def test_bad_spans_are_named(bad, message):
    args = dict(span_x=5.0, span_z=2.0) | bad
    with pytest.raises(ValueError, match=message):
        solve_line(args["span_x"], args["span_z"], [CHAIN])


@pytest.mark.parametrize("kwargs, key", [(dict(length=0.0, weight=1.0, EA=1.0), "length"),
                                         (dict(length=1.0, weight=1.0, EA=-5.0), "EA"),
                                         (dict(length=1.0, weight=math.inf, EA=1.0), "weight")])
def test_bad_segments_are_named(kwargs, key):
    with pytest.raises(ValueError, match=f"Segment.{key}"):
        Segment(**kwargs)


def test_segments_accept_mappings():
    sol = solve_line(6.2, 2.651, [{"length": 6.98, "weight": 1.036, "EA": 560e3}])
    assert sol.fairlead_tension == pytest.approx(solve_line(6.2, 2.651, [CHAIN]).fairlead_tension)
