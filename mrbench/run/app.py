"""`mrbench run`: the Hydra application. compose → validate → one trial into its run folder.

`main` is a plain `@hydra.main`, so every Hydra flag works (`-m`, `--cfg job`, `--info`,
`hydra/launcher=…`). Before Hydra starts, `mrbench.run.precheck` composes every trial the
command would launch, so bad input is one line and exit code 2 before anything is written.
Torch and the simulator load only once a trial runs (`mrbench.run.job`), so `mrbench run
--help` and `--cfg job` answer at once.
"""

from __future__ import annotations

import os
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from mrbench.config import CONF_DIR, ConfigError, validate
from mrbench.run.precheck import task_overrides
from mrbench.run.progress import append_result


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def main(cfg: DictConfig) -> None:
    hc = HydraConfig.get()
    if os.getcwd() != hc.runtime.cwd:  # a remote worker (ray, submitit): paths are relative
        os.chdir(hc.runtime.cwd)
    overrides = task_overrides(list(hc.overrides.task))
    results = Path(hc.sweep.dir if hc.mode == RunMode.MULTIRUN else hc.run.dir)
    try:
        cfg = validate(cfg)
    except ConfigError as err:
        append_result(
            results, {"trial": " ".join(overrides), "status": "refused", "error": str(err)}
        )
        return
    OmegaConf.set_readonly(cfg, True)
    from mrbench.run.job import execute  # torch, the simulator: only now

    append_result(results, execute(cfg, overrides))
