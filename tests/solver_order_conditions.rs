//! The Butcher tableaux against the order conditions of Butcher's theory: a method
//! `(A, b, c)` has order `p` iff `Σ_i b_i Φ_i(τ) = 1/γ(τ)` for every rooted tree `τ`
//! with at most `p` vertices, where `Φ_i(τ) = Π_{children σ of the root}
//! Σ_j a_ij Φ_j(σ)` and `γ(τ) = |τ| · Π_σ γ(σ)`. The trees are generated here from
//! scratch; their numbers per order are checked against the known sequence
//! 1, 1, 2, 4, 9, 20 (OEIS A000081).

use planetary_gear::solver::tableau::{
    ButcherTableau, DOPRI5, DOPRI5_B_HAT, DOPRI5_DENSE, DOPRI5_E, RK4,
};

/// A rooted tree, as the list of the subtrees at its root.
#[derive(Clone, Debug)]
struct Tree(Vec<Tree>);

impl Tree {
    fn order(&self) -> usize {
        1 + self.0.iter().map(Tree::order).sum::<usize>()
    }

    fn gamma(&self) -> f64 {
        self.order() as f64 * self.0.iter().map(Tree::gamma).product::<f64>()
    }

    /// `Φ_i(τ)` for every stage `i`.
    fn phi<const S: usize>(&self, a: &[[f64; S]; S]) -> [f64; S] {
        let mut phi = [1.0; S];
        for child in &self.0 {
            let phi_child = child.phi(a);
            for (p, row) in phi.iter_mut().zip(a) {
                *p *= row.iter().zip(&phi_child).map(|(x, y)| x * y).sum::<f64>();
            }
        }
        phi
    }
}

/// All rooted trees with `1..=max_order` vertices, grouped by order (`[n − 1]`).
fn trees_by_order(max_order: usize) -> Vec<Vec<Tree>> {
    let mut by_order: Vec<Vec<Tree>> = vec![vec![Tree(Vec::new())]];
    for n in 2..=max_order {
        // Every tree of order n is a root with a multiset of smaller trees of total
        // order n − 1. Multisets are enumerated once each by drawing from `pool` with
        // non-decreasing indices.
        let pool: Vec<Tree> = by_order.iter().flatten().cloned().collect();
        let mut found = Vec::new();
        let mut children = Vec::new();
        multisets(&pool, 0, n - 1, &mut children, &mut found);
        by_order.push(found);
    }
    by_order
}

fn multisets(pool: &[Tree], from: usize, left: usize, chosen: &mut Vec<Tree>, out: &mut Vec<Tree>) {
    if left == 0 {
        out.push(Tree(chosen.clone()));
        return;
    }
    for (i, tree) in pool.iter().enumerate().skip(from) {
        if tree.order() <= left {
            chosen.push(tree.clone());
            multisets(pool, i, left - tree.order(), chosen, out);
            chosen.pop();
        }
    }
}

/// `Σ_i w_i Φ_i(τ) − scale/γ(τ)`.
fn residual<const S: usize>(a: &[[f64; S]; S], w: &[f64; S], tree: &Tree, scale: f64) -> f64 {
    let phi = tree.phi(a);
    w.iter().zip(&phi).map(|(x, y)| x * y).sum::<f64>() - scale / tree.gamma()
}

/// The largest residual over the trees of exactly `order` vertices, and their number.
fn worst<const S: usize>(a: &[[f64; S]; S], w: &[f64; S], order: usize) -> (f64, usize) {
    let trees = &trees_by_order(order)[order - 1];
    let worst = trees
        .iter()
        .map(|t| residual(a, w, t, 1.0).abs())
        .fold(0.0, f64::max);
    (worst, trees.len())
}

/// Checks all conditions up to `order` to round-off; returns how many there were.
fn assert_order<const S: usize>(a: &[[f64; S]; S], w: &[f64; S], order: usize) -> usize {
    let mut count = 0;
    for (n, trees) in trees_by_order(order).iter().enumerate() {
        for tree in trees {
            let r = residual(a, w, tree, 1.0);
            assert!(
                r.abs() < 1e-14,
                "order {} tree {tree:?}: residual {r:e}",
                n + 1
            );
            count += 1;
        }
    }
    count
}

fn assert_consistent_explicit<const S: usize>(tab: &ButcherTableau<S>) {
    for (i, row) in tab.a.iter().enumerate() {
        assert!(
            row[i..].iter().all(|x| *x == 0.0),
            "row {i} is not explicit"
        );
        let sum: f64 = row.iter().sum();
        assert!(
            (sum - tab.c[i]).abs() < 1e-15,
            "row {i}: Σ a = {sum} ≠ c = {}",
            tab.c[i]
        );
    }
}

