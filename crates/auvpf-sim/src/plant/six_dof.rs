//! The 6-DOF REMUS 100 of SPEC §17 as a plant: the vehicle's twelve states and its
//! propeller, stern plane and rudder, y = (x, y, z, φ, θ, ψ, u, v, w, p, q, r, n, δ_s, δ_r),
//! ẏ = (J(η)ν, M⁻¹τ, ṅ, δ̇_s, δ̇_r), integrated with classic RK4 (one or more steps per
//! sample) with the actuator commands held over the sample (zero-order hold, SPEC §5).
//!
//! **At sea** (SPEC §14 in six degrees of freedom, [`SixDofPlant::step_at_sea`], a
//! [`SixDofSea`] held over the sample): the hydrodynamics see the velocity relative to
//! the water, ν_r = ν − (Rᵀ(Θ)(V_c + V_w), 0) with V_c the current and V_w the waves'
//! orbital velocity at the hull centre (earth axes); the state keeps ν over ground, so
//! ν̇ = M⁻¹(τ(ν_r) + τ_FK + M_A a_w) − (ω × Rᵀ(V_c + V_w), 0). τ_FK are the Froude–Krylov
//! loads of the level hull at the sample's heading ([`crate::ocean::WaveField::loads_level`],
//! earth axes, rotated into body axes at each RK4 stage's attitude) and M_A a_w the
//! diffraction force of the water's acceleration ([`crate::ocean::kinematics::diffraction_3d`]):
//! the vertical plane's equation (module `sea`) with all six components. **The choice for
//! sway, roll and yaw**: sway and yaw are heave and pitch turned about the hull's axis
//! (the spheroid's Froude–Krylov Y, N in closed form; diffraction −Y_v̇ a_v − Y_ṙ ṙ_w,
//! −N_v̇ a_v − N_ṙ ṙ_w with ṙ_w = ∂a_v/∂ξ); roll gets no direct wave moment (pressure on
//! a body of revolution acts through its axis, and irrotational water has no roll
//! acceleration, ṗ_w = 0); it is excited through ν_r in τ and the coupling of M.
//! [`SixDofOcean`] samples the current phases and the waves once per sample.
//!
//! **The paper's disturbances** (SPEC §7, `[disturbance]` `case1`, `case2`;
//! [`SixDofPlant::step_disturbed`]): their accelerations (u̇, ẇ, q̇) of the ground-velocity
//! state (θ, u, w, q) are added to ν̇'s surge, heave and pitch components at each RK4
//! stage's time, as on §10's REMUS; the paper defines no sway, roll or yaw component and
//! none is added. `eq35` is the paper vehicle's (its forces use that vehicle's masses)
//! and is refused on this vehicle as on §10's.
//!
//! **Floating** (`ocean.surface = "float"`, [`SixDofPlant::floating`]): the buoyancy
//! lost by the emerged part of the spheroid (SPEC §14, [`crate::ocean::surface`]: the
//! vertical plane's closed-form cap) at each RK4 stage's depth and attitude, a downward
//! earth force B·f at the cap's centroid ([`SixDofPlant::lost_buoyancy`]): surge, sway
//! and heave forces, pitch and yaw moments, no roll moment (the hull is a body of
//! revolution with its centre of buoyancy at the origin); roll is restored by z_g W as
//! submerged. A buoyant hull floats level at the draught where B·f is its reserve B − W.
//!
//! The zyx Euler angles are singular at θ = ±90°: a step that starts or ends with
//! |θ| > 80° is refused as a failure naming θ (SPEC §17), as is any non-finite state.
//!
//! Usable on its own, one [`SixDofPlant::step`] per sample:
//! ```
//! use auvpf_core::remus100_6dof::Remus100SixDof;
//! use auvpf_core::state3d::{Fins, State3d};
//! use auvpf_sim::plant::{SixDofPlant, SixDofPlantState};
//!
//! let dynamics = Remus100SixDof::PRESTERO.dynamics().unwrap();
//! let trim = dynamics.level_trim(1.5).unwrap();
//! let plant = SixDofPlant::new(dynamics, Default::default(), 0.001, 1).unwrap();
//! let mut s = SixDofPlantState::at_trim(&trim, 10.0);
//! for k in 0..1000 {
//!     s = plant.step(k, &s, &trim.fins).unwrap().next;
//! }
//! assert!((s.vehicle.x - 1.5 * trim.theta.cos()).abs() < 0.01); // flew 1.5 m in 1 s
//! ```

