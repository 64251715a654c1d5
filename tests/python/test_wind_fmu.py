"""The companion FMU ``Wind`` in a real FMI host (fmpy): a valid FMU, a wind that
is a pure function of seed and time (bit-identical for different communication
steps), and turbulence with the IEC 61400-1 normal turbulence model's standard
deviation, sigma = I_ref (0.75 V + 5.6), computed here independently of the FMU."""

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu


def test_the_wind_fmu_is_valid(wind_fmu_path):
    assert validate_fmu(wind_fmu_path) == []


def test_the_wind_does_not_depend_on_the_communication_step(wind_fmu_path):
    runs = [
        simulate_fmu(
            wind_fmu_path,
            stop_time=1200,
            output_interval=0.1,
            step_size=h,
            start_values={"seed": 7},
        )
        for h in (0.01, 0.05)
    ]
    assert np.array_equal(runs[0]["time"], runs[1]["time"])
    assert np.array_equal(runs[0]["v"], runs[1]["v"])
    # Two segments (10-minute means) with different means.
    segment = runs[0]["segment"]
    assert set(np.unique(segment)) == {0.0, 1.0, 2.0}
    means = [runs[0]["v_segment_mean"][segment == j][0] for j in (0, 1)]
    assert means[0] != means[1]


def test_turbulence_has_the_normal_turbulence_model_sigma(wind_fmu_path):
    v_mean, i_ref = 12.0, 0.14  # class B
    sigma = i_ref * (0.75 * v_mean + 5.6)
    r = simulate_fmu(
        wind_fmu_path,
        stop_time=6000,
        output_interval=0.1,
        step_size=0.1,
        start_values={"seed": 3, "mode": 1, "v_mean": v_mean, "I_ref": i_ref},
    )
    assert np.allclose(r["sigma"], sigma, rtol=1e-12)
    # Ten 600 s segments, about 400 independent samples at the Kaimal integral time
    # scale: the sample deviation within about 4 % (1 sigma) of the target; 12 % is
    # three of that.
    assert abs(r["v"].std() / sigma - 1) < 0.12, r["v"].std()
    assert abs(r["v"].mean() - v_mean) < 0.05
