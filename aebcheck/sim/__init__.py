"""The simulation layer: engine, Monte Carlo (``docs/semantics.md``); the behaviors'
classes it runs come from their declarations (:mod:`aebcheck.behaviors`).

``simulate_run(model, run_index, seed) -> Trace``; ``simulate(model, runs, seed, ...)
-> Batch`` (raises :class:`Interrupted` on Ctrl-C); ``simulate_chunk`` (in
:mod:`aebcheck.sim.montecarlo`) for other executors.
"""

from aebcheck.sim.montecarlo import Interrupted, simulate, simulate_chunk
from aebcheck.sim.plan import SimulationError
from aebcheck.sim.run import simulate_run

__all__ = ["Interrupted", "SimulationError", "simulate", "simulate_chunk", "simulate_run"]
