//! `[navigation]` on a 3-D scenario (SPEC §15 on SPEC §17's twelve channels): the core's
//! [`Navigator3d`] between [`Sensors3d`] and the 3-D controller, its trajectory columns
//! ([`Nav3dSignals`]: `x_nav` … `r_nav`, `P_*`, `nis_*`, `rejected_*`) and its metrics.
//!
//! **Keys.** The vertical run's keys mean the same here: `kind`, `history`,
//! `compensate_latency`, `gate`, `timeout`, `noise.<x z theta u w q>`,
//! `process.<x z theta u w q b_x b_z b_theta b_q>`, `initial.<same>`, with the same
//! "0 = from `[sensors]`" defaults (the channel's √(σ² + quantum²/12), its bias drift
//! σ_b √(2/τ_b), |bias|). The channels and states a 3-D vehicle adds are
//! `[navigation.lateral]` ([`crate::navigation::Lateral`]): `noise.<y phi psi v p r>`,
//! `process.<y phi psi v p r b_y b_phi b_psi b_p b_r>` and `initial.<same>`, declared
//! once here, with the same defaults (the non-sensor process noises those of the vertical
//! states they mirror: y as x, φ and ψ as θ, v as u, p and r as q); a vertical-plane
//! scenario refuses the table under its own key. The vertical filter's keys the 3-D
//! filter has no stage for (`output_tau.*`, `waves.mode = "on"`) are refused
//! when they differ from their defaults, naming the key. `estimate_current` estimates
//! (V_x, V_y, V_z) (earth axes; `process.V_x`, `V_z` and `[navigation.lateral]`'s
//! `process.V_y`, likewise `initial`); `estimate_disturbance` (on by default, as in the
//! vertical plane) the lumped accelerations of all six axes (`process.d_u`, `d_w`, `d_q`
//! and the lateral table's `d_v`, `d_p`, `d_r`).
//!
//! **Loop.** At each sample the readings that arrived (each channel's new sample, stamped
//! with the sample it was taken at: its age is its latency, or 0 with
//! `compensate_latency = false`) are fused, the controller gets the estimate, and the
//! navigator is stepped with the propeller speed and fin angles as they stand at the
//! sample (the actuators' feedback, faults included), held over it: not the commands,
//! which the actuators lag and rate-limit (Controller 1's rudder command at sea swings
//! between its limits within a second while the rudder follows at its rate). A channel a
//! sensor fault silences (its age grows past the sensor's own) gives no new reading.
//! The supervisor judges the estimate and watches the navigator's staleness: each
//! channel's age is the larger of the sensor's and the time since the navigator last
//! accepted one of its readings (a channel whose readings the gate keeps refusing goes
//! stale as a silent one does).

use crate::error::ScenarioError;
use crate::navigation::{
    LateralChannels, LateralMetrics, NavigationConfig, NavigationKind, NavigationMetrics,
    PerChannel, NEES_AFTER,
};
use crate::sensors::{ChannelParams, Sensors3d};
use auvpf_core::math::wrap_angle;
use auvpf_core::navigation::{WaveMode, NOISE_FLOOR};
use auvpf_core::navigation3d::{
    Channel3d, Entry3d, Nav3dSignals, Navigator3d, Navigator3dParams, Reading3d,
};
use auvpf_core::remus100_6dof::{Fins, Remus100SixDof};
use auvpf_core::signal::Signals;
use auvpf_core::state3d::State3d;

/// χ²₁₂ 2.5 % and 97.5 % points: the 95 % band of the NEES of the twelve vehicle states.
pub const CHI2_12_BAND: (f64, f64) = (4.403_788_506_981_6, 23.336_664_158_645_34);

/// Where each of [`State3d::NAMES`] is among the vertical filter's six, if it is one.
const VERTICAL: [Option<usize>; 12] = [
    Some(0),
    None,
    Some(1),
    None,
    Some(2),
    None,
    Some(3),
    None,
    Some(4),
    None,
    Some(5),
    None,
];

