//! The REMUS 100 in six degrees of freedom (SPEC §17): Prestero's coefficients, the
//! constant rigid-body + added-mass matrix, his force listing with fins (stern planes and
//! rudder) and a propeller that also twists the hull, and the straight, level trim.
//!
//! Source: T. Prestero, *Verification of a six-degree of freedom simulation model for
//! the REMUS autonomous underwater vehicle*, MIT/WHOI 2001, Appendix B/C coefficient
//! tables, with the values his simulator ran, as SPEC §17 prints them. SNAME axes (x
//! forward, y starboard, z down; φ starboard down, θ nose up, ψ nose to starboard), the
//! origin at the centre of buoyancy, x_g = y_g = x_b = y_b = z_b = 0, no products of
//! inertia. The vertical-plane coefficients are §10's.
//!
//! M ν̇ = τ(ν, η, n, δ_s, δ_r), ν = (u, v, w, p, q, r), with (SPEC §17's listing)
//! - X = −(W−B)sθ + X_uu u|u| + (X_wq−m)wq + X_qq q² + (X_vr+m)vr + X_rr r² − m z_g pr + K_T n|n|
//! - Y = (W−B)cθsφ + Y_vv v|v| + Y_rr r|r| + Y_uv uv + (Y_wp+m)wp + (Y_ur−m)ur − m z_g qr
//!   + Y_pq pq + Y_uuδr u²δ_r
//! - Z = (W−B)cθcφ + Z_ww w|w| + Z_qq q|q| + Z_uw uw + (Z_uq+m)uq + (Z_vp−m)vp
//!   + m z_g(p²+q²) + Z_rp rp + Z_uuδs u²δ_s
//! - K = −z_g W cθsφ + K_pp p|p| − (I_zz−I_yy)qr − m z_g wp + m z_g ur + K_Q n|n|
//! - M = −z_g W sθ + M_ww w|w| + M_qq q|q| + (M_rp − (I_xx−I_zz))rp + m z_g(vr − wq) + M_uq uq
//!   + M_uw uw + M_vp vp + M_uuδs u²δ_s
//! - N = N_vv v|v| + N_rr r|r| + N_uv uv + (N_pq − (I_yy−I_xx))pq + N_wp wp + N_ur ur
//!   + N_uuδr u²δ_r
//!
//! Signs: δ_s > 0 pitches the nose down (§10); δ_r > 0 (trailing edge to port) gives +Y
//! and −N, so **the nose turns to port** (MSS and PythonVehicleSimulator use the opposite
//! rudder sign); the propeller torque K_Q n|n| (K_Q < 0) rolls the hull to port.
//!
//! With x_g = y_g = 0 and no products of inertia, M is block-diagonal in (u, w, q) and
//! (v, p, r): it is inverted once as two 3×3 blocks, the first being §10's M. With
//! v = p = r = φ = ψ = 0 the model reduces to §10's (to round-off: SPEC §17 prints the
//! terms of Z and M in another order than §10, so the sums round differently).
//!
//! NOTE (SPEC §17): Y_vv = 10·Z_ww and N_rr = M_qq/2 are Prestero's adjusted values,
//! asymmetric for an axisymmetric hull; they are kept as his simulator ran them.

use crate::error::{finite, non_negative, positive, ParamError, Violation};
use crate::euler::EulerTrig;
use crate::model::VehicleParams;
use crate::remus100::{invert3, Remus100, G};
pub use crate::state3d::Fins;
use core::f64::consts::PI;

/// Propeller roll-torque coefficient K_Q, N·m/(rad/s)²: −0.543 N·m at 1500 rpm
/// (Prestero), K_Q = −0.543/(1500 rpm in rad/s)², computed, not rounded
/// (−2.200696e-5).
pub const K_Q_PRESTERO: f64 = -0.543 / ((1500.0 * PI / 30.0) * (1500.0 * PI / 30.0));

