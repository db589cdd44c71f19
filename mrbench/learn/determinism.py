"""torch's deterministic algorithms, switched on without loading torch's compiler."""

from __future__ import annotations

import torch


def use_deterministic_algorithms() -> None:
    """`torch.use_deterministic_algorithms(True)` but for its `import torch._inductor.config`:
    that import (inductor and dynamo, 1.7 s of a process's start) only sets the compiler's
    own flag, and no trial compiles. Falls back to the public call where torch lacks the
    private one."""
    set_flag = getattr(torch._C, "_set_deterministic_algorithms", None)
    if set_flag is None:  # pragma: no cover - another torch
        torch.use_deterministic_algorithms(True)
    else:
        set_flag(True, warn_only=False)
