"""Compiled (numba) Kelvin-Voigt jacobian J = a K + b D in one element pass.

Exudyn's jacobian callback needs only J = fODE2 (-df/du) + fODE2_t (-df/dv) of the viscoelastic
force of :mod:`~exudyn_ancf_tri.kernels.compiled_viscous` (a = fODE2, b = fODE2_t). For the laws of the
compiled path (S = C E_v, C0 = C), with B = dE_v/du = B(F) and Bdot = B(Fdot) (linear in F):

    J_e = sum_q B^T dV C [(a + b eta) B + a eta Bdot] + a (G_a . S_total G_b) I3
        = sum_(v,q) s_v R1[(a,i), (v,q)] R2[(b,j), (v,q)] + a (G_a . S_total G_b) delta_ij

with C = Lt^T diag(s) Lt (:func:`~exudyn_ancf_tri.kernels.compiled_passes.voigt_factor`),
R1 = sqrt(dV) Lt B(F) and R2 = sqrt(dV) Lt B(F'), F' = (a + b eta) F + a eta Fdot: one
non-symmetric Gram product of rows along the quadrature points (:func:`gram_full`; on an element at
rest R2 = (a + b eta) R1 and only the upper block triangle is computed, mirrored), scattered
straight into one csr data array in the kernels' fixed pattern. The numpy reference is
``a K + b D`` of ``viscoelastic_force_and_tangents``
(:meth:`~exudyn_ancf_tri.kernels.viscous.KelvinVoigtMixin.viscoelastic_jacobian`). The assumed-strain
kernels' pass is in :mod:`~exudyn_ancf_tri.kernels.compiled_assumed_jacobian`.
"""
from __future__ import annotations

import weakref

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import compiled
from exudyn_ancf_tri.kernels.compiled import CHUNKS_PER_THREAD
from exudyn_ancf_tri.kernels.compiled_passes import njit, numba, prange


@njit(fastmath={"reassoc", "contract"})
def gram_full(nA, R1, R2, kp, sym, Gq, SG, Ke):
    """Ke[3a+i, 3b+j] = R1[3a+i] . R2[3b+j] (columns < kp added, the rest subtracted)
    + delta_ij Gq[a] . SG[b], all blocks (a, b) (3 x 3 tiles, nine sums in registers); with ``sym``
    (R2 a multiple of R1: Ke symmetric) the blocks b >= a only, each mirrored to (b, a)."""
    K, K3 = R1.shape[1], Gq.shape[1]
    for a in range(nA):
        r = 3 * a
        x0, x1, x2, ga = R1[r], R1[r + 1], R1[r + 2], Gq[a]
        for b in range(a if sym else 0, nA):
            c = 3 * b
            y0, y1, y2, sg = R2[c], R2[c + 1], R2[c + 2], SG[b]
            a00 = a01 = a02 = a10 = a11 = a12 = a20 = a21 = a22 = 0.0
            for k in range(kp):
                u0, u1, u2, v0, v1, v2 = x0[k], x1[k], x2[k], y0[k], y1[k], y2[k]
                a00 += u0 * v0
                a01 += u0 * v1
                a02 += u0 * v2
                a10 += u1 * v0
                a11 += u1 * v1
                a12 += u1 * v2
                a20 += u2 * v0
                a21 += u2 * v1
                a22 += u2 * v2
            for k in range(kp, K):                             # an indefinite C's negative part
                u0, u1, u2, v0, v1, v2 = x0[k], x1[k], x2[k], y0[k], y1[k], y2[k]
                a00 -= u0 * v0
                a01 -= u0 * v1
                a02 -= u0 * v2
                a10 -= u1 * v0
                a11 -= u1 * v1
                a12 -= u1 * v2
                a20 -= u2 * v0
                a21 -= u2 * v1
                a22 -= u2 * v2
            kg = 0.0
            for k in range(K3):
                kg += ga[k] * sg[k]
            if sym and b == a:                                 # the block's upper triangle, mirrored
                a10, a20, a21 = a01, a02, a12
            Ke[r, c], Ke[r, c + 1], Ke[r, c + 2] = a00 + kg, a01, a02
            Ke[r + 1, c], Ke[r + 1, c + 1], Ke[r + 1, c + 2] = a10, a11 + kg, a12
            Ke[r + 2, c], Ke[r + 2, c + 1], Ke[r + 2, c + 2] = a20, a21, a22 + kg
            if sym:
                Ke[c, r], Ke[c + 1, r], Ke[c + 2, r] = a00 + kg, a01, a02
                Ke[c, r + 1], Ke[c + 1, r + 1], Ke[c + 2, r + 1] = a10, a11 + kg, a12
                Ke[c, r + 2], Ke[c + 1, r + 2], Ke[c + 2, r + 2] = a20, a21, a22 + kg


