"""Validation case files and the example cases describe the same models (issue 12: a case
file and its validation must not silently disagree)."""

from pathlib import Path

from moorfsi.case import load_case
from moorfsi.validation.registry import ValidationContext

CASES = Path(__file__).resolve().parents[1] / "cases"


def test_the_oc4_validation_model_is_the_example_case():
    validation = load_case(ValidationContext.case_path("oc4_moored_1to50.toml")).model_dump()
    example = load_case(CASES / "moored_decay_oc4.toml").model_dump()
    statics = load_case(CASES / "mooring_statics_oc4.toml").model_dump()
    assert validation["environment"] == example["environment"] == statics["environment"]
    assert validation["environment"]["water_density"] == 998.2
    assert validation["mooring"] == example["mooring"]
    for key in ("mass", "inertia", "centre_of_gravity", "hydrostatics", "pose"):
        assert validation["body"][key] == example["body"][key], key
    assert validation["dynamics"]["seabed_stiffness"] == example["dynamics"]["seabed_stiffness"]
