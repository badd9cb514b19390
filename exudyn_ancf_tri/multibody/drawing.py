"""Exudyn's own drawing of a plate body (its renderer and ``SolutionViewer``).

:func:`drawing_triangles` gives :func:`~exudyn_ancf_tri.add_plate` the plain triangle mesh over
the body's NodePoints (indices local to the object's ``nodeNumbers``; quads split in two).
:meth:`PlateDrawing.show_field` replaces it by a graphics user function that colours the
corner-node triangles by a nodal shell field at the drawn (Visualization) state.
"""
from __future__ import annotations

import exudyn as exu
import numpy as np


def corner_triangles(mesh) -> np.ndarray:
    """Triangles (T, 3) over the mesh's corner nodes; a quad gives two (0, 1, 2) and (0, 2, 3)."""
    c = mesh.connectivity[:, :mesh.element.n_corners()]
    return c if c.shape[1] == 3 else np.r_[c[:, [0, 1, 2]], c[:, [0, 2, 3]]]


def drawing_triangles(mesh, local_point_index: dict, pinned_nodes) -> list[list[int]]:
    """Triangles over NodePoints for Exudyn's renderer, as local indices (``local_point_index``:
    mesh node -> its NodePoint's index in the object's ``nodeNumbers``); quads split in two.
    Triangles touching a pinned (ground) node are left out of the drawing."""
    tris = corner_triangles(mesh)
    keep = ~np.isin(tris, pinned_nodes).any(axis=1)
    return [[local_point_index[k] for k in t] for t in tris[keep]]


class PlateDrawing:
    """Field colours in Exudyn's drawing of a PlateBody (a mixin; it uses ``mesh``, ``kernels``,
    ``mbs``, ``object_number`` and :meth:`coordinates`)."""

    def show_field(self, field: str = "von_mises_top", component: int = 0, limits=None, cmap: str = "viridis") -> None:
        """Colour Exudyn's own drawing of this plate (renderer and ``SolutionViewer``) by a nodal
        shell field of :func:`~exudyn_ancf_tri.results.vtu.nodal_fields` (``component`` of a
        multi-component one, Voigt 0..5 for strain/stress), at the drawn (Visualization) state:
        a ``graphicsDataUserFunction`` draws the corner-node triangles (those at pinned nodes
        too) with per-node colours of matplotlib's ``cmap`` over ``limits`` (lo, hi) (default:
        each frame's range, written beside the plate) and replaces the plain ``triangleMesh``."""
        import matplotlib
        import exudyn.graphics as graphics
        from exudyn_ancf_tri.results.vtu import nodal_fields
        values = nodal_fields(self.kernels, self.mesh.q0)
        if field not in values:
            raise ValueError(f"field must be one of {sorted(values)}, got {field!r}")
        if not 0 <= component < values[field].shape[1]:
            raise ValueError(f"component of {field!r} must lie in 0..{values[field].shape[1] - 1}, got {component!r}")
        colormap = matplotlib.colormaps[cmap]
        nc = self.mesh.n_corner_nodes
        tris = corner_triangles(self.mesh)
        edges = np.unique(np.sort(np.stack([tris, np.roll(tris, -1, axis=1)], axis=2).reshape(-1, 2), axis=1), axis=0)
        vis = exu.ConfigurationType.Visualization

        def draw(mbs, itemNumber):
            q = self.coordinates(vis)
            x = self.mesh.positions(q)[:nc]
            v = nodal_fields(self.kernels, q)[field][:, component]
            lo, hi = limits if limits is not None else (float(v.min()), float(v.max()))
            colors = colormap(np.clip((v - lo) / (hi - lo if hi > lo else 1.0), 0.0, 1.0))
            corner = x[np.argmin(x[:, 0] + x[:, 1])] + [0.0, 0.0, 0.15 * np.ptp(x, axis=0).max()]
            label = graphics.Text(point=list(corner), color=[0, 0, 0, 1],
                                  text=f"{field}[{component}]: {lo:.3g} .. {hi:.3g}")
            return [{"type": "TriangleList", "points": x, "colors": colors, "triangles": tris,
                     "edges": edges, "edgeColor": np.array([0.15, 0.15, 0.15, 1.0])}, label]
        self.field_drawing = draw                      # (mbs, itemNumber) -> graphics data list
        self.mbs.SetObjectParameter(self.object_number, "VgraphicsDataUserFunction", draw)
        self.mbs.SetObjectParameter(self.object_number, "VtriangleMesh", [])
