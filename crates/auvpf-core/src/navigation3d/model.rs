//! The 3-D navigator's prediction: the nominal 6-DOF REMUS 100 (SPEC §17, the
//! controller's own [`Remus100SixDof`] coefficients) with the applied propeller and fins
//! held, in an irrotational current V_c (earth axes) as the simulator's plant (Fossen
//! 2021, Property 8.1): ν is over ground, the hydrodynamics see ν_r = ν − (Rᵀ(Θ)V_c, 0),
//!
//!   f(x, a) = (J(η)ν, M⁻¹τ(ν_r, Θ, a) − (ω × Rᵀ(Θ)V_c, 0) + d),
//!
//! d the lumped accelerations the nominal model misses (the ESOs' extended states, in
//! body axes), and the analytic Jacobian A = ∂f/∂(η, ν, V_c, d) (12 × 21: the bias
//! states are random walks the dynamics never read). It is differentiated by hand term by term from
//! SPEC §17's force listing (d(x|x|)/dx = 2|x|), from J(η) = diag(R(Θ), T(Θ)) (Fossen
//! 2021 §2.2.1) and through ν_r by the chain rule; a test holds it against central
//! differences of the rate.

use crate::error::ParamError;
use crate::euler::{kinematics, EulerTrig};
use crate::remus100_6dof::{Fins, Remus100SixDof, Remus100SixDofDynamics};

/// The vehicle states' count (η, ν): the rows of the Jacobian.
pub(crate) const NV: usize = 12;

/// The Jacobian's columns: η, ν, the current (V_x, V_y, V_z), then the lumped
/// accelerations (d_u, d_v, d_w, d_p, d_q, d_r).
pub(crate) const NJ: usize = NV + 9;

/// The nominal model: the prepared dynamics and the constant sums the Jacobian needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Model {
    dynamics: Remus100SixDofDynamics,
    /// M⁻¹, 6 × 6 in the order of ν.
    inv: [[f64; 6]; 6],
    /// m z_g, kg·m.
    mzg: f64,
    /// W − B, N.
    wb: f64,
    /// z_g W, N·m.
    zgw: f64,
    /// X_wq − m, X_vr + m, Y_wp + m, Y_ur − m, Z_uq + m, Z_vp − m.
    added: [f64; 6],
    /// I_zz − I_yy, M_rp − (I_xx − I_zz), N_pq − (I_yy − I_xx).
    inertia: [f64; 3],
}

impl Model {
    /// The model of `c` (refuses a singular mass matrix, naming the coefficient).
    pub(crate) fn new(c: &Remus100SixDof) -> Result<Self, ParamError> {
        let dynamics = c.dynamics()?;
        let m = c.mass();
        Ok(Self {
            inv: dynamics.inverse_mass_matrix(),
            dynamics,
            mzg: m * c.z_g,
            wb: c.W - c.B,
            zgw: c.z_g * c.W,
            added: [
                c.X_wq - m,
                c.X_vr + m,
                c.Y_wp + m,
                c.Y_ur - m,
                c.Z_uq + m,
                c.Z_vp - m,
            ],
            inertia: [
                c.I_zz - c.I_yy,
                c.M_rp - (c.I_xx - c.I_zz),
                c.N_pq - (c.I_yy - c.I_xx),
            ],
        })
    }

