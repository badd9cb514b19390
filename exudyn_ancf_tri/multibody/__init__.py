"""The Exudyn side, the only layer importing exudyn: a plate mesh as one Exudyn body
(:func:`add_plate`, :class:`PlateBody`), connections to rigid bodies and between plates, loads,
damping, supports, initial conditions, modes, solving and whole-model output."""
from exudyn_ancf_tri.multibody.body import PlateBody, add_plate
from exudyn_ancf_tri.multibody.model_output import add_vtu_output, model_parts, solution_frames
from exudyn_ancf_tri.multibody.registry import plate_bodies
from exudyn_ancf_tri.multibody.solve import default_settings, solve_dynamic, solve_static, start_from_static
from exudyn_ancf_tri.multibody.connections import (add_clamp, add_hinge, add_prescribed_motion, add_weld,
                                                   constraint_reaction)
from exudyn_ancf_tri.multibody.damping import KelvinVoigtDamping, RayleighDamping
from exudyn_ancf_tri.multibody.reactions import add_reaction_sensor, reaction
from exudyn_ancf_tri.multibody.initial_conditions import (set_initial_coordinates, set_initial_velocities,
                                                          set_rigid_body_velocity)
from exudyn_ancf_tri.multibody.contact import Contact, add_contact
from exudyn_ancf_tri.multibody.explicit_step import explicit_step
from exudyn_ancf_tri.multibody.plate_contact import PlateContact, add_plate_contact
from exudyn_ancf_tri.multibody.loads import add_line_load, add_point_load, add_pressure, add_traction, load_vector
from exudyn_ancf_tri.multibody.modes import Modes, plate_modes
from exudyn_ancf_tri.multibody.supports import (clamped_coordinates, nodes_on_segment, nodes_where,
                                                rigid_diaphragm_coordinates, simply_supported_coordinates)

__all__ = ["PlateBody", "add_plate", "add_vtu_output", "default_settings", "model_parts", "plate_bodies",
           "solution_frames", "solve_dynamic", "solve_static", "start_from_static", "add_clamp", "add_hinge",
           "add_prescribed_motion", "add_weld", "constraint_reaction", "reaction", "add_reaction_sensor",
           "KelvinVoigtDamping", "RayleighDamping", "set_initial_coordinates", "set_initial_velocities",
           "set_rigid_body_velocity", "add_line_load",
           "add_point_load", "add_pressure", "add_traction", "load_vector", "Modes", "plate_modes", "clamped_coordinates",
           "nodes_on_segment", "nodes_where", "rigid_diaphragm_coordinates", "simply_supported_coordinates",
           "Contact", "add_contact", "PlateContact", "add_plate_contact", "explicit_step"]
