//! Dormand–Prince 5(4) (to be implemented).

use super::{Integrator, OdeSystem, Snapshot, SolverError, SolverStats, Vector};

/// Error tolerances: a step is accepted when the scaled RMS error
/// `sqrt(mean(((y5 − y4)_i / (atol_i + rtol·max(|y_i|, |y_new,i|)))²)) ≤ 1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
}

/// Adaptive embedded Dormand–Prince 5(4) with dense output.
#[derive(Clone, Debug)]
pub struct DormandPrince<const N: usize> {
    t: f64,
    y: Vector<N>,
    h: f64,
    h_max: f64,
    tol: Tolerances<N>,
    stats: SolverStats,
}

impl<const N: usize> DormandPrince<N> {
    /// Starts at `(t0, y0)` with tolerances `tol` and largest step `h_max`.
    pub fn new(t0: f64, y0: Vector<N>, tol: Tolerances<N>, h_max: f64) -> Self {
        DormandPrince {
            t: t0,
            y: y0,
            h: 0.0,
            h_max,
            tol,
            stats: SolverStats::default(),
        }
    }
}

impl<const N: usize> Integrator<N> for DormandPrince<N> {
    fn time(&self) -> f64 {
        self.t
    }
    fn state(&self) -> &Vector<N> {
        &self.y
    }
    fn reset(&mut self, t0: f64, y0: Vector<N>) {
        self.t = t0;
        self.y = y0;
        self.stats = SolverStats::default();
    }
    fn advance_to<S: OdeSystem<N>>(&mut self, _system: &S, _t_end: f64) -> Result<(), SolverError> {
        let _ = (self.h_max, self.tol);
        todo!()
    }
    fn stats(&self) -> SolverStats {
        self.stats
    }
    fn snapshot(&self) -> Snapshot<N> {
        Snapshot {
            t: self.t,
            y: self.y.into(),
            h: self.h,
            dydt: None,
            stats: self.stats,
        }
    }
    fn restore(&mut self, s: &Snapshot<N>) {
        self.t = s.t;
        self.y = Vector::from(s.y);
        self.h = s.h;
        self.stats = s.stats;
    }
}
