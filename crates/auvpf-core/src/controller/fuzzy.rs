//! The fuzzy switching function Φ(a, b) of the fuzzy sliding-mode baseline (SPEC §6).
//!
//! Part of the *reconstruction* of the paper's Controller 3 (fuzzy SMC after its
//! ref. \[17\]); the paper does not print the law, this follows SPEC §6.
//!
//! - Inputs a (normalised σ) and b (normalised σ̇) are clipped to [−1, 1].
//! - Seven triangular sets NB NM NS ZE PS PM PB, indexed i = −3…3, centre c_i = i/3,
//!   half-width 1/3: μ_i(x) = max(0, 1 − 3|x − c_i|). They form a partition of unity.
//! - Rule (i, j): output index −(i + j) clipped to [−3, 3], output value c_ij = index/3.
//! - Product inference and centre-of-sets defuzzification:
//!   Φ(a, b) = Σ μ_i(a) μ_j(b) c_ij / Σ μ_i(a) μ_j(b).
//!
//! Because the sets are a partition of unity, Φ is the bilinear interpolation of the rule
//! table on the 1/3-grid: Φ(a, b) = −(a + b) wherever no active rule is clipped (e.g.
//! |a|, |b| ≤ 1/3), and Φ = ∓1 when a + b ≥ 4/3 or ≤ −4/3.
//!
//! NOTE (sign): the rule table is the classic fuzzy-SMC table whose output *is* the
//! corrective action, so Φ ≈ −sat(a + b) behaves like **−sign(σ)**, not like sign(σ).
//! [`FuzzySmc`](super::FuzzySmc) therefore adds +η Φ; see its module doc.

use crate::saturation::clip;

/// Largest set index: sets are i = −3…3 (NB … PB).
const N: i32 = 3;

/// Centre c_i = i/3 of set i (NB = −3 … PB = 3), dimensionless.
fn centre(i: i32) -> f64 {
    f64::from(i) / f64::from(N)
}

/// Triangular membership μ_i(x) with half-width 1/3.
fn membership(i: i32, x: f64) -> f64 {
    (1.0 - f64::from(N) * (x - centre(i)).abs()).max(0.0)
}

/// Consequent of rule (i, j): index −(i + j) clipped to [−3, 3], mapped to [−1, 1].
fn rule_output(i: i32, j: i32) -> f64 {
    centre((-(i + j)).clamp(-N, N))
}