@njit()
def scatter_matrix(e, csr_map, Ke, data):
    """Add element e's whole Ke (3A, 3A) to the csr data, row by row."""
    m = Ke.shape[0]
    for r in range(m):
        row, k = csr_map[e, r], Ke[r]
        for c in range(m):
            data[row[c]] += k[c]


@njit(fastmath={"reassoc", "contract"})
def fill_rows(nQ, nA, off, npos, Phi, Gq, Bq):
    """Bq[(a,i), off[v] + q] = sum_J G_aJ Phi[i, v, J, q] (zeros in the padding), as in
    :func:`~exudyn_ancf_tri.kernels.compiled_passes.element_tangent`."""
    R, width = off.shape[0], Bq.shape[1]
    kp = off[npos] if npos < R else width
    for a in range(nA):
        g0, g1, g2 = Gq[a, 0:nQ], Gq[a, nQ:2 * nQ], Gq[a, 2 * nQ:3 * nQ]
        for i in range(3):
            row = Bq[3 * a + i]
            for k in range(npos * nQ, kp):
                row[k] = 0.0
            for k in range(kp + (R - npos) * nQ, width):
                row[k] = 0.0
            for v in range(R):
                seg = row[off[v]:off[v] + nQ]
                p0, p1, p2 = Phi[i, v, 0], Phi[i, v, 1], Phi[i, v, 2]
                for q in range(nQ):
                    seg[q] = g0[q] * p0[q] + g1[q] * p1[q] + g2[q] * p2[q]
    return kp


