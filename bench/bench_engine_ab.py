"""Benchmark: the engine's cost per baseline run, A/B between checkouts.

Each checkout (a directory holding ``aebcheck/``, e.g. ``git worktree add /tmp/old <commit>``)
runs in a child process with ``PYTHONPATH`` set to it: ``--runs`` baseline runs on the
engine (``simulate_chunk(..., fast=False)``: the batch path bypassed) after a warm-up,
``--best`` times, and the best CPU time of the process (``time.process_time``: what other
work on a shared machine inflates far less than wall time) per run is printed. The
checkouts alternate, ``--rounds`` times, so that a change of load hits both alike.

``--callgrind`` counts instructions per run instead (valgrind; independent of the load):
the process with ``--runs`` runs minus the same process without them, with one BLAS
thread, a fixed hash seed and no address randomisation (each of which otherwise moves
the count by thousands of instructions per run).

    python bench/bench_engine_ab.py /tmp/old . [--runs 3000] [--best 5] [--rounds 2] [--callgrind]
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import subprocess
import sys
import tempfile
from pathlib import Path

CHILD = """
import sys, time
from aebcheck.model import load_model
from aebcheck.sim.montecarlo import simulate_chunk
from aebcheck.sim.run import plan_for
runs, best, model = int(sys.argv[1]), int(sys.argv[2]), load_model(sys.argv[3])
plan_for(model)
simulate_chunk(model, 1, 0, 50, fast=False)  # warm-up
times = []
for _ in range(best if runs else 0):
    start = time.process_time()
    simulate_chunk(model, 1, 0, runs, fast=False)  # the engine, not the batch path
    times.append((time.process_time() - start) / runs * 1e6)
print(" ".join(f"{t:.1f}" for t in times))
"""


def child(tree: Path, args: list[str], prefix: tuple[str, ...] = ()) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(tree), "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1"}
    cmd = [*prefix, sys.executable, "-c", CHILD, *args]
    # run from / so that the working directory's aebcheck (sys.path[0] of -c) cannot shadow tree's
    return subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, cwd="/")


def instructions(tree: Path, runs: int, model: str) -> float:
    """Instructions per run under callgrind: ``runs`` runs minus none."""
    counts = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (0, runs):
            cg = ["setarch", "-R", "valgrind", "--tool=callgrind", f"--callgrind-out-file={tmp}/cg.{n}"]
            out = child(tree, [str(n), "1", model], tuple(cg))
            counts.append(int(re.search(r"Collected : (\d+)", out.stderr).group(1)))  # type: ignore[union-attr]
    return (counts[1] - counts[0]) / runs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trees", nargs="+", type=Path, help="checkouts to compare (directories holding aebcheck/)")
    ap.add_argument("--runs", type=int, default=3000)
    ap.add_argument("--best", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--model", default="models/aeb_highway_baseline.yaml")
    ap.add_argument("--callgrind", action="store_true", help="instruction counts instead of CPU time")
    args = ap.parse_args()
    model = str((Path(__file__).resolve().parents[1] / args.model).resolve())
    print(f"machine: {platform.processor() or platform.machine()}, python {platform.python_version()}")
    print(f"load average {os.getloadavg()[0]:.1f}; {args.runs} runs of {args.model}")
    for r in range(args.rounds):
        for tree in args.trees:
            if args.callgrind:
                print(f"round {r + 1} {tree}: {instructions(tree, args.runs, model):,.0f} instructions/run")
            else:
                times = child(tree, [str(args.runs), str(args.best), model]).stdout.split()
                best = min(float(t) for t in times)
                print(f"round {r + 1} {tree}: {best:.1f} us/run CPU, best of {args.best} ({' '.join(times)})")
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