/// One declaration per coefficient: the field, its doc (with its unit) and its value in
/// Prestero's table; the struct, [`Remus100SixDof::PRESTERO`] and the list of keys are
/// all made from it.
macro_rules! coefficients {
    ($( $(#[$meta:meta])* $name:ident = $value:expr; )*) => {
        /// Prestero's 6-DOF coefficients (SI; added masses in kg, kg·m, kg·m²; drag,
        /// lift and cross terms in the units that make each τ term a force in N or a
        /// moment in N·m; fin coefficients per radian). Their names are the
        /// `plant.scale.*` keys of a 6-DOF scenario.
        #[allow(non_snake_case)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[cfg_attr(
            feature = "serde",
            derive(serde::Serialize, serde::Deserialize),
            serde(default, deny_unknown_fields)
        )]
        pub struct Remus100SixDof {
            $( $(#[$meta])* pub $name: f64, )*
        }

        impl Remus100SixDof {
            /// Prestero 2001 as SPEC §17 prints it (K_Q computed, [`K_Q_PRESTERO`]).
            pub const PRESTERO: Self = Self { $( $name: $value, )* };

            /// Every coefficient with its key (`remus100_6dof.<name>`), in declaration order.
            pub fn named(&self) -> impl Iterator<Item = (&'static str, f64)> {
                [$( (concat!("remus100_6dof.", stringify!($name)), self.$name), )*].into_iter()
            }
        }
    };
}

coefficients! {
    /// Weight W, N (the mass is m = W/g).
    W = 299.0;
    /// Buoyancy B, N.
    B = 308.0;
    /// Centre of gravity below the centre of buoyancy z_g, m.
    z_g = 0.0196;
    /// Roll inertia I_xx, kg·m².
    I_xx = 0.177;
    /// Pitch inertia I_yy, kg·m².
    I_yy = 3.45;
    /// Yaw inertia I_zz, kg·m².
    I_zz = 3.45;
    /// Surge added mass X_u̇, kg.
    X_udot = -0.93;
    /// Sway added mass Y_v̇, kg.
    Y_vdot = -35.5;
    /// Sway added mass from yaw Y_ṙ, kg·m.
    Y_rdot = 1.93;
    /// Heave added mass Z_ẇ, kg.
    Z_wdot = -35.5;
    /// Heave added mass from pitch Z_q̇, kg·m.
    Z_qdot = -1.93;
    /// Roll added inertia K_ṗ, kg·m².
    K_pdot = -0.0704;
    /// Pitch added inertia from heave M_ẇ, kg·m.
    M_wdot = -1.93;
    /// Pitch added inertia M_q̇, kg·m².
    M_qdot = -4.88;
    /// Yaw added inertia from sway N_v̇, kg·m.
    N_vdot = 1.93;
    /// Yaw added inertia N_ṙ, kg·m².
    N_rdot = -4.88;
    /// Surge drag X_uu, kg/m.
    X_uu = -1.62;
    /// Sway cross-flow drag Y_vv, kg/m (Prestero's adjusted 10·Z_ww).
    Y_vv = -1310.0;
    /// Sway cross-flow drag from yaw Y_rr, kg·m/rad².
    Y_rr = 0.632;
    /// Heave cross-flow drag Z_ww, kg/m.
    Z_ww = -131.0;
    /// Heave cross-flow drag from pitch Z_qq, kg·m/rad².
    Z_qq = -0.632;
    /// Roll drag K_pp, kg·m²/rad².
    K_pp = -0.130;
    /// Pitch cross-flow drag M_ww, kg.
    M_ww = 3.18;
    /// Pitch cross-flow drag M_qq, kg·m²/rad².
    M_qq = -188.0;
    /// Yaw cross-flow drag N_vv, kg.
    N_vv = -3.18;
    /// Yaw cross-flow drag N_rr, kg·m²/rad² (Prestero's adjusted M_qq/2).
    N_rr = -94.0;
    /// Body and fin lift Y_uv, kg/m.
    Y_uv = -28.6;
    /// Body and fin lift Z_uw, kg/m.
    Z_uw = -28.6;
    /// Body and fin lift moment plus Munk moment M_uw, kg.
    M_uw = 24.0;
    /// Body and fin lift moment plus Munk moment N_uv, kg.
    N_uv = -24.0;
    /// Added-mass cross term and fin lift Y_ur, kg/rad.
    Y_ur = 5.22;
    /// Added-mass cross term and fin lift Z_uq, kg/rad.
    Z_uq = -5.22;
    /// Added-mass cross term and fin lift moment M_uq, kg·m/rad.
    M_uq = -2.0;
    /// Added-mass cross term and fin lift moment N_ur, kg·m/rad.
    N_ur = -2.0;
    /// Added-mass cross term X_wq, kg/rad.
    X_wq = -35.5;
    /// Added-mass cross term X_qq, kg·m/rad².
    X_qq = -1.93;
    /// Added-mass cross term X_vr, kg/rad.
    X_vr = 35.5;
    /// Added-mass cross term X_rr, kg·m/rad².
    X_rr = -1.93;
    /// Added-mass cross term Y_wp, kg/rad.
    Y_wp = 35.5;
    /// Added-mass cross term Y_pq, kg·m/rad².
    Y_pq = 1.93;
    /// Added-mass cross term Z_vp, kg/rad.
    Z_vp = -35.5;
    /// Added-mass cross term Z_rp, kg·m/rad².
    Z_rp = 1.93;
    /// Added-mass cross term M_vp, kg·m/rad.
    M_vp = -1.93;
    /// Added-mass cross term M_rp, kg·m²/rad².
    M_rp = 4.86;
    /// Added-mass cross term N_wp, kg·m/rad.
    N_wp = -1.93;
    /// Added-mass cross term N_pq, kg·m²/rad².
    N_pq = -4.86;
    /// Rudder lift Y_uuδr, kg/(m·rad): δ_r > 0 pushes to starboard (+Y).
    Y_uudelta_r = 9.64;
    /// Stern-plane lift Z_uuδs, kg/(m·rad).
    Z_uudelta_s = -9.64;
    /// Stern-plane moment M_uuδs, kg/rad: δ_s > 0 pitches the nose down.
    M_uudelta_s = -6.15;
    /// Rudder moment N_uuδr, kg/rad: δ_r > 0 turns the nose to port.
    N_uudelta_r = -6.15;
    /// Propeller thrust coefficient K_T, N/(rad/s)²: X_prop = K_T n|n| (§10).
    K_T = 1.5698e-4;
    /// Propeller roll-torque coefficient K_Q, N·m/(rad/s)²: K_prop = K_Q n|n|.
    K_Q = K_Q_PRESTERO;
}

impl Default for Remus100SixDof {
    fn default() -> Self {
        Self::PRESTERO
    }
}

/// Hull length, m (Prestero), for the free surface, the spheroid and the look-ahead.
pub const LENGTH: f64 = 1.33;
/// Hull diameter, m (Prestero).
pub const DIAMETER: f64 = 0.191;

impl Remus100SixDof {
    /// Mass m = W/g, kg (30.479… kg, not rounded).
    #[inline]
    pub fn mass(&self) -> f64 {
        self.W / G
    }

    /// The vertical-plane coefficients of §10 (the (u, w, q) part of this model).
    pub fn vertical_plane(&self) -> Remus100 {
        Remus100 {
            W: self.W,
            B: self.B,
            I_yy: self.I_yy,
            z_g: self.z_g,
            X_udot: self.X_udot,
            Z_wdot: self.Z_wdot,
            Z_qdot: self.Z_qdot,
            M_wdot: self.M_wdot,
            M_qdot: self.M_qdot,
            X_uu: self.X_uu,
            X_wq: self.X_wq,
            X_qq: self.X_qq,
            Z_ww: self.Z_ww,
            Z_qq: self.Z_qq,
            Z_uw: self.Z_uw,
            Z_uq: self.Z_uq,
            M_ww: self.M_ww,
            M_qq: self.M_qq,
            M_uw: self.M_uw,
            M_uq: self.M_uq,
            Z_uudelta: self.Z_uudelta_s,
            M_uudelta: self.M_uudelta_s,
            K_T: self.K_T,
        }
    }

    /// The mass matrix M (constant), rows and columns in the order ν = (u, v, w, p, q, r).
    pub fn mass_matrix(&self) -> [[f64; 6]; 6] {
        let m = self.mass();
        let mzg = m * self.z_g;
        [
            [m - self.X_udot, 0.0, 0.0, 0.0, mzg, 0.0],
            [0.0, m - self.Y_vdot, 0.0, -mzg, 0.0, -self.Y_rdot],
            [0.0, 0.0, m - self.Z_wdot, 0.0, -self.Z_qdot, 0.0],
            [0.0, -mzg, 0.0, self.I_xx - self.K_pdot, 0.0, 0.0],
            [mzg, 0.0, -self.M_wdot, 0.0, self.I_yy - self.M_qdot, 0.0],
            [0.0, -self.N_vdot, 0.0, 0.0, 0.0, self.I_zz - self.N_rdot],
        ]
    }

    /// The (v, p, r) block of M.
    fn horizontal_block(&self) -> [[f64; 3]; 3] {
        let mzg = self.mass() * self.z_g;
        [
            [self.mass() - self.Y_vdot, -mzg, -self.Y_rdot],
            [-mzg, self.I_xx - self.K_pdot, 0.0],
            [-self.N_vdot, 0.0, self.I_zz - self.N_rdot],
        ]
    }

    /// The paper-form vertical-plane model a controller derives at surge speed `u0`
    /// (SPEC §10's, from the same coefficients).
    pub fn nominal_vertical(&self, u0: f64) -> VehicleParams {
        self.vertical_plane().nominal_model(u0)
    }

    /// The model prepared for evaluation, after checking W, B, I_xx, I_yy, I_zz > 0, every
    /// coefficient finite, K_T ≥ 0, and both blocks of M invertible with a positive
    /// diagonal; errors name the coefficient as `remus100_6dof.<name>`.
    pub fn dynamics(&self) -> Result<Remus100SixDofDynamics, ParamError> {
        for (key, v) in self.named() {
            finite(key, v)?;
        }
        positive("remus100_6dof.W", self.W)?;
        positive("remus100_6dof.B", self.B)?;
        positive("remus100_6dof.I_xx", self.I_xx)?;
        positive("remus100_6dof.I_yy", self.I_yy)?;
        positive("remus100_6dof.I_zz", self.I_zz)?;
        non_negative("remus100_6dof.K_T", self.K_T)?;
        let m = self.mass_matrix();
        for (i, key) in [
            "remus100_6dof.X_udot",
            "remus100_6dof.Y_vdot",
            "remus100_6dof.Z_wdot",
            "remus100_6dof.K_pdot",
            "remus100_6dof.M_qdot",
            "remus100_6dof.N_rdot",
        ]
        .into_iter()
        .enumerate()
        {
            if m[i][i] <= 0.0 {
                return Err(ParamError::new(
                    key,
                    m[i][i],
                    Violation::Other("makes a diagonal entry of the mass matrix <= 0"),
                ));
            }
        }
        let singular = |key, value| {
            ParamError::new(
                key,
                value,
                Violation::Other("makes the mass matrix singular"),
            )
        };
        let vertical = invert3(&self.vertical_plane().mass_matrix())
            .ok_or(singular("remus100_6dof.M_wdot", self.M_wdot))?;
        let horizontal = invert3(&self.horizontal_block())
            .ok_or(singular("remus100_6dof.N_vdot", self.N_vdot))?;
        Ok(Remus100SixDofDynamics::prepare(self, vertical, horizontal))
    }
}

/// The generalised forces τ = (X, Y, Z, K, M, N) at one instant, N and N·m.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads6 {
    /// Surge force X, N.
    pub x: f64,
    /// Sway force Y, N.
    pub y: f64,
    /// Heave force Z, N.
    pub z: f64,
    /// Roll moment K, N·m.
    pub k: f64,
    /// Pitch moment M, N·m.
    pub m: f64,
    /// Yaw moment N, N·m.
    pub n: f64,
}

/// [`Remus100SixDof`] ready to be evaluated many times: M inverted once (as its two
/// blocks), and every sum or product of constants in τ formed once. A property test
/// proves [`Remus100SixDofDynamics::loads`] gives bit for bit SPEC §17's printed listing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Remus100SixDofDynamics {
    c: Remus100SixDof,
    /// m = W/g, kg.
    m: f64,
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
    /// Inverse of the (u, w, q) block of M (§10's M⁻¹).
    inv_vertical: [[f64; 3]; 3],
    /// Inverse of the (v, p, r) block of M.
    inv_horizontal: [[f64; 3]; 3],
}

