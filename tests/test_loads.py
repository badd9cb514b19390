"""Loads: consistent load vectors against exact integrals (pure numpy), and the Exudyn load
items against statics (clamp reactions, beam theory, the elastica under dead and follower
pressure), Newton's convergence with the follower load stiffness, a time-dependent load in a
dynamic run, and clear errors for bad input."""
import contextlib
import io
import re

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_bvp

from exudyn_ancf_tri import (SaintVenantKirchhoff, MeshKernels, cylindrical_panel, plate, spherical_cap,
                             transform_coordinates, twisted_plate)
from exudyn_ancf_tri.kernels import load_vectors as lv
from exudyn_ancf_tri import (add_line_load, add_plate, add_point_load, add_pressure, add_traction,
                             default_settings, load_vector, solve_dynamic, solve_static)
from tests.conftest import large_deformation, rotation

LX, LY, H = 1.0, 0.5, 0.02                 # plate [0, LX] x [0, LY], thickness H [m]
QUADRATIC = ["FNMC", "SNQ", "TN1Q", "RECT"]   # reproduce quadratic fields exactly (TN1, TN2, TNL do not)
# a polyline across element boundaries, then along the mesh edge y = LY
POLYLINE = np.array([[0.05, 0.02, 0.0], [0.93, 0.41, 0.0], [0.6, LY, 0.0], [0.0, LY, 0.0]])


def field_variation(mesh, field, gradient):
    """delta q (n,) of the displacement field delta r(X): nodal values and gradients."""
    phi = lambda X: X + field(X)
    dphi = lambda X: np.eye(3) + gradient(X)
    return transform_coordinates(mesh, mesh.q0, phi, dphi) - mesh.q0


def linear_field(seed=1):
    rng = np.random.default_rng(seed)
    a, B = rng.standard_normal(3), rng.standard_normal((3, 3))
    return (lambda X: a + X @ B.T), (lambda X: np.broadcast_to(B, (len(X), 3, 3))), (lambda X: a + X @ B.T)


def quadratic_field():
    """delta r = (x y, y^2, x^2 + x y / 2), independent of z."""
    def f(X):
        x, y = X[:, 0], X[:, 1]
        return np.c_[x * y, y**2, x**2 + 0.5 * x * y]

    def g(X):
        x, y = X[:, 0], X[:, 1]
        G = np.zeros((len(X), 3, 3))
        G[:, 0, 0], G[:, 0, 1] = y, x
        G[:, 1, 1] = 2 * y
        G[:, 2, 0], G[:, 2, 1] = 2 * x + 0.5 * y, 0.5 * x
        return G
    return f, g, f


def rectangle_integral(fn, n=6):
    """int over [0, LX] x [0, LY] of fn(X) (P, 3) -> (3,), Gauss exact to degree 11."""
    x, w = np.polynomial.legendre.leggauss(n)
    u, v = np.meshgrid(0.5 * LX * (x + 1), 0.5 * LY * (x + 1), indexing="ij")
    W = np.outer(w, w).ravel() * 0.25 * LX * LY
    X = np.c_[u.ravel(), v.ravel(), np.zeros(u.size)]
    return W @ fn(X)


def polyline_integral(fn, P, n=6):
    x, w = np.polynomial.legendre.leggauss(n)
    out = np.zeros(3)
    for a, b in zip(P[:-1], P[1:]):
        s = 0.5 * (x + 1)
        out += 0.5 * np.linalg.norm(b - a) * (w @ fn(a + s[:, None] * (b - a)))
    return out


# ================================================================ pure numpy
@pytest.mark.parametrize("chi", [0.0, 0.6])
def test_point_force_total_force_and_moment(element_name, chi):
    """Off a node: the generalized load has the force's resultant and the moment (X + chi h/2 n) x F."""
    mesh = plate(element_name, LX, LY, H, nm=2)
    X, F = np.array([0.31, 0.17, 0.0]), np.array([1.0, -2.0, 3.0])
    f = lv.point_force(mesh, X, F, chi=chi)
    force, moment = lv.resultant(mesh, f)
    np.testing.assert_allclose(force, F, rtol=1e-13)
    np.testing.assert_allclose(moment, np.cross(X + [0, 0, chi * H / 2], F), rtol=1e-12, atol=1e-14)
    # at a node: the force on that node's position, nothing else
    node = mesh.node_at([0.5, 0.25, 0.0])
    f = lv.point_force(mesh, mesh.straight[node], F)
    expected = np.zeros(mesh.n_coordinates)
    expected[mesh.position_indices[node]] = F
    np.testing.assert_allclose(f, expected, atol=1e-14)


