"""Linear hydrodynamic coefficients of one rigid body, from Capytaine or WAMIT files.

:class:`HydroCoefficients` holds, for the six rigid-body DOFs about ``reference`` (the
CoG: surge, sway, heave in m, roll, pitch, yaw in rad, global axes), at angular
frequencies ``omegas`` (rad/s):

- ``added_mass`` A(omega) (n, 6, 6) and ``damping`` B(omega) (n, 6, 6) (kg, kg m, kg m^2;
  N s/m, ...): the radiation force is ``-A xdd - B xd`` for harmonic motion;
- ``excitation`` X(omega, beta) (n, n_headings, 6), complex, the force (N, N m) of a
  unit-amplitude incident wave of heading ``headings`` (rad from +x) whose elevation is
  ``eta = Re(e^{i(k (x cos b + y sin b) - omega t)})``: the force is ``Re(a X e^{-i omega t})``
  (the ``moorfsi.waves`` convention ``eta = a cos(k x - omega t + phi)`` gives
  ``Re(a e^{i phi} X e^{-i omega t})``); ``froude_krylov`` and ``diffraction`` its parts;
- ``added_mass_infinite`` A(inf) (6, 6) where the solver gave it (Capytaine, deep water),
  else None (then :func:`moorfsi.hydro.cummins.infinite_frequency_added_mass` estimates it);
- ``kochin_angles`` (n_theta,), ``kochin_diffraction`` (n, n_headings, n_theta) and
  ``kochin_radiation`` (n, 6, n_theta), complex, with ``wavenumbers`` (n,) (1/m): the
  far-field (Kochin) functions of the diffraction and radiation problems about the
  reference's vertical axis, Capytaine's normalisation, on a uniform periodic grid of
  angles; a Capytaine solve gives them (WAMIT files do not), for the mean drift force
  (:mod:`moorfsi.hydro.drift`);
- ``stiffness`` the 6x6 hydrostatic restoring matrix (N/m, N/rad, N m/rad) about the
  reference, including the weight's moment for the mass given, and ``volume`` (m^3).

:func:`capytaine_coefficients` solves the radiation and diffraction problems of a panel
mesh (``moorfsi.hydro.geometry``) and caches the result on disk under a SHA-256 of the
mesh, the frequencies, the headings, the reference point, rho, g, the depth and the
Capytaine version, so a second run (or every job of a sweep) reads it back in
milliseconds.  Capytaine is imported only there (the ``potential`` extra).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
FORMAT = 2          # bump when the cached content changes (2: Kochin functions)
#: angles of the Kochin functions (a uniform periodic grid on [0, 2 pi))
KOCHIN_ANGLES = 128


def missing_extra(package: str) -> ImportError:
    return ImportError(f"hydrodynamics = 'potential' needs {package}: pip install "
                       "'moorfsi[potential]' (or pip install capytaine dask[distributed] "
                       "xarray)")


@dataclass
class HydroCoefficients:
    omegas: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    excitation: np.ndarray
    headings: np.ndarray
    stiffness: np.ndarray
    reference: np.ndarray
    volume: float
    density: float
    gravity: float
    depth: float
    froude_krylov: np.ndarray | None = None
    diffraction: np.ndarray | None = None
    added_mass_infinite: np.ndarray | None = None
    kochin_angles: np.ndarray | None = None
    kochin_diffraction: np.ndarray | None = None
    kochin_radiation: np.ndarray | None = None
    wavenumbers: np.ndarray | None = None
    #: the DOFs' names, six per body (Capytaine's "name__Surge" for several bodies)
    dof_names: list = field(default_factory=lambda: list(DOFS))
    #: the bodies, in the order of their DOFs; ``reference`` is then (n_bodies, 3)
    body_names: list = field(default_factory=lambda: ["body"])
    source: str = ""
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        self.omegas = np.asarray(self.omegas, float)
        order = np.argsort(self.omegas)
        if np.any(np.diff(self.omegas[order]) <= 0) or np.any(self.omegas <= 0):
            raise ValueError("frequencies must be positive and distinct (rad/s)")
        self.omegas = self.omegas[order]
        self.added_mass = np.asarray(self.added_mass, float)[order]
        self.damping = np.asarray(self.damping, float)[order]
        self.excitation = np.asarray(self.excitation, complex)[order]
        for name in ("froude_krylov", "diffraction", "kochin_diffraction", "kochin_radiation"):
            value = getattr(self, name)
            if value is not None:
                setattr(self, name, np.asarray(value, complex)[order])
        if self.wavenumbers is not None:
            self.wavenumbers = np.asarray(self.wavenumbers, float)[order]
        if self.kochin_angles is not None:
            self.kochin_angles = np.asarray(self.kochin_angles, float)
        self.headings = np.atleast_1d(np.asarray(self.headings, float))
        self.stiffness = np.asarray(self.stiffness, float)
        self.reference = np.asarray(self.reference, float)
        n, d = self.omegas.size, 6 * len(self.body_names)
        self.dof_names, self.body_names = list(self.dof_names), list(self.body_names)
        if len(self.dof_names) != d:
            raise ValueError(f"dof_names: {len(self.dof_names)} names for {d} DOFs "
                             f"({len(self.body_names)} bodies)")
        for name, shape in (("added_mass", (n, d, d)), ("damping", (n, d, d)),
                            ("excitation", (n, self.headings.size, d)), ("stiffness", (d, d))):
            if getattr(self, name).shape != shape:
                raise ValueError(f"{name}: shape {getattr(self, name).shape}, expected {shape}")

    @property
    def n_dofs(self) -> int:
        return 6 * len(self.body_names)

    # ---------------------------------------------------------------- interpolation
    def excitation_at(self, omegas, heading: float = 0.0) -> np.ndarray:
        """X (len(omegas), n_dofs) at the given frequencies (rad/s) and heading (rad): linear
        interpolation of the real and imaginary parts in frequency, nearest heading; zero
        outside the solved band, where the caller is told by :meth:`band_warning`."""
        omegas = np.atleast_1d(np.asarray(omegas, float))
        diff = np.angle(np.exp(1j * (self.headings - heading)))
        j = int(np.argmin(np.abs(diff)))
        X = self.excitation[:, j, :]
        out = np.empty((omegas.size, self.n_dofs), complex)
        for i in range(self.n_dofs):
            out[:, i] = (np.interp(omegas, self.omegas, X[:, i].real, left=np.nan, right=0.0)
                         + 1j * np.interp(omegas, self.omegas, X[:, i].imag, left=np.nan, right=0.0))
        # below the band: the long-wave limit is the hydrostatic force, take the lowest
        low = np.isnan(out.real)
        out[low] = np.broadcast_to(X[0], out.shape)[low]
        return out

    def added_mass_at(self, omega: float) -> np.ndarray:
        return _interp_matrix(self.omegas, self.added_mass, omega)

    def damping_at(self, omega: float) -> np.ndarray:
        return _interp_matrix(self.omegas, self.damping, omega)

    # ---------------------------------------------------------------- storage
    def save(self, path: Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {k: getattr(self, k) for k in ("omegas", "added_mass", "damping", "excitation",
                                                "headings", "stiffness", "reference")}
        for k in ("froude_krylov", "diffraction", "added_mass_infinite", "kochin_angles",
                  "kochin_diffraction", "kochin_radiation", "wavenumbers"):
            if getattr(self, k) is not None:
                arrays[k] = getattr(self, k)
        meta = {"volume": self.volume, "density": self.density, "gravity": self.gravity,
                "depth": self.depth, "source": self.source, "info": self.info, "format": FORMAT,
                "dof_names": self.dof_names, "body_names": self.body_names}
        tmp = path.with_name(path.name + f".tmp{os.getpid()}")
        with open(tmp, "wb") as f:
            np.savez(f, meta=json.dumps(meta), **arrays)
        os.replace(tmp, path)       # atomic: parallel sweep jobs may race on one cache

    @classmethod
    def load(cls, path: Path) -> "HydroCoefficients":
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            arrays = {k: data[k] for k in data.files if k != "meta"}
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: cache format {meta.get('format')}, expected {FORMAT}")
        return cls(volume=meta["volume"], density=meta["density"], gravity=meta["gravity"],
                   depth=meta["depth"], source=meta["source"], info=meta.get("info", {}),
                   dof_names=meta.get("dof_names", list(DOFS)),
                   body_names=meta.get("body_names", ["body"]), **arrays)


def _interp_matrix(omegas, values, omega):
    flat = values.reshape(len(omegas), -1)
    d = values.shape[-1]
    return np.array([np.interp(omega, omegas, column) for column in flat.T]).reshape(d, d)


def default_cache_dir() -> Path:
    """``$MOORFSI_HYDRO_CACHE``, else ``~/.cache/moorfsi/hydro``."""
    env = os.environ.get("MOORFSI_HYDRO_CACHE")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "moorfsi" / "hydro"


def cache_key(vertices, faces, omegas, headings, reference, mass, density, gravity, depth,
              solver_version: str) -> str:
    """SHA-256 of everything the coefficients depend on (mesh to 1e-9 m)."""
    digest = hashlib.sha256()
    digest.update(f"moorfsi-hydro-{FORMAT}-{solver_version}".encode())
    digest.update(np.round(np.asarray(vertices, float), 9).tobytes())
    digest.update(np.asarray(faces, np.int64).tobytes())
    for values in (omegas, headings, reference, [mass, density, gravity, depth]):
        digest.update(np.asarray(values, float).round(12).tobytes())
    return digest.hexdigest()


def _read_cache(path: Path, use_cache: bool):
    if use_cache and path.exists():
        try:
            coefficients = HydroCoefficients.load(path)
            coefficients.info["cache"] = f"read {path}"
            return coefficients
        except (OSError, ValueError, KeyError):
            pass        # a damaged cache file: solve again and overwrite it
    return None


def _floating_body(cpt, vertices, faces, reference, mass, omega_max: float, lid: bool, name=None):
    """A Capytaine rigid body about ``reference`` (its CoG), with a lid on the waterplane
    (removes the interior problem's irregular frequencies) if ``lid``."""
    # (a ReflectionSymmetricMesh about y = 0 gave the same numbers, no faster: measured
    # 10.5 s vs 9.0 s for 708 OC4 panels at 3 frequencies, Capytaine 3.0)
    mesh = cpt.Mesh(vertices=np.asarray(vertices, float), faces=np.asarray(faces, int))
    lid_mesh = None
    if lid:
        with np.errstate(invalid="ignore"):
            z_lid = float(mesh.lowest_lid_position(omega_max=omega_max))
        # (NaN when no depth keeps the lid's own irregular frequencies above the band)
        lid_mesh = mesh.generate_lid(z=z_lid if math.isfinite(z_lid) else 0.0)
    kwargs = {} if name is None else {"name": name}
    return cpt.FloatingBody(mesh, lid_mesh=lid_mesh,
                            dofs=cpt.rigid_body_dofs(rotation_center=tuple(reference)),
                            center_of_mass=tuple(reference),
                            mass=None if mass is None else float(mass), **kwargs)


def _bem_solve(cpt, body, dof_names, omegas, headings, density, gravity, depth,
               kochin_reference=None) -> dict:
    """Radiation and diffraction of ``body`` (its DOFs ``dof_names``): A, B (n, d, d) in our
    [influenced, radiating] order, A(inf) (deep water), Froude-Krylov and diffraction
    forces (n, n_headings, d) and, about ``kochin_reference`` (x, y) if given, the Kochin
    functions."""
    import xarray as xr
    from capytaine.io.xarray import assemble_dataset, problems_from_dataset
    from capytaine.post_pro.kochin import compute_kochin

    cpt.set_logging("ERROR")
    finite = math.isfinite(depth)
    frequencies = list(omegas) + ([] if finite else [math.inf])
    problems = xr.Dataset(coords={"omega": frequencies, "wave_direction": list(headings),
                                  "radiating_dof": list(dof_names),
                                  "water_depth": [depth if finite else math.inf],
                                  "rho": [density], "g": [gravity]})
    # solved with their sources kept, for the Kochin functions (the same solve, the
    # indirect method, that fill_dataset does)
    results = cpt.BEMSolver().solve_all(problems_from_dataset(problems, body),
                                        keep_details=kochin_reference is not None,
                                        progress_bar=False)
    dataset = assemble_dataset(results)
    dims = ("omega", "radiating_dof", "influenced_dof")
    ds = dataset.squeeze(drop=True) if not {"water_depth", "rho", "g"}.isdisjoint(dataset.dims) else dataset

    def matrix(name, omega_values):
        da = ds[name].sel(omega=omega_values, radiating_dof=list(dof_names),
                          influenced_dof=list(dof_names))
        # Capytaine's A[radiating, influenced]: the force on ``influenced`` by motion of
        # ``radiating``; our A[i, j] = force on i per acceleration of j
        return np.transpose(da.transpose(*dims).values, (0, 2, 1))

    def vector(name):
        da = ds[name].sel(omega=list(omegas), influenced_dof=list(dof_names))
        return da.transpose("omega", "wave_direction", "influenced_dof").values

    out = {"added_mass": matrix("added_mass", list(omegas)),
           "damping": matrix("radiation_damping", list(omegas)),
           "added_mass_infinite": None if finite else matrix("added_mass", [math.inf])[0],
           "froude_krylov": vector("Froude_Krylov_force"),
           "diffraction": vector("diffraction_force")}
    if kochin_reference is not None:
        angles = np.arange(KOCHIN_ANGLES) * 2 * math.pi / KOCHIN_ANGLES
        index = {w: i for i, w in enumerate(omegas)}
        heading_index = {float(b): i for i, b in enumerate(headings)}
        kochin_diffraction = np.zeros((len(omegas), len(headings), angles.size), complex)
        kochin_radiation = np.zeros((len(omegas), len(dof_names), angles.size), complex)
        wavenumbers = np.zeros(len(omegas))
        for result in results:
            omega = float(result.omega)
            if not math.isfinite(omega) or omega not in index:
                continue
            i = index[omega]
            wavenumbers[i] = result.wavenumber
            kochin = compute_kochin(result, angles, ref_point=tuple(kochin_reference))
            if isinstance(result.problem, cpt.RadiationProblem):
                kochin_radiation[i, list(dof_names).index(result.problem.radiating_dof)] = kochin
            else:
                kochin_diffraction[i, heading_index[float(result.problem.wave_direction)]] = kochin
        out.update(kochin_angles=angles, kochin_diffraction=kochin_diffraction,
                   kochin_radiation=kochin_radiation, wavenumbers=wavenumbers)
    return out


def _keep(coefficients, path: Path, use_cache: bool, log, what: str) -> HydroCoefficients:
    """Write the solve to the cache and say so."""
    if use_cache:
        coefficients.save(path)
    if log is not None:
        log(f"Capytaine: {what}; cached as {path}")
    return coefficients


def _import_capytaine():
    try:
        import capytaine as cpt
        import xarray  # noqa: F401
    except ImportError:
        raise missing_extra("Capytaine") from None
    return cpt


def capytaine_coefficients(vertices, faces, omegas, *, headings=(0.0,), reference=(0.0, 0.0, 0.0),
                           mass: float | None = None, density: float = 1000.0,
                           gravity: float = 9.81, depth: float = math.inf,
                           cache_dir: Path | None = None, use_cache: bool = True,
                           lid: bool = True, log=None) -> HydroCoefficients:
    """Radiation, diffraction and hydrostatics of the wetted mesh ``(vertices, faces)``
    (global axes, normals into the water) about ``reference`` (the CoG), at ``omegas``
    (rad/s), waves of ``headings`` (rad), by Capytaine; read from / written to the cache
    (``cache_dir``, default :func:`default_cache_dir`).  ``mass`` (kg, default the
    displaced mass) enters the roll/pitch stiffness through the weight's moment."""
    cpt = _import_capytaine()
    omegas = np.asarray(omegas, float)
    headings = np.atleast_1d(np.asarray(headings, float))
    reference = np.asarray(reference, float)
    finite = math.isfinite(depth)
    key = cache_key(vertices, faces, omegas, headings, reference,
                    -1.0 if mass is None else mass, density, gravity,
                    depth if finite else -1.0, f"{cpt.__version__}-lid{int(lid)}")
    path = Path(cache_dir or default_cache_dir()) / f"{key}.npz"
    cached = _read_cache(path, use_cache)
    if cached is not None:
        return cached
    start = time.perf_counter()
    body = _floating_body(cpt, vertices, faces, reference, mass, float(np.max(omegas)), lid)
    arrays = _bem_solve(cpt, body, DOFS, omegas, headings, density, gravity, depth,
                        kochin_reference=reference[:2])
    if mass is None:
        mass = density * body.mesh.volume
    body.mass = float(mass)
    stiffness = np.asarray(body.compute_hydrostatic_stiffness(rho=density, g=gravity).values,
                           float)
    wall = time.perf_counter() - start
    coefficients = HydroCoefficients(
        omegas=omegas, excitation=arrays["froude_krylov"] + arrays["diffraction"],
        headings=headings, stiffness=stiffness, reference=reference,
        volume=float(body.mesh.volume), density=density, gravity=gravity,
        depth=depth if finite else math.inf,
        source=f"capytaine {cpt.__version__}, {len(faces)} panels",
        info={"panels": int(len(faces)), "solve_wall_s": round(wall, 3), "cache": f"wrote {path}"},
        **arrays)
    return _keep(coefficients, path, use_cache, log,
                 f"{len(faces)} panels, {len(omegas) + (0 if finite else 1)} frequencies x "
                 f"{len(headings)} headings in {wall:.1f} s")


def capytaine_multibody_coefficients(parts, omegas, *, headings=(0.0,), density: float = 1000.0,
                                     gravity: float = 9.81, depth: float = math.inf,
                                     cache_dir: Path | None = None, use_cache: bool = True,
                                     lid: bool = True, log=None) -> HydroCoefficients:
    """The coefficients of several bodies solved together, so that each one's motion
    radiates onto the others and each diffracts the waves onto the others: ``parts`` is a
    list of ``(name, vertices, faces, reference, mass)`` (each wetted mesh in global axes,
    about its own CoG ``reference``).  The DOFs are the six of each part in turn
    (``dof_names`` "name__Surge", ...); A, B are 6N x 6N with the mutual blocks, X is 6N
    per heading, the stiffness is block-diagonal (each body's own hydrostatics); no Kochin
    functions (the far field's mean drift is the whole group's, not each body's)."""
    cpt = _import_capytaine()
    omegas = np.asarray(omegas, float)
    headings = np.atleast_1d(np.asarray(headings, float))
    finite = math.isfinite(depth)
    names = [part[0] for part in parts]
    if len(set(names)) != len(names) or len(names) < 2:
        raise ValueError(f"multibody coefficients need two or more distinct bodies, got {names}")
    digest = hashlib.sha256("|".join(names).encode())
    for name, vertices, faces, reference, mass in parts:
        digest.update(cache_key(vertices, faces, omegas, headings, reference,
                                -1.0 if mass is None else mass, density, gravity,
                                depth if finite else -1.0, f"{cpt.__version__}-lid{int(lid)}").encode())
    path = Path(cache_dir or default_cache_dir()) / f"multi-{digest.hexdigest()}.npz"
    cached = _read_cache(path, use_cache)
    if cached is not None:
        return cached
    start = time.perf_counter()
    bodies, stiffness, volume, panels = [], np.zeros((6 * len(parts), 6 * len(parts))), 0.0, 0
    for k, (name, vertices, faces, reference, mass) in enumerate(parts):
        body = _floating_body(cpt, vertices, faces, reference, mass, float(np.max(omegas)), lid,
                              name=name)
        body.mass = float(density * body.mesh.volume if mass is None else mass)
        stiffness[6 * k:6 * k + 6, 6 * k:6 * k + 6] = np.asarray(
            body.compute_hydrostatic_stiffness(rho=density, g=gravity).values, float)
        volume += float(body.mesh.volume)
        panels += len(faces)
        bodies.append(body)
    group = cpt.FloatingBody.join_bodies(*bodies)
    dof_names = [f"{name}__{dof}" for name in names for dof in DOFS]
    arrays = _bem_solve(cpt, group, dof_names, omegas, headings, density, gravity, depth)
    wall = time.perf_counter() - start
    coefficients = HydroCoefficients(
        omegas=omegas, excitation=arrays["froude_krylov"] + arrays["diffraction"],
        headings=headings, stiffness=stiffness,
        reference=np.array([part[3] for part in parts], float), volume=volume,
        density=density, gravity=gravity, depth=depth if finite else math.inf,
        dof_names=dof_names, body_names=names,
        source=f"capytaine {cpt.__version__}, {len(parts)} bodies, {panels} panels",
        info={"panels": panels, "solve_wall_s": round(wall, 3), "cache": f"wrote {path}"},
        **arrays)
    return _keep(coefficients, path, use_cache, log,
                 f"{len(parts)} bodies, {panels} panels, {len(omegas)} frequencies x "
                 f"{len(headings)} headings in {wall:.1f} s")
