//! The short human-readable metrics table printed after a run.

use auvpf_sim::metrics::{Metrics, SignalMetrics};

fn fmt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.4e}"))
}

pub fn metrics_table(m: &Metrics) -> String {
    let mut s = format!(
        "{:<16} {:>11} {:>11} {:>11} {:>11} {:>11}\n",
        "signal", "iae", "rms", "max_abs", "steady_rms", "steady_max"
    );
    let mut rows: Vec<(&str, &SignalMetrics)> = Vec::new();
    if let Some(d) = &m.three_d {
        // A 3-D run (SPEC §17): the 3-D distance to the path first.
        rows.extend([("|(y_e, z_e)| [m]", &d.cross_track), ("y_e [m]", &d.y_e)]);
    }
    rows.extend([
        ("z_e [m]", &m.z_e),
        ("x_e [m]", &m.x_e),
        ("v_e-v_los [rad]", &m.v_e_los),
        ("u-u_d [m/s]", &m.u_err),
    ]);
    if let Some(d) = &m.three_d {
        rows.extend([("chi_e-chi_los", &d.chi_e_los), ("phi [rad]", &d.roll)]);
    }
    for (name, r) in rows {
        s += &format!(
            "{name:<16} {:>11} {:>11} {:>11} {:>11} {:>11}\n",
            fmt(Some(r.iae)),
            fmt(Some(r.rms)),
            fmt(Some(r.max_abs)),
            fmt(r.steady_rms),
            fmt(r.steady_max_abs)
        );
    }
    s += &format!(
        "settling time z_e (0.05 m band): {}\n",
        m.settling_time_z_e
            .map_or("never".into(), |t| format!("{t:.3} s"))
    );
    if let (Some(a), Some(b)) = (m.settling_time_z_e_pre_step, m.settling_time_z_e_post_step) {
        s += &format!("  before the step: {a:.3} s; after the step: {b:.3} s after it\n");
    }
    s += &format!(
        "effort: F_u {:.4e} N·s, F_q {:.4e} N·m·s; saturated samples: F_u {:.2} %, F_q {:.2} %\n",
        m.effort_f_u,
        m.effort_f_q,
        100.0 * m.saturation_f_u,
        100.0 * m.saturation_f_q
    );
    if let Some(e) = &m.eso_rms {
        s += &format!(
            "ESO rms error (t >= 5 s): d_u {:.3e}, d_w {:.3e}, d_q {:.3e}, d_v {:.3e}\n",
            e.d_u, e.d_w, e.d_q, e.d_v
        );
    }
    s
}
