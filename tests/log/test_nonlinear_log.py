"""A nonlinear car's log: its components travel with it, its responses carry the
damper, its velocity and the total tyre force as MuJoCo measured them, the replay
marks the wheel off the road and an engaged stop, the report draws the dyno curve."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga.log.reader import read_log
from suspga.vehicles.components import Fitted
from tests.conftest import assert_layout_fits, assert_png, optimize_and_report, pothole_mapping


def test_a_pothole_run_logs_replays_and_reports_its_components(tmp_path):
    data = pothole_mapping()
    data["ga"] = {"population": 6, "generations": 3, "seed": 2}
    payload, log, _ = optimize_and_report(tmp_path, data)
    record = read_log(log)
    kind = record.kind
    assert dict(kind.components)[""].lift_off and "bump_low" in kind.parameters
    best = record.responses["best"]
    # the logged damper force is the damper's curve at the logged velocity
    genes = record.response_genes["best"]
    params = {**data["vehicle"]["damper"], **genes, "cs": 0.0, "ks": genes["ks"]}
    spec = dict(kind.components)[""]
    expected = Fitted(spec, params).damper_force(np.asarray(best["susp_vel"]))
    np.testing.assert_allclose(best["damper_force"], expected, rtol=1e-9, atol=1e-6)
    # the spring carries the body at rest; the stops push by their rate beyond clearance
    spring, stop, travel = (np.asarray(best[k]) for k in ("spring_force", "stop_force", "travel"))
    assert spring[0] == pytest.approx(data["vehicle"]["sprung_mass"] * 9.81, rel=1e-9)
    bump, rebound = data["vehicle"]["bump_stop"], data["vehicle"]["rebound_stop"]
    expected_stop = bump["stiffness"] * np.maximum(-bump["clearance"] - travel, 0.0) - rebound[
        "stiffness"
    ] * np.maximum(travel - rebound["clearance"], 0.0)
    np.testing.assert_allclose(stop, expected_stop, rtol=1e-9, atol=1e-6)
    assert np.any(stop > 0)  # it hit the bump stop
    tyre = np.asarray(best["tire_load"])
    assert tyre.min() >= 0.0 and np.any(tyre == 0.0)  # it left the road; it never pulled
    assert payload["metrics"]["airborne_time_s"] > 0
    # the report draws the dyno view and the total tyre force
    assert_png(tmp_path / "report" / "dyno.png")
    assert_png(tmp_path / "report" / "tire_load.png")
    layout = assert_layout_fits(log, tmp_path / "layout.json", ["--for", str(log)])
    assert layout["configById"]["Plot!dyno"]["xAxisPath"]["value"].endswith(".susp_vel")
    # the replay: a red gap under the wheel while it flies, a red spring on a stop
    colours = {"contact_wheel": set(), "spring_0": set()}
    with log.open("rb") as handle:
        reader = make_reader(handle, validate_crcs=True, decoder_factories=[DecoderFactory()])
        for _, _, _, update in reader.iter_decoded_messages(topics=["/scene"]):
            for entity in update.entities:
                if entity.id in colours:
                    c = entity.lines[0].color
                    colours[entity.id].add((round(c.r, 2), round(c.g, 2), round(c.b, 2)))
    assert (0.9, 0.1, 0.1) in colours["contact_wheel"] and len(colours["contact_wheel"]) == 2
    assert (0.85, 0.1, 0.1) in colours["spring_0"] and len(colours["spring_0"]) == 2
