"""The product's remedies: one :class:`Remedy` (a name and its strategies) per registry entry.

Measured in validation/obstacle_course.py (REPORT Sec. 13; the rejected candidates and the partial
remedies "ansz", "am1", ... are study code: validation/assumed_candidates.py).
"""
from __future__ import annotations

from dataclasses import dataclass

from exudyn_ancf_tri.kernels.assumed.fields import MEMBRANE, SHEAR, Projection, Strategy, ThicknessTying
from exudyn_ancf_tri.kernels.assumed.regge import ReggeMembrane


@dataclass(frozen=True)
class Remedy:
    """An assumed-strain remedy: ``name`` (None: the compatible strains) and ``parts``, the
    strategies that build the fixed map, in order (a later part may correct an earlier one's rows).
    Two parts may not set the same Voigt component."""
    name: str | None
    parts: tuple = ()

    def __post_init__(self):
        owner = {}
        for part in self.parts:
            if not isinstance(part, Strategy):
                raise TypeError(f"remedy {self.name!r}: {part!r} is no assumed-strain Strategy")
            for v in part.components:
                if v in owner:
                    raise ValueError(f"remedy {self.name!r}: {type(owner[v]).__name__} and {type(part).__name__} "
                                     f"both set the Voigt component {v}; give each component one part")
                owner[v] = part


#: the compatible strains (a plain element through AssumedStrainKernels)
PLAIN = Remedy(None)

#: name -> Remedy: the registered variants' (core/elements/assumed.py) and those README recommends
REMEDIES = {r.name: r for r in (
    # FNMC-AS, TN1Q-AS, SNQ-AS: E_zz tied at the corners, P1 membrane and transverse shear
    Remedy("ansz-ams1", (ThicknessTying(), Projection(MEMBRANE + SHEAR, 1))),
    # stabilized P0 membrane and shear, the P1 deviation from the element mean at 0.1 (FNMC / TN1Q: cylinder
    # 8x8 0.897, hemisphere 0.992, roof 1.008; linear and small-strain analyses only: the 1-s pendulum
    # inverts an element at 0.15 s, so no variant)
    Remedy("ansz-ams1-st", (ThicknessTying(), Projection(MEMBRANE + SHEAR, 1, fraction=0.1))),
    # SNQ-ST: the same at 0.5 (SNQ 8x8 cylinder 1.008, hemisphere 0.963, roof 1.006)
    Remedy("ansz-ams1-st5", (ThicknessTying(), Projection(MEMBRANE + SHEAR, 1, fraction=0.5))),
    # SNQ-RM: the membrane strain's Regge interpolant, P1 shear (SNQ 8x8 cylinder 0.953, hemisphere
    # 0.969, roof 0.997); spurious modes on FNMC / TN1Q
    Remedy("ansz-rm-s1", (ThicknessTying(), Projection(SHEAR, 1), ReggeMembrane(1))),
)}


def resolve_remedy(remedy) -> Remedy:
    """A :class:`Remedy` from a name of :data:`REMEDIES`, a Remedy, or None (:data:`PLAIN`)."""
    if remedy is None:
        return PLAIN
    if isinstance(remedy, Remedy):
        return remedy
    if isinstance(remedy, str):
        if remedy not in REMEDIES:
            raise ValueError(f"unknown remedy {remedy!r}; known: {sorted(REMEDIES)} (the study's candidates: "
                             "validation/assumed_candidates.py)")
        return REMEDIES[remedy]
    raise TypeError(f"remedy must be a name of REMEDIES, a Remedy or None, got {type(remedy).__name__}")
