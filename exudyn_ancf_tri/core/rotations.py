"""Rotation parametrizations of Exudyn's rigid-body nodes, with exact derivatives.

Pure numpy (no exudyn import). Each parametrization maps the node's rotation
coordinates theta (k,) to the rotation matrix R (3, 3) (body frame -> global) the
way Exudyn defines it (checked against ``exudyn.rigidBodyUtilities`` in the tests):

==========================  ===  ======================================================
Exudyn node type            k    R(theta)
==========================  ===  ======================================================
``RigidBodyEP``             4    Euler parameters [e0, e1, e2, e3] (unit quaternion)
``RigidBodyRotVecLG``       3    rotation vector (Rodrigues), also ``RigidBodyRotVecDataLG``
``RigidBodyRxyz``           3    Tait-Bryan angles, R = Rx(t0) Ry(t1) Rz(t2)
==========================  ===  ======================================================

``rotation_and_derivative(kind, theta)`` returns R and dR/dtheta (k, 3, 3), the
derivative by the complex step (exact to round-off: every formula below is written
with complex-safe functions, the rotation vector's sin(x)/x by its series near 0).
"""
from __future__ import annotations

import numpy as np


def _ep(e):
    """Euler parameters (..., 4) -> R (..., 3, 3) (Exudyn's EulerParameters2RotationMatrix)."""
    e0, e1, e2, e3 = np.moveaxis(e, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (e2 * e2 + e3 * e3), 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)], -1),
        np.stack([2 * (e1 * e2 + e0 * e3), 1 - 2 * (e1 * e1 + e3 * e3), 2 * (e2 * e3 - e0 * e1)], -1),
        np.stack([2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), 1 - 2 * (e1 * e1 + e2 * e2)], -1)], -2)


def _skew(v):
    z = np.zeros_like(v[..., 0])
    return np.stack([np.stack([z, -v[..., 2], v[..., 1]], -1),
                     np.stack([v[..., 2], z, -v[..., 0]], -1),
                     np.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def _rotvec(v):
    """Rotation vector (..., 3) -> R = I + a W + b W^2, a = sin x / x, b = (1 - cos x) / x^2."""
    x2 = np.sum(v * v, axis=-1)                       # no sqrt of a complex zero
    small = np.abs(x2) < 1e-6
    x = np.sqrt(np.where(small, 1.0, x2))
    a = np.where(small, 1 - x2 / 6 + x2 * x2 / 120, np.sin(x) / x)
    b = np.where(small, 0.5 - x2 / 24 + x2 * x2 / 720, (1 - np.cos(x)) / np.where(small, 1.0, x2))
    W = _skew(v)
    return np.eye(3) + a[..., None, None] * W + b[..., None, None] * (W @ W)


def _rxyz(t):
    """Tait-Bryan angles (..., 3) -> R = Rx Ry Rz (Exudyn's RotXYZ2RotationMatrix)."""
    c0, c1, c2 = np.cos(t[..., 0]), np.cos(t[..., 1]), np.cos(t[..., 2])
    s0, s1, s2 = np.sin(t[..., 0]), np.sin(t[..., 1]), np.sin(t[..., 2])
    return np.stack([
        np.stack([c1 * c2, -c1 * s2, s1], -1),
        np.stack([s0 * s1 * c2 + c0 * s2, -s0 * s1 * s2 + c0 * c2, -s0 * c1], -1),
        np.stack([-c0 * s1 * c2 + s0 * s2, c0 * s1 * s2 + s0 * c2, c0 * c1], -1)], -2)


#: Exudyn node type name -> (R(theta), number of rotation coordinates k)
PARAMETRIZATIONS = {
    "RigidBodyEP": (_ep, 4),
    "RigidBodyRotVecLG": (_rotvec, 3),
    "RigidBodyRotVecDataLG": (_rotvec, 3),
    "RigidBodyRxyz": (_rxyz, 3),
}


def rotation(kind: str, theta) -> np.ndarray:
    """R (3, 3) of node type ``kind`` at rotation coordinates ``theta`` (k,)."""
    fn, k = _lookup(kind)
    return fn(np.asarray(theta, float).reshape(k)).real


def rotation_and_derivative(kind: str, theta) -> tuple[np.ndarray, np.ndarray]:
    """(R (3, 3), dR/dtheta (k, 3, 3)) by one batched complex-step evaluation."""
    fn, k = _lookup(kind)
    th = np.asarray(theta, float).reshape(k)
    h = 1e-30
    batch = th + 1j * h * np.vstack([np.zeros(k), np.eye(k)])          # (k + 1, k)
    R = fn(batch)
    return R[0].real, R[1:].imag / h


def _lookup(kind):
    try:
        return PARAMETRIZATIONS[kind]
    except KeyError:
        raise ValueError(f"rigid-body node type {kind!r} is not supported; use one of "
                         f"{sorted(PARAMETRIZATIONS)} (2D rigid bodies cannot carry a plate clamp)") from None
