"""When the end effector is in contact: the trace's `/contact/inside`, which aic-sim writes as 1
while the penetration δ into the surface is > 0 (`ContactForce::inside`,
lib/environment/include/aic/environment/contact.hpp), the contact that the C++ summary's
contact metrics (`contact_fraction`, ...) count, for the unilateral and the bilateral law alike.
A non-zero force is not the rule: the bilateral law's force is non-zero off the surface too,
and the unilateral law's damper can cancel its spring inside it. The rule lives in C++ only;
traces of format versions 1 and 2 do not hold the flag."""

import numpy


def trace_inside(trace, where="trace"):
    """In contact at each logged sample of an open h5py.File: a boolean array. Raises
    ValueError, naming `where`, for a trace without `/contact/inside`."""
    if "/contact/inside" not in trace:
        version = trace.attrs.get("format_version", "unknown")
        raise ValueError(f"{where}: no /contact/inside dataset (a trace of format version "
                         f"{version}; version 3 holds it): run its scenario again with this "
                         f"build's aic-sim")
    return numpy.asarray(trace["/contact/inside"][()]) > 0.5
