"""Model variants for the analytic tests."""

import dataclasses

from aebcheck.model import types as t


def with_function(model, fid, **changes):
    """``model`` with function ``fid`` replaced field-wise."""
    return dataclasses.replace(
        model, functions=tuple(dataclasses.replace(f, **changes) if f.id == fid else f for f in model.functions)
    )


def periodic(period_ns, phase=None):
    return t.Periodic(period_ns, phase if phase is not None else t.UniformTime(0, period_ns - 1))
