//! A second machine-code copy of an integrator (with the right-hand side inlined
//! into it) for x86-64 processors with AVX, AVX2 and FMA (Intel since Haswell, 2013;
//! AMD since Excavator, 2015), chosen at run time.
//!
//! The baseline x86-64 instruction set (SSE2) has two-operand vector instructions:
//! a right-hand side of the gear model spends about an eighth of its instructions
//! copying registers before they are overwritten. AVX's three-operand encoding of
//! the same operations needs no copies: RK4 step 157 → 137–142 ns. Dormand–Prince's
//! stage sums, error estimate and error norm, the guarded RK4's error bound and the
//! model's mesh excitation (sin/cos, stiffness polynomials, mesh errors) are fused
//! multiply-adds (`f64::mul_add`, IEEE 754's `fusedMultiplyAdd`, one rounding),
//! which this copy executes as FMA instructions and the baseline copy as the
//! library's `fma` (exactly rounded as the C standard requires, in software where
//! the processor has no FMA): both copies perform the same operations in the same
//! order and give the same bits, so determinism does not depend on the processor
//! (`tests/solver_machine_code.rs` compares them); only the baseline copy's speed
//! does. So that the model's evaluations run here too, everything from an
//! integrator's stage down to the mesh excitation is inlined (`#[inline(always)]`),
//! and `Simulation::outputs` evaluates the outputs between steps in a copy of its
//! own compiled the same way; an evaluation elsewhere (a test calling the model
//! directly) gives the same bits through library calls. RK4's own sums stay
//! unfused (measured slower fused). The simulation runs all three integrators in
//! this copy (`docs/DECISIONS.md`, "An AVX copy of the integrators", "Fused
//! multiply-adds in Dormand–Prince" and "Fused multiply-adds in the mesh
//! excitation"). AVX2 adds no floating-point arithmetic, only integer vectors and
//! broadcasts from a register (one instruction where AVX needs two): the guarded
//! RK4's step 10 % faster ("AVX2 in the AVX copy").

use super::{Integrator, OdeSystem, SolverError};

/// `integrator.advance_to(system, t_end)`, through the AVX copy if `avx` and the
/// processor supports AVX, AVX2 and FMA, else through the baseline copy.
#[inline(always)]
pub fn advance<const N: usize, I: Integrator<N>, S: OdeSystem<N>>(
    integrator: &mut I,
    system: &S,
    t_end: f64,
    avx: bool,
) -> Result<(), SolverError> {
    #[cfg(target_arch = "x86_64")]
    if avx && available() {
        // SAFETY: the processor supports AVX, AVX2 and FMA (checked just above).
        return unsafe { advance_with_avx(integrator, system, t_end) };
    }
    let _ = avx;
    integrator.advance_to(system, t_end)
}

/// Whether this processor can run the AVX copy, which needs AVX, AVX2 and FMA
/// (detected once, then cached by the standard library).
pub fn available() -> bool {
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

/// The AVX copy: `advance_to` and everything it inlines compiled for AVX, AVX2 and
/// FMA.
///
/// # Safety
/// The processor must support AVX, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma")]
unsafe fn advance_with_avx<const N: usize, I: Integrator<N>, S: OdeSystem<N>>(
    integrator: &mut I,
    system: &S,
    t_end: f64,
) -> Result<(), SolverError> {
    integrator.advance_to(system, t_end)
}
