"""Compiled element kernels (numba): elastic force and force + tangent fused per element.

The same quantities as :meth:`MeshKernels.elastic_force` and
:meth:`MeshKernels.force_and_tangent` (the numpy path stays the reference they are tested
against, to 1e-12, and the fallback where numba is missing), for laws with a constant
6 x 6 Voigt tangent C (SaintVenantKirchhoff, PlaneStressCorrectedSVK, VoigtPart).

Per element e and quadrature point q, in one pass over the kernels' tabulated arrays
(G (E, Q, A, 3), read as G^T (E, Q, 3, A); F0 (E, Q, 3, 3); dV (E, Q)), with no (E, Q, A, 3)
temporaries:

    H = sum_a u_a G_a^T,  F = F0 + H,  E = sym(F0^T H) + H^T H / 2   (3, 3)
    S_v = C E_v                                                       (6,) engineering shears
    f_a -= dV F S G_a                                                 element force (A, 3)
    K_ab += dV [ (G_a . S G_b) I3  +  B_a^T C B_b ]                   upper block triangle only

with B_a[v, i] = dE_v / dx_(a,i) (6, 3). The element matrix is symmetric, so only the
blocks b >= a are computed and each is scattered to (a, b) and (b, a).

Threads: numba's prange over chunks of elements, taken dynamically. The scatter into the
global vector and csr data is race-free either way (:data:`SCATTERS`): element results into
per-element buffers and one serial scatter (the force's default), or a greedy element
colouring (no two elements of one colour share a coordinate) with each thread scattering
straight from its small work buffer (the tangent's default). Work buffers live on a plan object cached per MeshKernels instance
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

import os
import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels.mesh_kernels import ElementInversionError, MeshKernels
from exudyn_ancf_tri.core.materials.svk import _voigt_strain

# GNU OpenMP (numba's default threading layer here) lets idle threads spin; with more runnable
# threads than cores (CI, a shared machine) a spinning worker takes the core from the thread it
# waits for. Measured on the 2-core benchmark machine at load 4: the 2-thread coloured force
# call took 76 us/element with the default, 1.9 with PASSIVE (1-thread: 1.9). A user's own
# setting wins; it must be set before numba first starts its OpenMP layer (read once then).
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

try:                                   # optional at run time: the numpy path needs nothing of it
    import numba
    from numba import prange
except ImportError:                    # pragma: no cover - exercised only without numba
    numba = None
    prange = range

#: how element results reach the global arrays (benchmarks/kernels.py measures both):
#: "serial": all elements in parallel into per-element buffers, then one serial scatter (one
#: parallel region per call); "colour": colour by colour, each thread scattering its elements
#: straight from its work buffer (one parallel region per colour, 8 on the benchmark mesh,
#: but no (E, 3A, 3A) buffer: 14 MB less memory traffic and peak memory on 1152 FNMC).
SCATTERS = ("serial", "colour")
#: defaults (scatter=None): the force's element buffers are small, the tangent's are not
DEFAULT_SCATTER = {"force": "serial", "tangent": "colour"}
_CHUNKS_PER_THREAD = 8
#: passes over meshes with fewer elements x quadrature points than this run on one thread:
#: between two of Exudyn's callbacks numba's idle threads sleep (OMP_WAIT_POLICY=PASSIVE), and
#: on small meshes waking one costs more than it saves (python benchmarks/small_mesh_threads.py)
SERIAL_BELOW = 5000


def available() -> bool:
    """True when numba imported, i.e. the compiled kernels can run."""
    return numba is not None


def _njit(**options):
    """numba.njit with the project's settings; the plain function where numba is missing
    (never called then: the public functions check :func:`available` first)."""
    if numba is None:
        return lambda f: f
    options.setdefault("fastmath", False)
    return numba.njit(cache=True, **options)


# ------------------------------------------------------------------ per element (compiled)
# reassociation and contraction (FMA) let LLVM vectorize the sums; no "nnan"/"ninf": the
# inversion check ``not det > 0`` must still see a NaN
@_njit(fastmath={"reassoc", "contract"})
def _element(e, u, dofs, G, F0, dV, flat, C, Cw, Cv, Cc, tangent,
             x, F, Bt, D, SG, kg, fe, Ke):
    """Element e: force fe (3, A) (fe[i, a] belongs to coordinate 3a+i) and, with ``tangent``,
    the upper block triangle of the element matrix Ke (3A, 3A) (rows 3a..3a+2, columns >= 3a),
    both overwritten. G: the kernels' G transposed, (E, Q, 3, A).

    x (A, 3), F (3, 3), Bt/D (6, 3A), SG (3, A), kg (A, A): work buffers.
    C (6, 6) Voigt tangent; (Cw, Cv, Cc) its nonzeros (row, column, value).
    Returns (points with det F <= 0 or non-finite, the first such point, its det F, the
    element's strain energy sum_q dV E_v . C E_v / 2 [J]: free here, S = C E_v is at hand).
    """
    nQ, nA = G.shape[1], G.shape[3]
    m = 3 * nA
    for a in range(nA):
        for i in range(3):
            x[a, i] = u[dofs[e, 3 * a + i]]
    for i in range(3):
        for a in range(nA):
            fe[i, a] = 0.0
    if tangent:                                                # the upper block triangle only
        for a in range(nA):
            for i in range(3):
                row = Ke[3 * a + i, 3 * a:]
                for c in range(m - 3 * a):
                    row[c] = 0.0
            ka = kg[a, a:]
            for b in range(nA - a):
                ka[b] = 0.0
    nbad, first, det_first, energy = 0, -1, 0.0, 0.0
    for q in range(nQ):
        g = G[e, q]                                            # (3, A): G_a^T
        w = dV[e, q]
        # H = sum_a u_a G_a^T: nine independent sums (not nine chains of dependent adds)
        h00 = h01 = h02 = h10 = h11 = h12 = h20 = h21 = h22 = 0.0
        for a in range(nA):
            x0, x1, x2 = x[a, 0], x[a, 1], x[a, 2]
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            h00 += x0 * g0
            h01 += x0 * g1
            h02 += x0 * g2
            h10 += x1 * g0
            h11 += x1 * g1
            h12 += x1 * g2
            h20 += x2 * g0
            h21 += x2 * g1
            h22 += x2 * g2
        if flat:                                               # F0 = I: a plate in the xy plane
            F[0, 0], F[0, 1], F[0, 2] = 1.0 + h00, h01, h02
            F[1, 0], F[1, 1], F[1, 2] = h10, 1.0 + h11, h12
            F[2, 0], F[2, 1], F[2, 2] = h20, h21, 1.0 + h22
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = h00, h01, h02, h10, h11, h12, h20, h21, h22
        else:                                                  # F = F0 + H, R = F0^T H
            R = F0[e, q]
            F[0, 0], F[0, 1], F[0, 2] = R[0, 0] + h00, R[0, 1] + h01, R[0, 2] + h02
            F[1, 0], F[1, 1], F[1, 2] = R[1, 0] + h10, R[1, 1] + h11, R[1, 2] + h12
            F[2, 0], F[2, 1], F[2, 2] = R[2, 0] + h20, R[2, 1] + h21, R[2, 2] + h22
            r00 = R[0, 0] * h00 + R[1, 0] * h10 + R[2, 0] * h20
            r01 = R[0, 0] * h01 + R[1, 0] * h11 + R[2, 0] * h21
            r02 = R[0, 0] * h02 + R[1, 0] * h12 + R[2, 0] * h22
            r10 = R[0, 1] * h00 + R[1, 1] * h10 + R[2, 1] * h20
            r11 = R[0, 1] * h01 + R[1, 1] * h11 + R[2, 1] * h21
            r12 = R[0, 1] * h02 + R[1, 1] * h12 + R[2, 1] * h22
            r20 = R[0, 2] * h00 + R[1, 2] * h10 + R[2, 2] * h20
            r21 = R[0, 2] * h01 + R[1, 2] * h11 + R[2, 2] * h21
            r22 = R[0, 2] * h02 + R[1, 2] * h12 + R[2, 2] * h22
        det = (F[0, 0] * (F[1, 1] * F[2, 2] - F[1, 2] * F[2, 1])      # as kernels.det3
               - F[0, 1] * (F[1, 0] * F[2, 2] - F[1, 2] * F[2, 0])
               + F[0, 2] * (F[1, 0] * F[2, 1] - F[1, 1] * F[2, 0]))
        if not det > 0:                                        # catches NaN too
            if first < 0:
                first, det_first = q, det
            nbad += 1
        # Green-Lagrange strain in Voigt form (engineering shears): E = sym(F0^T H) + H^T H / 2
        e0 = r00 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20)
        e1 = r11 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21)
        e2 = r22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22)
        e3 = r12 + r21 + (h01 * h02 + h11 * h12 + h21 * h22)
        e4 = r02 + r20 + (h00 * h02 + h10 * h12 + h20 * h22)
        e5 = r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)
        # S_v = C E_v, times dV (S as a symmetric tensor: s0 s5 s4 / s5 s1 s3 / s4 s3 s2)
        s0 = C[0, 0] * e0 + C[0, 1] * e1 + C[0, 2] * e2 + C[0, 3] * e3 + C[0, 4] * e4 + C[0, 5] * e5
        s1 = C[1, 0] * e0 + C[1, 1] * e1 + C[1, 2] * e2 + C[1, 3] * e3 + C[1, 4] * e4 + C[1, 5] * e5
        s2 = C[2, 0] * e0 + C[2, 1] * e1 + C[2, 2] * e2 + C[2, 3] * e3 + C[2, 4] * e4 + C[2, 5] * e5
        s3 = C[3, 0] * e0 + C[3, 1] * e1 + C[3, 2] * e2 + C[3, 3] * e3 + C[3, 4] * e4 + C[3, 5] * e5
        s4 = C[4, 0] * e0 + C[4, 1] * e1 + C[4, 2] * e2 + C[4, 3] * e3 + C[4, 4] * e4 + C[4, 5] * e5
        s5 = C[5, 0] * e0 + C[5, 1] * e1 + C[5, 2] * e2 + C[5, 3] * e3 + C[5, 4] * e4 + C[5, 5] * e5
        s0 *= w
        s1 *= w
        s2 *= w
        s3 *= w
        s4 *= w
        s5 *= w
        energy += 0.5 * (e0 * s0 + e1 * s1 + e2 * s2 + e3 * s3 + e4 * s4 + e5 * s5)
        # force: f_a -= (F S dV) G_a, along A for the three components at once
        p00 = F[0, 0] * s0 + F[0, 1] * s5 + F[0, 2] * s4
        p01 = F[0, 0] * s5 + F[0, 1] * s1 + F[0, 2] * s3
        p02 = F[0, 0] * s4 + F[0, 1] * s3 + F[0, 2] * s2
        p10 = F[1, 0] * s0 + F[1, 1] * s5 + F[1, 2] * s4
        p11 = F[1, 0] * s5 + F[1, 1] * s1 + F[1, 2] * s3
        p12 = F[1, 0] * s4 + F[1, 1] * s3 + F[1, 2] * s2
        p20 = F[2, 0] * s0 + F[2, 1] * s5 + F[2, 2] * s4
        p21 = F[2, 0] * s5 + F[2, 1] * s1 + F[2, 2] * s3
        p22 = F[2, 0] * s4 + F[2, 1] * s3 + F[2, 2] * s2
        f0, f1, f2, ga, gb, gc = fe[0], fe[1], fe[2], g[0], g[1], g[2]
        for a in range(nA):
            g0, g1, g2 = ga[a], gb[a], gc[a]
            f0[a] -= p00 * g0 + p01 * g1 + p02 * g2
            f1[a] -= p10 * g0 + p11 * g1 + p12 * g2
            f2[a] -= p20 * g0 + p21 * g1 + p22 * g2
        if not tangent:
            continue
        # B^T (6, 3A): B[v, 3a+i] = dE_v/dx_(a,i) = (F_iI G_aJ + F_iJ G_aI) (1/2 on normals)
        for a in range(nA):
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            for i in range(3):
                f0, f1, f2 = F[i, 0], F[i, 1], F[i, 2]
                c = 3 * a + i
                Bt[0, c] = f0 * g0
                Bt[1, c] = f1 * g1
                Bt[2, c] = f2 * g2
                Bt[3, c] = f1 * g2 + f2 * g1
                Bt[4, c] = f0 * g2 + f2 * g0
                Bt[5, c] = f0 * g1 + f1 * g0
        # D = dV C B^T (6, 3A), over the nonzeros of C only
        for v in range(6):
            for c in range(m):
                D[v, c] = 0.0
        for k in range(Cc.shape[0]):
            cw, cv, cc = Cw[k], Cv[k], w * Cc[k]
            for c in range(m):
                D[cw, c] += cc * Bt[cv, c]
        # material part, upper block triangle: Ke[3a+i, c] += B_(a,i) . D[:, c] for c >= 3a.
        # Row views from the block start, so that the column index provably starts at 0: numba
        # then drops its negative-index wraparound and the loop is vectorized (2x measured)
        for a in range(nA):
            r = 3 * a
            b00, b01, b02, b03, b04, b05 = Bt[0, r], Bt[1, r], Bt[2, r], Bt[3, r], Bt[4, r], Bt[5, r]
            b10, b11, b12, b13, b14, b15 = (Bt[0, r + 1], Bt[1, r + 1], Bt[2, r + 1],
                                            Bt[3, r + 1], Bt[4, r + 1], Bt[5, r + 1])
            b20, b21, b22, b23, b24, b25 = (Bt[0, r + 2], Bt[1, r + 2], Bt[2, r + 2],
                                            Bt[3, r + 2], Bt[4, r + 2], Bt[5, r + 2])
            k0, k1, k2 = Ke[r, r:], Ke[r + 1, r:], Ke[r + 2, r:]
            d0, d1, d2, d3, d4, d5 = D[0, r:], D[1, r:], D[2, r:], D[3, r:], D[4, r:], D[5, r:]
            for c in range(m - r):
                e0, e1, e2, e3, e4, e5 = d0[c], d1[c], d2[c], d3[c], d4[c], d5[c]
                k0[c] += b00 * e0 + b01 * e1 + b02 * e2 + b03 * e3 + b04 * e4 + b05 * e5
                k1[c] += b10 * e0 + b11 * e1 + b12 * e2 + b13 * e3 + b14 * e4 + b15 * e5
                k2[c] += b20 * e0 + b21 * e1 + b22 * e2 + b23 * e3 + b24 * e4 + b25 * e5
        # geometric part (scalar, A x A, b >= a): kg_ab += G_a . (S dV) G_b
        for b in range(nA):
            g0, g1, g2 = g[0, b], g[1, b], g[2, b]
            SG[0, b] = s0 * g0 + s5 * g1 + s4 * g2
            SG[1, b] = s5 * g0 + s1 * g1 + s3 * g2
            SG[2, b] = s4 * g0 + s3 * g1 + s2 * g2
        for a in range(nA):
            g0, g1, g2 = g[0, a], g[1, a], g[2, a]
            ka, s0a, s1a, s2a = kg[a, a:], SG[0, a:], SG[1, a:], SG[2, a:]
            for b in range(nA - a):
                ka[b] += g0 * s0a[b] + g1 * s1a[b] + g2 * s2a[b]
    if tangent:                                                # K_ab += kg_ab I3
        for a in range(nA):
            for b in range(a, nA):
                for i in range(3):
                    Ke[3 * a + i, 3 * b + i] += kg[a, b]
    return nbad, first, det_first, energy


@_njit()
def _scatter_element(e, dofs, csr_map, fe, Ke, tangent, force, data):
    """Add element e's force and Ke (its upper triangle, mirrored) to the global arrays:
    K comes out exactly symmetric (an entry and its mirror sum the same terms in the same order)."""
    m = dofs.shape[1]
    for a in range(m // 3):
        for i in range(3):
            force[dofs[e, 3 * a + i]] += fe[i, a]
    if tangent:
        for r in range(m):                    # row by row: the writes of a row stay in one csr row
            row = csr_map[e, r]
            for c in range(r):
                data[row[c]] += Ke[c, r]          # the lower triangle is the upper one mirrored
            for c in range(r, m):
                data[row[c]] += Ke[r, c]


@_njit(parallel=True)
def _pass_coloured(u, dofs, G, F0, dV, flat, C, Cw, Cv, Cc, tangent, order, colour_ptr, nchunk,
                   csr_map, force, data, nbad, first, det_first, energy,
                   x, F, Bt, D, SG, kg, fe, Ke):
    """All elements, one colour at a time; within a colour, nchunk chunks (taken by the
    threads as they come) each scatter straight into force (n,) / data (nnz,): no two elements
    of a colour share a coordinate. Work buffers have a leading chunk axis.
    Returns (points with det F <= 0 or non-finite, strain energy [J]), summed over elements."""
    for col in range(colour_ptr.shape[0] - 1):
        lo, hi = colour_ptr[col], colour_ptr[col + 1]
        nc = min(nchunk, hi - lo)
        for t in prange(nc):
            for k in range(lo + (hi - lo) * t // nc, lo + (hi - lo) * (t + 1) // nc):
                e = order[k]
                nbad[e], first[e], det_first[e], energy[e] = _element(
                    e, u, dofs, G, F0, dV, flat, C, Cw, Cv, Cc, tangent,
                    x[t], F[t], Bt[t], D[t], SG[t], kg[t], fe[t], Ke[t])
                _scatter_element(e, dofs, csr_map, fe[t], Ke[t], tangent, force, data)
    return _totals(nbad, energy)


@_njit()
def _totals(nbad, energy):
    """(sum of nbad (E,), sum of energy (E,)) in element order."""
    bad, total = 0, 0.0
    for e in range(nbad.shape[0]):
        bad += nbad[e]
        total += energy[e]
    return bad, total


@_njit(parallel=True)
def _pass_serial(u, dofs, G, F0, dV, flat, C, Cw, Cv, Cc, tangent, nchunk,
                 csr_map, force, data, nbad, first, det_first, energy,
                 x, F, Bt, D, SG, kg, fe_all, Ke_all):
    """Element vectors/matrices of all elements in parallel (nchunk chunks)
    into fe_all (E, 3, A) and Ke_all (E, 3A, 3A) (or (1, 1, 1) without tangent), then one
    serial scatter. Returns (points with det F <= 0 or non-finite, strain energy [J])."""
    nE = dofs.shape[0]
    for t in prange(nchunk):
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            nbad[e], first[e], det_first[e], energy[e] = _element(
                e, u, dofs, G, F0, dV, flat, C, Cw, Cv, Cc, tangent,
                x[t], F[t], Bt[t], D[t], SG[t], kg[t], fe_all[e], Ke_all[e if tangent else 0])
    for e in range(nE):
        _scatter_element(e, dofs, csr_map, fe_all[e], Ke_all[e if tangent else 0], tangent, force, data)
    return _totals(nbad, energy)


@_njit(parallel=True)
def _energy_pass(u, dofs, G, F0, dV, flat, C, nchunk, partial, nbad, x):
    """Strain energy sum_e sum_q dV E_v . C E_v / 2 of the displacement u, in nchunk fixed
    element chunks (partial (nchunk,) sums: the total does not depend on the thread count).
    nbad (E,): points with det F <= 0 or non-finite, per element (as :func:`_element`);
    x (nchunk, A, 3): work buffer."""
    nE = dofs.shape[0]
    nQ, nA = G.shape[1], G.shape[3]
    for t in prange(nchunk):
        acc = 0.0
        for e in range(nE * t // nchunk, nE * (t + 1) // nchunk):
            bad = 0
            for a in range(nA):                                # gather the element's nodal vectors once
                for i in range(3):
                    x[t, a, i] = u[dofs[e, 3 * a + i]]
            for q in range(nQ):
                g = G[e, q]
                h00 = h01 = h02 = h10 = h11 = h12 = h20 = h21 = h22 = 0.0
                for a in range(nA):
                    x0, x1, x2 = x[t, a, 0], x[t, a, 1], x[t, a, 2]
                    g0, g1, g2 = g[0, a], g[1, a], g[2, a]
                    h00 += x0 * g0
                    h01 += x0 * g1
                    h02 += x0 * g2
                    h10 += x1 * g0
                    h11 += x1 * g1
                    h12 += x1 * g2
                    h20 += x2 * g0
                    h21 += x2 * g1
                    h22 += x2 * g2
                if flat:
                    f00, f01, f02, f10, f11, f12, f20, f21, f22 = (1.0 + h00, h01, h02, h10, 1.0 + h11, h12,
                                                                   h20, h21, 1.0 + h22)
                    r00, r01, r02, r10, r11, r12, r20, r21, r22 = h00, h01, h02, h10, h11, h12, h20, h21, h22
                else:
                    R = F0[e, q]
                    f00, f01, f02 = R[0, 0] + h00, R[0, 1] + h01, R[0, 2] + h02
                    f10, f11, f12 = R[1, 0] + h10, R[1, 1] + h11, R[1, 2] + h12
                    f20, f21, f22 = R[2, 0] + h20, R[2, 1] + h21, R[2, 2] + h22
                    r00 = R[0, 0] * h00 + R[1, 0] * h10 + R[2, 0] * h20
                    r01 = R[0, 0] * h01 + R[1, 0] * h11 + R[2, 0] * h21
                    r02 = R[0, 0] * h02 + R[1, 0] * h12 + R[2, 0] * h22
                    r10 = R[0, 1] * h00 + R[1, 1] * h10 + R[2, 1] * h20
                    r11 = R[0, 1] * h01 + R[1, 1] * h11 + R[2, 1] * h21
                    r12 = R[0, 1] * h02 + R[1, 1] * h12 + R[2, 1] * h22
                    r20 = R[0, 2] * h00 + R[1, 2] * h10 + R[2, 2] * h20
                    r21 = R[0, 2] * h01 + R[1, 2] * h11 + R[2, 2] * h21
                    r22 = R[0, 2] * h02 + R[1, 2] * h12 + R[2, 2] * h22
                det = (f00 * (f11 * f22 - f12 * f21) - f01 * (f10 * f22 - f12 * f20)
                       + f02 * (f10 * f21 - f11 * f20))
                if not det > 0:
                    bad += 1
                e0 = r00 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20)
                e1 = r11 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21)
                e2 = r22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22)
                e3 = r12 + r21 + (h01 * h02 + h11 * h12 + h21 * h22)
                e4 = r02 + r20 + (h00 * h02 + h10 * h12 + h20 * h22)
                e5 = r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)
                psi = 0.0
                for i in range(6):                             # E_v . C E_v, C row by row
                    psi += (e0 if i == 0 else e1 if i == 1 else e2 if i == 2 else e3 if i == 3
                            else e4 if i == 4 else e5) * (C[i, 0] * e0 + C[i, 1] * e1 + C[i, 2] * e2
                                                          + C[i, 3] * e3 + C[i, 4] * e4 + C[i, 5] * e5)
                acc += 0.5 * dV[e, q] * psi
            nbad[e] = bad
        partial[t] = acc


@_njit()
def _greedy_colouring(dofs, n):
    """Colour (E,) of each element, greedy in element order: elements sharing a coordinate
    get different colours, so a colour's elements never write to one global entry."""
    nE, m = dofs.shape
    ptr = np.zeros(n + 1, np.int64)                           # coordinate -> elements (CSR)
    for e in range(nE):
        for r in range(m):
            ptr[dofs[e, r] + 1] += 1
    for i in range(n):
        ptr[i + 1] += ptr[i]
    fill = ptr[:-1].copy()
    elems = np.empty(ptr[n], np.int64)
    for e in range(nE):
        for r in range(m):
            elems[fill[dofs[e, r]]] = e
            fill[dofs[e, r]] += 1
    colour = -np.ones(nE, np.int64)
    seen = -np.ones(nE + 1, np.int64)                         # seen[c] == e: colour c taken next to e
    for e in range(nE):
        for r in range(m):
            d = dofs[e, r]
            for k in range(ptr[d], ptr[d + 1]):
                c = colour[elems[k]]
                if c >= 0:
                    seen[c] = e
        c = 0
        while seen[c] == e:
            c += 1
        colour[e] = c
    return colour


# ------------------------------------------------------------------ plan (setup, Python)
class _Part:
    """Tabulated arrays and the law of one MeshKernels (the main rule or its shear sub-kernel)."""

    def __init__(self, kern: MeshKernels):
        law = kern._law
        C = np.asarray(law.tangent_voigt(np.zeros((3, 3))), float)
        if C.shape != (6, 6):
            raise TypeError(f"compiled kernels need a law with a constant 6 x 6 Voigt tangent; "
                            f"{type(law).__name__} gives shape {C.shape}")
        # the kernels compute S_v = C E_v: make sure that is this law's stress
        E = np.random.default_rng(0).standard_normal((3, 3)) * 1e-2
        E = E + E.T
        S = np.asarray(law.stress(E))
        Sc = C @ _voigt_strain(E)
        Sref = np.array([S[0, 0], S[1, 1], S[2, 2], S[1, 2], S[0, 2], S[0, 1]])
        if not np.allclose(Sref, Sc, rtol=1e-12, atol=1e-12 * np.abs(Sc).max()):
            raise TypeError(f"{type(law).__name__}.stress is not C E_v with its constant tangent; "
                            "the compiled kernels cover S = C E laws only")
        self.C = np.ascontiguousarray(C)
        nz = np.argwhere(C != 0)
        self.Cw = np.ascontiguousarray(nz[:, 0], dtype=np.int64)
        self.Cv = np.ascontiguousarray(nz[:, 1], dtype=np.int64)
        self.Cc = np.ascontiguousarray(C[C != 0])
        # G^T (E, Q, 3, A): the element force and geometric stiffness then run along A (vectorized)
        GT = getattr(kern, "_GT", None)
        if GT is None or GT.shape != kern.G.shape[:2] + kern.G.shape[:1:-1]:
            GT = kern.G.transpose(0, 1, 3, 2)
        self.G = np.ascontiguousarray(GT, dtype=float)
        self.F0 = np.ascontiguousarray(kern.F0, dtype=float)      # (E, Q, 3, 3)
        self.dV = np.ascontiguousarray(kern.dV, dtype=float)      # (E, Q)
        self.flat = bool(kern._flat)


class _Plan:
    """Everything a compiled call needs for one MeshKernels: parts (main [+ shear]), dofs,
    the colouring, the csr scatter map and per-thread work buffers."""

    def __init__(self, kern: MeshKernels):
        self.n, self.nE, self.nA, self.nQ = kern.n, kern.nE, kern.nA, kern.G.shape[1]
        self.nnz = kern.nnz
        m = 3 * self.nA
        self.parts = [_Part(kern)]
        if kern._shear is not None:
            sh = kern._shear
            if not (np.array_equal(sh.dofs, kern.dofs) and np.array_equal(sh._indptr, kern._indptr)
                    and np.array_equal(sh._indices, kern._indices)):
                raise ValueError("shear sub-kernel has another sparsity pattern")   # cannot happen today
            self.parts.append(_Part(sh))
        self.dofs = np.ascontiguousarray(kern.dofs, dtype=np.int64)               # (E, 3A)
        self.indices, self.indptr = kern._indices, kern._indptr
        itype = np.int32 if self.nnz < 2**31 else np.int64
        self.csr_map = np.ascontiguousarray(kern._csr_map.reshape(self.nE, m, m), dtype=itype)
        colour = _greedy_colouring(self.dofs, self.n)
        self.n_colours = int(colour.max()) + 1 if self.nE else 0
        self.order = np.argsort(colour, kind="stable").astype(np.int64)
        self.colour_ptr = np.r_[0, np.cumsum(np.bincount(colour, minlength=self.n_colours))].astype(np.int64)
        # work-buffer slots: a few chunks per thread, taken dynamically (a thread that the OS
        # puts aside then holds up only a small chunk); get_num_threads() <= NUMBA_NUM_THREADS
        T = self.slots = _CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
        nA = self.nA
        self.work = (np.empty((T, nA, 3)), np.empty((T, 3, 3)), np.empty((T, 6, m)), np.empty((T, 6, m)), np.empty((T, 3, nA)), np.empty((T, nA, nA)))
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

    def run(self, kern: MeshKernels, u: np.ndarray, tangent: bool, scatter: str, out=None):
        """Force (n,) and csr data (nnz,) (empty without ``tangent``) at the displacement u.
        ``out``: a float64 (n,) array to write the force into (overwritten), else a new one."""
        if scatter not in SCATTERS:
            raise ValueError(f"scatter must be one of {SCATTERS}, got {scatter!r}")
        if out is None:
            force = np.zeros(self.n)
        else:
            if not (isinstance(out, np.ndarray) and out.shape == (self.n,) and out.dtype == np.float64
                    and out.flags.c_contiguous and out.flags.writeable):
                raise ValueError(f"out must be a writeable contiguous float64 array of shape ({self.n},)")
            force = out
            force.fill(0.0)
        data = np.zeros(self.nnz if tangent else 0)
        threads = numba.get_num_threads()
        one = threads > 1 and self.nE * self.nQ < SERIAL_BELOW          # see SERIAL_BELOW
        nchunk = 1 if one else min(_CHUNKS_PER_THREAD * threads, self.slots)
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
            for part, pk in zip(self.parts, (kern, kern._shear)):
                args = (u, self.dofs, part.G, part.F0, part.dV, part.flat, part.C, part.Cw, part.Cv, part.Cc,
                        tangent)
                out = (self.csr_map, force, data, self.nbad, self.first, self.det, self.energy_e)
                if scatter == "colour":
                    nbad, e = _pass_coloured(*args, self.order, self.colour_ptr, nchunk, *out, *self.work,
                                             self.fe, self.Ke)
                else:
                    nbad, e = _pass_serial(*args, nchunk, *out, *self.work, self.fe_all, self.Ke_all)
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


    def energy(self, kern: MeshKernels, u: np.ndarray) -> float:
        """Strain energy [J] at the displacement u, every part (main rule + shear) summed."""
        if self.energy_ok is None:                       # the law's psi must be E_v . C E_v / 2
            E = np.random.default_rng(1).standard_normal((3, 3)) * 1e-2
            E = E + E.T
            Ev = _voigt_strain(E)
            self.energy_ok = all(
                np.isclose(float(pk._law.energy_density(E)), 0.5 * Ev @ part.C @ Ev, rtol=1e-12, atol=0.0)
                for part, pk in zip(self.parts, (kern, kern._shear)))
            nchunk = _CHUNKS_PER_THREAD * numba.config.NUMBA_NUM_THREADS
            self.energy_partial = np.zeros(nchunk)
            self.energy_x = np.zeros((nchunk, self.nA, 3))
        if not self.energy_ok:
            return None
        if np.array_equal(u, self.last_u):                  # the last force pass was at this state
            return self.last_energy
        total = 0.0
        for part, pk in zip(self.parts, (kern, kern._shear)):
            _energy_pass(u, self.dofs, part.G, part.F0, part.dV, part.flat, part.C,
                         len(self.energy_partial), self.energy_partial, self.nbad, self.energy_x)
            if self.nbad.any():
                pk._check(pk.deformation_gradient(u=u, check=False))       # the numpy path's error
            total += float(self.energy_partial.sum())
        return total


def _raise_inversion(kern: MeshKernels, u, nbad, first, det):
    """Raise the numpy path's own ElementInversionError (same message, element and point):
    its check runs on the reference F. Should its det disagree in the last bit at det F ~ 0,
    the compiled path's own finding is raised in the same words."""
    kern._check(kern.deformation_gradient(u=u, check=False))
    bad = np.flatnonzero(nbad)
    e, p, d = int(bad[0]), int(first[bad[0]]), float(det[bad[0]])
    what = "non-finite state" if not np.isfinite(d) else f"det F = {d:.3g}"
    raise ElementInversionError(
        f"{kern.element.name} element {e} inverted ({what}) at quadrature point {p} "
        f"(parametric {np.round(kern.rule.points[p], 4).tolist()}); "
        f"{int(nbad.sum())} point(s) in {len(bad)} element(s)", element=e, point=p, det=d)


_PLANS: "weakref.WeakKeyDictionary[MeshKernels, _Plan]" = weakref.WeakKeyDictionary()


def plan(kernels: MeshKernels) -> _Plan:
    """The cached plan of ``kernels`` (made on first use: colouring, scatter map, buffers)."""
    if numba is None:
        raise RuntimeError("numba is not installed: the compiled kernels are unavailable, "
                           "use MeshKernels.elastic_force / force_and_tangent")
    p = _PLANS.get(kernels)
    if p is None:
        p = _PLANS[kernels] = _Plan(kernels)
    return p


def _displacement(kernels: MeshKernels, u) -> np.ndarray:
    u = np.ascontiguousarray(u, dtype=float)
    if u.shape != (kernels.n,):
        raise ValueError(f"coordinate vector must have shape ({kernels.n},), got {u.shape}")
    return u


# ------------------------------------------------------------------ public
def compiled_elastic_force(kernels: MeshKernels, u, *, scatter: str | None = None, out=None) -> np.ndarray:
    """Q_s = -dU/dq (n,) [N] at the displacement u = q - q0 (n,): equals
    ``kernels.elastic_force(u=u)`` (shear sub-kernel included). Raises
    ElementInversionError as the numpy path does. ``out``: a contiguous float64 (n,) array the
    force is written into (and returned): a call then allocates nothing that scales with the mesh."""
    p = plan(kernels)
    return p.run(kernels, _displacement(kernels, u), False, scatter or DEFAULT_SCATTER["force"], out)[0]


def compiled_strain_energy(kernels: MeshKernels, u) -> float | None:
    """U = int psi(E) dV [J] at the displacement u (n,): equals ``kernels.strain_energy(u=u)``
    for laws whose psi is E_v . C E_v / 2 (SVK, PlaneStressCorrectedSVK, VoigtPart), else None
    (the caller takes the numpy path). Allocates nothing that scales with the mesh."""
    p = plan(kernels)
    return p.energy(kernels, _displacement(kernels, u))


def compiled_force_and_tangent(kernels: MeshKernels, u, *, scatter: str | None = None
                               ) -> tuple[np.ndarray, sp.csr_matrix]:
    """(Q_s (n,) [N], K = -dQ_s/dq csr (n, n) [N/m]) at u = q - q0: equals
    ``kernels.force_and_tangent(u=u)``, in exactly its csr pattern (same indices, indptr)."""
    p = plan(kernels)
    force, data = p.run(kernels, _displacement(kernels, u), True, scatter or DEFAULT_SCATTER["tangent"])
    # copies of the pattern, as the numpy path: a caller may edit the matrix in place
    return force, sp.csr_matrix((data, p.indices.copy(), p.indptr.copy()), shape=(p.n, p.n))
