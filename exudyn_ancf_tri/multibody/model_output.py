"""Output of a whole model, every plate body and rigid body of an ``mbs`` together: one
ParaView series (PVD + VTU per body and output step), picture parts for
:mod:`~exudyn_ancf_tri.results.pictures` (one state, or every frame of Exudyn's solution
file), and a PNG from Exudyn's own renderer.

Rigid bodies are drawn by the triangles of their ``TriangleList`` graphics moved to their
current pose, else by their frame (three axis lines). Positions in [m], times in [s].
One plate body alone: :meth:`~exudyn_ancf_tri.multibody.sensors.PlateSensors.add_vtu_output`,
:meth:`~exudyn_ancf_tri.multibody.drawing.PlateDrawing.show_field`.
"""
from __future__ import annotations

from pathlib import Path

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri.multibody.registry import plate_bodies, register_series, rigid_bodies


def rigid_body_shape(mbs, obj: int, frame_size: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shape of rigid body ``obj`` in its body frame: points (N, 3) [m], triangles (T, 3), lines (S, 2).
    The triangles of its ``TriangleList`` graphics (e.g. ``graphics.Brick``) where it has some, else
    its frame: three axis lines of length ``frame_size`` [m] from the reference point."""
    data = mbs.GetObject(obj, addGraphicsData=True).get("VgraphicsData", [])
    pts, tris = [], []
    for g in data if isinstance(data, list) else []:
        if isinstance(g, dict) and g.get("type") == "TriangleList":
            tris.append(np.asarray(g["triangles"], np.int64).reshape(-1, 3) + sum(len(x) for x in pts))
            pts.append(np.asarray(g["points"], float).reshape(-1, 3))
    if pts:
        return np.vstack(pts), np.vstack(tris), np.zeros((0, 2), np.int64)
    return np.r_[np.zeros((1, 3)), frame_size * np.eye(3)], np.zeros((0, 3), np.int64), np.array([[0, 1], [0, 2], [0, 3]])


def add_vtu_output(mbs, folder, name: str = "model", period: float = 0.0, bodies=None, rigid=None,
                   frame_size: float | None = None) -> int:
    """One ParaView series for the whole model: ``folder/name.pvd`` with, per output step, a VTU
    per plate body (deformed mesh with the shell results of :func:`~exudyn_ancf_tri.results.vtu.write_vtu`)
    and per rigid body (its triangle graphics moved to its current pose, else its frame as three
    axis lines, point data ``axis`` 0 = origin, 1..3 = x, y, z), at the sensor output steps at least
    ``period`` [s] apart (0: every output step).

    bodies: PlateBodies (default: all of ``mbs``); rigid: rigid-body / mass-point object numbers
    (default: all; ``[]`` for none); frame_size: length of a frame's axes [m] (default a tenth of
    the largest plate). Call before ``mbs.Assemble()``. Returns the sensor (value: frames in the
    PVD). Each solve that starts its time again is a run of its own (``ModelSeries``): after
    ``start_from_static`` and ``solve_dynamic``, ``name.pvd`` holds the dynamic run from its t = 0
    (the static equilibrium) on, in simulated time [s], as ParaView plays it; the static solve's
    frames (its load factor as time) stay in ``name_run0.pvd``.
    (One body alone: :meth:`~exudyn_ancf_tri.multibody.body.PlateBody.add_vtu_output`.)"""
    from exudyn_ancf_tri.results.vtu import ModelSeries, write_shape_vtu, write_vtu
    bodies = plate_bodies(mbs) if bodies is None else list(bodies)
    rigid = rigid_bodies(mbs) if rigid is None else [int(r) for r in rigid]
    if frame_size is None:
        sizes = [np.ptp(b.mesh.positions(b.mesh.q0), axis=0).max() for b in bodies]
        frame_size = 0.1 * max(sizes, default=1.0)
    shapes = {r: rigid_body_shape(mbs, r, frame_size) for r in rigid}
    series = ModelSeries(folder, name)
    cur = exu.ConfigurationType.Current

    def plate_writer(body, configuration):
        return lambda path: write_vtu(path, body.mesh, body.coordinates(configuration), body.kernels)

    def rigid_writer(r, configuration):
        local, tris, lines = shapes[r]
        x = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.Position, [0.0, 0.0, 0.0], configuration))
        R = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.RotationMatrix, [0.0, 0.0, 0.0],
                                               configuration)).reshape(3, 3)
        data = {"axis": np.arange(len(local), dtype=float)[:, None]} if len(lines) else {}
        return lambda path: write_shape_vtu(path, x + local @ R.T, tris, lines, data)

    def frame(mbs_, t, sensorNumbers, factors, configuration=cur):
        if bodies:
            bodies[0].times.n_sensor += 1                # for solve_dynamic's allocation check
        if series.due(t, period):
            parts = [(f"plate{k}", plate_writer(b, configuration)) for k, b in enumerate(bodies)]
            parts += [(f"rigid{r}", rigid_writer(r, configuration)) for r in rigid]
            series.write(t, parts)
        return [float(len(series.times))]
    register_series(mbs, series)                         # kept as long as the model
    return mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=frame,
                                               storeInternal=True, writeToFile=False))


def model_parts(mbs, configuration=exu.ConfigurationType.Current, bodies=None, rigid=None,
                field: str | None = "von_mises_top", component: int = 0, frame_size: float | None = None) -> list:
    """Picture parts (:mod:`~exudyn_ancf_tri.results.pictures`) of every plate body (coloured by the nodal
    ``field``, None: by displacement) and rigid body (its triangle graphics, else its frame) of
    ``mbs`` in ``configuration``; for :func:`~exudyn_ancf_tri.results.pictures.render_png` / ``animate``."""
    from exudyn_ancf_tri.results.pictures import mesh_part
    bodies = plate_bodies(mbs) if bodies is None else list(bodies)
    rigid = rigid_bodies(mbs) if rigid is None else [int(r) for r in rigid]
    if frame_size is None:
        frame_size = 0.1 * max((np.ptp(b.mesh.positions(b.mesh.q0), axis=0).max() for b in bodies), default=1.0)
    parts = [mesh_part(b.mesh, b.coordinates(configuration), b.kernels if field else None, field or "", component,
                       label=f"plate {k}") for k, b in enumerate(bodies)]
    for r in rigid:
        local, tris, lines = rigid_body_shape(mbs, r, frame_size)
        x = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.Position, [0.0, 0.0, 0.0], configuration))
        R = np.asarray(mbs.GetObjectOutputBody(r, exu.OutputVariableType.RotationMatrix, [0.0, 0.0, 0.0],
                                               configuration)).reshape(3, 3)
        pts = x + local @ R.T
        parts.append(dict(points=pts, ref=pts, triangles=tris, lines=lines, values=None, label=f"rigid body {r}"))
    return parts


def solution_frames(mbs, solution=None, every: int = 1, **kwargs) -> tuple[np.ndarray, list]:
    """Times (F,) [s] and picture parts of every ``every``-th row of Exudyn's solution file, as
    ``mbs.SolutionViewer`` replays it (each row set as the Visualization state; the mbs must be
    the model that wrote it). solution: a dict of ``exudyn.utilities.LoadSolutionFile``, a file
    name, or None for the file of the last solve (``mbs.sys['simulationSettings']``). kwargs: as
    :func:`model_parts`. For :func:`~exudyn_ancf_tri.results.pictures.animate`."""
    from exudyn.utilities import LoadSolutionFile, SetSolutionState
    if solution is None:
        sims = mbs.sys.get("simulationSettings")
        if sims is None or not sims.solution.file.write:
            raise ValueError("solution_frames: no solution file of a previous solve (solution file off?)")
        name = sims.solution.file.name
        solution = name if "." in Path(name).name else name + (".sol" if sims.solution.file.binary else ".txt")
    if isinstance(solution, (str, Path)):
        solution = LoadSolutionFile(str(solution), verbose=False)
    vis = exu.ConfigurationType.Visualization
    rows = range(0, int(solution["nRows"]), max(int(every), 1))
    frames = []
    for row in rows:
        SetSolutionState(mbs, solution, row, vis)
        frames.append(model_parts(mbs, vis, **kwargs))
    return np.asarray(solution["data"])[list(rows), 0], frames


def save_exudyn_image(SC, path, mbs=None, *, state=exu.ConfigurationType.Current, view=(30.0, -35.0),
                      size=(800, 600), show_connectors: bool = False, show_nodes: bool = False) -> Path:
    """Open Exudyn's renderer (it needs a display: a desktop or Xvfb), draw ``mbs`` (default the
    container's first system) in configuration ``state`` (copied into the Visualization state;
    None: draw the Visualization state as it is, e.g. after SetSolutionState), from elevation /
    azimuth ``view`` [deg] with z up, zoomed to fit, save it as PNG ``path`` and close the
    renderer. ``show_connectors``/``show_nodes``: Exudyn's constraint and node symbols (off: a
    clamp is 12 coordinate constraints per node, each drawn as a circle). Returns the file."""
    from exudyn.utilities import RotationMatrixX, RotationMatrixZ
    mbs = SC.GetSystem(0) if mbs is None else mbs
    if state is not None:
        mbs.systemData.SetSystemState(mbs.systemData.GetSystemState(state), configuration=exu.ConfigurationType.Visualization)
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise ValueError(f"save_exudyn_image writes PNG: path must end in .png, got {path.name!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    vs = SC.visualizationSettings
    vs.view0.window.renderWindowSize = [int(size[0]), int(size[1])]
    elev, azim = np.radians(view)                  # screen = S model; Exudyn takes S^T
    vs.openGL.initialModelRotation = (RotationMatrixX(elev - np.pi / 2) @ RotationMatrixZ(azim)).T.tolist()
    vs.connectors.show = show_connectors
    vs.nodes.show = show_nodes
    vs.exportImages.saveImageFileName = str(path.with_suffix(""))
    vs.exportImages.saveImageSingleFile = True
    vs.exportImages.saveImageFormat = "PNG"
    if not SC.renderer.Start():
        raise RuntimeError("Exudyn's renderer did not start (no display? run under xvfb-run)")
    try:
        SC.renderer.DoIdleTasks(waitSeconds=0.2)
        SC.renderer.ZoomAll()
        SC.renderer.DoIdleTasks(waitSeconds=0.2)
        SC.renderer.RedrawAndSaveImage()
    finally:
        SC.renderer.Stop()
    return path
