"""The README's fluid tour gives a run time beside each command and a short variant of
each case that finishes in minutes (issue 13 item 7)."""

import re
from pathlib import Path

import pytest

from moorfsi.build.estimate import fluid_estimate
from moorfsi.case import load_case

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
FLUID_LINES = [line for line in README.splitlines()
               if re.search(r"moorfsi (run|validate) .*(fluid_|still-water)", line)]
#: seconds per element and step of an interpreted-form fluid run on one core of a loaded
#: 2-core machine (sloshing, 5,756 triangles, 0.80 s per step)
SECONDS_PER_ELEMENT_STEP = 1.4e-4


def test_the_fluid_tour_has_commands():
    assert len(FLUID_LINES) >= 5


@pytest.mark.parametrize("line", FLUID_LINES)
def test_each_fluid_command_says_how_long_it_takes(line):
    assert re.search(r"#.*\d+(-\d+)? (min|h|s)\b", line), line


def test_each_fluid_case_has_a_short_variant_in_the_tour():
    for full in ("fluid_sloshing", "fluid_wave_tank"):
        assert any(f"cases/{full}.toml" in line for line in FLUID_LINES)
        assert any(f"cases/{full}_short.toml" in line for line in FLUID_LINES), full


@pytest.mark.parametrize("name", ["fluid_sloshing_short", "fluid_wave_tank_short"])
def test_the_short_variants_finish_in_minutes(name):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    steps = case.fluid.duration / case.fluid.dt_max
    seconds = steps * fluid_estimate(case.fluid).elements * SECONDS_PER_ELEMENT_STEP
    assert seconds < 12 * 60, seconds
    full = load_case(ROOT / "cases" / f"{name.removesuffix('_short')}.toml")
    assert (full.fluid.duration / full.fluid.dt_max * fluid_estimate(full.fluid).elements
            > 3 * steps * fluid_estimate(case.fluid).elements)
