"""Loads on a plate body in Exudyn: point forces, line loads, tractions and pressures.

Each load is its own Exudyn item: an ``ObjectGenericODE2`` on the plate's nodes that the
load touches, with an all-zero mass matrix, a ``forceUserFunction`` returning the load's
consistent generalized force (virtual work through the element shape functions, built by
:mod:`exudyn_ancf_tri.kernels.load_vectors`) and always a ``jacobianUserFunction`` (so Exudyn never
differentiates it numerically): a zero matrix for dead loads, ``fODE2 * (-df/dq)`` with
the analytic load stiffness for a follower pressure. The ``add_*`` functions return its
ObjectIndex (as ``mbs.CreateForce`` does), named after the load; ``mbs.GetObject(i)`` shows
it like any other item.

Values: a constant (a 3-vector [N], [N/m], [Pa], or a scalar pressure [Pa]) or a function
of time ``t -> value``, called in every force evaluation. Like Exudyn's own loads with a
user function, a load given as a function is applied as it returns; a constant one is
applied in full at every SolveStatic load step (Exudyn's own constant ``Force`` is scaled by
the static load factor, ours is not): for load stepping give e.g. ``lambda t: p * t``
(SolveStatic's time runs from 0 to 1 over its load steps by default).

Sign conventions: forces along the global axes; a positive pressure pushes against the
mid-surface normal n (force -p n dA; n: the reference normal, +z for a plate in the xy
plane with counter-clockwise elements; for ``follower=True`` the current normal).

Positions are straight-mesh points (the coordinates ``add_plate`` meshes are given in);
lengths and areas are measured on the reference mid-surface. Loads on pinned nodes
(``add_plate(..., pinned=...)``) go to ground. Bad input (a point outside the mesh, an empty or
out-of-range element set, wrong shapes, non-finite values) raises ValueError naming the load
before anything is added to the ``mbs``.

Example::

    body = add_plate(mbs, mesh, material)
    tip = add_point_load(body, [1.0, 0.25, 0.0], [0, 0, -50.0])          # [N], anywhere
    p = add_pressure(body, lambda t: 2e3 * t, follower=True)            # [Pa], ramped
    mbs.Assemble()
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.sparse as sp

from exudyn_ancf_tri.kernels import load_vectors as lv
from exudyn_ancf_tri.multibody.node_objects import add_node_object, node_coordinates, nodes_of_coordinates


# ------------------------------------------------------------------ public
def add_point_load(body, point, force, *, chi: float = 0.0, name: str | None = None):
    """Force [N] (3,) or ``t -> (3,)`` at the material point ``point`` (3,) of the straight
    mid-surface [m], at thickness coordinate ``chi`` in [-1, 1] (0: mid-surface, +1 top).
    At a node or anywhere inside an element: the exact field, f = N(p)^T F. Returns the
    load's ObjectIndex."""
    name = _name(body, "pointLoad", name)
    value = _value(force, (3,), name, "force")
    W = _checked(name, lambda: lv.point_load_operator(body.kernels, point, chi))
    return _add_vector_load(body, name, W, value)


def add_line_load(body, polyline, force_per_length, *, n_gauss: int = 5, name: str | None = None):
    """Uniform line load [N per m of reference length] (3,) or ``t -> (3,)`` along a
    polyline (K, 3) of straight-mesh points: a mesh edge or any path inside the mesh (split
    at element boundaries, ``n_gauss`` Gauss points per piece). Returns the ObjectIndex."""
    name = _name(body, "lineLoad", name)
    value = _value(force_per_length, (3,), name, "force_per_length")
    W = _checked(name, lambda: lv.line_load_operator(body.kernels, polyline, n_gauss))
    return _add_vector_load(body, name, W, value)


def add_traction(body, traction, elements=None, *, degree: int | None = None, name: str | None = None):
    """Uniform traction [N per m^2 of reference mid-surface, global axes] (3,) or
    ``t -> (3,)`` on an element set (indices or boolean mask; default all elements).
    Returns the ObjectIndex."""
    name = _name(body, "traction", name)
    value = _value(traction, (3,), name, "traction")
    W = _checked(name, lambda: lv.traction_operator(body.kernels, elements, degree))
    return _add_vector_load(body, name, W, value)