@njit(fastmath={"reassoc", "contract"})
def element_jacobian(e, u, v, dofs, G, F0, dV, flat, Ct, ci, Lt, off, npos, eta, a, b, rate_tol,
                     x, xd, Phi, Phi2, Sq, Gq, Bq, Bq2, SG, Ke):
    """Element e's J_e = a K_e + b D_e (3A, 3A) whole, overwritten (module docstring). G: the kernels'
    G transposed (E, Q, 3, A); F0 (E, Q, 3, 3); dV (E, Q); C = Ct[c] = Lt[c]^T diag(+-1) Lt[c] at point q,
    c = ci[e, q] (Ct (P, 6, 6), Lt (P, R, 6), npos, off as in compiled_passes.element_force_tangent).
    Work: x, xd (A, 3), Phi, Phi2 (3, R, 3, Q), Sq (6, Q), Gq / SG (A, 3Q rounded
    up to 4, zeros after 3Q), Bq, Bq2 (3A, width). Returns (points with det F <= 0 or non-finite,
    the first such point, its det F). rate_tol: below eta max |Fdot| the element's rate term is dropped
    (R2 = c1 R1, a symmetric Gram product; :func:`compiled_viscoelastic_jacobian`)."""
    nQ, nA = G.shape[1], G.shape[3]
    rate = 0.0
    moving = False                                             # v == 0 on the element: R2 = c1 R1
    for p in range(nA):
        for i in range(3):
            x[p, i] = u[dofs[e, 3 * p + i]]
            xd[p, i] = v[dofs[e, 3 * p + i]]
            moving = moving or xd[p, i] != 0.0
    c1, c2 = a + b * eta, a * eta
    nbad, first, det_first = 0, -1, 0.0
    for q in range(nQ):
        g = G[e, q]
        w = dV[e, q]
        c = ci[e, q]                                           # this point's C = Ct[c] and factor Lt[c]
        h00 = h01 = h02 = h10 = h11 = h12 = h20 = h21 = h22 = 0.0
        d00 = d01 = d02 = d10 = d11 = d12 = d20 = d21 = d22 = 0.0
        for p in range(nA):
            x0, x1, x2 = x[p, 0], x[p, 1], x[p, 2]
            g0, g1, g2 = g[0, p], g[1, p], g[2, p]
            h00 += x0 * g0
            h01 += x0 * g1
            h02 += x0 * g2
            h10 += x1 * g0
            h11 += x1 * g1
            h12 += x1 * g2
            h20 += x2 * g0
            h21 += x2 * g1
            h22 += x2 * g2
        if moving:
            for p in range(nA):
                y0, y1, y2 = xd[p, 0], xd[p, 1], xd[p, 2]
                g0, g1, g2 = g[0, p], g[1, p], g[2, p]
                d00 += y0 * g0
                d01 += y0 * g1
                d02 += y0 * g2
                d10 += y1 * g0
                d11 += y1 * g1
                d12 += y1 * g2
                d20 += y2 * g0
                d21 += y2 * g1
                d22 += y2 * g2
            rate = max(rate, abs(d00), abs(d01), abs(d02), abs(d10), abs(d11), abs(d12), abs(d20), abs(d21),
                       abs(d22))
        if flat:                                               # F0 = I: a plate in the xy plane
            f00, f01, f02, f10, f11, f12, f20, f21, f22 = (1.0 + h00, h01, h02, h10, 1.0 + h11, h12,
                                                           h20, h21, 1.0 + h22)
            r00, r01, r02, r10, r11, r12, r20, r21, r22 = h00, h01, h02, h10, h11, h12, h20, h21, h22
        else:                                                  # F = F0 + H, R = F0^T H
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
        det = (f00 * (f11 * f22 - f12 * f21) - f01 * (f10 * f22 - f12 * f20)   # as kernels.det3
               + f02 * (f10 * f21 - f11 * f20))
        if not det > 0:                                        # catches NaN too
            if first < 0:
                first, det_first = q, det
            nbad += 1
        # T = E_v + eta Edot_v (engineering shears), S = a dV C T (the geometric part's stress, a in)
        t0 = r00 + 0.5 * (h00 * h00 + h10 * h10 + h20 * h20) + eta * (f00 * d00 + f10 * d10 + f20 * d20)
        t1 = r11 + 0.5 * (h01 * h01 + h11 * h11 + h21 * h21) + eta * (f01 * d01 + f11 * d11 + f21 * d21)
        t2 = r22 + 0.5 * (h02 * h02 + h12 * h12 + h22 * h22) + eta * (f02 * d02 + f12 * d12 + f22 * d22)
        t3 = (r12 + r21 + (h01 * h02 + h11 * h12 + h21 * h22)
              + eta * (f01 * d02 + f11 * d12 + f21 * d22 + f02 * d01 + f12 * d11 + f22 * d21))
        t4 = (r02 + r20 + (h00 * h02 + h10 * h12 + h20 * h22)
              + eta * (f00 * d02 + f10 * d12 + f20 * d22 + f02 * d00 + f12 * d10 + f22 * d20))
        t5 = (r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)
              + eta * (f00 * d01 + f10 * d11 + f20 * d21 + f01 * d00 + f11 * d10 + f21 * d20))
        aw = a * w
        for k in range(6):
            Sq[k, q] = aw * (Ct[c, k, 0] * t0 + Ct[c, k, 1] * t1 + Ct[c, k, 2] * t2 + Ct[c, k, 3] * t3
                             + Ct[c, k, 4] * t4 + Ct[c, k, 5] * t5)
        # Phi[i, r, J] = sqrt(dV) sum_I F_iI Lt[r, (IJ)]; Phi2 the same of F' = c1 F + c2 Fdot
        sw = np.sqrt(w)
        for r in range(Lt.shape[1]):                           # the rows of Lt[c] (R, 6)
            l0, l1, l2, l3, l4, l5 = Lt[c, r, 0], Lt[c, r, 1], Lt[c, r, 2], Lt[c, r, 3], Lt[c, r, 4], Lt[c, r, 5]
            for i in range(3):
                if i == 0:
                    b0, b1, b2, e0, e1, e2 = f00, f01, f02, d00, d01, d02
                elif i == 1:
                    b0, b1, b2, e0, e1, e2 = f10, f11, f12, d10, d11, d12
                else:
                    b0, b1, b2, e0, e1, e2 = f20, f21, f22, d20, d21, d22
                p0 = sw * (b0 * l0 + b1 * l5 + b2 * l4)
                p1 = sw * (b0 * l5 + b1 * l1 + b2 * l3)
                p2 = sw * (b0 * l4 + b1 * l3 + b2 * l2)
                Phi[i, r, 0, q], Phi[i, r, 1, q], Phi[i, r, 2, q] = p0, p1, p2
                if moving:
                    Phi2[i, r, 0, q] = c1 * p0 + c2 * sw * (e0 * l0 + e1 * l5 + e2 * l4)
                    Phi2[i, r, 1, q] = c1 * p1 + c2 * sw * (e0 * l5 + e1 * l1 + e2 * l3)
                    Phi2[i, r, 2, q] = c1 * p2 + c2 * sw * (e0 * l4 + e1 * l3 + e2 * l2)
                else:
                    Phi2[i, r, 0, q], Phi2[i, r, 1, q], Phi2[i, r, 2, q] = c1 * p0, c1 * p1, c1 * p2
        for p in range(nA):
            Gq[p, q], Gq[p, nQ + q], Gq[p, 2 * nQ + q] = g[0, p], g[1, p], g[2, p]
    if moving and eta * rate < rate_tol:                       # slow: R2 = c1 R1 (rate term dropped)
        moving = False
        for i in range(3):
            for r in range(Lt.shape[1]):
                for J in range(3):
                    for q in range(nQ):
                        Phi2[i, r, J, q] = c1 * Phi[i, r, J, q]
    kp = fill_rows(nQ, nA, off, npos, Phi, Gq, Bq)
    fill_rows(nQ, nA, off, npos, Phi2, Gq, Bq2)
    s0, s1, s2, s3, s4, s5 = Sq[0], Sq[1], Sq[2], Sq[3], Sq[4], Sq[5]
    for p in range(nA):                                        # SG[b, J nQ + q] = (a S dV G_b)_J
        sg = SG[p]
        g0, g1, g2 = Gq[p, 0:nQ], Gq[p, nQ:2 * nQ], Gq[p, 2 * nQ:3 * nQ]
        for q in range(nQ):
            sg[q] = s0[q] * g0[q] + s5[q] * g1[q] + s4[q] * g2[q]
            sg[nQ + q] = s5[q] * g0[q] + s1[q] * g1[q] + s3[q] * g2[q]
            sg[2 * nQ + q] = s4[q] * g0[q] + s3[q] * g1[q] + s2[q] * g2[q]
    gram_full(nA, Bq, Bq2, kp, not moving, Gq, SG, Ke)
    return nbad, first, det_first


