"""TN1Q: TN1 with a quadratic-preserving elimination of the FNMC centre node (not in the paper).

TN1 (Eq. 29) sets the centre node to the mean of 9 boundary points, r4 = (1/9) sum r^i, which
is wrong for quadratic fields (f = xi^2: 19/81 instead of 1/9), so TN1 cannot represent
constant curvature and locks in bending (validation/locking.py). TN1Q uses the centroid value
that every quadratic satisfies exactly: Taylor expansion from each corner to the centroid c,
averaged over the corners, gives

    r4 = 1/3 (r1 + r2 + r3) + 1/18 (r1_eta + r1_zeta + r2_zeta + r2_xi + r3_xi + r3_eta)

(the corners' in-plane volume gradients, each along a side; c - v_i = 1/3 of both sides from
node i). Same 36 coordinates and node layout as TN1; s_k = s_k(FNMC) + w_k s_13(FNMC).
"""
from fractions import Fraction

from exudyn_ancf_tri.core.quadrature import table2
from exudyn_ancf_tri.core.elements.base import ElementType
from exudyn_ancf_tri.core.elements.fnmc import FNMC

#: centre-node weights on the 12 corner entries of e (TN1's e order; r_chi entries 0)
CENTRE_WEIGHTS = [Fraction(1, 3), Fraction(1, 18), Fraction(1, 18), 0] * 3


class TN1Q(ElementType):
    name = "TN1Q"
    cell = "triangle"
    node_roles = ("corner",) * 3
    node_kinds = ("full",) * 3
    description = "ANCF three-node triangle, FNMC centre node eliminated preserving quadratics (36 coordinates)"

    @classmethod
    def shape_polynomials(cls):
        s = FNMC.shape_polynomials()
        return [sk + w * s[12] if w else sk for sk, w in zip(s[:12], CENTRE_WEIGHTS)]

    @classmethod
    def default_rule(cls):
        return table2()
