"""explicit_step: the highest frequency of a plate (with its contact springs) and the stable step of
Exudyn's explicit solvers: RK44 at the step runs through a landing, 1.5x past the limit blows up."""
import exudyn as exu
import numpy as np
import pytest
import scipy.linalg as sl

from exudyn_ancf_tri import (Plane, PlaneStressCorrectedSVK, add_contact, add_plate, default_settings, plate,
                             solve_dynamic)
from exudyn_ancf_tri.multibody.explicit_step import STABILITY_LIMITS, explicit_step, highest_frequency

H = 0.01


def _model(z):
    mesh = plate("FNMC", 0.4, 0.4, H, nm=1, pattern="symmetric", origin=(0, 0, z))
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, PlaneStressCorrectedSVK(1e8, 0.3, 1000.0), gravity=[0, 0, -9.81],
                     locking_warning=False)
    floor = add_contact(body, Plane([0, 0, 0], [0, 0, 1]))
    mbs.Assemble()
    return mbs, body, floor


def test_highest_frequency_is_the_generalized_eigenvalue():
    _, body, floor = _model(H / 2 + 1e-3)
    M = body.kernels.mass_matrix().toarray()
    K = body.kernels.tangent_stiffness(body.coordinates()).toarray()
    want = np.sqrt(sl.eigh(K, M, eigvals_only=True).max())
    assert highest_frequency(body) == pytest.approx(want, rel=1e-6)
    W = floor.law.W.toarray()
    Kc = np.zeros_like(K)
    cols = np.asarray(floor.coordinates)
    Kc[np.ix_(cols, cols)] = W.T @ np.diag(np.repeat(floor.law.k, 3)) @ W
    assert highest_frequency(body, [floor]) == pytest.approx(np.sqrt(sl.eigh(K + Kc, M, eigvals_only=True).max()),
                                                             rel=1e-6)
    assert explicit_step(body, "RK44", [floor], safety=1.0) == pytest.approx(
        STABILITY_LIMITS["RK44"] / highest_frequency(body, [floor]))


@pytest.mark.parametrize("factor, stable", [(0.8, True), (1.5, False)])
def test_rk44_at_the_step_lands_and_past_it_blows_up(factor, stable):
    mbs, body, floor = _model(H / 2 + 2e-5)                   # lands within the run
    h = explicit_step(body, "RK44", [floor], safety=1.0) * factor
    st = default_settings(4e-3, h, solution_file=False)
    st.timeIntegration.solverType = exu.DynamicSolverType.RK44
    s = floor.add_force_sensor()
    mbs.Assemble()
    if stable:
        assert solve_dynamic(mbs, st, progress=False)
        F = np.asarray(mbs.GetSensorStoredData(s))
        assert F[:, 3].max() > 0.0 and np.all(np.isfinite(F))
        assert floor.max_penetration() < 0.01 * H
    else:
        with pytest.raises(Exception):
            solve_dynamic(mbs, st, progress=False)


def test_schemes_without_a_stable_step_are_refused():
    _, body, _ = _model(H / 2 + 1e-3)
    for name in ("ExplicitMidpoint", exu.DynamicSolverType.ExplicitEuler):
        with pytest.raises(ValueError, match="no stable step"):
            explicit_step(body, name)
    with pytest.raises(ValueError, match="safety"):
        explicit_step(body, "RK44", safety=1.5)
