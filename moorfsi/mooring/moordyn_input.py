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


@dataclass
class MoorDynPoint:
    id: str
    attachment: str
    position: np.ndarray
    mass: float = 0.0
    volume: float = 0.0


@dataclass
class MoorDynLine:
    id: str
    line_type: str
    attach_a: str
    attach_b: str
    length: float
    n_segments: int


@dataclass
class MoorDynModel:
    path: Path
    line_types: dict = field(default_factory=dict)
    points: dict = field(default_factory=dict)
    lines: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)

    def option(self, *names, default=None):
        for name in names:
            for key, value in self.options.items():
                if key.lower() == name.lower():
                    return value
        return default

    @property
    def depth(self) -> float:
        return float(self.option("WtrDpth", "depth", default=1e6))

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
        return float(text)
    except ValueError:
        raise ValueError(f"{path}:{lineno}: {what} = {text!r} is not a number "
                         "(nonlinear EA/BA tables are not supported)") from None


def read_moordyn(path) -> MoorDynModel:
    """Parse a MoorDyn v2 (or v1) input file."""
    path = Path(path)
    model = MoorDynModel(path=path)
    section = None
    version1 = False
    header_rows = 0
    for lineno, raw in enumerate(path.read_text().splitlines(), start=1):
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
        if section == "types" and version1:
            if len(parts) < 9:
                raise ValueError(f"{path}:{lineno}: LINE DICTIONARY row needs 9 columns "
                                 f"(Name Diam MassDen EA BA/-zeta Can Cat Cdn Cdt), got {len(parts)}")
            d, m, ea, ba, can, cat, cdn, cdt = [_number(p, "LINE DICTIONARY value", path, lineno) for p in parts[1:9]]
            model.line_types[parts[0]] = MoorDynLineType(parts[0], d, m, ea, ba, 0.0, cdn, can, cdt, cat)
        elif section == "types":
            if len(parts) < 10:
                raise ValueError(f"{path}:{lineno}: LINE TYPES row needs 10 columns "
                                 f"(Name Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx), got {len(parts)}")
            num = [_number(p, name, path, lineno) for p, name in zip(parts[1:10], (
                "Diam", "Mass/m", "EA", "BA", "EI", "Cd", "Ca", "CdAx", "CaAx"))]
            model.line_types[parts[0]] = MoorDynLineType(parts[0], *num)
        elif section == "points":
            if len(parts) < 5:
                raise ValueError(f"{path}:{lineno}: POINTS row needs at least ID Attachment X Y Z")
            pos = np.array([_number(p, "X/Y/Z", path, lineno) for p in parts[2:5]])
            mass = _number(parts[5], "M", path, lineno) if len(parts) > 5 else 0.0
            volume = _number(parts[6], "V", path, lineno) if len(parts) > 6 else 0.0
            model.points[parts[0]] = MoorDynPoint(parts[0], parts[1].lower(), pos, mass, volume)
        elif section == "lines" and version1:
            if len(parts) < 6:
                raise ValueError(f"{path}:{lineno}: LINE PROPERTIES row needs ID LineType UnstrLen NumSegs "
                                 "NodeAnch NodeFair")
            model.lines[parts[0]] = MoorDynLine(parts[0], parts[1], parts[4], parts[5],
                                                _number(parts[2], "UnstrLen", path, lineno),
                                                int(_number(parts[3], "NumSegs", path, lineno)))
        elif section == "lines":
            if len(parts) < 6:
                raise ValueError(f"{path}:{lineno}: LINES row needs ID LineType AttachA AttachB UnstrLen NumSegs")
            model.lines[parts[0]] = MoorDynLine(parts[0], parts[1], parts[2], parts[3],
                                                _number(parts[4], "UnstrLen", path, lineno),
                                                int(_number(parts[5], "NumSegs", path, lineno)))
        elif section == "options":
            if len(parts) >= 2:
                try:
                    model.options[parts[1]] = float(parts[0])
                except ValueError:
                    model.options[parts[1]] = parts[0]
        elif section == "unsupported_geometry":
            raise ValueError(f"{path}:{lineno}: rods and bodies are not supported by moorfsi's MoorDyn reader")
    for lid, line in model.lines.items():
        if line.line_type not in model.line_types:
            raise ValueError(f"{path}: line {lid}: LineType {line.line_type!r} is not in LINE TYPES "
                             f"({sorted(model.line_types)})")
        for end in (line.attach_a, line.attach_b):
            if end not in model.points:
                raise ValueError(f"{path}: line {lid}: attachment {end!r} is not a point ID ({sorted(model.points)})")
    if not model.lines:
        raise ValueError(f"{path}: no LINES found")
    return model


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
    if depth >= 1e5:
        return None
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
