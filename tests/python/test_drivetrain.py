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
                               operating_point, structure, write_system)


@pytest.fixture(scope="module")
def fmus(drivetrain_fmus):
    return drivetrain_fmus


def run(tmp_path, scenario, values=None):
    """``scenario`` under libcosim, with initial values changed by ``values``."""
    write_system(tmp_path, scenario)
    if values:
        text = structure(scenario)
        root = etree.fromstring(text.encode())
        ns = {"o": root.nsmap[None]}
        for (instance, name), x in values.items():
            node = root.find(f".//o:Simulator[@name='{instance}']//o:InitialValue"
                             f"[@variable='{name}']/o:Real", ns)
            node.set("value", repr(float(x)))
        (tmp_path / "OspSystemStructure.xml").write_bytes(etree.tostring(root))
    return run_libcosim(tmp_path, scenario.stop, scenario.step)


def test_the_osp_ports_name_variables_of_the_right_causality(fmus):
    """Each mechanical port: its torque an input and its angular velocity an output of
    its FMU (rotor and generator), the other way round for the gear's shaft ports."""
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
            expected = ("output", "input") if model == "PlanetaryGear" else ("input", "output")
            assert (causality[torque], causality[speed]) == expected, (model, port.get("name"))


STEADY = [6.0, 9.0, 12.0, 18.0]


@pytest.mark.parametrize("wind", STEADY)
def test_steady_wind_settles_at_the_static_operating_point(fmus, tmp_path, wind):
    """Started 3 % below the operating speed (every speed of the train, consistently)
    and 1 degree off the pitch, the loop settles within 1 % of the static design
    values of crates/turbine-steady: rotor speed, generator torque, electrical power,
    the main-shaft torque, and in region 3 the pitch angle the Cp surface predicts."""
    scenario = Scenario(wind="steady", v_mean=wind, stop=60.0)
    op = operating_point(wind)
    start = initial_values(scenario)
    slow = {(i, n): 0.97 * start[i][n] for i, n in [
        ("rotor", "omega_start"), ("gear", "omega_in"), ("gear", "omega_rotor"),
        ("gear", "omega_gen"), ("generator", "omega_start"), ("controller", "speed_start"),
        ("controller", "omega_gen")]}
    if op["region"] == "Three":
        slow[("controller", "pitch_start")] = op["pitch"] + np.radians(1.0)
        slow[("rotor", "pitch")] = op["pitch"] + np.radians(1.0)
    r, _ = run(tmp_path, scenario, slow)
    last = r["time"] > scenario.stop - 10.0
    mean = {k: v[last].mean() for k, v in r.items()}
    checks = [("rotor.omega_r", op["rotor_speed"]),
              ("generator.T_em", op["generator_torque"]),
              ("generator.P_elec", op["electrical_power"]),
              ("gear.T_c", op["aero_torque"])]
    if op["region"] == "Three":
        checks.append(("controller.pitch_cmd", op["pitch"]))
    for key, expected in checks:
        assert abs(mean[key] / expected - 1) < 0.01, (key, mean[key], expected)


@pytest.fixture(scope="module")
def turbulent_run(fmus, tmp_path_factory):
    """The default run: 600 s of Kaimal turbulence about 12 m/s at 1 ms."""
    scenario = Scenario()
    return scenario, run(tmp_path_factory.mktemp("turbulent"), scenario)


def test_energy_balance_of_a_turbulent_run(turbulent_run):
    """Aerodynamic energy in = electrical energy out + converter losses + change of the
    rotor's and generator's kinetic energy, within 0.5 % over 600 s. Each FMU
    integrates its own energies exactly over its step; what remains is the energy the
    gear stage stores or dissipates (kJ) and the coupling's error."""
    scenario, (r, _) = turbulent_run
    e_aero = r["rotor.E_aero"][-1]
    kinetic = (r["rotor.E_kin"][-1] - r["rotor.E_kin"][0]
               + r["generator.E_kin"][-1] - r["generator.E_kin"][0])
    out = r["generator.E_elec"][-1] + r["generator.E_loss"][-1] + kinetic
    assert e_aero > 5e8  # 600 s near rated
    residual = (e_aero - out) / e_aero
    print(f"\nenergy balance over {scenario.stop:g} s: E_aero {e_aero:.6e} J, "
          f"E_elec {r['generator.E_elec'][-1]:.6e} J, E_loss {r['generator.E_loss'][-1]:.6e} J, "
          f"dE_kin {kinetic:.4e} J, residual {residual:.3e}")
    assert abs(residual) < 5e-3


def test_the_turbulent_run_stays_in_operation(turbulent_run):
    """Turbulence about 12 m/s: the rotor neither stalls nor overspeeds, the pitch
    works, the power stays near rated."""
    _, (r, _) = turbulent_run
    assert 0.8 * 2.1428 < r["rotor.omega_r"].min() and r["rotor.omega_r"].max() < 1.2 * 2.1428
    assert r["controller.pitch_cmd"].max() > np.radians(2)
    assert 1.0e6 < r["generator.P_elec"].mean() < 1.55e6
