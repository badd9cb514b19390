"""Results a shell engineer reads (issue 13): through-thickness stress, resultants, one
series for several bodies, mode shapes, pictures, Exudyn's solution file and renderer."""
import re

import numpy as np
import pytest

from exudyn_ancf_tri import (MeshKernels, SaintVenantKirchhoff, clamped_coordinates, nodes_where, plate,
                             shell_fields, solve_linear, transform_coordinates, von_mises)

# steel strip L x b x h, clamped at x = 0, nu = 0 so that plate = beam theory
L, B, H, E_MOD = 1.0, 0.1, 0.01, 2.1e11
I_AREA = B * H**3 / 12


def _strip(element="FNMC", nm=8):
    mesh = plate(element, L, B, H, nm=nm, ny=1)
    kern = MeshKernels(mesh, SaintVenantKirchhoff(E_MOD, 0.0, 7860.0))
    clamp = clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9))
    tip = nodes_where(mesh, lambda p: np.abs(p[:, 0] - L) < 1e-9)
    return mesh, kern, clamp, tip


def _tip_load(mesh, tip, force):
    f = np.zeros(mesh.n_coordinates)
    for axis, value in enumerate(force):
        f[3 * mesh.offsets[tip] + axis] = value / len(tip)
    return f


def _at_x(mesh, fields, x, name):
    """Mean of a nodal field (E, P, k) over the element corners at straight x."""
    nc = mesh.element.n_corners()
    X = mesh.positions(mesh.q0)[mesh.connectivity[:, :nc]][..., 0]
    return fields[name][:, :nc][np.abs(X - x) < 1e-9].mean(axis=0)


def test_bending_stress_on_the_top_surface_and_moment_match_beam_theory():
    mesh, kern, clamp, tip = _strip()
    P = -1.0                                                   # tip pushed down (-z)
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [0, 0, P]))
    f = shell_fields(kern, mesh.q0 + u)
    x = 0.5
    M_beam = -P * (L - x)                                      # hogging: top in tension
    sigma_beam = M_beam * (H / 2) / I_AREA                     # 0.3 MPa
    top, mid, bottom = (_at_x(mesh, f, x, k)[0] for k in ("pk2_stress_top", "pk2_stress", "pk2_stress_bottom"))
    assert top > 0 > bottom                                    # chi = +1 is the top (+z) surface
    assert top == pytest.approx(sigma_beam, rel=0.03)
    assert bottom == pytest.approx(-sigma_beam, rel=0.03)
    assert abs(mid) < 0.03 * sigma_beam                        # mid-surface: ~0 (what the VTU showed before)
    assert _at_x(mesh, f, x, "von_mises_top")[0] == pytest.approx(abs(top), rel=0.02)   # ~uniaxial
    Mxx = _at_x(mesh, f, x, "bending_moment")[0]
    assert Mxx == pytest.approx(M_beam / B, rel=1e-3)          # equilibrium, per unit width
    kappa = (top - bottom) / (E_MOD * H)                       # surface strain difference / h
    assert Mxx == pytest.approx(E_MOD * H**3 / 12 * kappa, rel=0.03)   # M = E I kappa
    Qx = _at_x(mesh, f, x, "transverse_shear_force")[0]
    assert Qx == pytest.approx(P / B, rel=0.2)                 # shear stress is the element's weak output


def test_membrane_force_of_a_stretch():
    mesh, kern, clamp, tip = _strip()
    F = 1000.0
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [F, 0, 0]))
    f = shell_fields(kern, mesh.q0 + u)
    assert _at_x(mesh, f, 0.5, "membrane_force") == pytest.approx([F / B, 0, 0], rel=1e-4, abs=1e-6 * F / B)
    assert np.abs(f["bending_moment"]).max() < 1e-6 * F / B * H


def test_von_mises_of_uniaxial_and_shear_stress():
    S = np.zeros((2, 3, 3))
    S[0, 0, 0] = 5.0
    S[1, 0, 1] = S[1, 1, 0] = 2.0
    assert np.allclose(von_mises(S), [5.0, 2.0 * np.sqrt(3)])


