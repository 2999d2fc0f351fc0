//! First-order waves (SPEC §11, §14, `[ocean.waves]`): their loads on the submerged hull,
//! and their orbital velocity, acceleration and dynamic pressure at the vehicle.
//!
//! ## Model
//! A sea of N ≥ 20 components j with frequency ω_j, amplitude a_j, seeded random phase
//! ε_j, deep-water wavenumber k_j = ω_j²/g, each travelling toward direction β_j: all at
//! the heading β (0 following, π head seas) in a long-crested sea (the default), spread
//! about it by the cos^{2s} law of [`super::spreading`] in a short-crested one
//! (`spreading` = s > 0). Component j's incident pressure at the point (x, y, z) is
//! ρ g a_j Re[e^{i(ω_j t + ε_j − k_j (x cos β_j + y sin β_j))} e^{−k_j z}], and its
//! Froude–Krylov loads on the prolate spheroid of the hull's length and diameter follow
//! in closed form ([`super::spheroid`]); at the mean attitude θ = 0 they are, with P_j the
//! unit phasor above and s_j = −c k_j cos β_j,
//!
//!   X = −Σ V k_j cos β_j G(s_j) ρ g a_j Im P_j,  Z = Σ V k_j G(s_j) ρ g a_j Re P_j,
//!   M = −Σ V c k_j G′(s_j) ρ g a_j Im P_j.
//!
//! The loads are in earth axes (x forward, z down; M nose-up about the centre), which
//! are the body axes of the level vehicle; [`WaveLoads::to_body`] rotates them by θ.
//!
//! **Kinematics** (SPEC §14, [`super::kinematics`]): with the same phasors (the phase of
//! SPEC's φ_j is −arg P_j), the orbital velocity is (v_x, v_y, v_z) = Σ a_jω_j (cos β_j
//! Re P_j, sin β_j Re P_j, Im P_j), the acceleration Σ a_jω_j² (−cos β_j Im P_j,
//! −sin β_j Im P_j, Re P_j), its gradient Σ a_jω_j²k_j (c²Re, cs Re, s²Re; c Im, s Im)
//! for (∂_x a_x, ∂_y a_x, ∂_y a_y; ∂_x a_z, ∂_y a_z) (the rest by symmetry and zero
//! trace), and the pressure head Σ a_j Re P_j: twelve more sums over the phasors the
//! loads already advance. [`WaveField::sample`] gives them with the loads;
//! [`WaveField::loads`] alone costs what it did before they existed.
//!
//! - **Depth decay** e^{−k_j z} at the vehicle's own depth, evaluated each sample (the
//!   depth used is max(z, 0): the model needs a submerged hull, z > D/2, and must not
//!   grow without bound above the surface).
//! - **Encounter frequency.** The phase uses the vehicle's actual position, so a vehicle
//!   moving at dx/dt = U cos(course) meets component j at ω_e = ω_j − k_j U cos β_j
//!   exactly (SPEC §11's formula for constant U, tested), and also when U changes.
//! - **Discretisation: equal energy, random in bin.** The spectrum's cumulative energy is
//!   cut into N equal parts; component j's frequency is drawn (seeded) uniformly in
//!   cumulative energy within part j, ω_j = F⁻¹((j + u_j)/N), and every component has
//!   a_j = √(2 m₀/N) = H_s/√(8N). This is stratified sampling of the spectrum: the
//!   expected realised spectrum is S(ω) exactly, Σa_j²/2 = m₀ = H_s²/16 exactly for
//!   every seed, and the frequencies are incommensurate (no repetition period, unlike
//!   equal Δω, which repeats every 2π/Δω). The top part's unbounded ω⁻⁵ tail is clamped
//!   at 5 ω_p (0.2 % of a Pierson–Moskowitz spectrum's energy lies above; at depth and
//!   filtered by the hull it is negligible), which bounds k_j and keeps the fast update
//!   below valid. Directions (spread seas) are stratified the same way, from a stream of
//!   their own, so spreading a sea keeps its frequencies and phases.
//!
//! ## Cost: once per sample, phasor recurrence
//! The loads are evaluated once per controller sample at (t_k, x_k, y_k, z_k) and held
//! over the sample (like the noise, SPEC §5). Between consecutive samples each phasor is
//! advanced without trigonometry, P_j ← P_j·Q_j with the step multiplier
//! Q_j = e^{iω_jT}·e^{−k_j ζ_j}, ζ_j = Δz + i(cos β_j Δx + sin β_j Δy) the step's move:
//! - Q_j is built from the precomputed e^{iω_jT} and the order-6 Taylor series of
//!   e^{−k_j ζ_j} (relative error < (k_max|ζ|)⁷/7! ≤ 1.6e-13 while k_max|ζ| ≤ 0.05, i.e.
//!   |ζ| ≤ 3 cm at T_p = 8 s), at least every 50 samples;
//! - in between it is corrected by e^{−k_j δ_j}, δ_j = ζ_j − ζ_j,prev (~ acceleration·T²,
//!   order-3 series, error < 4e-14 while k_max|δ| ≤ 1e-3), or kept when the step repeats.
//!
//! A long-crested sea shares one ζ (and its powers) between all components; a spread sea
//! forms each ζ_j and its powers per component.
//! Every 1000 samples, after a larger move, a skipped sample or on the first call, the
//! phasors are recomputed exactly (one sin/cos and exp each), so errors never
//! accumulate: along a wandering trajectory the loads match the exact sum to 6e-14 of
//! the load scale (tested). Cost ≈ 3 ns per component per sample for the loads.

use super::kinematics::WaveKinematics;
use super::seawater::{GRAVITY, SEA_WATER_DENSITY};
use super::spectrum::{SpectrumKind, WaveSpectrum};
use super::spheroid::{froude_krylov_level_at, shape_factors, HullGeometry};
use super::spreading::{SpreadingLaw, MAX_SPREADING};
use crate::elementary;
use crate::error::ScenarioError;
use crate::rng::{streams, Rng};
use serde::{Deserialize, Serialize};

/// The fewest components a sea may have when on (SPEC §11).
pub const MIN_COMPONENTS: u32 = 20;
/// The most components accepted (cost is linear: ≈ 30 µs per sample at the maximum).
pub const MAX_COMPONENTS: u32 = 10_000;
/// The highest component frequency, in multiples of ω_p.
pub const CUTOFF_OVER_PEAK: f64 = 5.0;
/// Exact recomputation of the phasors at least this often, samples.
const RESYNC: u32 = 1000;
/// The fast update is used while k_max·|ζ| stays at or below this.
const TAYLOR_LIMIT: f64 = 0.05;
/// The step multiplier is corrected (not rebuilt) while k_max·|δ| stays at or below this.
const DELTA_LIMIT: f64 = 1e-3;
/// Below this k_max·|δ| the correction e^{−k δ} is taken to first order (error
/// < (k_max|δ|)²/2 ≤ 5e-15): the usual case, δ being the acceleration times T².
const LINEAR_LIMIT: f64 = 1e-7;
/// The step multiplier is rebuilt at least this often, samples.
const REBUILD: u32 = 50;
/// Components with k z above this are dropped at an exact evaluation (e^{−600} ≈ 1e-261),
/// so no phasor ever becomes subnormal (which would be slow).
const DEAD: f64 = 600.0;

/// `[ocean.waves]`. Default: no waves (H_s = 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaveParams {
    /// Spectrum shape (`ocean.waves.spectrum`): `jonswap` (γ = 3.3) or `pm`.
    pub spectrum: SpectrumKind,
    /// Significant wave height H_s ≥ 0, m (`ocean.waves.hs`); 0 = no waves.
    pub hs: f64,
    /// Peak period T_p > 0, s (`ocean.waves.tp`); at least 10 sample times when waves are
    /// on, so every component (up to 5 ω_p) is below the sampling's Nyquist frequency.
    /// Default 8 s.
    pub tp: f64,
    /// Wave heading β relative to earth +x, rad (`ocean.waves.heading`): the direction
    /// the waves travel toward (the mean one of a spread sea), from +x toward +y; for a
    /// vertical-plane vehicle (heading +x) 0 is following seas, π head seas (default).
    pub heading: f64,
    /// Number of components N, 20 … 10 000 when waves are on (`ocean.waves.components`).
    pub components: u32,
    /// Seed of the in-bin frequencies, the phases and the directions (`ocean.waves.seed`).
    pub seed: u64,
    /// Directional spreading exponent s of the cos^{2s} law about `heading`
    /// (`ocean.waves.spreading`, 0 … 1000): 0 = long-crested (default; the law's limit
    /// s → ∞), 1 the ITTC's cos², larger narrower.
    pub spreading: f64,
    /// Whether the orbital velocities and accelerations reach the hydrodynamics
    /// (`ocean.waves.kinematics`, default true; SPEC §14): the plant evaluates its
    /// hydrodynamics at the velocity relative to the current plus the orbital velocity and
    /// adds the diffraction (added-mass) force. `false` is SPEC §11's loads-only model.
    pub kinematics: bool,
}

impl Default for WaveParams {
    fn default() -> Self {
        Self {
            spectrum: SpectrumKind::Jonswap,
            hs: 0.0,
            tp: 8.0,
            heading: std::f64::consts::PI,
            components: MIN_COMPONENTS,
            seed: 1,
            spreading: 0.0,
            kinematics: true,
        }
    }
}

impl WaveParams {
    /// True when there are no waves (H_s = 0).
    pub fn is_calm(&self) -> bool {
        self.hs == 0.0
    }

    /// Checks the keys for a run sampled every `sample_time` s: H_s ≥ 0, T_p > 0, β
    /// finite, 0 ≤ s ≤ 1000; when H_s > 0 also 20 ≤ N ≤ 10 000 and T_p ≥ 10 T. Errors
    /// name `ocean.waves.<key>`.
    pub fn validate(&self, sample_time: f64) -> Result<(), ScenarioError> {
        let finite = |key: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ScenarioError::invalid(
                    key,
                    format!("must be a finite number (got {v})"),
                ))
            }
        };
        finite("ocean.waves.hs", self.hs)?;
        if self.hs < 0.0 {
            return Err(ScenarioError::invalid(
                "ocean.waves.hs",
                format!("must be >= 0 (got {})", self.hs),
            ));
        }
        finite("ocean.waves.tp", self.tp)?;
        if self.tp <= 0.0 {
            return Err(ScenarioError::invalid(
                "ocean.waves.tp",
                format!("must be > 0 (got {})", self.tp),
            ));
        }
        finite("ocean.waves.heading", self.heading)?;
        finite("ocean.waves.spreading", self.spreading)?;
        if !(0.0..=MAX_SPREADING).contains(&self.spreading) {
            return Err(ScenarioError::invalid(
                "ocean.waves.spreading",
                format!(
                    "must be between 0 (long-crested) and {MAX_SPREADING} (got {})",
                    self.spreading
                ),
            ));
        }
        if self.is_calm() {
            return Ok(());
        }
        if !(MIN_COMPONENTS..=MAX_COMPONENTS).contains(&self.components) {
            return Err(ScenarioError::invalid(
                "ocean.waves.components",
                format!(
                    "must be between {MIN_COMPONENTS} and {MAX_COMPONENTS} when waves are on (got {})",
                    self.components
                ),
            ));
        }
        if sample_time.is_finite() && sample_time > 0.0 && self.tp < 10.0 * sample_time {
            return Err(ScenarioError::invalid(
                "ocean.waves.tp",
                format!(
                    "{} s is shorter than 10 sample times ({} s): the components up to 5 ω_p \
                     would alias",
                    self.tp,
                    10.0 * sample_time
                ),
            ));
        }
        Ok(())
    }
}

