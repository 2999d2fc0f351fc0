//! Run metrics, accumulated from every sample (not only the recorded ones).

use serde::{Deserialize, Serialize};

/// Half-width of the band used for settling times, m.
pub const SETTLING_BAND: f64 = 0.05;
/// Start of the window for the ESO estimation RMS, s.
pub const ESO_WINDOW_START: f64 = 5.0;

/// Statistics of one error signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SignalMetrics {
    /// ∫|e| dt over the run (rectangle rule, unit·s).
    pub iae: f64,
    /// RMS over the run.
    pub rms: f64,
    /// max |e| over the run.
    pub max_abs: f64,
    /// RMS over the steady window (None if the window is empty): t ≥ `steady_after`, and
    /// on step paths at least `steady_after` s after the step too (see
    /// [`MetricsAccumulator::push`]).
    pub steady_rms: Option<f64>,
    /// max |e| over the steady window.
    pub steady_max_abs: Option<f64>,
}

/// RMS of true − estimated uncertainty for t ≥ 5 s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EsoRms {
    /// d_u − d̂_u, m/s².
    pub d_u: f64,
    /// d_w − d̂_w, m/s².
    pub d_w: f64,
    /// d_q − d̂_q, rad/s².
    pub d_q: f64,
    /// d_v − d̂_v, rad/s.
    pub d_v: f64,
}

/// All metrics of a run (`summary.json` → `metrics`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Cross-track error z_e, m.
    pub z_e: SignalMetrics,
    /// Along-track error x_e, m.
    pub x_e: SignalMetrics,
    /// v_e − v_LOS, rad.
    pub v_e_los: SignalMetrics,
    /// u − u_d, m/s.
    pub u_err: SignalMetrics,
    /// Time from which |z_e| ≤ 0.05 m until the end, s (None: never settles).
    pub settling_time_z_e: Option<f64>,
    /// Step path only: settling time of z_e before the step is reached, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settling_time_z_e_pre_step: Option<f64>,
    /// Step path only: settling time of z_e after the target passes the step, s from the step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settling_time_z_e_post_step: Option<f64>,
    /// ∫|F_u| dt of the applied input, N·s.
    #[serde(rename = "effort_F_u")]
    pub effort_f_u: f64,
    /// ∫|F_q| dt of the applied input, N·m·s.
    #[serde(rename = "effort_F_q")]
    pub effort_f_q: f64,
    /// Share of samples whose |F_u_cmd| exceeded the limit.
    #[serde(rename = "saturation_F_u")]
    pub saturation_f_u: f64,
    /// Share of samples whose |F_q_cmd| exceeded the limit.
    #[serde(rename = "saturation_F_q")]
    pub saturation_f_q: f64,
    /// Σ|ΔF_u| of the applied input, N.
    #[serde(rename = "tv_F_u")]
    pub tv_f_u: f64,
    /// Σ|ΔF_q| of the applied input, N·m.
    #[serde(rename = "tv_F_q")]
    pub tv_f_q: f64,
    /// ESO estimation RMS (controllers with observers only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eso_rms: Option<EsoRms>,
    /// Vehicle with stern planes only: share of samples with the fin command at its
    /// limit ±δ_max.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub saturation_delta: Option<f64>,
    /// Vehicle with stern planes only: ∫|δ| dt of the fin angle, rad·s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort_delta: Option<f64>,
    /// Vehicle with stern planes only: Σ|Δδ| of the fin angle, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tv_delta: Option<f64>,
    /// Navigation on only: the estimator against the truth (SPEC §15).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<crate::navigation::NavigationMetrics>,
    /// 3-D runs only (SPEC §17): the horizontal plane and the 3-D distance to the path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub three_d: Option<Metrics3d>,
}

/// The metrics of a 3-D run beyond the vertical plane's (`summary.json` →
/// `metrics.three_d`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Metrics3d {
    /// The 3-D cross-track distance √(y_e² + z_e²), m.
    pub cross_track: SignalMetrics,
    /// Cross-track error to starboard y_e, m.
    pub y_e: SignalMetrics,
    /// Horizontal course error against the LOS χ_e − χ_LOS (wrapped), rad.
    pub chi_e_los: SignalMetrics,
    /// Roll φ, rad (unactuated: the propeller torque's steady roll shows here).
    pub roll: SignalMetrics,
    /// Share of samples with the rudder command at its limit ±δ_r,max.
    pub saturation_delta_r: f64,
}

/// Accumulates [`Metrics3d`] sample by sample (steady window t ≥ `steady_after`).
#[derive(Debug, Clone, Default)]
pub struct Metrics3dAccumulator {
    dt: f64,
    steady_after: f64,
    cross_track: SignalAcc,
    y_e: SignalAcc,
    chi_e_los: SignalAcc,
    roll: SignalAcc,
    n: u64,
    /// Samples in the steady window.
    steady_n: u64,
    rudder_at_limit: u64,
}