def test_vtu_holds_surface_stress_and_resultants_as_point_and_cell_data(tmp_path):
    import meshio

    from exudyn_ancf_tri import write_vtu
    mesh, kern, clamp, tip = _strip(nm=4)
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [0, 0, -1.0]))
    back = meshio.read(write_vtu(tmp_path / "c.vtu", mesh, mesh.q0 + u, kern))
    sigma_mid = 0.5 * (H / 2) / I_AREA                         # 0.3 MPa at x = L/2 (0.6 MPa at the clamp)
    at_mid = np.abs(mesh.positions(mesh.q0)[:mesh.n_corner_nodes, 0] - 0.5) < 1e-9
    top = back.point_data["pk2_stress_top"][:, 0]
    assert top[at_mid] == pytest.approx(sigma_mid, rel=0.03)
    assert back.point_data["pk2_stress_bottom"][at_mid, 0] == pytest.approx(-sigma_mid, rel=0.03)
    assert top.max() > 0.9 * 2 * sigma_mid
    assert np.abs(back.point_data["pk2_stress"][:, 0]).max() < 0.05 * top.max()
    for name, k in (("membrane_force", 3), ("bending_moment", 3), ("transverse_shear_force", 2),
                    ("von_mises_top", 1), ("pk2_stress_bottom", 6)):
        assert back.point_data[name].reshape(len(back.points), -1).shape[1] == k
        assert back.cell_data[name][0].reshape(mesh.n_elements, -1).shape[1] == k
    Mc = back.cell_data["bending_moment"][0][:, 0]
    xc = mesh.corner_vertices()[..., 0].mean(axis=1)
    assert np.allclose(Mc, (L - xc) / B, rtol=0, atol=0.03 * L / B)   # M(x) = P (L - x) / b at the centroids


def _exudyn_cantilever(element="FNMC", nm=4):
    import exudyn as exu

    from exudyn_ancf_tri import add_plate, default_settings, solve_static
    mesh, kern, clamp, tip = _strip(element, nm)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    body = add_plate(mbs, mesh, kern.material)
    body.fix_coordinates(clamp)
    return exu, mbs, body, mesh, tip, default_settings, solve_static


def test_sensors_give_surface_stress_von_mises_and_resultants():
    import exudyn.itemInterface as ei
    exu, mbs, body, mesh, tip, default_settings, solve_static = _exudyn_cantilever()
    for k in tip:
        mbs.AddLoad(ei.LoadForceVector(markerNumber=mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k])),
                                       loadVector=[0, 0, -1.0 / len(tip)]))
    p = [0.5, 0.05, 0.0]
    s_top = body.add_strain_sensor(p, chi=1.0, quantity="stress")
    s_bot = body.add_strain_sensor(p, chi=-1.0, quantity="stress")
    s_vm = body.add_strain_sensor(p, chi=1.0, quantity="von_mises")
    s_res = body.add_strain_sensor(p, quantity="resultants")
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0))
    top, bot = mbs.GetSensorValues(s_top), mbs.GetSensorValues(s_bot)
    sigma_beam = 0.5 * (H / 2) / I_AREA
    assert top[0] == pytest.approx(sigma_beam, rel=0.03) and bot[0] == pytest.approx(-sigma_beam, rel=0.03)
    assert np.ravel(mbs.GetSensorValues(s_vm))[0] == pytest.approx(abs(top[0]), rel=0.02)
    res = mbs.GetSensorValues(s_res)
    assert len(res) == 8 and res[3] == pytest.approx(0.5 / B, rel=2e-3)
    with pytest.raises(ValueError, match="quantity"):
        body.add_strain_sensor(p, quantity="moment")
    with pytest.raises(ValueError, match="chi"):
        body.add_strain_sensor(p, chi=2.0)


