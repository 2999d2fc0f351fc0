//! The 3-D navigator's prediction: the nominal 6-DOF REMUS 100 (SPEC §17, the
//! controller's own [`Remus100SixDof`] coefficients) with the applied propeller and fins
//! held, its rate f(x, a) = (J(η)ν, M⁻¹τ(ν, η, a)) and the analytic Jacobian
//! A = ∂f/∂(η, ν) (12 × 12: the bias states are random walks the dynamics never read).
//!
//! The Jacobian is differentiated by hand term by term from SPEC §17's force listing
//! (d(x|x|)/dx = 2|x|) and from J(η) = diag(R(Θ), T(Θ)) (Fossen 2021 §2.2.1); a test
//! holds it against central differences of the rate.

use crate::error::ParamError;
use crate::euler::{kinematics, EulerTrig};
use crate::remus100_6dof::{Fins, Remus100SixDof, Remus100SixDofDynamics};

/// The vehicle states' count (η, ν): the rows and columns of the Jacobian.
pub(crate) const NV: usize = 12;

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
    /// (m, rad, m/s, rad/s) with propeller and fins `a`; with `jacobian`, also writes
    /// A = ∂f/∂v into it (row = rate, column = state).
    #[inline]
    pub(crate) fn rate(
        &self,
        v: &[f64; NV],
        a: &Fins,
        jacobian: Option<&mut [[f64; NV]; NV]>,
    ) -> [f64; NV] {
        let trig = EulerTrig::new(v[3], v[4], v[5]);
        let nu = [v[6], v[7], v[8], v[9], v[10], v[11]];
        let eta_dot = kinematics(&trig, &nu);
        let nu_dot = self.dynamics.accel(&nu, &trig, a);
        if let Some(j) = jacobian {
            *j = [[0.0; NV]; NV];
            self.kinematics_jacobian(&trig, &nu, j);
            self.dynamics_jacobian(&trig, &nu, a, j);
        }
        core::array::from_fn(|i| if i < 6 { eta_dot[i] } else { nu_dot[i - 6] })
    }

    /// Rows 0–5 of A: ∂(J(η)ν)/∂(Θ, ν) (the position does not enter).
    fn kinematics_jacobian(&self, t: &EulerTrig, nu: &[f64; 6], j: &mut [[f64; NV]; NV]) {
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
    }

    /// Rows 6–11 of A: M⁻¹ ∂τ/∂(φ, θ, ν) of SPEC §17's listing.
    fn dynamics_jacobian(&self, t: &EulerTrig, nu: &[f64; 6], a: &Fins, j: &mut [[f64; NV]; NV]) {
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
        for state in [STATE, STATE.map(|v| -v)] {
            let mut a = [[0.0; NV]; NV];
            model.rate(&state, &fins, Some(&mut a));
            for col in 0..NV {
                let h = 1e-6;
                let (mut plus, mut minus) = (state, state);
                plus[col] += h;
                minus[col] -= h;
                let (fp, fm) = (
                    model.rate(&plus, &fins, None),
                    model.rate(&minus, &fins, None),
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
        let f = model.rate(&STATE, &fins, None);
        let trig = EulerTrig::new(STATE[3], STATE[4], STATE[5]);
        let nu = [STATE[6], STATE[7], STATE[8], STATE[9], STATE[10], STATE[11]];
        assert_eq!(f[..6], kinematics(&trig, &nu));
        assert_eq!(f[6..], d.accel(&nu, &trig, &fins));
    }
}