/// Φ(a, b) ∈ [−1, 1]: the fuzzy switching function (dimensionless), with
/// Φ(a, b) = Φ(clip(a), clip(b)), Φ(−a, −b) = −Φ(a, b), non-increasing in a and in b.
/// A NaN input counts as 0 (as in [`clip`]).
pub fn fuzzy_switch(a: f64, b: f64) -> f64 {
    let (a, b) = (clip(a, 1.0), clip(b, 1.0));
    let (mut num, mut den) = (0.0, 0.0);
    for i in -N..=N {
        let mu_a = membership(i, a);
        for j in -N..=N {
            let weight = mu_a * membership(j, b);
            num += weight * rule_output(i, j);
            den += weight;
        }
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const EPS: f64 = 1e-12;

    #[test]
    fn memberships_are_a_partition_of_unity() {
        for k in 0..=600 {
            let x = -1.0 + f64::from(k) / 300.0;
            let sum: f64 = (-N..=N).map(|i| membership(i, x)).sum();
            assert!((sum - 1.0).abs() < EPS, "x = {x}: Σμ = {sum}");
        }
        assert_eq!(membership(0, 0.0), 1.0);
        assert_eq!(membership(-3, -1.0), 1.0);
        assert_eq!(membership(1, 0.0), 0.0);
    }

    #[test]
    fn rule_table_corners_and_diagonal() {
        assert_eq!(rule_output(3, 3), -1.0);
        assert_eq!(rule_output(-3, -3), 1.0);
        assert_eq!(rule_output(3, -3), 0.0);
        assert_eq!(rule_output(1, 0), -1.0 / 3.0);
        assert_eq!(rule_output(2, 2), -1.0);
    }

    #[test]
    fn hand_computed_values() {
        assert_eq!(fuzzy_switch(0.0, 0.0), 0.0);
        // a = 1/3 is exactly PS: −1/3.
        assert!((fuzzy_switch(1.0 / 3.0, 0.0) + 1.0 / 3.0).abs() < EPS);
        // a = 0.5: μ_PS = μ_PM = 0.5; b = 0 is ZE ⇒ −(0.5·1/3 + 0.5·2/3) = −0.5.
        assert!((fuzzy_switch(0.5, 0.0) + 0.5).abs() < EPS);
        // a = b = 0.5: rules (1,1) → −2/3, (1,2), (2,1), (2,2) → −1 (the last clipped
        // from −4/3); each weight 1/4 ⇒ −(2/3 + 3)/4 = −11/12.
        assert!((fuzzy_switch(0.5, 0.5) + 11.0 / 12.0).abs() < EPS);
        // a = −0.8: μ_NB = 0.4, μ_NM = 0.6; b = 1 is PB ⇒ 0.4·0 + 0.6·(−1/3) = −0.2.
        assert!((fuzzy_switch(-0.8, 1.0) + 0.2).abs() < EPS);
        assert_eq!(fuzzy_switch(1.0, 1.0), -1.0);
        assert_eq!(fuzzy_switch(-1.0, -1.0), 1.0);
        assert_eq!(fuzzy_switch(1.0, -1.0), 0.0);
        assert_eq!(fuzzy_switch(-1.0, 0.0), 1.0);
    }

    #[test]
    fn saturates_outside_unit_square_and_ignores_nan() {
        assert_eq!(fuzzy_switch(5.0, 0.0), fuzzy_switch(1.0, 0.0));
        assert_eq!(fuzzy_switch(0.2, -1e300), fuzzy_switch(0.2, -1.0));
        assert_eq!(fuzzy_switch(f64::INFINITY, f64::NEG_INFINITY), 0.0);
        assert_eq!(fuzzy_switch(f64::NAN, 0.4), fuzzy_switch(0.0, 0.4));
    }

    proptest! {
        #[test]
        fn odd_symmetric(a in -2.0f64..2.0, b in -2.0f64..2.0) {
            prop_assert!((fuzzy_switch(-a, -b) + fuzzy_switch(a, b)).abs() < EPS);
        }

        #[test]
        fn bounded_by_one(a in -1e6f64..1e6, b in -1e6f64..1e6) {
            prop_assert!(fuzzy_switch(a, b).abs() <= 1.0);
        }

        #[test]
        fn clipped_inputs(a in -10.0f64..10.0, b in -10.0f64..10.0) {
            let clipped = fuzzy_switch(a.clamp(-1.0, 1.0), b.clamp(-1.0, 1.0));
            prop_assert_eq!(fuzzy_switch(a, b), clipped);
        }

        #[test]
        fn non_increasing_in_each_input(
            a in -1.5f64..1.5, b in -1.5f64..1.5, da in 0.0f64..1.0, db in 0.0f64..1.0,
        ) {
            prop_assert!(fuzzy_switch(a + da, b) <= fuzzy_switch(a, b) + EPS);
            prop_assert!(fuzzy_switch(a, b + db) <= fuzzy_switch(a, b) + EPS);
        }

        #[test]
        fn minus_sum_near_the_origin(a in -1.0f64 / 3.0..1.0 / 3.0, b in -1.0f64 / 3.0..1.0 / 3.0) {
            prop_assert!((fuzzy_switch(a, b) + (a + b)).abs() < EPS);
        }

        #[test]
        fn acts_like_minus_sign(a in 0.0f64..1.0, b in 0.0f64..1.0) {
            prop_assert!(fuzzy_switch(a, b) <= 0.0);
            prop_assert!(fuzzy_switch(-a, -b) >= 0.0);
        }
    }
}