/// Where each of [`State3d::NAMES`] is among the lateral six, if it is one.
const LATERAL: [Option<usize>; 12] = [
    None,
    Some(0),
    None,
    Some(1),
    None,
    Some(2),
    None,
    Some(3),
    None,
    Some(4),
    None,
    Some(5),
];

/// Refuses a `[navigation]` key the 3-D filter has no state or stage for, when it is not
/// its default.
fn refuse_vertical_only(config: &NavigationConfig) -> Result<(), ScenarioError> {
    let (f, d) = (&config.filter, &NavigationConfig::default().filter);
    let refuse = |key: &str| {
        Err(ScenarioError::invalid(
            format!("navigation.{key}"),
            "the 3-D navigator has no such state or stage (SPEC §17): remove it for \
             remus100-6dof",
        ))
    };
    for (i, name) in auvpf_core::state::State::NAMES.iter().enumerate() {
        if f.output_tau.values()[i] != d.output_tau.values()[i] {
            return refuse(&format!("output_tau.{name}"));
        }
    }
    if f.waves.mode == WaveMode::On {
        return refuse("waves.mode");
    }
    Ok(())
}

/// The white noise of one reading of channel `p`: √(σ² + quantum²/12), at least
/// [`NOISE_FLOOR`] (as the vertical run's).
fn reading_sd(p: &ChannelParams) -> f64 {
    (p.noise_sd * p.noise_sd + p.quantum * p.quantum / 12.0)
        .sqrt()
        .max(NOISE_FLOOR)
}

/// `config`'s core parameters for a 3-D run of sample time `sample_time` s on the
/// nominal model `vehicle` with sensor channels `channels` ([`State3d::NAMES`] order;
/// ideal ones without sensors), and the history length.
pub fn resolve(
    config: &NavigationConfig,
    sample_time: f64,
    vehicle: &Remus100SixDof,
    channels: &[ChannelParams; 12],
) -> Result<(Navigator3dParams, usize), ScenarioError> {
    refuse_vertical_only(config)?;
    let f = &config.filter;
    let lateral = config.lateral.unwrap_or_default();
    let mut p = Navigator3dParams::typical(sample_time, *vehicle);
    p.gate = f.gate;
    p.timeout = f.timeout;
    p.reacquire = f.reacquire;
    let (vn, vp, vi) = (f.noise.values(), f.process.values(), f.initial.values());
    let (ln, lp, li) = (lateral.noise.values(), lateral.process, lateral.initial);
    let lp_states = [lp.y, lp.phi, lp.psi, lp.v, lp.p, lp.r];
    let li_states = [li.y, li.phi, li.psi, li.v, li.p, li.r];
    // The vertical keys' bias indices (b_x, b_z, b_theta, b_q) in StateSd's order.
    let vertical_bias = |i: usize| match i {
        0 => Some(9),
        1 => Some(10),
        2 => Some(11),
        5 => Some(12),
        _ => None,
    };
    let lateral_bias = |i: usize| match i {
        0 => Some((lp.b_y, li.b_y)),
        1 => Some((lp.b_phi, li.b_phi)),
        2 => Some((lp.b_psi, li.b_psi)),
        4 => Some((lp.b_p, li.b_p)),
        5 => Some((lp.b_r, li.b_r)),
        _ => None,
    };
    for c in Channel3d::ALL {
        let ch = c as usize;
        let sensor = &channels[ch];
        let (noise, process, initial, bias) = match (VERTICAL[ch], LATERAL[ch]) {
            (Some(i), _) => (
                vn[i],
                vp[i],
                vi[i],
                vertical_bias(i).map(|b| (vp[b], vi[b])),
            ),
            (None, Some(i)) => (ln[i], lp_states[i], li_states[i], lateral_bias(i)),
            (None, None) => unreachable!("every channel is vertical or lateral"),
        };
        let noise = if noise == 0.0 {
            reading_sd(sensor)
        } else {
            noise
        };
        p.noise[ch] = noise;
        p.process[ch] = process;
        p.initial[ch] = if initial == 0.0 { noise } else { initial };
        if let (Some((walk, b0)), Some(b)) = (bias, bias_index(c)) {
            p.process[b] = if walk == 0.0 && sensor.bias_sd > 0.0 {
                sensor.bias_sd * (2.0 / sensor.bias_tau).sqrt()
            } else {
                walk
            };
            p.initial[b] = if b0 == 0.0 { sensor.bias.abs() } else { b0 };
        }
    }
    if f.estimate_disturbance {
        p.process[24..].copy_from_slice(&[vp[6], lp.d_v, vp[7], lp.d_p, vp[8], lp.d_r]);
        p.initial[24..].copy_from_slice(&[vi[6], li.d_v, vi[7], li.d_p, vi[8], li.d_r]);
    }
    if f.estimate_current {
        p.process[21..24].copy_from_slice(&[vp[13], lp.v_y, vp[14]]);
        p.initial[21..24].copy_from_slice(&[vi[13], li.v_y, vi[14]]);
    }
    p.validate().map_err(|e| {
        let text = e.to_string();
        let key = lateral_key(e.key);
        // The message names the core's key: name the scenario's instead.
        ScenarioError::invalid(&key, text.replace(e.key, &key))
    })?;
    let latency = |c: &ChannelParams| (c.latency / sample_time).round() as u32;
    let (worst, channel) = Channel3d::ALL
        .iter()
        .map(|c| (latency(&channels[*c as usize]), c.name()))
        .max()
        .unwrap_or((0, "x"));
    Ok((p, config.history_length(worst, channel)?))
}

