"""The drivetrain command ``python -m drivetrain``.

The real path -- the system written, the libcosim run, the CSV and the PNG -- is run
end to end, as ``bash scripts/drivetrain.sh`` runs it, by
``test_the_command_runs_the_system_and_writes_its_outputs``. The other tests check
the output folder and the error paths with stand-ins for the system writer, the run
and the PNG (no libcosim run): ``OUT/system/`` is replaced only if the command wrote
it, by renames that always leave one whole system, a foreign ``system`` is refused
before the run and kept, a failed or interrupted run (SIGTERM during a real run
too) removes only the folders it created and leaves an earlier result whole, and
every error is one ``drivetrain: …`` line. The
refusals of bad times (``--step``, ``--stop``, ``--output-interval``, the cap on the
number of steps) and of bad ``--set`` values (outside the declared range, not
settable, or initial values an FMU refuses as a whole, which libcosim would abort
the process on) are checked to come before anything is written or run."""

import filecmp
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from lxml import etree

import drivetrain.__main__ as command
from drivetrain.run import RECORDED
from drivetrain.system import OSP_METADATA, ROOT, fmu_paths


def test_a_terminated_command_removes_what_it_wrote(drivetrain_fmus, tmp_path):
    """SIGTERM during a real libcosim run (600 s asked): one line, the process ended
    by SIGTERM once it has cleaned up, and nothing of the run left, not even the
    folders of --out it created."""
    out = tmp_path / "new" / "out"
    # SIGTERM's default action whatever this test inherited (an ignored one stays
    # ignored in the command).
    child = subprocess.Popen([sys.executable, "-m", "drivetrain", "--stop", "600",
                              "--out", str(out)], cwd=ROOT, env=dict(os.environ),
                             stderr=subprocess.PIPE, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGTERM, signal.SIG_DFL))
    started = time.perf_counter()
    # Running: its hidden folder holds the system libcosim loads.
    while not (out.is_dir() and any(p.name.startswith(".drivetrain-new-")
                                    for p in out.iterdir())):
        assert child.poll() is None and time.perf_counter() - started < 60
        time.sleep(0.05)
    time.sleep(1.0)
    child.terminate()
    _, err = child.communicate(timeout=60)
    assert child.returncode == -signal.SIGTERM, err
    assert err.strip() == ("drivetrain: interrupted; the earlier result is as it was, "
                           "nothing of this run is left")
    assert list(tmp_path.iterdir()) == []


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


def fake_run(level=1.0):
    t = np.arange(1, 11) * 1e-3
    run = {"time": t}
    for name in ("gear.F_sp1", "gear.F_sp2", "gear.F_sp3", "rotor.P_aero",
                 "generator.P_elec", "rotor.omega_r", "gear.K_gamma_sp"):
        run[name] = np.full_like(t, level)
    run["rotor.tsr"] = np.full_like(t, 7.0)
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
        calls["times"] = (stop, step)
        return fake_run(calls["runs"]), 0.5  # each run's signals differ

    monkeypatch.setattr(command, "check_overrides", lambda sets: tuple(sets))
    monkeypatch.setattr(command, "check_initialisation", lambda scenario: None)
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


@pytest.mark.parametrize("name", ["drivetrain.csv", "drivetrain.png"])
def test_an_output_that_is_a_folder_is_refused_before_the_run_and_kept(tmp_path, capsys,
                                                                      stand_ins, name):
    out = tmp_path / "out"
    (out / name).mkdir(parents=True)
    (out / name / "mine.txt").write_text("keep me")
    code, err = main(out, capsys)
    assert (code, err) == (1, f"drivetrain: {out / name} exists and is not a file: it is "
                              f"left as it is; move or delete it, or give another --out")
    assert (out / name / "mine.txt").read_text() == "keep me"
    assert stand_ins["runs"] == 0, "refused before the run"
    assert sorted(p.name for p in out.iterdir()) == [name]


