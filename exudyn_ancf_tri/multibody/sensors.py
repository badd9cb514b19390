"""Sensors of a plate body, stored by Exudyn every output step: positions, shell results
(strain, stress, von Mises, resultants), energies, a VTU series of the body, and any user
function of the body's state.

Points are (3,) [m] on the straight mesh; ``chi`` in [-1, 1] is the thickness coordinate
(+1 top, -1 bottom surface). Values are in the local shell frame of the reference; strains
and stresses as [xx, yy, zz, yz, xz, xy] [-, Pa], resultants [N/m, N m/m, N/m], energies [J].
A node on the mid-surface uses Exudyn's ``SensorNode``; everything else is a
``SensorUserFunction`` that evaluates the element field exactly and counts its calls in the
body's ``times.n_sensor`` (for :func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic`'s
allocation check).

:class:`PlateSensors` is a mixin of :class:`~exudyn_ancf_tri.multibody.body.PlateBody`.
"""
from __future__ import annotations

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from exudyn_ancf_tri.core.materials.voigt import to_voigt
from exudyn_ancf_tri.multibody.arguments import as_point


class PlateSensors:
    """Sensors of a PlateBody (a mixin; it uses the body's ``mesh``, ``kernels``, ``mbs``,
    ``point_nodes``, ``times`` and :meth:`coordinates` / :meth:`energies`)."""

    def _locate_points(self, point, chi, average, element=None):
        point = as_point(point, "sensor point")
        hits = self.kernels.locate(point, chi=chi)
        if element is not None:
            hits = [h for h in hits if h[0] == element]
            if not hits:
                raise ValueError(f"element {element} does not contain point {list(point)}")
        if not average:
            hits = hits[:1]
        return np.array([h[0] for h in hits]), np.array([h[1] for h in hits])

    def add_position_sensor(self, point, chi: float = 0.0) -> int:
        """Sensor of the current position of a material point [m], stored every output step.
        A node on the mid-surface uses Exudyn's SensorNode; other points evaluate the
        element's field exactly."""
        point = as_point(point, "sensor point")
        if chi == 0.0:
            try:
                node = self.mesh.node_at(point)
                return self.mbs.AddSensor(ei.SensorNode(nodeNumber=self.point_nodes[node], storeInternal=True,
                                                        outputVariableType=exu.OutputVariableType.Position))
            except ValueError:
                pass
        mp = self.kernels.material_points(*self._locate_points(point, chi, average=False))

        def position(mbs, t, sensorNumbers, factors, configuration):
            return list(self.kernels.position_at(self.coordinates(configuration), mp)[0])
        return self.add_user_sensor(position)

    def add_strain_sensor(self, point, chi: float = 0.0, quantity: str = "strain", average: bool = True,
                          element: int | None = None) -> int:
        """Sensor of a shell result at the mid-surface point ``point`` (3,) of the straight mesh,
        in the local shell frame of the reference (x, y, z for a plate in the xy plane):

        - ``"strain"``: Green-Lagrange strain, ``"stress"``: 2nd Piola-Kirchhoff stress [Pa],
          both as [xx, yy, zz, yz, xz, xy] tensor components, at thickness coordinate ``chi``;
        - ``"von_mises"``: the von Mises stress [Pa] at ``chi``, one value: ``mbs.GetSensorValues``
          returns it as a float, ``GetSensorStoredData`` as one column after the time;
        - ``"resultants"``: [N_xx, N_yy, N_xy, M_xx, M_yy, M_xy, Q_x, Q_y] per unit length
          (N/m, N m/m, N/m), integrated through the thickness (3-point Gauss in chi; ``chi``
          is ignored).

        ``"strain"`` and ``"stress"`` give 6 values, ``"resultants"`` 8 (``GetSensorValues``: an
        array of that length).

        ``chi`` in [-1, 1]: +1 is the top surface (the side the reference normal points to,
        +z for a counter-clockwise mesh in the xy plane), 0 the mid-surface, -1 the bottom;
        the point lies chi h / 2 from the mid-surface (:mod:`~exudyn_ancf_tri.results.through_thickness`).
        ``average``: mean over all elements containing the point (the same for ANCF elements,
        which are continuous there; TNL/SNQ are not); ``element``: evaluate in that element only."""
        quantities = ("strain", "stress", "von_mises", "resultants")
        if quantity not in quantities:
            raise ValueError(f"quantity must be one of {quantities}, got {quantity!r}")
        if not -1.0 <= float(chi) <= 1.0:
            raise ValueError(f"chi must lie in [-1, 1] (+1 top, -1 bottom surface), got {chi!r}")
        if quantity == "resultants":
            from exudyn_ancf_tri.results.through_thickness import (point_resultant_points,
                                                                   resultants_from_stress)
            el, pts = self._locate_points(point, 0.0, average, element)
            el_g, pts_g, gp, gw = point_resultant_points(el, pts)
            mp = self.kernels.material_points(el_g, pts_g)
            h = self.mesh.thickness[el]

            def sensor(mbs, t, sensorNumbers, factors, configuration):
                S = self.kernels.stress_at(self.coordinates(configuration), mp).reshape(len(el), len(gp), 3, 3)
                return list(resultants_from_stress(S, gp, gw, h).mean(axis=0))
            return self.add_user_sensor(sensor)
        mp = self.kernels.material_points(*self._locate_points(point, chi, average, element))
        if quantity == "von_mises":
            from exudyn_ancf_tri.results.through_thickness import von_mises

            def sensor(mbs, t, sensorNumbers, factors, configuration):
                return [float(von_mises(self.kernels.stress_at(self.coordinates(configuration), mp)).mean())]
            return self.add_user_sensor(sensor)
        fn = self.kernels.strain_at if quantity == "strain" else self.kernels.stress_at

        def sensor(mbs, t, sensorNumbers, factors, configuration):
            return list(to_voigt(fn(self.coordinates(configuration), mp)).mean(axis=0))
        return self.add_user_sensor(sensor)

    def elements_at(self, point) -> list[int]:
        """Elements of the straight mesh that contain ``point``."""
        return [h[0] for h in self.kernels.locate(point)]

    def add_energy_sensor(self) -> int:
        """Sensor of [kinetic, gravity potential, strain] energy [J] of this body."""
        return self.add_user_sensor(lambda mbs, t, s, f, configuration: list(self.energies(configuration)))

    def add_vtu_output(self, folder, name: str = "plate", period: float = 0.0) -> int:
        """Write the deformed mesh with strain and stress fields as a VTU series for ParaView
        (``folder/name.pvd``), at the sensor output steps at least ``period`` [s] apart
        (0: every output step). Returns the sensor (its value: frames in the PVD). A solve that
        starts its time again starts the series again (a run, :mod:`~exudyn_ancf_tri.results.vtu`):
        after :func:`~exudyn_ancf_tri.multibody.solve.start_from_static` and ``solve_dynamic``,
        ``name.pvd`` holds the dynamic run from its t = 0 (the static equilibrium), and the static
        frames stay in ``name_run0.pvd``."""
        from exudyn_ancf_tri.results.vtu import VTUSeries
        series = VTUSeries(folder, name)

        def frame(mbs, t, sensorNumbers, factors, configuration):
            if series.due(t, period):
                series.write(t, self.mesh, self.coordinates(configuration), self.kernels)
            return [float(len(series.frames))]
        self.vtu_series = series
        return self.add_user_sensor(frame)

    def add_user_sensor(self, fn) -> int:
        """A ``SensorUserFunction`` of this body: ``fn(mbs, t, sensorNumbers, factors, configuration)``
        returns the list of values stored every output step (e.g. the body's
        :meth:`energies` with a rigid hub's). Its calls are counted for
        :func:`~exudyn_ancf_tri.multibody.solve.solve_dynamic`'s allocation check. Returns the sensor."""
        times = self.times

        def counted(mbs, t, sensorNumbers, factors, configuration):
            times.n_sensor += 1                      # for solve_dynamic's allocation check
            return fn(mbs, t, sensorNumbers, factors, configuration)
        return self.mbs.AddSensor(ei.SensorUserFunction(sensorNumbers=[], factors=[], sensorUserFunction=counted,
                                                        storeInternal=True, writeToFile=False))
