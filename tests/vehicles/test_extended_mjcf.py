"""A body a user adds to a kind's MJCF is carried by the tyres: an engine on a stiff mount
under the body against the same car with the engine merged into the body.

The engine sits at the body's centre of mass on a vertical slide (1e9 N/m, 2e4 N.s/m,
as stiff as a rubber-mounted block is to the ride) with negligible rotational inertia,
so the merged twin is the body with the engine's mass added: the body moves the same
and every tyre carries the same dynamic load. A tyre load balanced from the kind's own
bodies' momentum (body and wheels only) would miss the engine's share."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import suspga
from tests.conftest import ROOT

ENGINE_KG = 150.0
SPRUNG_KG = 1500.0
# metrics the twins do not share: frequencies and the roll gradient come from the
# scenario's masses (the body's, without the engine), the jerk shows the mount's mode
UNMATCHED = ("freq", "roll_gradient", "jerk", "objective")
# kind -> (the body carrying the engine, its mass key under vehicle:, design genes)
CASES = {
    "quarter_car": ("sprung", "sprung_mass", {"ks": [60000, 150000], "cs": [5000, 15000]}),
    "quarter_car_seat": ("sprung", "sprung_mass", {"ks": [60000, 150000], "cs": [5000, 15000]}),
    "half_car": (
        "chassis",
        "sprung_mass",
        {
            g: [15000, 80000] if g.startswith("ks") else [1000, 8000]
            for g in ("ks_f", "cs_f", "ks_r", "cs_r")
        },
    ),
    "full_car": (
        "chassis",
        "sprung_mass",
        {
            g: [10000, 40000] if g.startswith("ks") else [1000, 6000]
            for g in ("ks_f", "cs_f", "ks_r", "cs_r")
        },
    ),
}


def with_engine(kind: str, body: str, folder: Path) -> Path:
    """The kind's shipped MJCF with an engine body on a mount inside ``body``."""
    source = ROOT / "mjcf" / kind / f"{kind}.xml"
    tree = ET.parse(source)
    parent = next(b for b in tree.iter("body") if b.get("name") == body)
    engine = ET.SubElement(parent, "body", name="engine", pos="0 0 0")
    ET.SubElement(
        engine,
        "joint",
        name="engine_mount",
        type="slide",
        axis="0 0 1",
        stiffness="1e9",
        damping="2e4",
    )
    ET.SubElement(
        engine, "inertial", pos="0 0 0", mass=str(ENGINE_KG), diaginertia="1e-3 1e-3 1e-3"
    )
    path = folder / f"{kind}_engine.xml"
    tree.write(path)
    return path


def scenario(kind: str, model: str, sprung_kg: float, genes: dict) -> suspga.Scenario:
    """ISO 8608 class C at 20 m/s, 0.2 ms (two wheel paths for the full car)."""
    road = {"kind": "iso8608", "class": "C", "length": 30.0, "spacing": 0.1, "seed": 3}
    if kind == "full_car":
        road["tracks"] = {"width": 1.56, "coherence": "isotropic"}
    return suspga.load(
        {
            "name": f"engine-{kind}",
            "vehicle": {"model": model, CASES[kind][1]: sprung_kg},
            "road": road,
            "speed": 20.0,
            "simulation": {"timestep": 0.0002},
            "design": genes,
        }
    )


@pytest.mark.parametrize("kind", sorted(CASES))
def test_an_engine_on_mounts_loads_the_tyres_as_the_merged_body_does(kind, tmp_path):
    body, _, genes = CASES[kind]
    extended = scenario(kind, str(with_engine(kind, body, tmp_path)), SPRUNG_KG - ENGINE_KG, genes)
    merged = scenario(kind, kind, SPRUNG_KG, genes)
    design = {g: float(np.mean(b)) for g, b in genes.items()}
    [a], [b] = suspga.simulate(extended, [design]), suspga.simulate(merged, [design])
    assert a.failure is None and b.failure is None
    tyre = [m for m in a.metrics if "tire_load" in m]
    assert tyre, "every kind reports a tyre load"
    for name in tyre:  # what a balance of the kind's own bodies missed by 9 %
        assert a.metrics[name] == pytest.approx(b.metrics[name], rel=1e-3), name
    for name, value in b.metrics.items():
        if name in tyre or any(word in name for word in UNMATCHED):
            continue
        assert a.metrics[name] == pytest.approx(value, rel=5e-3), name