use crate::disturbance::{Disturbance, DisturbanceTime, SampleNoise};
use crate::ocean::kinematics::diffraction_3d;
use crate::ocean::surface::emergence;
use crate::ocean::{Current, WaveField, WaveKinematics, WaveLoads3d};
use crate::rk4;
use auvpf_core::allocation3d::SixDofActuatorParams;
use auvpf_core::euler::{kinematics, EulerTrig};
use auvpf_core::model::BodyState;
use auvpf_core::remus100_6dof::{Remus100SixDofDynamics, Trim};
use auvpf_core::state3d::{Fins, State3d};
use auvpf_core::ParamError;

/// The largest |θ| a 6-DOF run may reach, rad (80°, SPEC §17).
pub const PITCH_LIMIT: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// The plant's full state: the vehicle's and its actuators'.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SixDofPlantState {
    /// Position, attitude and body velocities over ground.
    pub vehicle: State3d,
    /// Propeller speed and fin angles.
    pub fins: Fins,
}

impl SixDofPlantState {
    /// The trim `trim` at depth `z` (m), heading +x from the origin.
    pub fn at_trim(trim: &Trim, z: f64) -> Self {
        Self {
            vehicle: State3d {
                z,
                phi: trim.phi,
                theta: trim.theta,
                u: trim.u,
                v: trim.v,
                w: trim.w,
                ..State3d::default()
            },
            fins: trim.fins,
        }
    }

    fn to_array(self) -> [f64; 15] {
        let v = self.vehicle.values();
        let a = self.fins.values();
        core::array::from_fn(|i| if i < 12 { v[i] } else { a[i - 12] })
    }

    fn from_array(y: &[f64; 15]) -> Self {
        Self {
            vehicle: State3d::from_values(core::array::from_fn(|i| y[i])),
            fins: Fins {
                n: y[12],
                delta_s: y[13],
                delta_r: y[14],
            },
        }
    }
}

/// Why a step was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SixDofFailure {
    /// |θ| beyond [`PITCH_LIMIT`], where the Euler angles become singular.
    #[error(
        "theta = {theta_deg:.2}° at t = {t} s: |theta| > 80°, where the zyx Euler angles \
         of the 6-DOF model become singular (at ±90°)"
    )]
    PitchLimit {
        /// Time of the offending state, s.
        t: f64,
        /// θ there, degrees.
        theta_deg: f64,
    },
    /// A state variable became NaN or infinite.
    #[error("the plant diverged at t = {t} s: {variables} not finite")]
    NonFinite {
        /// Time of the offending state, s.
        t: f64,
        /// The variables, comma-separated.
        variables: String,
    },
}

/// What one [`SixDofPlant::step`] gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SixDofStep {
    /// The body accelerations ν̇ at t_k (m/s², rad/s², in the order u v w p q r), RK4's
    /// first stage: the truth against which a controller's nominal model is judged.
    pub accel: [f64; 6],
    /// The state at t_{k+1}.
    pub next: SixDofPlantState,
}

/// The 6-DOF REMUS 100 with its actuators and integrator.
#[derive(Debug, Clone)]
pub struct SixDofPlant {
    dynamics: Remus100SixDofDynamics,
    actuators: SixDofActuatorParams,
    /// Sample period T, s.
    sample_time: f64,
    /// RK4 steps per sample (≥ 1).
    substeps: u32,
    /// The added-mass matrix M_A (6×6, u v w p q r) of the coefficients, for the waves'
    /// diffraction force.
    added_mass: [[f64; 6]; 6],
    /// The hull's semi-axes (a_s, b_s), m, when it floats at the surface
    /// (`ocean.surface = "float"`, [`SixDofPlant::floating`]).
    float: Option<(f64, f64)>,
}