def _two_plates_and_a_link(nm=1, **rigid):
    """Two Sec. 9.1 plates hinged to ground side by side and a free-falling rigid brick."""
    import exudyn as exu
    import exudyn.graphics as graphics
    from exudyn.utilities import InertiaCuboid

    from exudyn_ancf_tri import add_plate
    mbs = exu.SystemContainer().AddSystem()
    steel = SaintVenantKirchhoff(2.1e9, 0.0, 7860.0)
    bodies = []
    for k in range(2):
        mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=nm, origin=(0.0, 0.2 * k, 0.0))
        body = add_plate(mbs, mesh, steel, gravity=[0, 0, -9.81])
        body.add_revolute_support([0, 0.2 * k, 0], [0, 0.2 * k + 0.1, 0])
        bodies.append(body)
    link = mbs.CreateRigidBody(inertia=InertiaCuboid(density=7860.0, sideLengths=[0.1, 0.05, 0.01]),
                               referencePosition=[-0.2, 0.0, 0.0], gravity=[0, 0, -9.81],
                               graphicsDataList=[graphics.Brick(size=[0.1, 0.05, 0.01])], **rigid)
    return mbs, bodies, link


def test_one_series_for_all_bodies_of_a_model(tmp_path):
    import meshio

    from exudyn_ancf_tri import add_vtu_output, default_settings, solve_dynamic
    mbs, bodies, link = _two_plates_and_a_link()
    sensor = add_vtu_output(mbs, tmp_path, "model")
    mbs.Assemble()
    T = 0.01
    assert solve_dynamic(mbs, default_settings(T, 2e-3))
    pvd = (tmp_path / "model.pvd").read_text()
    assert len(list(tmp_path.glob("*.pvd"))) == 1                      # one series, not one per body
    n_frames = int(mbs.GetSensorValues(sensor))
    assert n_frames == 6                                               # t = 0 and 5 steps
    for part, label in enumerate(("plate0", "plate1", f"rigid{int(link)}")):
        assert pvd.count(f'part="{part}"') == n_frames and pvd.count(f'name="{label}"') == n_frames
    last = {lab: meshio.read(tmp_path / f"model_{lab}_{n_frames - 1:04d}.vtu") for lab in ("plate0", "plate1")}
    for body, lab in zip(bodies, ("plate0", "plate1")):
        x = body.mesh.positions(body.coordinates())[:body.mesh.n_corner_nodes]
        assert np.allclose(last[lab].points, x, atol=1e-12)
        assert "pk2_stress_top" in last[lab].point_data
    brick0 = meshio.read(tmp_path / f"model_rigid{int(link)}_0000.vtu")
    brick = meshio.read(tmp_path / f"model_rigid{int(link)}_{n_frames - 1:04d}.vtu")
    assert len(brick.cells_dict["triangle"]) == 12                     # the brick's graphics
    drop = brick0.points[:, 2] - brick.points[:, 2]
    assert np.allclose(drop, 0.5 * 9.81 * T**2, rtol=1e-3)            # free fall, rigidly moved
    assert np.allclose(brick.points[:, :2], brick0.points[:, :2], atol=1e-12)


