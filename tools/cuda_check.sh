#!/usr/bin/env bash
# The CUDA path in one short run, on a machine lent with a GPU (the device tool's `run`).
# Its image has torch with CUDA but not pybullet, Hydra, rerun or PettingZoo: fetch their
# wheels here first (README of the device tool), e.g.
#   echo /.whl/ >> .git/info/exclude
#   python3 -m pip download --only-binary=:all: --python-version 3.12 --implementation cp \
#     --platform manylinux_2_17_x86_64 --platform manylinux2014_x86_64 -d .whl \
#     pybullet hydra-core hydra-joblib-launcher omegaconf pettingzoo gymnasium rerun-sdk==0.46.1 \
#     opencv-python-headless pyyaml scipy
# then call run with carry [".whl"] and command `bash tools/cuda_check.sh`.
# What it checks: the learners' tests on the GPU's torch, then `mrbench bench device=cuda`
# (updates one by one and together, greedy forwards, a short trial) into $OUT, in fp32 (what
# agent.precision=auto takes on CUDA until bf16 learning is measured there) and in bf16.
set -euo pipefail
if [ -d .whl ]; then
    python3 -m pip install -q --no-index --no-deps --no-compile --target /tmp/site .whl/*.whl
    export PYTHONPATH=/tmp/site:$PWD
fi
export PYTHONUNBUFFERED=1 OUT=${OUT:-/tmp/out}
mkdir -p "$OUT"
nvidia-smi --query-gpu=name,memory.total --format=csv | tee "$OUT/gpu.txt"
python3 -c "import torch; assert torch.cuda.is_available(); print(torch.__version__)"
python3 -m pytest -q -p no:cacheprovider tests/test_group.py tests/test_dqn.py 2>&1 | tee "$OUT/tests.txt"
python3 -m mrbench.cli bench device=cuda --steps 60 --json "$OUT/bench_cuda.json" | tee "$OUT/bench_cuda.txt"
python3 -m mrbench.cli bench device=cuda agent.update_together=false --steps 60 \
    --json "$OUT/bench_cuda_apart.json" | tee "$OUT/bench_cuda_apart.txt"
python3 -m mrbench.cli bench device=cuda agent.precision=bf16 --steps 60 \
    --json "$OUT/bench_cuda_bf16.json" | tee "$OUT/bench_cuda_bf16.txt"
