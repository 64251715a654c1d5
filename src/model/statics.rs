//! The quasi-static start: the static equilibrium of the stage under the load at the
//! start, mean stiffness, mesh errors ignored, rates zero, `θc = 0`.
//!
//! Planet i's two meshes are in series between the sun and the ring: with
//! `pi = e_pos_i cos α`, the sum of their deflections `xspi + xrpi = 2pi − ws`
//! (`xspi = wpi − ws + pi`, `xrpi = pi − wpi`, [`super::dynamics`]) is set by the sun
//! alone, and both carry the same force (the planet's torque balance). So each planet
//! is one spring of the series stiffness `k_eq = k̄sp k̄rp/(k̄sp + k̄rp)` with the
//! gaps added, `b = bsp + brp`:
//!
//! ```text
//! Fi = k_eq g(2pi − ws; b)          g the backlash function (super::mesh::backlash)
//! Σi Fi = N F,   F = Tc/(2N rbc)    (the carrier's and the sun's balance)
//! ```
//!
//! The sum is continuous, piecewise linear and non-increasing in `ws`, so the sun
//! balance has one solution (for `F ≠ 0`; for `F = 0` possibly an interval, where
//! every planet sits in its gap).
//!
//! - Every planet in contact on the loaded flank (the usual case: errors small
//!   against the deflection under load): `Fi = F + 2 k_eq (pi − p̄)`, `p̄ = Σi pi/N`,
//!   and `ws = 2p̄ − xsp(F) − xrp(F)` with `x(F) = F/k + b sgn F`; without load
//!   `ws = 2p̄`, every ring mesh at the centre of its gap (`xrpi = 0`,
//!   `xspi = 2(pi − p̄)`), if every sun mesh is then inside its gap.
//! - Otherwise (an error unloads a planet, or pushes it through its gap onto the back
//!   flank): the solution of the balance, exact on the linear piece on which it
//!   lies, between the breakpoints `ws = 2pi ± b` (for `F = 0` the centre of the
//!   interval on which every planet sits in its gap). A planet in its gap (`Fi = 0`)
//!   has both meshes open, its deflection sum shared in proportion to the gaps
//!   (`xrpi = (2pi − ws) brp/b`).
//!
//! Then `wpi = pi − xrp(Fi)`, with `xrp(Fi) = Fi/k̄rp + brp sgn Fi` in contact.

use super::mesh::backlash;
use super::params::PLANETS;

/// The stiffnesses and gaps of one planet's meshes.
#[derive(Clone, Copy, Debug)]
pub struct MeshPair {
    /// Mean sun–planet stiffness `k̄sp` \[N/m\].
    pub k_sp: f64,
    /// Mean ring–planet stiffness `k̄rp` \[N/m\].
    pub k_rp: f64,
    /// Sun–planet backlash `bsp` \[m\] (half the gap).
    pub b_sp: f64,
    /// Ring–planet backlash `brp` \[m\].
    pub b_rp: f64,
}

/// The elastic coordinates `(ws, [wp1..N])` of the quasi-static start with each
/// mesh pair carrying `force = Tc/(2N rbc)` on average and planet i's pin offset
/// `offset[i] = e_pos_i cos α` (module docs).
pub fn quasi_static(
    meshes: &MeshPair,
    offset: &[f64; PLANETS],
    force: f64,
) -> (f64, [f64; PLANETS]) {
    let m = meshes;
    if !force.is_finite() {
        // (No equilibrium: the state says so, and the simulation refuses it.)
        return (f64::NAN, [f64::NAN; PLANETS]);
    }
    let mean_offset = offset.iter().sum::<f64>() / PLANETS as f64;
    let k_eq = m.k_sp * m.k_rp / (m.k_sp + m.k_rp);
    // Every planet on the loaded flank (or, unloaded, every mesh in its gap).
    let mut w_p = [0.0; PLANETS];
    let mut in_contact = true;
    for i in 0..PLANETS {
        let share = if force == 0.0 {
            0.0
        } else {
            force + 2.0 * k_eq * (offset[i] - mean_offset)
        };
        in_contact &= if force == 0.0 {
            (2.0 * (offset[i] - mean_offset)).abs() <= m.b_sp
        } else {
            share * force > 0.0
        };
        w_p[i] = offset[i] - contact_deflection(share, m.k_rp, m.b_rp);
    }
    if in_contact {
        let w_s = 2.0 * mean_offset
            - (contact_deflection(force, m.k_sp, m.b_sp)
                + contact_deflection(force, m.k_rp, m.b_rp));
        return (w_s, w_p);
    }
    let gap = m.b_sp + m.b_rp;
    let w_s = sun_balance(offset, k_eq, gap, PLANETS as f64 * force);
    for i in 0..PLANETS {
        let u = 2.0 * offset[i] - w_s;
        let f = k_eq * backlash(u, gap);
        let x_rp = if f != 0.0 {
            contact_deflection(f, m.k_rp, m.b_rp)
        } else if gap > 0.0 {
            u * (m.b_rp / gap)
        } else {
            0.0
        };
        w_p[i] = offset[i] - x_rp;
    }
    (w_s, w_p)
}

