"""Compiled element kernels (exudyn_ancf_tri.kernels.compiled) against the numpy path, the reference:
every registered element, flat and curved references, both SVK laws, with and without a
reduced shear rule, to 1e-12 of the largest entry; the same inversion error; the fallback."""
import subprocess
import sys

import numpy as np
import pytest

from exudyn_ancf_tri import (ELEMENTS, ElementInversionError, MeshKernels, cylindrical_panel, plate,
                             transform_coordinates)
from exudyn_ancf_tri.kernels import compiled
from exudyn_ancf_tri import PlaneStressCorrectedSVK, SaintVenantKirchhoff, triangle_prism_rule
from exudyn_ancf_tri.core.quadrature import quad_rule
from tests.conftest import ALL_ELEMENTS, PLATE_91, STEEL_91, affine_map, large_deformation

needs_numba = pytest.mark.skipif(not compiled.available(), reason="numba is not installed")

LAWS = {"SVK": SaintVenantKirchhoff(**STEEL_91), "PSC": PlaneStressCorrectedSVK(**STEEL_91)}


def _kernels(name, reference, law, shear, nm=1):
    mesh = plate(name, **PLATE_91, nm=nm, reference=cylindrical_panel(0.2) if reference == "curved" else None)
    rule = None
    if shear:
        rule = triangle_prism_rule(1, 2) if ELEMENTS[name].cell == "triangle" else quad_rule(1, 2)
    return MeshKernels(mesh, LAWS[law], shear_rule=rule, backend="numpy")   # the reference


def _displacement(mesh, seed=3):
    """u = q - q0 of the strongly bent, stretched, twisted and rotated state, plus noise."""
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    return q - mesh.q0 + 1e-5 * np.random.default_rng(seed).standard_normal(q.shape)


def _close(actual, expected, rel=1e-12):
    np.testing.assert_allclose(actual, expected, rtol=0, atol=rel * np.abs(expected).max())


@needs_numba
@pytest.mark.parametrize("shear", [False, True], ids=["full", "shear-rule"])
@pytest.mark.parametrize("law", sorted(LAWS))
@pytest.mark.parametrize("reference", ["flat", "curved"])
@pytest.mark.parametrize("name", ALL_ELEMENTS)
def test_compiled_equals_numpy(name, reference, law, shear):
    kern = _kernels(name, reference, law, shear)
    assert kern._flat == (reference == "flat")            # both paths of the kernel are covered
    assert (kern._shear is not None) == shear
    u = _displacement(kern.mesh)
    Q, K = kern.force_and_tangent(u=u)
    _close(compiled.compiled_elastic_force(kern, u), kern.elastic_force(u=u))
    Qc, Kc = compiled.compiled_force_and_tangent(kern, u)
    _close(Qc, Q)
    np.testing.assert_array_equal(Kc.indptr, K.indptr)    # exactly the kernels' fixed pattern
    np.testing.assert_array_equal(Kc.indices, K.indices)
    _close(Kc.data, K.data)


@needs_numba
@pytest.mark.parametrize("scatter", compiled.SCATTERS)
@pytest.mark.parametrize("threads", [1, None])
@pytest.mark.parametrize("serial_below", [0, 10**9])      # small-mesh rule off / on
def test_scatter_and_thread_count_do_not_change_the_result(scatter, threads, serial_below, monkeypatch):
    import numba
    monkeypatch.setattr(compiled, "SERIAL_BELOW", serial_below)
    kern = MeshKernels(plate("FNMC", **PLATE_91, nm=2, reference=cylindrical_panel(0.2)), LAWS["SVK"],
                       shear_rule=triangle_prism_rule(1, 2), backend="numpy")
    u = _displacement(kern.mesh)
    Q, K = kern.force_and_tangent(u=u)
    before, full = numba.get_num_threads(), numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(threads or full)            # all threads: a leak elsewhere must not hide one here
    try:
        _close(compiled.compiled_elastic_force(kern, u, scatter=scatter), Q)
        Qc, Kc = compiled.compiled_force_and_tangent(kern, u, scatter=scatter)
        assert numba.get_num_threads() == (threads or full)         # the small-mesh rule restores it
        assert numba.get_parallel_chunksize() == 0
    finally:
        numba.set_num_threads(before)
    _close(Qc, Q)
    _close(Kc.data, K.data)
    Kd = Kc.toarray()
    np.testing.assert_array_equal(Kd, Kd.T)                 # one triangle computed, mirrored
    assert compiled.plan(kern).n_colours > 1


