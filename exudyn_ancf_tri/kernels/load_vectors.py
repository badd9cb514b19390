"""Consistent generalized load vectors of a mesh: f = int N^T t (virtual work). numpy (the
follower pressure's per-call passes also compiled, :mod:`~exudyn_ancf_tri.kernels.follower_passes`).

A load t acting on the material points of a mesh does the virtual work
``delta W = int t . delta r = f . delta q`` through the element shape functions
``r = sum_a N_a x_a`` (x_a the element's nodal 3-vectors, global indices from
``mesh.element_dofs``), so its generalized load (n,) [N] over all mesh coordinates is

    point force F [N] at material point p:            f = N(p)^T F
    line load t [N/m of reference length]:            f = int_line N^T t |dX/ds| ds
    traction t [N/m^2 of reference mid-surface area]: f = int_A N^T t |X_1 x X_2| dA_straight
    pressure p [Pa], dead:                            f = -p int_A N^T (X_1 x X_2) dA_straight
    pressure p [Pa], follower:                        f(q) = -p int_A N^T (r_1 x r_2) dA_straight

Geometry: points, polylines and elements are given on the straight mesh (``mesh.straight``,
the flat or faceted configuration that defines each element, Sec. 7.1); lengths, areas and
normals are measured on the reference (stress-free, possibly curved) mid-surface X(x) =
r(q0, chi = 0), and the follower pressure on the current one, r(q, chi = 0). (x_1, x_2) are
orthonormal in-plane coordinates of each straight element along t1 = first side (v2 - v1)
and t2 = nw x t1, nw the unit director (Eq. 4; +z for counter-clockwise corners in the
xy plane), so X_1 x X_2 dA_straight = n dA_reference.

Sign convention (as Abaqus' P load): a positive pressure pushes against the mid-surface
normal n, force -p n dA; n is the reference normal X_1 x X_2 / |X_1 x X_2|, oriented
like the element director (for a plate in the xy plane with counter-clockwise corners +z;
for a mapped reference the normal the mesh stores as r_z, e.g. away from the axis of a
:func:`~exudyn_ancf_tri.meshes.reference_surfaces.cylindrical_panel`). A follower pressure uses the current
normal; its load stiffness ``K_p = df/dq`` is not symmetric.

Quadrature: surfaces use the symmetric degree-6 triangle rule (Table 2's 12 points) or
5 x 5 Gauss on parallelograms, exact for the cubic (bicubic) shape functions times a
constant traction on a flat reference; lines split every polyline segment at the element
boundaries it crosses and integrate each piece with 5-point Gauss (degree 9).

Every operator for a vector value is a csr matrix W (n, 3) with f = W @ value; the
pressure vectors are for p = 1 Pa (scale by p). Setup may loop over segments; the follower
pressure's force and stiffness, called per time step, run on tables and a sparse pattern
set up once: batched array operations over (element, point) in numpy, one loop in numba.
Units: SI (m, N, Pa).

Example::

    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=2)
    f = point_force(mesh, [0.3, 0.2, 0.0], [0, 0, -10.0])            # (n,) [N]
    f += pressure_load(mesh, 2e3)                                      # 2 kPa, dead
    F, M = resultant(mesh, f)                                          # total force, moment
    fp = FollowerPressure(mesh)                                        # 1 Pa on all elements
    f_q, K = fp.force_and_stiffness(q)                                 # (n,), csr (n, n) = df/dq
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.meshes.mesh import Mesh
from exudyn_ancf_tri.core.quadrature import gauss_legendre, triangle_rule
from exudyn_ancf_tri.kernels import follower_passes

#: tolerances of the point search, as in MeshKernels.locate: barycentric (or unit-square)
#: coordinates may be this far outside [0, 1], the normalized thickness coordinate this far off 0
INSIDE_TOL = 1e-10
PLANE_TOL = 1e-8


# ------------------------------------------------------------------ geometry
class _Geometry:
    """What the load integrals need of a mesh: element maps D (E, nvars, 3), scalar
    transformations T (E, A, A), element dofs (E, 3A) and the straight in-plane frames."""

    def __init__(self, mesh_or_kernels):
        mesh = getattr(mesh_or_kernels, "mesh", mesh_or_kernels)
        if not isinstance(mesh, Mesh):
            raise TypeError(f"expected a Mesh or MeshKernels, got {type(mesh_or_kernels).__name__}")
        self.mesh = mesh
        self.etype = etype = mesh.element
        if hasattr(mesh_or_kernels, "D") and hasattr(mesh_or_kernels, "T"):
            self.D, self.T = mesh_or_kernels.D, mesh_or_kernels.T
        else:
            self.D, _, self.T, _ = etype.element_geometry(mesh.corner_vertices(), mesh.thickness)
        self.dofs = mesh.element_dofs
        self.nE, self.nA, self.n = mesh.n_elements, etype.n_shape(), mesh.n_coordinates
        self.triangle = etype.cell == "triangle"
        v = mesh.corner_vertices()
        side1, side2 = v[:, 1] - v[:, 0], v[:, -1] - v[:, 0]
        normal = np.cross(side1, side2)                               # (E, 3), |.| = 2 area (tri)
        self.straight_area = np.linalg.norm(normal, axis=1) * (0.5 if self.triangle else 1.0)
        nw = normal / np.linalg.norm(normal, axis=1, keepdims=True)    # unit director
        self.t1 = side1 / np.linalg.norm(side1, axis=1, keepdims=True)
        self.t2 = np.cross(nw, self.t1)
        self.nw = nw
        self.x0 = mesh.q0[self.dofs].reshape(self.nE, self.nA, 3)     # reference nodal vectors

    # -------------------------------------------------------- affine parameters
    def parameters(self, x) -> np.ndarray:
        """Parametric coordinates (E, nvars) of one point x (3,) in every element's straight
        map, affine in x: (xi, eta, zeta, chi) for triangles, (u, v, chi) for quads (D is
        d(parametric)/dx, and corner 1 sits at (1, 0, 0, 0), resp. (0, 0, 0))."""
        v0 = self.mesh.corner_vertices()[:, 0]
        start = np.eye(self.D.shape[1])[0] if self.triangle else np.zeros(self.D.shape[1])
        return start + np.einsum("evj,ej->ev", self.D, np.asarray(x, float) - v0)

    def inside_values(self, p: np.ndarray) -> np.ndarray:
        """Values g (E, k) that are >= 0 inside the element: barycentric coordinates, or
        u, 1 - u, v, 1 - v; p (E, nvars) from :meth:`parameters`."""
        if self.triangle:
            return p[:, :3]
        return np.c_[p[:, 0], 1 - p[:, 0], p[:, 1], 1 - p[:, 1]]

    # ------------------------------------------------------------ tabulation
    def tabulate(self, elements, points) -> tuple[np.ndarray, np.ndarray]:
        """N (P, A) and dN/dx (P, A, 3) (straight coordinates) at material points:
        elements (P,), parametric points (P, nvars); one batched evaluation."""
        vals, ders = self.etype.tabulate(points)                       # (P, B), (nvars, P, B)
        T, D = self.T[elements], self.D[elements]                      # (P, B, A), (P, nvars, 3)
        N = np.einsum("pb,pba->pa", vals, T)
        dNdx = np.einsum("vpb,pvj,pba->paj", ders, D, T)
        return N, dNdx


def _geometry(obj) -> _Geometry:
    return obj if isinstance(obj, _Geometry) else _Geometry(obj)


def _vector(value, shape, what) -> np.ndarray:
    a = np.asarray(value, float)
    if a.shape != shape:
        raise ValueError(f"{what} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{what} must be finite, got {a.tolist()}")
    return a


def _operator(geo: _Geometry, elements, N, weights) -> sp.csr_matrix:
    """W (n, 3) with W[dof(e, a, i), i] = sum_p N_pa w_p over points p in element e."""
    rows = geo.dofs[elements].reshape(len(elements), geo.nA, 3)        # (P, A, 3)
    vals = np.broadcast_to((N * np.asarray(weights)[:, None])[:, :, None], rows.shape)
    cols = np.broadcast_to(np.arange(3), rows.shape)
    W = sp.coo_matrix((vals.ravel(), (rows.ravel(), cols.ravel())), shape=(geo.n, 3)).tocsr()
    W.sum_duplicates()
    W.eliminate_zeros()           # e.g. the other shape functions at a node: exactly zero
    return W


# ------------------------------------------------------------------ points
def locate_point(mesh_or_kernels, point, chi: float = 0.0) -> tuple[int, np.ndarray]:
    """(element, parametric coordinates (nvars,)) of a straight-mesh point (3,) [m] on the
    mid-surface, at thickness coordinate ``chi`` (-1 bottom, 0 mid-surface, +1 top). The
    first element containing it (fields are continuous, so any of those on a shared edge
    gives the same load). Raises ValueError outside the mesh."""
    geo = _geometry(mesh_or_kernels)
    x = _vector(point, (3,), "point")
    if not (np.isfinite(chi) and -1.0 <= chi <= 1.0):
        raise ValueError(f"thickness coordinate chi must lie in [-1, 1] (mid-surface 0), got {chi!r}")
    p = geo.parameters(x)
    inside = np.all(geo.inside_values(p) >= -INSIDE_TOL, axis=1) & (np.abs(p[:, -1]) < PLANE_TOL)
    hits = np.flatnonzero(inside)
    if not hits.size:
        raise ValueError(f"point {x.tolist()} lies in no element of the straight mesh")
    e = int(hits[0])
    pe = p[e].copy()
    pe[-1] = chi
    return e, pe


def point_load_operator(mesh_or_kernels, point, chi: float = 0.0) -> sp.csr_matrix:
    """W (n, 3): f = W @ F is the consistent load of a force F (3,) [N] at the material
    point ``point`` (3,) of the straight mid-surface [m], thickness coordinate ``chi`` in
    [-1, 1] (the point r = X + chi h/2 n of a straight fibre). Exact at nodes and anywhere
    in an element (not the linear weights of a position marker)."""
    geo = _geometry(mesh_or_kernels)
    e, p = locate_point(geo, point, chi)
    N, _ = geo.tabulate(np.array([e]), p[None])
    return _operator(geo, np.array([e]), N, np.ones(1))


def point_force(mesh_or_kernels, point, force, chi: float = 0.0) -> np.ndarray:
    """Consistent generalized load (n,) [N] of a force (3,) [N] at a material point."""
    return point_load_operator(mesh_or_kernels, point, chi) @ _vector(force, (3,), "force")


# ------------------------------------------------------------------ lines
def line_quadrature(mesh_or_kernels, polyline, n_gauss: int = 5):
    """Quadrature of a polyline of straight-mesh points (K, 3) [m] on the reference mid-surface.

    Each segment is split at the element boundaries it crosses; each piece, lying in one
    element, gets an ``n_gauss`` Gauss rule. Returns (elements (P,), parametric points
    (P, nvars), weights (P,) [m]: reference arc length |dX/ds| ds of each point). A segment
    must lie in the mid-surface of the straight mesh (on a faceted mesh put a polyline
    vertex on every fold); a part outside the mesh raises ValueError naming the segment.
    """
    geo = _geometry(mesh_or_kernels)
    P = np.asarray(polyline, float)
    if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
        raise ValueError(f"polyline must have shape (K >= 2, 3), got {P.shape}")
    if not np.all(np.isfinite(P)):
        raise ValueError("polyline has non-finite coordinates")
    if int(n_gauss) != n_gauss or n_gauss < 1:
        raise ValueError(f"n_gauss must be a positive integer, got {n_gauss!r}")
    gx, gw = gauss_legendre(int(n_gauss))
    size = max(np.ptp(geo.mesh.straight, axis=0).max(), 1e-300)
    els, pts, wts, segs = [], [], [], []
    for k in range(len(P) - 1):                    # setup only: one vectorized clip per segment
        a, b = P[k], P[k + 1]
        if np.linalg.norm(b - a) <= 1e-12 * size:
            raise ValueError(f"polyline segment {k} has zero length (points {k} and {k + 1} coincide)")
        pa, pb = geo.parameters(a), geo.parameters(b)                 # (E, nvars), affine in s
        g0, dg = geo.inside_values(pa), geo.inside_values(pb) - geo.inside_values(pa)
        in_plane = (np.abs(pa[:, -1]) < PLANE_TOL) & (np.abs(pb[:, -1]) < PLANE_TOL)
        lo, hi = _clip(g0, dg)
        cand = np.flatnonzero(in_plane & (hi - lo > 1e-12))
        breaks = np.unique(np.r_[0.0, 1.0, lo[cand], hi[cand]].clip(0, 1))
        breaks = breaks[np.r_[True, np.diff(breaks) > 1e-10]]
        breaks[-1] = 1.0
        for s0, s1 in zip(breaks[:-1], breaks[1:]):
            mid = 0.5 * (s0 + s1)
            ok = cand[(lo[cand] <= mid + 1e-10) & (hi[cand] >= mid - 1e-10)]
            if not ok.size:
                x = a + mid * (b - a)
                raise ValueError(f"polyline segment {k} ({a.tolist()} -> {b.tolist()}) leaves the straight "
                                 f"mesh near {np.round(x, 9).tolist()} (s = {mid:.3g} of the segment)")
            e = int(ok[0])
            s = s0 + (s1 - s0) * 0.5 * (gx + 1.0)                     # Gauss points in the piece
            p = pa[e][None] + s[:, None] * (pb[e] - pa[e])[None]
            p[:, -1] = 0.0                                            # on the mid-surface
            els.append(np.full(len(s), e))
            pts.append(p)
            wts.append(0.5 * (s1 - s0) * gw)
            segs.append(np.full(len(s), k))
    el, pt, w, seg = np.concatenate(els), np.vstack(pts), np.concatenate(wts), np.concatenate(segs)
    # reference length: dX/ds = sum_a x0_a (dN_a/dx . (b - a)) along the point's segment
    _, dNdx = geo.tabulate(el, pt)
    d = (P[1:] - P[:-1])[seg]                                          # (P, 3)
    dXds = np.einsum("pa,pai->pi", np.einsum("paj,pj->pa", dNdx, d), geo.x0[el])
    return el, pt, w * np.linalg.norm(dXds, axis=1)


def _clip(g0: np.ndarray, dg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interval [lo, hi] of s in [0, 1] where all g0 + s dg >= 0, per element (E,).
    Constraints parallel to the segment (|dg| tiny) need g0 >= -INSIDE_TOL (else empty)."""
    flat = np.abs(dg) <= 1e-13
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.where(flat, 0.0, -g0 / np.where(flat, 1.0, dg))
    lo = np.max(np.where(dg > 1e-13, root, 0.0), axis=1).clip(0, None)
    hi = np.min(np.where(dg < -1e-13, root, 1.0), axis=1).clip(None, 1)
    blocked = np.any(flat & (g0 < -INSIDE_TOL), axis=1)
    hi = np.where(blocked, -1.0, hi)
    return lo, hi


