//! The prediction model: the nominal Eq. (1)–(2) with the estimated disturbances and
//! current (and, with the wave model, the orbital flow its states imply, see
//! [`super::params::WaveModel`]), its rate f(x, F) and its Jacobian ∂f/∂x (sparse: 28 entries at
//! most, 39 with the wave states).

use super::channel::{StateIndex as S, N};
use crate::model::{kinematics_with, BodyState, Dynamics, VehicleParams};

/// The coefficients of Eq. (2) the Jacobian needs, each over its mass (as in
/// [`Dynamics`], which gives the rates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NominalModel {
    dynamics: Dynamics,
    /// m22/m11, d11/m11, du2/m11, du3/m11.
    f11: [f64; 4],
    /// m11/m22, d22/m22, dw2/m22, dw3/m22.
    f12: [f64; 4],
    /// (m22 − m11)/m33, d33/m33, dq2/m33, dq3/m33.
    f13: [f64; 4],
    /// B·L/m33, 1/s².
    restoring: f64,
}

/// A sparse matrix of at most [`MAX_ENTRIES`] entries (row, column, value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sparse {
    entries: [(u8, u8, f64); MAX_ENTRIES],
    len: usize,
}

/// The Jacobian's entries at most: x and z rows 3 each, θ 1, u, w, q 7 each; with the
/// wave states 11 more (u, w, q on h and ḣ, u and w again on θ, the oscillator's 3).
pub(crate) const MAX_ENTRIES: usize = 28 + if cfg!(feature = "waves") { 11 } else { 0 };

impl Sparse {
    /// No entries.
    pub(crate) const fn new() -> Self {
        Self {
            entries: [(0, 0, 0.0); MAX_ENTRIES],
            len: 0,
        }
    }

    #[inline]
    fn push(&mut self, row: S, col: S, value: f64) {
        self.entries[self.len] = (row as u8, col as u8, value);
        self.len += 1;
    }

    /// The entries.
    #[inline]
    pub(crate) fn entries(&self) -> &[(u8, u8, f64)] {
        &self.entries[..self.len]
    }
}

/// Which optional states are estimated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Options {
    pub(crate) current: bool,
    pub(crate) disturbance: bool,
    /// The inertial prediction of u, w ([`super::Prediction::Inertial`]) with this
    /// gravity, m/s²; `None`: the nominal model's.
    #[cfg(feature = "inertial")]
    pub(crate) inertial: Option<f64>,
    /// The wave model's coefficients when its states are on (feature `waves`).
    #[cfg(feature = "waves")]
    waves: Option<Waves>,
}

impl Options {
    /// The wave model's coefficients when its states are on: always `None` without the
    /// feature `waves`, as a constant, so that build carries none of their code.
    #[inline(always)]
    pub(crate) fn waves(&self) -> Option<&Waves> {
        #[cfg(feature = "waves")]
        return self.waves.as_ref();
        #[cfg(not(feature = "waves"))]
        None
    }

    /// The options (`waves` is dropped without the feature `waves`).
    pub(crate) fn new(current: bool, disturbance: bool, waves: Option<Waves>) -> Self {
        #[cfg(not(feature = "waves"))]
        let _ = waves;
        Self {
            current,
            disturbance,
            #[cfg(feature = "inertial")]
            inertial: None,
            #[cfg(feature = "waves")]
            waves,
        }
    }

    /// These options with the inertial prediction of u, w under gravity `g` m/s².
    #[cfg(feature = "inertial")]
    pub(crate) fn with_inertial(mut self, g: f64) -> Self {
        self.inertial = Some(g);
        self
    }
}

