"""Three light bodies close together in the coupled Navier-Stokes run (issue 15 item 10):
the coupled 6N x 6N stabilisation against per-body blocks (moorfsi.validation.added_mass_cluster).

References: linear algebra on the PDE's own matrix (the lagged radius) and the multipole
potential-flow matrix (an independent solver); the per-body run's zigzag beside the
coupled run's."""

import numpy as np
import pytest

from moorfsi.bodies.stabilisation import lagged_radius, per_body_blocks
from moorfsi.validation.added_mass import multipole_added_mass
from moorfsi.validation.added_mass_cluster import RADIUS, WATER, _run, triangle_centres


@pytest.fixture(scope="module")
def runs():
    return {mode: _run(3, mode, 16, quick=True) for mode in ("per-body", "coupled")}


def test_the_pde_and_the_multipole_series_agree_the_triangle_is_unstable_per_body(runs):
    """Lagged radius of per-body blocks for the triangle: > 1 from the PDE's matrix in the
    tank and from the multipole matrix in unbounded fluid, within 2 % of each other."""
    run = runs["coupled"]
    pde = lagged_radius(run["mass"] * np.eye(6), run["added"], per_body_blocks(run["added"], 2))
    potential = multipole_added_mass(RADIUS, triangle_centres(3), density=WATER)
    multipole = lagged_radius(run["mass"] * np.eye(6), potential, per_body_blocks(potential, 2))
    assert pde > 1.1 and multipole > 1.1
    assert pde == pytest.approx(multipole, rel=0.02)
    # the numbers README.md quotes: 1.17 (PDE, quick mesh 1.1725) and 1.19 (multipole 1.1905)
    assert pde == pytest.approx(1.17, abs=0.006) and multipole == pytest.approx(1.19, abs=0.002)


def test_the_coupled_matrix_removes_the_zigzag_of_per_body_blocks(runs):
    """After 16 steps the per-body triangle still zigzags (> 0.1 m/s^2); with the coupled
    matrix the zigzag is below 1 % of it, and neither run failed."""
    per_body, coupled = (runs[mode]["rows"][-1]["acceleration_zigzag_m_s2"] for mode in ("per-body", "coupled"))
    assert runs["per-body"]["failure"] is None and runs["coupled"]["failure"] is None
    assert per_body > 0.1
    assert coupled < 0.01 * per_body


@pytest.mark.slow
def test_added_mass_cluster_validation_quick(tmp_path):
    from moorfsi.validation.registry import run_validation

    result = run_validation("added-mass-cluster", tmp_path, quick=True)
    metrics = result["metrics"]
    assert metrics["stable_coupled"]["met"] and metrics["stable_pair_per_body"]["met"]
    assert metrics["zigzag_final_coupled_m_s2"]["met"]
    assert metrics["lagged_radius_per_body_multipole"]["met"] and metrics["lagged_radius_pair_multipole"]["met"]


def test_the_effective_reaction_fraction_inverts_the_lagged_radius():
    """Identity check: the gamma whose lagged radius is the radius at gamma = 0.9 is 0.9
    (to the 0.001 grid and the 0.01 radius tolerance)."""
    from moorfsi.validation.added_mass_cluster import DENSITY_RATIO, effective_reaction_fraction

    added = multipole_added_mass(RADIUS, triangle_centres(3), density=WATER)
    mass = DENSITY_RATIO * WATER * np.pi * RADIUS ** 2 * np.eye(6)
    estimate = per_body_blocks(added, 2)
    growth = lagged_radius(mass, 0.9 * added, estimate)
    assert effective_reaction_fraction(mass, added, estimate, growth) == pytest.approx(0.9, abs=0.01)

