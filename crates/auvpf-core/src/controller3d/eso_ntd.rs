//! Controller 1 in 3-D (SPEC §17): the paper's method in both planes, decoupled.
//!
//! Vertical plane as §4, with the errors, course error and path-angle rate of the 3-D
//! frame ([`crate::guidance3d`]):
//! - q_d = π̇_v + v̇_LOS + d̂_v − k1(v_e − v_LOS), NTD on q_d → (q_c, q̇_c),
//! - F_q = m33[−k4(q − q_c) + q̇_c − d̂_q − F13] + B L sinθ,
//! - F_u = m11[−k3(u − u_d) − d̂_u − F11], with F11 now holding the sway-yaw term
//!   +(m22/m11) v r of the surge equation,
//! - ESOs d̂_u (b = F11 + F_u/m11), d̂_w (b = F12, reported), d̂_q
//!   (b = F13 − B L sinθ/m33 + F_q/m33), d̂_v (b = q − π̇_v, v̇_e = q − d_v − π̇_v).
//!
//! Horizontal plane, its mirror with the rudder's yaw torque F_r:
//! - χ̇_e = ψ̇ + d_β − π̇_h, with **ψ̇ approximated by r**: the ESO d̂_β (b = r − π̇_h)
//!   takes the difference (q sφ + r cφ)/cθ − r with the sideslip rate and the roll's
//!   share of the course rate; in a steady turn it is a constant, which an ESO removes;
//! - r_d = π̇_h + χ̇_LOS − d̂_β − k5(χ_e − χ_LOS), NTD on r_d → (r_c, ṙ_c),
//! - F_r = m33^h[−k6(r − r_c) + ṙ_c − d̂_r − F33^h],
//! - ESOs d̂_r (b = F33^h + F_r/m33^h) and the sway d̂_v^h (b = F22^h, reported).
//!
//! The inputs inside the ESOs are the applied ones (the allocation mapped back). Roll is
//! unactuated and left to z_g W; its effects are uncertainty for the ESOs.

use super::common::CommonParams3d;
use super::frame::{Demand3d, Law3d, Nominal3d, PathFollower3d, Sample3d};
use crate::controller::{EsoParams, NtdParams};
use crate::differentiator::Ntd;
use crate::error::{finite, ParamError};
use crate::key::{key, keyed};
use crate::observer::ReducedOrderEso;
use crate::path3::Path3;
use crate::state3d::Command3d;

crate::signals! {
    /// What Controller 1 in 3-D reports about a sample, beyond the frame's signals.
    pub struct EsoNtd3dSignals {
        /// Desired pitch rate q_d.
        q_d: "rad/s",
        /// Desired yaw rate r_d.
        r_d: "rad/s",
        /// Surge disturbance estimate d̂_u.
        d_u_hat: "m/s²",
        /// Heave disturbance estimate d̂_w.
        d_w_hat: "m/s²",
        /// Pitch disturbance estimate d̂_q.
        d_q_hat: "rad/s²",
        /// Attack-angle rate estimate d̂_v (vertical course).
        d_v_hat: "rad/s",
        /// Sway disturbance estimate d̂_v^h.
        d_vh_hat: "m/s²",
        /// Yaw disturbance estimate d̂_r.
        d_r_hat: "rad/s²",
        /// Sideslip-rate estimate d̂_β (horizontal course).
        d_beta_hat: "rad/s",
        /// Vertical NTD output q_c.
        q_c: "rad/s",
        /// Vertical NTD rate q̇_c.
        q_c_dot: "rad/s²",
        /// Horizontal NTD output r_c.
        r_c: "rad/s",
        /// Horizontal NTD rate ṙ_c.
        r_c_dot: "rad/s²",
    }
}

/// All parameters of Controller 1 in 3-D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoNtd3dParams {
    /// Shared parameters (both planes' gains, models, allocation).
    pub common: CommonParams3d,
    /// Vertical-plane ESO bandwidths (the horizontal ones default to these).
    pub eso: EsoParams,
    /// Vertical-plane NTD (the horizontal one defaults to it).
    pub ntd: NtdParams,
}

