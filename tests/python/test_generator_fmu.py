"""The companion FMU ``Generator`` in a real FMI host (fmpy): a valid FMU; after a
step of the torque command the electromagnetic torque is the first-order lag
T_cmd (1 − e^(−t/τ)) + T0 e^(−t/τ) at the output points and the electrical power
η T_em ω; with the shaft torque equal to a constant electromagnetic torque the speed
stays constant. Expectations from the model description's start values, independently
of the FMU."""

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

H = 0.001


def start_values(path):
    """The start values of the parameters, by name, as floats."""
    description = read_model_description(path)
    return {v.name: float(v.start) for v in description.modelVariables
            if v.causality == "parameter"}


def test_the_generator_fmu_is_valid(generator_fmu_path):
    assert validate_fmu(generator_fmu_path) == []


def test_a_command_step_gives_the_first_order_lag(generator_fmu_path):
    p = start_values(generator_fmu_path)
    tau, eta = p["tau_conv"], p["efficiency"]
    t0, command = 1000.0, 6000.0
    r = simulate_fmu(generator_fmu_path, stop_time=0.2, step_size=H, output_interval=H,
                     start_values={"T_start": t0, "T_cmd": command, "T_hss": t0})
    t = r["time"]
    assert len(t) > 150
    decay = np.exp(-t / tau)
    expected = command * (1.0 - decay) + t0 * decay
    assert np.allclose(r["T_em"], expected, rtol=0, atol=1e-9 * command)
    assert r["T_em"][-1] > command * (1 - 1e-3)
    # Generating (T_em omega > 0): P_elec = eta T_em omega, the rest is loss.
    assert np.all(r["T_em"] * r["omega_gen"] > 0)
    assert np.allclose(r["P_elec"], eta * r["T_em"] * r["omega_gen"], rtol=1e-12, atol=0)
    assert np.allclose(r["P_loss"], (1 - eta) * r["T_em"] * r["omega_gen"], rtol=1e-9,
                       atol=0)


def test_a_balanced_shaft_torque_holds_the_speed(generator_fmu_path):
    p = start_values(generator_fmu_path)
    omega0, eta, torque = p["omega_start"], p["efficiency"], 8376.58
    r = simulate_fmu(generator_fmu_path, stop_time=10.0, step_size=0.01,
                     output_interval=0.01,
                     start_values={"T_start": torque, "T_cmd": torque, "T_hss": torque})
    assert len(r) > 900
    assert np.all(r["omega_gen"] == omega0)
    assert np.all(r["T_em"] == torque)
    assert np.allclose(r["P_elec"], eta * torque * omega0, rtol=1e-15, atol=0)
    assert np.allclose(r["E_hss"], torque * omega0 * r["time"], rtol=1e-12, atol=1e-6)
