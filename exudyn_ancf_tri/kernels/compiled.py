"""Compiled element kernels (numba): elastic force and force + tangent fused per element.

The same quantities as :meth:`MeshKernels.elastic_force` and
:meth:`MeshKernels.force_and_tangent` (the numpy path stays the reference they are tested
against, to 1e-12, and the fallback where numba is missing), for laws S_v = C E_v with a constant
6 x 6 Voigt tangent C (SaintVenantKirchhoff, PlaneStressCorrectedSVK, VoigtPart) or one per
quadrature point from a table (PointwiseVoigtLaw, a laminate's plies: C = Ct[ci[e, q]]; a constant
law is the one-row table, one kernel for both).

Per element e and quadrature point q, in one pass over the kernels' tabulated arrays
(G (E, Q, A, 3), read as G^T (E, Q, 3, A); F0 (E, Q, 3, 3); dV (E, Q)), with no (E, Q, A, 3)
temporaries:

    H = sum_a u_a G_a^T,  F = F0 + H,  E = sym(F0^T H) + H^T H / 2   (3, 3)
    S_v = C E_v                                                       (6,) engineering shears
    f_a -= dV F S G_a                                                 element force (A, 3)
    K_ab += dV [ (G_a . S G_b) I3  +  B_a^T C B_b ]                   upper block triangle only

with B_a[v, i] = dE_v / dx_(a,i) (6, 3). The element matrix is symmetric, so only the
blocks b >= a are computed (and mirrored in the element buffer: K comes out exactly symmetric).
The tangent runs as Gram products of rows along the points (compiled_passes.element_tangent):
with C = Lt^T diag(+-1) Lt (its eigenvalues, :func:`compiled_passes.voigt_factor`), the material
part is Bh Bh^T, Bh[(a,i), (v,q)] = sqrt(dV_q) (Lt B_q)_v: each 3 x 3 block is nine sums along
R x Q (<= 6 x Q) in registers, vectorized, with no stores in the loop. Measured on the shared
2-core AVX2 EPYC (benchmarks/kernels.py, 1152 FNMC): 31 -> 18 us/element force + tangent; the
earlier rank-6 update per point ran its short row loops mostly scalar.

Threads: numba's prange over chunks of elements, taken dynamically. The scatter into the
global vector and csr data is race-free either way (:data:`SCATTERS`): element results into
per-element buffers and one serial scatter (the default), or a greedy element
colouring (no two elements of one colour share a coordinate) with each thread scattering
straight from its small work buffer. Work buffers live on a plan object cached per MeshKernels instance
(weakly keyed), so a call allocates only its outputs. One plan is not meant for concurrent
calls from several Python threads.

Usage (u: displacement q - q0 (n,), as Exudyn hands it over)::

    from exudyn_ancf_tri.kernels import compiled
    if compiled.available():
        Q = compiled.compiled_elastic_force(kern, u)            # == kern.elastic_force(u=u)
        Q, K = compiled.compiled_force_and_tangent(kern, u)     # K: kern's fixed csr pattern

Compile time: the kernels are compiled on first use and cached on disk (numba cache=True,
next to this file or in NUMBA_CACHE_DIR); later processes load them.
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.core.materials.hyperelastic import is_hyperelastic
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.kernels.compiled_passes import (available, energy_pass, force_buffer, greedy_colouring,
                                                     numba, pass_coloured, pass_serial, segment_starts,
                                                     voigt_factor)
from exudyn_ancf_tri.core.materials.voigt import voigt_strain

#: how element results reach the global arrays (benchmarks/kernels.py measures both):
#: "serial": all elements in parallel into per-element buffers, then one serial scatter (one
#: parallel region per call); "colour": colour by colour, each thread scattering its elements
#: straight from its work buffer (one parallel region per colour, 8 on the benchmark mesh,
#: but no (E, 3A, 3A) buffer: 14 MB less peak memory on 1152 FNMC).
SCATTERS = ("serial", "colour")
#: defaults (scatter=None): "serial" for the tangent too, at the price of the (E, 3A, 3A) buffer. With
#: the Gram-product tangent (benchmarks/kernels.py, 1152 elements, 2 threads): colour by colour is
#: at best a little faster (FNMC, second core free: 9.4-9.8 against 10.4-10.8 us/element), but
#: 8-50 % slower with the second core busy (FNMC 20.0 / 18.4) or once other plans came and went in
#: the process (TNL after FNMC: 4.8-5.2 / 3.0-3.2: its colours take elements all over the arrays)
DEFAULT_SCATTER = {"force": "serial", "tangent": "serial"}
CHUNKS_PER_THREAD = 8
#: passes over meshes with fewer elements x quadrature points than this run on one thread:
#: between two of Exudyn's callbacks numba's idle threads sleep (OMP_WAIT_POLICY=PASSIVE), and
#: on small meshes waking one costs more than it saves (python benchmarks/small_mesh_threads.py)
SERIAL_BELOW = 5000



# ------------------------------------------------------------------ plan (setup, Python)
class _Part:
    """Tabulated arrays and the law of one MeshKernels (the main rule or its shear sub-kernel).

    The law as a table: Ct (P, 6, 6) Voigt tangents and ci (E, Q) int64, C = Ct[ci[e, q]] at point q of
    element e: a law with ``table`` / ``index`` (:class:`~exudyn_ancf_tri.core.materials.pointwise.PointwiseVoigtLaw`)
    as it is, a constant law as a one-row table (ci all zero)."""

    def __init__(self, kern):
        law = kern.law
        nEQ = kern.dV.shape
        table, index = getattr(law, "table", None), getattr(law, "index", None)
        self.pointwise = table is not None and index is not None
        if self.pointwise:
            Ct = np.asarray(table, float)
            ci = np.asarray(index)
            if Ct.ndim != 3 or Ct.shape[1:] != (6, 6) or ci.shape != nEQ or ci.dtype.kind not in "iu":
                raise TypeError(f"{type(law).__name__}: a (P, 6, 6) table and an (E, Q) = {nEQ} integer index "
                                f"expected, got {Ct.shape} and {ci.shape}")
            if ci.size and (ci.min() < 0 or ci.max() >= len(Ct)):
                raise TypeError(f"{type(law).__name__}: index outside its {len(Ct)}-row table")
        else:
            try:
                C = np.asarray(law.tangent_voigt(np.zeros((3, 3))), float)
            except ValueError as err:                     # e.g. a law bound to other points
                raise TypeError(f"compiled kernels: {type(law).__name__} has no constant tangent ({err})") from err
            if C.shape != (6, 6):
                raise TypeError(f"compiled kernels need a law with a constant 6 x 6 Voigt tangent; "
                                f"{type(law).__name__} gives shape {C.shape}")
            Ct, ci = C[None], np.zeros(nEQ, np.int64)
        self.Ct = np.ascontiguousarray(Ct)
        self.ci = np.ascontiguousarray(ci, dtype=np.int64)
        # the kernels compute S_v = C E_v: make sure that is this law's stress (every row in use)
        E, Ev, C = self.sample(0)
        S = np.asarray(law.stress(E))
        Sc = np.einsum("...vw,...w->...v", C, Ev)
        Sref = np.stack([S[..., 0, 0], S[..., 1, 1], S[..., 2, 2], S[..., 1, 2], S[..., 0, 2], S[..., 0, 1]], -1)
        if not np.allclose(Sref, Sc, rtol=1e-12, atol=1e-12 * np.abs(Sc).max()):
            raise TypeError(f"{type(law).__name__}.stress is not C E_v with its constant tangent(s); "
                            "the compiled kernels cover S = C E laws only")
        # nonzeros of C: the union over the rows, values per row (Cc (P, nnz))
        nz = np.argwhere((self.Ct != 0).any(axis=0))
        self.Cw = np.ascontiguousarray(nz[:, 0], dtype=np.int64)
        self.Cv = np.ascontiguousarray(nz[:, 1], dtype=np.int64)
        self.Cc = np.ascontiguousarray(self.Ct[:, nz[:, 0], nz[:, 1]])
        # G^T (E, Q, 3, A): the element force and geometric stiffness then run along A (vectorized)
        GT = getattr(kern, "_GT", None)
        if GT is None or GT.shape != kern.G.shape[:2] + kern.G.shape[:1:-1]:
            GT = kern.G.transpose(0, 1, 3, 2)
        self.G = np.ascontiguousarray(GT, dtype=float)
        self.F0 = np.ascontiguousarray(kern.F0, dtype=float)      # (E, Q, 3, 3)
        self.dV = np.ascontiguousarray(kern.dV, dtype=float)      # (E, Q)
        self.flat = bool(kern.flat)
        self.Lt, self.npos = _factor_table(law, self.Ct)          # C = Lt[c]^T diag(+-1) Lt[c]
        self.off, self.width = segment_starts(self.Lt.shape[1], self.npos, self.G.shape[1])

    def sample(self, seed: int) -> tuple:
        """(E, E_v, C): random symmetric strains where the law takes them ((E, Q, 3, 3) for a law
        bound to the points, else (3, 3)), in Voigt form, and the tangents that hold there."""
        shape = self.ci.shape + (3, 3) if self.pointwise else (3, 3)
        E = np.random.default_rng(seed).standard_normal(shape) * 1e-2
        E = E + E.swapaxes(-1, -2)
        return E, voigt_strain(E), (self.Ct[self.ci] if self.pointwise else self.Ct[0])

    def buffers(self, T: int, nA: int) -> tuple:
        """Per-slot tangent work buffers of this part: Phi, Sq, Gq, Bq, SG (compiled_passes)."""
        nQ = self.G.shape[1]
        k3 = -(-3 * nQ // 4) * 4
        return (np.empty((T, 3, self.Lt.shape[1], 3, nQ)), np.empty((T, 6, nQ)), np.zeros((T, nA, k3)),
                np.empty((T, 3 * nA, self.width)), np.zeros((T, nA, k3)))


def _factor_table(law, Ct) -> tuple[np.ndarray, int]:
    """(Lt (P, R, 6), npos): each row's :func:`voigt_factor`, Ct[p] = Lt[p]^T diag(+1 (npos), -1) Lt[p],
    its positive rows first, then its negative ones, each block padded with zero rows to the largest
    count over the rows (zero rows add exactly nothing): one segment layout for the whole table."""
    factors = [voigt_factor(C) for C in Ct]
    if any(f is None for f in factors):
        raise TypeError(f"{type(law).__name__}: its Voigt tangent is not symmetric; the compiled kernels "
                        "need a symmetric one")
    npos = max(n for _, n in factors)
    nneg = max(len(L) - n for L, n in factors)
    Lt = np.zeros((len(Ct), npos + nneg, 6))
    for p, (L, n) in enumerate(factors):
        Lt[p, :n], Lt[p, npos:npos + len(L) - n] = L[:n], L[n:]
    return Lt, npos


#: the factors of a law's tangent table (also the assumed-strain plan's)
factor_table = _factor_table


class _Plan:
    """Everything a compiled call needs for one MeshKernels: parts (main [+ shear]), dofs,
    the colouring, the csr scatter map and per-thread work buffers."""

    def __init__(self, kern):
        self.n, self.nE, self.nA, self.nQ = kern.n, kern.nE, kern.nA, kern.G.shape[1]
        self.nnz = kern.nnz
        m = 3 * self.nA
        self.parts = [_Part(kern)]
        if kern.shear_kernels is not None:
            sh = kern.shear_kernels
            if not (np.array_equal(sh.dofs, kern.dofs) and np.array_equal(sh.csr_pattern[0], kern.csr_pattern[0])
                    and np.array_equal(sh.csr_pattern[1], kern.csr_pattern[1])):
                raise ValueError("shear sub-kernel has another sparsity pattern")   # cannot happen today
            self.parts.append(_Part(sh))
        self.dofs = np.ascontiguousarray(kern.dofs, dtype=np.int64)               # (E, 3A)
        self.indptr, self.indices = kern.csr_pattern[:2]
        itype = np.int32 if self.nnz < 2**31 else np.int64
        self.csr_map = np.ascontiguousarray(kern.csr_pattern[2].reshape(self.nE, m, m), dtype=itype)
        colour = greedy_colouring(self.dofs, self.n)
        self.n_colours = int(colour.max()) + 1 if self.nE else 0
        self.order = np.argsort(colour, kind="stable").astype(np.int64)
        self.colour_ptr = np.r_[0, np.cumsum(np.bincount(colour, minlength=self.n_colours))].astype(np.int64)
        # work-buffer slots: a few chunks per thread, taken dynamically (a thread that the OS
        # puts aside then holds up only a small chunk); get_num_threads() <= NUMBA_NUM_THREADS
        T = self.slots = CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
        nA = self.nA
        self.work = (np.empty((T, nA, 3)), np.empty((T, 3, 3)))
        self.part_work = [part.buffers(T, nA) for part in self.parts]
        self.fe = np.empty((T, 3, nA))
        self.Ke = np.empty((T, m, m))
        self.fe_all = self.Ke_all = None                           # "serial" scatter only, on first use
        self.nbad = np.zeros(self.nE, np.int64)
        self.first = np.zeros(self.nE, np.int64)
        self.det = np.zeros(self.nE)
        self.energy_ok = None                                      # decided on first energy call
        self.energy_e = np.zeros(self.nE)                          # per-element energy of the last pass
        self.last_u = np.full(self.n, np.nan)                      # displacement of the last force pass ...
        self.last_energy = np.nan                                  # ... and its strain energy [J]

    def run(self, kern, u: np.ndarray, tangent: bool, scatter: str, out=None):
        """Force (n,) and csr data (nnz,) (empty without ``tangent``) at the displacement u.
        ``out``: a float64 (n,) array to write the force into (overwritten), else a new one."""
        if scatter not in SCATTERS:
            raise ValueError(f"scatter must be one of {SCATTERS}, got {scatter!r}")
        force = force_buffer(out, self.n)
        data = np.zeros(self.nnz if tangent else 0)
        threads = numba.get_num_threads()
        one = threads > 1 and self.nE * self.nQ < SERIAL_BELOW          # see SERIAL_BELOW
        nchunk = 1 if one else min(CHUNKS_PER_THREAD * threads, self.slots)
        if scatter == "serial":
            m = 3 * self.nA
            shape = (self.nE, m, m) if tangent else (1, 1, 1)
            if self.fe_all is None:
                self.fe_all = np.empty((self.nE, 3, self.nA))
            if self.Ke_all is None or (tangent and self.Ke_all.shape != shape):
                self.Ke_all = np.empty(shape)
        self.last_u[0], energy = np.nan, 0.0                  # invalid until this pass completes
        previous = numba.set_parallel_chunksize(1)            # threads take chunks as they come
        if one:
            numba.set_num_threads(1)
        try:
            for part, pk, work in zip(self.parts, (kern, kern.shear_kernels), self.part_work):
                args = (u, self.dofs, part.G, part.F0, part.dV, part.flat, part.Ct, part.ci, part.Lt, part.off,
                        part.npos, tangent)
                out = (self.csr_map, force, data, self.nbad, self.first, self.det, self.energy_e)
                if scatter == "colour":
                    nbad, e = pass_coloured(*args, self.order, self.colour_ptr, nchunk, *out, *self.work, *work,
                                            self.fe, self.Ke)
                else:
                    nbad, e = pass_serial(*args, nchunk, *out, *self.work, *work, self.fe_all, self.Ke_all)
                if nbad:
                    _raise_inversion(pk, u, self.nbad, self.first, self.det)
                energy += e
        finally:
            numba.set_parallel_chunksize(previous)
            if one:
                numba.set_num_threads(threads)
        # the energy sensor at a converged step asks at the state of the step's last residual:
        # it takes this pass's energy instead of a pass of its own (Plan.energy)
        self.last_u[:] = u
        self.last_energy = energy
        return force, data


    def energy(self, kern, u: np.ndarray) -> float:
        """Strain energy [J] at the displacement u, every part (main rule + shear) summed."""
        if self.energy_ok is None:                       # the law's psi must be E_v . C E_v / 2
            self.energy_ok = all(_energy_is_quadratic(part, pk.law) for part, pk in zip(self.parts,
                                                                                        (kern, kern.shear_kernels)))
            nchunk = CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
            self.energy_partial = np.zeros(nchunk)
            self.energy_x = np.zeros((nchunk, self.nA, 3))
        if not self.energy_ok:
            return None
        if np.array_equal(u, self.last_u):                  # the last force pass was at this state
            return self.last_energy
        total = 0.0
        for part, pk in zip(self.parts, (kern, kern.shear_kernels)):
            energy_pass(u, self.dofs, part.G, part.F0, part.dV, part.flat, part.Ct, part.ci,
                         len(self.energy_partial), self.energy_partial, self.nbad, self.energy_x)
            if self.nbad.any():
                pk.check_deformation(pk.deformation_gradient(u=u, check=False))       # the numpy path's error
            total += float(self.energy_partial.sum())
        return total


def _energy_is_quadratic(part, law) -> bool:
    """Whether the law's psi is E_v . C E_v / 2 with the part's tangents (at random strains, every
    point of a law bound to the points)."""
    E, Ev, C = part.sample(1)
    psi = np.asarray(law.energy_density(E), float)
    ref = 0.5 * np.einsum("...v,...vw,...w->...", Ev, C, Ev)
    return psi.shape == ref.shape and np.allclose(psi, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def _raise_inversion(kern, u, nbad, first, det):
    """Raise the numpy path's own ElementInversionError (same message, element and point):
    its check runs on the reference F. Should its det disagree in the last bit at det F ~ 0,
    the compiled path's own finding is raised in the same words."""
    kern.check_deformation(kern.deformation_gradient(u=u, check=False))
    bad = np.flatnonzero(nbad)
    e, p, d = int(bad[0]), int(first[bad[0]]), float(det[bad[0]])
    what = "non-finite state" if not np.isfinite(d) else f"det F = {d:.3g}"
    raise ElementInversionError(
        f"{kern.element.name} element {e} inverted ({what}) at quadrature point {p} "
        f"(parametric {np.round(kern.rule.points[p], 4).tolist()}); "
        f"{int(nbad.sum())} point(s) in {len(bad)} element(s)", element=e, point=p, det=d)


