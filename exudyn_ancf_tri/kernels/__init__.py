"""The mesh kernels: mass, forces, tangents and strains of a mesh, on the numpy reference path
(:mod:`.mesh_kernels`) or compiled (:mod:`.compiled`), with the assumed-strain variants
(:mod:`.assumed_strain`); the loads' vectors, statics and the model checks beside them."""
from exudyn_ancf_tri.kernels.kinematics import ElementInversionError, green_lagrange, shell_frame
from exudyn_ancf_tri.kernels.mesh_kernels import MeshKernels
from exudyn_ancf_tri.kernels.assumed_strain import AssumedStrainKernels  # registers the variants' kernels
