"""Our catenary against MoorPy's on random single-segment lines (issue 2, item 1).

Tolerance: every tension component (fairlead H, V; anchor H, V) within 1e-6 of the
fairlead tension magnitude.  Two classes of lines are excluded from the comparison, and
for each the test checks that MoorPy's answer is the wrong one:
  (a) MoorPy's straight-taut approximation (ProfileType -1) drops the weight: its anchor
      and fairlead vertical tensions are equal, violating V_f - V_a = w L;
  (b) stretched (L < chord) heavy lines that sag onto the seabed: MoorPy ignores the seabed
      and returns a negative anchor vertical tension, i.e. a line that leaves the anchor
      downwards, into the seabed.
"""

import warnings

import numpy as np
import pytest

from moorfsi.mooring.catenary import Segment, solve_line

catenary = pytest.importorskip("moorpy.Catenary").catenary


def random_lines(n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        L = 10 ** rng.uniform(1, 3)
        w = 10 ** rng.uniform(0, 3.3)
        EA = 10 ** rng.uniform(5, 10)
        Z = L * rng.uniform(0.05, 0.9)
        mode = rng.integers(4)
        if mode == 0:  # partly grounded
            X = (L - Z) + rng.uniform(0.02, 0.98) * (np.sqrt(L**2 - Z**2) - (L - Z))
        elif mode == 1:  # near fully lifted
            X = np.sqrt(L**2 - Z**2) * rng.uniform(0.98, 1.0)
        elif mode == 2:  # taut: the line must stretch
            X = np.sqrt((L * (1 + 10 ** rng.uniform(-5, -2.5))) ** 2 - Z**2)
        else:  # slack: vertical hang with the rest on the seabed
            X = (L - Z) * rng.uniform(0.0, 0.999)
        mu = 0.0 if rng.random() < 0.5 else rng.uniform(0, 1)
        yield X, Z, L, w, EA, mu


def test_agrees_with_moorpy_on_1200_random_lines():
    compared = 0
    configurations = {}
    excluded = {"straight_taut": 0, "taut_sags_into_seabed": 0}
    for X, Z, L, w, EA, mu in random_lines(1200, seed=20261213):
        ours = solve_line(X, Z, [Segment(L, w, EA)], seabed_friction=mu)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            fAH, fAV, fBH, fBV, info = catenary(X, Z, L, EA, w, CB=mu, Tol=1e-12, MaxIter=500)
        scale = ours.fairlead_tension_magnitude
        mine = np.array([*ours.fairlead_tension, *ours.anchor_tension])
        theirs = np.array([-fBH, -fBV, fAH, fAV])
        if info["ProfileType"] == -1:
            # (a): MoorPy's weightless straight line; ours keeps vertical equilibrium
            assert abs(-fBV - fAV) < 1e-9 * scale
            assert ours.fairlead_tension[1] - ours.anchor_tension[1] == pytest.approx(
                w * L, rel=1e-6)
            excluded["straight_taut"] += 1
            continue
        if fAV < -1e-9 * scale:
            # (b): MoorPy's line leaves the anchor downwards, into the seabed; ours rests
            # on it (only possible for stretched lines: MoorPy grounds the others)
            assert ours.configuration == "partly_grounded" and L < np.hypot(X, Z)
            assert np.all(ours.profile(100).z >= -1e-12)
            excluded["taut_sags_into_seabed"] += 1
            continue
        configurations[ours.configuration] = configurations.get(ours.configuration, 0) + 1
        assert np.max(np.abs(mine - theirs)) <= 1e-6 * scale, (X, Z, L, w, EA, mu, mine, theirs)
        compared += 1
    assert compared >= 1000, (compared, excluded)
    # every configuration is exercised, with and without friction
    assert set(configurations) == {"partly_grounded", "fully_lifted", "vertical", "taut"}
    assert min(configurations.values()) >= 100
