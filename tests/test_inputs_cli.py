"""``moorfsi check`` agrees with ``moorfsi run`` (issue 13 item 3), and every command with
an output folder checks it before any work (item 4): an --out that is a file, lies under
a file, or cannot be written is refused at once, exit non-zero, no traceback, nothing
created."""

import os
from pathlib import Path

import pytest

from moorfsi.cli import default_case_path, main

ROOT = Path(__file__).resolve().parents[1]


def test_check_refuses_an_empty_file_as_run_does(tmp_path, capsys):
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert main(["run", str(empty), "--out", str(tmp_path / "out")]) == 2
    assert main(["check", str(empty)]) == 2
    err = capsys.readouterr().err
    assert "nothing to run" in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_check_accepts_a_waves_only_case_and_says_what_it_is_for(capsys):
    assert main(["check", str(ROOT / "cases" / "jonswap_sea.toml")]) == 0
    assert "moorfsi waves" in capsys.readouterr().out


def _unwritable(tmp_path) -> Path:
    """A folder path whose nearest existing folder cannot be written."""
    if os.geteuid() != 0:
        locked = tmp_path / "locked"
        locked.mkdir()
        locked.chmod(0o500)
        return locked / "out"
    if Path("/sys").is_dir():        # root: a read-only file system (sysfs)
        return Path("/sys/moorfsi-out")
    pytest.skip("no unwritable folder available as root")


def _bad_outs(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("not a folder\n")
    return {"is a file": (a_file, "is a file, not a folder"),
            "under a file": (a_file / "sub" / "out", "is a file, so no folder"),
            "unwritable": (_unwritable(tmp_path), "not writable|cannot be written")}


def _commands(tmp_path):
    dat = tmp_path / "oc4.dat"
    dat.write_text((ROOT / "cases" / "oc4_moordyn.dat").read_text())
    return {
        "run case": (["run", str(default_case_path())], 2, "moorfsi.runs.run_case"),
        "run moordyn": (["run", str(dat)], 1, "moorfsi.runs.moordyn.run_moordyn_file"),
        "waves": (["waves", str(ROOT / "cases" / "jonswap_sea.toml")], 2,
                  "moorfsi.runs.waves_run.waves_command"),
        "validate": (["validate", "swmtf-statics"], 1, "moorfsi.validation.registry.run_validation"),
    }


@pytest.mark.parametrize("command", ["run case", "run moordyn", "waves", "validate"])
@pytest.mark.parametrize("problem", ["is a file", "under a file", "unwritable"])
def test_bad_output_folder_is_refused_before_any_work(tmp_path, capsys, monkeypatch, command,
                                                      problem):
    import importlib
    import re

    argv, status, work = _commands(tmp_path)[command]
    module, name = work.rsplit(".", 1)

    def no_work(*args, **kwargs):
        raise AssertionError(f"{work} ran before the output folder was checked")

    monkeypatch.setattr(importlib.import_module(module), name, no_work)
    if command == "run case":
        monkeypatch.setattr("moorfsi.runs.run_case", no_work)
    out, message = _bad_outs(tmp_path)[problem]
    before = sorted(p.name for p in tmp_path.rglob("*"))
    assert main(argv + ["--out", str(out)]) == status
    err = capsys.readouterr().err
    assert err.startswith("error: --out") and re.search(message, err), err
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
    assert not out.exists() or out.is_file()