impl Remus100SixDofDynamics {
    fn prepare(
        c: &Remus100SixDof,
        inv_vertical: [[f64; 3]; 3],
        inv_horizontal: [[f64; 3]; 3],
    ) -> Self {
        let m = c.mass();
        Self {
            c: *c,
            m,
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
            inv_vertical,
            inv_horizontal,
        }
    }

    /// The coefficients.
    pub fn coefficients(&self) -> &Remus100SixDof {
        &self.c
    }

    /// M⁻¹ (6×6, in the order of ν), assembled from its two inverted blocks.
    pub fn inverse_mass_matrix(&self) -> [[f64; 6]; 6] {
        const V: [usize; 3] = [0, 2, 4];
        const H: [usize; 3] = [1, 3, 5];
        let mut inv = [[0.0; 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                inv[V[i]][V[j]] = self.inv_vertical[i][j];
                inv[H[i]][H[j]] = self.inv_horizontal[i][j];
            }
        }
        inv
    }

    /// τ for body velocities ν = (u, v, w, p, q, r) at attitude `trig` with propeller and
    /// fins `a`, exactly SPEC §17's listing.
    #[inline(always)]
    pub fn loads(&self, nu: &[f64; 6], trig: &EulerTrig, a: &Fins) -> Loads6 {
        let c = &self.c;
        let [u, v, w, p, q, r] = *nu;
        let (sf, cf, st, ct) = (trig.s_phi, trig.c_phi, trig.s_theta, trig.c_theta);
        let [xwq, xvr, ywp, yur, zuq, zvp] = self.added;
        let [izz_iyy, mrp, npq] = self.inertia;
        let (mzg, wb, zgw) = (self.mzg, self.wb, self.zgw);
        let (uu, nn) = (u * u, a.n * a.n.abs());
        Loads6 {
            x: -wb * st
                + c.X_uu * u * u.abs()
                + xwq * w * q
                + c.X_qq * q * q
                + xvr * v * r
                + c.X_rr * r * r
                - mzg * p * r
                + c.K_T * nn,
            y: wb * ct * sf
                + c.Y_vv * v * v.abs()
                + c.Y_rr * r * r.abs()
                + c.Y_uv * u * v
                + ywp * w * p
                + yur * u * r
                - mzg * q * r
                + c.Y_pq * p * q
                + c.Y_uudelta_r * uu * a.delta_r,
            z: wb * ct * cf
                + c.Z_ww * w * w.abs()
                + c.Z_qq * q * q.abs()
                + c.Z_uw * u * w
                + zuq * u * q
                + zvp * v * p
                + mzg * (p * p + q * q)
                + c.Z_rp * r * p
                + c.Z_uudelta_s * uu * a.delta_s,
            k: -zgw * ct * sf + c.K_pp * p * p.abs() - izz_iyy * q * r - mzg * w * p
                + mzg * u * r
                + c.K_Q * nn,
            m: -zgw * st
                + c.M_ww * w * w.abs()
                + c.M_qq * q * q.abs()
                + mrp * r * p
                + mzg * (v * r - w * q)
                + c.M_uq * u * q
                + c.M_uw * u * w
                + c.M_vp * v * p
                + c.M_uudelta_s * uu * a.delta_s,
            n: c.N_vv * v * v.abs()
                + c.N_rr * r * r.abs()
                + c.N_uv * u * v
                + npq * p * q
                + c.N_wp * w * p
                + c.N_ur * u * r
                + c.N_uudelta_r * uu * a.delta_r,
        }
    }

