"""SNQ: conventional six-node quadratic triangle with extensible directors (Appendix, A.2).

::

        3             corners 1-3 and mid-side nodes 4 (edge 1-2), 5 (2-3), 6 (3-1):
        |\\            r, r_z each (6 coordinates), 36 in all.
        6 5           Slope functions (W/2) chi s_i as in the Appendix (s12 = 2W zeta xi chi);
        |  \\          the factor W/2 = |w| sits in T.
        1-4-2
"""
from exudyn_ancf_tri.core.quadrature import table2
from exudyn_ancf_tri.core.elements.base import ElementType


class SNQ(ElementType):
    name = "SNQ"
    cell = "triangle"
    node_roles = ("corner",) * 3 + ("midside",) * 3
    node_kinds = ("director",) * 6
    description = "conventional six-node quadratic triangle, position + director slope (36 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        xi, eta, zeta, chi = cls.variables()
        s1 = xi * (xi - (eta + zeta))
        s3 = eta * (eta - (zeta + xi))
        s5 = zeta * (zeta - (xi + eta))
        s7, s9, s11 = 4 * xi * eta, 4 * eta * zeta, 4 * zeta * xi
        # (A.2): s2 = (W/2) xi chi (1 - 2(eta+zeta)) = (W/2) chi s1 on xi+eta+zeta = 1
        return [s1, xi * chi * (1 - 2 * (eta + zeta)),
                s3, eta * chi * (1 - 2 * (zeta + xi)),
                s5, zeta * chi * (1 - 2 * (xi + eta)),
                s7, chi * s7, s9, chi * s9, s11, chi * s11]

    @classmethod
    def default_rule(cls):
        # F is quadratic-free (linear) in-plane, energy degree 4; Table 2 (degree 6) is ample
        # and keeps SNQ on the ANCF triangles' rule.
        return table2()