impl EsoNtd3dParams {
    /// The surge observer's bandwidth on the 6-DOF REMUS 100, rad/s.
    ///
    /// NOTE: Table 4's ω1 = 20 rad/s does not suit the 6-DOF vehicle. Its roll mode is
    /// nearly undamped (4.95 rad/s, ζ ≈ 0.5 %: Prestero's roll drag is quadratic only),
    /// and the propeller's torque K_Q n|n| couples the surge loop to it: a surge observer
    /// fast enough to answer the roll's share of the surge acceleration (−m z_g p r, …)
    /// modulates the propeller at the roll frequency and pumps the roll into a ±15° limit
    /// cycle, which drives the stern plane to its stop and leaves z_e ≈ 7 cm on the helix
    /// (`crates/auvpf-sim/tests/three_d_closed_loop.rs`). At 5 rad/s (10 works too) it
    /// stays clear, and the 3-D cross-track over the helix's third turn is 3.5e-8 m.
    pub const REMUS100_OMEGA1: f64 = 5.0;

    /// The REMUS 100 with `remus-tanh`'s gains in both planes (Table 4's ESOs and NTD),
    /// except the surge observer's bandwidth, [`EsoNtd3dParams::REMUS100_OMEGA1`].
    pub fn remus100() -> Self {
        Self {
            common: CommonParams3d::remus100(),
            eso: EsoParams {
                omega1: Self::REMUS100_OMEGA1,
                ..EsoParams::TABLE4
            },
            ntd: NtdParams::TABLE4,
        }
    }
}

/// The seven observers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Observers {
    u: ReducedOrderEso,
    w: ReducedOrderEso,
    q: ReducedOrderEso,
    /// Vertical course (d_v).
    v_e: ReducedOrderEso,
    /// Sway (d_v^h).
    v: ReducedOrderEso,
    r: ReducedOrderEso,
    /// Horizontal course (d_β).
    chi_e: ReducedOrderEso,
}

/// The law of Controller 1 in 3-D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EsoNtd3dLaw {
    eso: Observers,
    ntd_q: Ntd,
    ntd_r: Ntd,
    /// k5, k6 resolved, 1/s.
    k5: f64,
    k6: f64,
    initialised: bool,
}

/// Controller 1 in 3-D over any 3-D path `P`.
pub type EsoNtd3d<P> = PathFollower3d<EsoNtd3dLaw, P>;

impl Law3d for EsoNtd3dLaw {
    type Params = EsoNtd3dParams;
    type Signals = EsoNtd3dSignals;
    const NAME: &'static str = "eso-ntd-backstepping";

    fn common(params: &EsoNtd3dParams) -> &CommonParams3d {
        &params.common
    }

    fn new(params: &EsoNtd3dParams) -> Result<Self, ParamError> {
        let c = &params.common;
        let (t_s, e, h) = (c.sample_time, &params.eso, &c.horizontal);
        let eso = |key, omega| ReducedOrderEso::new(key, omega, t_s);
        let ntd_r = h.ntd.r.unwrap_or(params.ntd.r);
        let ntd_h = h.ntd.h.unwrap_or(params.ntd.h);
        // The horizontal NTD reuses the vertical group's fields under its own table.
        let ntd_r = keyed!("controller.horizontal", h => ntd.r, ntd_r);
        let ntd_h = keyed!("controller.horizontal", h => ntd.h, ntd_h);
        finite(ntd_r.key, ntd_r.value)?;
        finite(ntd_h.key, ntd_h.value)?;
        Ok(Self {
            eso: Observers {
                u: eso(key!("controller.eso", e.omega1), e.omega1)?,
                w: eso(key!("controller.eso", e.omega2), e.omega2)?,
                q: eso(key!("controller.eso", e.omega3), e.omega3)?,
                v_e: eso(key!("controller.eso", e.omega4), e.omega4)?,
                v: eso(
                    key!("controller.horizontal", h => eso.omega_v),
                    h.eso.omega_v.unwrap_or(e.omega2),
                )?,
                r: eso(
                    key!("controller.horizontal", h => eso.omega_r),
                    h.eso.omega_r.unwrap_or(e.omega3),
                )?,
                chi_e: eso(
                    key!("controller.horizontal", h => eso.omega_beta),
                    h.eso.omega_beta.unwrap_or(e.omega4),
                )?,
            },
            ntd_q: Ntd::new(
                keyed!("controller", params => ntd.r),
                keyed!("controller", params => ntd.h),
                t_s,
            )?,
            ntd_r: Ntd::new(ntd_r, ntd_h, t_s)?,
            k5: c.horizontal.k5(&c.gains),
            k6: c.horizontal.k6(&c.gains),
            initialised: false,
        })
    }

