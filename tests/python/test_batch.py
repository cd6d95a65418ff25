"""Batches: a Monte Carlo batch equals the same rollouts run one by one, bit
for bit, whatever the thread count; results come back in index order.

Run: ``pytest tests/python/test_batch.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import hyperplate as hp


def bits(a: np.ndarray) -> np.ndarray:
    """The raw bits, so that -0.0 != 0.0 and NaNs compare (bitwise equality)."""
    return np.ascontiguousarray(a).view(np.uint8)


@pytest.fixture(scope="module")
def setup() -> tuple[hp.Model, hp.Sinusoid, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    n = 7  # odd, so that no thread count below splits it evenly
    initial = np.column_stack(
        [rng.uniform(0.040, 0.060, n), rng.uniform(-0.01, 0.01, n), rng.uniform(-np.pi, np.pi, n)]
    )
    mu = rng.uniform(0.4, 0.8, n)
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12.0), frequency=5.0)
    return hp.Model.paper_disk(), motion, initial, mu


def test_batch_equals_single_rollouts_bitwise(setup) -> None:
    model, motion, initial, mu = setup
    batch = hp.simulate_batch(model, motion, initial, mu=mu, duration=0.3, threads=2)
    assert batch.object.shape == (len(mu), 301, 6)
    for i in range(len(mu)):
        one = hp.simulate(model.with_mu(float(mu[i])), motion, initial[i], duration=0.3)
        assert np.array_equal(bits(batch.object[i]), bits(one.object)), f"rollout {i} differs"
        assert np.array_equal(batch.status[i], one.status)
        assert np.array_equal(bits(batch.t), bits(one.t))
        assert np.array_equal(bits(batch.plate), bits(one.plate))
        assert np.array_equal(bits(batch[i].object), bits(one.object))


@pytest.mark.parametrize("threads", [1, 3, 8])
def test_batch_does_not_depend_on_thread_count(setup, threads: int) -> None:
    model, motion, initial, mu = setup
    ref = hp.simulate_batch(model, motion, initial, mu=mu, duration=0.2, threads=2)
    other = hp.simulate_batch(model, motion, initial, mu=mu, duration=0.2, threads=threads)
    assert np.array_equal(bits(ref.object), bits(other.object))
    assert np.array_equal(ref.status, other.status)


def test_final_only_batch_keeps_the_last_sample(setup) -> None:
    model, motion, initial, mu = setup
    full = hp.simulate_batch(model, motion, initial, mu=mu, duration=0.2)
    last = hp.simulate_batch(model, motion, initial, mu=mu, duration=0.2, keep_trajectories=False)
    assert last.object.shape == (len(mu), 1, 6)
    assert np.array_equal(bits(last.final), bits(full.final))
    assert np.array_equal(last.fell, full.fell)
    with pytest.raises(IndexError):
        last[0]


def test_default_mu_is_the_models(setup) -> None:
    model, motion, initial, _ = setup
    b = hp.simulate_batch(model, motion, initial[:2], steps=50)
    assert np.all(b.mu == model.object.mu)
    one = hp.simulate(model, motion, initial[1], steps=50)
    assert np.array_equal(bits(b.object[1]), bits(one.object))


def test_error_names_the_first_bad_rollout(setup) -> None:
    model, motion, initial, mu = setup
    bad = initial.copy()
    bad[4, 0] = np.nan
    bad[6, 1] = np.inf
    for threads in (1, 2, 7):
        with pytest.raises(hp.NonFiniteError, match=r"^rollout 4: "):
            hp.simulate_batch(model, motion, bad, mu=mu, steps=10, threads=threads)
    mus = mu.copy()
    mus[2] = -1.0
    with pytest.raises(hp.OutOfRangeError, match=r"^rollout 2: friction coefficient"):
        hp.simulate_batch(model, motion, initial, mu=mus, steps=10)


def test_empty_batch(setup) -> None:
    model, motion, _, _ = setup
    b = hp.simulate_batch(model, motion, np.zeros((0, 3)), steps=10)
    assert len(b) == 0


def test_batches_release_the_gil() -> None:
    # While a batch runs in a worker thread, the main thread keeps running
    # Python code: with the GIL held, its longest pause would be the whole
    # batch. Half the batch's duration is the bound (a busy 2-core machine
    # can still deschedule us for a while, but not for that long).
    import threading
    import time

    model = hp.Model.paper_disk()
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12.0), frequency=5.0)
    init = np.tile([0.05, 0.0, 0.0], (64, 1))
    t0 = time.perf_counter()
    hp.simulate_batch(model, motion, init, duration=0.5, threads=1, keep_trajectories=False)
    alone = time.perf_counter() - t0
    worker = threading.Thread(
        target=hp.simulate_batch, args=(model, motion, init), kwargs=dict(duration=0.5, threads=1, keep_trajectories=False)
    )
    gaps = []
    worker.start()
    last = time.perf_counter()
    while worker.is_alive():
        now = time.perf_counter()
        gaps.append(now - last)
        last = now
    worker.join()
    assert len(gaps) > 10
    assert max(gaps) < 0.5 * alone, (max(gaps), alone)


def test_long_batches_can_be_interrupted() -> None:
    # A signal during a batch (Ctrl-C's SIGINT, or here a SIGALRM from a
    # kernel interval timer, so that no helper thread has to be scheduled)
    # runs its Python handler at the next block boundary (about half a
    # million steps per thread) and its exception ends the batch, instead of
    # after the whole batch. The batch here is 20 blocks (about 11 s on two
    # idle cores, far more on a busy machine); the signal comes at 0.3 s, so
    # it must end after the first block: 8 s is the bound (one block took
    # about 2 s on this 2-core machine with other builds running).
    import signal
    import time

    class Interrupted(Exception):
        pass

    def handler(signum, frame):  # noqa: ARG001
        raise Interrupted()

    model = hp.Model(object=hp.Model.paper_disk().object, cells_across=4)
    motion = hp.Sinusoid(x_amplitude=0.008, theta_amplitude=-np.deg2rad(12.0), frequency=5.0)
    init = np.tile([0.05, 0.0, 0.0], (10_000, 1))
    old = signal.signal(signal.SIGALRM, handler)
    t0 = time.perf_counter()
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.3)
        with pytest.raises(Interrupted):
            hp.simulate_batch(model, motion, init, steps=2000, keep_trajectories=False)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)
    assert time.perf_counter() - t0 < 8.0