/// The state index of channel `c`'s bias in the core's state vector.
fn bias_index(c: Channel3d) -> Option<usize> {
    let i = c as usize;
    match i {
        0..=5 => Some(12 + i),
        6..=8 => None,
        _ => Some(12 + i - 3),
    }
}

/// The scenario key of a core key: the lateral ones live in `navigation.lateral`.
fn lateral_key(core: &str) -> String {
    let Some((table, name)) = core
        .strip_prefix("navigation.")
        .and_then(|k| k.split_once('.'))
    else {
        return core.to_string();
    };
    let lateral = matches!(
        name.trim_start_matches("b_"),
        "y" | "phi" | "psi" | "v" | "p" | "r" | "V_y" | "d_v" | "d_p" | "d_r"
    );
    if lateral {
        format!("navigation.lateral.{table}.{name}")
    } else {
        core.to_string()
    }
}

/// The 3-D navigator in the loop: what the controller sees, and the statistics.
#[derive(Debug)]
pub struct InTheLoop3d {
    nav: Option<Navigator3d<Vec<Entry3d>>>,
    compensate: bool,
    sample_time: f64,
    stats: Stats,
    row: Nav3dSignals,
}

/// Trajectory columns when navigation is on: the names of the core's [`Nav3dSignals`].
pub fn columns() -> impl Iterator<Item = &'static &'static str> {
    Nav3dSignals::SIGNALS.iter().map(|s| &s.name)
}

impl InTheLoop3d {
    /// `config` for a 3-D run (validates; allocates the history once). `channels`: the
    /// sensors' channel parameters ([`Sensors3d::channel_params`]; the ideal ones
    /// without sensors).
    pub fn new(
        config: &NavigationConfig,
        sample_time: f64,
        vehicle: &Remus100SixDof,
        channels: &[ChannelParams; 12],
    ) -> Result<Self, ScenarioError> {
        let nav = match config.kind {
            NavigationKind::None => {
                if config.lateral.is_some() {
                    return Err(ScenarioError::invalid(
                        "navigation.lateral",
                        "tunes the 3-D navigator, which `navigation.kind = \"none\"` does not run",
                    ));
                }
                None
            }
            NavigationKind::Truth => {
                return Err(ScenarioError::invalid(
                    "navigation.kind",
                    "`truth` (the floor an estimator is measured against) is the vertical \
                     plane's: a 6-DOF vehicle has `none` or `ekf`",
                ))
            }
            NavigationKind::Ekf => {
                let (params, history) = resolve(config, sample_time, vehicle, channels)?;
                Some(Navigator3d::new(params, vec![Entry3d::EMPTY; history])?)
            }
        };
        Ok(Self {
            nav,
            compensate: config.compensate_latency,
            sample_time,
            stats: Stats::default(),
            row: Nav3dSignals::default(),
        })
    }