    /// ν̇ = M⁻¹ τ, in the order of ν (m/s², rad/s²).
    #[inline]
    pub fn accel(&self, nu: &[f64; 6], trig: &EulerTrig, a: &Fins) -> [f64; 6] {
        self.solve(&self.loads(nu, trig, a))
    }

    /// M⁻¹ t, in the order of ν.
    #[inline]
    pub fn solve(&self, t: &Loads6) -> [f64; 6] {
        let (a, b) = (&self.inv_vertical, &self.inv_horizontal);
        let vertical = |i: usize| a[i][0] * t.x + a[i][1] * t.z + a[i][2] * t.m;
        let horizontal = |i: usize| b[i][0] * t.y + b[i][1] * t.k + b[i][2] * t.n;
        [
            vertical(0),
            horizontal(0),
            vertical(1),
            horizontal(1),
            vertical(2),
            horizontal(2),
        ]
    }

    /// The straight, level trim at surge speed `u` (m/s): the pitch, roll, sway and heave
    /// velocities, propeller speed and fin angles that hold ν̇ = 0 with p = q = r = 0 and
    /// ż = 0 (the propeller torque is balanced by a roll, the roll's buoyancy component by
    /// the rudder). Newton's method on the seven unknowns with a central-difference
    /// Jacobian, from level flight with both fins at 0; the fin angles are not limited.
    pub fn level_trim(&self, u: f64) -> Result<Trim, TrimError> {
        if !(u.is_finite() && u > 0.0) {
            return Err(TrimError::Speed(u));
        }
        // Thrust against drag at zero incidence: K_T n² = −X_uu u².
        let n0 = if self.c.K_T > 0.0 {
            u * crate::elementary::sqrt((-self.c.X_uu).max(0.0) / self.c.K_T)
        } else {
            0.0
        };
        let mut x = [0.0, 0.0, 0.0, 0.0, n0, 0.0, 0.0];
        for _ in 0..60 {
            let f = self.trim_residual(u, &x);
            if !f.iter().all(|v| v.is_finite()) {
                return Err(TrimError::NoConvergence);
            }
            let mut jac = [[0.0; 7]; 7];
            for j in 0..7 {
                let h = 1e-6 * x[j].abs().max(1.0);
                let (mut hi, mut lo) = (x, x);
                hi[j] += h;
                lo[j] -= h;
                let (fh, fl) = (self.trim_residual(u, &hi), self.trim_residual(u, &lo));
                for i in 0..7 {
                    jac[i][j] = (fh[i] - fl[i]) / (2.0 * h);
                }
            }
            let step = solve_linear(jac, f).ok_or(TrimError::NoConvergence)?;
            let mut largest = 0.0f64;
            for j in 0..7 {
                x[j] -= step[j];
                largest = largest.max(step[j].abs() / x[j].abs().max(1.0));
            }
            if largest < 1e-14 {
                let [theta, phi, v, w, n, delta_s, delta_r] = x;
                return Ok(Trim {
                    u,
                    theta,
                    phi,
                    v,
                    w,
                    fins: Fins {
                        n,
                        delta_s,
                        delta_r,
                    },
                });
            }
        }
        Err(TrimError::NoConvergence)
    }