/// The inertial prediction ([`super::Prediction::Inertial`]): replaces the u and w rows
/// of the nominal model's `rate` and `jacobian` by the strapdown mechanisation of the
/// 3-DOF body velocities from the specific force `(f_u, f_w)` (m/s², body axes) under
/// gravity `g`, with the accelerometer biases in the d_u, d_w states:
///
///   u̇ = f_u − b_fu − q w − g sin θ,   ẇ = f_w − b_fw + q u + g cos θ
///
/// (ν̇ = f − ω × ν + Rᵀ(θ)(0, g) with ω × ν = (q w, −q u) in the vertical plane; Fossen
/// 2021 §14.1). The velocities are over ground (what the accelerometers integrate), so
/// the current and the wave model's orbital flow leave these rows.
#[cfg(feature = "inertial")]
#[inline]
pub(crate) fn inertial_rows(
    x: &[f64; N],
    (f_u, f_w): (f64, f64),
    g: f64,
    rate: &mut [f64; N],
    jacobian: &mut Sparse,
) {
    let (theta, u, w, q) = (
        x[S::Theta as usize],
        x[S::U as usize],
        x[S::W as usize],
        x[S::Q as usize],
    );
    let (s, c) = crate::elementary::sin_cos(theta);
    rate[S::U as usize] = f_u - x[S::DU as usize] - q * w - g * s;
    rate[S::W as usize] = f_w - x[S::DW as usize] + q * u + g * c;
    // Drop the model's u and w rows, keeping the others in their order.
    let mut kept = 0;
    for i in 0..jacobian.len {
        let e = jacobian.entries[i];
        if e.0 != S::U as u8 && e.0 != S::W as u8 {
            jacobian.entries[kept] = e;
            kept += 1;
        }
    }
    jacobian.len = kept;
    jacobian.push(S::U, S::Theta, -g * c);
    jacobian.push(S::U, S::W, -q);
    jacobian.push(S::U, S::Q, -w);
    jacobian.push(S::U, S::DU, -1.0);
    jacobian.push(S::W, S::Theta, -g * s);
    jacobian.push(S::W, S::U, q);
    jacobian.push(S::W, S::Q, u);
    jacobian.push(S::W, S::DW, -1.0);
}

/// The wave model's coefficients (see [`super::params::WaveModel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Waves {
    /// Earth-x orbital velocity per metre of head, 1/s.
    pub(crate) along: f64,
    /// Earth-z orbital velocity per m/s of head rate, negated.
    pub(crate) heave: f64,
    /// ω₀², 1/s².
    pub(crate) omega2: f64,
    /// 2ζω₀, 1/s.
    pub(crate) two_zeta_omega: f64,
}

impl Waves {
    /// The coefficients of `m` when it is on (and the build has the wave states).
    pub(crate) fn of(m: &super::params::WaveModel) -> Option<Self> {
        (cfg!(feature = "waves") && m.is_on()).then_some(Self {
            along: m.along,
            heave: m.heave,
            omega2: m.omega * m.omega,
            two_zeta_omega: 2.0 * m.damping * m.omega,
        })
    }
}

/// The indices of h and ḣ (never used without the feature `waves`: no [`Waves`] then).
#[cfg(feature = "waves")]
const WAVE_STATES: (usize, usize) = (S::H as usize, S::HDot as usize);
#[cfg(not(feature = "waves"))]
const WAVE_STATES: (usize, usize) = (0, 0);

impl NominalModel {
    pub(crate) fn new(p: &VehicleParams) -> Self {
        Self {
            dynamics: p.dynamics(),
            f11: [p.m22 / p.m11, p.d11 / p.m11, p.du2 / p.m11, p.du3 / p.m11],
            f12: [p.m11 / p.m22, p.d22 / p.m22, p.dw2 / p.m22, p.dw3 / p.m22],
            f13: [
                (p.m22 - p.m11) / p.m33,
                p.d33 / p.m33,
                p.dq2 / p.m33,
                p.dq3 / p.m33,
            ],
            restoring: p.b * p.l / p.m33,
        }
    }