    #[inline]
    fn command<P: Path3>(
        &mut self,
        params: &EsoNtd3dParams,
        model: &Nominal3d,
        s: &Sample3d,
        _: &P,
    ) -> Demand3d<EsoNtd3dSignals> {
        let c = &params.common;
        let (m, g) = (&s.m, &s.g);
        let eso = &mut self.eso;
        if !self.initialised {
            eso.u.initialise(m.u);
            eso.w.initialise(m.w);
            eso.q.initialise(m.q);
            eso.v_e.initialise(g.v_e);
            eso.v.initialise(m.v);
            eso.r.initialise(m.r);
            eso.chi_e.initialise(g.chi_e);
        }
        let d_u_hat = eso.u.estimate(m.u);
        let d_w_hat = eso.w.estimate(m.w);
        let d_q_hat = eso.q.estimate(m.q);
        let d_v_hat = -eso.v_e.estimate(g.v_e);
        let d_vh_hat = eso.v.estimate(m.v);
        let d_r_hat = eso.r.estimate(m.r);
        let d_beta_hat = eso.chi_e.estimate(g.chi_e);
        let q_d = g.pi_v_dot + g.v_los_dot + d_v_hat - c.gains.k1 * g.v_e_tilde;
        let r_d = g.pi_h_dot + g.chi_los_dot - d_beta_hat - self.k5 * g.chi_e_tilde;
        if !self.initialised {
            self.ntd_q.initialise(q_d);
            self.ntd_r.initialise(r_d);
            self.initialised = true;
        }
        let (q_c, q_c_dot) = (self.ntd_q.value(), self.ntd_q.rate());
        let (r_c, r_c_dot) = (self.ntd_r.value(), self.ntd_r.rate());
        let body = m.vertical().body();
        let vertical = &model.vertical;
        let (gains, v) = (&c.gains, &c.vehicle);
        let f_u = v.m11 * (-gains.k3 * (m.u - gains.u_d) - d_u_hat - model.f11(m));
        let a_q = -gains.k4 * (m.q - q_c) + q_c_dot - d_q_hat;
        let f_q = v.m33 * (a_q - vertical.f13(&body)) + vertical.restoring_moment(m.theta);
        let f33 = model.horizontal.f33(m.u, m.v, m.r);
        let f_r = model.horizontal.m33() * (-self.k6 * (m.r - r_c) + r_c_dot - d_r_hat - f33);
        Demand3d {
            f_u,
            f_q,
            f_r,
            fins: None,
            signals: EsoNtd3dSignals {
                q_d,
                r_d,
                d_u_hat,
                d_w_hat,
                d_q_hat,
                d_v_hat,
                d_vh_hat,
                d_r_hat,
                d_beta_hat,
                q_c,
                q_c_dot,
                r_c,
                r_c_dot,
            },
        }
    }

