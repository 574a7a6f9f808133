"""Which characters a string of a model (or of a results file) may hold.

YAML escapes (``"\\0"``, ``"\\x1b"``, ``"\\ud800"``) and JSON escapes can put
any code point into a string, past the filter on the raw file text. A string
is refused when it holds a character that corrupts an output or a terminal:

* C0 control characters (U+0000-U+001F), DEL (U+007F) and C1 controls
  (U+0080-U+009F): NUL and most C0 characters are not allowed in XML (junit.xml
  would not be well-formed), ESC and CSI drive terminals;
* lone surrogates (U+D800-U+DFFF): no UTF-8 encoding exists, so every output
  would fail to be written;
* the non-characters U+FFFE and U+FFFF (not allowed in XML).

Tab (U+0009) and line feed (U+000A) are allowed only where a text may span
lines, ``lines=True``: in a model the values of :data:`PROSE_KEYS`. Ids, titles,
names, quantities and keys are one line. A carriage return is refused
everywhere (YAML turns every line break of the file into a line feed, so one
can only come from an escape).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator

from aebcheck.model.problems import pointer

#: keys whose string values are prose and may hold tabs and line breaks
PROSE_KEYS = frozenset({"text", "description", "rationale"})

_ANY = "\x00-\x08\x0b-\x1f\x7f-\x9f\ud800-\udfff\ufffe\uffff"
_ALWAYS_BAD = re.compile(f"[{_ANY}]")
_ONE_LINE_BAD = re.compile(f"[\t\n{_ANY}]")
_NAMES = {0x00: "NUL", 0x09: "tab", 0x0A: "line break", 0x0D: "carriage return", 0x1B: "ESC", 0x7F: "DEL", 0x9B: "CSI"}


def bad_character(text: str, lines: bool = False) -> str | None:
    """Why ``text`` is refused (its first bad character, by code point and index),
    or None when every character is allowed. ``lines``: tab and line feed allowed."""
    found = (_ALWAYS_BAD if lines else _ONE_LINE_BAD).search(text)
    if found is None:
        return None
    code = ord(found.group())
    where = f"at character {found.start() + 1}"
    if 0xD800 <= code <= 0xDFFF:
        return f"lone surrogate U+{code:04X} {where}: not a character (a broken \\u escape, or bytes not in UTF-8)"
    if code in (0xFFFE, 0xFFFF):
        return f"non-character U+{code:04X} {where}"
    name = f" ({_NAMES[code]})" if code in _NAMES else ""
    if code in (0x09, 0x0A):
        return (
            f"{_NAMES[code]} {where} in a one-line value: only {', '.join(sorted(PROSE_KEYS))} "
            "may hold tabs and line breaks (fold a long value with '>-')"
        )
    return f"control character U+{code:04X}{name} {where}"


def printable(text: str) -> str:
    """``text`` with every character that :func:`bad_character` refuses (tab and
    line feed too) written as a Python escape, for a message that quotes it."""
    return _ONE_LINE_BAD.sub(lambda m: repr(m.group())[1:-1], text)


def is_prose(ptr: str) -> bool:
    """Whether the value at JSON pointer ``ptr`` is prose (its key is in :data:`PROSE_KEYS`)."""
    return ptr.rsplit("/", 1)[-1] in PROSE_KEYS


def nodes(data: object, base: str = "") -> Iterator[tuple[str, object]]:
    """Every node of plain data (dicts, lists, scalars) with its JSON pointer, parents
    first; without recursion, so any depth is safe."""
    stack: list[tuple[str, object]] = [(base, data)]
    while stack:
        ptr, value = stack.pop()
        yield ptr, value
        if isinstance(value, dict):
            stack.extend((ptr + pointer(k), v) for k, v in reversed(list(value.items())))
        elif isinstance(value, list):
            stack.extend((f"{ptr}/{i}", v) for i, v in reversed(list(enumerate(value))))


def string_problems(data: object, base: str = "", lines: Callable[[str], bool] = is_prose) -> list[tuple[str, str]]:
    """``(pointer, why)`` for every key and string of plain ``data`` that
    :func:`bad_character` refuses, in document order; ``lines(pointer)`` says where
    tabs and line breaks are allowed (by default in :data:`PROSE_KEYS`). A bad key
    is reported at its mapping and what it holds is not looked into (its pointer
    would carry the bad character into the message)."""
    out: list[tuple[str, str]] = []
    stack: list[tuple[str, object]] = [(base, data)]
    while stack:
        ptr, value = stack.pop()
        if isinstance(value, str):
            why = bad_character(value, lines=lines(ptr))
            if why:
                out.append((ptr, why))
        elif isinstance(value, dict):
            children = []
            for key, item in value.items():
                why = bad_character(str(key))
                if why:
                    out.append((ptr, f"key '{printable(str(key))}': {why}"))
                else:
                    children.append((ptr + pointer(key), item))
            stack.extend(reversed(children))
        elif isinstance(value, list):
            stack.extend(reversed([(f"{ptr}/{i}", item) for i, item in enumerate(value)]))
    return out
