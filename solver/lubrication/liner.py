"""The oil on the liner that the sliding parts share.

A strip of liner holds a film piecewise constant along its height, per column round
the bore; the skirt's lands (:mod:`solver.skirt`) and the rings of the pack
(:mod:`solver.rings`) each sweep it, take what they meet and lay what they leave.
docs/model.md §Piston skirt (its oil supply) and §Oil carried from ring to ring.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LinerOil"]


class LinerOil:
    """The oil film on a strip of liner, per column across it, along a height ``s``
    (what a sliding part's edge sweeps: the skirt's lands, the rings) [m]; amounts per
    column are film times length [m^2] (times the column's width, a volume).

    The film is piecewise constant between edges. Every operation on an interval first
    puts edges at its ends, splitting the cells it cuts (exact: a cell's film is
    uniform), so an edge that crosses a cell in several steps takes just the oil it
    passes over and leaves none behind. Edges between cells that hold the same film in
    every column (emptied, laid by a ring, wet from below) are dropped by
    :meth:`merge`, which keeps a skirt's strip to a few dozen cells (24-77 at 2-0.5 deg).
    ``spread`` is the length a bow of oil pushed ahead of an edge takes (:meth:`deposit`);
    an edge within ``1e-6 spread`` of another is that one (0: only an equal one)."""

    def __init__(self, nx: int, s_min: float, s_max: float, spread: float, film: float):
        self.spread = spread  # the length a bow of oil pushed ahead of an edge takes [m]
        self.edges = np.array([s_min, s_max])
        self.h = np.full((nx, 1), film)
        self._snap = 1e-6 * spread  # an edge this near an existing one is that one

    def _edge(self, s: float) -> int:
        """The index of the edge at ``s`` (clipped to the strip), put there if new."""
        e = self.edges
        if s <= e[0]:
            return 0
        if s >= e[-1]:
            return len(e) - 1
        k = int(np.searchsorted(e, s))  # e[k - 1] < s <= e[k]
        if e[k] - s <= self._snap:
            return k
        if s - e[k - 1] <= self._snap:
            return k - 1
        # concatenate rather than np.insert, whose generality costs several times more
        # for these small arrays; the same values either way
        self.edges = np.concatenate((e[:k], (s,), e[k:]))
        h = self.h
        self.h = np.concatenate((h[:, :k], h[:, k - 1 : k], h[:, k:]), axis=1)
        return k

    def _cells(self, a: float, b: float) -> tuple[slice, np.ndarray]:
        """The cells that make up ``[min(a, b), max(a, b)]`` and their lengths."""
        lo = self._edge(min(a, b))
        hi = self._edge(max(a, b))  # at or after lo, so lo's index stands
        return slice(lo, hi), np.diff(self.edges[lo : hi + 1])

    def available(self, a: float, b: float) -> np.ndarray:
        """Oil on ``[a, b]`` per column [m^2]."""
        cells, length = self._cells(a, b)
        return self.h[:, cells] @ length

    def empty(self, a: float, b: float) -> np.ndarray:
        """Take all the oil on ``[a, b]``; returns it per column [m^2]."""
        cells, length = self._cells(a, b)
        taken = self.h[:, cells] @ length
        self.h[:, cells] = 0.0
        return taken

    def deposit(self, a: float, b: float, amount: np.ndarray) -> None:
        """Spread ``amount`` per column [m^2] evenly over ``[a, b]`` (over
        ``[a, a + spread]`` when the interval is empty)."""
        if abs(b - a) <= self._snap:
            b = a + self.spread
        cells, length = self._cells(a, b)
        total = float(length.sum())
        if total <= 0.0:  # wholly off the strip: cannot happen inside its margins
            raise AssertionError(f"liner strip: deposit at {a:.6e} m off the strip")
        self.h[:, cells] += (amount / total)[:, None]

    def lay(self, a: float, b: float, film: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """Replace the film on ``[a, b]`` by ``film`` [m]; returns the oil removed and
        the oil laid per column [m^2]."""
        cells, length = self._cells(a, b)
        removed = self.h[:, cells] @ length
        film = np.broadcast_to(np.asarray(film, float), (self.h.shape[0],))
        self.h[:, cells] = film[:, None]
        return removed, film * float(length.sum())

    def film_at(self, s: float) -> np.ndarray:
        """The film at ``s`` per column [m] (at an edge, the cell above it)."""
        k = int(np.searchsorted(self.edges, s, side="right")) - 1
        return self.h[:, min(max(k, 0), self.h.shape[1] - 1)].copy()

    def set_below(self, s: float, film: float) -> np.ndarray:
        """The film below ``s`` becomes ``film``: the oil thrown off the crank wets the
        exposed liner, the excess drains; returns the oil added (less the drained) per
        column [m^2]."""
        k = self._edge(s)
        added = (film - self.h[:, k:]) @ np.diff(self.edges[k:])
        self.h[:, k:] = film
        return added

    def merge(self) -> None:
        """Drop the edges between neighbouring cells of the same film in every column."""
        h = self.h
        starts = np.concatenate(([True], np.any(h[:, 1:] != h[:, :-1], axis=0)))
        if starts.all():
            return
        self.h = h[:, starts]
        self.edges = np.concatenate((self.edges[:-1][starts], self.edges[-1:]))

    def total(self, widths: np.ndarray) -> float:
        """All the oil on the strip [m^3]."""
        return float(widths @ (self.h @ np.diff(self.edges)))
