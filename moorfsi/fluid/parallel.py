"""MPI helpers for the two-phase solver: communicator, distributed mesh, solver choice,
global reductions, gathers and point evaluation.

Serial is the default and needs nothing: without an MPI launcher (or with one process)
every helper returns what the serial code computed before (same call, same numbers) and
mpi4py is never imported.  Under ``mpirun -n N`` (N > 1) the optional dependency mpi4py
is imported; the PyPI ngsolve/netgen wheels then distribute meshes over
``MPI.COMM_WORLD``.  NGSolve's distributed meshes keep rank 0 free of elements: rank 0
meshes, sends the pieces to ranks 1..N-1 and afterwards holds no degrees of freedom (it
still takes part in every collective call, and it is the master of ``masterinverse``).

Rules the callers follow: every helper that takes a mesh is collective on a distributed
mesh (all ranks call it, in the same order); files and console output only where
``is_root()``.
"""

from __future__ import annotations

import contextlib
import os
import sys
import traceback
import weakref
from typing import Callable

import numpy as np
import ngsolve

# environment variables in which MPI launchers give the number of processes
# (Open MPI; MPICH / Intel MPI (Hydra); MVAPICH)
LAUNCHER_SIZE_VARIABLES = ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE")

_WORLD: list = []   # cached communicator (None in serial), filled by world()


def launched_size() -> int:
    """Number of processes an MPI launcher started this one with (1 without a launcher)."""
    for name in LAUNCHER_SIZE_VARIABLES:
        value = os.environ.get(name, "")
        if value.isdigit():
            return int(value)
    return 1


def world():
    """mpi4py's ``MPI.COMM_WORLD`` when running on more than one process, else None.

    mpi4py is imported only when a launcher started several processes (or when the
    caller imported it already).  Raises RuntimeError when ``mpirun -n N`` (N > 1) is
    used without mpi4py: each process would otherwise run the whole serial case and
    write the same files.
    """
    if _WORLD:
        return _WORLD[0]
    size = launched_size()
    comm = None
    if size > 1 or "mpi4py.MPI" in sys.modules:
        try:
            from mpi4py import MPI
        except ImportError as error:
            raise RuntimeError(
                f"moorfsi was started by an MPI launcher with {size} processes "
                f"({', '.join(n for n in LAUNCHER_SIZE_VARIABLES if n in os.environ)} set) but "
                "mpi4py is not installed: install it (pip install mpi4py, or "
                "pip install 'moorfsi[mpi]') or run without mpirun (threads)") from error
        if MPI.COMM_WORLD.size > 1:
            comm = MPI.COMM_WORLD
    _WORLD.append(comm)
    return comm


def is_root() -> bool:
    """True on the process that writes files and prints (rank 0, or the only one)."""
    comm = world()
    return comm is None or comm.rank == 0


def is_distributed(mesh: ngsolve.Mesh) -> bool:
    """True when ``mesh`` is a piece of a mesh distributed over several processes."""
    return mesh.comm.size > 1


def distributed_mesh(generate: Callable[[], object]) -> ngsolve.Mesh:
    """``ngsolve.Mesh(generate())`` in serial; in parallel rank 0 calls ``generate()``
    (a netgen mesh) and distributes it, the other ranks receive their pieces."""
    comm = world()
    if comm is None:
        return ngsolve.Mesh(generate())
    import netgen.meshing

    if comm.rank == 0:
        try:
            ngmesh = generate()
        except Exception as error:   # the other ranks wait in Receive: stop them all
            print(f"error: meshing failed on rank 0: {error}", file=sys.stderr, flush=True)
            comm.Abort(1)
        ngmesh = ngmesh.Distribute(comm)
    else:
        ngmesh = netgen.meshing.Mesh.Receive(comm)
    return ngsolve.Mesh(ngmesh)


@contextlib.contextmanager
def abort_on_error():
    """Under MPI, an exception on one process stops all of them (``MPI.Abort``) instead of
    leaving the others waiting in the next collective call; the traceback is printed
    first, with the rank.  Serial: nothing (the exception propagates as usual)."""
    try:
        yield
    except BaseException:
        comm = world()
        if comm is None:
            raise
        print(f"error on MPI rank {comm.rank} of {comm.size}; stopping all processes:",
              file=sys.stderr, flush=True)
        traceback.print_exc()
        sys.stderr.flush()
        comm.Abort(1)
        raise   # not reached: Abort ends the process


# --- linear solvers ---------------------------------------------------------------------
# the solver used in parallel where the serial code factorises (see inverse()):
# "iterative" (Krylov with the parallel Jacobi preconditioner) or "masterinverse"
PARALLEL_SOLVERS = ("iterative", "masterinverse")
PARALLEL_SOLVER = os.environ.get("MOORFSI_MPI_SOLVER", "iterative")
ITERATIVE_TOLERANCE = 1e-12
SYMMETRIC_POSITIVE_DEFINITE_SOLVERS = ("sparsecholesky", "pardisospd")

_JACOBI = weakref.WeakKeyDictionary()


