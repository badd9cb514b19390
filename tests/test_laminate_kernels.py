"""Laminates in the kernels: ply-wise thickness points, each point's rotated ply tangent, ply
densities; against PlaneStressCorrectedSVK (one isotropic ply) and classical lamination theory."""
import numpy as np
import pytest

from exudyn_ancf_tri import MeshKernels, PlaneStressCorrectedSVK, plate
from exudyn_ancf_tri.core.materials import Laminate, OrthotropicElastic, Ply
from exudyn_ancf_tri.kernels.plate_stiffness import integrated_stiffness, recovered_stiffness

E, NU, RHO, T = 2.1e11, 0.3, 7850.0, 0.01
PLAIN = ["FNMC", "TN1", "TN2", "TNL", "SNQ", "RECT"]
CF = OrthotropicElastic(181e9, 10.3e9, 7.17e9, 0.28, 7.17e9, 4.0e9, 1600.0)


def small_mesh(name, t=T):
    return plate(name, 0.1, 0.1, t, nm=2) if name == "RECT" else plate(name, 0.1, 0.1, t, nm=1, pattern="asymmetric")


def isotropic_ply(t=T):
    G = E / (2 * (1 + NU))
    return Ply(t, 0.0, OrthotropicElastic(E, E, G, NU, G, G, RHO, E3=E))


@pytest.mark.parametrize("backend", ["numpy", "compiled"])
@pytest.mark.parametrize("name", PLAIN)
def test_one_isotropic_ply_is_plane_stress_corrected_svk(name, backend):
    mesh = small_mesh(name)
    ref = MeshKernels(mesh, PlaneStressCorrectedSVK(E, NU, RHO), backend=backend)
    lam = MeshKernels(mesh, Laminate([isotropic_ply()]), backend=backend)
    assert lam._use_compiled() == (backend == "compiled")
    u = np.random.default_rng(1).standard_normal(mesh.n_coordinates) * 1e-3      # finite strains
    f0, K0 = ref.force_and_tangent(u=u)
    f1, K1 = lam.force_and_tangent(u=u)
    assert np.abs(f1 - f0).max() <= 1e-13 * np.abs(f0).max()
    assert abs(K1 - K0).max() <= 1e-13 * abs(K0).max()
    assert lam.strain_energy(u=u) == pytest.approx(ref.strain_energy(u=u), rel=1e-13)
    assert abs(lam.mass_matrix() - ref.mass_matrix()).max() <= 1e-15 * abs(ref.mass_matrix()).max()


@pytest.mark.parametrize("name", ["FNMC", "SNQ", "RECT"])
def test_recovered_abd_equals_lamination_theory(name):
    """The elements that hold a constant curvature exactly: A, B, D, As of the kernels = CLT."""
    for angles in [(0, 90, 90, 0), (0, 90), (45, -45, -45, 45), (30, -30)]:
        lam = Laminate([Ply(1e-3 / len(angles), a, CF) for a in angles])
        got, ref = recovered_stiffness(MeshKernels(small_mesh(name, 1e-3), lam)), lam.abd()
        for k in ("A", "D", "As"):
            np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-11 * np.abs(ref[k]).max(), err_msg=k)
        np.testing.assert_allclose(got["B"], ref["B"], rtol=0, atol=1e-13 * np.abs(ref["A"]).max() * 1e-3)
    assert np.abs(ref["B"]).max() > 1e-3 * np.abs(ref["A"]).max() * 1e-3       # [+30/-30]: B16 != 0


def test_points_carry_the_laminate_on_every_element():
    lam = Laminate([Ply(0.5e-3, a, CF) for a in (30, -30)])
    ref = lam.abd()
    for name in PLAIN:
        got = integrated_stiffness(MeshKernels(small_mesh(name, 1e-3), lam))
        for k in ("A", "B", "D", "As"):
            np.testing.assert_allclose(got[k], ref[k], rtol=0, atol=1e-13 * np.abs(ref[k]).max(), err_msg=(name, k))


def test_thickness_points_lie_inside_the_plies():
    lam = Laminate([Ply(1e-3, 0, CF), Ply(3e-3, 90, CF)])
    kern = MeshKernels(small_mesh("FNMC", 4e-3), lam)
    chi = kern.rule.points[:, -1]
    assert kern.rule.npoints == 12 * 4                                # 12 in-plane x 2 per ply
    assert np.sum(chi < -0.5) == 24 and np.all((chi > -1) & (chi < 1))    # interface at chi = -0.5
    assert kern.rule.weights.sum() == pytest.approx(1.0)


def test_mass_from_the_ply_densities():
    heavy = OrthotropicElastic(181e9, 10.3e9, 7.17e9, 0.28, 7.17e9, 4.0e9, 8000.0)
    lam = Laminate([Ply(1e-3, 0, CF), Ply(2e-3, 90, heavy)])
    kern = MeshKernels(small_mesh("FNMC", 3e-3), lam)
    expected = 0.1 * 0.1 * (1e-3 * 1600 + 2e-3 * 8000)
    assert kern.mass_properties()["mass"] == pytest.approx(expected, rel=1e-12)
    g = kern.body_force([0, 0, -9.81])
    assert g.reshape(-1, 3)[kern.mesh.offsets[:-1], 2].sum() == pytest.approx(-9.81 * expected, rel=1e-12)
    # the heavy top ply lifts the centre of mass above the mid-surface: sum rho_k t_k z_k / sum rho_k t_k
    z_com = (1600 * 1e-3 * -1e-3 + 8000 * 2e-3 * 0.5e-3) / (1600 * 1e-3 + 8000 * 2e-3)
    assert kern.mass_properties()["centre_of_mass"][2] == pytest.approx(z_com, rel=1e-10)


def test_direction_turns_every_ply():
    """A material direction along y is the stack turned by 90 degrees."""
    mesh = small_mesh("FNMC", 1e-3)
    turned = MeshKernels(mesh, Laminate([Ply(0.5e-3, a, CF) for a in (30, -30)], direction=(0, 1, 0)))
    by_angle = MeshKernels(mesh, Laminate([Ply(0.5e-3, a + 90, CF) for a in (30, -30)]))
    u = np.random.default_rng(2).standard_normal(mesh.n_coordinates) * 1e-4
    np.testing.assert_allclose(turned.elastic_force(u=u), by_angle.elastic_force(u=u), rtol=0,
                               atol=1e-12 * np.abs(by_angle.elastic_force(u=u)).max())
    with pytest.raises(ValueError, match="parallel to the shell normal"):
        MeshKernels(mesh, Laminate([Ply(1e-3, 0, CF)], direction=(0, 0, 1)))


def test_laminate_takes_no_shear_rule():
    from exudyn_ancf_tri.core.quadrature import triangle_prism_rule
    with pytest.raises(ValueError, match="shear_rule"):
        MeshKernels(small_mesh("TNL"), Laminate([isotropic_ply()]), shear_rule=triangle_prism_rule(1, 2))


def test_assumed_strain_variants_take_laminates():
    """A laminate on a variant (tests/test_assumed_materials.py checks it): its ply points in the rule,
    the map built on the element's own two layers."""
    kern = MeshKernels(plate("FNMC-AS", 0.1, 0.1, 1e-3), Laminate([Ply(5e-4, 0, CF), Ply(5e-4, 90, CF)]))
    assert kern.map_rule is not kern.rule and len(kern.rule.points) == 2 * len(kern.map_rule.points)