def install_failing(tmp_path, monkeypatch, earlier, fails, raises, match=None):
    """``install`` of a run whose PNG is missing (so that its rename in fails), with
    the earlier CSV and PNG in place if ``earlier``, and every rename for which
    ``fails(source, target, staging)`` holds failing with EIO; returns ``out``."""
    out = tmp_path / "out"
    out.mkdir()
    if earlier:
        for name in command.OUTPUTS:
            (out / name).write_text(f"old {name}")
    staging = out / ".drivetrain-new-test"
    staging.mkdir()
    (staging / "drivetrain.csv").write_text("new")
    real = type(out).rename

    def rename(self, target):
        if fails(self, target, staging):
            raise OSError(5, "Input/output error")
        return real(self, target)

    monkeypatch.setattr(type(out), "rename", rename)
    with pytest.raises(raises, match=match):
        command.install(staging, out, command.OUTPUTS)
    monkeypatch.undo()
    return out


def test_a_failed_undo_names_where_the_earlier_result_is(tmp_path, monkeypatch):
    # Putting the earlier CSV back fails.
    out = install_failing(
        tmp_path, monkeypatch, True,
        lambda source, target, _: (source.name == "drivetrain.csv"
                                   and source.parent.name.startswith(".drivetrain-old-")),
        OSError, r"the earlier result could not all be put back: "
                 r"\S*/\.drivetrain-old-\w+/drivetrain\.csv \(move ")
    aside = [p for p in out.iterdir() if p.name.startswith(".drivetrain-old-")]
    assert len(aside) == 1 and (aside[0] / "drivetrain.csv").read_text() == "old drivetrain.csv"
    assert (out / "drivetrain.png").read_text() == "old drivetrain.png"


def test_a_new_file_that_cannot_be_taken_back_out_is_named(tmp_path, monkeypatch):
    # No earlier result: the new CSV is moved in, the PNG's rename fails, and taking
    # the CSV back out fails too. It is named; where an earlier file is put back over
    # a new one, nothing is left to name (the next test).
    out = install_failing(
        tmp_path, monkeypatch, False,
        lambda source, target, _: source == tmp_path / "out" / "drivetrain.csv",
        OSError, r"the run's \S*/out/drivetrain\.csv could not be taken back out "
                 r"\(delete them\); the earlier result is back in place")
    assert sorted(p.name for p in out.iterdir()) == [".drivetrain-new-test", "drivetrain.csv"]


def test_an_earlier_file_put_back_over_a_new_one_leaves_nothing_to_name(tmp_path,
                                                                        monkeypatch):
    # Taking the new CSV out fails; the PNG's own failure is raised, nothing stranded.
    out = install_failing(
        tmp_path, monkeypatch, True,
        lambda source, target, staging: target == staging / "drivetrain.csv",
        FileNotFoundError)
    for name in command.OUTPUTS:
        assert (out / name).read_text() == f"old {name}"
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [".drivetrain-new-test", *command.OUTPUTS])


def test_a_symlink_to_a_system_of_ours_is_not_replaced(tmp_path, capsys, stand_ins):
    elsewhere = tmp_path / "elsewhere"
    assert main(elsewhere, capsys)[0] == 0
    out = tmp_path / "out"
    out.mkdir()
    (out / "system").symlink_to(elsewhere / "system")
    assert main(out, capsys)[0] == 1
    assert (out / "system").is_symlink() and (elsewhere / "system" / command.MARKER).is_file()


def test_a_failed_rename_in_puts_the_earlier_result_back(tmp_path):
    # The new CSV and PNG are moved in, then the new system's rename fails (it
    # vanished): the earlier CSV, PNG and system are back, the new files where they
    # were, and nothing else is left.
    out = tmp_path / "out"
    system = out / "system"
    system.mkdir(parents=True)
    (system / "OspSystemStructure.xml").write_text("old")
    (system / command.MARKER).write_text("")
    for name in command.OUTPUTS:
        (out / name).write_text(f"old {name}")
    staging = out / ".drivetrain-new-test"
    staging.mkdir()
    for name in command.OUTPUTS:
        (staging / name).write_text(f"new {name}")
    with pytest.raises(FileNotFoundError):
        command.install(staging, out, command.OUTPUTS + ("system",))
    assert (system / "OspSystemStructure.xml").read_text() == "old"
    for name in command.OUTPUTS:
        assert (out / name).read_text() == f"old {name}"
        assert (staging / name).read_text() == f"new {name}"
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [".drivetrain-new-test", "system", *command.OUTPUTS])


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
    assert not out.exists(), "the partial system and the folder the command made are removed"


