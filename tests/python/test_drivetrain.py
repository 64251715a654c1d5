"""The closed-loop drivetrain (wind, rotor, gear stage with load source 8, generator,
controller) as one OSP system run by libcosim: static operating points in steady
wind, the energy balance of a turbulent run, convergence in the communication step,
and agreement with a second master (Gauss-Seidel over fmpy)."""

from dataclasses import replace

import numpy as np
import pytest
from fmpy import read_model_description
from lxml import etree

from drivetrain.gauss_seidel import run_gauss_seidel
from drivetrain.run import RECORDED, run_libcosim
from drivetrain.system import (OSP_METADATA, Scenario, fmu_paths, initial_values,
                               operating_point, write_system)


# The controller's other torque law above rated (ROSCO's default), as an override.
CONSTANT_TORQUE = (("controller", "constant_torque_region3", 1),)


@pytest.fixture(scope="module")
def fmus(drivetrain_fmus):
    return drivetrain_fmus


def run(tmp_path, scenario):
    """``scenario`` under libcosim."""
    write_system(tmp_path, scenario)
    return run_libcosim(tmp_path, scenario.stop, scenario.step)


def test_a_run_read_out_in_chunks_equals_one_read_out_at_the_end(fmus, tmp_path):
    """The command runs the system and reads its observer chunk by chunk, which bounds
    its memory; 0.5 s of turbulence in chunks of 7 steps (the last one short) gives
    every recorded variable at every step bit for bit as one chunk of the whole run
    does, at the same times."""
    scenario = Scenario(stop=0.5)
    write_system(tmp_path, scenario)
    whole, _ = run_libcosim(tmp_path, scenario.stop, scenario.step, chunk=10**6)
    chunked, _ = run_libcosim(tmp_path, scenario.stop, scenario.step, chunk=7)
    assert whole["time"].size == 500 and whole["time"][-1] == 0.5
    assert whole.keys() == chunked.keys()
    for key in whole:
        np.testing.assert_array_equal(chunked[key], whole[key], err_msg=key)
    assert np.ptp(whole["gear.F_sp1"]) > 0, "a run that moves"


def test_the_osp_ports_name_variables_of_the_right_causality(fmus):
    """Each joint cut by the coupling has the heavy inertia on the side that takes the
    torque: the rotor takes the main shaft's torque and gives its speed (the gear the
    other way round); the gear, which carries the generator rotor, takes the
    generator's torque and gives its speed (the generator FMU the other way round)."""
    expected = {("Rotor", "shaft"): ("input", "output"),
                ("PlanetaryGear", "rotor_shaft"): ("output", "input"),
                ("PlanetaryGear", "generator_shaft"): ("input", "output"),
                ("Generator", "shaft"): ("output", "input")}
    paths = fmu_paths()
    for model, metadata in OSP_METADATA.items():
        md = read_model_description(str(paths[model]))
        causality = {v.name: v.causality for v in md.modelVariables}
        tree = etree.parse(str(metadata))
        ns = {"o": tree.getroot().nsmap[None]}
        ports = tree.findall(".//o:AngularMechanicalPort", ns)
        assert ports
        for port in ports:
            torque = port.find("o:Torque/o:Variable", ns).get("ref")
            speed = port.find("o:AngularVelocity/o:Variable", ns).get("ref")
            if port.get("name") in ("carrier", "sun"):
                continue  # load source 7's ports, checked in test_libcosim.py
            assert (causality[torque], causality[speed]) == expected.pop(
                (model, port.get("name"))), (model, port.get("name"))
    assert not expected


STEADY = [6.0, 9.0, 12.0, 18.0]


