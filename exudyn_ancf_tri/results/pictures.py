"""Pictures for docs and reports with matplotlib: still images and animations of plate models.

A picture is made of *parts*, dicts with

* ``points`` (N, 3) current positions [m], ``ref`` (N, 3) their reference positions (for the
  displacement scale factor), ``triangles`` (T, 3) and optionally ``lines`` (S, 2) point indices,
* ``values`` (N,) a nodal field to colour by (or None: a plain ``color``), ``label``.

:func:`mesh_part` makes one from a mesh and its coordinates; the multibody layer makes them for
every body of a model (:func:`~exudyn_ancf_tri.multibody.model_output.model_parts`, rigid bodies
included) and for every frame of Exudyn's solution file
(:func:`~exudyn_ancf_tri.multibody.model_output.solution_frames`).

Thin plates bend by a fraction of their size: with ``z_scale="auto"`` the z axis of the box is
drawn stretched (its tick labels stay true metres, the axis label says by how much) when the
z extent is below a fifth of the in-plane extent; ``scale`` multiplies the displacements
from the reference (the title says so) for deflections too small even then.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from exudyn_ancf_tri.results.files import atomic_path

VOIGT_NAMES = ("xx", "yy", "zz", "yz", "xz", "xy")
_COMPONENTS = {"membrane_force": ("N_xx", "N_yy", "N_xy"), "bending_moment": ("M_xx", "M_yy", "M_xy"),
               "transverse_shear_force": ("Q_x", "Q_y")}


def _unit(field: str) -> str:
    if "stress" in field or "von_mises" in field:
        return "Pa"
    return {"membrane_force": "N/m", "bending_moment": "N m/m", "transverse_shear_force": "N/m"}.get(field, "-")


def mesh_part(mesh, q, kernels=None, field: str = "pk2_stress", component: int = 0, label: str = "") -> dict:
    """Part of ``mesh`` in configuration ``q`` (n,): the corner-node triangulation (quads split),
    coloured by the nodal ``field`` of :func:`~exudyn_ancf_tri.meshes.reading.nodal_fields` (component
    ``component`` of a multi-component field, e.g. Voigt 0..5 = xx, yy, zz, yz, xz, xy) with
    ``kernels``, else by the displacement magnitude [m]."""
    nc = mesh.n_corner_nodes
    x, x0 = mesh.positions(q)[:nc], mesh.positions(mesh.q0)[:nc]
    cells = mesh.connectivity[:, :mesh.element.n_corners()]
    tris = cells if cells.shape[1] == 3 else np.r_[cells[:, [0, 1, 2]], cells[:, [0, 2, 3]]]
    if kernels is not None:
        from exudyn_ancf_tri.results.vtu import nodal_fields
        values = nodal_fields(kernels, q)
        if field not in values:
            raise ValueError(f"field must be one of {sorted(values)}, got {field!r}")
        v = values[field]
        values = v[:, component] if v.shape[1] > 1 else v[:, 0]
        comp = (VOIGT_NAMES[component] if v.shape[1] == 6 else _COMPONENTS[field][component]
                if v.shape[1] > 1 else "")
        name = f"{field} {comp} [{_unit(field)}]".replace("  ", " ")
    else:
        values, name = np.linalg.norm(x - x0, axis=1), "displacement [m]"
    return dict(points=x, ref=x0, triangles=tris, values=values, field=name,
                label=label or f"{mesh.element.name}, {mesh.n_elements} elements")


def z_stretch(points, z_scale="auto") -> float:
    """Factor by which the box's z axis is drawn stretched: ``z_scale`` if a number, else (auto)
    a round factor (1, 2, 5, 10, ...) that makes the z extent at least a fifth of the in-plane one."""
    if z_scale != "auto":
        return float(z_scale)
    ext = np.ptp(points, axis=0)
    inplane = max(ext[0], ext[1])
    if ext[2] <= 0 or ext[2] >= 0.2 * inplane:
        return 1.0
    need = 0.2 * inplane / ext[2]
    steps = np.array([1, 2, 5])
    decade = 10.0 ** np.floor(np.log10(need))
    candidates = np.r_[steps * decade, 10 * decade]
    return float(candidates[candidates >= need][0])


def _drawn(part, scale):
    return part["ref"] + scale * (part["points"] - part["ref"])


def _limits(frames, scale):
    pts = np.vstack([_drawn(p, scale) for parts in frames for p in parts])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.03 * np.r_[np.full(2, max(np.ptp(pts[:, :2], axis=0).max(), 1e-12)), np.ptp(pts[:, 2])]
    lo, hi = lo - pad, hi + pad                 # z padded by its own extent: a small deflection stays visible
    thin = hi[2] - lo[2] < 1e-3 * np.ptp(pts[:, :2], axis=0).max()
    if thin:                                  # a flat picture: give z a little room
        mid, half = 0.5 * (lo[2] + hi[2]), 5e-4 * np.ptp(pts[:, :2], axis=0).max()
        lo[2], hi[2] = mid - half, mid + half
    return pts, lo, hi


def _primary(parts):
    """The field the colours show: the first coloured part's (parts with another field are drawn plain)."""
    return next((p["field"] for p in parts if p.get("values") is not None), None)