    #[inline]
    fn advance(
        &mut self,
        params: &EsoNtd3dParams,
        model: &Nominal3d,
        s: &Sample3d,
        d: &Demand3d<EsoNtd3dSignals>,
        applied: &Command3d,
    ) {
        let (m, g) = (&s.m, &s.g);
        let v = &params.common.vehicle;
        let body = m.vertical().body();
        let vertical = &model.vertical;
        let h = &model.horizontal;
        let f11 = model.f11(m);
        let b_q = vertical.f13(&body) + (applied.f_q - vertical.restoring_moment(m.theta)) / v.m33;
        self.eso.u.advance(m.u, f11 + applied.f_u / v.m11);
        self.eso.w.advance(m.w, vertical.f12(&body));
        self.eso.q.advance(m.q, b_q);
        self.eso.v_e.advance(g.v_e, m.q - g.pi_v_dot);
        self.eso.v.advance(m.v, h.f22(m.u, m.v, m.r));
        self.eso
            .r
            .advance(m.r, h.f33(m.u, m.v, m.r) + applied.f_r / h.m33());
        self.eso.chi_e.advance(g.chi_e, m.r - g.pi_h_dot);
        self.ntd_q.advance(d.signals.q_d);
        self.ntd_r.advance(d.signals.r_d);
    }

    fn carry_state(&mut self, running: &Self) {
        // The ESOs keep their new ω·T, the NTDs their new r and h; k5, k6 stay the new.
        let (e, r) = (&mut self.eso, &running.eso);
        for (new, old) in [
            (&mut e.u, &r.u),
            (&mut e.w, &r.w),
            (&mut e.q, &r.q),
            (&mut e.v_e, &r.v_e),
            (&mut e.v, &r.v),
            (&mut e.r, &r.r),
            (&mut e.chi_e, &r.chi_e),
        ] {
            new.set_state(old.state());
        }
        self.ntd_q.set(running.ntd_q.value(), running.ntd_q.rate());
        self.ntd_r.set(running.ntd_r.value(), running.ntd_r.rate());
        self.initialised = running.initialised;
    }

