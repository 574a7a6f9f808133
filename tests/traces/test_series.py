"""Time series as traces: an ASAM MDF4 file written with asammdf, CSV (long and wide)
and a CAN log decoded with a DBC, judged against the baseline model's requirements."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from aebcheck.cli import app
from aebcheck.traces.base import TraceError
from aebcheck.traces.series import CsvReader

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from extras import extra

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
R_MAX = 160.44
DT = 0.01  # 100 Hz

#: test runs: (warning lead before brake onset in s, deceleration after the ramp in m/s^2)
RUNS = [(1.0, 5.0), (0.5, 5.0), (1.0, 3.0), (1.2, 6.0)]

MAPPING = """\
start: in_range
steps:
  in_range: {signal: ObjectDistance, when: "<= 160.44"}
  warned: {signal: FCW_Active, when: "== 1"}
  brake_onset: {signal: BrakePressure, when: "> 0.5"}
  full_deceleration: {signal: BrakePressure, when: ">= 10"}
  standstill: {signal: EgoSpeed, when: "<= 0"}
quantities:
  speed: {signal: EgoSpeed, unit: km/h}
  gap: {signal: ObjectDistance, unit: m}
"""


def drive(lead: float, decel: float) -> dict[str, np.ndarray]:
    """One test run at 100 Hz: 30 m/s towards a stationary object from 250 m; the warning
    0.3 s after the object is in range, brake onset ``lead`` s after the warning, the
    pressure (bar) ramps to 10 in 0.6 s while the deceleration ramps to ``decel``."""
    n = 2500
    t = np.arange(n) * DT
    d, v = np.empty(n), np.empty(n)
    dist, speed = 250.0, 30.0
    t_in = (250.0 - R_MAX) / 30.0
    t_warn, t_brake = t_in + 0.3, t_in + 0.3 + lead
    for i, ti in enumerate(t):
        d[i], v[i] = dist, speed
        ramp = min(max((ti - t_brake) / 0.6, 0.0), 1.0)
        speed = max(speed - decel * ramp * DT, 0.0)
        dist -= speed * DT
    pressure = np.clip((t - t_brake) / 0.6, 0.0, 1.0) * 10.0
    return {
        "ObjectDistance": d,
        "EgoSpeed": v * 3.6,  # km/h, as a vehicle bus has it
        "FCW_Active": (t >= t_warn).astype(np.uint8),
        "BrakePressure": pressure,
        "time": t,
    }


def recording() -> dict[str, np.ndarray]:
    """The test runs one after another, 25 s each, in one recording."""
    runs = [drive(*r) for r in RUNS]
    out = {k: np.concatenate([r[k] for r in runs]) for k in runs[0] if k != "time"}
    out["time"] = np.concatenate([r["time"] + 25.0 * i for i, r in enumerate(runs)])
    return out


def _check(path: Path, tmp_path: Path, *more: str):
    mapping = tmp_path / "mapping.yaml"
    mapping.write_text(MAPPING, encoding="utf-8")
    res = CliRunner().invoke(app, ["check", BASELINE, str(path), "--mapping", str(mapping), "--json", "-", "-q", *more])
    return res, (json.loads(res.stdout) if res.stdout.startswith("{") else None)


def _verdicts(data) -> dict[str, tuple[int, int, str]]:
    return {r["id"]: (r["runs"], r["violations"], r["verdict"]) for r in data["requirements"]}


#: run 2 warns only 0.5 s before braking; run 3 brakes with 3 m/s^2 and does not stop in time
EXPECTED = {
    "ECREQ-1.1": (4, 1, "fail"),
    "ECREQ-1.2": (4, 1, "fail"),
    "ECREQ-2": (4, 1, "inconclusive"),  # 1 in 4 against 1 %: too few test runs to decide
}


def test_an_mdf4_recording_of_test_runs_gives_the_expected_verdicts(tmp_path):
    asammdf = extra("asammdf")
    rec = recording()
    mdf = asammdf.MDF(version="4.10")
    units = {"ObjectDistance": "m", "EgoSpeed": "km/h", "FCW_Active": "", "BrakePressure": "bar"}
    mdf.append([asammdf.Signal(rec[k], rec["time"], name=k, unit=u) for k, u in units.items()])
    path = tmp_path / "drive.mf4"
    mdf.save(path, overwrite=True)
    mdf.close()
    res, data = _check(path, tmp_path)
    assert res.exit_code == 1, res.output
    assert _verdicts(data) == EXPECTED
    (trace,) = data["evidence"]["traces"]
    assert trace["format"] == "MDF4" and trace["instances"] == 4 and trace["end_ns"] == round(rec["time"][-1] * 1e9)
    lead = next(r for r in data["requirements"] if r["id"] == "ECREQ-2")["summary"]
    # ms: the lead plus the 30 ms the pressure needs to pass 0.5 bar, to the 10 ms sample
    assert abs(lead["min"] - 530.0) <= 10.0 and abs(lead["max"] - 1230.0) <= 10.0


def test_an_mdf4_file_without_a_mapped_channel_names_it_and_those_present(tmp_path):
    asammdf = extra("asammdf")
    rec = recording()
    mdf = asammdf.MDF(version="4.10")
    mdf.append([asammdf.Signal(rec[k], rec["time"], name=k) for k in ("ObjectDistance", "EgoSpeed", "FCW_Active")])
    path = tmp_path / "partial.mf4"
    mdf.save(path, overwrite=True)
    mdf.close()
    res, _ = _check(path, tmp_path)
    assert res.exit_code == 2 and "Traceback" not in res.output
    assert "SIG 'BrakePressure', which is in none of the traces" in res.stderr
    assert "the traces have SIG: EgoSpeed, FCW_Active, ObjectDistance" in res.stderr


def _two_group_mdf(asammdf, path: Path, n: int) -> None:
    """Two channel groups on different time bases (one with a NaN and a non-numeric
    channel), so that the merge interleaves groups and the fragments cut both."""
    t1 = np.arange(n) * 0.01
    t2 = np.arange(n // 3) * 0.03 + 0.005
    mdf = asammdf.MDF(version="4.10")
    a = np.sin(t1) * 100.0
    a[7] = np.nan  # not finite: skipped
    mdf.append([asammdf.Signal(a, t1, name="A"), asammdf.Signal(np.arange(n, dtype=np.int32), t1, name="B")])
    text = np.array([b"x%05d" % i for i in range(n // 3)])
    mdf.append([asammdf.Signal(np.cos(t2), t2, name="C"), asammdf.Signal(text, t2, name="Label", encoding="utf-8")])
    mdf.save(path, overwrite=True)
    mdf.close()


def _whole_file_oracle(asammdf, path: Path) -> list[tuple[int, str, float]]:
    """The events as the file read whole gives them (every channel loaded at once)."""
    import heapq

    from aebcheck.traces.series import _seconds_ns

    mdf = asammdf.MDF(str(path))
    streams = []
    for k, sig in enumerate(mdf.iter_channels()):
        if sig.samples.dtype.kind in "biuf":
            rows = zip(sig.timestamps.tolist(), sig.samples.tolist(), strict=True)
            streams.append([(_seconds_ns(t), k, sig.name, float(v)) for t, v in rows if np.isfinite(v)])
    mdf.close()
    return [(t, name, v) for t, _, name, v in heapq.merge(*streams)]


def test_an_mdf4_file_is_streamed_in_fragments_with_the_events_of_the_whole_file(tmp_path, monkeypatch, capsys):
    asammdf = extra("asammdf")
    from aebcheck.traces.series import MdfReader

    path = tmp_path / "two_groups.mf4"
    _two_group_mdf(asammdf, path, 30_000)
    want = _whole_file_oracle(asammdf, path)
    assert len(want) == 30_000 - 1 + 30_000 + 10_000
    fragments = []
    original = asammdf.MDF.iter_get

    def counted(self, *args, **kwargs):
        for sig in original(self, *args, **kwargs):
            fragments.append(len(sig.samples))
            yield sig

    monkeypatch.setattr(asammdf.MDF, "iter_get", counted)
    # asammdf 8.8 prints its read rate when > 10 s pass between two fragments (it imports
    # time.perf_counter when it reads): make every gap 20 s
    import time

    clock = iter(range(0, 10**9, 20))
    monkeypatch.setattr(time, "perf_counter", lambda: float(next(clock)))
    reader = MdfReader(path)
    reader.fragment_bytes = 64 * 1024  # each group's records span several fragments
    got = [(e.time, e.target, float(e.note)) for e in reader]
    assert got == want
    assert reader.skipped == {"non-numeric channel": 1} and reader.events == len(want)
    assert len(fragments) > 6 and max(fragments) < 30_000  # read in pieces, never a whole channel
    assert capsys.readouterr().out == ""  # nothing of asammdf's on our stdout


def _wide_csv(path: Path, rec: dict[str, np.ndarray]) -> None:
    names = ["ObjectDistance", "EgoSpeed", "FCW_Active", "BrakePressure"]
    lines = ["time_s," + ",".join(names)]
    lines += [f"{t!r}," + ",".join(repr(float(rec[k][i])) for k in names) for i, t in enumerate(rec["time"].tolist())]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")


def test_wide_and_long_csv_give_the_same_verdicts(tmp_path):
    rec = recording()
    wide = tmp_path / "wide.csv"
    _wide_csv(wide, rec)
    res, data = _check(wide, tmp_path)
    assert res.exit_code == 1 and _verdicts(data) == EXPECTED
    long = tmp_path / "long.csv"
    rows = ["time,signal,value"]
    for i, t in enumerate(rec["time"].tolist()):
        rows += [
            f"{t!r},{k},{float(rec[k][i])!r}" for k in ("ObjectDistance", "EgoSpeed", "FCW_Active", "BrakePressure")
        ]
    long.write_text("\n".join(rows) + "\n", encoding="utf-8")
    res, data_long = _check(long, tmp_path)
    assert res.exit_code == 1 and _verdicts(data_long) == EXPECTED
    assert data_long["requirements"] == data["requirements"]


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        ("time_s,a\n0.1,1\n0.05,2\n", 3, "earlier than the line before"),
        ("time_s,a\n0.1,1,2\n", 2, "3 fields where the header has 2"),
        ("time_s,a\nsoon,1\n", 2, "is not a number"),
        ("time_s,a\n0.1,high\n", 2, "'high' is not a number"),
        ("speed,a\n0.1,1\n", 1, "the first column must be the time"),
        ("", 1, "an empty CSV file"),
    ],
)
def test_bad_csv_names_the_line(tmp_path, text, line, words):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(TraceError) as info:
        list(CsvReader(path))
    assert info.value.line == line and words in info.value.message


def test_a_can_log_decoded_with_a_dbc(tmp_path):
    can = extra("can")
    cantools = extra("cantools")
    dbc = tmp_path / "aeb.dbc"
    dbc.write_text(
        'VERSION ""\n\nBS_:\n\nBU_: ECU\n\n'
        "BO_ 256 Vehicle: 8 ECU\n"
        ' SG_ ObjectDistance : 0|16@1- (0.01,0) [-327.68|327.67] "m" ECU\n'
        ' SG_ EgoSpeed : 16|16@1+ (0.01,0) [0|655.35] "km/h" ECU\n'
        ' SG_ BrakePressure : 32|16@1+ (0.01,0) [0|655.35] "bar" ECU\n'
        ' SG_ FCW_Active : 48|1@1+ (1,0) [0|1] "" ECU\n',
        encoding="utf-8",
    )
    db = cantools.database.load_file(str(dbc))
    message = db.get_message_by_name("Vehicle")
    rec = recording()
    path = tmp_path / "drive.asc"
    with can.Logger(str(path)) as log:
        for i, t in enumerate(rec["time"].tolist()):
            values = {k: float(rec[k][i]) for k in ("ObjectDistance", "EgoSpeed", "BrakePressure")}
            data = message.encode({**values, "FCW_Active": int(rec["FCW_Active"][i])})
            log.on_message_received(can.Message(timestamp=t, arbitration_id=256, data=data, is_extended_id=False))
        log.on_message_received(can.Message(timestamp=rec["time"][-1] + 0.01, arbitration_id=0x7FF, data=b"\0"))
    res, data = _check(path, tmp_path, "--dbc", str(dbc))
    assert res.exit_code == 1, res.output
    assert _verdicts(data) == EXPECTED
    (trace,) = data["evidence"]["traces"]
    assert trace["format"] == "CAN" and trace["skipped"] == {"CAN": 1}
    res, _ = _check(path, tmp_path)
    assert res.exit_code == 2 and "needs --dbc FILE" in res.stderr
