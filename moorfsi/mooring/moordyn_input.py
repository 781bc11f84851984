"""Read MoorDyn v2 input files into moorfsi cables, solve their statics and dynamics.

Supported sections: ``LINE TYPES`` (v1: ``LINE DICTIONARY``, its column order), ``POINTS`` (or
``CONNECTION PROPERTIES`` / ``NODE PROPERTIES`` of v1), ``LINES`` (v1: ``LINE PROPERTIES``)
and ``OPTIONS`` (or ``SOLVER OPTIONS``).  Recognised options: ``WtrDpth``/``depth``,
``rho``/``WtrDnsty``, ``g``/``gravity``, ``kBot``/``kb``, ``cBot``/``cb``,
``FrictionCoefficient``/``mu_kT`` (transverse), ``mu_kA`` (axial), ``cv`` (creep velocity),
and two moorfsi extensions: ``TMax`` (s; when present ``moorfsi run FILE.dat``
(``moorfsi.runs.moordyn.run_moordyn_file``) runs the dynamics over [0, TMax]) and ``moorfsi_dt`` (s, the implicit step, default 0.05).

Not supported (a clear error or a note says so): rods, bodies, free points (lines must run
between Fixed/Anchor and Vessel/Coupled/Fixed points), nonlinear EA/BA tables, the static
friction ratio ``mc``, current and waves from the input file, and the outputs section.
Conventions follow MoorDyn's: normal drag on d, axial drag on pi d, z up, seabed at -depth.
``BA`` < 0 is a damping ratio zeta of MoorDyn's segment mode, converted with MoorDyn's
segment length l = UnstrLen/NumSegs to BA = zeta l sqrt(EA m) (N s).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from moorfsi.constants import SEAWATER_DENSITY, STANDARD_GRAVITY
from moorfsi.mooring.cable import Cable, CableSegment, LineType, catenary_state
from moorfsi.mooring.seabed import Seabed

FIXED = {"fixed", "anchor"}
MOVING = {"vessel", "coupled", "fairlead"}


@dataclass
class MoorDynLineType:
    name: str
    diameter: float
    mass_per_length: float
    EA: float
    BA: float
    EI: float
    Cd: float
    Ca: float
    CdAx: float
    CaAx: float
    lineno: int = 0


@dataclass
class MoorDynPoint:
    id: str
    attachment: str
    position: np.ndarray
    mass: float = 0.0
    volume: float = 0.0
    lineno: int = 0


@dataclass
class MoorDynLine:
    id: str
    line_type: str
    attach_a: str
    attach_b: str
    length: float
    n_segments: int
    lineno: int = 0


@dataclass
class MoorDynModel:
    path: Path
    line_types: dict = field(default_factory=dict)
    points: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)
    #: the file line of each option, of each section header
    option_lines: dict = field(default_factory=dict)
    sections: dict = field(default_factory=dict)

    def option(self, *names, default=None):
        for name in names:
            for key, value in self.options.items():
                if key.lower() == name.lower():
                    return value
        return default

    @property
    def depth(self) -> float:
        """WtrDpth (m); :func:`read_moordyn` refuses a file without it."""
        value = self.option("WtrDpth", "depth")
        if value is None:
            raise ValueError(f"{self.path}: OPTIONS: no water depth (WtrDpth) given")
        return float(value)

    @property
    def fluid_density(self) -> float:
        return float(self.option("rho", "WtrDnsty", default=SEAWATER_DENSITY))

    @property
    def gravity(self) -> float:
        return float(self.option("g", "gravity", default=STANDARD_GRAVITY))


def is_moordyn_file(path) -> bool:
    """True if ``path`` looks like a MoorDyn input file (a dashed header line naming
    LINE TYPES / LINE DICTIONARY and one naming LINES or LINE PROPERTIES) - for
    ``moorfsi run FILE`` to tell MoorDyn files from TOML case files."""
    try:
        text = Path(path).read_text(errors="replace")
    except OSError:
        return False
    headers = [line.upper() for line in text.splitlines() if line.strip().startswith("---")]
    has_types = any("LINE TYPES" in h or "LINE DICTIONARY" in h for h in headers)
    has_lines = any(("LINES" in h or "LINE PROPERTIES" in h) and "TYPES" not in h for h in headers)
    return has_types and has_lines


def _number(text, what, path, lineno):
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{path}:{lineno}: {what} = {text!r} is not a number "
                         "(nonlinear EA/BA tables are not supported)") from None
    if not math.isfinite(value):
        raise ValueError(f"{path}:{lineno}: {what} = {text!r} is not a finite number")
    return value


def read_moordyn(path) -> MoorDynModel:
    """Parse a MoorDyn v2 (or v1) input file."""
    path = Path(path)
    model = MoorDynModel(path=path)
    section = None
    version1 = False
    header_rows = 0
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ValueError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot read the file: {exc}") from None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("---") or line.startswith("==="):
            upper = line.upper()
            section = None
            for key, names in (("types", ("LINE TYPES", "LINE DICTIONARY")),
                               ("points", ("POINTS", "CONNECTION PROPERTIES", "NODE PROPERTIES", "POINT PROPERTIES")),
                               ("lines", ("LINES", "LINE PROPERTIES")),
                               ("options", ("OPTIONS",)),
                               ("unsupported", ("ROD", "BODIES", "BODY", "OUTPUTS", "FAILURE", "CONTROL"))):
                if any(n in upper for n in names):
                    section = key
                    break
            if section == "lines" and "TYPES" in upper:
                section = "types"
            # v1 layouts: LINE DICTIONARY (no EI, Can Cat Cdn Cdt), LINE PROPERTIES
            # (ID LineType UnstrLen NumSegs NodeAnch NodeFair)
            version1 = "DICTIONARY" in upper or "LINE PROPERTIES" in upper
            header_rows = 0 if section in ("types", "points", "lines") else -1
            if "ROD" in upper or "BOD" in upper:
                section = "unsupported_geometry"
            if section is not None:
                model.sections.setdefault(section, lineno)
            continue
        if section in ("types", "points", "lines") and header_rows < 2:
            # two header rows (names, units) unless the row already starts with data
            first = line.split()[0]
            if header_rows == 0 and not _is_data_row(section, line):
                header_rows += 1
                continue
            if header_rows == 1 and first.startswith("("):
                header_rows = 2
                continue
            header_rows = 2
        parts = line.split()
        try:
            if section == "types" and version1:
                if len(parts) < 9:
                    raise ValueError(f"{path}:{lineno}: LINE DICTIONARY row needs 9 columns "
                                     f"(Name Diam MassDen EA BA/-zeta Can Cat Cdn Cdt), got {len(parts)}")
                d, m, ea, ba, can, cat, cdn, cdt = [_number(p, "LINE DICTIONARY value", path, lineno) for p in parts[1:9]]
                _unique(model.line_types, parts[0], "LINE DICTIONARY", path, lineno)
                model.line_types[parts[0]] = MoorDynLineType(parts[0], d, m, ea, ba, 0.0, cdn, can, cdt, cat, lineno)
            elif section == "types":
                if len(parts) < 10:
                    raise ValueError(f"{path}:{lineno}: LINE TYPES row needs 10 columns "
                                     f"(Name Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx), got {len(parts)}")
                num = [_number(p, name, path, lineno) for p, name in zip(parts[1:10], (
                    "Diam", "Mass/m", "EA", "BA", "EI", "Cd", "Ca", "CdAx", "CaAx"))]
                _unique(model.line_types, parts[0], "LINE TYPES", path, lineno)
                model.line_types[parts[0]] = MoorDynLineType(parts[0], *num, lineno)
            elif section == "points":
                if len(parts) < 5:
                    raise ValueError(f"{path}:{lineno}: POINTS row needs at least ID Attachment X Y Z")
                pos = np.array([_number(p, "X/Y/Z", path, lineno) for p in parts[2:5]])
                for extra in parts[5:]:     # M V CdA CA (v1: M V FX FY FZ CdA CA): numbers
                    _number(extra, "POINTS value", path, lineno)
                mass = _number(parts[5], "M", path, lineno) if len(parts) > 5 else 0.0
                volume = _number(parts[6], "V", path, lineno) if len(parts) > 6 else 0.0
                _unique(model.points, parts[0], "POINTS", path, lineno)
                model.points[parts[0]] = MoorDynPoint(parts[0], parts[1].lower(), pos, mass, volume, lineno)
            elif section == "lines" and version1:
                if len(parts) < 6:
                    raise ValueError(f"{path}:{lineno}: LINE PROPERTIES row needs ID LineType UnstrLen NumSegs "
                                     "NodeAnch NodeFair")
                _unique(model.lines, parts[0], "LINE PROPERTIES", path, lineno)
                model.lines[parts[0]] = MoorDynLine(parts[0], parts[1], parts[4], parts[5],
                                                    _number(parts[2], "UnstrLen", path, lineno),
                                                    _count(parts[3], "NumSegs", path, lineno), lineno)
            elif section == "lines":
                if len(parts) < 6:
                    raise ValueError(f"{path}:{lineno}: LINES row needs ID LineType AttachA AttachB UnstrLen NumSegs")
                _unique(model.lines, parts[0], "LINES", path, lineno)
                model.lines[parts[0]] = MoorDynLine(parts[0], parts[1], parts[2], parts[3],
                                                    _number(parts[4], "UnstrLen", path, lineno),
                                                    _count(parts[5], "NumSegs", path, lineno), lineno)
            elif section == "options":
                if len(parts) >= 2:
                    try:
                        model.options[parts[1]] = float(parts[0])
                    except ValueError:
                        model.options[parts[1]] = parts[0]
                    model.option_lines[parts[1]] = lineno
            elif section == "unsupported_geometry":
                raise ValueError(f"{path}:{lineno}: rods and bodies are not supported by moorfsi's MoorDyn reader")
        except ValueError as exc:     # name the section of the row
            raise _in_section(exc, path, lineno, section, version1) from None
    last = next((line.strip() for line in reversed(text.splitlines()) if line.strip()), "")
    if not (last.startswith("---") or last.upper().startswith("END")):
        raise ValueError(f"{path}: the file ends without its closing line of dashes (MoorDyn's "
                         f"'--- need this line ---' or 'END') after {last[:40]!r}: is it cut short?")
    if not model.line_types:
        raise ValueError(f"{path}: no LINE TYPES found (a section headed '--- LINE TYPES ---' "
                         "with a row per line type)")
    if not model.points:
        raise ValueError(f"{path}: no POINTS found (a section headed '--- POINTS ---' with the "
                         "anchors and fairleads)")
    if not model.lines:
        raise ValueError(f"{path}: no LINES found")
    for lid, line in model.lines.items():
        if line.line_type not in model.line_types:
            raise ValueError(f"{path}:{line.lineno}: LINES row {lid!r}: LineType {line.line_type!r} "
                             f"is not in LINE TYPES ({sorted(model.line_types)})")
        for end in (line.attach_a, line.attach_b):
            if end not in model.points:
                raise ValueError(f"{path}:{line.lineno}: LINES row {lid!r}: attachment {end!r} is "
                                 f"not a point ID ({sorted(model.points)})")
    problems = moordyn_problems(model)
    if problems:
        raise ValueError("\n".join(problems))
    return model


_SECTION_NAMES = {"types": ("LINE TYPES", "LINE DICTIONARY"), "points": ("POINTS", "NODE PROPERTIES"),
                  "lines": ("LINES", "LINE PROPERTIES"), "options": ("OPTIONS", "OPTIONS")}


def _in_section(error, path, lineno, section, version1):
    """``error`` of a row with the section's name after ``path:lineno:``."""
    message = str(error)
    prefix = f"{path}:{lineno}: "
    names = _SECTION_NAMES.get(section)
    if names is None or not message.startswith(prefix):
        return error
    name = names[1] if version1 else names[0]
    rest = message[len(prefix):]
    if rest.startswith(name):
        return error
    return ValueError(f"{prefix}{name}: {rest}")