impl Metrics3dAccumulator {
    /// For sample period `dt` s and the steady window from `steady_after` s.
    pub fn new(dt: f64, steady_after: f64) -> Self {
        Self {
            dt,
            steady_after,
            ..Self::default()
        }
    }

    /// One sample at `t` s: y_e, z_e (m), χ_e − χ_LOS, φ (rad), whether the rudder
    /// command is at its limit.
    pub fn push(
        &mut self,
        t: f64,
        y_e: f64,
        z_e: f64,
        chi_e_los: f64,
        phi: f64,
        rudder_at_limit: bool,
    ) {
        let steady = t >= self.steady_after;
        self.cross_track
            .push::<true>(crate::elementary::hypot(y_e, z_e), steady);
        self.y_e.push::<true>(y_e, steady);
        self.chi_e_los.push::<true>(chi_e_los, steady);
        self.roll.push::<true>(phi, steady);
        self.n += 1;
        self.steady_n += u64::from(steady);
        self.rudder_at_limit += u64::from(rudder_at_limit);
    }

    /// The metrics so far.
    pub fn finish(&self) -> Metrics3d {
        Metrics3d {
            cross_track: self.cross_track.finish(self.dt, self.n, self.steady_n),
            y_e: self.y_e.finish(self.dt, self.n, self.steady_n),
            chi_e_los: self.chi_e_los.finish(self.dt, self.n, self.steady_n),
            roll: self.roll.finish(self.dt, self.n, self.steady_n),
            saturation_delta_r: self.rudder_at_limit as f64 / self.n.max(1) as f64,
        }
    }
}

impl Metrics {
    /// Flat `(name, value)` list of every scalar metric, `z_e.rms` style; None as NaN.
    pub fn scalars(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let signals = |out: &mut Vec<(String, f64)>, list: &[(&str, &SignalMetrics)]| {
            for (name, m) in list {
                out.push((format!("{name}.iae"), m.iae));
                out.push((format!("{name}.rms"), m.rms));
                out.push((format!("{name}.max_abs"), m.max_abs));
                out.push((format!("{name}.steady_rms"), opt(m.steady_rms)));
                out.push((format!("{name}.steady_max_abs"), opt(m.steady_max_abs)));
            }
        };
        if let Some(d) = &self.three_d {
            // A 3-D run leads with its 3-D distance to the path (SPEC §17).
            signals(
                &mut out,
                &[
                    ("cross_track", &d.cross_track),
                    ("y_e", &d.y_e),
                    ("chi_e_los", &d.chi_e_los),
                    ("roll", &d.roll),
                ],
            );
            out.push(("saturation_delta_r".into(), d.saturation_delta_r));
        }
        signals(
            &mut out,
            &[
                ("z_e", &self.z_e),
                ("x_e", &self.x_e),
                ("v_e_los", &self.v_e_los),
                ("u_err", &self.u_err),
            ],
        );
        out.push(("settling_time_z_e".into(), opt(self.settling_time_z_e)));
        if self.settling_time_z_e_pre_step.is_some() || self.settling_time_z_e_post_step.is_some() {
            out.push((
                "settling_time_z_e_pre_step".into(),
                opt(self.settling_time_z_e_pre_step),
            ));
            out.push((
                "settling_time_z_e_post_step".into(),
                opt(self.settling_time_z_e_post_step),
            ));
        }
        for (k, v) in [
            ("effort_F_u", self.effort_f_u),
            ("effort_F_q", self.effort_f_q),
            ("saturation_F_u", self.saturation_f_u),
            ("saturation_F_q", self.saturation_f_q),
            ("tv_F_u", self.tv_f_u),
            ("tv_F_q", self.tv_f_q),
        ] {
            out.push((k.into(), v));
        }
        if let Some(e) = &self.eso_rms {
            for (k, v) in [
                ("d_u", e.d_u),
                ("d_w", e.d_w),
                ("d_q", e.d_q),
                ("d_v", e.d_v),
            ] {
                out.push((format!("eso_rms.{k}"), v));
            }
        }
        for (k, v) in [
            ("saturation_delta", self.saturation_delta),
            ("effort_delta", self.effort_delta),
            ("tv_delta", self.tv_delta),
        ] {
            if let Some(v) = v {
                out.push((k.into(), v));
            }
        }
        if let Some(n) = &self.navigation {
            out.extend(n.scalars());
        }
        out
    }
}

