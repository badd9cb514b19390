"""Shared fixtures: the element registry, materials and deformation maps."""
import numpy as np
import pytest

from exudyn_ancf_tri import ELEMENTS, SaintVenantKirchhoff, VARIANTS

ALL_ELEMENTS = sorted(ELEMENTS)
TRIANGLES = [n for n in ALL_ELEMENTS if ELEMENTS[n].cell == "triangle"]
#: the assumed-strain variants ("FNMC-AS", ...; issue 12): the element_name invariants run on them too
ALL_VARIANTS = sorted(VARIANTS)

# Sec. 9.1 data
PLATE_91 = dict(length=0.1, width=0.1, thickness=0.01)
STEEL_91 = dict(youngs_modulus=2.1e9, poisson_ratio=0.27, density=7860.0)


@pytest.fixture(params=ALL_ELEMENTS + ALL_VARIANTS)
def element_name(request):
    return request.param


@pytest.fixture
def steel():
    return SaintVenantKirchhoff(**STEEL_91)


def rotation(axis, angle):
    """Rodrigues rotation matrix (3, 3)."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def complex_step_jacobian(phi):
    """Exact Jacobian (N, 3, 3) of a map written with complex-safe numpy functions."""
    def jac(X):
        h = 1e-30
        cols = [np.imag(phi(X + 1j * h * np.eye(3)[j])) / h for j in range(3)]
        return np.stack(cols, axis=-1)
    return jac


def affine_map(F, t):
    """x = F X + t and its Jacobian."""
    F, t = np.asarray(F, float), np.asarray(t, float)
    return (lambda X: X @ F.T + t), (lambda X: np.broadcast_to(F, (len(X), 3, 3)))


def large_deformation(scale=0.1):
    """A smooth, strongly nonlinear map of a plate of size ``scale``: bending
    (about 1 rad over the plate), stretch, twist and a large rotation."""
    kappa, s1, s2, tau = 1.0 / scale, 1.1, 0.95, 3.0 / scale
    R = rotation([1, 2, 3], 0.7)

    def phi(X):
        x, y, z = X[:, 0], X[:, 1], X[:, 2]
        rho = 1 / kappa
        a = s1 * x / rho
        p = np.stack([(rho - 1.05 * z) * np.sin(a), s2 * y + tau * x * y * scale,
                      rho - (rho - 1.05 * z) * np.cos(a) + 0.2 * y**2 / scale], axis=-1)
        return p @ R.T + np.array([0.01, -0.02, 0.03])
    return phi, complex_step_jacobian(phi)
