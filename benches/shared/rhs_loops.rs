//! The right-hand-side benchmark loops of `cargo bench --bench core`, also compiled
//! on their own against one version of the `planetary-gear` crate into a shared
//! library (`scripts/bench_rhs.sh`), so that one process can time two versions'
//! right-hand sides with the same loops. (Each function aborts the process if the
//! default parameters are refused.)

use std::hint::black_box;
use std::time::Instant;

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{GearModel, Params};
use planetary_gear::solver::OdeSystem;

fn default_model() -> GearModel {
    GearModel::new(Params::default(), LoadInputs::default()).expect("default parameters")
}

/// ns per right-hand-side call of the default model, `calls` independent calls
/// with the time moving 10 µs per call.
#[no_mangle]
pub extern "C" fn bench_rhs(calls: u64) -> f64 {
    let model = default_model();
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

/// ns per call with each call's state depending on the last result (`y0 + 0·f`):
/// the latency an integrator's stages see.
#[no_mangle]
pub extern "C" fn bench_rhs_chained(calls: u64) -> f64 {
    let model = default_model();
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
