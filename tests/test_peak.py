"""The matmul peak a trial samples while it runs (`run.peak_every`), into its meta.json."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mrbench.config import compose


def test_a_trial_samples_the_peak_as_it_runs_and_learns_the_same(tmp_path: Path) -> None:
    from mrbench.run.job import execute

    folders = {}
    for every in (0, 10):
        cfg = compose(
            ["+experiment=tiny", f"run.peak_every={every}", f"run.dir={tmp_path / str(every)}"]
        )
        result = execute(cfg, [])
        assert result["status"] == "complete", result
        folders[every] = Path(result["trial"])
    off, on = (json.loads((folders[k] / "meta.json").read_text()) for k in (0, 10))
    assert not [k for k in off if k.startswith("peak")]
    samples = on["peak_samples"]["fp32"]
    assert len(samples) == 4 and min(samples) > 0  # 40 steps, one sample every 10
    assert on["peak_gflops"]["fp32"] == pytest.approx(len(samples) / sum(1 / x for x in samples))
    assert on["peak_probe_s"] > 0 and on["peak_threads"] == 1
    for table in ("train.csv", "eval.csv"):  # sampling never touches the trial's numbers
        assert (folders[10] / table).read_bytes() == (folders[0] / table).read_bytes()


def test_a_resumed_trial_keeps_its_earlier_samples() -> None:
    from mrbench.run.job import _probe

    cfg = compose(["+experiment=tiny", "run.peak_every=10"])
    probe = _probe(cfg, {"peak_samples": {"fp32": [50.0, 70.0]}, "peak_probe_s": 2.5}, "fp32")
    assert probe is not None and probe.samples == {"fp32": [50.0, 70.0]}
    assert probe.seconds == 2.5 and probe.every == 10
    probe()
    assert len(probe.samples["fp32"]) == 3
    assert _probe(compose(["run.peak_every=0"]), {}, "fp32") is None


def test_a_negative_interval_is_refused() -> None:
    from mrbench.config import ConfigError

    with pytest.raises(ConfigError, match=r"run\.peak_every"):
        compose(["run.peak_every=-1"])
