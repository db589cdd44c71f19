"""Rerun recordings of a trial: `recording.rrd` beside its metrics, and `mrbench view`.

Entity tree: `world/arena` (static), `world/robots/<agent>/{body,heading,sensors,camera}`
on the `step` timeline (training, every `run.record_every`-th step), `eval/<k>/run_<j>/…`
on the `eval` timeline (the traced evaluations, every step), `events/collisions`, and
`metrics/<name>` (the window metrics). A trial records in parts, one per checkpoint
segment; a resumed trial drops the parts past its checkpoint, so the merged recording
is the same as an uninterrupted one's.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any, Final

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
from omegaconf import DictConfig

from mrbench.sim.arena import Arena, Box
from mrbench.sim.kinematics import sensor_angles
from mrbench.store.runs import RECORDING, traced
from mrbench.view.palette import robot_rgb

APP_ID: Final = "mrbench"
PARTS: Final = "recording.parts"
METRICS: Final = ("wall", "robot", "overtakes")
TRAIL_EVERY: Final[int] = 20  # eval steps between trajectory strips (each holds the path so far)


def _box_strip(b: Box) -> np.ndarray:
    corners = b.corners()
    return np.concatenate([corners, corners[:1]])  # closed


class Recorder:
    """Logs one trial into `folder/recording.parts/part-<step>.rrd`; `finish` merges them."""

    def __init__(self, folder: Path, cfg: DictConfig, recording_id: str) -> None:
        self.parts = folder / PARTS
        self.out = folder / RECORDING
        self.every = int(cfg.run.record_every)
        self.agents = list(cfg.robots.agents)
        self.arena = Arena.from_config(cfg.arena)
        self.radius = float(cfg.robots.diameter) / 2
        self.angles = sensor_angles(int(cfg.robots.sensors.count))
        self.recording_id = recording_id
        self.stream: rr.RecordingStream | None = None

    def start(self, step: int) -> None:
        """Open the part that begins at `step`, dropping any part from a later, lost run."""
        self.parts.mkdir(parents=True, exist_ok=True)
        for part in self.parts.glob("part-*.rrd"):
            if int(part.stem.split("-")[1]) >= step:
                part.unlink()
        self.stream = rr.RecordingStream(
            APP_ID, recording_id=self.recording_id, send_properties=False
        )
        self.stream.save(self.parts / f"part-{step:09d}.rrd")
        if step == 0:
            self._log_arena()

    def close(self) -> None:
        if self.stream is not None:
            self.stream.flush()
            self.stream.disconnect()
            self.stream = None

    def finish(self) -> Path:
        """Merge the parts into `recording.rrd` (rerun's own merge) and remove them."""
        self.close()
        parts = sorted(self.parts.glob("part-*.rrd"))
        tmp = self.out.with_suffix(".rrd.tmp")
        subprocess.run(
            [rerun_command(), "rrd", "merge", *map(str, parts), "-o", str(tmp)],
            check=True,
            capture_output=True,
        )
        tmp.replace(self.out)
        shutil.rmtree(self.parts)
        return self.out

    # --- what is logged ----------------------------------------------------------------

    def _log_arena(self) -> None:
        boxes, cylinders = self.arena.wall_shapes()
        strips = [_box_strip(b) for b in boxes]
        for c in cylinders:
            t = np.linspace(0, 2 * math.pi, 49)
            strips.append(
                np.stack([c.x + c.radius * np.cos(t), c.y + c.radius * np.sin(t)], axis=1)
            )
        log = self.stream.log
        log(
            "world/arena/walls",
            rr.LineStrips2D(strips, colors=[(40, 40, 40)], radii=0.01),
            static=True,
        )
        log(
            "world/arena/centre_line",
            rr.LineStrips2D([self.arena.centre_vertices], colors=[(150, 150, 150)], radii=0.004),
            static=True,
        )
        starts = self.arena.start_poses()
        log(
            "world/arena/starts",
            rr.Points2D(
                starts[:, :2],
                radii=0.03,
                colors=[(120, 120, 120)],
                labels=[f"start {k}" for k in range(len(starts))],
            ),
            static=True,
        )

    def _log_robots(
        self,
        prefix: str,
        agents: list[str],
        poses: np.ndarray,
        sensors: np.ndarray,
        images: np.ndarray,
    ) -> None:
        log = self.stream.log
        for i, agent in enumerate(agents):
            x, y, yaw = (float(v) for v in poses[i])
            colour = robot_rgb(self.agents.index(agent))
            path = f"{prefix}/robots/{agent}"
            log(
                f"{path}/body",
                rr.Points2D([[x, y]], radii=self.radius, colors=[colour], labels=[agent]),
            )
            log(
                f"{path}/heading",
                rr.Arrows2D(
                    origins=[[x, y]],
                    vectors=[[self.radius * math.cos(yaw), self.radius * math.sin(yaw)]],
                    colors=[(0, 0, 0)],
                ),
            )
            a = yaw + self.angles
            r0, r1 = self.radius, self.radius + np.asarray(sensors[i])
            rays = np.stack(
                [
                    np.stack([x + r0 * np.cos(a), y + r0 * np.sin(a)], -1),
                    np.stack([x + r1 * np.cos(a), y + r1 * np.sin(a)], -1),
                ],
                axis=1,
            )
            log(f"{path}/sensors", rr.LineStrips2D(rays, colors=[colour], radii=0.003))
            log(f"{path}/camera", rr.Image(np.asarray(images[i], np.uint8)))

    def _at(self, timeline: str, t: int) -> None:
        """Only this timeline: times are sticky, and `step` data must not carry an eval time."""
        self.stream.reset_time()
        self.stream.set_time(timeline, sequence=t)

    def on_stage(self, step: int, present: list[str], obs: dict, infos: dict) -> None:
        """The robots where a stage starts, so the `step` timeline has them from its start."""
        self._at("step", step)
        self._log_present(present, obs, infos)

    def on_step(self, step: int, present: list[str], obs: dict, infos: dict) -> None:
        hits = [(a, infos[a]["collision"]) for a in present if infos[a]["collision"]]
        if step % self.every and not hits:
            return
        self._at("step", step)
        for agent, kind in hits:
            self.stream.log("events/collisions", rr.TextLog(f"{agent}: {kind}", level="WARN"))
        if step % self.every == 0:
            self._log_present(present, obs, infos)

    def _log_present(self, present: list[str], obs: dict, infos: dict) -> None:
        """The training world's robots as they are now, at the time already set."""
        poses = np.array([infos[a]["pose"] for a in present])
        sensors = np.array([infos[a]["sensors"] for a in present])
        images = np.stack([obs[a][0] for a in present])
        self._log_robots("world", present, poses, sensors, images)

    def on_window(self, step: int, row: dict[str, Any]) -> None:
        self._at("step", step)
        for name in METRICS:
            self.stream.log(f"metrics/{name}", rr.Scalars(float(row[name])))

    def on_eval(self, k: int, trace: Any) -> None:
        """A traced evaluation, every step of every run, on the `eval` timeline."""
        for j in range(len(trace.steps)):
            prefix = f"eval/{k}/run_{j}"
            for t in range(int(trace.steps[j]) + 1):
                self._at("eval", t)
                self._log_robots(
                    prefix, trace.agents, trace.poses[j, t], trace.sensors[j, t], trace.images[j, t]
                )
                if t % TRAIL_EVERY == 0 or t == int(trace.steps[j]):  # the path so far
                    trail = [trace.poses[j, : t + 1, i, :2] for i in range(len(trace.agents))]
                    colours = [robot_rgb(self.agents.index(a)) for a in trace.agents]
                    self.stream.log(
                        f"{prefix}/trajectories",
                        rr.LineStrips2D(trail, radii=0.005, colors=colours),
                    )
            for t, agent, kind in trace.collisions[j]:
                self._at("eval", t)
                self.stream.log(f"{prefix}/events", rr.TextLog(f"{agent}: {kind}", level="WARN"))


def rerun_command() -> str:
    """The `rerun` command of this environment (rerun-sdk ships it)."""
    local = Path(sys.executable).with_name("rerun")
    return str(local) if local.exists() else "rerun"


def blueprint(agents: list[str], test_run: str | None = None) -> rrb.Blueprint:
    """Two tabs: training (top-down arena, one view per camera, the metrics) on the `step`
    timeline, where the viewer opens, so every view has data at the first look; and, if
    given, one traced test run (`eval/<k>/run_<j>`) the same way on the `eval` timeline."""
    cam_paths = [f"world/robots/{a}/camera" for a in agents]
    cameras = [
        rrb.Spatial2DView(origin=c, name=f"{a} camera")
        for a, c in zip(agents, cam_paths, strict=True)
    ]
    training = rrb.Horizontal(
        rrb.Spatial2DView(
            origin="world",
            name="arena (top-down)",
            # rerun's entity filters take `/**` at the end only (no `*` inside a path):
            # every robot, then its camera image left out (it has its own view)
            contents=["world/arena/**", "world/robots/**", *[f"- {c}" for c in cam_paths]],
        ),
        rrb.Vertical(*cameras, rrb.TimeSeriesView(origin="metrics", name="collisions per window")),
        column_shares=[2, 1],
        name="training (timeline: step)",
    )
    tabs: list[Any] = [training]
    if test_run is not None:
        robots = f"{test_run}/robots"
        tabs.append(
            rrb.Horizontal(
                rrb.Spatial2DView(
                    origin="/",
                    name=f"{test_run} (top-down)",
                    contents=[
                        "world/arena/**",
                        f"{robots}/**",
                        *[f"- {robots}/{a}/camera" for a in agents],
                        f"{test_run}/trajectories",
                    ],
                ),
                rrb.Vertical(
                    *[
                        rrb.Spatial2DView(origin=f"{robots}/{a}/camera", name=f"{a} camera")
                        for a in agents
                    ],
                    rrb.TextLogView(origin=f"{test_run}/events", name="collisions"),
                ),
                column_shares=[2, 1],
                name="test run (timeline: eval)",
            )
        )
    return rrb.Blueprint(
        rrb.Tabs(*tabs, active_tab=0),
        rrb.TimePanel(timeline="step"),
        collapse_panels=True,
    )


def save_blueprint(path: Path, agents: list[str], test_run: str | None = None) -> Path:
    blueprint(agents, test_run).save(APP_ID, str(path))
    return path


def longest_traced_run(folder: Path) -> str | None:
    """`eval/<k>/run_<j>`: the longest test run of the trial's last traced evaluation."""
    traces = traced(folder)
    if not traces:
        return None
    k, path = max(traces.items())
    with np.load(path) as data:
        j = int(np.argmax(data["steps"]))
    return f"eval/{k}/run_{j}"


def disable_analytics() -> None:
    """rerun's viewer sends usage analytics unless told not to; mrbench tells it."""
    subprocess.run([rerun_command(), "analytics", "disable"], capture_output=True, check=False)
