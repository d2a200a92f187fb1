"""The chunking of a sweep's grid: each chunk is one block of whole trailing rows of the grid,
one zarr chunk of the store's arrays and a contiguous range of designs in C order."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._params import shared_doc
from .names import _SWEEP_DOC


@dataclass(frozen=True)
class Chunking:
    """How a grid of ``shape`` is cut into chunks: each chunk is one zarr chunk of the N-d arrays.

    A chunk fixes the indices of the axes before ``axis`` (one value each), takes a range of
    ``chunks[axis]`` values of ``axis`` (shorter at its end) and every value of the axes after
    it. In the C-order flattening of the grid a chunk is a contiguous range of designs, and the
    chunks follow each other in order, so :func:`run_chunk` still gets ``start..stop``.

    Parameters
    ----------
    shape : tuple of int
        The grid's shape.
    chunks : tuple of int
        The chunk's shape (the zarr chunk shape).
    axis : int
        The axis split into ranges (-1 for a grid of no axes).
    """

    shape: tuple[int, ...]
    chunks: tuple[int, ...]
    axis: int

    @property
    def per_axis(self) -> int:
        """Chunks along ``axis``."""
        return 1 if not self.shape else -(-self.shape[self.axis] // self.chunks[self.axis])

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return math.prod(self.shape[: max(self.axis, 0)]) * self.per_axis

    def _split(self, i: int) -> tuple[int, int, int]:
        """Chunk ``i`` as (leading flat index, range start and stop along ``axis``)."""
        lead, q = divmod(i, self.per_axis)
        c = self.chunks[self.axis]
        return lead, q * c, min((q + 1) * c, self.shape[self.axis])

    @shared_doc(**_SWEEP_DOC)
    def bounds(self, i: int) -> tuple[int, int]:
        """Flat design indices of a chunk.

        {chunk}

        Returns
        -------
        tuple of int
            ``(start, stop)``.
        """
        if not self.shape:
            return 0, 1
        lead, lo, hi = self._split(i)
        trailing = math.prod(self.shape[self.axis + 1:])
        base = lead * self.shape[self.axis] * trailing
        return base + lo * trailing, base + hi * trailing

    @shared_doc(**_SWEEP_DOC)
    def block(self, i: int) -> tuple[slice, ...]:
        """A chunk as slices of the N-d arrays.

        {chunk}

        Returns
        -------
        tuple of slice
            One slice per axis of the grid.
        """
        if not self.shape:
            return ()
        lead, lo, hi = self._split(i)
        index = np.unravel_index(lead, self.shape[: self.axis]) if self.axis else ()
        return (tuple(slice(int(k), int(k) + 1) for k in index) + (slice(lo, hi),)
                + tuple(slice(0, s) for s in self.shape[self.axis + 1:]))

    @shared_doc(**_SWEEP_DOC)
    def key(self, i: int) -> str:
        """A chunk's key in a zarr v3 array (default chunk key encoding).

        {chunk}

        Returns
        -------
        str
            E.g. ``"c/0/3"``.
        """
        if not self.shape:
            return "c"
        lead, q = divmod(i, self.per_axis)
        index = []
        for size in reversed(self.shape[: self.axis]):  # plain ints: called per chunk
            lead, k = divmod(lead, size)
            index.append(k)
        index.reverse()
        index += [q] + [0] * (len(self.shape) - self.axis - 1)
        return "c/" + "/".join(map(str, index))


def grid_chunking(shape: tuple[int, ...], chunk_size: int) -> Chunking:
    """The chunks of at most ``chunk_size`` designs: whole trailing rows of the grid.

    The first axis whose trailing rows (the product of the later axes' sizes) fit in
    ``chunk_size`` is split into equal pieces of at most ``chunk_size // rows`` values.

    Parameters
    ----------
    shape : tuple of int
        The grid's shape.
    chunk_size : int
        The most designs per chunk, positive.

    Returns
    -------
    Chunking
        The chunking.
    """
    if not shape:
        return Chunking((), (), -1)
    rows = [math.prod(shape[j + 1:]) for j in range(len(shape))]
    axis = next(j for j in range(len(shape)) if rows[j] <= chunk_size)
    most = min(shape[axis], chunk_size // rows[axis])
    pieces = -(-shape[axis] // most)
    c = -(-shape[axis] // pieces)  # balanced: no sliver at the end
    return Chunking(tuple(shape), (1,) * axis + (c,) + tuple(shape[axis + 1:]), axis)