_PLANS = weakref.WeakKeyDictionary()               # MeshKernels -> _Plan


def plan(kernels) -> _Plan:
    """The cached plan of ``kernels`` (made on first use: colouring, scatter map, buffers)."""
    if numba is None:
        raise RuntimeError("numba is not installed: the compiled kernels are unavailable, "
                           "use MeshKernels.elastic_force / force_and_tangent")
    p = _PLANS.get(kernels)
    if p is None:
        p = _PLANS[kernels] = _Plan(kernels)
    return p


def elastic_plan(kernels):
    """The plan of the elastic force, energy and tangent: :func:`plan`, or for a hyperelastic law
    (NeoHookean, MooneyRivlin) :func:`~exudyn_ancf_tri.kernels.compiled_hyperelastic.hyperelastic_plan`
    (same ``run`` / ``energy`` interface; damping takes the numpy path with such a law)."""
    if is_hyperelastic(kernels.law):
        from exudyn_ancf_tri.kernels.compiled_hyperelastic import hyperelastic_plan
        return hyperelastic_plan(kernels)
    return plan(kernels)


def _displacement(kernels, u) -> np.ndarray:
    u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kernels.n,):
        raise ValueError(f"coordinate vector must have shape ({kernels.n},), got {u.shape}")
    return u


