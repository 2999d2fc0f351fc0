//! Physical and numerical validation of a [`Scenario`], naming the dotted key.

use crate::error::ScenarioError;
use crate::scenario::{PathConfig, Scenario};

type Check = Result<(), ScenarioError>;

fn positive(key: &str, v: f64) -> Check {
    if v > 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::invalid(key, format!("must be > 0, got {v}")))
    }
}

fn non_negative(key: &str, v: f64) -> Check {
    if v >= 0.0 {
        Ok(())
    } else {
        Err(ScenarioError::invalid(
            key,
            format!("must be >= 0, got {v}"),
        ))
    }
}

/// Every float anywhere in the scenario must be finite (TOML allows `nan` and `inf`).
fn all_finite(prefix: &str, v: &toml::Value) -> Check {
    let join = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}.{k}")
        }
    };
    match v {
        toml::Value::Float(f) if !f.is_finite() => Err(ScenarioError::invalid(
            prefix,
            format!("must be a finite number, got {f}"),
        )),
        toml::Value::Table(t) => t.iter().try_for_each(|(k, v)| all_finite(&join(k), v)),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, v)| all_finite(&format!("{prefix}[{i}]"), v)),
        _ => Ok(()),
    }
}

/// Validates `s`; returns warnings for legal but doubtful values.
pub fn validate(s: &Scenario) -> Result<Vec<String>, ScenarioError> {
    let value = toml::Value::try_from(s).map_err(|e| ScenarioError::invalid("", e.to_string()))?;
    all_finite("", &value)?;
    positive("duration", s.duration)?;
    positive("sample_time", s.sample_time)?;
    if s.rk4_substeps == 0 {
        return Err(ScenarioError::invalid("rk4_substeps", "must be >= 1"));
    }
    if s.duration / s.sample_time > 1e9 {
        return Err(ScenarioError::invalid(
            "duration",
            "more than 1e9 samples; raise sample_time or shorten duration",
        ));
    }
    non_negative("steady_after", s.steady_after)?;
    validate_vehicle(s)?;
    validate_path(&s.path)?;
    validate_controller(s)?;
    Ok(warnings(s))
}

fn validate_vehicle(s: &Scenario) -> Check {
    let v = &s.vehicle;
    for (k, x) in [("m11", v.m11), ("m22", v.m22), ("m33", v.m33)] {
        positive(&format!("vehicle.{k}"), x)?;
    }
    for (k, x) in [
        ("d11", v.d11),
        ("d22", v.d22),
        ("d33", v.d33),
        ("du2", v.du2),
        ("du3", v.du3),
        ("dw2", v.dw2),
        ("dw3", v.dw3),
        ("dq2", v.dq2),
        ("dq3", v.dq3),
    ] {
        non_negative(&format!("vehicle.{k}"), x)?;
    }
    positive("vehicle.limits.F_u", v.limits.F_u)?;
    positive("vehicle.limits.F_q", v.limits.F_q)?;
    let c = &s.plant.scale;
    for (k, x) in [("m11", c.m11), ("m22", c.m22), ("m33", c.m33)] {
        positive(&format!("plant.scale.{k}"), x)?;
    }
    for (k, x) in [
        ("d11", c.d11),
        ("d22", c.d22),
        ("d33", c.d33),
        ("du2", c.du2),
        ("du3", c.du3),
        ("dw2", c.dw2),
        ("dw3", c.dw3),
        ("dq2", c.dq2),
        ("dq3", c.dq3),
    ] {
        non_negative(&format!("plant.scale.{k}"), x)?;
    }
    Ok(())
}

fn validate_path(p: &PathConfig) -> Check {
    match p {
        PathConfig::Tanh(t) => positive("path.width", t.width),
        PathConfig::Waypoints(w) => crate::build::spline_from(w).map(|_| ()),
        PathConfig::Step(_) | PathConfig::Sine(_) | PathConfig::Line(_) => Ok(()),
    }
}

fn validate_controller(s: &Scenario) -> Check {
    let c = &s.controller;
    positive("controller.delta", c.delta)?;
    positive("controller.ntd.r", c.ntd.r)?;
    positive("controller.ntd.h", c.ntd.h)?;
    let e = &c.eso;
    for (k, w) in [
        ("omega1", e.omega1),
        ("omega2", e.omega2),
        ("omega3", e.omega3),
        ("omega4", e.omega4),
    ] {
        let key = format!("controller.eso.{k}");
        positive(&key, w)?;
        if w * s.sample_time >= 2.0 {
            return Err(ScenarioError::invalid(
                key,
                format!(
                    "{k} * sample_time = {} >= 2: the forward-Euler ESO would diverge; \
                     lower {k} below {} or the sample time",
                    w * s.sample_time,
                    2.0 / s.sample_time
                ),
            ));
        }
    }
    let m = &c.smc;
    for (k, x) in [
        ("phi_u", m.phi_u),
        ("phi_q", m.phi_q),
        ("phi_dot_u", m.phi_dot_u),
        ("phi_dot_q", m.phi_dot_q),
    ] {
        positive(&format!("controller.smc.{k}"), x)?;
    }
    non_negative("controller.smc.eta_u", m.eta_u)?;
    non_negative("controller.smc.eta_q", m.eta_q)?;
    Ok(())
}

fn warnings(s: &Scenario) -> Vec<String> {
    let c = &s.controller;
    let mut w = Vec::new();
    for (k, v) in [("k1", c.k1), ("k4", c.k4)] {
        if v <= 0.5 {
            w.push(format!(
                "controller.{k} = {v} violates the paper's stability condition {k} > 1/2 (Eq. 24); running anyway"
            ));
        }
    }
    for (k, v) in [("k2", c.k2), ("k3", c.k3)] {
        if v <= 0.0 {
            w.push(format!(
                "controller.{k} = {v}: the paper requires a positive constant; running anyway"
            ));
        }
    }
    if s.steady_after >= s.duration {
        w.push(format!(
            "steady_after = {} >= duration = {}: steady-state metrics will be empty",
            s.steady_after, s.duration
        ));
    }
    w
}