impl SixDofPlant {
    /// The vehicle of `dynamics` with `actuators`, sampled every `sample_time` s and
    /// integrated with `substeps` RK4 steps per sample; refuses bad actuator parameters
    /// and a non-positive sample time by key.
    pub fn new(
        dynamics: Remus100SixDofDynamics,
        actuators: SixDofActuatorParams,
        sample_time: f64,
        substeps: u32,
    ) -> Result<Self, ParamError> {
        actuators.validate()?;
        if !(sample_time.is_finite() && sample_time > 0.0) {
            return Err(ParamError::new(
                "sample_time",
                sample_time,
                auvpf_core::Violation::NotPositive,
            ));
        }
        let c = dynamics.coefficients();
        let mut added_mass = [[0.0; 6]; 6];
        for (i, j, v) in [
            (0, 0, c.X_udot),
            (1, 1, c.Y_vdot),
            (1, 5, c.Y_rdot),
            (2, 2, c.Z_wdot),
            (2, 4, c.Z_qdot),
            (3, 3, c.K_pdot),
            (4, 2, c.M_wdot),
            (4, 4, c.M_qdot),
            (5, 1, c.N_vdot),
            (5, 5, c.N_rdot),
        ] {
            added_mass[i][j] = -v;
        }
        Ok(Self {
            dynamics,
            actuators,
            sample_time,
            substeps: substeps.max(1),
            added_mass,
            float: None,
        })
    }

    /// This plant with a floating hull of semi-axes `semi_axes` (a_s = L/2, b_s = D/2, m):
    /// the buoyancy its emerged part loses acts on it at every RK4 stage (the module
    /// doc's "Floating", SPEC §14).
    pub fn floating(mut self, semi_axes: (f64, f64)) -> Self {
        self.float = Some(semi_axes);
        self
    }

    /// The body-axis loads (X Y Z N, K M N N·m) of the buoyancy the emerged part of the
    /// floating hull loses at depth `z` m and attitude `trig` (zero when it floats not or
    /// is submerged): the vertical plane's [`emergence`] and
    /// [`crate::ocean::surface::Emergence::lost_buoyancy`] (X, Z′, M′ in the hull's plane
    /// through its axis and the vertical), turned about the hull's axis by the roll φ:
    /// F = (X, Z′ sφ, Z′ cφ), moment (0, M′ cφ, −M′ sφ). The spheroid is a body of
    /// revolution about ξ with its centre of buoyancy at the origin (SPEC §17): the
    /// emerged cap's centroid lies in that plane, so its lost buoyancy has no roll moment
    /// (r × F has no ξ component); at φ = 0 it is the vertical plane's, exactly.
    #[inline]
    pub fn lost_buoyancy(&self, z: f64, trig: &EulerTrig) -> [f64; 6] {
        let Some(axes) = self.float else {
            return [0.0; 6];
        };
        let pitch = (trig.s_theta, trig.c_theta);
        let e = emergence(axes, z, pitch);
        if e.fraction == 0.0 {
            return [0.0; 6];
        }
        let (x, z, m) = e.lost_buoyancy(self.dynamics.coefficients().B, pitch);
        [
            x,
            z * trig.s_phi,
            z * trig.c_phi,
            0.0,
            m * trig.c_phi,
            -m * trig.s_phi,
        ]
    }

    /// The vehicle's model.
    pub fn dynamics(&self) -> &Remus100SixDofDynamics {
        &self.dynamics
    }

    /// The actuators.
    pub fn actuators(&self) -> &SixDofActuatorParams {
        &self.actuators
    }