    /// f(x, a) = (η̇, ν̇) of the vehicle states `v` = (x, y, z, φ, θ, ψ, u, v, w, p, q, r)
    /// (m, rad, m/s, rad/s) in the current `current` (V_x, V_y, V_z m/s, earth axes) with
    /// the lumped accelerations `d` (m/s², rad/s², body axes) and propeller and fins `a`;
    /// with `jacobian`, also writes A = ∂f/∂(v, current, d) into it (row = rate, column =
    /// state). With a current of exact zeros ν_r is ν bit for bit.
    #[inline]
    pub(crate) fn rate(
        &self,
        v: &[f64; NV],
        current: &[f64; 3],
        d: &[f64; 6],
        a: &Fins,
        jacobian: Option<&mut [[f64; NJ]; NV]>,
    ) -> [f64; NV] {
        let trig = EulerTrig::new(v[3], v[4], v[5]);
        let nu = [v[6], v[7], v[8], v[9], v[10], v[11]];
        let eta_dot = kinematics(&trig, &nu);
        let c = trig.to_body(*current);
        let nu_r = [
            nu[0] - c[0],
            nu[1] - c[1],
            nu[2] - c[2],
            nu[3],
            nu[4],
            nu[5],
        ];
        let accel = self.dynamics.accel(&nu_r, &trig, a);
        let (p, q, r) = (nu[3], nu[4], nu[5]);
        // −ω × c, as the plant.
        let dc = [
            r * c[1] - q * c[2],
            p * c[2] - r * c[0],
            q * c[0] - p * c[1],
        ];
        if let Some(j) = jacobian {
            *j = [[0.0; NJ]; NV];
            let d = self.kinematics_jacobian(&trig, &nu, j);
            self.dynamics_jacobian(&trig, &nu_r, a, j);
            // Through ν_r = ν − (c, 0): ∂a/∂c = −∂a/∂(u, v, w) (columns 6–8 so far hold
            // ∂a/∂ν_r). ∂c/∂Θ = (∂R/∂Θ)ᵀ V_c, ∂c/∂V_c = Rᵀ.
            let rot = trig.rotation();
            let dc_dtheta: [[f64; 3]; 3] = core::array::from_fn(|i| {
                core::array::from_fn(|k| (0..3).map(|l| d[k][l][i] * current[l]).sum())
            });
            // ∂(−ω × c)/∂c.
            let cross = [[0.0, r, -q], [-r, 0.0, p], [q, -p, 0.0]];
            for row in 0..6 {
                let a_lin = [j[6 + row][6], j[6 + row][7], j[6 + row][8]];
                // The row's sensitivity to c: −∂a/∂ν_r (+ the cross term for u, v, w).
                let s: [f64; 3] =
                    core::array::from_fn(|i| -a_lin[i] + if row < 3 { cross[row][i] } else { 0.0 });
                for k in 0..3 {
                    j[6 + row][3 + k] += (0..3).map(|i| s[i] * dc_dtheta[i][k]).sum::<f64>();
                    j[6 + row][NV + k] = (0..3).map(|i| s[i] * rot[k][i]).sum();
                }
            }
            // ∂(−ω × c)/∂ω.
            j[6][10] -= c[2];
            j[6][11] += c[1];
            j[7][9] += c[2];
            j[7][11] -= c[0];
            j[8][9] -= c[1];
            j[8][10] += c[0];
            for (i, row) in j[6..].iter_mut().enumerate() {
                row[NV + 3 + i] = 1.0;
            }
        }
        core::array::from_fn(|i| match i {
            0..6 => eta_dot[i],
            6..9 => accel[i - 6] + dc[i - 6] + d[i - 6],
            _ => accel[i - 6] + d[i - 6],
        })
    }

