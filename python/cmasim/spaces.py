"""Box: Gymnasium's ``gymnasium.spaces.Box`` when Gymnasium can be imported, else a minimal
class with the same interface (low, high, shape, dtype, sample(), contains(), seed(),
``in``), so the environments look the same to code written against Gymnasium.
"""

import numpy as np

try:  # pragma: no cover - depends on what is installed
    from gymnasium.spaces import Box  # noqa: F401
    HAVE_GYMNASIUM = True
except ImportError:
    HAVE_GYMNASIUM = False

    class Box:
        """A box in R^n: every element x[i] with low[i] <= x[i] <= high[i] (bounds may be
        infinite). The subset of ``gymnasium.spaces.Box`` that the environments need."""

        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            self.dtype = np.dtype(dtype)
            if shape is None:
                shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
            self.shape = tuple(int(s) for s in shape)
            self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
            if np.any(self.low > self.high):
                raise ValueError("Box: low must not exceed high")
            self._np_random = None
            if seed is not None:
                self.seed(seed)

        @property
        def np_random(self):
            if self._np_random is None:
                self.seed()
            return self._np_random

        def seed(self, seed=None):
            """Seeds the generator sample() draws from; returns [seed]."""
            self._np_random = np.random.default_rng(seed)
            return [seed]

        def is_bounded(self, manner="both"):
            below = bool(np.all(np.isfinite(self.low)))
            above = bool(np.all(np.isfinite(self.high)))
            return {"both": below and above, "below": below, "above": above}[manner]

        def sample(self, mask=None):
            """A random element: uniform where both bounds are finite, shifted exponential
            where one is, normal where neither is (as Gymnasium draws)."""
            if mask is not None:
                raise ValueError("Box.sample takes no mask")
            rng = self.np_random
            low = self.low.astype(np.float64)
            high = self.high.astype(np.float64)
            x = np.empty(self.shape, dtype=np.float64)
            both = np.isfinite(low) & np.isfinite(high)
            only_low = np.isfinite(low) & ~np.isfinite(high)
            only_high = ~np.isfinite(low) & np.isfinite(high)
            neither = ~np.isfinite(low) & ~np.isfinite(high)
            x[both] = rng.uniform(low[both], high[both])
            x[only_low] = low[only_low] + rng.exponential(size=only_low.sum())
            x[only_high] = high[only_high] - rng.exponential(size=only_high.sum())
            x[neither] = rng.normal(size=neither.sum())
            if np.issubdtype(self.dtype, np.integer):
                x = np.floor(x)
            return np.clip(x, low, high).astype(self.dtype)

        def contains(self, x):
            if not isinstance(x, np.ndarray):
                try:
                    x = np.asarray(x, dtype=self.dtype)
                except (ValueError, TypeError):
                    return False
            return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                        and np.all(x >= self.low) and np.all(x <= self.high))

        def __contains__(self, x):
            return self.contains(x)

        def __eq__(self, other):
            return (isinstance(other, Box) and self.shape == other.shape
                    and self.dtype == other.dtype and np.array_equal(self.low, other.low)
                    and np.array_equal(self.high, other.high))

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"
