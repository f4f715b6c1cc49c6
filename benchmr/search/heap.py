"""A binary min-heap of (key, item) pairs in two numba arrays: the open list of every search planner.

Compiled helpers over a pair of arrays ``keys`` (float64) and ``items`` (int64) and a size; a full heap is grown
by :func:`heap_grown`. Duplicates are allowed (searches push a state again when its key improves and skip stale
entries when they pop them), which is cheaper than a decrease-key.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def heap_push(keys: np.ndarray, items: np.ndarray, size: int, key: float, item: int) -> int:
    """Push onto a binary min-heap stored in ``keys``/``items``; returns the new size."""
    position = size
    keys[position] = key
    items[position] = item
    while position > 0:
        parent = (position - 1) // 2
        if keys[parent] <= keys[position]:
            break
        keys[parent], keys[position] = keys[position], keys[parent]
        items[parent], items[position] = items[position], items[parent]
        position = parent
    return size + 1


@njit(cache=True)
def heap_pop(keys: np.ndarray, items: np.ndarray, size: int) -> tuple[float, int, int]:
    """Pop the smallest key; returns (key, item, new size)."""
    key, item = keys[0], items[0]
    size -= 1
    keys[0] = keys[size]
    items[0] = items[size]
    position = 0
    while True:
        left = 2 * position + 1
        if left >= size:
            break
        smallest = left
        if left + 1 < size and keys[left + 1] < keys[left]:
            smallest = left + 1
        if keys[position] <= keys[smallest]:
            break
        keys[smallest], keys[position] = keys[position], keys[smallest]
        items[smallest], items[position] = items[position], items[smallest]
        position = smallest
    return key, item, size


@njit(cache=True)
def heap_grown(keys: np.ndarray, items: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The heap's arrays copied into arrays of twice the capacity."""
    new_keys = np.empty(2 * keys.size)
    new_items = np.empty(2 * items.size, dtype=np.int64)
    new_keys[: keys.size] = keys
    new_items[: items.size] = items
    return new_keys, new_items
