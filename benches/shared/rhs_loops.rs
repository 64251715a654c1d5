//! The right-hand-side benchmark loops of `cargo bench --bench core`, also compiled
//! on their own against one version of the `planetary-gear` crate into a shared
//! library (`scripts/bench_rhs.sh`), so that one process can time two versions'
//! right-hand sides with the same loops. (Each function aborts the process if the
//! default parameters are refused.) The loops run compiled for AVX, AVX2 and FMA
//! where the processor has all three, as the integrators run the right-hand side
//! (`solver::avx`; outside that copy its fused multiply-adds would be library
//! calls), else for baseline x86-64.

use std::hint::black_box;
use std::time::Instant;

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{GearModel, Params};
use planetary_gear::solver::OdeSystem;

fn default_model() -> GearModel {
    GearModel::new(Params::default(), LoadInputs::default()).expect("default parameters")
}

/// Whether the loops run in their AVX, AVX2 and FMA copy: the test of
/// `solver::avx::available`, written here because the baseline version these loops
/// are also built against has no `solver::avx`.
fn fma_copy() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// ns per right-hand-side call of the default model, `calls` independent calls
/// with the time moving 10 µs per call.
#[no_mangle]
pub extern "C" fn bench_rhs(calls: u64) -> f64 {
    timed::<false>(calls)
}

/// ns per call with each call's state depending on the last result (`y0 + 0·f`):
/// the latency an integrator's stages see.
#[no_mangle]
pub extern "C" fn bench_rhs_chained(calls: u64) -> f64 {
    timed::<true>(calls)
}

/// [`calls_ns`] in the AVX, AVX2 and FMA copy where the processor has one.
fn timed<const CHAINED: bool>(calls: u64) -> f64 {
    let model = default_model();
    #[cfg(target_arch = "x86_64")]
    if fma_copy() {
        // SAFETY: the processor supports AVX, AVX2 and FMA (checked just above).
        return unsafe { calls_ns_with_fma::<CHAINED>(&model, calls) };
    }
    calls_ns::<CHAINED>(&model, calls)
}

/// [`calls_ns`] compiled for AVX, AVX2 and FMA.
///
/// # Safety
/// The processor must support AVX, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma")]
unsafe fn calls_ns_with_fma<const CHAINED: bool>(model: &GearModel, calls: u64) -> f64 {
    calls_ns::<CHAINED>(model, calls)
}

/// ns per call of `calls` calls at the initial state, chained or independent.
#[inline(always)]
fn calls_ns<const CHAINED: bool>(model: &GearModel, calls: u64) -> f64 {
    if CHAINED {
        chained(model, calls)
    } else {
        isolated(model, calls)
    }
}

#[inline(always)]
fn isolated(model: &GearModel, calls: u64) -> f64 {
    let y0 = model.initial_state(0.0);
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..calls {
        let t = black_box(1e-5 * k as f64);
        acc += model.derivatives(t, black_box(&y0))[7];
    }
    black_box(acc);
    start.elapsed().as_nanos() as f64 / calls.max(1) as f64
}

#[inline(always)]
fn chained(model: &GearModel, calls: u64) -> f64 {
    let y0 = model.initial_state(0.0);
    let zero = black_box(0.0);
    let mut y = y0;
    let start = Instant::now();
    for k in 0..calls {
        let dy = model.derivatives(1e-5 * k as f64, &y);
        y = y0 + dy * zero;
    }
    black_box(y);
    start.elapsed().as_nanos() as f64 / calls.max(1) as f64
}
