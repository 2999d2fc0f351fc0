//! The sampling frame every 3-D controller shares (SPEC §5 in 3-D) and the [`Law3d`] each
//! supplies. At sample k the frame
//! 1. refuses a non-finite measurement (zero commands, state untouched);
//! 2. evaluates the path at ω_k and the guidance in both planes ([`crate::guidance3d`]);
//! 3. asks the law for its forces ([`Law3d::command`], which initialises the law's state
//!    on the first sample);
//! 4. limits F_u and F_q and allocates F_u, F_q, F_r to the propeller, stern plane and
//!    rudder, mapping the commands back to the forces they give;
//! 5. lets the law advance with those applied forces ([`Law3d::advance`]), advances ω and
//!    the guidance laws' states by forward Euler, and records the telemetry.

use super::common::CommonParams3d;
use super::hold::{DepthHeadingHold, Followed3d};
use super::interface::{Controller3d, FrameSignals};
use crate::error::{ParamError, Violation};
use crate::euler::EulerTrig;
use crate::frenet3::PathFrame;
use crate::guidance3d::{Guidance3d, Guidance3dState};
use crate::horizontal::HorizontalDynamics;
use crate::key::{key, keyed};
use crate::model::Dynamics;
use crate::path3::Path3;
use crate::signal::{Signal, Signals};
use crate::state3d::{Command3d, Fins, Measurement3d};

/// The nominal model a 3-D law uses, prepared once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nominal3d {
    /// Vertical plane (F11, F12, F13, B L sin θ).
    pub vertical: Dynamics,
    /// Horizontal plane (F22, F33, the surge coupling).
    pub horizontal: HorizontalDynamics,
}

impl Nominal3d {
    /// F11 in 3-D: the vertical-plane F11 plus (m22/m11) v r, m/s².
    #[inline]
    pub fn f11(&self, m: &Measurement3d) -> f64 {
        self.vertical.f11(&m.vertical().body()) + self.horizontal.surge_coupling(m.v, m.r)
    }
}

/// Everything a law sees at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample3d {
    /// The measurement at t_k.
    pub m: Measurement3d,
    /// Its attitude's trigonometry.
    pub trig: EulerTrig,
    /// Errors, course errors, ṡ and both planes' LOS at ω_k.
    pub g: Guidance3dState,
}

/// What a law commands at one sample, before the limits and the allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Demand3d<S> {
    /// Surge force F_u, N.
    pub f_u: f64,
    /// Pitch torque F_q, N·m.
    pub f_q: f64,
    /// Yaw torque F_r, N·m.
    pub f_r: f64,
    /// Actuator commands given directly instead of forces, when the law has them.
    pub fins: Option<Fins>,
    /// The law's own signals at this sample.
    pub signals: S,
}

/// A 3-D control law: the only part of a 3-D controller that is not the shared frame.
pub trait Law3d: Sized {
    /// The controller's parameters (containing the [`CommonParams3d`]).
    type Params;
    /// The law's signals, declared once with [`crate::signals!`].
    type Signals: Signals + Copy + Default;
    /// Machine name.
    const NAME: &'static str;

    /// The shared parameters inside `params`.
    fn common(params: &Self::Params) -> &CommonParams3d;

    /// Validates the law's own parameters and makes its initial state.
    fn new(params: &Self::Params) -> Result<Self, ParamError>;

    /// The forces for sample `s` from the current state; initialises on the first sample.
    fn command<P: Path3>(
        &mut self,
        params: &Self::Params,
        model: &Nominal3d,
        s: &Sample3d,
        path: &P,
    ) -> Demand3d<Self::Signals>;

    /// Advances the state with `demand` and the `applied` forces.
    fn advance(
        &mut self,
        params: &Self::Params,
        model: &Nominal3d,
        s: &Sample3d,
        demand: &Demand3d<Self::Signals>,
        applied: &Command3d,
    );

    /// Takes over every state variable of `running` (the law being retuned: ESO states,
    /// NTD outputs, integrators, reference models, whether it has started), keeping the
    /// coefficients this law made from its own parameters ([`PathFollower3d::retune`]).
    fn carry_state(&mut self, running: &Self);

    /// Forgets all state.
    fn reset(&mut self);
}