def line_load_operator(mesh_or_kernels, polyline, n_gauss: int = 5) -> sp.csr_matrix:
    """W (n, 3): f = W @ t is the consistent load of a uniform line load t (3,) [N per m
    of reference length] along a polyline (K, 3) of straight-mesh points (see
    :func:`line_quadrature`): an edge of the mesh or any path inside it."""
    geo = _geometry(mesh_or_kernels)
    el, pt, w = line_quadrature(geo, polyline, n_gauss)
    N, _ = geo.tabulate(el, pt)
    return _operator(geo, el, N, w)


def line_load(mesh_or_kernels, polyline, force_per_length, n_gauss: int = 5) -> np.ndarray:
    """Consistent generalized load (n,) [N] of a uniform line load (3,) [N/m] on a polyline."""
    return line_load_operator(mesh_or_kernels, polyline, n_gauss) @ _vector(
        force_per_length, (3,), "force_per_length")


def reference_length(mesh_or_kernels, polyline, n_gauss: int = 5) -> float:
    """Length [m] of a straight-mesh polyline mapped onto the reference mid-surface."""
    return float(line_quadrature(mesh_or_kernels, polyline, n_gauss)[2].sum())


# ------------------------------------------------------------------ surfaces
def element_set(mesh_or_kernels, elements, what: str = "elements") -> np.ndarray:
    """Validated element indices (S,): None = all; integer indices (unique, in range) or a
    boolean mask of length n_elements. An empty set is an error."""
    nE = getattr(mesh_or_kernels, "mesh", mesh_or_kernels).n_elements
    if elements is None:
        return np.arange(nE)
    e = np.asarray(elements)
    if e.dtype == bool:
        if e.shape != (nE,):
            raise ValueError(f"{what}: a boolean mask needs shape ({nE},), got {e.shape}")
        e = np.flatnonzero(e)
    else:
        e = np.atleast_1d(e)
        if e.ndim != 1:
            raise ValueError(f"{what} must be a 1D list of element indices, got shape {e.shape}")
        if e.size and not np.issubdtype(e.dtype, np.integer):
            if not (np.issubdtype(e.dtype, np.floating) and np.all(np.isfinite(e)) and np.all(e == np.round(e))):
                raise ValueError(f"{what} must be integer element indices, got {e[:10].tolist()}")
            e = e.astype(np.int64)
    if e.size == 0:
        raise ValueError(f"{what}: no elements selected (an empty set carries no load)")
    bad = e[(e < 0) | (e >= nE)]
    if bad.size:
        raise ValueError(f"{what}: element index out of range 0..{nE - 1}: {bad[:10].tolist()}")
    uniq, counts = np.unique(e, return_counts=True)
    if np.any(counts > 1):
        raise ValueError(f"{what}: element(s) {uniq[counts > 1][:10].tolist()} listed twice")
    return e.astype(np.int64)


