#!/usr/bin/env python3
"""How many neighbour pairs, and lines of moving state, cross the cut between two threads'
slots, for the plain Morton curve of the cells, for the curve within the two halves of the
median plane across the longest axis, for that order with the layers within one cell of the
plane packed next to each other (the engine's order on beds from kSlabOrderMaxParticles up,
neighbor/spatial_sort.hpp), and for that order with its plane at the cut itself (tried and
dropped: docs/performance.md#tried-and-dropped).

    /usr/bin/python3 bench/split_lines.py out/liggghts/bed.csv     # the plate drag's bed

A bed file of x,y,z,radius columns (header line first), as bench/liggghts/prepare.py writes.
Pairs are those of the neighbour list: closer than r_i + r_j + skin, skin 0.2 d_min as the
plate drag's. Cells of the list's cutoff (2 r_max + skin) from the particles' lower corner,
as the engine's grid. For a cut at a fraction f of the slots it prints the pairs whose ends
lie on both sides, the particles at their ends, and the cache lines those particles occupy
in the 9 arrays a thread writes and the other reads (position, velocity, spin: 8 doubles a
line): each such line is a trip between the cores every step
(docs/performance.md#median-halves). The pair plan cuts near, not at, the middle (its split
balances work and the threads' paces): cuts at 0.48-0.54 are printed (the timing drag's sat
at 0.53-0.55 with the median plane).
"""
import sys

import numpy as np
from scipy.spatial import cKDTree

d = np.loadtxt(sys.argv[1], delimiter=',', skiprows=1)
x, r = d[:, :3], d[:, 3]
n = len(r)
skin = 0.2 * 2 * r.min()
cut = 2 * r.max() + skin
cells = np.floor((x - x.min(0)) / cut).astype(np.int64)


def spread(v):
    out = np.zeros_like(v)
    for b in range(21):
        out |= ((v >> b) & 1) << (3 * b)
    return out


key = spread(cells[:, 0]) | spread(cells[:, 1]) << 1 | spread(cells[:, 2]) << 2
pairs = cKDTree(x).query_pairs(cut, output_type='ndarray')
dist = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
pairs = pairs[dist < r[pairs[:, 0]] + r[pairs[:, 1]] + skin]
axis = int(np.argmax(cells.max(0)))  # the grid's longest axis (most cells)


def layered(f):
    """The engine's order with its plane at the fraction f of the particles (the median for
    f = 0.5): the halves, and the layers within one cell of the plane next to each other."""
    plane = np.sort(x[:, axis])[int(n * f)]
    upper = (x[:, axis] >= plane).astype(np.int64)
    near = np.abs(x[:, axis] - plane) < cut  # within one cell of the plane
    part = np.where(upper == 1, np.where(near, 2, 3), np.where(near, 1, 0))
    return np.lexsort((np.arange(n), key, part))


median = np.sort(x[:, axis])[n // 2]
orders = {
    'plain Morton': lambda f: np.lexsort((np.arange(n), key)),
    'median halves': lambda f: np.lexsort((np.arange(n), key, x[:, axis] >= median)),
    'median layers': lambda f: layered(0.5),  # the engine's (mortonOrder)
    'layers at cut': layered,  # the plane at the plan's cut (tried and dropped)
}
print(f"{n} particles, extent {np.ptp(x, 0) * 1e3} mm, {len(pairs)} list pairs, "
      f"longest axis {'xyz'[axis]}")
for name, make in orders.items():
    for f in (0.48, 0.5, 0.52, 0.54):
        order = make(f)
        slot = np.empty(n, np.int64)
        slot[order] = np.arange(n)
        a, b = slot[pairs[:, 0]], slot[pairs[:, 1]]
        m = int(n * f)
        across = (a < m) != (b < m)
        ends = np.unique(np.concatenate([a[across], b[across]]))
        lines = 9 * len(np.unique(ends // 8))
        print(f"{name:14s} cut at {f:.2f}: {across.sum():5d} pairs across, {len(ends):5d} "
              f"particles at their ends, {lines:5d} lines of moving state")
