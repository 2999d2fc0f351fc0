//! The plant at sea (SPEC §11): a current, wave loads and force-level actuators, for both
//! vehicles.
//!
//! **Current** (Fossen 2021, Property 8.1, an irrotational current constant over the
//! sample): the hydrodynamics act on the velocity relative to the water,
//! ν_r = ν − ν_c with ν_c = Rᵀ(θ)(V_x, V_z). The state keeps the velocity over ground ν
//! (what a DVL in bottom lock measures), so ν̇ = ν̇_r + ν̇_c with ν̇_c = q·(−w_c, u_c), and
//! the kinematics stay η̇ = R(θ)ν (= R(θ)ν_r + (V_x, V_z)).
//!
//! **Waves**: the sample's Froude–Krylov loads (earth axes at the mean attitude, held
//! over the sample) rotated into body axes at each stage's θ; on the paper vehicle they
//! are accelerations X/m11, Z/m22, M/m33 with the true masses, on REMUS they join τ.
//!
//! **Wave kinematics** (SPEC §14, `ocean.waves.kinematics`): the sample's orbital velocity
//! V_w at the hull centre joins the current, ν_r = ν − Rᵀ(θ)(V_c + V_w), and the
//! diffraction force M_A·(a_u, a_w, q̇_w) of the water's acceleration
//! ([`crate::ocean::kinematics::diffraction`]) joins the Froude–Krylov loads. Why this
//! is the whole inertia force: with Property 8.1 for the rigid body,
//! M_RB ν̇ + C_RB(ν)ν = M_RB ν̇_r + C_RB(ν_r)ν_r + M_RB Rᵀa_w, so
//! M ν̇_r + C(ν_r)ν_r + D(ν_r)ν_r + g = τ + τ_FK − M_RB Rᵀa_w, and with
//! ν̇ = ν̇_r + q·(−w_f, u_f) + Rᵀa_w the state's equation is
//! M(ν̇ − q·(−w_f, u_f)) = τ(ν_r) + τ_FK + M_A Rᵀa_w: the loads of the relative motion,
//! the Froude–Krylov force (ρV·a) and the added mass times the water's acceleration, as
//! for a body in a uniformly accelerating flow ((ρV + M_A)·a on a body held still; a
//! neutrally buoyant body with the water's own inertia moves with the water, which a
//! test checks). Velocity and acceleration are held over the sample like the loads.
//!
//! **Floating** (`ocean.surface = "float"`): the buoyancy lost by the emerged part of the
//! hull ([`crate::ocean::surface`]) at each RK4 stage's depth and pitch.
//!
//! **Force-level actuators** (paper vehicle): the forces the plant feels lag the
//! controller's saturated command, two more RK4 states starting from 0.

use super::state::{
    ActuatorState, Actuators, Forces, PlantState, PlantStep, SeaSample, TrueUncertainty, Vehicle,
};
use crate::actuators::Actuators as ForceLags;
use crate::disturbance::{Disturbance, DisturbanceTime, SampleNoise};
use crate::ocean::kinematics::diffraction;
use crate::ocean::surface::emergence;
use crate::ocean::WaveLoads;
use crate::rk4;
use auvpf_core::controller::Command;
use auvpf_core::math::sin_cos;
use auvpf_core::model::{kinematics_with, Accel, BodyState, Dynamics};
use auvpf_core::remus100::Loads;
use auvpf_core::state::State;

/// One sample of either vehicle at sea; its state y = (x, z, θ, u, w, q, a, b) with
/// (a, b) = (n, δ) on REMUS and the lagged (F_u, F_q) on the paper vehicle.
pub(super) struct AtSea<'a> {
    pub(super) vehicle: &'a Vehicle,
    pub(super) disturbance: &'a Disturbance,
    pub(super) noise: &'a SampleNoise,
    pub(super) sea: &'a SeaSample,
    pub(super) lags: Option<&'a ForceLags>,
    /// The controller's command, held over the sample.
    pub(super) command: &'a Command,
    /// The true vehicle's added-mass matrix (u, w, q).
    pub(super) added_mass: &'a [[f64; 3]; 3],
    /// A floating hull: its semi-axes (m) and full buoyancy (N).
    pub(super) float: Option<((f64, f64), f64)>,
}