def test_a_permission_error_is_one_line(tmp_path, capsys, stand_ins, monkeypatch):
    def run_libcosim(directory, stop, step):
        raise PermissionError(13, "Permission denied", str(directory / "Rotor.fmu"))

    monkeypatch.setattr(command, "run_libcosim", run_libcosim)
    out = tmp_path / "out"
    code, err = main(out, capsys)
    assert code == 1 and err.startswith("drivetrain: [Errno 13] Permission denied: ")
    assert not out.exists()


def test_a_failed_run_removes_only_the_folders_it_created(tmp_path, capsys, stand_ins,
                                                          monkeypatch):
    """``--out existing/new/deep``: a failing run removes ``new/deep`` (made by the
    command) and keeps ``existing``; a file that something else puts into ``new``
    during the run keeps ``new`` (and the file)."""
    existing = tmp_path / "existing"
    existing.mkdir()
    (existing / "notes.txt").write_text("keep")

    def failing_run(directory, stop, step):
        raise RuntimeError("libcosim stopped at 0.0 s: a slave failed")

    monkeypatch.setattr(command, "run_libcosim", failing_run)
    code, err = main(existing / "new" / "deep", capsys)
    assert (code, err) == (1, "drivetrain: libcosim stopped at 0.0 s: a slave failed")
    assert sorted(p.name for p in existing.iterdir()) == ["notes.txt"]
    assert (existing / "notes.txt").read_text() == "keep"

    def run_beside(directory, stop, step):
        (existing / "new" / "theirs.txt").write_text("not the command's")
        raise RuntimeError("failed")

    monkeypatch.setattr(command, "run_libcosim", run_beside)
    assert main(existing / "new" / "deep", capsys)[0] == 1
    assert sorted(p.name for p in (existing / "new").iterdir()) == ["theirs.txt"]

    # An --out that exists already is never removed, even empty.
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(empty, capsys)[0] == 1
    assert empty.is_dir() and list(empty.iterdir()) == []


def test_a_failing_png_leaves_the_earlier_result_whole(tmp_path, capsys, stand_ins,
                                                       monkeypatch):
    """The CSV, the PNG and the system are moved in only when all are written: the
    PNG failing after the new CSV was written leaves the earlier CSV, PNG and system
    byte for byte, and nothing hidden."""
    out = tmp_path / "out"
    assert main(out, capsys) == (0, "")
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def failing_png(path, run, title):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(command, "write_png", failing_png)
    stand_ins["content"] = "newer"  # and the run's signals are 2, not 1
    code, err = main(out, capsys)
    assert stand_ins["runs"] == 2
    assert code == 1 and err.startswith("drivetrain: [Errno 28] No space left on device")
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    assert hidden(out) == []


def test_a_run_whose_rotor_stalled_is_written_with_a_warning(tmp_path, capsys, stand_ins,
                                                            monkeypatch):
    stalling = fake_run()
    stalling["rotor.tsr"] = np.array([7.0, 6.0, 4.0, 2.5, 1.5, 1.2, 1.3, 1.4, 1.4, 1.4])
    monkeypatch.setattr(command, "run_libcosim", lambda directory, stop, step: (stalling, 0.5))
    out = tmp_path / "out"
    code, err = main(out, capsys)
    assert code == 0 and (out / "drivetrain.csv").is_file()
    assert err == ("drivetrain: warning: the rotor stalled: its tip-speed ratio fell to 1.20 "
                   "at t = 0.006 s, below 2, where the Cp surface has almost no torque and "
                   "the rotor does not recover; in turbulence the closed loop holds mean "
                   "winds up to about 18 m/s, 20 m/s with --set "
                   "controller.constant_torque_region3=1 (docs/DRIVETRAIN.md, \"Closed "
                   "loop\")")
    # At the threshold itself, no warning.
    stalling["rotor.tsr"][4:] = command.STALL_TSR
    assert main(out, capsys) == (0, "")