@pytest.mark.parametrize("kind", ["linear", "quadratic"])
def test_virtual_work_equals_exact_integral(element_name, kind):
    """f . delta q = int t . delta r for fields the elements represent exactly: a point force
    (at chi = 0.6), a line load on a polyline crossing elements and running along an edge, a
    traction and a dead pressure on the whole plate."""
    if kind == "quadratic" and element_name.removesuffix("-AS") not in QUADRATIC:
        pytest.skip(f"{element_name} does not reproduce quadratic fields")
    mesh = plate(element_name, LX, LY, H, nm=2)
    field, grad, exact = linear_field() if kind == "linear" else quadratic_field()
    dq = field_variation(mesh, field, grad)
    F, t_line, t_area, p = np.array([1.0, -2.0, 3.0]), np.array([0.4, 0.7, -1.1]), np.array([-0.3, 0.2, 0.9]), 2.5
    Xp = np.array([[0.31, 0.17, 0.6 * H / 2]])                      # chi = 0.6 above (0.31, 0.17)
    cases = [
        (lv.point_force(mesh, Xp[0] * [1, 1, 0], F, chi=0.6), F @ exact(Xp)[0]),
        (lv.line_load(mesh, POLYLINE, t_line), t_line @ polyline_integral(exact, POLYLINE)),
        (lv.traction_load(mesh, t_area), t_area @ rectangle_integral(exact)),
        (lv.pressure_load(mesh, p), -p * rectangle_integral(exact)[2]),
    ]
    for f, W in cases:
        assert f @ dq == pytest.approx(W, rel=1e-11, abs=1e-13)


def test_line_load_integrates_the_element_fields_piece_by_piece(element_name, steel):
    """A line load's virtual work on an arbitrary (random) nodal variation, against the
    integral of the kernels' own field (MeshKernels.locate + position_at) over the pieces
    between the element boundaries the line crosses (asymmetric 2 x 2 macro-elements: the
    line y = 0.1 crosses diagonals at x = 0.2, 0.7 and the grid line x = 0.5)."""
    mesh = plate(element_name, LX, LY, H, nm=2, pattern="asymmetric")
    kern = MeshKernels(mesh, steel)
    a, b = np.array([0.05, 0.1, 0.0]), np.array([0.95, 0.1, 0.0])
    breaks = [0.05, 0.5, 0.95] if mesh.element.cell == "quad" else [0.05, 0.2, 0.5, 0.7, 0.95]
    dq = np.random.default_rng(5).standard_normal(mesh.n_coordinates) * 1e-3
    t = np.array([0.3, -0.8, 1.7])
    x, w = np.polynomial.legendre.leggauss(5)          # the field is cubic along each piece
    exact = 0.0
    for x0, x1 in zip(breaks[:-1], breaks[1:]):
        for xg, wg in zip(0.5 * (x0 + x1) + 0.5 * (x1 - x0) * x, 0.5 * (x1 - x0) * w):
            e, p = kern.locate([xg, 0.1, 0.0])[0]
            dr = kern.position_at(mesh.q0 + dq, [e], [p])[0] - kern.position_at(mesh.q0, [e], [p])[0]
            exact += wg * t @ dr
    assert lv.line_load(kern, [a, b], t) @ dq == pytest.approx(exact, rel=1e-10)


def test_traction_equals_body_force_on_flat_plates(element_name, steel):
    """A traction rho h a is the kernels' body force rho a (their own volume integration)."""
    mesh = plate(element_name, LX, LY, H, nm=2)
    kern = MeshKernels(mesh, steel)
    a = np.array([0.3, -1.0, 2.0])
    fb = kern.body_force(a)
    np.testing.assert_allclose(lv.traction_load(kern, steel.density * H * a), fb, atol=1e-13 * np.abs(fb).max())