    /// Whether the estimator runs.
    pub fn is_on(&self) -> bool {
        self.nav.is_some()
    }

    /// What the controller gets at sample `k`: the `measured` state, or the estimate
    /// after fusing the readings that arrived (`arrivals`: per channel the sample the
    /// newest reading was taken at when it is new now). `truth` only feeds the
    /// statistics.
    pub fn see(
        &mut self,
        k: u64,
        truth: &State3d,
        measured: &State3d,
        arrivals: &[Option<u64>; 12],
    ) -> State3d {
        let Some(nav) = &mut self.nav else {
            return *measured;
        };
        if k == 0 {
            // The readings of sample 0 start the filter; they are not fused again.
            nav.reset(measured).expect("sensor readings are finite");
        } else {
            let values = measured.values();
            for (c, stamp) in Channel3d::ALL.iter().zip(arrivals) {
                let Some(stamp) = stamp.filter(|&s| s > 0) else {
                    continue;
                };
                let age = if self.compensate { k - stamp } else { 0 };
                // A reading older than the history is counted (`dropped`) and left out.
                let _ = nav.update(Reading3d {
                    channel: *c,
                    value: values[*c as usize],
                    age: age as u32,
                });
            }
        }
        let estimate = nav.estimate();
        let t = k as f64 * self.sample_time;
        self.stats.push(t, nav, truth, &estimate, measured);
        self.row = nav.telemetry().signals();
        estimate
    }

    /// The channel ages the supervisor is to watch: per channel the larger of the
    /// sensor's `ages` and the time since the navigator last accepted a reading of it
    /// (s, [`State3d::NAMES`] order); `ages` themselves without the navigator.
    pub fn ages(&self, ages: &[f64; 12]) -> [f64; 12] {
        match &self.nav {
            None => *ages,
            Some(nav) => {
                let c = &nav.telemetry().channels;
                core::array::from_fn(|i| ages[i].max(c[i].silent))
            }
        }
    }

    /// The propeller and fins the vehicle applies until the next sample.
    pub fn applied(&mut self, fins: &Fins, measured: &State3d) {
        if let Some(nav) = &mut self.nav {
            if nav.step(fins).is_err() {
                // Only inputs or states far outside any vehicle's range get here: start
                // again from the readings rather than stop.
                self.stats.resets += 1;
                let _ = nav.reset(measured);
            }
        }
    }

    /// The signals ([`columns`]) at the last [`InTheLoop3d::see`], navigation on.
    pub fn row(&self) -> Option<&Nav3dSignals> {
        self.nav.as_ref().map(|_| &self.row)
    }

    /// The navigation metrics of the run, when the estimator ran.
    pub fn finish(&self) -> Option<NavigationMetrics> {
        let nav = self.nav.as_ref()?;
        Some(self.stats.finish(nav))
    }
}

#[derive(Debug, Default)]
struct Stats {
    samples: u64,
    se: [f64; 12],
    raw_se: [f64; 12],
    nees_samples: u64,
    nees_in_band: u64,
    nees_sum: f64,
    nis_sum: [f64; 12],
    nis_count: [u64; 12],
    resets: u64,
}