    /// ν̇ and ż at the candidate trim `x` = (θ, φ, v, w, n, δ_s, δ_r).
    fn trim_residual(&self, u: f64, x: &[f64; 7]) -> [f64; 7] {
        let [theta, phi, v, w, n, delta_s, delta_r] = *x;
        let trig = EulerTrig::new(phi, theta, 0.0);
        let nu = [u, v, w, 0.0, 0.0, 0.0];
        let a = self.accel(
            &nu,
            &trig,
            &Fins {
                n,
                delta_s,
                delta_r,
            },
        );
        let z_dot = trig.to_earth([u, v, w])[2];
        [a[0], a[1], a[2], a[3], a[4], a[5], z_dot]
    }
}

/// A straight, level trim of the 6-DOF model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Surge speed u, m/s.
    pub u: f64,
    /// Pitch θ, rad.
    pub theta: f64,
    /// Roll φ, rad.
    pub phi: f64,
    /// Sway velocity v, m/s.
    pub v: f64,
    /// Heave velocity w, m/s.
    pub w: f64,
    /// Propeller speed and fin angles.
    pub fins: Fins,
}

/// Why no trim was found.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrimError {
    /// The speed is not a positive finite number.
    #[error("trim speed {0} m/s must be a positive finite number")]
    Speed(f64),
    /// Newton's method did not converge.
    #[error("Newton's method did not converge to a trim")]
    NoConvergence,
}

