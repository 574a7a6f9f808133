"""Bounds on the work one command may ask for: Monte Carlo runs and worker processes
(docs/model-format.md, "Limits"). A leaf module, so that the command line can
show them in its help without importing the layers.
"""

from __future__ import annotations

import os

#: most Monte Carlo runs of one simulation (``--runs``, ``simulation.runs``, ``--max-runs``).
#: A batch keeps every run in memory (the baseline: 408 bytes a run, so 41 GB at the
#: limit) and simulates about 10 000 runs a second per core (1.4 h on 2 cores); zero
#: violations in 10^8 runs bound a rate below 3.0e-8 at 95 % confidence.
MAX_RUNS = 10**8

#: local worker processes per available core that ``--jobs`` may start: the runs are
#: CPU-bound, so workers beyond the cores only add memory (about 50 MB each) and
#: contention; twice leaves room for deliberate oversubscription
JOBS_PER_CORE = 2


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # no sched_getaffinity on this platform
        return os.cpu_count() or 1


def max_jobs() -> int:
    """Most local workers a command starts: :data:`JOBS_PER_CORE` x the available cores."""
    return JOBS_PER_CORE * available_cores()
