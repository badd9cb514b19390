"""Exudyn sensors of a plate body: strain, stress and their quantities against analytic states."""
from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, plate)
from tests.conftest import affine_map
from tests.test_mass_and_energy import field
import exudyn as exu
import numpy as np


# ------------------------------------------------------------ strain sensor
def test_strain_and_stress_sensors_give_the_analytic_homogeneous_state():
    """Mutant: strain sensor returns stress (and vice versa). Homogeneous deformation x = F X:
    strain sensor = (F^T F - I) / 2, stress sensor = lambda tr(E) I + 2 mu E (E, nu given),
    both as [xx, yy, zz, yz, xz, xy]."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1, pattern="asymmetric")
    E_mod, nu = 2.1e9, 0.27
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(E_mod, nu, 7860))
    s_strain = body.add_strain_sensor([0.03, 0.02, 0.0])
    s_stress = body.add_strain_sensor([0.03, 0.02, 0.0], quantity="stress")
    mbs.Assemble()
    F = np.array([[1.01, 0.002, 0.0], [0.0, 0.98, 0.003], [0.001, 0.0, 1.005]])
    body.set_initial_coordinates(field(mesh, *affine_map(F, [0.01, 0.0, 0.0])))
    E = 0.5 * (F.T @ F - np.eye(3))
    lam = E_mod * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E_mod / (2 * (1 + nu))
    S = lam * np.trace(E) * np.eye(3) + 2 * mu * E
    voigt = lambda T: np.array([T[0, 0], T[1, 1], T[2, 2], T[1, 2], T[0, 2], T[0, 1]])
    init = exu.ConfigurationType.Initial
    np.testing.assert_allclose(mbs.GetSensorValues(s_strain, configuration=init), voigt(E), rtol=0, atol=1e-13)
    np.testing.assert_allclose(mbs.GetSensorValues(s_stress, configuration=init), voigt(S), rtol=0,
                               atol=1e-12 * np.abs(S).max())


def test_von_mises_sensor_gives_one_value_as_its_docstring_says():
    """Issue 22.5: quantity="von_mises" gives one value (GetSensorValues: a float, the stored data
    one column after the time), as the docstring says, not a list; strain gives 6, resultants 8."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7860))
    s_vm = body.add_strain_sensor([0.03, 0.02, 0.0], chi=1.0, quantity="von_mises")
    s_e = body.add_strain_sensor([0.03, 0.02, 0.0])
    s_r = body.add_strain_sensor([0.03, 0.02, 0.0], quantity="resultants")
    mbs.Assemble()
    init = exu.ConfigurationType.Initial
    assert np.ndim(mbs.GetSensorValues(s_vm, configuration=init)) == 0
    assert len(mbs.GetSensorValues(s_e, configuration=init)) == 6
    assert len(mbs.GetSensorValues(s_r, configuration=init)) == 8
    doc = " ".join(type(body).add_strain_sensor.__doc__.split())
    assert "[von Mises stress]" not in doc
    assert "von Mises stress [Pa] at ``chi``, one value" in doc and "as a float" in doc
