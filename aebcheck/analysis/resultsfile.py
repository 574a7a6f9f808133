"""Reading a results.json within the bounds a model has (docs/results-format.md, "Limits").

:func:`read_results_json` gives the parsed JSON data of a file, :func:`loads_bounded`
of a text. A file larger than :data:`MAX_BYTES` is refused by its size, unread
(:class:`~aebcheck.files.FileRefused`); nesting deeper than :data:`MAX_DEPTH`, more
than :data:`MAX_NODES` values and text that is not strict JSON
(:func:`~aebcheck.analysis.resultscheck.parse`) are a
:class:`~aebcheck.analysis.resultscheck.ResultsError`, never a RecursionError.
They check the shape only, before anything walks the data: whether it is a
results.json is for :func:`~aebcheck.analysis.resultscheck.check`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from aebcheck.analysis.resultscheck import ResultsError, parse
from aebcheck.files import read_bounded
from aebcheck.model import yamlsafe

#: bytes, as for a model; the shipped models' results.json hold about 100 KB
MAX_BYTES = yamlsafe.MAX_BYTES
#: nesting of arrays and objects: a model's own limit, plus the levels the results put
#: around its snapshot (``model.document``) and around their own entries
MAX_DEPTH = yamlsafe.MAX_DEPTH + 8
#: JSON values (every object, array, member value and element): ten times a model's
#: limit, room for the snapshot of the largest model plus some thousand requirements
#: (about 300 values each); the shipped models' results.json hold about 4000
MAX_NODES = 10 * yamlsafe.MAX_NODES


def loads_bounded(text: str) -> Any:
    """The JSON data of ``text`` if it keeps within the size, depth and node limits."""
    size = len(text.encode("utf-8", "surrogatepass"))
    if size > MAX_BYTES:
        raise ResultsError(f"too large ({size} bytes; a results.json is at most {MAX_BYTES} bytes)")
    data = parse(text)  # strict JSON; nesting beyond the decoder's recursion limit is refused there
    _check_shape(data)
    return data


def _check_shape(data: Any) -> None:
    """Depth and number of values, walked without recursion."""
    nodes, todo = 1, [(data, 1)]
    while todo:
        value, depth = todo.pop()
        if depth > MAX_DEPTH:
            raise ResultsError(f"nested deeper than {MAX_DEPTH} levels")
        children = value.values() if isinstance(value, dict) else value if isinstance(value, list) else ()
        nodes += len(children)
        if nodes > MAX_NODES:
            raise ResultsError(f"more than {MAX_NODES} values: too large for a results.json")
        todo.extend((child, depth + 1) for child in children)


def read_results_json(path: Path | str) -> Any:
    """The JSON data of the results file ``path`` (UTF-8), within the limits. A file
    that is not read (missing, not a regular file, over :data:`MAX_BYTES`) raises
    :class:`~aebcheck.files.FileRefused`, its content :class:`ResultsError`; the
    caller names the file."""
    raw = read_bounded(path, MAX_BYTES, "a results.json")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ResultsError(f"not UTF-8 text: byte 0x{raw[exc.start]:02x} at offset {exc.start}") from None
    return loads_bounded(text)