    /// The added-mass matrix M_A = −[X_u̇; Y_v̇, Y_ṙ; Z_ẇ, Z_q̇; K_ṗ; M_ẇ, M_q̇; N_v̇, N_ṙ]
    /// (rows and columns u v w p q r; kg, kg·m, kg·m²), the part of M the water's
    /// acceleration acts through (SPEC §14).
    pub fn added_mass(&self) -> &[[f64; 6]; 6] {
        &self.added_mass
    }

    /// ẏ at sea (SPEC §14 in six degrees of freedom, `sea` held over the sample): the
    /// hydrodynamics at ν_r = ν − (Rᵀ(V_c + V_w), 0), τ plus the Froude–Krylov loads
    /// (earth axes, rotated into body axes at this stage's attitude) plus the diffraction
    /// force M_A·a_w ([`diffraction_3d`]), and ν̇ = M⁻¹τ + (−ω × Rᵀ(V_c + V_w), 0).
    /// The same equation as the vertical plane's (module [`super::sea`]): with Property
    /// 8.1, M ν̇_r + C(ν_r)ν_r + D(ν_r)ν_r + g = τ + τ_FK − M_RB Rᵀa_w, and
    /// ν̇ = ν̇_r − ω × c + Rᵀa_w gives M(ν̇ + ω × c) = τ(ν_r) + τ_FK + M_A Rᵀa_w.
    #[inline]
    fn derivative_at_sea(&self, y: &[f64; 15], cmd: &Fins, sea: &SixDofSea) -> [f64; 15] {
        let trig = EulerTrig::new(y[3], y[4], y[5]);
        let nu: [f64; 6] = core::array::from_fn(|i| y[6 + i]);
        let fins = Fins {
            n: y[12],
            delta_s: y[13],
            delta_r: y[14],
        };
        let eta_dot = kinematics(&trig, &nu);
        let mut water = sea.current.unwrap_or_default();
        if let Some(o) = &sea.orbital {
            for (w, v) in water.iter_mut().zip(o.velocity) {
                *w += v;
            }
        }
        let c = trig.to_body(water);
        let nu_r: [f64; 6] = core::array::from_fn(|i| if i < 3 { nu[i] - c[i] } else { nu[i] });
        let mut t = self.dynamics.loads(&nu_r, &trig, &fins);
        let mut extra = [0.0; 6];
        if let Some(l) = &sea.loads {
            let (f, m) = (trig.to_body(l.force), trig.to_body(l.moment));
            extra = [f[0], f[1], f[2], m[0], m[1], m[2]];
        }
        if let Some(o) = &sea.orbital {
            let d = diffraction_3d(&self.added_mass, o, &trig);
            for (e, v) in extra.iter_mut().zip(d) {
                *e += v;
            }
        }
        if self.float.is_some() {
            for (e, v) in extra.iter_mut().zip(self.lost_buoyancy(y[2], &trig)) {
                *e += v;
            }
        }
        t.x += extra[0];
        t.y += extra[1];
        t.z += extra[2];
        t.k += extra[3];
        t.m += extra[4];
        t.n += extra[5];
        let a = self.dynamics.solve(&t);
        let (p, q, r) = (nu[3], nu[4], nu[5]);
        // −ω × c
        let dc = [
            r * c[1] - q * c[2],
            p * c[2] - r * c[0],
            q * c[0] - p * c[1],
        ];
        let nu_dot: [f64; 6] = core::array::from_fn(|i| if i < 3 { a[i] + dc[i] } else { a[i] });
        let a_dot = self.actuators.rates(&fins, cmd);
        core::array::from_fn(|i| match i {
            0..6 => eta_dot[i],
            6..12 => nu_dot[i - 6],
            _ => a_dot[i - 12],
        })
    }

