//! The signals of the 3-D (6-DOF) layer: the vehicle state η = (x, y, z, φ, θ, ψ),
//! ν = (u, v, w, p, q, r), the propeller and fins, and what a 3-D controller commands.
//! Nothing here depends on any other module of the crate but [`crate::state`].

use crate::state::State;

/// 6-DOF vehicle state: position and zyx Euler angles in the earth frame, velocities in
/// the body frame (SNAME: x forward, y starboard, z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State3d {
    /// x, m (earth frame, north/forward).
    pub x: f64,
    /// y, m (earth frame, east/starboard).
    pub y: f64,
    /// Depth z, m, positive down.
    pub z: f64,
    /// Roll φ, rad, starboard down positive.
    pub phi: f64,
    /// Pitch θ, rad, nose-up positive.
    pub theta: f64,
    /// Yaw ψ, rad, nose to starboard positive.
    pub psi: f64,
    /// Surge velocity u, m/s.
    pub u: f64,
    /// Sway velocity v, m/s (positive to starboard).
    pub v: f64,
    /// Heave velocity w, m/s (positive down in the body frame).
    pub w: f64,
    /// Roll rate p, rad/s.
    pub p: f64,
    /// Pitch rate q, rad/s.
    pub q: f64,
    /// Yaw rate r, rad/s.
    pub r: f64,
}

/// What a 3-D controller measures at one sample: its estimate of the [`State3d`]
/// (INS, depth cell, AHRS, DVL over ground).
pub type Measurement3d = State3d;

impl State3d {
    /// Variable names (trajectory columns), in the order of [`State3d::values`].
    pub const NAMES: [&'static str; 12] = [
        "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    ];

    /// The keys a front end names when a measured field is refused (`measurement.x` …),
    /// in the order of [`State3d::NAMES`].
    pub const MEASUREMENT_KEYS: [&'static str; 12] = [
        "measurement.x",
        "measurement.y",
        "measurement.z",
        "measurement.phi",
        "measurement.theta",
        "measurement.psi",
        "measurement.u",
        "measurement.v",
        "measurement.w",
        "measurement.p",
        "measurement.q",
        "measurement.r",
    ];

    /// Values in the order of [`State3d::NAMES`].
    #[inline]
    pub fn values(&self) -> [f64; 12] {
        [
            self.x, self.y, self.z, self.phi, self.theta, self.psi, self.u, self.v, self.w, self.p,
            self.q, self.r,
        ]
    }

    /// The state from values in the order of [`State3d::NAMES`].
    #[inline]
    pub fn from_values(v: [f64; 12]) -> Self {
        let [x, y, z, phi, theta, psi, u, vv, w, p, q, r] = v;
        Self {
            x,
            y,
            z,
            phi,
            theta,
            psi,
            u,
            v: vv,
            w,
            p,
            q,
            r,
        }
    }

    /// The body velocities ν = (u, v, w, p, q, r).
    #[inline]
    pub fn nu(&self) -> [f64; 6] {
        [self.u, self.v, self.w, self.p, self.q, self.r]
    }

    /// The vertical-plane part (x, z, θ, u, w, q).
    #[inline]
    pub fn vertical(&self) -> State {
        State {
            x: self.x,
            z: self.z,
            theta: self.theta,
            u: self.u,
            w: self.w,
            q: self.q,
        }
    }

    /// A vehicle in the vertical plane y = φ = ψ = v = p = r = 0.
    #[inline]
    pub fn from_vertical(s: &State) -> Self {
        Self {
            x: s.x,
            z: s.z,
            theta: s.theta,
            u: s.u,
            w: s.w,
            q: s.q,
            ..Self::default()
        }
    }

    /// Whether every variable is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.values().iter().all(|v| v.is_finite())
    }
}

/// Propeller speed and fin angles acting on the hull, or commanded to it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Fins {
    /// Propeller speed n, rad/s.
    pub n: f64,
    /// Stern-plane angle δ_s, rad (positive pitches the nose down).
    pub delta_s: f64,
    /// Rudder angle δ_r, rad (positive turns the nose to port).
    pub delta_r: f64,
}

impl Fins {
    /// Trajectory columns of the plant's actuator states, in the order of [`Fins::values`]
    /// (`delta` is the stern plane, as in the vertical plane).
    pub const NAMES: [&'static str; 3] = ["n", "delta", "delta_r"];
    /// Trajectory columns of the commands, in the same order.
    pub const COMMAND_NAMES: [&'static str; 3] = ["n_cmd", "delta_cmd", "delta_r_cmd"];

    /// Values in the order of [`Fins::NAMES`].
    #[inline]
    pub fn values(&self) -> [f64; 3] {
        [self.n, self.delta_s, self.delta_r]
    }
}

/// What a 3-D controller applies for the coming sample, held until the next one.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command3d {
    /// Surge force F_u, N (what the actuator commands produce, as the observers see it).
    pub f_u: f64,
    /// Pitch torque F_q, N·m (likewise).
    pub f_q: f64,
    /// Yaw torque F_r, N·m (likewise).
    pub f_r: f64,
    /// Propeller, stern-plane and rudder commands.
    pub fins: Fins,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_measurement_key_names_its_state() {
        for (key, name) in State3d::MEASUREMENT_KEYS.iter().zip(State3d::NAMES) {
            assert_eq!(key.strip_prefix("measurement."), Some(name));
        }
    }

    #[test]
    fn values_round_trip_and_the_vertical_part() {
        let v: [f64; 12] = core::array::from_fn(|i| i as f64 + 1.0);
        let s = State3d::from_values(v);
        assert_eq!(s.values(), v);
        assert_eq!((s.y, s.psi, s.v, s.r), (2.0, 6.0, 8.0, 12.0));
        assert_eq!(s.nu(), [7.0, 8.0, 9.0, 10.0, 11.0, 12.0]);
        let vert = s.vertical();
        assert_eq!(vert.values(), [1.0, 3.0, 5.0, 7.0, 9.0, 11.0]);
        let back = State3d::from_vertical(&vert);
        assert_eq!(
            (back.y, back.phi, back.psi, back.v, back.p, back.r),
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        );
        assert_eq!(back.vertical(), vert);
        assert!(!State3d { r: f64::NAN, ..s }.is_finite());
    }
}
