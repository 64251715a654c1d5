//! The step-size controller of Dormand–Prince ([`super::DormandPrince`]).
//!
//! Hairer's PI controller (Gustafsson), with `α = 1/5 − 0.75 β`, `β = 0.04`,
//! safety `s = 0.9` and `E_prev` the error of the last accepted unshortened step
//! (floored at `1e-4`, initially `1e-4`):
//!
//! ```text
//! accepted:  h_next = h · clamp(s · E^(−α) · E_prev^β, 0.2, g)
//!            g = 10, or g = 1 if the previous trial was rejected
//! rejected:  h_next = h · max(s · E^(−α), 0.2)
//! ```
//!
//! The powers are not the library's `pow`. After an accepted step, whose factor
//! the next step waits for ([`accepted_factor`]), they come from tables
//! (`PowerTable`): `E^(−α) = (E²)^(−α/2)` by the exponent and the leading 8
//! mantissa bits of `E²` (within 1.7e-4 relative), and `s · E_prev^β`, known before
//! the step, likewise from `E_prev` (within 7.8e-5). A step size needs no better:
//! the controller's safety factor is 0.9. After a rejection ([`rejected_factor`])
//! `2^(−α log₂ E)` is evaluated by short series in plain arithmetic (within about
//! 1e-9 relative, `controller_log2` and `controller_exp2`, which also build the
//! tables at compile time). Below [`SURE_GROWTH`] the accepted factor is at least
//! 1.02 whatever `E_prev`, which lets the integrator skip it where it cannot
//! matter.

/// Safety factor `s` of the controller.
pub(crate) const SAFETY: f64 = 0.9;
/// Smallest factor by which one step can shrink the next.
pub const FAC_MIN: f64 = 0.2;
/// Largest factor by which one step can grow the next.
pub const FAC_MAX: f64 = 10.0;
/// Exponent `β` of the previous error in the PI controller.
const BETA: f64 = 0.04;
/// Exponent `α` of the current error in the PI controller.
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// Floor of the controller memory `E_prev` (also its initial value).
pub const ERR_FLOOR: f64 = 1e-4;

/// The factor `s · E^(−α) · E_prev^β` on the step after an accepted one of error
/// `E = sqrt(err_squared)`, both powers from a `PowerTable` (`E_prev ∈ [1e-4, 1]`
/// is known before the step, so its power is off the path to the next one).
/// `E^(−α) = (E²)^(−α/2)`: below `2⁻⁶⁴`, where it is taken as at `2⁻⁶⁴`, the factor
/// `2^(32 α) s E_prev^β ≥ 27` is clamped to `FAC_MAX = 10` (or keeps a shortened
/// step's proposal) all the same.
#[inline(always)]
pub fn accepted_factor(err_squared: f64, err_prev: f64) -> f64 {
    ERROR_POWER.at(err_squared) * (SAFETY * MEMORY_POWER.at(err_prev))
}

/// The next proposal (at most `h_max`) and the controller memory after an
/// accepted step of length `h` with error `E = sqrt(err_squared)`, the proposal for
/// it having been `proposal` (`h < proposal`: a step shortened by the landing rule)
/// and the memory `err_prev`:
///
/// ```text
/// shortened:  proposal if q ≥ 1, else q·h;                 E_prev unchanged
/// otherwise:  h·clamp(q, 0.2, g) (g = 1 after a rejection);  E_prev = max(E, 1e-4)
/// q = s · E^(−α) · E_prev^β
/// ```
///
/// Below [`SURE_GROWTH`] `q` is at least 1, so a step at `h_max` (the step pinned at
/// the cap, as at loose tolerances; at the default tolerance the accuracy sets most
/// steps, `docs/DECISIONS.md`, "What limits Dormand–Prince's step at the defaults")
/// is followed by `h_max` and a shortened step by its proposal without `q`: the
/// next step then waits for a predicted branch, not for the controller.
#[inline(always)]
pub fn after_accepted(
    h: f64,
    proposal: f64,
    h_max: f64,
    err_squared: f64,
    err_prev: f64,
    after_rejection: bool,
) -> (f64, f64) {
    let grows = err_squared <= SURE_GROWTH;
    if h < proposal {
        // Keep the proposal unless even the shortened step was too large.
        let factor = if grows {
            1.0
        } else {
            accepted_factor(err_squared, err_prev)
        };
        let h_next = if factor >= 1.0 { proposal } else { h * factor };
        (h_next.min(h_max), err_prev)
    } else {
        let h_next = if grows && h >= h_max {
            h_max
        } else {
            let factor = accepted_factor(err_squared, err_prev);
            let growth = if after_rejection { 1.0 } else { FAC_MAX };
            h * factor.clamp(FAC_MIN, growth)
        };
        (h_next.min(h_max), err_squared.sqrt().max(ERR_FLOOR))
    }
}

