//! The integrators' AVX copy (`solver::avx`) against the baseline x86-64 copy: the
//! same bits at every communication point over 60 s of the default wind and of the
//! cyclic load, for each of the three integrators (the simulation runs all of them
//! in the AVX copy where the processor has AVX and FMA). Dormand–Prince's fused
//! multiply-adds are FMA instructions in one copy and the library's `fma` in the
//! other: both round once, so the bits agree.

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
        eprintln!("this processor lacks AVX or FMA: there is no second copy to compare");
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
