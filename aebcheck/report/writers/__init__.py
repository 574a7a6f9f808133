"""Output formats of the dossier: a registry of writers by format name, one module each.

The shipped writers (:data:`DEFAULT`, the formats a dossier has unless
``--format`` says otherwise) are this package's modules ``html`` (dossier.html),
``markdown`` (``md``: dossier.md and its figures), ``json`` (results.json) and
``junit`` (junit.xml); each declares its name, its files and its render
function (:class:`~aebcheck.report.writers.base.Writer`). The ``--format``
choices and help texts of ``aebcheck run`` and ``aebcheck report``,
:func:`aebcheck.report.write.parse_formats` and what a dossier directory may
hold all come from here.

Third-party writers are installed Python packages that declare an entry point
in the group :data:`GROUP` (``aebcheck.writers``): its name is the format name,
its value (``package.module:attribute``) a :class:`Writer` instance or
subclass. Plugins are loaded the first time the registry is consulted in full
(:func:`writers`, or :func:`writer` of a name not yet registered); one that
does not import, is not a writer, names another format than its entry point,
or declares files another format writes is a :class:`WriterError` naming the
plugin and its distribution, never a traceback. ``docs/extending.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from aebcheck.model.problems import did_you_mean
from aebcheck.report.writers import html, json, junit, markdown
from aebcheck.report.writers.base import ReportError, Request, Writer, WriterError, overlap, problems

if TYPE_CHECKING:
    from importlib.metadata import EntryPoint

#: the entry-point group of third-party writers
GROUP = "aebcheck.writers"
#: the writers this package ships
SHIPPED: tuple[Writer, ...] = (html.WRITER, markdown.WRITER, json.WRITER, junit.WRITER)
#: the formats of a dossier when ``--format`` is not given, in dossier order
DEFAULT: tuple[str, ...] = tuple(w.name for w in SHIPPED)

_BY_NAME: dict[str, Writer] = {}
_LOADED: set[str] = set()  # entry points (by name) already registered


class UnknownFormat(ReportError):
    """No writer of that name is registered."""


def register(w: Writer) -> Writer:
    """Add ``w`` under ``w.name`` (after those registered before it: the order of
    ``--format`` choices and of a dossier's files). A malformed writer, a name
    already taken or a file another writer produces is a :class:`WriterError`."""
    found = problems(w)
    if found:
        raise WriterError(f"cannot register output format {getattr(w, 'name', '?')!r}: {'; '.join(found)}")
    if w.name in _BY_NAME:
        raise WriterError(f"output format {w.name!r} is already registered")
    for other in _BY_NAME.values():
        clash = overlap(w, other)
        if clash is not None:
            raise WriterError(f"output format {w.name!r} would write {clash}, which format {other.name!r} writes")
    _BY_NAME[w.name] = w
    return w


def unregister(name: str) -> None:
    """Remove the writer ``name`` (for tests that register one of their own)."""
    del _BY_NAME[writer(name).name]
    _LOADED.discard(name)


def writers() -> tuple[Writer, ...]:
    """Every writer, shipped ones first, plugins loaded."""
    load_plugins()
    return tuple(_BY_NAME.values())


def writer(name: str) -> Writer:
    """The writer of format ``name``; :class:`UnknownFormat` listing the registered ones."""
    if name not in _BY_NAME:
        load_plugins()
    try:
        return _BY_NAME[name]
    except KeyError:
        raise UnknownFormat(f"unknown format {name!r}{did_you_mean(name, _BY_NAME)}; "
                            f"choose from {','.join(_BY_NAME)}") from None


def names() -> tuple[str, ...]:
    """Every format name, in registry order, plugins loaded."""
    return tuple(w.name for w in writers())


def registered() -> tuple[str, ...]:
    """The format names registered so far, loading no plugin."""
    return tuple(_BY_NAME)


def advertised() -> tuple[str, ...]:
    """The registered format names and those of installed plugins, without importing
    any plugin (for ``--help``, which must stay fast and work beside a broken one)."""
    return tuple(_BY_NAME) + tuple(ep.name for ep in _entry_points() if ep.name not in _BY_NAME)


def load_plugins() -> None:
    """Register every installed writer of :data:`GROUP` not yet registered;
    :class:`WriterError` for the first that cannot be used."""
    for ep in _entry_points():
        if ep.name in _LOADED:
            continue
        w = _load(ep)
        try:
            register(w)
        except WriterError as exc:
            raise WriterError(f"{_plugin(ep)}: {exc}") from None
        _LOADED.add(ep.name)


def _entry_points() -> list[EntryPoint]:
    from importlib.metadata import entry_points

    try:
        return list(entry_points(group=GROUP))
    except Exception:  # noqa: BLE001 - unreadable metadata of some other package: no plugins
        return []


def _plugin(ep: EntryPoint) -> str:
    dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist is not None else "an unknown distribution"
    return f"output format plugin {ep.name!r} ({ep.value}, from {dist})"


def _load(ep: EntryPoint) -> Writer:
    """The writer an entry point names (an instance, or a subclass instantiated)."""
    try:
        obj = ep.load()
        if isinstance(obj, type) and issubclass(obj, Writer):
            obj = obj()
    except (Exception, SystemExit) as exc:  # noqa: BLE001 - a plugin's defect: one clear line
        raise WriterError(f"{_plugin(ep)} cannot be loaded: {type(exc).__name__}: {exc}") from None
    if not isinstance(obj, Writer):
        raise WriterError(f"{_plugin(ep)} is not a writer: {ep.value} is a {type(obj).__name__}, "
                          "not an aebcheck.report.writers.Writer (instance or subclass)")
    if getattr(obj, "name", None) != ep.name:
        raise WriterError(f"{_plugin(ep)} names format {getattr(obj, 'name', None)!r}, "
                          f"not its entry point's {ep.name!r}")
    return obj


for _w in SHIPPED:
    register(_w)

__all__ = [
    "DEFAULT", "GROUP", "SHIPPED", "ReportError", "Request", "UnknownFormat", "Writer", "WriterError", "advertised",
    "load_plugins", "names", "register", "registered", "unregister", "writer", "writers",
]