/// Solves A x = b by Gaussian elimination with partial pivoting; None if A is singular.
fn solve_linear<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for col in 0..N {
        let pivot = (col..N).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        // Also refuses NaN pivots.
        if a[pivot][col].abs().partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = a[col];
        for row in col + 1..N {
            let f = a[row][col] / pivot_row[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; N];
    for row in (0..N).rev() {
        let s: f64 = (row + 1..N).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    Some(x)
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops read like the matrix algebra
mod tests {
    use super::*;
    use crate::state::BodyState;

    fn dynamics() -> Remus100SixDofDynamics {
        Remus100SixDof::PRESTERO.dynamics().unwrap()
    }

    /// SPEC §17's force listing transcribed term by term from the raw coefficients.
    fn printed(c: &Remus100SixDof, nu: &[f64; 6], e: (f64, f64), a: &Fins) -> [f64; 6] {
        let [u, v, w, p, q, r] = *nu;
        let (phi, theta) = e;
        let (sf, cf, st, ct) = (
            crate::elementary::sin(phi),
            crate::elementary::cos(phi),
            crate::elementary::sin(theta),
            crate::elementary::cos(theta),
        );
        let m = c.W / G;
        let (n, ds, dr) = (a.n, a.delta_s, a.delta_r);
        let x = -(c.W - c.B) * st
            + c.X_uu * u * u.abs()
            + (c.X_wq - m) * w * q
            + c.X_qq * q * q
            + (c.X_vr + m) * v * r
            + c.X_rr * r * r
            - (m * c.z_g) * p * r
            + c.K_T * (n * n.abs());
        let y = (c.W - c.B) * ct * sf
            + c.Y_vv * v * v.abs()
            + c.Y_rr * r * r.abs()
            + c.Y_uv * u * v
            + (c.Y_wp + m) * w * p
            + (c.Y_ur - m) * u * r
            - (m * c.z_g) * q * r
            + c.Y_pq * p * q
            + c.Y_uudelta_r * (u * u) * dr;
        let z = (c.W - c.B) * ct * cf
            + c.Z_ww * w * w.abs()
            + c.Z_qq * q * q.abs()
            + c.Z_uw * u * w
            + (c.Z_uq + m) * u * q
            + (c.Z_vp - m) * v * p
            + (m * c.z_g) * (p * p + q * q)
            + c.Z_rp * r * p
            + c.Z_uudelta_s * (u * u) * ds;
        let k = -(c.z_g * c.W) * ct * sf + c.K_pp * p * p.abs()
            - (c.I_zz - c.I_yy) * q * r
            - (m * c.z_g) * w * p
            + (m * c.z_g) * u * r
            + c.K_Q * (n * n.abs());
        let mm = -(c.z_g * c.W) * st
            + c.M_ww * w * w.abs()
            + c.M_qq * q * q.abs()
            + (c.M_rp - (c.I_xx - c.I_zz)) * r * p
            + (m * c.z_g) * (v * r - w * q)
            + c.M_uq * u * q
            + c.M_uw * u * w
            + c.M_vp * v * p
            + c.M_uudelta_s * (u * u) * ds;
        let nn = c.N_vv * v * v.abs()
            + c.N_rr * r * r.abs()
            + c.N_uv * u * v
            + (c.N_pq - (c.I_yy - c.I_xx)) * p * q
            + c.N_wp * w * p
            + c.N_ur * u * r
            + c.N_uudelta_r * (u * u) * dr;
        [x, y, z, k, mm, nn]
    }

    proptest::proptest! {
        /// The prepared loads are bit for bit SPEC §17's printed listing.
        #[test]
        fn loads_are_the_printed_listing(
            u in -3.0f64..3.0, v in -1.0f64..1.0, w in -1.0f64..1.0,
            p in -1.0f64..1.0, q in -1.0f64..1.0, r in -1.0f64..1.0,
            phi in -1.5f64..1.5, theta in -1.3f64..1.3, n in -300.0f64..300.0,
            ds in -0.3f64..0.3, dr in -0.3f64..0.3, scale in 0.5f64..1.5,
        ) {
            let mut c = Remus100SixDof::PRESTERO;
            (c.I_xx, c.M_rp, c.B, c.Y_pq) = (c.I_xx * scale, c.M_rp * scale, c.B * scale, 3.0);
            let d = c.dynamics().unwrap();
            let nu = [u, v, w, p, q, r];
            let a = Fins { n, delta_s: ds, delta_r: dr };
            let t = d.loads(&nu, &EulerTrig::new(phi, theta, 0.7), &a);
            let want = printed(&c, &nu, (phi, theta), &a);
            let got = [t.x, t.y, t.z, t.k, t.m, t.n];
            for i in 0..6 {
                proptest::prop_assert_eq!(got[i].to_bits(), want[i].to_bits(), "τ[{}]", i);
            }
        }

        /// In the vertical plane the accelerations are §10's to round-off.
        #[test]
        fn the_vertical_plane_is_section_10(
            u in -3.0f64..3.0, w in -1.0f64..1.0, q in -1.0f64..1.0,
            theta in -1.3f64..1.3, n in -300.0f64..300.0, ds in -0.3f64..0.3,
        ) {
            let mut c = Remus100SixDof::PRESTERO;
            c.K_Q = 0.0;
            let six = c.dynamics().unwrap();
            let three = c.vertical_plane().dynamics().unwrap();
            let a6 = six.accel(&[u, 0.0, w, 0.0, q, 0.0], &EulerTrig::new(0.0, theta, 0.0),
                &Fins { n, delta_s: ds, delta_r: 0.0 });
            let s = BodyState { theta, u, w, q };
            let a3 = three.accel(&s, crate::elementary::sin_cos(theta), n, ds);
            let lateral = [a6[1], a6[3], a6[5]];
            proptest::prop_assert_eq!(lateral, [0.0; 3]);
            for (x, y) in [(a6[0], a3.u), (a6[2], a3.w), (a6[4], a3.q)] {
                proptest::prop_assert!((x - y).abs() <= 1e-14 * (1.0 + y.abs()), "{} vs {}", x, y);
            }
        }
    }

    #[test]
    fn k_q_is_computed_not_rounded() {
        let n1500 = 1500.0 * PI / 30.0;
        assert!((K_Q_PRESTERO * n1500 * n1500 + 0.543).abs() < 1e-15);
        assert!(
            (K_Q_PRESTERO + 2.200696e-5).abs() < 5e-12,
            "{K_Q_PRESTERO:e}"
        );
        assert_eq!(Remus100SixDof::PRESTERO.K_Q, K_Q_PRESTERO);
        let c = Remus100SixDof::PRESTERO;
        // SPEC §17's adjusted values.
        assert_eq!(c.Y_vv, 10.0 * c.Z_ww);
        assert_eq!(c.N_rr, c.M_qq / 2.0);
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite_and_inverted() {
        let c = Remus100SixDof::PRESTERO;
        let m = c.mass_matrix();
        // Cholesky succeeds exactly when a symmetric matrix is positive definite.
        let mut l = [[0.0f64; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                assert_eq!(m[i][j], m[j][i], "M[{i}][{j}] ≠ M[{j}][{i}]");
            }
            for j in 0..=i {
                let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                if i == j {
                    let d = m[i][i] - s;
                    assert!(d > 0.0, "M is not positive definite (pivot {i}: {d})");
                    l[i][i] = d.sqrt();
                } else {
                    l[i][j] = (m[i][j] - s) / l[j][j];
                }
            }
        }
        let inv = dynamics().inverse_mass_matrix();
        for i in 0..6 {
            for j in 0..6 {
                let p: f64 = (0..6).map(|k| m[i][k] * inv[k][j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-15, "(M M⁻¹)[{i}][{j}] = {p}");
            }
        }
        // The (u, w, q) block is §10's M.
        let m3 = c.vertical_plane().mass_matrix();
        for (i, &ii) in [0, 2, 4].iter().enumerate() {
            for (j, &jj) in [0, 2, 4].iter().enumerate() {
                assert_eq!(m[ii][jj], m3[i][j]);
            }
        }
    }

    #[test]
    fn fin_and_propeller_signs() {
        let d = dynamics();
        let level = EulerTrig::new(0.0, 0.0, 0.0);
        let nu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0];
        let at = |a: Fins| d.loads(&nu, &level, &a);
        let zero = at(Fins::default());
        // δ_r > 0: +Y and −N (nose to port).
        let rudder = at(Fins {
            delta_r: 0.1,
            ..Fins::default()
        });
        assert!((rudder.y - zero.y - 9.64 * 2.25 * 0.1).abs() < 1e-12);
        assert!((rudder.n - zero.n + 6.15 * 2.25 * 0.1).abs() < 1e-12);
        // δ_s > 0: −Z (up) and −M (nose down).
        let stern = at(Fins {
            delta_s: 0.1,
            ..Fins::default()
        });
        assert!(stern.z < zero.z && stern.m < zero.m);
        // The propeller at 1500 rpm: K_T n² = 3.87 N of thrust and −0.543 N·m of roll.
        let n1500 = 1500.0 * PI / 30.0;
        let prop = at(Fins {
            n: n1500,
            ..Fins::default()
        });
        assert!((prop.x - zero.x - 1.5698e-4 * n1500 * n1500).abs() < 1e-12);
        assert!((prop.k - zero.k + 0.543).abs() < 1e-12);
    }

    #[test]
    fn restoring_loads_by_hand() {
        // A buoyant hull (B − W = 9 N) at rest rolled 0.2 rad, pitched 0.1 rad.
        let d = dynamics();
        let (phi, theta) = (0.2f64, 0.1f64);
        let t = d.loads(
            &[0.0; 6],
            &EulerTrig::new(phi, theta, 1.0),
            &Fins::default(),
        );
        let (sf, cf, st, ct) = (phi.sin(), phi.cos(), theta.sin(), theta.cos());
        assert!((t.x - 9.0 * st).abs() < 1e-12);
        assert!((t.y + 9.0 * ct * sf).abs() < 1e-12);
        assert!((t.z + 9.0 * ct * cf).abs() < 1e-12);
        assert!((t.k + 0.0196 * 299.0 * ct * sf).abs() < 1e-12);
        assert!((t.m + 0.0196 * 299.0 * st).abs() < 1e-12);
        assert_eq!(t.n, 0.0);
    }

    #[test]
    fn level_trim_at_1_5_m_s_matches_spec() {
        // SPEC §17: δ_r ≈ −1.21° against the propeller torque, φ = −5.72°; the vertical
        // plane as §10 (θ ≈ −3.27°, δ_s ≈ −11.5°, n ≈ 1554 rpm) up to the roll's coupling.
        let d = dynamics();
        let t = d.level_trim(1.5).unwrap();
        let deg = |x: f64| x.to_degrees();
        std::println!(
            "level trim at 1.5 m/s: θ = {:.3}°, φ = {:.3}°, v = {:.4} m/s, w = {:.4} m/s, \
             n = {:.2} rpm, δ_s = {:.3}°, δ_r = {:.3}°",
            deg(t.theta),
            deg(t.phi),
            t.v,
            t.w,
            t.fins.n * 30.0 / PI,
            deg(t.fins.delta_s),
            deg(t.fins.delta_r)
        );
        assert!(
            (deg(t.fins.delta_r) + 1.21).abs() < 0.005,
            "δ_r = {}°",
            deg(t.fins.delta_r)
        );
        assert!((deg(t.phi) + 5.72).abs() < 0.005, "φ = {}°", deg(t.phi));
        assert!((deg(t.theta) + 3.27).abs() < 0.05, "θ = {}°", deg(t.theta));
        assert!(
            (deg(t.fins.delta_s) + 11.5).abs() < 0.2,
            "δ_s = {}°",
            deg(t.fins.delta_s)
        );
        let rpm = t.fins.n * 30.0 / PI;
        assert!((rpm - 1554.0).abs() < 5.0, "n = {rpm} rpm");
        // It is an equilibrium.
        let nu = [t.u, t.v, t.w, 0.0, 0.0, 0.0];
        let trig = EulerTrig::new(t.phi, t.theta, 0.0);
        for (i, a) in d.accel(&nu, &trig, &t.fins).iter().enumerate() {
            assert!(a.abs() < 1e-13, "ν̇[{i}] = {a:e}");
        }
        assert!(trig.to_earth([t.u, t.v, t.w])[2].abs() < 1e-13);
        // Without the propeller torque the trim is §10's, in the vertical plane.
        let mut c = Remus100SixDof::PRESTERO;
        c.K_Q = 0.0;
        let t0 = c.dynamics().unwrap().level_trim(1.5).unwrap();
        assert!(t0.phi.abs() < 1e-12 && t0.v.abs() < 1e-12 && t0.fins.delta_r.abs() < 1e-12);
        assert!((t0.theta + 0.05706029882).abs() < 1e-9, "θ = {}", t0.theta);
        assert!((t0.fins.delta_s + 0.2004506797).abs() < 1e-9);
        assert!((t0.fins.n - 162.7548241).abs() < 1e-6);
        assert_eq!(d.level_trim(0.0), Err(TrimError::Speed(0.0)));
    }

    #[test]
    fn refuses_impossible_coefficients() {
        let refused = |f: fn(&mut Remus100SixDof)| {
            let mut c = Remus100SixDof::PRESTERO;
            f(&mut c);
            c.dynamics().unwrap_err().key
        };
        assert_eq!(refused(|c| c.I_xx = 0.0), "remus100_6dof.I_xx");
        assert_eq!(refused(|c| c.K_pdot = 1.0), "remus100_6dof.K_pdot");
        assert_eq!(refused(|c| c.N_uv = f64::NAN), "remus100_6dof.N_uv");
        assert_eq!(refused(|c| c.K_T = -1.0), "remus100_6dof.K_T");
        assert_eq!(Remus100SixDof::PRESTERO.named().count(), 52);
    }
}
