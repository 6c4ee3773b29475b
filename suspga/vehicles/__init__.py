"""Vehicle kinds, one module each: everything that differs between kinds of vehicle
lives in that kind's module (its parameters, MJCF elements, sensors, responses,
metrics, exact reference, log signals, plots and replay); :mod:`~suspga.vehicles.base`
holds what they share.

A new kind is one module here exporting ``KIND`` (a :class:`~suspga.vehicles.base.Kind`),
one MJCF folder ``mjcf/<name>/<name>.xml`` that declares
``<custom><text name="suspga_kind" data="<name>"/></custom>``, and its name in
:data:`MODULES` below.
"""

from __future__ import annotations

import importlib

from suspga.control import laws as control_laws
from suspga.vehicles import components
from suspga.vehicles.base import Kind, Parameter

MODULES = (
    "quarter_car",
    "half_car",
    "quarter_car_seat",
    "full_car",
    "quarter_car_linkage",
    "half_car_linkage",
    "full_car_linkage",
)  # the registering line

KINDS: dict[str, Kind] = {
    kind.name: kind
    for kind in (importlib.import_module(f"suspga.vehicles.{m}").KIND for m in MODULES)
}
DEFAULT_KIND = "quarter_car"  # an MJCF that declares no kind

# every kind's parameters and metrics, its corners' component ones included: a name
# means the same in every kind
ALL_PARAMETERS = {n: p for k in KINDS.values() for n, p in k.parameters.items()}
ALL_PARAMETERS |= {
    c.prefix + name: Parameter(c.prefix + name, c.prefix + name, unit, description, None)
    for k in KINDS.values()
    for c in k.corners
    for name, (unit, description) in components.COMPONENT_PARAMETERS.items()
}
ALL_UNITS = {n: u for k in KINDS.values() for n, u in k.metrics.items()}
ALL_UNITS |= {
    c.prefix + name: unit
    for k in KINDS.values()
    for c in k.corners
    for name, unit in components.METRICS.items()
}
# a controller's numbers and metrics (``suspga.control``), on every corner of every kind
ALL_PARAMETERS |= {
    c.prefix + name: Parameter(c.prefix + name, c.prefix + name, unit, description, None)
    for k in KINDS.values()
    for c in k.corners
    for name, (unit, description) in control_laws.CONTROL_PARAMETERS.items()
}
ALL_UNITS |= {
    c.prefix + name: unit
    for k in KINDS.values()
    for c in k.corners
    for name, unit in control_laws.METRICS.items()
}
