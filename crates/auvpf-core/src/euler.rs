//! zyx Euler angles (roll φ, pitch θ, yaw ψ) and the 6-DOF kinematics η̇ = J(η)ν
//! (Fossen 2021, §2.2.1; SPEC §17), SNAME axes: earth x north/forward, y east/starboard,
//! z down; body x forward, y starboard, z down.
//!
//! J(η) = diag(R(Θ), T(Θ)) with
//! - R = R_z(ψ) R_y(θ) R_x(φ): the body-to-earth rotation of the linear velocity,
//! - T: the Euler-angle rates from the body rates, φ̇ = p + (q sφ + r cφ) tθ,
//!   θ̇ = q cφ − r sφ, ψ̇ = (q sφ + r cφ)/cθ, singular at θ = ±90°.
//!
//! With φ = ψ = 0 and v = p = r = 0 the terms of R and T multiply exact ones and zeros,
//! so ẋ, ż, θ̇ are bit for bit the vertical-plane kinematics of Eq. (1).

/// The sines and cosines of the three Euler angles, evaluated once per state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    /// sin φ.
    pub s_phi: f64,
    /// cos φ.
    pub c_phi: f64,
    /// sin θ.
    pub s_theta: f64,
    /// cos θ.
    pub c_theta: f64,
    /// sin ψ.
    pub s_psi: f64,
    /// cos ψ.
    pub c_psi: f64,
}

impl EulerTrig {
    /// The trigonometry of (φ, θ, ψ), rad.
    #[inline]
    pub fn new(phi: f64, theta: f64, psi: f64) -> Self {
        let (s_phi, c_phi) = crate::elementary::sin_cos(phi);
        let (s_theta, c_theta) = crate::elementary::sin_cos(theta);
        let (s_psi, c_psi) = crate::elementary::sin_cos(psi);
        Self {
            s_phi,
            c_phi,
            s_theta,
            c_theta,
            s_psi,
            c_psi,
        }
    }

    /// R(Θ) = R_z(ψ) R_y(θ) R_x(φ), body → earth, row-major.
    #[inline]
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        let Self {
            s_phi: sf,
            c_phi: cf,
            s_theta: st,
            c_theta: ct,
            s_psi: sp,
            c_psi: cp,
        } = *self;
        [
            [cp * ct, cp * st * sf - sp * cf, sp * sf + cp * cf * st],
            [sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf],
            [-st, ct * sf, ct * cf],
        ]
    }

    /// Earth-frame velocity ṗ = R(Θ) v for a body-frame velocity `v_body` = (u, v, w), m/s.
    #[inline]
    pub fn to_earth(&self, v_body: [f64; 3]) -> [f64; 3] {
        let r = self.rotation();
        let [u, v, w] = v_body;
        core::array::from_fn(|i| r[i][0] * u + r[i][1] * v + r[i][2] * w)
    }

    /// Body-frame velocity Rᵀ(Θ) v for an earth-frame velocity `v_earth`, m/s.
    #[inline]
    pub fn to_body(&self, v_earth: [f64; 3]) -> [f64; 3] {
        let r = self.rotation();
        let [x, y, z] = v_earth;
        core::array::from_fn(|j| r[0][j] * x + r[1][j] * y + r[2][j] * z)
    }

    /// Euler-angle rates (φ̇, θ̇, ψ̇), rad/s, for body rates (p, q, r): T(Θ)(p, q, r).
    /// Finite for |θ| < 90°; the plant refuses states beyond 80° (SPEC §17).
    #[inline]
    pub fn angle_rates(&self, p: f64, q: f64, r: f64) -> [f64; 3] {
        let Self {
            s_phi: sf,
            c_phi: cf,
            s_theta: st,
            c_theta: ct,
            ..
        } = *self;
        let turn = q * sf + r * cf;
        [p + turn * st / ct, q * cf - r * sf, turn / ct]
    }
}

/// η̇ = J(η)ν: (ẋ, ẏ, ż, φ̇, θ̇, ψ̇) for body velocities ν = (u, v, w, p, q, r) at the
/// attitude whose trigonometry is `trig`.
#[inline]
pub fn kinematics(trig: &EulerTrig, nu: &[f64; 6]) -> [f64; 6] {
    let [u, v, w, p, q, r] = *nu;
    let [xd, yd, zd] = trig.to_earth([u, v, w]);
    let [phid, thetad, psid] = trig.angle_rates(p, q, r);
    [xd, yd, zd, phid, thetad, psid]
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops read like the matrix algebra
mod tests {
    use super::*;

    fn matmul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
    }

    #[test]
    fn rotation_is_rz_ry_rx_and_orthonormal() {
        let (phi, theta, psi) = (0.3f64, -0.2f64, 2.1f64);
        let t = EulerTrig::new(phi, theta, psi);
        let (sf, cf, st, ct, sp, cp) = (
            phi.sin(),
            phi.cos(),
            theta.sin(),
            theta.cos(),
            psi.sin(),
            psi.cos(),
        );
        let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
        let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
        let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
        let want = matmul(&rz, &matmul(&ry, &rx));
        let r = t.rotation();
        for i in 0..3 {
            for j in 0..3 {
                assert!((r[i][j] - want[i][j]).abs() < 1e-15, "R[{i}][{j}]");
                let dot: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        let v = [1.2, -0.3, 0.7];
        let back = t.to_body(t.to_earth(v));
        for k in 0..3 {
            assert!((back[k] - v[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn angle_rates_are_the_derivative_of_the_attitude() {
        // Integrate Θ̇ = T(Θ)ω over a short time and compare R(Θ(t+h)) with R(Θ(t))·exp(S(ω)h).
        let (phi, theta, psi) = (0.2, 0.4, -1.0);
        let (p, q, r) = (0.05, -0.03, 0.08);
        let h = 1e-6;
        let t0 = EulerTrig::new(phi, theta, psi);
        let [dphi, dtheta, dpsi] = t0.angle_rates(p, q, r);
        let t1 = EulerTrig::new(phi + h * dphi, theta + h * dtheta, psi + h * dpsi);
        // Ṙ = R S(ω): compare the finite difference of R with R S(ω).
        let (r0, r1) = (t0.rotation(), t1.rotation());
        let s = [[0.0, -r, q], [r, 0.0, -p], [-q, p, 0.0]];
        let rs = matmul(&r0, &s);
        for i in 0..3 {
            for j in 0..3 {
                let fd = (r1[i][j] - r0[i][j]) / h;
                assert!(
                    (fd - rs[i][j]).abs() < 1e-6,
                    "Ṙ[{i}][{j}] {fd} vs {}",
                    rs[i][j]
                );
            }
        }
    }

    #[test]
    fn vertical_plane_is_eq1_bit_for_bit() {
        let theta = -0.123_456f64;
        let (u, w, q) = (1.5, -0.08, 0.01);
        let eta = kinematics(&EulerTrig::new(0.0, theta, 0.0), &[u, 0.0, w, 0.0, q, 0.0]);
        let (xd, zd) = crate::model::kinematics(theta, u, w);
        assert_eq!(eta[0].to_bits(), xd.to_bits());
        assert_eq!(eta[2].to_bits(), zd.to_bits());
        assert_eq!(eta[4].to_bits(), q.to_bits());
        assert_eq!((eta[1], eta[3], eta[5]), (0.0, 0.0, 0.0));
    }
}