def test_modes_of_a_cantilever_match_euler_bernoulli_and_the_dense_route(tmp_path):
    import meshio
    import scipy.linalg as sl

    from exudyn_ancf_tri import plate_modes
    exu, mbs, body, mesh, tip, *_ = _exudyn_cantilever(nm=8)
    mbs.Assemble()
    modes = plate_modes(mbs, 4)
    EI, rhoA = E_MOD * I_AREA, 7860.0 * B * H
    f_eb = [beta**2 / (2 * np.pi) * np.sqrt(EI / (rhoA * L**4)) for beta in (1.87510407, 4.69409113)]
    bending = [f for f, d in zip(modes.frequencies, modes.displacements[0]) if np.abs(d[..., 2]).max() > 0.9]
    assert bending[:2] == pytest.approx(f_eb, rel=0.01)                 # 8.35 Hz, 52.3 Hz
    clamp = clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9))
    free = np.setdiff1d(np.arange(mesh.n_coordinates), clamp)
    K = body.kernels.tangent_stiffness(mesh.q0).toarray()[np.ix_(free, free)]
    M = body.mass_matrix.toarray()[np.ix_(free, free)]
    w2 = sl.eigh(K, M, eigvals_only=True, subset_by_index=[0, 3])
    assert modes.frequencies == pytest.approx(np.sqrt(w2) / (2 * np.pi), rel=1e-6)
    d1 = modes.displacements[0][0]                                      # first mode: tip up, unit max
    x = mesh.positions(mesh.q0)[:mesh.n_corner_nodes, 0]
    assert np.abs(d1).max() == pytest.approx(1.0) and d1[np.argmax(x), 2] == pytest.approx(1.0, abs=1e-3)
    assert np.allclose(d1[x < 1e-9], 0.0)                               # clamped edge at rest
    files = modes.write_vtu(tmp_path)
    back = meshio.read(files[0])
    assert len(files) == 4 and np.allclose(back.point_data["displacement"], d1)
    assert np.allclose(back.cell_data["frequency_hz"][0], modes.frequencies[0])
    pvd = modes.write_series(tmp_path, 1, amplitude=0.05, frames=8)
    quarter = meshio.read(tmp_path / "mode01_plate0_0002.vtu")          # sin = 1 at frame 2 of 8
    assert pvd.read_text().count("<DataSet") == 8
    assert np.allclose(quarter.point_data["displacement"], 0.05 * modes.displacements[0][1], atol=1e-12)


def test_modes_translate_spherical_joints_to_ground_and_refuse_other_constraints():
    import exudyn as exu
    import exudyn.graphics  # noqa: F401

    from exudyn_ancf_tri import add_plate, plate_modes
    from exudyn_ancf_tri.multibody.modes import fixed_ode2_coordinates
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=1)
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7860.0))
    body.add_revolute_support([0, 0, 0], [0, 0.1, 0])
    mbs.Assemble()
    fixed = fixed_ode2_coordinates(mbs)
    expect = [body.ode2_indices()[3 * mesh.offsets[mesh.node_at(p)] + i] for p in ([0, 0, 0], [0, 0.1, 0])
              for i in range(3)]
    assert sorted(fixed.tolist()) == sorted(expect)
    modes = plate_modes(mbs, 2)
    assert modes.frequencies[0] < 1e-3 * modes.frequencies[1]          # the free swing about the hinge
    mbs2, bodies, link = _two_plates_and_a_link()
    mbs2.Assemble()
    with pytest.raises(ValueError, match=r"body object \d+ \(RigidBody\).*Euler.*RotationRotationVector"):
        plate_modes(mbs2, 2)
    mbs3, bodies, link = _two_plates_and_a_link(nodeType=exu.NodeType.RotationRotationVector)
    bodies[0].add_spherical_joint([0.1, 0, 0], body=link)
    mbs3.Assemble()
    with pytest.raises(ValueError, match=r"constraint object \d+ \(JointSpherical"):
        plate_modes(mbs3, 2)


def test_default_settings_write_a_solution_file_that_replays_the_plates(tmp_path):
    import exudyn as exu
    from exudyn.utilities import LoadSolutionFile, SetSolutionState

    from exudyn_ancf_tri import default_settings, solve_dynamic
    mbs, bodies, link = _two_plates_and_a_link()
    mbs.Assemble()
    assert not default_settings(0.01, 1e-3, solution_file=False).solution.file.write
    settings = default_settings(0.02, 1e-3, solution_file=str(tmp_path / "run.sol"))
    assert settings.solution.file.write and settings.solution.file.writePeriod == pytest.approx(1e-3)
    assert default_settings(1.0, 1e-3).solution.file.writePeriod == pytest.approx(0.01)   # ~100 frames
    assert solve_dynamic(mbs, settings)
    sol = LoadSolutionFile(str(tmp_path / "run.sol"), verbose=False)
    assert sol["nRows"] == 21 and sol["data"][-1, 0] == pytest.approx(0.02)
    vis = exu.ConfigurationType.Visualization
    SetSolutionState(mbs, sol, sol["nRows"] - 1, vis)                # what SolutionViewer does per frame
    for body in bodies:
        q = body.coordinates()
        assert np.allclose(body.coordinates(vis), q, rtol=0, atol=1e-12)
        assert np.abs(q - body.mesh.q0).max() > 1e-6                    # it moved
        k = body.mesh.n_corner_nodes - 1                                # a drawn corner node
        drawn = mbs.GetNodeOutput(body.point_nodes[k], exu.OutputVariableType.Position, configuration=vis)
        assert np.allclose(drawn, body.mesh.positions(q)[k], atol=1e-12)


