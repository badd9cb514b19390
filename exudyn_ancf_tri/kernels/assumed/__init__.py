"""Assumed strains against the locking of the curved ANCF triangles (issue 12).

Measured first (validation/obstacle_course.py, energy split of the plain solutions): on the
pinched hemisphere at 4 x 4, 88 % of FNMC's strain energy is in the thickness strain E_zz
(curvature thickness locking: the fibre r_z is interpolated linearly between nodal fibres of a
curved reference, so a pure rotation of the nodal fibres stretches the fibre between the nodes),
while 80 % of SNQ's is in the membrane strain (membrane locking).

A remedy replaces the compatible Green-Lagrange strain E at the rule's points by E* = M E(points +
tying points) (+ cross terms X E_s between components), a fixed linear map per element, so a rigid
motion (E = 0 everywhere) gives E* = 0 and zero force under any finite rotation; U = sum dV psi(E*)
is frame indifferent; mass matrix and nodal coordinates are untouched; force and tangent are the
exact derivatives of U (B and S~ on the extended point set):

    Q = -sum_k B_k^T S~_k,   S~_k = sum_q M[q, k] dV_q S(E*_q)        (per Voigt component)
    K = sum_q B*_q^T (dV_q C) B*_q + sum_k S~_k : d2E_k/dx2,  B*_q = sum_k M[q, k] B_k

Strategies (:class:`~.fields.Strategy`; each builds its part of M / the cross terms and evaluates
its part of the strain output at any material point):

* :class:`~.fields.ThicknessTying` ("ansz"): E_zz tied at the corner nodes per thickness layer (ANS).
* :class:`~.fields.Projection` (degree d, components; "am1": membrane, "ams1": membrane and
  transverse shear, "s1": shear alone): the per-element L2 projection of the thickness mean, bending
  part compatible; with ``fraction`` f ("st"): element mean + f (P1 - mean).
* :class:`~.regge.ReggeMembrane` ("rm"): the membrane strain's P1 Regge interpolant (tangential
  strains at the edges' Gauss points, element means; Neunteufel and Schoeberl 2021).

A remedy is one :class:`~.remedies.Remedy` (name, strategies in order), registered in
:data:`~.remedies.REMEDIES`: the variants' "ansz-ams1" (FNMC-AS, TN1Q-AS, SNQ-AS), "ansz-ams1-st5"
(SNQ-ST), "ansz-rm-s1" (SNQ-RM) and "ansz-ams1-st" (add_plate(strain=...), FNMC / TN1Q, linear
analyses). To add one, add an entry there, e.g.
``Remedy("ansz-am1-s1", (ThicknessTying(), Projection(MEMBRANE, 1), Projection(SHEAR, 1)))``;
a new kind of field is a new Strategy (``components``, ``build``, ``strain``). The rejected
candidates (Kirchhoff bending kb / kbd / kt, tied shear mitc, stabilized shear sst, P0 fields,
Regge degree 2) are study code: validation/assumed_candidates.py (REPORT Sec. 13).

Laws with a constant Voigt tangent (SVK, PlaneStressCorrectedSVK): force, strain energy and
tangent also compiled (numba, :mod:`~exudyn_ancf_tri.kernels.compiled_assumed`, tested against this
numpy path). Laminates (the map carried to their ply-wise thickness points) and strain-dependent laws
(NeoHookean, MooneyRivlin) run on numpy (:mod:`~.materials`). Strain and stress outputs (strain_at, stress_at,
nodal_strain, the Exudyn strain / stress sensors, ``shell_results``) give the assumed strain at any
material point (equal to :meth:`AssumedStrainKernels.assumed_strain` at the rule's points; the
compatible strain of an assumed-strain solution carries unpenalized higher-order membrane parts,
e.g. 7x the plain element's strain at the Sec. 9.3 pendulum's point C).

Example::

    kern = AssumedStrainKernels(mesh, PlaneStressCorrectedSVK(E, nu, rho), remedy="ansz-ams1")
    u = solve_linear(kern, fixed, f)
"""
from exudyn_ancf_tri.kernels.assumed.fields import (MEMBRANE, SHEAR, THICKNESS, FixedMap, PointStrains,
                                                    Projection, Strategy, ThicknessTying)
from exudyn_ancf_tri.kernels.assumed.regge import ReggeMembrane
from exudyn_ancf_tri.kernels.assumed.remedies import PLAIN, REMEDIES, Remedy, resolve_remedy
from exudyn_ancf_tri.kernels.assumed.strain_output import AssumedMaterialPoints
from exudyn_ancf_tri.kernels.assumed.kernels import AssumedStrainKernels, remedy_kernels

__all__ = ["MEMBRANE", "SHEAR", "THICKNESS", "FixedMap", "PointStrains", "Projection", "Strategy", "ThicknessTying",
           "ReggeMembrane", "PLAIN", "REMEDIES", "Remedy", "resolve_remedy", "AssumedMaterialPoints",
           "AssumedStrainKernels", "remedy_kernels"]
