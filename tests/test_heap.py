"""glibc's malloc thresholds (mrbench/learn/heap.py): the two mallopt calls, with the
parameter numbers of malloc.h and values glibc accepts."""

from __future__ import annotations

import ctypes
import ctypes.util
import platform
import subprocess
import sys

import pytest

from mrbench.learn import heap

GLIBC = platform.system() == "Linux" and platform.libc_ver()[0] == "glibc"


class FakeLibc:
    """A C library whose mallopt records its calls and answers `ok`."""

    def __init__(self, ok: int) -> None:
        self.calls: list[tuple[int, int]] = []
        self.ok = ok

    def mallopt(self, param: int, value: int) -> int:
        self.calls.append((param, value))
        return self.ok


def test_both_thresholds_are_raised_with_malloc_hs_parameter_numbers(monkeypatch) -> None:
    # must catch: the parameter numbers swapped or wrong (malloc.h: M_TRIM_THRESHOLD -1,
    # M_MMAP_THRESHOLD -3), one threshold left out, or a refused call reported as done
    libc = FakeLibc(ok=1)
    monkeypatch.setattr(ctypes, "CDLL", lambda name: libc)
    assert heap.keep_freed_memory() is True
    assert sorted(libc.calls) == [(-3, 32 * 2**20), (-1, 2**30)]
    monkeypatch.setattr(ctypes, "CDLL", lambda name: FakeLibc(ok=0))
    assert heap.keep_freed_memory() is False


def test_a_c_library_without_mallopt_is_skipped(monkeypatch) -> None:
    monkeypatch.setattr(ctypes, "CDLL", lambda name: object())  # musl: no mallopt
    assert heap.keep_freed_memory() is False

    def missing(name: str) -> None:
        raise OSError(name)

    monkeypatch.setattr(ctypes, "CDLL", missing)
    assert heap.keep_freed_memory() is False


# A fresh process mallocs and frees a 24 MiB block, below MMAP_THRESHOLD and far above
# glibc's default 128 KiB; prints the bytes mmapped for it and the heap kept after its free.
PROBE = """
import ctypes, ctypes.util, sys
from mrbench.learn.heap import keep_freed_memory

class Info(ctypes.Structure):  # struct mallinfo2 (glibc >= 2.33)
    _fields_ = [(n, ctypes.c_size_t) for n in (
        "arena ordblks smblks hblks hblkhd usmblks fsmblks uordblks fordblks keepcost".split())]

libc = ctypes.CDLL(ctypes.util.find_library("c"))
libc.mallinfo2.restype, libc.malloc.restype = Info, ctypes.c_void_p
libc.malloc.argtypes, libc.free.argtypes = [ctypes.c_size_t], [ctypes.c_void_p]
if sys.argv[1] == "tuned":
    assert keep_freed_memory() and keep_freed_memory()  # every trial calls it
before = libc.mallinfo2()
block = libc.malloc(24 << 20)
mapped = libc.mallinfo2().hblkhd - before.hblkhd
libc.free(block)
print(mapped, libc.mallinfo2().arena - before.arena)
"""


@pytest.mark.skipif(
    not GLIBC or not hasattr(ctypes.CDLL(ctypes.util.find_library("c")), "mallinfo2"),
    reason="glibc >= 2.33's mallinfo2",
)
@pytest.mark.parametrize(
    ("mode", "mapped", "kept"), [("default", True, False), ("tuned", False, True)]
)
def test_a_freed_update_sized_block_stays_in_the_heap_once_tuned(
    mode: str, mapped: bool, kept: bool
) -> None:
    # must catch: a threshold below the update's blocks (they are mmapped and handed back on
    # every free), or the heap's top trimmed after the free
    out = subprocess.run(
        [sys.executable, "-c", PROBE, mode], capture_output=True, text=True, check=True
    )
    mmapped, heap_kept = map(int, out.stdout.split())
    assert (mmapped >= 24 << 20, heap_kept >= 24 << 20) == (mapped, kept)
