"""glibc's malloc, tuned once per process so the learner's buffers stay mapped.

The update allocates and frees activations and gradients of a few MB each, dozens of
times per update. By default glibc serves such blocks by `mmap` (or trims the heap's top
when they are freed) and hands the pages back to the kernel; the next update faults them
in again, zero-filled. Measured, one agent's updates in a loop: one bf16 update 17.8 →
12.9 ms with both thresholds raised (either alone: no gain); in the three-robot training
loop 16.8 → 13.7 ms. Freed memory then stays with the process, so its RSS is its
high-water mark, which the bench reports.
"""

from __future__ import annotations

import ctypes
import ctypes.util

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # mallopt's parameters (malloc.h)
MMAP_THRESHOLD = 32 * 2**20  # B: the ceiling of glibc's own dynamic threshold on 64-bit
TRIM_THRESHOLD = 2**30  # B: never trim the heap's top during a trial


def keep_freed_memory() -> bool:
    """Raise glibc's mmap and trim thresholds; False where the C library is not glibc."""
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):  # not glibc (macOS, musl without it)
        return False
    return bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(
        mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD)
    )