/// The factor `max(s · E^(−α), 0.2)` on the step after a rejected one of error
/// `E = sqrt(err_squared) > 1`, by the short series (`2^(−α log₂ E)`, within about
/// `1e-9` relative): a rejection is rare, and its factor is not on the path of an
/// accepted step.
#[inline(always)]
pub fn rejected_factor(err_squared: f64) -> f64 {
    let log2_err = 0.5 * controller_log2(err_squared);
    (SAFETY * controller_exp2(-ALPHA * log2_err)).max(FAC_MIN)
}

/// `x^(−α/2)`, which is `E^(−α)` for `x = E²`.
static ERROR_POWER: PowerTable = PowerTable::new(-0.5 * ALPHA);
/// `x^β`.
static MEMORY_POWER: PowerTable = PowerTable::new(BETA);

/// `x^p` for `x ∈ [2⁻⁶⁴, 1]` (clamped into it) from two tables indexed by the bits
/// of `x = m 2^e`: `2^(p e)` for `e = −64..0` and `m^p` at the centre of each of
/// 256 equal bins of `m ∈ [1, 2)`; within `(1 + 1/512)^|p| − 1` relative (`1.7e-4`
/// for `p = −α/2`), which a step size does not need to be better than (its safety
/// factor is 0.9). Two loads and a product, where the series' logarithm and
/// exponential take some 90 cycles: the next step waits for the controller.
/// (The tables are built by those series at compile time.)
struct PowerTable {
    octaves: [f64; OCTAVES + 1],
    bins: [f64; BINS],
}

/// Octaves below 1 that a [`PowerTable`] covers.
const OCTAVES: usize = 64;
/// Bits of the mantissa that choose a bin.
const BIN_BITS: u32 = 8;
const BINS: usize = 1 << BIN_BITS;
/// `2⁻⁶⁴`.
const SMALLEST_TABULATED: f64 = 5.421_010_862_427_522e-20;

impl PowerTable {
    const fn new(p: f64) -> Self {
        let mut octaves = [0.0; OCTAVES + 1];
        let mut i = 0;
        while i <= OCTAVES {
            octaves[i] = controller_exp2(p * (i as f64 - OCTAVES as f64));
            i += 1;
        }
        let mut bins = [0.0; BINS];
        let mut j = 0;
        while j < BINS {
            let centre = 1.0 + (j as f64 + 0.5) / BINS as f64;
            bins[j] = controller_exp2(p * controller_log2(centre));
            j += 1;
        }
        PowerTable { octaves, bins }
    }

    #[inline(always)]
    fn at(&self, x: f64) -> f64 {
        let bits = x.clamp(SMALLEST_TABULATED, 1.0).to_bits();
        let octave = (bits >> 52) as usize + OCTAVES - 1023;
        let bin = ((bits >> (52 - BIN_BITS)) as usize) & (BINS - 1);
        self.octaves[octave] * self.bins[bin]
    }
}

/// `log₂ x` for the step-size controller, `x` positive (clamped into
/// `[2⁻¹⁰⁰⁰, 2¹⁰⁰⁰]`, so that zero and overflowing errors stay finite), in plain
/// arithmetic within about `1e-9` absolute: the controller's factors need no more,
/// and the library `pow` was a twelfth of the time of a step. With `x = m 2^e`,
/// `m ∈ [√½, √2)` and `t = (m − 1)/(m + 1)`,
///
/// ```text
/// log₂ x = e + (2/ln 2)(t + t³/3 + … + t⁹/9)          |t| ≤ 0.172
/// ```
///
/// (short series by Estrin's scheme: the next step waits for the controller).
#[inline(always)]
const fn controller_log2(x: f64) -> f64 {
    let x = x.clamp(POW_MIN, POW_MAX);
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let t4 = t2 * t2;
    let series =
        (1.0 + t2 * (1.0 / 3.0)) + t4 * ((1.0 / 5.0 + t2 * (1.0 / 7.0)) + t4 * (1.0 / 9.0));
    e as f64 + 2.0 * std::f64::consts::LOG2_E * t * series
}

