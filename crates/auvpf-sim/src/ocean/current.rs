//! Ocean current (SPEC §11, `[ocean.current]`): an irrotational, spatially uniform
//! earth-frame flow whose speed wanders as a first-order Gauss–Markov process.
//!
//! - Speed V(t) = V0 + b(t), ḃ = −b/τ + σ√(2/τ)·w, clamped to [V_min, V_max] (Fossen
//!   2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., §8.3:
//!   a first-order Gauss–Markov speed kept within bounds). b starts from its stationary
//!   distribution (the current has been varying before t = 0).
//! - Direction: the flow's elevation angle γ in the vertical plane, positive for an
//!   **upward** flow; z is down, so (V_x, V_z) = V·(cos γ, −sin γ). γ = π is a head
//!   current for a vehicle heading +x.
//! - Body frame: ν_c = Rᵀ(θ)(V_x, V_z) ([`CurrentSample::body`]); the plant integrates
//!   ν_r = ν − ν_c (Fossen 2021, Property 8.1) and η̇ = R(θ)ν_r + (V_x, V_z).
//! - **In 3-D** (SPEC §14) the flow also has a horizontal direction ψ_c (`direction`, the
//!   direction the water flows toward, from +x toward +y): (V_x, V_y, V_z) =
//!   V·(cos γ cos ψ_c, cos γ sin ψ_c, −sin γ); ψ_c = 0 is §11's vertical-plane current.
//!   The vertical-plane plants feel (V_x, V_z) only: a cross-track part would push the
//!   vehicle sideways, which they do not represent (the scenario warns).
//! - **Profile** (SPEC §14): `uniform` (the default) or `power`, the 1/7 power law of a
//!   tidal current over a seabed at depth d (`depth`): V(z) = V_surface((d − z)/d)^{1/7}
//!   for 0 ≤ z ≤ d, V_surface above the surface and 0 below the seabed
//!   ([`Current::sample_at`]; Soulsby 1997, *Dynamics of Marine Sands*, §3.3).
//!
//! **Sampling.** The speed is drawn once per controller sample and held over the sample
//! (like the paper's noise, SPEC §5): [`Current::sample`] is called once at each t_k.
//! Its body-frame components change within the sample only through θ.

use crate::elementary;
use crate::error::ScenarioError;
use crate::gauss_markov::{GaussMarkov, Invalid, Start};
use crate::named::{self, Named};
use crate::rng::{streams, Rng};
use serde::{Deserialize, Serialize};

/// `[ocean.current]`. Default: no current (V0 = 0, σ = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurrentParams {
    /// Mean speed V0 ≥ 0, m/s (`ocean.current.speed`). The direction is `elevation`.
    pub speed: f64,
    /// Flow elevation angle γ, rad, positive for an upward flow (`ocean.current.elevation`);
    /// 0 flows toward +x, π toward −x.
    pub elevation: f64,
    /// Stationary standard deviation σ of the Gauss–Markov part, m/s (`ocean.current.gm_sd`);
    /// 0 keeps the speed constant.
    pub gm_sd: f64,
    /// Correlation time τ of the Gauss–Markov part, s (`ocean.current.gm_tau`); used when
    /// `gm_sd` > 0. Default 60 s (our choice: a visible wander within a 150-s run).
    pub gm_tau: f64,
    /// Lower speed bound V_min ≥ 0, m/s (`ocean.current.min`).
    pub min: f64,
    /// Upper speed bound V_max ≥ V_min, m/s (`ocean.current.max`). Default 5 m/s, above any
    /// open-ocean current (the Gulf Stream peaks near 2.5 m/s).
    pub max: f64,
    /// Seed of the Gauss–Markov stream (`ocean.current.seed`).
    pub seed: u64,
    /// Horizontal direction ψ_c the water flows toward, rad, from +x toward +y
    /// (`ocean.current.direction`, default 0: along ±x as `elevation` says). For the
    /// 3-D vehicle; the vertical-plane vehicles feel only its along-x part.
    pub direction: f64,
    /// Vertical profile of the speed (`ocean.current.profile`): `uniform` (default) or
    /// `power` (1/7 law from the surface to the seabed at `depth`).
    pub profile: CurrentProfile,
    /// Water depth d, m (`ocean.current.depth`, > 0): where the `power` profile reaches
    /// zero. Default 100 m.
    pub depth: f64,
}

