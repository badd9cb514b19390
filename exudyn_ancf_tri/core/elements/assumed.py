"""Assumed-strain variants of the ANCF triangles (issue 12, ours; not in the paper).

``FNMC-AS``, ``TN1Q-AS`` and ``SNQ-AS`` (and ``SNQ-ST``: the stabilized remedy "ansz-ams1-st5",
less stiff on curved shells; it passes the linear obstacle course at 8 x 8, but its error in the
large-strain Sec. 9.3 pendulum is 2.4x SNQ's; ``SNQ-RM``: the Regge-interpolated membrane strain
"ansz-rm-s1", parameter-free, passes the course at 8 x 8 too, its pendulum error 1.1x SNQ's;
validation/REPORT.md section 13) are FNMC, TN1Q and SNQ with the same shape functions,
nodes and coordinates (and so the same constant mass matrix); only the strain that enters the
strain energy differs: :class:`~exudyn_ancf_tri.kernels.mesh_kernels.MeshKernels` of a mesh of a variant is an
:class:`~exudyn_ancf_tri.kernels.assumed.AssumedStrainKernels` with the remedy named by
``assumed_strain`` (E_zz tied at the corner nodes, P1 membrane and transverse-shear strain). They
live in :data:`~exudyn_ancf_tri.core.elements.base.VARIANTS`, not in ``ELEMENTS`` (the paper's studies
loop over ELEMENTS); :func:`~exudyn_ancf_tri.core.elements.element` finds both, and the registry-wide
invariant tests (tests/conftest.py ``element_name``) run on both.

    mesh = plate("FNMC-AS", 1.0, 1.0, 0.01, nm=4, reference=cylindrical_panel(2.0))
    kern = MeshKernels(mesh, law)          # -> AssumedStrainKernels, remedy "ansz-ams1"
"""
from exudyn_ancf_tri.core.elements.fnmc import FNMC
from exudyn_ancf_tri.core.elements.snq import SNQ
from exudyn_ancf_tri.core.elements.tn1q import TN1Q

#: the remedy the variants use (exudyn_ancf_tri.kernels.assumed.REMEDIES)
VARIANT_REMEDY = "ansz-ams1"
#: SNQ-ST's remedy: as ansz-ams1, the P1 fields' deviation from the element mean at 0.5 (stabilized
#: P0 membrane and shear). No FNMC-ST / TN1Q-ST: at the fraction that helps them (0.1, "ansz-ams1-st",
#: selectable as add_plate(strain=...)) the large-strain Sec. 9.3 pendulum inverts an element at 0.15 s
STABILIZED_REMEDY_SNQ = "ansz-ams1-st5"
#: SNQ-RM's remedy: the membrane strain's thickness mean replaced by its P1 Regge interpolant (the
#: tangential strains at the edges' two Gauss points, shared with the neighbour, and the element
#: means; Neunteufel and Schoeberl 2021), P1 shear: parameter-free; passes the obstacle course at 8 x 8
#: (on FNMC / TN1Q it has spurious modes: P1 Regge does not see their cubic fields' bubbles)
REGGE_REMEDY_SNQ = "ansz-rm-s1"


class FNMC_AS(FNMC):
    name = "FNMC-AS"
    assumed_strain = VARIANT_REMEDY
    description = "FNMC with assumed strains (E_zz tied at the corners, P1 membrane + shear strain)"


class TN1Q_AS(TN1Q):
    name = "TN1Q-AS"
    assumed_strain = VARIANT_REMEDY
    description = "TN1Q with assumed strains (E_zz tied at the corners, P1 membrane + shear strain)"


class SNQ_AS(SNQ):
    name = "SNQ-AS"
    assumed_strain = VARIANT_REMEDY
    description = "SNQ with assumed strains (E_zz tied at the corners, P1 membrane + shear strain)"


class SNQ_RM(SNQ):
    name = "SNQ-RM"
    assumed_strain = REGGE_REMEDY_SNQ
    description = ("SNQ with assumed strains (E_zz tied at the corners, Regge-interpolated membrane strain, "
                   "P1 transverse shear)")


class SNQ_ST(SNQ):
    name = "SNQ-ST"
    assumed_strain = STABILIZED_REMEDY_SNQ
    description = ("SNQ with assumed strains (E_zz tied at the corners, stabilized P0 membrane + shear: "
                   "element mean + 0.5 (P1 - mean))")