def test_an_interrupted_run_is_one_line_and_leaves_the_earlier_result_whole(
        tmp_path, capsys, stand_ins, monkeypatch):
    out = tmp_path / "out"
    assert main(out, capsys) == (0, "")
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}

    def interrupted(directory, stop, step):
        raise KeyboardInterrupt

    monkeypatch.setattr(command, "run_libcosim", interrupted)
    code, err = main(out, capsys)
    assert (code, err) == (130, "drivetrain: interrupted; the earlier result is as it "
                                "was, nothing of this run is left")
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    assert hidden(out) == []
    # Into a new folder: the folders it created are removed too.
    code, _ = main(tmp_path / "new" / "deep", capsys)
    assert code == 130 and not (tmp_path / "new").exists()


def test_an_interrupt_after_the_new_result_is_in_says_so(tmp_path, capsys, stand_ins,
                                                         monkeypatch):
    out = tmp_path / "out"
    assert main(out, capsys) == (0, "")
    real = command.shutil.rmtree

    def rmtree(path, *args, **kwargs):
        if path.name.startswith(".drivetrain-old-"):
            raise KeyboardInterrupt  # while the earlier result is deleted
        return real(path, *args, **kwargs)

    monkeypatch.setattr(command.shutil, "rmtree", rmtree)
    stand_ins["content"] = "newer"
    code, err = main(out, capsys)
    assert (code, err) == (130, f"drivetrain: interrupted; the new result is in place in "
                                f"{out} (delete any .drivetrain-old-* folder left there)")
    assert (out / "system" / "Rotor.fmu").read_text() == "newer"


@pytest.fixture
def nothing_runs(monkeypatch):
    """The system writer, the run and the PNG fail the test if reached; the override
    check and the initialisation check are the real ones (on the packaged FMUs)."""
    def reached(*args, **kwargs):
        raise AssertionError("reached the run: the refusal must come before it")

    for name in ("write_system", "run_libcosim", "write_png", "write_csv"):
        monkeypatch.setattr(command, name, reached)


def refused(tmp_path, capsys, *args):
    """``main`` with ``args`` and ``--out tmp/new/deep``: its exit status and stderr,
    after checking that nothing was created under ``tmp_path``."""
    before = sorted(tmp_path.iterdir())
    code = command.main([*args, "--out", str(tmp_path / "new" / "deep")])
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err and captured.out == ""
    assert sorted(tmp_path.iterdir()) == before, "nothing is created"
    return code, captured.err.strip()


@pytest.mark.parametrize("value, message", [
    ("gear.ki=1000", "gear.ki=1000: allowed a finite number in the range [0.01, 100] that "
                     "PlanetaryGear declares"),
    ("gear.ki=0.0099", "gear.ki=0.0099: allowed a finite number in the range [0.01, 100] "
                       "that PlanetaryGear declares"),
    ("gear.e_pos1=nan", "gear.e_pos1=nan: allowed a finite number in the range [-1e-3, "
                        "1e-3] that PlanetaryGear declares"),
    ("rotor.v_wind=inf", "rotor.v_wind=inf: allowed a finite number (Rotor declares no min "
                         "or max)"),
    ("gear.seed=-1", "gear.seed=-1: allowed an integer in the range [0, 2147483647] that "
                     "PlanetaryGear declares"),
    ("controller.pitch_rate_max=2", "controller.pitch_rate_max=2: allowed a finite number "
                                    "in the range [0.0001, 1.0] that Controller declares"),
], ids=["above-max", "below-min", "nan", "inf-unbounded-input", "integer", "controller"])
def test_a_set_value_outside_its_declared_range_is_refused_before_anything(
        tmp_path, capsys, drivetrain_fmus, nothing_runs, value, message):
    """libcosim aborted the process on these (SIGABRT, exit 134, a ``.system-*``
    folder left): now one line naming instance.variable, value and the declared range
    (read from the model description), before any folder is made."""
    assert refused(tmp_path, capsys, "--set", value) == (1, f"drivetrain: --set {message}")


