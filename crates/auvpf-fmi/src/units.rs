//! The SI units of the `[controller]` keys, for the `unit` of the FMU's parameters. The
//! keys, their types and their start values come from the registry (the scenario's
//! table); the units are only in the parameter structs' doc comments, which a program
//! cannot read, so they are stated here once, from those comments (`Gains`,
//! `EsoParams`, `NtdParams`, `SmcParams`, `GuidanceParams`, `PidGains`). The test below
//! fails when a key that a registered kind reads has no unit here, so a new key cannot
//! reach an FMU without one.

/// The unit of a key relative to `[controller]` (`eso.omega1` → `rad/s`; `1` for a
/// dimensionless one), if it is known.
pub fn of(key: &str) -> Option<&'static str> {
    Some(match key {
        // Gains (flattened into [controller]).
        "u_d" => "m/s",
        "delta" => "m",
        "k1" | "k2" | "k3" | "k4" => "1/s",
        // ESO bandwidths and the NTD.
        "eso.omega1" | "eso.omega2" | "eso.omega3" | "eso.omega4" => "rad/s",
        "ntd.r" => "rad/s³",
        "ntd.h" => "s",
        // Fuzzy sliding mode.
        "smc.eta_u" | "smc.phi_dot_u" => "m/s²",
        "smc.eta_q" | "smc.phi_dot_q" => "rad/s²",
        "smc.phi_u" => "m/s",
        "smc.phi_q" => "rad/s",
        "smc.lambda" => "1/s",
        // Guidance.
        "guidance.kappa" => "1",
        "guidance.z_int0" => "m",
        "guidance.gamma" => "rad/(m·s)",
        "guidance.bound" | "guidance.alpha_hat0" => "rad",
        "guidance.gamma_delta" => "1/m²",
        "guidance.delta_min" | "guidance.delta_max" => "m",
        // pid-depth.
        "pid.reference_filter" => "1",
        "pid.omega_ref" => "rad/s",
        "pid.k_pz" => "rad/m",
        "pid.t_z" => "s",
        "pid.k_ptheta" => "1",
        "pid.k_dtheta" => "s",
        "pid.k_itheta" => "1/s",
        "pid.delta_max" => "rad",
        "pid.k_pu" => "1/s",
        "pid.k_iu" => "1/s²",
        "pid.fin_effectiveness" => "N·m/rad",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use crate::model::{Model, Role, Slot};
    use auvpf_sim::controllers::ControllerKind;
    use auvpf_sim::Scenario;

    #[test]
    fn every_parameter_of_every_closed_loop_kind_has_a_unit() {
        for preset in ["paper", "remus100"] {
            for kind in ControllerKind::all_closed_loop() {
                let source = auvpf_sim::load::Source {
                    origin: "test".into(),
                    text: format!(
                        "[vehicle]\npreset = \"{preset}\"\n[controller]\nkind = \"{}\"\n",
                        kind.name()
                    ),
                };
                let (s, _) = Scenario::load(&source, &[]).unwrap();
                let m = Model::new(Role::Controller, &s.to_toml()).unwrap();
                let params: Vec<_> = m
                    .variables
                    .iter()
                    .filter(|v| matches!(v.slot, Slot::Parameter(_)))
                    .collect();
                assert!(params.len() >= 3, "{preset} {}", kind.name());
                for v in params {
                    let key = v.name.strip_prefix("controller.").unwrap();
                    assert!(
                        super::of(key).is_some(),
                        "{key} ({preset}, {}) has no unit",
                        kind.name()
                    );
                }
            }
        }
    }
}