def jacobi(form: ngsolve.BilinearForm, space: ngsolve.FESpace, freedofs: ngsolve.BitArray | None = None):
    """Jacobi preconditioner of an assembled form on the free dofs of ``space`` (or on
    ``freedofs``, a BitArray of the space's dofs, when given).

    Serial: ``form.mat.CreateSmoother(freedofs)`` (as before).  Parallel
    (ParallelMatrix has no CreateSmoother): NGSolve's "local" preconditioner, whose
    diagonal is the cumulated (global) one; created once per form, it is registered with
    the form and updated by every later ``form.Assemble()``; with ``freedofs`` it acts on
    the input with its other entries zeroed (the "local" one inverts the space's free
    dofs and is diagonal, so this is Jacobi on ``freedofs``), by _MaskedInput: NGSolve's
    own product with a ``Projector`` loses the parallel status of the vector in between
    (measured: CG converged to a wrong solution, 16 % off; the other order segfaults).
    """
    if not is_distributed(space.mesh):
        return form.mat.CreateSmoother(space.FreeDofs() if freedofs is None else freedofs)
    if form not in _JACOBI:
        preconditioner = ngsolve.Preconditioner(form, "local")
        preconditioner.Update()
        _JACOBI[form] = preconditioner
    if freedofs is None:
        return _JACOBI[form].mat
    return _MaskedInput(_JACOBI[form].mat, freedofs, form.mat.CreateColVector())


class _MaskedInput(ngsolve.BaseMatrix):
    """y = operator * x with the entries of x outside ``freedofs`` taken as zero, for
    parallel vectors (the zeroed copy keeps x's parallel status)."""

    def __init__(self, operator, freedofs: ngsolve.BitArray, template):
        super().__init__()
        self.operator = operator
        self.fixed = ~np.array(freedofs, dtype=bool)
        self.masked = template

    def IsComplex(self):   # noqa: N802 (NGSolve's names)
        return False

    def Height(self):   # noqa: N802
        return self.masked.size

    def Width(self):   # noqa: N802
        return self.masked.size

    def CreateColVector(self):   # noqa: N802
        return self.masked.CreateVector()

    def CreateRowVector(self):   # noqa: N802
        return self.masked.CreateVector()

    def Mult(self, x, y):   # noqa: N802
        self.masked.data = x
        self.masked.SetParallelStatus(x.GetParallelStatus())
        self.masked.FV().NumPy()[self.fixed] = 0.0
        y.data = self.operator * self.masked


def inverse(form: ngsolve.BilinearForm, space: ngsolve.FESpace, serial: str, parallel: str | None = None):
    """Solver operator for an assembled form on the free dofs of ``space``.

    Serial: ``form.mat.Inverse(freedofs, inverse=serial)`` (as before); a Cholesky-type
    ``serial`` marks the matrix symmetric positive definite.  Parallel, by
    ``PARALLEL_SOLVER`` (environment variable MOORFSI_MPI_SOLVER):
    "iterative" (default): Jacobi-preconditioned CG (symmetric) or GMRes (the others),
    relative tolerance ITERATIVE_TOLERANCE.  Measured on the 8k-dof sloshing pressure:
    ~440 CG iterations (density ratio 830; the count grows like 1/h), ~21 GMRes
    iterations for the mass-dominated level set;
    "masterinverse": the matrix gathered to rank 0 and factorised there (exact, but the
    gathering alone costs more than the serial factorisation and nothing is parallel).
    ``parallel`` overrides that choice for this operator: "masterinverse" for a matrix
    factorised once and applied at every step (the total-ALE mesh motion, whose Jacobi-CG
    took some 1,800 iterations a step on a graded 2D mesh).
    """
    if not is_distributed(space.mesh):
        return form.mat.Inverse(space.FreeDofs(), inverse=serial)
    choice = PARALLEL_SOLVER if parallel is None else parallel
    if choice not in PARALLEL_SOLVERS:
        raise ValueError(f"MOORFSI_MPI_SOLVER must be one of {PARALLEL_SOLVERS}, got {choice!r}")
    # the serial choice says what the matrix is (ParallelMatrix.is_symmetric does not)
    symmetric = serial in SYMMETRIC_POSITIVE_DEFINITE_SOLVERS
    if choice == "masterinverse":
        return form.mat.Inverse(space.FreeDofs(), inverse="masterinverse")
    preconditioner = jacobi(form, space)
    if symmetric:
        return ngsolve.CGSolver(form.mat, preconditioner, tol=ITERATIVE_TOLERANCE, maxiter=10000)
    from ngsolve.krylovspace import GMResSolver

    return GMResSolver(form.mat, preconditioner, tol=ITERATIVE_TOLERANCE, maxiter=2000)