def _unique(table, key, section, path, lineno):
    if key in table:
        raise ValueError(f"{path}:{lineno}: {section}: ID {key!r} appears twice "
                         f"(first on line {table[key].lineno})")


def _count(text, what, path, lineno):
    value = _number(text, what, path, lineno)
    if not math.isfinite(value) or value != int(value):
        raise ValueError(f"{path}:{lineno}: {what} = {text!r} is not a whole number")
    return int(value)


#: how far a MoorDyn line may stretch to reach its ends: the case files' default max_strain
MAX_STRAIN = 0.2
#: the options read as numbers, with their range (low, high, unit; None: unbounded)
NUMERIC_OPTIONS = {"wtrdpth": (0.0, 11000.0, "m"), "depth": (0.0, 11000.0, "m"),
                   "rho": (500.0, 3000.0, "kg/m^3"), "wtrdnsty": (500.0, 3000.0, "kg/m^3"),
                   "g": (0.1, 100.0, "m/s^2"), "gravity": (0.1, 100.0, "m/s^2"),
                   "kbot": (0.0, 1e15, "Pa/m"), "kb": (0.0, 1e15, "Pa/m"),
                   "cbot": (0.0, 1e15, "Pa s/m"), "cb": (0.0, 1e15, "Pa s/m"),
                   "frictioncoefficient": (0.0, 100.0, ""), "mu_kt": (0.0, 100.0, ""),
                   "mu_ka": (0.0, 100.0, ""), "cv": (0.0, 1e3, "m/s"),
                   "tmax": (0.0, 1e9, "s"), "moorfsi_dt": (0.0, 1e4, "s")}