def test_curved_reference_area_length_and_pressure():
    """Measured on the reference mid-surface, not the straight mesh: a spherical cap's area and
    traction resultant, a twisted plate's area, an arc's length, and the pressure resultant
    on a cylindrical panel (FNMC 4 x 4 macro-elements; measured errors 1e-7 to 4e-7)."""
    R = 1.5
    cap = plate("FNMC", 1.0, 1.0, 0.01, nm=4, reference=spherical_cap(R, (0.5, 0.5)))
    # exact cap area over the unit square: int R / sqrt(R^2 - x^2 - y^2), |x|, |y| <= 1/2
    x, w = np.polynomial.legendre.leggauss(40)
    X, Y = np.meshgrid(0.5 * x, 0.5 * x)
    exact_cap = (np.outer(w, w) * 0.25 * R / np.sqrt(R**2 - X**2 - Y**2)).sum()
    assert lv.reference_area(cap) == pytest.approx(exact_cap, rel=2e-6)
    assert exact_cap > 1.04                                     # the straight area is 1: 4 % off
    t = np.array([0.5, -1.0, 2.0])
    np.testing.assert_allclose(lv.resultant(cap, lv.traction_load(cap, t))[0], t * exact_cap, rtol=2e-6)
    arc = lv.reference_length(cap, [[0.0, 0.5, 0.0], [1.0, 0.5, 0.0]])
    assert arc == pytest.approx(2 * R * np.arcsin(0.5 / R), rel=2e-6)
    # twisted plate, twist tau: dA = sqrt(1 + (tau y)^2) dx dy
    tau = 1.0
    tw = plate("FNMC", 1.0, 1.0, 0.01, nm=4, reference=twisted_plate(tau))
    exact_tw = 0.5 * (np.sqrt(2) + np.arcsinh(1.0))
    assert lv.reference_area(tw) == pytest.approx(exact_tw, rel=2e-6)
    # pressure on a cylindrical panel (normal away from the axis): F = -p W R (1 - cos a, 0, sin a)
    Rc, p = 1.0, 3.0
    cyl = plate("FNMC", LX, LY, 0.01, nm=4, reference=cylindrical_panel(Rc))
    a = LX / Rc
    F, _ = lv.resultant(cyl, lv.pressure_load(cyl, p))
    np.testing.assert_allclose(F, -p * LY * Rc * np.array([1 - np.cos(a), 0, np.sin(a)]), rtol=1e-6, atol=1e-9)


def test_element_sets_add_up():
    mesh = plate("TN2", LX, LY, H, nm=2)
    some = np.arange(0, mesh.n_elements, 3)
    rest = np.setdiff1d(np.arange(mesh.n_elements), some)
    mask = np.zeros(mesh.n_elements, bool)
    mask[some] = True
    np.testing.assert_allclose(lv.pressure_load(mesh, 1.0, some) + lv.pressure_load(mesh, 1.0, rest),
                               lv.pressure_load(mesh, 1.0), atol=1e-15)
    np.testing.assert_allclose(lv.traction_load(mesh, [1, 2, 3], mask), lv.traction_load(mesh, [1, 2, 3], some))
    assert lv.reference_area(mesh, some) == pytest.approx(len(some) / mesh.n_elements * LX * LY)


def test_follower_pressure_is_dead_at_reference_and_turns_with_the_plate(element_name):
    mesh = plate(element_name, LX, LY, H, nm=2)
    fp = lv.FollowerPressure(mesh)
    dead = lv.pressure_load(mesh, 1.0)
    np.testing.assert_allclose(fp.force(mesh.q0), dead, rtol=0, atol=1e-15)
    # a rigid rotation turns every nodal 3-vector of the load with it
    Rm = rotation([1, 2, 3], 1.1)
    q = transform_coordinates(mesh, mesh.q0, lambda X: X @ Rm.T + [0.1, 0.2, 0.3],
                              lambda X: np.broadcast_to(Rm, (len(X), 3, 3)))
    np.testing.assert_allclose(fp.force(q).reshape(-1, 3), dead.reshape(-1, 3) @ Rm.T, atol=1e-14)


def test_follower_stiffness_matches_central_differences(element_name):
    """K = df/dq (analytic, not symmetric) against central differences at a strongly bent,
    stretched and twisted state (conftest.large_deformation)."""
    mesh = plate(element_name, 0.1, 0.1, 0.01, nm=2)
    fp = lv.FollowerPressure(mesh)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    f, K = fp.force_and_stiffness(q)
    assert np.abs(K - K.T).max() > 1e-3 * np.abs(K).max()         # a follower load is not conservative
    rng = np.random.default_rng(7)
    for _ in range(3):
        d = rng.standard_normal(len(q)) * 1e-2
        eps = 1e-6
        fd = (fp.force(q + eps * d) - fp.force(q - eps * d)) / (2 * eps)
        assert np.linalg.norm(K @ d - fd) <= 1e-6 * np.linalg.norm(fd)
    np.testing.assert_allclose(f, fp.force(q))


