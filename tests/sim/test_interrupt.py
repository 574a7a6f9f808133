"""Ctrl-C as a deferred request (aebcheck.sim.interrupt), and the hang it prevents:
a Ctrl-C that lands while ``concurrent.futures`` holds the futures' locks."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

from aebcheck.sim import interrupt

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
FREQ = "functions.data_acquisition.activation.periodic.frequency"


def test_first_ctrl_c_is_deferred_to_the_checkpoint_and_the_handler_restored():
    before = signal.getsignal(signal.SIGINT)
    with interrupt.deferred_sigint():
        interrupt.checkpoint()  # nothing requested: no-op
        signal.raise_signal(signal.SIGINT)  # no exception here
        assert interrupt.requested()
        with pytest.raises(KeyboardInterrupt):
            interrupt.checkpoint()
    assert signal.getsignal(signal.SIGINT) is before
    assert not interrupt.requested()


def test_second_ctrl_c_raises_at_once():
    with interrupt.deferred_sigint():
        signal.raise_signal(signal.SIGINT)
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)


def test_nested_blocks_share_the_outer_request():
    with interrupt.deferred_sigint():
        signal.raise_signal(signal.SIGINT)
        with interrupt.deferred_sigint():  # an inner block (a simulation in a sweep) does not forget it
            assert interrupt.requested()
        assert interrupt.requested()  # nor does leaving it
        with pytest.raises(KeyboardInterrupt):
            interrupt.checkpoint()


def test_an_ignored_sigint_stays_ignored():
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with interrupt.deferred_sigint():
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            signal.raise_signal(signal.SIGINT)
            assert not interrupt.requested()
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def test_outside_the_main_thread_it_does_nothing():
    seen = []

    def body():
        with interrupt.deferred_sigint():  # signal.signal would raise ValueError here
            seen.append(signal.getsignal(signal.SIGINT))

    before = signal.getsignal(signal.SIGINT)
    worker = threading.Thread(target=body)
    worker.start()
    worker.join()
    assert seen == [before]


# A child process in which the first wait on futures gets a real SIGINT while it
# holds some of the futures' locks: with a KeyboardInterrupt raised there, those
# locks stay held, the pool's manager thread blocks on them, and the interpreter
# never exits (what CI once showed). faulthandler turns a hang into a traceback.
_LANDS_IN_LOCKS = textwrap.dedent("""
    import faulthandler, signal, sys
    faulthandler.dump_traceback_later(45, exit=True)
    import concurrent.futures._base as base
    fired = []
    def enter(self):
        for i, f in enumerate(self.futures):
            f._condition.acquire()
            if i == 1 and not fired:
                fired.append(1)
                signal.raise_signal(signal.SIGINT)
    base._AcquireFutures.__enter__ = enter
""")

_SIMULATE = _LANDS_IN_LOCKS + textwrap.dedent(f"""
    from aebcheck.model import load_model
    from aebcheck.sim import Interrupted, simulate
    model = load_model({BASELINE!r})
    try:
        simulate(model, 40_000, 1, jobs=2, chunk_size=500)
    except Interrupted as exc:
        print("interrupted", exc.completed, exc.partial.runs)
""")

_SWEEP = _LANDS_IN_LOCKS + textwrap.dedent(f"""
    import sys
    from aebcheck.cli import main
    sys.argv = ["aebcheck", "sweep", {BASELINE!r}, "--vary", "{FREQ}=10Hz,20Hz", "--runs", "20000",
                "--jobs", "2", "--out", sys.argv[1]]
    main()
""")


def _run_child(code: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", code, *args],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )


def test_ctrl_c_inside_the_futures_locks_stops_simulate_and_the_process_exits():
    proc = _run_child(_SIMULATE)
    assert proc.returncode == 0, proc.stderr
    words = proc.stdout.split()
    assert words[0] == "interrupted" and words[1] == words[2] and int(words[1]) < 40_000, proc.stdout
    assert "stopping after the running chunks" in proc.stderr


def test_ctrl_c_inside_the_futures_locks_stops_a_sweep_with_exit_130(tmp_path):
    proc = _run_child(_SWEEP, str(tmp_path))
    assert proc.returncode == 130, proc.stderr
    assert "interrupted: PARTIAL sweep, 0 of 2 configurations" in proc.stderr and "Traceback" not in proc.stderr
    assert not any(tmp_path.iterdir())


def _forced_stop(baseline, pools, monkeypatch) -> list:
    """A second Ctrl-C while the first is handled; returns the workers as they were."""
    import aebcheck.sim.montecarlo as mc

    procs: list = []

    def first_ctrl_c(completed):
        procs.extend(pools[0]._processes.values())  # the workers, while they run
        raise KeyboardInterrupt  # the first Ctrl-C, acted on at a checkpoint

    def second_ctrl_c(self):
        raise KeyboardInterrupt  # the second one, landing while the first is handled

    monkeypatch.setattr(mc.PendingBatch, "cancel", second_ctrl_c)
    with pytest.raises(mc.Interrupted) as info:
        mc.simulate(baseline, 100_000, 3, jobs=2, chunk_size=500, progress=first_ctrl_c)
    assert info.value.forced and info.value.completed == 0 and info.value.partial.runs == 0
    return procs


def test_a_second_ctrl_c_while_the_first_is_handled_stops_the_workers_at_once(baseline, own_pools, monkeypatch):
    procs = _forced_stop(baseline, own_pools, monkeypatch)
    assert len(procs) == 2 and all(not p.is_alive() for p in procs)


def test_the_forced_stop_waits_for_the_pool_that_reaps_the_workers(baseline, own_pools, monkeypatch):
    """The pool's manager thread reaps the terminated workers too. What a loaded machine
    once showed, made likely: that thread reaps a worker first (waitpid) and records it
    late, so this thread's waitpid fails (ECHILD) and the worker still looks alive here,
    unless the forced stop waits for that thread."""
    import multiprocessing.popen_fork as popen_fork
    import os
    import time

    poll, late = popen_fork.Popen.poll, [1.5]  # seconds the manager thread takes to record its first reap

    def slow_to_record(self, flag=os.WNOHANG):
        if self.returncode is not None:
            return self.returncode
        if threading.current_thread() is threading.main_thread():
            time.sleep(0.2)  # let the manager thread reap first
            return poll(self, flag)
        try:
            pid, status = os.waitpid(self.pid, flag)
        except ChildProcessError:
            return None
        if pid == self.pid:
            time.sleep(late.pop() if late else 0)  # reaped; the exit code is recorded only now
            self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    monkeypatch.setattr(popen_fork.Popen, "poll", slow_to_record)
    procs = _forced_stop(baseline, own_pools, monkeypatch)
    assert len(procs) == 2 and all(not p.is_alive() for p in procs)