/// `ocean.current.profile`: how the current's speed varies with depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CurrentProfile {
    /// The same speed at every depth (SPEC §11).
    #[default]
    Uniform,
    /// V(z) = V_surface·((d − z)/d)^{1/7} (SPEC §14).
    Power,
}

impl Named for CurrentProfile {
    const WHAT: &'static str = "current profile";
    const ALL: &'static [Self] = &[CurrentProfile::Uniform, CurrentProfile::Power];

    fn name(&self) -> &'static str {
        match self {
            CurrentProfile::Uniform => "uniform",
            CurrentProfile::Power => "power",
        }
    }
}

named::serde_by_name!(CurrentProfile);

impl CurrentProfile {
    /// The speed at depth `z` m over the speed at the surface, for water `depth` m deep:
    /// exactly 1 for `uniform`.
    #[inline]
    pub fn factor(&self, depth: f64, z: f64) -> f64 {
        match self {
            CurrentProfile::Uniform => 1.0,
            CurrentProfile::Power => {
                elementary::powf(((depth - z.max(0.0)) / depth).max(0.0), 1.0 / 7.0)
            }
        }
    }
}

impl Default for CurrentParams {
    fn default() -> Self {
        Self {
            speed: 0.0,
            elevation: 0.0,
            gm_sd: 0.0,
            gm_tau: 60.0,
            min: 0.0,
            max: 5.0,
            seed: 1,
            direction: 0.0,
            profile: CurrentProfile::Uniform,
            depth: 100.0,
        }
    }
}

/// `key` must be finite and ≥ 0.
fn non_negative(key: &str, v: f64) -> Result<(), ScenarioError> {
    if !v.is_finite() {
        return Err(ScenarioError::invalid(
            key,
            format!("must be a finite number (got {v})"),
        ));
    }
    if v < 0.0 {
        return Err(ScenarioError::invalid(
            key,
            format!("must be >= 0 (got {v})"),
        ));
    }
    Ok(())
}

impl CurrentParams {
    /// True when there is no current at all (V0 = 0 and σ = 0).
    pub fn is_off(&self) -> bool {
        self.speed == 0.0 && self.gm_sd == 0.0
    }

    /// Checks every key: finite values, speed, σ and bounds ≥ 0, τ > 0 when σ > 0,
    /// min ≤ max and min ≤ speed ≤ max. Errors name `ocean.current.<key>`.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        non_negative("ocean.current.speed", self.speed)?;
        if !self.elevation.is_finite() {
            return Err(ScenarioError::invalid(
                "ocean.current.elevation",
                format!("must be a finite number (got {})", self.elevation),
            ));
        }
        if !self.direction.is_finite() {
            return Err(ScenarioError::invalid(
                "ocean.current.direction",
                format!("must be a finite number (got {})", self.direction),
            ));
        }
        if !(self.depth.is_finite() && self.depth > 0.0) {
            return Err(ScenarioError::invalid(
                "ocean.current.depth",
                format!("must be a finite number > 0 m (got {})", self.depth),
            ));
        }
        non_negative("ocean.current.gm_sd", self.gm_sd)?;
        if !self.gm_tau.is_finite() || (self.gm_sd > 0.0 && self.gm_tau <= 0.0) {
            return Err(ScenarioError::invalid(
                "ocean.current.gm_tau",
                format!(
                    "must be a finite number > 0 when gm_sd > 0 (got {})",
                    self.gm_tau
                ),
            ));
        }
        non_negative("ocean.current.min", self.min)?;
        non_negative("ocean.current.max", self.max)?;
        if self.min > self.max {
            return Err(ScenarioError::invalid(
                "ocean.current.min",
                format!("min = {} exceeds max = {}", self.min, self.max),
            ));
        }
        if self.speed < self.min || self.speed > self.max {
            return Err(ScenarioError::invalid(
                "ocean.current.speed",
                format!(
                    "{} is outside [min, max] = [{}, {}]; widen ocean.current.min/max",
                    self.speed, self.min, self.max
                ),
            ));
        }
        Ok(())
    }

    /// What a vertical-plane vehicle cannot feel of this current, as warnings: the
    /// cross-track part of a `direction` off the x axis.
    pub fn vertical_plane_warnings(&self) -> Vec<String> {
        let cross = elementary::sin(self.direction);
        if self.is_off() || cross.abs() < 1e-12 {
            return Vec::new();
        }
        vec![format!(
            "ocean.current.direction = {} rad: the vertical-plane vehicle feels only the \
             along-x part ({:.3} of the horizontal current); the cross-track part ({:.3}) \
             needs the 3-D vehicle",
            self.direction,
            elementary::cos(self.direction),
            cross
        )]
    }
}