/// One wave component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Frequency ω, rad/s.
    pub omega: f64,
    /// Deep-water wavenumber k = ω²/g, 1/m.
    pub k: f64,
    /// Amplitude a, m.
    pub amplitude: f64,
    /// Phase ε, rad (the phasor's: P = e^{i(ωt + ε − k(x cos β + y sin β))}; SPEC §14's
    /// phase of φ is −ε).
    pub phase: f64,
    /// Direction β it travels toward, rad, from +x toward +y.
    pub direction: f64,
}

/// Wave loads on the hull: earth axes (x forward, z down) at the mean attitude θ = 0,
/// moment about the hull centre, nose-up positive.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaveLoads {
    /// Surge force X, N.
    pub x: f64,
    /// Heave force Z, N (positive down).
    pub z: f64,
    /// Pitch moment M, N·m (positive nose-up).
    pub m: f64,
}

impl WaveLoads {
    /// The loads in body axes of a vehicle pitched by θ, given (sin θ, cos θ): the
    /// force rotated by Rᵀ(θ), the moment unchanged. Consistent to first order with
    /// the frozen-attitude loads; for the mean pitch of a sloped path it is the better
    /// of the two (see the tests for the size of either approximation at 5°).
    #[inline]
    pub fn to_body(&self, sin_cos_theta: (f64, f64)) -> WaveLoads {
        let (x, z) = super::axes::earth_to_body(sin_cos_theta, (self.x, self.z));
        WaveLoads { x, z, m: self.m }
    }
}

/// The Froude–Krylov loads on a 3-D hull (the 6-DOF plant's), earth axes x forward, y
/// starboard, z down: the loads on the level hull at the sample's heading
/// ([`WaveField::loads_level`]), held over the sample and rotated into body axes at each
/// RK4 stage's attitude by the plant, as [`WaveLoads::to_body`] does in the vertical plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaveLoads3d {
    /// Force (F_x, F_y, F_z), N.
    pub force: [f64; 3],
    /// Moment about the hull centre (M_x, M_y, M_z), N·m.
    pub moment: [f64; 3],
}

impl WaveLoads3d {
    /// Trajectory column names: force then moment, earth axes (N, N·m).
    pub const COLUMNS: [&'static str; 6] =
        ["X_wave", "Y_wave", "Z_wave", "K_wave", "M_wave", "N_wave"];

    /// Values in the order of [`WaveLoads3d::COLUMNS`].
    pub fn values(&self) -> [f64; 6] {
        let (f, m) = (self.force, self.moment);
        [f[0], f[1], f[2], m[0], m[1], m[2]]
    }
}

/// Everything the waves give at one sample: the loads on the hull and the flow at its
/// centre.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaveSample {
    /// The Froude–Krylov loads (earth axes at θ = 0).
    pub loads: WaveLoads,
    /// The orbital velocity, acceleration, its gradient and the pressure head at the
    /// hull centre.
    pub kinematics: WaveKinematics,
}

/// The realisation of a sea for one hull: construct once per run, then call
/// [`WaveField::loads`] or [`WaveField::sample`] once per sample.
#[derive(Debug, Clone)]
pub struct WaveField {
    components: Vec<WaveComponent>,
    cos_beta: f64,
    sin_beta: f64,
    /// The components have different directions (a short-crested sea).
    spread: bool,
    /// `ocean.waves.kinematics`.
    kinematics: bool,
    sample_time: f64,
    /// The components in blocks of four (the last padded with zero loads): phasors,
    /// rotations, Taylor coefficients and load coefficients side by side, so the
    /// per-sample loop runs on four lanes at a time.
    blocks: Vec<Block>,
    /// The hull (for [`WaveField::rao`]).
    hull: HullGeometry,
    k_max: f64,
    /// The last evaluated sample, position and loads.
    last: Option<(u64, [f64; 3], WaveLoads)>,
    /// The kinematics of that sample, once asked for, and whether they are the vertical
    /// plane's only.
    last_kinematics: Option<(bool, WaveKinematics)>,
    since_exact: u32,
    /// The last step's ζ, while the blocks' Q_j belong to it (long-crested).
    last_zeta: Option<(f64, f64)>,
    /// The last step's move (Δz, Δx, Δy), while the blocks' Q_j belong to it (spread).
    last_move: Option<[f64; 3]>,
}

/// Four components' per-sample data (lane l = component 4b + l).
#[derive(Debug, Clone, Copy, Default)]
struct Block {
    /// The phasors P_j (unit pressure at the centre, depth decay included) at the last
    /// evaluated sample.
    re: [f64; 4],
    im: [f64; 4],
    /// e^{iω_j T}.
    rot_re: [f64; 4],
    rot_im: [f64; 4],
    /// The last step's multiplier Q_j = e^{iω_j T}·e^{−k_j ζ}.
    q_re: [f64; 4],
    q_im: [f64; 4],
    /// (−k_j)^n/n!, n = 1 … 6, for the Taylor series of e^{−k_j ζ}.
    taylor: [[f64; 4]; 6],
    /// −V k cosβ G ρ g a, V k G ρ g a, −V c k G′ ρ g a: loads = these · (Im P, Re P, Im P).
    gx: [f64; 4],
    gz: [f64; 4],
    gm: [f64; 4],
    /// cos β_j, sin β_j.
    cb: [f64; 4],
    sb: [f64; 4],
    /// The kinematics coefficients of the module doc: v_x, v_y, v_z (× Re, Re, Im P),
    /// a_x, a_y, a_z (× Im, Im, Re), the pressure head (× Re), ∂_x a_x, ∂_y a_x, ∂_y a_y
    /// (× Re), ∂_x a_z, ∂_y a_z (× Im), and ∂_z a_z = −k a_z (× Re, for the vertical
    /// plane, which does without the y sums).
    kin: [[f64; 4]; KIN],
}

/// The number of kinematic coefficients ([`Block::kin`]).
const KIN: usize = 13;

/// The loads' lane sums of one pass over the blocks (four lanes each, added pairwise at
/// the end, always in the same order).
#[derive(Default)]
struct LaneLoads {
    x: [f64; 4],
    z: [f64; 4],
    m: [f64; 4],
}

impl LaneLoads {
    /// P ← P·Q for lane `l` (the phasor `p`, its step multiplier `q`, its load
    /// coefficients `g` = (gx, gz, gm)), then its loads added.
    #[inline(always)]
    fn advance(&mut self, l: usize, p: (&mut f64, &mut f64), q: (f64, f64), g: [f64; 3]) {
        let (qr, qi) = q;
        let (pr, pi) = (*p.0, *p.1);
        let (nr, ni) = (pr * qr - pi * qi, pr * qi + pi * qr);
        *p.0 = nr;
        *p.1 = ni;
        self.x[l] += g[0] * ni;
        self.z[l] += g[1] * nr;
        self.m[l] += g[2] * ni;
    }

    #[inline(always)]
    fn total(&self) -> WaveLoads {
        let sum = |a: &[f64; 4]| (a[0] + a[1]) + (a[2] + a[3]);
        WaveLoads {
            x: sum(&self.x),
            z: sum(&self.z),
            m: sum(&self.m),
        }
    }
}

/// The sums (the first twelve coefficients of [`Block::kin`]) as a [`WaveKinematics`].
fn kinematics_of(s: &[f64; KIN]) -> WaveKinematics {
    let (gxx, gxy, gyy, gxz, gyz) = (s[7], s[8], s[9], s[10], s[11]);
    WaveKinematics {
        velocity: [s[0], s[1], s[2]],
        acceleration: [s[3], s[4], s[5]],
        acceleration_gradient: [[gxx, gxy, gxz], [gxy, gyy, gyz], [gxz, gyz, -(gxx + gyy)]],
        pressure_head: s[6],
    }
}

impl WaveField {
    /// The sea of `params` acting on `hull`, sampled every `sample_time` s. Validates
    /// both; H_s = 0 gives a calm field whose loads are exactly zero.
    pub fn new(
        params: &WaveParams,
        hull: &HullGeometry,
        sample_time: f64,
    ) -> Result<Self, ScenarioError> {
        params.validate(sample_time)?;
        hull.validate()?;
        if !(sample_time.is_finite() && sample_time > 0.0) {
            return Err(ScenarioError::invalid(
                "sample_time",
                format!("must be a finite number > 0 (got {sample_time})"),
            ));
        }
        if params.is_calm() {
            return Ok(
                Self::from_components(Vec::new(), hull, params.heading, sample_time)
                    .with_kinematics(params.kinematics),
            );
        }
        let spectrum = WaveSpectrum::new(params.spectrum, params.hs, params.tp);
        let n = params.components as usize;
        let mut rng = Rng::stream(params.seed, streams::WAVES);
        let u: Vec<f64> = (0..n).map(|_| 1.0 - rng.uniform()).collect(); // (0, 1]
        let cutoff = CUTOFF_OVER_PEAK * spectrum.peak_frequency();
        let amplitude = params.hs / (8.0 * n as f64).sqrt();
        let directions = if params.spreading > 0.0 {
            let mut rng = Rng::stream(params.seed, streams::WAVE_DIRECTIONS);
            SpreadingLaw::new(params.spreading).directions(params.heading, n, &mut rng)
        } else {
            vec![params.heading; n]
        };
        let components = u
            .iter()
            .zip(&directions)
            .enumerate()
            .map(|(j, (uj, &direction))| {
                let omega = spectrum
                    .frequency_at((j as f64 + uj) / n as f64)
                    .min(cutoff);
                WaveComponent {
                    omega,
                    k: omega * omega / GRAVITY,
                    amplitude,
                    phase: 2.0 * std::f64::consts::PI * rng.uniform(),
                    direction,
                }
            })
            .collect();
        Ok(
            Self::from_components(components, hull, params.heading, sample_time)
                .with_kinematics(params.kinematics),
        )
    }

    /// A field of given components (used by [`WaveField::new`] and by tests with one
    /// component); `heading` β rad (the mean direction, for [`WaveField::rao`]),
    /// `sample_time` T s, both already validated. Kinematics on.
    pub fn from_components(
        components: Vec<WaveComponent>,
        hull: &HullGeometry,
        heading: f64,
        sample_time: f64,
    ) -> Self {
        let cos_beta = elementary::cos(heading);
        let (v, c) = (hull.volume(), hull.focal());
        let rg = SEA_WATER_DENSITY * GRAVITY;
        let mut blocks = vec![Block::default(); components.len().div_ceil(4)];
        for (j, w) in components.iter().enumerate() {
            let (b, l) = (&mut blocks[j / 4], j % 4);
            let (cb, sb) = (elementary::cos(w.direction), elementary::sin(w.direction));
            let (g, dg) = shape_factors(-c * w.k * cb);
            (b.rot_im[l], b.rot_re[l]) = elementary::sin_cos(w.omega * sample_time);
            let mut term = 1.0;
            for (n, t) in b.taylor.iter_mut().enumerate() {
                term *= -w.k / (n as f64 + 1.0);
                t[l] = term;
            }
            b.gx[l] = -v * w.k * cb * g * rg * w.amplitude;
            b.gz[l] = v * w.k * g * rg * w.amplitude;
            b.gm[l] = -v * c * w.k * dg * rg * w.amplitude;
            (b.cb[l], b.sb[l]) = (cb, sb);
            let (aw, aw2) = (w.amplitude * w.omega, w.amplitude * w.omega * w.omega);
            let awk = aw2 * w.k;
            let coefficients = [
                aw * cb,
                aw * sb,
                aw,
                -aw2 * cb,
                -aw2 * sb,
                aw2,
                w.amplitude,
                awk * cb * cb,
                awk * cb * sb,
                awk * sb * sb,
                awk * cb,
                awk * sb,
                -awk,
            ];
            for (kin, value) in b.kin.iter_mut().zip(coefficients) {
                kin[l] = value;
            }
        }
        let spread = components
            .windows(2)
            .any(|p| p[0].direction != p[1].direction)
            || components.first().is_some_and(|w| w.direction != heading);
        Self {
            cos_beta,
            sin_beta: elementary::sin(heading),
            spread,
            kinematics: true,
            sample_time,
            blocks,
            hull: *hull,
            k_max: components.iter().map(|w| w.k).fold(0.0, f64::max),
            components,
            last: None,
            last_kinematics: None,
            since_exact: 0,
            last_zeta: None,
            last_move: None,
        }
    }

