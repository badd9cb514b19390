"""TN1: three-node ANCF triangle from FNMC by eliminating the centre node (Sec. 5, Eq. 32).

::

        3             nodes 1-3: r, r_x, r_y, r_z (12 coordinates each), 36 in all;
        |\\            e order: r1 r1_eta r1_zeta r1_chi  r2 r2_zeta r2_xi r2_chi
        | \\                    r3 r3_xi r3_eta r3_chi
        1--2
"""
from exudyn_ancf_tri.core.quadrature import table2
from exudyn_ancf_tri.core.elements.base import ElementType


class TN1(ElementType):
    name = "TN1"
    cell = "triangle"
    node_roles = ("corner",) * 3
    node_kinds = ("full",) * 3
    description = "ANCF three-node triangle, centre node eliminated (36 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        xi, eta, zeta, chi = cls.variables()
        return [
            xi * (xi**2 + 3 * xi * (eta + zeta) + 2 * eta * zeta),
            xi * eta * (xi - zeta / 3),
            xi * zeta * (xi - eta / 3),
            xi * chi,
            eta * (eta**2 + 3 * eta * (zeta + xi) + 2 * zeta * xi),
            eta * zeta * (eta - xi / 3),
            eta * xi * (eta - zeta / 3),
            eta * chi,
            zeta * (zeta**2 + 3 * zeta * (xi + eta) + 2 * xi * eta),
            zeta * xi * (zeta - eta / 3),
            zeta * eta * (zeta - xi / 3),
            zeta * chi,
        ]

    @classmethod
    def default_rule(cls):
        return table2()
