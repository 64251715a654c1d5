"""Wind signals for the study's runs, one per task, deterministic from its seed.

A signal is a function ``(study, v_mean, seed) -> (dt, v)``: samples every ``dt``
seconds over the run, whose mean over the run is the bin's speed ``v_mean``. The
FMU (load source ``wind_input``) takes the value linearly interpolated at each
communication point, held over the step. ``SIGNALS`` maps the study's
``wind.model`` to its function, so another model (e.g. a companion turbulence FMU)
plugs in by name.

``kaimal`` — IEC 61400-1 ed. 3 normal turbulence model at hub height:
longitudinal Kaimal spectrum

    S(f) = 4 σ² (L/V) / (1 + 6 f L/V)^(5/3),   L = 8.1 Λ1,  Λ1 = 42 m (hub ≥ 60 m),
    σ = I_ref (0.75 V + 5.6),  I_ref = 0.16 / 0.14 / 0.12 (class A / B / C),

synthesised by the inverse FFT with random phases: with T the run duration, Δf = 1/T,
``a_j = √(2 γ S(f_j) Δf)`` at ``f_j = j Δf`` up to the Nyquist frequency of ``dt``,
phases uniform from ``numpy.random.Generator(PCG64(SeedSequence(seed)))``, the run
being one period of the series. The zero-frequency and Nyquist terms are left out,
so the mean over the run is ``V`` up to rounding (and the clipping at 0 below).
The band ``Δf … 1/(2 dt)`` holds only part of the spectrum's variance (for 600 s at
0.05 s: 0.77 σ² at 4 m/s, 0.89 σ² at 10 m/s, 0.94 σ² at 24 m/s, the low frequencies
below ``Δf`` missing), so the amplitudes are scaled by
``γ = σ² / Σ_j S(f_j) Δf``: every run's standard deviation is the normal turbulence
model's ``σ`` (as TurbSim's IEC scaling, and as the companion ``Wind`` FMU does).
Speeds below 0 are set to 0 (the turbine curve is at standstill below cut-in).

``constant`` — ``v = V`` throughout (steady wind; isolates the gear dynamics).

A single point at hub height is conservative for the rotor torque (it leaves out
the averaging over the rotor disc); the turbine curve maps the wind to torque and
speed quasi-statically, so above rated speed the carrier torque is the rated
torque and the loads come from the mesh dynamics alone.
"""

import numpy as np

from study.config import TURBULENCE_CLASSES

LAMBDA_1 = 42.0  # m, IEC 61400-1 ed. 3, hub height >= 60 m


def kaimal_spectrum(f, v_mean, sigma):
    """One-sided Kaimal spectrum [m²/s² per Hz]."""
    length = 8.1 * LAMBDA_1
    return 4.0 * sigma**2 * (length / v_mean) / (1.0 + 6.0 * f * length / v_mean) ** (5.0 / 3.0)


def turbulence_sigma(study, v_mean):
    """Standard deviation of the normal turbulence model [m/s]."""
    return TURBULENCE_CLASSES[study.turbulence_class] * (0.75 * v_mean + 5.6)


def kaimal(study, v_mean, seed):
    dt = study.wind_dt
    m = max(int(round(study.duration / dt)), 2)  # samples of one period, the run
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
    f = np.arange(m // 2 + 1) / (m * dt)
    sigma = turbulence_sigma(study, v_mean)
    variance = np.zeros_like(f)  # of each component, S(f_j) Δf
    variance[1:] = kaimal_spectrum(f[1:], v_mean, sigma) / (m * dt)
    if m % 2 == 0:
        variance[-1] = 0.0  # no Nyquist term: every component is a full cosine
    amplitude = np.sqrt(2.0 * variance * (sigma**2 / np.sum(variance)))
    phase = rng.uniform(0.0, 2.0 * np.pi, size=f.size)
    u = np.fft.irfft(0.5 * m * amplitude * np.exp(1j * phase), n=m)
    # One period and its closing sample (the run's end equals its start).
    return dt, np.maximum(v_mean + np.append(u, u[0]), 0.0)


def constant(study, v_mean, seed):
    return study.duration, np.full(2, v_mean)


SIGNALS = {"kaimal": kaimal, "constant": constant}


def signal(study, v_mean, seed):
    """The wind of one run: sample spacing and samples."""
    return SIGNALS[study.wind_model](study, v_mean, seed)


def at(dt, samples, t):
    """Linear interpolation of the samples at times ``t``."""
    return np.interp(t, dt * np.arange(samples.size), samples)