def test_a_set_value_at_its_declared_bounds_is_accepted(drivetrain_fmus):
    from drivetrain.system import check_overrides
    assert check_overrides([("gear", "ki", "0.01"), ("gear", "ki", "100"),
                            ("gear", "seed", "2147483647"), ("rotor", "v_wind", "-3")]) \
        == (("gear", "ki", 0.01), ("gear", "ki", 100.0), ("gear", "seed", 2147483647),
            ("rotor", "v_wind", -3.0))


def test_a_variable_that_cannot_be_set_is_refused_by_name(tmp_path, capsys,
                                                          drivetrain_fmus, nothing_runs):
    code, err = refused(tmp_path, capsys, "--set", "gear.ratio=3")
    assert code == 1
    assert err.startswith("drivetrain: --set gear.ratio: PlanetaryGear's ratio cannot be "
                          "set (causality calculatedParameter, variability fixed, initial "
                          "calculated); settable are its parameters and inputs: Cp, ")
    assert ", ratio," not in err and ", ki," in err
    code, err = refused(tmp_path, capsys, "--set", "rotor.omega_r=2")
    assert code == 1 and "Rotor's omega_r cannot be set (causality output" in err


@pytest.mark.parametrize("values, message", [
    (["gear.z_r=100"], "gear (PlanetaryGear) refuses the initial values: "
                       "fmi2ExitInitializationMode: cannot start the simulation: invalid "
                       "parameter z_r = 100: allowed z_r = z_s + 2 z_p = 99 (coaxial sun, "
                       "planets and ring)"),
    (["gear.v_cut_out=1"], "gear (PlanetaryGear) refuses the initial values: "
                           "fmi2ExitInitializationMode: cannot start the simulation: invalid "
                           "parameter v_cut_in = 3: allowed v_cut_in < v_cut_out = 1"),
], ids=["tooth-numbers", "cut-out-below-cut-in"])
def test_initial_values_an_fmu_refuses_together_are_refused_before_anything(
        tmp_path, capsys, drivetrain_fmus, nothing_runs, values, message):
    """Each value in its range, the combination not: each FMU is initialised once with
    the system's initial values before anything is written, and the FMU's own message
    is the line (libcosim aborted the process on these too)."""
    args = [a for v in values for a in ("--set", v)]
    assert refused(tmp_path, capsys, *args) == (1, f"drivetrain: {message}")


def test_the_initialisation_check_passes_the_default_system(drivetrain_fmus):
    """The check initialises every FMU: the default scenario and an override that is
    fine pass it (so the refusals above are the values', not the check's)."""
    from drivetrain.system import Scenario, check_initialisation, check_overrides
    check_initialisation(Scenario())
    check_initialisation(Scenario(wind="steady", v_mean=9.0,
                                  overrides=check_overrides([("gear", "ki", "2")])))