    /// The rate f(x, F) and, when `jacobian` is given, ∂f/∂x into it, for inputs
    /// (F_u N, F_q N·m) held over the sample.
    #[inline]
    pub(crate) fn rate(
        &self,
        x: &[f64; N],
        f_u: f64,
        f_q: f64,
        opt: Options,
        jacobian: Option<&mut Sparse>,
    ) -> [f64; N] {
        let (theta, u, w, q) = (
            x[S::Theta as usize],
            x[S::U as usize],
            x[S::W as usize],
            x[S::Q as usize],
        );
        let (s, c) = crate::elementary::sin_cos(theta);
        // ν_c = Rᵀ(θ)(V_x, V_z): the current in body axes (with the orbital velocity of
        // the wave model, V_w = (along·h, −heave·ḣ), when it is on).
        let (mut vx, mut vz) = (x[S::VX as usize], x[S::VZ as usize]);
        let (ih, id) = WAVE_STATES;
        if let Some(wv) = opt.waves() {
            vx += wv.along * x[ih];
            vz -= wv.heave * x[id];
        }
        let (u_c, w_c) = (vx * c - vz * s, vx * s + vz * c);
        let relative = BodyState {
            theta,
            u: u - u_c,
            w: w - w_c,
            q,
        };
        let a = self.dynamics.accel_with_sin(&relative, s, f_u, f_q);
        let (d_u, d_w, d_q) = (x[S::DU as usize], x[S::DW as usize], x[S::DQ as usize]);
        let (x_dot, z_dot) = kinematics_with(s, c, u, w);
        let mut f = [0.0; N];
        f[S::X as usize] = x_dot;
        f[S::Z as usize] = z_dot;
        f[S::Theta as usize] = q;
        // ν̇ = ν̇_r + ν̇_c, ν̇_c = q (−w_c, u_c) for a current constant in earth axes.
        f[S::U as usize] = a.u + d_u - q * w_c;
        f[S::W as usize] = a.w + d_w + q * u_c;
        f[S::Q as usize] = a.q + d_q;
        if let Some(wv) = opt.waves() {
            // ḧ = −ω₀² h − 2ζω₀ ḣ; the flow's acceleration (along·ḣ, −heave·ḧ) in earth
            // axes reaches the velocity over ground through Rᵀ(θ).
            let hdd = -wv.omega2 * x[ih] - wv.two_zeta_omega * x[id];
            f[ih] = x[id];
            f[id] = hdd;
            let (ax, az) = (wv.along * x[id], -wv.heave * hdd);
            f[S::U as usize] += ax * c - az * s;
            f[S::W as usize] += ax * s + az * c;
        }
        if let Some(jac) = jacobian {
            *jac = self.jacobian(&relative, (s, c), (u_c, w_c), (u, w), opt);
            if let Some(wv) = opt.waves() {
                Self::wave_jacobian(jac, &self.jacobian_rows(&relative), x, (s, c), wv);
            }
        }
        f
    }

    /// ∂(F11, F12, F13)/∂(u_r, w_r, q) at the relative velocity `r`.
    fn jacobian_rows(&self, r: &BodyState) -> [[f64; 3]; 3] {
        let (ur, wr, q) = (r.u, r.w, r.q);
        let [a_wq, a1, a2, a3] = self.f11;
        let [b_uq, b1, b2, b3] = self.f12;
        let [c_uw, c1, c2, c3] = self.f13;
        [
            [
                -a1 - 2.0 * a2 * ur.abs() - 3.0 * a3 * ur * ur,
                -a_wq * q,
                -a_wq * wr,
            ],
            [
                b_uq * q,
                -b1 - 2.0 * b2 * wr.abs() - 3.0 * b3 * wr * wr,
                b_uq * ur,
            ],
            [
                c_uw * wr,
                c_uw * ur,
                -c1 - 2.0 * c2 * q.abs() - 3.0 * c3 * q * q,
            ],
        ]
    }

