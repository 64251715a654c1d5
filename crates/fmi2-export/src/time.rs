//! Time at the FMI boundary: communication points compared with a tolerance, and a
//! [`Clock`] that sums step sizes exactly.

/// Relative tolerance when comparing communication points.
pub const TIME_RTOL: f64 = 1e-9;
/// Absolute tolerance when comparing communication points, in seconds.
pub const TIME_ATOL: f64 = 1e-12;

/// Whether two instants are the same communication point.
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_ATOL + TIME_RTOL * a.abs().max(b.abs())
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
