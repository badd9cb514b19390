"""Exudyn sensors of a plate body: strain, stress and their quantities against analytic states."""
from exudyn_ancf_tri import (SaintVenantKirchhoff, add_plate, plate)
from tests.conftest import affine_map
from tests.test_mass_and_energy import field
import exudyn as exu
import numpy as np
import pytest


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


# ------------------------------------------------------------ gathered sensors (no whole state)
def _deformed_body(element, law, pinned=()):
    """A plate in an mbs whose Initial configuration is the large deformation of conftest (the
    pinned positions stay), and that configuration's absolute mesh coordinates."""
    from tests.conftest import large_deformation
    from exudyn_ancf_tri import transform_coordinates
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate(element, 0.1, 0.1, 0.01, nm=2)
    body = add_plate(mbs, mesh, law, pinned=pinned)
    return mbs, mesh, body, transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))


def _set_initial(mbs, body, q):
    mbs.Assemble()
    c = np.zeros(mbs.systemData.ODE2Size())
    c[body.ode2_indices()] = (q - body.q_ref)[body.active]
    mbs.systemData.SetODE2Coordinates(c, configuration=exu.ConfigurationType.Initial)
    return body.coordinates(exu.ConfigurationType.Initial)



@pytest.mark.parametrize("element, pinned", [("FNMC", ()), ("FNMC", ([0, 0, 0], [0.1, 0.1, 0])), ("SNQ", ()),
                                             ("RECT", ()), ("FNMC-AS", ())],
                         ids=["FNMC", "FNMC-pinned", "SNQ", "RECT", "FNMC-AS"])
def test_sensors_equal_the_kernels_on_the_whole_state(element, pinned):
    """Every strain / stress / von Mises / resultant / position sensor (read from its elements'
    coordinates alone, stresses by the law's constant C, resultants by one linear map) equals the
    kernels' strain_at / stress_at / position_at on the whole state and the results' von_mises /
    resultants_from_stress, to 1e-12: averaged over elements or in one element, on and off the
    mid-surface, with pinned nodes (their coordinates at the reference), for a plain law and the
    plane-stress corrected one, and for an assumed-strain variant (its own strain_at)."""
    from exudyn_ancf_tri import PlaneStressCorrectedSVK
    from exudyn_ancf_tri.core.materials.voigt import to_voigt
    from exudyn_ancf_tri.results.through_thickness import (point_resultant_points, resultants_from_stress,
                                                           von_mises)
    law = PlaneStressCorrectedSVK(2.1e9, 0.3, 7800) if element != "SNQ" else SaintVenantKirchhoff(2.1e9, 0.27, 7800)
    mbs, mesh, body, q = _deformed_body(element, law, pinned)
    kern = body.kernels
    cases = []
    # a shared node, an element interior, an element of a pinned corner
    for point in ([0.05, 0.05, 0.0], [0.031, 0.017, 0.0], [0.012, 0.005, 0.0]):
        for average, el in ((True, None), (False, None), (True, body.elements_at(point)[-1])):
            for quantity in ("strain", "stress", "von_mises", "resultants"):
                for chi in (0.0, 0.7, -1.0):
                    s = body.add_strain_sensor(point, chi=chi, quantity=quantity, average=average, element=el)
                    cases.append((s, point, chi, quantity, average, el))
    s_pos = [(p, body.add_position_sensor(p, chi=0.4)) for p in ([0.031, 0.017, 0.0], [0.012, 0.005, 0.0])]
    q = _set_initial(mbs, body, q)
    init = exu.ConfigurationType.Initial
    for s, point, chi, quantity, average, el in cases:
        els, pts = body._locate_points(point, 0.0 if quantity == "resultants" else chi, average, el)
        if quantity == "resultants":
            eg, pg, gp, gw = point_resultant_points(els, pts)
            S = kern.stress_at(q, kern.material_points(eg, pg)).reshape(len(els), len(gp), 3, 3)
            ref = resultants_from_stress(S, gp, gw, mesh.thickness[els]).mean(axis=0)
        else:
            mp = kern.material_points(els, pts)
            if quantity == "von_mises":
                ref = von_mises(kern.stress_at(q, mp)).mean()
            else:
                ref = to_voigt((kern.strain_at if quantity == "strain" else kern.stress_at)(q, mp)).mean(axis=0)
        got = mbs.GetSensorValues(s, configuration=init)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max(),
                                   err_msg=f"{quantity} at {point}, chi {chi}, average {average}, element {el}")
    for point, s in s_pos:
        mp = kern.material_points(*body._locate_points(point, 0.4, False))
        np.testing.assert_allclose(mbs.GetSensorValues(s, configuration=init), kern.position_at(q, mp)[0],
                                   rtol=0, atol=1e-14)