def test_pictures_stretch_a_flat_z_axis_and_draw_several_bodies(tmp_path):
    from PIL import Image

    from exudyn_ancf_tri import mesh_part, render_png
    from exudyn_ancf_tri.results.pictures import z_stretch
    mesh, kern, clamp, tip = _strip(nm=4)
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [0, 0, -1.0]))       # tip deflection 0.19 mm
    pts = mesh.positions(mesh.q0 + u)
    f = z_stretch(pts)
    assert f in (1000.0, 2000.0, 5000.0) and f * np.ptp(pts[:, 2]) >= 0.2 * L   # deflection visible
    assert z_stretch(pts, 1) == 1.0 and z_stretch(np.array([[0, 0, 0], [1, 1, 1.0]])) == 1.0
    other = plate("TN1", 0.5, 0.1, 0.01, nm=2, origin=(0.0, 0.3, 0.0))
    png = render_png(tmp_path / "two.png", mesh, mesh.q0 + u, kern, "pk2_stress_top", 0, scale=10.0,
                     others=[mesh_part(other, other.q0)])
    with Image.open(png) as im:
        assert im.format == "PNG" and im.size[0] > 400
    with pytest.raises(ValueError, match="field must be one of"):
        render_png(tmp_path / "x.png", mesh, mesh.q0, kern, "sigma")


def test_animation_of_a_stored_run_from_exudyns_solution_file(tmp_path):
    from PIL import Image

    from exudyn_ancf_tri import animate, default_settings, solution_frames, solve_dynamic
    mbs, bodies, link = _two_plates_and_a_link()
    mbs.Assemble()
    assert solve_dynamic(mbs, default_settings(0.02, 2e-3, solution_file=str(tmp_path / "run.sol")))
    times, frames = solution_frames(mbs, every=2)                      # the file of the last solve
    assert len(frames) == 6 and times[-1] == pytest.approx(0.02)
    assert [len(f) for f in frames] == [3] * 6                          # two plates and the brick
    drop = frames[0][2]["points"][:, 2] - frames[-1][2]["points"][:, 2]
    assert np.allclose(drop, 0.5 * 9.81 * 0.02**2, rtol=1e-3)          # the brick as stored, frame by frame
    gif = animate(tmp_path / "run.gif", frames, times, title="two plates and a brick", dpi=40)
    with Image.open(gif) as im:
        assert im.n_frames == 6
    with pytest.raises(ValueError, match="gif or .mp4"):
        animate(tmp_path / "run.avi", frames)


def _bent_plate_script(folder):
    """A clamped plate sagging under gravity, drawn by Exudyn's renderer three times: the
    reference and the solution replayed from Exudyn's solution file (as SolutionViewer does) from
    the side (elevation 0), the solution from above."""
    return f"""
import numpy as np, exudyn as exu
from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, default_settings, plate, solve_static
from exudyn_ancf_tri.multibody.model_output import save_exudyn_image
from exudyn_ancf_tri import clamped_coordinates, nodes_where
SC = exu.SystemContainer(); mbs = SC.AddSystem()
mesh = plate("FNMC", 1.0, 0.4, 0.01, nm=3, ny=1)
body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7860.0), gravity=[0, 0, -9.81])
body.fix_coordinates(clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9)))
body.show_field("pk2_stress_top", 0)
mbs.Assemble()
assert solve_static(mbs, default_settings(1.0, 1.0, solution_file="{folder}/static.sol"))
save_exudyn_image(SC, "{folder}/side0.png", mbs, state=exu.ConfigurationType.Initial, view=(0.0, 0.0))
from exudyn.utilities import LoadSolutionFile, SetSolutionState
sol = LoadSolutionFile("{folder}/static.sol", verbose=False)
SetSolutionState(mbs, sol, sol["nRows"] - 1, exu.ConfigurationType.Visualization)
save_exudyn_image(SC, "{folder}/side.png", mbs, state=None, view=(0.0, 0.0))   # the replayed frame
save_exudyn_image(SC, "{folder}/iso.png", mbs)
"""


