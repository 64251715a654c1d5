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


def chi2_quantile(p, dof):
    """Wilson-Hilferty approximation of the chi-square quantile (ample for dof >= 20)."""
    from statistics import NormalDist
    z = NormalDist().inv_cdf(p)
    return dof * (1 - 2 / (9 * dof) + z * np.sqrt(2 / (9 * dof))) ** 3


def test_turbulence_spectrum_is_the_kaimal_spectrum(wind_fmu_path):
    """The spectrum of the FMU's turbulence, from the first (unblended) 600 s segment
    of 12 seeds sampled on the synthesis grid, averaged over logarithmic frequency
    bins, lies inside the chi-square band around the IEC 61400-1 Kaimal spectrum
    S(f) = 4 sigma^2 (L/V) / (1 + 6 f L/V)^(5/3), L = 8.1 * 42 m, with sigma the NTM's,
    scaled by gamma = sigma^2 / sum_k S(f_k)/T (the variance that the band
    f_1 = 1/T ... 5 Hz holds, as docs/DRIVETRAIN.md states). Each harmonic's
    estimate T (a^2 + b^2)/2 is gamma S chi2_2 / 2, so a bin of n estimates,
    each divided by its own gamma S(f_k), is chi2_2n / 2n."""
    v_mean, i_ref, period, dt, seeds = 10.0, 0.14, 600.0, 0.1, range(1, 13)
    sigma = i_ref * (0.75 * v_mean + 5.6)
    length = 8.1 * 42.0
    n = int(round(period / dt))
    k = np.arange(1, n // 2)
    f = k / period
    kaimal = 4 * sigma**2 * (length / v_mean) / (1 + 6 * f * length / v_mean) ** (5 / 3)
    gamma = sigma**2 / np.sum(kaimal / period)
    ratio = np.zeros(len(k))
    for seed in seeds:
        r = simulate_fmu(wind_fmu_path, stop_time=period - dt, output_interval=dt,
                         step_size=dt, start_values={"seed": seed, "mode": 1,
                                                     "v_mean": v_mean, "I_ref": i_ref})
        u = r["v"] - v_mean
        assert len(u) == n
        spectrum = np.fft.rfft(u)[1:n // 2]
        estimate = period * 2 * np.abs(spectrum) ** 2 / n**2
        ratio += estimate / (gamma * kaimal)
    ratio /= len(seeds)
    edges = np.unique(np.round(np.geomspace(1, len(k), 25)).astype(int))
    bins = 0
    for lo, hi in zip(edges[:-1], edges[1:]):
        dof = 2 * (hi - lo) * len(seeds)
        mean = ratio[lo - 1:hi - 1].mean()
        # Two-sided 1e-4 per bin: about 24 bins, a false alarm below 0.3 %.
        low, high = chi2_quantile(5e-5, dof) / dof, chi2_quantile(1 - 5e-5, dof) / dof
        assert low < mean < high, (f[lo - 1], f[hi - 2], mean, low, high)
        bins += 1
    assert bins >= 20
    # An 8 % error in level would fail the wide bins: the band is that tight there.
    assert chi2_quantile(1 - 5e-5, 2 * 1000 * len(seeds)) / (2 * 1000 * len(seeds)) < 1.08
