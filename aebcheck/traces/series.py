"""Time series as trace events: CSV (stdlib ``csv``), ASAM MDF4 (``asammdf``, extra
``mdf``) and CAN logs (``python-can`` decoded with a DBC through ``cantools``, extra
``can``). Each sample becomes a ``SIG <signal> write`` whose note is the value (Python's
shortest repr), at its instant in integer ns, so that mappings and instances treat every
format alike (``docs/traces.md``). No hand-written parser: the libraries read the files.

* CSV **long**: a header ``time,signal,value`` and one sample per row, in time order.
* CSV **wide**: a header whose first column is the time and whose other columns are
  signals; one row per instant, an empty cell is no sample. The time column's name gives
  the unit: ``time_ns``, ``time_us``, ``time_ms``, ``time_s`` (or ``time``/``t``/
  ``timestamp``: seconds).
* MDF4: every numeric channel of every group (the master, time, channel skipped); the
  samples of all channels merged by time, each channel streamed in fragments.
* CAN (``.blf``, ``.asc``): every frame the DBC knows is decoded; each signal of the
  message is a sample at the frame's timestamp (seconds in the log). Frames the DBC does
  not know are counted (type ``CAN``) and skipped.

Times must not go backwards in a CSV file (an error with the line) or a CAN log (with
the frame's number); in MDF4 each channel is ordered by its master channel.
"""

from __future__ import annotations

import contextlib
import csv
import hashlib
import heapq
import io
import math
from collections.abc import Iterator
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Any

from aebcheck.traces.base import TraceError
from aebcheck.traces.btf import BtfEvent

#: ns per unit of a wide CSV's time column
_TIME_COLUMNS = {"time_ns": 1, "time_us": 10**3, "time_ms": 10**6, "time_s": 10**9, "time": 10**9, "t": 10**9}
_TIME_COLUMNS["timestamp"] = 10**9


def _ns(text: str, per_unit: int) -> int:
    """A decimal time in the unit of ``per_unit`` ns as integer ns (half to even), exactly."""
    value = Decimal(text.strip()) * per_unit
    if not value.is_finite():
        raise InvalidOperation
    return int(value.to_integral_value())


def _seconds_ns(t: float) -> int:
    """A float time in seconds (MDF4, CAN) as integer ns, rounded to the nearest."""
    return round(t * 1e9)


def _file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


class _Series:
    """What every series reader records while it is read (the protocol of readers.Reader)."""

    format = ""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.display = str(path)
        self.sha256 = ""
        self.events = 0
        self.first: int | None = None
        self.last: int | None = None
        self.skipped: dict[str, int] = {}

    def _event(self, time: int, signal: str, value: float, line: int, source: str = "") -> BtfEvent:
        if self.first is None:
            self.first = time
        self.last = time
        self.events += 1
        return BtfEvent(time, source, 0, "SIG", signal, 0, "write", repr(value), line)

    def _open_error(self, exc: OSError) -> TraceError:
        return TraceError(self.display, 0, f"cannot read the trace: {exc.strerror or exc}")


class CsvReader(_Series):
    """A CSV time series, long or wide (the header says which), streamed."""

    format = "CSV"

    def __iter__(self) -> Iterator[BtfEvent]:
        try:
            fh = open(self.path, encoding="utf-8", newline="")  # noqa: SIM115 - closed below
        except OSError as exc:
            raise self._open_error(exc) from None
        try:
            yield from self._rows(fh)
        except UnicodeDecodeError as exc:
            raise TraceError(self.display, 0, f"bytes that are not UTF-8 ({exc.reason}): not a CSV text file") from None
        except csv.Error as exc:
            raise TraceError(self.display, 0, f"not a CSV file: {exc}") from None
        finally:
            fh.close()
        self.sha256 = _file_sha256(self.path)

    def _rows(self, fh: Any) -> Iterator[BtfEvent]:
        rows = csv.reader(fh)
        header = next(rows, None)
        if not header:
            raise TraceError(self.display, 1, "an empty CSV file: the first line is the header")
        names = [h.strip() for h in header]
        long = [n.lower() for n in names] == ["time", "signal", "value"]
        per_unit = 10**9 if long else _TIME_COLUMNS.get(names[0].lower())
        if per_unit is None:
            raise TraceError(
                self.display, 1, f"the first column must be the time ({', '.join(_TIME_COLUMNS)}), got {names[0]!r}"
            )
        last = None
        for row in rows:
            line = rows.line_num
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != len(names):
                raise TraceError(self.display, line, f"{len(row)} fields where the header has {len(names)}")
            try:
                time = _ns(row[0], per_unit)
            except (InvalidOperation, ValueError):
                raise TraceError(self.display, line, f"the time {row[0][:40]!r} is not a number") from None
            if time < 0 or (last is not None and time < last):
                raise TraceError(self.display, line, f"the time {row[0]} is earlier than the line before")
            last = time
            cells = [(row[1].strip(), row[2])] if long else list(zip(names[1:], row[1:], strict=True))
            for signal, cell in cells:
                if not cell.strip():
                    continue
                try:
                    value = float(cell)
                except ValueError:
                    raise TraceError(self.display, line, f"{signal}: {cell[:40]!r} is not a number") from None
                if not math.isfinite(value):
                    raise TraceError(self.display, line, f"{signal}: {cell!r} is not a finite number")
                yield self._event(time, signal, value, line)


