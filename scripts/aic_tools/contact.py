"""When the end effector is in contact, by the rule of the C++ summary
(lib/environment/include/aic/environment/contact.hpp, `ContactForce::inside`, which
`contact_fraction` and the other contact metrics of /summary count): the penetration δ into the
surface is > 0, for the unilateral and the bilateral law alike. A non-zero force is not the
rule: the bilateral law's force is non-zero off the surface too, and the unilateral law's damper
can cancel its spring inside it.

The ring: δ = ‖x − x_o‖ − ρ_e (none at the centre, where the normal is undefined); the wall:
δ = nᵀ(x − point), n the normal normalised as the loader does. Free space: never."""

import numpy

from . import yamlio

CENTRE = 1e-12  # m: closer to the ring's centre than this, no contact (as contact.hpp)


def environment_of(scenario_text, where):
    """The `environment` section of a resolved scenario (a trace's `scenario` attribute)."""
    tree = yamlio.loads(scenario_text, where)
    environment = tree.get("environment") if isinstance(tree, dict) else None
    return environment if isinstance(environment, dict) else {"type": "free"}


def penetration(environment, positions):
    """δ at each row of `positions` (N×2, m); NaN where it is undefined (the ring's centre)
    and -inf in free space."""
    x = numpy.asarray(positions, dtype=numpy.float64)
    kind = environment.get("type")
    if kind == "ring":
        r = numpy.linalg.norm(x - numpy.asarray(environment["center"], dtype=numpy.float64),
                              axis=1)
        return numpy.where(r < CENTRE, numpy.nan, r - float(environment["radius"]))
    if kind == "wall":
        normal = numpy.asarray(environment["normal"], dtype=numpy.float64)
        normal = normal / numpy.sqrt(normal @ normal)
        return (x - numpy.asarray(environment["point"], dtype=numpy.float64)) @ normal
    if kind == "free":
        return numpy.full(x.shape[0], -numpy.inf)
    raise ValueError(f"environment.type {kind!r}: not one of free, ring, wall")


def inside(environment, positions):
    """In contact (δ > 0) at each row of `positions`: a boolean array."""
    delta = penetration(environment, positions)
    return numpy.nan_to_num(delta, nan=0.0) > 0.0


def trace_inside(trace, where="trace"):
    """In contact at each logged sample of an open h5py.File: from its /task/position and the
    environment of its `scenario` attribute."""
    scenario = trace.attrs.get("scenario", "")
    scenario = scenario.decode() if isinstance(scenario, bytes) else str(scenario)
    return inside(environment_of(scenario, where), trace["/task/position"][()])
