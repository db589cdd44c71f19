"""The world's rules the paper reads two ways (mrbench/sim/rules.py), checked by hand:
who a robot–robot contact is charged to, the clockwise restart, the island's colour, and
Chainer's pooling."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest
import torch

from mrbench.config import ConfigError, compose
from mrbench.env.multi_robot import MultiRobotEnv
from mrbench.learn.network import QNetwork
from mrbench.sim import optics
from mrbench.sim.arena import Arena
from mrbench.sim.scene import AHEAD_BLOCKED, Scene
from tests.conftest import NOISE_OFF, scene_builder

TOP = 0.6  # the top straight's centre line (y); clockwise there is +x


@pytest.fixture
def maker_at() -> Iterator:
    """Worlds with `robots.contact=maker`, placed by hand, noise off."""
    build, made = scene_builder(compose([*NOISE_OFF, "robots.contact=maker"]))
    yield build
    for scene in made:
        scene.close()


# --- who a contact is charged to --------------------------------------------------------
# Wrong implementations each case catches: charging both (the first world's rule), charging
# the robot in front (the fixed order slow, fast_1, …), undoing the partner's move too.


def test_a_rear_end_is_charged_to_the_robot_behind(maker_at) -> None:
    # fast_1 0.23 m behind slow: 0.048 forward → 0.182 from where slow stood (< 0.22);
    # slow's 0.024 forward takes it away from fast_1.
    scene = maker_at([(0.0, TOP, 0.0), (-0.23, TOP, 0.0)], ["slow", "fast_1"])
    assert scene.step(np.array([0, 0]), None) == [None, "robot"]
    assert scene.contacts == [(0, 1, (1,))]
    np.testing.assert_allclose(scene.poses[:, 0], [0.024, -0.23])  # slow's move stands


def test_a_side_contact_is_charged_to_the_robot_that_turned_in(maker_at) -> None:
    # abreast 0.23 m apart; fast_1 (above) heads 20° toward fast_2, which goes straight on
    yaw = math.radians(-20)
    scene = maker_at([(0.0, TOP + 0.115, yaw), (0.0, TOP - 0.115, 0.0)], ["fast_1", "fast_2"])
    assert scene.step(np.array([0, 0]), None) == ["robot", None]
    assert scene.contacts == [(0, 1, (0,))]


def test_a_head_on_contact_is_charged_to_both(maker_at) -> None:
    # 0.26 m apart head on: each move alone leaves 0.212 m (< 0.22)
    scene = maker_at([(-0.13, TOP, 0.0), (0.13, TOP, math.pi)], ["fast_1", "fast_2"])
    assert scene.step(np.array([0, 0]), None) == ["robot", "robot"]
    assert scene.contacts == [(0, 1, (0, 1))]


def test_a_move_alone_into_where_the_other_stood_decides_before_closing_in(maker_at) -> None:
    """fast_2 drives into where fast_1 stood (0.21 m from it, < 0.22); fast_1 sidesteps up
    and a little toward it, which closes the gap but alone would leave 0.265 m to where
    fast_2 stood. Only fast_2 made the contact. Fails on a rule that charges every robot
    that closed in (both here), skipping the move-alone test."""
    scene = maker_at([(0.0, TOP, 0.0), (0.27, TOP, math.pi)], ["fast_1", "fast_2"])
    final = np.array([(0.01, TOP + 0.05, 0.0), (0.21, TOP, math.pi)])
    assert np.linalg.norm(final[0, :2] - final[1, :2]) < 0.22  # they touch
    assert scene._makers(0, 1, final, np.array([False, False])) == (1,)


def test_under_both_the_rear_end_charges_both_and_still_names_its_maker(first_at) -> None:
    scene = first_at([(0.0, TOP, 0.0), (-0.23, TOP, 0.0)], ["slow", "fast_1"])
    assert scene.step(np.array([0, 0]), None) == ["robot", "robot"]
    assert scene.contacts == [(0, 1, (1,))]


def test_in_training_only_the_maker_gets_d_and_restarts() -> None:
    cfg = compose([*NOISE_OFF, "robots.contact=maker"])
    env = MultiRobotEnv(cfg, mode="train", agents=["slow", "fast_1"])
    try:
        env.reset(seed=0)
        env.scene.place(np.array([(0.0, TOP, 0.0), (-0.23, TOP, 0.0)]))
        _, rewards, _, _, infos = env.step({"slow": 0, "fast_1": 0})
        assert rewards["fast_1"] == cfg.reward.collision
        assert rewards["slow"] != cfg.reward.collision
        assert infos["fast_1"]["made"] == ("slow",) and infos["slow"]["made"] == ()
        assert infos["slow"]["touched"] == ("fast_1",)
        # fast_1 backed up 0.10 m from where it stood; slow drove on
        assert infos["fast_1"]["pose"][0] == pytest.approx(-0.33, abs=1e-3)
        assert infos["slow"]["pose"][0] == pytest.approx(0.024)
    finally:
        env.close()


# --- the clockwise restart --------------------------------------------------------------


def _clockwise_tangent(arena: Arena, x: float, y: float) -> float:
    """The clockwise direction round the island at (x, y): perpendicular to the line from
    the island's nearest point, turned clockwise (along a straight: the straight)."""
    bx, by = arena.island
    qx, qy = min(max(x, -bx), bx), min(max(y, -by), by)
    return math.atan2(-(x - qx), y - qy)


