//! Classical fourth-order Runge–Kutta with a fixed step (to be implemented).

use super::{Integrator, OdeSystem, Snapshot, SolverError, SolverStats, Vector};

/// Fixed-step classical RK4.
#[derive(Clone, Debug)]
pub struct Rk4<const N: usize> {
    t: f64,
    y: Vector<N>,
    h: f64,
    stats: SolverStats,
}

impl<const N: usize> Rk4<N> {
    /// Starts at `(t0, y0)` with step `h > 0`.
    pub fn new(t0: f64, y0: Vector<N>, h: f64) -> Self {
        Rk4 {
            t: t0,
            y: y0,
            h,
            stats: SolverStats::default(),
        }
    }
}

impl<const N: usize> Integrator<N> for Rk4<N> {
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