#[test]
fn rooted_tree_counts_match_a000081() {
    let counts: Vec<usize> = trees_by_order(6).iter().map(Vec::len).collect();
    assert_eq!(counts, [1, 1, 2, 4, 9, 20]);
}

#[test]
fn tableaux_are_explicit_with_row_sums_equal_to_nodes() {
    assert_consistent_explicit(&RK4);
    assert_consistent_explicit(&DOPRI5);
}

#[test]
fn rk4_has_order_4_exactly() {
    assert_eq!(assert_order(&RK4.a, &RK4.b, 4), 8);
    let (r5, n5) = worst(&RK4.a, &RK4.b, 5);
    assert_eq!(n5, 9);
    assert!(
        r5 > 1e-3,
        "RK4 satisfies all order-5 conditions? worst {r5:e}"
    );
}

#[test]
fn dopri5_solution_weights_have_order_5_exactly() {
    assert_eq!(assert_order(&DOPRI5.a, &DOPRI5.b, 5), 17);
    let (r6, n6) = worst(&DOPRI5.a, &DOPRI5.b, 6);
    assert_eq!(n6, 20);
    assert!(
        r6 > 1e-4,
        "DOPRI5 satisfies all order-6 conditions? worst {r6:e}"
    );
}

#[test]
fn dopri5_embedded_weights_have_order_4_exactly() {
    assert_eq!(assert_order(&DOPRI5.a, &DOPRI5_B_HAT, 4), 8);
    let (r5, _) = worst(&DOPRI5.a, &DOPRI5_B_HAT, 5);
    assert!(
        r5 > 1e-4,
        "b̂ satisfies all order-5 conditions? worst {r5:e}"
    );
}

#[test]
fn dopri5_is_first_same_as_last_and_error_weights_are_b_minus_b_hat() {
    assert_eq!(
        DOPRI5.a[6], DOPRI5.b,
        "last row of A must equal b bit for bit"
    );
    assert_eq!(DOPRI5.c[6], 1.0);
    for i in 0..7 {
        let diff = DOPRI5.b[i] - DOPRI5_B_HAT[i];
        assert!(
            (DOPRI5_E[i] - diff).abs() < 1e-16,
            "e[{i}] = {} ≠ {diff}",
            DOPRI5_E[i]
        );
    }
    let b_sum: f64 = DOPRI5.b.iter().sum();
    let e_sum: f64 = DOPRI5_E.iter().sum();
    assert!((b_sum - 1.0).abs() < 1e-15 && e_sum.abs() < 1e-16);
}

/// The weights `b_i(θ)` of the continuous extension, read off Hairer's formula
/// `u = r1 + θ (r2 + θ' (r3 + θ (r4 + θ' r5)))` with `r2 = h Σ b_i k_i`,
/// `r3 = h k_1 − r2`, `r4 = r2 − h k_7 − r3`, `r5 = h Σ d_i k_i`.
fn dense_weights(theta: f64) -> [f64; 7] {
    let theta1 = 1.0 - theta;
    std::array::from_fn(|i| {
        let first = if i == 0 { 1.0 } else { 0.0 };
        let last = if i == 6 { 1.0 } else { 0.0 };
        let b = DOPRI5.b[i];
        let r3 = first - b;
        let r4 = b - last - r3;
        theta * (b + theta1 * (r3 + theta * (r4 + theta1 * DOPRI5_DENSE[i])))
    })
}

#[test]
fn dopri5_dense_output_has_order_4_for_all_theta() {
    // Order q of a continuous extension: Σ b_i(θ) Φ_i(τ) = θ^|τ| / γ(τ), |τ| ≤ q.
    let trees = trees_by_order(5);
    let mut worst5: f64 = 0.0;
    for step in 1..10 {
        let theta = step as f64 / 10.0;
        let w = dense_weights(theta);
        for tree in trees[..4].iter().flatten() {
            let scale = theta.powi(tree.order() as i32);
            let r = residual(&DOPRI5.a, &w, tree, scale);
            assert!(
                r.abs() < 1e-14,
                "θ = {theta}, tree {tree:?}: residual {r:e}"
            );
        }
        for tree in &trees[4] {
            worst5 = worst5.max(residual(&DOPRI5.a, &w, tree, theta.powi(5)).abs());
        }
    }
    assert!(worst5 > 1e-5, "dense output of order 5? worst {worst5:e}");
    for (i, (w, b)) in dense_weights(1.0).iter().zip(&DOPRI5.b).enumerate() {
        assert!((w - b).abs() < 1e-15, "b_{i}(1) = {w} ≠ b_{i} = {b}");
    }
}
