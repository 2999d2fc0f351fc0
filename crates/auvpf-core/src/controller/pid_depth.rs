//! `pid-depth`: the successive-loop depth autopilot of Fossen's MSS REMUS 100 example
//! (SPEC §13), the classical baseline AUV engineers know, tracking the path's depth
//! z_F(x) at the vehicle's x.
//!
//! Transcribed (in equations, not code) from `VESSELS/SIMremus100.m` of the Marine
//! Systems Simulator, <https://github.com/cybergalactic/MSS>, commit
//! `34d8c7132e015b932dd15afa2939b90501346651` (2025-05-13), the last version with this
//! loop structure (the file was redesigned on 2025-10-06); see
//! `reference/notes/mss-remus100.md`. At every sample, in this order:
//!
//! 1. depth reference: z_ref = z_F(ω*) with x_F(ω*) = x (the path's depth below the
//!    vehicle), through MSS's first-order reference filter, exactly discretised,
//!    z_d,k+1 = e^{−ω_ref T} z_d,k + (1 − e^{−ω_ref T}) z_ref,k, z_d,0 = z(0), ω_ref halved
//!    below 1 m/s; the filter's output at k is its state before the update (with
//!    `reference_filter = false`, z_d = z_ref: the filter is meant for depth steps and
//!    lags a path by about 1/ω_ref = 50 s);
//! 2. outer depth PI: θ_d = K_pz [(z − z_d) + I_z/T_z];
//! 3. inner pitch PID on the stern plane, in SPEC's sign (positive δ pitches the nose
//!    down): δ = sat_{δ_max}(K_pθ wrap(θ − θ_d) + K_dθ q + K_iθ I_θ);
//! 4. integrators by forward Euler after the step, with the step-k errors, no
//!    anti-windup (as published): I_z += T (z − z_d), I_θ += T wrap(θ − θ_d).
//!
//! NOTE (SPEC §13 asks for "a surge PI"; MSS has none — it ramps a constant propeller
//! speed): ours is F_u = m11 [K_pu (u_d − u) + K_iu I_u], the integral frozen while the
//! applied force is clipped in the direction of the error (conditional anti-windup).
//!
//! On a vehicle with stern planes the fin angle is turned into the pitch torque the
//! frame's allocation expects, F_q = M_uuδ max(u, 0.5)² δ, which the allocation maps
//! straight back to δ: the published fin-angle gains act unchanged. On a force-actuated
//! vehicle (the paper's) the fin is virtual, F_q = b δ with a constant pitch torque per
//! radian b ([`PidGains::fin_effectiveness`]), scaled from REMUS (see
//! [`PidGains::paper_vehicle`]).

use super::common::{CommonParams, Gains};
use super::frame::{Demand, Law, PathFollower, Sample};
use crate::error::{finite, non_negative, positive, ParamError};
use crate::key::checks;
use crate::math::wrap_angle;
use crate::model::Dynamics;
use crate::path::Path;
use crate::signal::NoSignals;
use crate::state::Command;

/// The autopilot's gains: the `controller.pid.*` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct PidGains {
    /// Whether the depth reference goes through MSS's filter (true, as published: it is
    /// meant for depth steps and lags a path by about 1/ω_ref) or is z_F(x) itself.
    pub reference_filter: bool,
    /// Depth reference filter bandwidth ω_ref, rad/s (halved below 1 m/s).
    pub omega_ref: f64,
    /// Depth PI proportional gain K_pz, rad/m.
    pub k_pz: f64,
    /// Depth PI integral time T_z, s.
    pub t_z: f64,
    /// Pitch PID proportional gain K_pθ, rad of fin per rad of pitch error.
    pub k_ptheta: f64,
    /// Pitch PID derivative gain K_dθ (on the measured q), s.
    pub k_dtheta: f64,
    /// Pitch PID integral gain K_iθ, 1/s.
    pub k_itheta: f64,
    /// Fin command clip δ_max of the autopilot, rad (the actuator has its own).
    pub delta_max: f64,
    /// Surge PI proportional gain K_pu, 1/s (ours; mass-normalised).
    pub k_pu: f64,
    /// Surge PI integral gain K_iu, 1/s² (ours; mass-normalised).
    pub k_iu: f64,
    /// Pitch torque per radian of virtual fin on a force-actuated vehicle, N·m/rad
    /// (negative: a positive fin angle pitches the nose down). Unused on a vehicle with
    /// stern planes, whose own M_uuδ u² is used.
    pub fin_effectiveness: f64,
}