/// The current during one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CurrentSample {
    /// Speed V, m/s (after clamping).
    pub speed: f64,
    /// Earth-frame V_x = V cos γ cos ψ_c, m/s (forward).
    pub vx: f64,
    /// Earth-frame V_y = V cos γ sin ψ_c, m/s (starboard; 3-D only).
    pub vy: f64,
    /// Earth-frame V_z = −V sin γ, m/s (down).
    pub vz: f64,
}

impl CurrentSample {
    /// The body-frame current ν_c = (u_c, w_c) = Rᵀ(θ)(V_x, V_z), m/s, given (sin θ, cos θ).
    #[inline]
    pub fn body(&self, sin_cos_theta: (f64, f64)) -> (f64, f64) {
        super::axes::earth_to_body(sin_cos_theta, (self.vx, self.vz))
    }

    /// The rate of the body-frame current at pitch rate `q` (rad/s) for this (held)
    /// earth-frame current: d/dt Rᵀ(θ)V = q·(−w_c, u_c), m/s². For a plant that keeps ν
    /// as its state and needs ν̇_r = ν̇ − ν̇_c.
    #[inline]
    pub fn body_rate(&self, sin_cos_theta: (f64, f64), q: f64) -> (f64, f64) {
        let (uc, wc) = self.body(sin_cos_theta);
        (-q * wc, q * uc)
    }

    /// The earth-frame velocity (V_x, V_y, V_z), m/s (x forward, y starboard, z down).
    #[inline]
    pub fn velocity(&self) -> [f64; 3] {
        [self.vx, self.vy, self.vz]
    }

    /// This sample scaled by `factor` (speed and every component).
    #[inline]
    fn scaled(self, factor: f64) -> Self {
        Self {
            speed: self.speed * factor,
            vx: self.vx * factor,
            vy: self.vy * factor,
            vz: self.vz * factor,
        }
    }
}

/// The current of a run: call [`Current::sample`] once per controller sample.
#[derive(Debug, Clone)]
pub struct Current {
    params: CurrentParams,
    /// (cos γ cos ψ_c, cos γ sin ψ_c, −sin γ).
    direction: (f64, f64, f64),
    /// The Gauss–Markov part b (m/s), None when σ = 0.
    gm: Option<GaussMarkov>,
}

impl Current {
    /// The current of `params` sampled every `sample_time` s; validates `params`.
    pub fn new(params: &CurrentParams, sample_time: f64) -> Result<Self, ScenarioError> {
        params.validate()?;
        let gm = if params.gm_sd > 0.0 {
            let rng = Rng::stream(params.seed, streams::CURRENT);
            Some(
                GaussMarkov::new(
                    params.gm_sd,
                    params.gm_tau,
                    sample_time,
                    Start::Stationary,
                    rng,
                )
                .map_err(|e| match e {
                    Invalid::Step(v) => ScenarioError::invalid(
                        "sample_time",
                        format!("must be a finite number > 0 (got {v})"),
                    ),
                    Invalid::Sd(v) => {
                        ScenarioError::invalid("ocean.current.gm_sd", format!("invalid ({v})"))
                    }
                    Invalid::Tau(v) => {
                        ScenarioError::invalid("ocean.current.gm_tau", format!("invalid ({v})"))
                    }
                })?,
            )
        } else {
            None
        };
        let (s, c) = elementary::sin_cos(params.elevation);
        let (sd, cd) = elementary::sin_cos(params.direction);
        Ok(Self {
            params: *params,
            direction: (c * cd, c * sd, -s),
            gm,
        })
    }

    /// True when there is no current (every sample is zero).
    pub fn is_off(&self) -> bool {
        self.params.is_off()
    }

    /// The current at t_k for the k-th call (k = 0, 1, …; t_0 = 0 gives the stationary
    /// initial draw), held over [t_k, t_{k+1}); then advances the Gauss–Markov part to
    /// t_{k+1}. Allocation-free; one normal draw per call when σ > 0, none otherwise.
    #[inline]
    pub fn sample(&mut self) -> CurrentSample {
        let b = match &mut self.gm {
            Some(gm) => {
                let b = gm.value();
                gm.step();
                b
            }
            None => 0.0,
        };
        let speed = (self.params.speed + b).clamp(self.params.min, self.params.max);
        CurrentSample {
            speed,
            vx: speed * self.direction.0,
            vy: speed * self.direction.1,
            vz: speed * self.direction.2,
        }
    }

