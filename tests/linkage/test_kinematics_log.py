"""``suspga kinematics --log``: the sweep as an MCAP log read back with its CRCs, the
linkage it draws rigid and where the sweep puts it, its report and layout, and a log
path it cannot write (one line, exit 2, nothing written)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from suspga.linkage.hardpoints import load
from suspga.log.linkage import LINKS, TOPIC, chassis_points
from suspga.log.reader import read_log
from tests.conftest import assert_png, run_cli
from tests.linkage.test_geometry import FILES
from tests.log.test_viewer_compat import viewer_schema_problems

STEPS = 9


def sweep_log(template: str, tmp_path, *extra: str) -> tuple[dict, object]:
    log = tmp_path / f"{template}.mcap"
    status, out, err = run_cli(
        ["kinematics", str(FILES[template]), "--steps", str(STEPS), "--json", "--log", str(log),
         *extra]
    )  # fmt: skip
    assert status == 0, err
    return json.loads(out), log


def scene_frames(log) -> list[dict[str, list[np.ndarray]]]:
    """Per ``/scene`` message: entity id -> its first line's points (n, 3) or the
    wheel's centre, read with the protobuf decoder the viewer uses."""
    frames = []
    with log.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()], validate_crcs=True)
        for *_, update in reader.iter_decoded_messages(topics=["/scene"]):
            entities = {}
            for e in update.entities:
                if e.lines:
                    entities[e.id] = np.array([[p.x, p.y, p.z] for p in e.lines[0].points])
                if e.cylinders:
                    c = e.cylinders[0].pose.position
                    entities[e.id] = np.array([[c.x, c.y, c.z]])
            frames.append(entities)
    return frames


@pytest.mark.parametrize("template", sorted(FILES))
def test_the_log_holds_the_sweep_and_draws_a_rigid_linkage_where_it_moved(template, tmp_path):
    got, log = sweep_log(template, tmp_path, "--tyre-radius", "0.45")
    record = read_log(log)
    assert record.complete and record.is_kinematics
    assert record.counts == {TOPIC: STEPS, "/scene": STEPS, "/scene/static": 1, "/tf": 1}
    for key in ("travel_m", "camber_deg", "toe_deg", "motion_ratio", "roll_centre_height_m"):
        assert [row[key] for row in record.kinematics] == got[key], key
    assert record.kinematics[0]["bump_steer_deg_per_m"] == got["bump_steer_deg_per_m"]
    frames = scene_frames(log)
    h = load(FILES[template])
    fixed = {name: h.points[name] for name in chassis_points(h)}
    for link, names in LINKS[template].items():
        lengths = np.array([np.linalg.norm(np.diff(f[link], axis=0), axis=1) for f in frames])
        # a rigid link: its drawn sides keep their lengths over the whole sweep (a strut's
        # is its length, which the sweep changes: the spring's own)
        if link != "strut":
            np.testing.assert_allclose(lengths, lengths[:1].repeat(STEPS, 0), atol=2e-6)
        for i, name in enumerate(names):
            if name in fixed:
                np.testing.assert_allclose(frames[0][link][i], fixed[name], atol=1e-12)
    # the wheel where the sweep put it: its centre's height is the design's plus the travel
    heights = np.array([f["wheel"][0, 2] for f in frames])
    np.testing.assert_allclose(heights - h.points["wheel_centre"][2], got["travel_m"], atol=1e-6)
    # the spring's coil from its top to its bottom: its length the sweep's spring length
    coil = np.array([np.linalg.norm(f["spring"][-1] - f["spring"][0]) for f in frames])
    np.testing.assert_allclose(coil, got["spring_length_m"], atol=1e-9)


def test_its_report_and_layout_show_the_curves(tmp_path):
    got, log = sweep_log("double_wishbone", tmp_path)
    status, out, err = run_cli(["report", str(log), "--json", "--out", str(tmp_path / "r")])
    assert status == 0, err
    summary = json.loads(out)
    assert summary["template"] == "double_wishbone" and summary["travels"] == STEPS
    assert summary["camber_gain_deg_per_m"] == got["camber_gain_deg_per_m"]
    assert_png(tmp_path / "r" / "kinematics.png")
    layout_path = tmp_path / "layout.json"
    status, _, err = run_cli(["layout", "--for", str(log), "--out", str(layout_path)])
    assert status == 0, err
    config = json.loads(layout_path.read_text())["configById"]
    plots = [v for k, v in config.items() if k.startswith("Plot!")]
    paths = {p["value"] for plot in plots for p in plot["paths"]}
    assert f"{TOPIC}.camber_deg" in paths and f"{TOPIC}.motion_ratio" in paths
    # no tyre radius given: no roll-centre plot of fields the log lacks
    assert not any("roll_centre" in p for p in paths)
    assert all(p["xAxisPath"]["value"] == f"{TOPIC}.travel_m" for p in plots)
    assert all(v.get("foxglovePanelTitle") for v in config.values())
    with log.open("rb") as f:
        reader = make_reader(f)
        for schema in reader.get_summary().schemas.values():
            if schema.encoding == "jsonschema":
                assert viewer_schema_problems(json.loads(schema.data)) == [], schema.name


def test_a_log_it_cannot_write_is_one_line_and_exit_2(tmp_path):
    log = tmp_path / "missing" / "k.mcap"
    status, out, err = run_cli(["kinematics", str(FILES["macpherson"]), "--log", str(log)])
    assert status == 2 and not out
    assert err.startswith("suspga: error: ") and err.count("\n") == 1 and "--log" in err, err
    assert list(tmp_path.iterdir()) == []


def test_an_existing_log_is_never_overwritten(tmp_path):
    log = tmp_path / "k.mcap"
    log.write_bytes(b"a user's file")
    status, out, err = run_cli(["kinematics", str(FILES["macpherson"]), "--log", str(log)])
    assert status == 2 and not out and "exists" in err and err.count("\n") == 1, err
    assert log.read_bytes() == b"a user's file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.mcap"]