    /// The wave states' entries: their columns in the u, w, q rows (through the orbital
    /// velocity in ν_r and its acceleration), the rotation of that acceleration in the θ
    /// column, and the oscillator's rows.
    fn wave_jacobian(
        jac: &mut Sparse,
        g: &[[f64; 3]; 3],
        x: &[f64; N],
        (s, c): (f64, f64),
        wv: &Waves,
    ) {
        let (ih, id) = WAVE_STATES;
        let q = x[S::Q as usize];
        let hdd = -wv.omega2 * x[ih] - wv.two_zeta_omega * x[id];
        let (ax, az) = (wv.along * x[id], -wv.heave * hdd);
        // ∂(u_r, w_r)/∂(V_x, V_z) = −R(θ)ᵀ, as for the current.
        let by_vx = |g: [f64; 3]| -g[0] * c - g[1] * s;
        let by_vz = |g: [f64; 3]| g[0] * s - g[1] * c;
        // ∂a_z/∂h = heave·ω₀², ∂a_z/∂ḣ = heave·2ζω₀, ∂a_x/∂ḣ = along.
        let (dz_h, dz_d) = (wv.heave * wv.omega2, wv.heave * wv.two_zeta_omega);
        let (h, d) = (ih as u8, id as u8);
        let row = |jac: &mut Sparse, r: S, col: u8, v: f64| {
            jac.entries[jac.len] = (r as u8, col, v);
            jac.len += 1;
        };
        // V_x gains along·h: the current's V_x column times `along`.
        row(jac, S::U, h, wv.along * (by_vx(g[0]) - q * s) - s * dz_h);
        row(jac, S::W, h, wv.along * (by_vx(g[1]) + q * c) + c * dz_h);
        row(jac, S::Q, h, wv.along * by_vx(g[2]));
        // V_z gains −heave·ḣ.
        row(
            jac,
            S::U,
            d,
            -wv.heave * (by_vz(g[0]) - q * c) + wv.along * c - s * dz_d,
        );
        row(
            jac,
            S::W,
            d,
            -wv.heave * (by_vz(g[1]) - q * s) + wv.along * s + c * dz_d,
        );
        row(jac, S::Q, d, -wv.heave * by_vz(g[2]));
        // The acceleration's rotation: ∂(a_u, a_w)/∂θ = (−a_w, a_u).
        row(jac, S::U, S::Theta as u8, -(ax * s + az * c));
        row(jac, S::W, S::Theta as u8, ax * c - az * s);
        jac.entries[jac.len] = (h, d, 1.0);
        jac.entries[jac.len + 1] = (d, h, -wv.omega2);
        jac.entries[jac.len + 2] = (d, d, -wv.two_zeta_omega);
        jac.len += 3;
    }