def _restarts(turn: str, camera: str, points: int) -> np.ndarray:
    """Degrees between the heading after a restart and the clockwise tangent, from 24
    headings at `points` places along the ring × 3 across the corridor."""
    cfg = compose([f"robots.restart.turn={turn}", f"camera={camera}"])
    arena = Arena.from_config(cfg.arena)
    scene = Scene(arena, cfg.robots, cfg.camera, ["slow"])
    off = []
    try:
        for s in np.linspace(0, arena.length, points, endpoint=False):
            x, y, yaw = arena.centre_pose(float(s))
            for lateral in (-0.25, 0.0, 0.25):  # toward the outer wall is +
                px, py = x - lateral * math.sin(yaw), y + lateral * math.cos(yaw)
                for heading in np.linspace(-math.pi, math.pi, 24, endpoint=False):
                    scene.place(np.array([[px, py, heading]]))
                    scene.restart(0)
                    hx, hy, h = scene.poses[0]
                    d = h - _clockwise_tangent(arena, hx, hy)
                    off.append(math.degrees((d + math.pi) % (2 * math.pi) - math.pi))
    finally:
        scene.close()
    return np.abs(np.array(off))


def test_the_clockwise_restart_heads_clockwise_from_every_heading() -> None:
    off = _restarts("clockwise", "raycast", 34)  # 2,448 restarts; 36 headings apart ≈ 0.2 m
    # Measured: 2,442 within 90° of the clockwise tangent; the other 6 face the island at
    # exactly 90°, beside its ends, where the island shows on both halves at every step.
    assert np.mean(off < 90) >= 0.99
    assert off.max() <= 90 + 1e-6
    # The first world's rule turns round: measured, 1,254 of the 2,448 (51 %) head clockwise.
    assert np.mean(_restarts("road", "raycast", 34) < 90) < 0.8


def test_the_clockwise_restart_looks_down_the_corridor() -> None:
    """On the bottom straight's centre line, facing the island square on (90°; clockwise
    there is 180°): it backs up to y = -0.7, then of the turns that show the island on the
    right only it takes the one with the most road in the image's top half, 150°, not the
    smallest such turn, 120°, which looks at the island's wall. Fails on a restart that
    ignores the road ahead."""
    cfg = compose([*NOISE_OFF, "robots.restart.turn=clockwise"])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, ["slow"])
    try:
        scene.place(np.array([[-0.4, -0.6, math.pi / 2]]))
        scene.restart(0)
        x, y, yaw = scene.poses[0]
    finally:
        scene.close()
    assert (x, y) == pytest.approx((-0.4, -0.7))
    assert math.degrees(yaw) == pytest.approx(150.0)


def test_the_restart_looks_ahead_over_the_bodys_width() -> None:
    """By hand: the bottom row looks 59.26° down (15° pitch + half of the 88.5° vertical
    FOV), meeting the floor 0.30 / tan(59.26°) = 0.1785 m ahead; the body's 0.11 m
    half-width there spans ± 24 · (0.11 / 0.1785) / tan 60° = ± 8.54 columns about 24, of
    which columns 16-31 lie wholly inside. Fails on a band sized where the centre row meets
    the floor (15° down: columns 23-24), or one with the pixels it only partly covers."""
    cfg = compose([])
    assert optics.ahead_columns(cfg.camera, cfg.robots.diameter / 2) == slice(16, 32)