    /// Rows 0–5 of A: ∂(J(η)ν)/∂(Θ, ν) (the position does not enter); returns
    /// (∂R/∂φ, ∂R/∂θ, ∂R/∂ψ).
    fn kinematics_jacobian(
        &self,
        t: &EulerTrig,
        nu: &[f64; 6],
        j: &mut [[f64; NJ]; NV],
    ) -> [[[f64; 3]; 3]; 3] {
        let EulerTrig {
            s_phi: sf,
            c_phi: cf,
            s_theta: st,
            c_theta: ct,
            s_psi: sp,
            c_psi: cp,
        } = *t;
        let [u, v, w, _, q, r] = *nu;
        let rot = t.rotation();
        // ∂R/∂φ, ∂R/∂θ, ∂R/∂ψ of R = R_z(ψ) R_y(θ) R_x(φ).
        let d_phi = [
            [0.0, cp * st * cf + sp * sf, sp * cf - cp * sf * st],
            [0.0, -cp * sf + cf * st * sp, -cp * cf - st * sp * sf],
            [0.0, ct * cf, -ct * sf],
        ];
        let d_theta = [
            [-cp * st, cp * ct * sf, cp * cf * ct],
            [-sp * st, sf * ct * sp, ct * sp * cf],
            [-ct, -st * sf, -st * cf],
        ];
        let d_psi = [
            [-rot[1][0], -rot[1][1], -rot[1][2]],
            [rot[0][0], rot[0][1], rot[0][2]],
            [0.0, 0.0, 0.0],
        ];
        let lin = [u, v, w];
        let dot = |m: &[[f64; 3]; 3], i: usize| (0..3).map(|k| m[i][k] * lin[k]).sum::<f64>();
        for i in 0..3 {
            j[i][3] = dot(&d_phi, i);
            j[i][4] = dot(&d_theta, i);
            j[i][5] = dot(&d_psi, i);
            j[i][6..9].copy_from_slice(&rot[i]);
        }
        // φ̇ = p + (q sφ + r cφ) tθ, θ̇ = q cφ − r sφ, ψ̇ = (q sφ + r cφ)/cθ.
        let (turn, turn_phi) = (q * sf + r * cf, q * cf - r * sf);
        let (tt, sec) = (st / ct, 1.0 / ct);
        j[3][3] = turn_phi * tt;
        j[3][4] = turn * sec * sec;
        j[3][9] = 1.0;
        j[3][10] = sf * tt;
        j[3][11] = cf * tt;
        j[4][3] = -q * sf - r * cf;
        j[4][10] = cf;
        j[4][11] = -sf;
        j[5][3] = turn_phi * sec;
        j[5][4] = turn * st * sec * sec;
        j[5][10] = sf * sec;
        j[5][11] = cf * sec;
        [d_phi, d_theta, d_psi]
    }