/// A sum of non-negative terms that does not overflow while the true sum is representable.
///
/// Terms are added to a plain `f64` sum, which gives exactly the usual rounding. Only when
/// that sum would overflow (a signal near ±1e308, e.g. `--set path.z_after=1e300`) does the
/// accumulator switch to a copy scaled by 2⁻⁵¹² (exact: a power of two), so the result is
/// finite whenever the true sum is. A NaN term makes the sum NaN. After the switch the
/// plain sum is held at +∞, so the common case costs one comparison more than `+=`.
#[derive(Debug, Clone, Copy, Default)]
struct SafeSum {
    plain: f64,
    /// Σ term · 2⁻⁵¹², used once `plain` is +∞.
    scaled: f64,
}

/// 2⁻⁵¹²: the factor of [`SafeSum`]'s scaled representation.
const SUM_SCALE: f64 = 7.458340731200207e-155;

/// Below this bound on every term's magnitude (and on the sample period) no plain sum of
/// an accumulator can overflow, in as many samples as a `u64` counts: Σ e² < 2⁶⁴ ·
/// 1e200 ≈ 1.8e219. While every sample of a run is that small the sums skip their
/// overflow checks ([`MetricsAccumulator::push`]): the plain sums are the same adds.
const SMALL: f64 = 1e100;

impl SafeSum {
    /// Adds `term`; `CHECKED = false` only where no overflow can happen (see [`SMALL`]):
    /// the plain add alone, the same bits as the checked add then.
    #[inline(always)]
    fn add<const CHECKED: bool>(&mut self, term: f64) {
        if !CHECKED {
            self.plain += term;
            return;
        }
        let next = self.plain + term;
        if next < f64::INFINITY {
            self.plain = next;
        } else {
            self.add_slow(term * SUM_SCALE);
        }
    }

    /// Adds an already scaled term, switching to the scaled sum first if needed.
    #[cold]
    fn add_slow(&mut self, scaled_term: f64) {
        if self.plain < f64::INFINITY {
            self.scaled = self.plain * SUM_SCALE;
            self.plain = f64::INFINITY;
        }
        self.scaled += scaled_term;
    }

    /// Adds |a − b|, also when that difference overflows although a and b are finite.
    #[inline(always)]
    fn add_abs_diff<const CHECKED: bool>(&mut self, a: f64, b: f64) {
        let d = (a - b).abs();
        if !CHECKED {
            self.plain += d;
            return;
        }
        if d < f64::INFINITY {
            self.add::<true>(d);
        } else {
            self.add_slow((a * SUM_SCALE - b * SUM_SCALE).abs());
        }
    }

    /// The sum times `factor` (the sample period for integrals); infinite only if the true
    /// value exceeds `f64::MAX`.
    fn times(&self, factor: f64) -> f64 {
        if self.plain < f64::INFINITY {
            self.plain * factor
        } else {
            self.scaled * factor / SUM_SCALE
        }
    }
}

/// Σ e², kept without overflow: a plain sum while it is finite (the usual rounding), else
/// the scaled form Σ e² = scale²·ssq with scale = the largest |e| so far (LAPACK's `dnrm2`
/// update), so that the RMS, which never exceeds max |e|, is always finite for finite e.
/// After the switch the plain sum is held at +∞ (one comparison in the common case).
#[derive(Debug, Clone, Copy, Default)]
struct SumSq {
    plain: f64,
    /// The scale of the scaled form, once `plain` is +∞.
    scale: f64,
    /// Σ (e/scale)², once `plain` is +∞.
    ssq: f64,
}

impl SumSq {
    /// Adds e²; `CHECKED = false` as for [`SafeSum::add`].
    #[inline(always)]
    fn add<const CHECKED: bool>(&mut self, e: f64) {
        if !CHECKED {
            self.plain += e * e;
            return;
        }
        let next = self.plain + e * e;
        if next < f64::INFINITY {
            self.plain = next;
        } else {
            self.add_slow(e);
        }
    }

    #[cold]
    fn add_slow(&mut self, e: f64) {
        if self.plain < f64::INFINITY {
            // Switch: the old (finite) sum as scale²·ssq with scale = its square root.
            let old = self.plain.sqrt();
            (self.scale, self.ssq) = (old, if old > 0.0 { 1.0 } else { 0.0 });
            self.plain = f64::INFINITY;
        }
        let a = e.abs();
        if a.is_nan() {
            self.ssq = f64::NAN;
        } else if a > self.scale {
            self.ssq = 1.0 + self.ssq * (self.scale / a) * (self.scale / a);
            self.scale = a;
        } else if a > 0.0 {
            self.ssq += (a / self.scale) * (a / self.scale);
        }
    }

    /// √(Σ e² / n) (0 for n = 0).
    fn rms(&self, n: u64) -> f64 {
        let n = n.max(1) as f64;
        if self.plain < f64::INFINITY {
            (self.plain / n).sqrt()
        } else {
            self.scale * (self.ssq / n).sqrt()
        }
    }
}