    /// ẏ at `y` with the actuator commands `cmd` held, in an irrotational current of
    /// earth-frame velocity `v_c` (m/s, held over the sample; Fossen 2021, Property 8.1,
    /// as MSS `remus100.m`): the hydrodynamics see ν_r = ν − (Rᵀv_c, 0), the state keeps ν
    /// over ground, ν̇ = ν̇_r + (−ω × Rᵀv_c, 0).
    #[inline]
    fn derivative(&self, y: &[f64; 15], cmd: &Fins, v_c: Option<&[f64; 3]>) -> [f64; 15] {
        let trig = EulerTrig::new(y[3], y[4], y[5]);
        let nu: [f64; 6] = core::array::from_fn(|i| y[6 + i]);
        let fins = Fins {
            n: y[12],
            delta_s: y[13],
            delta_r: y[14],
        };
        let eta_dot = kinematics(&trig, &nu);
        let nu_dot = match v_c {
            None => self.dynamics.accel(&nu, &trig, &fins),
            Some(v_c) => {
                let c = trig.to_body(*v_c);
                let nu_r: [f64; 6] =
                    core::array::from_fn(|i| if i < 3 { nu[i] - c[i] } else { nu[i] });
                let a = self.dynamics.accel(&nu_r, &trig, &fins);
                let (p, q, r) = (nu[3], nu[4], nu[5]);
                // −ω × c
                let dc = [
                    r * c[1] - q * c[2],
                    p * c[2] - r * c[0],
                    q * c[0] - p * c[1],
                ];
                core::array::from_fn(|i| if i < 3 { a[i] + dc[i] } else { a[i] })
            }
        };
        let a_dot = self.actuators.rates(&fins, cmd);
        core::array::from_fn(|i| match i {
            0..6 => eta_dot[i],
            6..12 => nu_dot[i - 6],
            _ => a_dot[i - 12],
        })
    }

    /// One sample from (t_k = k·T, `s`) with the actuator commands `cmd` held: the
    /// accelerations at t_k and the state at t_{k+1}; refuses a state beyond the pitch
    /// limit or not finite, naming it.
    #[inline]
    pub fn step(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
    ) -> Result<SixDofStep, SixDofFailure> {
        self.step_in(k, s, cmd, None)
    }

    /// [`SixDofPlant::step`] in a current of earth-frame velocity `v_c` (m/s: x, y, z),
    /// held over the sample; `None` is calm water (bit for bit `step`).
    #[inline]
    pub fn step_in(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
        v_c: Option<&[f64; 3]>,
    ) -> Result<SixDofStep, SixDofFailure> {
        self.integrate(k, s, |y| self.derivative(y, cmd, v_c))
    }

    /// One sample from `s` at sample `k` by RK4 (`substeps` steps) of the state
    /// derivative `rhs`, checked before and after (the |θ| > 80° refusal, finiteness).
    #[inline(always)]
    fn integrate(
        &self,
        k: u64,
        s: &SixDofPlantState,
        rhs: impl Fn(&[f64; 15]) -> [f64; 15],
    ) -> Result<SixDofStep, SixDofFailure> {
        let t = k as f64 * self.sample_time;
        check(t, s)?;
        let y0 = s.to_array();
        let rhs = |_: &(), y: &[f64; 15]| rhs(y);
        let k1 = rhs(&(), &y0);
        let h = self.sample_time / f64::from(self.substeps);
        let mut y = rk4::step_split(|_| (), rhs, t, &y0, &k1, h);
        for _ in 1..self.substeps {
            let k = rhs(&(), &y);
            y = rk4::step_split(|_| (), rhs, t, &y, &k, h);
        }
        let next = SixDofPlantState::from_array(&y);
        check(t + self.sample_time, &next)?;
        Ok(SixDofStep {
            accel: core::array::from_fn(|i| k1[6 + i]),
            next,
        })
    }
}

