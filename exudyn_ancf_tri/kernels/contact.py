"""Penalty contact of a plate with rigid obstacles fixed in space: contact points, the
penalty law and its analytic jacobian (numpy and scipy.sparse; no exudyn).

Contact points (:func:`contact_points`) are material points of the plate: every mesh node
(corners, and the centroid or mid-side nodes where the element has them), optionally with
element centroids or edge midpoints, or (``"quadrature"``) the points of an area rule in every
element with their weights' areas (a uniform pressure then loads the plate consistently), each on the bottom (chi = -1), top (chi = +1) or both
faces of the plate (default ``side="both"``: a plate lying on the ground touches with its
bottom face, an obstacle pressing from above meets the top face; the face away from an
obstacle is h away from it and stays inactive). A point's position is linear in the mesh
coordinates through its element's shape functions: x = W q with one constant csr W (3P, n).
Each point carries a tributary area A_p: every element's reference area is split equally
over its points on one face (so each face's areas sum to the plate's area).

Penalty law per point (:func:`penalty_forces`), with g the obstacle's signed distance, n its
outward normal, pen = max(-g, 0), gdot = n . v:

- elastic normal force f_e(pen) = k (pen - delta0 / 2) beyond pen = delta0, and the C1 onset
  k pen^2 / (2 delta0) below it (potential U = k pen^3 / (6 delta0), resp. k (pen^2 - delta0 pen
  + delta0^2 / 3) / 2): f_e = -dU/dx, the normal part is conservative;
- damping -d w(pen) gdot with the ramp w = min(pen / delta_d, 1), capped at ``cap`` (1) times f_e:
  F = f_e + min(-d w gdot, cap f_e). The cap keeps the damping force from jumping in at first touch
  (it grows with f_e from zero), which the ramp alone did only when it was deep: with delta_d =
  delta0 = 1e-5 m and no cap every implicit step of first impact failed (the drop below, k_a from
  1e7 to 9e8 N/m^3, full Newton too); the earlier defaults ramped over 1e-2 h, so that a plate at
  rest (1e-4 h in) kept 1-5 % of its damping and went on rocking on its springs (7.7-8 Newton
  iterations a step at rest, benchmarks/contact_costs.py). With the cap the ramp is short and a
  resting plate has its whole damping;
- the normal force F = max(F, 0) n: never tensile (zero derivatives where clipped);
- regularized Coulomb friction f_t = -mu F v_t / sqrt(|v_t|^2 + v_eps^2), v_t = v - gdot n.

k = k_a A_p, d = c_a A_p (areal stiffness k_a [N/m^3], areal damping c_a [N s/m^3]). The
jacobian blocks df/dx, df/dv (3 x 3 per point) are exact for this law; the generalized force
is Q = W^T f, with K = -dQ/dq = W^T (-df/dx) W and D = -dQ/dq_t = W^T (-df/dv) W.

Defaults (:func:`default_parameters`): k_a = min(1e4 rho h g0 / h, E / L_e) (g0 = 9.81 m/s^2, E the
law's in-plane modulus, L_e the mean element edge length): the weight's penetration rho h g0 / k_a is
1e-4 h (plus delta0 / 2 of the onset: 1e-4 h is in the linear part), and a point's contact period T_c = 2 pi sqrt(rho h / k_a) =
2 pi sqrt(h / (1e4 g0)) (2.0 ms at h = 1 cm, 0.9 ms at 2 mm), so that an impact lasts tens of the
usual steps: an impact at speed v goes about v T_c / (2 pi) deep (0.3 mm = 3 % of h at 0.94 m/s on
h = 1 cm). The cap E / L_e (a soft law on a coarse mesh) keeps the contact spring softer than the
plate's own through-thickness stiffness at the element scale. The first default, max(E / L_e, 1000
rho h g0 / h), made T_c 12 us on a 2 mm aluminium flap and inverted elements at impact (models/flap_stop.py,
models/sheet_on_cylinder.py); delta0 = 1e-5 h; delta_d = 1e-5 h, cap 1 (before issue 25's second
session: delta0 = 1e-3 h, delta_d = 1e-2 h, no cap);
c_a = 2 zeta sqrt(k_a rho h), zeta = 0.5 of critical for a point's mass on its own spring;
v_eps = 1e-2 m/s (1e-3 m/s made Newton fail at an impact with sliding, h = 1e-4 s, full Newton too).

Measured with these defaults (FNMC 0.4 x 0.4 x 0.01 m, 32 triangles, E 1e8, nu 0.3, rho 1000: k_a =
9.8e7 N/m^3, c_a = 3.1e4 N s/m^3; validation/REPORT.md Sec. 18, models/plate_drop.py): at rest on a
plane (static, in-plane motions held) the contact force equals the weight to 1.3e-13 and the deepest point
penetrates 0.02 % of h; dropped flat from 4.5 cm (Rayleigh beta 2e-3 s, friction 0.3, GeneralizedAlpha at
``Contact.recommended_step()`` = 5.02e-5 s, 0.6 s) every one of the 11952 steps converged without Exudyn's
step reduction, 2.6 % of h deepest at impact, the centre bouncing back 7.0 mm (16 %) and resting from 0.22 s.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels.contact_points import (POINT_SETS, SIDES, ContactPoints, contact_points,  # noqa: F401
                                                    position_operator)
from exudyn_ancf_tri.kernels.contact_surfaces import obstacle_list

#: default damping ratio of a contact point on its spring, onset depth / thickness, friction regularization [m/s]
DAMPING_RATIO, ONSET_DEPTH, FRICTION_VELOCITY = 0.5, 1e-5, 1e-2
#: default depth / thickness over which the damping ramps in
DAMPING_DEPTH = 1e-5
#: the damping force is at most DAMPING_CAP times the elastic one (inf: no cap)
DAMPING_CAP = 1.0
#: the default stiffness k_a = min(RESTING_FACTOR rho h g0 / h, E / L_e): the weight presses a point in by h / RESTING_FACTOR
RESTING_FACTOR, STANDARD_GRAVITY = 1e4, 9.81


@dataclass(frozen=True)
class Pose:
    """A frame moving in space: origin position (3,) [m], rotation (3, 3) (local -> global), origin
    velocity (3,) [m/s] and angular velocity (3,) [rad/s] in global axes."""
    position: np.ndarray
    rotation: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray

    def point_velocities(self, x) -> np.ndarray:
        """Velocities (P, 3) [m/s] of the frame's material points at x (P, 3)."""
        return self.velocity + np.cross(self.angular_velocity, x - self.position)


