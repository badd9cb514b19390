"""exudyn-ancf-tri: ANCF triangular plate/shell elements (FNMC, TN1, TN2) for Exudyn.

Pure-numpy core (no exudyn import here): element declarations, quadrature,
materials, meshes and vectorized mesh kernels. The Exudyn bridge lives in
:mod:`exudyn_ancf_tri.multibody.bridge`, the only module that imports exudyn.

Quick start::

    from exudyn_ancf_tri import plate, SaintVenantKirchhoff, MeshKernels
    mesh = plate("FNMC", length=1.0, width=1.0, thickness=0.1, nm=4)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(2.1e6, 0.27, 7860))
    M = kern.mass_matrix(); fg = kern.body_force([0, 0, -9.81])
"""
from exudyn_ancf_tri.core.elements.base import ELEMENTS
from exudyn_ancf_tri.core.elements import ANCF_TRIANGLES, element
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.core.materials.svk import PlaneStressCorrectedSVK, SaintVenantKirchhoff
from exudyn_ancf_tri.meshes.mesh import (Mesh, cylindrical_panel, patch_triangulation, plate, quad_grid,
                                         rectangle_triangulation, tube, tensor_quad_grid,
                                         transform_coordinates, spherical_cap, twisted_plate)
from exudyn_ancf_tri.core.quadrature import table2

__version__ = "0.1.0"

__all__ = ["ELEMENTS", "ANCF_TRIANGLES", "element", "MeshKernels", "ElementInversionError",
           "SaintVenantKirchhoff", "PlaneStressCorrectedSVK", "Mesh", "plate", "quad_grid", "rectangle_triangulation",
           "patch_triangulation", "tensor_quad_grid",
           "cylindrical_panel", "twisted_plate", "spherical_cap", "tube", "transform_coordinates", "table2"]