impl SixDofPlant {
    /// [`SixDofPlant::step_in`] at sea: the current, the waves' loads and their orbital
    /// motion of `sea`, held over the sample (SPEC §14 in six degrees of freedom: the
    /// module doc's "At sea"). Without waves it is `step_in` with the current, bit for
    /// bit.
    #[inline]
    pub fn step_at_sea(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
        sea: &SixDofSea,
    ) -> Result<SixDofStep, SixDofFailure> {
        if sea.loads.is_none() && sea.orbital.is_none() && self.float.is_none() {
            return self.step_in(k, s, cmd, sea.current.as_ref());
        }
        self.integrate(k, s, |y| self.derivative_at_sea(y, cmd, sea))
    }

    /// [`SixDofPlant::step_at_sea`] under the paper's disturbance `disturbance` with this
    /// sample's noise `noise` (SPEC §7, drawn by the caller once per sample as the
    /// vertical plane's plant does): its accelerations (u̇, ẇ, q̇) of the ground-velocity
    /// state (θ, u, w, q) at each RK4 stage's time join ν̇'s surge, heave and pitch
    /// components, as they join M⁻¹τ on §10's REMUS; the paper defines no sway, roll or
    /// yaw component, and there is none. [`Disturbance::None`] is `step_at_sea`, bit for
    /// bit.
    #[inline]
    pub fn step_disturbed(
        &self,
        k: u64,
        s: &SixDofPlantState,
        cmd: &Fins,
        sea: &SixDofSea,
        disturbance: &Disturbance,
        noise: &SampleNoise,
    ) -> Result<SixDofStep, SixDofFailure> {
        if matches!(disturbance, Disturbance::None) {
            return self.step_at_sea(k, s, cmd, sea);
        }
        let simple = sea.loads.is_none() && sea.orbital.is_none() && self.float.is_none();
        let rhs = |time: &DisturbanceTime, y: &[f64; 15]| {
            let mut dy = if simple {
                self.derivative(y, cmd, sea.current.as_ref())
            } else {
                self.derivative_at_sea(y, cmd, sea)
            };
            let theta = y[4];
            let body = BodyState {
                theta,
                u: y[6],
                w: y[8],
                q: y[10],
            };
            let a = disturbance.accel_at(time, &body, auvpf_core::math::sin_cos(theta), noise);
            dy[6] += a.u;
            dy[8] += a.w;
            dy[10] += a.q;
            dy
        };
        let t = k as f64 * self.sample_time;
        check(t, s)?;
        let at = |tt: f64| disturbance.at(tt);
        let y0 = s.to_array();
        let k1 = rhs(&at(t), &y0);
        let h = self.sample_time / f64::from(self.substeps);
        let mut y = rk4::step_split(at, rhs, t, &y0, &k1, h);
        for i in 1..self.substeps {
            let ti = t + f64::from(i) * h;
            let k = rhs(&at(ti), &y);
            y = rk4::step_split(at, rhs, ti, &y, &k, h);
        }
        let next = SixDofPlantState::from_array(&y);
        check(t + self.sample_time, &next)?;
        Ok(SixDofStep {
            accel: core::array::from_fn(|i| k1[6 + i]),
            next,
        })
    }
}

/// The sea over one sample of the 6-DOF plant (SPEC §14), held over it; earth axes x
/// forward, y starboard, z down. All `None` is calm water.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SixDofSea {
    /// The current's velocity at the hull centre (V_cx, V_cy, V_cz), m/s.
    pub current: Option<[f64; 3]>,
    /// The waves' Froude–Krylov loads on the level hull at the sample's heading, when
    /// there are waves ([`crate::ocean::WaveField::loads_level`]).
    pub loads: Option<WaveLoads3d>,
    /// The waves' orbital motion at the hull centre, when it reaches the hydrodynamics
    /// (`ocean.waves.kinematics`).
    pub orbital: Option<WaveKinematics>,
    /// The waves' dynamic pressure head at the hull centre, m (0 without waves): what a
    /// pressure depth cell adds to z.
    pub pressure_head: f64,
}

