"""TNL: conventional three-node linear triangle with extensible directors (Appendix, A.1).

::

        3             nodes 1-3: r, r_z (6 coordinates each), 18 in all.
        |\\            Position field r = sum_k s_k (r^k + (W/2) chi r_z^k): the paper's
        | \\           slope functions (W/2) chi s_k; the factor W/2 = |w| sits in T.
        1--2
"""
from exudyn_ancf_tri.core.quadrature import triangle_prism_rule
from exudyn_ancf_tri.core.elements.base import ElementType


class TNL(ElementType):
    name = "TNL"
    cell = "triangle"
    node_roles = ("corner",) * 3
    node_kinds = ("director",) * 3
    description = "conventional three-node linear triangle, position + director slope (18 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        xi, eta, zeta, chi = cls.variables()
        return [xi, xi * chi, eta, eta * chi, zeta, zeta * chi]

    @classmethod
    def default_rule(cls):
        # F is linear in-plane, the SVK energy density of degree 4: the 6-point
        # degree-4 rule integrates it exactly in-plane (checked in tests).
        return triangle_prism_rule(4, 2, name="triangle deg4 (6) x 2")
