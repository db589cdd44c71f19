"""One robot's uniform replay memory (§4.1) with profit sharing (eq. 4).

Each H × W camera frame is stored once. Transition j holds the frame f_j its state starts with;
its state is (f_j, f_{j-1}) — or (f_j, f_j) at an episode's start — and its next state is
(f_{j+1}, f_j). Frames live in a ring one slot longer than the transitions', so the oldest
transition's previous frame and the newest one's next frame are both still there. A full
memory holds (agent.replay_capacity + 1) × H × W bytes of frames.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import torch


class Batch(NamedTuple):
    """Views of the memory's own batch buffers: valid until its next `sample`."""

    obs: torch.Tensor  # (B, 2, H, W) uint8: current and previous frame
    actions: torch.Tensor  # (B,) int64
    rewards: torch.Tensor  # (B,) float32, after profit sharing
    next_obs: torch.Tensor  # (B, 2, H, W) uint8
    dones: torch.Tensor  # (B,) float32: 1 for a collision (no bootstrap)


class ReplayMemory:
    """Uniform replay of the last `capacity` transitions of one robot."""

    def __init__(self, capacity: int, frame_shape: tuple[int, int]) -> None:
        if capacity < 2:
            raise ValueError(f"agent.replay_capacity={capacity} is not allowed: >= 2")
        self.capacity = capacity
        self.frames = np.zeros((capacity + 1, *frame_shape), np.uint8)  # (C+1, H, W) uint8
        self.actions = np.zeros(capacity, np.int64)
        self.rewards = np.zeros(capacity, np.float32)
        self.dones = np.zeros(capacity, np.bool_)
        self.starts = np.zeros(capacity, np.bool_)  # the transition begins an episode
        self.open = np.zeros(capacity, np.bool_)  # its next frame will never come (cut off)
        self.count = 0  # transitions ever added; the newest has global index count - 1
        self._buffers: dict[int, tuple[Batch, tuple[np.ndarray, ...]]] = {}  # by batch size

    def __len__(self) -> int:
        return min(self.count, self.capacity)

    @property
    def nbytes(self) -> int:
        arrays = (self.frames, self.actions, self.rewards, self.dones, self.starts, self.open)
        return sum(a.nbytes for a in arrays)

    def add(self, frame: np.ndarray, action: int, reward: float, done: bool, start: bool) -> None:
        """Store the transition taken from the state whose current frame is `frame` (H, W)."""
        j = self.count
        self.frames[j % (self.capacity + 1)] = frame
        i = j % self.capacity
        self.actions[i], self.rewards[i], self.dones[i] = action, reward, done
        self.starts[i], self.open[i] = start, False
        self.count += 1

    def cut(self) -> None:
        """The newest transition will get no next frame (its episode was cut off): skip it."""
        if self.count and not self.dones[(self.count - 1) % self.capacity]:
            self.open[(self.count - 1) % self.capacity] = True

    def share_profit(self, reward: float, k: int, beta: float) -> None:
        """Eq. 4: r(t−i) += β^i r(t), i = 1..k, for the newest transition t.

        Stops at the episode's first transition and at the oldest one still stored.
        """
        t = self.count - 1
        oldest = max(0, self.count - self.capacity)
        for i in range(1, k + 1):
            if self.starts[(t - i + 1) % self.capacity] or t - i < oldest:
                break
            self.rewards[(t - i) % self.capacity] += beta**i * reward

    def sample(self, batch_size: int, rng: np.random.Generator) -> Batch:
        """`batch_size` transitions drawn uniformly (with replacement) from the sampleable ones."""
        oldest = max(0, self.count - self.capacity)
        newest = self.count - 2  # the newest transition still waits for its next frame
        if newest < oldest:
            raise ValueError("replay memory: no transition with a next frame yet")
        picked = np.empty(batch_size, np.int64)
        filled = 0
        for _ in range(1000):  # rejection: cut-off transitions are rare (one per stage change)
            j = rng.integers(oldest, newest + 1, size=batch_size - filled)
            j = j[~self.open[j % self.capacity]]
            picked[filled : filled + len(j)] = j
            filled += len(j)
            if filled == batch_size:
                return self._gather(picked)
        raise ValueError("replay memory: every stored transition is cut off")

    def _buffers_for(self, batch_size: int) -> tuple[Batch, tuple[np.ndarray, ...]]:
        """Preallocated sample buffers: a Batch of tensors and the numpy arrays they share."""
        if batch_size not in self._buffers:
            frame_shape = self.frames.shape[1:]
            arrays = (
                np.empty((batch_size, 2, *frame_shape), np.uint8),  # obs
                np.empty(batch_size, np.int64),  # actions
                np.empty(batch_size, np.float32),  # rewards
                np.empty((batch_size, 2, *frame_shape), np.uint8),  # next_obs
                np.empty(batch_size, np.float32),  # dones
                np.empty(batch_size, np.bool_),  # dones, as stored
                np.empty((batch_size, 2), np.int64),  # frame slots of the states
            )
            batch = Batch(*(torch.from_numpy(a) for a in arrays[:5]))
            self._buffers[batch_size] = batch, arrays
        return self._buffers[batch_size]

    def _gather(self, j: np.ndarray) -> Batch:
        """Fill the batch buffers in place: no allocation per sample beyond the index maths."""
        batch, arrays = self._buffers_for(len(j))
        obs, actions, rewards, next_obs, dones, done_flags, slots = arrays
        i = j % self.capacity
        slots[:, 0] = j
        slots[:, 1] = np.where(self.starts[i], j, j - 1)  # an episode's start repeats its frame
        np.take(self.frames, slots, axis=0, out=obs, mode="wrap")  # (B, 2, H, W) uint8, mod C+1
        slots[:, 1] = j
        slots[:, 0] = j + 1
        np.take(self.frames, slots, axis=0, out=next_obs, mode="wrap")
        np.take(self.actions, i, out=actions)
        np.take(self.rewards, i, out=rewards)
        np.take(self.dones, i, out=done_flags)
        dones[:] = done_flags
        return batch

    _ARRAYS = ("frames", "actions", "rewards", "dones", "starts", "open")

    def state_dict(self) -> dict[str, Any]:
        """The stored part only (a young memory is small); numpy arrays."""
        n = min(self.count, self.capacity)
        state: dict[str, Any] = {"count": self.count}
        for key in self._ARRAYS:
            array = getattr(self, key)
            state[key] = array[: n + 1 if key == "frames" else n].copy()
        return state

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for key in self._ARRAYS:
            values = np.asarray(state[key])
            getattr(self, key)[: len(values)] = values
        self.count = int(state["count"])