    fn reset(&mut self) {
        self.initialised = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Controller;
    use crate::controller3d::{Controller3d, Measurement3d};
    use crate::path::TanhPath;
    use crate::path3::{Helix, InVerticalPlane};
    use crate::signal::Signals;

    #[test]
    fn first_step_by_hand_on_a_helix() {
        // 2 m to port of the helix's start, level at 1.5 m/s heading +x, with a little
        // yaw rate; the first sample: estimates 0, r_c = r_d, ṙ_c = 0.
        let p = EsoNtd3dParams::remus100();
        let mut c = EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap();
        let m = Measurement3d {
            y: -2.0,
            z: 10.0,
            u: 1.5,
            r: 0.02,
            ..Measurement3d::default()
        };
        let cmd = c.step(&m);
        let f = *c.frame_signals();
        let l = *c.law_signals();
        assert_eq!((l.d_r_hat, l.d_beta_hat, l.d_vh_hat), (0.0, 0.0, 0.0));
        assert!((f.y_e + 2.0).abs() < 1e-15);
        // Heading +x at the start of a helix descending 5 m per turn: the velocity is
        // level, the path descends, so v_e = −π_v > 0 (above the path's direction).
        let pi_v = -libm::atan(5.0 / (2.0 * core::f64::consts::PI * 30.0));
        assert!((f.v_e + pi_v).abs() < 1e-12, "{} vs {}", f.v_e, -pi_v);
        // χ_LOS = atan(2/3.2) (to starboard, back to the path); χ_e = 0.
        assert!((f.chi_los - libm::atan(2.0 / 3.2)).abs() < 1e-15);
        // r_d = π̇_h + χ̇_LOS − 0 − k5(0 − χ_LOS); F_r = m33^h[−k6(r − r_d) − F33^h].
        let h = crate::horizontal::HorizontalModel::remus100();
        let k6 = 0.5;
        let f33 =
            (-(h.m22 - p.common.vehicle.m11) * 1.5 * 0.0 - h.d33 * 0.02 - h.dr2 * 0.02 * 0.02)
                / h.m33;
        let f_r = h.m33 * (-k6 * (0.02 - l.r_d) - f33);
        assert!((f.f_r_cmd - f_r).abs() < 1e-12, "{} vs {f_r}", f.f_r_cmd);
        assert_eq!((l.r_c, l.r_c_dot), (l.r_d, 0.0));
        // The rudder: δ_r = F_r/(N_uuδr u²), clipped; a yaw torque to starboard (F_r > 0)
        // needs a negative rudder.
        assert!(f.f_r_cmd > 0.0 && cmd.fins.delta_r < 0.0);
        assert!((cmd.f_r - (-6.15 * 2.25 * cmd.fins.delta_r)).abs() < 1e-12);
    }

    #[test]
    fn on_a_vertical_plane_path_it_is_controller_1() {
        // Fed a vertical-plane measurement on the tanh path, the 3-D law gives §4's
        // surge force and pitch torque (to round-off: its angles come from the ground
        // velocity) and no yaw torque.
        let p = EsoNtd3dParams {
            common: CommonParams3d {
                gains: crate::controller::Gains {
                    u_d: 2.0,
                    ..crate::controller::Gains::table4()
                },
                ..CommonParams3d::remus100()
            },
            eso: EsoParams::TABLE4,
            ..EsoNtd3dParams::remus100()
        };
        let mut two_params = crate::controller::EsoNtdParams::table4();
        two_params.common.vehicle = p.common.vehicle;
        two_params.common.gains = p.common.gains;
        two_params.common.allocation = Some(p.common.allocation.stern);
        let mut three = EsoNtd3d::new(p, InVerticalPlane(TanhPath::paper()), 0.0).unwrap();
        let mut two =
            crate::controller::EsoNtdBackstepping::new(two_params, TanhPath::paper(), 0.0).unwrap();
        for k in 0..50 {
            let t = k as f64 * 0.001;
            let m = Measurement3d {
                x: 2.0 + 1.5 * t,
                z: 11.0 - 0.1 * t,
                theta: 0.02 + 0.1 * t,
                u: 1.5,
                w: 0.05,
                q: 0.1,
                ..Measurement3d::default()
            };
            let a = three.step(&m);
            let b = two.step(&m.vertical()).unwrap();
            let close = |x: f64, y: f64| (x - y).abs() < 1e-11 * (1.0 + y.abs());
            let t2 = two.telemetry();
            assert!(close(three.frame_signals().f_q_cmd, t2.f_q_cmd), "k = {k}");
            assert!(close(three.frame_signals().f_u_cmd, t2.f_u_cmd), "k = {k}");
            assert!(close(a.f_q, b.f_q) && close(a.f_u, b.f_u));
            let mut values = [0.0; 16];
            let n = two.write_signals(&mut values);
            let q_c = values[..n][two.signals().position("q_c").unwrap()];
            assert!(close(three.law_signals().q_c, q_c));
            assert_eq!(
                (a.f_r, a.fins.delta_r, three.law_signals().r_d),
                (0.0, 0.0, 0.0)
            );
        }
    }

    #[test]
    fn spec_17_columns_are_declared() {
        // SPEC §17's Outputs: y, phi, psi, v, p, r (the state), y_F, y_e, chi_e, chi_los,
        // F_r, F_r_cmd, r_d, d_r_hat, d_beta_hat, r_c, r_c_dot (the controller), delta_r,
        // delta_r_cmd (the actuators).
        let c = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
        let mut names: std::vec::Vec<&str> = c
            .signal_list()
            .iter()
            .flat_map(|l| l.iter().map(|s| s.name))
            .collect();
        names.extend(crate::state3d::State3d::NAMES);
        names.extend(crate::state3d::Fins::NAMES);
        names.extend(crate::state3d::Fins::COMMAND_NAMES);
        for col in [
            "y",
            "phi",
            "psi",
            "v",
            "p",
            "r",
            "y_F",
            "y_e",
            "chi_e",
            "chi_los",
            "F_r",
            "F_r_cmd",
            "r_d",
            "d_r_hat",
            "d_beta_hat",
            "r_c",
            "r_c_dot",
            "delta_r",
            "delta_r_cmd",
        ] {
            assert!(names.contains(&col), "{col} is not declared");
        }
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(
            unique.len(),
            names.len(),
            "a column is declared twice: {names:?}"
        );
        // Every signal has a unit and a doc; the visitor gives them in the list's order.
        let mut visited = std::vec::Vec::new();
        c.visit_signals(&mut |s, _| visited.push(s.name));
        let listed: std::vec::Vec<&str> = c
            .signal_list()
            .iter()
            .flat_map(|l| l.iter().map(|s| s.name))
            .collect();
        assert_eq!(visited, listed);
        assert!(EsoNtd3dSignals::SIGNALS
            .iter()
            .all(|s| !s.unit.is_empty() && !s.description.is_empty()));
    }

    #[test]
    fn bad_horizontal_keys_are_refused_by_name() {
        let mut p = EsoNtd3dParams::remus100();
        p.common.horizontal.eso.omega_r = Some(5000.0);
        assert_eq!(
            EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap_err().key,
            "controller.horizontal.eso.omega_r"
        );
        let mut p = EsoNtd3dParams::remus100();
        p.common.horizontal.ntd.h = Some(-1.0);
        assert_eq!(
            EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap_err().key,
            "controller.horizontal.ntd.h"
        );
        let mut p = EsoNtd3dParams::remus100();
        p.common.horizontal.k5 = Some(f64::NAN);
        assert_eq!(
            EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap_err().key,
            "controller.horizontal.k5"
        );
        // The sampled-loop bound |k|·T < 2 of the vertical gains holds for k5 and k6 too
        // (1.99/T passes, 2/T does not), and for k1, k3, k4 in 3-D.
        let t = EsoNtd3dParams::remus100().common.sample_time;
        for (key, set) in [
            (
                "controller.horizontal.k5",
                (|p, k| p.common.horizontal.k5 = Some(k)) as fn(&mut EsoNtd3dParams, f64),
            ),
            ("controller.horizontal.k6", |p, k| {
                p.common.horizontal.k6 = Some(k)
            }),
            ("controller.k1", |p, k| p.common.gains.k1 = k),
            ("controller.k4", |p, k| p.common.gains.k4 = k),
        ] {
            let mut p = EsoNtd3dParams::remus100();
            set(&mut p, 1.99 / t);
            assert!(
                EsoNtd3d::new(p, Helix::remus(), 0.0).is_ok(),
                "{key} just inside"
            );
            set(&mut p, 2.0 / t);
            let e = EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap_err();
            assert_eq!(e.key, key);
            assert!(matches!(
                e.violation,
                crate::error::Violation::SampledLoopDiverges { .. }
            ));
        }
        let mut p = EsoNtd3dParams::remus100();
        p.common.horizontal.delta = Some(0.0);
        assert_eq!(
            EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap_err().key,
            "controller.horizontal.delta"
        );
        // A non-finite measurement gives nothing and changes nothing.
        let mut c = EsoNtd3d::new(EsoNtd3dParams::remus100(), Helix::remus(), 0.0).unwrap();
        assert_eq!(
            c.step(&Measurement3d {
                psi: f64::NAN,
                ..Default::default()
            }),
            Command3d::default()
        );
        assert_eq!(c.frame_signals().omega, 0.0);
    }

    /// A smooth measurement near the helix's start at sample k (T = 1 ms).
    fn measurement(k: usize) -> Measurement3d {
        let t = k as f64 * 0.001;
        Measurement3d {
            x: 1.5 * t,
            y: -2.0 + 0.2 * t,
            z: 10.0 + 0.05 * t,
            phi: -0.1,
            theta: -0.05 + 0.02 * t,
            psi: 0.03 * t,
            u: 1.5,
            v: 0.01,
            w: -0.02,
            q: 0.01,
            r: 0.02 + 0.01 * t,
            ..Measurement3d::default()
        }
    }

    /// Every signal of samples `from..to` (frame and law), and the commands.
    fn run3d<C: Controller3d>(c: &mut C, from: usize, to: usize) -> std::vec::Vec<f64> {
        let mut out = std::vec::Vec::new();
        for k in from..to {
            let cmd = c.step(&measurement(k));
            out.extend(cmd.fins.values());
            c.visit_signals(&mut |_, v| out.push(v));
        }
        out
    }

    #[test]
    fn retuning_to_the_same_parameters_changes_nothing() {
        // ILOS in both planes: the guidance laws' states are carried too.
        let mut p = EsoNtd3dParams::remus100();
        p.common.guidance.kind = crate::guidance::GuidanceKind::Ilos;
        let mut a = EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap();
        let mut b = a.clone();
        let ra = run3d(&mut a, 0, 300);
        let mut rb = run3d(&mut b, 0, 150);
        b.retune(p).unwrap();
        rb.extend(run3d(&mut b, 150, 300));
        assert_eq!(ra, rb);
        // The same for the baseline, whose state is its integrators and filters.
        let q = crate::controller3d::PidDepthHeadingParams::remus100();
        let mut a = crate::controller3d::PidDepthHeading::new(q, Helix::remus(), 0.0).unwrap();
        let mut b = a.clone();
        let ra = run3d(&mut a, 0, 300);
        let mut rb = run3d(&mut b, 0, 150);
        b.retune(q).unwrap();
        rb.extend(run3d(&mut b, 150, 300));
        assert_eq!(ra, rb);
    }

    #[test]
    fn a_new_yaw_gain_acts_from_the_next_sample_with_the_state_kept() {
        let p = EsoNtd3dParams::remus100();
        let mut a = EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap();
        run3d(&mut a, 0, 200);
        let mut b = a.clone();
        let mut q = p;
        q.common.horizontal.k6 = Some(1.25);
        b.retune(q).unwrap();
        assert_eq!(b.frame_signals(), a.frame_signals());
        let m = measurement(200);
        a.step(&m);
        b.step(&m);
        // F_r = m33^h[−k6(r − r_c) + ṙ_c − d̂_r − F33^h] with r_c, ṙ_c, d̂_r carried:
        // the new k6 (0.5 → 1.25) changes F_r by −m33^h Δk6 (r − r_c), nothing else.
        let (la, lb) = (*a.law_signals(), *b.law_signals());
        assert_eq!(
            (la.r_c, la.r_c_dot, la.d_r_hat),
            (lb.r_c, lb.r_c_dot, lb.d_r_hat)
        );
        let m33 = p
            .common
            .horizontal_model
            .dynamics(p.common.vehicle.m11)
            .m33();
        let expected = -m33 * (1.25 - 0.5) * (m.r - la.r_c);
        let got = b.frame_signals().f_r_cmd - a.frame_signals().f_r_cmd;
        assert!(expected.abs() > 1e-3, "{expected}");
        assert!((got - expected).abs() < 1e-9 * m33, "{got} vs {expected}");
        assert_eq!(b.frame_signals().f_q_cmd, a.frame_signals().f_q_cmd);
        assert_eq!(b.frame_signals().f_u_cmd, a.frame_signals().f_u_cmd);
        assert_eq!(b.frame_signals().omega, a.frame_signals().omega);
    }

    #[test]
    fn a_refused_retune_changes_nothing() {
        let p = EsoNtd3dParams::remus100();
        let mut a = EsoNtd3d::new(p, Helix::remus(), 0.0).unwrap();
        run3d(&mut a, 0, 50);
        let mut b = a.clone();
        let mut q = p;
        q.common.horizontal.eso.omega_r = Some(5000.0);
        assert_eq!(
            b.retune(q).unwrap_err().key,
            "controller.horizontal.eso.omega_r"
        );
        let mut q = p;
        q.common.horizontal.delta = Some(0.0);
        assert_eq!(b.retune(q).unwrap_err().key, "controller.horizontal.delta");
        let mut q = p;
        q.common.sample_time = 0.002;
        assert_eq!(b.retune(q).unwrap_err().key, "sample_time");
        let mut q = p;
        q.common.guidance.kind = crate::guidance::GuidanceKind::Alos;
        assert_eq!(b.retune(q).unwrap_err().key, "controller.guidance.kind");
        assert_eq!(run3d(&mut a, 50, 100), run3d(&mut b, 50, 100));
    }
}