def test_follower_compiled_passes_equal_the_numpy_reference(element_name):
    """The compiled follower passes (one loop, scattered into the output / csr data) against the
    numpy reference, to 1e-12: absolute calls on all coordinates, and the displacement calls of
    the Exudyn callback on a subset of coordinates (the others held at a reference), with a
    scale and an out buffer; the pattern has no block diagonals (a skew block is zero there)."""
    from exudyn_ancf_tri.kernels import follower_passes
    if not follower_passes.available():
        pytest.skip("numba not installed")
    mesh = plate(element_name, 0.1, 0.1, 0.01, nm=2)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    ref = lv.FollowerPressure(mesh, backend="numpy")
    fast = lv.FollowerPressure(mesh, backend="compiled")
    assert (ref.backend, fast.backend) == ("numpy", "compiled")
    f0, K0 = ref.force_and_stiffness(q)
    f1, K1 = fast.force_and_stiffness(q)
    np.testing.assert_allclose(f1, f0, rtol=0, atol=1e-12 * np.abs(f0).max())
    assert np.array_equal(K1.indptr, K0.indptr) and np.array_equal(K1.indices, K0.indices)
    np.testing.assert_allclose(K1.data, K0.data, rtol=0, atol=1e-12 * np.abs(K0.data).max())
    # subset of coordinates, reference shifted, scaled, into out
    rng = np.random.default_rng(3)
    coords = np.sort(rng.choice(mesh.n_coordinates, mesh.n_coordinates - 11, replace=False))
    base = q + 1e-3 * rng.standard_normal(len(q))
    els = [0, 2, 3]
    a = lv.FollowerPressure(mesh, els, coordinates=coords, reference=base, backend="numpy")
    b = lv.FollowerPressure(mesh, els, coordinates=coords, reference=base, backend="compiled")
    u = 1e-2 * rng.standard_normal(len(coords))
    x = base.copy()
    x[coords] += u
    out = np.full(len(coords), np.nan)
    fb = b.force_displacement(u, -2.5, out=out)
    assert fb is out
    fa = a.force_displacement(u.tolist(), -2.5)
    np.testing.assert_allclose(fa, -2.5 * a.force(x), rtol=0, atol=1e-12 * np.abs(fa).max())
    np.testing.assert_allclose(fb, fa, rtol=0, atol=1e-12 * np.abs(fa).max())
    Ka, Kb = a.stiffness_displacement(u, -2.5), b.stiffness_displacement(u, -2.5)
    np.testing.assert_allclose(Kb.toarray(), Ka.toarray(), rtol=0, atol=1e-12 * abs(Ka).max())
    np.testing.assert_allclose(Ka.toarray(), -2.5 * a.stiffness(x).toarray(), rtol=0, atol=1e-12 * abs(Ka).max())
    with pytest.raises(ValueError, match="out must be"):
        b.force_displacement(u, 1.0, out=np.zeros(3))


def test_follower_stiffness_pattern_leaves_out_the_zero_block_diagonals():
    """K_ac = [s_ac]x: a skew 3 x 3 block, so the pattern holds no (a, i; c, i) entries
    (a third fewer triplets for Exudyn), yet K equals the dense reference built from the
    blocks with their diagonals."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    fp = lv.FollowerPressure(mesh, backend="numpy")
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    K = fp.stiffness(q).tocoo()
    assert K.nnz and np.all(K.row % 3 != K.col % 3)          # coordinate 3 v + i: component i of vector v
    eps = 1e-6
    d = np.random.default_rng(1).standard_normal(len(q)) * 1e-2
    fd = (fp.force(q + eps * d) - fp.force(q - eps * d)) / (2 * eps)
    assert np.linalg.norm(K @ d - fd) <= 1e-6 * np.linalg.norm(fd)


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
def test_follower_callbacks_take_exudyn_lists_and_allocate_nothing_that_scales(backend):
    """The follower pressure's force callback (Exudyn's list of displacements in, a memoryview of
    a reused buffer out) equals p(t) f(q_ref + u); on the compiled path one call allocates far
    below one coordinate vector; the jacobian is fODE2 (-p K)."""
    import tracemalloc
    from exudyn_ancf_tri.kernels import follower_passes
    from exudyn_ancf_tri.multibody import loads
    if backend == "compiled" and not follower_passes.available():
        pytest.skip("numba not installed")
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", LX, LY, H, nm=6)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e8, 0.0, 1000.0), pinned=[[0, 0, 0], [0, LY, 0]])
    body.kernels.backend = backend
    item = add_pressure(body, lambda t: 3e3 * t, follower=True)
    mbs.Assemble()
    fn = mbs.GetObject(item)["forceUserFunction"]
    cb = (fn.get("function") if isinstance(fn, dict) else fn).__self__
    assert isinstance(cb, loads._FollowerCallbacks)
    u = (1e-3 * np.random.default_rng(0).standard_normal(cb.m)).tolist()
    x = body.q_ref.copy()
    x[cb.coordinates] += np.asarray(u)
    f = np.asarray(cb.force(mbs, 0.5, item, u, u))
    np.testing.assert_allclose(f, 1.5e3 * cb.fp.force(x), rtol=0, atol=1e-12 * np.abs(f).max())
    np.testing.assert_allclose(load_vector(body, item, 0.5, x)[cb.coordinates], f, rtol=0, atol=1e-12 * np.abs(f).max())
    J = cb.jacobian(mbs, 0.5, item, u, u, 0.7, 0.1)
    np.testing.assert_allclose(J.toarray(), -0.7 * 1.5e3 * cb.fp.stiffness(x).toarray(), rtol=0,
                               atol=1e-12 * abs(J).max())
    if backend == "compiled":
        cb.force(mbs, 0.5, item, u, u)
        tracemalloc.start()
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        cb.force(mbs, 0.5, item, u, u)
        peak = tracemalloc.get_traced_memory()[1] - base
        tracemalloc.stop()
        assert cb.m > 2000 and peak < 8 * cb.m / 4, f"{peak} bytes for {cb.m} coordinates"


# ================================================================ Exudyn
def cantilever(element="FNMC", length=LX, width=LY, thickness=H, E=2.1e9, nm=2, ny=1, pattern="symmetric",
               density=1000.0):
    """A plate clamped (all coordinates of the nodes at x = 0 fixed) in an mbs, nu = 0."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate(element, length, width, thickness, nm=nm, ny=ny, pattern=pattern)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E, 0.0, density))
    clamped = np.flatnonzero(np.isclose(mesh.straight[:, 0], 0.0))
    fixed = np.concatenate([np.arange(mesh.n_coordinates)[mesh.node_coordinates(k)] for k in clamped])
    constraints = body.fix_coordinates(fixed)
    assert len(constraints) == len(fixed)
    return mbs, body, constraints, fixed


