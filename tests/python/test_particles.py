# The particle arrays are views of the engine's storage: no copy between reads, read-only,
# and they keep their World alive; adding particles from arrays is adding them one by one.
import gc

import numpy as np
import pytest

import dem


def grid_world(model, n=27, spacing=3.2e-3):
    k = round(n ** (1 / 3))
    g = np.stack(np.meshgrid(*[np.arange(k)] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    positions = 2e-3 + spacing * g
    w = dem.World(model)
    ids = w.add_particles(positions, np.full(len(positions), 1.5e-3), "glass")
    return w, positions, ids


def address(a):
    return a.__array_interface__["data"][0]


def test_views_share_the_engines_storage(small_scene):
    w, positions, _ = grid_world(small_scene.model)
    p = w.particles
    a, b = p.x, w.particles.x
    assert address(a) == address(b)
    assert np.shares_memory(a, b)
    assert np.shares_memory(p.vz, w.particles.vz)
    assert not a.flags.writeable and not a.flags.owndata
    with pytest.raises(ValueError):
        a[0] = 1.0
    assert np.array_equal(p.positions(), positions)


def test_a_view_follows_the_state_after_a_step(small_scene):
    w, _, _ = grid_world(small_scene.model)
    w.resolve_time_step()
    ids0, z0 = w.particles.id.copy(), w.particles.z.copy()
    p = w.particles  # the Particles object may be held across steps: it makes views on access
    w.step(50)
    # every particle of the loose grid fell (followed by id: a re-sort may move slots)
    assert np.all(p.z[np.argsort(p.id)] < z0[np.argsort(ids0)])


def test_a_view_keeps_its_world_alive(small_scene):
    w, positions, _ = grid_world(small_scene.model)
    x = w.particles.x
    del w
    gc.collect()
    assert np.array_equal(x, positions[:, 0])


def test_arrays_and_single_adds_give_the_same_world(small_scene):
    w, positions, ids = grid_world(small_scene.model)
    w2 = dem.World(small_scene.model)
    for x in positions:
        w2.add_particle(x, 1.5e-3, 0)
    assert list(ids) == list(range(len(positions)))
    for name in ("x", "y", "z", "radius", "inv_mass", "id", "material"):
        assert np.array_equal(getattr(w.particles, name), getattr(w2.particles, name)), name
    assert w.particles.id.dtype == np.int64 and w.particles.material.dtype == np.int32


def test_velocities_and_materials_per_particle(small_scene):
    w = dem.World(small_scene.model)
    x = np.array([[0.01, 0.01, 0.01], [0.015, 0.01, 0.01]])
    v = np.array([[0.1, 0.0, 0.0], [0.0, -0.2, 0.0]])
    w.add_particles(x, np.array([1e-3, 1.2e-3]), ["glass", 0], v)
    assert np.array_equal(w.particles.velocities(), v)
    assert len(w.particles) == 2 and len(w) == 2