def test_show_field_draws_the_visualization_state_in_colour():
    import exudyn as exu
    from exudyn.utilities import LoadSolutionFile  # noqa: F401

    from exudyn_ancf_tri import default_settings, solve_static
    exu_, mbs, body, mesh, tip, *_ = _exudyn_cantilever(nm=2)
    body.show_field("von_mises_top")
    with pytest.raises(ValueError, match="field must be one of"):
        body.show_field("mises")
    with pytest.raises(ValueError, match="component"):
        body.show_field("bending_moment", 3)
    import exudyn.itemInterface as ei
    for k in tip:
        mbs.AddLoad(ei.LoadForceVector(markerNumber=mbs.AddMarker(ei.MarkerNodePosition(nodeNumber=body.point_nodes[k])),
                                       loadVector=[0, 0, -10.0]))
    mbs.Assemble()
    assert solve_static(mbs, default_settings(1.0, 1.0, solution_file=False))
    sd, vis = mbs.systemData, exu.ConfigurationType.Visualization
    sd.SetSystemState(sd.GetSystemState(exu.ConfigurationType.Current), configuration=vis)
    assert mbs.GetObjectParameter(body.object_number, "VgraphicsDataUserFunction")   # set in Exudyn
    tri, label = body.field_drawing(mbs, body.object_number)
    assert np.allclose(tri["points"], mesh.positions(body.coordinates())[:mesh.n_corner_nodes])
    assert len(tri["triangles"]) == mesh.n_elements and np.ptp(tri["colors"][:, :3]) > 0.5   # a colour range
    assert "von_mises_top" in label["text"]
    assert len(mbs.GetObjectParameter(body.object_number, "VtriangleMesh")) == 0


@pytest.mark.skipif(__import__("shutil").which("xvfb-run") is None, reason="needs Xvfb (Debian package xvfb)")
def test_exudyn_renderer_screenshot_of_a_bent_plate_under_xvfb(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    from PIL import Image
    root = Path(__file__).resolve().parents[1]
    subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable, "-c",
                    _bent_plate_script(tmp_path)], cwd=root, check=True, timeout=120, capture_output=True)

    def image(name):
        return np.asarray(Image.open(tmp_path / name).convert("RGB")).astype(int)

    def sag_rows(rgb):                        # dark (edge-on plate) pixels right of the labels
        region = rgb[130:560, 450:]
        return np.ptp(np.argwhere(region.sum(axis=2) < 3 * 150)[:, 0])
    assert sag_rows(image("side.png")) > 100 > 5 > sag_rows(image("side0.png"))   # deformed drawn, reference flat
    iso = image("iso.png")
    purple = np.abs(iso - [68, 1, 84]).sum(axis=2) < 90          # viridis ends: low stress (tip) ...
    yellow = np.abs(iso - [253, 231, 37]).sum(axis=2) < 90       # ... and high stress (clamp)
    assert purple.sum() > 500 and yellow.sum() > 500