def surface_rule(etype, degree: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """In-plane rule on the mid-surface (chi = 0): parametric points (Q, nvars) and weights
    (Q,) with int_element f dA_straight = area_e * sum_q 2 w_q f_q (triangles, the symmetric
    rule exact to ``degree``, default 6) or area_e * sum_q w_q f_q (parallelograms, Gauss
    with ceil((degree + 1) / 2) points per direction, default 5 x 5)."""
    if etype.cell == "triangle":
        bary, w = triangle_rule(6 if degree is None else int(degree))
        return np.c_[bary, np.zeros(len(bary))], 2.0 * w
    n = 5 if degree is None else int(np.ceil((int(degree) + 1) / 2))
    x, wx = gauss_legendre(n)
    u, wu = (x + 1) / 2, wx / 2
    U, V = np.meshgrid(u, u, indexing="ij")
    return np.c_[U.ravel(), V.ravel(), np.zeros(U.size)], np.outer(wu, wu).ravel()


class SurfaceQuadrature:
    """Mid-surface quadrature of an element set, tabulated once.

    elements (S,); N (S, Q, A); G1, G2 (S, Q, A): dN/dx_1, dN/dx_2 along the straight
    in-plane frame (t1, t2); wA (S, Q): straight area weights [m^2]; dofs (S, 3A);
    c0 (S, Q, 3) = X_1 x X_2 of the reference: n dA_reference / dA_straight.
    """

    def __init__(self, mesh_or_kernels, elements=None, degree: int | None = None):
        geo = self.geo = _geometry(mesh_or_kernels)
        self.elements = el = element_set(geo.mesh, elements)
        pts, w = surface_rule(geo.etype, degree)
        S, Q = len(el), len(w)
        N, dNdx = geo.tabulate(np.repeat(el, Q), np.tile(pts, (S, 1)))
        self.N = N.reshape(S, Q, geo.nA)
        dNdx = dNdx.reshape(S, Q, geo.nA, 3)
        self.G1 = np.einsum("eqaj,ej->eqa", dNdx, geo.t1[el])
        self.G2 = np.einsum("eqaj,ej->eqa", dNdx, geo.t2[el])
        self.wA = geo.straight_area[el, None] * w[None]
        self.dofs = geo.dofs[el]
        self.c0 = self.tangent_cross(geo.x0[el])

    def tangent_cross(self, x) -> np.ndarray:
        """r_1 x r_2 (S, Q, 3) of element nodal vectors x (S, A, 3)."""
        r1 = np.einsum("eqa,eai->eqi", self.G1, x)
        r2 = np.einsum("eqa,eai->eqi", self.G2, x)
        return np.cross(r1, r2)

    def integrate(self, values) -> np.ndarray:
        """Assembled int N^T v dA_straight (n,) of point values v (S, Q, 3)."""
        fe = np.einsum("eq,eqa,eqi->eai", self.wA, self.N, values)
        return np.bincount(self.dofs.ravel(), fe.ravel(), minlength=self.geo.n)


def reference_area(mesh_or_kernels, elements=None, degree: int | None = None) -> float:
    """Area [m^2] of the reference mid-surface of an element set (default all)."""
    sq = SurfaceQuadrature(mesh_or_kernels, elements, degree)
    return float(np.sum(sq.wA * np.linalg.norm(sq.c0, axis=-1)))


def traction_operator(mesh_or_kernels, elements=None, degree: int | None = None) -> sp.csr_matrix:
    """W (n, 3): f = W @ t is the consistent load of a uniform traction t (3,) [N per m^2
    of reference mid-surface area, global axes] on an element set (default all)."""
    sq = SurfaceQuadrature(mesh_or_kernels, elements, degree)
    dA = sq.wA * np.linalg.norm(sq.c0, axis=-1)                           # (S, Q) reference area
    S, Q, A = sq.N.shape
    return _operator(sq.geo, np.repeat(sq.elements, Q), sq.N.reshape(S * Q, A), dA.ravel())


def traction_load(mesh_or_kernels, traction, elements=None, degree: int | None = None) -> np.ndarray:
    """Consistent generalized load (n,) [N] of a uniform traction (3,) [Pa] on an element set."""
    return traction_operator(mesh_or_kernels, elements, degree) @ _vector(traction, (3,), "traction")


def pressure_load(mesh_or_kernels, pressure: float = 1.0, elements=None, degree: int | None = None) -> np.ndarray:
    """Consistent generalized load (n,) [N] of a dead pressure p [Pa] (default 1 Pa) on an
    element set: f = -p int N^T n dA over the reference mid-surface (positive p pushes
    against the normal n; see the module docstring)."""
    p = _vector(pressure, (), "pressure")
    sq = SurfaceQuadrature(mesh_or_kernels, elements, degree)
    return -float(p) * sq.integrate(sq.c0)


class FollowerPressure:
    """Pressure along the current mid-surface normal, per 1 Pa, with its load stiffness.

        f(q) = -int N^T (r_1 x r_2) dA_straight       (n_out,) [N per Pa]
        K(q) = df/dq                                  csr (n_out, n_out) [N/m per Pa], not symmetric

    r_1, r_2: current mid-surface tangents along the straight in-plane frame, so
    (r_1 x r_2) dA_straight = n da on the current surface; at q = q0 it is the dead
    pressure. Scale both by the pressure p [Pa].

    coordinates: optional ordered mesh coordinate indices (m,) that the output uses (e.g. an
    Exudyn object's coordinates); element coordinates not listed are held at the state given
    (pinned) and get no rows or columns. Default: all n mesh coordinates. reference: the
    coordinates (n,) that :meth:`force_displacement` / :meth:`stiffness_displacement` add their
    displacements u (n_out,) of the output coordinates to (pinned ones held there); default
    mesh.q0. backend: "auto" (default: the kernels' backend or EXUDYN_ANCF_TRI_BACKEND),
    "compiled" or "numpy" (the reference), see :mod:`~exudyn_ancf_tri.kernels.follower_passes`.
    Tables and the sparse pattern are set up once; a call allocates its result only.
    """

    def __init__(self, mesh_or_kernels, elements=None, degree: int | None = None, coordinates=None,
                 reference=None, backend: str | None = None):
        sq = self.quadrature = SurfaceQuadrature(mesh_or_kernels, elements, degree)
        n = sq.geo.n
        self.coordinates = np.arange(n) if coordinates is None else np.asarray(coordinates, np.int64)
        local = np.full(n, -1, np.int64)
        local[self.coordinates] = np.arange(len(self.coordinates))
        self.n_out = m = len(self.coordinates)
        S, Q, A = sq.N.shape
        ref = sq.geo.mesh.q0 if reference is None else np.asarray(reference, float)
        if ref.shape != (n,):
            raise ValueError(f"reference must have shape ({n},), got {ref.shape}")
        rows = local[sq.dofs].reshape(S, A, 3)
        self.passes = follower_passes.FollowerPasses(sq.G1, sq.G2, sq.wA[..., None] * sq.N, rows, m,
                                                     follower_passes.follower_backend(mesh_or_kernels, backend))
        self.backend, self.nnz = self.passes.backend, self.passes.nnz
        # gathers: absolute q (n,) through the element dofs onto zero; displacements u (m,),
        # extended by one zero (index m: pinned), onto the reference nodal vectors
        self._dofs, self._zero = np.ascontiguousarray(sq.dofs.reshape(S, A, 3)), np.zeros((S, A, 3))
        self._xref, self._ulocal = ref[sq.dofs].reshape(S, A, 3), np.where(rows >= 0, rows, m)
        self._ue = np.zeros(m + 1)

    def force(self, q) -> np.ndarray:
        """f(q) (n_out,) [N per Pa] at absolute mesh coordinates q (n,)."""
        return self.passes.force(self._zero, self._absolute(q), self._dofs, 1.0, np.empty(self.n_out))

    def stiffness(self, q) -> sp.csr_matrix:
        """K = df/dq (n_out, n_out) [N/m per Pa] at q (n,); fixed pattern."""
        return self.passes.stiffness(self._zero, self._absolute(q), self._dofs, 1.0)

    def force_and_stiffness(self, q) -> tuple[np.ndarray, sp.csr_matrix]:
        """(f(q), K(q)) as :meth:`force` and :meth:`stiffness`."""
        return self.force(q), self.stiffness(q)

    def force_displacement(self, u, scale: float = 1.0, out=None) -> np.ndarray:
        """scale f (n_out,) [N per Pa times scale] at reference + u, u (n_out,) the displacements
        of the output coordinates (an array or a list: copied into a reused buffer), written into
        ``out`` (n_out,) float64 if given (Exudyn's force callback: then nothing that scales with
        the mesh is allocated on the compiled path)."""
        if out is None:
            out = np.empty(self.n_out)
        elif not (isinstance(out, np.ndarray) and out.shape == (self.n_out,) and out.dtype == np.float64
                  and out.flags.c_contiguous and out.flags.writeable):
            raise ValueError(f"out must be a writeable contiguous float64 array of shape ({self.n_out},)")
        self._ue[:-1] = u                                           # checks the length
        return self.passes.force(self._xref, self._ue, self._ulocal, scale, out)

    def stiffness_displacement(self, u, scale: float = 1.0) -> sp.csr_matrix:
        """scale K (n_out, n_out) [N/m per Pa times scale] at reference + u (see :meth:`force_displacement`)."""
        self._ue[:-1] = u
        return self.passes.stiffness(self._xref, self._ue, self._ulocal, scale)

    def _absolute(self, q) -> np.ndarray:
        q = np.asarray(q, float)
        if q.shape != (self.quadrature.geo.n,):
            raise ValueError(f"coordinate vector must have shape ({self.quadrature.geo.n},), got {q.shape}")
        return q


# ------------------------------------------------------------------ resultants
def resultant(mesh: Mesh, f, q=None, point=(0.0, 0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """Total force (3,) [N] and moment (3,) [N m] about ``point`` of a generalized load
    f (n,) in configuration q (default the reference q0): the virtual work of a rigid
    translation c (delta r = c: positions move, gradients do not) and of a rigid
    rotation theta (delta position = theta x (r - point), delta gradient = theta x g)."""
    mesh = getattr(mesh, "mesh", mesh)
    f = np.asarray(f, float)
    q = mesh.q0 if q is None else np.asarray(q, float)
    if f.shape != (mesh.n_coordinates,) or q.shape != (mesh.n_coordinates,):
        raise ValueError(f"f and q must have shape ({mesh.n_coordinates},), got {f.shape}, {q.shape}")
    fs, xs = f.reshape(-1, 3), q.reshape(-1, 3).copy()
    pos = mesh.offsets[:-1]
    xs[pos] -= np.asarray(point, float)
    return fs[pos].sum(axis=0), np.cross(xs, fs).sum(axis=0)