/// `2^y` for the step-size controller, `|y| ≤ 1000`, within about `1e-9`
/// relative: `2^y = 2^n · exp(f ln 2)` with `n = round(y)`, `|f| ≤ ½` and the
/// exponential's Taylor series to `f⁸` (by Estrin's scheme).
#[inline(always)]
const fn controller_exp2(y: f64) -> f64 {
    let y = y.clamp(-1000.0, 1000.0);
    // Round to the nearest integer in plain arithmetic (|y| < 2⁵¹).
    let n = (y + ROUNDING_SHIFT) - ROUNDING_SHIFT;
    let f = (y - n) * std::f64::consts::LN_2;
    let c = &INVERSE_FACTORIALS;
    let (f2, f4) = (f * f, (f * f) * (f * f));
    let exp = ((c[0] + f * c[1]) + f2 * (c[2] + f * c[3]))
        + f4 * (((c[4] + f * c[5]) + f2 * (c[6] + f * c[7])) + f4 * c[8]);
    exp * f64::from_bits(((n as i64 + 1023) as u64) << 52)
}

/// `1.5·2⁵²`: `(y + s) − s` rounds `y` to an integer.
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;

/// `1/k!`, k = 0..8.
const INVERSE_FACTORIALS: [f64; 9] = {
    let mut c = [1.0; 9];
    let mut k = 1;
    while k < 9 {
        c[k] = c[k - 1] / k as f64;
        k += 1;
    }
    c
};

/// `E²` up to which the controller's factor `s · E^(−α) · E_prev^β` is surely at
/// least 1: with `E_prev ≥ 1e-4` (its floor), `E_prev^β ≥ 0.6918`, and
/// `E ≤ √0.003 = 0.0548` gives `E^(−α) ≥ 1.638`, so the factor is at least
/// `0.9 · 0.6918 · 1.638 = 1.0199` (2 % above 1, against the series' 1e-9).
pub const SURE_GROWTH: f64 = 0.003;

/// The range `controller_log2` clamps its argument into.
const POW_MIN: f64 = 9.332_636_185_032_189e-302; // 2⁻¹⁰⁰⁰
const POW_MAX: f64 = 1.071_508_607_186_267_3e301; // 2¹⁰⁰⁰

#[cfg(test)]
mod tests {
    use super::{
        accepted_factor, after_accepted, controller_exp2, controller_log2, PowerTable, ALPHA, BETA,
        ERR_FLOOR, FAC_MAX, FAC_MIN, SAFETY, SURE_GROWTH,
    };

    #[test]
    fn the_proposal_after_an_accepted_step_follows_the_rule() {
        let (h, h_max) = (1e-4, 2e-4);
        // A whole step: h·clamp(q, 0.2, 10), E_prev = max(E, 1e-4).
        for (e2, err_prev) in [(0.5, 0.3), (0.04, 1e-4), (1e-12, 0.5), (1.0, 1.0)] {
            let q = accepted_factor(e2, err_prev);
            let (next, memory) = after_accepted(h, h, f64::INFINITY, e2, err_prev, false);
            assert_eq!(next, h * q.clamp(FAC_MIN, FAC_MAX));
            assert_eq!(memory, f64::sqrt(e2).max(ERR_FLOOR));
            // After a rejection it does not grow.
            let (next, _) = after_accepted(h, h, f64::INFINITY, e2, err_prev, true);
            assert_eq!(next, h * q.clamp(FAC_MIN, 1.0));
        }
        // At the cap with an error surely small enough: the cap, no factor.
        assert_eq!(
            after_accepted(h_max, h_max, h_max, 1e-3, 0.5, false).0,
            h_max
        );
        // A shortened step keeps the proposal (and the memory) unless even it was
        // too long.
        assert_eq!(
            after_accepted(0.5 * h, h, h_max, 1e-3, 0.5, false),
            (h, 0.5)
        );
        assert_eq!(after_accepted(0.5 * h, h, h_max, 0.2, 0.5, false), (h, 0.5));
        let q = accepted_factor(0.9, 0.5);
        assert!(q < 1.0);
        assert_eq!(
            after_accepted(0.5 * h, h, h_max, 0.9, 0.5, false),
            (0.5 * h * q, 0.5)
        );
    }

