"""Markers on plate bodies: at nodes and between them (weighted corner nodes)."""
from exudyn_ancf_tri import SaintVenantKirchhoff, add_plate, plate
import exudyn as exu
import numpy as np
import pytest


@pytest.mark.parametrize("point", [[0.3, 0.12, 0.0], [0.71, 0.05, 0.0], [0.18, 0.33, 0.0]])
def test_weighted_marker_of_a_rectangle_sits_at_its_point(point):
    """Mutant bridge-quad-marker-order (bilinear weights of RECT corners 3 and 4 swapped): the
    marker between nodes of a RECT plate must sit at the straight-mesh point it was made for.
    The weights are exact for a flat reference (bilinear interpolation of a parallelogram's
    corners reproduces any point in it), so the tolerance is round-off."""
    mbs = exu.SystemContainer().AddSystem()
    mesh = plate("RECT", 1.0, 0.4, 0.01, nm=2)                     # 0.5 x 0.2 cells
    body = add_plate(mbs, mesh, SaintVenantKirchhoff(2.1e9, 0.0, 7800.0))
    node, corners, w = body._marker_weights(point)
    assert node is None and len(corners) == 4                      # really between nodes
    np.testing.assert_allclose(body.marker_reference_position(point), point, rtol=0, atol=1e-14)
