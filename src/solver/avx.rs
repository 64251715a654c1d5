//! A second machine-code copy of an integrator (with the right-hand side inlined
//! into it) for x86-64 processors with AVX, chosen at run time.
//!
//! The baseline x86-64 instruction set (SSE2) has two-operand vector instructions:
//! a right-hand side of the gear model spends about an eighth of its instructions
//! copying registers before they are overwritten. AVX's three-operand encoding of
//! the same operations needs no copies: RK4 step 157 → 137–142 ns. Only AVX is
//! enabled, not FMA: the copy performs the same IEEE operations in the same order,
//! so both copies give the same bits (determinism does not depend on the
//! processor; `tests/solver_machine_code.rs` compares them). The simulation runs
//! all three integrators in it: 600 s of the default wind at the default
//! tolerances (Dormand–Prince, `advance_to` inlined into the copy) 1.32 → 1.25 s
//! through the FMU (`docs/DECISIONS.md`, "An AVX copy of the integrators").

use super::{Integrator, OdeSystem, SolverError};

/// `integrator.advance_to(system, t_end)`, through the AVX copy if `avx` and the
/// processor supports AVX, else through the baseline copy.
#[inline(always)]
pub fn advance<const N: usize, I: Integrator<N>, S: OdeSystem<N>>(
    integrator: &mut I,
    system: &S,
    t_end: f64,
    avx: bool,
) -> Result<(), SolverError> {
    #[cfg(target_arch = "x86_64")]
    if avx && available() {
        // SAFETY: the processor supports AVX (checked just above).
        return unsafe { advance_with_avx(integrator, system, t_end) };
    }
    let _ = avx;
    integrator.advance_to(system, t_end)
}

/// Whether this processor can run the AVX copy (detected once, then cached by the
/// standard library).
pub fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The AVX copy: `advance_to` and everything it inlines compiled for AVX.
///
/// # Safety
/// The processor must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn advance_with_avx<const N: usize, I: Integrator<N>, S: OdeSystem<N>>(
    integrator: &mut I,
    system: &S,
    t_end: f64,
) -> Result<(), SolverError> {
    integrator.advance_to(system, t_end)
}
