"""The mutants of tools/mutation.py: plausible bugs, one per entry, and the tests that must
catch each.

A mutant is applied by exact text replacement: every ``(original, replacement)`` edit's
original must occur exactly once in the file, else the mutant is reported stale (the code
changed: update the snippet here). Test entries are test files or pytest node ids; entries
whose file does not exist are skipped (optional guards written later). ``equivalent``: why a
mutant that survives is an equivalent mutant (the behaviour it changes is none the package
promises); leave it empty for a mutant that must be killed.

Adding one: pick a bug someone could really write (a sign, a factor, a swapped shape
function, a dropped coordinate, a wrong sensor quantity, a wrong callback factor, an
off-by-one node order), the fastest test files that should catch it, and check it with
``python tools/mutation.py --only ID``.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    edits: list            # [(original snippet, replacement)], applied in order
    description: str
    tests: list            # test files or node ids, run with pytest -x
    equivalent: str = ""   # why it is an equivalent mutant, if it survives by design


P = "exudyn_ancf_tri/"
# test files (fast ones first: pytest -x stops at the first failure)
ELEM, FORMS, QUAD, PATCH = "tests/test_elements.py", "tests/test_paper_forms.py", "tests/test_quadrature.py", "tests/test_patch.py"
KERN, COMP, MAT, MESH = "tests/test_kernels.py", "tests/test_compiled.py", "tests/test_material.py", "tests/test_mesh.py"
LOADS, FILEIO, EXU, CONN = "tests/test_loads.py", "tests/test_fileio.py", "tests/test_exudyn.py", "tests/test_connections.py"
DAMP, INIT, SUPP, SHEAR = "tests/test_damping.py", "tests/test_initial_conditions.py", "tests/test_supports.py", "tests/test_shear_rule.py"
GUARDS, GEN, KILLS = "tests/test_mutant_guards.py", "tests/test_generators.py", "tests/test_mutation_kills.py"

#: obviously wrong everywhere: must be killed, else the copy is not what pytest imports
SANITY = Mutant(
    "sanity", P + "kernels.py",
    [("    return 0.5 * (F.swapaxes(-1, -2) @ F - np.eye(3))", "    return 0.0 * (F.swapaxes(-1, -2) @ F - np.eye(3)) + 1.0")],
    "Green-Lagrange strain replaced by a constant (sanity check of the set-up)", [KERN])

MUTANTS = [
    # ------------------------------------------------------------------ elements
    Mutant("fnmc-s2-sign", P + "elements/fnmc.py",
           [("xi * eta * (xi - zeta),                                    # s2",
             "xi * eta * (zeta - xi),                                    # s2")],
           "FNMC s2 with the sign of its bracket flipped", [ELEM, FORMS]),
    Mutant("fnmc-centre-factor", P + "elements/fnmc.py",
           [("27 * xi * eta * zeta,", "26 * xi * eta * zeta,")],
           "FNMC bubble s13 = 26 xi eta zeta instead of 27", [ELEM, FORMS]),
    Mutant("tn1-third", P + "elements/tn1.py",
           [("xi * eta * (xi - zeta / 3),", "xi * eta * (xi - zeta / 2),")],
           "TN1 s2 with zeta/2 instead of zeta/3", [ELEM, FORMS]),
    Mutant("tn2-swap", P + "elements/tn2.py",
           [("            xi**2 * eta,\n            xi**2 * zeta,\n",
             "            xi**2 * zeta,\n            xi**2 * eta,\n")],
           "TN2 node-1 gradient shape functions s2, s3 swapped", [ELEM, FORMS]),
    Mutant("tn1q-weight", P + "elements/tn1q.py",
           [("[Fraction(1, 3), Fraction(1, 18), Fraction(1, 18), 0] * 3",
             "[Fraction(1, 3), Fraction(1, 9), Fraction(1, 18), 0] * 3")],
           "TN1Q centre weight of r_eta 1/9 instead of 1/18", [ELEM, FORMS]),
    Mutant("snq-midside-factor", P + "elements/snq.py",
           [("s7, s9, s11 = 4 * xi * eta, 4 * eta * zeta, 4 * zeta * xi",
             "s7, s9, s11 = 4 * xi * eta, 4 * eta * zeta, 2 * zeta * xi")],
           "SNQ mid-side function of edge 3-1 with factor 2 instead of 4", [ELEM, PATCH]),
    Mutant("snq-slope", P + "elements/snq.py",
           [("xi * chi * (1 - 2 * (eta + zeta))", "xi * chi * (1 - (eta + zeta))")],
           "SNQ corner-1 slope function with (1 - (eta+zeta)) instead of (1 - 2(eta+zeta))", [ELEM, PATCH]),
    Mutant("tnl-swap", P + "elements/tnl.py",
           [("[xi, xi * chi, eta, eta * chi, zeta, zeta * chi]", "[xi, eta * chi, eta, xi * chi, zeta, zeta * chi]")],
           "TNL slope functions of nodes 1 and 2 swapped", [ELEM, PATCH]),
    Mutant("base-corner-directions", P + "elements/base.py",
           [("[[0, -1, 1, 0], [1, -1, 0, 0], [0, 0, 0, 1]],    # node 2",
             "[[1, -1, 0, 0], [0, -1, 1, 0], [0, 0, 0, 1]],    # node 2")],
           "node 2's two side derivatives (zeta_i, xi_i) in the wrong order", [ELEM, FORMS]),
    Mutant("base-director-length", P + "elements/base.py",
           [("T[:, a + 1, a + 1] = np.linalg.norm(w, axis=-1)   # r_chi = |w| r_z",
             "T[:, a + 1, a + 1] = 1.0   # r_chi = |w| r_z")],
           "TNL/SNQ slope without the director length |w| (r_chi = r_z)", [ELEM, PATCH, KERN]),
    Mutant("base-quad-corner-order", P + "elements/base.py",
           [("np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)",
             "np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)")],
           "RECT corner nodes 3 and 4 in the wrong order (off-by-one node order)", [ELEM, PATCH]),
    # ------------------------------------------------------------------ geometry
    Mutant("geometry-director-half", P + "geometry.py",
           [("return 0.5 * W[:, None] * unit_normal(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])",
             "return W[:, None] * unit_normal(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])")],
           "triangle director W n instead of W/2 n", [ELEM, KERN]),
    # ------------------------------------------------------------------ quadrature
    Mutant("quad-rect-thickness-0.9", P + "quadrature.py",
           [("    chi, wc = gauss_legendre(n_thickness)\n    pts = np.array([[a, b, c] for c in chi for b in u for a in u])",
             "    chi, wc = gauss_legendre(n_thickness)\n    chi = 0.9 * chi\n"
             "    pts = np.array([[a, b, c] for c in chi for b in u for a in u])")],
           "quad rule's thickness Gauss points moved (x 0.9): RECT integrates wrongly (issue 14 table)",
           [QUAD, ELEM, KERN, GUARDS]),
    Mutant("quad-table2-one-layer", P + "quadrature.py",
           [("chi = np.array([TABLE2_CHI, -TABLE2_CHI])", "chi = np.array([TABLE2_CHI, TABLE2_CHI])")],
           "Table 2's two thickness points both on the + layer", [QUAD, ELEM, KERN]),
    Mutant("quad-collapsed-jacobian", P + "quadrature.py",
           [("W = np.outer(wu, wv) * (1 - V)", "W = np.outer(wu, wv)")],
           "collapsed Gauss triangle rule without the (1 - v) Jacobian", [QUAD]),
    Mutant("quad-dunavant-weight", P + "quadrature.py",
           [("np.full(3, 0.109951743655322)] / 2", "np.full(3, 0.109951743655322)] / 3")],
           "degree-4 triangle rule: second orbit's weights / 3 instead of / 2", [QUAD, ELEM]),
    # ------------------------------------------------------------------ material
    Mutant("mat-lame-mu", P + "material.py",
           [("return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))",
             "return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (1 + nu)")],
           "SVK shear modulus E/(1+nu) instead of E/(2(1+nu))", [MAT]),
    Mutant("mat-plane-stress", P + "material.py",
           [("C[:2, :2] = E / (1 - nu**2) * np.array([[1, nu], [nu, 1]])",
             "C[:2, :2] = E / (1 - nu) * np.array([[1, nu], [nu, 1]])")],
           "plane-stress modulus E/(1-nu) instead of E/(1-nu^2)", [MAT]),
    Mutant("mat-engineering-shear", P + "material.py",
           [("return to_voigt(strain) * np.array([1, 1, 1, 2, 2, 2])",
             "return to_voigt(strain) * np.array([1, 1, 1, 1, 1, 1])")],
           "Voigt strain with tensor instead of engineering shears", [MAT, COMP]),
    Mutant("mat-voigt-order", P + "material.py",
           [("VOIGT = ((0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1))",
             "VOIGT = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))")],
           "Voigt order with yz and xy swapped (sensor components, shear split)", [SHEAR, MAT, COMP]),
    # ------------------------------------------------------------------ kernels (numpy path)
    Mutant("kern-gravity-positions-only", P + "kernels.py",
           [("        return self._scatter(Na[:, :, None] * g)",
             "        f = self._scatter(Na[:, :, None] * g)\n"
             "        keep = np.zeros(self.n, bool)\n"
             "        keep[self.mesh.position_indices.ravel()] = True\n"
             "        return np.where(keep, f, 0.0)")],
           "gravity put only on position coordinates, none on gradients (issue 14 table)", [KERN, GUARDS]),
    Mutant("kern-geometric-sign-numpy", P + "kernels.py",
           [("Q, K = self._scatter(force), self._assemble(Kmat + self._expand(Kgeo))",
             "Q, K = self._scatter(force), self._assemble(Kmat - self._expand(Kgeo))")],
           "numpy tangent: geometric stiffness with the wrong sign", [COMP, MAT]),
    Mutant("kern-strain-half", P + "kernels.py",
           [("        strain *= 0.5\n        return F, strain", "        return F, strain")],
           "numpy Green-Lagrange strain without the factor 1/2", [COMP, MAT]),
    Mutant("kern-dV-no-det", P + "kernels.py",
           [("self.dV = self.rule.weights[None] * self.volume[:, None] * det0",
             "self.dV = self.rule.weights[None] * self.volume[:, None]")],
           "volume element without |J0| (wrong on curved references only)", [MESH, KERN]),
    Mutant("kern-frame-left-handed", P + "kernels.py",
           [("return np.stack([t1, np.cross(n, t1), n], axis=-1)",
             "return np.stack([t1, np.cross(t1, n), n], axis=-1)")],
           "local shell frame t2 = t1 x n (left-handed)", [MESH, KERN]),
    Mutant("kern-stress-at-is-strain", P + "kernels.py",
           [("return self.material.stress(self.strain_at(q, elements, points))",
             "return self.strain_at(q, elements, points)")],
           "stress_at returns the strain", [KERN]),
    Mutant("kern-mass-props-all-coordinates", P + "kernels.py",
           [("        trans[self.mesh.offsets[:-1]] = 1.0                 # unit translation: positions only",
             "        trans[:] = 1.0                 # unit translation: positions only")],
           "mass_properties' translation moves gradient coordinates too", [KERN]),
    Mutant("kern-momentum-cross-order", P + "kernels.py",
           [("return trans @ MV, np.cross(R, MV).sum(axis=0)", "return trans @ MV, np.cross(MV, R).sum(axis=0)")],
           "angular momentum v x r instead of r x v", [INIT]),
    Mutant("kern-viscous-unsymmetric", P + "kernels.py",
           [("Edot = 0.5 * (FtFd + FtFd.swapaxes(-1, -2))", "Edot = FtFd")],
           "Kelvin-Voigt strain rate F^T Fdot, not symmetrized (viscous force on rotations)", [DAMP]),
    Mutant("kern-viscous-D-no-eta", P + "kernels.py",
           [("D = self._assemble(eta * Kv)", "D = self._assemble(Kv)")],
           "Kelvin-Voigt velocity jacobian without eta", [DAMP]),
    Mutant("kern-mass-no-symmetrize", P + "kernels.py",
           [("        Ms = 0.5 * (Ms + Ms.transpose(0, 2, 1))      # exactly symmetric, not just to round-off\n", "")],
           "mass matrix not symmetrized after integration (exact symmetry lost in the last bits)", [ELEM, KERN]),
    # ------------------------------------------------------------------ compiled kernels
    Mutant("comp-geometric-sign", P + "compiled.py",
           [("Ke[3 * a + i, 3 * b + i] += kg[a, b]", "Ke[3 * a + i, 3 * b + i] -= kg[a, b]")],
           "compiled tangent: geometric stiffness with the wrong sign (issue 14 table)", [COMP, KERN, GUARDS]),
    Mutant("comp-shear-strain-half", P + "compiled.py",
           [("        e5 = r01 + r10 + (h00 * h01 + h10 * h11 + h20 * h21)\n        # S_v",
             "        e5 = r01 + r10 + 0.5 * (h00 * h01 + h10 * h11 + h20 * h21)\n        # S_v")],
           "compiled force: engineering shear strain xy with half its quadratic part", [COMP]),
    Mutant("comp-energy-factor", P + "compiled.py",
           [("acc += 0.5 * dV[e, q] * psi", "acc += dV[e, q] * psi")],
           "compiled strain energy without the factor 1/2", [COMP, KERN]),
    Mutant("comp-scatter-mirror", P + "compiled.py",
           [("data[row[c]] += Ke[c, r]", "data[row[c]] += Ke[r, c]")],
           "tangent scatter reads the (not computed) lower triangle", [COMP, KERN]),
    Mutant("comp-flat-F-dropped", P + "compiled.py",
           [("            F[1, 0], F[1, 1], F[1, 2] = h10, 1.0 + h11, h12\n",
             "            F[1, 0], F[1, 1], F[1, 2] = h10, 1.0 + h11, 0.0\n")],
           "compiled flat-plate F drops the displacement gradient dy/dz", [COMP, KERN]),
    # ------------------------------------------------------------------ Exudyn bridge
    Mutant("bridge-jacobian-ignores-factor", P + "exudyn_bridge.py",
           [("        J = K * fODE2\n", "        J = K\n")],
           "jacobian callback ignoring Exudyn's factor fODE2 (issue 14 table)",
           [EXU + "::test_eigenvalues_equal_scipy", GUARDS, EXU]),
    Mutant("bridge-strain-sensor-stress", P + "exudyn_bridge.py",
           [('fn = self.kernels.strain_at if quantity == "strain" else self.kernels.stress_at',
             'fn = self.kernels.stress_at if quantity == "strain" else self.kernels.strain_at')],
           "strain sensor returns stress and vice versa (issue 14 table)", [GUARDS, EXU]),
    Mutant("bridge-gravity-sign", P + "exudyn_bridge.py",
           [("        f += self.gravity_force\n", "        f -= self.gravity_force\n")],
           "force callback subtracts gravity", [EXU]),
    Mutant("bridge-rayleigh-sign", P + "exudyn_bridge.py",
           [("            if self.all_active:\n                f -= self.damping_matrix @ v",
             "            if self.all_active:\n                f += self.damping_matrix @ v")],
           "Rayleigh damping force with the wrong sign", [DAMP]),
    Mutant("bridge-damping-jacobian-factor", P + "exudyn_bridge.py",
           [("J = J + self.damping_matrix * fODE2_t", "J = J + self.damping_matrix * fODE2")],
           "Rayleigh velocity jacobian scaled by fODE2 instead of fODE2_t", [DAMP]),
    Mutant("bridge-kinetic-energy-factor", P + "exudyn_bridge.py",
           [("kinetic = 0.5 * np.vdot(V, self._scalar_mass @ V)", "kinetic = np.vdot(V, self._scalar_mass @ V)")],
           "energy sensor's kinetic energy without 1/2", [INIT, EXU]),
    Mutant("bridge-quad-marker-order", P + "exudyn_bridge.py",
           [("w = np.array([(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v])",
             "w = np.array([(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v])")],
           "bilinear marker weights of RECT corners 3 and 4 swapped (off-by-one node order)", [KILLS, EXU, CONN]),
    Mutant("bridge-pinned-drops-z", P + "exudyn_bridge.py",
           [("fixed[3 * mesh.offsets[k]: 3 * mesh.offsets[k] + 3] = True",
             "fixed[3 * mesh.offsets[k]: 3 * mesh.offsets[k] + 2] = True")],
           "pinned node keeps its z coordinate active (dropped coordinate)", [EXU, LOADS]),
    # ------------------------------------------------------------------ loads
    Mutant("lv-pressure-sign", P + "load_vectors.py",
           [("return -float(p) * sq.integrate(sq.c0)", "return float(p) * sq.integrate(sq.c0)")],
           "dead pressure pushing along the normal instead of against it", [LOADS]),
    Mutant("lv-follower-stiffness-sign", P + "load_vectors.py",
           [("Ke = self._NG1 @ _skew(r2).reshape(S, Q, 9) - self._NG2 @ _skew(r1).reshape(S, Q, 9)",
             "Ke = self._NG1 @ _skew(r2).reshape(S, Q, 9) + self._NG2 @ _skew(r1).reshape(S, Q, 9)")],
           "follower pressure stiffness: second term with the wrong sign", [LOADS]),
    Mutant("lv-triangle-area-weight", P + "load_vectors.py",
           [("return np.c_[bary, np.zeros(len(bary))], 2.0 * w", "return np.c_[bary, np.zeros(len(bary))], w")],
           "surface rule weights on triangles without the factor 2 (half the area)", [LOADS]),
    Mutant("lv-line-length-dropped", P + "load_vectors.py",
           [("return el, pt, w * np.linalg.norm(dXds, axis=1)", "return el, pt, w")],
           "line load without the reference length element |dX/ds|", [LOADS]),
    Mutant("lv-point-chi-ignored", P + "load_vectors.py",
           [("    pe[-1] = chi\n    return e, pe", "    pe[-1] = 0.0\n    return e, pe")],
           "point load off the mid-surface (chi != 0) applied at chi = 0", [LOADS]),
    Mutant("lv-resultant-positions-only", P + "load_vectors.py",
           [("return fs[pos].sum(axis=0), np.cross(xs, fs).sum(axis=0)",
             "return fs[pos].sum(axis=0), np.cross(xs[pos], fs[pos]).sum(axis=0)")],
           "load resultant's moment without the gradient coordinates' share", [LOADS]),
    Mutant("loads-follower-jacobian-factor", P + "loads.py",
           [("return self.fp.stiffness(self.state(q)) * (-float(self.value(t)) * fODE2)",
             "return self.fp.stiffness(self.state(q)) * (-float(self.value(t)))")],
           "follower pressure jacobian ignoring Exudyn's factor fODE2", [LOADS]),
    Mutant("loads-follower-jacobian-sign", P + "loads.py",
           [("return self.fp.stiffness(self.state(q)) * (-float(self.value(t)) * fODE2)",
             "return self.fp.stiffness(self.state(q)) * (float(self.value(t)) * fODE2)")],
           "follower pressure jacobian with the wrong sign", [LOADS]),
    # ------------------------------------------------------------------ file i/o
    Mutant("fileio-seam-one-side", P + "fileio.py",
           [("    nodes = group[mesh.connectivity[:, :nc].ravel()]\n", "    nodes = mesh.connectivity[:, :nc].ravel()\n"),
            ("        out[name] = (acc / np.maximum(count, 1))[group]", "        out[name] = acc / np.maximum(count, 1)")],
           "nodal fields of a tied seam copy taken from its own side only (issue 14 table)", [FILEIO, GUARDS]),
    Mutant("fileio-clockwise-kept", P + "fileio.py",
           [("cells = cells[:, ::-1].copy()                       # a uniformly clockwise file",
             "cells = cells.copy()                       # a uniformly clockwise file")],
           "a uniformly clockwise planar file is not turned round", [FILEIO]),
    Mutant("fileio-fit-dv-factor", P + "fileio.py",
           [("Xv = a[:, 1] + du[:, None] * a[:, 3] + 2 * dv[:, None] * a[:, 4]",
             "Xv = a[:, 1] + du[:, None] * a[:, 3] + dv[:, None] * a[:, 4]")],
           "fitted surface's dX/dv without the factor 2 on the dv^2 term", [FILEIO, GEN, KILLS]),
    Mutant("fileio-displacement-sign", P + "fileio.py",
           [('data = {"displacement": x - x0}', 'data = {"displacement": x0 - x}')],
           "VTU displacement x0 - x", [FILEIO]),
    # ------------------------------------------------------------------ mesh
    Mutant("mesh-twisted-dXdx-0.8", P + "mesh.py",
           [("Xx = np.c_[1 + 0 * x, -y * twist_per_length * np.sin(a), y * twist_per_length * np.cos(a)]",
             "Xx = 0.8 * np.c_[1 + 0 * x, -y * twist_per_length * np.sin(a), y * twist_per_length * np.cos(a)]")],
           "twisted_plate reference gradient dX/dx scaled by 0.8 (issue 14 table)", [MESH, GEN, GUARDS]),
    Mutant("mesh-cylinder-slope-sign", P + "mesh.py",
           [("Xx = np.c_[np.cos(a), 0 * a, -np.sin(a)]", "Xx = np.c_[np.cos(a), 0 * a, np.sin(a)]")],
           "cylindrical_panel dX/dx with the wrong z sign", [MESH, GEN]),
    Mutant("mesh-cap-slope-sign", P + "mesh.py",
           [("Xx = np.c_[np.ones_like(x), 0 * x, -x / h]", "Xx = np.c_[np.ones_like(x), 0 * x, x / h]")],
           "spherical_cap dX/dx with the wrong z sign", [MESH, GEN]),
    Mutant("mesh-map-normal-not-unit", P + "mesh.py",
           [("    n /= norm[:, None]\n    out = []", "    out = []")],
           "map_reference's r_z not normalized", [MESH, GEN, KILLS]),
    Mutant("mesh-asymmetric-diagonal", P + "mesh.py",
           [("tris += [(a, b, c), (a, c, d)]", "tris += [(a, b, d), (b, c, d)]")],
           "asymmetric pattern cut along the other diagonal (not Fig. 11's)", [KILLS, MESH]),
    Mutant("mesh-minimal-supports-axis", P + "mesh.py",
           [('self.coordinate_index(n1, "r_z", "x")])', 'self.coordinate_index(n1, "r_z", "y")])')],
           "minimal supports fix r_z[y] at A1 instead of r_z[x]", [PATCH]),
    Mutant("mesh-tube-untied", P + "mesh.py",
           [("    mesh.ties = coincident_pairs(mesh.positions(mesh.q0))\n    return mesh",
             "    return mesh")],
           "tube's seam nodes not tied", [MESH]),
    # ------------------------------------------------------------------ connections
    Mutant("conn-frame-jacobian-sign", P + "connections.py",
           [("J[:, :f.n] = -dtarget.reshape(3 * self.m, f.n)", "J[:, :f.n] = dtarget.reshape(3 * self.m, f.n)")],
           "clamp-to-rigid-body jacobian with the wrong sign on the body's coordinates", [CONN]),
    Mutant("conn-clamp-R0-transposed", P + "connections.py",
           [("grads @ frame.R0, False))   # R0^T g0", "grads @ frame.R0.T, False))   # R0^T g0")],
           "clamp's gradient targets with R0 instead of R0^T (a rotated body)", [CONN]),
    Mutant("conn-linear-offset-sign", P + "connections.py",
           [("    c = -(S0 @ q0_ref + S1 @ q1_ref)\n", "    c = (S0 @ q0_ref + S1 @ q1_ref)\n")],
           "plate-to-plate linear connector offset with the wrong sign", [CONN],
           equivalent="the offset c = -(S0 q0_ref + S1 q1_ref) is zero up to round-off for every connector made here: positions pair equal reference points (S0 = -I, S1 = I), a weld's S1 g_b = -S0 g_a holds at the reference by the choice of G = J0a^-1 J0b, and a hinge's J0a ca = J0b cb = s. c only absorbs that round-off, so its sign is invisible (it is kept so that a future connector whose reference does not satisfy S0 q0 + S1 q1 = 0 still starts closed)."),
    Mutant("conn-hinge-line-coefficients", P + "connections.py",
           [("    c = np.linalg.solve(J0, s)\n", "    c = J0 @ s\n")],
           "hinge line coefficients J0 s instead of J0^-1 s (wrong where J0 is not orthogonal)", [KILLS, CONN]),
]