// The reference filter's switch is fixed (it chooses the law of z_d); the gains and
// the fin clip are tunable.
crate::param::keyed_group!(PidGains {
    fixed reference_filter: "1",
    tunable omega_ref: "rad/s",
    tunable k_pz: "rad/m",
    tunable t_z: "s",
    tunable k_ptheta: "1",
    tunable k_dtheta: "s",
    tunable k_itheta: "1/s",
    tunable delta_max: "rad",
    tunable k_pu: "1/s",
    tunable k_iu: "1/s²",
    tunable fin_effectiveness: "N·m/rad",
});

impl PidGains {
    /// MSS `SIMremus100.m` @ 34d8c71 (ω_ref 0.02 rad/s, K_pz 0.1 rad/m, T_z 100 s,
    /// K_pθ 5, K_dθ 2 s, K_iθ 0.3 1/s, δ_max 20°) with our surge PI (K_pu 1 1/s,
    /// K_iu 0.1 1/s²); `fin_effectiveness` REMUS's at 1.5 m/s, M_uuδ u0² = −13.84 N·m/rad.
    pub const MSS_REMUS100: Self = Self {
        reference_filter: true,
        omega_ref: 0.02,
        k_pz: 0.1,
        t_z: 100.0,
        k_ptheta: 5.0,
        k_dtheta: 2.0,
        k_itheta: 0.3,
        delta_max: 20.0 * core::f64::consts::PI / 180.0,
        k_pu: 1.0,
        k_iu: 0.1,
        fin_effectiveness: -6.15 * 1.5 * 1.5,
    };

    /// For the paper vehicle (SPEC §13: "scale them to its mass and inertia"): the
    /// REMUS gains with a virtual fin that keeps REMUS's closed-loop pitch dynamics, its
    /// torque per radian scaled by the pitch inertias, b = M_uuδ u0² · m33/m33,REMUS =
    /// −13.84 · 4061/8.33 = −6746 N·m/rad. The depth loop is kinematic and the surge PI
    /// mass-normalised, so neither needs scaling.
    pub fn paper_vehicle() -> Self {
        Self {
            fin_effectiveness: Self::MSS_REMUS100.fin_effectiveness * 4061.0 / 8.33,
            ..Self::MSS_REMUS100
        }
    }

    /// Checks every gain; errors name the `controller.pid.*` key.
    pub fn validate(&self) -> Result<(), ParamError> {
        checks!("controller.pid", self => {
            non_negative(omega_ref),
            finite(k_pz),
            positive(t_z),
            finite(k_ptheta),
            finite(k_dtheta),
            finite(k_itheta),
            positive(delta_max),
            finite(k_pu),
            finite(k_iu),
            finite(fin_effectiveness),
        });
        Ok(())
    }
}

impl Default for PidGains {
    fn default() -> Self {
        Self::paper_vehicle()
    }
}

/// All parameters of `pid-depth`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidDepthParams {
    /// Shared parameters (the nominal m11 for the surge PI, u_d, limits, T, allocation).
    pub common: CommonParams,
    /// The autopilot's gains.
    pub pid: PidGains,
}

crate::signals! {
    /// What `pid-depth` remembers from one sample to the next.
    pub struct PidDepthState {
        /// The filtered depth reference z_d, m.
        z_d: "m",
        /// ∫(z − z_d) dt, m·s.
        i_z: "m·s",
        /// ∫wrap(θ − θ_d) dt, rad·s.
        i_theta: "rad·s",
        /// ∫(u_d − u) dt, m.
        i_u: "m",
        /// The path parameter below the vehicle, ω*, m.
        omega_below: "m",
    }
}

/// The state of the autopilot.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidDepthLaw {
    initialised: bool,
    /// Filtered depth reference z_d, m.
    z_d: f64,
    /// ∫(z − z_d) dt, m·s.
    i_z: f64,
    /// ∫wrap(θ − θ_d) dt, rad·s.
    i_theta: f64,
    /// ∫(u_d − u) dt, m.
    i_u: f64,
    /// The path parameter below the vehicle, ω* (warm start of the next search).
    omega_below: f64,
    /// This sample's errors, for the integrators.
    errors: [f64; 3],
    /// This sample's path depth z_ref, m, for the filter.
    z_ref: f64,
}

/// `pid-depth` over any path `P`.
pub type PidDepth<P> = PathFollower<PidDepthLaw, P>;

/// ω with x_F(ω) = `x`, by Newton's method from `guess` (exact in one step for the
/// x_F = ω paths); stops where the path does not advance in x.
fn parameter_below<P: Path>(path: &P, x: f64, guess: f64) -> f64 {
    let mut omega = guess;
    for _ in 0..20 {
        let p = path.point(omega);
        // A path that does not advance in x here (or NaN) has no point below the vehicle.
        if p.dx.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
            break;
        }
        let step = (p.x - x) / p.dx;
        omega -= step;
        if step.abs() <= 1e-12 * omega.abs().max(1.0) {
            break;
        }
    }
    omega
}

