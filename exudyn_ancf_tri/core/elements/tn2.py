"""TN2: three-node ANCF triangle from incomplete cubic polynomials (Sec. 6, Eq. 37).

::

        3             nodes 1-3: r, r_x, r_y, r_z (12 coordinates each), 36 in all;
        |\\            same e order as TN1
        | \\
        1--2
"""
from exudyn_ancf_tri.core.quadrature import table2
from exudyn_ancf_tri.core.elements.base import ElementType


class TN2(ElementType):
    name = "TN2"
    cell = "triangle"
    node_roles = ("corner",) * 3
    node_kinds = ("full",) * 3
    description = "ANCF three-node triangle, incomplete cubic from the outset (36 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        xi, eta, zeta, chi = cls.variables()
        return [
            xi**2 * (eta + zeta) + xi * (1 - eta**2 - zeta**2),
            xi**2 * eta,
            xi**2 * zeta,
            xi * chi,
            eta**2 * (zeta + xi) + eta * (1 - zeta**2 - xi**2),
            eta**2 * zeta,
            eta**2 * xi,
            eta * chi,
            zeta**2 * (xi + eta) + zeta * (1 - xi**2 - eta**2),
            zeta**2 * xi,
            zeta**2 * eta,
            zeta * chi,
        ]

    @classmethod
    def default_rule(cls):
        return table2()