#: most ANCF elements moorfsi builds from one file (memory, and the band solver's time)
MAX_ELEMENTS = 200_000


def moordyn_problems(model: MoorDynModel) -> list[str]:
    """What makes a parsed MoorDyn file unusable, each naming the file's section and line
    (empty when usable): the same range checks as case files, a line that cannot reach
    its ends even strained by MAX_STRAIN, points below the seabed, a missing depth."""
    path = model.path
    problems = []

    def bad(lineno, section, message):
        problems.append(f"{path}:{lineno}: {section}: {message}")

    def check(value, low, high, unit, lineno, section, what, low_open=True):
        below = value <= low if low_open else value < low
        if not math.isfinite(value) or below or value > high:
            left = "(" if low_open else "["
            bad(lineno, section, f"{what} = {value:.6g} is outside {left}{low:g}, {high:g}]"
                                 f"{' ' + unit if unit else ''}")

    for name, t in model.line_types.items():
        where = f"LINE TYPES row {name!r}"
        check(t.diameter, 0.0, 10.0, "m", t.lineno, where, "Diam")
        check(t.mass_per_length, 0.0, 1e6, "kg/m", t.lineno, where, "Mass/m")
        check(t.EA, 0.0, 1e15, "N", t.lineno, where, "EA")
        check(abs(t.BA), 0.0, 1e15, "N s (or -zeta)", t.lineno, where, "|BA|", low_open=False)
        for what, value in (("EI", t.EI), ("Cd", t.Cd), ("Ca", t.Ca), ("CdAx", t.CdAx),
                            ("CaAx", t.CaAx)):
            check(value, 0.0, 1e15 if what == "EI" else 100.0, "N m^2" if what == "EI" else "",
                  t.lineno, where, what, low_open=False)
    if model.option("WtrDpth", "depth") is None:
        problems.append(f"{path}: OPTIONS: no water depth: add a row '200  WtrDpth' (the depth "
                        "of the seabed, m) to the OPTIONS section; moorfsi does not assume one")
    for key, value in model.options.items():
        spec = NUMERIC_OPTIONS.get(key.lower())
        lineno = model.option_lines.get(key, 0)
        if not isinstance(value, float):      # every MoorDyn option is a number
            bad(lineno, "OPTIONS", f"{key} = {value!r} is not a number")
            continue
        if not math.isfinite(value):
            bad(lineno, "OPTIONS", f"{key} = {value!r} is not a finite number")
            continue
        if spec is None:
            continue
        low, high, unit = spec
        check(value, low, high, unit, lineno, "OPTIONS", key,
              low_open=key.lower() in ("wtrdpth", "depth", "rho", "wtrdnsty", "tmax", "moorfsi_dt"))
    depth = model.option("WtrDpth", "depth")
    depth = depth if isinstance(depth, float) and math.isfinite(depth) else None
    for pid, point in model.points.items():
        where = f"POINTS row {pid!r}"
        if point.attachment not in FIXED | MOVING:
            bad(point.lineno, where, f"Attachment = {point.attachment!r}: only Fixed/Anchor and "
                                     "Vessel/Coupled points are supported (free points are not)")
        for axis, value in zip("XYZ", point.position):
            check(float(value), -1e5, 1e5, "m", point.lineno, where, axis, low_open=False)
        if depth is not None and point.position[2] < -depth - 1e-6 * max(depth, 1.0):
            bad(point.lineno, where, f"Z = {point.position[2]:g} m is below the seabed "
                                     f"(WtrDpth = {depth:g} m)")
    if problems:
        return problems
    total = 0
    for lid, line in model.lines.items():
        where = f"LINES row {lid!r}"
        check(line.length, 0.0, 1e5, "m", line.lineno, where, "UnstrLen")
        if line.n_segments < 1:
            bad(line.lineno, where, f"NumSegs = {line.n_segments}: need at least 1")
        total += max(line.n_segments, 0)
        if problems:
            continue
        a = model.points[line.attach_a].position
        b = model.points[line.attach_b].position
        span = float(np.linalg.norm(np.asarray(b) - np.asarray(a)))
        if span > line.length * (1.0 + MAX_STRAIN):
            bad(line.lineno, where, f"UnstrLen = {line.length:g} m cannot reach from point "
                                    f"{line.attach_a} to point {line.attach_b}, {span:.6g} m apart, "
                                    f"even stretched by {MAX_STRAIN:.0%}")
    if total > MAX_ELEMENTS:
        problems.append(f"{path}: LINES: NumSegs add up to {total} elements; moorfsi builds at "
                        f"most {MAX_ELEMENTS} (about {total * 2.5e-3:.3g} MB of band matrix "
                        "and proportionally slower steps)")
    tmax, dt = model.option("TMax", "tmax"), model.option("moorfsi_dt")
    if isinstance(tmax, float) and isinstance(dt, float) and dt > 0 and tmax / dt > 1e7:
        problems.append(f"{path}:{model.option_lines.get('TMax', 0)}: OPTIONS: TMax / moorfsi_dt = "
                        f"{tmax / dt:.3g} steps; at most 1e7")
    return problems


