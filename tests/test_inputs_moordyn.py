"""The MoorDyn reader applies the case files' checks (issue 13 item 2): a line that cannot
reach its ends, a file without a depth, NumSegs = 0, non-numeric or out-of-range fields
are refused with the file's section and line.  The property tests throw truncated files,
files with a section dropped or the sections reordered, non-numeric fields and impossible
geometry at the reader and at ``moorfsi run``: each is refused (exit 1, no traceback,
nothing under --out) or, only where the file still says the same thing, read the same."""

import re
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moorfsi.cli import main
from moorfsi.mooring.moordyn_input import read_moordyn

ROOT = Path(__file__).resolve().parents[1]
OC4 = (ROOT / "cases" / "oc4_moordyn.dat").read_text()

#: malformed files each property test below tries (reported by issue 13)
EXAMPLES = {"truncated": 120, "section dropped": 40, "sections reordered": 40,
            "non-numeric field": 200, "impossible geometry": 60}


def _refused(text: str, *match: str) -> str:
    """``text`` as a file: the reader raises ValueError naming the file, and ``moorfsi run``
    exits 1 without a traceback and without creating its --out folder."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bad.dat"
        path.write_text(text)
        with pytest.raises(ValueError) as info:
            read_moordyn(path)
        message = str(info.value)
        assert str(path) in message
        for part in match:
            assert re.search(part, message), (part, message)
        import contextlib
        import io

        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            status = main(["run", str(path), "--out", str(Path(folder) / "out")])
        assert status == 1
        assert "Traceback" not in err.getvalue() and err.getvalue().startswith("error:")
        assert not (Path(folder) / "out").exists()
        assert sorted(p.name for p in Path(folder).iterdir()) == ["bad.dat"]
        return message


def _model_summary(model):
    return ({k: vars(v) | {"lineno": 0} for k, v in model.line_types.items()},
            {k: (v.attachment, tuple(v.position)) for k, v in model.points.items()},
            {k: (v.line_type, v.attach_a, v.attach_b, v.length, v.n_segments)
             for k, v in model.lines.items()}, model.depth)


ORIGINAL = _model_summary(read_moordyn(ROOT / "cases" / "oc4_moordyn.dat"))


# --- the examples of the issue ------------------------------------------------------
def test_a_line_too_short_for_its_span_is_refused():
    """Line 1 cut to 100 m over its ~818 m span used to report 5.4e9 N."""
    text = OC4.replace("1  chain  1  2  835.5", "1  chain  1  2  100.0", 1)
    _refused(text, r"bad\.dat:\d+: LINES row '1': UnstrLen = 100 m cannot reach",
             "818.155 m apart", "stretched by 20%")


def test_a_file_without_depth_is_refused():
    """No OPTIONS section used to mean a depth of 1e6 m (no seabed)."""
    start = OC4.index("---------------------- OPTIONS")
    end = OC4.index("------------------------- need this line")
    _refused(OC4[:start] + OC4[end:], "OPTIONS: no water depth", "WtrDpth")


def test_messages_name_the_section_not_internal_fields():
    text = OC4.replace("1  chain  1  2  835.5  40", "1  chain  1  2  835.5  0", 1)
    message = _refused(text, r"LINES row '1': NumSegs = 0")
    assert "CableSegment" not in message and "n_elements" not in message


@pytest.mark.parametrize("old, new, match", [
    ("chain     0.13376  116.6    753.6E6", "chain     0.13376  116.6    -753.6E6",
     r"LINE TYPES row 'chain': EA = -7.536e\+08 is outside \(0, 1e\+15\] N"),
    ("200      WtrDpth", "20000      WtrDpth", r"OPTIONS: WtrDpth = 20000 is outside \(0, 11000\] m"),
    ("1025     rho", "1e6     rho", r"OPTIONS: rho = 1e\+06 is outside"),
    ("1  Fixed  -837.600000  0.000000  -200.0", "1  Fixed  -837.600000  0.000000  -300.0",
     r"POINTS row '1': Z = -300 m is below the seabed"),
    ("30.0     TMax", "abc     TMax", r"OPTIONS: TMax = 'abc' is not a number"),
    ("1  chain  1  2  835.5  40", "1  chain  1  2  835.5  40.5", r"LINES: NumSegs = '40.5' is not a whole"),
    ("1  chain  1  2  835.5  40", "1  chain  1  2  nan  40", r"LINES: UnstrLen = 'nan' is not a finite number"),
])
def test_bad_fields_name_section_and_line(old, new, match):
    assert old in OC4
    _refused(OC4.replace(old, new, 1), match)


def test_check_command_reads_moordyn_files(tmp_path, capsys):
    good = tmp_path / "good.dat"
    good.write_text(OC4)
    assert main(["check", str(good)]) == 0
    bad = tmp_path / "bad.dat"
    bad.write_text(OC4.replace("1  chain  1  2  835.5", "1  chain  1  2  100.0", 1))
    assert main(["check", str(bad)]) == 1
    assert "cannot reach" in capsys.readouterr().err


# --- property-based -----------------------------------------------------------------
_CLOSING = OC4.rstrip().rfind("\n") + 1
SECTIONS = re.split(r"(?m)^(?=-{5,}[^\n]*(?:LINE TYPES|POINTS|LINES|OPTIONS))", OC4[:_CLOSING])
HEAD, BODY, TAIL = SECTIONS[0], SECTIONS[1:], OC4[_CLOSING:]   # title, 4 sections, closing line
assert len(BODY) == 4 and TAIL.startswith("---")
settings_ = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                       HealthCheck.data_too_large])


@settings(max_examples=EXAMPLES["truncated"], **settings_)
@given(st.integers(0, len(OC4) - 1))
def test_truncated_files_are_refused_or_read_the_same(cut):
    text = OC4[:cut]
    if cut >= _CLOSING + 3:          # the cut fell inside the closing line, after its '---'
        assert _model_summary(_read(text)) == ORIGINAL
        return
    _refused(text)


@settings(max_examples=EXAMPLES["section dropped"], **settings_)
@given(st.integers(0, 3), st.booleans())
def test_a_missing_section_is_refused(index, keep_header):
    body = list(BODY)
    body[index] = body[index].splitlines(keepends=True)[0] if keep_header else ""
    _refused(HEAD + "".join(body) + TAIL)


@settings(max_examples=EXAMPLES["sections reordered"], **settings_)
@given(st.permutations(range(4)))
def test_reordered_sections_read_the_same(order):
    """The sections are found by their headers: any order says the same thing."""
    model = _read(HEAD + "".join(BODY[k] for k in order) + TAIL)
    assert _model_summary(model) == ORIGINAL


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


DATA_ROWS = [k for k, line in enumerate(OC4.splitlines())
             if line.split() and (line.split()[0] == "chain" or _is_number(line.split()[0]))]
NOT_NUMBERS = st.one_of(st.sampled_from(["abc", "true", "nan", "inf", "-inf", "1e400", "1,5",
                                         "0x10", "--", "(m)", "None"]),
                        st.text(alphabet="abcxyz_,;", min_size=1, max_size=5))


@settings(max_examples=EXAMPLES["non-numeric field"], **settings_)
@given(st.sampled_from(DATA_ROWS), st.integers(0, 20), NOT_NUMBERS)
def test_non_numeric_fields_are_refused(row, column, word):
    lines = OC4.splitlines()
    parts = lines[row].split()
    if "OPTIONS" in _section_of(row):
        k = 0      # an option row: the value, then the name
    else:          # a table row: any number but the row's ID (a label)
        numeric = [k for k, part in enumerate(parts) if k > 0 and _is_number(part)]
        k = numeric[column % len(numeric)]
    parts[k] = word
    lines[row] = "  ".join(parts)
    _refused("\n".join(lines) + "\n", r":\d+: ")


@settings(max_examples=EXAMPLES["impossible geometry"], **settings_)
@given(st.integers(1, 3), st.floats(0.01, 0.8), st.booleans())
def test_impossible_geometry_is_refused(line, factor, below_seabed):
    if below_seabed:
        pattern = rf"(?m)^{2 * line - 1}  Fixed  (\S+)  (\S+)  -200.0"
        text = re.sub(pattern, rf"{2 * line - 1}  Fixed  \1  \2  {-200.0 - 1 - 100 * factor:.3f}", OC4)
        _refused(text, rf"POINTS row '{2 * line - 1}': Z = .* below the seabed")
    else:
        length = 835.5 * factor
        text = OC4.replace(f"{line}  chain  {2 * line - 1}  {2 * line}  835.5",
                           f"{line}  chain  {2 * line - 1}  {2 * line}  {length:.3f}", 1)
        _refused(text, rf"LINES row '{line}': UnstrLen = .* cannot reach")


def _section_of(row):
    header = ""
    for line in OC4.splitlines()[:row]:
        if line.startswith("---"):
            header = line
    return header


def _read(text):
    """read_moordyn of ``text`` written to a temporary file (removed afterwards)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "file.dat"
        path.write_text(text)
        return read_moordyn(path)