def test_plain_sensors_read_no_whole_state_and_the_assumed_ones_do():
    """The plain kernels' sensors read only their elements' coordinates (PlateBody.coordinates, the
    whole state, is not called); an assumed-strain variant's strain output needs the element
    fields its own way, through the whole state."""
    from exudyn_ancf_tri.multibody.sensors import SensorGather
    for element, gathered in (("FNMC", True), ("FNMC-AS", False)):
        mbs = exu.SystemContainer().AddSystem()
        body = add_plate(mbs, plate(element, 0.1, 0.1, 0.01, nm=2), SaintVenantKirchhoff(2.1e9, 0.27, 7800))
        sensors = [body.add_strain_sensor([0.031, 0.017, 0.0], chi=0.5, quantity=k)
                   for k in ("strain", "stress", "von_mises", "resultants")]
        sensors.append(body.add_position_sensor([0.031, 0.017, 0.0], chi=0.5))
        mbs.Assemble()
        calls = []
        whole = body.coordinates
        body.coordinates = lambda *a: calls.append(1) or whole(*a)
        for s in sensors:
            mbs.GetSensorValues(s, configuration=exu.ConfigurationType.Initial)
        assert (len(calls) == 0) == gathered, element
        mp = body.kernels.material_points([0], [[0.2, 0.3, 0.5, 0.0]])
        assert (SensorGather(body, mp).probe is not None) == gathered


def test_point_strains_take_a_strain_dependent_law_through_its_stress():
    """PointStrains applies a law with a constant Voigt tangent as C; any other law (here SVK
    plus a cubic term) through its own stress: both equal stress_at."""
    from dataclasses import dataclass
    from exudyn_ancf_tri import MeshKernels
    from exudyn_ancf_tri.core.materials.voigt import to_voigt
    from exudyn_ancf_tri.kernels.point_output import constant_tangent, point_strains
    from tests.conftest import large_deformation
    from exudyn_ancf_tri import transform_coordinates

    @dataclass(frozen=True)
    class Cubic(SaintVenantKirchhoff):
        def stress(self, strain):
            return super().stress(strain) + 3e10 * strain @ strain @ strain

    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.1))
    for law, constant in ((SaintVenantKirchhoff(2.1e9, 0.27, 7800), True), (Cubic(2.1e9, 0.27, 7800), False)):
        kern = MeshKernels(mesh, law, backend="numpy")
        assert (constant_tangent(law) is not None) == constant
        mp = kern.material_points([0, 1, 1], [[0.2, 0.3, 0.5, 0.4], [0.1, 0.1, 0.8, -1.0], [0.6, 0.2, 0.2, 0.0]])
        probe = point_strains(kern, mp)
        assert (probe.C is not None) == constant
        x = q[probe.dofs]
        ref = to_voigt(kern.stress_at(q, mp))
        np.testing.assert_allclose(probe.stress_voigt(x), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
        np.testing.assert_allclose(probe.strain_voigt(x), to_voigt(kern.strain_at(q, mp)), rtol=0, atol=1e-15)
        # the gather x = base + v[idx] (idx < 0: held at base), compiled where numba is there
        idx = np.arange(probe.dofs.size).reshape(probe.dofs.shape)
        idx[0, 1] = -1
        base = np.where(idx >= 0, 0.0, x)
        v = x.reshape(-1) - base.reshape(-1)
        for backend in ("numpy", "compiled"):
            probe.backend = backend
            np.testing.assert_allclose(probe.voigt(True, base, v, idx), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
            np.testing.assert_allclose(probe.voigt(False, base, v, idx), to_voigt(kern.strain_at(q, mp)),
                                       rtol=0, atol=1e-15)
