"""The strain output's tabulations kept between calls (issue 23, goal 3): the assumed-strain
kernels' cached material points and per-point tables, and the results layer's cached reference
gradients, against point-by-point evaluations (each point its own call, nothing shared) on a
curved reference, for a second state after the caches are filled, and for every variant."""
import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, cylindrical_panel, plate
from exudyn_ancf_tri.core.elements.base import VARIANTS
from exudyn_ancf_tri.results.through_thickness import SURFACES, element_points, shell_fields, strain_at_layers

MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)


def _kernels(element):
    mesh = plate(element, 0.1, 0.1, 0.01, nm=1, reference=cylindrical_panel(0.2))
    return MeshKernels(mesh, MAT)


def _states(kern):
    rng = np.random.default_rng(7)
    return [kern.mesh.q0 + 1e-3 * rng.standard_normal(kern.n) for _ in range(2)]


def _one_by_one(kern, q, points, chis):
    """(E, C, P, 3, 3) from one strain_at call per element, layer and point."""
    out = np.empty((kern.nE, len(chis), len(points), 3, 3))
    for e in range(kern.nE):
        for c, chi in enumerate(chis):
            for p, pt in enumerate(points):
                out[e, c, p] = kern.strain_at(q, [e], np.r_[pt[:-1], chi][None])[0]
    return out


@pytest.mark.parametrize("element", list(VARIANTS) + ["FNMC", "SNQ"])
def test_results_strains_equal_the_point_by_point_output(element):
    """strain_at_layers (all elements x points x layers at once, tabulations kept) = the strain of
    each material point asked for alone, for the first state and again for a second one."""
    kern = _kernels(element)
    pts = element_points(kern.element, "nodes")
    for q, chis in zip(_states(kern), ([SURFACES["top"], 0.3, -0.77], [-0.5, SURFACES["bottom"], 0.9])):
        got = strain_at_layers(kern, q, pts, np.array(chis))
        ref = _one_by_one(kern, q, pts, chis)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("element", list(VARIANTS))
def test_all_elements_at_the_rule_points_are_the_assumed_strain(element):
    """strain_at at the rule's points of every element at once (the results layer's structured
    path) = assumed_strain, the strain the energy integrates (independent of the output code)."""
    from exudyn_ancf_tri.core.materials.voigt import voigt_strain
    kern = _kernels(element)
    pts = kern.rule.points
    for q in _states(kern):
        Es = kern.assumed_strain(q)                                            # (E, Q, 6)
        got = voigt_strain(kern.strain_at(q, np.repeat(np.arange(kern.nE), len(pts)), np.tile(pts, (kern.nE, 1))))
        np.testing.assert_allclose(got.reshape(Es.shape), Es, rtol=0, atol=1e-12 * np.abs(Es).max())


@pytest.mark.parametrize("element", list(VARIANTS))
def test_cached_material_points_serve_a_fresh_state(element):
    """The assumed-strain kernels keep the material points (same object, read-only) and their
    tables; a state after the caches are filled gives what fresh kernels give; the caller's
    points array may change afterwards."""
    kern, fresh = _kernels(element), _kernels(element)
    rng = np.random.default_rng(3)
    el = rng.integers(0, kern.nE, 12)
    pts = np.c_[rng.dirichlet(np.ones(3), 12), rng.uniform(-1, 1, 12)]
    q1, q2 = _states(kern)
    kern.strain_at(q1, el, pts)
    mp = kern.material_points(el, pts.copy())
    assert mp is kern.material_points(el, pts) and not mp.G.flags.writeable and mp.tables
    got = kern.strain_at(q2, el, pts)
    pts[:, -1] = 0.0                                           # the cache holds its own copy
    np.testing.assert_allclose(got, kern.strain_at(q2, mp), rtol=0, atol=0)
    ref = fresh.strain_at(q2, el, np.c_[pts[:, :-1], mp.points[:, -1]])
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    nodes = kern.nodal_strain(q2, 0.4)
    np.testing.assert_allclose(nodes, fresh.nodal_strain(q2, 0.4), rtol=0, atol=1e-12 * np.abs(nodes).max())