def reactions(mbs, body, constraints, fixed) -> np.ndarray:
    """Generalized clamp reactions on the plate (n,) from the CoordinateConstraints' Force
    output (measured: it is the force the constraint puts on the plate coordinate)."""
    R = np.zeros(body.mesh.n_coordinates)
    for c, k in zip(constraints, fixed):
        R[k] += mbs.GetObjectOutput(c, exu.OutputVariableType.Force)
    return R


def static(mbs, steps=1, verbose=0, **kwargs) -> str:
    """SolveStatic with ``steps`` load steps; returns the solver's printed output."""
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = steps
    s.staticSolver.verboseMode = verbose
    s.staticSolver.newton.maxIterations = 50
    s.staticSolver.adaptiveStep = False          # a Newton failure fails the test, no step halving
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):        # Exudyn prints through Python's stdout
        assert solve_static(mbs, s, **kwargs)
    return buf.getvalue()


def test_clamp_reactions_balance_the_loads():
    """Static equilibrium of a clamped plate under every kind of load at once (a point force
    off the nodes and off the mid-surface, a line load, a traction on some elements, a dead
    and a ramped follower pressure): the clamp reactions carry the total force and moment."""
    mbs, body, cons, fixed = cantilever(nm=2, E=2.1e8)
    items = [add_point_load(body, [0.7, 0.3, 0.0], [1.0, 2.0, -30.0], chi=0.5, name="tipForce"),
             add_line_load(body, POLYLINE, [0.0, 0.0, -10.0]),
             add_traction(body, [1.0, 0.0, -5.0], elements=[0, 1, 2, 9]),
             add_pressure(body, 20.0),
             add_pressure(body, lambda t: 10.0 * t, follower=True)]
    mbs.Assemble()
    static(mbs, steps=2)
    q = body.coordinates()
    tip = q[body.mesh.position_indices[body.mesh.node_at([LX, 0, 0])]]
    assert tip[2] < -0.02                                           # a visibly deformed state [m]
    applied = sum(load_vector(body, i, t=1.0) for i in items)
    F, M = lv.resultant(body.mesh, applied, q)
    FR, MR = lv.resultant(body.mesh, reactions(mbs, body, cons, fixed), q)
    assert abs(F[2]) > 50 and np.linalg.norm(M) > 20
    np.testing.assert_allclose(FR, -F, rtol=0, atol=1e-8 * np.linalg.norm(F))
    np.testing.assert_allclose(MR, -M, rtol=0, atol=1e-8 * np.linalg.norm(M))
    # the dead loads' resultants are the applied values: point 1 x F, line t x length, traction t x area
    length = sum(np.linalg.norm(b - a) for a, b in zip(POLYLINE[:-1], POLYLINE[1:]))
    area4 = lv.reference_area(body.mesh, [0, 1, 2, 9])
    for i, expected in zip(items[:4], ([1.0, 2.0, -30.0], np.array([0, 0, -10.0]) * length,
                                       np.array([1.0, 0, -5.0]) * area4, [0, 0, -20.0 * LX * LY])):
        np.testing.assert_allclose(lv.resultant(body.mesh, load_vector(body, i, 1.0))[0], expected, rtol=1e-12,
                                   atol=1e-12)