@pytest.mark.parametrize("wind", STEADY)
def test_steady_wind_settles_at_the_static_operating_point(fmus, tmp_path, wind):
    """Started 3 % below the operating speed (every speed of the train, consistently)
    and 1 degree off the pitch, the loop settles within 0.1 % of the static design
    values of crates/turbine-steady: rotor speed, generator torque, electrical power,
    the main-shaft torque, and in region 3 the pitch angle the Cp surface predicts."""
    op = operating_point(wind)
    start = initial_values(Scenario(wind="steady", v_mean=wind))
    slow = {(i, n): 0.97 * start[i][n] for i, n in [
        ("rotor", "omega_start"), ("gear", "omega_in"), ("gear", "omega_rotor"),
        ("generator", "omega_gen"), ("controller", "speed_start"),
        ("controller", "omega_gen")]}
    if op["region"] == "Three":
        slow[("controller", "pitch_start")] = op["pitch"] + np.radians(1.0)
        slow[("rotor", "pitch")] = op["pitch"] + np.radians(1.0)
    scenario = Scenario(wind="steady", v_mean=wind, stop=60.0,
                        overrides=tuple((i, n, x) for (i, n), x in slow.items()))
    r, _ = run(tmp_path, scenario)
    last = r["time"] > scenario.stop - 10.0
    mean = {k: v[last].mean() for k, v in r.items()}
    checks = [("rotor.omega_r", op["rotor_speed"]),
              ("generator.T_em", op["generator_torque"]),
              ("generator.P_elec", op["electrical_power"]),
              ("gear.T_c", op["aero_torque"])]
    if op["region"] == "Three":
        checks.append(("controller.pitch_cmd", op["pitch"]))
    print(f"\nsteady {wind:g} m/s: " + ", ".join(
        f"{key} {mean[key] / expected - 1:+.2e}" for key, expected in checks))
    # The slowest to settle, the shaft torque at 6 m/s, is 4e-4 off over the last
    # 10 s of 60 (the rotor still speeding up: J dω/dt); the rest below 6e-5.
    for key, expected in checks:
        assert abs(mean[key] / expected - 1) < 1e-3, (key, mean[key], expected)


@pytest.fixture(scope="module")
def turbulent_run(fmus, tmp_path_factory):
    """The default run: 600 s of Kaimal turbulence about 12 m/s at 1 ms."""
    scenario = Scenario()
    return scenario, run(tmp_path_factory.mktemp("turbulent"), scenario)


def start_values(model):
    """{name: start} of the Real variables of ``model``'s packaged FMU."""
    md = read_model_description(str(fmu_paths()[model]))
    return {v.name: float(v.start) for v in md.modelVariables
            if v.start is not None and v.type == "Real"}


# The balance's limit, as a fraction of E_aero. The correct balance of the default run
# leaves -1.0e-6 (and at most 2.6e-6 over its first 60, 120 or 300 s): the coupling's
# error and what the gear stage stores and dissipates, a few hundred J. The smallest
# term the balance must not lose is the generator rotor's kinetic energy change,
# 2.8e-5 of E_aero (J_g = 53 kg m^2 at 188 -> 191 rad/s); the rotor's is 2.1e-4
# (J_r = 2.96e6 kg m^2 at 2.143 -> 2.171 rad/s) and the converter's losses 5e-2.
# 1e-5 passes the correct balance with a 10x margin and fails it without the
# generator's term (2.8x), without the rotor's (21x), with the rotor's off by 10 %
# (2.2x), without the losses (5000x) or with the losses taken as (1 - eta) E_elec in
# place of E_conv - E_elec (2.5e-3, 250x); the former 5e-3 let all but the missing
# losses pass.
BALANCE_LIMIT = 1e-5


def test_energy_balance_of_a_turbulent_run(turbulent_run):
    """Aerodynamic energy in = electrical energy out + converter losses + change of the
    rotor's and the generator rotor's kinetic energy, within 1e-5 of E_aero over 600 s
    (from the first to the last communication point; ``BALANCE_LIMIT`` says what that
    catches). The rotor and generator FMUs integrate their energies over their own
    steps; what remains is the energy the gear stage stores or dissipates in its meshes
    and main shaft and the coupling's error. The losses are E_conv - E_elec by
    construction, so the balance cannot see the converter's efficiency: the electrical
    energy is checked to be eta of the converted (the run generates throughout)."""
    scenario, (r, _) = turbulent_run
    span = lambda key: r[key][-1] - r[key][0]  # noqa: E731
    j_gen = start_values("PlanetaryGear")["J_gen"]  # 53.036 kg m^2, WindPACT GenIner
    omega_gen = r["gear.omega_gen"]
    kinetic = span("rotor.E_kin") + 0.5 * j_gen * (omega_gen[-1] ** 2 - omega_gen[0] ** 2)
    e_aero = span("rotor.E_aero")
    out = span("generator.E_elec") + span("generator.E_loss") + kinetic
    assert e_aero > 5e8  # 600 s near rated
    residual = (e_aero - out) / e_aero
    print(f"\nenergy balance over {scenario.stop:g} s: E_aero {e_aero:.6e} J, "
          f"E_elec {span('generator.E_elec'):.6e} J, E_loss {span('generator.E_loss'):.6e} J, "
          f"dE_kin {kinetic:.4e} J, residual {residual:.3e}")
    assert abs(residual) < BALANCE_LIMIT, residual
    # While generating, E_elec = eta E_conv to round-off (measured 5e-14 relative): a
    # converter applying any other efficiency than its parameter's (0.95 against 0.96
    # is 1e-2) or losses not proportional to the converted power fail 1e-9.
    eta = start_values("Generator")["efficiency"]
    assert r["generator.P_elec"].min() > 0
    assert abs(span("generator.E_elec") / (eta * span("generator.E_conv")) - 1) < 1e-9


