"""Element declarations: node layout and coordinate names as data, plus shape functions.

An element type is a class with class attributes only; subclasses register
themselves in :data:`ELEMENTS` by name. Shape functions are written once as
polynomials in the cell's parametric variables, in the order of the element's
volume nodal coordinates ``e``; ``e = T p`` maps the Cartesian coordinates ``p``
(what the mesh and Exudyn store) to ``e`` (Eqs. 20, 28).

Node kinds (3-vectors a node carries, in this order):

==========  =============================  ==============================
kind        Cartesian coordinates ``p``    volume coordinates ``e``
==========  =============================  ==============================
full        r, r_x, r_y, r_z   (12)        r, r_d1, r_d2, r_w  (node sides, director)
director    r, r_z             (6)         r, r_chi = |w| r_z  (TNL/SNQ slope)
position    r                  (3)         r
==========  =============================  ==============================

``r_z`` of a director node is the slope along the reference normal of the
mid-surface (the z axis for a plate in the xy plane).
"""
from __future__ import annotations

from typing import ClassVar

import numpy as np

from exudyn_ancf_tri.core.geometry import (node_transformation, quad_frame, triangle_corner_directions,
                                           triangle_director, triangle_param_gradients)
from exudyn_ancf_tri.core.polynomial import Polynomial
from exudyn_ancf_tri.core.quadrature import Rule

#: name -> element class, filled by subclassing :class:`ElementType`.
ELEMENTS: dict[str, type["ElementType"]] = {}
#: name -> assumed-strain variant of an element (same shape functions, ``assumed_strain`` names the
#: remedy of :mod:`exudyn_ancf_tri.kernels.assumed` that MeshKernels then uses), e.g. "FNMC-AS";
#: kept out of ELEMENTS so that the paper's studies, which loop over ELEMENTS, stay as they are.
VARIANTS: dict[str, type["ElementType"]] = {}

NODE_VECTORS = {"full": ("r", "r_x", "r_y", "r_z"), "director": ("r", "r_z"), "position": ("r",)}

# Parametric points and nodal-functional directions of each cell.
#   triangle: variables (xi, eta, zeta, chi); a corner derivative eliminates the
#   corner's own coordinate (Sec. 3.1): node 1 d/d eta_i = d/d eta - d/d xi, ...
TRIANGLE_POINTS = {
    "corner": np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]], float),
    "midside": np.array([[.5, .5, 0, 0], [0, .5, .5, 0], [.5, 0, .5, 0]]),  # edges 12, 23, 31
    "centre": np.array([[1 / 3, 1 / 3, 1 / 3, 0]]),
}
TRIANGLE_CORNER_DERIVATIVES = np.array([
    [[-1, 1, 0, 0], [-1, 0, 1, 0], [0, 0, 0, 1]],    # node 1: eta_i, zeta_i, chi
    [[0, -1, 1, 0], [1, -1, 0, 0], [0, 0, 0, 1]],    # node 2: zeta_i, xi_i, chi
    [[1, 0, -1, 0], [0, 1, -1, 0], [0, 0, 0, 1]],    # node 3: xi_i, eta_i, chi
], float)
QUAD_POINTS = {"corner": np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)}
QUAD_DERIVATIVES = np.eye(3)