# ------------------------------------------------------------------ public
def compiled_elastic_force(kernels, u, *, scatter: str | None = None, out=None) -> np.ndarray:
    """Q_s = -dU/dq (n,) [N] at the displacement u = q - q0 (n,): equals
    ``kernels.elastic_force(u=u)`` (shear sub-kernel included). Raises
    ElementInversionError as the numpy path does. ``out``: a contiguous float64 (n,) array the
    force is written into (and returned): a call then allocates nothing that scales with the mesh."""
    p = elastic_plan(kernels)
    return p.run(kernels, _displacement(kernels, u), False, scatter or DEFAULT_SCATTER["force"], out)[0]


def compiled_strain_energy(kernels, u) -> float | None:
    """U = int psi(E) dV [J] at the displacement u (n,): equals ``kernels.strain_energy(u=u)``
    for laws whose psi is E_v . C E_v / 2 (SVK, PlaneStressCorrectedSVK, VoigtPart, PointwiseVoigtLaw), else None
    (the caller takes the numpy path). Allocates nothing that scales with the mesh."""
    p = elastic_plan(kernels)
    return p.energy(kernels, _displacement(kernels, u))


def compiled_force_and_tangent(kernels, u, *, scatter: str | None = None
                               ) -> tuple[np.ndarray, sp.csr_matrix]:
    """(Q_s (n,) [N], K = -dQ_s/dq csr (n, n) [N/m]) at u = q - q0: equals
    ``kernels.force_and_tangent(u=u)``, in exactly its csr pattern (same indices, indptr)."""
    p = elastic_plan(kernels)
    force, data = p.run(kernels, _displacement(kernels, u), True, scatter or DEFAULT_SCATTER["tangent"])
    # copies of the pattern, as the numpy path: a caller may edit the matrix in place
    return force, sp.csr_matrix((data, p.indices.copy(), p.indptr.copy()), shape=(p.n, p.n))
