"""Natural frequencies and mode shapes of a plate model with Exudyn's sparse eigen solver.

:func:`plate_modes` runs ``mbs.ComputeODE2Eigenvalues(useSparseSolver=True,
constrainedCoordinates=...)`` (Exudyn 1.13.6: shift-invert Lanczos, ``eigsh`` with sigma = 0,
on K and M at the initial configuration, exported from Exudyn as dense matrices) with the
constraints of the model translated into fixed coordinates: Exudyn's sparse route refuses
algebraic equations, and its dense route with constraints (a nullspace projection by a dense
SVD) gives no mode shapes and is slow (benchmarks/modes.py measures both). Supports it can
translate: coordinates fixed to ground (:meth:`~exudyn_ancf_tri.multibody.body.PlateBody.fix_coordinates`,
e.g. with :func:`~exudyn_ancf_tri.multibody.supports.clamped_coordinates`), spherical joints of a plate
node to ground, and pinned nodes (``add_plate(..., pinned=...)``, eliminated already). Anything
else (seam ties, joints to other bodies, Python clamps) raises ValueError naming the object.

Example::

    body = add_plate(mbs, mesh, material)
    body.fix_coordinates(clamped_coordinates(mesh, nodes_on_segment(mesh, [0, 0, 0], [0, 1, 0])))
    mbs.Assemble()
    modes = plate_modes(mbs, 6)
    modes.frequencies                   # (6,) [Hz]
    modes.displacements[0]              # (6, N_corner, 3): mode shapes at body 0's corner nodes
    modes.write_vtu("modes")            # modes/mode_plate0_00.vtu ...: displacement = mode shape
    modes.write_series("modes", 0)      # modes/mode00.pvd: the first mode oscillating once
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from exudyn_ancf_tri.multibody.registry import constraint_objects, plate_bodies
from exudyn_ancf_tri.multibody.solve import default_settings


@dataclass
class Modes:
    """Result of :func:`plate_modes`.

    frequencies (m,) [Hz], ascending; bodies: the PlateBodies; shapes: per body (m, n) mesh
    coordinate vectors of each mode (zero on pinned coordinates); displacements: per body
    (m, N_corner, 3) the corner nodes' displacement in each mode, scaled so that the largest
    nodal displacement over all bodies is 1 (its largest component positive); vectors (nODE2, m)
    Exudyn's eigenvectors; constrained: the ODE2 indices held fixed; seconds: solver wall time.
    """
    frequencies: np.ndarray
    bodies: list
    shapes: list
    displacements: list
    vectors: np.ndarray
    constrained: np.ndarray
    seconds: float = 0.0
    files: list = field(default_factory=list)

    def write_vtu(self, folder, name: str = "mode", kernels: bool = False) -> list[Path]:
        """One VTU per mode and plate body, ``folder/{name}_plate{b}_{k:02d}.vtu``: the reference
        mesh with point data ``displacement`` (the mode shape, unit maximum: use ParaView's
        Warp By Vector with a scale factor) and cell data ``frequency_hz`` (the mode's frequency in
        every cell; VTU via meshio keeps no field data); with ``kernels``
        also the shell results of the reference plus the mode (scaled to 1 % of the plate size)."""
        import meshio

        from exudyn_ancf_tri.results.files import atomic_path
        folder = Path(folder)
        out = []
        for b, body in enumerate(self.bodies):
            mesh = body.mesh
            nc = mesh.n_corner_nodes
            x0 = mesh.positions(mesh.q0)[:nc]
            cells = [("triangle" if mesh.element.cell == "triangle" else "quad",
                      mesh.connectivity[:, :mesh.element.n_corners()])]
            size = float(np.ptp(x0, axis=0).max())
            for k, f in enumerate(self.frequencies):
                data = {"displacement": self.displacements[b][k]}
                if kernels:
                    from exudyn_ancf_tri.results.vtu import nodal_fields
                    scale = 0.01 * size / max(np.abs(self.shapes[b][k]).max(), 1e-300)
                    data.update(nodal_fields(body.kernels, mesh.q0 + scale * self.shapes[b][k]))
                m = meshio.Mesh(x0, cells, point_data=data, cell_data={"frequency_hz": [np.full(mesh.n_elements, f)]})
                path = folder / f"{name}_plate{b}_{k:02d}.vtu"
                with atomic_path(path) as tmp:
                    meshio.write(tmp, m, file_format="vtu")
                out.append(path)
        self.files = out
        return out

    def write_series(self, folder, mode: int = 0, amplitude: float | None = None, frames: int = 24,
                     name: str = "mode") -> Path:
        """A ParaView series of ``mode`` oscillating once, ``folder/{name}{mode:02d}.pvd`` (one
        part per plate body): positions ref + amplitude sin(2 pi k / frames) shape, at times
        k / (frames f) [s]. amplitude [m]: default a tenth of the largest plate size."""
        from exudyn_ancf_tri.results.vtu import ModelSeries, write_vtu
        if not 0 <= int(mode) < len(self.frequencies):
            raise ValueError(f"mode must lie in 0..{len(self.frequencies) - 1}, got {mode!r}")
        if amplitude is None:
            amplitude = 0.1 * max(np.ptp(b.mesh.positions(b.mesh.q0), axis=0).max() for b in self.bodies)
        series = ModelSeries(folder, f"{name}{int(mode):02d}")
        f = max(float(self.frequencies[mode]), 1e-300)
        for k in range(int(frames)):
            a = amplitude * np.sin(2 * np.pi * k / frames)
            parts = [(f"plate{b}", lambda path, body=body, s=self.shapes[b][mode] * a:
                      write_vtu(path, body.mesh, body.mesh.q0 + s)) for b, body in enumerate(self.bodies)]
            series.write(k / (frames * f), parts)
        return series.pvd


def fixed_ode2_coordinates(mbs) -> np.ndarray:
    """Exudyn ODE2 indices that the model's constraints hold fixed (sorted, unique), for
    ``ComputeODE2Eigenvalues(constrainedCoordinates=...)``; call after ``mbs.Assemble()``.
    Raises ValueError for a constraint that is not a coordinate or a node fixed to ground."""
    sd = mbs.systemData
    out = []
    for obj in constraint_objects(mbs):
        item = mbs.GetObject(obj)
        kind = str(item["objectType"])
        markers = [mbs.GetMarker(m) for m in item.get("markerNumbers", [])]
        free = [m for m in markers if not _on_ground(mbs, m)]
        if "nodeNumber" in item and not markers:           # a body's own equation (Euler parameters)
            raise ValueError(f"plate_modes: body object {obj} ({kind}) has an algebraic equation of its own "
                             "(Euler parameters), which the sparse eigen solver cannot keep; create it with "
                             "nodeType=exu.NodeType.RotationRotationVector for an eigen-analysis")
        if kind in ("ConnectorCoordinate", "CoordinateConstraint") and len(free) == 1 \
                and str(free[0]["markerType"]) == "NodeCoordinate" and not float(item.get("offset", 0.0)):
            out.append(int(sd.GetNodeLTGODE2(int(free[0]["nodeNumber"]))[int(free[0]["coordinate"])]))
        elif "Spherical" in kind and len(free) == 1 and str(free[0]["markerType"]) == "NodePosition":
            out.extend(int(i) for i in sd.GetNodeLTGODE2(int(free[0]["nodeNumber"]))[:3])
        else:
            raise ValueError(f"plate_modes: constraint object {obj} ({kind}, markers "
                             f"{[str(m['markerType']) for m in markers]}) is not a coordinate or a node "
                             "fixed to ground; the sparse eigen solver needs supports as fixed coordinates: "
                             "use PlateBody.fix_coordinates (e.g. supports.clamped_coordinates) or "
                             "add_plate(..., pinned=...), or give constrained= yourself")
    return np.unique(np.asarray(out, np.int64))


def _on_ground(mbs, marker: dict) -> bool:
    if "nodeNumber" in marker:
        return "Ground" in str(mbs.GetNode(int(marker["nodeNumber"]))["nodeType"])
    if "bodyNumber" in marker:
        return "Ground" in str(mbs.GetObject(int(marker["bodyNumber"]))["objectType"])
    return False


def plate_modes(mbs, n_modes: int, bodies=None, *, constrained=None, settings=None) -> Modes:
    """The ``n_modes`` lowest natural frequencies [Hz] and mode shapes of the assembled ``mbs``
    about its initial configuration, by Exudyn's sparse eigen solver.

    bodies: the PlateBodies whose shapes to map back (default: all of ``mbs``);
    constrained: Exudyn ODE2 indices to hold fixed (default :func:`fixed_ode2_coordinates`,
    from the model's supports); settings: simulation settings for the jacobian (default
    :func:`~exudyn_ancf_tri.multibody.solve.default_settings`). Returns :class:`Modes`.
    A model with unsupported rigid-body motions gives (near-)zero frequencies for them.
    """
    n_modes = int(n_modes)
    if n_modes < 1:
        raise ValueError(f"n_modes must be a positive integer, got {n_modes!r}")
    if not mbs.systemIsConsistent:
        mbs.Assemble()
    bodies = plate_bodies(mbs) if bodies is None else list(bodies)
    fixed = fixed_ode2_coordinates(mbs) if constrained is None else np.unique(np.asarray(constrained, np.int64))
    n_free = len(mbs.systemData.GetODE2Coordinates()) - len(fixed)
    if n_modes >= n_free:
        raise ValueError(f"n_modes = {n_modes} must be below the {n_free} free coordinates")
    t0 = time.perf_counter()
    omega2, vectors = mbs.ComputeODE2Eigenvalues(
        simulationSettings=settings or default_settings(1.0, 1.0), useSparseSolver=True,
        numberOfEigenvalues=n_modes, constrainedCoordinates=[int(c) for c in fixed],
        ignoreAlgebraicEquations=True, computeComplexEigenvalues=False, convert2Frequencies=False)
    seconds = time.perf_counter() - t0
    omega2, vectors = np.asarray(omega2, float), np.asarray(vectors, float)
    freq = np.sqrt(np.abs(omega2)) / (2 * np.pi)
    shapes = []
    for body in bodies:
        s = np.zeros((n_modes, body.mesh.n_coordinates))
        s[:, body.active] = vectors[body.ode2_indices()].T
        shapes.append(s)
    disp = [s.reshape(n_modes, -1, 3)[:, body.mesh.offsets[:body.mesh.n_corner_nodes]]
            for s, body in zip(shapes, bodies)]                          # (m, N_corner, 3) positions r
    if disp:
        allnodes = np.concatenate(disp, axis=1)                           # (m, sum N, 3)
        norms = np.linalg.norm(allnodes, axis=2)
        at = norms.argmax(axis=1)
        big = allnodes[np.arange(n_modes), at]                            # (m, 3)
        sign = np.sign(big[np.arange(n_modes), np.abs(big).argmax(axis=1)])
        scale = sign / np.maximum(norms.max(axis=1), 1e-300)
        disp = [d * scale[:, None, None] for d in disp]
        shapes = [s * scale[:, None] for s in shapes]
    return Modes(freq, bodies, shapes, disp, vectors, fixed, seconds)