def test_shell_fields_of_a_second_state_equal_fresh_kernels():
    """shell_fields with the reference gradients / material points kept from an earlier state =
    shell_fields of fresh kernels (plain and assumed-strain)."""
    for element in ("FNMC", "SNQ-RM"):
        kern = _kernels(element)
        q1, q2 = _states(kern)
        shell_fields(kern, q1, "nodes")
        got, ref = shell_fields(kern, q2, "nodes"), shell_fields(_kernels(element), q2, "nodes")
        for name, v in ref.items():
            np.testing.assert_allclose(got[name], v, rtol=0, atol=1e-12 * np.abs(v).max(), err_msg=name)


@pytest.mark.parametrize("element", list(VARIANTS))
def test_compiled_strain_output_equals_the_numpy_path(element):
    """The compiled passes of the strain output (the strains at the extended points, the
    compatible strains on the two layers) = their numpy reference, directly for all elements and
    a subset, and through strain_at / shell_fields against kernels on backend="numpy"."""
    from exudyn_ancf_tri.kernels.assumed import strain_output as so
    from exudyn_ancf_tri.kernels.compiled_passes import available
    if not available():
        pytest.skip("numba not installed")
    kern = _kernels(element)
    numpy_kern = MeshKernels(kern.mesh, MAT, backend="numpy")
    assert so.compiled_output(kern) and not so.compiled_output(numpy_kern)
    q = _states(kern)[0]
    xu = kern.element_vectors(q - kern.mesh.q0)
    for rows in (np.arange(kern.nE), np.array([1])):
        ref = so.extended_strains_numpy(xu[rows], kern.G_all[rows], kern.F0_all[rows])
        got = np.empty_like(ref)
        so.extended_strains(xu, kern.G_all, kern.F0_all, rows, got)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
    rng = np.random.default_rng(5)
    el = rng.integers(0, kern.nE, 9)
    pts = np.c_[rng.dirichlet(np.ones(3), 9), rng.uniform(-1, 1, 9)]
    mp = kern.material_points(el, pts)
    ref = so.compatible_strain(kern.element_vectors(q), mp.layers, 0)
    got = np.empty_like(ref)
    so.layer_strains(kern.element_vectors(q), np.ascontiguousarray(mp.layers.G), mp.layers.elements, got)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
    ref = numpy_kern.strain_at(q, el, pts)
    np.testing.assert_allclose(kern.strain_at(q, el, pts), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    for where in ("nodes", "centroid"):
        got, ref = shell_fields(kern, q, where), shell_fields(numpy_kern, q, where)
        for name, v in ref.items():
            np.testing.assert_allclose(got[name], v, rtol=0, atol=1e-11 * np.abs(v).max(), err_msg=name)


@pytest.mark.parametrize("element", list(VARIANTS))
def test_points_sharing_in_plane_points_in_any_order_equal_the_point_by_point_output(element):
    """Material points that share (element, in-plane point) pairs on several layers, shuffled
    (the fields are evaluated once per pair and expanded over chi) = each point asked for alone."""
    kern = _kernels(element)
    rng = np.random.default_rng(11)
    el = rng.integers(0, kern.nE, 4)
    bary = rng.dirichlet(np.ones(3), 4)
    chis = np.array([-1.0, -0.4, 0.0, 0.6, 1.0])
    pairs = np.repeat(np.arange(4), len(chis))
    order = rng.permutation(len(pairs))
    E_, P_ = el[pairs][order], np.c_[bary[pairs], np.tile(chis, 4)][order]
    for q in _states(kern):
        got = kern.strain_at(q, E_, P_)
        ref = np.array([kern.strain_at(q, [e], p[None])[0] for e, p in zip(E_, P_)])
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())
