# Making and dropping Worlds does not leak: resident memory after 1,000 more creations stays
# within a bound far below what 1,000 leaked Worlds would hold.
import gc

import numpy as np

import dem


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def make_and_drop(model, positions):
    w = dem.World(model)
    w.add_particles(positions, np.full(len(positions), 1.5e-3), 0)
    w.resolve_time_step()
    w.step(2)
    x = w.particles.x  # a view holds the World; dropping both frees it
    del w, x


def test_thousand_worlds_do_not_grow_memory(small_scene):
    positions = 2e-3 + 3.2e-3 * np.stack(np.meshgrid(*[np.arange(4)] * 3, indexing="ij"),
                                         axis=-1).reshape(-1, 3)
    for _ in range(100):  # warm up the allocator and pybind11's type caches
        make_and_drop(small_scene.model, positions)
    gc.collect()
    before = rss_bytes()
    for _ in range(1000):
        make_and_drop(small_scene.model, positions)
    gc.collect()
    grown = rss_bytes() - before
    # a World with 64 particles, its lists and effects is tens of kB: 1,000 leaked would be
    # tens of MB; 8 MB leaves room for the allocator's own slack
    assert grown < 8 * 2**20, f"RSS grew {grown / 2**20:.1f} MiB over 1,000 Worlds"
