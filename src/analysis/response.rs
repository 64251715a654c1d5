//! Response measures of one mesh over a window of samples: dynamic factor, dynamic
//! transmission error, contact loss and impact regime.
//!
//! From samples `(x_k, F_k)` of the relative displacement `x` (the dynamic
//! transmission error, positive = drive-side flanks pressed together) and the mesh
//! force `F`, with the backlash `b` (half the gap: drive-side contact for `x > b`,
//! back-side contact for `x < −b`) and the static mesh force `F_static`:
//!
//! - dynamic factor `K_v = max_k F_k / F_static`;
//! - RMS of the fluctuating transmission error `√(mean (x − x̄)²)` and its
//!   peak-to-peak value `max x − min x`;
//! - contact-loss fraction: the fraction of samples in the gap, `|x| ≤ b` (no flank
//!   in contact), and the back-side fraction, `x < −b`;
//! - impact regime (Kahraman & Singh 1990): *no impact* if `x > b` throughout,
//!   *single-sided* if the gap is entered but the back flank never touched
//!   (`min x ≥ −b`), *double-sided* if `min x < −b`.
//!
//! The samples should cover the whole trajectory (many per mesh period), not only a
//! Poincaré section: contact is lost between the section instants.

/// Kahraman & Singh's classification of a mesh with backlash.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImpactRegime {
    /// Drive-side contact throughout.
    NoImpact,
    /// The teeth separate and re-impact on the drive side only.
    SingleSided,
    /// The back-side flanks come into contact too.
    DoubleSided,
}

impl ImpactRegime {
    /// Text label for CSV files.
    pub fn label(self) -> &'static str {
        match self {
            ImpactRegime::NoImpact => "no-impact",
            ImpactRegime::SingleSided => "single-sided",
            ImpactRegime::DoubleSided => "double-sided",
        }
    }

    /// 0, 1, 2 for plots.
    pub fn code(self) -> usize {
        self as usize
    }
}

/// Running statistics of one mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshStats {
    backlash: f64,
    n: usize,
    mean: f64,
    m2: f64,
    x_min: f64,
    x_max: f64,
    f_max: f64,
    gap: usize,
    back: usize,
}

/// The measures of one mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshMeasures {
    /// `max F / F_static` (NaN for a non-positive static force).
    pub dynamic_factor: f64,
    /// RMS of `x − x̄` \[m\].
    pub dte_rms: f64,
    /// `max x − min x` \[m\].
    pub dte_peak_to_peak: f64,
    /// Fraction of samples with `|x| ≤ b`.
    pub contact_loss: f64,
    /// Fraction of samples with `x < −b`.
    pub back_contact: f64,
    pub regime: ImpactRegime,
}

impl MeshStats {
    /// No samples yet, for a mesh of backlash `b`.
    pub fn new(backlash: f64) -> Self {
        MeshStats {
            backlash,
            n: 0,
            mean: 0.0,
            m2: 0.0,
            x_min: f64::INFINITY,
            x_max: f64::NEG_INFINITY,
            f_max: f64::NEG_INFINITY,
            gap: 0,
            back: 0,
        }
    }

    /// Adds a sample (Welford's update of mean and variance).
    pub fn push(&mut self, x: f64, force: f64) {
        self.n += 1;
        let delta = x - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (x - self.mean);
        self.x_min = self.x_min.min(x);
        self.x_max = self.x_max.max(x);
        self.f_max = self.f_max.max(force);
        if x.abs() <= self.backlash {
            self.gap += 1;
        } else if x < -self.backlash {
            self.back += 1;
        }
    }

    /// The measures against the static mesh force `f_static` (None without samples).
    pub fn measures(&self, f_static: f64) -> Option<MeshMeasures> {
        if self.n == 0 {
            return None;
        }
        let n = self.n as f64;
        let regime = if self.x_min > self.backlash {
            ImpactRegime::NoImpact
        } else if self.x_min >= -self.backlash {
            ImpactRegime::SingleSided
        } else {
            ImpactRegime::DoubleSided
        };
        Some(MeshMeasures {
            dynamic_factor: if f_static > 0.0 {
                self.f_max / f_static
            } else {
                f64::NAN
            },
            dte_rms: (self.m2 / n).sqrt(),
            dte_peak_to_peak: self.x_max - self.x_min,
            contact_loss: self.gap as f64 / n,
            back_contact: self.back as f64 / n,
            regime,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// `x = x0 + A sin θ` on a fine uniform grid of θ, `F = k max(x − b, 0)`.
    fn sine(x0: f64, amplitude: f64, b: f64) -> MeshStats {
        let mut s = MeshStats::new(b);
        let n = 100_000;
        for j in 0..n {
            let x = x0 + amplitude * (2.0 * PI * (j as f64 + 0.5) / n as f64).sin();
            s.push(x, 2.0 * (x - b).max(0.0));
        }
        s
    }

    #[test]
    fn sine_in_contact() {
        let m = sine(3.0, 1.0, 1.0).measures(2.0 * 2.0).unwrap();
        assert!(
            (m.dte_rms - 1.0 / 2f64.sqrt()).abs() < 1e-9,
            "{}",
            m.dte_rms
        );
        assert!((m.dte_peak_to_peak - 2.0).abs() < 1e-6);
        // F_max = 2 (4 − 1) = 6 against F_static = 2 (3 − 1) = 4.
        assert!((m.dynamic_factor - 1.5).abs() < 1e-6);
        assert_eq!(m.contact_loss, 0.0);
        assert_eq!(m.regime, ImpactRegime::NoImpact);
    }

    #[test]
    fn gap_fraction_matches_the_arcsine_law() {
        // x = 0.5 + 2 sin θ: in the gap |x| ≤ 1 while sin θ ∈ [−0.75, 0.25],
        // back contact while sin θ < −0.75.
        let m = sine(0.5, 2.0, 1.0).measures(1.0).unwrap();
        let frac_below = |s: f64| 0.5 + s.asin() / PI; // fraction with sin θ < s
        let gap = frac_below(0.25) - frac_below(-0.75);
        assert!(
            (m.contact_loss - gap).abs() < 1e-4,
            "{} vs {gap}",
            m.contact_loss
        );
        assert!((m.back_contact - frac_below(-0.75)).abs() < 1e-4);
        assert_eq!(m.regime, ImpactRegime::DoubleSided);
        let single = sine(1.5, 1.0, 1.0).measures(1.0).unwrap();
        assert_eq!(single.regime, ImpactRegime::SingleSided);
        assert!((single.contact_loss - frac_below(-0.5)).abs() < 1e-4);
    }

    #[test]
    fn no_samples_no_measures() {
        assert!(MeshStats::new(1.0).measures(1.0).is_none());
        let m = sine(3.0, 1.0, 1.0).measures(0.0).unwrap();
        assert!(m.dynamic_factor.is_nan());
    }
}
