"""Composition through Hydra's compose API, and refusal of bad values with the key named."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from omegaconf import DictConfig, OmegaConf

from mrbench import config
from mrbench.config import ConfigError, compose, group_options


def test_defaults_are_the_papers() -> None:
    cfg = compose()
    assert cfg.arena.kind == "ring"
    assert dict(cfg.robots.agents) == {"slow": 0.5, "fast_1": 1.0, "fast_2": 1.0}
    assert (cfg.robots.diameter, cfg.robots.height) == (0.22, 0.34)
    assert (cfg.camera.width, cfg.camera.height, cfg.camera.hfov_deg) == (48, 27, 120.0)
    assert dict(cfg.camera.pixels) == {"road": 255, "robot": 127, "other": 0, "island": 63}
    assert list(cfg.reward.far_by_action) == [15, 10, 5, 10, 10]
    assert cfg.reward.collision == -20
    assert (cfg.reward.profit_sharing.k, cfg.reward.profit_sharing.beta) == (5, 0.7)
    assert cfg.robots.sensors.count == 8


def test_every_number_the_paper_fixes_is_pinned_where_it_is_composed() -> None:
    """SPEC §1 (docs/assumptions.md) as composed, the paper's experiment included; the
    paper's world as the default, and the first world's rules where the archived trials'
    experiment composes them."""
    cfg = compose()
    assert [list(a) for a in cfg.robots.actions] == [  # §3.2
        [0.048, 0.0, 0.0],
        [0.032, 0.0, 0.0],
        [0.016, 0.0, 0.0],
        [0.027, 0.0012, -5.2],
        [0.027, -0.0012, 5.2],
    ]
    agent = cfg.agent
    assert (agent.batch_size, agent.replay_capacity, agent.warmup) == (32, 100_000, 500)  # §4.1
    assert (agent.epsilon.start, agent.epsilon.end, agent.epsilon.steps) == (0.1, 0.0, 12_500)
    net = agent.network
    assert (net.filters, net.kernel, net.pool) == (32, 8, 2)  # §4.1
    assert (cfg.train.window, cfg.train.eval_every, cfg.train.eval_runs) == (500, 500, 10)
    assert cfg.test.max_steps == 500 and cfg.test.heading == "clockwise"  # §4.1
    # SPEC §2, the defaults the archived trials ran with
    assert (agent.gamma, agent.target_update, cfg.train.steps) == (0.95, 100, 30_000)
    rules = (cfg.robots.restart.turn, cfg.robots.contact, net.cover_all)
    assert rules == ("clockwise", "maker", False)  # conf/world/paper.yaml
    paper = compose(["+experiment=curriculum", "curriculum=slow_first"])
    assert [s.steps for s in paper.curriculum.stages][:2] == [10_000, 6_000]  # §4.2
    assert paper.agent.precision == "fp32" and paper.train.steps == 30_000
    first = (paper.robots.restart.turn, paper.robots.contact, paper.agent.network.cover_all)
    assert first == ("road", "both", False)  # results/curriculum/'s world
    world = compose(["+experiment=paper_world", "curriculum=slow_first"])
    assert (world.robots.restart.turn, world.robots.contact) == ("clockwise", "maker")
    assert world.agent.precision == "fp32" and world.run.experiment == "paper_world"


@pytest.mark.parametrize("arena", group_options("arena"))
@pytest.mark.parametrize("robots", group_options("robots"))
def test_every_option_composes(arena: str, robots: str) -> None:
    cfg = compose([f"arena={arena}", f"robots={robots}"])
    assert cfg.arena.kind == arena
    assert len(cfg.robots.agents) == 3


def test_part_files_are_not_options() -> None:
    assert group_options("robots") == ["equal", "paper"]


@pytest.mark.parametrize(
    ("overrides", "named"),
    [
        (["arena=hexagon"], "arena: unknown option 'hexagon'; allowed: oval, ring"),
        (["robots=fast"], "allowed: equal, paper"),
        (["arena.island_length=3.2"], "arena.island_length"),  # island outside the outer wall
        (["arena.island_width=1.5"], "2 robot diameters"),  # corridor 0.25 m < 0.44 m
        (["robots.diameter=0.9"], "robots.diameter=0.9 is not allowed: 2 robot diameters"),
        (["arena.not_a_key=1"], "arena.not_a_key: no such key; arena has: kind, outer_length"),
        (["arena.outer_width=-2"], "arena.outer_width"),
        (["arena.wall_height=0"], "arena.wall_height"),
        (["arena.kind=triangle"], "arena.kind"),
        (["arena=oval", "arena.island_length=2.0"], "concentric"),
        (["robots.agents.slow=1.5"], "robots.agents.slow"),
        (["robots.noise.translation=-0.1"], "robots.noise.translation"),
        (["reward.profit_sharing.beta=1.0"], "reward.profit_sharing.beta"),
        (["reward.far_by_action=[1,2]"], "reward.far_by_action"),
        (["camera.hfov_deg=180"], "camera.hfov_deg"),
        (["arena.outer_length=wide"], "arena.outer_length"),
        (["arena.colour=red"], "arena.colour"),
        (["seed=abc"], "seed"),
        (["test.heading=up"], "test.heading='up' is not allowed: one of ('clockwise', "),
    ],
)
def test_bad_values_are_refused_with_the_key(overrides: list[str], named: str) -> None:
    with pytest.raises(ConfigError, match=None) as err:
        compose(overrides)
    message = str(err.value)
    assert named in message
    assert "\n" not in message


def test_corridor_limit_is_two_diameters() -> None:
    compose(["arena.island_width=1.12"])  # corridor exactly 0.44 m: allowed
    with pytest.raises(ConfigError, match="island_width"):
        compose(["arena.island_width=1.13"])


def test_a_composed_config_is_a_fresh_copy_each_time() -> None:
    """compose keeps what it composed: a caller changing its copy changes no later one."""
    first = compose(["agent.batch_size=4"])
    first.agent.batch_size = 7
    again = compose(["agent.batch_size=4"])
    assert again.agent.batch_size == 4 and again is not first
    assert compose(["agent.batch_size=4"]) == again


def test_the_job_part_of_a_hydra_compose_is_what_compose_makes() -> None:
    """`mrbench run` reads Hydra's mode, then checks the job: the kept job part must be
    exactly the config compose makes without Hydra's node."""
    overrides = ["arena=oval", "agent.gamma=0.9", "curriculum=slow_first"]
    config._KEPT.pop(tuple(overrides), None)  # kept by an earlier test: start without it
    fresh = config._compose(tuple(overrides), hydra=False)
    assert "hydra" in compose(overrides, hydra=True)
    kept = compose(overrides)
    assert "hydra" not in kept and OmegaConf.to_yaml(kept) == OmegaConf.to_yaml(fresh)
    assert OmegaConf.is_struct(kept) and OmegaConf.is_struct(fresh)


