//! Measures on stroboscopic Poincaré samples.
//!
//! The samples are taken once per forcing period `T` after the transient, as points
//! `p_k ∈ ℝᴰ` (a scalar `X` with `D = 1`, or `(X, dX/dτ)` with `D = 2`).
//!
//! - **Attractor size** `S`: the Euclidean norm of the per-component ranges
//!   (the diagonal of the bounding box).
//! - **Period detection**: the sequence has period `n` to relative tolerance `ε` if
//!   `max_k |p_k − p_{k mod n}| ≤ ε max(S, S_ref)` over all available `k` (every
//!   point within `ε` of the first point of its residue class, so that a slow drift
//!   of the points is not taken for a repetition); the period is
//!   the smallest such `n ≤ n_max`, and at least two full cycles (`len ≥ 2n`) are
//!   required. `S_ref` is an optional reference size supplied by the caller, typically
//!   the extent of the whole trajectory (not just its Poincaré points): the Poincaré
//!   set of a period-1 orbit has almost no extent of its own, so its residual spread
//!   (integration error, a transient not quite settled) must be judged against the
//!   size of the orbit. Without it (`S_ref = 0`), a set whose extent is below
//!   `1e-6` of its largest coordinate magnitude counts as a fixed point (period 1).
//! - **Neighbour stretching** `σ`: for every point `p_i` take its nearest neighbour
//!   `p_j` (`j ≠ i`, both with a successor) and average the one-step growth of their
//!   distance,
//!
//!   ```text
//!   σ = ⟨ ln( |p_{i+1} − p_{j+1}| / |p_i − p_j| ) ⟩_i .
//!   ```
//!
//!   On a quasi-periodic orbit the Poincaré map restricted to the invariant closed
//!   curve is conjugate to a rigid rotation: neighbours stay neighbours and `σ ≈ 0`.
//!   On a chaotic attractor (a fractal cloud or a folded interval) neighbours separate
//!   and `σ` approximates the largest exponent per iterate (`> 0`). This is a
//!   data-only check that complements a Lyapunov exponent computed from the model.
//!   Scalar samples should be delay-embedded first ([`delay_embed`]): a scalar
//!   projection of a closed curve folds it onto itself, which would pair points on
//!   different branches.
//! - **Phase jump** `J` under a second forcing of `r` cycles per section period: the
//!   points ordered by the second forcing's phase `ψ_k = frac(r k)` are joined in that
//!   order, and `J` is the largest step between phase neighbours relative to the
//!   set's size. On a forced torus the section is the graph of a continuous function
//!   `p = u(ψ)` over the circle, so `J` shrinks with the sampling density (≈ the
//!   curve's length over the number of points); a motion not governed by the phase
//!   (chaos, noise, an unsettled transient) jumps by a fraction of its size.

/// Euclidean norm of the per-component ranges (bounding-box diagonal) of `points`;
/// 0 for an empty set.
pub fn attractor_size<const D: usize>(points: &[[f64; D]]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let mut lo = [f64::INFINITY; D];
    let mut hi = [f64::NEG_INFINITY; D];
    for p in points {
        for c in 0..D {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    (0..D).map(|c| (hi[c] - lo[c]).powi(2)).sum::<f64>().sqrt()
}

fn dist<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|c| (a[c] - b[c]).powi(2)).sum::<f64>().sqrt()
}

/// Relative extent below which a set without a reference size is a fixed point.
const FIXED_POINT_EXTENT: f64 = 1e-6;

fn is_fixed_point<const D: usize>(points: &[[f64; D]], size: f64) -> bool {
    let magnitude = points
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    size <= FIXED_POINT_EXTENT * magnitude
}