@needs_numba
def test_repeated_calls_reuse_the_plan_and_return_fresh_arrays():
    kern = _kernels("TN2", "flat", "SVK", False)
    u = _displacement(kern.mesh)
    Q1, K1 = compiled.compiled_force_and_tangent(kern, u)
    p = compiled.plan(kern)
    K1.data[:] = 0.0                                        # a caller editing its matrix in place
    K1.indices[:] = 0
    Q2, K2 = compiled.compiled_force_and_tangent(kern, 2 * u)
    assert compiled.plan(kern) is p
    assert not np.shares_memory(Q1, Q2) and not np.shares_memory(K1.data, K2.data)
    Qn, Kn = kern.force_and_tangent(u=2 * u)
    _close(K2.data, Kn.data)
    np.testing.assert_array_equal(K2.indices, Kn.indices)


def _inversion(kern, fn):
    with pytest.raises(ElementInversionError) as info:
        fn()
    return info.value


@needs_numba
@pytest.mark.parametrize("shear", [False, True], ids=["full", "shear-rule"])
@pytest.mark.parametrize("name", ["FNMC", "TNL", "RECT"])
def test_inversion_names_the_same_element_and_point(name, shear):
    kern = _kernels(name, "flat", "SVK", shear)
    mesh = kern.mesh
    # mirrored through z: every point inverted, det F = -1
    u = transform_coordinates(mesh, mesh.q0, *affine_map(np.diag([1, 1, -1.0]), [0, 0, 0])) - mesh.q0
    ref = _inversion(kern, lambda: kern.elastic_force(u=u))
    for fn in (compiled.compiled_elastic_force, compiled.compiled_force_and_tangent):
        err = _inversion(kern, lambda: fn(kern, u))
        assert (str(err), err.element, err.point) == (str(ref), ref.element, ref.point)
    # a local one: the last element's coordinates that the first half of the mesh does not use,
    # scrambled, so the first inverted element is not element 0
    kern = _kernels(name, "flat", "SVK", shear, nm=2)
    u = np.zeros(kern.n)
    last = np.setdiff1d(kern.dofs[-1], kern.dofs[:kern.nE // 2])
    u[last] = 0.05 * np.random.default_rng(1).standard_normal(len(last))
    ref = _inversion(kern, lambda: kern.force_and_tangent(u=u))
    assert ref.element > 0
    err = _inversion(kern, lambda: compiled.compiled_force_and_tangent(kern, u))
    assert (str(err), err.element, err.point, err.det) == (str(ref), ref.element, ref.point, ref.det)
    # non-finite input
    u[last[0]] = np.nan
    ref = _inversion(kern, lambda: kern.elastic_force(u=u))
    err = _inversion(kern, lambda: compiled.compiled_elastic_force(kern, u))
    assert "non-finite" in str(err)
    assert (str(err), err.element, err.point) == (str(ref), ref.element, ref.point)


@needs_numba
def test_own_inversion_message_matches_the_numpy_one(monkeypatch):
    """Where the numpy check would not raise (its det differing in the last bit at det F ~ 0),
    the compiled path raises its own finding in the same words."""
    kern = _kernels("TN1", "flat", "SVK", False)
    u = np.zeros(kern.n)
    last = kern.dofs[-1]
    u[last] = 0.05 * np.random.default_rng(1).standard_normal(len(last))
    ref = _inversion(kern, lambda: kern.elastic_force(u=u))
    monkeypatch.setattr(kern, "_check", lambda F: None)
    err = _inversion(kern, lambda: compiled.compiled_elastic_force(kern, u))
    assert (str(err), err.element, err.point) == (str(ref), ref.element, ref.point)
    assert err.det == pytest.approx(ref.det, rel=1e-12)


@needs_numba
def test_laws_outside_s_equals_c_e_are_refused():
    class Doubled(SaintVenantKirchhoff):              # stress no longer C E_v
        def stress(self, strain):
            return 2 * super().stress(strain)

    kern = MeshKernels(plate("TNL", **PLATE_91, nm=1), Doubled(**STEEL_91))
    with pytest.raises(TypeError, match="S = C E"):
        compiled.compiled_elastic_force(kern, np.zeros(kern.n))
    with pytest.raises(ValueError, match="shape"):
        compiled.compiled_elastic_force(_kernels("TNL", "flat", "SVK", False), np.zeros(3))


@needs_numba
@pytest.mark.parametrize("which", ["indefinite", "rank-deficient"])
def test_tangent_factor_covers_indefinite_and_singular_laws(which):
    """The compiled tangent factors C = Lt^T diag(+-1) Lt over its nonzero eigenvalues: a constant
    law with a negative eigenvalue (the subtracted rows) and one with zero rows (shorter rows)
    still equal numpy to 1e-12, exactly symmetric."""
    from exudyn_ancf_tri.core.materials.svk import ConstantVoigtLaw
    base = SaintVenantKirchhoff(**STEEL_91).tangent_voigt()
    C = base.copy()
    if which == "indefinite":
        C[0, 1] = C[1, 0] = 1.5 * C[0, 0]                   # eigenvalue C00 - C01 < 0
    else:
        C[3:, :] = C[:, 3:] = 0.0                            # no shear stiffness: rank 3

    class Law(ConstantVoigtLaw, SaintVenantKirchhoff):
        def tangent_voigt(self, strain=None):
            return C

    lam = np.linalg.eigvalsh(C)
    assert (lam.min() < -1e-3 * lam.max()) == (which == "indefinite")
    kern = MeshKernels(plate("TN2", **PLATE_91, nm=1, reference=cylindrical_panel(0.2)), Law(**STEEL_91),
                       backend="numpy")
    u = _displacement(kern.mesh)
    Q, K = kern.force_and_tangent(u=u)
    Qc, Kc = compiled.compiled_force_and_tangent(kern, u)
    _close(Qc, Q)
    _close(Kc.data, K.data)
    Kd = Kc.toarray()
    np.testing.assert_array_equal(Kd, Kd.T)
    assert compiled.plan(kern).parts[0].Lt.shape[1] == (6 if which == "indefinite" else 3)


def test_without_numba_the_numpy_path_still_works(tmp_path):
    """numba made unimportable: available() is False, the compiled calls say why, numpy runs."""
    script = (
        "import sys; sys.modules['numba'] = None\n"
        "import numpy as np\n"
        "from exudyn_ancf_tri import MeshKernels, SaintVenantKirchhoff, plate\nfrom exudyn_ancf_tri.kernels import compiled\n"
        "assert not compiled.available()\n"
        "k = MeshKernels(plate('TNL', 0.1, 0.1, 0.01, nm=1), SaintVenantKirchhoff(2.1e9, 0.27, 7860))\n"
        "Q, K = k.force_and_tangent(u=np.full(k.n, 1e-4))\n"
        "try:\n"
        "    compiled.compiled_elastic_force(k, np.zeros(k.n))\n"
        "except RuntimeError as e:\n"
        "    assert 'numba is not installed' in str(e)\n"
        "else:\n"
        "    raise AssertionError('no error without numba')\n"
        "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


@needs_numba
def test_backend_is_chosen_at_one_place():
    """MeshKernels(backend="auto") takes the compiled path for a constant-C law (same result as
    "numpy"), falls back to numpy for other laws; "compiled" refuses them; a bad name is an error."""
    class Doubled(SaintVenantKirchhoff):
        def stress(self, strain):
            return 2 * super().stress(strain)

    mesh = plate("FNMC", **PLATE_91, nm=1)
    u = _displacement(mesh)
    auto, ref = MeshKernels(mesh, LAWS["PSC"]), MeshKernels(mesh, LAWS["PSC"], backend="numpy")
    _close(auto.elastic_force(u=u), ref.elastic_force(u=u))
    _close(auto.force_and_tangent(mesh.q0 + u)[1].data, ref.force_and_tangent(u=u)[1].data)
    assert auto._use_compiled() and not ref._use_compiled()
    other = MeshKernels(mesh, Doubled(**STEEL_91))
    assert not other._use_compiled()
    _close(other.elastic_force(u=u), 2 * MeshKernels(mesh, LAWS["SVK"], backend="numpy").elastic_force(u=u))
    with pytest.raises(TypeError, match="S = C E"):
        MeshKernels(mesh, Doubled(**STEEL_91), backend="compiled").elastic_force(u=u)
    with pytest.raises(ValueError, match="backend must be one of"):
        MeshKernels(mesh, LAWS["SVK"], backend="fortran")


# ------------------------------------------------------------------ Kelvin-Voigt (compiled_viscous)
@needs_numba
@pytest.mark.parametrize("shear", [False, True], ids=["full", "shear-rule"])
@pytest.mark.parametrize("reference", ["flat", "curved"])
@pytest.mark.parametrize("name", ALL_ELEMENTS)
def test_compiled_kelvin_voigt_equals_numpy(name, reference, shear):
    """Viscoelastic force and both tangents (-d/du, not symmetric; -d/dv) of the compiled path
    against the numpy reference, at a strongly deformed state with random velocities."""
    from exudyn_ancf_tri.kernels import compiled_viscous
    kern = _kernels(name, reference, "PSC", shear)
    u = _displacement(kern.mesh)
    v = np.random.default_rng(7).standard_normal(kern.n)
    if kern.nE > 1:
        v[kern.dofs[0]] = 0.0                               # element 0 at rest: its rate terms skipped
    eta = 1e-3
    Q, K, D = kern.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)
    assert np.abs(Q - kern.elastic_force(u=u)).max() > 1e-3 * np.abs(Q).max()     # the viscous part is there
    _close(compiled_viscous.compiled_viscoelastic_force(kern, u, v, eta), Q)
    Qc, Kc, Dc = compiled_viscous.compiled_viscoelastic_force_and_tangents(kern, u, v, eta)
    _close(Qc, Q)
    for actual, expected in ((Kc, K), (Dc, D)):
        np.testing.assert_array_equal(actual.indptr, K.indptr)          # the kernels' fixed pattern
        np.testing.assert_array_equal(actual.indices, K.indices)
        _close(actual.data, expected.data)
    auto = MeshKernels(kern.mesh, LAWS["PSC"], shear_rule=kern._shear.rule if shear else None)
    out = np.full(kern.n, np.nan)
    assert auto.viscoelastic_force(u=u, v=v, eta=eta, out=out) is out      # MeshKernels takes this path
    _close(out, Q)


@needs_numba
@pytest.mark.parametrize("threads", [1, None])
@pytest.mark.parametrize("serial_below", [0, 10**9])      # small-mesh rule off / on
def test_compiled_kelvin_voigt_does_not_depend_on_the_thread_count(threads, serial_below, monkeypatch):
    import numba
    from exudyn_ancf_tri.kernels import compiled_viscous
    monkeypatch.setattr(compiled, "SERIAL_BELOW", serial_below)
    kern = MeshKernels(plate("FNMC", **PLATE_91, nm=2, reference=cylindrical_panel(0.2)), LAWS["SVK"],
                       shear_rule=triangle_prism_rule(1, 2), backend="numpy")
    u, v = _displacement(kern.mesh), np.random.default_rng(8).standard_normal(kern.n)
    Q, K, D = kern.viscoelastic_force_and_tangents(u=u, v=v, eta=2e-3)
    before, full = numba.get_num_threads(), numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(threads or full)
    try:
        Qc, Kc, Dc = compiled_viscous.compiled_viscoelastic_force_and_tangents(kern, u, v, 2e-3)
        assert numba.get_num_threads() == (threads or full) and numba.get_parallel_chunksize() == 0
    finally:
        numba.set_num_threads(before)
    _close(Qc, Q)
    _close(Kc.data, K.data)
    _close(Dc.data, D.data)
    Dd = Dc.toarray()
    np.testing.assert_array_equal(Dd, Dd.T)                 # one triangle computed, mirrored


#: Exudyn's jacobian factors a = fODE2, b = fODE2_t: GeneralizedAlpha's at h = 1e-3 and one where
#: the velocity part weighs as much as the rest
JACOBIAN_FACTORS = [(2.8e-7, 5.5e-4), (1e-3, 0.9)]


@needs_numba
@pytest.mark.parametrize("shear", [False, True], ids=["full", "shear-rule"])
@pytest.mark.parametrize("reference", ["flat", "curved"])
@pytest.mark.parametrize("name", ALL_ELEMENTS)
def test_compiled_kelvin_voigt_jacobian_equals_numpy(name, reference, shear):
    """viscoelastic_jacobian = a K + b D in one compiled pass (compiled_jacobian) against the numpy
    a K + b D, to 1e-12, in the kernels' fixed pattern: a finite state, random velocities, element 0
    at rest (its symmetric shortcut), a != 0 and b != 0; the thread count and the small-mesh rule
    change nothing."""
    import numba
    from exudyn_ancf_tri.kernels import compiled_jacobian
    kern = _kernels(name, reference, "PSC", shear)
    u = _displacement(kern.mesh)
    v = np.random.default_rng(7).standard_normal(kern.n)
    if kern.nE > 1:
        v[kern.dofs[0]] = 0.0
    eta = 1e-3
    auto = MeshKernels(kern.mesh, LAWS["PSC"], shear_rule=kern._shear.rule if shear else None)
    for a, b in JACOBIAN_FACTORS:
        J = kern.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)       # the numpy reference
        _, K, D = kern.viscoelastic_force_and_tangents(u=u, v=v, eta=eta)
        np.testing.assert_allclose(J.toarray(), (a * K + b * D).toarray(), rtol=0, atol=1e-15 * np.abs(J.data).max())
        for Jc in (compiled_jacobian.compiled_viscoelastic_jacobian(kern, u, v, eta, a, b),
                   auto.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)):   # MeshKernels takes this path
            np.testing.assert_array_equal(Jc.indptr, kern.csr_pattern[0])      # the kernels' fixed pattern
            np.testing.assert_array_equal(Jc.indices, kern.csr_pattern[1])
            _close(Jc.toarray(), J.toarray())
    before = numba.get_num_threads()
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    try:
        for serial_below in (0, 10**9):                     # coloured threaded pass / one thread
            compiled.SERIAL_BELOW, saved = serial_below, compiled.SERIAL_BELOW
            try:
                _close(compiled_jacobian.compiled_viscoelastic_jacobian(kern, u, v, eta, a, b).toarray(), J.toarray())
            finally:
                compiled.SERIAL_BELOW = saved
    finally:
        numba.set_num_threads(before)


