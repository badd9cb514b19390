"""Positions, strains and stresses at material points (part of
:class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels`; the sensors' and results' source).

A material point is (element, parametric point (xi, eta, zeta, chi) or (xi, eta, chi) for the
rectangle); :meth:`PointOutputMixin.material_points` tabulates them once for repeated calls.
"""
from __future__ import annotations

import numpy as np

from exudyn_ancf_tri.kernels.kinematics import MaterialPoints, green_lagrange, reference_metric, shape_gradients


class PointOutputMixin:
    """material_points, position_at, strain_at, stress_at, nodal_strain / stress, locate."""

    def material_points(self, elements, points) -> "MaterialPoints":
        """Tabulate material points once: elements (P,) and parametric (volume)
        coordinates points (P, nvars), e.g. (xi, eta, zeta, chi) for triangles."""
        el = np.atleast_1d(np.asarray(elements, int))
        pts = np.atleast_2d(np.asarray(points, float))
        if pts.shape != (len(el), self.element.nvars()):
            raise ValueError(f"points must have shape ({len(el)}, {self.element.nvars()}), got {pts.shape}")
        if np.any((el < 0) | (el >= self.nE)):
            raise ValueError(f"element index out of range 0..{self.nE - 1}: {el.tolist()}")
        # one tabulation of all points, each with its own element's maps (no loop over points:
        # the results and VTU output call this with every element's points for every frame)
        vals, ders = self.element.tabulate(pts)                              # (P, A_e), (nvars, P, A_e)
        T = self.T[el]                                                       # (P, A_e, A)
        dx = np.einsum("vpb,pvj->pbj", ders, self.D[el])                     # (P, A_e, 3) d s / dx
        N = np.einsum("pb,pba->pa", vals, T)                                 # (P, A)
        Gx = np.einsum("pbj,pba->paj", dx, T)                                # (P, A, 3)
        x0 = self._element_vectors(self.mesh.q0)[el]                         # (P, A, 3)
        G = reference_metric(x0, Gx[:, None], self.director[el])[2][:, 0]    # (P, A, 3) local frame
        return MaterialPoints(el, N, G)

    def position_at(self, q, elements, points=None) -> np.ndarray:
        """Positions r = S T p (P, 3) [m] of material points: ``(elements, points)`` or
        a :class:`MaterialPoints` from :meth:`material_points`."""
        mp = self._points(elements, points)
        return np.einsum("pa,pai->pi", mp.N, self._element_vectors(q)[mp.elements])

    def strain_at(self, q, elements, points=None) -> np.ndarray:
        """Green-Lagrange strain (P, 3, 3) at material points (as in :meth:`position_at`), in the
        local shell frame of the reference (global x, y, z for a plate in the xy plane)."""
        mp = self._points(elements, points)
        return green_lagrange(np.einsum("pai,paj->pij", self._element_vectors(q)[mp.elements], mp.G))

    def stress_at(self, q, elements, points=None) -> np.ndarray:
        """Second Piola-Kirchhoff stress (P, 3, 3) [Pa] at material points."""
        return self.material.stress(self.strain_at(q, elements, points))

    def _points(self, elements, points) -> "MaterialPoints":
        return elements if isinstance(elements, MaterialPoints) else self.material_points(elements, points)

    def nodal_strain(self, q, chi: float = 0.0) -> np.ndarray:
        """Strain (E, n_nodes_per_element, 3, 3) at each element's nodes, layer ``chi``, in the
        local shell frame of the reference (see :func:`shell_frame`).

        ANCF elements give the same value at a shared node from every element;
        conventional elements need not.
        """
        pts = self.element.node_points().copy()
        pts[:, -1] = chi
        _, Gx = shape_gradients(self.element, pts, self.D, self.T)        # all elements at once
        G = reference_metric(self._element_vectors(self.mesh.q0), Gx, self.director)[2]
        F = np.matmul(self._element_vectors(q).transpose(0, 2, 1)[:, None], G)
        return green_lagrange(F)

    def nodal_stress(self, q, chi: float = 0.0) -> np.ndarray:
        """Second Piola-Kirchhoff stress (E, n_nodes_per_element, 3, 3) [Pa] at each element's nodes."""
        return self.material.stress(self.nodal_strain(q, chi))

    def locate(self, point, chi: float = 0.0) -> list[tuple[int, np.ndarray]]:
        """Elements of the straight mesh containing ``point`` (x, y, z) [m] and its
        parametric coordinates in each (all elements when it lies on a shared edge or node)."""
        p = np.asarray(point, float)
        verts = self.mesh.corner_vertices()
        out = []
        if self.element.cell == "triangle":
            from exudyn_ancf_tri.core.geometry import volume_coordinates
            vc = volume_coordinates(np.broadcast_to(p, (self.nE, 3)), verts, self.mesh.thickness)
            inside = np.all(vc[:, :3] >= -1e-10, axis=1) & (np.abs(vc[:, 3]) < 1e-8)
            for e in np.flatnonzero(inside):
                out.append((int(e), np.r_[vc[e, :3], chi]))
        else:
            u = np.einsum("eij,ej->ei", self.D, p - verts[:, 0])
            inside = np.all((u[:, :2] >= -1e-10) & (u[:, :2] <= 1 + 1e-10), axis=1) & (np.abs(u[:, 2]) < 1e-8)
            for e in np.flatnonzero(inside):
                out.append((int(e), np.r_[u[e, :2], chi]))
        if not out:
            raise ValueError(f"point {p.tolist()} lies in no element of the straight mesh")
        return out