def law_modulus(law) -> float | None:
    """An in-plane Young's modulus [Pa] of a law for the default stiffness: its
    ``youngs_modulus`` (or its base law's), else 1 / (C^-1)_11 of its constant Voigt
    tangent at zero strain; None where neither is known (a laminate: give the stiffness)."""
    for obj in (law, getattr(law, "base", None)):
        E = getattr(obj, "youngs_modulus", None)
        if E is not None:
            return float(E)
    try:
        C = np.asarray(law.tangent_voigt(np.zeros((3, 3))), float).reshape(6, 6)
        return float(1.0 / np.linalg.inv(C)[0, 0])
    except Exception:                              # no usable tangent (laminate, pointwise law)
        return None


def mean_edge_length(mesh) -> float:
    """Mean length of the elements' corner-to-corner edges (straight mesh) [m]."""
    v = mesh.corner_vertices()
    return float(np.linalg.norm(v - np.roll(v, -1, axis=1), axis=2).mean())


def default_parameters(mesh, modulus: float, mass_per_area: float, damping_ratio: float = DAMPING_RATIO) -> dict:
    """Default areal stiffness k_a [N/m^3], areal damping c_a [N s/m^3], onset depth delta0 [m]
    and friction regularization v_eps [m/s] (formulas in the module docstring); modulus E [Pa],
    mass per area rho h [kg/m^2]."""
    h = float(np.mean(mesh.thickness))
    k = min(RESTING_FACTOR * mass_per_area * STANDARD_GRAVITY / h, modulus / mean_edge_length(mesh))
    return {"stiffness": k, "damping": 2.0 * damping_ratio * np.sqrt(k * mass_per_area),
            "delta0": ONSET_DEPTH * h, "delta_d": DAMPING_DEPTH * h, "v_eps": FRICTION_VELOCITY}