def _value_range(frames):
    field = _primary(frames[0])
    vals = [p["values"] for parts in frames for p in parts if p.get("values") is not None and p["field"] == field]
    if not vals:
        return None
    v = np.concatenate(vals)
    lo, hi = float(v.min()), float(v.max())
    return (lo, hi if hi > lo else lo + 1e-30)


def _draw(ax, parts, scale, lo, hi, zf, norm, cmap, zoom=1.25):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
    ax.cla()
    mappable = None
    field = _primary(parts)
    for part in parts:
        x = _drawn(part, scale)
        tris = np.asarray(part.get("triangles", np.zeros((0, 3))), int)
        if len(tris):
            faces = Poly3DCollection(x[tris], linewidths=0.15, edgecolors=(0, 0, 0, 0.4))
            if part.get("values") is not None and part["field"] == field:
                faces.set_cmap(cmap)
                faces.set_norm(norm)
                faces.set_array(np.asarray(part["values"])[tris].mean(axis=1))
                mappable = faces
            else:
                faces.set_facecolor(part.get("color", (0.75, 0.75, 0.78, 1.0)))
            ax.add_collection3d(faces)
        lines = np.asarray(part.get("lines", np.zeros((0, 2))), int)
        if len(lines):
            ax.add_collection3d(Line3DCollection(x[lines], colors=[(0.8, 0.1, 0.1), (0.1, 0.6, 0.1),
                                                                    (0.1, 0.2, 0.8)][:len(lines)], linewidths=2))
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
    ext = hi - lo
    ax.set_box_aspect((ext[0], ext[1], ext[2] * zf), zoom=zoom)
    from matplotlib.ticker import MaxNLocator
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))
    ax.tick_params(labelsize=8)
    ax.set_xlabel("x [m]", fontsize=10, labelpad=6)
    ax.set_ylabel("y [m]", fontsize=10, labelpad=6)
    ax.set_zlabel("z [m]" + (f"  (axis drawn {zf:g}x)" if zf != 1 else ""), fontsize=10, labelpad=8)
    return mappable


def _figure(frames, scale, z_scale, size):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize
    pts, lo, hi = _limits(frames, scale)
    zf = z_stretch(np.array([lo, hi]), z_scale)
    rng = _value_range(frames)
    fig = plt.figure(figsize=size)
    ax = fig.add_subplot(projection="3d")
    fig.subplots_adjust(left=0.0, right=0.95, bottom=0.2, top=0.85)
    norm = Normalize(*rng) if rng else None
    return plt, fig, ax, lo, hi, zf, norm


def _title(title, scale, parts):
    t = title or ", ".join(p["label"] for p in parts if p.get("label"))
    return t + (f"\n(displacements drawn {scale:g}x)" if scale != 1 else "")


