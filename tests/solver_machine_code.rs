//! The integrators' AVX copy (`solver::avx`) against the baseline x86-64 copy: the
//! same bits at every communication point over 60 s of the default wind and of the
//! cyclic load, for each of the three integrators (the simulation runs all of them
//! in the AVX copy where the processor has AVX and FMA). The fused multiply-adds of
//! Dormand–Prince and of the mesh excitation are FMA instructions in one copy and
//! the library's `fma` in the other: both round once, so the bits agree (the second
//! test checks both against exact rounding in integer arithmetic).

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{LoadSource, Params};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::avx;

/// The state and all mesh forces after every 10 ms step, as bits.
fn trace(params: &Params, kind: SolverKind, use_avx: bool) -> Vec<Vec<u64>> {
    let settings = SolverSettings {
        kind,
        ..SolverSettings::default()
    };
    let mut sim = Simulation::new(params.clone(), settings, LoadInputs::default(), 0.0).unwrap();
    sim.set_avx(use_avx);
    (1..=6000)
        .map(|k| {
            sim.advance_to(k as f64 * 0.01).unwrap();
            let o = sim.outputs();
            sim.state()
                .iter()
                .chain(o.f_sp.iter())
                .chain(o.f_rp.iter())
                .map(|x| x.to_bits())
                .collect()
        })
        .collect()
}

#[test]
fn the_avx_copy_gives_the_bits_of_the_baseline_copy() {
    if !avx::available() {
        // Nothing to compare; in CI that would pass without a check, so it fails.
        assert!(
            std::env::var_os("CI").is_none(),
            "CI runs on a processor without AVX, AVX2 or FMA: the AVX copy is untested"
        );
        eprintln!("this processor lacks AVX, AVX2 or FMA: there is no second copy to compare");
        return;
    }
    let cyclic = Params {
        load_source: LoadSource::Cyclic,
        ..Params::default()
    };
    for params in [Params::default(), cyclic] {
        for kind in [
            SolverKind::Rk4,
            SolverKind::Rk4Guarded,
            SolverKind::Adaptive,
        ] {
            let baseline = trace(&params, kind, false);
            let with_avx = trace(&params, kind, true);
            let first = baseline.iter().zip(&with_avx).position(|(a, b)| a != b);
            assert_eq!(
                first, None,
                "{:?}, {kind:?}: first difference at step",
                params.load_source
            );
        }
    }
}

/// `a·b + c` exactly rounded to the nearest double (ties to even), in integer
/// arithmetic: the reference for the fused multiply-add. For normal operands whose
/// exact sum fits in 127 bits once aligned (`a·b` and `c` within about 2⁷⁰ of each
/// other) and whose result is a normal double.
fn exact_fma(a: f64, b: f64, c: f64) -> f64 {
    // x = sign · m · 2^e with a 53-bit integer m.
    let split = |x: f64| {
        let bits = x.to_bits();
        let m = (bits & ((1 << 52) - 1)) | (1 << 52);
        let e = ((bits >> 52) & 0x7ff) as i32 - 1075;
        let m = if x < 0.0 { -(m as i128) } else { m as i128 };
        (m, e)
    };
    let ((ma, ea), (mb, eb), (mc, ec)) = (split(a), split(b), split(c));
    let (mp, ep) = (ma * mb, ea + eb);
    let e0 = ep.min(ec);
    let sum = (mp << (ep - e0)) + (mc << (ec - e0));
    if sum == 0 {
        return 0.0;
    }
    let magnitude = sum.unsigned_abs();
    let length = 128 - magnitude.leading_zeros() as i32;
    let shift = (length - 53).max(0);
    let mut q = magnitude >> shift;
    if shift > 0 {
        let rest = magnitude & ((1u128 << shift) - 1);
        let half = 1u128 << (shift - 1);
        if rest > half || (rest == half && q & 1 == 1) {
            q += 1;
        }
    }
    // q ≤ 2⁵³ is exact as a double, and so is its product with a power of two.
    let value = q as f64 * 2f64.powi(e0 + shift);
    if sum < 0 {
        -value
    } else {
        value
    }
}

/// The fused multiply-add in the AVX copy's instruction set (an FMA instruction).
///
/// # Safety
/// The processor must support FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
unsafe fn fused_by_instruction(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// The premise of the integrators' fused multiply-adds giving the same bits in both
/// copies: `f64::mul_add` rounds once, whether it is the library's `fma` (this test
/// binary targets baseline x86-64) or an FMA instruction, and both agree with exact
/// rounding. Half the cases have `c` within 1e-15 of the negated product, so that the
/// result is a few units of the product's last place and holds its rounding error
/// (which an unfused `a·b + c` loses), the others random magnitudes of `c`.
#[test]
fn fused_multiply_adds_are_exactly_rounded_in_both_copies() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut unfused_differs = 0;
    for n in 0..200_000 {
        let a: f64 = rng.random_range(1.0..2.0) * 2f64.powi(rng.random_range(-20..20));
        let b: f64 = rng.random_range(-2.0..2.0) * 2f64.powi(rng.random_range(-20..20));
        let c = if n % 2 == 0 {
            -(a * b) * (1.0 + rng.random_range(-1e-15..1e-15))
        } else {
            -(a * b) * rng.random_range(0.5..2.0) * 2f64.powi(rng.random_range(-30..15))
        };
        let exact = exact_fma(a, b, c);
        let library = a.mul_add(b, c);
        assert_eq!(
            library.to_bits(),
            exact.to_bits(),
            "library fma({a:e}, {b:e}, {c:e})"
        );
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the processor supports FMA (checked just above).
            let instruction = unsafe { fused_by_instruction(a, b, c) };
            assert_eq!(instruction.to_bits(), exact.to_bits(), "fma instruction");
        }
        unfused_differs += usize::from((a * b + c).to_bits() != exact.to_bits());
    }
    // The cases are hard ones: an unfused multiply and add gets a quarter or more wrong.
    assert!(
        unfused_differs > 50_000,
        "only {unfused_differs} hard cases"
    );
}
