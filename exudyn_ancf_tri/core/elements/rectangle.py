"""ANCF fully parameterized rectangular plate (Mikkola and Shabana 2003; Chrono ANCF 3443).

::

      4-----3       4 nodes, r, r_x, r_y, r_z each: 48 coordinates.
      |     |       Parametric (xi, eta) in [0, 1]^2 along sides 1-2 and 1-4, chi in [-1, 1].
      1-----2       e order per node: r, r_xi, r_eta, r_chi.

Position basis per component (16 terms): the 12-term cubic of the classical
non-conforming rectangle for the mid-surface,
``1, xi, eta, xi^2, xi eta, eta^2, xi^3, xi^2 eta, xi eta^2, eta^3, xi^3 eta, xi eta^3``,
plus ``chi * (1, xi, eta, xi eta)`` for the transverse gradient. The shape functions
are the dual basis of the nodal functionals (value, d/dxi, d/deta at chi = 0, d/dchi),
obtained by inverting the 16 x 16 interpolation matrix.
"""
import numpy as np

from exudyn_ancf_tri.core.quadrature import quad_rule
from exudyn_ancf_tri.core.elements.base import ElementType


class ANCFRectangle(ElementType):
    name = "RECT"
    cell = "quad"
    node_roles = ("corner",) * 4
    node_kinds = ("full",) * 4
    description = "ANCF fully parameterized rectangular plate, Mikkola-Shabana (48 coordinates)"

    @classmethod
    def basis_polynomials(cls):
        xi, eta, chi = cls.variables()
        mid = [xi**0, xi, eta, xi**2, xi * eta, eta**2, xi**3, xi**2 * eta, xi * eta**2,
               eta**3, xi**3 * eta, xi * eta**3]
        return mid + [chi * m for m in (xi**0, xi, eta, xi * eta)]

    @classmethod
    def shape_polynomials(cls):
        basis = cls.basis_polynomials()
        coeff = np.linalg.inv(cls.apply_functionals(basis))   # (n_basis, n_functional)
        coeff[np.abs(coeff) < 1e-13] = 0.0
        out = []
        for j in range(coeff.shape[1]):
            p = 0 * basis[0]
            for i, b in enumerate(basis):
                if coeff[i, j]:
                    p = p + float(round(coeff[i, j], 12)) * b
            out.append(p)
        return out

    @classmethod
    def default_rule(cls):
        # Chosen by the quadrature convergence check in tests/test_quadrature.py.
        return quad_rule(5, 2)
