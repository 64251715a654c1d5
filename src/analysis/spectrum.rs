//! One-sided amplitude spectrum of a real, uniformly sampled series.
//!
//! For samples `x_n`, `n = 0..N−1`, at rate `f_s`:
//!
//! 1. the mean is removed;
//! 2. the periodic Hann window `w_n = ½ (1 − cos(2πn/N))` is applied;
//! 3. `X_k = Σ_n w_n x_n e^{−2πi kn/N}` is computed with rustfft;
//! 4. the one-sided amplitude is `A_k = 2 |X_k| / Σ_n w_n` for `0 < k < N/2`
//!    (factor 1 for `k = 0` and, for even `N`, the Nyquist bin), at `f_k = k f_s / N`.
//!
//! Dividing by the coherent gain `Σ w_n = N/2` makes a sinusoid `A cos(2π f t + φ)`
//! with `f` on a bin show a peak of height `A`. Between bins the Hann window loses up
//! to 15 % (−1.42 dB, at half a bin); [`Spectrum::peaks`] corrects this exactly for
//! an isolated tone: with `r = A_{k±1}/A_k` the larger neighbour ratio, the offset from
//! bin `k` is `δ = (2r − 1)/(1 + r)` (towards that neighbour) and the true amplitude is
//! `A_k (1 − δ²) / sinc(δ)`, `sinc(δ) = sin(πδ)/(πδ)`.
//!
//! Frequencies can be expressed as orders of a reference (e.g. the mesh frequency)
//! with [`Spectrum::orders`].

use rustfft::{num_complex::Complex, FftPlanner};

/// A one-sided amplitude spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies `k f_s / N`, `k = 0..=N/2` (units of `sample_rate`).
    pub frequencies: Vec<f64>,
    /// Amplitudes (units of the signal).
    pub amplitudes: Vec<f64>,
    /// Bin spacing `f_s / N`.
    pub resolution: f64,
}

/// A spectral peak, refined by Hann interpolation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Index of the local-maximum bin.
    pub bin: usize,
    /// Interpolated frequency.
    pub frequency: f64,
    /// Interpolated (scalloping-corrected) amplitude.
    pub amplitude: f64,
}

/// The amplitude spectrum of `signal` sampled at `sample_rate` (see the module
/// documentation). An empty or single-sample signal gives an empty spectrum.
pub fn amplitude_spectrum(signal: &[f64], sample_rate: f64) -> Spectrum {
    let n = signal.len();
    if n < 2 {
        return Spectrum {
            frequencies: Vec::new(),
            amplitudes: Vec::new(),
            resolution: 0.0,
        };
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let window = |i: usize| 0.5 * (1.0 - (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos());
    let mut buffer: Vec<Complex<f64>> = signal
        .iter()
        .enumerate()
        .map(|(i, &x)| Complex::new((x - mean) * window(i), 0.0))
        .collect();
    let gain: f64 = (0..n).map(window).sum();
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    let half = n / 2;
    let resolution = sample_rate / n as f64;
    let amplitudes = (0..=half)
        .map(|k| {
            let one_sided = if k == 0 || (n.is_multiple_of(2) && k == half) {
                1.0
            } else {
                2.0
            };
            one_sided * buffer[k].norm() / gain
        })
        .collect();
    Spectrum {
        frequencies: (0..=half).map(|k| k as f64 * resolution).collect(),
        amplitudes,
        resolution,
    }
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

impl Spectrum {
    /// Frequencies as multiples (orders) of `reference`.
    pub fn orders(&self, reference: f64) -> Vec<f64> {
        to_orders(&self.frequencies, reference)
    }

    /// The `count` largest local maxima (bins strictly above the left neighbour and
    /// not below the right one, DC excluded), largest first, each refined by Hann
    /// interpolation. Peaks whose bin amplitude is below `min_amplitude` are skipped.
    pub fn peaks(&self, count: usize, min_amplitude: f64) -> Vec<Peak> {
        let a = &self.amplitudes;
        if a.len() < 3 {
            return Vec::new();
        }
        let mut found: Vec<Peak> = (1..a.len())
            .filter(|&k| {
                a[k] > a[k - 1] && (k + 1 == a.len() || a[k] >= a[k + 1]) && a[k] >= min_amplitude
            })
            .map(|k| self.refine(k))
            .collect();
        found.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
        found.truncate(count);
        found
    }

    fn refine(&self, k: usize) -> Peak {
        let a = &self.amplitudes;
        let left = if k > 0 { a[k - 1] } else { 0.0 };
        let right = a.get(k + 1).copied().unwrap_or(0.0);
        let (neighbour, sign) = if right >= left {
            (right, 1.0)
        } else {
            (left, -1.0)
        };
        let delta = if a[k] > 0.0 {
            let r = (neighbour / a[k]).min(1.0);
            ((2.0 * r - 1.0) / (1.0 + r)).clamp(0.0, 0.5)
        } else {
            0.0
        };
        Peak {
            bin: k,
            frequency: (k as f64 + sign * delta) * self.resolution,
            amplitude: a[k] * (1.0 - delta * delta) / sinc(delta),
        }
    }
}

/// `frequencies / reference`, element-wise.
pub fn to_orders(frequencies: &[f64], reference: f64) -> Vec<f64> {
    frequencies.iter().map(|f| f / reference).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hann_interpolation_formulas() {
        // Neighbour ratio for an offset δ is (1 + δ)/(2 − δ); the formula inverts it.
        for delta in [0.0, 0.1, 0.3, 0.5] {
            let r: f64 = (1.0 + delta) / (2.0 - delta);
            assert!(((2.0 * r - 1.0) / (1.0 + r) - delta).abs() < 1e-12);
        }
        // Scalloping at half a bin is −1.42 dB.
        let loss = sinc(0.5) / (1.0 - 0.25);
        assert!((20.0 * loss.log10() + 1.4236).abs() < 1e-3);
        assert_eq!(to_orders(&[10.0, 25.0], 5.0), vec![2.0, 5.0]);
    }
}
