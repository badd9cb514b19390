"""The mesh kernels: mass, forces, tangents and strains of a mesh on the numpy reference path
(:mod:`.mesh_kernels`, with the kinematics of :mod:`.kinematics`) or compiled (:mod:`.compiled`),
the assumed-strain variants (:mod:`.assumed`), load vectors (:mod:`.load_vectors`), statics
without Exudyn (:mod:`.statics`), verification helpers and the model checks (:mod:`.diagnostics`)."""
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError, green_lagrange, shell_frame
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.kernels.assumed import AssumedStrainKernels  # also registers the variants' kernels
from exudyn_ancf_tri.kernels.diagnostics import LockingWarning
from exudyn_ancf_tri.kernels.load_vectors import FollowerPressure, resultant
from exudyn_ancf_tri.kernels.statics import solve_linear

__all__ = ["ElementInversionError", "green_lagrange", "shell_frame", "MeshKernels", "AssumedStrainKernels",
           "LockingWarning", "FollowerPressure", "resultant", "solve_linear"]
