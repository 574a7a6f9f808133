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
(:func:`writers`, or :func:`writer` of a name not yet registered). As for
behavior plugins (:mod:`aebcheck.model.registry`), one that cannot be used
(it does not import, is not a writer, names another format than its entry
point, declares files outside the dossier or files another format writes) is
skipped with a :class:`~aebcheck.model.registry.PluginWarning` naming it and
its distribution, and choosing its format is an error saying why; one whose
name is already a format's is a :class:`WriterError`, since ``--format`` would
not say which it means. Never a traceback. ``docs/dossier.md``.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import TYPE_CHECKING

from aebcheck.model.problems import did_you_mean
from aebcheck.model.registry import PluginWarning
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
_PLUGINS: dict[str, str] = {}  # format name -> the plugin that registered it (as _plugin names it)
_SKIPPED: dict[str, str] = {}  # format name -> why its plugin was skipped
_SEEN: set[str] = set()  # the plugins handled (as _plugin names them)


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
    _SEEN.discard(_PLUGINS.pop(name, ""))


def forget_plugins() -> None:
    """Unregister every plugin's writer and forget the skipped ones, so that the next
    consult discovers the installed plugins again (for tests)."""
    for name in list(_PLUGINS):
        unregister(name)
    _SKIPPED.clear()
    _SEEN.clear()


def writers() -> tuple[Writer, ...]:
    """Every writer, shipped ones first, plugins loaded."""
    load_plugins()
    return tuple(_BY_NAME.values())


def writer(name: str) -> Writer:
    """The writer of format ``name``; :class:`UnknownFormat` listing the registered
    ones, or saying why the plugin of that name was skipped."""
    if name not in _BY_NAME:
        load_plugins()
    if name in _BY_NAME:
        return _BY_NAME[name]
    if name in _SKIPPED:
        raise UnknownFormat(f"{_SKIPPED[name]}; so format {name!r} cannot be written")
    raise UnknownFormat(f"unknown format {name!r}{did_you_mean(name, _BY_NAME)}; choose from {','.join(_BY_NAME)}")


def skipped() -> Mapping[str, str]:
    """The formats whose plugin was skipped, with why (plugins loaded)."""
    load_plugins()
    return dict(_SKIPPED)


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
    """Register every installed writer of :data:`GROUP` not yet handled: one that
    cannot be used is skipped with a PluginWarning (once); one whose name another
    format has is a :class:`WriterError`."""
    for ep in _entry_points():
        what = _plugin(ep)
        if what in _SEEN:
            continue
        if ep.name in _BY_NAME:
            other = _PLUGINS.get(ep.name) or ("built-in" if _BY_NAME[ep.name] in SHIPPED else "registered in-process")
            raise WriterError(
                f"{what}: output format {ep.name!r} is already registered ({other}); uninstall one of them"
            )
        _SEEN.add(what)
        try:
            register(_load(ep))
        except WriterError as exc:
            _SKIPPED[ep.name] = str(exc) if str(exc).startswith(what) else f"{what}: {exc}"
            warnings.warn(_SKIPPED[ep.name], PluginWarning, stacklevel=2)
            continue
        _PLUGINS[ep.name] = what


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
        raise WriterError(
            f"{_plugin(ep)} is not a writer: {ep.value} is a {type(obj).__name__}, "
            "not an aebcheck.report.writers.Writer (instance or subclass)"
        )
    if getattr(obj, "name", None) != ep.name:
        raise WriterError(
            f"{_plugin(ep)} names format {getattr(obj, 'name', None)!r}, not its entry point's {ep.name!r}"
        )
    return obj


for _w in SHIPPED:
    register(_w)

__all__ = [
    "DEFAULT",
    "GROUP",
    "SHIPPED",
    "ReportError",
    "Request",
    "UnknownFormat",
    "Writer",
    "WriterError",
    "advertised",
    "forget_plugins",
    "load_plugins",
    "names",
    "register",
    "registered",
    "skipped",
    "unregister",
    "writer",
    "writers",
]