def test_surface_results_of_an_assumed_strain_variant_use_its_assumed_strain():
    from exudyn_ancf_tri import AssumedStrainKernels, PlaneStressCorrectedSVK
    from exudyn_ancf_tri.core.materials.voigt import to_voigt
    mesh = plate("FNMC-AS", L, B, H, nm=2, ny=1)
    kern = AssumedStrainKernels(mesh, PlaneStressCorrectedSVK(E_MOD, 0.3, 7860.0))
    clamp = clamped_coordinates(mesh, nodes_where(mesh, lambda p: np.abs(p[:, 0]) < 1e-9))
    tip = nodes_where(mesh, lambda p: np.abs(p[:, 0] - L) < 1e-9)
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [0, 0, -1.0]))
    f = shell_fields(kern, mesh.q0 + u)
    for chi, name in ((1.0, "green_lagrange_strain_top"), (0.0, "green_lagrange_strain")):
        assert np.allclose(f[name], to_voigt(kern.nodal_strain(mesh.q0 + u, chi)), rtol=1e-10, atol=1e-16)
    M = _at_x(mesh, f, 0.5, "bending_moment")[0]
    assert M == pytest.approx(0.5 / B, rel=0.05)                      # equilibrium, per unit width


# ------------------------------------------------------- seam nodal fields
@pytest.mark.parametrize("name", ["SNQ", "FNMC"])
def test_seam_nodal_fields_average_over_both_sides(name, steel):
    """Mutant: seam nodal fields from one side. At every corner node, nodal_fields equals the
    mean of the element-wise nodal strain (stress) over every element corner at that material
    point: the node and its tied copy on the other side of the seam (SNQ: sides differ)."""
    from exudyn_ancf_tri import tube
    from exudyn_ancf_tri.results.vtu import nodal_fields
    from exudyn_ancf_tri.core.materials.voigt import to_voigt
    from tests.conftest import large_deformation
    mesh = tube(name, 0.05, 0.2, 0.005, 4, 1)
    kern = MeshKernels(mesh, steel)
    q = transform_coordinates(mesh, mesh.q0, *large_deformation(0.2))
    out = nodal_fields(kern, q)
    nc = mesh.element.n_corners()
    E = to_voigt(kern.nodal_strain(q)[:, :nc])                   # (E, corners, 6)
    corner_ties = mesh.ties[np.all(mesh.ties < mesh.n_corner_nodes, axis=1)]
    assert len(corner_ties) == 3
    partner = {int(a): int(b) for a, b in corner_ties} | {int(b): int(a) for a, b in corner_ties}
    conn = mesh.connectivity[:, :nc]
    seam_differs = 0.0
    for node in range(mesh.n_corner_nodes):
        group = [node] + ([partner[node]] if node in partner else [])
        mask = np.isin(conn, group)
        expect = E[mask].mean(axis=0)
        np.testing.assert_allclose(out["green_lagrange_strain"][node], expect, rtol=0,
                                   atol=1e-12 * np.abs(E).max(), err_msg=f"node {node}")
        np.testing.assert_allclose(out["pk2_stress"][node], to_voigt(steel.stress(
            kern.nodal_strain(q)[:, :nc][mask])).mean(axis=0), rtol=1e-12, atol=1e-6)
        if node in partner:
            one = E[np.isin(conn, [node])].mean(axis=0)
            seam_differs = max(seam_differs, np.abs(one - expect).max())
    if name == "SNQ":                                             # the test can see a one-sided mean
        assert seam_differs > 1e-6 * np.abs(E).max()


