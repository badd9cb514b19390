"""Initial conditions of a plate body in Exudyn, one call each (also PlateBody methods).

* :func:`set_rigid_body_velocity`: the velocities of a rigid-body motion (v0 at a point,
  omega0), positions and every gradient vector, so the plate starts without strain rate;
* :func:`set_initial_velocities`: any velocity field v(x) (gradients get its derivative
  along them) or a full vector of coordinate velocities;
* :func:`set_initial_coordinates`: an initially deformed or displaced start;
* a static (prestressed) start: :func:`~exudyn_ancf_tri.multibody.solve.start_from_static`.

Each writes the nodes' initial values (what ``mbs.Assemble()`` reads) and, when the system
is already assembled, Exudyn's initial configuration too (what ``SolveDynamic`` starts
from), so the order of Assemble and these calls does not matter. A start that moves a
pinned or fixed coordinate, or splits a tie, is refused with the coordinate named: Exudyn
does not project initial values onto the constraints.

Units: positions [m], velocities [m/s], gradient coordinates [-] and their rates [1/s].
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

from exudyn_ancf_tri.core.elements.base import NODE_VECTORS


def initial_coordinates(body) -> np.ndarray:
    """Absolute mesh coordinates (n,) the next SolveDynamic starts from: Exudyn's initial
    configuration once assembled, else the nodes' initial displacements."""
    if body.mbs.systemIsConsistent:
        return body.coordinates(exu.ConfigurationType.Initial)
    q = body.q_ref.copy()
    for k in range(body.mesh.n_nodes):
        c = body.mesh.node_coordinates(k)
        if not body.pinned_node(k):
            q[c.start:c.start + 3] += body.mbs.GetNodeParameter(body.point_nodes[k], "initialCoordinates")
        if body.gradient_nodes[k] is not None:
            q[c.start + 3:c.stop] += body.mbs.GetNodeParameter(body.gradient_nodes[k], "initialCoordinates")
    return q


def set_initial_coordinates(body, q) -> None:
    """Start the dynamics from the absolute mesh coordinates ``q`` (n,) [m, -] (an initially
    deformed or displaced state; velocities are left as they are). Pinned and fixed
    coordinates must keep their reference values and tied nodes must agree (else ValueError
    naming the coordinate)."""
    q = _check_vector(body, q, "initial coordinates")
    _check_constrained(body, q - body.q_ref, "initial coordinates (displacement from the reference)")
    _write_initial(body, q - body.q_ref, velocity=False)


