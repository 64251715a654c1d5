//! `modelDescription.xml` against the model, through the variable table the build
//! script generates from it (the generator itself checks value references, units,
//! the model structure and that every start lies in its declared range): every
//! parameter's start value is the model's default, and the model's own validation
//! refuses a value just outside the declared range and accepts both ends (except
//! where the model's range depends on another parameter).

use companion_wind::fmu::{Causality, Start, VariableInfo, VARIABLES};
use companion_wind::WindParams;

fn number(s: Option<Start>) -> Option<f64> {
    match s? {
        Start::Real(x) => Some(x),
        Start::Integer(x) => Some(f64::from(x)),
        _ => None,
    }
}

/// Whether the model accepts `value` for `name` (setting and validating).
fn accepts(name: &str, value: f64) -> bool {
    let mut p = WindParams::default();
    p.set(name, value) && p.validate().is_ok()
}

fn parameters() -> impl Iterator<Item = &'static VariableInfo> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
}

#[test]
fn start_values_are_the_model_defaults() {
    let defaults = WindParams::default();
    let mut checked = 0;
    for v in parameters() {
        let start = number(v.start).unwrap_or_else(|| panic!("{} has no start", v.name));
        assert_eq!(defaults.get(v.name), Some(start), "{}", v.name);
        checked += 1;
    }
    assert_eq!(checked, 10);
}

#[test]
fn the_model_refuses_just_outside_the_declared_ranges() {
    // The model's range of these depends on another parameter (blend_time ≤
    // segment_length / 2; segment_length / grid_step an even number).
    let relative = ["blend_time", "segment_length", "grid_step"];
    for v in parameters() {
        let (lo, hi) = (number(v.min).unwrap(), number(v.max).unwrap());
        let eps = |x: f64| 1e-9 * x.abs().max(1.0);
        let (below, above) = if matches!(v.min, Some(Start::Integer(_))) {
            (lo - 1.0, hi + 1.0)
        } else {
            (lo - eps(lo), hi + eps(hi))
        };
        assert!(!accepts(v.name, below), "{} accepts {below}", v.name);
        assert!(!accepts(v.name, above), "{} accepts {above}", v.name);
        if !relative.contains(&v.name) {
            assert!(accepts(v.name, lo) && accepts(v.name, hi), "{}", v.name);
        }
    }
}