/// The sea of a 3-D run (SPEC §14, §17): the current's phases (`[ocean.current]` from
/// t = 0, then the rows of `ocean.current_schedule`) and the waves, sampled once per
/// controller sample at the vehicle's position and heading.
#[derive(Debug, Clone)]
pub struct SixDofOcean {
    /// (start time s, current) per phase, times increasing from 0.
    currents: Vec<(f64, Current)>,
    phase: usize,
    current_on: bool,
    /// The waves, when H_s > 0.
    waves: Option<WaveField>,
}

impl SixDofOcean {
    /// The sea of the current phases `currents` (validated, the first at t = 0) and the
    /// wave field `waves` (a calm one is dropped).
    pub fn new(currents: Vec<(f64, Current)>, waves: WaveField) -> Self {
        let current_on = currents.iter().any(|(_, c)| !c.is_off());
        Self {
            currents,
            phase: 0,
            current_on,
            waves: (!waves.is_calm()).then_some(waves),
        }
    }

    /// Whether any phase has a current.
    pub fn current_on(&self) -> bool {
        self.current_on
    }

    /// Samples (and records) the current even where every phase is off: a
    /// `current_step` fault adds to it ([`SixDofSea::current`] is then `Some`).
    pub fn record_current(&mut self) {
        self.current_on = true;
    }

    /// Whether there are waves.
    pub fn waves_on(&self) -> bool {
        self.waves.is_some()
    }

    /// Whether the waves' orbital motion reaches the hydrodynamics.
    pub fn orbital_on(&self) -> bool {
        self.waves.as_ref().is_some_and(WaveField::kinematics_on)
    }

    /// The waves' dynamic pressure head at the centre of the vehicle `v` at sample `k`
    /// (m; 0 without waves): what a pressure depth cell adds to z (SPEC §14). Evaluates
    /// the sample's waves, which [`SixDofOcean::sample`] then reuses; call with the
    /// state at t_k, any number of times.
    #[inline]
    pub fn pressure_head(&mut self, k: u64, v: &State3d) -> f64 {
        self.waves.as_mut().map_or(0.0, |w| {
            w.sample(k, [v.x, v.y, v.z]).kinematics.pressure_head
        })
    }

    /// The sea at sample `k` (time `t` s) for the vehicle `v`, to be held over the
    /// sample: the current phase of `t` at the vehicle's depth, the waves' loads on the
    /// level hull at heading ψ and their kinematics at the centre. Call once per sample,
    /// k = 0, 1, 2, … (the current's Gauss–Markov part draws once per call).
    #[inline]
    pub fn sample(&mut self, k: u64, t: f64, v: &State3d) -> SixDofSea {
        while self.phase + 1 < self.currents.len() && t >= self.currents[self.phase + 1].0 {
            self.phase += 1;
        }
        let current = if self.current_on {
            let c = self.currents[self.phase].1.sample_at(v.z);
            Some([c.vx, c.vy, c.vz])
        } else {
            None
        };
        let Some(w) = self.waves.as_mut() else {
            return SixDofSea {
                current,
                ..SixDofSea::default()
            };
        };
        let p = [v.x, v.y, v.z];
        let kinematics = w.sample(k, p).kinematics;
        let loads = w.loads_level(k, p, v.psi);
        SixDofSea {
            current,
            loads: Some(loads),
            orbital: w.kinematics_on().then_some(kinematics),
            pressure_head: kinematics.pressure_head,
        }
    }
}

/// Refuses a state beyond the pitch limit or not finite.
#[inline]
fn check(t: f64, s: &SixDofPlantState) -> Result<(), SixDofFailure> {
    let finite = s.vehicle.is_finite() && s.fins.values().iter().all(|v| v.is_finite());
    if !finite {
        return Err(non_finite(t, s));
    }
    if s.vehicle.theta.abs() > PITCH_LIMIT {
        return Err(SixDofFailure::PitchLimit {
            t,
            theta_deg: s.vehicle.theta.to_degrees(),
        });
    }
    Ok(())
}

