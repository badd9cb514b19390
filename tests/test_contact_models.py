"""The contact models run as a user starts them, short: models/plate_drop.py (rest on the ground,
a tilted drop landing on its low edge), models/sheet_on_cylinder.py (contact on the cylinder's top,
symmetric, ends hanging) and models/flap_stop.py (no force before the stop, the peak at it)."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from models import flap_stop, plate_drop, sheet_on_cylinder  # noqa: E402


def test_plate_dropped_flat_comes_to_rest_carrying_its_weight():
    """A 1 mm drop of the issue plate: at rest the contact force is the weight within 1e-3,
    the deepest point is under 1 % of h in, and every step converged without step reduction."""
    r = plate_drop.main(["--height", "0.001", "--end-time", "0.3", "--step", "1e-4"])   # resting: no impact step needed
    s, n = r["meta"]["summary"], r["meta"]["newton"]
    assert abs(s["final_force_over_weight"] - 1.0) < 1e-3
    assert s["max_penetration_over_h"] < 0.01 and 0 < s["final_penetration_over_h"] < 0.01
    assert s["final_tangential_force_N"] < 1e-6 * s["weight_N"]
    assert n["steps_reduced"] == 0 and n["attempts"] == n["nominal_steps"]


def test_tilted_plate_lands_on_its_low_edge_first():
    """Tilted 30 deg about x, the edge y = 0 lowest: the first points touching are nodes of that
    edge (bottom face), and only they."""
    r = plate_drop.main(["--angle", "30", "--height", "0.002", "--end-time", "0.03", "--beta", "0"])
    assert r["meta"]["step"] == pytest.approx(5.02e-5)                 # the default: Contact.recommended_step()
    first = r["meta"]["first_contact"]
    assert first, "no contact in the run"
    nodes = np.asarray(first["nodes"])
    assert np.all(nodes >= 0)
    from exudyn_ancf_tri import plate
    mesh = plate("FNMC", 0.4, 0.4, 0.01, nm=2)
    assert np.allclose(mesh.straight[nodes, 1], 0.0)
    assert all("(bottom)" in label for label in first["labels"])
    assert np.allclose(np.asarray(first["points"])[:, 2], np.asarray(first["points"])[0, 2], atol=1e-4)


def test_sheet_touches_the_cylinder_top_symmetrically_and_its_ends_hang():
    """A short damped run (0.3 s, 32 triangles): the contact points sit on the cylinder's top
    (on its surface within the penetration, a few degrees from the top at most), every one with
    its mirror image about the axis carrying the same force; both ends hang well below the top,
    equally."""
    r = sheet_on_cylinder.main(["--nm", "4", "--end-time", "0.3", "--no-static"])
    m, cp = r["meta"], r["contact_points"]
    R, xc = m["radius"], m["length"] / 2
    x, y, z, F = (np.asarray(cp[k]) for k in ("x", "y", "z", "force"))
    assert len(x) >= 1
    gap = np.hypot(x - xc, z) - R
    assert np.all(gap <= 0) and np.all(gap > -0.01 * m["thickness"])
    assert np.all(np.abs(np.asarray(cp["angle_deg"])) < 5.0)
    for k in range(len(x)):            # mirror about the axis (x -> 2 xc - x) and about the middle y = W/2
        mirror = np.flatnonzero(np.isclose(x, 2 * xc - x[k], atol=1e-6) & np.isclose(y, m["width"] - y[k], atol=1e-6))
        assert len(mirror) == 1 and np.isclose(F[mirror[0]], F[k], rtol=1e-6)
    sag = m["summary"]["end_sag_m"]
    assert sag[0] > 0.05 and abs(sag[0] - sag[1]) < 1e-6 * sag[0]


def test_flap_force_is_zero_before_the_stop_and_peaks_at_it():
    """The flap meets the stop at its stop angle: no force before, the peak in the first
    milliseconds of contact, at about that hub angle."""
    r = flap_stop.main(["--nm", "2", "--end-time", "0.095"])
    s = r["meta"]["summary"]
    t, F = np.asarray(r["t"]), np.linalg.norm(np.asarray(r["force"]), axis=1)
    assert "first_contact_t" in s, "the flap never reached the stop"
    assert s["force_before_contact_N"] == 0.0 and np.all(F[t < s["first_contact_t"]] == 0.0)
    assert s["first_contact_t"] <= s["peak_force_t"] < s["first_contact_t"] + 0.005
    assert abs(s["first_contact_hub_angle_deg"] - r["meta"]["stop_angle_deg"]) < 1.0
    assert s["peak_force_N"] > 10 * r["meta"]["flap_mass_kg"] * 9.81
