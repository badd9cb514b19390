"""The contact validation study (validation/contact.py, issue 25): its quick variant checks one number
per check (a)-(e) against its reference; the committed full results are checked against the goals
they meet; the quick run's shortfalls (the E x 1e3 plate, the default step's energy) are pinned to
their measured size.

Measured: validation/REPORT.md Sec. 18 (the full run) and the comments at the assertions (the quick run)."""
import json
import sys
from pathlib import Path

import numpy as np
import pytest

VALIDATION = Path(__file__).resolve().parents[1] / "validation"
sys.path.insert(0, str(VALIDATION))

import contact as study  # noqa: E402


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    return study.main(["--quick", "--jobs", "1", "--results", str(tmp_path_factory.mktemp("contact"))])


@pytest.fixture(scope="module")
def committed():
    return json.loads((VALIDATION / "results" / "contact" / "summary.json").read_text())


def _drops(s, E, points):
    return next(r for r in s["drop"] if np.isclose(r["E"], E) and r["points"] == points)


def test_a_stiff_plate_bounces_like_the_rigid_body(quick):
    """points="quadrature" (consistent load: the flat plate lands without bending): E x 1e3 and x 1e5
    bounce as the rigid body within 1 % (measured quick: +0.00 % rise, duration within a step); the
    nodes (equal area shares) bend the E x 1e3 plate: its contact lasts 8 % longer (full run)."""
    for E in (1e11, 1e13):
        r = _drops(quick, E, "quadrature")
        assert r["completed"] and r["separated"]
        assert abs(r["rise_error"]) < 1e-2
        assert abs(r["duration"] - r["duration_ref"]) <= 2 * r["step"]   # first to last step: two steps' resolution
        assert abs(r["duration_error"]) < 1e-2
    nodes = _drops(quick, 1e11, "nodes")
    assert nodes["duration_error"] > 0.04 and nodes["rise_error"] > 5e-3


def test_b_incline_slides_with_the_regularized_friction_and_sticks_to_its_creep(quick):
    slide = {r["mu"]: r for r in quick["slide"]}
    r = slide[0.2]
    assert r["completed"] and abs(r["vs_regularized"]) < 5e-3       # measured +0.26 % (quick, 0.06 s), -0.03 % (0.5 s)
    # Coulomb: less by the regularization's deficit 2 mu g cos a v_eps / (a'^2 t) to first order
    a = study.G0 * (np.sin(study.SLOPE) - 0.2 * np.cos(study.SLOPE))
    deficit = 2 * 0.2 * study.G0 * np.cos(study.SLOPE) * 1e-2 / (a ** 2 * r["time"])
    assert 0 < r["vs_coulomb"] < 1.5 * deficit
    stick = slide[0.8]
    assert stick["coulomb"] == 0.0 and 0.8 * stick["creep_bound"] < stick["distance"] <= stick["creep_bound"]


def test_c_weight_carried_at_rest_with_small_penetration(quick):
    (r,) = quick["rest"]
    assert r["completed"] and abs(r["force_vs_weight"]) < 1e-6 and r["lateral"] < 1e-9
    assert 0 < r["penetration_over_h"] < 0.01


def test_d_drape_wraps_the_cylinder(quick):
    d = quick["drape"]
    assert np.isclose(d["theta_elastica_deg"], 43.94, atol=0.01)      # the elastica of SHEET (shooting)
    (r,) = d["rows"]
    assert 0 < r["theta_deg"] < d["theta_elastica_deg"]                # the coarse sheet wraps less
    assert r["tip_vs_elastica"] < 0.07 and r["penetration_over_h"] < 0.01


def test_e_undamped_bounce_energy(quick):
    e = {r["step"]: r for r in quick["energy"]}
    assert len(e[2e-5]["impacts"]) == 1 and abs(e[2e-5]["max_loss"]) < 0.01     # measured 0.19 %
    assert e[1e-4]["impacts"][0]["loss"] < -0.005                                # 20 steps per T_c gain 1.5 % (REPORT)
    (default,) = [r for step, r in e.items() if 4.9e-5 < step < 5.1e-5]            # Contact.recommended_step(): T_c / 40
    assert abs(default["impacts"][0]["loss"]) < 0.01                               # measured 0.37 % (full run)


def test_elastica_reference_balances_the_moment():
    """The shooting solution: tangent to the cylinder at lift-off, where the hanging part's weight has the moment E I / Rm;
    the arc plus the free length is L/2."""
    B, Rm, half = 2e-4, 0.05, 0.2
    theta, x, z = study.elastica_drape(B, Rm, half)
    assert 0 < theta < np.pi / 2
    ell = np.sum(np.hypot(np.diff(x), np.diff(z)))
    assert np.isclose(Rm * theta + ell, half, rtol=1e-3)
    assert np.isclose(np.arctan2(-(z[1] - z[0]), x[1] - x[0]), theta, atol=2e-2)
    ds = np.hypot(np.diff(x), np.diff(z))
    lever = 0.5 * (x[1:] + x[:-1]) - x[0]
    assert np.isclose(np.sum(lever * ds), B / Rm, rtol=1e-3)       # the hanging weight's moment at lift-off = E I / Rm


def test_committed_full_results(committed):
    """The full run's numbers REPORT.md states (validation/results/contact)."""
    assert not committed["quick"]
    for E in (1e11, 1e12, 1e13):                                        # (a): the quadrature points, within 1 %
        r = _drops(committed, E, "quadrature")
        assert abs(r["rise_error"]) < 1e-2 and abs(r["duration_error"]) < 1e-2
    slide = {r["mu"]: r for r in committed["slide"]}
    assert abs(slide[0.2]["vs_coulomb"]) < 0.01 and abs(slide[0.2]["vs_regularized"]) < 2e-3
    assert slide[0.8]["distance"] <= slide[0.8]["creep_bound"]
    assert all(abs(r["force_vs_weight"]) < 1e-6 and r["penetration_over_h"] < 0.01 for r in committed["rest"])
    finest = committed["drape"]["rows"][-1]
    assert abs(finest["theta_deg"] - committed["drape"]["theta_elastica_deg"]) <= finest["resolution_deg"]
    assert finest["tip_vs_elastica"] < 0.01
    e = {r["step"]: r for r in committed["energy"]}
    assert abs(e[2e-5]["max_loss"]) < 0.01
    (default,) = [r for step, r in e.items() if 4.9e-5 < step < 5.1e-5 and step != 5e-5]   # recommended_step
    assert abs(default["max_loss"]) < 0.01                                # every impact of the 0.4 s run
