# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Seeding and the random streams of the sensor models: one independent stream per sensor.

Seeding
-------
Every sensor of a run draws from its own :class:`numpy.random.Generator` (PCG64), seeded by
``SeedSequence(noise_seed, spawn_key=(sensor_key(name),))``: the child that
``SeedSequence(noise_seed).spawn`` would give at position ``sensor_key(name)``. The key is a
stable 64-bit hash of the sensor's name (BLAKE2b, not Python's salted ``hash``), so

- the same ``noise_seed`` and name give bit-identical draws on every run and machine with the
  same numpy;
- a sensor's draws do not depend on which other sensors exist, in what order they were made,
  or at what rates they run;
- different seeds, or different names under one seed, give statistically independent streams.

Consumption
-----------
A stream hands out one fixed-size set of standard normal deviates ``N(0, 1)`` (the sensor's
``width``) per sample instant, whether or not the sensor then outputs anything (an outage, a
dropout or a stuck output still consumes its set). The set for the ``n``-th instant since the
start (or a reset) is therefore always the same numbers: noise levels scale them when they are
used, so changing a level changes no draw. Draws are made in blocks (numpy fills its output
sequentially from the bit generator and keeps no cached deviate, so the values do not depend on
the block size; a test holds this).
"""

import hashlib
from operator import length_hint

import numpy as np

#: Sets of deviates drawn at once: amortises numpy's per-call overhead.
BLOCK = 256

#: Largest accepted ``noise_seed`` (ROS integer parameters are int64).
MAX_SEED = 2 ** 63 - 1


def sensor_key(name):
    """Return the stable 64-bit key of a sensor name: BLAKE2b-64 of its UTF-8 bytes, big-endian."""
    return int.from_bytes(hashlib.blake2b(name.encode('utf-8'), digest_size=8).digest(), 'big')


def checked_seed(noise_seed):
    """Return ``noise_seed`` as an int in [0, :data:`MAX_SEED`], else raise ValueError."""
    if isinstance(noise_seed, bool) or not isinstance(noise_seed, (int, np.integer)):
        raise ValueError(f'noise_seed must be an integer in [0, {MAX_SEED}]; '
                         f'got {noise_seed!r}')
    seed = int(noise_seed)
    if not 0 <= seed <= MAX_SEED:
        raise ValueError(f'noise_seed must be an integer in [0, {MAX_SEED}]; got {seed}')
    return seed


class NoiseStream:
    """
    The standard normal deviates of one sensor, one set of ``width`` per sample instant.

    Parameters
    ----------
    noise_seed : int
        The run's seed, in [0, :data:`MAX_SEED`].
    name : str
        The sensor's name; its :func:`sensor_key` selects the stream.
    width : int
        Deviates per sample instant.
    block : int
        Sets drawn per call into numpy (does not change the values).

    """

    def __init__(self, noise_seed, name, width, block=BLOCK):
        self._seed = checked_seed(noise_seed)
        self._key = sensor_key(name)
        self._width = int(width)
        self._block = int(block)
        self.reset()

    def reset(self):
        """Start the stream again from its first set."""
        sequence = np.random.SeedSequence(self._seed, spawn_key=(self._key,))
        self._generator = np.random.Generator(np.random.PCG64(sequence))
        self._array = np.empty((0, self._width))
        self._rows = iter(())
        self._drawn = 0

    def _refill(self):
        self._array = self._generator.standard_normal((self._block, self._width))
        self._rows = iter(self._array.tolist())
        self._drawn += self._block

    @property
    def position(self):
        """Return how many sets were handed out since the start or the last reset."""
        return self._drawn - length_hint(self._rows)

    @property
    def width(self):
        """Return the number of deviates per set."""
        return self._width

    def draw(self):
        """Return the next set: a list of ``width`` Python floats, N(0, 1)."""
        try:
            return next(self._rows)
        except StopIteration:
            self._refill()
            return next(self._rows)

    def take(self, count):
        """Return the next ``count`` sets as a float array of shape ``(count, width)``."""
        count = int(count)
        remaining = length_hint(self._rows)
        start = len(self._array) - remaining
        buffered = min(count, remaining)
        head = self._array[start:start + buffered].copy()
        for _ in range(buffered):
            next(self._rows)
        if buffered == count:
            return head
        rest = self._generator.standard_normal((count - buffered, self._width))
        self._drawn += count - buffered
        return np.concatenate((head, rest))


__all__ = ['BLOCK', 'MAX_SEED', 'NoiseStream', 'checked_seed', 'sensor_key']
