"""A square plate with a hole, meshed by gmsh, swinging from two corners; VTU output for ParaView.

The mesh (models/meshes/plate_with_hole.msh, 1 x 1 m, hole of radius 0.2 m, 223
triangles) was made by models/make_plate_with_hole.py with gmsh's Python API and is
read with meshio. Supports: spherical joints at A1 = (0, 0, 0) and A2 = (0, 1, 0);
gravity -z; any triangle element. Writes a VTU series (displacement, strain and stress
fields) and a JSON with the tip B = (1, 0, 0) history.

    python models/plate_with_hole.py --element TN2 --end-time 0.5 --vtk results/hole
"""
from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import exudyn as exu

from exudyn_ancf_tri import add_plate, read_mesh
from models import common

MESH = Path(__file__).resolve().parent / "meshes" / "plate_with_hole.msh"


def build(args, mbs=None) -> common.Run:
    if mbs is None:
        mbs = exu.SystemContainer().AddSystem()
    mesh = read_mesh(args.mesh, args.element, args.thickness)
    body = add_plate(mbs, mesh, common.material(args), gravity=common.GRAVITY,
                     locking_warning=False)             # the paper's element and law, as Sec. 9.3
    body.add_revolute_support([0, 0, 0], [0, 1, 0])
    sensors = {"B": body.add_position_sensor([1, 0, 0]), "energy": body.add_energy_sensor()}
    if args.vtk:
        sensors["vtu_frames"] = body.add_vtu_output(args.vtk, "plate_with_hole", period=args.vtk_period)
    mbs.Assemble()
    meta = dict(model="plate_with_hole", element=mesh.element.name, mesh=f"{Path(args.mesh).name}, "
                f"{mesh.n_elements} triangles", coordinates=mesh.n_coordinates, solver=args.solver,
                step=args.step, spectral_radius=args.spectral_radius, end_time=args.end_time, vtk=args.vtk)
    run = common.Run(mbs, sensors, meta)
    run.body = body
    return run


def main(argv=None):
    ap = common.parser(__doc__.split("\n")[0], element="TN2", end_time=0.5)
    ap.add_argument("--mesh", default=str(MESH), help="mesh file meshio can read")
    ap.add_argument("--vtk", default="plate_with_hole_vtu", help="folder for the VTU series ('' for none)")
    ap.add_argument("--vtk-period", type=float, default=0.02, help="time between VTU frames [s]")
    args = ap.parse_args(argv)
    if args.plot is None:
        args.plot = "plate_with_hole.png"
    run = build(args)
    plot, args.plot = args.plot, None            # the common history plot does not fit; draw the mesh
    res = common.simulate(run, args)
    from exudyn_ancf_tri import render_png
    body = run.body
    render_png(plot, body.mesh, body.coordinates(), body.kernels, title=f"{run.meta['element']} plate with a hole "
               f"at t = {res['t'][-1]:.2f} s (sigma_xx, PK2)")
    print(f"{run.meta['element']} {run.meta['mesh']}: B at t = {res['t'][-1]:.3f} s: {res['B'][-1].round(4).tolist()}; "
          f"wall {res['meta']['wall_time_s']:.1f} s; VTU series {args.vtk or '-'}; picture {plot}")
    return res


if __name__ == "__main__":
    common.run_script(main)
