"""Quadrature tables: exactness, Table 2 as printed, and the convergence check behind each default rule."""
from math import factorial

import numpy as np
import pytest

from exudyn_ancf_tri import ELEMENTS, MeshKernels, plate, table2, transform_coordinates, triangle_prism_rule
from exudyn_ancf_tri.core.quadrature import quad_rule, triangle_rule
from tests.conftest import PLATE_91, large_deformation


@pytest.mark.parametrize("degree", [1, 2, 4, 6, 9, 14])
def test_triangle_rules_are_exact_to_their_degree(degree):
    bary, w = triangle_rule(degree)
    np.testing.assert_allclose(bary.sum(1), 1.0, atol=1e-14)
    assert w.sum() == pytest.approx(0.5, abs=1e-14)
    for a in range(degree + 1):
        for b in range(degree + 1 - a):
            c = degree - a - b
            exact = factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 2)
            got = np.sum(w * bary[:, 0]**a * bary[:, 1]**b * bary[:, 2]**c)
            assert got == pytest.approx(exact, rel=1e-12, abs=1e-15), (a, b, c)


def test_table2_as_printed():
    r = table2()
    assert r.npoints == 24
    assert r.weights.sum() == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_array_equal(r.points[:12, 3], 0.577350269189626)
    np.testing.assert_array_equal(r.points[12:, 3], -0.577350269189626)
    # row a and row j of the table
    np.testing.assert_array_equal(r.points[0], [0.063089014491502, 0.873821971016996, 0.063089014491502, 0.577350269189626])
    np.testing.assert_array_equal(r.points[9, :3], [0.249286745170910, 0.501426509658179, 0.249286745170910])
    assert r.weights[9] == 0.058393137863189


def test_quad_rule_weights():
    r = quad_rule(5, 2)
    assert r.weights.sum() == pytest.approx(2.0, rel=1e-14)


def _energy(name, rule, steel):
    mesh = plate(name, **PLATE_91, nm=1, pattern="symmetric")
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    return MeshKernels(mesh, steel, rule).strain_energy(q)


# Measured relative in-plane quadrature errors of the strain energy at the strongly
# deformed state of large_deformation() (1 symmetric macro-element), against a rule exact
# in-plane (energy density: degree 8 for the cubic ANCF triangles and SNQ, 4 for TNL):
#   FNMC Table 2: 2.8e-8   TN1: 2.3e-4   TN2: 2.7e-5   SNQ Table 2: 1.6e-8
#   TNL degree-4 6-point rule: exact   RECT 5x5 Gauss: exact (degree 9 per direction)
# The 2 thickness points against 4 change the energy by 2e-6 for every element.
@pytest.mark.parametrize("name", sorted(ELEMENTS))
def test_default_rule_converged(name, steel):
    et = ELEMENTS[name]
    exact_inplane = quad_rule(12, 2) if et.cell == "quad" else triangle_prism_rule(20, 2)
    U_ref = _energy(name, exact_inplane, steel)
    err = abs(_energy(name, et.default_rule(), steel) - U_ref) / U_ref
    bound = 1e-3 if name in ("FNMC", "TN1", "TN2") else 1e-7     # paper's rule; ours chosen exact-or-better
    assert err < bound
    coarser = quad_rule(4, 2) if et.cell == "quad" else triangle_prism_rule(2, 2)
    assert abs(_energy(name, coarser, steel) - U_ref) / U_ref > 10 * err   # the check can tell rules apart
    thick4 = quad_rule(12, 4) if et.cell == "quad" else triangle_prism_rule(20, 4)
    assert abs(_energy(name, thick4, steel) - U_ref) / U_ref < 1e-5