/// A 3-D path-following controller: the shared frame around the law `L`, over any
/// [`Path3`] `P`.
#[derive(Debug, Clone)]
pub struct PathFollower3d<L: Law3d, P> {
    params: L::Params,
    model: Nominal3d,
    path: P,
    guidance: Guidance3d,
    law: L,
    frame: FrameSignals,
    signals: L::Signals,
    /// The guidance laws' states used at the last sample.
    states: Option<[(&'static str, f64); 2]>,
    /// The depth and heading hold in force, if any ([`Controller3d::hold`]).
    hold: Option<DepthHeadingHold>,
    /// The frame of `path` at the last step's ω, when that step followed the path (no
    /// hold) and `keep_path_frame` was set: [`Controller3d::path_frame`].
    path_frame: Option<PathFrame>,
    /// Whether a step keeps its frame ([`Controller3d::keep_path_frame`]).
    keep_path_frame: bool,
}

impl<L: Law3d, P: Path3> PathFollower3d<L, P> {
    /// Validates `params` (every error names its key) and starts the virtual target at
    /// ω = `omega0`.
    pub fn new(params: L::Params, path: P, omega0: f64) -> Result<Self, ParamError> {
        let c = L::common(&params);
        c.validate()?;
        let delta_h = c.horizontal.delta(&c.gains);
        let delta_h = keyed!("controller.horizontal", c.horizontal => delta, delta_h);
        let guidance = Guidance3d::new(&c.gains, delta_h, &c.guidance, omega0)?;
        Ok(Self {
            model: Nominal3d {
                vertical: c.vehicle.dynamics(),
                horizontal: c.horizontal_model.dynamics(c.vehicle.m11),
            },
            guidance,
            law: L::new(&params)?,
            params,
            path,
            frame: FrameSignals::default(),
            signals: L::Signals::default(),
            states: None,
            hold: None,
            path_frame: None,
            keep_path_frame: false,
        })
    }

    /// Changes the parameters of the running controller (an FMU's tunable parameters, as
    /// [`crate::controller::PathFollower::retune`] in the vertical plane); the new values
    /// act from the next [`Controller3d::step`] on.
    ///
    /// `params` is validated exactly as [`PathFollower3d::new`] validates it; a refused
    /// value (the error names its key) changes nothing. The nominal models, the guidance
    /// (both planes' look-ahead) and the law are rebuilt from `params`, then given back
    /// every state variable: the virtual target's ω and both planes' ILOS/ALOS states,
    /// the law's ([`Law3d::carry_state`]: Controller 1's seven ESO states and both NTDs'
    /// outputs, `pid-depth-heading`'s integrators and reference models), the telemetry of
    /// the last sample. Nothing is re-initialised. The sample time and the guidance
    /// law's kind are refused, as they would change what the state means. Allocates
    /// nothing.
    pub fn retune(&mut self, params: L::Params) -> Result<(), ParamError> {
        let (old, new) = (L::common(&self.params), L::common(&params));
        if new.sample_time.to_bits() != old.sample_time.to_bits() {
            return Err(ParamError::new(
                key!(new.sample_time),
                new.sample_time,
                Violation::Other("cannot change in a running controller"),
            ));
        }
        if new.guidance.kind != old.guidance.kind {
            return Err(ParamError::new(
                key!("controller.guidance", new.guidance.kind),
                f64::NAN,
                Violation::Structure("cannot change in a running controller"),
            ));
        }
        new.validate()?;
        let delta_h = new.horizontal.delta(&new.gains);
        let delta_h = keyed!("controller.horizontal", new.horizontal => delta, delta_h);
        let mut guidance =
            Guidance3d::new(&new.gains, delta_h, &new.guidance, self.guidance.omega())?;
        let mut law = L::new(&params)?;
        guidance.restore(self.guidance.snapshot());
        law.carry_state(&self.law);
        self.model = Nominal3d {
            vertical: new.vehicle.dynamics(),
            horizontal: new.horizontal_model.dynamics(new.vehicle.m11),
        };
        self.guidance = guidance;
        self.law = law;
        self.params = params;
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &L::Params {
        &self.params
    }

    /// The path being followed.
    pub fn path(&self) -> &P {
        &self.path
    }

    /// The law's signals of the last step.
    pub fn law_signals(&self) -> &L::Signals {
        &self.signals
    }

    /// The guidance state of the last sample's target (errors, rates, LOS angles) at the
    /// current ω, for a measurement `m`: what the next step will see.
    pub fn guidance_at(&self, m: &Measurement3d) -> Guidance3dState {
        let trig = EulerTrig::new(m.phi, m.theta, m.psi);
        self.guidance.evaluate(&self.followed(), m, &trig)
    }

    /// The virtual target's ω the next step will use, path units.
    pub fn omega(&self) -> f64 {
        self.guidance.omega()
    }

    /// The law, to change the inputs of a law driven from outside between samples (the
    /// simulator's `external3d` laws hold the command they are given).
    pub fn law_mut(&mut self) -> &mut L {
        &mut self.law
    }

    /// The depth and heading hold in force, if any.
    pub fn held(&self) -> Option<DepthHeadingHold> {
        self.hold
    }

    /// What the frame follows now: the path, or the hold.
    #[inline(always)]
    fn followed(&self) -> Followed3d<'_, P> {
        Followed3d {
            path: &self.path,
            hold: self.hold,
        }
    }
}

impl<L: Law3d, P: Path3> Controller3d for PathFollower3d<L, P> {
    #[inline]
    fn step(&mut self, m: &Measurement3d) -> Command3d {
        if !m.is_finite() {
            return Command3d::default();
        }
        let c = L::common(&self.params);
        let trig = EulerTrig::new(m.phi, m.theta, m.psi);
        let path = Followed3d {
            path: &self.path,
            hold: self.hold,
        };
        let s = Sample3d {
            m: *m,
            trig,
            g: self.guidance.evaluate(&path, m, &trig),
        };
        let d = self.law.command(&self.params, &self.model, &s, &path);
        let applied = match &d.fins {
            Some(fins) => c.allocation.direct(fins, m.u),
            None => {
                let (f_u, f_q) = c.limits.apply(d.f_u, d.f_q);
                c.allocation.allocate(f_u, f_q, d.f_r, m.u)
            }
        };
        self.law
            .advance(&self.params, &self.model, &s, &d, &applied);
        let omega = self.guidance.omega();
        self.states = self.guidance.states();
        self.guidance.advance(&s.g, c.sample_time);
        let (g, e) = (&s.g, &s.g.errors);
        let direct = d.fins.is_some();
        self.frame = FrameSignals {
            x_f: g.geometry.p_f[0],
            y_f: g.geometry.p_f[1],
            z_f: g.geometry.p_f[2],
            x_e: e.x_e,
            y_e: e.y_e,
            z_e: e.z_e,
            v_e: g.v_e,
            v_los: g.v_los,
            chi_e: g.chi_e,
            chi_los: g.chi_los,
            // Actuator commands given directly have no force command but what they give.
            f_u_cmd: if direct { applied.f_u } else { d.f_u },
            f_q_cmd: if direct { applied.f_q } else { d.f_q },
            f_r_cmd: if direct { applied.f_r } else { d.f_r },
            f_u: applied.f_u,
            f_q: applied.f_q,
            f_r: applied.f_r,
            omega,
        };
        self.signals = d.signals;
        // Only when asked, as the vertical plane's frame; under a hold the frame is the
        // level line's, not the path's.
        if self.keep_path_frame {
            self.path_frame = match self.hold {
                None => Some(s.g.frame),
                Some(_) => None,
            };
        }
        applied
    }

    fn frame_signals(&self) -> &FrameSignals {
        &self.frame
    }

    #[inline]
    fn path_frame(&self) -> Option<&PathFrame> {
        self.path_frame.as_ref()
    }

    fn keep_path_frame(&mut self, keep: bool) {
        self.keep_path_frame = keep;
        if !keep {
            self.path_frame = None;
        }
    }

    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64)) {
        self.frame.visit(f);
        self.signals.visit(f);
    }

