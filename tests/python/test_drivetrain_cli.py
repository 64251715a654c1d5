"""The drivetrain command ``python -m drivetrain``.

The real path -- the system written, the libcosim run, the CSV and the PNG -- is run
end to end, as ``bash scripts/drivetrain.sh`` runs it, by
``test_the_command_runs_the_system_and_writes_its_outputs``. The other tests check
the output folder and the error paths with stand-ins for the system writer, the run
and the PNG (no libcosim run): ``OUT/system/`` is replaced only if the command wrote
it, by renames that always leave one whole system, a foreign ``system`` is refused
before the run and kept, and every error is one ``drivetrain: …`` line."""

import filecmp
import os
import subprocess
import sys
import time

import numpy as np
import pytest
from lxml import etree

import drivetrain.__main__ as command
from drivetrain.run import RECORDED
from drivetrain.system import OSP_METADATA, ROOT, fmu_paths


def test_the_command_runs_the_system_and_writes_its_outputs(drivetrain_fmus, tmp_path):
    """``python -m drivetrain`` in a subprocess from the repository root (as
    scripts/drivetrain.sh runs it), 0.2 s at a 2 ms step with a 4 ms output interval:
    the CSV has a ``name [unit]`` header of every recorded variable and a row every
    4 ms from 4 ms to 0.2 s, every value finite, the rotor speed near the start the
    structure gives; the PNG is a PNG; OUT/system/ holds the five FMUs (copies of the
    packaged ones), the three OSP metadata files, the structure at the given step and
    the command's marker, and nothing else is left in OUT."""
    out = tmp_path / "out"
    step, stop, interval = 2e-3, 0.2, 4e-3
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "drivetrain", "--stop", repr(stop), "--step", repr(step),
         "--output-interval", repr(interval), "--out", str(out)],
        cwd=ROOT, env=dict(os.environ), capture_output=True, text=True, timeout=120)
    wall = time.perf_counter() - started
    print(f"\npython -m drivetrain, {stop:g} s simulated: {wall:.2f} s wall")
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stdout.startswith(f"drivetrain: {stop:g} s of turbulent wind (mean 12 m/s)")
    assert f"wrote {out / 'drivetrain.csv'}, {out / 'drivetrain.png'} and {out / 'system'}/" \
        in done.stdout
    assert sorted(p.name for p in out.iterdir()) == ["drivetrain.csv", "drivetrain.png",
                                                    "system"]

    with open(out / "drivetrain.csv") as f:
        header = f.readline().rstrip("\n").split(",")
    names = ["time"] + [f"{i}.{v}" for i, variables in RECORDED.items() for v in variables]
    assert [field.partition(" [")[0] for field in header] == names
    units = dict(field[:-1].split(" [") for field in header)
    assert all(units.values()), [n for n, u in units.items() if not u]
    assert {n: units[n] for n in ("time", "rotor.omega_r", "gear.T_c", "gear.F_sp1",
                                  "generator.P_elec", "rotor.E_aero",
                                  "controller.pitch_cmd")} == {
        "time": "s", "rotor.omega_r": "rad/s", "gear.T_c": "N.m", "gear.F_sp1": "N",
        "generator.P_elec": "W", "rotor.E_aero": "J", "controller.pitch_cmd": "rad"}
    table = np.loadtxt(out / "drivetrain.csv", delimiter=",", skiprows=1, ndmin=2)
    rows = int(round(stop / interval))  # 50
    assert table.shape == (rows, len(names))
    assert np.isfinite(table).all()
    # libcosim's clock counts whole nanoseconds: 1 ns passes, a row one step off fails.
    assert np.abs(table[:, 0] - interval * np.arange(1, rows + 1)).max() < 1e-9
    column = dict(zip(names, table.T))

    system = out / "system"
    tree = etree.parse(str(system / "OspSystemStructure.xml"))
    ns = {"o": tree.getroot().nsmap[None]}
    assert float(tree.findtext("o:BaseStepSize", namespaces=ns)) == step
    omega_start = float(tree.find(
        ".//o:Simulator[@name='rotor']//o:InitialValue[@variable='omega_start']/o:Real",
        ns).get("value"))
    # In 0.2 s the rotor (J = 2.96e6 kg m^2) moves by ~0.5 % at most under a 20 %
    # torque excess; 1 % fails a column of another variable or of a stalled run.
    assert np.abs(column["rotor.omega_r"] / omega_start - 1).max() < 0.01
    packaged = fmu_paths()
    assert sorted(p.name for p in system.iterdir()) == sorted(
        [command.MARKER, "OspSystemStructure.xml"]
        + [p.name for p in packaged.values()]
        + [f"{model}_OspModelDescription.xml" for model in OSP_METADATA])
    for path in packaged.values():
        assert filecmp.cmp(path, system / path.name, shallow=False), path.name
    assert system.stat().st_mode & 0o777 == 0o755

    png = (out / "drivetrain.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[12:16] == b"IHDR"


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