def _is_data_row(section, line):
    parts = line.split()
    try:
        if section == "types":
            float(parts[1])
        elif section == "points":
            float(parts[2])
        elif section == "lines":
            float(parts[4])
        return True
    except (ValueError, IndexError):
        return False


def line_type_from(model: MoorDynModel, line: MoorDynLine) -> LineType:
    t = model.line_types[line.line_type]
    ba = t.BA
    if ba < 0:
        seg = line.length / line.n_segments
        ba = -ba * seg * math.sqrt(t.EA * t.mass_per_length)
    return LineType(diameter=t.diameter, mass_per_length=t.mass_per_length, EA=t.EA, EI=t.EI, damping=ba,
                    cd_normal=t.Cd, cd_tangential=t.CdAx, ca_normal=t.Ca, ca_tangential=t.CaAx)


def seabed_from(model: MoorDynModel) -> Seabed | None:
    depth = model.depth
    mu_t = float(model.option("mu_kT", "FrictionCoefficient", default=0.0))
    mu_a = float(model.option("mu_kA", default=mu_t))
    return Seabed(depth=depth, stiffness=float(model.option("kBot", "kb", default=3e6)),
                  damping=float(model.option("cBot", "cb", default=3e5)), friction_transverse=mu_t,
                  friction_axial=mu_a, friction_velocity=float(model.option("cv", default=0.01)))