/// `m.max(a)` for a running maximum `m` that is never NaN (it starts at 0 and only this
/// raises it): a NaN `a` leaves `m` as `f64::max` does, and since `a` = |e| is never −0
/// the result is the same bits, in one compare-and-select instead of `f64::max`'s NaN
/// fix-up of both operands (eight of them a sample).
#[inline(always)]
fn raise(m: f64, a: f64) -> f64 {
    if a > m {
        a
    } else {
        m
    }
}

/// One signal's sums and maxima. The sample counts (all of them, and the steady ones)
/// are the same for every signal of an accumulator: it keeps them once and gives them
/// to [`SignalAcc::finish`].
#[derive(Debug, Clone, Default)]
struct SignalAcc {
    sum_abs: SafeSum,
    sum_sq: SumSq,
    max_abs: f64,
    steady_sum_sq: SumSq,
    steady_max_abs: f64,
}

impl SignalAcc {
    /// One sample; `CHECKED = false` only when |e| < [`SMALL`] and every earlier one was.
    #[inline(always)]
    fn push<const CHECKED: bool>(&mut self, e: f64, steady: bool) {
        let a = e.abs();
        self.sum_abs.add::<CHECKED>(a);
        self.sum_sq.add::<CHECKED>(e);
        self.max_abs = raise(self.max_abs, a);
        if steady {
            self.steady_sum_sq.add::<CHECKED>(e);
            self.steady_max_abs = raise(self.steady_max_abs, a);
        }
    }

    /// The statistics of `n` samples pushed, `steady_n` of them steady, period `dt` s.
    fn finish(&self, dt: f64, n: u64, steady_n: u64) -> SignalMetrics {
        let steady = steady_n > 0;
        SignalMetrics {
            iae: self.sum_abs.times(dt),
            rms: self.sum_sq.rms(n),
            max_abs: self.max_abs,
            steady_rms: steady.then(|| self.steady_sum_sq.rms(steady_n)),
            steady_max_abs: steady.then_some(self.steady_max_abs),
        }
    }
}

/// Settling time within a window: the first sample time after the last one outside
/// the band (the window start if never outside, None if the last sample is outside).
#[derive(Debug, Clone, Default)]
struct Settling {
    start: f64,
    last_outside: Option<f64>,
    last_inside: bool,
    seen: bool,
}

impl Settling {
    fn push(&mut self, t: f64, e: f64) {
        if !self.seen {
            self.start = t;
            self.seen = true;
        }
        let inside = e.abs() <= SETTLING_BAND;
        if !inside {
            self.last_outside = Some(t);
        }
        self.last_inside = inside;
    }

    fn finish(&self, dt: f64) -> Option<f64> {
        if !self.seen || !self.last_inside {
            return None;
        }
        Some(self.last_outside.map_or(self.start, |t| t + dt))
    }
}

/// One sample, as the metrics see it.
#[derive(Debug, Clone, Copy, Default)]
pub struct MetricSample {
    /// t_k, s.
    pub t: f64,
    /// z_e, m.
    pub z_e: f64,
    /// x_e, m.
    pub x_e: f64,
    /// v_e − v_LOS (wrapped), rad.
    pub v_e_los: f64,
    /// u − u_d, m/s.
    pub u_err: f64,
    /// Commanded inputs (N, N·m).
    pub cmd: (f64, f64),
    /// Applied inputs (N, N·m).
    pub applied: (f64, f64),
    /// True − estimated (d_u, d_w, d_q, d_v), if the controller estimates them.
    pub eso_error: Option<[f64; 4]>,
    /// Whether the virtual target has passed the step of a step path.
    pub past_step: Option<bool>,
    /// On a vehicle with actuators, what the allocation clipped and the stern plane.
    pub actuators: Option<ActuatorSample>,
}

impl MetricSample {
    /// Σ of the magnitudes of every value the sums add up (a NaN or ±∞ makes it so):
    /// below [`SMALL`] each of them is.
    #[inline(always)]
    fn magnitude(&self) -> f64 {
        let mut m = self.z_e.abs()
            + self.x_e.abs()
            + self.v_e_los.abs()
            + self.u_err.abs()
            + self.applied.0.abs()
            + self.applied.1.abs();
        if let Some(e) = self.eso_error {
            m += e[0].abs() + e[1].abs() + e[2].abs() + e[3].abs();
        }
        if let Some(a) = &self.actuators {
            m += a.delta.abs();
        }
        m
    }
}

/// A vehicle's propeller and stern plane at one sample, as the metrics see them.
#[derive(Debug, Clone, Copy, Default)]
pub struct ActuatorSample {
    /// Whether the propeller command sits at ±n_max (the surge force was clipped).
    pub n_clipped: bool,
    /// Whether the fin command sits at ±δ_max (the pitch torque was clipped).
    pub delta_clipped: bool,
    /// The fin angle δ, rad.
    pub delta: f64,
}