    /// This field with `ocean.waves.kinematics` set to `on`.
    pub fn with_kinematics(mut self, on: bool) -> Self {
        self.kinematics = on;
        self
    }

    /// Whether the orbital motion reaches the hydrodynamics (`ocean.waves.kinematics`).
    pub fn kinematics_on(&self) -> bool {
        self.kinematics
    }

    /// The hull the loads act on.
    pub fn hull(&self) -> &HullGeometry {
        &self.hull
    }

    /// True when there are no waves: [`WaveField::loads`] is exactly zero.
    pub fn is_calm(&self) -> bool {
        self.components.is_empty()
    }

    /// The components (ω ascending for a field made by [`WaveField::new`]).
    pub fn components(&self) -> &[WaveComponent] {
        &self.components
    }

    /// The load transfer functions at frequency `omega` for this hull and (mean) heading,
    /// per metre of wave amplitude at the surface (multiply by e^{−kz}): the amplitudes of
    /// X (in quadrature with the surface elevation at the centre), Z (in phase) and M
    /// (in quadrature), signed: (−V k cosβ G ρg, V k G ρg, −V c k G′ ρg), N/m and N.
    pub fn rao(&self, omega: f64) -> WaveLoads {
        let k = omega * omega / GRAVITY;
        let (v, c) = (self.hull.volume(), self.hull.focal());
        let (g, dg) = shape_factors(-c * k * self.cos_beta);
        let rg = SEA_WATER_DENSITY * GRAVITY;
        WaveLoads {
            x: -v * k * self.cos_beta * g * rg,
            z: v * k * g * rg,
            m: -v * c * k * dg * rg,
        }
    }

    /// The loads at sample `k` (t_k = k·T) for the hull centre at (`x`, 0, `z`) m, to be
    /// held over [t_k, t_{k+1}). Call once per sample with k = 0, 1, 2, …: consecutive
    /// calls use the phasor recurrence (≈ 3 ns per component, no allocation); any
    /// other call, a move of more than 0.05/k_max (3 cm at T_p = 8 s), and every 1000th
    /// sample evaluate exactly (≈ 20 ns per component).
    /// A repeated call for the same sample and position returns the same loads.
    #[inline]
    pub fn loads(&mut self, k: u64, x: f64, z: f64) -> WaveLoads {
        self.evaluate(k, [x, 0.0, z])
    }

    /// The loads and the kinematics at sample `k` for the hull centre at `p` = (x, y, z)
    /// m (earth axes, z down), held over [t_k, t_{k+1}): the per-sample call of a plant
    /// that needs the orbital motion or the pressure (as [`WaveField::loads`], plus
    /// twelve sums over the components). Repeated calls for the same sample and point
    /// cost nothing.
    #[inline]
    pub fn sample(&mut self, k: u64, p: [f64; 3]) -> WaveSample {
        self.sample_as::<false>(k, p)
    }

    /// The Froude–Krylov loads at sample `k` on the hull centred at `p` = (x, y, z) m,
    /// level and heading `psi` rad (from +x toward +y), earth axes: each component's
    /// [`froude_krylov_level`](super::spheroid::froude_krylov_level) at its direction
    /// relative to the hull, β_j − ψ, summed and turned by ψ about z (roll moment zero in hull axes, SPEC §14 extended to six
    /// degrees of freedom). It reuses the sample's phasors ([`WaveField::sample`] at the
    /// same k and p costs nothing more) and adds one shape factor per component, since
    /// the hull turns (the relative direction's sine and cosine from each component's
    /// cos β_j, sin β_j and ψ's). At ψ = 0, y = 0 its (F_x, F_z, M_y) are
    /// [`WaveField::loads`] to round-off.
    pub fn loads_level(&mut self, k: u64, p: [f64; 3], psi: f64) -> WaveLoads3d {
        self.evaluate(k, p);
        let rg = SEA_WATER_DENSITY * GRAVITY;
        let (s, c) = elementary::sin_cos(psi);
        let mut h = [0.0f64; 6];
        for (j, w) in self.components.iter().enumerate() {
            let (b, l) = (&self.blocks[j / 4], j % 4);
            let (cb, sb) = (b.cb[l], b.sb[l]);
            let pressure = rg * w.amplitude;
            let one = froude_krylov_level_at(
                &self.hull,
                w.k,
                (sb * c - cb * s, cb * c + sb * s),
                (pressure * b.re[l], pressure * b.im[l]),
            );
            for (acc, v) in h.iter_mut().zip(one) {
                *acc += v;
            }
        }
        let turn = |x: f64, y: f64, z: f64| [c * x - s * y, s * x + c * y, z];
        WaveLoads3d {
            force: turn(h[0], h[1], h[2]),
            moment: turn(h[3], h[4], h[5]),
        }
    }

    /// [`WaveField::sample`] for a vertical-plane plant at (`x`, 0, `z`): the same loads,
    /// pressure head and x and z components of the velocity, the acceleration and its
    /// gradient (∂_x a_x, ∂_x a_z = ∂_z a_x, ∂_z a_z), every y component zero; eight sums
    /// instead of twelve.
    #[inline]
    pub fn sample_vertical_plane(&mut self, k: u64, x: f64, z: f64) -> WaveSample {
        self.sample_as::<true>(k, [x, 0.0, z])
    }

    #[inline]
    fn sample_as<const PLANE: bool>(&mut self, k: u64, p: [f64; 3]) -> WaveSample {
        let loads = self.evaluate(k, p);
        let kinematics = match self.last_kinematics {
            Some((plane, kinematics)) if plane == PLANE => kinematics,
            _ => {
                let kinematics = self.kinematics_of_phasors::<PLANE>();
                self.last_kinematics = Some((PLANE, kinematics));
                kinematics
            }
        };
        WaveSample { loads, kinematics }
    }

    /// The loads at (k, p), by the recurrence when it applies.
    #[inline]
    fn evaluate(&mut self, k: u64, [x, y, z]: [f64; 3]) -> WaveLoads {
        if self.components.is_empty() {
            return WaveLoads::default();
        }
        let z = z.max(0.0);
        if let Some((lk, [lx, ly, lz], loads)) = self.last {
            if k == lk && x == lx && y == ly && z == lz {
                return loads;
            }
            if k == lk.wrapping_add(1) && self.since_exact < RESYNC {
                let k2 = self.k_max * self.k_max;
                let loads = if self.spread {
                    let step = [z - lz, x - lx, y - ly];
                    let size2 = step[0] * step[0] + step[1] * step[1] + step[2] * step[2];
                    (k2 * size2 <= TAYLOR_LIMIT * TAYLOR_LIMIT).then(|| self.advance_spread(step))
                } else {
                    let along = if y == ly {
                        self.cos_beta * (x - lx)
                    } else {
                        self.cos_beta * (x - lx) + self.sin_beta * (y - ly)
                    };
                    let zeta = (z - lz, along);
                    (k2 * (zeta.0 * zeta.0 + zeta.1 * zeta.1) <= TAYLOR_LIMIT * TAYLOR_LIMIT)
                        .then(|| self.advance(zeta))
                };
                if let Some(loads) = loads {
                    self.since_exact += 1;
                    self.last = Some((k, [x, y, z], loads));
                    self.last_kinematics = None;
                    return loads;
                }
            }
        }
        let loads = self.anchor(k, [x, y, z]);
        self.since_exact = 0;
        self.last_zeta = None;
        self.last_move = None;
        self.last = Some((k, [x, y, z], loads));
        self.last_kinematics = None;
        loads
    }

    /// Recomputes every phasor at (t_k, p) with trigonometry and returns the loads.
    fn anchor(&mut self, k: u64, [x, y, z]: [f64; 3]) -> WaveLoads {
        let t = k as f64 * self.sample_time;
        for (j, w) in self.components.iter().enumerate() {
            let (b, l) = (&mut self.blocks[j / 4], j % 4);
            let decay = w.k * z;
            let (s, c) =
                elementary::sin_cos(w.omega * t + w.phase - w.k * b.cb[l] * x - w.k * b.sb[l] * y);
            let mag = if decay > DEAD {
                0.0
            } else {
                elementary::exp(-decay)
            };
            b.re[l] = mag * c;
            b.im[l] = mag * s;
        }
        let (mut ax, mut az, mut am) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for b in &self.blocks {
            for l in 0..4 {
                ax[l] += b.gx[l] * b.im[l];
                az[l] += b.gz[l] * b.re[l];
                am[l] += b.gm[l] * b.im[l];
            }
        }
        WaveLoads {
            x: (ax[0] + ax[1]) + (ax[2] + ax[3]),
            z: (az[0] + az[1]) + (az[2] + az[3]),
            m: (am[0] + am[1]) + (am[2] + am[3]),
        }
    }

    /// The kinematics of the current phasors: the twelve sums of the module doc, or the
    /// vertical plane's eight (`PLANE`).
    #[inline]
    fn kinematics_of_phasors<const PLANE: bool>(&self) -> WaveKinematics {
        let mut acc = [[0.0f64; 4]; KIN];
        // Passes of at most six sums, so the accumulators stay in registers.
        for b in &self.blocks {
            let (re, im, c) = (&b.re, &b.im, &b.kin);
            for l in 0..4 {
                acc[0][l] += c[0][l] * re[l];
                acc[2][l] += c[2][l] * im[l];
                acc[3][l] += c[3][l] * im[l];
                acc[5][l] += c[5][l] * re[l];
            }
        }
        for b in &self.blocks {
            let (re, im, c) = (&b.re, &b.im, &b.kin);
            for l in 0..4 {
                acc[6][l] += c[6][l] * re[l];
                acc[7][l] += c[7][l] * re[l];
                acc[10][l] += c[10][l] * im[l];
                if PLANE {
                    acc[12][l] += c[12][l] * re[l];
                }
            }
        }
        if PLANE {
            let s = acc.map(|a| (a[0] + a[1]) + (a[2] + a[3]));
            let (gxx, gxz, gzz) = (s[7], s[10], s[12]);
            return WaveKinematics {
                velocity: [s[0], 0.0, s[2]],
                acceleration: [s[3], 0.0, s[5]],
                acceleration_gradient: [[gxx, 0.0, gxz], [0.0; 3], [gxz, 0.0, gzz]],
                pressure_head: s[6],
            };
        }
        for b in &self.blocks {
            let (re, im, c) = (&b.re, &b.im, &b.kin);
            for l in 0..4 {
                acc[1][l] += c[1][l] * re[l];
                acc[4][l] += c[4][l] * im[l];
                acc[8][l] += c[8][l] * re[l];
                acc[9][l] += c[9][l] * re[l];
                acc[11][l] += c[11][l] * im[l];
            }
        }
        kinematics_of(&acc.map(|a| (a[0] + a[1]) + (a[2] + a[3])))
    }