def test_a_sweeps_next_seed_is_the_config_hydra_composes_for_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """compose copies a kept config for another `seed=N`: it must be Hydra's config of that
    seed, and only where the other overrides are the same. Fails if the seed is not set,
    if a job of another condition is copied, or if a bad seed gets through."""
    jobs = [["seed=3", "curriculum=slow_first", "agent.gamma=0.9"]]
    jobs += [["seed=4", *jobs[0][1:]], ["seed=4", "curriculum=none", "agent.gamma=0.9"]]
    for job in jobs:
        config._KEPT.pop(tuple(job), None)
    compose(jobs[0])
    composed = config._compose
    calls: list[tuple[str, ...]] = []

    def counted(key: tuple[str, ...], hydra: bool) -> DictConfig:
        calls.append(key)
        return composed(key, hydra=hydra)

    monkeypatch.setattr(config, "_compose", counted)
    for job in jobs[1:]:
        assert OmegaConf.to_yaml(compose(job)) == OmegaConf.to_yaml(composed(tuple(job), False))
    assert calls == [tuple(jobs[2])]  # the next seed of the same job is not composed again
    with pytest.raises(ConfigError, match=r"seed=\d+ is not allowed: an integer in \[0, 2\*\*63\)"):
        compose([f"seed={2**63}", *jobs[0][1:]])