/// Streaming metrics accumulator.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    dt: f64,
    steady_after: f64,
    limits: (f64, f64),
    z_e: SignalAcc,
    x_e: SignalAcc,
    v_e_los: SignalAcc,
    u_err: SignalAcc,
    settling: Settling,
    pre_step: Settling,
    post_step: Settling,
    step_time: Option<f64>,
    n: u64,
    /// Samples in the steady window.
    steady_n: u64,
    effort: (SafeSum, SafeSum),
    saturated: (u64, u64),
    tv: (SafeSum, SafeSum),
    last_applied: Option<(f64, f64)>,
    eso_n: u64,
    eso_sq: [SumSq; 4],
    has_eso: bool,
    /// Samples with the fin command at its limit, ∫|δ| dt, Σ|Δδ| and the last δ.
    fin: Option<(u64, SafeSum, SafeSum, Option<f64>)>,
    /// Whether the sample period and every sample so far were below [`SMALL`], so that
    /// no sum can overflow yet and [`MetricsAccumulator::push`] may add without checks.
    small: bool,
}

impl MetricsAccumulator {
    /// For sample period `dt` s, steady window from `steady_after` s, limits (N, N·m).
    pub fn new(dt: f64, steady_after: f64, limits: (f64, f64), has_eso: bool) -> Self {
        Self {
            dt,
            steady_after,
            limits,
            z_e: SignalAcc::default(),
            x_e: SignalAcc::default(),
            v_e_los: SignalAcc::default(),
            u_err: SignalAcc::default(),
            settling: Settling::default(),
            pre_step: Settling::default(),
            post_step: Settling::default(),
            step_time: None,
            n: 0,
            steady_n: 0,
            effort: (SafeSum::default(), SafeSum::default()),
            saturated: (0, 0),
            tv: (SafeSum::default(), SafeSum::default()),
            last_applied: None,
            eso_n: 0,
            eso_sq: [SumSq::default(); 4],
            has_eso,
            fin: None,
            small: dt.abs() < SMALL,
        }
    }

    /// Adds one sample.
    ///
    /// The steady window holds the samples at least `steady_after` s after the last change
    /// of the reference: the start of the run and, on a step path, the moment the virtual
    /// target passes the step. Without a step that is t ≥ `steady_after`; on `nominal` (step
    /// at ≈ 75 s, `steady_after` = 50 s) it is 50 s ≤ t < 75 s and t ≥ 125 s, so that the
    /// step's own transient never counts as steady-state error.
    ///
    /// Inlined always: as a call the run loop built the whole sample in memory for it.
    #[inline(always)]
    pub fn push(&mut self, s: &MetricSample) {
        if s.past_step == Some(true) {
            self.step_time.get_or_insert(s.t);
        }
        let since_change = match (s.past_step, self.step_time) {
            (Some(true), Some(t_step)) => s.t - t_step,
            _ => s.t,
        };
        let steady = since_change >= self.steady_after;
        // The same adds either way; without the overflow checks while every sample (and
        // the period) stays below `SMALL`, where no sum can overflow. The first larger
        // sample switches the run to the checked adds for good.
        self.small &= s.magnitude() < SMALL;
        if self.small {
            self.push_sums::<false>(s, steady);
        } else {
            self.push_checked(*s, steady);
        }
    }

    /// The checked adds, out of the run loop: only a run with a sample of |value| ≥
    /// [`SMALL`] comes here (inlined, this second copy made the loop too large for the
    /// plant's first RK4 stage to stay inlined in it). The sample by value: by address,
    /// the loop stored the whole sample to memory every time for this rare call.
    #[cold]
    #[inline(never)]
    fn push_checked(&mut self, s: MetricSample, steady: bool) {
        self.push_sums::<true>(&s, steady);
    }