@njit(parallel=True)
def jacobian_pass(u, v, dofs, G, F0, dV, flat, Ct, ci, Lt, off, npos, eta, a, b, rate_tol, order, colour_ptr, nchunk,
                  csr_map, data, nbad, first, det_first, x, xd, Phi, Phi2, Sq, Gq, Bq, Bq2, SG, Ke):
    """All elements, one colour at a time, nchunk chunks per colour, each scattering straight into
    data (nnz,) (race-free: no two elements of a colour share a coordinate). Work buffers: a leading
    chunk axis. Returns the number of points with det F <= 0 or non-finite."""
    for col in range(colour_ptr.shape[0] - 1):
        lo, hi = colour_ptr[col], colour_ptr[col + 1]
        nc = min(nchunk, hi - lo)
        for t in prange(nc):
            for k in range(lo + (hi - lo) * t // nc, lo + (hi - lo) * (t + 1) // nc):
                e = order[k]
                nbad[e], first[e], det_first[e] = element_jacobian(
                    e, u, v, dofs, G, F0, dV, flat, Ct, ci, Lt, off, npos, eta, a, b, rate_tol,
                    x[t], xd[t], Phi[t], Phi2[t], Sq[t], Gq[t], Bq[t], Bq2[t], SG[t], Ke[t])
                scatter_matrix(e, csr_map, Ke[t], data)
    bad = 0
    for e in range(nbad.shape[0]):
        bad += nbad[e]
    return bad


@njit()
def jacobian_pass_one_thread(u, v, dofs, G, F0, dV, flat, Ct, ci, Lt, off, npos, eta, a, b, rate_tol, csr_map, data,
                             nbad, first, det_first, x, xd, Phi, Phi2, Sq, Gq, Bq, Bq2, SG, Ke):
    """:func:`jacobian_pass` on one thread, elements in order (small meshes,
    :data:`~exudyn_ancf_tri.kernels.compiled.SERIAL_BELOW`)."""
    bad = 0
    for e in range(dofs.shape[0]):
        nbad[e], first[e], det_first[e] = element_jacobian(
            e, u, v, dofs, G, F0, dV, flat, Ct, ci, Lt, off, npos, eta, a, b, rate_tol,
            x[0], xd[0], Phi[0], Phi2[0], Sq[0], Gq[0], Bq[0], Bq2[0], SG[0], Ke[0])
        scatter_matrix(e, csr_map, Ke[0], data)
        bad += nbad[e]
    return bad


def _part_buffers(part, T: int, nA: int) -> tuple:
    """Per-slot work buffers of :func:`element_jacobian` for one plan part."""
    nQ, R, m = part.G.shape[1], part.Lt.shape[1], 3 * nA
    k3 = -(-3 * nQ // 4) * 4
    return (np.empty((T, nA, 3)), np.empty((T, nA, 3)), np.empty((T, 3, R, 3, nQ)), np.empty((T, 3, R, 3, nQ)),
            np.empty((T, 6, nQ)), np.zeros((T, nA, k3)), np.empty((T, m, part.width)),
            np.empty((T, m, part.width)), np.zeros((T, nA, k3)), np.empty((T, m, m)))


_BUFFERS = weakref.WeakKeyDictionary()            # MeshKernels -> [buffers of each part]


def compiled_viscoelastic_jacobian(kernels, u, v, eta: float, a: float, b: float, rate_tol: float = 0.0
                                   ) -> sp.csr_matrix:
    """J = a K + b D csr (n, n) of :func:`~exudyn_ancf_tri.kernels.compiled_viscous.compiled_viscoelastic_force_and_tangents`
    (K = -dQ/du, D = -dQ/dv) at the displacement u (n,) and coordinate velocities v (n,), eta [s],
    in the kernels' fixed csr pattern: one element pass, one data array (the matrix's own). rate_tol > 0:
    an element with eta max |Fdot| < rate_tol drops its rate term a eta B^T C Bdot (the numpy
    ``viscoelastic_jacobian(..., rate_tol=)`` alike)."""
    p = compiled.plan(kernels)
    u = np.ascontiguousarray(u, dtype=float)
    v = np.ascontiguousarray(v, dtype=float)
    for name, arr in (("coordinate", u), ("velocity", v)):
        if arr.shape != (p.n,):
            raise ValueError(f"{name} vector must have shape ({p.n},), got {arr.shape}")
    buffers = _BUFFERS.get(kernels)
    if buffers is None:
        buffers = _BUFFERS[kernels] = [_part_buffers(part, p.slots, p.nA) for part in p.parts]
    data = np.zeros(p.nnz)
    threads = numba.get_num_threads()
    one = threads == 1 or p.nE * p.nQ < compiled.SERIAL_BELOW
    nchunk = min(CHUNKS_PER_THREAD * threads, p.slots)
    previous = numba.set_parallel_chunksize(1)
    try:
        for part, pk, work in zip(p.parts, (kernels, kernels.shear_kernels), buffers):
            args = (u, v, p.dofs, part.G, part.F0, part.dV, part.flat, part.Ct, part.ci, part.Lt, part.off,
                    part.npos, float(eta), float(a), float(b), float(rate_tol))
            out = (p.csr_map, data, p.nbad, p.first, p.det)
            if one:
                nbad = jacobian_pass_one_thread(*args, *out, *work)
            else:
                nbad = jacobian_pass(*args, p.order, p.colour_ptr, nchunk, *out, *work)
            if nbad:
                from exudyn_ancf_tri.kernels.compiled_viscous import raise_inversion
                raise_inversion(pk, u, p)
    finally:
        numba.set_parallel_chunksize(previous)
    return sp.csr_matrix((data, p.indices.copy(), p.indptr.copy()), shape=(p.n, p.n))