def test_the_turbulent_run_stays_in_operation(turbulent_run):
    """Turbulence about 12 m/s (seed 1 has a lull to 5.5 m/s near 60 s, where the
    torque law slows the rotor towards its region-2 speed): the rotor neither stalls
    (a tip-speed ratio near 2, 0.5 of rated speed at 5.5 m/s) nor overspeeds by more
    than 10 %, the pitch works, the power stays near rated."""
    _, (r, _) = turbulent_run
    assert 0.6 * 2.1428 < r["rotor.omega_r"].min() and r["rotor.omega_r"].max() < 1.1 * 2.1428
    assert r["controller.pitch_cmd"].max() > np.radians(2)
    assert 1.0e6 < r["generator.P_elec"].mean() < 1.55e6


def test_the_loop_holds_20_m_s_with_constant_torque_above_rated(fmus, tmp_path):
    """Turbulence about 20 m/s, seed 1, whose gust near 180 s drives the pitch to 60
    degrees and whose lull right after makes the rotor's torque negative: with the
    baseline's constant power above rated (the default) the generator's torque rises
    as the rotor slows (to its limit, 1.1 rated) and brakes it to a stop and
    backwards by 192 s. With constant torque above rated (ROSCO's default) the rotor
    speed stays within 10 % of rated over the first 200 s."""
    scenario = Scenario(v_mean=20.0, stop=200.0, overrides=CONSTANT_TORQUE)
    r, _ = run(tmp_path, scenario)
    omega = r["rotor.omega_r"]
    assert 0.9 * 2.1428 < omega.min() and omega.max() < 1.1 * 2.1428, (
        omega.min(), omega.max())


CONVERGENCE = {"rotor": ["omega_r"], "gear": ["T_c", "F_sp1"]}
STEPS = [2e-3, 1e-3, 5e-4, 2.5e-4]
GRID = 2e-3  # the common sampling grid of every comparison


def on_grid(r, h):
    k = int(round(GRID / h))
    return {key: v[k - 1::k] for key, v in r.items()}


def libcosim_study(tmp_path_factory, overrides=(), steps=STEPS):
    """10 s of the default turbulence at each communication step of ``steps``, sampled
    on the common 2 ms grid (so that the statistics do not depend on the sampling
    rate)."""
    runs = {}
    for h in steps:
        scenario = Scenario(stop=10.0, step=h, overrides=overrides)
        r, _ = run_libcosim(write_system(tmp_path_factory.mktemp("h"), scenario),
                            scenario.stop, h, CONVERGENCE)
        runs[h] = on_grid(r, h)
    return runs


@pytest.fixture(scope="module")
def step_study(fmus, tmp_path_factory):
    """The study of the default system (constant power above rated)."""
    return libcosim_study(tmp_path_factory)


# Each torque law above rated: the fixture of its libcosim study and its overrides.
TORQUE_LAWS = {"constant_power": ("step_study", ()),
               "constant_torque": ("step_study_constant_torque", CONSTANT_TORQUE)}


@pytest.fixture(scope="module")
def step_study_constant_torque(fmus, tmp_path_factory):
    """The study with constant torque above rated, at the steps the second master
    runs (not 0.25 ms, the reference of the default's statistics)."""
    return libcosim_study(tmp_path_factory, TORQUE_LAWS["constant_torque"][1], STEPS[:-1])


def rms(a, b):
    return float(np.sqrt(np.mean((a - b) ** 2)))


def test_mesh_force_statistics_converge_with_the_communication_step(step_study):
    """Mean, standard deviation, 99th percentile and maximum of F_sp1 at 2, 1 and
    0.5 ms approach those at 0.25 ms, and the trajectory itself converges (its RMS
    difference to 0.25 ms falls by at least 1.8x per halving: first order or better,
    as the one-step delay of the coupling predicts). The default 1 ms keeps every
    statistic within 0.2 % and the trajectory within 0.3 % of the rated static mesh
    force (275.9 kN)."""
    ref = step_study[STEPS[-1]]["gear.F_sp1"]
    stats = {"mean": np.mean, "std": np.std, "p99": lambda x: np.percentile(x, 99),
             "max": np.max}
    f_rated = 275.9e3
    previous = None
    for h in STEPS[:-1]:
        f = step_study[h]["gear.F_sp1"]
        errors = {name: abs(s(f) / s(ref) - 1) for name, s in stats.items()}
        trajectory = rms(f, ref)
        print(f"\nh = {h * 1e3:g} ms: F_sp1 statistics against 0.25 ms "
              + ", ".join(f"{k} {v:.2e}" for k, v in errors.items())
              + f"; trajectory RMS {trajectory:.1f} N ({trajectory / f_rated:.2e} of F_rated)")
        assert all(e < 5e-3 for e in errors.values()), (h, errors)
        if previous is not None:
            assert trajectory < previous / 1.8, (h, trajectory, previous)
        previous = trajectory
        if h == 1e-3:
            assert all(e < 2e-3 for e in errors.values()), errors
            assert trajectory < 3e-3 * f_rated
    for key in ("rotor.omega_r", "gear.T_c"):
        d = [rms(step_study[h][key], step_study[STEPS[-1]][key]) for h in STEPS[:-1]]
        assert d[0] > d[1] > d[2], (key, d)


