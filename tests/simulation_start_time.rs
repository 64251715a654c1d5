//! A simulation started late (a host's start time of days or a year) keeps its
//! communication points on the RK4 grid: the integrator runs in time relative to the
//! start, and its targets `t − t₀` carry the rounding of the absolute time `t`, which
//! the landing tolerance covers. So a hundred 10 ms calls give bit-identically one
//! call of 1 s with the same steps (for RK4, 1 s / h), as they do from `t₀ = 0`.
//! (Before, from 1e5 s on, every call fell off the grid: 96 extra steps per second
//! and other bits.)

use planetary_gear::load::LoadInputs;
use planetary_gear::model::Params;
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};

fn bits(sim: &Simulation) -> Vec<u64> {
    sim.state().iter().map(|x| x.to_bits()).collect()
}

#[test]
fn late_starts_keep_communication_points_on_the_rk4_grid() {
    for kind in [SolverKind::Rk4, SolverKind::Rk4Guarded] {
        for t0 in [0.0, 1e5, 1e7, 3.1536e7] {
            let settings = SolverSettings {
                kind,
                ..SolverSettings::default()
            };
            let new =
                || Simulation::new(Params::default(), settings, LoadInputs::default(), t0).unwrap();
            let (mut split, mut once) = (new(), new());
            for k in 1..=100 {
                split.advance_to(t0 + k as f64 * 0.01).unwrap();
            }
            once.advance_to(t0 + 1.0).unwrap();
            let what = format!("{kind:?} from t0 = {t0}");
            if kind == SolverKind::Rk4 {
                let steps = (1.0 / settings.rk4_step).round() as u64;
                assert_eq!(once.stats().steps, steps, "{what}");
            }
            assert_eq!(split.stats().steps, once.stats().steps, "{what}");
            assert_eq!(bits(&split), bits(&once), "{what}");
        }
    }
}
