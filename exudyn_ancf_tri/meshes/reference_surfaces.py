"""Curved stress-free references: :func:`map_reference` turns a surface map into the reference
coordinates q0 of a straight mesh (Sec. 7.2); the maps of a cylindrical panel, a twisted plate and
a spherical cap; :func:`transform_coordinates` carries coordinates through a point mapping."""
from __future__ import annotations

from typing import Callable

import numpy as np


def map_reference(mesh, surface: Callable) -> np.ndarray:
    """Curved stress-free reference coordinates q0 from a surface map (Sec. 7.2).

    ``surface(xy)`` takes straight mid-surface points (N, 2) (the mesh's x, y) and
    returns ``(X, X_x, X_y)``, each (N, 3): the mapped point and its two
    derivatives. Nodal gradients: r_x = X_x, r_y = X_y, r_z = unit normal
    X_x x X_y / |X_x x X_y| (thickness kept); director slopes = that normal.
    The straight mesh must lie in a plane z = const.
    """
    if np.ptp(mesh.straight[:, 2]) != 0.0:
        raise ValueError("a surface map needs a flat straight mesh in a plane z = const")
    X, Xx, Xy = (np.asarray(a, float) for a in surface(mesh.straight[:, :2]))
    for name, a in (("X", X), ("X_x", Xx), ("X_y", Xy)):
        if a.shape != (mesh.n_nodes, 3) or not np.all(np.isfinite(a)):
            raise ValueError(f"surface map must return finite {name} of shape ({mesh.n_nodes}, 3)")
    n = np.cross(Xx, Xy)
    norm = np.linalg.norm(n, axis=1)
    if np.any(norm <= 0):
        raise ValueError(f"surface map is singular at node(s) {np.flatnonzero(norm <= 0)[:10].tolist()}")
    n /= norm[:, None]
    out = []
    for k, kind in enumerate(mesh.node_kinds):
        out.append(X[k])
        if kind == "full":
            out += [Xx[k], Xy[k], n[k]]
        elif kind == "director":
            out.append(n[k])
    return np.concatenate(out)


# ----------------------------------------------------------- surface maps
def cylindrical_panel(radius: float, axis_z: float | None = None):
    """Map (x, y) -> cylinder of ``radius`` about an axis parallel to y through (0, 0, axis_z)
    (default -radius: the panel touches the plane z = 0 along x = 0); x is the arc length
    from the top, (0, y, axis_z + radius); the normal points away from the axis."""
    centre = -radius if axis_z is None else axis_z

    def surface(xy):
        x, y = xy[:, 0], xy[:, 1]
        a = x / radius
        X = np.c_[radius * np.sin(a), y, centre + radius * np.cos(a)]
        Xx = np.c_[np.cos(a), 0 * a, -np.sin(a)]
        Xy = np.c_[0 * a, 1 + 0 * a, 0 * a]
        return X, Xx, Xy
    return surface


def twisted_plate(twist_per_length: float):
    """Map (x, y) -> plate twisted about the x axis by ``twist_per_length`` [rad/m]."""
    def surface(xy):
        x, y = xy[:, 0], xy[:, 1]
        a = twist_per_length * x
        X = np.c_[x, y * np.cos(a), y * np.sin(a)]
        Xx = np.c_[1 + 0 * x, -y * twist_per_length * np.sin(a), y * twist_per_length * np.cos(a)]
        Xy = np.c_[0 * x, np.cos(a), np.sin(a)]
        return X, Xx, Xy
    return surface


def spherical_cap(radius: float, centre_xy=(0.0, 0.0)):
    """Map (x, y) -> sphere of ``radius`` above the plane, apex at ``centre_xy`` (z = 0)."""
    cx, cy = centre_xy

    def surface(xy):
        x, y = xy[:, 0] - cx, xy[:, 1] - cy
        h = np.sqrt(radius**2 - x**2 - y**2)
        X = np.c_[xy[:, 0], xy[:, 1], h - radius]
        Xx = np.c_[np.ones_like(x), 0 * x, -x / h]
        Xy = np.c_[0 * x, np.ones_like(x), -y / h]
        return X, Xx, Xy
    return surface


# ------------------------------------------------------- structured meshes


def transform_coordinates(mesh, q: np.ndarray, mapping: Callable, jacobian: Callable) -> np.ndarray:
    """Push the nodal coordinates ``q`` (n,) through a 3D map phi: X -> phi(X).

    ``mapping(X)`` and ``jacobian(X)`` take node positions (N, 3) and return
    (N, 3) and (N, 3, 3). Positions become phi(r), gradient vectors g (r_x, r_y,
    r_z or the director slope) become dphi(r) g. Exact for affine maps
    (rigid motions, homogeneous deformations), which the patch and rigid-body
    tests use; a useful smooth large deformation otherwise.
    """
    q = np.asarray(q, float)
    if q.shape != (mesh.n_coordinates,):
        raise ValueError(f"q must have shape ({mesh.n_coordinates},), got {q.shape}")
    vec = q.reshape(-1, 3).copy()
    pos_slots = mesh.offsets[:-1]
    X = vec[pos_slots]
    phi, dphi = np.asarray(mapping(X), float), np.asarray(jacobian(X), float)
    owner = np.repeat(np.arange(mesh.n_nodes), np.diff(mesh.offsets))
    is_pos = np.zeros(len(vec), bool)
    is_pos[pos_slots] = True
    out = np.einsum("sij,sj->si", dphi[owner], vec)
    out[is_pos] = phi
    return out.ravel()