def build_cables(model: MoorDynModel, elements: int | None = None) -> dict:
    """One ``Cable`` per line (node 0 at AttachA), with its ends pinned at the points'
    input positions.  elements: ANCF elements per line (default: MoorDyn's NumSegs)."""
    cables = {}
    seabed = seabed_from(model)
    for lid, line in model.lines.items():
        for end in (line.attach_a, line.attach_b):
            kind = model.points[end].attachment
            if not (kind in FIXED or kind in MOVING):
                raise ValueError(f"{model.path}: line {lid}: point {end} is {kind!r}; only Fixed/Anchor and "
                                 "Vessel/Coupled points are supported (free points are not)")
        n = elements or line.n_segments
        cable = Cable([CableSegment(line_type_from(model, line), line.length, n)], seabed=seabed,
                      fluid_density=model.fluid_density, gravity=model.gravity)
        cable.fix_node(0, model.points[line.attach_a].position)
        cable.fix_node(-1, model.points[line.attach_b].position)
        cables[lid] = cable
    return cables


def line_ends(model: MoorDynModel, line: MoorDynLine):
    """(anchor node, fairlead node) of a line: the fixed end is the anchor."""
    a_kind = model.points[line.attach_a].attachment
    b_kind = model.points[line.attach_b].attachment
    if a_kind in MOVING and b_kind in FIXED:
        return -1, 0
    return 0, -1


def static_lines(model: MoorDynModel, cables: dict):
    """Static equilibrium of every line; returns {id: (q, fairlead_force, anchor_force)}."""
    from moorfsi.mooring.dynamics import solve_static

    out = {}
    for lid, cable in cables.items():
        line = model.lines[lid]
        a = model.points[line.attach_a].position
        b = model.points[line.attach_b].position
        friction = cable.seabed.friction_transverse if cable.seabed is not None else 0.0
        try:
            q0, _ = catenary_state(cable, a, b, seabed_friction=0.0)
        except (ValueError, RuntimeError):
            q0 = cable.straight_state(a, b)
        del friction
        q, _ = solve_static(cable, q0)
        r, _ = cable.assemble(q, np.zeros_like(q), np.zeros_like(q), 0.0, jacobian=False)
        anchor, fairlead = line_ends(model, line)
        out[lid] = (q, cable.end_force(r, fairlead), cable.end_force(r, anchor))
    return out
