//! The catalogue of run figures: which signals go in which panel of which figure, and the
//! signals themselves (columns, α, wrapped differences, estimation errors); rendered by
//! [`crate::figures`], enveloped at full rate by [`crate::fullrate`].

use std::f64::consts::PI;

use crate::data::{Run, Trajectory};
use crate::model::{Scale, Tone};

/// A plotted quantity, computed from trajectory columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Signal {
    /// A column as is.
    Col(&'static str),
    /// α = atan2(w, u).
    Alpha,
    /// a − b wrapped into (−π, π].
    WrapDiff(&'static str, &'static str),
    /// a − b (estimation errors: true − estimate).
    Diff(&'static str, &'static str),
    /// |a| (error magnitudes on a log axis).
    Abs(&'static str),
    /// a ± 2√max(v, 0): an estimate `a` and its variance `v`, the edge of its ±2σ band
    /// (`true` for +, `false` for −).
    TwoSigma(&'static str, &'static str, bool),
}

/// a ± 2√max(v, 0).
pub(crate) fn two_sigma(a: f64, v: f64, upper: bool) -> f64 {
    let s = 2.0 * v.max(0.0).sqrt();
    if upper {
        a + s
    } else {
        a - s
    }
}

impl Signal {
    /// A name unique to the signal (envelope keys).
    pub(crate) fn key(self) -> String {
        match self {
            Self::Col(c) => c.to_owned(),
            Self::Alpha => "atan2(w,u)".to_owned(),
            Self::WrapDiff(a, b) => format!("wrap({a}-{b})"),
            Self::Diff(a, b) => format!("{a}-{b}"),
            Self::Abs(a) => format!("|{a}|"),
            Self::TwoSigma(a, v, up) => format!("{a}{}2sqrt({v})", if up { "+" } else { "-" }),
        }
    }

    /// The columns this signal reads.
    pub(crate) fn columns(&self) -> Vec<&'static str> {
        match self {
            Self::Col(c) | Self::Abs(c) => vec![c],
            Self::Alpha => vec!["w", "u"],
            Self::WrapDiff(a, b) | Self::Diff(a, b) | Self::TwoSigma(a, b, _) => vec![a, b],
        }
    }

    /// The values, or None if a column is missing.
    pub(crate) fn eval(&self, t: &Trajectory) -> Option<Vec<f64>> {
        match self {
            Self::Col(c) => t.col(c).map(<[f64]>::to_vec),
            Self::Alpha => zip_with(t.col("w")?, t.col("u")?, f64::atan2),
            Self::WrapDiff(a, b) => zip_with(t.col(a)?, t.col(b)?, |a, b| wrap_pi(a - b)),
            Self::Diff(a, b) => zip_with(t.col(a)?, t.col(b)?, |a, b| a - b),
            Self::Abs(a) => Some(t.col(a)?.iter().map(|v| v.abs()).collect()),
            Self::TwoSigma(a, v, up) => zip_with(t.col(a)?, t.col(v)?, |a, v| two_sigma(a, v, *up)),
        }
    }
}

/// Element-wise `f(a[i], b[i])`.
pub(crate) fn zip_with(a: &[f64], b: &[f64], f: impl Fn(f64, f64) -> f64) -> Option<Vec<f64>> {
    Some(a.iter().zip(b).map(|(&a, &b)| f(a, b)).collect())
}