    /// ∂f/∂x at the relative velocity `r`, (sin θ, cos θ), the current in body axes
    /// (u_c, w_c) and the velocity over ground (u, w).
    fn jacobian(
        &self,
        r: &BodyState,
        (s, c): (f64, f64),
        (u_c, w_c): (f64, f64),
        (u, w): (f64, f64),
        opt: Options,
    ) -> Sparse {
        let (ur, wr, q) = (r.u, r.w, r.q);
        let [a_wq, a1, a2, a3] = self.f11;
        let [b_uq, b1, b2, b3] = self.f12;
        let [c_uw, c1, c2, c3] = self.f13;
        // Partial derivatives of F11, F12, F13 in (u_r, w_r, q).
        let f11 = [
            -a1 - 2.0 * a2 * ur.abs() - 3.0 * a3 * ur * ur,
            -a_wq * q,
            -a_wq * wr,
        ];
        let f12 = [
            b_uq * q,
            -b1 - 2.0 * b2 * wr.abs() - 3.0 * b3 * wr * wr,
            b_uq * ur,
        ];
        let f13 = [
            c_uw * wr,
            c_uw * ur,
            -c1 - 2.0 * c2 * q.abs() - 3.0 * c3 * q * q,
        ];
        let mut j = Sparse::new();
        j.push(S::X, S::Theta, -u * s + w * c);
        j.push(S::X, S::U, c);
        j.push(S::X, S::W, s);
        j.push(S::Z, S::Theta, -u * c - w * s);
        j.push(S::Z, S::U, -s);
        j.push(S::Z, S::W, c);
        j.push(S::Theta, S::Q, 1.0);
        // u_r = u − u_c, w_r = w − w_c with ∂u_c/∂θ = −w_c, ∂w_c/∂θ = u_c, so
        // ∂u_r/∂θ = w_c and ∂w_r/∂θ = −u_c; ∂(u_r, w_r)/∂(V_x, V_z) = −R(θ)ᵀ.
        let by_theta = |g: [f64; 3]| g[0] * w_c - g[1] * u_c;
        let by_vx = |g: [f64; 3]| -g[0] * c - g[1] * s;
        let by_vz = |g: [f64; 3]| g[0] * s - g[1] * c;
        // u̇ = F11 + F_u/m11 + d_u − q w_c
        j.push(S::U, S::Theta, by_theta(f11) - q * u_c);
        j.push(S::U, S::U, f11[0]);
        j.push(S::U, S::W, f11[1]);
        j.push(S::U, S::Q, f11[2] - w_c);
        // ẇ = F12 + d_w + q u_c
        j.push(S::W, S::Theta, by_theta(f12) - q * w_c);
        j.push(S::W, S::U, f12[0]);
        j.push(S::W, S::W, f12[1]);
        j.push(S::W, S::Q, f12[2] + u_c);
        // q̇ = F13 − (B L/m33) sin θ + F_q/m33 + d_q
        j.push(S::Q, S::Theta, by_theta(f13) - self.restoring * c);
        j.push(S::Q, S::U, f13[0]);
        j.push(S::Q, S::W, f13[1]);
        j.push(S::Q, S::Q, f13[2]);
        if opt.disturbance {
            j.push(S::U, S::DU, 1.0);
            j.push(S::W, S::DW, 1.0);
            j.push(S::Q, S::DQ, 1.0);
        }
        if opt.current {
            j.push(S::U, S::VX, by_vx(f11) - q * s);
            j.push(S::U, S::VZ, by_vz(f11) - q * c);
            j.push(S::W, S::VX, by_vx(f12) + q * c);
            j.push(S::W, S::VZ, by_vz(f12) - q * s);
            j.push(S::Q, S::VX, by_vx(f13));
            j.push(S::Q, S::VZ, by_vz(f13));
        }
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dense(j: &Sparse) -> [[f64; N]; N] {
        let mut a = [[0.0; N]; N];
        for &(r, c, v) in j.entries() {
            a[r as usize][c as usize] += v;
        }
        a
    }

    /// The Jacobian against central differences of the rate, with every optional state
    /// on and every damping term of Eq. (2) non-zero, at many states.
    #[test]
    fn jacobian_is_the_derivative_of_the_rate() {
        let mut p = VehicleParams::table2();
        (p.du2, p.du3, p.dq2, p.dq3) = (30.0, 20.0, 400.0, 300.0);
        let m = NominalModel::new(&p);
        // The wave model's terms too (head seas, ω₀ 0.9 rad/s, ζ 0.1).
        let all = Options::new(
            true,
            true,
            Waves::of(&crate::navigation::WaveModel {
                mode: crate::navigation::WaveMode::On,
                omega: 0.9,
                head_sd: 0.25,
                along: -0.6,
                heave: 0.8,
                ..crate::navigation::WaveModel::OFF
            }),
        );
        assert_eq!(all.waves().is_some(), cfg!(feature = "waves"));
        const SCALES: [f64; 15] = [
            50.0, 20.0, 0.6, 2.5, 0.6, 0.3, 0.3, 0.3, 0.1, 1.0, 1.0, 0.1, 0.01, 0.8, 0.3,
        ];
        // h and ḣ (m, m/s) beyond the keyed states.
        let scales: [f64; N] = core::array::from_fn(|i| SCALES.get(i).copied().unwrap_or(0.4));
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let mut x = [0.0; N];
            for (v, scale) in x.iter_mut().zip(scales) {
                *v = scale * next();
            }
            let (f_u, f_q) = (2000.0 * next(), 2000.0 * next());
            let mut j = Sparse::new();
            m.rate(&x, f_u, f_q, all, Some(&mut j));
            let a = dense(&j);
            for col in 0..N {
                let h = 1e-6 * (1.0 + x[col].abs());
                let (mut up, mut down) = (x, x);
                up[col] += h;
                down[col] -= h;
                let (fu, fd) = (
                    m.rate(&up, f_u, f_q, all, None),
                    m.rate(&down, f_u, f_q, all, None),
                );
                for row in 0..N {
                    let numeric = (fu[row] - fd[row]) / (2.0 * h);
                    let tol = 1e-6 * (1.0 + numeric.abs());
                    assert!(
                        (a[row][col] - numeric).abs() < tol,
                        "∂f[{row}]/∂x[{col}] = {} analytic, {numeric} numeric at {x:?}",
                        a[row][col]
                    );
                }
            }
        }
    }