impl Stats {
    fn push(
        &mut self,
        t: f64,
        nav: &Navigator3d<Vec<Entry3d>>,
        truth: &State3d,
        estimate: &State3d,
        measured: &State3d,
    ) {
        let (tv, ev, mv) = (truth.values(), estimate.values(), measured.values());
        for i in 0..12 {
            let (mut e, mut r) = (ev[i] - tv[i], mv[i] - tv[i]);
            if (3..6).contains(&i) {
                (e, r) = (wrap_angle(e), wrap_angle(r));
            }
            self.se[i] += e * e;
            self.raw_se[i] += r * r;
        }
        self.samples += 1;
        if t >= NEES_AFTER {
            if let Some(nees) = nav.nees(truth) {
                self.nees_samples += 1;
                self.nees_sum += nees;
                if (CHI2_12_BAND.0..=CHI2_12_BAND.1).contains(&nees) {
                    self.nees_in_band += 1;
                }
            }
        }
        for (i, c) in nav.telemetry().channels.iter().enumerate() {
            if c.gated_now {
                self.nis_sum[i] += c.nis;
                self.nis_count[i] += 1;
            }
        }
    }

    fn finish(&self, nav: &Navigator3d<Vec<Entry3d>>) -> NavigationMetrics {
        let t = nav.telemetry();
        let n = self.samples.max(1) as f64;
        let rms: [f64; 12] = self.se.map(|s| (s / n).sqrt());
        let raw: [f64; 12] = self.raw_se.map(|s| (s / n).sqrt());
        let nis: [Option<f64>; 12] = core::array::from_fn(|i| {
            (self.nis_count[i] > 0).then(|| self.nis_sum[i] / self.nis_count[i] as f64)
        });
        let count = |f: fn(&auvpf_core::navigation::ChannelTelemetry) -> u64| -> [u64; 12] {
            core::array::from_fn(|i| f(&t.channels[i]))
        };
        let (accepted, rejected, dropped) = (
            count(|c| c.accepted),
            count(|c| c.rejected),
            count(|c| c.dropped),
        );
        let vertical = |v: &[f64; 12]| PerChannel::from_values(pick(v, &VERTICAL));
        let nees = self.nees_samples as f64;
        NavigationMetrics {
            rms: vertical(&rms),
            // No output stage in 3-D: the controller gets the filter's own estimate.
            filter_rms: vertical(&rms),
            raw_rms: vertical(&raw),
            nees_in_band: (self.nees_samples > 0).then(|| self.nees_in_band as f64 / nees),
            nees_mean: (self.nees_samples > 0).then(|| self.nees_sum / nees),
            nis_mean: PerChannel::from_values(pick(&nis, &VERTICAL)),
            accepted: PerChannel::from_values(pick(&accepted, &VERTICAL)),
            rejected: PerChannel::from_values(pick(&rejected, &VERTICAL)),
            reacquired: PerChannel::default(),
            dropped: PerChannel::from_values(pick(&dropped, &VERTICAL)),
            resets: self.resets,
            lateral: Some(LateralMetrics {
                rms: LateralChannels::from_values(pick(&rms, &LATERAL)),
                raw_rms: LateralChannels::from_values(pick(&raw, &LATERAL)),
                nis_mean: LateralChannels::from_values(pick(&nis, &LATERAL)),
                accepted: LateralChannels::from_values(pick(&accepted, &LATERAL)),
                rejected: LateralChannels::from_values(pick(&rejected, &LATERAL)),
                dropped: LateralChannels::from_values(pick(&dropped, &LATERAL)),
            }),
        }
    }
}

/// The six values of `v` that `at` places (in their order there).
fn pick<T: Copy + Default>(v: &[T; 12], at: &[Option<usize>; 12]) -> [T; 6] {
    let mut out = [T::default(); 6];
    for (x, a) in v.iter().zip(at) {
        if let Some(i) = a {
            out[*i] = *x;
        }
    }
    out
}

/// The navigation of a 3-D scenario's sensors: their channel parameters (ideal without
/// sensors).
pub fn channels(sensors: Option<&Sensors3d>) -> [ChannelParams; 12] {
    sensors.map_or([ChannelParams::IDEAL; 12], Sensors3d::channel_params)
}