    /// The sums, maxima and counts of one sample ([`MetricsAccumulator::push`]);
    /// `CHECKED = false` only while `small` holds.
    #[inline(always)]
    fn push_sums<const CHECKED: bool>(&mut self, s: &MetricSample, steady: bool) {
        self.z_e.push::<CHECKED>(s.z_e, steady);
        self.x_e.push::<CHECKED>(s.x_e, steady);
        self.v_e_los.push::<CHECKED>(s.v_e_los, steady);
        self.u_err.push::<CHECKED>(s.u_err, steady);
        self.steady_n += u64::from(steady);
        self.settling.push(s.t, s.z_e);
        match s.past_step {
            Some(false) => self.pre_step.push(s.t, s.z_e),
            Some(true) => self.post_step.push(s.t, s.z_e),
            None => {}
        }
        self.n += 1;
        self.effort.0.add::<CHECKED>(s.applied.0.abs() * self.dt);
        self.effort.1.add::<CHECKED>(s.applied.1.abs() * self.dt);
        match &s.actuators {
            // A force is saturated when its command exceeds the limit; on a vehicle with
            // actuators when the allocation clipped it (the torque limit moves with u²).
            None => {
                self.saturated.0 += u64::from(s.cmd.0.abs() > self.limits.0);
                self.saturated.1 += u64::from(s.cmd.1.abs() > self.limits.1);
            }
            Some(a) => {
                self.saturated.0 += u64::from(a.n_clipped);
                self.saturated.1 += u64::from(a.delta_clipped);
                let dt = self.dt;
                let (at_limit, effort, tv, last) = self.fin.get_or_insert_with(Default::default);
                *at_limit += u64::from(a.delta_clipped);
                effort.add::<CHECKED>(a.delta.abs() * dt);
                if let Some(prev) = *last {
                    tv.add_abs_diff::<CHECKED>(a.delta, prev);
                }
                *last = Some(a.delta);
            }
        }
        if let Some(prev) = self.last_applied {
            self.tv.0.add_abs_diff::<CHECKED>(s.applied.0, prev.0);
            self.tv.1.add_abs_diff::<CHECKED>(s.applied.1, prev.1);
        }
        self.last_applied = Some(s.applied);
        if let (Some(e), true) = (s.eso_error, s.t >= ESO_WINDOW_START) {
            self.eso_n += 1;
            for (acc, x) in self.eso_sq.iter_mut().zip(e) {
                acc.add::<CHECKED>(x);
            }
        }
    }