    /// One sample of the recurrence P_j ← P_j·Q_j, Q_j = e^{iω_jT} e^{−k_j ζ} (ζ = (Re, Im)),
    /// then the loads. Q_j is kept from the previous step and corrected by e^{−k_j δ},
    /// δ = ζ − ζ_prev (the change of the step, ~ acceleration·T², order-3 Taylor, error
    /// < (k_max|δ|)⁴/24 ≤ 4e-14); it is rebuilt from e^{iω_jT} and the order-6 series in
    /// ζ after an exact evaluation or when |δ| is not small. A constant step (δ = 0)
    /// reuses Q_j as it is.
    #[inline]
    fn advance(&mut self, zeta: (f64, f64)) -> WaveLoads {
        let powers = |v: (f64, f64)| {
            let mut p = [(0.0, 0.0); 6];
            p[0] = v;
            for n in 1..6 {
                let (a, b) = p[n - 1];
                p[n] = (a * v.0 - b * v.1, a * v.1 + b * v.0);
            }
            p
        };
        // Q_j is rebuilt every REBUILD steps as well, so its rounding never accumulates
        // for long (P_j's error grows with the square of the steps since a rebuild).
        let last = if self.since_exact.is_multiple_of(REBUILD) {
            None
        } else {
            self.last_zeta
        };
        let small = |prev: (f64, f64), limit: f64| {
            let d = (zeta.0 - prev.0, zeta.1 - prev.1);
            self.k_max * self.k_max * (d.0 * d.0 + d.1 * d.1) <= limit * limit
        };
        let loads = match last {
            Some(prev) if prev == zeta => self.step::<0>(&[(0.0, 0.0); 6]),
            Some(prev) if small(prev, LINEAR_LIMIT) => {
                self.step::<3>(&[(zeta.0 - prev.0, zeta.1 - prev.1); 6])
            }
            Some(prev)
                if {
                    let d = (zeta.0 - prev.0, zeta.1 - prev.1);
                    self.k_max * self.k_max * (d.0 * d.0 + d.1 * d.1) <= DELTA_LIMIT * DELTA_LIMIT
                } =>
            {
                self.step::<1>(&powers((zeta.0 - prev.0, zeta.1 - prev.1)))
            }
            _ => self.step::<2>(&powers(zeta)),
        };
        self.last_zeta = Some(zeta);
        loads
    }

    /// [`WaveField::advance`] for a spread sea: the step's move `mv` = (Δz, Δx, Δy) gives
    /// each component its own ζ_j = Δz + i(cos β_j Δx + sin β_j Δy); the same modes, the
    /// same bounds on |ζ| ≥ |ζ_j| and |δ| ≥ |δ_j|.
    #[inline]
    fn advance_spread(&mut self, mv: [f64; 3]) -> WaveLoads {
        let last = if self.since_exact.is_multiple_of(REBUILD) {
            None
        } else {
            self.last_move
        };
        let k2 = self.k_max * self.k_max;
        let loads = match last {
            Some(prev) if prev == mv => self.step::<0>(&[(0.0, 0.0); 6]),
            Some(prev) => {
                let d = [mv[0] - prev[0], mv[1] - prev[1], mv[2] - prev[2]];
                let size2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if k2 * size2 <= LINEAR_LIMIT * LINEAR_LIMIT {
                    self.step_spread::<3>(d)
                } else if k2 * size2 <= DELTA_LIMIT * DELTA_LIMIT {
                    self.step_spread::<1>(d)
                } else {
                    self.step_spread::<2>(mv)
                }
            }
            None => self.step_spread::<2>(mv),
        };
        self.last_move = Some(mv);
        loads
    }