#: bytes of a channel group's records that asammdf reads at a time (``read_fragment_size``):
#: a channel is streamed in fragments of at most this many bytes of its group's records
MDF_FRAGMENT_BYTES = 1 << 20


class MdfReader(_Series):
    """An ASAM MDF4 (or MDF3) measurement file through asammdf, streamed: each numeric
    channel is read fragment by fragment (:data:`MDF_FRAGMENT_BYTES` of its group's
    records, ``MDF.iter_get``) and the channels are merged by time, so at most one
    fragment per channel is held, whatever the file's length."""

    format = "MDF4"
    fragment_bytes = MDF_FRAGMENT_BYTES

    def __iter__(self) -> Iterator[BtfEvent]:
        try:
            from asammdf import MDF
        except ImportError:
            raise TraceError(self.display, 0, "reading MDF4 needs the extra: pip install 'aebcheck[mdf]'") from None
        if not self.path.is_file():
            raise TraceError(self.display, 0, "cannot read the trace: no such file")
        try:
            mdf = MDF(str(self.path))
            mdf.configure(read_fragment_size=self.fragment_bytes)
            # the non-master channels of every group, in the file's order (as MDF.iter_channels)
            channels = [
                (group, index)
                for virtual in mdf.virtual_groups
                for group, indexes in mdf.included_channels(virtual)[virtual].items()
                for index in indexes
            ]
        except Exception as exc:  # noqa: BLE001 - asammdf raises many kinds for a file it cannot read
            raise TraceError(self.display, 0, f"not an MDF file asammdf can read: {exc}") from None
        try:
            streams = [self._channel(mdf, k, group, index) for k, (group, index) in enumerate(channels)]
            for time, _, name, value in heapq.merge(*streams):
                yield self._event(time, name, value, 0)
        finally:
            mdf.close()
        self.sha256 = _file_sha256(self.path)

    def _channel(self, mdf: Any, k: int, group: int, index: int) -> Iterator[tuple[int, int, str, float]]:
        """The finite samples of channel ``index`` of ``group`` as ``(ns, k, name, value)``,
        fragment by fragment; a non-numeric channel is counted as skipped and yields none."""
        try:
            fragments = mdf.iter_get(group=group, index=index)
            while True:
                # asammdf 8.8 prints its read rate to stdout when a fragment waits > 10 s: not ours to show
                with contextlib.redirect_stdout(io.StringIO()):
                    sig = next(fragments, None)
                if sig is None:
                    return
                if sig.samples.dtype.kind not in "biuf" or sig.samples.ndim != 1:
                    self.skipped["non-numeric channel"] = self.skipped.get("non-numeric channel", 0) + 1
                    return
                for t, v in zip(sig.timestamps.tolist(), sig.samples.tolist(), strict=True):
                    value = float(v)
                    if math.isfinite(value):
                        yield _seconds_ns(float(t)), k, sig.name, value
        except TraceError:
            raise
        except Exception as exc:  # noqa: BLE001 - a damaged data block surfaces while it is read
            raise TraceError(self.display, 0, f"cannot read channel {index} of group {group}: {exc}") from None


class CanReader(_Series):
    """A CAN log (BLF, ASC) through python-can, decoded with the DBC ``dbc`` through cantools."""

    format = "CAN"

    def __init__(self, path: str | Path, dbc: str | None):
        super().__init__(path)
        self.dbc = dbc

    def __iter__(self) -> Iterator[BtfEvent]:
        try:
            import can
            import cantools
        except ImportError:
            raise TraceError(self.display, 0, "reading CAN logs needs the extra: pip install 'aebcheck[can]'") from None
        if self.dbc is None:
            raise TraceError(self.display, 0, "a CAN log needs --dbc FILE to decode its frames")
        try:
            db = cantools.database.load_file(self.dbc)
        except Exception as exc:  # noqa: BLE001 - cantools raises many kinds for a bad DBC
            raise TraceError(self.dbc, 0, f"not a DBC file cantools can read: {exc}") from None
        if not self.path.is_file():
            raise TraceError(self.display, 0, "cannot read the trace: no such file")
        if not isinstance(db, cantools.database.can.Database):
            raise TraceError(self.dbc, 0, "not a CAN database (DBC, KCD, ...): cannot decode frames with it")
        known = {m.frame_id: m for m in db.messages}
        last = None
        try:
            log = can.LogReader(str(self.path))
        except Exception as exc:  # noqa: BLE001 - python-can raises many kinds
            raise TraceError(self.display, 0, f"not a CAN log python-can can read: {exc}") from None
        with log:
            for number, msg in enumerate(log, 1):
                message = known.get(msg.arbitration_id)
                if message is None or msg.is_error_frame or msg.is_remote_frame:
                    self.skipped["CAN"] = self.skipped.get("CAN", 0) + 1
                    continue
                time = _seconds_ns(float(msg.timestamp))
                if last is not None and time < last:
                    raise TraceError(self.display, number, "frame earlier than the one before: a CAN log is ordered")
                last = time
                try:
                    decoded = message.decode(bytes(msg.data), decode_choices=False)
                except Exception as exc:  # noqa: BLE001 - cantools raises many kinds for bad data
                    raise TraceError(self.display, number, f"frame {message.name} does not decode: {exc}") from None
                assert isinstance(decoded, dict)  # a message decodes to its signals' values
                for name, value in decoded.items():
                    if isinstance(value, (int, float)) and math.isfinite(value):
                        yield self._event(time, name, float(value), number, message.name)
        self.sha256 = _file_sha256(self.path)
