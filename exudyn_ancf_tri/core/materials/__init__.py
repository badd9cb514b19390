"""Material laws: Green-Lagrange strain E -> second Piola-Kirchhoff stress S, energy density and
Voigt tangent (:mod:`.svk`: Saint-Venant-Kirchhoff and its plane-stress corrected form), the Voigt
notation they share (:mod:`.voigt`) and the measured Poisson thickness locking (:mod:`.poisson`)."""
from exudyn_ancf_tri.core.materials.svk import PlaneStressCorrectedSVK, SaintVenantKirchhoff, VoigtPart

__all__ = ["PlaneStressCorrectedSVK", "SaintVenantKirchhoff", "VoigtPart"]
