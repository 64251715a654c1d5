"""The companion FMU ``Rotor`` in a real FMI host (fmpy): a valid FMU; at a constant
wind of 8 m/s, pitch 0, with the shaft torque equal to the aerodynamic torque at the
start speed (computed here from Slootweg's Cp formula and the model description's
start values, independently of the FMU), the speed stays constant; with the
aerodynamic torque off and a constant shaft torque the speed falls linearly at
T_shaft / J_rotor; pitched at 5°, 12° and 20°, Cp and the torque are Slootweg's
formula's."""

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

H = 0.01


def start_values(path):
    """The start values of the parameters, by name, as floats."""
    description = read_model_description(path)
    return {v.name: float(v.start) for v in description.modelVariables
            if v.causality == "parameter"}


def cp_slootweg(lam, beta_deg):
    """Slootweg et al. (2003), eq. (3), beta in degrees (docs/DRIVETRAIN.md)."""
    inv_li = 1.0 / (lam - 0.02 * beta_deg) + 0.003 / (1.0 + beta_deg ** 3)
    return (0.73 * (151.0 * inv_li - 0.58 * beta_deg - 0.002 * beta_deg ** 2.14 - 13.2)
            * math.exp(-18.4 * inv_li))


def test_the_rotor_fmu_is_valid(rotor_fmu_path):
    assert validate_fmu(rotor_fmu_path) == []


def test_the_aerodynamic_torque_balanced_by_the_shaft_holds_the_speed(rotor_fmu_path):
    p = start_values(rotor_fmu_path)
    assert p["aero_on"] == 1
    v, omega0, radius, rho = 8.0, p["omega_start"], p["R"], p["rho"]
    lam = omega0 * radius / v
    assert lam > 2.5  # on the formula, far above the start-up hold of Cq
    cp = cp_slootweg(lam, 0.0)
    torque = 0.5 * rho * math.pi * radius ** 2 * v ** 3 * cp / omega0
    r = simulate_fmu(rotor_fmu_path, stop_time=30.0, step_size=H, output_interval=H,
                     start_values={"v_wind": v, "pitch": 0.0, "T_shaft": torque})
    assert len(r) > 2000
    assert np.allclose(r["T_aero"], torque, rtol=1e-12, atol=0)
    assert np.allclose(r["Cp"], cp, rtol=1e-12, atol=0)
    assert np.allclose(r["tsr"], lam, rtol=1e-12, atol=0)
    assert np.allclose(r["omega_r"], omega0, rtol=1e-12, atol=0)
    # Equal energies: what the wind gives goes into the shaft.
    assert np.allclose(r["E_aero"], torque * omega0 * r["time"], rtol=1e-9, atol=1e-6)
    assert np.allclose(r["E_shaft"], r["E_aero"], rtol=1e-9, atol=1e-6)


def test_without_aerodynamics_a_constant_shaft_torque_brakes_linearly(rotor_fmu_path):
    p = start_values(rotor_fmu_path)
    omega0, inertia, torque = p["omega_start"], p["J_rotor"], 2.0e5
    r = simulate_fmu(rotor_fmu_path, stop_time=20.0, step_size=H, output_interval=H,
                     start_values={"aero_on": 0, "T_shaft": torque})
    expected = omega0 - torque / inertia * r["time"]
    assert expected[-1] < 0.5 * omega0  # a clear fall
    assert np.allclose(r["omega_r"], expected, rtol=0, atol=1e-12)
    assert np.all(r["T_aero"] == 0.0)
    assert np.allclose(r["E_kin"], 0.5 * inertia * expected ** 2, rtol=1e-10)


@pytest.mark.parametrize("beta_deg, v", [(5.0, 12.0), (12.0, 16.0), (20.0, 24.0)])
def test_the_pitched_surface_is_slootwegs(rotor_fmu_path, beta_deg, v):
    # Pitched, away from the optimum tip-speed ratio: the pitch terms of the formula
    # (0.58 β, 0.002 β^2.14, −0.02 β, −0.003/(1 + β³)) all act, so each coefficient is
    # checked against the formula typed here from the paper.
    p = start_values(rotor_fmu_path)
    omega0, radius, rho = p["omega_start"], p["R"], p["rho"]
    lam = omega0 * radius / v
    cp = cp_slootweg(lam, beta_deg)
    assert cp > 0.0 and abs(cp / cp_slootweg(lam, 0.0) - 1.0) > 0.2  # the pitch matters
    r = simulate_fmu(rotor_fmu_path, stop_time=H, step_size=H, output_interval=H,
                     start_values={"v_wind": v, "pitch": math.radians(beta_deg),
                                   "T_shaft": 0.0})
    assert r["Cp"][0] == pytest.approx(cp, rel=1e-12, abs=0)
    assert r["tsr"][0] == pytest.approx(lam, rel=1e-12, abs=0)
    torque = 0.5 * rho * math.pi * radius ** 2 * v ** 3 * cp / omega0
    assert r["T_aero"][0] == pytest.approx(torque, rel=1e-12, abs=0)