# Three robots wedged on the bottom straight beside the island's left end, each touching the
# next and fast_2 the island's wall, as recorded in training (paper_world, curriculum, seed 4,
# steps 13,800-16,000 of stage 2, until the stage's reset): no robot can back up, and each
# restart picked the heading it already had, so every step collided again.
JAM = [(-0.647, -0.32, 137.0), (-0.443, -0.405, 144.0), (-0.244, -0.31, -164.0)]


@pytest.mark.parametrize("builder", ["first_at", "scene_at"])
def test_a_restart_that_cannot_back_up_still_turns(
    builder: str, request: pytest.FixtureRequest
) -> None:
    """§4.1: the restart "moves backward and rotates in clockwise or in counter-clockwise",
    in the first world and the paper's (the default). Fails on a restart that may keep the
    heading: at these poses the paper's chose 0° for all three."""
    jam = request.getfixturevalue(builder)(
        [(x, y, math.radians(yaw)) for x, y, yaw in JAM], ["fast_1", "slow", "fast_2"]
    )
    before = jam.poses.copy()
    for i in range(3):
        jam.restart(i)
    turned = np.degrees(np.abs(np.angle(np.exp(1j * (jam.poses[:, 2] - before[:, 2])))))
    moved = np.linalg.norm(jam.poses[:, :2] - before[:, :2], axis=1)
    assert moved.max() < 0.005  # wedged: none of them can back up
    assert turned.min() >= math.degrees(jam.rotate) - 1e-6  # rotate_deg


@pytest.mark.parametrize("action", range(5))
def test_the_recorded_jam_frees_itself_in_training(action: int) -> None:
    """The jam's robots, each driving the same action, restarting after each collision as
    training does: within 20 steps comes one without a collision (measured: 7-17). Fails on
    the restart that keeps the heading (wedged for good) and on one that only never turns 0°:
    fast_1 then turns between 107° and 137°, into the island's corner each time."""
    cfg = compose([*NOISE_OFF, "world=paper"])
    env = MultiRobotEnv(cfg, mode="train", agents=["fast_1", "slow", "fast_2"])
    try:
        env.reset(seed=0)
        env.scene.place(np.array([(x, y, math.radians(yaw)) for x, y, yaw in JAM]))
        free = []
        for _ in range(20):
            _, _, _, _, infos = env.step(dict.fromkeys(env.agents, action))
            free.append(all(info["collision"] is None for info in infos.values()))
    finally:
        env.close()
    assert not free[0] and any(free)


def test_a_robot_ahead_is_no_wall_to_the_restart(scene_at) -> None:
    """fast_1 0.23 m behind slow on the top straight's centre line, heading clockwise: it
    backs up to x = -0.4, where slow fills most of the bottom row it would drive over, and turns
    -30°, the smallest turn with the island on the right. Fails on a look ahead that counts
    robots as walls (it turns -60°, toward the island)."""
    scene = scene_at([(-0.3, TOP, 0.0), (-0.07, TOP, 0.0)], ["fast_1", "slow"])
    scene.restart(0)
    assert scene.poses[0, :2] == pytest.approx((-0.4, TOP))
    facing = scene.poses.copy()
    facing[0, 2] = 0.0
    row = scene.camera.raw_views(facing[None], 0)[0, -1, scene.ahead]  # (16,) uint8
    assert np.mean(row == scene.robot_value) > AHEAD_BLOCKED  # 11 of 16: blocked, were it a wall
    assert math.degrees(scene.poses[0, 2]) == pytest.approx(-30.0)


def test_the_clockwise_restart_reads_the_pybullet_camera_too() -> None:
    off = _restarts("clockwise", "pybullet", 6)
    assert np.mean(off < 90) >= 0.99 and off.max() <= 90 + 1e-6


