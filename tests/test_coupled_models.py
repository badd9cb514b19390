"""The coupled models (plates joined to rigid bodies and to each other) on quick variants,
each against an expectation that does not come from the model itself.

- models/hinged_panels.py: the hinge lines close to round-off and the undamped system keeps
  its energy; with very stiff panels it is Exudyn's rigid triple pendulum (rigid bodies and
  revolute joints only).
- models/folded_plate.py: the L-section's static sag and its lowest torsion and bending
  frequencies against thin-walled beam theory.
"""
import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
import pytest
from exudyn.utilities import InertiaCuboid

from exudyn_ancf_tri import default_settings, solve_dynamic
from models import folded_plate, hinged_panels

QUICK_PANELS = ["--nm", "1", "--end-time", "0.3"]


# ------------------------------------------------------------------ hinged panels
def test_hinged_panels_close_their_joints_and_keep_their_energy(tmp_path):
    """Undamped (rho_inf = 1), h = 1e-3 s: every joint gap below 1e-9 m (the connectors are
    exact constraints; Newton's relative tolerance 1e-8 leaves ~1e-11 m at Exudyn's own
    revolute joint), and the total energy (kinetic + gravity + strain of the panels and the
    boom) within 2e-5 of the peak kinetic energy: measured 3.4e-6; leaving the boom out of the
    sum gives 0.17, leaving the panels' strain energy out (peak 1.6e-3 J against 17.8 J
    kinetic) 7e-5.
    (Over 0.3 s this check cannot see numerical damping: rho_inf = 0.9 gives 3.4e-6 too; over
    1 s it gives 3e-4.)"""
    out = tmp_path / "panels.json"
    res = hinged_panels.main(QUICK_PANELS + ["--out", str(out), "--plot", str(tmp_path / "panels.png")])
    s = res["meta"]["summary"]
    assert res["meta"]["status"] == "completed" and out.exists() and (tmp_path / "panels.png").exists()
    assert np.degrees(np.asarray(res["boom_angle"])[-1, 0]) > 30      # it swung down (deg)
    assert s["peak_kinetic_J"] > 10.0
    assert max(s["max_gap_hinge_m"], s["max_gap_root_m"], s["max_gap_pivot_m"]) < 1e-9
    assert s["energy_drift_rel"] < 2e-5


def _rigid_triple_pendulum(args):
    """The same array with rigid panels: three ObjectRigidBody on revolute joints about y."""
    L, H, lb, s, h, rho = (args.panel_length, args.panel_width, args.boom_length, args.boom_section,
                           args.thickness, args.density)
    mbs = exu.SystemContainer().AddSystem()
    g = [0.0, 0.0, -9.81]
    ground = mbs.AddObject(ei.ObjectGround())
    bodies = [mbs.CreateRigidBody(inertia=InertiaCuboid(rho, size), referencePosition=centre, gravity=g)
              for size, centre in (([lb, s, s], [lb / 2, H / 2, 0]), ([L, H, h], [lb + L / 2, H / 2, 0]),
                                   ([L, H, h], [lb + 1.5 * L, H / 2, 0]))]
    for a, b, x in ((ground, bodies[0], 0.0), (bodies[0], bodies[1], lb), (bodies[1], bodies[2], lb + L)):
        mbs.CreateRevoluteJoint(itemNumbers=[a, b], position=[x, H / 2, 0], axis=[0, 1, 0], useGlobalFrame=True)
    tip = mbs.AddSensor(ei.SensorBody(bodyNumber=bodies[2], localPosition=[L / 2, H / 2, 0], storeInternal=True,
                                      outputVariableType=exu.OutputVariableType.Position))
    mbs.Assemble()
    solve_dynamic(mbs, default_settings(args.end_time, args.step, spectral_radius=args.spectral_radius))
    return np.asarray(mbs.GetSensorStoredData(tip))[:, 1:]


