//! Time at the FMI boundary: communication points compared with a tolerance, and a
//! [`Clock`] that sums step sizes exactly.

/// Relative tolerance when comparing communication points.
pub const TIME_RTOL: f64 = 1e-9;
/// Absolute tolerance when comparing communication points, in seconds.
pub const TIME_ATOL: f64 = 1e-12;

/// Whether two instants are the same communication point. (Equal finite doubles, a
/// host's usual case, are answered without the tolerance's arithmetic, which accepts
/// them too: their difference is zero. Infinite or NaN instants give a NaN
/// difference, and the tolerance refuses them.)
pub fn same_time(a: f64, b: f64) -> bool {
    let difference = a - b;
    difference == 0.0 || difference.abs() <= TIME_ATOL + TIME_RTOL * a.abs().max(b.abs())
}

/// A time as the unevaluated sum `hi + lo` of two doubles: steps added to it are
/// summed exactly (to about 2⁻¹⁰⁶ relative) and [`Clock::now`] is that sum rounded
/// once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    pub hi: f64,
    pub lo: f64,
}

impl Clock {
    /// The clock at `t`.
    pub fn at(t: f64) -> Clock {
        Clock { hi: t, lo: 0.0 }
    }

    /// The time, rounded to a double.
    pub fn now(self) -> f64 {
        self.hi
    }

    /// The clock `h` later (Knuth's two-sum, then renormalised).
    pub fn after(self, h: f64) -> Clock {
        let s = self.hi + h;
        let v = s - self.hi;
        let error = (self.hi - (s - v)) + (h - v);
        let lo = self.lo + error;
        let hi = s + lo;
        Clock {
            hi,
            lo: lo - (hi - s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{same_time, TIME_ATOL, TIME_RTOL};

    /// The tolerance alone, as `same_time` was before its quick answer for equal
    /// instants.
    fn within_tolerance(a: f64, b: f64) -> bool {
        (a - b).abs() <= TIME_ATOL + TIME_RTOL * a.abs().max(b.abs())
    }

    #[test]
    fn equal_instants_are_answered_quickly_as_the_tolerance_answers() {
        let special = [
            0.0,
            -0.0,
            1e-300,
            0.01,
            0.009999999999999998,
            1.0,
            1.0 + 1e-9,
            1.0 + 2e-9,
            1e12,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut cases = Vec::new();
        for &a in &special {
            for &b in &special {
                cases.push((a, b));
                cases.push((-a, b));
            }
        }
        // Random instants in [0, 1e12), their neighbours and instants within a few
        // tolerances of them.
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        for _ in 0..10_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let a = (x >> 11) as f64 * 2f64.powi(-53) * 10f64.powi((x % 13) as i32);
            let b = a + (x % 2001) as f64 * 1e-12 - 1e-9;
            cases.extend([(a, a), (a, b), (b, a), (a, f64::from_bits(a.to_bits() + 1))]);
        }
        for (a, b) in cases {
            assert_eq!(
                same_time(a, b),
                within_tolerance(a, b),
                "a = {a:e}, b = {b:e}"
            );
        }
        assert!(same_time(0.0, -0.0) && !same_time(f64::INFINITY, f64::INFINITY));
    }
}
