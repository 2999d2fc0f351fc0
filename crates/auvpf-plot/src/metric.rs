//! Metric names, their units, their order and how their values are printed: one place for
//! the report's tables and the sweep figures' axis labels.

/// The statistics of an error signal, in `comparison.md` order.
const STATS: [&str; 5] = ["iae", "rms", "max_abs", "steady_rms", "steady_max_abs"];
/// The error signals, in `comparison.md` order.
const SIGNALS: [&str; 4] = ["z_e", "x_e", "v_e_los", "u_err"];
/// The scalar metrics after the signals, in `comparison.md` order.
const SCALARS: [&str; 9] = [
    "settling_time_z_e",
    "settling_time_z_e_pre_step",
    "settling_time_z_e_post_step",
    "effort_F_u",
    "effort_F_q",
    "saturation_F_u",
    "saturation_F_q",
    "tv_F_u",
    "tv_F_q",
];
/// The ESO channels, in `comparison.md` order.
const ESO: [&str; 4] = ["d_u", "d_w", "d_q", "d_v"];

/// Position of a flattened metric name (`z_e.rms`) in the row order of `comparison.md`
/// (the simulator's `Metrics::scalars`); names it does not know sort after all others.
pub(crate) fn order(key: &str) -> usize {
    let mut i = 0;
    for sig in SIGNALS {
        for stat in STATS {
            if key.split_once('.') == Some((sig, stat)) {
                return i;
            }
            i += 1;
        }
    }
    for s in SCALARS {
        if key == s {
            return i;
        }
        i += 1;
    }
    for d in ESO {
        if key.strip_prefix("eso_rms.") == Some(d) {
            return i;
        }
        i += 1;
    }
    usize::MAX
}

/// Whether a flattened metric name is an ESO estimation error (`eso_rms.*`).
pub(crate) fn is_eso(key: &str) -> bool {
    key.starts_with("eso_rms.")
}

/// Unit of a metric, varied parameter or statistic column, where it is known.
pub(crate) fn unit(key: &str) -> Option<&'static str> {
    let (sig, stat) = key.split_once('.').unwrap_or((key, ""));
    let base = match sig {
        "z_e" | "x_e" => "m",
        "v_e_los" => "rad",
        "u_err" => "m/s",
        "settling_time_z_e" | "settling_time_z_e_pre_step" | "settling_time_z_e_post_step" => {
            return Some("s")
        }
        "effort_F_u" => return Some("N·s"),
        "effort_F_q" => return Some("N·m·s"),
        "tv_F_u" => return Some("N"),
        "tv_F_q" => return Some("N·m"),
        "saturation_F_u" | "saturation_F_q" => return Some("share of samples"),
        "plant" => return Some("factor"),
        "eso_rms" => {
            return match stat {
                "d_u" | "d_w" => Some("m/s²"),
                "d_q" => Some("rad/s²"),
                "d_v" => Some("rad/s"),
                _ => None,
            }
        }
        _ => return None,
    };
    Some(match (base, stat) {
        ("m", "iae") => "m·s",
        ("rad", "iae") => "rad·s",
        ("m/s", "iae") => "m",
        _ => base,
    })
}

/// A value as `comparison.md` prints it: four significant digits, scientific outside
/// [1e-3, 1e4), `0` for zero.
pub(crate) use auvpf_campaign::compare::format_value;

/// The entry whose value is the single lowest of a row at the printed precision
/// ([`format_value`]) among the entries with `ok[i]` and a finite value; None for ties and
/// for fewer than two such values (the rule of `comparison.md`).
pub(crate) fn best_entry(values: &[Option<f64>], ok: &[bool]) -> Option<usize> {
    let printed: Vec<(usize, f64)> = values
        .iter()
        .zip(ok)
        .enumerate()
        .filter_map(|(i, (v, &ok))| {
            let v = (*v).filter(|v| ok && v.is_finite())?;
            Some((i, format_value(v).parse::<f64>().unwrap_or(v)))
        })
        .collect();
    if printed.len() < 2 {
        return None;
    }
    let low = printed.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let mut at_low = printed.iter().filter(|p| p.1 == low);
    match (at_low.next(), at_low.next()) {
        (Some(&(i, _)), None) => Some(i),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_follows_comparison_md() {
        let keys = [
            "z_e.iae",
            "z_e.steady_max_abs",
            "x_e.iae",
            "u_err.steady_max_abs",
            "settling_time_z_e",
            "settling_time_z_e_post_step",
            "effort_F_u",
            "tv_F_q",
            "eso_rms.d_u",
            "eso_rms.d_v",
        ];
        assert!(
            keys.windows(2).all(|w| order(w[0]) < order(w[1])),
            "{keys:?}"
        );
        assert_eq!(order("new_metric"), usize::MAX);
    }

    #[test]
    fn units_and_numbers() {
        assert_eq!(unit("z_e.iae"), Some("m·s"));
        assert_eq!(unit("u_err.iae"), Some("m"));
        assert_eq!(unit("effort_F_q"), Some("N·m·s"));
        assert_eq!(unit("eso_rms.d_q"), Some("rad/s²"));
        assert_eq!(unit("note"), None);
        assert_eq!(format_value(0.0023720), "0.002372");
        assert_eq!(format_value(45473.2), "4.547e4");
        assert_eq!(format_value(12.5), "12.50");
        assert_eq!(format_value(9999.7), "1.000e4");
        assert_eq!(
            best_entry(&[Some(0.051_712), Some(0.051_714)], &[true, true]),
            None
        );
        assert_eq!(best_entry(&[Some(1.0), Some(2.0)], &[false, true]), None);
        assert_eq!(best_entry(&[Some(3.0), Some(2.0)], &[true, true]), Some(1));
    }
}