/// Wraps an angle into (−π, π].
pub(crate) fn wrap_pi(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

/// A signal with its legend text, variant (palette index in a single run) and tone.
pub(crate) struct Sig {
    pub(crate) label: &'static str,
    pub(crate) signal: Signal,
    pub(crate) variant: usize,
    pub(crate) tone: Tone,
}

/// Shorthand for a reference signal (dashed, darker, thinner, drawn on top).
pub(crate) fn reference(label: &'static str, name: &'static str) -> Sig {
    Sig {
        label,
        signal: Signal::Col(name),
        variant: 0,
        tone: Tone::Reference,
    }
}

/// Shorthand for a column signal: variant 0 is primary, others secondary (commands,
/// filtered values).
pub(crate) fn col(label: &'static str, name: &'static str, variant: usize) -> Sig {
    let tone = if variant == 0 {
        Tone::Primary
    } else {
        Tone::Secondary
    };
    Sig {
        label,
        signal: Signal::Col(name),
        variant,
        tone,
    }
}

/// A dashed reference value drawn across a panel.
#[derive(Clone, Copy)]
pub(crate) enum RefLine {
    /// `[controller] u_d`.
    Ud,
    /// ± `[vehicle.limits] F_u`.
    LimitFu,
    /// ± `[vehicle.limits] F_q`.
    LimitFq,
    /// ± `[vehicle.actuators] n_max`.
    LimitN,
    /// ± `[vehicle.actuators] delta_max`.
    LimitDelta,
}

impl RefLine {
    /// Values drawn for one run.
    pub(crate) fn values(self, run: &Run) -> Vec<f64> {
        let s = &run.scenario;
        match self {
            Self::Ud => vec![s.u_d],
            Self::LimitFu => vec![s.limit_f_u, -s.limit_f_u],
            Self::LimitFq => vec![s.limit_f_q, -s.limit_f_q],
            Self::LimitN => s.n_max.map_or(Vec::new(), |n| vec![n, -n]),
            Self::LimitDelta => s.delta_max.map_or(Vec::new(), |d| vec![d, -d]),
        }
    }

    /// Legend (or off-scale) texts for `values`, each with the values it names: a limit
    /// and its negative together as `limit ±2000 N`, a limit alone with its sign
    /// (`limit −261.8 rad/s`).
    pub(crate) fn labelled(self, values: &[f64]) -> Vec<(String, Vec<f64>)> {
        let fv = crate::metric::format_value;
        let text = |sign: &str, a: f64| match self {
            Self::Ud => format!("u_d = {a} m/s"),
            Self::LimitFu => format!("limit {sign}{a} N"),
            Self::LimitFq => format!("limit {sign}{a} N·m"),
            Self::LimitN => format!("limit {sign}{} rad/s", fv(a)),
            Self::LimitDelta => {
                format!("limit {sign}{} rad ({sign}{}°)", fv(a), fv(a.to_degrees()))
            }
        };
        let mut out: Vec<(String, Vec<f64>)> = Vec::new();
        for &v in values {
            if out.iter().any(|(_, vs)| vs.contains(&v)) {
                continue;
            }
            if matches!(self, Self::Ud) {
                out.push((text("", v), vec![v]));
            } else if v != 0.0 && values.contains(&-v) {
                out.push((text("±", v.abs()), vec![v, -v]));
            } else {
                let sign = if v < 0.0 { "−" } else { "+" };
                out.push((text(sign, v.abs()), vec![v]));
            }
        }
        out
    }
}

/// One panel of a time-series figure.
pub(crate) struct PanelSpec {
    pub(crate) caption: &'static str,
    pub(crate) y_label: &'static str,
    pub(crate) sigs: Vec<Sig>,
    pub(crate) refs: Vec<RefLine>,
    /// Fit the y axis to the non-reference signals and the reference lines (the applied
    /// inputs and the limits); reference signals beyond it (commands) are marked at the
    /// edge with their peak values.
    pub(crate) fit_to_applied: bool,
    /// Append each run's value of a summary.json metric to its legend entry: the
    /// `metrics` path (`["eso_rms", "d_u"]`) and the text before the value (`"RMS"`); the
    /// unit is the y axis's.
    pub(crate) legend_metric: Option<([&'static str; 2], &'static str)>,
    /// y-axis scale.
    pub(crate) y_scale: Scale,
    /// Draw each signal's upper envelope (its largest value per time column), as on a
    /// log axis of a magnitude: the dips to 0 at sign changes say nothing there.
    pub(crate) upper_envelope: bool,
    /// A second y axis on the right: its description and the factor to its unit.
    pub(crate) y2: Option<(&'static str, f64)>,
}

/// Shorthand for a panel without reference lines.
pub(crate) fn panel(caption: &'static str, y_label: &'static str, sigs: Vec<Sig>) -> PanelSpec {
    PanelSpec {
        caption,
        y_label,
        sigs,
        refs: Vec::new(),
        fit_to_applied: false,
        legend_metric: None,
        y_scale: Scale::Linear,
        upper_envelope: false,
        y2: None,
    }
}

/// A time-series figure.
pub(crate) struct FigSpec {
    pub(crate) stem: &'static str,
    pub(crate) title: &'static str,
    pub(crate) caption: &'static str,
    /// Skip the whole figure unless some run has this column.
    pub(crate) requires: Option<&'static str>,
    /// Draw the figure only for vehicles that have this column, without a note elsewhere
    /// (the actuators figure on the paper's force-actuated vehicle).
    pub(crate) vehicle_has: Option<&'static str>,
    pub(crate) panels: Vec<PanelSpec>,
}

/// Every (x, y) signal pair a run figure draws: (t, signal) for the time series, (x, z) and
/// (x_F, z_F) for the path. Full-rate envelopes are built for these.
pub(crate) fn plotted_signals() -> Vec<(Signal, Signal)> {
    let mut out = vec![
        (Signal::Col("x"), Signal::Col("z")),
        (Signal::Col("x_F"), Signal::Col("z_F")),
    ];
    for spec in specs() {
        for p in spec.panels {
            for s in p.sigs {
                let pair = (Signal::Col("t"), s.signal);
                if !out.contains(&pair) {
                    out.push(pair);
                }
            }
        }
    }
    out
}

/// All time-series figures, in report order.
pub(crate) fn specs() -> Vec<FigSpec> {
    vec![
        errors(),
        velocities(),
        inputs(),
        actuators(),
        uncertainties(),
        estimation_errors(),
        navigation(),
        ntd(),
        attack(),
        horizontal(),
        rudder(),
    ]
}

/// `errors`: x_e, z_e, wrapped v_e − v_LOS.
pub(crate) fn errors() -> FigSpec {
    let course = Sig {
        label: "v_e − v_LOS",
        signal: Signal::WrapDiff("v_e", "v_los"),
        variant: 0,
        tone: Tone::Primary,
    };
    FigSpec {
        stem: "errors",
        title: "path-following errors",
        caption: "Serret–Frenet errors x_e, z_e, the magnitude |z_e| on a log axis (its \
                  upper envelope, so that millimetres of steady error show beside metres \
                  of transient; the legend gives each run's steady max |z_e|) and the \
                  course error relative to the LOS angle, v_e − v_LOS, wrapped to (−π, π].",
        requires: None,
        vehicle_has: None,
        panels: vec![
            panel(
                "along-track error x_e",
                "x_e (m)",
                vec![col("x_e", "x_e", 0)],
            ),
            panel(
                "cross-track error z_e",
                "z_e (m)",
                vec![col("z_e", "z_e", 0)],
            ),
            z_e_magnitude(),
            panel(
                "course error vs LOS, wrapped to (−π, π]",
                "v_e − v_LOS (rad)",
                vec![course],
            ),
        ],
    }
}

/// The `errors` figure's |z_e| panel: on a log axis, the largest |z_e| of each time column,
/// and each run's `z_e.steady_max_abs` in the legend, which the envelope's level in the
/// steady window shows.
pub(crate) fn z_e_magnitude() -> PanelSpec {
    let abs = Sig {
        label: "|z_e|",
        signal: Signal::Abs("z_e"),
        variant: 0,
        tone: Tone::Primary,
    };
    PanelSpec {
        legend_metric: Some((["z_e", "steady_max_abs"], "steady max")),
        y_scale: Scale::Log,
        upper_envelope: true,
        ..panel(
            "cross-track error magnitude |z_e|, log scale (upper envelope)",
            "|z_e| (m)",
            vec![abs],
        )
    }
}

/// `velocities`: u (with u_d), w, q.
pub(crate) fn velocities() -> FigSpec {
    let mut surge = panel("surge speed u", "u (m/s)", vec![col("u", "u", 0)]);
    surge.refs.push(RefLine::Ud);
    FigSpec {
        stem: "velocities",
        title: "body velocities",
        caption: "Surge speed u with the desired speed u_d (dashed, on top), heave speed w and \
                  pitch rate q.",
        requires: None,
        vehicle_has: None,
        panels: vec![
            surge,
            panel("heave speed w", "w (m/s)", vec![col("w", "w", 0)]),
            panel("pitch rate q", "q (rad/s)", vec![col("q", "q", 0)]),
        ],
    }
}

/// `inputs`: F_u and F_q, applied (solid) and commanded (dashed, darker, on top), with the
/// limits (dotted). The axis spans the applied inputs and the limits, so a start-up command
/// spike cannot squash them; commands beyond it are marked at the edge with their peaks.
pub(crate) fn inputs() -> FigSpec {
    let mut fu = panel(
        "surge force F_u",
        "F_u (N)",
        vec![col("applied", "F_u", 0), reference("commanded", "F_u_cmd")],
    );
    fu.refs.push(RefLine::LimitFu);
    fu.fit_to_applied = true;
    let mut fq = panel(
        "pitch moment F_q",
        "F_q (N·m)",
        vec![col("applied", "F_q", 0), reference("commanded", "F_q_cmd")],
    );
    fq.refs.push(RefLine::LimitFq);
    fq.fit_to_applied = true;
    FigSpec {
        stem: "inputs",
        title: "control inputs",
        caption: "Applied (saturated, solid) and commanded (dashed, darker) surge force F_u and \
                  pitch moment F_q; dotted lines are the actuator limits. The axis spans the \
                  applied inputs and the limits; triangles at its edge mark commands beyond \
                  it, labelled with their peak values.",
        requires: None,
        vehicle_has: None,
        panels: vec![fu, fq],
    }
}

/// `actuators` (a vehicle with propeller and stern planes): the propeller speed n and the
/// stern-plane angle δ, actual (solid) and commanded (dashed, darker), with their limits.
pub(crate) fn actuators() -> FigSpec {
    let mut n = panel(
        "propeller speed n",
        "n (rad/s)",
        vec![col("actual", "n", 0), reference("commanded", "n_cmd")],
    );
    n.refs.push(RefLine::LimitN);
    n.fit_to_applied = true;
    let mut delta = panel(
        "stern plane δ (positive pitches the nose down)",
        "δ (rad)",
        vec![
            col("actual", "delta", 0),
            reference("commanded", "delta_cmd"),
        ],
    );
    delta.refs.push(RefLine::LimitDelta);
    delta.fit_to_applied = true;
    delta.y2 = Some(("δ (°)", 180.0 / PI));
    FigSpec {
        stem: "actuators",
        title: "propeller and stern planes",
        caption: "Actual (solid) and commanded (dashed, darker) propeller speed n and stern-plane \
                  angle δ: the actuators lag their commands (SPEC §10); dotted lines are the \
                  limits ±n_max and ±δ_max.",
        requires: None,
        vehicle_has: Some("n"),
        panels: vec![n, delta],
    }
}

/// `uncertainties`: true lumped uncertainties (dashed, darker, on top) and their ESO
/// estimates (solid).
pub(crate) fn uncertainties() -> FigSpec {
    let pair = |c, y, t, e| panel(c, y, vec![col("estimate", e, 0), reference("true", t)]);
    FigSpec {
        stem: "uncertainties",
        title: "lumped uncertainties and ESO estimates",
        caption: "True lumped uncertainties d_u, d_w, d_q, d_v (d_v = dα/dt; dashed, darker, \
                  drawn on top, or translucent under smooth estimates when they are noise at \
                  the sample rate; drawn once when every run's differs from the first's by \
                  less than 0.5 % of its range) and the reduced-order ESO estimates (solid) \
                  where the controller has them; the estimation errors are in the next \
                  figure.",
        requires: None,
        vehicle_has: None,
        panels: vec![
            pair("surge uncertainty d_u", "d_u (m/s²)", "d_u", "d_u_hat"),
            pair("heave uncertainty d_w", "d_w (m/s²)", "d_w", "d_w_hat"),
            pair("pitch uncertainty d_q", "d_q (rad/s²)", "d_q", "d_q_hat"),
            pair(
                "attack-angle rate d_v = dα/dt",
                "d_v (rad/s)",
                "d_v",
                "d_v_hat",
            ),
        ],
    }
}

/// `estimation_errors`: true − estimate per ESO channel, with each run's RMS.
pub(crate) fn estimation_errors() -> FigSpec {
    let err = |c, y, t, e, ch| {
        let sig = Sig {
            label: "true − estimate",
            signal: Signal::Diff(t, e),
            variant: 0,
            tone: Tone::Primary,
        };
        PanelSpec {
            legend_metric: Some((["eso_rms", ch], "RMS")),
            ..panel(c, y, vec![sig])
        }
    };
    FigSpec {
        stem: "estimation_errors",
        title: "ESO estimation errors",
        caption: "Estimation error (true − estimate) of each reduced-order ESO; the legend gives \
                  eso_rms from summary.json, the RMS for t ≥ 5 s.",
        requires: Some("d_u_hat"),
        vehicle_has: None,
        panels: vec![
            err(
                "surge: d_u − d̂_u",
                "d_u − d̂_u (m/s²)",
                "d_u",
                "d_u_hat",
                "d_u",
            ),
            err(
                "heave: d_w − d̂_w",
                "d_w − d̂_w (m/s²)",
                "d_w",
                "d_w_hat",
                "d_w",
            ),
            err(
                "pitch: d_q − d̂_q",
                "d_q − d̂_q (rad/s²)",
                "d_q",
                "d_q_hat",
                "d_q",
            ),
            err(
                "attack-angle rate: d_v − d̂_v",
                "d_v − d̂_v (rad/s)",
                "d_v",
                "d_v_hat",
                "d_v",
            ),
        ],
    }
}

/// `navigation`: truth, the sensors' readings and the navigation filter's estimate with
/// its ±2σ band, for depth, pitch, heave and surge.
pub(crate) fn navigation() -> FigSpec {
    let band = |caption, y, truth, meas, nav, var| {
        let edge = |up| Sig {
            label: if up {
                "estimate + 2σ"
            } else {
                "estimate − 2σ"
            },
            signal: Signal::TwoSigma(nav, var, up),
            variant: 1,
            tone: Tone::Secondary,
        };
        panel(
            caption,
            y,
            vec![
                reference("truth", truth),
                col("reading", meas, 2),
                col("estimate", nav, 0),
                edge(true),
                edge(false),
            ],
        )
    };
    FigSpec {
        stem: "navigation",
        title: "navigation: truth, readings, estimate",
        caption: "The true state, what the sensors delivered (held, delayed) and the \
                  navigation filter's estimate that the controller got, with the filter's \
                  ±2σ band (2√P of its own estimate, drawn about the estimate).",
        // Only runs with `[navigation]` have these columns: no notice for the others.
        requires: None,
        vehicle_has: Some("z_nav"),
        panels: vec![
            band("depth z", "z (m)", "z", "z_meas", "z_nav", "P_z"),
            band(
                "pitch θ",
                "θ (rad)",
                "theta",
                "theta_meas",
                "theta_nav",
                "P_theta",
            ),
            band("heave speed w", "w (m/s)", "w", "w_meas", "w_nav", "P_w"),
            band("surge speed u", "u (m/s)", "u", "u_meas", "u_nav", "P_u"),
        ],
    }
}

/// `ntd`: q_d, q_c and q_c_dot.
pub(crate) fn ntd() -> FigSpec {
    FigSpec {
        stem: "ntd",
        title: "nonlinear tracking differentiator",
        caption: "Desired pitch rate q_d (dashed, darker, on top), its NTD-filtered version q_c \
                  (solid) and the NTD's derivative output q_c_dot.",
        requires: Some("q_c"),
        vehicle_has: None,
        panels: vec![
            panel(
                "desired and filtered pitch rate",
                "pitch rate (rad/s)",
                vec![col("q_c (NTD)", "q_c", 0), reference("q_d", "q_d")],
            ),
            panel(
                "NTD derivative dq_c/dt",
                "q_c_dot (rad/s²)",
                vec![col("q_c_dot", "q_c_dot", 0)],
            ),
        ],
    }
}

/// `attack`: α and α̇.
pub(crate) fn attack() -> FigSpec {
    let alpha = Sig {
        label: "α",
        signal: Signal::Alpha,
        variant: 0,
        tone: Tone::Primary,
    };
    FigSpec {
        stem: "attack",
        title: "attack angle",
        caption: "Attack angle α = atan2(w, u) and its rate dα/dt = d_v.",
        requires: None,
        vehicle_has: None,
        panels: vec![
            panel("attack angle α = atan2(w, u)", "α (rad)", vec![alpha]),
            panel(
                "attack-angle rate dα/dt = d_v",
                "d_v (rad/s)",
                vec![col("dα/dt", "d_v", 0)],
            ),
        ],
    }
}

/// `horizontal` (a 3-D run): y_e, χ_e − χ_LOS wrapped, roll φ and yaw ψ.
pub(crate) fn horizontal() -> FigSpec {
    let course = Sig {
        label: "χ_e − χ_LOS",
        signal: Signal::WrapDiff("chi_e", "chi_los"),
        variant: 0,
        tone: Tone::Primary,
    };
    FigSpec {
        stem: "horizontal",
        title: "horizontal plane, roll and yaw",
        caption: "The horizontal plane of a 3-D run (SPEC §17): the cross-track error to \
                  starboard y_e, the course error relative to its LOS angle χ_e − χ_LOS \
                  wrapped to (−π, π], the unactuated roll φ (the propeller torque's steady \
                  roll shows here) and the yaw ψ (not wrapped).",
        requires: Some("y_e"),
        vehicle_has: Some("y_e"),
        panels: vec![
            panel(
                "cross-track error y_e",
                "y_e (m)",
                vec![col("y_e", "y_e", 0)],
            ),
            panel(
                "horizontal course error vs LOS, wrapped to (−π, π]",
                "χ_e − χ_LOS (rad)",
                vec![course],
            ),
            panel("roll φ", "φ (rad)", vec![col("φ", "phi", 0)]),
            panel("yaw ψ", "ψ (rad)", vec![col("ψ", "psi", 0)]),
        ],
    }
}

/// `rudder` (a 3-D run): δ_r actual and commanded, and the yaw torque F_r.
pub(crate) fn rudder() -> FigSpec {
    let mut delta_r = panel(
        "rudder δ_r (positive turns the nose to port)",
        "δ_r (rad)",
        vec![
            col("actual", "delta_r", 0),
            reference("commanded", "delta_r_cmd"),
        ],
    );
    delta_r.y2 = Some(("δ_r (°)", 180.0 / PI));
    FigSpec {
        stem: "rudder",
        title: "rudder and yaw torque",
        caption: "Actual (solid) and commanded (dashed, darker) rudder angle δ_r, which lags \
                  its command as the stern plane does, and the applied (solid) and commanded \
                  (dashed) yaw torque F_r.",
        requires: Some("delta_r"),
        vehicle_has: Some("delta_r"),
        panels: vec![
            delta_r,
            panel(
                "yaw torque F_r",
                "F_r (N·m)",
                vec![col("applied", "F_r", 0), reference("commanded", "F_r_cmd")],
            ),
        ],
    }
}