    #[test]
    fn power_tables_agree_with_the_library_power_within_their_bins() {
        for p in [-0.5 * ALPHA, BETA, -0.5] {
            let table = PowerTable::new(p);
            let bound = (1.0f64 + 1.0 / 512.0).powf(p.abs()) - 1.0 + 1e-9;
            let mut worst = 0.0f64;
            // Every octave, both edges and the middle of every bin, and 1 itself.
            for e in -64..0 {
                for j in 0..256 {
                    for offset in [0.0, 0.5, 1.0 - 1e-12] {
                        let x = (1.0 + (j as f64 + offset) / 256.0) * 2f64.powi(e);
                        worst = worst.max((table.at(x) / x.powf(p) - 1.0).abs());
                    }
                }
            }
            worst = worst.max((table.at(1.0) - 1.0).abs());
            assert!(worst <= bound, "p = {p}: worst {worst:e} > {bound:e}");
            assert!(
                worst > 0.5 * bound,
                "p = {p}: the bound {bound:e} is not tight"
            );
            // Outside [2⁻⁶⁴, 1] the ends are taken.
            assert_eq!(table.at(0.0), table.at(2f64.powi(-64)));
            assert_eq!(table.at(1e-300), table.at(2f64.powi(-64)));
            assert_eq!(table.at(3.0), table.at(1.0));
        }
    }

    #[test]
    fn errors_below_the_table_give_the_largest_growth() {
        // Where E² < 2⁻⁶⁴ is taken as 2⁻⁶⁴ the factor is clamped to FAC_MAX anyway,
        // whatever the previous error.
        for k in -40..=0 {
            let err_prev = 10f64.powf(k as f64 / 10.0).max(ERR_FLOOR);
            let factor = accepted_factor(0.0, err_prev);
            assert!(factor >= FAC_MAX, "{factor} at E_prev = {err_prev:e}");
        }
        // And the factor itself is s · E^(−α) · E_prev^β.
        for (err_squared, err_prev) in [(0.5, 0.3), (1e-3, 1e-4), (1.0, 1.0), (0.03, 0.2)] {
            let exact = SAFETY * f64::powf(err_squared, -0.5 * ALPHA) * f64::powf(err_prev, BETA);
            let factor = accepted_factor(err_squared, err_prev);
            assert!(
                (factor / exact - 1.0).abs() < 2.5e-4,
                "{factor} against {exact}"
            );
        }
    }

    #[test]
    fn controller_powers_agree_with_the_library_power() {
        let mut worst = 0.0f64;
        for p in [-0.17, 0.04, -0.2, 0.5] {
            for k in -3000..=3000 {
                let x = 10f64.powf(k as f64 / 100.0) * (1.0 + 1e-3 * (k % 7) as f64);
                let power = controller_exp2(p * controller_log2(x));
                worst = worst.max((power / x.powf(p) - 1.0).abs());
            }
        }
        assert!(worst < 1e-9, "worst relative error {worst:e}");
        // Up to SURE_GROWTH the factor is at least 1 whatever the previous error.
        for i in 0..=300 {
            let err_squared = SURE_GROWTH * i as f64 / 300.0;
            for k in -40..=30 {
                let err_prev = 10f64.powf(k as f64 / 10.0).max(ERR_FLOOR);
                let factor = accepted_factor(err_squared, err_prev);
                assert!(
                    factor >= 1.0,
                    "{factor} at E² = {err_squared:e}, E_prev = {err_prev:e}"
                );
            }
        }
        assert!(
            accepted_factor(0.004, ERR_FLOOR) < 1.0,
            "SURE_GROWTH is not tight"
        );
        // Zero and overflowing errors are clamped, not propagated as inf or NaN.
        assert!(controller_log2(0.0).is_finite());
        assert!(controller_log2(f64::MAX).is_finite());
        assert!(controller_exp2(f64::MAX).is_finite());
    }
}