#[cold]
fn non_finite(t: f64, s: &SixDofPlantState) -> SixDofFailure {
    let names = State3d::NAMES.iter().chain(&Fins::NAMES);
    let values = s.vehicle.values().into_iter().chain(s.fins.values());
    let bad: Vec<&str> = names
        .zip(values)
        .filter(|(_, v)| !v.is_finite())
        .map(|(n, _)| *n)
        .collect();
    SixDofFailure::NonFinite {
        t,
        variables: bad.join(", "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auvpf_core::remus100_6dof::Remus100SixDof;

    fn plant() -> SixDofPlant {
        let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
        SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.001, 1).unwrap()
    }

    #[test]
    fn the_trim_is_an_equilibrium() {
        let p = plant();
        let trim = p.dynamics().level_trim(1.5).unwrap();
        let s0 = SixDofPlantState::at_trim(&trim, 10.0);
        let step = p.step(0, &s0, &trim.fins).unwrap();
        assert!(
            step.accel.iter().all(|a| a.abs() < 1e-13),
            "{:?}",
            step.accel
        );
        let (a, b) = (s0.vehicle.values(), step.next.vehicle.values());
        // Only x and y move (y by the sideslip and the roll: the course is not ψ).
        for i in 2..12 {
            assert!((b[i] - a[i]).abs() < 1e-15, "{} moved", State3d::NAMES[i]);
        }
        assert!(b[0] > 0.0014);
    }

    #[test]
    fn refuses_the_pitch_limit_and_non_finite_states_by_name() {
        let p = plant();
        let mut s = SixDofPlantState::default();
        s.vehicle.theta = 81f64.to_radians();
        let e = p.step(3, &s, &Fins::default()).unwrap_err();
        assert!(matches!(e, SixDofFailure::PitchLimit { .. }));
        let text = e.to_string();
        assert!(
            text.contains("theta") && text.contains("81.00") && text.contains("t = 0.003"),
            "{text}"
        );
        s.vehicle.theta = 0.0;
        s.fins.delta_r = f64::NAN;
        let e = p.step(0, &s, &Fins::default()).unwrap_err();
        assert!(e.to_string().contains("delta_r not finite"), "{e}");
        assert_eq!(
            SixDofPlant::new(*p.dynamics(), SixDofActuatorParams::REMUS100, 0.0, 1)
                .unwrap_err()
                .key,
            "sample_time"
        );
    }

    #[test]
    fn substeps_converge() {
        let d = Remus100SixDof::PRESTERO.dynamics().unwrap();
        // Over 0.5 s at T = 0.05 s the error of n RK4 steps per sample falls as n⁻⁴ where
        // the right-hand side is smooth; the drag terms v|v|, p|p|, … are only C¹ where a
        // velocity passes zero (the roll rate does, here), which costs some of an order.
        let with = |n| SixDofPlant::new(d, SixDofActuatorParams::REMUS100, 0.05, n).unwrap();
        let s = SixDofPlantState {
            vehicle: State3d {
                u: 1.5,
                v: 0.1,
                w: 0.05,
                p: 0.1,
                q: 0.05,
                r: -0.2,
                phi: 0.2,
                theta: -0.1,
                psi: 1.0,
                ..State3d::default()
            },
            fins: Fins {
                n: 160.0,
                delta_s: 0.1,
                delta_r: -0.1,
            },
        };
        // Commands the lags reach without meeting the rate limits (smooth right-hand side).
        let cmd = Fins {
            n: 150.0,
            delta_s: 0.102,
            delta_r: -0.098,
        };
        let end = |n| {
            let p = with(n);
            let mut x = s;
            for k in 0..10 {
                x = p.step(k, &x, &cmd).unwrap().next;
            }
            x.vehicle.values()
        };
        let exact = end(64);
        let error = |n| {
            let e = end(n);
            (0..12).map(|i| (e[i] - exact[i]).abs()).fold(0.0, f64::max)
        };
        let errors = [error(1), error(2), error(4), error(8)];
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 3.3, "observed order {order} ({errors:?})");
        }
        assert!(errors[3] < 1e-7, "{errors:?}");
    }
}
