"""The shipped octocopter URDF: it parses, matches the vehicle file, and `/tf` moves its joints."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from firmware_model import Effectiveness
from octogcs.dialect import mavlink
from octogcs.model3d import FrameGeometry, octocopter_urdf, shipped_urdf
from octogcs.recorder import FoxgloveBridge
from sitl.vehicle_file import default_vehicle_path, load_vehicle

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_model3d")

_SHIPPED = Path(__file__).parents[2] / "octogcs" / "model3d" / "octocopter.urdf"


@pytest.fixture(scope="module")
def robot() -> yourdfpy.URDF:
    return yourdfpy.URDF.load(str(_SHIPPED), load_meshes=False)


def test_shipped_urdf_is_what_the_generator_makes_from_the_vehicle_file() -> None:
    geometry = FrameGeometry.from_vehicle_file(default_vehicle_path())
    assert shipped_urdf() == octocopter_urdf(geometry) == _SHIPPED.read_text()


def test_urdf_joints_sit_where_the_firmware_puts_the_hinges(robot: yourdfpy.URDF) -> None:
    eff = Effectiveness.from_geometry(load_vehicle().geometry)
    assert robot.actuated_joint_names == [f"unit_{i}_hinge" for i in range(1, 5)]
    for index, name in enumerate(robot.actuated_joint_names):
        joint = robot.joint_map[name]
        np.testing.assert_allclose(joint.origin[:3, 3], eff.joint_pos_m[index], atol=1e-9)
        np.testing.assert_allclose(joint.axis, eff.arm_axis[index], atol=1e-9)


def test_urdf_has_a_cross_frame_four_units_and_eight_rotors(robot: yourdfpy.URDF) -> None:
    assert set(robot.link_map) == {"body", "unit_1", "unit_2", "unit_3", "unit_4"}
    discs = [
        visual
        for link in robot.link_map.values()
        for visual in link.visuals
        if visual.geometry.cylinder is not None
    ]
    assert len(discs) == 8
    lever_m = load_vehicle().geometry.lever_half_length_m
    for name in ("unit_1", "unit_2", "unit_3", "unit_4"):
        offsets = [v.origin[:3, 3] for v in robot.link_map[name].visuals if v.geometry.cylinder]
        assert [np.hypot(o[0], o[1]) for o in offsets] == pytest.approx([lever_m, lever_m])


def _step(tilt_rad: list[float]) -> object:
    zeros4, zeros3 = [0.0] * 4, [0.0] * 3
    return mavlink.MAVLink_octo_control_step_message(
        0, [1.0, 0, 0, 0], zeros3, [1.0, 0, 0, 0], zeros3, [0.0] * 6, [0.0, 0.0],
        zeros4, zeros4, tilt_rad, [0.0] * 8, 0.0, 0, 0, 0, 255,
    )  # fmt: skip


def _matrix(transform: dict[str, dict[str, float]]) -> np.ndarray:
    q, t = transform["rotation"], transform["translation"]
    x, y, z, w = q["x"], q["y"], q["z"], q["w"]
    matrix = np.eye(4)
    matrix[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    matrix[:3, 3] = [t["x"], t["y"], t["z"]]
    return matrix


def test_tf_unit_frames_are_the_urdf_joints_at_the_measured_tilt(robot: yourdfpy.URDF) -> None:
    tilt_rad = [math.radians(a) for a in (63.0, -10.0, -82.0, 5.0)]
    transforms = [
        data for topic, data in FoxgloveBridge().convert(_step(tilt_rad), 10**9) if topic == "/tf"
    ]
    by_child = {t["child_frame_id"]: t for t in transforms}
    robot.update_cfg(dict(zip(robot.actuated_joint_names, tilt_rad, strict=True)))
    for name in robot.actuated_joint_names:
        joint = robot.joint_map[name]
        published = by_child[joint.child]
        assert published["parent_frame_id"] == joint.parent == "body"
        expected = robot.get_transform(frame_to=joint.child, frame_from=joint.parent)
        np.testing.assert_allclose(_matrix(published), expected, atol=1e-9)


def test_a_tilted_unit_turns_its_thrust_as_the_paper_says(robot: yourdfpy.URDF) -> None:
    """d_i = sin α s_i − cos α e_z (docs/physics.md): unit 1 at +63° leans its thrust to −x."""
    alpha = math.radians(63.0)
    transforms = [
        data
        for topic, data in FoxgloveBridge().convert(_step([alpha, 0, 0, 0]), 10**9)
        if topic == "/tf"
    ]
    unit_1 = _matrix(next(t for t in transforms if t["child_frame_id"] == "unit_1"))
    thrust = unit_1[:3, :3] @ [0.0, 0.0, -1.0]
    np.testing.assert_allclose(thrust, [-math.sin(alpha), 0.0, -math.cos(alpha)], atol=1e-12)
