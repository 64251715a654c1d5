//! Random arguments: value references (valid, of another type, unknown), Reals
//! (near the start value, NaN, ±inf, subnormal, huge, random bit patterns),
//! Integers (near the start, the extremes of `i32`, enumeration items and
//! non-items, step budgets) and times and step sizes.

use planetary_gear::fmu::variables::{Start, VariableType, VARIABLES};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Reals that break naive code.
pub const SPECIAL_REALS: [f64; 18] = [
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-300,
    1e-12,
    1.0,
    -1.0,
    1e12,
    1e20,
    1e300,
    f64::MAX,
    -f64::MAX,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e300,
];

/// Step sizes, from the ordinary to the absurd.
pub const STEP_SIZES: [f64; 16] = [
    1e-3,
    1e-2,
    1e-2,
    0.05,
    0.1,
    1.0,
    10.0,
    1e4,
    1e5,
    1e6,
    1e-9,
    1e-300,
    0.0,
    -1e-2,
    f64::NAN,
    f64::INFINITY,
];

/// Start times.
pub const START_TIMES: [f64; 10] = [
    0.0,
    0.0,
    0.0,
    2.5,
    1.7e9,
    1e12,
    1e300,
    -5.0,
    f64::NAN,
    1e-300,
];

/// Step budgets drawn for `max_steps_per_call` (valid ones up to the run's cap are
/// kept; 0, −1 and 10⁸ + 1 must be refused).
pub const BUDGETS: [i32; 12] = [
    1,
    10,
    100,
    1000,
    1000,
    10_000,
    10_000,
    100_000,
    200_000,
    0,
    -1,
    100_000_001,
];

/// The value references of type `t` (Enumerations count as Integers).
pub fn refs(t: VariableType) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.var_type.access() == t.access())
        .map(|v| v.value_reference)
        .collect()
}

/// A value reference for a call of type `t`: mostly one of that type, sometimes one
/// of another type or none at all.
pub fn value_reference(rng: &mut ChaCha8Rng, t: VariableType) -> u32 {
    match rng.random_range(0..20) {
        0 => rng.random(),
        1 => rng.random_range(0..1000),
        2 => VARIABLES[rng.random_range(0..VARIABLES.len())].value_reference,
        _ => {
            let own = refs(t);
            if own.is_empty() {
                rng.random_range(0..400)
            } else {
                own[rng.random_range(0..own.len())]
            }
        }
    }
}

fn start_real(vr: u32) -> Option<f64> {
    VARIABLES
        .iter()
        .find_map(|v| match (v.value_reference == vr, v.start) {
            (true, Some(Start::Real(x))) => Some(x),
            _ => None,
        })
}

fn start_integer(vr: u32) -> Option<i32> {
    VARIABLES
        .iter()
        .find_map(|v| match (v.value_reference == vr, v.start) {
            (true, Some(Start::Integer(x))) => Some(x),
            _ => None,
        })
}

/// A Real for the variable `vr`.
pub fn real(rng: &mut ChaCha8Rng, vr: u32) -> f64 {
    let start = start_real(vr).unwrap_or(1.0);
    match rng.random_range(0..12) {
        0..=3 => {
            let base = if start == 0.0 { 1e-3 } else { start };
            base * 10f64.powf(rng.random_range(-0.5..0.5))
        }
        4 | 5 => start,
        6 | 7 => SPECIAL_REALS[rng.random_range(0..SPECIAL_REALS.len())],
        8 => f64::from_bits(rng.random()),
        9 => {
            let sign = if rng.random_bool(0.2) { -1.0 } else { 1.0 };
            sign * 10f64.powf(rng.random_range(-320.0..308.0))
        }
        _ => start * rng.random_range(-3.0..3.0),
    }
}

/// An Integer for the variable `vr` (for `max_steps_per_call` always a [`budget`]:
/// a larger valid budget only allows more work, which the watchdog would flag).
pub fn integer(rng: &mut ChaCha8Rng, vr: u32, budget_vr: u32, cap: i32) -> i32 {
    if vr == budget_vr {
        return budget(rng, cap);
    }
    let start = start_integer(vr).unwrap_or(1);
    match rng.random_range(0..10) {
        0..=2 => start,
        3 | 4 => start.saturating_add(rng.random_range(-5..=5)),
        5 => [i32::MIN, i32::MAX, 0, -1, 1, i32::MAX / 2][rng.random_range(0..6)],
        6 => rng.random_range(-2..10),
        7 => rng.random(),
        _ => start.saturating_mul(rng.random_range(-3..=3)),
    }
}

/// A step budget: a valid one up to `cap`, or one that must be refused.
pub fn budget(rng: &mut ChaCha8Rng, cap: i32) -> i32 {
    loop {
        let b = BUDGETS[rng.random_range(0..BUDGETS.len())];
        if b <= cap || b > 100_000_000 {
            return b;
        }
    }
}
