//! Whether values are finite, without a branch per value: a value is not finite
//! when its exponent bits are all set (an infinity or a NaN), and exactly then does
//! adding one to its exponent field carry into the sign bit,
//! `((bits ∧ 0x7ff0…0) + 0x0010…0) ∧ 2⁶³ ≠ 0`. An `or` of those sums over all
//! values, which the compiler turns into packed integer operations: the check of
//! the outputs after every communication step.

/// Whether every value is finite.
#[inline]
pub fn all_finite<'a>(values: impl IntoIterator<Item = &'a f64>) -> bool {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    const EXPONENT_ONE: u64 = 0x0010_0000_0000_0000;
    const CARRY: u64 = 1 << 63;
    let carries = values
        .into_iter()
        .fold(0, |any, x| any | ((x.to_bits() & EXPONENT) + EXPONENT_ONE));
    carries & CARRY == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exponent-carry test agrees with `f64::is_finite` on the edges of the
    /// exponent range (the largest finite value, subnormals, signed zeros, NaNs with
    /// payloads and either sign), alone and among finite values.
    #[test]
    fn all_finite_agrees_with_is_finite() {
        let edges = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE / 4.0,
            f64::from_bits(1),
            f64::MAX,
            f64::MIN,
            f64::from_bits(0x7fef_ffff_ffff_ffff),
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_0000_dead_beef),
        ];
        for x in edges {
            assert_eq!(
                all_finite(&[x]),
                x.is_finite(),
                "{x:e} ({:#x})",
                x.to_bits()
            );
            for at in 0..5 {
                let mut values = [1.5, -f64::MAX, 0.0, 3e-310, 7.0];
                values[at] = x;
                assert_eq!(all_finite(&values), x.is_finite(), "{x:e} at {at}");
            }
        }
        assert!(all_finite(&[] as &[f64]));
    }
}
