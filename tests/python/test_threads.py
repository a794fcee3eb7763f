# Threads: step() releases the GIL, a World used from a second thread while it steps refuses
# that call (dem.Error) instead of racing, and two Worlds step in two threads to the same
# results as one after the other.
import threading

import numpy as np

import dem
from conftest import settled_world


def test_a_second_thread_is_refused_while_a_world_steps(small_scene):
    w = settled_world(small_scene, 10)
    n = 3000
    t = threading.Thread(target=w.step, args=(n,))
    t.start()
    ran = 0
    while t.is_alive():
        try:
            w.step(1)  # before or after the other thread's call, or refused: never inside it
            ran += 1
        except dem.Error as e:
            assert "in use by another thread" in str(e)
    t.join()
    # every step either thread was granted ran whole, and no other
    assert w.step_count == 10 + n + ran


def test_two_worlds_in_two_threads_match_one_after_the_other(small_scene):
    serial = [settled_world(small_scene, 10) for _ in range(2)]
    for w in serial:
        w.step(1000)
    parallel = [settled_world(small_scene, 10) for _ in range(2)]
    threads = [threading.Thread(target=w.step, args=(1000,)) for w in parallel]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, parallel):
        assert np.array_equal(a.particles.positions(), b.particles.positions())