    fn signal_list(&self) -> [&'static [Signal]; 2] {
        [FrameSignals::SIGNALS, L::Signals::SIGNALS]
    }

    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]> {
        self.states
    }

    fn hold(&mut self, hold: Option<(f64, f64)>) {
        self.hold = match (hold, self.hold) {
            (None, _) => None,
            (Some(_), Some(held)) => Some(held),
            (Some((depth, heading)), None) => Some(DepthHeadingHold::begin(
                &self.path,
                self.guidance.omega(),
                depth,
                heading,
            )),
        };
    }

    fn reset(&mut self, omega0: f64) {
        self.hold = None;
        self.guidance.reset(omega0);
        self.law.reset();
        self.frame = FrameSignals::default();
        self.signals = L::Signals::default();
        self.states = None;
        self.path_frame = None;
    }

    fn name(&self) -> &'static str {
        L::NAME
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller3d::{EsoNtd3d, EsoNtd3dParams};
    use crate::path3::Helix;

    /// The kept frame is the path's at the step's ω (its telemetry's), bit for bit the
    /// frame a caller would evaluate there; under a hold and unasked there is none.
    #[test]
    fn the_kept_frame_is_the_paths_at_the_steps_omega() {
        let path = Helix::remus();
        let mut c = EsoNtd3d::new(EsoNtd3dParams::remus100(), path, 0.0).unwrap();
        let m = |y: f64| Measurement3d {
            y,
            z: 10.0,
            u: 1.5,
            r: 0.02,
            ..Measurement3d::default()
        };
        c.step(&m(-2.0));
        assert_eq!(c.path_frame(), None, "kept without being asked");
        c.keep_path_frame(true);
        for k in 0..3 {
            c.step(&m(-1.9 + 0.1 * f64::from(k)));
            let own = PathFrame::new(&path.geometry(c.frame_signals().omega));
            let kept = *c.path_frame().expect("kept");
            let p = [0.3, -1.2, 10.4];
            let e = |f: PathFrame| {
                let e = f.errors(p);
                [e.x_e, e.y_e, e.z_e].map(f64::to_bits)
            };
            assert_eq!(e(kept), e(own));
        }
        c.hold(Some((10.0, 0.0)));
        assert!(
            c.path_frame().is_some(),
            "a hold asked after a step took its frame"
        );
        c.step(&m(-1.5));
        assert_eq!(
            c.path_frame(),
            None,
            "the hold's level line is not the path"
        );
        c.keep_path_frame(false);
        assert_eq!(c.path_frame(), None);
    }
}
