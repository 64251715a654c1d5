"""The drivetrain command's output folder, without a libcosim run (the system writer
and the run are replaced by stand-ins): ``OUT/system/`` is replaced only if the
command wrote it, by renames that always leave one whole system, a foreign
``system`` is refused before the run and kept, and every error is one
``drivetrain: …`` line."""

import subprocess

import numpy as np
import pytest

import drivetrain.__main__ as command


def fake_run():
    t = np.arange(1, 11) * 1e-3
    run = {"time": t}
    for name in ("gear.F_sp1", "gear.F_sp2", "gear.F_sp3", "rotor.P_aero",
                 "generator.P_elec", "rotor.omega_r", "gear.K_gamma_sp"):
        run[name] = np.ones_like(t)
    return run


@pytest.fixture
def stand_ins(monkeypatch):
    """The system writer puts a structure and one 'FMU' of the given content; the run
    returns constant signals; the PNG is a few bytes. Returns the calls made."""
    calls = {"runs": 0, "content": "new"}

    def write_system(directory, scenario):
        (directory / "OspSystemStructure.xml").write_text("<OspSystemStructure/>")
        (directory / "Rotor.fmu").write_text(calls["content"])
        return directory

    def run_libcosim(directory, stop, step):
        calls["runs"] += 1
        return fake_run(), 0.5

    monkeypatch.setattr(command, "check_overrides", lambda sets: tuple(sets))
    monkeypatch.setattr(command, "write_system", write_system)
    monkeypatch.setattr(command, "run_libcosim", run_libcosim)
    monkeypatch.setattr(command, "write_png", lambda path, run, title: path.write_bytes(b"png"))
    return calls


def main(out, capsys):
    code = command.main(["--stop", "0.01", "--out", str(out)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err.strip()


def hidden(out):
    return sorted(p.name for p in out.iterdir() if p.name.startswith("."))


def test_the_system_is_written_with_its_marker_and_replaced_by_the_next_run(
        tmp_path, capsys, stand_ins):
    out = tmp_path / "out"
    assert main(out, capsys) == (0, "")
    system = out / "system"
    assert (system / command.MARKER).is_file() and (system / "Rotor.fmu").read_text() == "new"
    (system / "left-from-the-first-run").write_text("x")
    stand_ins["content"] = "newer"
    assert main(out, capsys) == (0, "")
    assert (system / "Rotor.fmu").read_text() == "newer"
    assert not (system / "left-from-the-first-run").exists()
    assert hidden(out) == [], "no temporary or old system left over"


@pytest.mark.parametrize("make", [
    lambda p: (p.mkdir(), (p / "my-notes.txt").write_text("keep me")),
    lambda p: (p.mkdir(), (p / "OspSystemStructure.xml").write_text("someone else's")),
    lambda p: (p.mkdir(), (p / command.MARKER).write_text("a marker without a structure")),
    lambda p: p.write_text("a file named system"),
], ids=["any-folder", "another-osp-system", "marker-only", "a-file"])
def test_a_system_the_command_did_not_write_is_refused_before_the_run_and_kept(
        tmp_path, capsys, stand_ins, make):
    out = tmp_path / "out"
    out.mkdir()
    system = out / "system"
    make(system)
    before = {p.name: p.read_bytes() for p in system.iterdir()} if system.is_dir() \
        else system.read_bytes()
    code, err = main(out, capsys)
    assert code == 1
    assert err == (f"drivetrain: {system} exists and was not written by this command (no "
                   f"OspSystemStructure.xml and {command.MARKER} in it): it is left as it "
                   f"is; move or delete it, or give another --out")
    after = {p.name: p.read_bytes() for p in system.iterdir()} if system.is_dir() \
        else system.read_bytes()
    assert after == before
    assert stand_ins["runs"] == 0, "refused before the run"
    assert sorted(p.name for p in out.iterdir()) == ["system"]


def test_a_symlink_to_a_system_of_ours_is_not_replaced(tmp_path, capsys, stand_ins):
    elsewhere = tmp_path / "elsewhere"
    assert main(elsewhere, capsys)[0] == 0
    out = tmp_path / "out"
    out.mkdir()
    (out / "system").symlink_to(elsewhere / "system")
    assert main(out, capsys)[0] == 1
    assert (out / "system").is_symlink() and (elsewhere / "system" / command.MARKER).is_file()


def test_a_failed_rename_in_puts_the_old_system_back(tmp_path):
    system = tmp_path / "system"
    system.mkdir()
    (system / "OspSystemStructure.xml").write_text("old")
    (system / command.MARKER).write_text("")
    missing = tmp_path / ".system-gone"  # the new system vanished: its rename fails
    with pytest.raises(FileNotFoundError):
        command.replace_system(missing, system)
    assert (system / "OspSystemStructure.xml").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["system"]


def test_an_out_that_is_a_file_is_one_line(tmp_path, capsys, stand_ins):
    out = tmp_path / "a-file"
    out.write_text("data")
    code, err = main(out, capsys)
    assert (code, err) == (1, f"drivetrain: --out {out} is not a folder")
    assert out.read_text() == "data"


def test_a_failing_operating_point_tool_is_one_line(tmp_path, capsys, stand_ins,
                                                    monkeypatch):
    def write_system(directory, scenario):
        raise subprocess.CalledProcessError(2, ["operating-point", "12.0"],
                                            stderr="error: no operating point\nat 12 m/s\n")

    monkeypatch.setattr(command, "write_system", write_system)
    out = tmp_path / "out"
    code, err = main(out, capsys)
    assert code == 1
    assert err == ("drivetrain: operating-point 12.0 exited with status 2: error: no "
                   "operating point at 12 m/s")
    assert hidden(out) == [], "the partial system is removed"


def test_a_permission_error_is_one_line(tmp_path, capsys, stand_ins, monkeypatch):
    def run_libcosim(directory, stop, step):
        raise PermissionError(13, "Permission denied", str(directory / "Rotor.fmu"))

    monkeypatch.setattr(command, "run_libcosim", run_libcosim)
    out = tmp_path / "out"
    code, err = main(out, capsys)
    assert code == 1 and err.startswith("drivetrain: [Errno 13] Permission denied: ")
    assert hidden(out) == []
