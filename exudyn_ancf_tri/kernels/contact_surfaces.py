"""Rigid obstacles fixed in space, as analytic surfaces for the penalty contact of
:mod:`exudyn_ancf_tri.kernels.contact`.

Each obstacle gives, vectorized over points x (P, 3) [m], :meth:`Obstacle.evaluate`:

- the signed distance g (P,) [m]: positive outside the obstacle, negative = penetration;
- its gradient n (P, 3): the unit outward normal of the nearest surface point;
- the derivative dn/dx (P, 3, 3) (the Hessian of g, symmetric), for the contact jacobian.

Surfaces: :class:`Plane` (the half space behind the plane is solid), :class:`Sphere`,
:class:`Cylinder` (infinite, solid inside) and :class:`Box` (solid inside, optional rotation);
a plate point touches from outside. Where the normal is not unique (a sphere's centre, a
cylinder's axis, a box's inner diagonals) one is chosen; a point that deep is far beyond any
penalty penetration. Inside a box the distance is that of the nearest face (flat: dn/dx = 0);
outside, at an edge or corner, it is the distance to that edge or corner (curved).
"""
from __future__ import annotations

import numpy as np


def _vector(value, what: str, shape=(3,)) -> np.ndarray:
    v = np.asarray(value, float)
    if v.shape != shape or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} must be a finite array of shape {shape}, got {np.asarray(value).tolist()}")
    return v


def _unit(value, what: str) -> np.ndarray:
    v = _vector(value, what)
    length = np.linalg.norm(v)
    if length == 0.0:
        raise ValueError(f"{what} must be a non-zero vector")
    return v / length