@pytest.mark.parametrize("camera", ["raycast", "pybullet"])
def test_the_island_has_its_own_colour_only_in_the_raw_image(camera: str) -> None:
    cfg = compose([f"camera={camera}"])
    scene = Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, ["slow"])
    try:
        # on the top straight heading clockwise: the island lies on the image's right
        scene.place(np.array([[-0.3, TOP, 0.0]]))
        raw = scene.camera.raw_views(scene.poses[None], 0)[0]  # (H, W) uint8
        image = scene.images()[0]
        island = raw == cfg.camera.pixels.island
        half = raw.shape[1] // 2
        assert island[:, half:].sum() > 50 and island[:, :half].sum() == 0
        assert not np.any(image == cfg.camera.pixels.island)  # the DQN sees three values
        np.testing.assert_array_equal(np.where(island, cfg.camera.pixels.other, raw), image)
    finally:
        scene.close()


def test_the_raw_images_of_both_cameras_agree() -> None:
    scenes = []
    for camera in ("raycast", "pybullet"):
        cfg = compose([f"camera={camera}"])
        scenes.append(Scene(Arena.from_config(cfg.arena), cfg.robots, cfg.camera, ["slow"]))
    try:
        rng = np.random.default_rng(0)
        arena = scenes[0].arena
        poses = [arena.centre_pose(float(s)) for s in rng.uniform(0, arena.length, 20)]
        views = np.array([(*p[:2], p[2] + rng.uniform(-math.pi, math.pi)) for p in poses])
        raw = [w.camera.raw_views(views[:, None], 0) for w in scenes]  # (20, H, W) each
        assert np.mean(raw[0] == raw[1]) >= 0.99
        assert np.any(raw[0] == cfg.camera.pixels.island)
    finally:
        for scene in scenes:
            scene.close()


def test_the_island_colour_must_differ_from_the_three_values() -> None:
    with pytest.raises(ConfigError, match=r"camera\.pixels\.island"):
        compose(["camera.pixels.island=0"])
    with pytest.raises(ConfigError, match=r"robots\.restart\.turn.*'road', 'clockwise'"):
        compose(["robots.restart.turn=left"])
    with pytest.raises(ConfigError, match=r"robots\.contact.*'both', 'maker'"):
        compose(["robots.contact=nobody"])


# --- Chainer's pooling --------------------------------------------------------------------


def test_cover_all_pooling_reads_the_whole_image_and_its_parameter_count() -> None:
    cfg = compose(["agent.network.cover_all=true"]).agent.network
    torch.manual_seed(0)
    net = QNetwork((2, 27, 48), 5, cfg)
    # 27 × 48 → conv 20 × 41 → pool (ceil) 10 × 21 → conv 3 × 14 → pool (ceil) 2 × 7:
    # FC 32·2·7 = 448 inputs (floor pooling: 1 × 6, 192). Parameters: conv 2·64·32+32,
    # conv 32·64·32+32, FC 448·256+256, out 256·5+5 (floor: 120,389).
    assert net.head[0].in_features == 448
    assert sum(p.numel() for p in net.parameters()) == 4_128 + 65_568 + 114_944 + 1_285
    assert sum(p.numel() for p in net.parameters()) == 185_925
    x = torch.randint(0, 256, (1, 2, 27, 48), dtype=torch.uint8)
    y = x.clone()
    y[..., -1, :] = 255 - y[..., -1, :]  # the last row, the road just ahead
    z = x.clone()
    z[..., :, -1] = 255 - z[..., :, -1]  # the last column
    with torch.no_grad():
        q = net(x)
        assert not torch.equal(q, net(y)) and not torch.equal(q, net(z))


# --- what the metrics count ----------------------------------------------------------------


def _infos(s_fast: float, s_slow: float) -> dict[str, dict]:
    return {"fast_1": {"s": s_fast, "arc": 0.0}, "slow": {"s": s_slow, "arc": 0.0}}


def test_an_overtake_is_a_pass_in_the_same_direction_only() -> None:
    from mrbench.trial.metrics import Overtakes

    # a lap of 6.8 m; fast_1 starts 0.1 m behind slow (d = -0.1, level -1)
    same = Overtakes({"fast_1": 1.0, "slow": 0.5}, 6.8)
    same.reset(_infos(0.0, 0.1))
    assert same.update(_infos(0.048, 0.124)) == 0
    assert same.update(_infos(0.2, 0.15)) == 1  # both went on clockwise: an overtake
    head_on = Overtakes({"fast_1": 1.0, "slow": 0.5}, 6.8)
    head_on.reset(_infos(0.0, 0.1))
    assert head_on.update(_infos(0.12, 0.08)) == 0  # slow drives the other way: a crossing
    assert head_on.total == 0


