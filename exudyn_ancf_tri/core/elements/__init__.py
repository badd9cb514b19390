"""Element registry: ``ELEMENTS['FNMC']`` etc., the assumed-strain variants in ``VARIANTS``
(``"FNMC-AS"``, ...); :func:`element` looks one up by name in both."""
from exudyn_ancf_tri.core.elements.base import ELEMENTS, VARIANTS, ElementType
from exudyn_ancf_tri.core.elements.fnmc import FNMC
from exudyn_ancf_tri.core.elements.tn1 import TN1
from exudyn_ancf_tri.core.elements.tn2 import TN2
from exudyn_ancf_tri.core.elements.tn1q import TN1Q
from exudyn_ancf_tri.core.elements.tnl import TNL
from exudyn_ancf_tri.core.elements.snq import SNQ
from exudyn_ancf_tri.core.elements.rectangle import ANCFRectangle
from exudyn_ancf_tri.core.elements.assumed import FNMC_AS, SNQ_AS, SNQ_RM, SNQ_ST, TN1Q_AS

#: the paper's ANCF triangles
ANCF_TRIANGLES = ("FNMC", "TN1", "TN2")


def element(name: str | type[ElementType]) -> type[ElementType]:
    """The element class registered as ``name`` (case-insensitive), a variant too ("FNMC-AS")."""
    if isinstance(name, type) and issubclass(name, ElementType):
        return name
    key = str(name).upper()
    aliases = {"RECTANGLE": "RECT", "ANCF_RECTANGLE": "RECT", "ANCF3443": "RECT"}
    key = aliases.get(key, key)
    if key in VARIANTS:
        return VARIANTS[key]
    if key not in ELEMENTS:
        raise KeyError(f"unknown element {name!r}; known: {sorted(ELEMENTS) + sorted(VARIANTS)}")
    return ELEMENTS[key]


__all__ = ["ELEMENTS", "VARIANTS", "ElementType", "element", "ANCF_TRIANGLES",
           "FNMC", "TN1", "TN2", "TN1Q", "TNL", "SNQ", "ANCFRectangle", "FNMC_AS", "TN1Q_AS", "SNQ_AS",
           "SNQ_ST", "SNQ_RM"]
