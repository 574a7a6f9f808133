"""Monte Carlo driver: reproducibility across executors and chunking, the
per-run seeding contract, progress and interruption."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest

from aebcheck.sim import Interrupted, draws, simulate, simulate_chunk, simulate_run
from aebcheck.sim.trace import Batch


def assert_same(a: Batch, b: Batch) -> None:
    assert a.step_ids == b.step_ids
    for name in ("run_index", "v0", "times", "speed", "gap", "events"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape
        assert x.tobytes() == y.tobytes(), name  # bit-identical, NaN included


def test_jobs_and_chunking_give_bit_identical_batches(baseline):
    ref = simulate(baseline, 600, 42, jobs=1)
    assert ref.runs == 600 and list(ref.run_index) == list(range(600))
    assert_same(ref, simulate(baseline, 600, 42, jobs=2))
    assert_same(ref, simulate(baseline, 600, 42, jobs=2, chunk_size=7))
    assert_same(ref, simulate(baseline, 600, 42, jobs=1, chunk_size=600))
    with cf.ThreadPoolExecutor(3) as pool:
        assert_same(ref, simulate(baseline, 600, 42, executor=pool, chunk_size=50))
    other = simulate(baseline, 600, 43, jobs=1)
    assert other.times.tobytes() != ref.times.tobytes()


def test_a_run_does_not_depend_on_the_number_of_runs(baseline):
    big = simulate(baseline, 300, 9, jobs=1)
    part = simulate_chunk(baseline, 9, 250, 300)
    assert_same(Batch.concat([big]), big)
    np.testing.assert_array_equal(part.times, big.times[250:])
    tr = simulate_run(baseline, 277, 9)
    assert [tr.steps[s].time_ns for s in big.step_ids] == big.times[277].tolist()
    assert big.events[277] == 0  # the batch path counts no engine entries
    assert tr.events == simulate_chunk(baseline, 9, 277, 278, fast=False).events[0]


def test_batch_columns_are_all_steps_black_box_copy_their_realization(baseline):
    b = simulate(baseline, 50, 1, jobs=1)
    assert b.step_ids == tuple(s.id for s in baseline.steps)
    for bb, wb in baseline.chain("ec_white_box").realizes:
        np.testing.assert_array_equal(b.time(bb), b.time(wb))
        np.testing.assert_array_equal(b.gap[:, b.col(bb)], b.gap[:, b.col(wb)])


def test_streams_follow_the_philox_counter_contract():
    seed, i = 1234, 17
    k = np.random.SeedSequence(seed).generate_state(2, np.uint64)
    for purpose, index in ((0, 0), (1, 0), (1, 3), (2, 0), (4, 1)):
        ref = np.random.Philox(key=k, counter=np.array([0, i, purpose, index], dtype=np.uint64))
        expected = np.random.Generator(ref).random(4)
        np.testing.assert_array_equal(draws.stream(seed, i, purpose, index).random(4), expected)
    # distinct runs / purposes / indices are distinct streams
    heads = {draws.bits(seed, r, p, f).random_raw(1)[0] for r in (0, 1) for p in (0, 1) for f in (0, 1)}
    assert len(heads) == 8


@pytest.mark.parametrize("seed", [0, 7, 2**70 + 3])
def test_vectorised_philox_is_numpys_philox(seed):
    runs = np.array([0, 1, 99, 2**40 + 5], dtype=np.uint64)
    got = draws.words(seed, runs, draws.BEHAVIOR, 2, 12)
    for row, i in zip(got, runs.tolist(), strict=True):
        np.testing.assert_array_equal(row, draws.bits(seed, i, draws.BEHAVIOR, 2).random_raw(12))
        # a generator positioned at block 2 continues at word 8
        np.testing.assert_array_equal(row[8:], draws.bits(seed, i, draws.BEHAVIOR, 2, block=2).random_raw(4))


def test_prefetched_draws_equal_drawing_on_demand():
    phases, heads = draws.prefetch(5, 10, 13, 3, {0: 8})
    for k, i in enumerate(range(10, 13)):
        assert phases[k] == draws.bits(5, i, draws.PHASES).random_raw(3).tolist()
        assert heads[0][k] == draws.stream(5, i, draws.BEHAVIOR, 0).random(8).tolist()
        # the head, then on-demand blocks, is the stream's sequence
        block = draws.UniformBlock(draws.Stream(5, i, draws.BEHAVIOR, 0, heads[0][k]), size=3)
        assert [block.next() for _ in range(20)] == draws.stream(5, i, draws.BEHAVIOR, 0).random(20).tolist()


def test_bernoulli_is_next_below_p_across_the_head_and_the_blocks():
    """bernoulli reads the block itself (next() inline): the same uniforms in the same
    order as next(), through the prefetched head and each block fetched on demand."""
    _, heads = draws.prefetch(5, 0, 1, 0, {0: 4})
    ps = [0.1 * (k % 10) for k in range(23)]
    a = draws.UniformBlock(draws.Stream(5, 0, draws.BEHAVIOR, 0, heads[0][0]), size=3)
    b = draws.UniformBlock(draws.Stream(5, 0, draws.BEHAVIOR, 0), size=5)
    assert [a.bernoulli(p) for p in ps] == [b.next() < p for p in ps]
    assert a.next() == b.next()  # and it leaves the stream where next() would


def test_raw_uniforms_equal_generator_random_and_blocks_do_not_matter():
    block = draws.UniformBlock(draws.Stream(5, 0, 1, 0), size=3)
    got = [block.next() for _ in range(10)]
    assert got == draws.stream(5, 0, 1, 0).random(10).tolist()


def test_prefetched_and_single_runs_agree(baseline):
    from aebcheck.sim.run import plan_for, run_row

    plan = plan_for(baseline)
    chunk = simulate_chunk(baseline, 8, 40, 60, fast=False)  # the engine's prefetched draws
    for k, i in enumerate(range(40, 60)):
        row = run_row(plan, 8, i)  # draws made here, not prefetched
        assert row[1] == chunk.times[k].tolist() and row[4] == chunk.events[k]


def test_phase_from_word_is_uniform_over_the_period():
    words = draws.bits(0, 0, 0).random_raw(20000).tolist()
    phases = np.array([draws.phase_from_word(w, 0, 99) for w in words])
    assert phases.min() == 0 and phases.max() == 99
    counts = np.bincount(phases, minlength=100)
    assert counts.min() > 140 and counts.max() < 270  # ~200 each
    assert draws.phase_from_word(0, 5, 9) == 5 and draws.phase_from_word(2**64 - 1, 5, 9) == 9


def test_progress_reports_completed_runs(baseline):
    seen = []
    simulate(baseline, 250, 1, jobs=1, chunk_size=100, progress=seen.append)
    assert seen == [100, 200, 250]
    seen.clear()
    simulate(baseline, 250, 1, jobs=2, chunk_size=100, progress=seen.append)
    assert len(seen) == 3 and seen == sorted(seen) and seen[-1] == 250 and set(seen) <= {50, 100, 150, 200, 250}


def test_zero_runs(baseline):
    b = simulate(baseline, 0, 1, jobs=1)
    assert b.runs == 0 and b.times.shape == (0, len(baseline.steps))


def _interrupt_after_first(completed: int) -> None:
    raise KeyboardInterrupt


@pytest.mark.parametrize("jobs", [1, 2])
def test_keyboard_interrupt_stops_and_returns_completed_runs(baseline, jobs):
    with pytest.raises(Interrupted) as info:
        simulate(baseline, 200_000, 3, jobs=jobs, chunk_size=200, progress=_interrupt_after_first)
    exc = info.value
    assert exc.completed == exc.partial.runs == 200  # the first chunk, not the 200 000 runs
    ref = simulate_chunk(baseline, 3, int(exc.partial.run_index[0]), int(exc.partial.run_index[0]) + 200)
    assert_same(exc.partial, ref)


def test_interrupt_stops_own_pool_workers(baseline, own_pools):
    pools, procs = own_pools, []

    def interrupt(completed):
        procs.extend(pools[0]._processes.values())  # the workers, while they run
        raise KeyboardInterrupt

    with pytest.raises(Interrupted):
        simulate(baseline, 100_000, 3, jobs=2, chunk_size=500, progress=interrupt)
    assert len(procs) == 2 and all(not p.is_alive() for p in procs)
    # the pool's manager thread ends too (nothing left blocking it, nor interpreter exit)
    manager = pools[0]._executor_manager_thread
    if manager is not None:
        manager.join(timeout=10)
        assert not manager.is_alive()


def test_interrupt_with_a_foreign_executor_cancels_pending_chunks(baseline):
    with cf.ThreadPoolExecutor(1) as pool, pytest.raises(Interrupted) as info:
        simulate(baseline, 50_000, 3, executor=pool, chunk_size=100, progress=_interrupt_after_first)
    assert info.value.completed == 100


def test_start_simulates_a_later_range_that_concatenates_to_the_whole(baseline):
    whole = simulate(baseline, 300, 12, jobs=1, chunk_size=70)
    later = simulate(baseline, 180, 12, start=120, jobs=2, chunk_size=50)
    assert later.run_index.tolist() == list(range(120, 300))
    assert_same(whole, Batch.concat([later, simulate(baseline, 120, 12, jobs=1)]))
    with pytest.raises(ValueError):
        simulate(baseline, 10, 12, start=-1)


class Recording(cf.Executor):
    """An executor that records every chunk handed to it and runs each at once
    (``inline``) or never (its futures stay pending)."""

    def __init__(self, inline: bool = True, on_submit=None):
        self.inline, self.on_submit = inline, on_submit
        self.futures: list[cf.Future] = []

    def submit(self, fn, /, *args, **kwargs):
        fut: cf.Future = cf.Future()
        self.futures.append(fut)
        if self.on_submit is not None:
            self.on_submit(len(self.futures))
        if self.inline:
            fut.set_result(fn(*args, **kwargs))
        return fut


def test_chunks_are_handed_out_lazily_a_bounded_window_at_a_time(baseline):
    from aebcheck.sim.montecarlo import WINDOW_PER_WORKER, submit_batch

    pending = submit_batch(baseline, 10**6, 5, Recording(inline=False), jobs=2, chunk_size=100)  # 10 000 chunks
    assert len(pending.futures) == WINDOW_PER_WORKER * 2
    pending.cancel()
    assert all(f.cancelled() for f in pending.futures)
    ex = Recording()
    pending = submit_batch(baseline, 1000, 5, ex, jobs=2, chunk_size=50)  # 20 chunks, a window of 8
    assert len(ex.futures) == 8
    assert_same(pending.collect(), simulate(baseline, 1000, 5, jobs=1))
    assert len(ex.futures) == 20  # the rest handed out as results came in


@pytest.mark.parametrize("window", [1, 3])
def test_a_small_window_on_a_pool_gives_the_same_batch(baseline, window):
    from aebcheck.sim.montecarlo import submit_batch

    with cf.ThreadPoolExecutor(2) as pool:
        got = submit_batch(baseline, 600, 42, pool, chunk_size=45, window=window).collect()
    assert_same(got, simulate(baseline, 600, 42, jobs=1))


def test_ctrl_c_while_handing_out_chunks_stops_before_the_next(baseline):
    import signal

    def ctrl_c_at_the_third(n):
        if n == 3:
            signal.raise_signal(signal.SIGINT)  # deferred: a request the submit loop acts on

    ex = Recording(inline=False, on_submit=ctrl_c_at_the_third)
    with pytest.raises(Interrupted) as info:
        simulate(baseline, 10**6, 5, executor=ex, jobs=4, chunk_size=100)
    assert not info.value.forced and info.value.completed == 0
    assert len(ex.futures) == 3 and all(f.cancelled() for f in ex.futures)


def test_a_failing_chunk_cancels_the_chunks_in_flight(baseline):
    from aebcheck.sim.montecarlo import submit_batch

    ex = Recording(inline=False)
    pending = submit_batch(baseline, 10_000, 5, ex, jobs=1, chunk_size=100)
    ex.futures[0].set_exception(RuntimeError("worker lost"))
    with pytest.raises(RuntimeError, match="worker lost"):
        pending.collect()
    assert len(ex.futures) == 4 and all(f.cancelled() for f in ex.futures[1:])