def test_a_window_counts_a_contact_once_and_who_made_it() -> None:
    from mrbench.trial.metrics import Window

    window = Window(["slow", "fast_1"])
    infos = {
        "slow": {"collision": "robot", "made": (), "touched": ("fast_1",), "s": 0.0},
        "fast_1": {"collision": "robot", "made": ("slow",), "touched": ("slow",), "s": 0.0},
    }
    window.add({"slow": -20.0, "fast_1": -20.0}, infos, {"slow": 0.0, "fast_1": 0.0}, {}, 0)
    row = window.row()
    assert (row["robot"], row["contacts"], row["made_fast_1"], row["made_slow"]) == (2, 1, 1, 0)


def test_a_window_gives_each_robots_mean_progress_per_step() -> None:
    """progress_<robot> is the distance along the centre line per step of the window, the
    sign saying which way round: fails on a window that sums the distance from the reset."""
    from mrbench.trial.metrics import Window

    window = Window(["slow", "fast_1"])
    for k in range(1, 5):  # slow 0.02 m per step clockwise, fast_1 0.04 counterclockwise
        infos = {
            "slow": {"collision": None, "made": (), "touched": (), "s": 10 + 0.02 * k},
            "fast_1": {"collision": None, "made": (), "touched": (), "s": 5 - 0.04 * k},
        }
        before = {"slow": 10 + 0.02 * (k - 1), "fast_1": 5 - 0.04 * (k - 1)}
        window.add({"slow": 1.0, "fast_1": 1.0}, infos, before, {}, 0)
    row = window.row()
    assert row["progress_slow"] == pytest.approx(0.02)
    assert row["progress_fast_1"] == pytest.approx(-0.04)


def test_a_test_run_ended_by_a_contact_names_its_maker_and_the_robot_it_met() -> None:
    """eval.csv's ended_by is whoever moved into the other, partner the robot it met;
    a wall ends a run by the robot that hit it. Fails if the two are swapped, or if the
    fixed order slow, fast_1, fast_2 decides."""
    from mrbench.trial.evaluate import ended_by

    present = ["slow", "fast_1", "fast_2"]
    quiet = {"collision": None, "made": (), "touched": ()}
    infos = {
        "slow": {"collision": "robot", "made": (), "touched": ("fast_2",)},
        "fast_1": quiet,
        "fast_2": {"collision": "robot", "made": ("slow",), "touched": ("slow",)},
    }
    assert ended_by(present, infos) == {"ended_by": "fast_2", "partner": "slow", "end": "robot"}
    walls = {"slow": quiet, "fast_1": {**quiet, "collision": "wall"}, "fast_2": quiet}
    assert ended_by(present, walls) == {"ended_by": "fast_1", "partner": "", "end": "wall"}
    assert ended_by(present, {a: quiet for a in present}) == {}


def test_the_overtake_counter_by_hand() -> None:
    from mrbench.trial.metrics import Overtakes

    lap = 6.8
    counter = Overtakes({"fast_1": 1.0, "slow": 0.5}, lap)
    counter.reset(_infos(0.0, 0.3))  # fast_1 0.3 m behind the slow robot
    steps = [(0.2, 0.35), (0.4, 0.4), (0.45, 0.42)]  # level with it, then past: one pass
    steps += [(0.46, 0.44), (0.47, 0.475), (0.5, 0.48)]  # jitter back and forth across the line
    assert sum(counter.update(_infos(f, s)) for f, s in steps) == 1
    # a lap ahead of it, fast_1 passes the slow robot again: a second overtake
    assert counter.update(_infos(0.5 + lap + 0.1, 0.55)) == 1
    assert counter.total == 2


def test_a_slow_robot_gaining_on_a_fast_one_is_no_overtake() -> None:
    from mrbench.trial.metrics import Overtakes

    counter = Overtakes({"fast_1": 1.0, "slow": 0.5}, 6.8)
    counter.reset(_infos(0.3, 0.0))  # the slow robot behind
    for k in range(1, 10):
        counter.update(_infos(0.3 + 0.001 * k, 0.05 * k))  # it passes fast_1, which crawls
    assert counter.total == 0
