"""The liner's oil strip (solver.lubrication.liner): exact cells, closed books.

Tolerances: every operation is a sum of a few products of exact cell lengths and
films, so the books close to round-off (1e-12).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from solver.lubrication.liner import LinerOil


def test_an_edge_crossing_the_liner_strip_in_many_steps_takes_all_its_oil():
    """The strip splits a cell where an edge stops in it, so sweeping ``[0, L]`` in
    seven uneven steps takes the oil of one sweep, where a strip of uniform cells
    would leave about ``(1 - 1/n)^n`` of a cell behind at each (a third, at n = 3);
    and each operation keeps the books (a deposit, a lay, the crank's wetting)."""
    widths = np.array([1.0, 2.0])
    film = np.array([3e-6, 5e-6])
    strip = LinerOil(2, -1e-3, 10e-3, 0.1e-3, 0.0)
    strip.set_below(-1e-3, 4e-6)  # every column wet to 4 um ...
    strip.lay(0.0, 6e-3, film)  # ... and the part a skirt edge will cross as it lays
    edges = [0.0, 0.3e-3, 0.35e-3, 1.7e-3, 1.71e-3, 4.0e-3, 5.999e-3, 6e-3]
    taken = sum(strip.empty(a, b) for a, b in itertools.pairwise(edges))
    np.testing.assert_allclose(taken, film * 6e-3, rtol=1e-12)
    assert strip.available(0.0, 6e-3) == pytest.approx([0.0, 0.0], abs=1e-24)
    before = strip.total(widths)
    strip.deposit(6e-3, 6.1e-3, np.array([1e-9, 2e-9]))  # a bow ahead of the edge
    assert strip.total(widths) - before == pytest.approx(5e-9, rel=1e-12)
    removed, laid = strip.lay(-0.5e-3, 0.5e-3, 0.5e-6)  # the oil ring's film
    assert removed == pytest.approx(4e-6 * 0.5e-3, rel=1e-12)
    np.testing.assert_allclose(laid, 0.5e-9, rtol=1e-12)
    total = strip.total(widths)
    added = strip.set_below(8e-3, 4e-6)
    assert strip.total(widths) == pytest.approx(total + float(widths @ added), rel=1e-12)
    # the edges between cells of one film go, and the books with them stay
    cells = strip.h.shape[1]
    strip.merge()
    assert strip.h.shape[1] < cells
    assert strip.total(widths) == pytest.approx(total + float(widths @ added), rel=1e-12)
    assert np.all(np.diff(strip.edges) > 0.0)


def test_the_film_at_a_height_is_the_cells():
    strip = LinerOil(1, 0.0, 10e-3, 0.0, 1e-6)
    strip.lay(2e-3, 4e-3, 3e-6)
    assert strip.film_at(1e-3) == pytest.approx([1e-6])
    assert strip.film_at(3e-3) == pytest.approx([3e-6])
    assert strip.film_at(4e-3) == pytest.approx([1e-6])  # at an edge: the cell above it
    assert strip.film_at(-1.0) == pytest.approx([1e-6])  # off the strip: its end cell