def test_the_budget_experiment_lands_beside_the_papers_world_as_a_variant() -> None:
    # must catch: its steps set in the file's body (then its folder is the paper's
    # `curriculum=none` and its trials would be refused there, or overwrite it), or another world
    from mrbench.run.precheck import expand
    from mrbench.store.runs import trial_dir

    jobs = expand(["+experiment=budget"], multirun=False)
    assert len(jobs) == 10
    cfg = compose(jobs[3])
    assert (cfg.train.steps, cfg.curriculum.name, cfg.seed) == (40_000, "none", 3)
    assert (cfg.robots.restart.turn, cfg.robots.contact) == ("clockwise", "maker")
    assert cfg.agent.precision == "fp32"
    folder = trial_dir(cfg, jobs[3])
    assert folder.parts[-3:] == ("paper_world", "curriculum=none,train.steps=40000", "seed=3")


def test_the_plans_trials_land_in_the_folders_its_report_reads() -> None:
    # must catch: a seed outside 10-19, another world, the no-curriculum trials stopping at
    # 30,000 (no equal-budget reading), or a folder name conf/report/confirm.yaml does not name
    from mrbench.report.confirm import plan
    from mrbench.run.precheck import expand
    from mrbench.store.runs import trial_dir

    for experiment, name, steps in (
        ("confirm_none", plan().none, 40_000),
        ("confirm_curriculum", plan().curriculum, 30_000),
    ):
        jobs = expand([f"+experiment={experiment}"], multirun=False)
        seeds = [int(o.split("=")[1]) for job in jobs for o in job if o.startswith("seed=")]
        assert seeds == plan().seeds == list(range(10, 20))
        for job in (jobs[0], jobs[-1]):  # the jobs between differ in the seed alone
            cfg = compose(job)
            assert (cfg.train.steps, cfg.agent.precision) == (steps, "fp32")
            assert (cfg.robots.restart.turn, cfg.robots.contact) == ("clockwise", "maker")
            assert trial_dir(cfg, job).parts[-3:-1] == (plan().experiment, name)
            assert cfg.seed == int(next(o for o in job if o.startswith("seed=")).split("=")[1])


def _drop(node: Any, dotted: str) -> None:
    """Delete a dotted key from a plain config (from every stage for a stage's key)."""
    *path, key = dotted.split(".")
    for part in path:
        node = node[part]
    for item in node if isinstance(node, list) else [node]:
        del item[key]


def test_a_stored_config_without_the_keys_it_predates_reads_as_it_ran() -> None:
    # must catch: a key of PREDATES not filled in (a stage's only in the first stage), a
    # value a newer trial stored overwritten, or a schema default other than the table's
    from mrbench.config.schema import PREDATES
    from mrbench.store.runs import upgrade

    new = OmegaConf.to_container(compose(["curriculum=slow_first"]), resolve=True)
    assert new["robots"]["restart"]["turn"] != PREDATES["robots.restart.turn"]  # the paper's
    assert upgrade(copy.deepcopy(new)) == new  # a newer trial's values stay
    old = copy.deepcopy(new)
    for dotted in PREDATES:
        _drop(old, dotted)
    assert len(old["curriculum"]["stages"]) == 3
    upgraded = upgrade(old)
    for dotted, value in PREDATES.items():
        *path, key = dotted.split(".")
        nodes = [upgraded]
        for part in path:
            nodes = [
                x for n in nodes for x in ([n[part]] if isinstance(n[part], dict) else n[part])
            ]
        assert [n[key] for n in nodes] == [value] * len(nodes), dotted
    # the schema's own defaults are the table's
    from mrbench.config.schema import StageCfg

    for dotted, value in PREDATES.items():
        top, rest = dotted.split(".", 1)
        node = OmegaConf.structured(config.SCHEMAS[top])
        if rest.startswith("stages."):
            node, rest = OmegaConf.structured(StageCfg), rest.removeprefix("stages.")
        assert OmegaConf.select(node, rest, throw_on_missing=True) == value, dotted
