"""Throughput of a lever sweep with 1 and 2 workers (the speed-up figure).

    /tmp/venv/bin/python bench/bench_sweep.py                    # 20 configurations x 20,000 runs
    /tmp/venv/bin/python bench/bench_sweep.py --configs 2 --runs 500 --workers 1,2   # a smoke test
    /tmp/venv/bin/python bench/bench_sweep.py --executor dask     # the same on a loopback LocalCluster

The sweep varies the sensor frequency of the baseline from 10 Hz in steps of
0.5 Hz. For each worker count it prints wall time, runs per second and the
speed-up over one worker, and checks that every worker count gave the same
sweep.json bytes (common random numbers, results independent of the executor).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from aebcheck.levers.document import dumps, sweep_document  # noqa: E402
from aebcheck.levers.executors import make_executor  # noqa: E402
from aebcheck.levers.grid import parse_lever  # noqa: E402
from aebcheck.levers.sweep import execute_sweep, prepare_sweep  # noqa: E402

MODEL = str(ROOT / "models" / "aeb_highway_baseline.yaml")
FREQ = "functions.data_acquisition.activation.periodic.frequency"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--configs", type=int, default=20, help="configurations (sensor frequencies)")
    ap.add_argument("--runs", type=int, default=20_000, help="runs per configuration")
    ap.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    ap.add_argument("--executor", choices=("local", "dask"), default="local")
    ap.add_argument("--seed", type=int, default=20251001)
    args = ap.parse_args()
    os.environ["SOURCE_DATE_EPOCH"] = "0"  # compare documents byte for byte
    lever = parse_lever(f"{FREQ}=10Hz..{10 + 0.5 * (args.configs - 1)}Hz:0.5Hz")
    plan = prepare_sweep(MODEL, [lever])
    total = args.configs * args.runs
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"{platform.system()} {platform.release()}"
    )
    print(f"sweep: {args.configs} configurations x {args.runs} runs = {total} runs, executor {args.executor}")
    timings: dict[int, float] = {}
    documents: dict[int, str] = {}
    for workers in (int(w) for w in args.workers.split(",")):
        executor = make_executor(args.executor, jobs=workers)
        try:
            if args.executor == "local":  # start the processes before the clock, as Dask's cluster is
                list(executor.map(abs, range(workers)))
            start = time.perf_counter()
            sweep = execute_sweep(plan, runs=args.runs, seed=args.seed, executor=executor, jobs=workers)
            timings[workers] = time.perf_counter() - start
        finally:
            executor.shutdown()
        documents[workers] = dumps(sweep_document(sweep))
        reference = next(iter(timings))  # speed-up relative to the first worker count (1 by default)
        print(
            f"  {workers} worker(s): {timings[workers]:7.2f} s  {total / timings[workers]:10.0f} runs/s  "
            f"speed-up {timings[reference] / timings[workers]:.2f}x over {reference}",
            flush=True,
        )
    identical = len(set(documents.values())) == 1
    print(f"results identical across worker counts: {'yes' if identical else 'NO'}")
    passing = [r.configuration.label.split("=")[1] for r in sweep.results if r.verdict == "pass"]
    print(f"passing configurations: {', '.join(passing) or 'none'}")
    return 0 if identical else 1


if __name__ == "__main__":
    sys.exit(main())