def test_cantilever_under_pressure_matches_beam_theory():
    """w_tip = p L^4 / (8 D), D = E h^3 / 12 (nu = 0), small deflection (w/L = 1e-4).
    The elements converge as h^2 in this deflection (also under a tip line load, so it is
    the elements' bending, not the load): FNMC 8 / 16 elements give 0.9792 / 0.9949 of it,
    their Richardson extrapolation is within 1e-3."""
    E, h, L, b, p = 2.1e11, 0.01, 1.0, 0.2, 100.0
    ratios = []
    for nm in (4, 8):
        mbs, body, _, _ = cantilever("FNMC", L, b, h, E, nm=nm, pattern="asymmetric")
        add_pressure(body, p)
        mbs.Assemble()
        static(mbs)
        q = body.coordinates()
        tip = np.isclose(body.mesh.straight[:, 0], L)
        w = -q[body.mesh.position_indices[tip, 2]].mean()
        ratios.append(w / (p * L**4 / (8 * E * h**3 / 12)))
    assert 0.97 < ratios[0] < ratios[1] < 1.0
    assert ratios[1] == pytest.approx(1.0, abs=0.01)
    assert (4 * ratios[1] - ratios[0]) / 3 == pytest.approx(1.0, abs=1e-3)


def elastica(lam: float, follower: bool):
    """Inextensible cantilever, unit length and EI, uniform load lam per unit length: dead
    (along -z) or follower (along -n). y = (theta, M, Fx, Fz, x, z), theta bending down:
    theta' = M, M' = sin(theta) Fx + cos(theta) Fz, F' = -load, r' = (cos, -sin) theta;
    theta = x = z = 0 at the root, M = F = 0 at the tip. Solved by continuation in lam."""
    s = np.linspace(0.0, 1.0, 41)
    y = np.zeros((6, len(s)))
    y[4] = s

    def bc(ya, yb):
        return np.array([ya[0], ya[4], ya[5], yb[1], yb[2], yb[3]])
    for lam_k in np.linspace(0.0, lam, 11)[1:]:
        def rhs(s, y, lam_k=lam_k):
            th, M, Fx, Fz = y[:4]
            dF = (lam_k * np.sin(th), lam_k * np.cos(th)) if follower else (0 * th, lam_k + 0 * th)
            return np.vstack([M, np.sin(th) * Fx + np.cos(th) * Fz, dF[0], dF[1], np.cos(th), -np.sin(th)])
        sol = solve_bvp(rhs, bc, s, y, tol=1e-8, max_nodes=20000)
        assert sol.success, sol.message
        s, y = sol.x, sol.y
    return sol


# the large-rotation cantilever: L/h = 33 (thin, but not so thin that coarse meshes lock)
BIG = dict(length=1.0, width=0.1, thickness=0.03, E=1e7, nm=8, pattern="symmetric")
BIG_LAMBDA = 10.0                                   # p b L^3 / EI: follower tip rotation 89 deg


def big_pressure():
    L, b, h, E = BIG["length"], BIG["width"], BIG["thickness"], BIG["E"]
    EI = E * b * h**3 / 12
    return BIG_LAMBDA * EI / (b * L**3), EI


@pytest.mark.parametrize("follower", [False, True])
def test_large_rotation_dead_and_follower_pressure_match_the_elastica(follower):
    """lambda = p b L^3 / EI = 10, FNMC 8 x 1 macro-elements, 5 load steps. Elastica: dead
    tip (0.656, -0.700) L, 60 deg; follower (0.355, -0.830) L, 89 deg and a root force with
    an x part. Measured FE - elastica: dead (1.4, 1.5) e-3 L, follower (4.5, 2.1) e-3 L."""
    p, EI = big_pressure()
    L = BIG["length"]
    mbs, body, cons, fixed = cantilever(**BIG)
    item = add_pressure(body, lambda t: p * t, follower=follower)
    mbs.Assemble()
    static(mbs, steps=5)
    q = body.coordinates()
    mesh = body.mesh
    tip_node = mesh.node_at([L, 0, 0])
    tip = q[mesh.position_indices[tip_node]]
    r_x = q[mesh.coordinate_index(tip_node, "r_x", "x"): mesh.coordinate_index(tip_node, "r_x", "x") + 3]
    angle = np.degrees(np.arctan2(-r_x[2], r_x[0]))
    ref = elastica(BIG_LAMBDA, follower)
    th, _, _, _, x, z = ref.sol(1.0)
    np.testing.assert_allclose(tip[[0, 2]], [x * L, z * L], atol=6e-3 * L)
    assert angle == pytest.approx(np.degrees(th), abs=1.0)
    assert angle == pytest.approx(89.2 if follower else 60.3, abs=1.0)
    # the load on the bent plate, and the clamp reaction that carries it
    F, _ = lv.resultant(mesh, load_vector(body, item, 1.0, q), q)
    FR, _ = lv.resultant(mesh, reactions(mbs, body, cons, fixed), q)
    np.testing.assert_allclose(FR, -F, atol=1e-8 * np.linalg.norm(F))
    np.testing.assert_allclose(F[[0, 2]], ref.sol(0.0)[2:4] * EI / L**2, atol=0.01 * p * BIG["width"] * L)
    if follower:
        assert F[0] < -0.8 * p * BIG["width"] * L                  # the load turned with the plate
    else:
        assert F[0] == pytest.approx(0.0, abs=1e-12) and F[2] == pytest.approx(-p * BIG["width"] * L)