/// Largest deviation `max_k |p_k − p_{k mod n}|` of a point from the first point of
/// its residue class mod `n`, divided by `max(S, reference_size)`
/// (`S` the attractor size), or `None` if there are fewer than `2n` points or
/// `n == 0`. Without a reference size (`0`), a fixed point gives 0 for every `n`.
pub fn period_residual<const D: usize>(
    points: &[[f64; D]],
    n: usize,
    reference_size: f64,
) -> Option<f64> {
    if n == 0 || points.len() < 2 * n {
        return None;
    }
    let size = attractor_size(points);
    let scale = size.max(reference_size);
    let has_reference = reference_size > 0.0;
    if !has_reference && is_fixed_point(points, size) {
        return Some(0.0);
    }
    let worst = points
        .iter()
        .enumerate()
        .skip(n)
        .map(|(k, p)| dist(p, &points[k % n]))
        .fold(0.0_f64, f64::max);
    Some(if scale > 0.0 { worst / scale } else { 0.0 })
}

/// The smallest period `n ≤ n_max` with [`period_residual`] `≤ rel_tol`, if any.
pub fn detect_period<const D: usize>(
    points: &[[f64; D]],
    n_max: usize,
    rel_tol: f64,
    reference_size: f64,
) -> Option<usize> {
    (1..=n_max).find(|&n| period_residual(points, n, reference_size).is_some_and(|r| r <= rel_tol))
}

/// Delay embedding `x_k ↦ (x_k, x_{k+1})` of a scalar sequence (one point fewer).
pub fn delay_embed(samples: &[f64]) -> Vec<[f64; 2]> {
    samples.windows(2).map(|w| [w[0], w[1]]).collect()
}

/// Scalar samples as one-dimensional points.
pub fn as_points(samples: &[f64]) -> Vec<[f64; 1]> {
    samples.iter().map(|&x| [x]).collect()
}

/// Mean one-step log growth of nearest-neighbour distances, `σ` (see the module
/// documentation), over at most the last `max_points` points (the search is
/// `O(M²)`). `None` if fewer than 3 usable pairs exist (e.g. all points coincide).
pub fn neighbour_stretching<const D: usize>(points: &[[f64; D]], max_points: usize) -> Option<f64> {
    let start = points.len().saturating_sub(max_points.max(3));
    let pts = &points[start..];
    if pts.len() < 4 {
        return None;
    }
    let m = pts.len() - 1; // points with a successor
    let mut sum = 0.0;
    let mut count = 0usize;
    for i in 0..m {
        let mut best = f64::INFINITY;
        let mut best_j = usize::MAX;
        for j in 0..m {
            if j == i {
                continue;
            }
            let d = dist(&pts[i], &pts[j]);
            if d > 0.0 && d < best {
                best = d;
                best_j = j;
            }
        }
        if best_j == usize::MAX {
            continue;
        }
        let d1 = dist(&pts[i + 1], &pts[best_j + 1]);
        if d1 > 0.0 && d1.is_finite() {
            sum += (d1 / best).ln();
            count += 1;
        }
    }
    (count >= 3).then(|| sum / count as f64)
}

/// The largest step between neighbours in the phase `ψ_k = frac(r k)` of a second
/// forcing with `r` cycles per section period, relative to the attractor size (see
/// the module documentation). The circle is joined round, except across its largest
/// phase gap: over a window shorter than the second forcing's period the points
/// cover an arc, whose two ends are not neighbours. `None` for fewer than 3 points
/// or a set of zero size.
pub fn phase_jump<const D: usize>(points: &[[f64; D]], ratio: f64) -> Option<f64> {
    let size = attractor_size(points);
    if points.len() < 3 || size <= 0.0 || !size.is_finite() {
        return None;
    }
    let mut order: Vec<(f64, usize)> = (0..points.len())
        .map(|k| ((ratio * k as f64).rem_euclid(1.0), k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = order.len();
    let gap = |i: usize| (order[(i + 1) % n].0 - order[i].0).rem_euclid(1.0);
    let widest = (0..n).fold(0, |w, i| if gap(i) > gap(w) { i } else { w });
    let jump = (0..n)
        .filter(|&i| i != widest)
        .map(|i| dist(&points[order[i].1], &points[order[(i + 1) % n].1]))
        .fold(0.0, f64::max);
    Some(jump / size)
}