    /// The metrics so far.
    pub fn finish(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        let eso = |i: usize| self.eso_sq[i].rms(self.eso_n);
        let has_step = self.pre_step.seen || self.post_step.seen;
        Metrics {
            z_e: self.z_e.finish(self.dt, self.n, self.steady_n),
            x_e: self.x_e.finish(self.dt, self.n, self.steady_n),
            v_e_los: self.v_e_los.finish(self.dt, self.n, self.steady_n),
            u_err: self.u_err.finish(self.dt, self.n, self.steady_n),
            settling_time_z_e: self.settling.finish(self.dt),
            settling_time_z_e_pre_step: if has_step {
                self.pre_step.finish(self.dt)
            } else {
                None
            },
            settling_time_z_e_post_step: match (self.post_step.finish(self.dt), self.step_time) {
                (Some(t), Some(t0)) => Some(t - t0),
                _ => None,
            },
            effort_f_u: self.effort.0.times(1.0),
            effort_f_q: self.effort.1.times(1.0),
            saturation_f_u: self.saturated.0 as f64 / n,
            saturation_f_q: self.saturated.1 as f64 / n,
            tv_f_u: self.tv.0.times(1.0),
            tv_f_q: self.tv.1.times(1.0),
            eso_rms: (self.has_eso && self.eso_n > 0).then(|| EsoRms {
                d_u: eso(0),
                d_w: eso(1),
                d_q: eso(2),
                d_v: eso(3),
            }),
            saturation_delta: self.fin.as_ref().map(|f| f.0 as f64 / n),
            effort_delta: self.fin.as_ref().map(|f| f.1.times(1.0)),
            tv_delta: self.fin.as_ref().map(|f| f.2.times(1.0)),
            navigation: None,
            three_d: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `raise` is `f64::max` bit for bit wherever the running maximum can be (never NaN,
    /// never −0) and for every |e| (NaN and ±∞ included).
    #[test]
    fn raise_is_max_for_a_running_maximum() {
        let values = [
            0.0,
            5e-324,
            f64::MIN_POSITIVE,
            1e-300,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            3.7e200,
            f64::MAX,
            f64::INFINITY,
        ];
        for &m in &values {
            for e in values
                .iter()
                .flat_map(|&v| [v, -v])
                .chain([f64::NAN, -f64::NAN])
            {
                let a = e.abs();
                assert_eq!(
                    raise(m, a).to_bits(),
                    m.max(a).to_bits(),
                    "m = {m:e}, a = {a:e}"
                );
            }
        }
    }

    fn sample(t: f64, z_e: f64) -> MetricSample {
        MetricSample {
            t,
            z_e,
            ..MetricSample::default()
        }
    }

    /// A run of samples with every kind of sum (eso, fins, a step), from `t0`, with
    /// values scaled by `scale` at sample `big_at`.
    fn varied(n: u32, big_at: Option<u32>, scale: f64) -> Vec<MetricSample> {
        (0..n)
            .map(|k| {
                let x = f64::from(k);
                let g = if Some(k) == big_at { scale } else { 1.0 };
                MetricSample {
                    t: x * 0.1,
                    z_e: (x * 0.37).sin() * 1.7 * g,
                    x_e: (x * 0.11).cos() * 0.3,
                    v_e_los: (x * 0.05).sin() * 0.2,
                    u_err: -0.01 * x.sqrt(),
                    cmd: (150.0 * (x * 0.2).sin(), -80.0 * (x * 0.3).cos()),
                    applied: (140.0 * (x * 0.2).sin(), -75.0 * (x * 0.3).cos() * g),
                    eso_error: Some([1e-3 * x.cos(), -2e-3, 0.5 * (x * 0.7).sin(), 1e-4 * x]),
                    past_step: Some(k > n / 2),
                    actuators: Some(ActuatorSample {
                        n_clipped: k % 7 == 0,
                        delta_clipped: k % 5 == 0,
                        delta: 0.3 * (x * 0.13).sin(),
                    }),
                }
            })
            .collect()
    }

    /// The metrics of `samples`, with the unchecked adds allowed or not.
    fn metrics_of(samples: &[MetricSample], allow_small: bool) -> String {
        let mut m = MetricsAccumulator::new(0.1, 2.0, (100.0, 60.0), true);
        m.small &= allow_small;
        for s in samples {
            m.push(s);
        }
        // Debug prints every f64 exactly (shortest round trip), so equal strings are
        // equal bits (−0 included).
        format!("{:?}", m.finish())
    }

    /// The adds without overflow checks give bit for bit the checked adds' metrics,
    /// and one sample beyond `SMALL` switches the run to the checked adds for good.
    #[test]
    fn unchecked_small_sums_are_the_checked_sums() {
        let plain = varied(400, None, 1.0);
        let m = MetricsAccumulator::new(0.1, 2.0, (100.0, 60.0), true);
        assert!(m.small, "a run starts on the unchecked adds");
        assert_eq!(metrics_of(&plain, true), metrics_of(&plain, false));
        // A huge sample in the middle: before it the unchecked adds, from it the checked
        // ones, which the whole-run checked reference must match (their sums overflow
        // into the scaled forms: z_e² and Σ|ΔF_q| of 1e300).
        let huge = varied(400, Some(200), 1e300);
        let mut m = MetricsAccumulator::new(0.1, 2.0, (100.0, 60.0), true);
        for (k, s) in huge.iter().enumerate() {
            m.push(s);
            assert_eq!(m.small, k < 200, "sample {k}");
        }
        let (with, without) = (metrics_of(&huge, true), metrics_of(&huge, false));
        assert_eq!(with, without);
        assert!(
            m.finish().z_e.rms.is_finite() && m.finish().z_e.rms > 1e298,
            "{with}"
        );
        // A period at SMALL or above never takes the unchecked adds.
        assert!(!MetricsAccumulator::new(SMALL, 0.0, (1.0, 1.0), false).small);
        // NaN is not small.
        let mut m = MetricsAccumulator::new(0.1, 0.0, (1.0, 1.0), false);
        m.push(&sample(0.0, f64::NAN));
        assert!(!m.small);
    }

    #[test]
    fn signal_statistics_hand_computed() {
        let mut m = MetricsAccumulator::new(0.5, 1.0, (10.0, 10.0), false);
        for (t, z) in [(0.0, 3.0), (0.5, -4.0), (1.0, 1.0), (1.5, -1.0)] {
            m.push(&sample(t, z));
        }
        let r = m.finish();
        assert_eq!(r.z_e.iae, 9.0 * 0.5);
        assert_eq!(r.z_e.rms, (27.0f64 / 4.0).sqrt());
        assert_eq!(r.z_e.max_abs, 4.0);
        assert_eq!(r.z_e.steady_rms, Some(1.0));
        assert_eq!(r.z_e.steady_max_abs, Some(1.0));
        // Outside at 1.5 s (the last sample): never settles.
        assert_eq!(r.settling_time_z_e, None);
    }

    #[test]
    fn steady_window_restarts_at_the_step() {
        // steady_after = 1 s, step passed at t = 2 s: steady samples are t = 1, 1.5 (before
        // the step) and t = 3, 3.5 (≥ 1 s after it); 2 and 2.5 are the step's transient.
        let mut m = MetricsAccumulator::new(0.5, 1.0, (10.0, 10.0), false);
        let samples = [
            (0.0, 9.0, false),
            (0.5, 9.0, false),
            (1.0, 0.1, false),
            (1.5, -0.1, false),
            (2.0, 5.0, true),
            (2.5, 3.0, true),
            (3.0, 0.2, true),
            (3.5, 0.2, true),
        ];
        for (t, z_e, past) in samples {
            m.push(&MetricSample {
                past_step: Some(past),
                ..sample(t, z_e)
            });
        }
        let r = m.finish();
        assert_eq!(r.z_e.steady_max_abs, Some(0.2));
        let rms = ((0.01 + 0.01 + 0.04 + 0.04) / 4.0f64).sqrt();
        assert!((r.z_e.steady_rms.unwrap() - rms).abs() < 1e-15);
        assert_eq!(r.z_e.max_abs, 9.0);
        // Without a step path the window is t ≥ 1 s.
        let mut m = MetricsAccumulator::new(0.5, 1.0, (10.0, 10.0), false);
        for (t, z_e, _) in samples {
            m.push(&sample(t, z_e));
        }
        assert_eq!(m.finish().z_e.steady_max_abs, Some(5.0));
    }

    #[test]
    fn huge_finite_errors_give_finite_metrics() {
        // Σ e² overflows (9e600), the RMS (3.5355e300) does not: hand-computed.
        let mut m = MetricsAccumulator::new(0.5, 0.0, (10.0, 10.0), true);
        for (k, z) in [3e300, -4e300].into_iter().enumerate() {
            m.push(&MetricSample {
                eso_error: Some([z, 0.0, 1e-300, f64::MAX]),
                ..sample(5.0 + k as f64, z)
            });
        }
        let r = m.finish();
        let want = 12.5f64.sqrt() * 1e300;
        for rms in [r.z_e.rms, r.z_e.steady_rms.unwrap(), r.eso_rms.unwrap().d_u] {
            assert!((rms / want - 1.0).abs() < 1e-15, "{rms:e} vs {want:e}");
        }
        assert_eq!(r.z_e.iae, 3.5e300);
        assert_eq!(r.eso_rms.unwrap().d_w, 0.0);
        assert_eq!(r.eso_rms.unwrap().d_v, f64::MAX);
        // Σ|e| = 3 × 1e308 overflows; times dt = 0.25 it is 7.5e307.
        let mut m = MetricsAccumulator::new(0.25, 0.0, (f64::MAX, f64::MAX), false);
        for (k, z) in [1e308, -1e308, 1e308].into_iter().enumerate() {
            m.push(&MetricSample {
                applied: (z, -z),
                ..sample(k as f64, z)
            });
        }
        let r = m.finish();
        assert!((r.z_e.iae / 7.5e307 - 1.0).abs() < 1e-15, "{:e}", r.z_e.iae);
        assert!((r.z_e.rms / 1e308 - 1.0).abs() < 1e-15, "{:e}", r.z_e.rms);
        assert!((r.effort_f_u / 7.5e307 - 1.0).abs() < 1e-15);
        // Σ|ΔF| = 4e308 is beyond f64::MAX: infinite, never NaN.
        assert_eq!(r.tv_f_u, f64::INFINITY);
    }

    #[test]
    fn a_nan_sample_makes_its_sums_nan() {
        let mut m = MetricsAccumulator::new(1.0, 0.0, (10.0, 10.0), false);
        for z in [1.0, f64::NAN, 2.0] {
            m.push(&sample(0.0, z));
        }
        let r = m.finish();
        assert!(r.z_e.rms.is_nan() && r.z_e.iae.is_nan(), "{:?}", r.z_e);
    }

    #[test]
    fn ordinary_sums_round_as_plain_sums() {
        // The overflow-safe accumulators must not change ordinary results by a single bit.
        let mut m = MetricsAccumulator::new(1e-3, 0.0, (10.0, 10.0), false);
        let (mut sum_abs, mut sum_sq) = (0.0f64, 0.0f64);
        for k in 0..1000 {
            let z = (f64::from(k) * 0.37).sin() * 1.7;
            sum_abs += z.abs();
            sum_sq += z * z;
            m.push(&sample(f64::from(k) * 1e-3, z));
        }
        let r = m.finish();
        assert_eq!(r.z_e.iae, sum_abs * 1e-3);
        assert_eq!(r.z_e.rms, (sum_sq / 1000.0).sqrt());
    }

    #[test]
    fn settling_is_first_sample_after_last_exit() {
        let mut m = MetricsAccumulator::new(0.1, 0.0, (1.0, 1.0), false);
        for (k, z) in [1.0, 0.5, 0.01, 0.2, 0.04, 0.0, 0.03].iter().enumerate() {
            m.push(&sample(k as f64 * 0.1, *z));
        }
        let t = m.finish().settling_time_z_e.unwrap();
        assert!((t - 0.4).abs() < 1e-12, "{t}");
    }

    #[test]
    fn inputs_effort_saturation_total_variation() {
        let mut m = MetricsAccumulator::new(0.1, 0.0, (1.0, 2.0), false);
        for (cmd, app) in [
            ((2.0, 0.0), (1.0, 0.0)),
            ((-0.5, 3.0), (-0.5, 2.0)),
            ((0.0, -1.0), (0.0, -1.0)),
        ] {
            m.push(&MetricSample {
                cmd,
                applied: app,
                ..MetricSample::default()
            });
        }
        let r = m.finish();
        assert!((r.effort_f_u - 0.15).abs() < 1e-12 && (r.effort_f_q - 0.3).abs() < 1e-12);
        assert_eq!((r.saturation_f_u, r.saturation_f_q), (1.0 / 3.0, 1.0 / 3.0));
        assert_eq!((r.tv_f_u, r.tv_f_q), (2.0, 5.0));
    }
}
