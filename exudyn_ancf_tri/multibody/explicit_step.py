"""A stable step for Exudyn's explicit solvers on plate bodies (and their penalty contacts).

An explicit Runge-Kutta scheme integrates an undamped mode of circular frequency omega stably only
while omega h stays inside its stability interval on the imaginary axis: RK44 h omega <= 2 sqrt(2)
= 2.83, RK33 sqrt(3) = 1.73, VelocityVerlet 2; ExplicitEuler and ExplicitMidpoint have none (they
grow every undamped mode: use them only with damping well above the step's). The fully parameterized
elements carry thickness-stretch modes far above the bending ones (omega ~ c / h, c the wave speed),
and a penalty contact adds each point's spring k_p on its share of the mass: the highest frequency
decides the step, not the motion one wants to see. :func:`explicit_step` finds it: omega_max^2 = the
largest eigenvalue of K v = omega^2 M v (ARPACK, ``scipy.sparse.linalg.eigsh``) with K the plate's
tangent at its current state on the active coordinates plus every contact point's spring as if all
touched (the worst case, W^T diag(k_p) W), M the consistent mass matrix, and returns
``safety * limit / omega_max``.

Example::

    h = explicit_step(body, "RK44", contacts=[floor])        # [s]
    settings = default_settings(0.05, h)
    settings.timeIntegration.solverType = exu.DynamicSolverType.RK44
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

#: omega h on the imaginary axis up to which each scheme keeps an undamped mode bounded
STABILITY_LIMITS = {"RK44": 2.0 * np.sqrt(2.0), "RK33": np.sqrt(3.0), "VelocityVerlet": 2.0}
UNSTABLE = ("ExplicitEuler", "ExplicitMidpoint")


def highest_frequency(body, contacts=()) -> float:
    """omega_max [rad/s] of the body's active coordinates: plate tangent at the current state plus the
    springs of every contact point of ``contacts`` (Contact objects of this body) as if all touched."""
    act = body.active
    M = body.kernels.mass_matrix().tocsr()[act][:, act]
    K = body.kernels.tangent_stiffness(body.coordinates()).tocsr()
    for c in contacts:
        if getattr(c, "body", None) is not body:
            raise ValueError(f"{c!r} is not a contact of this body")
        W = c.law.W                                            # (3P, len(c.coordinates)) on c.coordinates
        Kc = (W.T @ sp.diags(np.repeat(c.law.k, 3)) @ W).tocoo()
        cols = np.asarray(c.coordinates)
        K = K + sp.csr_matrix((Kc.data, (cols[Kc.row], cols[Kc.col])), shape=K.shape)
    K = K[act][:, act]
    K = 0.5 * (K + K.T)                                        # a prestressed tangent: its symmetric part
    lam = spla.eigsh(K, k=1, M=M.tocsc(), which="LA", return_eigenvectors=False, tol=1e-6, maxiter=5000)
    return float(np.sqrt(max(lam[0], 0.0)))


def explicit_step(body, solver: str = "RK44", contacts=(), safety: float = 0.8) -> float:
    """A step h [s] for Exudyn's explicit ``solver`` ("RK44", "RK33" or "VelocityVerlet") on this
    plate body with its penalty ``contacts``: ``safety`` (0, 1] times the scheme's stability limit
    over the highest frequency (module docstring). Raises ValueError for ExplicitEuler /
    ExplicitMidpoint (no stability interval for undamped modes) and an unknown solver."""
    name = getattr(solver, "name", str(solver)).split(".")[-1]
    if name in UNSTABLE:
        raise ValueError(f"{name} has no stable step for undamped modes (every step amplifies them); "
                         f"use one of {sorted(STABILITY_LIMITS)} or an implicit solver (GeneralizedAlpha)")
    if name not in STABILITY_LIMITS:
        raise ValueError(f"no stability limit known for {name!r}; known: {sorted(STABILITY_LIMITS)}")
    if not (0.0 < safety <= 1.0):
        raise ValueError(f"safety must be in (0, 1], got {safety}")
    omega = highest_frequency(body, contacts)
    if omega <= 0.0:
        raise ValueError("the body has no stiffness on its active coordinates: no frequency bounds the step")
    return safety * STABILITY_LIMITS[name] / omega