# ------------------------------------------------------------------ the law
def penalty_forces(g, n, H, v, k, d, mu, delta0, v_eps, jacobian: bool = False, delta_d: float | None = None,
                   cap: float = DAMPING_CAP):
    """Contact force f (P, 3) [N] on points with signed distance g (P,), outward normal n
    (P, 3), dn/dx H (P, 3, 3), velocity v (P, 3); per-point stiffness k (P,) [N/m] and damping
    d (P,) [N s/m]; friction coefficient mu, onset depth delta0 [m], v_eps [m/s], damping
    ramp depth delta_d [m] (default delta0), the damping force at most ``cap`` times the elastic
    one (module docstring). With ``jacobian``: also df/dx and df/dv (P, 3, 3). Points out of
    contact get exact zeros."""
    pen = np.maximum(-g, 0.0)
    soft = pen < delta0
    fe = np.where(soft, 0.5 * k * pen ** 2 / delta0, k * (pen - 0.5 * delta0))
    dfe = np.where(soft, k * pen / delta0, k)
    delta_d = delta0 if delta_d is None else delta_d
    ramp = pen < delta_d
    w = np.where(ramp, pen / delta_d, 1.0)
    dw = np.where(ramp, 1.0 / delta_d, 0.0) * (pen > 0.0)
    gdot = np.einsum("pi,pi->p", n, v)
    damp = -d * w * gdot
    limit = np.full_like(fe, np.inf) if np.isinf(cap) else cap * fe
    capped = damp > limit                                      # the damping force at most cap times the elastic
    F_raw = fe + np.where(capped, limit, damp)
    on = F_raw > 0.0
    F = np.where(on, F_raw, 0.0)
    f = F[:, None] * n
    vt = v - gdot[:, None] * n
    s = np.sqrt(np.einsum("pi,pi->p", vt, vt) + v_eps ** 2)
    phi = vt / s[:, None]
    if mu:
        f = f - mu * F[:, None] * phi
    if not jacobian:
        return f
    # dF/dx = -(fe' - d w' gdot) n^T - d w v^T H ; dF/dv = -d w n^T (zero where clipped)
    vH = np.einsum("pi,pij->pj", v, H)
    a = np.where(on, dfe - d * dw * gdot, 0.0)
    if capped.any():                                           # capped: F = (1 + cap) f_e, no velocity term
        a = np.where(on & capped, (1.0 + cap) * dfe, a)
    dwo = np.where(on & ~capped, d * w, 0.0)
    dFdx = -a[:, None] * n - dwo[:, None] * vH
    dFdv = -dwo[:, None] * n
    dfdx = n[:, :, None] * dFdx[:, None, :] + F[:, None, None] * H
    dfdv = n[:, :, None] * dFdv[:, None, :]
    if mu:
        eye = np.eye(3)
        P = eye - n[:, :, None] * n[:, None, :]
        dvt_dx = -(gdot[:, None, None] * H + n[:, :, None] * vH[:, None, :])
        Q = (eye - phi[:, :, None] * phi[:, None, :]) / s[:, None, None]
        dfdx = dfdx - mu * (phi[:, :, None] * dFdx[:, None, :] + F[:, None, None] * Q @ dvt_dx)
        dfdv = dfdv - mu * (phi[:, :, None] * dFdv[:, None, :] + F[:, None, None] * Q @ P)
    return f, dfdx, dfdv


def penalty_energy(g, k, delta0) -> np.ndarray:
    """The elastic penalty potential U (P,) [J] of each point (the normal force's potential)."""
    pen = np.maximum(-g, 0.0)
    return np.where(pen < delta0, k * pen ** 3 / (6.0 * delta0),
                    0.5 * k * (pen ** 2 - delta0 * pen + delta0 ** 2 / 3.0))