def set_rigid_body_velocity(body, v0=(0.0, 0.0, 0.0), omega0=(0.0, 0.0, 0.0), about=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Initial velocities of the rigid-body motion with velocity ``v0`` (3,) [m/s] of the
    material point at ``about`` (3,) [m] and angular velocity ``omega0`` (3,) [rad/s]:
    positions r_t = v0 + omega0 x (r - about), every gradient vector (r_x, r_y, r_z, the
    director) g_t = omega0 x g, at the initial configuration (:func:`initial_coordinates`).
    No strain rate: the plate starts as a rigid body. Returns the (n,) velocities set."""
    v0, omega0, about = (_check_3(a, name) for a, name in ((v0, "v0"), (omega0, "omega0"), (about, "about")))
    vec = initial_coordinates(body).reshape(-1, 3)                  # (slots, 3): r and gradient vectors
    vel = np.cross(omega0, vec)                                     # g_t = omega x g
    vel[body.mesh.offsets[:-1]] += v0 - np.cross(omega0, about)     # r_t = v0 + omega x (r - about)
    return set_initial_velocities(body, vel.ravel())


def set_initial_velocities(body, velocities, gradient=None) -> np.ndarray:
    """Initial coordinate velocities: a full vector (n,) [m/s, 1/s], or a velocity field.

    A field is a callable ``velocities(x) -> v`` of positions x [m] of the initial
    configuration, in either form:

    - vectorized: x (N, 3), the nodes' positions, -> v (N, 3) [m/s], e.g.
      ``lambda x: np.c_[0 * x[:, 0], 0 * x[:, 0], 2.0 * x[:, 0]]``;
    - per point: x (3,), one position, -> v (3,) [m/s], e.g. ``lambda x: np.array([0, 0, 2.0 * x[0]])``
      (called once per node and gradient vector: slower on large meshes).

    It is called with (N, 3) first; where that fails or returns another shape, or disagrees
    with the single-point call at the first node, point by point. Gradient coordinates get
    the field's derivative along them, g_t = (dv/dx) g (central differences, exact for fields
    up to quadratic in x; ``gradient(x)``, dv_i/dx_j [1/s], (N, 3) -> (N, 3, 3) or (3,) ->
    (3, 3), gives it exactly instead). A field of neither form raises ValueError saying the
    shapes it got. Pinned or fixed coordinates must get zero velocity and tied nodes equal
    ones (else ValueError). Returns the (n,) velocities set.
    """
    if callable(velocities):
        v = _field_velocities(body, velocities, gradient)
    else:
        if gradient is not None:
            raise ValueError("gradient= goes with a velocity field (a callable), not a vector")
        v = _check_vector(body, velocities, "initial velocities")
    _check_constrained(body, v, "initial velocities")
    _write_initial(body, v, velocity=True)
    return v


# ---------------------------------------------------------------- helpers
def _field_velocities(body, field_fn, gradient) -> np.ndarray:
    mesh = body.mesh
    vec = initial_coordinates(body).reshape(-1, 3)                  # (slots, 3)
    x = vec[mesh.offsets[:-1]]                                      # (N, 3) node positions
    owner = np.repeat(np.arange(mesh.n_nodes), np.diff(mesh.offsets))
    is_pos = np.zeros(len(vec), bool)
    is_pos[mesh.offsets[:-1]] = True
    vel = np.zeros_like(vec)
    vel[is_pos] = _field_call(field_fn, x, (3,), "velocity field")
    g, xg = vec[~is_pos], x[owner[~is_pos]]                         # gradient vectors and their nodes' positions
    if gradient is not None:
        L = _field_call(gradient, x, (3, 3), "velocity gradient")
        vel[~is_pos] = np.einsum("sij,sj->si", L[owner[~is_pos]], g)
    elif len(g):
        h = 1e-4 * max(np.ptp(x, axis=0).max(), 1e-300)             # central differences along each g
        size = np.linalg.norm(g, axis=1, keepdims=True)
        step = h * g / np.where(size > 0, size, 1.0)
        plus = _field_call(field_fn, xg + step, (3,), "velocity field")
        minus = _field_call(field_fn, xg - step, (3,), "velocity field")
        vel[~is_pos] = (plus - minus) / (2 * h) * size
    return vel.ravel()


def _field_call(fn, x, shape, what) -> np.ndarray:
    """fn at the positions x (M, 3): vectorized, (M, 3) -> (M, *shape), or point by point,
    (3,) -> shape (:func:`set_initial_velocities`). Returns (M, *shape); ValueError naming the
    shapes where fn is neither."""
    def attempt(arg, want):
        try:
            out = np.asarray(fn(arg), float)
        except Exception as exc:                          # e.g. numpy's "setting an array element with a sequence"
            return None, f"raised {type(exc).__name__}: {exc}"
        return (out, "") if out.shape == want else (None, f"returned shape {out.shape}")
    many, why_many = attempt(x, (len(x),) + shape)
    one, why_one = attempt(x[0], shape) if len(x) else (None, "")
    if many is not None and (one is None or np.allclose(one, many[0], rtol=1e-12, atol=1e-12 * np.abs(one).max())):
        out = many
    elif one is not None:                                 # a per-point field (vectorized call failed or disagreed)
        rows = [one]
        for p in x[1:]:
            value, why = attempt(p, shape)
            if value is None:
                raise ValueError(f"{what}: at the point {np.round(p, 9).tolist()} it {why}, not {shape}")
            rows.append(value)
        out = np.array(rows)
    else:
        raise ValueError(f"{what} must map node positions (N, 3) [m] to an array (N, {', '.join(map(str, shape))}), "
                         f"or one position (3,) to one value {shape}: given ({len(x)}, 3) it {why_many}, given (3,) "
                         f"it {why_one}")
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{what} must give finite values, got {np.count_nonzero(~np.isfinite(out))} non-finite")
    return out



def _check_vector(body, values, what) -> np.ndarray:
    v = np.asarray(values, float)
    n = body.mesh.n_coordinates
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} must be a finite vector of shape ({n},), got {v.shape}")
    return v


def _check_3(a, name) -> np.ndarray:
    a = np.asarray(a, float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be a finite 3-vector, got {a!r}")
    return a


def _check_constrained(body, d, what) -> None:
    """d (n,), a displacement or a velocity: zero on pinned and fixed coordinates, equal on ties."""
    tol = 1e-10 * max(np.abs(d).max(), 1e-300)
    pinned = np.setdiff1d(np.arange(body.mesh.n_coordinates), body.active)
    for c in list(pinned[np.abs(d[pinned]) > tol]) + [c for c in sorted(body.fixed_coordinates) if abs(d[c]) > tol]:
        kind = "pinned" if c in pinned else "fixed"
        raise ValueError(f"{what}: mesh coordinate {c} ({_coordinate_name(body.mesh, c)}) is {kind} but gets "
                         f"{d[c]:.6g}, not 0")
    for a, b in body.tied_coordinates.items():
        if abs(d[a] - d[b]) > tol:
            raise ValueError(f"{what}: tied mesh coordinates {a} and {b} ({_coordinate_name(body.mesh, a)}) "
                             f"differ: {d[a]:.6g} and {d[b]:.6g}")


def _coordinate_name(mesh, c: int) -> str:
    node = int(np.searchsorted(mesh.offsets, c // 3, side="right") - 1)
    return f"node {node} {NODE_VECTORS[mesh.node_kinds[node]][c // 3 - mesh.offsets[node]]}[{'xyz'[c % 3]}]"


def _write_initial(body, values, velocity: bool) -> None:
    """Write mesh values (n,), displacements from the reference or velocities, to the node
    parameters (read by Assemble) and, when assembled, to Exudyn's initial configuration."""
    point_key, gradient_key = (("initialVelocities", "initialCoordinates_t") if velocity
                               else ("initialCoordinates", "initialCoordinates"))
    mbs, mesh = body.mbs, body.mesh
    for k in range(mesh.n_nodes):
        c = mesh.node_coordinates(k)
        if not body.pinned_node(k):
            mbs.SetNodeParameter(body.point_nodes[k], point_key, list(values[c.start:c.start + 3]))
        if body.gradient_nodes[k] is not None:
            mbs.SetNodeParameter(body.gradient_nodes[k], gradient_key, list(values[c.start + 3:c.stop]))
    if mbs.systemIsConsistent:
        sd, initial = mbs.systemData, exu.ConfigurationType.Initial
        get, put = ((sd.GetODE2Coordinates_t, sd.SetODE2Coordinates_t) if velocity
                    else (sd.GetODE2Coordinates, sd.SetODE2Coordinates))
        x = np.array(get(initial))
        x[body.ode2_indices()] = values[body.active]
        put(list(x), configuration=initial)