# --- reductions and gathers -------------------------------------------------------------
def boundary_integral(integrand, mesh: ngsolve.Mesh, boundary: str) -> float:
    """The integral of ``integrand`` (a scalar CoefficientFunction) over the boundary
    region ``boundary`` (names ``|``-separated), summed over all processes.

    Serial: ``Integrate(integrand * ds(boundary), mesh)`` (as before).  Parallel: the
    ``Integrate(cf, mesh, BND, definedon=...)`` form, which NGSolve sums over the ranks
    (the ``cf * ds`` form returns each rank's own part: measured, 0 on rank 0)."""
    if not is_distributed(mesh):
        return ngsolve.Integrate(integrand * ngsolve.ds(boundary), mesh)
    return ngsolve.Integrate(integrand, mesh, ngsolve.BND, definedon=mesh.Boundaries(boundary))


def global_max(value: float, mesh: ngsolve.Mesh) -> float:
    """The largest of ``value`` over all processes (serial: value)."""
    return -global_min(-float(value), mesh)


def global_sum(value: float, mesh: ngsolve.Mesh) -> float:
    """The sum of ``value`` over all processes (serial: value)."""
    if not is_distributed(mesh):
        return value
    from mpi4py import MPI

    return world().allreduce(value, op=MPI.SUM)


def max_abs(vector, mesh: ngsolve.Mesh) -> float:
    """max |entries| of an NGSolve vector over all processes (nan/inf if any is not finite)."""
    if not is_distributed(mesh):
        return float(np.abs(vector.FV().NumPy()).max())
    from mpi4py import MPI

    local = float(np.abs(vector.FV().NumPy()).max(initial=0.0))
    if not np.isfinite(local):
        local = np.inf   # MPI's MAX is undefined for nan; inf keeps "not finite" global
    return float(world().allreduce(local, op=MPI.MAX))


def global_min(value: float, mesh: ngsolve.Mesh) -> float:
    """The smallest of ``value`` over all processes (serial: value)."""
    if not is_distributed(mesh):
        return float(value)
    from mpi4py import MPI

    return float(world().allreduce(float(value), op=MPI.MIN))


def any_rank(flags, mesh: ngsolve.Mesh) -> list[bool]:
    """Each flag true if it is true on any process (serial: the flags), so every rank takes
    the same decision (checkpoint now, stop now)."""
    flags = [bool(flag) for flag in flags]
    if not is_distributed(mesh):
        return flags
    from mpi4py import MPI

    bits = sum(1 << k for k, flag in enumerate(flags) if flag)
    bits = int(world().allreduce(bits, op=MPI.BOR))
    return [bool(bits >> k & 1) for k in range(len(flags))]


def allgather_rows(array: np.ndarray, mesh: ngsolve.Mesh) -> np.ndarray:
    """Rows of ``array`` (n_local, k) from all processes, in rank order (serial: array)."""
    if not is_distributed(mesh):
        return array
    pieces = world().allgather(np.ascontiguousarray(array))
    return np.concatenate([p.reshape(-1, *array.shape[1:]) for p in pieces], axis=0)


def locate(mesh: ngsolve.Mesh, points) -> tuple[list, np.ndarray]:
    """Mapped points ``mesh(*p)`` and, per point, whether THIS process holds it
    (a point on a boundary between pieces is held by several)."""
    mapped = [mesh(*p) for p in points]
    return mapped, np.array([mp.nr >= 0 for mp in mapped], dtype=bool)


def found_anywhere(found: np.ndarray, mesh: ngsolve.Mesh) -> np.ndarray:
    """Per point: held by some process."""
    if not is_distributed(mesh):
        return found
    from mpi4py import MPI

    counts = found.astype(np.int64)
    world().Allreduce(MPI.IN_PLACE, counts, op=MPI.SUM)
    return counts > 0


def evaluate_at(field, mapped: list, found: np.ndarray, mesh: ngsolve.Mesh) -> np.ndarray:
    """Values (n,) or (n, k) of a CoefficientFunction at located points.

    Serial: ``field(mp)`` at every point.  Parallel: each process evaluates the points it
    holds and the values are averaged over the holders (one Allreduce); nan where no
    process holds the point.  The fields are continuous where probed (P1 level set, P1
    pressure plus a smooth P(phi)), so holders agree to roundoff.
    """
    if not is_distributed(mesh):
        return np.array([field(mp) for mp in mapped])
    width = field.dim if hasattr(field, "dim") else 1
    values = np.zeros((len(mapped), width))
    for i in np.nonzero(found)[0]:
        values[i] = field(mapped[i])
    out = average_over_holders(values, found, mesh)
    return out[:, 0] if width == 1 else out


def average_over_holders(values: np.ndarray, found: np.ndarray, mesh: ngsolve.Mesh) -> np.ndarray:
    """Values (n,) or (n, k) this process evaluated at the points it holds (``found``),
    averaged over the processes that hold each point (nan where none does); serial: the
    values as they are."""
    if not is_distributed(mesh):
        return values
    from mpi4py import MPI

    shaped = np.asarray(values, float).reshape(len(found), -1)
    payload = np.concatenate([np.where(found[:, None], shaped, 0.0), found[:, None].astype(float)], axis=1)
    world().Allreduce(MPI.IN_PLACE, payload, op=MPI.SUM)
    counts = payload[:, -1:]
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(counts > 0, payload[:, :-1] / counts, np.nan)
    return out.reshape(np.shape(values))
