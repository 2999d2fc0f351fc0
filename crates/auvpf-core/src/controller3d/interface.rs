//! The interface of every 3-D controller and the frame's signals.

use crate::frenet3::PathFrame;
use crate::signal::Signal;
use crate::state3d::{Command3d, Measurement3d};

crate::signals! {
    /// What the 3-D frame reports about a sample, for every law (SPEC §8 and §17 names).
    pub struct FrameSignals {
        /// Virtual target x_F.
        x_f as "x_F": "m",
        /// Virtual target y_F.
        y_f as "y_F": "m",
        /// Virtual target z_F.
        z_f as "z_F": "m",
        /// Along-track error x_e.
        x_e: "m",
        /// Cross-track error to starboard of the path y_e.
        y_e: "m",
        /// Cross-track error below the path z_e.
        z_e: "m",
        /// Vertical course error v_e.
        v_e: "rad",
        /// Vertical LOS angle v_LOS.
        v_los: "rad",
        /// Horizontal course error χ_e.
        chi_e: "rad",
        /// Horizontal LOS angle χ_LOS.
        chi_los: "rad",
        /// Commanded surge force before the allocation's limits.
        f_u_cmd as "F_u_cmd": "N",
        /// Commanded pitch torque before the limits.
        f_q_cmd as "F_q_cmd": "N·m",
        /// Commanded yaw torque before the limits.
        f_r_cmd as "F_r_cmd": "N·m",
        /// Applied surge force (the allocation mapped back).
        f_u as "F_u": "N",
        /// Applied pitch torque.
        f_q as "F_q": "N·m",
        /// Applied yaw torque.
        f_r as "F_r": "N·m",
        /// Path parameter ω_k.
        omega: "m",
    }
}

/// A discrete-time 3-D path-following controller.
pub trait Controller3d {
    /// One sample: read `m` at t_k, return the commands held until t_{k+1}. A non-finite
    /// measurement yields zero commands and leaves the internal state as it was.
    fn step(&mut self, m: &Measurement3d) -> Command3d;

    /// The frame's telemetry of the last step.
    fn frame_signals(&self) -> &FrameSignals;

    /// The path frame of the controller's own path at the last step's virtual target
    /// (ω = [`FrameSignals::omega`]), exactly as that step evaluated it: for a caller
    /// measuring another state against the same target (the simulator's true errors)
    /// without evaluating the path again. Kept only once asked for
    /// ([`Controller3d::keep_path_frame`]). `None` when the step followed something else
    /// (a hold's level line, [`Controller3d::hold`]), before the first step kept one, or
    /// for a controller that does not report it (the default): the caller then
    /// evaluates the path at [`FrameSignals::omega`] itself.
    #[inline]
    fn path_frame(&self) -> Option<&PathFrame> {
        None
    }

    /// From the next step on, keeps the step's path frame for
    /// [`Controller3d::path_frame`] (`keep`), or stops keeping it and forgets the last
    /// one. Off until asked: a caller that never reads the frame does not pay for its
    /// copy. A controller that reports no frame ignores it (the default).
    #[inline]
    fn keep_path_frame(&mut self, keep: bool) {
        let _ = keep;
    }

    /// Every signal of the last step with its value: the frame's, then the law's.
    fn visit_signals(&self, f: &mut dyn FnMut(&'static Signal, f64));

    /// The signals [`Controller3d::visit_signals`] gives, in its order: the frame's list
    /// and the law's (a recorder's header).
    fn signal_list(&self) -> [&'static [Signal]; 2];

    /// The guidance laws' states with their names (vertical, horizontal), when they have
    /// one (ILOS, ALOS).
    fn guidance_states(&self) -> Option<[(&'static str, f64); 2]>;

    /// From the next sample, holds depth z (m) and heading ψ (rad), `hold = Some((z, ψ))`,
    /// on the level line through the virtual target's (x_F, y_F) instead of following the
    /// path (SPEC §16's degraded mode, see [`super::DepthHeadingHold`]); `None` follows
    /// the path again from the virtual target's ω. A hold already in force keeps its line
    /// (asking again does not move it).
    fn hold(&mut self, hold: Option<(f64, f64)>);

    /// Forgets all internal state (a hold too); the next step initialises again at
    /// ω = `omega0`.
    fn reset(&mut self, omega0: f64);

    /// Short machine name (`eso-ntd-backstepping`, `pid-depth-heading`).
    fn name(&self) -> &'static str;
}