def newton_residuals(output: str) -> list[float]:
    return [float(r) for r in re.findall(r"NEWTON STEP \d+: residual = ([0-9.eE+-]+)", output)]


def test_follower_load_stiffness_gives_quadratic_newton():
    """From the equilibrium at 97 % of the load of the large-rotation test (tip at 86.5 deg)
    to 100 % in one SolveStatic step: with the analytic load stiffness Newton converges
    quadratically in 4 iterations (residuals 16, 1.9e-2, 2.3e-4, 1.3e-8: order 2.2); with the
    jacobian callback returning zero (stiffness left out) linearly (ratio 0.51), in 19. Residuals are Exudyn's own
    (staticSolver.verboseMode = 2)."""
    p, _ = big_pressure()
    mbs, body, _, _ = cantilever(**BIG)
    level = {"scale": 0.97}
    item = add_pressure(body, lambda t: p * level["scale"] * t, follower=True)
    mbs.Assemble()
    static(mbs, steps=4, updateInitialValues=True)          # the start: stored as initial values
    level["scale"] = 1.0
    runs = {}
    for mode in ("analytic", "left out"):
        if mode == "left out":
            m = len(mbs.systemData.GetObjectLTGODE2(item))
            zero = sp.csr_matrix((m, m))
            mbs.SetObjectParameter(item, "jacobianUserFunction", lambda *args: zero)
        out = static(mbs, steps=1, verbose=2)
        runs[mode] = (newton_residuals(out), mbs.sys["staticSolver"].it.newtonStepsCount)
    (ra, na), (rl, nl) = runs["analytic"], runs["left out"]
    assert len(ra) == na and len(rl) == nl
    assert na <= 5 and nl >= 4 * na
    order = lambda r: np.log(r[-1] / r[-2]) / np.log(r[-2] / r[-3])
    assert order(ra) > 1.7                                    # quadratic (2); measured 2.2
    assert 0.8 < order(rl) < 1.2 and 0.3 < rl[-1] / rl[-2] < 0.8   # linear
    assert ra[-1] < 1e-9 * max(ra) and rl[-1] < 1e-8 * max(rl)    # both converged


def test_time_dependent_loads_in_a_dynamic_run():
    """A free plate under a uniform traction rho h a(t) / 2 and a follower pressure
    -rho h a(t) / 2, a(t) = a0 sin(w t): the consistent load equals the body force of
    a(t), so the plate translates rigidly: z(t) = a0 (t / w - sin(w t) / w^2).
    GeneralizedAlpha, h = 1e-3 s, w h = 0.063: measured error 3.6e-4 of the peak."""
    rho, h, a0, w = 1000.0, 0.02, 2.0, 2 * np.pi * 10
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, plate("FNMC", LX, LY, h, nm=2, ny=1), SaintVenantKirchhoff(1e7, 0.3, rho))
    acc = lambda t: a0 * np.sin(w * t)
    add_traction(body, lambda t: [0.0, 0.0, 0.5 * rho * h * acc(t)])
    add_pressure(body, lambda t: -0.5 * rho * h * acc(t), follower=True)
    sensors = [body.add_position_sensor(p) for p in ([0.5, 0.25, 0.0], [LX, LY, 0.0], [0.13, 0.41, 0.0])]
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(0.12, 1e-3))
    data = [mbs.GetSensorStoredData(s) for s in sensors]
    t = data[0][:, 0]
    z = a0 * (t / w - np.sin(w * t) / w**2)
    assert len(t) == 121 and z.max() > 3e-3
    for d, X in zip(data, ([0.5, 0.25, 0.0], [LX, LY, 0.0], [0.13, 0.41, 0.0])):
        np.testing.assert_allclose(d[:, 1:3], np.tile(X[:2], (len(t), 1)), atol=1e-12)
        assert np.abs(d[:, 3] - z).max() < 1e-3 * z.max()
    assert body.kernels.strain_energy(body.coordinates()) < 1e-20


