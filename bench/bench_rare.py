"""Benchmark (issue 13): the time to decide a 1e-6 requirement on the 50 Hz variant of the
baseline (ECREQ-2, exact probability 9.05e-7) by the exact probability, by importance
sampling and by plain Monte Carlo, side by side; and ``optimize --method exact``.

* exact: the analytic evaluation of ECREQ-2 alone, the whole ``aebcheck run --method
  exact`` (which also simulates its Monte Carlo cross-check of --runs runs), and the issue's
  done-when command as written (the default ``--method auto``);
* importance sampling: cross-entropy stages plus the final biased runs (``--runs``), and the
  whole ``aebcheck run --rare``;
* plain Monte Carlo: the runs the Clopper-Pearson verdict needs at the exact rate (about 4e8)
  times the measured time per run on --jobs workers: extrapolated, not run.

Prints figures only.

    python bench/bench_rare.py [--runs 10000] [--jobs 2]
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "models" / "aeb_highway_baseline.yaml"
FREQ = "functions.data_acquisition.activation.periodic.frequency"
SETS = {FREQ: "50Hz", "requirements.ECREQ-2.acceptance.max_violation_rate": "1e-6"}
sys.path.insert(0, str(Path(__file__).parent))
from bench_run import cpu_model  # noqa: E402


def runs_needed(rate: float, limit: float, confidence: float) -> int:
    """The least runs whose Clopper-Pearson upper bound at ``round(rate N)`` violations
    falls to ``limit`` (``I_m(k+1, N-k) >= 1 - alpha/2``): doubling, then bisection."""
    from aebcheck.analysis.stats import betainc

    def decides(n: int) -> bool:
        k = int(rate * n + 0.5)
        return betainc(k + 1, n - k, limit) >= 1 - (1 - confidence) / 2

    hi = 1
    while not decides(hi):
        hi *= 2
    lo = hi // 2
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if decides(mid) else (mid, hi)
    return hi


def command(*args: str) -> float:
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, "-m", "aebcheck", "run", str(MODEL), *args, "-q", "--out", out]
        for path, value in SETS.items():
            cmd += ["--set", f"{path}={value}"]
        start = time.perf_counter()
        done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
        wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr}")
    return wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=20251001)
    args = ap.parse_args()
    from aebcheck.analysis.analytic import evaluate_analytically
    from aebcheck.analysis.rare import importance_estimate
    from aebcheck.levers.optimize import candidates, optimize
    from aebcheck.model import load_model
    from aebcheck.sim import simulate

    load = os.getloadavg()[0]
    print(f"machine: {cpu_model()}, {os.cpu_count()} CPUs, python {platform.python_version()}, load {load:.1f}")
    model = load_model(str(MODEL), overrides=SETS)
    acceptance = model.requirement("ECREQ-2").acceptance

    start = time.perf_counter()
    p = evaluate_analytically(model, only={"ECREQ-2"}).constraint("ECREQ-2").probability
    exact_s = time.perf_counter() - start
    assert p is not None
    print(f"exact: P = {p.value:.4g} +- {p.error_bound:.1e} in {exact_s:.3f} s (ECREQ-2 alone)")
    jobs = ("--runs", str(args.runs), "--jobs", str(args.jobs))
    print(f"  aebcheck run --method exact --runs {args.runs}: {command('--method', 'exact', *jobs):.2f} s wall")
    print(f"  aebcheck run (the default --method auto: the issue's done-when): {command(*jobs):.2f} s wall")

    start = time.perf_counter()
    est = importance_estimate(model, "ECREQ-2", args.seed, args.runs, jobs=args.jobs)
    is_s = time.perf_counter() - start
    assert est is not None
    lo, hi = est.interval
    print(
        f"importance sampling: {est.estimate:.4g} [{lo:.3g}, {hi:.3g}] @{est.confidence:g}, ESS {est.ess:.0f}, "
        f"{est.stages} cross-entropy stages + {args.runs} runs in {is_s:.2f} s on {args.jobs} workers "
        f"(contains the exact value: {lo <= p.value <= hi})"
    )
    # --method mc: under the default, ECREQ-2's exact value would decide before importance sampling
    print(
        f"  aebcheck run --method mc --rare --runs {args.runs}: {command('--method', 'mc', '--rare', *jobs):.2f} s wall"
    )

    sample = 20_000
    start = time.perf_counter()
    simulate(model, sample, args.seed, jobs=args.jobs)
    per_run = (time.perf_counter() - start) / sample
    n = runs_needed(p.value, acceptance.max_violation_rate, acceptance.confidence)
    print(
        f"plain Monte Carlo: {n:.3g} runs needed at the exact rate; {per_run * 1e6:.1f} us/run on {args.jobs} "
        f"workers ({sample} runs measured) -> about {n * per_run / 3600:.1f} h (extrapolated)"
    )

    marks: list[float] = []
    start = time.perf_counter()
    opt = optimize(
        str(MODEL),
        FREQ,
        candidates("10Hz..20Hz", "0.5Hz"),
        runs=2000,
        max_runs=32000,
        jobs=args.jobs,
        method="exact",
        on_point=lambda value, result: marks.append(time.perf_counter()) if result.runs == 0 else None,
    )
    wall = time.perf_counter() - start
    print(
        f"optimize --method exact 10Hz..20Hz step 0.5Hz: {opt.found.text if opt.found else None} "
        f"(fails at {opt.neighbour.text if opt.neighbour else None}); {len(marks)} exact evaluations in "
        f"{marks[-1] - start:.2f} s (the search without simulating), then {opt.total_runs} runs at the found "
        f"value: {wall:.2f} s in all"
    )


if __name__ == "__main__":
    main()
