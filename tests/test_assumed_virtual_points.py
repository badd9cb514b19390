"""The assumed-strain maps' virtual points (kernels/assumed_virtual_points.py): the compiled passes run
on r < Q points where the maps allow, with the rule's energy, stress and tangent (the compiled = numpy
tests of tests/test_assumed_strain.py then run on them: the plans below show they do)."""
import numpy as np
import pytest

from exudyn_ancf_tri import AssumedStrainKernels, SaintVenantKirchhoff, cylindrical_panel, plate
from exudyn_ancf_tri.kernels.assumed_virtual_points import virtual_points

MAT = SaintVenantKirchhoff(2.1e9, 0.27, 7860)


def _plan(mesh, remedy):
    pytest.importorskip("numba")
    from exudyn_ancf_tri.kernels.compiled_assumed import plan
    return plan(AssumedStrainKernels(mesh, MAT, remedy=remedy))


@pytest.mark.parametrize("remedy", ["ansz-ams1", "ansz-ams1-st", "ansz-ams1-st5"])
@pytest.mark.parametrize("curved", [False, True])
def test_the_compiled_passes_run_on_fewer_points_where_the_maps_allow(remedy, curved):
    """FNMC-AS's maps (and the stabilized ones) have rank 15 of 24: the plan's passes use 15 points;
    the Regge membrane's cross terms keep the rule's 24."""
    mesh = plate("FNMC", 0.1, 0.1, 0.01, nm=2, reference=cylindrical_panel(0.2) if curved else None)
    p = _plan(mesh, remedy)
    assert (p.nQ, p.nP) == (24, 15)
    assert p.Mq.shape[2] == p.dVq.shape[1] == p.work[4].shape[2] == 15
    q = _plan(mesh, "ansz-rm-s1")
    assert q.nP == q.nQ == 24 and q.Mq is q.Mp and q.dVq is q.dV


def test_virtual_points_keep_energy_and_stress_of_the_rule():
    """On the plan's own maps: E* = A_v E_v at the rule (weights dV) and z = R_v E_v at the virtual points
    (weight c_e) give the same energy 1/2 sum dV E*.C E* and the same stress back at the points k,
    for random strains at the points k; weights that are not multiples of the group's refuse."""
    p = _plan(plate("FNMC", 0.1, 0.1, 0.01, nm=2), "ansz-ams1")
    Rp, dVv = virtual_points(p.Mp, p.X, p.dV, p.mi, True)
    C = p.Ct[0]
    rng = np.random.default_rng(3)
    for e in (0, p.nE - 1):
        m = p.mi[e]
        Ek = rng.standard_normal((6, p.Mp.shape[3]))                    # (6, Kp) strains at the points k
        Es = np.einsum("vqk,vk->qv", p.Mp[m], Ek)                        # E* at the rule (Q, 6)
        z = np.einsum("vjk,vk->jv", Rp[m], Ek)                           # at the virtual points (r, 6)
        U_rule = 0.5 * np.einsum("q,qv,vw,qw->", p.dV[e], Es, C, Es)
        U_virt = 0.5 * np.einsum("j,jv,vw,jw->", dVv[e], z, C, z)
        assert U_virt == pytest.approx(U_rule, rel=1e-13)
        S_rule = np.einsum("vqk,q,qv->vk", p.Mp[m], p.dV[e], Es @ C.T)  # S~ back at the points k
        S_virt = np.einsum("vjk,j,jv->vk", Rp[m], dVv[e], z @ C.T)
        np.testing.assert_allclose(S_virt, S_rule, rtol=0, atol=1e-13 * np.abs(S_rule).max())
    dV = p.dV.copy()
    dV[1, 0] *= 1.01                                                     # no longer c_e times the group's w
    assert virtual_points(p.Mp, p.X, dV, np.zeros(p.nE, np.int64), True) is None
    assert virtual_points(p.Mp, p.X, p.dV, p.mi, False) is None          # several laws: the rule's points


def test_compiled_force_in_blocks_equals_numpy():
    """A flat plate of more elements of one map than a block (GEMM_BLOCK): the force works block by
    block in each chunk's own buffers (slot sl at sl - the block's first); force, energy and tangent
    equal the numpy path to 1e-12."""
    pytest.importorskip("numba")
    from exudyn_ancf_tri.kernels.compiled_assumed import GEMM_BLOCK, plan
    mesh = plate("FNMC", 1.0, 0.5, 0.01, nm=8, ny=4, pattern="symmetric")
    fast = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1")
    ref = AssumedStrainKernels(mesh, MAT, remedy="ansz-ams1", backend="numpy")
    p = plan(fast)
    assert len(p.blocks) > 1 and p.blocks[1, 1] > 0 and fast.nE > GEMM_BLOCK
    u = 1e-4 * np.random.default_rng(8).standard_normal(fast.n)
    Q, K = ref.force_and_tangent(u=u)
    np.testing.assert_allclose(fast.elastic_force(u=u), Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    Qc, Kc = fast.force_and_tangent(u=u)
    np.testing.assert_allclose(Qc, Q, rtol=0, atol=1e-12 * np.abs(Q).max())
    np.testing.assert_allclose(Kc.data, K.data, rtol=0, atol=1e-12 * np.abs(K.data).max())
    assert fast.strain_energy(u=3 * u) == pytest.approx(ref.strain_energy(u=3 * u), rel=1e-12)