def test_stiff_hinged_panels_swing_like_the_rigid_triple_pendulum():
    """E x 100: the panels' free corner follows the rigid model within 1e-5 m while it moves
    0.42 m (measured 6e-7; the aluminium panels' own flexibility gives 6e-5). A root clamped
    instead of hinged, or a hinge that does not turn, is metres off. Newton to 1e-7: these
    panels' force round-off (~1e-6 N) stalls Newton at relative 3e-8 of a step's first residual
    (22 N) after t = 0.15 s; Exudyn's exact initial accelerations hid it, their undamped stiff
    modes making every first residual 5e4 N (solve_dynamic's default start: 22 ... 1300 N)."""
    argv = QUICK_PANELS + ["--youngs-modulus", "7e12", "--newton-tolerance", "1e-7"]
    res = hinged_panels.main(argv)
    ref = _rigid_triple_pendulum(hinged_panels.parser().parse_args(argv))
    tip = np.asarray(res["tip"])
    assert tip.shape == ref.shape
    assert np.abs(ref[-1] - ref[0]).max() > 0.3                          # m
    assert np.abs(tip - ref).max() < 1e-5


# ------------------------------------------------------------------ folded plate
def _static_ratio(argv, nm):
    st = folded_plate.static_solution(folded_plate.parser().parse_args(argv + ["--nm", str(nm), "--ny", "1"]))
    assert st["converged"]
    return st


@pytest.mark.parametrize("load", ["gravity", "tip"])
def test_folded_plate_sags_like_the_thin_walled_beam(load):
    """Tip displacement of the fold line (the shear centre) against L^4/(8E) J^-1 q (gravity) or
    L^3/(3E) J^-1 F (tip force): FNMC converges to it from below, about first order in the
    element length (gravity: 0.930 / 0.969 / 0.988 / 0.999 on 5x1 / 10x1 / 20x1 / 40x2), so the
    Richardson value 2 r(10) - r(5) is compared, within 2 % (transverse shear and the clamp's
    local restraint: under 1 %). Direction: within 2 % of the estimate's (unsymmetric bending:
    a vertical load moves the L sideways too). The free end's section stays rigid: the residual
    of its rigid-motion fit under 5 % of the tip displacement (measured 0.7 %: flange A's own
    weight bending it across its width). Under gravity a fold that is hinged, not welded, gives
    118 %: the sag alone cannot tell a weld from a hinge (the flanges' membrane action needs only
    the positions joined), the section's shape can; the tip force, which has no torque about
    the corner, cannot tell them apart at all."""
    if load == "tip":
        pytest.importorskip("exudyn_ancf_tri.multibody.loads")
    argv = ["--load", load]
    coarse, fine = _static_ratio(argv, 5), _static_ratio(argv, 10)
    extrapolated = 2 * fine["ratio_along_hand"] - coarse["ratio_along_hand"]
    assert abs(extrapolated - 1.0) < 0.02, (coarse["ratio_along_hand"], fine["ratio_along_hand"])
    assert fine["off_hand_direction"] < 0.02
    tip = fine["tip_displacement_yz_m"]
    assert tip[0] < 0 and tip[1] < 0                                    # down and towards -y
    assert fine["tip_distortion_m"] < 0.05 * np.linalg.norm(tip)


def test_folded_plate_eigenfrequencies_match_torsion_and_bending_estimates():
    """6 x 1 macro-elements per flange, Exudyn's dense ComputeODE2Eigenvalues with the welds:
    mode 1 is torsion, within 8 % of the Vlasov cantilever estimate (measured +5.5 % here,
    +0.5 % on 10x1, -1.2 % on 20x1, the thin-wall J_t's free-edge error being ~ -1.6 %); the
    first bending mode within 4 % of Euler-Bernoulli with I_min (measured +2.6 %, +1.2 %,
    +0.2 %) and moving along the symmetry axis (y = z) of the equal-legged section."""
    args = folded_plate.parser().parse_args(["--nm", "6", "--ny", "1"])
    e = folded_plate.eigen_analysis(args, n=6)
    assert e["kinds"][0] == "torsion"
    assert abs(e["f_torsion1_ratio"] - 1) < 0.08
    assert abs(e["f_bending1_ratio"] - 1) < 0.04
    assert e["f_bending1_direction_cos"] > 0.99
