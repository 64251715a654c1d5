"""The companion FMU ``Controller`` in a real FMI host (fmpy): a valid FMU; at a
constant rated generator speed, started at rated, it commands the rated torque
P_rated / omega_rated (computed here from the model description's start values,
independently of the FMU) and holds the pitch; 10 % above rated the pitch rises, no
faster than pitch_rate_max."""

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

H = 0.01


def start_values(path):
    """The start values of the parameters, by name, as floats."""
    description = read_model_description(path)
    return {v.name: float(v.start) for v in description.modelVariables
            if v.causality == "parameter"}


def run(path, omega_gen, stop):
    return simulate_fmu(path, stop_time=stop, step_size=H, output_interval=H,
                        start_values={"omega_gen": omega_gen})


def test_the_controller_fmu_is_valid(controller_fmu_path):
    assert validate_fmu(controller_fmu_path) == []


def test_rated_speed_gives_rated_torque_and_no_pitch_motion(controller_fmu_path):
    p = start_values(controller_fmu_path)
    omega_rated, power = p["rated_speed"], p["rated_power"]
    # Started at rated: the filter's initial speed is rated, the pitch at its minimum.
    assert p["speed_start"] == omega_rated
    assert p["pitch_start"] == p["pitch_min"] == 0.0
    rated_torque = power / omega_rated
    r = run(controller_fmu_path, omega_rated, 20.0)
    assert len(r) > 1000
    assert np.allclose(r["omega_filt"], omega_rated, rtol=1e-12)
    assert np.allclose(r["T_cmd"], rated_torque, rtol=1e-9)
    pitch_rate = np.diff(r["pitch_cmd"]) / np.diff(r["time"])
    assert np.all(np.abs(pitch_rate) < 1e-9), np.abs(pitch_rate).max()
    assert np.all(np.abs(r["pitch_cmd"]) < 1e-9)


def test_overspeed_raises_the_pitch_within_its_rate_limit(controller_fmu_path):
    p = start_values(controller_fmu_path)
    omega_rated, rate_max = p["rated_speed"], p["pitch_rate_max"]
    r = run(controller_fmu_path, 1.1 * omega_rated, 30.0)
    pitch = r["pitch_cmd"]
    pitch_rate = np.diff(pitch) / np.diff(r["time"])
    # The pitch rises from its minimum, never faster than the limit (within the
    # round-off of the difference quotient).
    assert pitch[-1] > pitch[0] + 0.01
    assert np.all(pitch_rate >= -1e-12)
    assert np.all(pitch_rate <= rate_max * (1 + 1e-9)), pitch_rate.max()
    # Far from rated the demand exceeds what the rate allows: the limit is reached.
    assert pitch_rate.max() > 0.999 * rate_max
    # Region 3: above rated speed the torque is the constant-power law P/omega_filt.
    assert np.all(r["region"][-100:] == 3.0)
    assert np.allclose(r["T_cmd"][-100:], p["rated_power"] / r["omega_filt"][-100:],
                       rtol=1e-9)