    /// [`Current::sample`] at depth `z` m: the speed and every component scaled by the
    /// profile's factor (a `uniform` current is returned unchanged, bit for bit). Call
    /// once per controller sample, like `sample`, with the vehicle's depth at t_k.
    #[inline]
    pub fn sample_at(&mut self, z: f64) -> CurrentSample {
        let s = self.sample();
        match self.params.profile {
            CurrentProfile::Uniform => s,
            p => s.scaled(p.factor(self.params.depth, z)),
        }
    }

    /// The profile's factor at depth `z` m (1 for `uniform`).
    #[inline]
    pub fn profile_factor(&self, z: f64) -> f64 {
        self.params.profile.factor(self.params.depth, z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key_of(e: ScenarioError) -> String {
        match e {
            ScenarioError::Invalid { key, .. } => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn default_is_exactly_zero() {
        let mut c = Current::new(&CurrentParams::default(), 0.001).unwrap();
        assert!(c.is_off());
        for _ in 0..100 {
            assert_eq!(c.sample(), CurrentSample::default());
        }
    }

    #[test]
    fn direction_follows_the_elevation_convention() {
        // γ > 0 is an upward flow: V_z < 0 with z down.
        let p = CurrentParams {
            speed: 0.5,
            elevation: 0.2,
            ..Default::default()
        };
        let s = Current::new(&p, 0.001).unwrap().sample();
        assert!((s.vx - 0.5 * 0.2f64.cos()).abs() < 1e-15);
        assert!((s.vz + 0.5 * 0.2f64.sin()).abs() < 1e-15);
        let head = CurrentParams {
            speed: 0.5,
            elevation: std::f64::consts::PI,
            ..Default::default()
        };
        let s = Current::new(&head, 0.001).unwrap().sample();
        assert!((s.vx + 0.5).abs() < 1e-15 && s.vz.abs() < 1e-15);
        // At zero pitch the body current is the earth current; a nose-up vehicle in a
        // level current sees part of it as downward body flow (w_c > 0).
        let level = CurrentSample {
            speed: 1.0,
            vx: 1.0,
            vy: 0.0,
            vz: 0.0,
        };
        assert_eq!(level.body((0.0, 1.0)), (1.0, 0.0));
        let (uc, wc) = level.body(0.1f64.sin_cos());
        assert!((uc - 0.1f64.cos()).abs() < 1e-15 && (wc - 0.1f64.sin()).abs() < 1e-15);
    }

    #[test]
    fn body_rate_is_the_derivative_of_the_body_current() {
        let s = CurrentSample {
            speed: 0.8,
            vx: 0.7,
            vy: 0.0,
            vz: -0.3,
        };
        let (theta, q, h) = (0.2f64, 0.3, 1e-6);
        let plus = s.body((theta + q * h).sin_cos());
        let minus = s.body((theta - q * h).sin_cos());
        let (du, dw) = s.body_rate(theta.sin_cos(), q);
        assert!(((plus.0 - minus.0) / (2.0 * h) - du).abs() < 1e-8);
        assert!(((plus.1 - minus.1) / (2.0 * h) - dw).abs() < 1e-8);
    }

    /// The speed's statistics over a long run: mean V0, sd σ (no clamping at these
    /// values: V0 ± 8σ lies within [0, 5]), lag-τ correlation e^{−1}. Record 4000 τ
    /// at T = 0.1 s; bounds are 5 standard errors (sd of the mean σ√(2τ/D) = 0.022σ,
    /// of the variance ratio √(2τ/D) = 2.2 %, of r(τ) √((1 − 3e^{−2})τ/D) = 0.012).
    #[test]
    fn speed_statistics_and_clamping() {
        let p = CurrentParams {
            speed: 1.0,
            gm_sd: 0.1,
            gm_tau: 20.0,
            seed: 3,
            ..Default::default()
        };
        let dt = 0.1;
        let mut c = Current::new(&p, dt).unwrap();
        let n = (4000.0 * p.gm_tau / dt) as usize;
        let v: Vec<f64> = (0..n).map(|_| c.sample().speed).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let lag = (p.gm_tau / dt) as usize;
        let r = v
            .windows(lag + 1)
            .map(|w| (w[0] - mean) * (w[lag] - mean))
            .sum::<f64>()
            / ((n - lag) as f64 * var);
        let d_over_tau = 4000.0f64;
        let (se_m, se_v, se_r) = (
            (2.0 / d_over_tau).sqrt() * p.gm_sd,
            (2.0 / d_over_tau).sqrt(),
            ((1.0 - 3.0 * (-2.0f64).exp()) / d_over_tau).sqrt(),
        );
        eprintln!(
            "current: mean {mean:.4} (1 ± {:.4}), sd/σ {:.4}, var/σ² {:.4} (1 ± {:.4}), r(τ) {r:.4} (0.3679 ± {:.4})",
            5.0 * se_m,
            var.sqrt() / p.gm_sd,
            var / (p.gm_sd * p.gm_sd),
            5.0 * se_v,
            5.0 * se_r
        );
        assert!((mean - 1.0).abs() < 5.0 * se_m);
        assert!((var / (p.gm_sd * p.gm_sd) - 1.0).abs() < 5.0 * se_v);
        assert!((r - (-1.0f64).exp()).abs() < 5.0 * se_r);

        // Clamped: V0 = 0.1 with σ = 0.5 spends much time at the bound 0.
        let clamped = CurrentParams {
            speed: 0.1,
            gm_sd: 0.5,
            gm_tau: 1.0,
            max: 0.6,
            ..Default::default()
        };
        let mut c = Current::new(&clamped, 0.1).unwrap();
        let v: Vec<f64> = (0..20_000).map(|_| c.sample().speed).collect();
        assert!(v.iter().all(|&x| (0.0..=0.6).contains(&x)));
        assert!(v.iter().filter(|&&x| x == 0.0).count() > 1000);
        assert!(v.iter().filter(|&&x| x == 0.6).count() > 100);
    }

    #[test]
    fn seeded_and_independent_of_the_step_count_before_it() {
        let p = CurrentParams {
            speed: 1.0,
            gm_sd: 0.1,
            ..Default::default()
        };
        let mut a = Current::new(&p, 0.001).unwrap();
        let mut b = Current::new(&p, 0.001).unwrap();
        for _ in 0..1000 {
            assert_eq!(a.sample(), b.sample());
        }
        let mut c = Current::new(&CurrentParams { seed: 2, ..p }, 0.001).unwrap();
        assert_ne!(Current::new(&p, 0.001).unwrap().sample(), c.sample());
    }

    /// SPEC §14's power profile: V(z)/V_surface = ((d − z)/d)^{1/7}, checked at hand-worked
    /// points (z = d/2: 2^{−1/7} = 0.905724…; z = 0.9 d: 0.1^{1/7} = 0.719686…), 1 at
    /// and above the surface, 0 at and below the seabed, monotone in between; the shape
    /// law itself: ln V is linear in ln(d − z) with slope 1/7 (least squares over 50
    /// depths, to 1e-12). A uniform current is the same at every depth, bit for bit.
    #[test]
    fn the_power_profile_has_the_one_seventh_shape() {
        let p = CurrentParams {
            speed: 1.2,
            profile: CurrentProfile::Power,
            depth: 40.0,
            ..Default::default()
        };
        let mut c = Current::new(&p, 0.01).unwrap();
        let at = |c: &mut Current, z: f64| c.sample_at(z).speed / 1.2;
        assert!((at(&mut c, 20.0) - 0.905_723_664_263_906_6).abs() < 1e-15);
        assert!((at(&mut c, 36.0) - 0.719_685_673_001_152_4).abs() < 1e-15);
        assert_eq!(at(&mut c, 0.0), 1.0);
        assert_eq!(at(&mut c, -3.0), 1.0);
        assert_eq!(at(&mut c, 40.0), 0.0);
        assert_eq!(at(&mut c, 55.0), 0.0);
        let zs: Vec<f64> = (0..50).map(|i| 0.5 + 0.78 * i as f64).collect();
        let v: Vec<f64> = zs.iter().map(|&z| at(&mut c, z)).collect();
        assert!(
            v.windows(2).all(|w| w[1] < w[0]),
            "not decreasing with depth"
        );
        let (xs, ys): (Vec<f64>, Vec<f64>) = zs
            .iter()
            .zip(&v)
            .map(|(z, v)| ((40.0 - z).ln(), v.ln()))
            .unzip();
        let n = xs.len() as f64;
        let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
        let slope = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
        assert!((slope - 1.0 / 7.0).abs() < 1e-12, "{slope}");
        // Every component scales alike: the direction is kept.
        let s = c.sample_at(20.0);
        assert!((s.vx / s.speed - 1.0).abs() < 1e-15 && s.vz == 0.0);
        let mut u = Current::new(
            &CurrentParams {
                speed: 0.7,
                ..Default::default()
            },
            0.01,
        )
        .unwrap();
        let mut w = Current::new(
            &CurrentParams {
                speed: 0.7,
                ..Default::default()
            },
            0.01,
        )
        .unwrap();
        for z in [0.0, 5.0, 300.0] {
            assert_eq!(u.sample_at(z), w.sample());
        }
    }

    /// The 3-D direction: (cos γ cos ψ, cos γ sin ψ, −sin γ)·V; ψ = 0 is §11's current bit
    /// for bit; a vertical-plane warning only for a cross-track part.
    #[test]
    fn the_horizontal_direction_turns_the_flow_from_x_toward_y() {
        let base = CurrentParams {
            speed: 0.5,
            elevation: 0.2,
            ..Default::default()
        };
        let planar = Current::new(&base, 0.001).unwrap().sample();
        let turned = Current::new(
            &CurrentParams {
                direction: 0.0,
                ..base
            },
            0.001,
        )
        .unwrap()
        .sample();
        assert_eq!(planar, turned);
        assert_eq!(planar.vy, 0.0);
        let psi = 1.1f64;
        let s = Current::new(
            &CurrentParams {
                direction: psi,
                ..base
            },
            0.001,
        )
        .unwrap()
        .sample();
        let h = 0.5 * 0.2f64.cos();
        assert!((s.vx - h * psi.cos()).abs() < 1e-15 && (s.vy - h * psi.sin()).abs() < 1e-15);
        assert!((s.vz + 0.5 * 0.2f64.sin()).abs() < 1e-15);
        let norm = s.velocity().iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 0.5).abs() < 1e-15);
        assert!(base.vertical_plane_warnings().is_empty());
        assert!(CurrentParams {
            direction: std::f64::consts::PI,
            ..base
        }
        .vertical_plane_warnings()
        .is_empty());
        let w = CurrentParams {
            direction: psi,
            ..base
        }
        .vertical_plane_warnings();
        assert!(
            w.len() == 1 && w[0].contains("ocean.current.direction"),
            "{w:?}"
        );
    }

    #[test]
    fn every_bad_key_is_named() {
        let bad = |f: fn(&mut CurrentParams)| {
            let mut p = CurrentParams::default();
            f(&mut p);
            key_of(p.validate().unwrap_err())
        };
        assert_eq!(bad(|p| p.speed = -1.0), "ocean.current.speed");
        assert_eq!(bad(|p| p.speed = f64::NAN), "ocean.current.speed");
        assert_eq!(
            bad(|p| p.elevation = f64::INFINITY),
            "ocean.current.elevation"
        );
        assert_eq!(bad(|p| p.gm_sd = -0.1), "ocean.current.gm_sd");
        assert_eq!(
            bad(|p| {
                p.gm_sd = 0.1;
                p.gm_tau = 0.0
            }),
            "ocean.current.gm_tau"
        );
        assert_eq!(bad(|p| p.gm_tau = f64::NAN), "ocean.current.gm_tau");
        assert_eq!(bad(|p| p.min = -0.5), "ocean.current.min");
        assert_eq!(
            bad(|p| {
                p.min = 2.0;
                p.max = 1.0
            }),
            "ocean.current.min"
        );
        assert_eq!(bad(|p| p.max = f64::NAN), "ocean.current.max");
        assert_eq!(bad(|p| p.speed = 6.0), "ocean.current.speed");
        assert_eq!(bad(|p| p.direction = f64::NAN), "ocean.current.direction");
        assert_eq!(bad(|p| p.depth = 0.0), "ocean.current.depth");
        assert_eq!(bad(|p| p.depth = f64::INFINITY), "ocean.current.depth");
        // τ = 0 is fine while σ = 0 (the key is only meaningful when on).
        let p = CurrentParams {
            gm_tau: 0.0,
            ..Default::default()
        };
        p.validate().unwrap();
        let e = Current::new(
            &CurrentParams {
                gm_sd: 0.1,
                ..Default::default()
            },
            0.0,
        )
        .unwrap_err();
        assert_eq!(key_of(e), "sample_time");
    }
}
