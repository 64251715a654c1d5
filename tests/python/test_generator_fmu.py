"""The companion FMU ``Generator`` in a real FMI host (fmpy): a valid FMU; at a
constant generator speed a step in the torque command gives the converter's
first-order lag T_cmd + (T_0 - T_cmd) exp(-t/tau) at every output point (tau and the
efficiency from the model description's start values, independently of the FMU), the
electrical power is eta T_em omega_gen and the converted energy splits into the
electrical energy and the losses."""

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

H = 0.001
OMEGA = 150.0
T0, T_CMD = 1000.0, 8000.0


def start_values(path):
    """The start values of the parameters, by name, as floats."""
    description = read_model_description(path)
    return {v.name: float(v.start) for v in description.modelVariables
            if v.causality == "parameter"}


def test_the_generator_fmu_is_valid(generator_fmu_path):
    assert validate_fmu(generator_fmu_path) == []


def test_the_interface_is_speed_in_torque_out(generator_fmu_path):
    variables = {v.name: v for v in read_model_description(generator_fmu_path).modelVariables}
    assert {n for n, v in variables.items() if v.causality == "input"} == {"omega_gen", "T_cmd"}
    assert {n for n, v in variables.items() if v.causality == "output"} == {
        "T_em", "P_elec", "P_loss", "E_conv", "E_elec", "E_loss"}
    assert {n for n, v in variables.items() if v.causality == "parameter"} == {
        "tau_conv", "efficiency", "T_start"}


def test_a_torque_command_step_gives_the_exponential_lag(generator_fmu_path):
    p = start_values(generator_fmu_path)
    tau, eta = p["tau_conv"], p["efficiency"]
    r = simulate_fmu(generator_fmu_path, stop_time=0.2, step_size=H, output_interval=H,
                     start_values={"omega_gen": OMEGA, "T_start": T0, "T_cmd": T_CMD})
    t = r["time"]
    assert len(t) > 190
    # The default sub-steps (h / tau = 0.005) keep RK4's truncation far below 1e-9.
    lag = T_CMD + (T0 - T_CMD) * np.exp(-t / tau)
    assert np.allclose(r["T_em"], lag, rtol=1e-9, atol=0.0), np.abs(r["T_em"] - lag).max()
    assert r["T_em"][-1] > 0.99 * T_CMD
    # Generating throughout: P_elec = eta T_em omega, P_loss = (1 - eta) T_em omega.
    assert np.allclose(r["P_elec"], eta * r["T_em"] * OMEGA, rtol=1e-12, atol=0.0)
    assert np.allclose(r["P_loss"], (1 - eta) * r["T_em"] * OMEGA, rtol=1e-9, atol=0.0)
    # E_conv = integral of T_em omega (closed form), split into E_elec and E_loss.
    e_conv = OMEGA * (T_CMD * t + (T0 - T_CMD) * tau * (1 - np.exp(-t / tau)))
    assert np.allclose(r["E_conv"], e_conv, rtol=1e-9, atol=1e-9)
    assert np.allclose(r["E_elec"], eta * e_conv, rtol=1e-9, atol=1e-9)
    assert np.allclose(r["E_loss"], (1 - eta) * e_conv, rtol=1e-9, atol=1e-9)
