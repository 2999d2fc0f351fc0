//! Earth and body axes of the vertical plane (SPEC §1–2): earth x forward, z **down**,
//! θ nose-up, η̇ = R(θ)ν with R(θ) = [[cosθ, sinθ], [−sinθ, cosθ]].

/// An earth-frame vector (x forward, z down) in body axes: Rᵀ(θ)·(a_x, a_z) =
/// (a_x cosθ − a_z sinθ, a_x sinθ + a_z cosθ), given (sin θ, cos θ). For a velocity it
/// is the body-frame (u, w) of an earth-frame (ẋ, ż); for a force (X, Z) of (F_x, F_z).
#[inline]
pub fn earth_to_body((sin, cos): (f64, f64), (ax, az): (f64, f64)) -> (f64, f64) {
    (ax * cos - az * sin, ax * sin + az * cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_to_body_inverts_the_kinematics() {
        // ẋ = u cosθ + w sinθ, ż = −u sinθ + w cosθ (SPEC §2): mapping (ẋ, ż) back
        // gives (u, w).
        let (u, w, theta) = (1.5, -0.2, 0.3f64);
        let (s, c) = theta.sin_cos();
        let (xd, zd) = (u * c + w * s, -u * s + w * c);
        let (ub, wb) = earth_to_body((s, c), (xd, zd));
        assert!((ub - u).abs() < 1e-15 && (wb - w).abs() < 1e-15);
        // Nose-up pitch: a horizontal earth vector gains a positive (downward) body w
        // component, an upward one (−z) a positive u component.
        let (_, wb) = earth_to_body((s, c), (1.0, 0.0));
        assert!(wb > 0.0);
        let (ub, _) = earth_to_body((s, c), (0.0, -1.0));
        assert!(ub > 0.0);
    }
}