def test_point_load_at_a_node_equals_an_exudyn_force_and_pinned_nodes_go_to_ground():
    """add_point_load at a node gives the same static state as an Exudyn Force on its node
    marker; loads on a plate with pinned corners act on the free coordinates only."""
    states = []
    for native in (False, True):
        mbs, body, _, _ = cantilever(nm=2, E=2.1e8)
        if native:
            mbs.AddLoad(ei.Force(markerNumber=body.marker([LX, 0.0, 0.0]), loadVector=[0.0, 3.0, -40.0]))
        else:
            item = add_point_load(body, [LX, 0.0, 0.0], [0.0, 3.0, -40.0])
            obj = mbs.GetObject(item)
            assert obj["name"] == f"pointLoad{int(item)}"
            assert obj["objectType"] == "GenericODE2" and len(obj["nodeNumbers"]) == 2   # NodePoint + gradients
        mbs.Assemble()
        static(mbs)
        states.append(body.coordinates())
    assert np.abs(states[0] - body.mesh.q0).max() > 1e-3
    np.testing.assert_allclose(states[0], states[1], atol=1e-12)
    # pinned corners: the traction's share on their positions is not an Exudyn coordinate
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", LX, LY, H, nm=1)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e8, 0.0, 1000.0), pinned=[[0, 0, 0], [0, LY, 0]])
    item = add_traction(body, [0.0, 0.0, -10.0])
    mbs.Assemble()
    assert len(mbs.systemData.GetObjectLTGODE2(item)) == len(body.active)
    f = load_vector(body, item)
    pinned = mesh.position_indices[[mesh.node_at([0, 0, 0]), mesh.node_at([0, LY, 0])]].ravel()
    assert np.all(f[pinned] == 0) and abs(f.sum()) > 0


# ------------------------------------------------------------------ bad input
BAD = [
    (lambda b: add_point_load(b, [2.0, 0.1, 0.0], [0, 0, 1], name="tipLoad"), r"tipLoad: point .* lies in no element"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.3], [0, 0, 1]), r"pointLoad\d+: point .* lies in no element"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], [0, 0, 1], chi=1.5), r"chi must lie in \[-1, 1\]"),
    (lambda b: add_point_load(b, [0.5, 0.1], [0, 0, 1]), r"point must have shape \(3,\)"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], [0, 1]), r"pointLoad\d+: force must have shape \(3,\)"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], [0, np.nan, 1]), r"force must be finite"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], lambda t: [0, 0, np.inf]), r"force at t = 0 must be finite"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], lambda t: [0, 0]), r"force at t = 0 must have shape"),
    (lambda b: add_point_load(b, [0.5, 0.1, 0.0], "up"), r"force must be a number array"),
    (lambda b: add_line_load(b, [[0.5, 0.1, 0.0], [1.5, 0.1, 0.0]], [0, 0, 1], name="edge"),
     r"edge: polyline segment 0 .* leaves the straight mesh"),
    (lambda b: add_line_load(b, [[0.5, 0.1, 0.0]], [0, 0, 1]), r"polyline must have shape \(K >= 2, 3\)"),
    (lambda b: add_line_load(b, [[0.5, 0.1, 0.0], [0.5, 0.1, 0.0]], [0, 0, 1]), r"segment 0 has zero length"),
    (lambda b: add_traction(b, [0, 0, 1], elements=[], name="skin"), r"skin: .*no elements selected"),
    (lambda b: add_traction(b, [0, 0, 1], elements=[0, 99]), r"element index out of range 0\.\.15: \[99\]"),
    (lambda b: add_traction(b, [0, 0, 1], elements=[1, 1]), r"element\(s\) \[1\] listed twice"),
    (lambda b: add_pressure(b, 1.0, elements=[], follower=True, name="p"), r"p: .*no elements selected"),
    (lambda b: add_pressure(b, 1.0, elements=[-1]), r"out of range"),
    (lambda b: add_pressure(b, 1.0, elements=np.ones(3, bool)), r"boolean mask needs shape \(16,\)"),
    (lambda b: add_pressure(b, [1.0, 2.0], name="p2"), r"p2: pressure must have shape \(\)"),
    (lambda b: add_pressure(b, np.nan, follower=True), r"pressure must be finite"),
    (lambda b: add_pressure(b, lambda t: 1 / 0), r"pressure function failed at t = 0"),
]


@pytest.mark.parametrize("make, message", BAD)
def test_bad_input_is_refused_before_assembly(make, message):
    mbs, body, _, _ = cantilever(nm=2)                    # 16 FNMC triangles on [0, 1] x [0, 0.5]
    n_objects = mbs.systemData.NumberOfObjects()
    with pytest.raises(ValueError, match=message):
        make(body)
    assert mbs.systemData.NumberOfObjects() == n_objects   # nothing was added


def test_a_load_function_failing_later_names_the_load_and_time():
    mbs, body, _, _ = cantilever(nm=1)
    add_pressure(body, lambda t: 1.0 if t < 0.75 else np.nan, name="burst")
    mbs.Assemble()
    s = default_settings(1.0, 1.0)
    s.staticSolver.numberOfLoadSteps = 2
    with pytest.raises(FloatingPointError, match=r"burst: the pressure function returned nan at t = 1 s"):
        solve_static(mbs, s)