def _positive(value, what: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a positive number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{what} must be a positive number, got {value!r}")
    return v


def _points(x) -> np.ndarray:
    x = np.asarray(x, float)
    if x.ndim != 2 or x.shape[1] != 3:
        raise ValueError(f"points must have shape (P, 3), got {x.shape}")
    return x


class Obstacle:
    """A rigid surface fixed in space. Subclasses give :meth:`evaluate`."""

    def evaluate(self, x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(g (P,), n (P, 3), dn/dx (P, 3, 3)) at points x (P, 3)."""
        raise NotImplementedError

    def distance(self, x) -> np.ndarray:
        """Signed distance g (P,) [m], negative inside (penetration)."""
        return self.evaluate(x)[0]

    def normal(self, x) -> np.ndarray:
        """Unit outward normal n = grad g (P, 3)."""
        return self.evaluate(x)[1]

    def normal_gradient(self, x) -> np.ndarray:
        """dn/dx (P, 3, 3), the Hessian of g."""
        return self.evaluate(x)[2]


class Plane(Obstacle):
    """The plane through ``point`` with outward unit ``normal`` (normalized here); the half
    space behind it is solid: g = (x - point) . normal."""

    def __init__(self, point=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0)):
        self.point = _vector(point, "Plane point")
        self.n = _unit(normal, "Plane normal")

    def evaluate(self, x):
        x = _points(x)
        g = (x - self.point) @ self.n
        return g, np.broadcast_to(self.n, x.shape).copy(), np.zeros((len(x), 3, 3))

    def __repr__(self):
        return f"Plane(point={self.point.tolist()}, normal={self.n.tolist()})"


class Sphere(Obstacle):
    """Solid sphere: g = |x - centre| - radius."""

    def __init__(self, centre, radius):
        self.centre = _vector(centre, "Sphere centre")
        self.radius = _positive(radius, "Sphere radius")

    def evaluate(self, x):
        x = _points(x)
        d = x - self.centre
        r = np.linalg.norm(d, axis=1)
        safe = np.where(r > 0.0, r, 1.0)
        n = np.where(r[:, None] > 0.0, d / safe[:, None], np.array([0.0, 0.0, 1.0]))
        H = (np.eye(3) - n[:, :, None] * n[:, None, :]) / safe[:, None, None]
        return r - self.radius, n, H

    def __repr__(self):
        return f"Sphere(centre={self.centre.tolist()}, radius={self.radius})"


class Cylinder(Obstacle):
    """Solid infinite circular cylinder about the axis through ``point`` along ``axis``:
    g = (distance from the axis) - radius."""

    def __init__(self, point, axis, radius):
        self.point = _vector(point, "Cylinder point")
        self.axis = _unit(axis, "Cylinder axis")
        self.radius = _positive(radius, "Cylinder radius")
        # a fallback normal for points on the axis itself: any unit vector normal to the axis
        e = np.eye(3)[int(np.argmin(np.abs(self.axis)))]
        self._across = np.cross(self.axis, e) / np.linalg.norm(np.cross(self.axis, e))

    def evaluate(self, x):
        x = _points(x)
        a = self.axis
        d = x - self.point
        d_perp = d - np.outer(d @ a, a)
        rho = np.linalg.norm(d_perp, axis=1)
        safe = np.where(rho > 0.0, rho, 1.0)
        n = np.where(rho[:, None] > 0.0, d_perp / safe[:, None], self._across)
        H = (np.eye(3) - np.outer(a, a) - n[:, :, None] * n[:, None, :]) / safe[:, None, None]
        return rho - self.radius, n, H

    def __repr__(self):
        return f"Cylinder(point={self.point.tolist()}, axis={self.axis.tolist()}, radius={self.radius})"


class Box(Obstacle):
    """Solid box: ``centre`` (3,), ``half_sizes`` (3,) > 0 along its own axes, ``rotation``
    (3, 3) whose columns are the box axes in global coordinates (default: the global axes;
    it must be a proper rotation). Exact signed distance: outside, to the nearest face, edge
    or corner; inside, minus the distance to the nearest face."""

    def __init__(self, centre, half_sizes, rotation=None):
        self.centre = _vector(centre, "Box centre")
        self.half = _vector(half_sizes, "Box half_sizes")
        if np.any(self.half <= 0):
            raise ValueError(f"Box half_sizes must be positive, got {self.half.tolist()}")
        R = np.eye(3) if rotation is None else _vector(rotation, "Box rotation", (3, 3))
        if not np.allclose(R.T @ R, np.eye(3), atol=1e-9) or np.linalg.det(R) < 0:
            raise ValueError("Box rotation must be a proper rotation matrix (orthonormal columns, det +1)")
        self.rotation = R

    def evaluate(self, x):
        x = _points(x)
        R = self.rotation
        y = (x - self.centre) @ R                         # local coordinates (P, 3)
        s = np.where(y >= 0.0, 1.0, -1.0)
        q = np.abs(y) - self.half                         # > 0: outside that slab
        out = np.maximum(q, 0.0)
        dist = np.linalg.norm(out, axis=1)
        outside = dist > 0.0
        # inside (or on the surface): the nearest face
        k = np.argmax(q, axis=1)
        n_in = np.zeros_like(y)
        n_in[np.arange(len(y)), k] = s[np.arange(len(y)), k]
        safe = np.where(outside, dist, 1.0)
        n_out = s * out / safe[:, None]
        n_local = np.where(outside[:, None], n_out, n_in)
        g = np.where(outside, dist, q[np.arange(len(y)), k])
        # outside: (S - n n^T) / dist, S = diag(components outside their slab); inside: flat
        S = (out > 0.0)[:, :, None] * np.eye(3)
        H_local = np.where(outside[:, None, None], (S - n_local[:, :, None] * n_local[:, None, :]) / safe[:, None, None],
                           0.0)
        n = n_local @ R.T
        H = np.einsum("ij,pjk,lk->pil", R, H_local, R)
        return g, n, H

    def __repr__(self):
        return f"Box(centre={self.centre.tolist()}, half_sizes={self.half.tolist()})"


#: the obstacle types a contact accepts
SURFACES = (Plane, Sphere, Cylinder, Box)


def obstacle_list(obstacles) -> list[Obstacle]:
    """One obstacle or a list/tuple of them -> a non-empty list; TypeError naming anything
    that is not an :class:`Obstacle` (one of :data:`SURFACES`, or a
    :class:`~exudyn_ancf_tri.kernels.contact_triangles.TriangleMesh`)."""
    items = list(obstacles) if isinstance(obstacles, (list, tuple)) else [obstacles]
    if not items:
        raise ValueError("no obstacle given")
    for i, o in enumerate(items):
        if not isinstance(o, Obstacle):
            names = ", ".join([c.__name__ for c in SURFACES] + ["TriangleMesh"])   # kernels.contact_triangles
            raise TypeError(f"obstacle {i} is {type(o).__name__} ({o!r}), not a known surface ({names})")
    return items