impl Law for PidDepthLaw {
    type Params = PidDepthParams;
    type Groups = (PidGains,);
    type Signals = NoSignals;
    type State = PidDepthState;
    const NAME: &'static str = "pid-depth";
    /// The surge PI's u_d only: depth is tracked below the vehicle, not through the
    /// back-stepping gains or the virtual target.
    const GAINS: Gains<bool> = Gains {
        u_d: true,
        delta: false,
        k1: false,
        k2: false,
        k3: false,
        k4: false,
    };
    const GUIDED: bool = false;

    fn params(common: CommonParams, (pid,): (PidGains,)) -> PidDepthParams {
        PidDepthParams { common, pid }
    }

    fn common(params: &PidDepthParams) -> &CommonParams {
        &params.common
    }

    fn new(params: &PidDepthParams) -> Result<Self, ParamError> {
        params.pid.validate()?;
        Ok(Self::default())
    }

    #[inline]
    fn command<P: Path>(
        &mut self,
        params: &PidDepthParams,
        _: &Dynamics,
        s: &Sample,
        path: &P,
    ) -> Demand<NoSignals> {
        let (c, g) = (&params.common, &params.pid);
        let m = &s.m;
        if !self.initialised {
            self.omega_below = m.x;
        }
        self.omega_below = parameter_below(path, m.x, self.omega_below);
        self.z_ref = path.point(self.omega_below).z;
        if !self.initialised {
            self.z_d = if g.reference_filter { m.z } else { self.z_ref };
            self.initialised = true;
        }
        let e_z = m.z - self.z_d;
        let theta_d = g.k_pz * (e_z + self.i_z / g.t_z);
        let e_theta = wrap_angle(m.theta - theta_d);
        let fin = g.k_ptheta * e_theta + g.k_dtheta * m.q + g.k_itheta * self.i_theta;
        let fin = fin.clamp(-g.delta_max, g.delta_max);
        let b = match &c.allocation {
            Some(a) => a.fin_effectiveness(m.u),
            None => g.fin_effectiveness,
        };
        let e_u = c.gains.u_d - m.u;
        self.errors = [e_z, e_theta, e_u];
        Demand::forces(
            c.vehicle.m11 * (g.k_pu * e_u + g.k_iu * self.i_u),
            b * fin,
            f64::NAN,
        )
    }

    #[inline]
    fn advance(
        &mut self,
        params: &PidDepthParams,
        _: &Dynamics,
        s: &Sample,
        d: &Demand<NoSignals>,
        applied: &Command,
    ) {
        let (c, g) = (&params.common, &params.pid);
        let t_s = c.sample_time;
        let [e_z, e_theta, e_u] = self.errors;
        self.i_z += t_s * e_z;
        self.i_theta += t_s * e_theta;
        // Conditional anti-windup: hold the surge integral while the force is clipped in
        // the direction the error pushes it.
        let clipped = (d.f_u - applied.f_u).abs() > 1e-9 * d.f_u.abs().max(1.0);
        if !(clipped && (e_u > 0.0) == (d.f_u > applied.f_u)) {
            self.i_u += t_s * e_u;
        }
        self.z_d = if g.reference_filter {
            let speed = crate::elementary::sqrt(s.m.u * s.m.u + s.m.w * s.m.w);
            let omega = if speed < 1.0 {
                g.omega_ref / 2.0
            } else {
                g.omega_ref
            };
            let a = crate::elementary::exp(-omega * t_s);
            a * self.z_d + (1.0 - a) * self.z_ref
        } else {
            self.z_ref
        };
    }

    type Saved = Self;

    #[inline(always)]
    fn save(&self) -> Self {
        *self
    }

    #[inline(always)]
    fn restore(&mut self, saved: Self) {
        *self = saved;
    }