    /// The blocks' update for `MODE` 0 (Q_j kept), 1 (Q_j ← Q_j·e^{−k_j δ}, `zp` = δ^n),
    /// 2 (Q_j ← e^{iω_jT}·e^{−k_j ζ}, `zp` = ζ^n) or 3 (as 1 to first order, `zp[0]` = δ),
    /// then P_j ← P_j·Q_j and the loads.
    #[inline]
    // The lane index l addresses a dozen arrays of the block in step.
    #[allow(clippy::needless_range_loop)]
    fn step<const MODE: u8>(&mut self, zp: &[(f64, f64); 6]) -> WaveLoads {
        let mut sums = LaneLoads::default();
        for b in &mut self.blocks {
            let t = &b.taylor;
            for l in 0..4 {
                if MODE == 3 {
                    let er = 1.0 + t[0][l] * zp[0].0;
                    let ei = t[0][l] * zp[0].1;
                    let (qr, qi) = (b.q_re[l], b.q_im[l]);
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 1 {
                    let er = 1.0 + t[0][l] * zp[0].0 + t[1][l] * zp[1].0 + t[2][l] * zp[2].0;
                    let ei = t[0][l] * zp[0].1 + t[1][l] * zp[1].1 + t[2][l] * zp[2].1;
                    let (qr, qi) = (b.q_re[l], b.q_im[l]);
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 2 {
                    let er = 1.0
                        + t[0][l] * zp[0].0
                        + t[1][l] * zp[1].0
                        + t[2][l] * zp[2].0
                        + t[3][l] * zp[3].0
                        + t[4][l] * zp[4].0
                        + t[5][l] * zp[5].0;
                    let ei = t[0][l] * zp[0].1
                        + t[1][l] * zp[1].1
                        + t[2][l] * zp[2].1
                        + t[3][l] * zp[3].1
                        + t[4][l] * zp[4].1
                        + t[5][l] * zp[5].1;
                    let (rr, ri) = (b.rot_re[l], b.rot_im[l]);
                    b.q_re[l] = rr * er - ri * ei;
                    b.q_im[l] = rr * ei + ri * er;
                }
                sums.advance(
                    l,
                    (&mut b.re[l], &mut b.im[l]),
                    (b.q_re[l], b.q_im[l]),
                    [b.gx[l], b.gz[l], b.gm[l]],
                );
            }
        }
        sums.total()
    }

    /// [`WaveField::step`] of a spread sea: `d` = (Δz, Δx, Δy) is the move (`MODE` 2) or
    /// its change δ (1, 3); lane l forms its own ζ_l = d_z + i(cos β_l d_x + sin β_l d_y)
    /// and that number's powers.
    #[inline]
    // The lane index l addresses a dozen arrays of the block in step.
    #[allow(clippy::needless_range_loop)]
    fn step_spread<const MODE: u8>(&mut self, d: [f64; 3]) -> WaveLoads {
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let mut sums = LaneLoads::default();
        for b in &mut self.blocks {
            let t = &b.taylor;
            for l in 0..4 {
                let z1 = (d[0], b.cb[l] * d[1] + b.sb[l] * d[2]);
                let (qr, qi) = (b.q_re[l], b.q_im[l]);
                if MODE == 3 {
                    let (er, ei) = (1.0 + t[0][l] * z1.0, t[0][l] * z1.1);
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 1 {
                    let z2 = mul(z1, z1);
                    let z3 = mul(z2, z1);
                    let er = 1.0 + t[0][l] * z1.0 + t[1][l] * z2.0 + t[2][l] * z3.0;
                    let ei = t[0][l] * z1.1 + t[1][l] * z2.1 + t[2][l] * z3.1;
                    b.q_re[l] = qr * er - qi * ei;
                    b.q_im[l] = qr * ei + qi * er;
                } else if MODE == 2 {
                    let (mut er, mut ei, mut zn) = (1.0, 0.0, (1.0, 0.0));
                    for tn in t {
                        zn = mul(zn, z1);
                        er += tn[l] * zn.0;
                        ei += tn[l] * zn.1;
                    }
                    let (rr, ri) = (b.rot_re[l], b.rot_im[l]);
                    b.q_re[l] = rr * er - ri * ei;
                    b.q_im[l] = rr * ei + ri * er;
                }
                sums.advance(
                    l,
                    (&mut b.re[l], &mut b.im[l]),
                    (b.q_re[l], b.q_im[l]),
                    [b.gx[l], b.gz[l], b.gm[l]],
                );
            }
        }
        sums.total()
    }

    /// The loads at any time `t` s for the hull centre at (`x`, 0, `z`) m by the exact sum
    /// (one sin/cos and exp per component, ≈ 40 ns each): the reference for
    /// [`WaveField::loads`], and for a caller that wants loads at RK4 stage times.
    pub fn loads_exact(&self, t: f64, x: f64, z: f64) -> WaveLoads {
        self.sample_exact(t, [x, 0.0, z]).loads
    }

    /// The loads and the kinematics at any time `t` s and point `p` = (x, y, z) m by the
    /// exact sum, the kinematics written from Airy's formulas in SPEC §14's phase
    /// φ = k(x cos β + y sin β) − ωt − ε (module [`super::kinematics`]): the reference for
    /// [`WaveField::sample`], and the call of a plant that wants the flow at RK4 stage
    /// times or at several points of the hull.
    pub fn sample_exact(&self, t: f64, [x, y, z]: [f64; 3]) -> WaveSample {
        let z = z.max(0.0);
        let mut loads = WaveLoads::default();
        let mut s = [0.0f64; KIN];
        for (j, w) in self.components.iter().enumerate() {
            let decay = w.k * z;
            if decay > DEAD {
                continue;
            }
            let (cb, sb) = (elementary::cos(w.direction), elementary::sin(w.direction));
            let phi = w.k * (x * cb + y * sb) - w.omega * t - w.phase;
            let (sin_phi, cos_phi) = elementary::sin_cos(phi);
            let e = elementary::exp(-decay);
            let (b, l) = (&self.blocks[j / 4], j % 4);
            loads.x += b.gx[l] * e * -sin_phi;
            loads.z += b.gz[l] * e * cos_phi;
            loads.m += b.gm[l] * e * -sin_phi;
            let (a, om, k) = (w.amplitude, w.omega, w.k);
            let u_h = a * om * e * cos_phi;
            let a_h = a * om * om * e * sin_phi;
            let a_z = a * om * om * e * cos_phi;
            s[0] += u_h * cb;
            s[1] += u_h * sb;
            s[2] += -a * om * e * sin_phi;
            s[3] += a_h * cb;
            s[4] += a_h * sb;
            s[5] += a_z;
            s[6] += a * e * cos_phi;
            // ∂a_h/∂x_j = k (cb, sb)_j a_z (a_h ∝ sin φ), ∂a_z/∂x_j = −k (cb, sb)_j a_h.
            s[7] += k * cb * cb * a_z;
            s[8] += k * cb * sb * a_z;
            s[9] += k * sb * sb * a_z;
            s[10] += -k * cb * a_h;
            s[11] += -k * sb * a_h;
        }
        WaveSample {
            loads,
            kinematics: kinematics_of(&s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ocean::spheroid::{froude_krylov, froude_krylov_level};
    use std::f64::consts::PI;

    fn sea(hs: f64, tp: f64, n: u32, seed: u64) -> WaveParams {
        WaveParams {
            hs,
            tp,
            components: n,
            seed,
            ..Default::default()
        }
    }

    fn field(p: &WaveParams, t: f64) -> WaveField {
        WaveField::new(p, &HullGeometry::paper(), t).unwrap()
    }

    fn key_of(e: ScenarioError) -> String {
        match e {
            ScenarioError::Invalid { key, .. } => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn calm_sea_gives_exactly_zero() {
        let mut f = field(&WaveParams::default(), 0.001);
        assert!(f.is_calm());
        for k in 0..100 {
            assert_eq!(f.loads(k, 3.0 * k as f64, 10.0), WaveLoads::default());
        }
        assert_eq!(f.loads_exact(1.0, 0.0, -5.0), WaveLoads::default());
    }

    #[test]
    fn stratified_discretisation_keeps_hs_and_order() {
        let f = field(&sea(2.0, 9.0, 50, 3), 0.001);
        let m0: f64 = f
            .components()
            .iter()
            .map(|w| w.amplitude * w.amplitude / 2.0)
            .sum();
        assert!((m0 / (2.0f64 * 2.0 / 16.0) - 1.0).abs() < 1e-14);
        let w: Vec<f64> = f.components().iter().map(|c| c.omega).collect();
        assert!(w.windows(2).all(|p| p[0] < p[1]), "not ascending");
        let wp = 2.0 * PI / 9.0;
        assert!(w
            .iter()
            .all(|&x| x > 0.3 * wp && x <= CUTOFF_OVER_PEAK * wp));
        for c in f.components() {
            assert!((c.k - c.omega * c.omega / GRAVITY).abs() < 1e-15);
            assert!((0.0..2.0 * PI).contains(&c.phase));
        }
    }

    #[test]
    fn seeded_identical_other_seed_different_and_linear_in_hs() {
        let (mut a, mut b) = (
            field(&sea(1.0, 8.0, 30, 5), 0.001),
            field(&sea(1.0, 8.0, 30, 5), 0.001),
        );
        let mut c = field(&sea(3.0, 8.0, 30, 5), 0.001);
        let mut d = field(&sea(1.0, 8.0, 30, 6), 0.001);
        let mut differs = false;
        for k in 0..5000u64 {
            let (x, z) = (
                2.0 + 0.002 * k as f64,
                10.0 + 0.5 * (0.001 * k as f64).sin(),
            );
            let (la, lb, lc, ld) = (
                a.loads(k, x, z),
                b.loads(k, x, z),
                c.loads(k, x, z),
                d.loads(k, x, z),
            );
            assert_eq!(la, lb);
            // Same seed, 3× H_s: the same sea, 3× the loads (to rounding).
            for (p, q) in [(la.x, lc.x), (la.z, lc.z), (la.m, lc.m)] {
                assert!((q - 3.0 * p).abs() <= 1e-12 * (1.0 + q.abs()), "{p} {q}");
            }
            differs |= la != ld;
        }
        assert!(differs);
    }

    /// One component of wavenumber `k` at `heading`.
    fn mono(omega: f64, heading: f64, t: f64) -> WaveField {
        let w = WaveComponent {
            omega,
            k: omega * omega / GRAVITY,
            amplitude: 0.5,
            phase: 0.7,
            direction: heading,
        };
        WaveField::from_components(vec![w], &HullGeometry::paper(), heading, t)
    }

    /// Issue 12, item 3: loads decay as e^{−kz} with depth (exactly: the ratio of the
    /// loads at two depths is e^{−kΔz} to rounding), through both the exact sum and the
    /// recurrence.
    #[test]
    fn loads_decay_as_exp_minus_kz() {
        let f = mono(0.9, PI, 0.001);
        let k = f.components()[0].k;
        for (z1, z2) in [(5.0, 15.0), (2.0, 40.0)] {
            let (a, b) = (f.loads_exact(3.3, 1.0, z1), f.loads_exact(3.3, 1.0, z2));
            let r = (-k * (z2 - z1)).exp();
            for (p, q) in [(a.x, b.x), (a.z, b.z), (a.m, b.m)] {
                assert!((q - r * p).abs() <= 1e-13 * p.abs(), "{p} {q} {r}");
            }
        }
        // Descending steadily through the recurrence: |F_z| envelope e^{−kz}.
        let (mut g, h) = (mono(0.9, PI, 0.001), mono(0.9, PI, 0.001));
        for kk in 0..3000u64 {
            let z = 5.0 + 0.004 * kk as f64;
            let (l, e) = (
                g.loads(kk, 0.0, z),
                h.loads_exact(kk as f64 * 0.001, 0.0, z),
            );
            assert!(
                (l.z - e.z).abs() < 1e-10 * e.z.abs().max(1.0),
                "{kk}: {l:?} {e:?}"
            );
        }
        // Above the surface the depth is clamped at 0: finite, no blow-up.
        let l = f.loads_exact(0.0, 0.0, -50.0);
        assert_eq!(l, f.loads_exact(0.0, 0.0, 0.0));
    }

    /// SPEC §11's encounter frequency: a vehicle at constant speed U sees component j at
    /// ω_e = ω − kU cosβ. Head seas raise it, following seas lower it (here below zero:
    /// the vehicle outruns the wave).
    #[test]
    fn a_moving_vehicle_meets_the_encounter_frequency() {
        for (heading, u) in [(PI, 2.0), (0.0, 2.0), (0.0, 6.0), (1.0, 1.5)] {
            let omega = 0.8;
            let mut f = mono(omega, heading, 0.001);
            let w = f.components()[0];
            let we = omega - w.k * u * heading.cos();
            let (x0, z) = (3.0, 12.0);
            let amp = f.blocks[0].gz[0] * (-w.k * z).exp();
            for kk in 0..20_000u64 {
                let t = kk as f64 * 0.001;
                let l = f.loads(kk, x0 + u * t, z);
                let expected = amp * (we * t + w.phase - w.k * heading.cos() * x0).cos();
                assert!(
                    (l.z - expected).abs() < 1e-9 * amp,
                    "β {heading} U {u} t {t}: {} vs {expected}",
                    l.z
                );
            }
        }
    }

    /// The recurrence equals the exact sum at every sample of a wandering trajectory
    /// (vehicle surging at 2 m/s, heaving, with a 20 cm jump that forces an exact
    /// step), across several resynchronisations: error < 1e-9 of the load scale.
    #[test]
    fn recurrence_matches_exact_sum_along_a_trajectory() {
        let mut f = field(&sea(2.5, 7.0, 60, 9), 0.001);
        let scale: f64 = f
            .blocks
            .iter()
            .flat_map(|b| b.gz.iter().chain(&b.gm))
            .map(|g| g.abs())
            .sum::<f64>();
        let mut worst: f64 = 0.0;
        for kk in 0..5000u64 {
            let t = kk as f64 * 0.001;
            let x = 2.0 * t + 0.3 * (0.7 * t).sin() + if kk > 2500 { 0.2 } else { 0.0 };
            let z = 6.0 + 1.5 * (0.4 * t).sin();
            let (l, e) = (f.loads(kk, x, z), f.loads_exact(t, x, z));
            for d in [l.x - e.x, l.z - e.z, l.m - e.m] {
                worst = worst.max(d.abs() / scale);
            }
        }
        eprintln!("recurrence vs exact: worst relative error {worst:e}");
        assert!(worst < 1e-9, "{worst}");
        // A repeated call returns the same loads; a skipped sample is exact.
        let a = f.loads(5000, 10.0, 6.0);
        assert_eq!(f.loads(5000, 10.0, 6.0), a);
        let (b, e) = (f.loads(7000, 14.0, 6.0), f.loads_exact(7.0, 14.0, 6.0));
        for d in [b.x - e.x, b.z - e.z, b.m - e.m] {
            assert!(d.abs() < 1e-12 * scale);
        }
    }

    /// In-place radix-2 FFT (length a power of two) of (re, im).
    fn fft(re: &mut [f64], im: &mut [f64]) {
        let n = re.len();
        let mut j = 0;
        for i in 1..n {
            let mut bit = n >> 1;
            while j & bit != 0 {
                j ^= bit;
                bit >>= 1;
            }
            j |= bit;
            if i < j {
                re.swap(i, j);
                im.swap(i, j);
            }
        }
        let mut len = 2;
        while len <= n {
            let ang = -2.0 * PI / len as f64;
            for start in (0..n).step_by(len) {
                for k in 0..len / 2 {
                    let (s, c) = (ang * k as f64).sin_cos();
                    let (a, b) = (start + k, start + k + len / 2);
                    let (tr, ti) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                    re[b] = re[a] - tr;
                    im[b] = im[a] - ti;
                    re[a] += tr;
                    im[a] += ti;
                }
            }
            len <<= 1;
        }
    }

    /// Issue 12, item 3: the realised load spectrum has the target's shape.
    ///
    /// JONSWAP H_s = 2 m, T_p = 8 s, head seas, N = 100, hull centre fixed at 8 m depth,
    /// 2^18 samples of 0.5 s (bins of 4.8e-5 rad/s, ≈ 50 per component spacing at the
    /// peak). Two checks, on Z and M, over eight bands of 0.2 rad/s from 0.45 rad/s:
    /// (a) the Hann-windowed periodogram of the simulated series, summed over each band
    ///     (edges moved into the widest gap between components, so no line leaks
    ///     across), equals the band's realised line powers Σ(g_j e^{−k_j z})²/2 within
    ///     1e-3 plus the worst-case beat between lines of the band closer than the
    ///     window's resolution, Σ_{i<j} 2√(p_i p_j)|K(Δω_ij)| with K the normalised
    ///     transform of the squared Hann window (the time series carries the right lines);
    /// (b) the realised line powers over fixed bands equal the target ∫_B |RAO|²
    ///     e^{−2kz} S dω within 5 standard deviations of the stratified sampling, the
    ///     deviation computed from the spectrum (the discretisation is unbiased and has
    ///     the target shape). Also the total: Σ powers vs ∫|RAO|² e^{−2kz} S dω.
    #[test]
    fn realised_load_spectrum_matches_the_target() {
        let (dt, z, m_len) = (0.5, 8.0, 1usize << 18);
        let p = WaveParams {
            hs: 2.0,
            tp: 8.0,
            components: 100,
            seed: 7,
            ..Default::default()
        };
        let mut f = field(&p, dt);
        let spec = WaveSpectrum::new(p.spectrum, p.hs, p.tp);
        let comps = f.components().to_vec();
        let n = comps.len();
        let decay: Vec<f64> = comps.iter().map(|w| (-w.k * z).exp()).collect();
        let series: Vec<WaveLoads> = (0..m_len as u64).map(|k| f.loads(k, 0.0, z)).collect();
        let bands: Vec<(f64, f64)> = (0..8)
            .map(|i| (0.45 + 0.2 * i as f64, 0.65 + 0.2 * i as f64))
            .collect();
        for (name, g, pick) in [
            (
                "Z",
                f.blocks.iter().flat_map(|b| b.gz).collect::<Vec<f64>>(),
                (|l: &WaveLoads| l.z) as fn(&WaveLoads) -> f64,
            ),
            (
                "M",
                f.blocks.iter().flat_map(|b| b.gm).collect(),
                |l: &WaveLoads| l.m,
            ),
        ] {
            let power: Vec<f64> = (0..n).map(|j| (g[j] * decay[j]).powi(2) / 2.0).collect();
            // (a) periodogram vs line powers.
            let win: Vec<f64> = (0..m_len)
                .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / m_len as f64).cos())
                .collect();
            let w2 = win.iter().map(|w| w * w).sum::<f64>() / m_len as f64;
            let mut re: Vec<f64> = series.iter().zip(&win).map(|(l, w)| pick(l) * w).collect();
            let mut im = vec![0.0; m_len];
            fft(&mut re, &mut im);
            let dw = 2.0 * PI / (m_len as f64 * dt);
            let gap_edge = |e: f64| {
                // the midpoint of the widest gap between components within ±0.02 rad/s of e
                let mut best = (0.0, e);
                for pair in comps.windows(2) {
                    let mid = 0.5 * (pair[0].omega + pair[1].omega);
                    if (mid - e).abs() < 0.02 && pair[1].omega - pair[0].omega > best.0 {
                        best = (pair[1].omega - pair[0].omega, mid);
                    }
                }
                best.1
            };
            for &(lo, hi) in &bands {
                let (lo, hi) = (gap_edge(lo), gap_edge(hi));
                let inside: Vec<usize> = (0..n)
                    .filter(|&j| comps[j].omega > lo && comps[j].omega <= hi)
                    .collect();
                let lines: f64 = inside.iter().map(|&j| power[j]).sum();
                // |K(b)| for lines b bins apart: the squared Hann window's transform,
                // (sin πb/π)[1/b − (2/3)(1/(b−1) + 1/(b+1)) + (1/6)(1/(b−2) + 1/(b+2))].
                let kern = |b: f64| -> f64 {
                    let b = b.abs();
                    if b < 2.5 {
                        return 1.0; // unresolved: no cancellation assumed
                    }
                    ((PI * b).sin() / PI
                        * (1.0 / b - (2.0 / 3.0) * (1.0 / (b - 1.0) + 1.0 / (b + 1.0))
                            + (1.0 / 6.0) * (1.0 / (b - 2.0) + 1.0 / (b + 2.0))))
                        .abs()
                };
                let mut beat = 0.0;
                for (a, &i) in inside.iter().enumerate() {
                    for &j in &inside[a + 1..] {
                        let b = (comps[i].omega - comps[j].omega) / dw;
                        beat += 2.0 * (power[i] * power[j]).sqrt() * kern(b);
                    }
                }
                let pg: f64 = (1..m_len / 2)
                    .filter(|&m| (m as f64 * dw) > lo && (m as f64 * dw) <= hi)
                    .map(|m| {
                        2.0 * (re[m] * re[m] + im[m] * im[m]) / (m_len as f64 * m_len as f64 * w2)
                    })
                    .sum();
                eprintln!("{name} band [{lo:.3}, {hi:.3}]: periodogram {pg:.4e}, lines {lines:.4e}, ratio {:.5}", pg / lines);
                assert!(
                    (pg - lines).abs() < 1e-3 * lines + beat,
                    "{name} [{lo}, {hi}]: {pg} vs {lines}"
                );
            }
            // (b) line powers vs the target, with the stratification's standard deviation.
            let rao = |w: f64| {
                let r = f.rao(w);
                let v = if name == "Z" { r.z } else { r.m };
                v * v * (-2.0 * w * w / GRAVITY * z).exp()
            };
            let mut total_target = 0.0;
            for &(lo, hi) in &bands {
                let lines: f64 = (0..n)
                    .filter(|&j| comps[j].omega > lo && comps[j].omega <= hi)
                    .map(|j| power[j])
                    .sum();
                let steps = 4000;
                let h = (hi - lo) / steps as f64;
                let target: f64 = (0..steps)
                    .map(|i| {
                        let w = lo + (i as f64 + 0.5) * h;
                        rao(w) * spec.density(w)
                    })
                    .sum::<f64>()
                    * h;
                // Var = Σ_bins (m0/N)² Var_q[rao(ω(q))·1_B(ω(q))], q uniform on the bin.
                let m0n = spec.m0() / n as f64;
                let mut var = 0.0;
                for j in 0..n {
                    let qs = 200;
                    let vals: Vec<f64> = (0..qs)
                        .map(|i| {
                            let w = spec
                                .frequency_at((j as f64 + (i as f64 + 0.5) / qs as f64) / n as f64)
                                .min(CUTOFF_OVER_PEAK * spec.peak_frequency());
                            if w > lo && w <= hi {
                                m0n * rao(w)
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    let mean = vals.iter().sum::<f64>() / qs as f64;
                    var += vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / qs as f64;
                }
                let sd = var.sqrt();
                eprintln!("{name} band [{lo:.2}, {hi:.2}]: lines {lines:.4e}, target {target:.4e}, (lines-target)/sd = {:.2}", (lines - target) / sd);
                assert!(
                    (lines - target).abs() < 5.0 * sd + 1e-6 * target,
                    "{name} [{lo}, {hi}]"
                );
                total_target += target;
            }
            assert!(total_target > 0.0);
        }
    }

    /// The frozen-attitude approximation, measured: at θ = 5° (the steepest mean pitch
    /// of the paper's paths is ≈ 6°), the exact pitched-hull loads of a JONSWAP sea
    /// (T_p = 8 s, head seas) against (i) the θ = 0 loads as body loads and (ii) the
    /// θ = 0 loads rotated by θ ([`WaveLoads::to_body`]). RMS errors relative to the
    /// RMS load are printed and bounded; the bounds are the measured values × 1.5
    /// (regression bounds for the documentation, not physics).
    #[test]
    fn frozen_attitude_error_at_five_degrees() {
        let f = field(&sea(2.0, 8.0, 200, 4), 0.001);
        let hull = HullGeometry::paper();
        let (theta, z) = (5f64.to_radians(), 8.0);
        let (st, ct) = theta.sin_cos();
        let rg = SEA_WATER_DENSITY * GRAVITY;
        let mut acc = [[0.0f64; 3]; 3]; // [exact², err_frozen², err_rotated²] × (X, Z, M)
        for i in 0..2000 {
            let t = i as f64 * 0.37;
            let mut ex = [0.0; 3];
            for w in f.components() {
                let (s, c) = (w.omega * t + w.phase).sin_cos();
                let mag = rg * w.amplitude * (-w.k * z).exp();
                let (fx, fz, my) = froude_krylov(&hull, w.k, PI, theta, (mag * c, mag * s));
                // exact body-axis loads of the pitched hull
                let (bx, bz) = crate::ocean::axes::earth_to_body((st, ct), (fx, fz));
                ex[0] += bx;
                ex[1] += bz;
                ex[2] += my;
            }
            let frozen = f.loads_exact(t, 0.0, z);
            let rotated = frozen.to_body((st, ct));
            let (fr, ro) = (
                [frozen.x, frozen.z, frozen.m],
                [rotated.x, rotated.z, rotated.m],
            );
            for d in 0..3 {
                acc[0][d] += ex[d] * ex[d];
                acc[1][d] += (fr[d] - ex[d]).powi(2);
                acc[2][d] += (ro[d] - ex[d]).powi(2);
            }
        }
        let rel = |r: usize, d: usize| (acc[r][d] / acc[0][d]).sqrt();
        eprintln!(
            "θ = 5°: frozen RMS error X {:.3}, Z {:.3}, M {:.3}; rotated X {:.3}, Z {:.3}, M {:.3}",
            rel(1, 0),
            rel(1, 1),
            rel(1, 2),
            rel(2, 0),
            rel(2, 1),
            rel(2, 2)
        );
        // Measured 0.086, 0.086, 0.171 (frozen) and 0.002, 0.002, 0.171 (rotated).
        assert!(rel(1, 0) < 0.13 && rel(1, 1) < 0.13 && rel(1, 2) < 0.26);
        assert!(rel(2, 0) < 0.003 && rel(2, 1) < 0.003 && rel(2, 2) < 0.26);
    }

    /// One component, hand-worked (SPEC §14): under a crest (φ = 0) the water moves with
    /// the wave at aω e^{−kz} and accelerates downward at aω² e^{−kz}; a quarter period
    /// later (φ = −π/2) the surface falls, the water moves down at aω e^{−kz} and is
    /// slowed horizontally at aω² e^{−kz}; checked for the fast and the exact evaluation,
    /// following and oblique seas, with the pressure head a e^{−kz} cos φ and the
    /// derivatives (acceleration = ∂v/∂t, gradient = ∂a/∂x) by central differences.
    #[test]
    fn one_component_has_airys_orbital_motion() {
        for heading in [0.0, 0.6] {
            let (omega, amp, z) = (0.9, 0.5, 4.0);
            let f = mono(omega, heading, 0.001);
            let w = f.components()[0];
            let e = (-w.k * z).exp();
            let (cb, sb) = (heading.cos(), heading.sin());
            // φ = k(x cb) − ωt − ε = 0 at t = (k x cb − ε)/ω.
            let x = 3.0;
            let t0 = (w.k * x * cb - w.phase) / omega;
            let crest = f.sample_exact(t0, [x, 0.0, z]).kinematics;
            let want_v = [amp * omega * e * cb, amp * omega * e * sb, 0.0];
            let want_a = [0.0, 0.0, amp * omega * omega * e];
            for i in 0..3 {
                assert!(
                    (crest.velocity[i] - want_v[i]).abs() < 1e-12,
                    "v{i} {crest:?}"
                );
                assert!(
                    (crest.acceleration[i] - want_a[i]).abs() < 1e-12,
                    "a{i} {crest:?}"
                );
            }
            assert!((crest.pressure_head - amp * e).abs() < 1e-12);
            // Quarter period later (φ = −π/2): falling water, horizontal acceleration
            // against the wave, pressure head 0; ∂a_z/∂x = −k cb aω² e sin φ = k cb aω² e.
            let falling = f
                .sample_exact(t0 + 0.5 * PI / omega, [x, 0.0, z])
                .kinematics;
            assert!(
                (falling.velocity[2] - amp * omega * e).abs() < 1e-12,
                "{falling:?}"
            );
            assert!((falling.acceleration[0] + amp * omega * omega * e * cb).abs() < 1e-12);
            assert!(falling.pressure_head.abs() < 1e-12);
            let g = falling.acceleration_gradient;
            assert!((g[2][0] - w.k * cb * amp * omega * omega * e).abs() < 1e-12);
            // The fast evaluation at samples equals the exact one (k·T = t).
            let mut fast = mono(omega, heading, 0.001);
            for kk in [0u64, 1, 2, 3, 1234, 1235] {
                let t = kk as f64 * 0.001;
                let (a, b) = (fast.sample(kk, [x, 0.0, z]), f.sample_exact(t, [x, 0.0, z]));
                let (a, b) = (a.kinematics, b.kinematics);
                for i in 0..3 {
                    assert!((a.velocity[i] - b.velocity[i]).abs() < 1e-12);
                    assert!((a.acceleration[i] - b.acceleration[i]).abs() < 1e-12);
                    for j in 0..3 {
                        assert!(
                            (a.acceleration_gradient[i][j] - b.acceleration_gradient[i][j]).abs()
                                < 1e-12
                        );
                    }
                }
                assert!((a.pressure_head - b.pressure_head).abs() < 1e-12);
            }
            // The acceleration is the time derivative of the velocity (central difference),
            // its gradient the space derivative of the acceleration.
            let (t, h) = (2.345, 1e-5);
            let d = |tt: f64, xx: f64, zz: f64| f.sample_exact(tt, [xx, 0.0, zz]).kinematics;
            let c = d(t, x, z);
            for i in 0..3 {
                let dv = (d(t + h, x, z).velocity[i] - d(t - h, x, z).velocity[i]) / (2.0 * h);
                assert!((dv - c.acceleration[i]).abs() < 1e-8, "a{i}");
                let dx =
                    (d(t, x + h, z).acceleration[i] - d(t, x - h, z).acceleration[i]) / (2.0 * h);
                let dz =
                    (d(t, x, z + h).acceleration[i] - d(t, x, z - h).acceleration[i]) / (2.0 * h);
                assert!((dx - c.acceleration_gradient[i][0]).abs() < 1e-8, "∂x a{i}");
                assert!((dz - c.acceleration_gradient[i][2]).abs() < 1e-8, "∂z a{i}");
            }
        }
    }

    /// The diffraction force of one component against its closed form, REMUS 100's added
    /// mass (X_u̇ = −0.93, Z_ẇ = −35.5, Z_q̇ = M_ẇ = −1.93, M_q̇ = −4.88), level hull: with
    /// A = aω² e^{−kz}, a_x = A sin φ cos β, a_z = A cos φ and −∂a_z/∂x = A k cos β sin φ,
    /// X = 0.93 a_x, Z = 35.5 a_z + 1.93 A k cos β sin φ, M = 1.93 a_z + 4.88 A k cos β sin φ.
    #[test]
    fn diffraction_of_one_component_has_its_closed_form() {
        let ma = [[0.93, 0.0, 0.0], [0.0, 35.5, 1.93], [0.0, 1.93, 4.88]];
        let (omega, heading, z) = (1.1, PI, 6.0);
        let f = mono(omega, heading, 0.001);
        let w = f.components()[0];
        for t in [0.0, 0.7, 3.1, 10.0] {
            let x = 1.5;
            let phi = w.k * x * heading.cos() - omega * t - w.phase;
            let big_a = w.amplitude * omega * omega * (-w.k * z).exp();
            let (ax, az) = (big_a * phi.sin() * heading.cos(), big_a * phi.cos());
            let qd = big_a * w.k * heading.cos() * phi.sin();
            let kin = f.sample_exact(t, [x, 0.0, z]).kinematics;
            let (dx, dz, dm) = crate::ocean::kinematics::diffraction(&ma, &kin, (0.0, 1.0));
            assert!((dx - 0.93 * ax).abs() < 1e-12 * big_a);
            assert!((dz - (35.5 * az + 1.93 * qd)).abs() < 1e-11 * big_a);
            assert!((dm - (1.93 * az + 4.88 * qd)).abs() < 1e-11 * big_a);
        }
    }

    /// Mean square of a recorded series about its mean, and the deterministic bound on
    /// how far a sum of sinusoids Σ c_j cos(ω_j t + ·) sampled M times every `dt` can be
    /// from its line power Σ c_j²/2: every cross and double-frequency term averages to at
    /// most D(Ω) = min(1, 1/(M |sin(Ω dt/2)|)), and the mean to Σ |c_j| D(ω_j).
    fn variance_and_beat_bound(series: &[f64], c: &[f64], omegas: &[f64], dt: f64) -> (f64, f64) {
        let m = series.len() as f64;
        let mean = series.iter().sum::<f64>() / m;
        let var = series.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / m;
        let d = |w: f64| (1.0 / (m * (0.5 * w * dt).sin().abs())).min(1.0);
        let mut bound = 0.0;
        let mut mean_bound = 0.0;
        for i in 0..c.len() {
            bound += 0.5 * c[i] * c[i] * d(2.0 * omegas[i]);
            mean_bound += c[i].abs() * d(omegas[i]);
            for j in i + 1..c.len() {
                bound +=
                    (c[i] * c[j]).abs() * (d(omegas[i] - omegas[j]) + d(omegas[i] + omegas[j]));
            }
        }
        (var, bound + mean_bound * mean_bound)
    }

    /// Issue 22, item 5: the realised orbital velocity's variance at two depths is the
    /// line power Σ a_j²ω_j²e^{−2k_j z}/2 (vertical and horizontal alike in a long-crested
    /// sea), and the pressure head's Σ a_j²e^{−2k_j z}/2, within the computed worst-case
    /// beat bound of the finite record (2^18 samples of 0.25 s, the fast recurrence at a
    /// fixed point); and those line powers match the spectrum's ∫ω²e^{−2kz}S dω and
    /// ∫e^{−2kz}S dω within 5 standard deviations of the stratified discretisation
    /// (computed from the spectrum, as the load test does). JONSWAP H_s = 2 m, T_p = 8 s,
    /// N = 50, at 5 m and 15 m.
    #[test]
    fn orbital_velocity_and_pressure_head_variances_match_linear_theory() {
        let (dt, m_len) = (0.25, 1usize << 18);
        let p = WaveParams {
            hs: 2.0,
            tp: 8.0,
            components: 50,
            seed: 11,
            ..Default::default()
        };
        let spec = WaveSpectrum::new(p.spectrum, p.hs, p.tp);
        let cutoff = CUTOFF_OVER_PEAK * spec.peak_frequency();
        for z in [5.0, 15.0] {
            let mut f = field(&p, dt);
            let comps = f.components().to_vec();
            let omegas: Vec<f64> = comps.iter().map(|w| w.omega).collect();
            let (mut vx, mut vz, mut head) = (Vec::new(), Vec::new(), Vec::new());
            for k in 0..m_len as u64 {
                let s = f.sample(k, [0.0, 0.0, z]).kinematics;
                vx.push(s.velocity[0]);
                vz.push(s.velocity[2]);
                head.push(s.pressure_head);
            }
            let c_v: Vec<f64> = comps
                .iter()
                .map(|w| w.amplitude * w.omega * (-w.k * z).exp())
                .collect();
            let c_h: Vec<f64> = comps
                .iter()
                .map(|w| w.amplitude * (-w.k * z).exp())
                .collect();
            for (name, series, c) in [
                ("v_z", &vz, &c_v),
                ("v_x", &vx, &c_v),
                ("head", &head, &c_h),
            ] {
                let lines: f64 = c.iter().map(|c| c * c / 2.0).sum();
                let (var, bound) = variance_and_beat_bound(series, c, &omegas, dt);
                eprintln!(
                    "z {z} {name}: variance {var:.6e}, Σc²/2 {lines:.6e}, ratio {:.5}, bound {:.2e}",
                    var / lines,
                    bound / lines
                );
                assert!(
                    (var - lines).abs() <= bound,
                    "z {z} {name}: {var} vs {lines} ± {bound}"
                );
                assert!(
                    bound < 0.05 * lines,
                    "the bound is too loose to test anything"
                );
            }
            // Line powers against the spectrum (stratified sampling: 5 sd).
            let n = comps.len();
            let m0n = spec.m0() / n as f64;
            for (name, g) in [
                (
                    "v",
                    (|w: f64, z: f64| w * w * (-2.0 * w * w / GRAVITY * z).exp())
                        as fn(f64, f64) -> f64,
                ),
                ("head", |w: f64, z: f64| (-2.0 * w * w / GRAVITY * z).exp()),
            ] {
                let lines: f64 = comps.iter().map(|w| m0n * g(w.omega, z)).sum();
                let (mut target, mut var) = (0.0, 0.0);
                for j in 0..n {
                    let qs = 400;
                    let vals: Vec<f64> = (0..qs)
                        .map(|i| {
                            let q = (j as f64 + (i as f64 + 0.5) / qs as f64) / n as f64;
                            m0n * g(spec.frequency_at(q).min(cutoff), z)
                        })
                        .collect();
                    let mean = vals.iter().sum::<f64>() / qs as f64;
                    target += mean;
                    var += vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / qs as f64;
                }
                let sd = var.sqrt();
                eprintln!("z {z} {name}: lines {lines:.5e}, spectrum {target:.5e}, (lines − target)/sd = {:.2}", (lines - target) / sd);
                assert!((lines - target).abs() < 5.0 * sd, "z {z} {name}");
            }
        }
    }

    /// The kinematics by the recurrence equal the exact sum along a wandering trajectory
    /// (long-crested and spread seas, a y-excursion included), and the spread sea's loads
    /// likewise: error < 1e-9 of the scale of each quantity.
    #[test]
    fn kinematics_recurrence_matches_exact_sum_along_a_trajectory() {
        for spreading in [0.0, 2.0] {
            let p = WaveParams {
                spreading,
                ..sea(2.5, 7.0, 60, 9)
            };
            let mut f = field(&p, 0.001);
            let comps = f.components().to_vec();
            let v_scale: f64 = comps.iter().map(|w| w.amplitude * w.omega).sum();
            let a_scale: f64 = comps.iter().map(|w| w.amplitude * w.omega * w.omega).sum();
            let g_scale: f64 = comps
                .iter()
                .map(|w| w.amplitude * w.omega * w.omega * w.k)
                .sum();
            let h_scale: f64 = comps.iter().map(|w| w.amplitude).sum();
            let l_scale: f64 = f
                .blocks
                .iter()
                .flat_map(|b| b.gz.iter().chain(&b.gm))
                .map(|g| g.abs())
                .sum();
            let mut worst: f64 = 0.0;
            for kk in 0..5000u64 {
                let t = kk as f64 * 0.001;
                let x = 2.0 * t + 0.3 * (0.7 * t).sin() + if kk > 2500 { 0.2 } else { 0.0 };
                let y = 0.5 * (0.3 * t).sin();
                let z = 6.0 + 1.5 * (0.4 * t).sin();
                let (a, e) = (f.sample(kk, [x, y, z]), f.sample_exact(t, [x, y, z]));
                let (ka, ke) = (a.kinematics, e.kinematics);
                for i in 0..3 {
                    worst = worst.max((ka.velocity[i] - ke.velocity[i]).abs() / v_scale);
                    worst = worst.max((ka.acceleration[i] - ke.acceleration[i]).abs() / a_scale);
                    for j in 0..3 {
                        let d = ka.acceleration_gradient[i][j] - ke.acceleration_gradient[i][j];
                        worst = worst.max(d.abs() / g_scale);
                    }
                }
                worst = worst.max((ka.pressure_head - ke.pressure_head).abs() / h_scale);
                for d in [
                    a.loads.x - e.loads.x,
                    a.loads.z - e.loads.z,
                    a.loads.m - e.loads.m,
                ] {
                    worst = worst.max(d.abs() / l_scale);
                }
            }
            eprintln!("spreading {spreading}: kinematics and loads vs exact, worst {worst:e}");
            assert!(worst < 1e-9, "{worst}");
        }
    }

    /// The vertical plane's sample is the full sample's x and z parts (to rounding), its y
    /// components zero, its ∂_z a_z = −k a_z summed directly = −(∂_x a_x + ∂_y a_y); the
    /// loads and the pressure head are the same bits.
    /// Issue 25, step 1: in a short-crested sea (cos^{2s} spreading, s = 2, mean heading
    /// β₀ = 0.6 rad) at a 3-D point, the realised variance of the orbital velocity along
    /// each earth axis is its line power, Σ c_j² cos²β_j/2 (x), Σ c_j² sin²β_j/2 (y) and
    /// Σ c_j²/2 (z), and the pressure head's Σ a_j² e^{−2k_j z}/2, within the finite
    /// record's worst-case beat bound (2^18 samples of 0.25 s, the fast recurrence); and
    /// the horizontal line powers, as fractions of the vertical one, match their closed
    /// form E cos²β = cos²β₀ (2s+1)/(2s+2) + sin²β₀/(2s+2) (and E sin²β = 1 − that) from
    /// the spreading law's cos² moment, within 5 standard deviations over 200 seeds of
    /// N = 50 (the deviation computed exactly for the stratified directions: a
    /// random permutation of strata, Var = Σ w_j² v̄ + Σ(w_j − w̄)² Σ(m_i − m̄)²/(N − 1)
    /// with m_i, v_i the stratum means and variances of cos²β by quadrature).
    #[test]
    fn orbital_velocity_variance_per_earth_axis_in_a_spread_sea() {
        let (s_exp, beta0) = (2.0, 0.6f64);
        let params = |seed: u64| WaveParams {
            hs: 2.0,
            tp: 8.0,
            components: 50,
            seed,
            heading: beta0,
            spreading: s_exp,
            ..Default::default()
        };
        let point = [3.0, -2.0, 5.0];
        let (dt, m_len) = (0.25, 1usize << 18);
        let mut f = field(&params(7), dt);
        let comps = f.components().to_vec();
        let omegas: Vec<f64> = comps.iter().map(|w| w.omega).collect();
        let mut series = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for k in 0..m_len as u64 {
            let s = f.sample(k, point).kinematics;
            for (i, v) in s.velocity.into_iter().chain([s.pressure_head]).enumerate() {
                series[i].push(v);
            }
        }
        let z = point[2];
        let c_v = |w: &WaveComponent| w.amplitude * w.omega * (-w.k * z).exp();
        let axes: [(&str, Vec<f64>); 4] = [
            (
                "v_x",
                comps.iter().map(|w| c_v(w) * w.direction.cos()).collect(),
            ),
            (
                "v_y",
                comps.iter().map(|w| c_v(w) * w.direction.sin()).collect(),
            ),
            ("v_z", comps.iter().map(c_v).collect()),
            (
                "head",
                comps
                    .iter()
                    .map(|w| w.amplitude * (-w.k * z).exp())
                    .collect(),
            ),
        ];
        for (i, (name, c)) in axes.iter().enumerate() {
            let lines: f64 = c.iter().map(|c| c * c / 2.0).sum();
            let (var, bound) = variance_and_beat_bound(&series[i], c, &omegas, dt);
            eprintln!(
                "{name}: variance {var:.6e}, line power {lines:.6e}, bound {:.2e}",
                bound / lines
            );
            assert!(
                (var - lines).abs() <= bound,
                "{name}: {var} vs {lines} ± {bound}"
            );
            assert!(
                bound < 0.1 * lines,
                "{name}: the bound is too loose to test anything"
            );
        }
        // The closed form of the horizontal split, over seeds.
        let law = SpreadingLaw::new(s_exp);
        let n = 50usize;
        let e_cos2_chi = (2.0 * s_exp + 1.0) / (2.0 * s_exp + 2.0);
        let want_x = beta0.cos().powi(2) * e_cos2_chi + beta0.sin().powi(2) * (1.0 - e_cos2_chi);
        let (mut m_i, mut v_i) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let q = 256;
            let vals: Vec<f64> = (0..q)
                .map(|i| {
                    let chi = law.quantile((j as f64 + (i as f64 + 0.5) / q as f64) / n as f64);
                    (beta0 + chi).cos().powi(2)
                })
                .collect();
            m_i[j] = vals.iter().sum::<f64>() / q as f64;
            v_i[j] = vals.iter().map(|v| (v - m_i[j]).powi(2)).sum::<f64>() / q as f64;
        }
        let m_bar = m_i.iter().sum::<f64>() / n as f64;
        let v_bar = v_i.iter().sum::<f64>() / n as f64;
        let spread_m: f64 = m_i.iter().map(|m| (m - m_bar).powi(2)).sum();
        assert!(
            (m_bar - want_x).abs() < 1e-6,
            "the quadrature: {m_bar} vs {want_x}"
        );
        let seeds = 200u64;
        let (mut sum_x, mut var_sum) = (0.0, 0.0);
        for seed in 1..=seeds {
            let f = field(&params(seed), dt);
            let comps = f.components();
            let w: Vec<f64> = comps.iter().map(|w| c_v(w).powi(2)).collect();
            let total: f64 = w.iter().sum();
            let w: Vec<f64> = w.iter().map(|v| v / total).collect();
            let w_bar = 1.0 / n as f64;
            let x: f64 = comps
                .iter()
                .zip(&w)
                .map(|(c, w)| w * c.direction.cos().powi(2))
                .sum();
            let y: f64 = comps
                .iter()
                .zip(&w)
                .map(|(c, w)| w * c.direction.sin().powi(2))
                .sum();
            assert!((x + y - 1.0).abs() < 1e-12);
            sum_x += x;
            var_sum += w.iter().map(|w| w * w).sum::<f64>() * v_bar
                + w.iter().map(|w| (w - w_bar).powi(2)).sum::<f64>() * spread_m / (n as f64 - 1.0);
        }
        let (mean, sd) = (sum_x / seeds as f64, var_sum.sqrt() / seeds as f64);
        eprintln!(
            "v_x share {mean:.5} vs closed form {want_x:.5} (5 sd {:.1e})",
            5.0 * sd
        );
        assert!(
            (mean - want_x).abs() < 5.0 * sd,
            "{mean} vs {want_x} ± 5·{sd}"
        );
        assert!(5.0 * sd < 0.01, "too few seeds to test anything");
    }

    /// The 6-DOF Froude–Krylov loads: at heading ψ = 0 and y = 0 their surge, heave and
    /// pitch are the vertical plane's loads to round-off and the rest zero in a
    /// long-crested head sea; along a wandering 3-D trajectory with a turning heading,
    /// in a spread sea, they equal an independent direct sum of [`froude_krylov_level`]
    /// over the components with phasors from trigonometry, turned into earth axes.
    #[test]
    fn level_loads_follow_the_hull_heading() {
        let mut a = field(&sea(1.5, 7.0, 30, 3), 0.01);
        let mut b = a.clone();
        for k in 0..200u64 {
            let (x, z) = (1.4 * k as f64 * 0.01, 5.0 + 0.002 * k as f64);
            let plane = a.loads(k, x, z);
            let six = b.loads_level(k, [x, 0.0, z], 0.0);
            let scale = 1e-12 * (1.0 + plane.x.abs() + plane.z.abs() + plane.m.abs());
            assert!(
                (six.force[0] - plane.x).abs() < scale * 100.0,
                "{six:?} {plane:?}"
            );
            assert!((six.force[2] - plane.z).abs() < scale * 100.0);
            assert!((six.moment[1] - plane.m).abs() < scale * 100.0);
            assert!(six.force[1].abs() < scale && six.moment[0] == 0.0);
            assert!(six.moment[2].abs() < scale);
        }
        let p = WaveParams {
            spreading: 3.0,
            heading: 2.0,
            ..sea(1.5, 7.0, 30, 4)
        };
        let mut f = field(&p, 0.01);
        let hull = *f.hull();
        let rg = SEA_WATER_DENSITY * GRAVITY;
        let mut worst = 0.0f64;
        let mut big = 0.0f64;
        for k in 0..1500u64 {
            let t = k as f64 * 0.01;
            let pos = [1.3 * t, 4.0 * (0.05 * t).sin(), 6.0 + 0.5 * (0.1 * t).sin()];
            let psi = 0.3 + 0.02 * t;
            let got = f.loads_level(k, pos, psi);
            let mut h = [0.0; 6];
            for w in f.components() {
                let (cb, sb) = (w.direction.cos(), w.direction.sin());
                let arg = w.omega * t + w.phase - w.k * (cb * pos[0] + sb * pos[1]);
                let mag = rg * w.amplitude * (-w.k * pos[2]).exp();
                let one = froude_krylov_level(
                    &hull,
                    w.k,
                    w.direction - psi,
                    (mag * arg.cos(), mag * arg.sin()),
                );
                for i in 0..6 {
                    h[i] += one[i];
                }
            }
            let (s, c) = psi.sin_cos();
            let want = [
                c * h[0] - s * h[1],
                s * h[0] + c * h[1],
                h[2],
                c * h[3] - s * h[4],
                s * h[3] + c * h[4],
                h[5],
            ];
            for (g, w) in got.values().iter().zip(want) {
                worst = worst.max((g - w).abs());
                big = big.max(w.abs());
            }
        }
        eprintln!("3-D loads vs the direct sum: {worst:.2e} of {big:.2e}");
        assert!(worst < 1e-11 * big, "{worst} vs {big}");
        assert!(big > 1.0);
    }

    #[test]
    fn the_vertical_plane_sample_is_the_full_samples_xz_part() {
        for spreading in [0.0, 3.0] {
            let p = WaveParams {
                spreading,
                ..sea(2.0, 7.0, 40, 5)
            };
            let (mut a, mut b) = (field(&p, 0.001), field(&p, 0.001));
            for kk in 0..300u64 {
                let (x, z) = (1.5 * kk as f64 * 0.001, 4.0 + 0.001 * kk as f64);
                let (full, plane) = (a.sample(kk, [x, 0.0, z]), b.sample_vertical_plane(kk, x, z));
                assert_eq!(full.loads, plane.loads);
                assert_eq!(
                    full.kinematics.pressure_head,
                    plane.kinematics.pressure_head
                );
                let (f, q) = (full.kinematics, plane.kinematics);
                for i in [0, 2] {
                    assert_eq!(f.velocity[i], q.velocity[i]);
                    assert_eq!(f.acceleration[i], q.acceleration[i]);
                    for j in [0, 2] {
                        let d = f.acceleration_gradient[i][j] - q.acceleration_gradient[i][j];
                        assert!(d.abs() < 1e-14, "{i}{j}: {d}");
                    }
                }
                assert_eq!((q.velocity[1], q.acceleration[1]), (0.0, 0.0));
                assert!(q.acceleration_gradient[1].iter().all(|v| *v == 0.0));
            }
        }
    }

    /// A spread sea keeps the long-crested sea's frequencies, amplitudes and phases (the
    /// directions have their own stream), its directions lie within ±π/2 of the heading,
    /// and `spreading = 0` is long-crested exactly: the same loads bit for bit as before
    /// directions existed (every direction the heading).
    #[test]
    fn spreading_changes_only_the_directions() {
        let long = field(&sea(2.0, 8.0, 40, 3), 0.001);
        let spread = field(
            &WaveParams {
                spreading: 3.0,
                ..sea(2.0, 8.0, 40, 3)
            },
            0.001,
        );
        for (a, b) in long.components().iter().zip(spread.components()) {
            assert_eq!(
                (a.omega, a.amplitude, a.phase),
                (b.omega, b.amplitude, b.phase)
            );
            assert_eq!(a.direction, PI);
            assert!((b.direction - PI).abs() <= 0.5 * PI);
        }
        assert!(spread.spread && !long.spread);
        assert!(spread
            .components()
            .iter()
            .any(|w| (w.direction - PI).abs() > 0.1));
    }

    #[test]
    fn every_bad_key_is_named() {
        let bad = |f: fn(&mut WaveParams)| {
            let mut p = sea(1.0, 8.0, 20, 1);
            f(&mut p);
            key_of(p.validate(0.001).unwrap_err())
        };
        assert_eq!(bad(|p| p.hs = -0.1), "ocean.waves.hs");
        assert_eq!(bad(|p| p.hs = f64::NAN), "ocean.waves.hs");
        assert_eq!(bad(|p| p.tp = 0.0), "ocean.waves.tp");
        assert_eq!(bad(|p| p.tp = f64::INFINITY), "ocean.waves.tp");
        assert_eq!(bad(|p| p.tp = 0.009), "ocean.waves.tp");
        assert_eq!(bad(|p| p.heading = f64::NAN), "ocean.waves.heading");
        assert_eq!(bad(|p| p.components = 19), "ocean.waves.components");
        assert_eq!(bad(|p| p.components = 10_001), "ocean.waves.components");
        assert_eq!(bad(|p| p.spreading = -1.0), "ocean.waves.spreading");
        assert_eq!(bad(|p| p.spreading = 1001.0), "ocean.waves.spreading");
        assert_eq!(bad(|p| p.spreading = f64::NAN), "ocean.waves.spreading");
        // Components are only checked when waves are on.
        let calm = WaveParams {
            components: 0,
            ..Default::default()
        };
        calm.validate(0.001).unwrap();
        let hull = HullGeometry {
            length: 1.0,
            diameter: 2.0,
        };
        let e = WaveField::new(&sea(1.0, 8.0, 20, 1), &hull, 0.001).unwrap_err();
        assert_eq!(key_of(e), "vehicle.geometry.diameter");
        let p: WaveParams = toml::from_str("spectrum = \"pm\"\nhs = 1.0").unwrap();
        assert_eq!(p.spectrum, SpectrumKind::Pm);
        assert!(toml::from_str::<WaveParams>("spectrum = \"jonswop\"").is_err());
    }
}
