"""Outputs go where the user said and nowhere else, and a dossier is whole or
absent: ``--json``/``--btf`` into devices and FIFOs, names and ``--out`` values
that would leave the directory, ids from results.json as file names, a
directory of other files, a second process on the same ``--out``."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest
from typer.testing import CliRunner

from aebcheck.cli import app
from aebcheck.report import write_dossier

ROOT = Path(__file__).resolve().parents[2]
BASELINE = str(ROOT / "models" / "aeb_highway_baseline.yaml")
HZ20 = str(ROOT / "models" / "aeb_highway_20hz.yaml")
COMMITTED = ROOT / "reports"
EPOCH = {"SOURCE_DATE_EPOCH": "1759276800"}


def cli(*args: str):
    return CliRunner().invoke(app, list(args), env=EPOCH)


def files(top: Path) -> dict[str, bytes]:
    return {p.relative_to(top).as_posix(): p.read_bytes() for p in sorted(top.rglob("*")) if p.is_file()}


def results_with(tmp_path, edit) -> Path:
    data = json.loads((COMMITTED / "aeb_highway_baseline" / "results.json").read_text(encoding="utf-8"))
    edit(data)
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


# --- --json FILE and --btf FILE -------------------------------------------------------------


def test_json_into_dev_null_leaves_a_character_device(dev_null):
    res = cli("run", HZ20, "--runs", "20", "-q", "--json", dev_null)
    assert res.exit_code in (0, 1), res.output
    assert stat.S_ISCHR(os.lstat(dev_null).st_mode)


def test_json_and_btf_into_a_fifo_are_streamed(tmp_path):
    fifo = tmp_path / "pipe"
    for args in (
        ("run", HZ20, "--runs", "20", "-q", "--json", str(fifo)),
        ("replay", HZ20, "--run", "3", "--btf", str(fifo)),
    ):
        os.mkfifo(fifo)
        got = []
        reader = threading.Thread(target=lambda got=got: got.append(fifo.read_bytes()), daemon=True)
        reader.start()
        res = cli(*args)
        reader.join(timeout=30)
        assert res.exit_code in (0, 1), res.output
        assert got and got[0].startswith((b"{", b"#version")) and stat.S_ISFIFO(os.lstat(fifo).st_mode)
        fifo.unlink()
    assert list(tmp_path.iterdir()) == []


def test_json_through_a_link_writes_its_target(tmp_path):
    (tmp_path / "target.json").write_text("old", encoding="utf-8")
    (tmp_path / "link.json").symlink_to("target.json")
    res = cli("run", HZ20, "--runs", "20", "-q", "--json", str(tmp_path / "link.json"))
    assert res.exit_code in (0, 1), res.output
    assert (tmp_path / "link.json").is_symlink()
    assert json.loads((tmp_path / "target.json").read_text(encoding="utf-8"))["runs"] == 20


def test_json_into_a_directory_exits_2_and_leaves_it(tmp_path):
    res = cli("run", HZ20, "--runs", "20", "-q", "--json", str(tmp_path))
    assert res.exit_code == 2 and f"cannot write {tmp_path}" in res.stderr and "Traceback" not in res.output
    assert list(tmp_path.iterdir()) == []


def test_json_to_proc_self_fd_1_reaches_stdout(tmp_path):
    if not Path("/proc/self/fd/1").exists():
        pytest.skip("no /proc")
    env = {**EPOCH, "PATH": "", "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, "-m", "aebcheck", "run", HZ20, "--runs", "20", "-q", "--json", "/proc/self/fd/1"],
        capture_output=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode in (0, 1), proc.stderr
    assert json.loads(proc.stdout)["runs"] == 20 and list(tmp_path.iterdir()) == []


# --- where the dossier goes -----------------------------------------------------------------


def test_a_chain_id_with_a_path_writes_nothing_outside_out(tmp_path):
    def evil(data):
        chains = data["model"]["document"]["chains"]
        chains["x/../../../../tmp/PWNED"] = chains.pop("ec_white_box")

    src = results_with(tmp_path, evil)
    out = tmp_path / "o" / "deeper"
    before = set(Path("/tmp").iterdir())
    res = cli("report", str(src), "--out", str(out))  # refused: the snapshot is not a valid model
    assert (
        res.exit_code == 2
        and "/model/document/chains/x~1..~1..~1..~1..~1tmp~1PWNED: the model snapshot: invalid id" in res.stderr
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["edited.json"]
    # and should a caller hand such data to the report layer itself, its file names stay inside --out
    write_dossier(json.loads(src.read_text(encoding="utf-8")), out)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["edited.json", "o"]
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["deeper"]
    assert not any("PWNED" in p.name for p in set(Path("/tmp").iterdir()) - before)
    assert (out / "figures" / "chain-x-tmp-PWNED.svg").is_file()
    assert "figures/chain-x-tmp-PWNED.svg" in (out / "dossier.md").read_text(encoding="utf-8")


def test_a_chain_id_too_long_for_a_file_name_gives_a_cut_unique_name(tmp_path):
    def long(data):
        chains = data["model"]["document"]["chains"]
        chains["W" * 1000] = chains.pop("ec_white_box")

    out = tmp_path / "o"
    src = results_with(tmp_path, long)
    res = cli("report", str(src), "--out", str(out))  # refused: longer than an id may be
    assert res.exit_code == 2 and "more than the 128 allowed" in res.stderr and not out.exists()
    write_dossier(json.loads(src.read_text(encoding="utf-8")), out)  # the report layer cuts it anyway
    chain = [p.name for p in (out / "figures").iterdir() if p.name.startswith("chain-")]
    assert len(chain) == 1 and len(chain[0]) <= 255 and chain[0].startswith("chain-WWWW")


@pytest.mark.parametrize("out", ["", ".", "..", "sub/.."])
def test_an_out_that_names_no_directory_of_its_own_exits_2(tmp_path, monkeypatch, out):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results.json").write_text("precious", encoding="utf-8")
    for args in (
        ("run", HZ20, "--runs", "20", "-q", "--out", out),
        ("report", str(COMMITTED / "aeb_highway_20hz" / "results.json"), "--out", out),
    ):
        res = cli(*args)
        assert res.exit_code == 2 and "names no directory of its own" in res.stderr, res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]
    assert (tmp_path / "results.json").read_text(encoding="utf-8") == "precious"


@pytest.mark.parametrize("sets", [["--set", "name=.."], ["--set", "name=."]])
def test_a_model_name_that_leaves_reports_exits_2_before_simulating(tmp_path, monkeypatch, sets):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "results.json").write_text("precious", encoding="utf-8")
    res = cli("run", HZ20, "--runs", "20", "-q", *sets)
    assert res.exit_code == 2 and "must start with a letter or digit" in res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.json"]


def test_a_directory_of_other_files_is_refused_before_simulating(tmp_path):
    (tmp_path / "notes.txt").write_text("mine", encoding="utf-8")
    res = cli("run", HZ20, "--runs", "20", "-q", "--out", str(tmp_path))
    assert res.exit_code == 2 and "holds files that aebcheck did not write (notes.txt)" in res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_a_sweep_into_a_directory_of_other_files_is_refused_before_sweeping(tmp_path):
    (tmp_path / "notes.txt").write_text("mine", encoding="utf-8")
    res = cli(
        "sweep",
        HZ20,
        "--vary",
        "functions.data_acquisition.activation.periodic.frequency=10Hz",
        "--runs",
        "10",
        "--out",
        str(tmp_path),
    )
    assert res.exit_code == 2 and "holds files that aebcheck did not write (notes.txt)" in res.stderr
    assert "[1/1]" not in res.stderr and sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


def test_ids_with_one_slug_in_results_are_refused_by_report(tmp_path):
    def twin(data):
        reqs = data["model"]["document"]["requirements"]
        reqs["acq budget"] = dict(reqs["ACQ-BUDGET"])

    res = cli("report", str(results_with(tmp_path, twin)), "--out", str(tmp_path / "o"))
    assert res.exit_code == 2 and "'acq budget' differs from requirement 'ACQ-BUDGET'" in res.stderr
    assert not (tmp_path / "o").exists()


def test_a_rerun_replaces_the_dossier_whole(tmp_path):
    out = tmp_path / "d"
    assert cli("report", str(COMMITTED / "aeb_highway_baseline" / "results.json"), "--out", str(out)).exit_code == 0
    assert (out / "figures" / "req-ecreq-2-counterexample.svg").is_file()
    assert cli("report", str(COMMITTED / "aeb_highway_20hz" / "results.json"), "--out", str(out)).exit_code == 0
    figures = sorted(p.name for p in (out / "figures").iterdir())
    assert "req-ecreq-2-counterexample.svg" not in figures and "req-ecreq-2-root-causes.svg" not in figures
    assert files(out)["results.json"] == (COMMITTED / "aeb_highway_20hz" / "results.json").read_bytes()
    res = cli("report", str(COMMITTED / "aeb_highway_20hz" / "results.json"), "--out", str(out), "--format", "junit")
    assert res.exit_code == 0 and list(files(out)) == ["junit.xml"]  # only what this run wrote
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


@pytest.mark.parametrize("during", ["writing", "swap"])
def test_ctrl_c_while_writing_the_dossier_says_what_was_kept(tmp_path, monkeypatch, during):
    import signal

    from aebcheck import outdir

    out = tmp_path / "d"
    assert cli("report", str(COMMITTED / "aeb_highway_baseline" / "results.json"), "--out", str(out)).exit_code == 0
    old = files(out)
    if during == "writing":

        def stop(top, written):
            raise KeyboardInterrupt

        monkeypatch.setattr(outdir, "_write_tree", stop)
    else:
        real = outdir._swap

        def stop(new, target):
            os.kill(os.getpid(), signal.SIGINT)
            return real(new, target)

        monkeypatch.setattr(outdir, "_swap", stop)
    res = cli("report", str(COMMITTED / "aeb_highway_20hz" / "results.json"), "--out", str(out))
    assert res.exit_code == 130 and "interrupted while writing the dossier" in res.stderr
    if during == "writing":
        assert files(out) == old and f"no file written, {out} is as it was" in res.stderr
    else:
        assert files(out)["results.json"] == (COMMITTED / "aeb_highway_20hz" / "results.json").read_bytes()
        assert "is complete" in res.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


def test_a_second_process_on_the_same_out_is_told_it_is_in_use(tmp_path):
    import fcntl

    out = tmp_path / "d"
    with open(tmp_path / ".d.lock", "w") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        res = cli("report", str(COMMITTED / "aeb_highway_20hz" / "results.json"), "--out", str(out))
    assert res.exit_code == 2 and "is in use by another aebcheck process" in res.stderr
    assert not out.exists()


def test_two_reports_at_once_never_mix(tmp_path):
    """Both start together: one waits for nothing and fails "in use", or they run one
    after the other; the dossier is one of the two, whole."""
    sources = [COMMITTED / name / "results.json" for name in ("aeb_highway_baseline", "aeb_highway_20hz")]
    env = {**os.environ, **EPOCH, "PYTHONPATH": str(ROOT)}

    def report(src: Path, cwd: Path) -> subprocess.Popen:
        cwd.mkdir(exist_ok=True)
        return subprocess.Popen(
            [sys.executable, "-m", "aebcheck", "report", str(src), "--out", "d"],
            cwd=cwd,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )

    refs = [report(src, tmp_path / f"ref{k}") for k, src in enumerate(sources)]
    assert [p.wait(timeout=120) for p in refs] == [0, 0]
    expected = [files(tmp_path / f"ref{k}" / "d") for k in range(2)]
    for _attempt in range(2):
        both = [report(src, tmp_path / "race") for src in sources]
        codes = [p.wait(timeout=120) for p in both]
        errors = [p.stderr.read() for p in both]
        for p in both:
            p.stderr.close()
        assert sorted(codes) in ([0, 0], [0, 2]), errors
        assert all(c == 0 or "in use by another aebcheck process" in e for c, e in zip(codes, errors, strict=True)), (
            errors
        )
        assert files(tmp_path / "race" / "d") in expected
        assert sorted(p.name for p in (tmp_path / "race").iterdir()) == ["d"]
