//! The sea of SPEC §11 and §14: an ocean current and first-order waves (their loads,
//! orbital motion and pressure), each off by default, seeded and deterministic, and the
//! free surface.
//!
//! | module | model | per-sample call |
//! |---|---|---|
//! | [`axes`] | earth to body axes, Rᵀ(θ) | – |
//! | [`seawater`] | ρ and g | – |
//! | [`current`] | V(t) = V0 + Gauss–Markov, clamped, at elevation γ | [`Current::sample`] |
//! | [`spectrum`] | JONSWAP (γ = 3.3) and Pierson–Moskowitz spectra in (Hs, Tp) | – |
//! | [`spheroid`] | closed-form Froude–Krylov loads on a submerged prolate spheroid | – |
//! | [`waves`] | N ≥ 20 stratified components, depth decay, encounter frequency | [`WaveField::loads`], [`WaveField::sample`] |
//! | [`kinematics`] | orbital velocity, acceleration, pressure head; the diffraction force (SPEC §14) | – |
//! | [`spreading`] | cos^{2s} directional spreading, stratified directions (SPEC §14) | – |
//! | [`surface`] | the free surface: surfacing, the emerged volume of the spheroid (SPEC §14) | – |
//!
//! Frames (SPEC §1–2): earth x forward, z **down**; θ nose-up; body (u, w) related to
//! the earth rates by ẋ = u cosθ + w sinθ, ż = −u sinθ + w cosθ, i.e. η̇ = R(θ)ν with
//! R(θ) = [[cosθ, sinθ], [−sinθ, cosθ]]. [`earth_to_body`] applies Rᵀ(θ).

pub mod axes;
pub mod current;
pub mod kinematics;
pub mod seawater;
pub mod spectrum;
pub mod spheroid;
pub mod spreading;
pub mod surface;
pub mod waves;

pub use axes::earth_to_body;
pub use current::{Current, CurrentParams, CurrentProfile, CurrentSample};
pub use kinematics::WaveKinematics;
pub use seawater::{GRAVITY, SEA_WATER_DENSITY};
pub use spectrum::{SpectrumKind, WaveSpectrum};
pub use spheroid::{AddedMass, HullGeometry};
pub use surface::SurfaceMode;
pub use waves::{WaveField, WaveLoads, WaveLoads3d, WaveParams, WaveSample};

use serde::{Deserialize, Serialize};

/// `[ocean]`: `[ocean.current]` and `[ocean.waves]`, both off by default, and the free
/// surface.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OceanConfig {
    /// What a hull that breaks the mean surface z = 0 does (`ocean.surface`): `stop`
    /// (default: the run ends with status `surfaced`), `float` (its buoyancy falls with
    /// the emerged volume) or `none` (no surface).
    pub surface: SurfaceMode,
    /// The current (`ocean.current.*`).
    pub current: CurrentParams,
    /// The waves (`ocean.waves.*`).
    pub waves: WaveParams,
    /// A 3-D vehicle only (SPEC §17): rows `[t, speed, direction]` (s, m/s, rad): from t
    /// on, the current's mean speed V0 and horizontal direction ψ_c become these (MSS
    /// `SIMremus100.m`'s current changes); empty by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub current_schedule: Vec<[f64; 3]>,
}

impl OceanConfig {
    /// Validates both parts; errors name the dotted key.
    pub fn validate(&self, sample_time: f64) -> Result<(), crate::ScenarioError> {
        self.current.validate()?;
        self.waves.validate(sample_time)
    }

    /// What a vertical-plane vehicle cannot feel of this sea, as warnings.
    pub fn vertical_plane_warnings(&self) -> Vec<String> {
        self.current.vertical_plane_warnings()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_off_and_round_trip_through_toml() {
        let o = OceanConfig::default();
        assert!(o.current.is_off() && o.waves.is_calm());
        let text = toml::to_string(&o).unwrap();
        let back: OceanConfig = toml::from_str(&text).unwrap();
        assert_eq!(back, o);
        let partial: OceanConfig = toml::from_str("[waves]\nhs = 1.5\n").unwrap();
        assert_eq!(partial.waves.hs, 1.5);
        assert_eq!(partial.current, CurrentParams::default());
        assert!(toml::from_str::<OceanConfig>("[current]\nsped = 1.0\n").is_err());
        o.validate(0.001).unwrap();
    }
}