def _assembly_map(W: sp.csr_matrix):
    """(A (nnz, 9P) csr, indices, indptr): the csr pattern of sum_p W_p^T X_p W_p over every point p
    (W_p: rows 3p..3p+2 of W (3P, m)) and the map that gives its data from the blocks X (P, 3, 3)
    flattened: data = A @ X.ravel(), A[(c1, c2), 9p + 3i + j] = W[3p+i, c1] W[3p+j, c2]."""
    C = W.tocoo()
    P, m = W.shape[0] // 3, W.shape[1]
    p, i = C.row // 3, C.row % 3
    order = np.argsort(p, kind="stable")
    p, i, c, w = p[order], i[order], C.col[order], C.data[order]
    counts = np.bincount(p, minlength=P)
    start = np.r_[0, np.cumsum(counts)]
    rows, cols, src, coef = [], [], [], []
    for n in np.unique(counts[counts > 0]):                    # points with n nonzeros: one outer product
        pts = np.flatnonzero(counts == n)
        idx = start[pts][:, None] + np.arange(n)               # (points, n) into the sorted nonzeros
        I, Cc, Wv = i[idx], c[idx], w[idx]
        rows.append(np.repeat(Cc, n, axis=1).ravel())
        cols.append(np.tile(Cc, (1, n)).ravel())
        src.append((9 * pts[:, None, None] + 3 * I[:, :, None] + I[:, None, :]).ravel())
        coef.append((Wv[:, :, None] * Wv[:, None, :]).ravel())
    rows, cols, src, coef = (np.concatenate(x) for x in (rows, cols, src, coef))
    keys = rows.astype(np.int64) * m + cols
    unique, pos = np.unique(keys, return_inverse=True)
    indptr = np.searchsorted(unique // m, np.arange(m + 1)).astype(np.int32)
    indices = (unique % m).astype(np.int32)
    A = sp.csr_matrix((coef, (pos, src)), shape=(len(unique), 9 * P))
    return A, indices, indptr


_NO_BLOCKS = np.zeros((1, 3, 3))                   # the compiled law's block arguments when none are asked for


def _block_diagonal(blocks: np.ndarray) -> sp.csr_matrix:
    """(m, 3, 3) -> block-diagonal csr (3m, 3m)."""
    m = len(blocks)
    return sp.bsr_matrix((blocks, np.arange(m), np.arange(m + 1)), shape=(3 * m, 3 * m)).tocsr()


class PenaltyContact:
    """Penalty contact of contact points with obstacles (all kernels, no exudyn):
    :meth:`point_forces` (P, 3), :meth:`force` Q = W^T f, :meth:`force_and_jacobian`
    (Q, K = -dQ/dq, D = -dQ/dq_t). Default: q and v are the absolute mesh coordinates and
    velocities (n,). With ``columns`` (m,) and ``reference`` (n,): q, v, Q, K and D live on those
    mesh coordinates alone, q measured from the reference (the displacements Exudyn hands an
    object): x = W reference + W[:, columns] q. Each point meets every obstacle (forces add)."""

    def __init__(self, points: ContactPoints, obstacles, stiffness: float, damping: float, friction: float,
                 delta0: float, v_eps: float, columns=None, reference=None, delta_d: float | None = None,
                 backend: str = "auto", cap: float | None = None):
        if backend not in ("auto", "numpy"):
            raise ValueError(f"backend must be 'auto' or 'numpy', got {backend!r}")
        from exudyn_ancf_tri.kernels import compiled_contact
        #: the law point by point in numba (:mod:`~exudyn_ancf_tri.kernels.compiled_contact`) where it imports
        self.compiled = backend == "auto" and compiled_contact.available()
        self.points = points
        self.obstacles = obstacle_list(obstacles)
        self.k = float(stiffness) * points.area
        self.d = float(damping) * points.area
        self.mu, self.delta0, self.v_eps = float(friction), float(delta0), float(v_eps)
        self.delta_d = self.delta0 if delta_d is None else float(delta_d)
        self.cap = DAMPING_CAP if cap is None else float(cap)
        self.columns = None if columns is None else np.asarray(columns, int)
        self.W = (points.W if columns is None else points.W[:, self.columns]).tocsr()
        self.WT = self.W.T.tocsr()
        n = points.W.shape[1]
        self.x0 = np.zeros(points.W.shape[0]) if reference is None else points.W @ np.asarray(reference, float)
        if reference is not None and np.shape(reference) != (n,):
            raise ValueError(f"reference must have shape ({n},), got {np.shape(reference)}")

    def positions(self, q) -> np.ndarray:
        """Point positions (P, 3) [m] from q (see the class docstring)."""
        return (self.x0 + self.W @ np.asarray(q, float)).reshape(-1, 3)

    def velocities(self, v) -> np.ndarray:
        """Point velocities (P, 3) [m/s] from the coordinate velocities v."""
        return (self.W @ np.asarray(v, float)).reshape(-1, 3)

    # ------------------------------------------------------------ per point
    #: None: the obstacles are fixed in space; else a :class:`Pose` of the frame they are given in
    #: (a rigid body's, set by the caller before each evaluation: multibody.contact)
    pose = None

    def _local(self, x) -> np.ndarray:
        """Points x (P, 3) in the obstacles' frame."""
        return x if self.pose is None else (x - self.pose.position) @ self.pose.rotation

    def _evaluate(self, o, x):
        """(g, n, H) of obstacle o at the points x (P, 3), in global axes."""
        if self.pose is None:
            return o.evaluate(x)
        R = self.pose.rotation
        g, n, H = o.evaluate(self._local(x))
        H = np.broadcast_to(H, (len(x), 3, 3))
        return g, n @ R.T, np.einsum("ij,pjk,lk->pil", R, H, R)

    def gaps(self, q) -> np.ndarray:
        """Signed distance (P, n_obstacles) [m] of every point to every obstacle."""
        x = self._local(self.positions(q))
        return np.stack([o.distance(x) for o in self.obstacles], axis=1)

    def point_forces(self, q, v=None, jacobian: bool = False):
        """Total contact force on each point (P, 3) [N] (and with ``jacobian`` df/dx, df/dv
        (P, 3, 3)), summed over the obstacles; v: coordinate velocities (None: 0)."""
        x = self.positions(q)
        xv = np.zeros_like(x) if v is None else self.velocities(v)
        if self.pose is not None:                    # the velocity relative to the moving obstacles
            xv = xv - self.pose.point_velocities(x)
        f = np.zeros_like(x)
        if jacobian:
            A, B = np.zeros((len(x), 3, 3)), np.zeros((len(x), 3, 3))
        elif self.compiled:                          # the compiled law writes no blocks without jacobian
            A = B = _NO_BLOCKS
        if self.compiled:
            from exudyn_ancf_tri.kernels.compiled_contact import penalty_into
            for o in self.obstacles:
                g, n, H = self._evaluate(o, x)
                penalty_into(np.ascontiguousarray(g, float), np.ascontiguousarray(n, float),
                             np.ascontiguousarray(np.broadcast_to(H, (len(x), 3, 3)), float), xv, self.k, self.d,
                             self.mu, self.delta0, self.v_eps, self.delta_d, self.cap, jacobian, f, A, B)
            return (f, *self._moving(A, B)) if jacobian else f
        for o in self.obstacles:                     # a few obstacles; every point at once
            g, n, H = self._evaluate(o, x)
            out = penalty_forces(g, n, H, xv, self.k, self.d, self.mu, self.delta0, self.v_eps, jacobian, self.delta_d,
                                 self.cap)
            if jacobian:
                f += out[0]
                A += out[1]
                B += out[2]
            else:
                f += out
        return (f, *self._moving(A, B)) if jacobian else f

    def _moving(self, A, B):
        """(df/dx, df/dv) with the obstacles' frame turning at omega: the relative velocity
        v - (v_o + omega x (x - p)) adds -df/dv [omega]x to df/dx."""
        if self.pose is None or not np.any(self.pose.angular_velocity):
            return A, B
        w = self.pose.angular_velocity
        Wx = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return A - B @ Wx, B

    def energy(self, q) -> float:
        """Elastic penalty energy [J] (sum over points and obstacles)."""
        x = self._local(self.positions(q))
        return float(sum(penalty_energy(o.distance(x), self.k, self.delta0).sum() for o in self.obstacles))

    # ------------------------------------------------------------ generalized
    def force(self, q, v=None) -> np.ndarray:
        """Generalized contact force Q = W^T f on the (selected) coordinates [N]."""
        return self.WT @ self.point_forces(q, v).ravel()

    def force_and_jacobian(self, q, v=None):
        """(Q, K, D): force, K = -dQ/dq and D = -dQ/dq_t (csr), on the (selected) coordinates;
        only points with a non-zero force or derivative contribute to K and D."""
        f, A, B = self.point_forces(q, v, jacobian=True)
        Q = self.WT @ f.ravel()
        active = np.flatnonzero(np.any(A != 0.0, axis=(1, 2)) | np.any(B != 0.0, axis=(1, 2)))
        m = self.W.shape[1]
        if not len(active):
            empty = sp.csr_matrix((m, m))
            return Q, empty, empty.copy()
        rows = (3 * active[:, None] + np.arange(3)).ravel()
        Wa = self.W[rows]
        WaT = Wa.T.tocsr()
        K = (WaT @ _block_diagonal(-A[active]) @ Wa).tocsr()
        D = (WaT @ _block_diagonal(-B[active]) @ Wa).tocsr()
        return Q, K, D

    def jacobian(self, q, v, a: float, b: float) -> sp.csr_matrix:
        """a K + b D (csr, one fixed pattern: every point's W_p^T W_p whether it touches or not) of
        :meth:`force_and_jacobian`: Exudyn's jacobian with a = fODE2, b = fODE2_t, as one sparse
        product of the points' 3 x 3 blocks with a constant assembly map (made on the first call)."""
        _, A, B = self.point_forces(q, v, jacobian=True)
        if getattr(self, "_assembly", None) is None:
            self._assembly = _assembly_map(self.W)
        amap, indices, indptr = self._assembly
        data = amap @ (-(a * A + b * B)).ravel()
        m = self.W.shape[1]
        return sp.csr_matrix((data, indices.copy(), indptr.copy()), shape=(m, m))

    def total_force(self, q, v=None) -> np.ndarray:
        """Total force (3,) [N] the obstacles exert on the plate."""
        return self.point_forces(q, v).sum(axis=0)

    def penetration(self, q) -> np.ndarray:
        """Penetration depth max(-g, 0) (P,) [m] of every point, the deepest over the obstacles."""
        return np.maximum(-self.gaps(q), 0.0).max(axis=1)