class ElementType:
    """Base of all element declarations (never instantiated).

    Subclasses set:
        name:        registry key, e.g. ``"FNMC"``
        cell:        ``"triangle"`` (vars xi, eta, zeta, chi) or ``"quad"`` (xi, eta, chi)
        node_roles:  per element node: ``"corner"``, ``"midside"`` or ``"centre"``
        node_kinds:  per element node: ``"full"``, ``"director"`` or ``"position"``
    and implement :meth:`shape_polynomials` and :meth:`default_rule`.
    """

    name: ClassVar[str]
    cell: ClassVar[str]
    node_roles: ClassVar[tuple[str, ...]]
    node_kinds: ClassVar[tuple[str, ...]]
    description: ClassVar[str] = ""
    #: remedy name of :data:`exudyn_ancf_tri.kernels.assumed.REMEDIES` (variants only), else None
    assumed_strain: ClassVar[str | None] = None

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if "name" in cls.__dict__:
            (VARIANTS if cls.__dict__.get("assumed_strain") else ELEMENTS)[cls.name] = cls

    # ---------------------------------------------------------- declared data
    @classmethod
    def nvars(cls) -> int:
        return 4 if cls.cell == "triangle" else 3

    @classmethod
    def variables(cls) -> tuple[Polynomial, ...]:
        return Polynomial.variables(cls.nvars())

    @classmethod
    def n_corners(cls) -> int:
        return cls.node_roles.count("corner")

    @classmethod
    def node_vectors(cls) -> list[tuple[str, ...]]:
        """Names of the 3-vectors each element node carries (Cartesian ``p``)."""
        return [NODE_VECTORS[k] for k in cls.node_kinds]

    @classmethod
    def n_shape(cls) -> int:
        """Number of scalar shape functions = number of nodal 3-vectors."""
        return sum(len(v) for v in cls.node_vectors())

    @classmethod
    def n_coordinates(cls) -> int:
        return 3 * cls.n_shape()

    @classmethod
    def coordinate_names(cls) -> list[str]:
        """E.g. ``['r1_x', 'r1_y', 'r1_z', 'r1_x_x', ...]`` in element coordinate order."""
        out = []
        for k, vecs in enumerate(cls.node_vectors(), start=1):
            for v in vecs:
                head = v.replace("r", f"r{k}", 1)
                out += [f"{head}[{c}]" for c in "xyz"]
        return out

    @classmethod
    def node_points(cls) -> np.ndarray:
        """Parametric coordinates of the element nodes, (n_nodes, nvars)."""
        table = TRIANGLE_POINTS if cls.cell == "triangle" else QUAD_POINTS
        count = {r: 0 for r in table}
        pts = []
        for role in cls.node_roles:
            pts.append(table[role][count[role]])
            count[role] += 1
        return np.array(pts)

    @classmethod
    def shape_polynomials(cls) -> list[Polynomial]:
        """Shape functions in the order of the volume coordinates ``e``."""
        raise NotImplementedError

    @classmethod
    def default_rule(cls) -> Rule:
        raise NotImplementedError

    # ------------------------------------------------------ derived, cached
    @classmethod
    def _cache(cls) -> dict:
        if "_cache_store" not in cls.__dict__:
            cls._cache_store = {}
        return cls._cache_store

    @classmethod
    def shape(cls) -> tuple[Polynomial, ...]:
        c = cls._cache()
        if "shape" not in c:
            s = tuple(cls.shape_polynomials())
            if len(s) != cls.n_shape():
                raise RuntimeError(f"{cls.name}: {len(s)} shape functions, layout needs {cls.n_shape()}")
            c["shape"] = s
            c["dshape"] = tuple(tuple(p.derivative(i) for p in s) for i in range(cls.nvars()))
        return c["shape"]

    @classmethod
    def tabulate(cls, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shape functions and their parametric derivatives at ``points`` (Q, nvars).

        Returns (values (Q, A), derivatives (nvars, Q, A)), A = :meth:`n_shape`.
        Derivatives treat all parametric variables as independent (Eq. 10).
        """
        s = cls.shape()
        ds = cls._cache()["dshape"]
        pts = np.atleast_2d(np.asarray(points, float))
        values = np.stack([p(pts) for p in s], axis=-1)
        derivs = np.stack([np.stack([p(pts) for p in row], axis=-1) for row in ds])
        return values, derivs

    @classmethod
    def nodal_functionals(cls) -> list[tuple[np.ndarray, np.ndarray | None]]:
        """Degrees of freedom of ``e`` as (parametric point, direction or None for value).

        Applying functional i to shape function j gives delta_ij (tested).
        """
        out = []
        pts = cls.node_points()
        corner = 0
        for p, role, kind in zip(pts, cls.node_roles, cls.node_kinds):
            out.append((p, None))
            if kind == "full":
                dirs = (TRIANGLE_CORNER_DERIVATIVES[corner] if cls.cell == "triangle"
                        else QUAD_DERIVATIVES)
                out += [(p, d) for d in dirs]
            elif kind == "director":
                out.append((p, np.eye(cls.nvars())[-1]))
            corner += role == "corner"
        return out

    @classmethod
    def apply_functionals(cls, polys) -> np.ndarray:
        """Matrix [functional_i(poly_j)] for a list of polynomials (n_func, n_poly)."""
        rows = []
        d = [[p.derivative(i) for i in range(cls.nvars())] for p in polys]
        for point, direction in cls.nodal_functionals():
            if direction is None:
                rows.append([p(point) for p in polys])
            else:
                rows.append([sum(direction[i] * d[j][i](point) for i in range(cls.nvars()))
                             for j in range(len(polys))])
        return np.array(rows, float)

    # -------------------------------------------------- geometry per element
    @classmethod
    def element_geometry(cls, vertices: np.ndarray, thickness: np.ndarray):
        """Straight-configuration geometry of E elements.

        vertices:  (E, n_corners, 3) corner positions of the straight (flat) element [m]
        thickness: (E,) [m]
        Returns (D (E, nvars, 3) = d(parametric)/dx, det (E,) volume factor with
        ``int_V f dV = det * sum_k w_k f_k``, T (E, A, A) scalar transformation e = T p,
        director w (E, 3)).
        """
        E = len(vertices)
        if cls.cell == "triangle":
            D, det = triangle_param_gradients(vertices, thickness)
            corner_dirs = triangle_corner_directions(vertices, thickness)   # (E, 3, 3, 3)
            w = triangle_director(vertices, thickness)
        else:
            A, D = quad_frame(vertices, thickness)
            det = np.linalg.det(A)
            w = A[:, :, 2]
            corner_dirs = np.repeat(np.swapaxes(A, 1, 2)[:, None], 4, axis=1)  # (E, 4, 3, 3)
        T = np.zeros((E, cls.n_shape(), cls.n_shape()))
        a, corner = 0, 0
        for role, kind in zip(cls.node_roles, cls.node_kinds):
            if kind == "full":
                T[:, a:a + 4, a:a + 4] = node_transformation(corner_dirs[:, corner])
                a += 4
            elif kind == "director":
                T[:, a, a] = 1.0
                T[:, a + 1, a + 1] = np.linalg.norm(w, axis=-1)   # r_chi = |w| r_z
                a += 2
            else:
                T[:, a, a] = 1.0
                a += 1
            corner += role == "corner"
        return D, det, T, w