    /// The inertial rows' Jacobian against central differences of the rate they give,
    /// with every optional state on, and at rest and level with the reading (0, −g)
    /// the velocities' rates are 0.
    #[cfg(feature = "inertial")]
    #[test]
    fn inertial_jacobian_is_the_derivative_of_its_rate() {
        let m = NominalModel::new(&VehicleParams::table2());
        let opt = Options::new(true, true, None).with_inertial(9.81);
        let full = |x: &[f64; N], f: (f64, f64), j: Option<&mut Sparse>| {
            let mut jac = Sparse::new();
            let mut r = m.rate(x, 100.0, -50.0, opt, Some(&mut jac));
            inertial_rows(x, f, 9.81, &mut r, &mut jac);
            if let Some(j) = j {
                *j = jac;
            }
            r
        };
        let mut rest = [0.0; N];
        rest[S::Z as usize] = 10.0;
        let r = full(&rest, (0.0, -9.81), None);
        assert_eq!((r[S::U as usize], r[S::W as usize]), (0.0, 0.0));
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..100 {
            let x: [f64; N] = core::array::from_fn(|_| 0.5 * next());
            let f = (2.0 * next(), -9.81 + next());
            let mut j = Sparse::new();
            full(&x, f, Some(&mut j));
            let a = dense(&j);
            for col in 0..N {
                let h = 1e-6;
                let (mut up, mut down) = (x, x);
                up[col] += h;
                down[col] -= h;
                let (fu, fd) = (full(&up, f, None), full(&down, f, None));
                for row in [S::U as usize, S::W as usize] {
                    let numeric = (fu[row] - fd[row]) / (2.0 * h);
                    assert!(
                        (a[row][col] - numeric).abs() < 1e-6 * (1.0 + numeric.abs()),
                        "∂f[{row}]/∂x[{col}] = {} analytic, {numeric} numeric",
                        a[row][col]
                    );
                }
            }
        }
    }

    /// Without current and disturbance states the rate is Eq. (1)–(2) of the nominal
    /// model itself, and the optional columns are absent.
    #[test]
    fn without_options_it_is_the_nominal_model() {
        let p = VehicleParams::table2();
        let m = NominalModel::new(&p);
        let mut x = [0.0; N];
        x[..6].copy_from_slice(&[3.0, 11.0, 0.1, 1.9, 0.05, -0.02]);
        let none = Options::new(false, false, None);
        let mut j = Sparse::new();
        let f = m.rate(&x, 300.0, -150.0, none, Some(&mut j));
        let body = BodyState {
            theta: 0.1,
            u: 1.9,
            w: 0.05,
            q: -0.02,
        };
        let a = p.dynamics().accel(&body, 300.0, -150.0);
        let (xd, zd) = crate::model::kinematics(0.1, 1.9, 0.05);
        assert_eq!(f[..6], [xd, zd, -0.02, a.u, a.w, a.q]);
        assert!(f[6..].iter().all(|v| *v == 0.0));
        assert_eq!(j.entries().len(), 19);
        assert!(j.entries().iter().all(|&(_, c, _)| (c as usize) < 6));
    }
}
