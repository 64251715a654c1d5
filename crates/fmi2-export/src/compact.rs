//! Compact formatting of floating-point numbers for messages.
//!
//! Rust's `{}` prints a double with all the digits of its integer part, so `1e300`
//! becomes a 301-digit number and `5e-324` a string of 324 zeros. [`Compact`] prints
//! a number as `{}` does — the shortest text that reads back to the same double —
//! when that text has at most 12 characters and the magnitude is at least 1e-4 (or
//! the number is zero, NaN or ±inf), and otherwise in exponent form (`{:e}`, also
//! shortest round-trip): `0.015`, `1210000000`, but `1e12`, `1e300`, `5e-324`,
//! `-2.5e-7`.

use std::fmt;

/// A double formatted compactly (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compact(pub f64);

impl fmt::Display for Compact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let plain = format!("{x}");
        if x == 0.0 || !x.is_finite() || (plain.len() <= 12 && x.abs() >= 1e-4) {
            f.write_str(&plain)
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Compact;

    #[test]
    fn extreme_magnitudes_use_exponents_and_read_back_exactly() {
        for (x, text) in [
            (1e300, "1e300"),
            (5e-324, "5e-324"),
            (-2.5e-7, "-2.5e-7"),
            (0.01, "0.01"),
            (1.21e9, "1210000000"),
            (1e12, "1e12"),
            (700e3, "700000"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (-f64::MAX, "-1.7976931348623157e308"),
        ] {
            assert_eq!(Compact(x).to_string(), text);
            assert_eq!(text.parse::<f64>().unwrap(), x);
        }
        assert_eq!(Compact(f64::NAN).to_string(), "NaN");
    }
}