def add_pressure(body, pressure, elements=None, *, follower: bool = False, degree: int | None = None,
                 name: str | None = None):
    """Pressure p [Pa] (scalar or ``t -> scalar``) on an element set (default all): force
    -p n dA, positive p pushing against the mid-surface normal n. ``follower=False``: n is
    the reference normal (a dead load); ``follower=True``: the current normal, with the
    analytic, non-symmetric load stiffness in the jacobian. Returns the ObjectIndex."""
    name = _name(body, "followerPressure" if follower else "pressure", name)
    value = _value(pressure, (), name, "pressure")
    if not follower:
        g = _checked(name, lambda: lv.pressure_load(body.kernels, 1.0, elements, degree))
        return _add_vector_load(body, name, sp.csr_matrix(g[:, None]), lambda t: np.atleast_1d(value(t)))
    els = _checked(name, lambda: lv.element_set(body.mesh, elements))
    nodes, coords = node_coordinates(body, body.mesh.connectivity[els])
    if not len(coords):
        raise ValueError(f"{name}: every node of the loaded elements is pinned; the load would act on ground only")
    fp = lv.FollowerPressure(body.kernels, els, degree, coordinates=coords, reference=body.q_ref)
    cb = _FollowerCallbacks(body, name, fp, value)
    return _add_object(body, name, nodes, len(coords), cb)


def load_vector(body, load, t: float = 0.0, q=None) -> np.ndarray:
    """Generalized force (n,) [N] over all mesh coordinates of a load made here, at time t
    and absolute mesh coordinates q (n,) (default: the body's current state). Zero on
    pinned coordinates (their share goes to ground). With
    :func:`~exudyn_ancf_tri.kernels.load_vectors.resultant` it gives the load's total force and moment."""
    fn = body.mbs.GetObject(load)["forceUserFunction"]
    cb = getattr(fn, "get", lambda k: None)("function") if isinstance(fn, dict) else fn
    owner = getattr(cb, "__self__", None)
    if not isinstance(owner, _LoadCallbacks) or owner.body is not body:
        raise ValueError(f"object {int(load)} is not a load on this plate body")
    q = body.coordinates() if q is None else np.asarray(q, float)
    if q.shape != (body.mesh.n_coordinates,):
        raise ValueError(f"q must have shape ({body.mesh.n_coordinates},), got {q.shape}")
    f = np.zeros(body.mesh.n_coordinates)
    f[owner.coordinates] = owner.evaluate(t, q)
    return f


# ------------------------------------------------------------------ values
def _name(body, kind: str, name) -> str:
    if name is None:
        return f"{kind}{body.mbs.systemData.NumberOfObjects()}"     # = its object number
    if not isinstance(name, str) or not name:
        raise ValueError(f"{kind}: name must be a non-empty string, got {name!r}")
    return name


def _value(value, shape: tuple, name: str, what: str) -> Callable[[float], np.ndarray]:
    """Constant or user function of time -> a function t -> float array of ``shape``,
    checked now (at t = 0) so that bad input fails before assembly."""
    if callable(value):
        try:
            v0 = np.asarray(value(0.0), float)
        except Exception as exc:
            raise ValueError(f"{name}: the {what} function failed at t = 0: {exc}") from exc
        _check_value(v0, shape, name, what, "at t = 0 ")

        def fn(t):
            v = np.asarray(value(t), float)
            if v.shape != shape or not np.all(np.isfinite(v)):
                raise FloatingPointError(f"{name}: the {what} function returned {v.tolist()} at t = {t:.6g} s "
                                         f"(need finite values of shape {shape})")
            return v
        return fn
    v = _check_value(np.asarray(value, float) if _numeric(value) else None, shape, name, what, "")
    return lambda t: v


def _numeric(value) -> bool:
    try:
        np.asarray(value, float)
        return True
    except (TypeError, ValueError):
        return False


def _check_value(v, shape, name, what, when) -> np.ndarray:
    if v is None:
        raise ValueError(f"{name}: {what} must be a number array of shape {shape} or a function of time")
    if v.shape != shape:
        raise ValueError(f"{name}: {what} {when}must have shape {shape}, got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name}: {what} {when}must be finite, got {v.tolist()}")
    return v


