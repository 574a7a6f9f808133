"""The Dask executor adapter: a concurrent.futures.Executor on a loopback LocalCluster,
with lost workers and failed chunks retried and never counted twice."""

import concurrent.futures as cf
import os
import sys

import numpy as np
import pytest

from aebcheck.levers.executors import ExecutorError, dask_executor, make_executor

if os.environ.get("AEBCHECK_REQUIRE_DASK"):  # CI installs the extra: a missing one must fail
    import distributed
else:
    distributed = pytest.importorskip("distributed")
import cloudpickle  # a dependency of distributed

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import dask_faults

cloudpickle.register_pickle_by_value(dask_faults)


@pytest.fixture(scope="module")
def dask_ex():
    ex = make_executor("dask", jobs=2)
    yield ex
    ex.shutdown()


def test_is_a_concurrent_futures_executor_on_loopback(dask_ex):
    assert isinstance(dask_ex, cf.Executor)
    info = dask_ex.client.scheduler_info()
    assert all(addr.startswith("tcp://127.0.0.1:") for addr in info["workers"])
    futures = [dask_ex.submit(np.arange, k * 10, k * 10 + 10) for k in range(5)]
    assert all(isinstance(f, cf.Future) for f in futures)
    got = np.concatenate([f.result(timeout=30) for f in futures])
    assert np.array_equal(got, np.arange(50))
    assert list(dask_ex.map(abs, [-1, -2, 3])) == [1, 2, 3]


def test_failed_chunk_is_resubmitted_once(dask_ex, tmp_path):
    before = dask_ex.resubmissions
    f = dask_ex.submit(dask_faults.raise_once, str(tmp_path / "m"), np.arange, 0, 5)
    assert np.array_equal(f.result(timeout=30), np.arange(5))
    assert dask_ex.resubmissions == before + 1


def test_a_chunk_that_keeps_failing_reports_its_error(dask_ex):
    f = dask_ex.submit(dask_faults.always_raise, 1)
    with pytest.raises(ValueError, match="always fails"):
        f.result(timeout=30)


def test_lost_worker_is_rescheduled_without_double_counting(dask_ex, tmp_path):
    marker = str(tmp_path / "kill")
    futures = [
        dask_ex.submit(np.arange, 0, 10),
        dask_ex.submit(dask_faults.die_once, marker, np.arange, 10, 20),
        dask_ex.submit(np.arange, 20, 30),
    ]
    got = np.concatenate([f.result(timeout=60) for f in futures])
    assert np.array_equal(got, np.arange(30))
    assert os.path.exists(marker)  # the first attempt ran, and took its worker down


def test_bad_executor_choices():
    with pytest.raises(ExecutorError, match="unknown executor"):
        make_executor("ray")
    with pytest.raises(ExecutorError, match="needs --executor dask"):
        make_executor("local", scheduler="tcp://127.0.0.1:1")


def test_unreachable_scheduler_is_an_error_not_a_hang():
    with pytest.raises(ExecutorError, match="cannot reach"):
        dask_executor("tcp://127.0.0.1:9", timeout=1)


# --- sweeps on the cluster ----------------------------------------------------------------

from pathlib import Path  # noqa: E402

from aebcheck.levers.document import dumps, sweep_document  # noqa: E402
from aebcheck.levers.grid import parse_lever  # noqa: E402
from aebcheck.levers.sweep import run_sweep  # noqa: E402

BASELINE = str(Path(__file__).resolve().parents[2] / "models" / "aeb_highway_baseline.yaml")
LEVER = "functions.data_acquisition.activation.periodic.frequency=10Hz,15Hz,20Hz"
RUNS, CHUNK = 400, 100  # 4 chunks per configuration


@pytest.fixture(scope="module")
def local_doc():
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("SOURCE_DATE_EPOCH", "0")
        return dumps(sweep_document(run_sweep(BASELINE, [parse_lever(LEVER)], runs=RUNS, seed=5, jobs=1)))


class KillOnce(cf.Executor):
    """Delegates to ``inner``; the ``at``-th chunk takes its worker down on its first attempt."""

    def __init__(self, inner, marker, at):
        self.inner, self.marker, self.at, self.submitted = inner, marker, at, 0

    def submit(self, fn, /, *args, **kwargs):
        self.submitted += 1
        if self.submitted == self.at:
            return self.inner.submit(dask_faults.die_once, self.marker, fn, *args)
        return self.inner.submit(fn, *args, **kwargs)


def test_dask_sweep_equals_the_local_sweep(dask_ex, local_doc, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    sweep = run_sweep(BASELINE, [parse_lever(LEVER)], runs=RUNS, seed=5, executor=dask_ex, chunk_size=CHUNK)
    assert dumps(sweep_document(sweep)) == local_doc


def test_worker_killed_mid_sweep_loses_and_double_counts_nothing(dask_ex, local_doc, tmp_path, monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    marker = str(tmp_path / "killed")
    killing = KillOnce(dask_ex, marker, at=6)  # the second chunk of the second configuration
    sweep = run_sweep(BASELINE, [parse_lever(LEVER)], runs=RUNS, seed=5, executor=killing, chunk_size=CHUNK)
    assert os.path.exists(marker)  # a worker did die while running a chunk
    assert killing.submitted == 3 * RUNS // CHUNK  # the retry was Dask's, not a second submission
    assert [r.runs for r in sweep.results] == [RUNS] * 3
    assert all(o.decision.runs == RUNS for r in sweep.results for o in r.outcomes)
    assert dumps(sweep_document(sweep)) == local_doc


def test_the_window_follows_the_cluster_and_keeps_the_batch_identical(dask_ex):
    from aebcheck.model import load_model
    from aebcheck.sim import simulate
    from aebcheck.sim.montecarlo import WINDOW_PER_WORKER, submit_batch, workers

    dask_ex.client.wait_for_workers(2, timeout=60)  # a worker killed above may still be restarting
    assert dask_ex.max_workers == 2 == workers(dask_ex, None)  # two single-threaded workers
    model = load_model(BASELINE)
    pending = submit_batch(model, 800, 5, dask_ex, chunk_size=50)  # 16 chunks
    assert len(pending.futures) == WINDOW_PER_WORKER * 2  # the rest handed out as chunks come back
    got = pending.collect()
    ref = simulate(model, 800, 5, jobs=1)
    assert got.run_index.tolist() == ref.run_index.tolist() and got.times.tobytes() == ref.times.tobytes()


def test_dask_sweep_of_a_test_matrix_equals_the_local_sweep(dask_ex, monkeypatch):
    """Each configuration's model and its test cases' models go through one queue: the
    same bytes on Dask as inline."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "0")
    cases = str(Path(__file__).resolve().parents[1] / "data" / "cases" / "two_cases.yaml")
    lever = [parse_lever("functions.data_acquisition.params.r_max=110m,200m")]
    local = run_sweep(cases, lever, runs=100, seed=5, jobs=1)
    remote = run_sweep(cases, lever, runs=100, seed=5, executor=dask_ex, chunk_size=25)
    assert [r.failing_cases for r in remote.results] == [("HIGH",), ()]
    assert dumps(sweep_document(remote)) == dumps(sweep_document(local))