def test_an_out_of_range_set_does_not_abort_the_process(tmp_path, drivetrain_fmus):
    """The reported command, as a process: exit 1 and one line, not SIGABRT (134)
    with ``new/deep/.system-*`` left behind."""
    done = subprocess.run(
        [sys.executable, "-m", "drivetrain", "--set", "gear.ki=1000",
         "--out", str(tmp_path / "new" / "deep")],
        cwd=ROOT, env=dict(os.environ), capture_output=True, text=True, timeout=60)
    assert (done.returncode, done.stderr, done.stdout) == (
        1, "drivetrain: --set gear.ki=1000: allowed a finite number in the range "
           "[0.01, 100] that PlanetaryGear declares\n", "")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("args, message", [
    (["--stop", "0.01", "--output-interval", "inf"],
     "--output-interval inf: allowed a finite number of seconds"),
    (["--stop", "0.01", "--output-interval", "nan"],
     "--output-interval nan: allowed a finite number of seconds"),
    (["--stop", "0.01", "--output-interval", "1"],
     "--output-interval 1: allowed [--step 0.001, --stop 0.01] s"),
    (["--stop", "0.01", "--output-interval", "0.0005"],
     "--output-interval 0.0005: allowed [--step 0.001, --stop 0.01] s"),
    (["--stop", "0.01", "--output-interval", "0.0015"],
     "--output-interval 0.0015: allowed a whole number of --step 0.001 s steps (it is "
     "1.5 steps)"),
    (["--stop", "0.0105"],
     "--stop 0.0105: allowed a whole number of --step 0.001 s steps (it is 10.5 steps)"),
    (["--stop", "0.0100001"],
     "--stop 0.0100001: allowed a whole number of --step 0.001 s steps (it is 10.0001 "
     "steps)"),
    (["--stop", "inf"], "--stop inf: allowed a finite number of seconds"),
    (["--stop", "0.0005"], "--stop 0.0005: allowed [--step 0.001, 1000000] s"),
    (["--step", "nan"], "--step nan: allowed a finite number of seconds"),
    (["--step", "0.2"], "--step 0.2: allowed [1e-05, 0.1] s"),
    (["--step", "1.00000001e-3", "--stop", "0.0100000001"],
     "--step 0.00100000001: allowed a whole number of nanoseconds (libcosim's clock)"),
], ids=["interval-inf", "interval-nan", "interval-above-stop", "interval-below-step",
        "interval-not-whole", "stop-not-whole", "stop-just-off", "stop-inf",
        "stop-below-step", "step-nan", "step-above-max", "step-sub-nanosecond"])
def test_bad_times_are_refused_before_anything(tmp_path, capsys, nothing_runs, args,
                                               message):
    """Before, ``--output-interval inf`` gave a traceback after the whole run, an
    interval above ``--stop`` a header-only CSV and exit 0, and a stop or interval
    off the step grid was rounded silently."""
    assert refused(tmp_path, capsys, *args) == (1, f"drivetrain: {message}")


@pytest.mark.parametrize("args, message", [
    (["--stop", "1e6", "--step", "1e-5"],
     "--stop 1000000 at --step 1e-05: 100000000000 steps, allowed at most 4000000 (every "
     "step is kept in memory; 4000 s at a 1 ms step)"),
    (["--stop", "4000.001"],
     "--stop 4000.001 at --step 0.001: 4000001 steps, allowed at most 4000000 (every step "
     "is kept in memory; 4000 s at a 1 ms step)"),
], ids=["reported", "one-step-over"])
def test_a_run_of_more_steps_than_the_cap_is_refused_before_anything(
        tmp_path, capsys, nothing_runs, args, message):
    assert refused(tmp_path, capsys, *args) == (1, f"drivetrain: {message}")


@pytest.mark.parametrize("args, message", [
    (["--v-mean", "30"], "--v-mean = 30.0 m/s: allowed [3, 25]"),
    (["--v-mean", "nan"], "--v-mean = nan m/s: allowed [3, 25]"),
    (["--seed", "-3"], "--seed = -3: allowed [0, 2147483647]"),
    (["--i-ref", "0.6"], "--i-ref = 0.6: allowed [0, 0.5]"),
], ids=["v-mean", "v-mean-nan", "seed", "i-ref"])
def test_bad_scenario_options_are_refused_by_their_option_names(tmp_path, capsys,
                                                                nothing_runs, args, message):
    assert refused(tmp_path, capsys, "--stop", "0.01", *args) == (1, f"drivetrain: {message}")


@pytest.mark.parametrize("args, times", [
    (["--stop", "3600"], (3600.0, 1e-3)),
    (["--stop", "4000"], (4000.0, 1e-3)),
    ([], (600.0, 1e-3)),
    (["--stop", "0.2", "--step", "2e-3", "--output-interval", "4e-3"], (0.2, 2e-3)),
], ids=["an-hour-at-1-ms", "at-the-cap", "default", "end-to-end-test's"])
def test_legitimate_runs_reach_the_run(tmp_path, capsys, stand_ins, args, times):
    out = tmp_path / "out"
    assert command.main([*args, "--out", str(out)]) == 0, capsys.readouterr().err
    assert stand_ins["times"] == times


@pytest.mark.parametrize("interval, rows", [("0.001", 10), ("0.002", 5), ("0.003", 3),
                                            ("0.01", 1), ("0.0100000000001", 1)])
