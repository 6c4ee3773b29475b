"""The 3D replay's drawing rules: small motion exaggerated by a stated factor, short
events held long enough to be seen, the road under every wheel from the first frame."""

from __future__ import annotations

import numpy as np
import pytest
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory

from suspga.log import scene
from suspga.roads.profile import RoadInput
from suspga.vehicles.base import Box, Rig, Spring


def rig(motion_m: float, nstep: int = 1000, airborne_at: int | None = None) -> Rig:
    t = np.arange(nstep) * 0.001
    z = 1.0 + motion_m * np.sin(2 * np.pi * t)
    x = 20.0 * t
    airborne = np.zeros(nstep, bool)
    if airborne_at is not None:
        airborne[airborne_at : airborne_at + 5] = True  # 5 ms off the road
    return Rig(
        boxes=(Box("body", (1.0, 1.0, 0.3), -0.15, x, z, 0.01 * np.sin(t)),),
        wheels=(("wheel", x, 0.3 + 0.5 * (z - 1.0)), ("rear_wheel", x - 2.7, 0.3 + 0 * z)),
        springs=(Spring(x, 0.3 + 0.5 * (z - 1.0), z - 0.15),),
        airborne={"wheel": airborne},
    )


def road(nstep: int = 1000, amplitude: float = 0.0) -> RoadInput:
    t = np.arange(nstep) * 0.001
    return RoadInput(
        time_s=t, distance_m=20.0 * t, elevation_m=amplitude * np.sin(t),
        velocity_mps=0 * t, timestep_s=0.001,
    )  # fmt: skip


def decoded(message):
    """A foxglove SDK message as the viewer reads it: its protobuf, decoded."""
    schema = message.get_schema()
    record = Schema(id=1, name=schema.name, encoding=schema.encoding, data=bytes(schema.data))
    return DecoderFactory().decoder_for("protobuf", record)(message.encode())


def frames(*args):
    return [(topic, t, decoded(m)) for topic, t, m in scene.frames(*args)]


@pytest.mark.parametrize(
    ("motion", "factor"),
    [(0.00099, 50), (0.0024, 20), (0.0049, 10), (0.024, 2), (0.03, 1), (0.5, 1)],
)
def test_small_motion_is_drawn_larger_by_a_round_factor(motion, factor):
    assert scene.exaggeration(rig(motion), [road()]) == factor


def test_the_exaggerated_rig_scales_heights_about_rest_and_angles():
    r = rig(0.002)
    big = scene.scaled(r, 20)
    body, drawn = r.boxes[0], big.boxes[0]
    np.testing.assert_allclose(drawn.z - drawn.z[0], 20 * (body.z - body.z[0]))
    np.testing.assert_allclose(drawn.pitch, 20 * body.pitch)
    np.testing.assert_array_equal(drawn.x, body.x)  # along the road as it is
    # the spring still joins the wheel to the body
    np.testing.assert_allclose(big.springs[0].high - drawn.z, r.springs[0].high - body.z)


def test_the_scene_says_its_factor_and_draws_the_road_under_every_wheel():
    messages = frames(rig(0.002), road(), 0)
    static = messages[0][2]
    texts = [t.text for e in static.entities for t in e.texts]
    assert texts == ["vertical motion x20"]
    line = next(e for e in static.entities if e.id == "road").lines[0]
    # the rear wheel stands 2.7 m behind the start at t = 0: the road reaches past it
    assert line.points[0].x <= -2.7 - scene.APPROACH_M + 1e-9
    big = frames(rig(0.5), road(), 0)[0][2]
    assert not [t for e in big.entities for t in e.texts]  # no label at x1


def test_a_lift_off_shorter_than_a_frame_is_drawn_for_a_quarter_second():
    # 5 ms off the road between two 50 Hz frames (at 300 and 320 ms)
    messages = frames(rig(0.03, airborne_at=305), road(), 0)
    moving = [m for topic, _, m in messages if topic == scene.MOVING]
    red = [
        i for i, m in enumerate(moving)
        for e in m.entities
        if e.id == "contact_wheel" and e.cylinders
    ]  # fmt: skip
    # frames every 20 ms: from the first after the event, for 250 ms after its start
    assert red[0] == 16 and len(red) == pytest.approx(scene.EVENT_HOLD_S / 0.02, abs=1)
    shell = next(e for e in moving[16].entities if e.id == "contact_wheel")
    assert len(shell.lines) == 2  # the gap on both faces of the wheel