def test_a_static_start_then_a_dynamic_run_give_a_series_on_simulated_time(tmp_path):
    """Issue 22.1: add_vtu_output (model and body), start_from_static, solve_dynamic: name.pvd
    holds the dynamic run from its t = 0, whose first frame is the static sag, on simulated time;
    the static frames (load factor 0 and 1) stay readable in name_run0.pvd; no file is overwritten."""
    import meshio

    from exudyn_ancf_tri import add_plate, add_vtu_output, default_settings, solve_dynamic, start_from_static
    import exudyn as exu
    mesh, kern, clamp, tip = _strip(nm=2)
    mbs = exu.SystemContainer().AddSystem()
    body = add_plate(mbs, mesh, kern.material, gravity=[0, 0, -9.81])
    body.fix_coordinates(clamp)
    model = add_vtu_output(mbs, tmp_path, "model")
    single = body.add_vtu_output(tmp_path, "plate")
    mbs.Assemble()
    start_from_static(mbs, default_settings(1.0, 1.0, solution_file=False))
    sag = mesh.positions(body.coordinates())[:mesh.n_corner_nodes]
    assert sag[:, 2].min() < -1e-5                                     # it sagged
    assert solve_dynamic(mbs, default_settings(0.01, 2e-3, solution_file=False), progress=False)
    times = lambda text: [float(t) for t in re.findall(r'timestep="([^"]+)"', text)]   # noqa: E731
    for name, sensor in (("model", model), ("plate", single)):
        pvd = (tmp_path / f"{name}.pvd").read_text()
        assert times(pvd) == pytest.approx([0.0, 0.002, 0.004, 0.006, 0.008, 0.01])
        assert int(mbs.GetSensorValues(sensor)) == 6                   # frames in the PVD
        assert times((tmp_path / f"{name}_run0.pvd").read_text()) == [0.0, 1.0]   # the static solve
        first = re.findall(r'file="([^"]+)"', pvd)[0]
        assert first.endswith("_0002.vtu")                             # numbered after the static frames
        np.testing.assert_allclose(meshio.read(tmp_path / first).points, sag, atol=1e-12)   # t = 0: the sag
    assert len(list(tmp_path.glob("model_plate0_*.vtu"))) == 8         # 2 static + 6 dynamic frames


def test_picture_ticks_are_true_and_the_colour_bar_neither_exaggerates_nor_overlaps():
    """Issue 22.11: a cantilever drawn with displacements 20x: the z tick labels are true
    coordinates (the tip's -0.19 mm deflection, not its 20x drawing); a field varying by 0.15 %
    is coloured within 2 % of the colour map (range at least MIN_RELATIVE_SPAN of its size, said
    in the label); the colour bar overlaps none of the axes' labels, from any of three views (the
    bar at a fixed place did, seen from above)."""
    from exudyn_ancf_tri import mesh_part
    from exudyn_ancf_tri.results.pictures import MIN_RELATIVE_SPAN, colour_range, picture
    mesh, kern, clamp, tip = _strip(nm=4)
    u = solve_linear(kern, clamp, _tip_load(mesh, tip, [0, 0, -1.0]))
    part = mesh_part(mesh, mesh.q0 + u, kern, "von_mises_top")
    z_tip = mesh.positions(mesh.q0 + u)[:, 2].min()                      # about -1.9e-4 m
    rng = np.random.default_rng(1)
    part["values"] = 3e6 * (1 + 0.0015 * rng.random(len(part["values"])))   # a 0.15 % checkerboard
    plt, fig = picture(part, scale=20.0)
    ax, cax = fig.axes
    fig.canvas.draw()
    ticks = [float(t.get_text().replace("\u2212", "-")) for t in ax.get_zticklabels() if t.get_text()]
    assert len(ticks) >= 2 and min(ticks) <= 0.5 * z_tip and min(ticks) > 3 * z_tip   # true metres
    lo, hi = ax.collections[0].norm.vmin, ax.collections[0].norm.vmax
    assert hi - lo >= MIN_RELATIVE_SPAN * 3e6 * 0.999                   # the 0.15 % stays 1.5 % of the map
    assert re.search(r"varies by 0\.1\d %\)\ncolours span", cax.get_xlabel())
    square = plate("FNMC", 1.0, 1.0, 0.01, nm=2)
    for view in ((25, -60), (40, -30), (60, -60)):           # the fixed bar overlapped the last two
        if view != (25, -60):
            plt.close(fig)
            plt, fig = picture(mesh_part(square, square.q0 + 0.01 * (square.q0 - square.q0.mean())), view=view)
            ax, cax = fig.axes
        renderer = fig.canvas.get_renderer()
        bar = cax.get_tightbbox(renderer)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            assert not bar.overlaps(axis.get_tightbbox(renderer)), (view, axis)
    plt.close(fig)
    assert colour_range([1.0, 3.0])[:2] == (1.0, 3.0)                   # a real variation: min .. max
    assert colour_range([0.0, 0.0])[:2] == (-0.5, 0.5)