def test_the_csv_has_a_row_every_output_interval(tmp_path, capsys, stand_ins, interval,
                                                 rows):
    """Intervals from one step to the stop time, and one a round-off off the grid (it
    is accepted as the whole number of steps it is within 1e-9): a row every interval,
    the first at one interval (the stand-in's 10 samples, one every 1 ms)."""
    out = tmp_path / "out"
    assert command.main(["--stop", "0.01", "--output-interval", interval,
                         "--out", str(out)]) == 0
    table = np.loadtxt(out / "drivetrain.csv", delimiter=",", skiprows=1, ndmin=2)
    every = round(float(interval) / 1e-3)
    assert table.shape[0] == rows
    assert np.allclose(table[:, 0], 1e-3 * every * np.arange(1, rows + 1), rtol=0,
                       atol=1e-12)


def test_write_csv_refuses_an_interval_off_the_grid_or_longer_than_the_run(tmp_path):
    from drivetrain.output import write_csv
    path = tmp_path / "drivetrain.csv"
    path.write_text("earlier result")
    with pytest.raises(ValueError, match=r"output interval 0.0015 s: allowed a whole "
                                         r"number of steps of 0.001 s"):
        write_csv(path, fake_run(), 0.0015, 1e-3)
    with pytest.raises(ValueError, match=r"output interval 1 s: longer than the run "
                                         r"\(10 steps of 0.001 s\), no row to write"):
        write_csv(path, fake_run(), 1, 1e-3)
    assert path.read_text() == "earlier result"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drivetrain.csv"]


@pytest.mark.parametrize("stop, step", [(0.0105, 1e-3), (1e6, 1e-5), (math.inf, 1e-3)])
def test_run_libcosim_refuses_bad_times_before_libcosim(monkeypatch, tmp_path, stop, step):
    """The run itself (used by the tests and the benchmark) refuses a stop off the
    step grid or above the cap before it creates an execution or an observer."""
    import drivetrain.run as run

    def reached(**kwargs):
        raise AssertionError("libcosim reached")

    monkeypatch.setattr(run.CosimExecution, "from_osp_config_file", reached)
    monkeypatch.setattr(run.CosimObserver, "create_time_series", reached)
    with pytest.raises(ValueError, match=r"allowed a whole number of steps, from 1 to "
                                         r"4000000"):
        run.run_libcosim(tmp_path, stop, step)


def test_the_scenario_refuses_a_stop_off_the_grid_or_above_the_cap():
    from drivetrain.system import MAX_STEPS, Scenario
    with pytest.raises(ValueError, match=r"stop = 0.0105 s: allowed a whole number of "
                                         r"steps of 0.001 s \(10.5 steps\)"):
        Scenario(stop=0.0105).check()
    with pytest.raises(ValueError, match=rf"stop / step = 4000001 steps: allowed at most "
                                         rf"{MAX_STEPS}"):
        Scenario(stop=4000.001).check()
    Scenario(stop=3600.0).check()
    Scenario(stop=0.2, step=2e-3).check()


def test_a_system_libcosim_cannot_load_is_one_error_not_a_crash(tmp_path):
    """XML that is not well-formed is refused before libcosim (which would crash the
    process on it); a structure libcosim refuses is a RuntimeError with its reason
    (libcosimpy raises an AssertionError)."""
    import drivetrain.run as run

    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "OspSystemStructure.xml").write_text("<OspSystemStructure")
    with pytest.raises(RuntimeError, match=r"OspSystemStructure.xml is not well-formed XML: "
                                           r"unclosed token"):
        run.load(broken)
    refused = tmp_path / "refused"
    refused.mkdir()
    (refused / "OspSystemStructure.xml").write_text(
        '<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/'
        'OSPSystemStructure" version="0.1"><Simulators><Simulator name="x" '
        'source="missing.fmu"/></Simulators></OspSystemStructure>')
    with pytest.raises(RuntimeError, match=r"libcosim cannot load the system in .*refused: "
                                           r"Unable to create execution"):
        run.load(refused)