def _checked(name, build):
    """Run a load_vectors builder; its ValueError gets the load's name in front."""
    try:
        return build()
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


# ------------------------------------------------------------------ objects
def _add_vector_load(body, name, W: sp.csr_matrix, value):
    """A dead load f = W @ value(t), W (n, k): on the nodes whose coordinates W touches."""
    nodes, coords = node_coordinates(body, nodes_of_coordinates(body.mesh, np.unique(W.tocoo().row)))
    W_local = W[coords].toarray() if len(coords) else np.zeros((0, W.shape[1]))    # (m, k)
    if not np.any(W_local):
        raise ValueError(f"{name}: the load acts on pinned positions only (it would go to ground)")
    cb = _DeadCallbacks(body, name, coords, W_local, value)
    return _add_object(body, name, nodes, len(coords), cb)


def _add_object(body, name, nodes, m, cb):
    return add_node_object(body.mbs, name, nodes, m, cb.force, cb.jacobian)


class _LoadCallbacks:
    """Shared by the load objects: the mesh coordinates (m,) of the object's Exudyn
    coordinates, in order, and the conversion from Exudyn's displacements. The force callback
    returns a memoryview of a reused buffer (Exudyn copies it at once; it reads a memoryview's
    items as plain floats, an ndarray's as numpy scalars: see multibody/callbacks.py)."""

    def __init__(self, body, name: str, coordinates: np.ndarray):
        self.body, self.name, self.coordinates = body, name, coordinates
        self.m = len(coordinates)
        self.n_force = self.n_jacobian = 0
        self._f = np.zeros(self.m)                    # the force callback's output buffer

    def state(self, q) -> np.ndarray:
        """Absolute mesh coordinates (n,) from the object's displacements (m,)."""
        x = self.body.q_ref.copy()
        x[self.coordinates] += np.asarray(q, float)
        return x

    def evaluate(self, t, x) -> np.ndarray:
        """The load (m,) [N] at time t [s] and absolute mesh coordinates x (n,), a new array."""
        raise NotImplementedError


class _DeadCallbacks(_LoadCallbacks):
    """f = W @ value(t); the jacobian is zero (no state dependence)."""

    def __init__(self, body, name, coordinates, W: np.ndarray, value):
        super().__init__(body, name, coordinates)
        self.W, self.value = np.ascontiguousarray(W, float), value
        self._zero = sp.csr_matrix((self.m, self.m))

    def evaluate(self, t, x=None) -> np.ndarray:
        return self.W @ self.value(t)

    def force(self, mbs, t, itemNumber, q, q_t):
        self.n_force += 1
        return memoryview(np.dot(self.W, self.value(t), out=self._f))

    def jacobian(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.n_jacobian += 1
        return self._zero


class _FollowerCallbacks(_LoadCallbacks):
    """f = p(t) f1(q) along the current normal; jacobian fODE2 * (-p K1(q)). The calls hand
    Exudyn's displacements (a list (m,)) to the pressure's displacement passes (reference: the
    body's q_ref), which copy it into a reused buffer, so a call allocates nothing that scales
    with the mesh but the jacobian's csr."""

    def __init__(self, body, name, fp: lv.FollowerPressure, value):
        super().__init__(body, name, fp.coordinates)
        self.fp, self.value = fp, value

    def evaluate(self, t, x) -> np.ndarray:
        f = float(self.value(t)) * self.fp.force(x)
        if not np.all(np.isfinite(f)):
            raise FloatingPointError(f"{self.name}: non-finite follower pressure load at t = {t:.6g} s")
        return f

    def force(self, mbs, t, itemNumber, q, q_t):
        self.n_force += 1
        f = self.fp.force_displacement(q, float(self.value(t)), out=self._f)     # q: copied into a buffer
        if not np.isfinite(f.sum()):                  # NaN/inf anywhere makes the sum so
            raise FloatingPointError(f"{self.name}: non-finite follower pressure load at t = {t:.6g} s")
        return memoryview(f)

    def jacobian(self, mbs, t, itemNumber, q, q_t, fODE2, fODE2_t):
        self.n_jacobian += 1
        return self.fp.stiffness_displacement(q, -float(self.value(t)) * fODE2)