/// The deflection `x = F/k + b sgn F` of a mesh of stiffness `k` and backlash `b`
/// that carries `F` on a flank, and `0` without load.
fn contact_deflection(f: f64, k: f64, b: f64) -> f64 {
    if f == 0.0 {
        0.0
    } else {
        f / k + b * f.signum()
    }
}

/// The `ws` at which `Σi k_eq g(2 offset_i − ws; gap) = total` (module docs): on the
/// linear piece between the breakpoints `2 offset_i ± gap` that holds the solution,
/// for `total = 0` the centre of the interval on which every planet is in its gap if
/// there is one.
fn sun_balance(offset: &[f64; PLANETS], k_eq: f64, gap: f64, total: f64) -> f64 {
    let carried = |w_s: f64| -> f64 {
        offset
            .iter()
            .map(|o| k_eq * backlash(2.0 * o - w_s, gap))
            .sum()
    };
    let (lowest, highest) = offset
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), o| {
            (lo.min(2.0 * o), hi.max(2.0 * o))
        });
    if total == 0.0 && highest - gap <= lowest + gap {
        return 0.5 * ((highest - gap) + (lowest + gap));
    }
    let mut breaks = [0.0; 2 * PLANETS];
    for (i, o) in offset.iter().enumerate() {
        breaks[2 * i] = 2.0 * o - gap;
        breaks[2 * i + 1] = 2.0 * o + gap;
    }
    breaks.sort_by(f64::total_cmp);
    let slope = PLANETS as f64 * k_eq;
    let first = breaks[0];
    let last = breaks[2 * PLANETS - 1];
    let (at_first, at_last) = (carried(first), carried(last));
    // Below every breakpoint all planets are on the drive flank, above all of them on
    // the back flank: the sum falls with slope N k_eq there.
    if total >= at_first {
        return first - (total - at_first) / slope;
    }
    if total <= at_last {
        return last + (at_last - total) / slope;
    }
    let mut a = (first, at_first);
    for &w in &breaks[1..] {
        let b = (w, carried(w));
        if b.1 <= total {
            // a.1 > total ≥ b.1: the piece between them is linear.
            return a.0 + (a.1 - total) / (a.1 - b.1) * (b.0 - a.0);
        }
        a = b;
    }
    last
}

#[cfg(test)]
mod tests {
    use super::{backlash, quasi_static, sun_balance, MeshPair, PLANETS};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const MESHES: MeshPair = MeshPair {
        k_sp: 1.21e9,
        k_rp: 1.815e9,
        b_sp: 100e-6,
        b_rp: 80e-6,
    };

    /// The force each planet carries at the start: its ring mesh's, equal to its
    /// sun mesh's (the planet's balance), checked here.
    fn planet_forces(offset: &[f64; PLANETS], force: f64) -> [f64; PLANETS] {
        let m = MESHES;
        let (w_s, w_p) = quasi_static(&m, offset, force);
        std::array::from_fn(|i| {
            let f_sp = m.k_sp * backlash(w_p[i] - w_s + offset[i], m.b_sp);
            let f_rp = m.k_rp * backlash(offset[i] - w_p[i], m.b_rp);
            assert!(
                (f_sp - f_rp).abs() <= 1e-9 * force.abs().max(1e3),
                "planet {i}: {f_sp} vs {f_rp}"
            );
            f_rp
        })
    }

    #[test]
    fn every_start_balances_the_planets_and_the_sun() {
        // Errors up to 0.3 mm, loads of either sign up to 300 kN per mesh pair: the
        // planets in contact, in their gaps and on their back flanks in turn.
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let offset: [f64; PLANETS] = std::array::from_fn(|_| rng.random_range(-3e-4..3e-4));
            let force = if rng.random_bool(0.1) {
                0.0
            } else {
                rng.random_range(-3e5..3e5)
            };
            let f = planet_forces(&offset, force);
            let total: f64 = f.iter().sum();
            assert!(
                (total - PLANETS as f64 * force).abs() <= 1e-9 * force.abs().max(1e3),
                "{offset:?} {force}: {f:?}"
            );
        }
    }

    #[test]
    fn a_load_that_is_not_finite_gives_no_start() {
        for force in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (w_s, w_p) = quasi_static(&MESHES, &[1e-4, -2e-4, 0.0], force);
            assert!(w_s.is_nan() && w_p.iter().all(|w| w.is_nan()), "{force}");
        }
    }

    #[test]
    fn the_sun_balance_is_exact_on_each_linear_piece() {
        // Against bisection of the same sum, on configurations with every
        // breakpoint between the extremes.
        let k_eq = 7.26e8;
        let gap = 1.8e-4;
        let offset = [1e-4, -2e-4, 3e-4];
        let carried = |w_s: f64| -> f64 {
            offset
                .iter()
                .map(|o| k_eq * backlash(2.0 * o - w_s, gap))
                .sum()
        };
        for total in [-6e5, -1e5, -1e3, 1e3, 4e4, 1e5, 2e5, 6e5] {
            let (mut lo, mut hi) = (-1e-2, 1e-2);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if carried(mid) > total {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let w_s = sun_balance(&offset, k_eq, gap, total);
            assert!(
                (w_s - 0.5 * (lo + hi)).abs() < 1e-15,
                "{total}: {w_s} vs {lo}"
            );
        }
    }
}