@pytest.mark.parametrize("law", TORQUE_LAWS)
def test_a_second_master_agrees_within_the_coupling_difference(fmus, request, law):
    """The same system under a Gauss-Seidel loop over fmpy's FMU2Slave, with either
    torque law above rated: its difference to libcosim (Jacobi) shrinks at every
    halving of the communication step and by at least 1.8^2 from 2 to 0.5 ms (first
    order on average; a single halving can hold the part of the difference that
    follows an event of the controller, its region switch, which the two masters take
    a whole number of steps apart, as with constant torque at 5.53 s:
    docs/DECISIONS.md, "Constant power above rated, constant torque an option"), and
    at 1 ms the two agree within 0.5 % of the rated static mesh force and 1e-4 rad/s
    in rotor speed."""
    study, overrides = TORQUE_LAWS[law]
    libcosim = request.getfixturevalue(study)
    f_rated = 275.9e3
    ds = []  # the differences at each step, coarsest first
    for h in STEPS[:-1]:
        scenario = Scenario(stop=10.0, step=h, overrides=overrides)
        g, _ = run_gauss_seidel(scenario, CONVERGENCE)
        g = on_grid(g, h)
        d = {key: rms(g[key], libcosim[h][key]) for key in g if key != "time"}
        print(f"\nh = {h * 1e3:g} ms: Gauss-Seidel vs libcosim RMS "
              + ", ".join(f"{k} {v:.4g}" for k, v in d.items()))
        if ds:
            assert d["gear.F_sp1"] < ds[-1]["gear.F_sp1"], (h, d, ds[-1])
            assert d["rotor.omega_r"] < ds[-1]["rotor.omega_r"], (h, d, ds[-1])
        if h == 1e-3:
            assert d["gear.F_sp1"] < 5e-3 * f_rated and d["rotor.omega_r"] < 1e-4, d
        ds.append(d)
    for key in ("gear.F_sp1", "rotor.omega_r"):
        assert ds[-1][key] < ds[0][key] / 1.8**2, (key, ds[0], ds[-1])


def test_a_planet_position_error_shares_the_load_as_the_closed_form(fmus, tmp_path):
    """Any parameter of any FMU can be set in the system (here the gear's e_pos1 by an
    override, as ``--set gear.e_pos1=5e-5`` does): in steady 12 m/s wind, a planet
    pin 50 um ahead carries more by 2 k_eq (p1 - p_mean), p = e_pos cos(alpha), so
    K_gamma,sp = 1 + 2 k_eq (2/3) e cos(alpha) / F, F = T_c / (2 N r_bc)
    (docs/LOAD_SHARING.md); the mean over the last 10 s within 2 %."""
    from drivetrain.system import check_overrides
    e = 5e-5
    scenario = Scenario(wind="steady", v_mean=12.0, stop=20.0,
                        overrides=check_overrides([("gear", "e_pos1", str(e))]))
    r, _ = run(tmp_path, scenario)
    start = start_values("PlanetaryGear")
    k_sp, k_rp = start["k_sp"], start["ki"] * start["k_sp"]
    k_eq = k_sp * k_rp / (k_sp + k_rp)
    alpha, module = start["pressure_angle"], start["module"]
    r_bc = module * (21 + 39) / 2 * np.cos(alpha)
    last = r["time"] > 10.0
    force = r["gear.T_c"][last].mean() / (2 * 3 * r_bc)
    expected = 1 + 2 * k_eq * (2 / 3) * e * np.cos(alpha) / force
    measured = r["gear.K_gamma_sp"][last].mean()
    print(f"\nK_gamma,sp with e_pos1 = 50 um: {measured:.4f}, closed form {expected:.4f}")
    assert abs(measured / expected - 1) < 0.02, (measured, expected)
    with pytest.raises(ValueError, match="no parameter or input 'e_pos9'"):
        check_overrides([("gear", "e_pos9", "1")])
