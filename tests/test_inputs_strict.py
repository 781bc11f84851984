"""Strict case files (issue 13 item 1): a bool, a string, a list, NaN or a huge magnitude
where a number belongs is an error naming the key; physical values outside their range
are errors stating the range.  The property tests throw type-confused values at every
numeric key of every example case; none is accepted or ends in anything but CaseError.
"""

import math
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moorfsi.case import CaseError, load_case_text
from moorfsi.case.loader import load_case_data
from moorfsi.cli import default_case_path, main

ROOT = Path(__file__).resolve().parents[1]
CASES = sorted(p for p in (ROOT / "cases").glob("*.toml"))
BASE = default_case_path().read_text()

#: number of type-confused case values the property test below tries (reported by issue 13)
CASE_EXAMPLES = 400


def test_bool_for_a_number_is_refused_naming_the_key():
    """``mass = true`` used to run with a 1 kg platform."""
    text = BASE.replace("mass = 110.729", "mass = true", 1)
    with pytest.raises(CaseError, match=r"body\.mass = True: must be a number.*not a bool"):
        load_case_text(text)


def test_string_for_a_number_is_refused_naming_the_key():
    text = BASE.replace("EA = 6029.0", 'EA = "6029.0"', 1)
    with pytest.raises(CaseError, match=r"mooring\.line_types\.0\.EA = '6029\.0': must be a "
                                        r"number.*not a string"):
        load_case_text(text)


def test_integers_still_count_as_numbers():
    case = load_case_text(BASE.replace("depth = 4.0", "depth = 4", 1))
    assert case.environment.depth == 4.0


@pytest.mark.parametrize("old, new, key, rng", [
    ("depth = 4.0", "depth = 20000.0", "environment.depth", "(0, 11000] m"),
    ("water_density = 998.2", "water_density = 1e6", "environment.water_density",
     "[500, 3000] kg/m^3"),
    ("gravity = 9.81", "gravity = 1000.0", "environment.gravity", "[0.1, 100] m/s^2"),
    ("mass = 110.729", "mass = 1e13", "body.mass", "(0, 1e+10] kg"),
    ("EA = 6029.0", "EA = 1e300", "mooring.line_types.0.EA", "(0, 1e+15]"),
])
def test_values_outside_a_physical_range_state_the_range(old, new, key, rng):
    assert old in BASE
    with pytest.raises(CaseError) as info:
        load_case_text(BASE.replace(old, new, 1))
    message = str(info.value)
    assert key in message and rng in message, message


def test_counts_and_flags_are_strict():
    with pytest.raises(CaseError, match="profile_points = 5.0: must be an integer"):
        load_case_text(BASE.replace("[statics]", "[statics]\nprofile_points = 5.0", 1))
    with pytest.raises(CaseError, match="solve_equilibrium = 'yes': must be true or false"):
        load_case_text(BASE.replace("solve_equilibrium = true", 'solve_equilibrium = "yes"', 1))


def test_cli_refuses_a_bool_mass_without_traceback_or_output(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(BASE.replace("mass = 110.729", "mass = true", 1))
    out = tmp_path / "out"
    assert main(["run", str(bad), "--out", str(out)]) == 2
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "body.mass" in err and "Traceback" not in err
    assert not out.exists()


# --- property-based -------------------------------------------------------------------
def _numeric_paths(node, prefix=()):
    """Every path to a number (not a bool) in parsed TOML data."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _numeric_paths(value, prefix + (key,))
    elif isinstance(node, list):
        for k, value in enumerate(node):
            yield from _numeric_paths(value, prefix + (k,))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield prefix


DATA = {path.name: tomllib.loads(path.read_text()) for path in CASES}
TARGETS = [(name, p) for name, data in DATA.items() for p in _numeric_paths(data)]

confused = st.one_of(
    st.booleans(),
    st.text(max_size=8),
    st.floats(allow_nan=True).map(str),                      # "1.5", "nan": numbers as text
    st.lists(st.floats(-10, 10), min_size=0, max_size=3),
    st.dictionaries(st.sampled_from(["a", "value"]), st.integers(), max_size=2),
    st.just(math.nan), st.just(math.inf), st.just(-math.inf),
    st.sampled_from([1e300, -1e300, 1e20, -1e20, 10**30, -(10**30)]),
)


def _set(data, path, value):
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value


def test_every_example_case_has_numeric_keys_to_confuse():
    assert len(CASES) >= 8 and len(TARGETS) > 100


@settings(max_examples=CASE_EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.sampled_from(TARGETS), confused)
def test_type_confused_numbers_are_refused_naming_the_key(target, value):
    import copy

    name, path = target
    data = copy.deepcopy(DATA[name])
    _set(data, path, value)
    with pytest.raises(CaseError) as info:
        load_case_data(data, name)
    key = ".".join(str(part) for part in path)
    assert key in str(info.value), (key, str(info.value))


CLI_EXAMPLES = 80


@settings(max_examples=CLI_EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.sampled_from(TARGETS), confused)
def test_type_confused_case_files_are_refused_by_run_without_traces(target, value):
    """Through ``moorfsi run`` and ``moorfsi check``: exit 2, no traceback, no --out."""
    import contextlib
    import copy
    import io
    import tempfile

    name, path = target
    data = copy.deepcopy(DATA[name])
    _set(data, path, value)
    text = _toml(data)
    if text is None:          # a value TOML cannot write (NaN inside a table is fine; None is not)
        return
    with tempfile.TemporaryDirectory() as folder:
        case = Path(folder) / "case.toml"
        case.write_text(text)
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            assert main(["run", str(case), "--out", str(Path(folder) / "out")]) == 2
            assert main(["check", str(case)]) == 2
        assert "Traceback" not in err.getvalue()
        assert ".".join(str(p) for p in path) in err.getvalue()
        assert sorted(p.name for p in Path(folder).iterdir()) == ["case.toml"]


def _toml(data) -> str | None:
    """A minimal TOML writer for parsed case data (tables, arrays of tables, scalars)."""
    import json

    def scalar(value):
        if isinstance(value, bool):
            return "true" if value else "false"
        if isinstance(value, int):
            return str(value)
        if isinstance(value, float):
            if math.isnan(value):
                return "nan"
            if math.isinf(value):
                return "inf" if value > 0 else "-inf"
            return repr(value)
        if isinstance(value, str):
            return json.dumps(value, ensure_ascii=False)
        if isinstance(value, list):
            return "[" + ", ".join(scalar(v) for v in value) + "]"
        if isinstance(value, dict):
            return "{" + ", ".join(f"{json.dumps(k)} = {scalar(v)}" for k, v in value.items()) + "}"
        raise TypeError(value)

    lines = []

    def table(node, prefix):
        for key, value in node.items():
            if not isinstance(value, dict) and not (isinstance(value, list) and value
                                                    and all(isinstance(v, dict) for v in value)):
                lines.append(f"{json.dumps(key)} = {scalar(value)}")
        for key, value in node.items():
            name = f"{prefix}.{json.dumps(key)}" if prefix else json.dumps(key)
            if isinstance(value, dict):
                lines.append(f"[{name}]")
                table(value, name)
            elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
                for item in value:
                    lines.append(f"[[{name}]]")
                    table(item, name)

    try:
        table(data, "")
    except TypeError:
        return None
    text = "\n".join(lines) + "\n"
    try:
        tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return None
    return text