@needs_numba
@pytest.mark.parametrize("shear", [False, True], ids=["full", "shear-rule"])
@pytest.mark.parametrize("name", ["FNMC", "SNQ", "TNL"])
def test_jacobian_rate_tol_drops_the_slow_elements_rate_terms_alike(name, shear):
    """rate_tol (the time-step callbacks' Newton matrix): elements with eta max |Fdot| below it drop
    a eta B^T C0 Bdot, the others keep it; compiled = numpy to 1e-12 with both kinds present, on both
    threads' passes; the dropped part is there and small."""
    import numba
    from exudyn_ancf_tri.kernels import compiled_jacobian
    kern = _kernels(name, "curved", "PSC", shear)
    u, rng, eta, (a, b) = _displacement(kern.mesh), np.random.default_rng(3), 1e-3, JACOBIAN_FACTORS[1]
    v = rng.standard_normal(kern.n)
    v[kern.dofs[: kern.nE // 2]] *= 1e-3                       # half the elements move slowly
    F, _ = kern._state(None, u)
    rate = eta * np.abs(kern._velocity_gradient(v)).max(axis=(1, 2, 3))
    tol = float(np.sqrt(rate.min() * rate.max()))
    assert (rate < tol).any() and (rate >= tol).any()
    J = kern.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b, rate_tol=tol)      # numpy
    exact = kern.viscoelastic_jacobian(u=u, v=v, eta=eta, a=a, b=b)
    dropped = np.abs((exact - J).toarray()).max() / np.abs(exact.data).max()
    assert 0 < dropped < 1e-2
    before = numba.get_num_threads()
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    try:
        for serial_below in (0, 10**9):
            compiled.SERIAL_BELOW, saved = serial_below, compiled.SERIAL_BELOW
            try:
                _close(compiled_jacobian.compiled_viscoelastic_jacobian(kern, u, v, eta, a, b, tol).toarray(),
                       J.toarray())
            finally:
                compiled.SERIAL_BELOW = saved
    finally:
        numba.set_num_threads(before)


@needs_numba
def test_compiled_kelvin_voigt_jacobian_inversion_names_the_same_element_and_point():
    from exudyn_ancf_tri.kernels import compiled_jacobian
    kern = _kernels("FNMC", "flat", "SVK", False, nm=2)
    u = np.zeros(kern.n)
    last = np.setdiff1d(kern.dofs[-1], kern.dofs[:kern.nE // 2])
    u[last] = 0.05 * np.random.default_rng(1).standard_normal(len(last))
    v = np.ones(kern.n)
    ref = _inversion(kern, lambda: kern.viscoelastic_force(u=u, v=v, eta=1e-3))
    err = _inversion(kern, lambda: compiled_jacobian.compiled_viscoelastic_jacobian(kern, u, v, 1e-3, 1.0, 0.5))
    assert (str(err), err.element, err.point) == (str(ref), ref.element, ref.point)


@needs_numba
def test_compiled_kelvin_voigt_inversion_names_the_same_element_and_point():
    from exudyn_ancf_tri.kernels import compiled_viscous
    kern = _kernels("FNMC", "flat", "SVK", False, nm=2)
    u = np.zeros(kern.n)
    last = np.setdiff1d(kern.dofs[-1], kern.dofs[:kern.nE // 2])
    u[last] = 0.05 * np.random.default_rng(1).standard_normal(len(last))
    v = np.ones(kern.n)
    ref = _inversion(kern, lambda: kern.viscoelastic_force(u=u, v=v, eta=1e-3))
    assert ref.element > 0
    for fn in (compiled_viscous.compiled_viscoelastic_force, compiled_viscous.compiled_viscoelastic_force_and_tangents):
        err = _inversion(kern, lambda: fn(kern, u, v, 1e-3))
        assert (str(err), err.element, err.point) == (str(ref), ref.element, ref.point)