impl AtSea<'_> {
    /// The state's derivative at `y` with `trig` = (sin θ, cos θ) of its θ = y[2].
    #[inline(always)]
    fn derivative(&self, time: &DisturbanceTime, y: &[f64; 8], trig: (f64, f64)) -> [f64; 8] {
        let [_, z, theta, u, w, q, a, b] = *y;
        let ((u_c, w_c), (u_c_dot, w_c_dot)) = match (&self.sea.current, &self.sea.orbital) {
            (Some(c), None) => (c.body(trig), c.body_rate(trig, q)),
            (None, None) => ((0.0, 0.0), (0.0, 0.0)),
            (c, Some(o)) => {
                // The water's velocity at the hull: current plus orbital velocity.
                let c = c.unwrap_or_default();
                let (ox, oz) = o.velocity_xz();
                let (uf, wf) = crate::ocean::earth_to_body(trig, (c.vx + ox, c.vz + oz));
                ((uf, wf), (-q * wf, q * uf))
            }
        };
        let relative = BodyState {
            theta,
            u: u - u_c,
            w: w - w_c,
            q,
        };
        let ground = BodyState { theta, u, w, q };
        let mut waves = self.sea.waves.map(|l| l.to_body(trig)).unwrap_or_default();
        if let Some(o) = &self.sea.orbital {
            let (dx, dz, dm) = diffraction(self.added_mass, o, trig);
            waves = WaveLoads {
                x: waves.x + dx,
                z: waves.z + dz,
                m: waves.m + dm,
            };
        }
        if let Some((axes, buoyancy)) = self.float {
            let (bx, bz, bm) = emergence(axes, z, trig).lost_buoyancy(buoyancy, trig);
            waves = WaveLoads {
                x: waves.x + bx,
                z: waves.z + bz,
                m: waves.m + bm,
            };
        }
        let d = self.disturbance.accel_at(time, &ground, trig, self.noise);
        let (acc, extra) = match self.vehicle {
            Vehicle::Paper {
                inverse_masses: [inv_m11, inv_m22, inv_m33],
                dynamics,
                ..
            } => {
                let felt = match self.lags {
                    Some(l) => l.applied((a, b), self.command),
                    None => *self.command,
                };
                let m = dynamics.accel_with_sin(&relative, trig.0, felt.f_u, felt.f_q);
                let acc = Accel {
                    u: m.u + d.u + waves.x * inv_m11 + u_c_dot,
                    w: m.w + d.w + waves.z * inv_m22 + w_c_dot,
                    q: m.q + d.q + waves.m * inv_m33,
                };
                let lag = self
                    .lags
                    .map_or((0.0, 0.0), |l| l.rates((a, b), self.command));
                (acc, lag)
            }
            Vehicle::Remus100 {
                dynamics,
                actuators,
            } => {
                let cmd = self.command.actuators.unwrap_or_default();
                let extra = Loads {
                    x: waves.x,
                    z: waves.z,
                    m: waves.m,
                };
                let m = dynamics.accel_with(&relative, trig, a, b, &extra);
                let acc = Accel {
                    u: m.u + d.u + u_c_dot,
                    w: m.w + d.w + w_c_dot,
                    q: m.q + d.q,
                };
                let rates = (
                    actuators.n_rate(a, cmd.n),
                    actuators.delta_rate(b, cmd.delta),
                );
                (acc, rates)
            }
        };
        let (xd, zd) = kinematics_with(trig.0, trig.1, u, w);
        [xd, zd, q, acc.u, acc.w, acc.q, extra.0, extra.1]
    }

    pub(super) fn step(
        &self,
        t: f64,
        s: &PlantState,
        nominal: &Dynamics,
        sample_time: f64,
        substeps: u32,
    ) -> PlantStep {
        let v = s.vehicle.values();
        let (a, b) = match s.actuators {
            ActuatorState::FinPropeller(act) => (act.n, act.delta),
            ActuatorState::ForceLags(f) => (f.f_u, f.f_q),
            ActuatorState::None => (0.0, 0.0),
        };
        let y0 = [v[0], v[1], v[2], v[3], v[4], v[5], a, b];
        let at = |tt: f64| self.disturbance.at(tt);
        let rhs = |time: &DisturbanceTime, y: &[f64; 8]| self.derivative(time, y, sin_cos(y[2]));
        // One sin θ, cos θ at t_k for the first stage and the true uncertainties (issue
        // 31: the uncertainties evaluated them a second time), as the calm REMUS does.
        let trig = sin_cos(v[2]);
        let k1 = self.derivative(&at(t), &y0, trig);
        let truth = Accel {
            u: k1[3],
            w: k1[4],
            q: k1[5],
        };
        let f = (self.command.f_u, self.command.f_q);
        let uncertainty = TrueUncertainty::of(&truth, nominal, &s.vehicle, trig.0, f);
        let h = sample_time / f64::from(substeps);
        let mut y = rk4::step_split(at, rhs, t, &y0, &k1, h);
        for i in 1..substeps {
            let ti = t + f64::from(i) * h;
            let k = rhs(&at(ti), &y);
            y = rk4::step_split(at, rhs, ti, &y, &k, h);
        }
        let remus = matches!(self.vehicle, Vehicle::Remus100 { .. });
        PlantStep {
            uncertainty,
            next: PlantState {
                vehicle: State::from_values([y[0], y[1], y[2], y[3], y[4], y[5]]),
                actuators: if remus {
                    ActuatorState::FinPropeller(Actuators {
                        n: y[6],
                        delta: y[7],
                    })
                } else if self.lags.is_some() {
                    ActuatorState::ForceLags(Forces {
                        f_u: y[6],
                        f_q: y[7],
                    })
                } else {
                    ActuatorState::None
                },
            },
        }
    }
}
