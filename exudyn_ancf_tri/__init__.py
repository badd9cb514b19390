"""exudyn-ancf-tri: ANCF triangular plate/shell elements (FNMC, TN1, TN2) for Exudyn.

One import for a model script::

    import exudyn as exu
    from exudyn_ancf_tri import (PlaneStressCorrectedSVK, add_clamp, add_plate, default_settings,
                                 nodes_on_segment, plate, solve_dynamic)

    SC = exu.SystemContainer(); mbs = SC.AddSystem()
    mesh = plate("FNMC", 0.5, 0.2, 0.002, nm=2)                  # 0.5 x 0.2 x 0.002 m, 32 triangles
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(2.1e11, 0.3, 7850), gravity=[0, 0, -9.81])
    add_clamp(body, nodes_on_segment(mesh, [0, 0, 0], [0, 0.2, 0]))   # the edge x = 0 clamped
    s = body.add_position_sensor([0.5, 0.2, 0])                 # a free corner
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(end_time=0.1, step=1e-3))

The package is layered (ARCHITECTURE.md): ``core`` (elements, laws, quadrature; no exudyn, no
mesh) < ``meshes`` < ``kernels`` (numpy reference and compiled) < ``results`` < ``multibody`` (the
only layer that imports exudyn). This face re-exports what a model uses; the Exudyn-side names
(:mod:`exudyn_ancf_tri.multibody`) load on first use, so ``import exudyn_ancf_tri`` and the kernels
alone do not import exudyn.
"""
from importlib import import_module

from exudyn_ancf_tri.core import (ANCF_TRIANGLES, ELEMENTS, VARIANTS, Laminate, LaminateAngleWarning,
                                  MaterialInversionError, MooneyRivlin, NeoHookean, OrthotropicElastic,
                                  PlaneStressCorrectedSVK, Ply, PlyStrengths, Rule, SaintVenantKirchhoff, element,
                                  table2, triangle_prism_rule)
from exudyn_ancf_tri.meshes import (Mesh, cylindrical_panel, map_reference, patch_mesh, patch_triangulation, plate,
                                    quad_grid, read_mesh, rectangle_triangulation, spherical_cap, tensor_quad_grid,
                                    transform_coordinates, tube, twisted_plate, icosphere)
from exudyn_ancf_tri.kernels import (AssumedStrainKernels, ElementInversionError, FollowerPressure, LockingWarning,
                                     MeshKernels, resultant, solve_linear)
from exudyn_ancf_tri.kernels.contact_surfaces import Box, Cylinder, Plane, Sphere
from exudyn_ancf_tri.kernels.contact_triangles import TriangleMesh
from exudyn_ancf_tri.results import animate, mesh_part, ply_results, render_png, shell_fields, von_mises, write_vtu

__version__ = "0.1.0"

#: the Exudyn-side names, imported from exudyn_ancf_tri.multibody on first access
_MULTIBODY = ("PlateBody", "add_plate", "add_vtu_output", "default_settings", "model_parts", "plate_bodies",
              "solution_frames", "solve_dynamic", "solve_static", "start_from_static", "add_clamp", "add_hinge",
              "add_prescribed_motion", "add_weld", "constraint_reaction", "reaction", "add_reaction_sensor",
              "KelvinVoigtDamping", "RayleighDamping",
              "add_line_load", "add_point_load", "add_pressure", "add_traction", "load_vector", "Modes", "plate_modes",
              "clamped_coordinates", "nodes_on_segment", "nodes_where", "rigid_diaphragm_coordinates",
              "simply_supported_coordinates", "Contact", "add_contact", "explicit_step", "PlateContact", "add_plate_contact")


def __getattr__(name):
    if name in _MULTIBODY:
        value = getattr(import_module("exudyn_ancf_tri.multibody"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'exudyn_ancf_tri' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_MULTIBODY))


__all__ = ["ANCF_TRIANGLES", "ELEMENTS", "VARIANTS", "element", "Rule", "table2", "triangle_prism_rule",
           "SaintVenantKirchhoff", "PlaneStressCorrectedSVK", "Laminate", "LaminateAngleWarning", "Ply", "PlyStrengths",
           "OrthotropicElastic", "NeoHookean", "MooneyRivlin", "MaterialInversionError", "Mesh", "plate", "quad_grid", "rectangle_triangulation",
           "patch_triangulation", "patch_mesh", "tensor_quad_grid", "tube", "icosphere", "cylindrical_panel",
           "twisted_plate", "spherical_cap", "map_reference", "transform_coordinates", "read_mesh", "MeshKernels",
           "AssumedStrainKernels", "ElementInversionError", "FollowerPressure", "LockingWarning", "resultant",
           "solve_linear", "Plane", "Sphere", "Cylinder", "Box", "TriangleMesh", "animate", "mesh_part", "ply_results", "render_png", "shell_fields", "von_mises", "write_vtu",
           *_MULTIBODY]