    /// Rows 6–11 of A: M⁻¹ ∂τ/∂(φ, θ, ν) of SPEC §17's listing at `nu` (= ν_r).
    fn dynamics_jacobian(&self, t: &EulerTrig, nu: &[f64; 6], a: &Fins, j: &mut [[f64; NJ]; NV]) {
        let c = self.dynamics.coefficients();
        let [u, v, w, p, q, r] = *nu;
        let (sf, cf, st, ct) = (t.s_phi, t.c_phi, t.s_theta, t.c_theta);
        let [xwq, xvr, ywp, yur, zuq, zvp] = self.added;
        let [izz_iyy, mrp, npq] = self.inertia;
        let (mzg, wb, zgw) = (self.mzg, self.wb, self.zgw);
        let (ds, dr) = (a.delta_s, a.delta_r);
        let abs2 = |x: f64| 2.0 * x.abs();
        // ∂τ_i/∂(φ, θ, u, v, w, p, q, r), τ = (X, Y, Z, K, M, N).
        let d: [[f64; 8]; 6] = [
            [
                0.0,
                -wb * ct,
                c.X_uu * abs2(u),
                xvr * r,
                xwq * q,
                -mzg * r,
                xwq * w + 2.0 * c.X_qq * q,
                xvr * v + 2.0 * c.X_rr * r - mzg * p,
            ],
            [
                wb * ct * cf,
                -wb * st * sf,
                c.Y_uv * v + yur * r + 2.0 * c.Y_uudelta_r * u * dr,
                c.Y_vv * abs2(v) + c.Y_uv * u,
                ywp * p,
                ywp * w + c.Y_pq * q,
                -mzg * r + c.Y_pq * p,
                c.Y_rr * abs2(r) + yur * u - mzg * q,
            ],
            [
                -wb * ct * sf,
                -wb * st * cf,
                c.Z_uw * w + zuq * q + 2.0 * c.Z_uudelta_s * u * ds,
                zvp * p,
                c.Z_ww * abs2(w) + c.Z_uw * u,
                zvp * v + 2.0 * mzg * p + c.Z_rp * r,
                c.Z_qq * abs2(q) + zuq * u + 2.0 * mzg * q,
                c.Z_rp * p,
            ],
            [
                -zgw * ct * cf,
                zgw * st * sf,
                mzg * r,
                0.0,
                -mzg * p,
                c.K_pp * abs2(p) - mzg * w,
                -izz_iyy * r,
                -izz_iyy * q + mzg * u,
            ],
            [
                0.0,
                -zgw * ct,
                c.M_uq * q + c.M_uw * w + 2.0 * c.M_uudelta_s * u * ds,
                mzg * r + c.M_vp * p,
                c.M_ww * abs2(w) - mzg * q + c.M_uw * u,
                mrp * r + c.M_vp * v,
                c.M_qq * abs2(q) - mzg * w + c.M_uq * u,
                mrp * p + mzg * v,
            ],
            [
                0.0,
                0.0,
                c.N_uv * v + c.N_ur * r + 2.0 * c.N_uudelta_r * u * dr,
                c.N_vv * abs2(v) + c.N_uv * u,
                c.N_wp * p,
                npq * q + c.N_wp * w,
                npq * p,
                c.N_rr * abs2(r) + c.N_ur * u,
            ],
        ];
        // Columns of the state: φ, θ, then u … r.
        const COLUMNS: [usize; 8] = [3, 4, 6, 7, 8, 9, 10, 11];
        for i in 0..6 {
            for (k, &col) in COLUMNS.iter().enumerate() {
                j[6 + i][col] = (0..6).map(|l| self.inv[i][l] * d[l][k]).sum();
            }
        }
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops read like the matrix algebra
mod tests {
    use super::*;

    /// A state well away from any symmetry: every term of the listing matters.
    const STATE: [f64; NV] = [
        3.0, -2.0, 11.0, 0.12, -0.21, 2.3, 1.45, -0.11, 0.08, 0.07, -0.05, 0.09,
    ];

    #[test]
    fn jacobian_matches_central_differences() {
        let model = Model::new(&Remus100SixDof::PRESTERO).unwrap();
        let fins = Fins {
            n: 120.0,
            delta_s: 0.07,
            delta_r: -0.12,
        };
        let currents = [[0.0; 3], [0.21, -0.33, 0.04]];
        let d = [0.1, -0.2, 0.05, 0.3, -0.02, 0.04];
        for (state, current) in [STATE, STATE.map(|v| -v)]
            .into_iter()
            .flat_map(|s| currents.map(|c| (s, c)))
        {
            let mut a = [[0.0; NJ]; NV];
            model.rate(&state, &current, &d, &fins, Some(&mut a));
            for col in 0..NJ {
                let h = 1e-6;
                let (mut plus, mut minus) = ((state, current, d), (state, current, d));
                if col < NV {
                    plus.0[col] += h;
                    minus.0[col] -= h;
                } else if col < NV + 3 {
                    plus.1[col - NV] += h;
                    minus.1[col - NV] -= h;
                } else {
                    plus.2[col - NV - 3] += h;
                    minus.2[col - NV - 3] -= h;
                }
                let (fp, fm) = (
                    model.rate(&plus.0, &plus.1, &plus.2, &fins, None),
                    model.rate(&minus.0, &minus.1, &minus.2, &fins, None),
                );
                for row in 0..NV {
                    let numeric = (fp[row] - fm[row]) / (2.0 * h);
                    // Central differences err by O(h²·f''') ≈ 1e-12 plus rounding
                    // ε·|f|/h ≈ 1e-9 for |f| ≲ 10.
                    let tol = 1e-7 * (1.0 + numeric.abs());
                    assert!(
                        (a[row][col] - numeric).abs() < tol,
                        "A[{row}][{col}] = {} vs central difference {numeric}",
                        a[row][col]
                    );
                }
            }
        }
    }

    #[test]
    fn rate_is_the_plant_model() {
        let c = Remus100SixDof::PRESTERO;
        let model = Model::new(&c).unwrap();
        let d = c.dynamics().unwrap();
        let fins = Fins {
            n: 100.0,
            delta_s: 0.03,
            delta_r: 0.02,
        };
        let f = model.rate(&STATE, &[0.0; 3], &[0.0; 6], &fins, None);
        let trig = EulerTrig::new(STATE[3], STATE[4], STATE[5]);
        let nu = [STATE[6], STATE[7], STATE[8], STATE[9], STATE[10], STATE[11]];
        assert_eq!(f[..6], kinematics(&trig, &nu));
        assert_eq!(f[6..], d.accel(&nu, &trig, &fins));
    }
}
