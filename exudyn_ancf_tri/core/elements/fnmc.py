"""FNMC: four-node mixed-coordinate ANCF triangle, complete cubic (Sec. 4, Eq. 25).

::

        3                 nodes 1-3: r, r_x, r_y, r_z (12 coordinates each)
        |\\                node 4 (centre, xi = eta = zeta = 1/3): r (3)
        | \\               39 coordinates; e order (Eq. 24, as corrected in ERRATA):
        | 4 \\             r1 r1_eta r1_zeta r1_chi  r2 r2_zeta r2_xi r2_chi
        1----2            r3 r3_xi r3_eta r3_chi  r4
"""
from exudyn_ancf_tri.core.quadrature import table2
from exudyn_ancf_tri.core.elements.base import ElementType


class FNMC(ElementType):
    name = "FNMC"
    cell = "triangle"
    node_roles = ("corner", "corner", "corner", "centre")
    node_kinds = ("full", "full", "full", "position")
    description = "ANCF four-node mixed-coordinate triangle (complete cubic, 39 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        xi, eta, zeta, chi = cls.variables()
        return [
            xi * (xi**2 + 3 * xi * (eta + zeta) - 7 * eta * zeta),     # s1
            xi * eta * (xi - zeta),                                    # s2
            xi * zeta * (xi - eta),                                    # s3
            xi * chi,                                                  # s4
            eta * (eta**2 + 3 * eta * (zeta + xi) - 7 * zeta * xi),    # s5
            eta * zeta * (eta - xi),                                   # s6
            eta * xi * (eta - zeta),                                   # s7
            eta * chi,                                                 # s8
            zeta * (zeta**2 + 3 * zeta * (xi + eta) - 7 * xi * eta),   # s9
            zeta * xi * (zeta - eta),                                  # s10
            zeta * eta * (zeta - xi),                                  # s11
            zeta * chi,                                                # s12
            27 * xi * eta * zeta,                                      # s13
        ]

    @classmethod
    def default_rule(cls):
        return table2()