    #[inline]
    fn state(&self) -> PidDepthState {
        PidDepthState {
            z_d: self.z_d,
            i_z: self.i_z,
            i_theta: self.i_theta,
            i_u: self.i_u,
            omega_below: self.omega_below,
        }
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::allocation::{FinPropeller, FinPropellerParams};
    use crate::controller::{Controller, Measurement};
    use crate::path::{LinePath, StepPath};
    use crate::remus100::Remus100;

    fn level(z: f64) -> Measurement {
        Measurement {
            x: 10.0,
            z,
            theta: 0.0,
            u: 1.5,
            w: 0.0,
            q: 0.0,
        }
    }

    fn remus_params() -> PidDepthParams {
        let mut common = CommonParams::table4();
        common.vehicle = Remus100::PRESTERO.nominal_model(1.5);
        common.gains.u_d = 1.5;
        common.allocation =
            Some(FinPropeller::new(&Remus100::PRESTERO, &FinPropellerParams::REMUS100).unwrap());
        PidDepthParams {
            common,
            pid: PidGains::MSS_REMUS100,
        }
    }

    #[test]
    fn first_step_by_hand_on_remus() {
        // 1 m above the 50 m step path: z_d starts at z = 49, so e_z = 0, θ_d = 0, and
        // the first fin command is 0; the surge PI asks for nothing at u = u_d.
        let mut c = PidDepth::new(remus_params(), StepPath::paper(), 0.0).unwrap();
        let cmd = c.step(&level(49.0)).unwrap();
        assert_eq!(cmd.f_q, 0.0);
        assert_eq!(cmd.f_u, 0.0);
        assert!(c.telemetry().q_d.is_nan(), "pid-depth has no q_d");
        // Second step: z_d moved towards 50 by (1 − e^{−0.02·0.001})·1 m; e_z = 49 − z_d.
        c.step(&level(49.0)).unwrap();
        let z_d = 49.0 + (1.0 - libm::exp(-0.02 * 0.001));
        let theta_d = 0.1 * (49.0 - z_d);
        let fin = 5.0 * (0.0 - theta_d); // above the reference θ_d < 0 (nose down)
        assert!(fin > 0.0, "above the path the fin pitches the nose down");
        let act = c.telemetry();
        let b = -6.15 * 2.25;
        assert!(
            (act.f_q_cmd - b * fin).abs() < 1e-12,
            "{} vs {}",
            act.f_q_cmd,
            b * fin
        );
    }

    #[test]
    fn the_allocation_gives_back_the_autopilots_fin_angle() {
        let mut c = PidDepth::new(remus_params(), StepPath::paper(), 0.0).unwrap();
        let mut m = level(49.0);
        m.theta = 0.02;
        m.q = 0.01;
        let cmd = c.step(&m).unwrap();
        let fin = 5.0 * 0.02 + 2.0 * 0.01;
        let delta = cmd.actuators.unwrap().delta;
        assert!((delta - fin).abs() < 1e-15, "{delta} vs {fin}");
    }

    #[test]
    fn integrators_and_surge_pi() {
        let mut p = remus_params();
        p.pid.omega_ref = 0.0; // hold z_d = z(0)
        let mut c = PidDepth::new(p, StepPath::paper(), 0.0).unwrap();
        let mut m = level(49.0);
        m.u = 1.4;
        c.step(&m).unwrap();
        m.z = 49.5; // 0.5 m below z_d now
        for _ in 0..1000 {
            c.step(&m).unwrap();
        }
        // After 1000 samples with e_z = 0.5: I_z = 0.5 s·m (the first sample's e_z was 0).
        let t = c.telemetry();
        // F_u = m11 [1·0.1 + 0.1·I_u], I_u = 1001·0.001·0.1 (before this sample: 1000).
        let m11 = Remus100::PRESTERO.nominal_model(1.5).m11;
        let i_u = 1000.0 * 0.001 * 0.1;
        assert!(
            (t.f_u_cmd - m11 * (0.1 + 0.1 * i_u)).abs() < 1e-9,
            "{}",
            t.f_u_cmd
        );
        // Below the (held) reference the autopilot pitches nose up: fin < 0, torque > 0.
        assert!(t.f_q_cmd > 0.0 && c.step(&m).unwrap().actuators.unwrap().delta < 0.0);
    }

    #[test]
    fn depth_below_the_vehicle_on_a_line() {
        // A line climbing at 0.1 rad through (0, 20): z_F at x = 10 is 20 − 10 tan 0.1.
        let path = LinePath {
            x0: 0.0,
            z0: 20.0,
            gamma: 0.1,
        };
        let w = parameter_below(&path, 10.0, 0.0);
        assert!((path.point(w).x - 10.0).abs() < 1e-12);
        assert!((path.point(w).z - (20.0 - 10.0 * libm::tan(0.1))).abs() < 1e-12);
    }

    #[test]
    fn paper_vehicle_scaling_and_validation() {
        let g = PidGains::paper_vehicle();
        assert!(
            (g.fin_effectiveness + 6746.0).abs() < 1.0,
            "{}",
            g.fin_effectiveness
        );
        let mut bad = g;
        bad.t_z = 0.0;
        assert_eq!(bad.validate().unwrap_err().key, "controller.pid.t_z");
        bad = g;
        bad.k_ptheta = f64::NAN;
        assert_eq!(bad.validate().unwrap_err().key, "controller.pid.k_ptheta");
    }
}
