"""What this package keeps in an Exudyn ``mbs``, and what it asks of it about the others' items.

Exudyn gives every ``MainSystem`` a dict ``mbs.sys``; the multibody layer keeps there, under
the keys below, the Python objects it made, so that the solve wrappers find them again
(their callback counts for Exudyn's allocation check, the plate bodies for the static
support check, the model's VTU series):

    BODIES_KEY      list of PlateBody, in the order add_plate made them
    CONNECTORS_KEY  list of the clamp / hinge / prescribed-motion connectors
                    (connections.py's frame connectors, with their callback counts)
    SERIES_KEY      list of the whole-model VTU series (model_output.add_vtu_output)
    CONTACTS_KEY    list of the contacts (add_contact, add_plate_contact)

The other functions classify the items of ``mbs`` by what Exudyn says about them: rigid
bodies, and the objects that add algebraic equations.
"""
from __future__ import annotations

BODIES_KEY = "exudyn_ancf_tri_bodies"                  # mbs.sys entry: the PlateBodies of this mbs
CONNECTORS_KEY = "exudyn_ancf_tri_frame_connectors"    # mbs.sys entry: the frame connectors of this mbs
SERIES_KEY = "exudyn_ancf_tri_series"                  # mbs.sys entry: the model's VTU series


def register_body(mbs, body) -> None:
    """Keep ``body`` (a PlateBody) in ``mbs``, for :func:`plate_bodies` and the solve wrappers."""
    mbs.sys.setdefault(BODIES_KEY, []).append(body)


def plate_bodies(mbs) -> list:
    """The :class:`~exudyn_ancf_tri.multibody.body.PlateBody` objects :func:`~exudyn_ancf_tri.add_plate`
    added to ``mbs``, in order."""
    return list(mbs.sys.get(BODIES_KEY, []))


def register_frame_connector(mbs, connector) -> None:
    """Keep a frame connector (with ``n_constraint`` / ``n_jacobian`` callback counts) in ``mbs``."""
    mbs.sys.setdefault(CONNECTORS_KEY, []).append(connector)


def frame_connectors(mbs) -> list:
    """The frame connectors (clamps, hinges, prescribed motion) of ``mbs``, in order."""
    return list(mbs.sys.get(CONNECTORS_KEY, []))


def register_series(mbs, series) -> None:
    """Keep a whole-model VTU series in ``mbs`` (it lives as long as the model)."""
    mbs.sys.setdefault(SERIES_KEY, []).append(series)


def rigid_bodies(mbs) -> list[int]:
    """Object numbers of the rigid bodies and mass points of ``mbs``."""
    return [i for i in range(mbs.systemData.NumberOfObjects())
            if any(w in str(mbs.GetObject(i)["objectType"]) for w in ("RigidBody", "MassPoint"))]


def constraint_objects(mbs) -> list[int]:
    """Objects of ``mbs`` that add algebraic equations (Lagrange multipliers): joints,
    CoordinateConstraints (``fix_coordinates``, seam ties, ground clamps), ConnectorCoordinateVector
    (clamps, hinges, welds, prescribed motion), whatever their type name. Asked of Exudyn after
    ``Assemble`` (each object's algebraic coordinates, ``GetObjectLTGAE``; Euler-parameter nodes'
    own equation is a node's, not an object's); before it, by type name: Joint, Constraint and
    Connector objects other than springs and dampers."""
    sd = mbs.systemData
    if mbs.systemIsConsistent:
        return [i for i in range(sd.NumberOfObjects()) if len(sd.GetObjectLTGAE(i))]
    def algebraic(kind: str) -> bool:
        return ("Joint" in kind or "Constraint" in kind
                or kind in ("ConnectorCoordinate", "ConnectorCoordinateVector", "ConnectorDistance"))
    return [i for i in range(sd.NumberOfObjects()) if algebraic(str(mbs.GetObject(i)["objectType"]))]


CONTACTS_KEY = "exudyn_ancf_tri_contacts"              # mbs.sys entry: the contacts (add_contact, add_plate_contact)


def register_contact(mbs, contact) -> None:
    """Keep a contact (a Contact or PlateContact, with its ``bodies``) in ``mbs``, for the solve
    wrappers' Newton tolerance (:mod:`~exudyn_ancf_tri.multibody.contact_tolerance`)."""
    mbs.sys.setdefault(CONTACTS_KEY, []).append(contact)


def contacts(mbs) -> list:
    """The contacts added to ``mbs``, in order."""
    return list(mbs.sys.get(CONTACTS_KEY, []))
