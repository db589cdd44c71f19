"""glibc's malloc thresholds (mrbench/heap.py): set where the C library is glibc."""

from __future__ import annotations

import platform

from mrbench.learn.heap import keep_freed_memory


def test_thresholds_are_set_under_glibc_and_skipped_elsewhere() -> None:
    glibc = platform.system() == "Linux" and platform.libc_ver()[0] == "glibc"
    assert keep_freed_memory() is glibc
    assert keep_freed_memory() is glibc  # a second call (every trial calls it) is harmless