def render_parts(path, parts, *, title: str = "", scale: float = 1.0, z_scale="auto",
               size=(7.5, 5.5), dpi: int = 110, view=(25, -60)) -> Path:
    """A still picture of ``parts`` (a part dict or a list of them; see the module doc).

    scale: displacement scale factor (drawn = ref + scale (points - ref)); z_scale: "auto" or a
    factor for the box's z axis; view: (elevation, azimuth) [deg]. Returns ``path``."""
    parts = [parts] if isinstance(parts, dict) else list(parts)
    plt, fig, ax, lo, hi, zf, norm = _figure([parts], scale, z_scale, size)
    mappable = _draw(ax, parts, scale, lo, hi, zf, norm, "viridis")
    ax.view_init(*view)
    if mappable is not None:
        fig.colorbar(mappable, cax=fig.add_axes([0.25, 0.11, 0.5, 0.025]), orientation="horizontal", label=_primary(parts))
    ax.set_title(_title(title, scale, parts), fontsize=11)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png", bbox_inches="tight")
    plt.close(fig)
    return Path(path)


def animate(path, frames, times=None, *, title: str = "", scale: float = 1.0, z_scale="auto", fps: int = 15,
            size=(6.4, 4.6), dpi: int = 70, view=(25, -60), zoom: float = 1.25) -> Path:
    """An animation of ``frames`` (a list of part lists, one per frame) at ``times`` (s, shown in
    the title). ``path`` ending in .gif: matplotlib's PillowWriter; .mp4: ffmpeg (ValueError if
    matplotlib finds no ffmpeg). Axis limits and colour range are fixed over all frames; zoom: of the
    3D box (matplotlib's set_box_aspect)."""
    path = Path(path)
    frames = [list(f) for f in frames]
    if not frames:
        raise ValueError("animate: no frames")
    from matplotlib import animation
    plt, fig, ax, lo, hi, zf, norm = _figure(frames, scale, z_scale, size)
    if path.suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif path.suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            plt.close(fig)
            raise ValueError("animate: mp4 needs ffmpeg on the PATH (none found); write a .gif instead")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        plt.close(fig)
        raise ValueError(f"animate: path must end in .gif or .mp4, got {path.name!r}")
    cbar = None
    with atomic_path(path) as tmp:
        with writer.saving(fig, tmp, dpi):
            for k, parts in enumerate(frames):
                mappable = _draw(ax, parts, scale, lo, hi, zf, norm, "viridis", zoom)
                ax.view_init(*view)
                if cbar is None and mappable is not None:
                    cbar = fig.colorbar(mappable, cax=fig.add_axes([0.25, 0.11, 0.5, 0.025]), orientation="horizontal",
                                        label=_primary(parts))
                when = f"t = {times[k]:.3f} s" if times is not None else f"frame {k}"
                ax.set_title(_title(title, scale, parts) + f"\n{when}", fontsize=10)
                writer.grab_frame()
    plt.close(fig)
    return path


def render_png(path, mesh, q, kernels=None, field: str = "pk2_stress", component: int = 0,
               title: str = "", *, scale: float = 1.0, z_scale="auto", others=()) -> Path:
    """A matplotlib picture of configuration ``q`` for docs: the corner-node triangulation in
    3D, coloured by a nodal field (``field`` from :func:`nodal_fields`, e.g. ``pk2_stress_top``,
    ``von_mises_top``, ``bending_moment``; ``component`` of a multi-component one, Voigt 0..5 =
    xx, yy, zz, yz, xz, xy; without ``kernels``: the displacement magnitude).

    scale: displacement scale factor (said in the title); z_scale: "auto" (the box's z axis
    drawn stretched by a round factor when the plate is much flatter than wide, said on the
    axis; tick labels stay true) or a factor; others: more parts (several bodies), e.g.
    :func:`~exudyn_ancf_tri.results.pictures.mesh_part` of other meshes or
    :func:`~exudyn_ancf_tri.multibody.model_output.model_parts` of a model. See :mod:`exudyn_ancf_tri.results.pictures`."""
    parts = [mesh_part(mesh, q, kernels, field, component)] + list(others)
    return render_parts(path, parts, title=title or f"{mesh.element.name}, {mesh.n_elements} elements",
                  scale=scale, z_scale=z_scale)
